//! Values off the curve: the candidate values of each dense sample the shortest path may
//! keep.
//!
//! A chord between two samples on a bending curve strays to one side, most in its middle.
//! Moving both of its ends towards that side by up to the bound halves the stray in the
//! middle while the ends stay within the bound, so spans may be longer. Each sample gets,
//! besides its own value (level 0), values moved by `±`[`SHIFT`] of the bound along the
//! direction the curve bends there (its second difference on the grid; for a rotation the
//! change of its angular step, moved by a rotation about that axis). The path chooses, per
//! kept sample, the level that makes the fewest spans; every span is still checked against
//! the curve, so a moved value is kept only where the whole span is within the bound.
//! Candidates are stored as the writer stores them (f32, normalized int16 steps when
//! quantized, pointer values clamped to their property's range).

use crate::spline::quat::{self, Quat};
use crate::track::Track;

use super::quantized;
use super::rotation::unit_of;

/// The candidate values per sample: level 0 the sample, then moved by these fractions of the
/// bound. One move each way: the search tests every pair of levels on a span, so its cost
/// grows with the square of their number, and the moves by half the bound it once had as
/// well found fewer samples, not more, within the same budget of proofs (benches/README.md).
pub(super) const SHIFT: [f64; 3] = [0.0, 0.95, -0.95];

/// Every sample's candidates: `n * SHIFT.len() * w` floats, sample-major then level.
pub(super) struct Candidates {
    values: Vec<f32>,
    w: usize,
}

impl Candidates {
    /// The candidates of `dense` (`n * w` floats, as stored) for a vector track whose
    /// bound is `tol` (relative to the value's length when `relative`).
    pub(super) fn vector(
        track: &Track,
        dense: &[f32],
        w: usize,
        tol: f64,
        relative: bool,
        quantize: bool,
    ) -> Self {
        let n = dense.len() / w.max(1);
        let at = |k: usize, c: usize| f64::from(dense.get(k * w + c).copied().unwrap_or(0.0));
        let mut values = Vec::with_capacity(dense.len() * SHIFT.len());
        let mut dir = vec![0.0; w];
        for k in 0..n {
            let m = k.clamp(1, n.saturating_sub(2).max(1));
            for (c, d) in dir.iter_mut().enumerate() {
                *d = if n >= 3 {
                    at(m - 1, c) - 2.0 * at(m, c) + at(m + 1, c)
                } else {
                    0.0
                };
            }
            let len = dir.iter().map(|x| x * x).sum::<f64>().sqrt();
            let scale = if relative {
                (0..w).map(|c| at(k, c) * at(k, c)).sum::<f64>().sqrt()
            } else {
                1.0
            };
            for f in SHIFT {
                for (c, d) in dir.iter().enumerate() {
                    let moved = if len > 0.0 && f != 0.0 {
                        at(k, c) + f * tol * scale * d / len
                    } else {
                        at(k, c)
                    };
                    let v = moved as f32;
                    values.push(if quantize { quantized(v) } else { v });
                }
            }
        }
        if let Some(range) = track.value_range() {
            range.clamp_samples(&mut values, w);
        }
        Candidates { values, w }
    }

    /// The candidates of `dense` (`n * 4` floats, unit quaternions as stored) for a
    /// rotation whose bound is `tol` radians.
    pub(super) fn rotation(dense: &[f32], tol: f64, quantize: bool) -> Self {
        let n = dense.len() / 4;
        let q = |k: usize| -> Quat { unit_of(dense.get(4 * k..4 * k + 4).unwrap_or_default()) };
        let step = |a: &Quat, b: &Quat| -> [f64; 3] {
            let b = if quat::dot(a, b) < 0.0 {
                b.map(|x| -x)
            } else {
                *b
            };
            quat::log(&quat::mul(&b, &quat::conj(a)))
        };
        let mut values = Vec::with_capacity(dense.len() * SHIFT.len());
        for k in 0..n {
            let qk = q(k);
            let dir = if n >= 3 {
                let m = k.clamp(1, n - 2);
                let (r1, r2) = (step(&q(m - 1), &q(m)), step(&q(m), &q(m + 1)));
                [r2[0] - r1[0], r2[1] - r1[1], r2[2] - r1[2]]
            } else {
                [0.0; 3]
            };
            let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
            for f in SHIFT {
                let moved = if len > 0.0 && f != 0.0 {
                    // A rotation by f·tol about the bend's axis (exp of half that angle).
                    let h = f * tol / 2.0 / len;
                    let r = quat::exp(&[dir[0] * h, dir[1] * h, dir[2] * h]);
                    quat::normalized(&quat::mul(&r, &qk)).unwrap_or(qk)
                } else {
                    qk
                };
                let moved = if quat::dot(&moved, &qk) < 0.0 {
                    moved.map(|x| -x)
                } else {
                    moved
                };
                for x in moved {
                    let v = x as f32;
                    values.push(if quantize { quantized(v) } else { v });
                }
            }
        }
        // Level 0 is the stored sample itself, bit for bit.
        for k in 0..n {
            for c in 0..4 {
                if let (Some(d), Some(v)) = (
                    dense.get(4 * k + c),
                    values.get_mut((k * SHIFT.len()) * 4 + c),
                ) {
                    *v = *d;
                }
            }
        }
        Candidates { values, w: 4 }
    }

    /// Every candidate, sample by sample and level by level within a sample (the one of
    /// sample `k` at level `a` from `(k * levels + a) * w`).
    pub(super) fn all(&self) -> &[f32] {
        &self.values
    }

    /// The candidate of sample `k` at level `a`.
    pub(super) fn get(&self, k: usize, a: usize) -> &[f32] {
        let at = (k * SHIFT.len() + a) * self.w;
        self.values.get(at..at + self.w).unwrap_or_default()
    }
}
