//! The exact chord bound of a vector track: how far a straight line between two kept
//! samples strays from the smooth curve, in continuous time.
//!
//! The curve is the piecewise cubic `inspect` measures ([`Piecewise`], the same curve the
//! bake samples); before its first key and after its last it holds the end value. On each
//! piece of `[ta, tb]` (split at the keys) the error of one component, curve minus line, is
//! a cubic in the piece's parameter, so its largest magnitude is at an end of the piece or
//! at a root of its derivative, a quadratic ([`quadratic_roots`]): exact, not sampled.
//! The distance of all components together is bounded by the square root of the sum of each
//! component's largest square, which is never below the true largest distance (and equal to
//! it for one component); where that bound exceeds the tolerance but the exact distance at
//! the components' peaks does not, the piece is halved and each half bounded again (a few
//! times), so components that peak at different times do not cost samples. Scale is relative: that distance over a lower bound of the
//! curve's length on the piece (each component's smallest magnitude there, from its range).

use crate::inspect::cubic::{
    quadratic_roots, range_on, range_with, roots_inside, Piecewise, Roots,
};
use crate::options::SplineOptions;
use crate::spline::hermite::eval;
use crate::track::Track;

use super::{scratch, STACK_WIDTH};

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
    /// For scale, per key segment and component (`segment * width + component`), the real
    /// roots of the curve's derivative ([`quadratic_roots`]): the curve's range on a piece,
    /// for its length, is asked for again by every span over the segment.
    curve_roots: Vec<Roots>,
}

/// The length below which a scale is treated as this length, as `inspect` does.
pub(super) const MIN_SCALE: f64 = 1e-6;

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
        let curve_roots = if relative {
            pw.coeffs
                .iter()
                .map(|c| quadratic_roots(c[1], 2.0 * c[2], 3.0 * c[3]))
                .collect()
        } else {
            Vec::new()
        };
        Some(VectorBound {
            pw,
            first,
            last,
            relative,
            tol,
            curve_roots,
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

    /// A necessary condition for [`VectorBound::within`], cheap: the line from `(ta, va)`
    /// to `(tb, vb)` within the bound at the dense samples `(times[k], values[k])` strictly
    /// between its ends, each with its room squared ([`VectorBound::rooms`]).
    pub(super) fn screen<'a>(
        &self,
        ta: f64,
        va: &[f64],
        tb: f64,
        vb: &[f64],
        inside: impl Iterator<Item = (f64, &'a [f32], f64)>,
    ) -> bool {
        let w = self.pw.width;
        let span = tb - ta;
        if span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            || va.len() != w
            || vb.len() != w
        {
            return false;
        }
        for (t, v, room_sq) in inside {
            let u = (t - ta) / span;
            let mut d = 0.0;
            for (c, &x) in v.iter().enumerate().take(w) {
                let e = f64::from(x) - (va[c] + (vb[c] - va[c]) * u);
                d += e * e;
            }
            if d > room_sq {
                return false;
            }
        }
        true
    }

    /// Per dense sample (`dense`, `w` stored values each, as f32 or normalized int16 steps
    /// when `quantized`), the square of the distance [`VectorBound::screen`] allows a line
    /// from it: the bound, with room for the sample's rounding. A stored value is within
    /// half an f32 ulp per component of the curve at its time (or half a step, `1 /
    /// 65534`), so where a line is within the bound of the curve at every time it is within
    /// this of every sample. Per sample, not per span: the search screens each sample many
    /// times.
    pub(super) fn rooms(&self, dense: &[f32], w: usize, quantized: bool) -> Vec<f64> {
        let step = if quantized { 1.0 / 65534.0 } else { 0.0 };
        dense
            .chunks_exact(w.max(1))
            .map(|v| {
                let (mut len, mut big) = (0.0, 0.0f64);
                for &x in v {
                    let x = f64::from(x);
                    len += x * x;
                    big = big.max(x.abs());
                }
                // Each component within `big · 2⁻²⁴ + step` of the curve; the room a few
                // times that, all components together.
                let slack =
                    4.0 * (w as f64).sqrt() * (big * f64::from(f32::EPSILON) + step) + 1e-12;
                let room = if self.relative {
                    self.tol * (len.sqrt().max(MIN_SCALE) + slack) + slack
                } else {
                    self.tol + slack
                };
                room * room
            })
            .collect()
    }

    /// The largest error (an upper bound for several components) of the line from
    /// `(ta, va)` to `(tb, vb)` against the curve on `[ta, tb]`.
    pub(super) fn error(&self, ta: f64, va: &[f64], tb: f64, vb: &[f64]) -> f64 {
        let w = self.pw.width;
        if tb.partial_cmp(&ta) != Some(std::cmp::Ordering::Greater)
            || va.len() != w
            || vb.len() != w
        {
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
            for (c, h) in held.iter().enumerate().take(w) {
                let m = (h - line(c, lo)).abs().max((h - line(c, hi)).abs());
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
                    // Per component, the error curve minus line as a cubic in the piece's
                    // parameter, and the roots of its derivative (solved once: the halving
                    // below keeps the ones inside each half).
                    let (mut stack, mut heap) = ([Component::default(); STACK_WIDTH], Vec::new());
                    let errs = scratch(&mut stack, &mut heap, seg.len());
                    for (c, (co, e)) in seg.iter().zip(errs.iter_mut()).enumerate() {
                        let slope = (vb[c] - va[c]) / span;
                        let alpha = va[c] + slope * (t_i - ta);
                        let beta = slope * dt;
                        let cubic = [co[0] - alpha, co[1] - beta, co[2], co[3]];
                        *e = Component {
                            cubic,
                            roots: quadratic_roots(cubic[1], 2.0 * cubic[2], 3.0 * cubic[3]),
                        };
                    }
                    let roots = self
                        .curve_roots
                        .get(i * seg.len()..(i + 1) * seg.len())
                        .unwrap_or_default();
                    let rel = self.relative.then_some((seg, roots));
                    worst = worst.max(self.refined(errs, rel, s0, s1, REFINE_DEPTH));
                }
                a = end;
                i += 1;
            }
        }
        worst
    }
    /// The error of one piece on `[s0, s1]` of its parameter, `errs` per component (curve
    /// minus line, cubics), relative to the curve `rel`'s length for scale: an upper bound
    /// where it is within the bound. The bound of several components (the root of the sum
    /// of each one's largest square) is loose where they peak at different times; where it
    /// exceeds the bound but the exact distance at the components' peaks does not, the
    /// interval is halved and each half bounded again, up to `depth` times; where the
    /// halving runs out the loose bound stands (so a span may fail that would hold, never
    /// the other way).
    fn refined(
        &self,
        errs: &[Component],
        rel: Option<(&[[f64; 4]], &[Roots])>,
        s0: f64,
        s1: f64,
        depth: u32,
    ) -> f64 {
        let mut sq = 0.0;
        // The times where a component peaks: the exact distance there is a lower bound.
        let mut peaks = [s0; 2 + MAX_PEAK_COMPONENTS];
        peaks[1] = s1;
        let mut np = 2;
        for Component { cubic: e, roots } in errs {
            let (mut m, mut at) = (eval(e, s0).abs(), s0);
            if eval(e, s1).abs() > m {
                (m, at) = (eval(e, s1).abs(), s1);
            }
            let (roots, k) = roots_inside(&roots.0, roots.1, s0, s1);
            for r in roots.iter().take(k) {
                if eval(e, *r).abs() > m {
                    (m, at) = (eval(e, *r).abs(), *r);
                }
            }
            sq += m * m;
            if np < peaks.len() {
                peaks[np] = at;
                np += 1;
            }
        }
        let len = |lo: f64, hi: f64| -> f64 {
            let Some((curve, roots)) = rel else {
                return 1.0;
            };
            let mut len_sq = 0.0;
            for (c, co) in curve.iter().enumerate() {
                let (mn, mx) = match roots.get(c) {
                    Some(r) => range_with(co, r, lo, hi),
                    None => range_on(co, lo, hi),
                };
                let small = if mn <= 0.0 && mx >= 0.0 {
                    0.0
                } else {
                    mn.abs().min(mx.abs())
                };
                len_sq += small * small;
            }
            len_sq.sqrt().max(MIN_SCALE)
        };
        let upper = sq.sqrt() / len(s0, s1);
        if upper <= self.tol || depth == 0 || errs.len() < 2 && rel.is_none() {
            return upper;
        }
        // The exact distance at the peaks, over the largest length there (for scale).
        let lower = peaks.iter().take(np).fold(0.0f64, |acc, &s| {
            let d: f64 = errs
                .iter()
                .map(|e| eval(&e.cubic, s).powi(2))
                .sum::<f64>()
                .sqrt();
            let l = rel.map_or(1.0, |(curve, _)| {
                curve
                    .iter()
                    .map(|co| eval(co, s).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    .max(MIN_SCALE)
            });
            acc.max(d / l)
        });
        if lower > self.tol {
            return lower;
        }
        let mid = 0.5 * (s0 + s1);
        let a = self.refined(errs, rel, s0, mid, depth - 1);
        if a > self.tol {
            return a;
        }
        a.max(self.refined(errs, rel, mid, s1, depth - 1))
    }
}

/// One component of a piece's error (curve minus line): its cubic in the piece's
/// parameter and the real roots of its derivative ([`quadratic_roots`]).
#[derive(Debug, Clone, Copy, Default)]
struct Component {
    cubic: [f64; 4],
    roots: Roots,
}

/// How many times [`VectorBound`] halves a piece where its bound of several components is
/// loose.
const REFINE_DEPTH: u32 = 6;

/// The components whose peaks give the lower bound (the first ones; more only cost time).
const MAX_PEAK_COMPONENTS: usize = 16;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{Interpolation, TargetPath};

    fn track(times: &[f64], values: &[f64], width: usize, path: TargetPath) -> Track {
        Track::keyed(
            path,
            Interpolation::Linear,
            width,
            times.to_vec(),
            values.to_vec(),
        )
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

    #[test]
    fn components_that_peak_at_different_times_are_not_summed() {
        // A straight curve; the chord's start is 0.01 off in x, its end 0.01 off in y.
        // The errors peak at the two ends, so the distance is 0.01 at most, not 0.0141.
        let t = track(
            &[0.0, 1.0],
            &[0.0, 0.0, 1.0, 1.0],
            2,
            TargetPath::Translation,
        );
        let b = VectorBound::new(&t, &SplineOptions::default(), 0.012, false).unwrap();
        let e = b.error(0.0, &[0.01, 0.0], 1.0, &[1.0, 1.01]);
        assert!((0.01 - 1e-12..=0.012).contains(&e), "{e}");
        assert!(b.within(0.0, &[0.01, 0.0], 1.0, &[1.0, 1.01]));
        // Off by 0.013 at one end: over the bound, found as such.
        assert!(!b.within(0.0, &[0.013, 0.0], 1.0, &[1.0, 1.01]));
    }
}
