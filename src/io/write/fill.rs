//! Writing an output whose baked values are computed in place: the span of the file that
//! holds them is mapped, and the bake writes its samples straight into it.
//!
//! Baking into memory and then writing the file handles every byte of the values twice:
//! fresh memory for the bake (page faults, or populating it), then a copy into the page
//! cache by `write`, then the memory freed. Mapping the output's own pages instead costs one
//! populate of page-cache pages (in parallel pieces here) and nothing after: the bytes are in
//! the file when the bake ends. Each piece leaves the process's memory as soon as every run
//! in it is written (the bytes stay in the page cache, written back as before), so the
//! bake's peak memory does not hold the whole output on top of the input.
//!
//! The caller encodes the files first from a bake's shape (`samples::placeholders`: the
//! layout does not depend on the values), then hands [`write_filling`] the bake itself.
//! When the files cannot be filled this way (not Linux, no `MADV_POPULATE_WRITE`, a file
//! system that cannot map, a layout this module does not expect) nothing is written and the
//! caller bakes into memory as before. The bytes written are the same either way.

#[cfg(all(target_os = "linux", target_env = "gnu"))]
use std::io::{Seek, SeekFrom, Write};
use std::time::Duration;

use super::content::PieceRef;
use super::Encoded;
use crate::error::{Result, Warning};
use crate::samples::Samples;

/// What [`write_filling`] did.
pub(crate) enum Filled {
    /// Every file written and renamed into place.
    Done {
        /// The fill's warnings.
        warnings: Vec<Warning>,
        /// How long the fill (the bake) took.
        fill: Duration,
    },
    /// Nothing written: these files cannot be filled in place here.
    Unavailable,
}

/// The job a caller hands [`write_filling`]: fill runs of floats (in block order) with the
/// bake's values, returning its warnings, and hand each run to [`Written`] once its values
/// are written.
pub(crate) type Fill<'f> = dyn FnMut(Vec<&mut [f32]>, &Written<'_>) -> Result<Vec<Warning>> + 'f;

/// What a [`Fill`] calls with each run it has finished writing (and does not read again):
/// here, the run's whole pages are taken out of the process's memory, their bytes kept in
/// the file, so the bake never holds the whole output at once.
pub(crate) type Written<'w> = dyn Fn(&mut [f32]) + Sync + 'w;

/// Write `encoded` as [`super::write_atomic`] does (temporary files, renamed when all are
/// complete, the main file last), except for its pieces that are runs of `marker`'s block:
/// their span of the file is mapped and `fill` computes them there, given the `runs` runs in
/// block order. On an error (from the fill or the file system) every temporary file is
/// removed. [`Filled::Unavailable`] when the files cannot be filled in place; then nothing
/// was written and the fill did not run.
pub(crate) fn write_filling(
    encoded: &Encoded,
    marker: &Samples,
    runs: usize,
    fill: &mut Fill<'_>,
) -> Result<Filled> {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        linux::write_filling(encoded, marker, runs, fill)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        let _ = (encoded, marker, runs, fill);
        Ok(Filled::Unavailable)
    }
}

/// Whether a piece is a run of `marker`'s block.
#[cfg_attr(not(all(target_os = "linux", target_env = "gnu")), allow(dead_code))]
fn is_run(p: &PieceRef<'_>, marker: &Samples) -> bool {
    matches!(p, PieceRef::Floats(v) if v.same_block(marker))
}

/// The number of bytes a piece writes.
#[cfg_attr(not(all(target_os = "linux", target_env = "gnu")), allow(dead_code))]
fn piece_len(p: &PieceRef<'_>) -> usize {
    match p {
        PieceRef::Bytes(b) => b.len(),
        PieceRef::Floats(v) => v.len() * 4,
    }
}

/// The span `[lo, hi)` of a file's layout that the runs of `marker` fill, when they are
/// `runs` runs covering the block from its start, in order (what `encode_with` of
/// placeholders gives).
#[cfg_attr(not(all(target_os = "linux", target_env = "gnu")), allow(dead_code))]
fn run_span(
    layout: &[(usize, PieceRef<'_>)],
    marker: &Samples,
    runs: usize,
) -> Option<(usize, usize)> {
    let (mut next, mut count) = (0, 0);
    let (mut lo, mut hi) = (None, 0);
    for (off, p) in layout {
        if let PieceRef::Floats(v) = p {
            if v.same_block(marker) {
                if v.range().start != next {
                    return None;
                }
                next = v.range().end;
                count += 1;
                lo.get_or_insert(*off);
                hi = off + piece_len(p);
            }
        }
    }
    let lo = lo?;
    (count == runs && hi > lo).then_some((lo, hi))
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
mod linux {
    use super::*;
    use crate::error::Error;
    use crate::kernels::memory;
    use rayon::prelude::*;
    use std::fs;
    use std::path::{Path, PathBuf};
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// The span populated per task (4 MiB).
    pub(super) const POPULATE_PIECE: usize = 4 << 20;

    pub(super) fn write_filling(
        encoded: &Encoded,
        marker: &Samples,
        runs: usize,
        fill: &mut Fill<'_>,
    ) -> Result<Filled> {
        let layouts: Vec<Vec<(usize, PieceRef<'_>)>> =
            encoded.files.iter().map(|(_, c)| c.layout()).collect();
        let holding: Vec<usize> = layouts
            .iter()
            .enumerate()
            .filter(|(_, l)| l.iter().any(|(_, p)| is_run(p, marker)))
            .map(|(i, _)| i)
            .collect();
        let [k] = holding.as_slice() else {
            return Ok(Filled::Unavailable);
        };
        let k = *k;
        let (Some((dest, content)), Some(layout)) = (encoded.files.get(k), layouts.get(k)) else {
            return Ok(Filled::Unavailable);
        };
        let Some((lo, hi)) = run_span(layout, marker, runs) else {
            return Ok(Filled::Unavailable);
        };
        let (tmp, file) = super::super::atomic::create_temp(dest)?;
        let outcome = fill_file(dest, &file, layout, content.len(), (lo, hi), marker, fill);
        drop(file);
        let (warnings, took) = match outcome {
            Ok(Some(done)) => done,
            Ok(None) => {
                let _ = fs::remove_file(&tmp);
                return Ok(Filled::Unavailable);
            }
            Err(e) => {
                let _ = fs::remove_file(&tmp);
                return Err(e);
            }
        };
        // The other files from memory, then every rename, as write_atomic does.
        let mut temps: Vec<(PathBuf, &Path)> = Vec::with_capacity(encoded.files.len());
        let mut written = Ok(());
        let mut filled = Some(tmp);
        for (i, (d, c)) in encoded.files.iter().enumerate() {
            if i == k {
                if let Some(t) = filled.take() {
                    temps.push((t, d));
                }
                continue;
            }
            match super::super::atomic::write_temp(d, c) {
                Ok(t) => temps.push((t, d)),
                Err(e) => {
                    written = Err(e);
                    break;
                }
            }
        }
        if let Some(t) = filled {
            let _ = fs::remove_file(t);
        }
        super::super::atomic::rename_all(written, temps)?;
        Ok(Filled::Done {
            warnings,
            fill: took,
        })
    }

    /// Write one file of `len` bytes: the pieces before `lo` and from `hi` on by `write`,
    /// the span `[lo, hi)` through a mapping, the runs in it by `fill`. `None` (before the
    /// fill runs) when the span cannot be mapped and populated.
    #[allow(clippy::too_many_arguments)]
    fn fill_file(
        dest: &Path,
        file: &fs::File,
        layout: &[(usize, PieceRef<'_>)],
        len: usize,
        (lo, hi): (usize, usize),
        marker: &Samples,
        fill: &mut Fill<'_>,
    ) -> Result<Option<(Vec<Warning>, Duration)>> {
        let io = |e: std::io::Error| Error::io(dest, &e);
        let Some(page) = memory::page_size() else {
            return Ok(None);
        };
        let mut w: &fs::File = file;
        write_pieces(&mut w, layout.iter().filter(|(off, _)| *off < lo)).map_err(io)?;
        w.set_len(len as u64).map_err(io)?;
        let start = lo / page * page;
        // The file is this process's own new temporary, not yet visible under any name
        // another program reads; the mapping covers [start, hi), within the length just set.
        // Only this function writes through it, before it is dropped.
        let map = memory::map_own_temporary(file, start as u64, hi - start);
        let Ok(mut map) = map else {
            return Ok(None);
        };
        // Map every page now, in pieces on the pool. An error (an old kernel, a file system
        // that cannot reserve the blocks) leaves the pages untouched by the bake: the
        // caller writes from memory instead, and no write through the mapping can fault.
        let populated = (0..(hi - start).div_ceil(POPULATE_PIECE))
            .into_par_iter()
            .map(|i| {
                let off = i * POPULATE_PIECE;
                let n = POPULATE_PIECE.min(hi - start - off);
                map.advise_range(memmap2::Advice::PopulateWrite, off, n)
            })
            .all(|r| r.is_ok());
        if !populated {
            return Ok(None);
        }
        let releaser = map.releaser();
        let base = map.as_ptr() as usize;
        let Some(mut rest) = map.get_mut(lo - start..) else {
            return Ok(None);
        };
        let mut runs: Vec<&mut [f32]> = Vec::new();
        for (_, p) in layout.iter().filter(|(off, _)| (lo..hi).contains(off)) {
            let n = piece_len(p);
            if n > rest.len() {
                return Ok(None);
            }
            let (here, tail) = std::mem::take(&mut rest).split_at_mut(n);
            rest = tail;
            if is_run(p, marker) {
                match bytemuck::try_cast_slice_mut::<u8, f32>(here) {
                    Ok(run) => runs.push(run),
                    Err(_) => return Ok(None),
                }
            } else {
                let mut at = 0;
                p.each_slice(&mut |b| {
                    if let Some(d) = here.get_mut(at..at + b.len()) {
                        d.copy_from_slice(b);
                    }
                    at += b.len();
                    true
                });
            }
        }
        let t = std::time::Instant::now();
        let pieces = WrittenPieces::new(base, hi - start, &runs);
        let warnings = fill(runs, &|run: &mut [f32]| {
            if let Some((off, len)) = pieces.written(run) {
                releaser.release(off, len, page);
            }
        })?;
        let took = t.elapsed();
        drop(map);
        w.seek(SeekFrom::Start(hi as u64)).map_err(io)?;
        write_pieces(&mut w, layout.iter().filter(|(off, _)| *off >= hi)).map_err(io)?;
        Ok(Some((warnings, took)))
    }

    /// The mapped span in pieces of [`POPULATE_PIECE`] bytes, each counting the runs that
    /// overlap it and not yet written: a piece whose last run is written is done (its other
    /// bytes were copied before the fill), and its pages can leave the process's memory in
    /// one call, where a call per run would cost more than it frees.
    pub(super) struct WrittenPieces {
        /// The address of the map's first byte.
        base: usize,
        /// The map's length.
        len: usize,
        /// Per piece, the runs overlapping it that are not written yet.
        left: Vec<AtomicUsize>,
    }

    impl WrittenPieces {
        /// The pieces of a map at address `base`, `len` bytes long, holding `runs`.
        pub(super) fn new(base: usize, len: usize, runs: &[&mut [f32]]) -> Self {
            let mut me = WrittenPieces {
                base,
                len,
                left: (0..len.div_ceil(POPULATE_PIECE))
                    .map(|_| AtomicUsize::new(0))
                    .collect(),
            };
            for run in runs {
                if let Some((a, b)) = me.span(run) {
                    for left in me.left.get_mut(a..=b).into_iter().flatten() {
                        *left.get_mut() += 1;
                    }
                }
            }
            me
        }

        /// The first and last piece `run` overlaps; `None` for an empty run or one outside
        /// the map.
        fn span(&self, run: &[f32]) -> Option<(usize, usize)> {
            let off = (run.as_ptr() as usize).checked_sub(self.base)?;
            let n = std::mem::size_of_val(run);
            if n == 0 || off.checked_add(n)? > self.len {
                return None;
            }
            Some((off / POPULATE_PIECE, (off + n - 1) / POPULATE_PIECE))
        }

        /// Count `run` written: the pieces that are done now, as one range `(offset, len)`
        /// of the map (the pieces strictly inside the run's are its alone, so what is done
        /// is always one range), or `None`.
        pub(super) fn written(&self, run: &[f32]) -> Option<(usize, usize)> {
            let (a, b) = self.span(run)?;
            let done = |p: usize| {
                self.left
                    .get(p)
                    .is_some_and(|l| l.fetch_sub(1, Ordering::AcqRel) == 1)
            };
            let (first, last) = (done(a), a != b && done(b));
            let lo = if first { a } else { a + 1 };
            let hi = if a == b {
                a + usize::from(first)
            } else if last {
                b + 1
            } else {
                b
            };
            (hi > lo).then(|| {
                let off = lo * POPULATE_PIECE;
                (off, (hi * POPULATE_PIECE).min(self.len) - off)
            })
        }
    }

    /// Write the bytes of `pieces` at the file's position.
    fn write_pieces<'p, 'c: 'p>(
        w: &mut impl Write,
        pieces: impl Iterator<Item = &'p (usize, PieceRef<'c>)>,
    ) -> std::io::Result<()> {
        for (_, p) in pieces {
            let mut result = Ok(());
            p.each_slice(&mut |b| {
                result = w.write_all(b);
                result.is_ok()
            });
            result?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::write::Content;
    use crate::samples::placeholders;

    /// A content of a header, `runs` of the block in order (times between them, as a
    /// second animation's), and a tail.
    fn content(runs: &[Samples], times_after: usize) -> Content {
        let mut c = Content::new();
        c.push_bytes(b"head");
        for (i, r) in runs.iter().enumerate() {
            c.push_floats(r.clone());
            if i == times_after {
                c.push_floats(vec![0.5f32, 1.0]);
            }
        }
        c.push_bytes(b"tail");
        c
    }

    #[test]
    fn the_span_of_the_runs_is_found_only_for_the_layout_the_encoder_gives() {
        let runs = placeholders(&[3, 2, 4]);
        let marker = runs[0].clone();
        let c = content(&runs, 0);
        // head 4 bytes, run 12, times 8, run 8, run 16: the span is [4, 48).
        assert_eq!(run_span(&c.layout(), &marker, 3), Some((4, 48)));
        // Another count of runs than the plan's.
        assert_eq!(run_span(&c.layout(), &marker, 2), None);
        // Runs out of block order.
        let swapped = content(&[runs[1].clone(), runs[0].clone(), runs[2].clone()], 9);
        assert_eq!(run_span(&swapped.layout(), &marker, 3), None);
        // A run missing from the file.
        let missing = content(&[runs[0].clone(), runs[2].clone()], 9);
        assert_eq!(run_span(&missing.layout(), &marker, 2), None);
        // No run of this block at all.
        let other = placeholders(&[3]);
        assert_eq!(run_span(&c.layout(), &other[0], 1), None);
    }

    /// Every piece of the map is released once, and only after each run overlapping it is
    /// written, whatever order the runs finish in.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[test]
    fn a_piece_is_released_once_when_its_last_run_is_written() {
        use linux::{WrittenPieces, POPULATE_PIECE};
        let floats = POPULATE_PIECE / 4;
        // Runs of uneven lengths over 3.5 pieces: some inside one piece, some across two
        // or three.
        let lens = [10, floats - 10, floats / 3, 2 * floats, floats / 2 + 5, 7];
        let total: usize = lens.iter().sum();
        let mut block = vec![0f32; total];
        let base = block.as_ptr() as usize;
        let len = total * 4;
        let mut runs: Vec<&mut [f32]> = Vec::new();
        let mut rest = &mut block[..];
        for n in lens {
            let (a, b) = std::mem::take(&mut rest).split_at_mut(n);
            runs.push(a);
            rest = b;
        }
        let pieces = WrittenPieces::new(base, len, &runs);
        let bounds: Vec<(usize, usize)> = runs
            .iter()
            .map(|r| {
                let off = r.as_ptr() as usize - base;
                (off, off + r.len() * 4)
            })
            .collect();
        for order in [[0, 1, 2, 3, 4, 5], [5, 3, 1, 0, 4, 2], [2, 4, 0, 5, 1, 3]] {
            let pieces = WrittenPieces::new(base, len, &runs);
            let mut written = vec![false; runs.len()];
            let mut released = vec![0u32; len.div_ceil(POPULATE_PIECE)];
            for k in order {
                written[k] = true;
                if let Some((off, n)) = pieces.written(runs[k]) {
                    assert_eq!(off % POPULATE_PIECE, 0);
                    let (a, b) = (off / POPULATE_PIECE, (off + n).div_ceil(POPULATE_PIECE));
                    for (p, count) in released.iter_mut().enumerate().take(b).skip(a) {
                        *count += 1;
                        let (lo, hi) = (p * POPULATE_PIECE, (p + 1) * POPULATE_PIECE);
                        for (j, &(a, b)) in bounds.iter().enumerate() {
                            if a < hi && b > lo {
                                assert!(written[j], "piece {p} released before run {j}");
                            }
                        }
                    }
                }
            }
            assert!(released.iter().all(|&r| r == 1), "{order:?}: {released:?}");
        }
        drop(pieces);
    }
}
