//! Writing an output whose baked values are computed in place: the span of the file that
//! holds them is mapped, and the bake writes its samples straight into it.
//!
//! Baking into memory and then writing the file handles every byte of the values twice:
//! fresh memory for the bake (page faults, or populating it), then a copy into the page
//! cache by `write`, then the memory freed. Mapping the output's own pages instead costs one
//! populate of page-cache pages (in parallel pieces here) and nothing after: the bytes are in
//! the file when the bake ends.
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
/// bake's values, returning its warnings.
pub(crate) type Fill<'f> = dyn FnMut(Vec<&mut [f32]>) -> Result<Vec<Warning>> + 'f;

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

    /// The span populated per task (4 MiB).
    const POPULATE_PIECE: usize = 4 << 20;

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
        let warnings = fill(runs)?;
        let took = t.elapsed();
        drop(map);
        w.seek(SeekFrom::Start(hi as u64)).map_err(io)?;
        write_pieces(&mut w, layout.iter().filter(|(off, _)| *off >= hi)).map_err(io)?;
        Ok(Some((warnings, took)))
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
}
