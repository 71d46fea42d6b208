//! Baked sample values ([`Samples`]) and their storage: one block for every sampler of a
//! bake, its memory faulted in up front, in parallel.
//!
//! A bake's output is most of its memory, all of it fresh. A vector per sampler would cost
//! a page fault per 4 KB page on first write, in the kernel, plus a `memset` when the heap
//! hands back used memory. A block holds every sampler's values in one zeroed
//! allocation (fresh pages from the system, so nothing to clear) and asks the kernel to map
//! all its pages at once (`MADV_POPULATE_WRITE`, Linux 5.14+), in pieces on the rayon pool:
//! the same pages at a lower cost, and no fault in the bake. Where that is not
//! available the pages fault in as before. The values are the same either way.

use std::fmt;
use std::ops::{Deref, Range};
use std::sync::{Arc, Mutex};

use crate::error::{Code, Error, Result, Warning};

#[cfg(all(target_os = "linux", target_env = "gnu"))]
use rayon::prelude::*;

#[cfg(all(target_os = "linux", target_env = "gnu"))]
use crate::kernels::memory;

/// One baked sampler's values: a range of a bake's shared block, or a vector of their
/// own (`From<Vec<f32>>`). Immutable; cloning shares the storage.
#[derive(Clone)]
pub struct Samples {
    store: Arc<Vec<f32>>,
    range: Range<usize>,
}

impl Samples {
    /// The values, as a slice.
    pub fn as_slice(&self) -> &[f32] {
        self.store.get(self.range.clone()).unwrap_or_default()
    }

    /// The values copied into a vector of their own.
    pub fn to_vec(&self) -> Vec<f32> {
        self.as_slice().to_vec()
    }

    /// Whether `self` and `other` are runs of the same block.
    pub(crate) fn same_block(&self, other: &Samples) -> bool {
        Arc::ptr_eq(&self.store, &other.store)
    }

    /// Where in its block the run is, in floats.
    pub(crate) fn range(&self) -> Range<usize> {
        self.range.clone()
    }
}

/// Runs of `lens` floats of one block that is never written: the shape of a bake whose
/// values are computed elsewhere (into the output file, `io::write::fill`), for encoding
/// its layout first. The block is zeroed memory that nothing touches, so even a large one
/// costs address space, not memory.
pub(crate) fn placeholders(lens: &[usize]) -> Vec<Samples> {
    let total = lens.iter().fold(0usize, |a, l| a.saturating_add(*l));
    runs_of(Arc::new(vec![0f32; total]), lens)
}

/// `store` as back-to-back runs of `lens` floats.
fn runs_of(store: Arc<Vec<f32>>, lens: &[usize]) -> Vec<Samples> {
    let mut start = 0usize;
    lens.iter()
        .map(|&len| {
            let end = start.saturating_add(len).min(store.len());
            let s = Samples {
                store: Arc::clone(&store),
                range: start..end,
            };
            start = end;
            s
        })
        .collect()
}

impl Default for Samples {
    fn default() -> Self {
        Samples::from(Vec::new())
    }
}

impl From<Vec<f32>> for Samples {
    fn from(v: Vec<f32>) -> Self {
        let range = 0..v.len();
        Samples {
            store: Arc::new(v),
            range,
        }
    }
}

impl Deref for Samples {
    type Target = [f32];

    fn deref(&self) -> &[f32] {
        self.as_slice()
    }
}

impl AsRef<[f32]> for Samples {
    fn as_ref(&self) -> &[f32] {
        self.as_slice()
    }
}

impl PartialEq for Samples {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl PartialEq<Vec<f32>> for Samples {
    fn eq(&self, other: &Vec<f32>) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl PartialEq<Samples> for Vec<f32> {
    fn eq(&self, other: &Samples) -> bool {
        self.as_slice() == other.as_slice()
    }
}

impl fmt::Debug for Samples {
    /// As a vector prints: the values.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.as_slice()).finish()
    }
}

/// The values of every sampler of one bake, in one allocation: `lens[i]` floats for the
/// i-th, back to back.
pub(crate) struct Block {
    floats: Vec<f32>,
    lens: Vec<usize>,
}

impl Block {
    /// Zeroed storage for runs of `lens` floats, its pages faulted in now. `lens` must add
    /// up to what fits in memory (the bake checks its size limit first).
    pub(crate) fn new(lens: Vec<usize>) -> Self {
        let total = lens.iter().fold(0usize, |a, l| a.saturating_add(*l));
        // A zeroed allocation this large comes straight from the system as fresh pages
        // (no memset), which populate() maps without touching.
        let mut floats = vec![0f32; total];
        populate(&mut floats);
        Block { floats, lens }
    }

    /// One mutable run per length, in order, for the workers to fill.
    pub(crate) fn runs(&mut self) -> Vec<&mut [f32]> {
        let mut runs = Vec::with_capacity(self.lens.len());
        let mut rest: &mut [f32] = &mut self.floats;
        for &len in &self.lens {
            let rest_now = std::mem::take(&mut rest);
            let at = len.min(rest_now.len());
            let (run, tail) = rest_now.split_at_mut(at);
            runs.push(run);
            rest = tail;
        }
        runs
    }

    /// The runs as a [`Runs`] destination, for the workers to fill.
    pub(crate) fn sink(&mut self) -> BlockRuns<'_> {
        BlockRuns {
            runs: self.runs().into_iter().map(Mutex::new).collect(),
        }
    }

    /// The filled runs as [`Samples`] sharing this block, in order.
    pub(crate) fn into_samples(self) -> Vec<Samples> {
        runs_of(Arc::new(self.floats), &self.lens)
    }
}

/// Where a bake's runs go, one per baked sampler, filled by the workers in any order: the
/// runs of a [`Block`] in memory ([`BlockRuns`]), or the output file's own bytes
/// (`io::write::fill`). The bake only samples into the floats it is handed; the
/// destination decides where they live and when they are stored.
pub(crate) trait Runs: Sync {
    /// How many runs there are.
    fn count(&self) -> usize;

    /// Run `bake` on run `j`'s floats (zeroed, as long as the run), then keep what it
    /// wrote: its warnings, or its error (or the destination's).
    fn fill(
        &self,
        j: usize,
        bake: &mut dyn FnMut(&mut [f32]) -> Result<Vec<Warning>>,
    ) -> Result<Vec<Warning>>;
}

/// The runs of a [`Block`], as a [`Runs`] destination: each worker writes its run in place.
pub(crate) struct BlockRuns<'b> {
    runs: Vec<Mutex<&'b mut [f32]>>,
}

impl Runs for BlockRuns<'_> {
    fn count(&self) -> usize {
        self.runs.len()
    }

    fn fill(
        &self,
        j: usize,
        bake: &mut dyn FnMut(&mut [f32]) -> Result<Vec<Warning>>,
    ) -> Result<Vec<Warning>> {
        let run = self
            .runs
            .get(j)
            .ok_or_else(|| Error::new(Code::Internal, "animations", "internal: no such run"))?;
        // Each run is filled once, by one worker: the lock is never contended, and a
        // poisoned one (a worker that panicked) still holds the floats.
        let mut run = run.lock().unwrap_or_else(|p| p.into_inner());
        bake(&mut run)
    }
}

/// The floats of a [`Block`] one task populates (4 MB: a few hundred system calls for the
/// reference asset, enough pieces for the pool to share).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const POPULATE_PIECE: usize = 1 << 20;

/// Ask the kernel to map every whole page of `floats` for writing now, in pieces on the
/// current rayon pool; a kernel without `MADV_POPULATE_WRITE` refuses and the pages fault in
/// when first written, as they would anyway.
fn populate(floats: &mut [f32]) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        let Some(page) = memory::page_size() else {
            return;
        };
        if floats.len() * 4 < 2 * page {
            return;
        }
        floats
            .par_chunks_mut(POPULATE_PIECE)
            .for_each(|piece| memory::populate_write(piece, page));
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    let _ = floats;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_is_zeroed_runs_that_become_samples() {
        // Large enough to be populated in several pieces, with runs across piece edges.
        let lens = vec![3, 0, 300_000, 17, 700_001];
        let mut block = Block::new(lens.clone());
        let runs = block.runs();
        assert_eq!(runs.iter().map(|r| r.len()).collect::<Vec<_>>(), lens);
        for (i, run) in runs.into_iter().enumerate() {
            assert!(run.iter().all(|&v| v == 0.0), "run {i} is zeroed");
            for (j, v) in run.iter_mut().enumerate() {
                *v = (i * 1_000_000 + j) as f32;
            }
        }
        let samples = block.into_samples();
        assert_eq!(samples.len(), lens.len());
        for (i, s) in samples.iter().enumerate() {
            let want: Vec<f32> = (0..lens[i]).map(|j| (i * 1_000_000 + j) as f32).collect();
            assert!(*s == want, "run {i}");
        }
        assert!(samples[1].is_empty());
    }

    #[test]
    fn samples_compare_and_print_as_their_values() {
        let a = Samples::from(vec![1.0, 2.5]);
        assert_eq!(a, vec![1.0, 2.5]);
        assert_eq!(vec![1.0, 2.5], a);
        assert_eq!(a.clone(), a);
        assert_ne!(a, Samples::from(vec![1.0]));
        assert_eq!(format!("{a:?}"), "[1.0, 2.5]");
        assert_eq!(a.to_vec(), vec![1.0, 2.5]);
        assert!(Samples::default().is_empty());
    }
}
