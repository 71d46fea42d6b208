//! Writing an output whose baked values are computed while it is written: each worker
//! samples one run into a buffer of its own, a run's length, and writes it at the run's
//! offset in the output file (`pwrite`); the other pieces are written around them.
//!
//! Baking into memory and then writing the file handles every byte of the values twice:
//! fresh memory for the whole bake (page faults, or populating it), then a copy into the
//! page cache by `write`, then the memory freed. Here the only memory the values take is a
//! run's buffer per worker, reused from run to run and so in the cache when the next run is
//! sampled into it; the copy into the page cache is the one any write makes. The bytes are in
//! the file when the bake ends, and the bake's peak memory never holds the output.
//!
//! The caller encodes the files first from a bake's shape (`samples::placeholders`: the
//! layout does not depend on the values), then hands [`write_filling`] the bake itself.
//! When the files cannot be filled this way (not Unix, a layout this module does not
//! expect) nothing is written and the caller bakes into memory as before. The bytes
//! written are the same either way.

#[cfg(unix)]
use std::io::{Seek, SeekFrom, Write};
use std::time::Duration;

use super::content::PieceRef;
use super::Encoded;
use crate::error::{Result, Warning};
use crate::samples::{Runs, Samples};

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

/// The job a caller hands [`write_filling`]: fill the runs of floats (in block order) of a
/// [`Runs`] destination with the bake's values, returning its warnings.
pub(crate) type Fill<'f> = dyn FnMut(&dyn Runs) -> Result<Vec<Warning>> + 'f;

/// Write `encoded` as [`super::write_atomic`] does (temporary files, renamed when all are
/// complete, the main file last), except for its pieces that are runs of `marker`'s block:
/// `fill` computes them, given the `runs` runs in block order, and each is written at its
/// place in the file as it is done. On an error (from the fill or the file system) every
/// temporary file is removed. [`Filled::Unavailable`] when the files cannot be filled in
/// place; then nothing was written and the fill did not run.
pub(crate) fn write_filling(
    encoded: &Encoded,
    marker: &Samples,
    runs: usize,
    fill: &mut Fill<'_>,
) -> Result<Filled> {
    #[cfg(unix)]
    {
        unix::write_filling(encoded, marker, runs, fill)
    }
    #[cfg(not(unix))]
    {
        let _ = (encoded, marker, runs, fill);
        Ok(Filled::Unavailable)
    }
}

/// Whether a piece is a run of `marker`'s block.
#[cfg_attr(not(unix), allow(dead_code))]
fn is_run(p: &PieceRef<'_>, marker: &Samples) -> bool {
    matches!(p, PieceRef::Floats(v) if v.same_block(marker))
}

/// The number of bytes a piece writes.
#[cfg_attr(not(unix), allow(dead_code))]
fn piece_len(p: &PieceRef<'_>) -> usize {
    match p {
        PieceRef::Bytes(b) => b.len(),
        PieceRef::Floats(v) => v.len() * 4,
    }
}

/// The span `[lo, hi)` of a file's layout that the runs of `marker` fill, when they are
/// `runs` runs covering the block from its start, in order (what `encode_with` of
/// placeholders gives).
#[cfg_attr(not(unix), allow(dead_code))]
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

#[cfg(unix)]
mod unix {
    use super::*;
    use crate::error::{Code, Error};
    use std::cell::Cell;
    use std::fs;
    use std::os::unix::fs::FileExt;
    use std::path::{Path, PathBuf};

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
        let (Some((dest, _)), Some(layout)) = (encoded.files.get(k), layouts.get(k)) else {
            return Ok(Filled::Unavailable);
        };
        let Some(span) = run_span(layout, marker, runs) else {
            return Ok(Filled::Unavailable);
        };
        let (tmp, file) = super::super::atomic::create_temp(dest)?;
        let outcome = fill_file(dest, &file, layout, span, marker, fill);
        drop(file);
        let (warnings, took) = match outcome {
            Ok(done) => done,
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

    /// Write one file: the pieces before `lo` and from `hi` on in order, the pieces in
    /// `[lo, hi)` at their offsets, the runs among them by `fill` ([`FileRuns`]).
    fn fill_file(
        dest: &Path,
        file: &fs::File,
        layout: &[(usize, PieceRef<'_>)],
        (lo, hi): (usize, usize),
        marker: &Samples,
        fill: &mut Fill<'_>,
    ) -> Result<(Vec<Warning>, Duration)> {
        let io = |e: std::io::Error| Error::io(dest, &e);
        let mut w: &fs::File = file;
        write_pieces(&mut w, layout.iter().filter(|(off, _)| *off < lo)).map_err(io)?;
        let mut runs = FileRuns {
            file,
            dest,
            at: Vec::new(),
        };
        for (off, p) in layout.iter().filter(|(off, _)| (lo..hi).contains(off)) {
            if is_run(p, marker) {
                runs.at.push((*off as u64, piece_len(p) / 4));
                continue;
            }
            let (mut at, mut result) = (*off as u64, Ok(()));
            p.each_slice(&mut |b| {
                result = file.write_all_at(b, at);
                at += b.len() as u64;
                result.is_ok()
            });
            result.map_err(io)?;
        }
        let t = std::time::Instant::now();
        let warnings = fill(&runs)?;
        let took = t.elapsed();
        w.seek(SeekFrom::Start(hi as u64)).map_err(io)?;
        write_pieces(&mut w, layout.iter().filter(|(off, _)| *off >= hi)).map_err(io)?;
        Ok((warnings, took))
    }

    thread_local! {
        /// A worker's buffer for the run it samples, kept for its next run.
        static SCRATCH: Cell<Vec<f32>> = const { Cell::new(Vec::new()) };
    }

    /// The runs of an output file, as a [`Runs`] destination: each is sampled into the
    /// worker's buffer, then written at its offset.
    struct FileRuns<'f> {
        file: &'f fs::File,
        dest: &'f Path,
        /// Per run, its offset in the file (bytes) and its length (floats).
        at: Vec<(u64, usize)>,
    }

    impl Runs for FileRuns<'_> {
        fn count(&self) -> usize {
            self.at.len()
        }

        fn fill(
            &self,
            j: usize,
            bake: &mut dyn FnMut(&mut [f32]) -> Result<Vec<Warning>>,
        ) -> Result<Vec<Warning>> {
            let &(off, len) = self
                .at
                .get(j)
                .ok_or_else(|| Error::new(Code::Internal, "animations", "internal: no such run"))?;
            // Taken out while the bake runs: a worker that picks up another run inside it
            // (rayon's work stealing) starts a buffer of its own.
            let mut buf = SCRATCH.with(Cell::take);
            buf.clear();
            buf.resize(len, 0.0);
            let baked = bake(&mut buf).and_then(|warnings| {
                let bytes: &[u8] = bytemuck::cast_slice(&buf);
                self.file
                    .write_all_at(bytes, off)
                    .map_err(|e| Error::io(self.dest, &e))?;
                Ok(warnings)
            });
            SCRATCH.with(|s| s.set(buf));
            baked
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
}
