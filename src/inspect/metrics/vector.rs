//! The smoothed curve and the bake of a vector track, in closed form on its piecewise cubic
//! ([`Piecewise`]): exact overshoot and range, acceleration, C2 jumps and jerk, and the
//! exact chord error of the baked samples (the roots of each piece's error derivative).

use super::search::IntervalError;
use super::{bake_metrics, norm, norm_of, BakeMetrics, Kind, MetricOptions, SmoothMetrics};
use crate::inspect::cubic::{quadratic_roots_in, range_on, Piecewise};
use crate::spline::hermite::eval;

/// The smoothed curve's metrics of `pw`, whose keys span `kmin ..= kmax` per component.
pub(super) fn vector_smooth(
    pw: &Piecewise,
    kind: Kind,
    kmin: &[f64],
    kmax: &[f64],
) -> SmoothMetrics {
    let w = pw.width;
    let mut m = SmoothMetrics::default();
    let mut cmin = kmin.to_vec();
    let mut cmax = kmax.to_vec();
    // The acceleration at the start and end of a segment, the end of the one before.
    let (mut a0, mut a1, mut a1_prev) = (vec![0.0; w], vec![0.0; w], vec![0.0; w]);
    let mut d = vec![0.0; w];
    let mut have_prev = false;
    for i in 0..pw.segments() {
        let Some(seg) = pw.segment(i) else { continue };
        let dt = pw.dt(i);
        let inv2 = 1.0 / (dt * dt);
        let mut jerk2 = 0.0;
        a0.fill(0.0);
        a1.fill(0.0);
        for (c, co) in seg.iter().enumerate() {
            let (lo, hi) = range_on(co, 0.0, 1.0);
            if let (Some(x), Some(y)) = (cmin.get_mut(c), cmax.get_mut(c)) {
                *x = x.min(lo);
                *y = y.max(hi);
            }
            a0[c] = 2.0 * co[2] * inv2;
            a1[c] = (2.0 * co[2] + 6.0 * co[3]) * inv2;
            let j = 6.0 * co[3] * inv2 / dt;
            jerk2 += j * j;
        }
        m.jerk_integral += jerk2 * dt;
        // |p''| is convex along the segment (p'' is linear in s): its max is at an end.
        m.peak_acceleration = m.peak_acceleration.max(norm(&a0)).max(norm(&a1));
        if have_prev {
            for ((o, a), b) in d.iter_mut().zip(&a0).zip(&a1_prev) {
                *o = a - b;
            }
            m.max_c2_jump = m.max_c2_jump.max(norm(&d));
        }
        std::mem::swap(&mut a1, &mut a1_prev);
        have_prev = true;
    }
    let (mut over, mut share) = (0.0f64, None);
    for c in 0..w {
        let (k0, k1) = (kmin[c], kmax[c]);
        let o = (cmax[c] - k1).max(k0 - cmin[c]).max(0.0);
        if o > over || share.is_none() && o > 0.0 {
            over = o;
            let range = k1 - k0;
            share = (range > 0.0).then(|| o / range);
        }
    }
    m.overshoot = Some(over);
    m.overshoot_share = if over > 0.0 { share } else { Some(0.0) };
    match kind {
        Kind::Scale => {
            m.crosses_zero = (0..w)
                .any(|c| (kmin[c] > 0.0 && cmin[c] <= 0.0) || (kmax[c] < 0.0 && cmax[c] >= 0.0));
        }
        Kind::Weights => {
            let inside = (0..w).all(|c| kmin[c] >= 0.0 && kmax[c] <= 1.0);
            m.leaves_unit_interval =
                inside && (0..w).any(|c| cmin[c] < -1e-12 || cmax[c] > 1.0 + 1e-12);
        }
        _ => {}
    }
    m
}

/// The exact chord error of a vector curve's bake, and a bound that lets intervals be left
/// out: on a grid interval of length `h` the curve, clamped to its domain, strays from the
/// chord through its ends by at most `h² max|p''| / 8` (the chord's Peano kernel), plus
/// `h |J| / 4` for each jump `J` of the derivative inside (a key where the tangents break, a
/// domain end where the clamped curve stops), plus the f32 rounding of the two baked samples.
struct VectorError<'a> {
    pw: &'a Piecewise,
    kind: Kind,
    /// Per segment, the largest `|p''|` (units/s²; it is at an end: `p''` is linear); infinite
    /// for a segment of no length.
    acc: Vec<f64>,
    /// Per key, the jump of `p'` there (units/s): at the first and last key the whole
    /// derivative (the clamped curve stops); infinite next to a segment of no length.
    jump: Vec<f64>,
}

impl<'a> VectorError<'a> {
    fn new(pw: &'a Piecewise, kind: Kind) -> Self {
        let n_seg = pw.segments();
        let w = pw.width;
        let sized = |i: usize| {
            let dt = pw.dt(i);
            pw.segment(i)
                .filter(|seg| seg.len() == w && dt > 0.0)
                .map(|seg| (seg, dt))
        };
        let acc = (0..n_seg)
            .map(|i| match sized(i) {
                Some((seg, dt)) => {
                    let inv2 = 1.0 / (dt * dt);
                    let a0 = norm_of(seg.iter().map(|co| 2.0 * co[2] * inv2));
                    let a1 = norm_of(seg.iter().map(|co| (2.0 * co[2] + 6.0 * co[3]) * inv2));
                    a0.max(a1)
                }
                None => f64::INFINITY,
            })
            .collect();
        // p' of segment i at its start (s = 0) or end (s = 1), component c (units/s).
        let slope = |i: usize, end: bool, c: usize| -> f64 {
            match sized(i) {
                Some((seg, dt)) => match (seg.get(c), end) {
                    (Some(co), false) => co[1] / dt,
                    (Some(co), true) => (co[1] + 2.0 * co[2] + 3.0 * co[3]) / dt,
                    (None, _) => f64::INFINITY,
                },
                None => f64::INFINITY,
            }
        };
        let jump = (0..pw.times.len())
            .map(|k| {
                let v = match (k.checked_sub(1).filter(|&i| i < n_seg), k < n_seg) {
                    (Some(b), true) => {
                        norm_of((0..w).map(|c| slope(k, false, c) - slope(b, true, c)))
                    }
                    (Some(b), false) => norm_of((0..w).map(|c| slope(b, true, c))),
                    (None, true) => norm_of((0..w).map(|c| slope(k, false, c))),
                    (None, false) => 0.0,
                };
                if v.is_nan() {
                    f64::INFINITY
                } else {
                    v
                }
            })
            .collect();
        VectorError {
            pw,
            kind,
            acc,
            jump,
        }
    }

    /// The baked value (as stored, f32) at grid time `t`.
    #[cfg(test)]
    fn baked_at(&self, t: f64, out: &mut [f64]) {
        let pw = self.pw;
        let (Some(&d0), Some(&d1)) = (pw.times.first(), pw.times.last()) else {
            return;
        };
        self.baked_in(pw.locate(t.clamp(d0, d1)), t, out);
    }

    /// The baked value at grid time `t`, which (clamped to the domain) is in segment `i`.
    fn baked_in(&self, i: usize, t: f64, out: &mut [f64]) {
        let pw = self.pw;
        let (Some(&d0), Some(&d1)) = (pw.times.first(), pw.times.last()) else {
            return;
        };
        let tc = t.clamp(d0, d1);
        let s = if pw.dt(i) > 0.0 {
            (tc - pw.times[i]) / pw.dt(i)
        } else {
            0.0
        };
        if let Some(seg) = pw.segment(i) {
            for (o, co) in out.iter_mut().zip(seg) {
                *o = eval(co, s) as f32 as f64;
            }
        }
    }

    /// An upper bound of the error on the interval `[ta, tb]` of the grid whose baked
    /// samples at its ends are `prev`, `cur` (see the type's doc).
    fn bound(&self, ta: f64, tb: f64, at: &Keys, prev: &[f64], cur: &[f64]) -> f64 {
        let pw = self.pw;
        let (Some(&d0), Some(&d1)) = (pw.times.first(), pw.times.last()) else {
            return 0.0;
        };
        let (lo, hi) = (ta.max(d0), tb.min(d1));
        if hi <= lo {
            return 0.0;
        }
        let h = tb - ta;
        let mut i = at.segment(pw);
        let mut a = 0.0f64;
        while let (Some(&acc), Some(&start)) = (self.acc.get(i), pw.times.get(i)) {
            if start >= hi {
                break;
            }
            a = a.max(acc);
            i += 1;
        }
        // Keys strictly inside the interval.
        let kinks: f64 = self
            .jump
            .get(at.le_ta..at.lt_tb)
            .unwrap_or_default()
            .iter()
            .sum();
        let rounding = 1.2e-7 * norm(prev).max(norm(cur));
        let e = h * h * a / 8.0 + h * kinks / 4.0 + rounding;
        match self.kind {
            Kind::Scale => {
                // |p| >= (distance from 0 to the chord) - e. The chord's direction `d` is
                // recomputed per use instead of stored: no allocation per interval.
                let d = || cur.iter().zip(prev).map(|(x, y)| x - y);
                let dd: f64 = d().map(|x| x * x).sum();
                let u = if dd > 0.0 {
                    (-prev.iter().zip(d()).map(|(p, q)| p * q).sum::<f64>() / dd).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let low = norm_of(prev.iter().zip(d()).map(|(p, q)| p + u * q)) - e;
                if low > 1e-6 {
                    e / low
                } else {
                    e / 1e-6
                }
            }
            _ => e,
        }
    }
}

/// Where a grid interval `[ta, tb]` is among the keys: `partition_point`s of the key times,
/// walked forward as the intervals advance instead of searched for each.
#[derive(Debug, Clone, Copy, Default)]
struct Keys {
    /// Keys `<= ta`.
    le_ta: usize,
    /// Keys `< tb`.
    lt_tb: usize,
    /// Keys `<= tb`.
    le_tb: usize,
}

impl Keys {
    /// The keys of `[ta, tb]`, found by binary search: what [`Keys::walk`] from the first
    /// key gives (the key times are strictly increasing), without walking every key
    /// before `ta`, so a run that starts late in a long track costs no more than one that
    /// starts early.
    fn at(times: &[f64], ta: f64, tb: f64) -> Self {
        Keys {
            le_ta: times.partition_point(|&x| x <= ta),
            lt_tb: times.partition_point(|&x| x < tb),
            le_tb: times.partition_point(|&x| x <= tb),
        }
    }

    /// The keys of `[ta, tb]`, walked forward from `self` (an earlier interval's).
    fn walk(mut self, times: &[f64], ta: f64, tb: f64) -> Self {
        self.le_ta = advance(times, self.le_ta, |x| x <= ta);
        self.lt_tb = advance(times, self.lt_tb, |x| x < tb);
        self.le_tb = advance(times, self.le_tb, |x| x <= tb);
        self
    }

    /// [`Piecewise::locate`] of `max(ta, first key)`: the segment where the interval's part
    /// inside the domain starts.
    fn segment(&self, pw: &Piecewise) -> usize {
        self.le_ta
            .saturating_sub(1)
            .min(pw.segments().saturating_sub(1))
    }

    /// [`Piecewise::locate`] of `tb` clamped to the domain: the segment of its baked sample.
    fn segment_of_tb(&self, pw: &Piecewise) -> usize {
        self.le_tb
            .saturating_sub(1)
            .min(pw.segments().saturating_sub(1))
    }
}

/// The first index from `k` on whose time is not `below` (a `partition_point` from a start
/// known to be at or before it).
#[inline]
fn advance(times: &[f64], mut k: usize, below: impl Fn(f64) -> bool) -> usize {
    while times.get(k).is_some_and(|&x| below(x)) {
        k += 1;
    }
    k
}

impl IntervalError for VectorError<'_> {
    fn run(&self, times: &[f64], worst: (f64, f64), skip: f64) -> Option<(f64, f64)> {
        let pw = self.pw;
        let kind = self.kind;
        let w = pw.width;
        let (d0, d1) = (*pw.times.first()?, *pw.times.last()?);
        let mut prev = vec![0.0; w];
        let mut cur = vec![0.0; w];
        // Candidate extremes of one piece: its ends and up to two roots per component.
        let mut cands: Vec<f64> = Vec::with_capacity(2 + 2 * w);
        let mut e = vec![0.0; w];
        let mut p = vec![0.0; w];
        let (mut worst, mut at) = worst;
        let first = *times.first()?;
        let mut keys = Keys::at(&pw.times, first, first);
        for j in 0..times.len() {
            let tb = times[j];
            let ta = if j > 0 { times[j - 1] } else { tb };
            keys = keys.walk(&pw.times, ta, tb);
            self.baked_in(keys.segment_of_tb(pw), tb, &mut cur);
            if j > 0 {
                // An interval whose bound is below what it must beat cannot change the
                // answer (the margin covers the rounding of the exact form).
                let beat = worst.max(skip);
                if beat > 0.0 && self.bound(ta, tb, &keys, &prev, &cur) < beat * (1.0 - 1e-6) {
                    std::mem::swap(&mut prev, &mut cur);
                    continue;
                }
                // Pieces of [ta, tb] inside the domain, split at keys.
                let lo = ta.max(d0);
                let hi = tb.min(d1);
                if hi > lo {
                    let mut i = keys.segment(pw);
                    let mut a = lo;
                    while a < hi {
                        let t_end = pw.times.get(i + 1).copied().unwrap_or(hi).min(hi);
                        let dt = pw.dt(i);
                        let Some(seg) = pw.segment(i) else { break };
                        if dt > 0.0 {
                            let (s0, s1) = ((a - pw.times[i]) / dt, (t_end - pw.times[i]) / dt);
                            // Chord L(t) = prev + (cur - prev) (t - ta) / (tb - ta) = α + β s.
                            cands.clear();
                            cands.extend_from_slice(&[s0, s1]);
                            for (c, co) in seg.iter().enumerate() {
                                let slope = (cur[c] - prev[c]) / (tb - ta);
                                let beta = slope * dt;
                                let (r, k) = quadratic_roots_in(
                                    co[1] - beta,
                                    2.0 * co[2],
                                    3.0 * co[3],
                                    s0,
                                    s1,
                                );
                                cands.extend_from_slice(&r[..k]);
                            }
                            for &s in &cands {
                                let t = pw.times[i] + s * dt;
                                let u = (t - ta) / (tb - ta);
                                for c in 0..w {
                                    p[c] = eval(&seg[c], s);
                                    e[c] = p[c] - (prev[c] + (cur[c] - prev[c]) * u);
                                }
                                let err = match kind {
                                    Kind::Scale => norm(&e) / norm(&p).max(1e-6),
                                    _ => norm(&e),
                                };
                                if err > worst {
                                    worst = err;
                                    at = t;
                                }
                            }
                        }
                        a = t_end;
                        i += 1;
                        if i >= pw.segments() {
                            break;
                        }
                    }
                }
            }
            std::mem::swap(&mut prev, &mut cur);
        }
        Some((worst, at))
    }
}

/// The bake's metrics of `pw` on the animation's grid at `opts.fps`, and the lowest fps
/// within `opts.tolerance`.
pub(super) fn vector_bake(
    pw: &Piecewise,
    kind: Kind,
    anim: (f64, f64),
    opts: &MetricOptions,
) -> Option<BakeMetrics> {
    bake_metrics(opts, &VectorError::new(pw, kind), anim)
}

#[cfg(test)]
mod tests {
    use super::super::search::measure_at;
    use super::*;
    use crate::grid::grid;
    use crate::options::{LinearMode, SplineOptions};
    use crate::track::{Interpolation, TargetPath, Track};

    fn track(path: TargetPath, interp: Interpolation, times: &[f64], values: Vec<f64>) -> Track {
        let per_key = if interp == Interpolation::CubicSpline {
            9
        } else {
            3
        };
        assert_eq!(values.len(), times.len() * per_key);
        Track::keyed(path, interp, 3, times.to_vec(), values)
    }

    /// Curves with every shape the bound must cover: smooth Catmull-Rom (and held in a range),
    /// CUBICSPLINE with broken tangents, straight pieces with kinks (`--linear keep`), a scale
    /// near zero; the grid running past both ends of the keys (the clamped curve stops there).
    fn cases() -> Vec<(Piecewise, Kind)> {
        let times = [0.3, 0.5, 0.55, 1.1, 1.7, 1.75, 2.6];
        let wave = |k: usize, c: usize| ((k * 7 + c * 3) as f64 * 0.9).sin() * (1.0 + c as f64);
        let linear: Vec<f64> = (0..times.len())
            .flat_map(|k| (0..3).map(move |c| wave(k, c)))
            .collect();
        let cubic: Vec<f64> = (0..times.len())
            .flat_map(|k| {
                (0..9).map(move |j| match j / 3 {
                    0 => wave(k + 3, j % 3) * 4.0,
                    1 => wave(k, j % 3),
                    _ => wave(k + 5, j % 3) * -3.0,
                })
            })
            .collect();
        let scale: Vec<f64> = linear.iter().map(|v| v * 0.05 + 0.02).collect();
        let smooth = SplineOptions::default();
        let keep = SplineOptions {
            linear: LinearMode::Keep,
            ..SplineOptions::default()
        };
        let lin = |p| track(p, Interpolation::Linear, &times, linear.clone());
        // The smooth curve held in a range it leaves often, as a ranged pointer is written:
        // kinks where it meets a bound, flat between.
        let held = crate::inspect::written::clamped(
            Piecewise::of_track(&lin(TargetPath::Translation), &smooth).unwrap(),
            -0.6,
            0.8,
        );
        assert!(held.range_kink.is_some_and(|k| k > 0.0));
        vec![
            (held.curve, Kind::Translation),
            (
                Piecewise::of_track(&lin(TargetPath::Translation), &smooth).unwrap(),
                Kind::Translation,
            ),
            (
                Piecewise::of_track(&lin(TargetPath::Translation), &keep).unwrap(),
                Kind::Translation,
            ),
            (
                Piecewise::of_track(
                    &track(
                        TargetPath::Translation,
                        Interpolation::CubicSpline,
                        &times,
                        cubic,
                    ),
                    &smooth,
                )
                .unwrap(),
                Kind::Translation,
            ),
            (
                Piecewise::of_track(
                    &track(TargetPath::Scale, Interpolation::Linear, &times, scale),
                    &smooth,
                )
                .unwrap(),
                Kind::Scale,
            ),
        ]
    }

    #[test]
    fn the_bound_is_never_below_the_exact_error() {
        for (pw, kind) in cases() {
            let e = VectorError::new(&pw, kind);
            for fps in [1.0, 3.0, 7.0, 24.0, 30.0, 61.0, 240.0] {
                let g = grid(0.0, 3.0, fps).unwrap();
                let mut prev = vec![0.0; 3];
                let mut cur = vec![0.0; 3];
                for p in g.eval.windows(2) {
                    e.baked_at(p[0], &mut prev);
                    e.baked_at(p[1], &mut cur);
                    // skip 0 and a start of 0: every interval measured.
                    let exact = e.run(p, (0.0, f64::NAN), 0.0).unwrap().0;
                    let keys = Keys::default().walk(&pw.times, p[0], p[1]);
                    let bound = e.bound(p[0], p[1], &keys, &prev, &cur);
                    assert!(
                        exact <= bound,
                        "{kind:?} at {fps} fps on {p:?}: {exact} > bound {bound}"
                    );
                }
            }
        }
    }

    /// A run's start found by binary search is the walk from the first key, for times
    /// before, on, between and after the keys.
    #[test]
    fn the_keys_of_an_interval_by_search_are_the_walks() {
        for (pw, _) in cases() {
            let mut probes: Vec<f64> = vec![-1.0, 0.0, 2.6, 3.0, 9.0];
            for w in pw.times.windows(2) {
                probes.extend([w[0], 0.5 * (w[0] + w[1]), w[1] - 1e-12]);
            }
            probes.sort_by(f64::total_cmp);
            for (k, &ta) in probes.iter().enumerate() {
                for &tb in &probes[k..] {
                    let (a, b) = (
                        Keys::at(&pw.times, ta, tb),
                        Keys::default().walk(&pw.times, ta, tb),
                    );
                    assert_eq!(
                        (a.le_ta, a.lt_tb, a.le_tb),
                        (b.le_ta, b.lt_tb, b.le_tb),
                        "{ta} {tb}"
                    );
                }
            }
        }
    }

    #[test]
    fn leaving_out_bounded_intervals_keeps_the_answer() {
        for (pw, kind) in cases() {
            let e = VectorError::new(&pw, kind);
            for fps in [2.0, 30.0, 97.0] {
                // Every interval alone, folded in order: the single pass without the bound.
                let g = grid(0.0, 3.0, fps).unwrap();
                let (mut worst, mut at) = (0.0, 0.0);
                for p in g.eval.windows(2) {
                    let (w, t) = e.run(p, (0.0, f64::NAN), 0.0).unwrap();
                    if w > worst {
                        (worst, at) = (w, t);
                    }
                }
                let m = measure_at(&e, (0.0, 3.0), fps).unwrap();
                assert_eq!((m.max_error, m.at_time), (worst, at), "{kind:?} {fps}");
            }
        }
    }
}
