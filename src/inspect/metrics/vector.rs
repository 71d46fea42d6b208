//! The smoothed curve and the bake of a vector track, in closed form on its piecewise cubic
//! ([`Piecewise`]): exact overshoot and range, acceleration, C2 jumps and jerk, and the
//! exact chord error of the baked samples (the roots of each piece's error derivative).

use super::{bake_metrics, norm, BakeMetrics, Kind, MetricOptions, SmoothMetrics};
use crate::grid::grid;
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
    let mut acc_end_prev: Option<Vec<f64>> = None;
    for i in 0..pw.segments() {
        let Some(seg) = pw.segment(i) else { continue };
        let dt = pw.dt(i);
        let inv2 = 1.0 / (dt * dt);
        let mut jerk2 = 0.0;
        let mut a0 = vec![0.0; w];
        let mut a1 = vec![0.0; w];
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
        if let Some(prev) = &acc_end_prev {
            let d: Vec<f64> = a0.iter().zip(prev).map(|(a, b)| a - b).collect();
            m.max_c2_jump = m.max_c2_jump.max(norm(&d));
        }
        acc_end_prev = Some(a1);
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

/// The bake error of `pw` on the animation's grid at `fps` (value, time).
fn vector_bake_error(
    pw: &Piecewise,
    kind: Kind,
    anim: (f64, f64),
    fps: f64,
) -> Option<(f64, f64, usize)> {
    let g = grid(anim.0, anim.1, fps).ok()?;
    let w = pw.width;
    let (d0, d1) = (*pw.times.first()?, *pw.times.last()?);
    // Baked values, as stored (f32), at every grid time.
    let value_at = |t: f64, out: &mut [f64]| {
        let tc = t.clamp(d0, d1);
        let i = pw.locate(tc);
        let s = if pw.dt(i) > 0.0 {
            (tc - pw.times[i]) / pw.dt(i)
        } else {
            0.0
        };
        if let Some(seg) = pw.segment(i) {
            for (o, co) in out.iter_mut().zip(seg) {
                *o = eval(co, s);
            }
        }
    };
    let mut prev = vec![0.0; w];
    let mut cur = vec![0.0; w];
    // Candidate extremes of one piece: its ends and up to two roots per component.
    let mut cands: Vec<f64> = Vec::with_capacity(2 + 2 * w);
    let mut e = vec![0.0; w];
    let mut p = vec![0.0; w];
    let (mut worst, mut at) = (0.0f64, anim.0);
    for j in 0..g.eval.len() {
        let tb = g.eval[j];
        value_at(tb, &mut cur);
        for x in cur.iter_mut() {
            *x = *x as f32 as f64;
        }
        if j > 0 {
            let ta = g.eval[j - 1];
            // Pieces of [ta, tb] inside the domain, split at keys.
            let lo = ta.max(d0);
            let hi = tb.min(d1);
            if hi > lo {
                let mut i = pw.locate(lo);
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
                            let (r, k) =
                                quadratic_roots_in(co[1] - beta, 2.0 * co[2], 3.0 * co[3], s0, s1);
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
    Some((worst, at, g.eval.len()))
}

/// The bake's metrics of `pw` on the animation's grid at `opts.fps`, and the lowest fps
/// within `opts.tolerance`.
pub(super) fn vector_bake(
    pw: &Piecewise,
    kind: Kind,
    anim: (f64, f64),
    opts: &MetricOptions,
) -> Option<BakeMetrics> {
    bake_metrics(opts, |fps| vector_bake_error(pw, kind, anim, fps))
}
