//! `--reduce`: a baked track as few LINEAR samples as keep what an engine plays within a
//! bound of the smooth curve at every time of the clip, not only at the samples dropped.
//!
//! The candidates are the track's dense samples on its animation's grid (the values the
//! bake wrote, as stored in f32), each also with values moved off the curve by up to the
//! bound where that lets a span reach further (`candidates`); the kept ones are the
//! fewest that a chain of spans can join with every span within the bound (`path`: a
//! shortest path, better than a greedy walk). The first and the last sample are always kept, so a reduced track starts at its
//! clip's start and ends at its end. A track whose whole clip fits one value (within the
//! bound, for example a hold with noise below it) becomes a constant: one value, written as
//! one key, or two at the clip's ends where the animation has no other track that spans it
//! (so the clip keeps its length).
//!
//! What "within" means is per kind, in `inspect --tolerance`'s units ([`Tolerance`]):
//! - vector tracks (translation, scale relative, weights, pointer floats): the exact
//!   chord error in continuous time, from the closed forms `inspect` has (`vector`);
//! - rotations, in degrees: a check that walks each span in pieces no peak can hide in,
//!   bounded by a proven limit of how fast the curve bends (`second_order`) or turns
//!   (`rotation`).
//!
//! Spans are searched with a cheap necessary condition (the chord at the dense samples
//! only, with room for their rounding) and proven with the bound, grid interval by grid
//! interval: a cheap sufficient test through the dense polyline first, the exact bound on
//! the intervals it leaves (`triangle`).
//!
//! Where even two adjacent grid samples stray further than the bound (the grid is too
//! coarse for the curve), that span is kept as it is and counted ([`Reduced::unmet`]); the
//! bake warns (`REDUCE_BOUND_UNMET`), and a higher `--fps` is the cure.
//!
//! Data flows one way: this module reads tracks, curves (`spline`) and `inspect`'s closed
//! forms; the bake calls it per track; the writer sees only the kept samples.

mod candidates;
mod memo;
mod path;
mod rotation;
mod second_order;
mod triangle;
mod vector;

use crate::error::{Code, Error, Result};
use crate::grid::grid;
use crate::inspect::metrics::Kind;
use crate::inspect::PerKind;
use crate::options::{SplineOptions, Tolerance};
use crate::spline::quat::{self, Quat};
use crate::spline::{grid_width, sample_grid_into};
use crate::track::Track;
use candidates::{Candidates, SHIFT};
use memo::Memo;
use rotation::{quat_of, unit_of, RotationBound};
use triangle::{RotationGaps, VectorGaps};
use vector::VectorBound;

/// One reduced track: its kept sample times and values.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    /// The kept times (a subset of the grid's, the first and last included), ascending;
    /// for a constant track the grid's first and last time.
    pub times: Vec<f32>,
    /// `times.len() * width` values, sample-major.
    pub values: Vec<f32>,
    /// Whether the track is one value over its whole clip (`values` repeats it).
    pub constant: bool,
    /// Spans of adjacent grid samples that exceed the bound (kept as they are).
    pub unmet: usize,
    /// Whether `values` are normalized int16 steps (`k / 32767`, see [`quantized`]).
    pub quantized: bool,
}

/// The widest rotation bound that means anything, in degrees: every rotation is within
/// 180° of every other.
const MAX_ROTATION_DEG: f64 = 180.0;

/// The steps of a normalized int16: `k / 32767`.
const STEPS: f64 = 32767.0;

/// The most samples a track's grid may have for `--reduce`. The search keeps several
/// candidate values and bounds per sample (about 600 bytes a sample for a rotation, against
/// the 16 its samples take), so a longer track is refused before it can exhaust memory:
/// 2²² samples is 38 hours at 30 fps, 70 minutes at 1000 fps.
pub const MAX_REDUCE_SAMPLES: usize = 1 << 22;

/// `TOO_MANY_SAMPLES` at `place` where a grid of `n` samples (at `fps`, where known) is
/// longer than [`MAX_REDUCE_SAMPLES`].
pub fn check_grid_len(n: usize, fps: Option<f64>, place: &str) -> Result<()> {
    if n <= MAX_REDUCE_SAMPLES {
        return Ok(());
    }
    let at = fps.map(|f| format!(" at {f} fps")).unwrap_or_default();
    Err(Error::new(
        Code::TooManySamples,
        place,
        format!(
            "--reduce{at} would search {n} samples a track, over its limit of \
             {MAX_REDUCE_SAMPLES} (its working memory is about 600 bytes a sample); lower \
             --fps, or bake without --reduce"
        ),
    ))
}

/// `v` rounded to the nearest normalized int16 value `k / 32767` (as f32), for `v` in
/// [-1, 1]: the value an engine decodes from the stored `k`.
pub fn quantized(v: f32) -> f32 {
    ((f64::from(v) * STEPS).round().clamp(-STEPS, STEPS) / STEPS) as f32
}

/// Whether `--quantize` asks for `track`'s outputs as normalized int16: rotations, and
/// morph weights (node, mesh or pointer).
pub fn quantizes(track: &Track, q: &crate::options::Quantize) -> bool {
    if track.is_rotation() {
        q.rotation
    } else {
        q.weights && Kind::of(track) == Kind::Weights
    }
}

/// `inspect --tolerance`'s defaults: 0.001 for translation, scale (relative), weights and
/// other values, 0.1° for rotation.
pub fn default_tolerance() -> Tolerance {
    tolerance_of(&PerKind::default_tolerance())
}

/// The bounds of a [`PerKind`] (as `inspect --tolerance` parses it); a kind not set takes
/// its default ([`default_tolerance`]).
pub fn tolerance_of(p: &PerKind) -> Tolerance {
    let d = PerKind::default_tolerance();
    let get = |k: Kind| p.get(k).or_else(|| d.get(k)).unwrap_or(1e-3);
    let mut t = Tolerance::all(get(Kind::Translation));
    t.rotation = get(Kind::Rotation);
    t.scale = get(Kind::Scale);
    t.weights = get(Kind::Weights);
    t.other = get(Kind::Other);
    t
}

/// The bound that holds for `track`, by its kind.
pub fn bound_for(track: &Track, tol: &Tolerance) -> f64 {
    match Kind::of(track) {
        Kind::Translation => tol.translation,
        Kind::Rotation => tol.rotation,
        Kind::Scale => tol.scale,
        Kind::Weights => tol.weights,
        Kind::Other => tol.other,
    }
}

/// The proofs per dense sample the shortest path's search forward may make for a vector
/// track (`path::shortest`): the exact chord error is cheap enough that the search keeps
/// only proven reaches nearly always.
const VECTOR_PROOFS: usize = 1000;

/// The same for a rotation, whose proof evaluates the curve many times per sample.
const ROTATION_PROOFS: usize = 4;

/// The bound of one track, by kind.
enum Bound {
    Vector(VectorBound),
    Rotation(RotationBound),
}

/// Reduce `track`, whose curve under `opts` was sampled at the grid `times` into `dense`
/// (`times.len() *` [`grid_width`] floats, as the bake stores them), to the fewest samples
/// within `tol`.
pub fn reduce_track(
    track: &Track,
    opts: &SplineOptions,
    tol: &Tolerance,
    times: &[f32],
    dense: &[f32],
    quantize: bool,
) -> Result<Reduced> {
    // No two rotations are more than 180° apart: a wider bound admits every rotation, and
    // the chord and cosine forms of the bound are only monotonic up to it.
    let tol = &Tolerance {
        rotation: tol.rotation.min(MAX_ROTATION_DEG),
        ..*tol
    };
    let w = grid_width(track);
    // Quantized outputs: the candidates are the stored steps themselves, so every check
    // below measures what an engine decodes (weights outside [-1, 1] stay float).
    let quantize = quantize && dense.iter().all(|v| (-1.0..=1.0).contains(v));
    let stepped: Vec<f32>;
    let dense = if quantize {
        stepped = dense.iter().map(|&v| quantized(v)).collect();
        &stepped[..]
    } else {
        dense
    };
    let n = times.len();
    check_grid_len(n, None, &track.place())?;
    if w == 0 || dense.len() != n.saturating_mul(w) {
        return Err(Error::new(
            Code::Internal,
            track.place(),
            "internal: the dense samples do not match the grid",
        ));
    }
    let bound = if track.is_rotation() {
        Bound::Rotation(RotationBound::new(track, opts, tol.rotation)?)
    } else {
        let relative = Kind::of(track) == Kind::Scale;
        match VectorBound::new(track, opts, bound_for(track, tol), relative) {
            Some(b) if b.width() == w => Bound::Vector(b),
            _ => {
                return Err(Error::new(
                    Code::Internal,
                    track.place(),
                    "internal: a baked track without a vector curve",
                ))
            }
        }
    };
    let t = |k: usize| times.get(k).map_or(0.0, |&x| f64::from(x));
    // The samples as unit quaternions, once per track (rotations only).
    let units: Vec<Quat> = if track.is_rotation() {
        (0..n)
            .map(|k| unit_of(dense.get(k * w..(k + 1) * w).unwrap_or_default()))
            .collect()
    } else {
        Vec::new()
    };
    let unit = |k: usize| -> Quat { units.get(k).copied().unwrap_or(quat::IDENTITY) };
    if n <= 2 {
        return Ok(Reduced {
            times: times.to_vec(),
            values: dense.to_vec(),
            constant: false,
            unmet: 0,
            quantized: quantize,
        });
    }
    let (t0, t1) = (t(0), t(n - 1));

    // A constant: one value over the whole clip.
    let constant: Option<Vec<f32>> = match &bound {
        Bound::Vector(b) => {
            let mid: Vec<f32> = (0..w)
                .map(|c| {
                    let (lo, hi) = dense
                        .iter()
                        .skip(c)
                        .step_by(w)
                        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
                            (lo.min(v), hi.max(v))
                        });
                    let m = ((f64::from(lo) + f64::from(hi)) / 2.0) as f32;
                    if quantize {
                        quantized(m)
                    } else {
                        m
                    }
                })
                .collect();
            let v: Vec<f64> = mid.iter().map(|&x| f64::from(x)).collect();
            b.within(t0, &v, t1, &v).then_some(mid)
        }
        Bound::Rotation(b) => {
            let first = unit(0);
            let mut sum = [0.0; 4];
            for k in 0..n {
                let q = unit(k);
                let s = if quat::dot(&first, &q) < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                for c in 0..4 {
                    sum[c] += s * q[c];
                }
            }
            let mean = quat::normalized(&sum).unwrap_or(first);
            let stored: Vec<f32> = mean
                .iter()
                .map(|&x| {
                    if quantize {
                        quantized(x as f32)
                    } else {
                        x as f32
                    }
                })
                .collect();
            let q = quat::normalized(&quat_of(
                &stored.iter().map(|&x| f64::from(x)).collect::<Vec<_>>(),
            ))
            .unwrap_or(first);
            b.within(t0, &q, t1, &q, n).then_some(stored)
        }
    };
    if let Some(v) = constant {
        let mut values = v.clone();
        values.extend_from_slice(&v);
        return Ok(Reduced {
            times: vec![times[0], times[n - 1]],
            values,
            constant: true,
            unmet: 0,
            quantized: quantize,
        });
    }

    let levels = SHIFT.len();
    let cands = match &bound {
        Bound::Vector(_) => {
            let relative = Kind::of(track) == Kind::Scale;
            Candidates::vector(track, dense, w, bound_for(track, tol), relative, quantize)
        }
        Bound::Rotation(_) => Candidates::rotation(dense, tol.rotation.to_radians(), quantize),
    };
    // Every candidate in f64 (and as a unit quaternion for rotations), once per track:
    // the search tests each many times.
    let wide: Vec<f64> = cands.all().iter().map(|&x| f64::from(x)).collect();
    let cand = |k: usize, a: usize| -> &[f64] {
        let at = (k * levels + a) * w;
        wide.get(at..at + w).unwrap_or_default()
    };
    let cand_units: Vec<Quat> = if track.is_rotation() {
        (0..n * levels)
            .map(|ka| {
                quat::normalized(&quat_of(cand(ka / levels, ka % levels))).unwrap_or(quat::IDENTITY)
            })
            .collect()
    } else {
        Vec::new()
    };
    let cand_unit = |k: usize, a: usize| -> Quat {
        cand_units
            .get(k * levels + a)
            .copied()
            .unwrap_or(quat::IDENTITY)
    };
    let (path, unmet) = match &bound {
        Bound::Vector(b) => {
            let rooms = b.rooms(dense, w, quantize);
            let mut screen = |i: usize, a: usize, j: usize, c: usize| {
                b.screen(
                    t(i),
                    cand(i, a),
                    t(j),
                    cand(j, c),
                    middle_first(i, j).map(|k| {
                        (
                            t(k),
                            dense.get(k * w..(k + 1) * w).unwrap_or_default(),
                            rooms.get(k).copied().unwrap_or(0.0),
                        )
                    }),
                )
            };
            // Interval by interval: the cheap test of `triangle`, the exact error where it
            // fails.
            let dense64: Vec<f64> = dense.iter().map(|&x| f64::from(x)).collect();
            let relative = Kind::of(track) == Kind::Scale;
            let gaps = VectorGaps::new(b, &t, &dense64, w, bound_for(track, tol), relative);
            // A span's proof, once: the read-back proves again spans the search proved.
            let mut proven = Memo::default();
            let mut prove = |i: usize, a: usize, j: usize, c: usize| {
                proven.get_or((i, a, j, c), || {
                    gaps.proves(b, &t, &dense64, i, cand(i, a), j, cand(j, c))
                })
            };
            path::shortest(n, levels, VECTOR_PROOFS, &mut screen, &mut prove)
        }
        Bound::Rotation(b) => {
            let mut screen = |i: usize, a: usize, j: usize, c: usize| {
                let (ta, tb) = (t(i), t(j));
                b.screen(
                    ta,
                    &cand_unit(i, a),
                    tb,
                    &cand_unit(j, c),
                    middle_first(i, j).map(|k| (t(k), unit(k))),
                )
            };
            // The curve at the grid's times, once: every proof starts and ends at two.
            let grid: Vec<f64> = (0..n).map(t).collect();
            let on_grid: Vec<Quat> = b.at_each(&grid);
            // A span's proof, once: the read-back proves again spans the search proved.
            let mut proven = Memo::default();
            // Interval by interval: the cheap test of `triangle`, the exact proof where it
            // fails (the whole span at once where the curve has no acceleration bound).
            let mut gaps = RotationGaps::new(b, &t, &on_grid, &units, tol.rotation.to_radians());
            let bounded = gaps.bounded();
            let mut prove = |i: usize, a: usize, j: usize, c: usize| {
                proven.get_or((i, a, j, c), || {
                    let (va, vb) = (cand_unit(i, a), cand_unit(j, c));
                    if bounded {
                        gaps.proves(b, &t, &units, i, &va, j, &vb)
                    } else {
                        b.within_known(
                            (on_grid.get(i), on_grid.get(j)),
                            t(i),
                            &va,
                            t(j),
                            &vb,
                            j - i,
                        )
                    }
                })
            };
            path::shortest(n, levels, ROTATION_PROOFS, &mut screen, &mut prove)
        }
    };
    let mut kept_times = Vec::with_capacity(path.len());
    let mut values = Vec::with_capacity(path.len() * w);
    for &(k, a) in &path {
        kept_times.push(times[k]);
        values.extend_from_slice(cands.get(k, a));
    }
    Ok(Reduced {
        times: kept_times,
        values,
        constant: false,
        unmet,
        quantized: quantize,
    })
}

/// The widest value whose per-span working values the search keeps on the stack
/// ([`scratch`]): every translation, scale and rotation.
const STACK_WIDTH: usize = 4;

/// `len` values of working space, on `stack` where they fit, else in `heap`: the search
/// needs a few per span test, millions of times a track, and a morph target's weights can
/// be any number.
fn scratch<'a, T: Copy + Default>(
    stack: &'a mut [T],
    heap: &'a mut Vec<T>,
    len: usize,
) -> &'a mut [T] {
    if len <= stack.len() {
        stack.get_mut(..len).unwrap_or_default()
    } else {
        heap.resize(len, T::default());
        heap
    }
}

/// The samples strictly between `i` and `j`, the middle one first (where a chord strays
/// most, so a screen that fails usually fails at once).
fn middle_first(i: usize, j: usize) -> impl Iterator<Item = usize> {
    let mid = i + (j - i) / 2;
    let first = (mid > i && mid < j).then_some(mid);
    first
        .into_iter()
        .chain((i + 1..j).filter(move |&k| Some(k) != first))
}

/// How many samples a `--reduce` bake at `fps` would keep of `track` (baked on the grid of
/// its animation's time range `range`), under `opts` and `tol`: what `inspect` shows
/// before a bake. A constant counts 1 (the bake writes it as one key where another track
/// spans the clip). The track must be one the bake bakes (not STEP).
pub fn kept_samples(
    track: &Track,
    opts: &SplineOptions,
    tol: &Tolerance,
    fps: f64,
    range: (f64, f64),
) -> Result<usize> {
    check_grid_len(
        crate::grid::grid_len(range.0, range.1, fps)?,
        Some(fps),
        &track.place(),
    )?;
    let g = grid(range.0, range.1, fps)?;
    let w = grid_width(track);
    let mut dense = vec![0f32; g.eval.len() * w];
    sample_grid_into(track, opts, &g.eval, &mut dense)?;
    let r = reduce_track(track, opts, tol, &g.times, &dense, false)?;
    Ok(if r.constant { 1 } else { r.times.len() })
}

/// [`kept_samples`] under `inspect`'s tolerances (a [`crate::inspect::KeptSamplesFn`]):
/// `None` where the track cannot be reduced (the bake reports why).
pub fn kept_for_inspect(
    track: &Track,
    opts: &SplineOptions,
    tol: &PerKind,
    fps: f64,
    range: (f64, f64),
) -> Option<usize> {
    kept_samples(track, opts, &tolerance_of(tol), fps, range).ok()
}

#[cfg(test)]
mod tests;
