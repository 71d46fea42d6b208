//! A span proven interval by interval: first by a cheap sufficient test, the error split
//! through the dense polyline, then exactly on the intervals that test leaves.
//!
//! Let `q` be the smooth curve, `s` the value an engine plays on a span (the line or the
//! slerp between its kept values) and `p` the dense polyline: on grid interval `k`, the line
//! (for a rotation the shortest great-circle arc, at constant speed) between the stored
//! samples `k` and `k + 1`. By the triangle inequality, at every time of interval `k`,
//! `|q - s| <= |q - p| + |p - s|`, so the span is within the bound where, for every grid
//! interval it covers, `g_k + h_k` is, with
//! - `g_k` a bound of `|q - p|` on the interval: the track's own, computed once per interval
//!   ([`VectorGaps::new`], [`RotationGaps::new`]), not per span;
//! - `h_k` a bound of `|p - s|` on the interval, from the values at its two grid times only.
//!
//! For vectors `p - s` is linear on the interval, so its length is largest at an end:
//! `h_k = max(|p - s|(t_k), |p - s|(t_{k+1}))`, exact. `g_k` is the exact chord error of
//! the interval's own chord ([`VectorBound::error`]). For scale the error is relative to the
//! curve's length `|q|`: `|q - p| <= g_k |q|` (that is what `g_k` bounds, relative), so `|q|
//! >= |p| - g_k |q|`, `|q| >= m_k / (1 + g_k)` with `m_k` the smallest `|p|` on the interval
//! (exact for a line), and the relative error is at most `g_k + h_k (1 + g_k) / m_k` (the
//! length below [`MIN_SCALE`] treated as it, as everywhere).
//!
//! For rotations (unit quaternions in R⁴, the chord bound `c = 2 sin(tol / 4)`, see
//! `second_order`): on the interval both `p` and `s` are great-circle arcs at constant
//! speeds `σ_p` and `σ_s`, so `f = ±p - s` (one sign on the interval) has
//! `|f''| <= σ_p² + σ_s²`, and the module `second_order`'s piece bound gives `h_k =`
//! [`piece_bound`]`(|f(t_k)|, |f(t_{k+1})|, Δ² (σ_p² + σ_s²) / 2)`. `g_k` is the same piece
//! bound on the curve against `p` ([`RotationBound::sub_times`], [`pieces_bound`]), the interval split at key
//! times and into pieces short enough that their bend takes a small share of `c`. Chord `c`
//! means rotation angle `tol`, so a span whose every interval has `g_k + h_k <= c` is within
//! the bound (a sign per interval suffices: the rotation angle does not see the sign).
//!
//! No curve is evaluated per span: a test costs one line or slerp value per grid sample it
//! covers. It is a sufficient test only (the bound `g_k` takes some of the room that the
//! exact proof would leave to the span), so an interval it does not accept goes, alone, to
//! an exact test: for vectors the closed-form error of the played line on that interval
//! (`vector`); for rotations first the same piece bound of the curve against the played
//! slerp itself on the interval's fixed subdivision, whose curve values are stored once
//! per track with `g_k`'s (so only the slerp is evaluated), then, on a piece of the
//! subdivision where that is not enough, the adaptive second-order proof of that piece alone
//! (`second_order::prove`, its ends known). A subdivision point farther than the bound from
//! the slerp (with either sign) fails the span at once.
//! The played line or slerp restricted to an interval is the line or slerp between its
//! own values at the interval's ends, so intervals proven one by one prove the span.

use crate::spline::quat::{self, Arc, Quat};

use super::rotation::{aligned, RotationBound};
use super::second_order::{arc, piece_bound, pieces_bound};
use super::vector::{VectorBound, MIN_SCALE};
use super::{scratch, STACK_WIDTH};

/// What decides an interval the cheap test leaves: `(k, s(t_k), s(t_{k+1}))`, the played
/// values at its ends.
type Fallback<'a, V> = dyn FnMut(usize, &V, &V) -> bool + 'a;

/// The bound's share the sum must stay under, for the rounding of the sum itself.
const ROUNDING: f64 = 1.0 - 1e-12;

/// The per-interval bounds of a vector track against its dense polyline.
pub(super) struct VectorGaps {
    /// Per grid interval, `g_k` (relative for scale).
    gap: Vec<f64>,
    /// Per grid interval, the factor of `h_k` (1, or `(1 + g_k) / m_k` for scale).
    factor: Vec<f64>,
    tol: f64,
}

impl VectorGaps {
    /// The bounds of the track of `b` (bound `tol`, relative when `relative`) against the
    /// polyline through `dense` (`n * w` stored values, as f64) at times `t(k)`.
    pub(super) fn new(
        b: &VectorBound,
        t: &dyn Fn(usize) -> f64,
        dense: &[f64],
        w: usize,
        tol: f64,
        relative: bool,
    ) -> Self {
        let n = dense.len() / w.max(1);
        let at = |k: usize| dense.get(k * w..(k + 1) * w).unwrap_or_default();
        let mut gap = Vec::with_capacity(n);
        let mut factor = Vec::with_capacity(n);
        for k in 0..n.saturating_sub(1) {
            let (a, z) = (at(k), at(k + 1));
            let g = b.error(t(k), a, t(k + 1), z);
            gap.push(g);
            factor.push(if relative {
                // The smallest |p| on the line from a to z.
                let (mut ad, mut dd) = (0.0, 0.0);
                for c in 0..w {
                    let d = z[c] - a[c];
                    ad += a[c] * d;
                    dd += d * d;
                }
                let lambda = if dd > 0.0 {
                    (-ad / dd).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let m = (0..w)
                    .map(|c| (a[c] + lambda * (z[c] - a[c])).powi(2))
                    .sum::<f64>()
                    .sqrt();
                // Rounding of m: a relative 1e-12 is far above it.
                1.0 / (m * (1.0 - 1e-12) / (1.0 + g)).max(MIN_SCALE)
            } else {
                1.0
            });
        }
        VectorGaps { gap, factor, tol }
    }

    /// Whether the line from `(t(i), va)` to `(t(j), vb)` is within the bound at every time
    /// of its span: per grid interval, by the test of the module doc where it holds, else
    /// by the exact error of that interval alone ([`VectorBound::error`] of the line
    /// between its own values at the interval's ends: the played line restricted), with
    /// room for the rounding of those values (`dense` as for [`VectorGaps::new`]).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn proves(
        &self,
        b: &VectorBound,
        t: &dyn Fn(usize) -> f64,
        dense: &[f64],
        i: usize,
        va: &[f64],
        j: usize,
        vb: &[f64],
    ) -> bool {
        let bound = self.tol * ROUNDING;
        self.walk(t, dense, i, va, j, vb, &mut |k, sl, sr| {
            b.error(t(k), sl, t(k + 1), sr) <= bound
        })
    }

    /// The test of the module doc interval by interval; where an interval fails it,
    /// `fallback(k, s(t_k), s(t_{k+1}))` decides (false: the span fails at once).
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        t: &dyn Fn(usize) -> f64,
        dense: &[f64],
        i: usize,
        va: &[f64],
        j: usize,
        vb: &[f64],
        fallback: &mut Fallback<'_, [f64]>,
    ) -> bool {
        let w = va.len();
        let (ta, tb) = (t(i), t(j));
        let span = tb - ta;
        if j <= i || vb.len() != w || span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        // The played line at grid sample k, and its distance from the polyline there.
        let played = |k: usize, out: &mut [f64]| -> f64 {
            let p = dense.get(k * w..(k + 1) * w).unwrap_or_default();
            if p.len() != w {
                return f64::INFINITY;
            }
            let u = (t(k) - ta) / span;
            let mut d = 0.0;
            for c in 0..w {
                let s = if k == i {
                    va[c]
                } else if k == j {
                    vb[c]
                } else {
                    va[c] + (vb[c] - va[c]) * u
                };
                out[c] = s;
                d += (p[c] - s) * (p[c] - s);
            }
            d.sqrt()
        };
        let bound = self.tol * ROUNDING;
        // The played values at an interval's two ends.
        let (mut stack, mut heap) = ([0.0; 2 * STACK_WIDTH], Vec::new());
        let (mut sl, mut sr) = scratch(&mut stack, &mut heap, 2 * w).split_at_mut(w);
        let mut left = played(i, sl);
        for k in i..j {
            let right = played(k + 1, sr);
            let (Some(&g), Some(&f)) = (self.gap.get(k), self.factor.get(k)) else {
                return false;
            };
            if g + f * left.max(right) > bound && !fallback(k, sl, sr) {
                return false;
            }
            left = right;
            std::mem::swap(&mut sl, &mut sr);
        }
        true
    }
}

/// The per-interval bounds of a rotation track against its dense polyline of arcs, and the
/// curve on a fixed subdivision of each interval.
pub(super) struct RotationGaps {
    /// The curve on the subdivision: time, value, and the acceleration bound of the piece
    /// that ends there; interval `k`'s points are `sub[start[k]..=start[k + 1]]`.
    sub: Vec<(f64, Quat, f64)>,
    start: Vec<usize>,
    /// Per grid interval, `g_k` (a chord in R⁴).
    gap: Vec<f64>,
    /// Per grid interval, `σ_p²` (sphere radians per second, squared).
    sigma_sq: Vec<f64>,
    /// Per grid interval, its far end: sample `k + 1` aligned with sample `k`.
    next: Vec<Quat>,
    /// The chord bound `c`.
    c: f64,
    /// Whether every segment of the curve has an acceleration bound.
    bounded: bool,
    /// Buffers of [`RotationGaps::proves`], kept between calls: the intervals left to the
    /// exact test, and one interval's points with the played slerp there.
    exact: Vec<(usize, Quat)>,
    points: Vec<(f64, Quat, f64, Quat, f64)>,
}

/// The slerp a rotation span plays: its arc, its constant speed `σ_s` (sphere radians per
/// second) and its far end aligned with its start.
struct Played {
    arc: Arc,
    sigma: f64,
    end: Quat,
}

/// `|±p - s|` in R⁴.
fn dist(sign: f64, p: &Quat, s: &Quat) -> f64 {
    let mut d = 0.0;
    for k in 0..4 {
        d += (sign * p[k] - s[k]).powi(2);
    }
    d.sqrt()
}

/// `1` or `-1`, whichever sign of `p` is nearer `s`.
fn sign_to(p: &Quat, s: &Quat) -> f64 {
    if quat::dot(p, s) < 0.0 {
        -1.0
    } else {
        1.0
    }
}

impl RotationGaps {
    /// The bounds of `b`'s curve, whose values at the grid times `t(k)` are `on_grid`,
    /// against the arcs between the stored samples `units` (normalized), for the bound `tol`
    /// radians of rotation angle: the curve on each interval's subdivision
    /// ([`RotationBound::sub_times`], the curve there in one bulk pass), and from it `g_k`
    /// by [`pieces_bound`].
    pub(super) fn new(
        b: &RotationBound,
        t: &dyn Fn(usize) -> f64,
        on_grid: &[Quat],
        units: &[Quat],
        tol: f64,
    ) -> Self {
        let c = 2.0 * (tol / 4.0).sin() * (1.0 - 1e-9);
        let n = units.len().min(on_grid.len());
        let mut gaps = RotationGaps {
            sub: Vec::with_capacity(8 * n),
            start: Vec::with_capacity(n),
            gap: Vec::with_capacity(n),
            sigma_sq: Vec::with_capacity(n),
            next: Vec::with_capacity(n),
            c,
            bounded: n >= 1,
            exact: Vec::new(),
            points: Vec::new(),
        };
        // The subdivision's times first, then the curve at all of them in one bulk pass,
        // then each interval's bound from its points.
        let mut times: Vec<(f64, f64)> = Vec::with_capacity(8 * n);
        let mut ends: Vec<usize> = Vec::with_capacity(n);
        let mut sigmas: Vec<(f64, Quat, Quat)> = Vec::with_capacity(n);
        for k in 0..n.saturating_sub(1) {
            let (pa, pb) = (units[k], aligned(&units[k], &units[k + 1]));
            let (ta, tb) = (t(k), t(k + 1));
            let sigma = if tb > ta {
                arc(&pa, &pb) / (tb - ta)
            } else {
                0.0
            };
            if !b.sub_times(ta, tb, sigma, c, &mut times) {
                gaps.bounded = false;
                break;
            }
            ends.push(times.len() - 1);
            sigmas.push((sigma, pa, pb));
        }
        let inner: Vec<f64> = times.iter().map(|&(u, _)| u).collect();
        let values = b.at_each(&inner);
        if let Some(&q0) = on_grid.first() {
            gaps.sub.push((t(0), q0, 0.0));
            gaps.start.push(0);
        }
        let mut from = 0;
        for (k, (&end, &(sigma, pa, pb))) in ends.iter().zip(&sigmas).enumerate() {
            let (ta, tb) = (t(k), t(k + 1));
            let points = times.get(from..=end).unwrap_or_default();
            for (m, &(u, accel)) in points.iter().enumerate() {
                // The interval's end is the grid's own value.
                let q = if m + 1 == points.len() {
                    on_grid.get(k + 1).copied()
                } else {
                    values.get(from + m).copied()
                };
                gaps.sub.push((u, q.unwrap_or(quat::IDENTITY), accel));
            }
            from = end + 1;
            gaps.start.push(gaps.sub.len() - 1);
            let line = Arc::new(&pa, &pb);
            let sign = sign_to(&on_grid[k], &pa);
            let points = gaps.sub.get(gaps.start[k]..).unwrap_or_default();
            let g = pieces_bound(
                points
                    .iter()
                    .map(|(u, q, a)| (*u, dist(sign, q, &line.at((u - ta) / (tb - ta))), *a)),
                sigma * sigma,
            );
            // Room for the rounding of the evaluations (far below any bound in use).
            gaps.gap.push(g * (1.0 + 1e-9) + 1e-12);
            gaps.sigma_sq.push(sigma * sigma);
            gaps.next.push(pb);
        }
        gaps
    }

    /// Whether every segment of the curve has an acceleration bound: where not, the caller
    /// proves spans as a whole.
    pub(super) fn bounded(&self) -> bool {
        self.bounded
    }

    /// Whether the slerp from `(t(i), va)` to `(t(j), vb)` (unit quaternions) is within the
    /// bound at every time of its span, per grid interval: by the test of the module doc
    /// where it holds; else by the piece bound of the curve against the slerp itself on the
    /// pieces of the interval's subdivision (the curve's values there stored, so only the
    /// slerp is evaluated); else by the adaptive proof of that piece alone
    /// ([`RotationBound::within_piece`]). The intervals nearest the span's middle go first (where a chord strays most). The played
    /// slerp on an interval is the slerp between its own values at the interval's ends (an
    /// arc at constant speed, restricted), so proofs of the intervals together are a proof
    /// of the span; those values are computed to within rounding far below the room the
    /// proofs leave (`1e-9` of the chord bound).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn proves(
        &mut self,
        b: &RotationBound,
        t: &dyn Fn(usize) -> f64,
        units: &[Quat],
        i: usize,
        va: &Quat,
        j: usize,
        vb: &Quat,
    ) -> bool {
        let (ta, tb) = (t(i), t(j));
        if j <= i || (tb - ta).partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        // The played slerp, for the cheap test and the exact one.
        let vb = aligned(va, vb);
        let played = Played {
            arc: Arc::new(va, &vb),
            sigma: arc(va, &vb) / (tb - ta),
            end: vb,
        };
        let mut exact = std::mem::take(&mut self.exact);
        let mut at_points = std::mem::take(&mut self.points);
        exact.clear();
        let holds = self.walk(t, units, i, va, j, &played, &mut |k, sl, _| {
            exact.push((k, *sl));
            true
        }) && (exact.is_empty()
            || self.exact_holds(b, t, i, va, j, &played, &mut exact, &mut at_points));
        self.exact = exact;
        self.points = at_points;
        holds
    }

    /// The exact test of [`RotationGaps::proves`] on the intervals `exact` that the cheap
    /// test left, each with the played slerp's value at its start (`at_points` a buffer).
    #[allow(clippy::too_many_arguments)]
    fn exact_holds(
        &self,
        b: &RotationBound,
        t: &dyn Fn(usize) -> f64,
        i: usize,
        va: &Quat,
        j: usize,
        slerp: &Played,
        exact: &mut [(usize, Quat)],
        at_points: &mut Vec<(f64, Quat, f64, Quat, f64)>,
    ) -> bool {
        let (ta, tb) = (t(i), t(j));
        let (played, sigma_s) = (&slerp.arc, slerp.sigma);
        let mid = i + (j - i) / 2;
        exact.sort_by_key(|&(k, _)| k.abs_diff(mid));
        exact.iter().all(|(k, sl)| {
            let (Some(&from), Some(&to)) = (self.start.get(*k), self.start.get(*k + 1)) else {
                return false;
            };
            let points = self.sub.get(from..=to).unwrap_or_default();
            let sign = points.first().map_or(1.0, |(_, q, _)| sign_to(q, sl));
            // The played slerp and its distance from the curve at each point; a point
            // farther than the bound, with either sign, is a time the played slerp strays
            // too far: the span fails there.
            at_points.clear();
            for &(u, q, a) in points {
                let s = quat::normalized(&played.at(((u - ta) / (tb - ta)).clamp(0.0, 1.0)))
                    .unwrap_or(*va);
                let d = dist(sign, &q, &s);
                if d.min(dist(-sign, &q, &s)) > self.c {
                    return false;
                }
                at_points.push((u, q, a, s, d));
            }
            // Each piece by the piece bound, or where that is not enough by the adaptive
            // proof of that piece alone (inside one key segment, its ends known).
            at_points.windows(2).all(|w| {
                let ((u, qu, _, su, du), (v, qv, a, sv, dv)) = (w[0], w[1]);
                let bend = (v - u) * (v - u) * (a + sigma_s * sigma_s) / 2.0;
                piece_bound(du, dv, bend) * (1.0 + 1e-9) + 1e-12 <= self.c * ROUNDING
                    || b.within_piece((&qu, &qv), u, &su, v, &aligned(&su, &sv), a)
            })
        })
    }

    /// The test of the module doc interval by interval; where an interval fails it,
    /// `fallback(k, s(t_k), s(t_{k+1}))` decides (false: the span fails at once).
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &self,
        t: &dyn Fn(usize) -> f64,
        units: &[Quat],
        i: usize,
        va: &Quat,
        j: usize,
        slerp: &Played,
        fallback: &mut Fallback<'_, Quat>,
    ) -> bool {
        let (ta, tb) = (t(i), t(j));
        let span = tb - ta;
        if j <= i || span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let (played, sigma_s, vb) = (&slerp.arc, slerp.sigma, slerp.end);
        let ss = sigma_s * sigma_s;
        let mut s_left = *va;
        for k in i..j {
            let s_right = if k + 1 == j {
                vb
            } else {
                quat::normalized(&played.at((t(k + 1) - ta) / span)).unwrap_or(*va)
            };
            let (Some(p0), Some(p1), Some(&g), Some(&sp)) = (
                units.get(k),
                self.next.get(k),
                self.gap.get(k),
                self.sigma_sq.get(k),
            ) else {
                return false;
            };
            let sign = sign_to(p0, &s_left);
            let h = t(k + 1) - t(k);
            let bend = h * h * (sp + ss) / 2.0;
            let off = piece_bound(dist(sign, p0, &s_left), dist(sign, p1, &s_right), bend);
            if g + off > self.c * ROUNDING && !fallback(k, &s_left, &s_right) {
                return false;
            }
            s_left = s_right;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::SplineOptions;
    use crate::spline::curve;
    use crate::track::{Interpolation, TargetPath, Track};

    /// Key times at about 10 per second, jittered, over 4 s; the grid at 30 fps.
    fn key_times() -> Vec<f64> {
        (0..41)
            .map(|k| {
                k as f64 * 0.1
                    + if k % 40 == 0 {
                        0.0
                    } else {
                        0.03 * ((k * 7) % 3) as f64 - 0.03
                    }
            })
            .collect()
    }

    fn grid() -> Vec<f64> {
        (0..=120).map(|k| k as f64 / 30.0).collect()
    }

    #[test]
    fn a_rotation_span_proven_by_intervals_holds_at_dense_times() {
        let times = key_times();
        let values: Vec<f64> = times
            .iter()
            .enumerate()
            .flat_map(|(k, &t)| {
                let a = 0.9 * (3.0 * t).sin() + 0.05 * (k % 2) as f64;
                quat::exp(&[0.5 * a, 0.3 * (5.0 * t).cos(), 0.2 * a * a])
            })
            .collect();
        let track = Track::keyed(
            TargetPath::Rotation,
            Interpolation::Linear,
            4,
            times,
            values,
        );
        let opts = SplineOptions::default();
        let tol_deg = 0.5;
        let tol = f64::to_radians(tol_deg);
        let b = RotationBound::new(&track, &opts, tol_deg).unwrap();
        let g = grid();
        let t = |k: usize| g[k];
        let on_grid: Vec<Quat> = g.iter().map(|&x| b.at(x)).collect();
        // The samples as stored (f32), normalized.
        let units: Vec<Quat> = on_grid
            .iter()
            .map(|q| quat::normalized(&q.map(|x| f64::from(x as f32))).unwrap())
            .collect();
        let mut gaps = RotationGaps::new(&b, &t, &on_grid, &units, tol);
        assert!(gaps.bounded());
        let (mut yes, mut no) = (0, 0);
        for i in (0..g.len() - 1).step_by(3) {
            for len in 1..=16 {
                let j = i + len;
                if j >= g.len() {
                    break;
                }
                let (va, vb) = (units[i], aligned(&units[i], &units[j]));
                if !gaps.proves(&b, &t, &units, i, &va, j, &vb) {
                    no += 1;
                    continue;
                }
                yes += 1;
                // The played slerp against the curve at 50 times per grid interval.
                for m in 0..=50 * len {
                    let u = m as f64 / (50 * len) as f64;
                    let x = g[i] + u * (g[j] - g[i]);
                    let played = quat::normalized(&quat::slerp(&va, &vb, u)).unwrap();
                    let angle = 2.0 * quat::angle_between(&b.at(x), &played);
                    assert!(
                        angle <= tol * (1.0 + 1e-9),
                        "{i}..{j} at {x}: {angle} > {tol}"
                    );
                }
            }
        }
        // Both answers occur: long spans of this curve fail, short ones hold.
        assert!(yes > 40 && no > 40, "{yes} proven, {no} not");
    }

    #[test]
    fn a_vector_span_proven_by_intervals_holds_at_dense_times() {
        let times = key_times();
        let values: Vec<f64> = times
            .iter()
            .enumerate()
            .flat_map(|(k, &t)| {
                [
                    (2.0 * t).sin(),
                    0.5 * (3.0 * t).cos() + 0.01 * (k % 2) as f64,
                    t,
                ]
            })
            .collect();
        let track = Track::keyed(
            TargetPath::Translation,
            Interpolation::Linear,
            3,
            times,
            values,
        );
        let opts = SplineOptions::default();
        let tol = 0.002;
        let b = VectorBound::new(&track, &opts, tol, false).unwrap();
        let (c, _) = curve(&track, &opts).unwrap();
        let g = grid();
        let t = |k: usize| g[k];
        let at = |x: f64| {
            let mut out = [0.0; 3];
            c.sample_clamped(x, &mut out);
            out
        };
        let dense: Vec<f64> = g
            .iter()
            .flat_map(|&x| at(x).map(|v| f64::from(v as f32)))
            .collect();
        let gaps = VectorGaps::new(&b, &t, &dense, 3, tol, false);
        let (mut yes, mut no) = (0, 0);
        for i in (0..g.len() - 1).step_by(3) {
            for len in 1..=16 {
                let j = i + len;
                if j >= g.len() {
                    break;
                }
                let (va, vb) = (&dense[3 * i..3 * i + 3], &dense[3 * j..3 * j + 3]);
                if !gaps.proves(&b, &t, &dense, i, va, j, vb) {
                    no += 1;
                    continue;
                }
                yes += 1;
                for m in 0..=50 * len {
                    let u = m as f64 / (50 * len) as f64;
                    let q = at(g[i] + u * (g[j] - g[i]));
                    let d = (0..3)
                        .map(|k| (q[k] - (va[k] + u * (vb[k] - va[k]))).powi(2))
                        .sum::<f64>()
                        .sqrt();
                    assert!(d <= tol * (1.0 + 1e-9), "{i}..{j} at {u}: {d} > {tol}");
                }
            }
        }
        assert!(yes > 40 && no > 40, "{yes} proven, {no} not");
    }
}
