//! The exact chord bound of a vector track: how far a straight line between two kept
//! samples strays from the smooth curve, in continuous time.
//!
//! The curve is the piecewise cubic `inspect` measures ([`Piecewise`], the same curve the
//! bake samples); before its first key and after its last it holds the end value. On each
//! piece of `[ta, tb]` (split at the keys) the error of one component, curve minus line, is
//! a cubic in the piece's parameter, so its largest magnitude is at an end of the piece or
//! at a root of its derivative, a quadratic ([`quadratic_roots_in`]): exact, not sampled.
//! The distance of all components together is bounded by the square root of the sum of each
//! component's largest square, which is never below the true largest distance (and equal to
//! it for one component). Scale is relative: that distance over a lower bound of the
//! curve's length on the piece (each component's smallest magnitude there, from its range).

use crate::inspect::cubic::{quadratic_roots_in, range_on, Piecewise};
use crate::options::SplineOptions;
use crate::spline::hermite::eval;
use crate::track::Track;

/// The bound of one vector track.
#[derive(Debug, Clone)]
pub(super) struct VectorBound {
    pw: Piecewise,
    /// The value before the first key and after the last.
    first: Vec<f64>,
    last: Vec<f64>,
    /// Whether the error is relative to the curve's length (scale).
    relative: bool,
    /// The bound, in the track's units (relative for scale).
    tol: f64,
}

/// The length below which a scale is treated as this length, as `inspect` does.
const MIN_SCALE: f64 = 1e-6;

impl VectorBound {
    /// The bound of `track`'s curve under `opts`; `None` for a track without a curve
    /// (STEP, or one that does not build: the bake reports those).
    pub(super) fn new(
        track: &Track,
        opts: &SplineOptions,
        tol: f64,
        relative: bool,
    ) -> Option<Self> {
        let pw = Piecewise::of_track(track, opts)?;
        let w = pw.width;
        let (first, last) = if pw.segments() == 0 {
            // One key: the value itself, all the time.
            let key = match track.interpolation {
                crate::track::Interpolation::CubicSpline => track.values.get(w..2 * w)?,
                _ => track.values.get(..w)?,
            };
            (key.to_vec(), key.to_vec())
        } else {
            let s0 = pw.segment(0)?;
            let sl = pw.segment(pw.segments() - 1)?;
            (
                s0.iter().map(|c| eval(c, 0.0)).collect(),
                sl.iter().map(|c| eval(c, 1.0)).collect(),
            )
        };
        Some(VectorBound {
            pw,
            first,
            last,
            relative,
            tol,
        })
    }

    /// Components per value.
    pub(super) fn width(&self) -> usize {
        self.pw.width
    }

    /// Whether the line from `(ta, va)` to `(tb, vb)` stays within the bound of the curve
    /// at every time of `[ta, tb]`.
    pub(super) fn within(&self, ta: f64, va: &[f64], tb: f64, vb: &[f64]) -> bool {
        self.error(ta, va, tb, vb) <= self.tol
    }

    /// The largest error (an upper bound for several components) of the line from
    /// `(ta, va)` to `(tb, vb)` against the curve on `[ta, tb]`.
    pub(super) fn error(&self, ta: f64, va: &[f64], tb: f64, vb: &[f64]) -> f64 {
        let w = self.pw.width;
        if !(tb > ta) || va.len() != w || vb.len() != w {
            return f64::INFINITY;
        }
        let span = tb - ta;
        let line = |c: usize, t: f64| va[c] + (vb[c] - va[c]) * ((t - ta) / span);
        let (d0, d1) = match (self.pw.times.first(), self.pw.times.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => return f64::INFINITY,
        };
        let mut worst = 0.0f64;
        // Held ends: the error is linear there, largest at an end of the part.
        let before = (ta < d0).then(|| (ta, tb.min(d0), &self.first));
        let after = (tb > d1).then(|| (ta.max(d1), tb, &self.last));
        for (lo, hi, held) in [before, after].into_iter().flatten() {
            let mut sq = 0.0;
            for c in 0..w {
                let m = (held[c] - line(c, lo))
                    .abs()
                    .max((held[c] - line(c, hi)).abs());
                sq += m * m;
            }
            let mut err = sq.sqrt();
            if self.relative {
                err /= norm(held).max(MIN_SCALE);
            }
            worst = worst.max(err);
        }
        // The keyed part, piece by piece.
        let (lo, hi) = (ta.max(d0), tb.min(d1));
        if hi > lo && self.pw.segments() > 0 {
            let mut i = self.pw.locate(lo);
            let mut a = lo;
            while a < hi && i < self.pw.segments() {
                let (Some(seg), Some(&t_i)) = (self.pw.segment(i), self.pw.times.get(i)) else {
                    break;
                };
                let dt = self.pw.dt(i);
                let end = self.pw.times.get(i + 1).copied().unwrap_or(hi).min(hi);
                if dt > 0.0 && end > a {
                    let (s0, s1) = ((a - t_i) / dt, (end - t_i) / dt);
                    let (mut sq, mut len_sq) = (0.0, 0.0);
                    for (c, co) in seg.iter().enumerate() {
                        let slope = (vb[c] - va[c]) / span;
                        let alpha = va[c] + slope * (t_i - ta);
                        let beta = slope * dt;
                        let e = [co[0] - alpha, co[1] - beta, co[2], co[3]];
                        let mut m = eval(&e, s0).abs().max(eval(&e, s1).abs());
                        let (roots, k) = quadratic_roots_in(e[1], 2.0 * e[2], 3.0 * e[3], s0, s1);
                        for r in roots.iter().take(k) {
                            m = m.max(eval(&e, *r).abs());
                        }
                        sq += m * m;
                        if self.relative {
                            let (mn, mx) = range_on(co, s0, s1);
                            let small = if mn <= 0.0 && mx >= 0.0 {
                                0.0
                            } else {
                                mn.abs().min(mx.abs())
                            };
                            len_sq += small * small;
                        }
                    }
                    let mut err = sq.sqrt();
                    if self.relative {
                        err /= len_sq.sqrt().max(MIN_SCALE);
                    }
                    worst = worst.max(err);
                }
                a = end;
                i += 1;
            }
        }
        worst
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{Interpolation, TargetPath};

    fn track(times: &[f64], values: &[f64], width: usize, path: TargetPath) -> Track {
        Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: Some(0),
            path,
            interpolation: Interpolation::Linear,
            times: times.to_vec(),
            width,
            values: values.to_vec(),
        }
    }

    #[test]
    fn the_chord_error_is_exact_for_one_component() {
        // Two keys: the curve is the straight line itself; a chord from 0 to 1 with the
        // end values moved by 0.01 and 0.03 strays by at most 0.03 (at the end).
        let t = track(&[0.0, 1.0], &[0.0, 2.0], 1, TargetPath::Weights);
        let b = VectorBound::new(&t, &SplineOptions::default(), 0.02, false).unwrap();
        let e = b.error(0.0, &[0.01], 1.0, &[2.03]);
        assert!((e - 0.03).abs() < 1e-12, "{e}");
        assert!(!b.within(0.0, &[0.01], 1.0, &[2.03]));
        assert!(b.within(0.0, &[0.01], 1.0, &[2.01]));
        // Past the last key the curve holds 2.0.
        let e = b.error(1.0, &[2.0], 3.0, &[2.5]);
        assert!((e - 0.5).abs() < 1e-12, "{e}");
    }

    #[test]
    fn an_interior_peak_between_samples_is_found() {
        // A hump: keys 0, 1, 0 at 0, 1, 2 s. A chord from 0 to 2 at value 0 misses the
        // peak of 1 at t = 1 although both its ends lie on the curve.
        let t = track(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], 1, TargetPath::Weights);
        let b = VectorBound::new(&t, &SplineOptions::default(), 0.5, false).unwrap();
        let e = b.error(0.0, &[0.0], 2.0, &[0.0]);
        assert!((e - 1.0).abs() < 1e-9, "{e}");
    }
}
