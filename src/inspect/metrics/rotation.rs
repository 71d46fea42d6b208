//! The smoothed curve and the bake of a rotation track, measured numerically: rotation
//! curves have no closed form for these quantities, so each key segment is sampled at a
//! few points and differentiated through their interpolating polynomial
//! ([`chebyshev`](crate::inspect::chebyshev)), and each grid interval is probed where a
//! chord strays most.

use super::search::IntervalError;
use super::{bake_metrics, norm, BakeMetrics, MetricOptions, SmoothMetrics};
use crate::inspect::chebyshev::{clenshaw, coarse, fine, tail, Lobatto, FINE, NODES, ORDERS};
use std::cell::RefCell;

use crate::kernels::{self, Lane, Trig};
use crate::spline::quat::{self, Quat};
use crate::spline::Curve;
use crate::track::Track;

/// [`quat::slerp`] between one pair of unit quaternions, what depends on the pair alone
/// (the cosine, the sine and the angle between them) computed once for all the probes of a
/// grid interval: the same operations, so the same bits.
#[derive(Debug, Clone, Copy)]
struct Slerp {
    p: Quat,
    q: Quat,
    d: f64,
    sin: f64,
    phi: f64,
}

impl Slerp {
    /// The slerp from `p` to `q` (no sign flip).
    fn new(p: Quat, q: Quat) -> Self {
        let d = quat::dot(&p, &q).clamp(-1.0, 1.0);
        let sin = ((1.0 - d) * (1.0 + d)).sqrt();
        Slerp {
            p,
            q,
            d,
            sin,
            phi: kernels::acos(d),
        }
    }

    /// `slerp(p, q, s)`, by `A`'s `sin_cos`.
    #[inline(always)]
    fn at_by<A: Trig>(&self, s: f64) -> Quat {
        let (ss, cs) = A::sin_cos(s * self.phi);
        let b = ss / self.sin;
        let [a, b] = kernels::select(self.sin < 1e-9, [1.0 - s, s], [cs - self.d * b, b]);
        let (p, q) = (&self.p, &self.q);
        [
            a * p[0] + b * q[0],
            a * p[1] + b * q[1],
            a * p[2] + b * q[2],
            a * p[3] + b * q[3],
        ]
    }
}

/// The smoothed curve's metrics of a rotation track (its curve `c`): each key segment
/// sampled at the [`NODES`] Chebyshev–Lobatto points of the [`coarse`] rule and
/// differentiated through their interpolating polynomial ([`Lobatto`]), the acceleration
/// and jerk evaluated at those nodes (the segment's ends among them); a segment the coarse
/// interpolant does not resolve (its last coefficients above [`RESOLVED`]: a fast spin) again
/// at the [`FINE`] nodes of the [`fine`] rule. Also returns each segment's coarse
/// interpolant, for the bake error's probes.
pub(super) fn rotation_smooth(c: &dyn Curve, track: &Track) -> (SmoothMetrics, Interpolants) {
    let (rule, fine_rule) = (coarse(), fine());
    let mut m = SmoothMetrics {
        overshoot: None,
        overshoot_share: None,
        ..Default::default()
    };
    let mut prev_end_acc: Option<[f64; 3]> = None;
    // The nodes of SEGMENTS segments at a time, sampled in one bulk call; buffers reused.
    const SEGMENTS: usize = 64;
    let n_seg = track.len().saturating_sub(1);
    let mut times: Vec<f64> = Vec::with_capacity(SEGMENTS * NODES);
    let mut dts: Vec<f64> = Vec::with_capacity(SEGMENTS);
    let mut raw: Vec<f64> = Vec::new();
    let mut q: Vec<Quat> = Vec::new();
    let mut seg: Vec<SegmentMeasure> = Vec::new();
    let mut refine: Vec<usize> = Vec::new();
    let mut fine_p = [[[0.0; FINE]; 4]; ORDERS + 1];
    let mut interp = Interpolants {
        coef: Vec::with_capacity(n_seg),
        resolved: Vec::with_capacity(n_seg),
    };
    for chunk in (0..n_seg).step_by(SEGMENTS) {
        times.clear();
        dts.clear();
        for i in chunk..(chunk + SEGMENTS).min(n_seg) {
            let (Some(&t0), Some(&t1)) = (track.times.get(i), track.times.get(i + 1)) else {
                break;
            };
            dts.push(t1 - t0);
            node_times(&rule.nodes, t0, t1, &mut times);
        }
        sample_units(c, &times, &mut raw, &mut q);
        seg.resize(dts.len(), SegmentMeasure::default());
        segment_measures(rule, &q, &dts, &mut seg, &mut interp);
        // The segments the coarse rule does not resolve, again with the fine one.
        refine.clear();
        let flags = interp.resolved.get(chunk..).unwrap_or_default();
        refine.extend(flags.iter().enumerate().filter(|f| !f.1).map(|f| f.0));
        if !refine.is_empty() {
            times.clear();
            for &r in &refine {
                if let (Some(&t0), Some(&t1)) =
                    (track.times.get(chunk + r), track.times.get(chunk + r + 1))
                {
                    node_times(&fine_rule.nodes, t0, t1, &mut times);
                }
            }
            sample_units(c, &times, &mut raw, &mut q);
            for (&r, nodes) in refine.iter().zip(q.chunks_exact(FINE)) {
                if let (Some(o), Some(&dt)) = (seg.get_mut(r), dts.get(r)) {
                    *o = segment_measure(fine_rule, nodes, dt, &mut fine_p).0;
                }
            }
        }
        // In segment order, as one pass adds them.
        for s in &seg {
            m.peak_acceleration = m.peak_acceleration.max(s.peak_deg);
            m.jerk_integral += s.jerk_integral;
            if let Some(prev) = prev_end_acc {
                let d = [
                    s.first_acc[0] - prev[0],
                    s.first_acc[1] - prev[1],
                    s.first_acc[2] - prev[2],
                ];
                m.max_c2_jump = m.max_c2_jump.max(norm(&d).to_degrees());
            }
            prev_end_acc = Some(s.last_acc);
        }
    }
    (m, interp)
}

/// The times of `nodes` (fractions) on the segment `[t0, t1]`, appended to `times`; the last
/// at the key itself, not at `t0 + (t1 - t0)` rounded past it.
fn node_times(nodes: &[f64], t0: f64, t1: f64, times: &mut Vec<f64>) {
    let dt = t1 - t0;
    let inner = nodes
        .get(..nodes.len().saturating_sub(1))
        .unwrap_or_default();
    times.extend(inner.iter().map(|&s| t0 + dt * s));
    times.push(t1);
}

/// The curve `c` at `times`, normalized into `q` (`raw`: scratch).
fn sample_units(c: &dyn Curve, times: &[f64], raw: &mut Vec<f64>, q: &mut Vec<Quat>) {
    // Resized, not cleared: every element is written.
    raw.resize(times.len() * 4, 0.0);
    c.sample_many(times, raw);
    q.resize(times.len(), quat::IDENTITY);
    unit_samples(raw, q);
}

/// The largest size of a coarse interpolant's last two Chebyshev coefficients (any
/// component) for it to stand for the curve; its error is then of their order. For the
/// smooth metrics: a segment beyond it is measured again with the fine rule. For the bake
/// error's probes: that error is some 10⁴ times below the f32 step of a unit quaternion's
/// largest components, so the probes' values rounded to f32 are the curve's but where the
/// curve lies that close to a rounding boundary; a segment beyond it has its probes sampled
/// on the curve.
const RESOLVED: f64 = 1e-12;

/// Each key segment's interpolant through its [`NODES`] samples ([`rotation_smooth`]), for
/// the probes of the bake error: where its coefficients show it resolves the curve, a
/// probe's value is the interpolant's (a few multiply-adds) instead of a new evaluation of
/// the curve (three levels of slerp).
pub(super) struct Interpolants {
    /// Per segment, the Chebyshev coefficients ([`clenshaw`]).
    coef: Vec<[[f64; 4]; NODES]>,
    /// Per segment, whether the last two coefficients are within [`RESOLVED`].
    resolved: Vec<bool>,
}

/// What one key segment contributes to [`SmoothMetrics`].
#[derive(Debug, Clone, Copy, Default)]
struct SegmentMeasure {
    /// The largest angular acceleration at the nodes (degrees/s²).
    peak_deg: f64,
    /// The angular acceleration at the segment's start (radians/s²).
    first_acc: [f64; 3],
    /// The angular acceleration at the segment's end (radians/s²).
    last_acc: [f64; 3],
    /// `∫ |jerk|² dt` over the segment (degrees²/s⁵).
    jerk_integral: f64,
}

kernels::wide_vectors! {
    /// Each sample of `raw` (four numbers) normalized into `q`, the identity where it has
    /// no usable length.
    fn unit_samples(raw: &[f64], q: &mut [Quat]) {
        for (v, o) in raw.chunks_exact(4).zip(q.iter_mut()) {
            let (u, usable) = quat::normalize(&[v[0], v[1], v[2], v[3]]);
            for c in 0..4 {
                o[c] = if usable { u[c] } else { quat::IDENTITY[c] };
            }
        }
    }
}

kernels::wide_vectors! {
    /// Per segment (`NODES` unit samples of `q` at the rule's nodes, `dts[r]` long): the
    /// derivatives of the interpolating polynomial `p(s)` at the nodes, and from
    /// them, for a unit quaternion curve, the angular velocity `ω = 2 q' q̄`, the
    /// acceleration `α = ω' = 2 vec(q'' q̄)` (`q' q̄'` is the scalar `|q'|²`) and the jerk
    /// `α' = 2 vec(q''' q̄ + q'' q̄')`, a time derivative of order `k` being `p⁽ᵏ⁾ / Δᵏ`.
    fn segment_measures(rule: &Lobatto<NODES>, q: &[Quat], dts: &[f64], out: &mut [SegmentMeasure], interp: &mut Interpolants) {
        // The derivatives at the nodes, every row overwritten per segment: zeroed once.
        let mut p = [[[0.0; NODES]; 4]; ORDERS + 1];
        for ((nodes, &dt), o) in q.chunks_exact(NODES).zip(dts).zip(out.iter_mut()) {
            let a;
            (*o, a) = segment_measure(rule, nodes, dt, &mut p);
            interp.coef.push(a);
            interp.resolved.push(tail(&a) <= RESOLVED);
        }
    }
}

/// [`segment_measures`] of one segment: its `NODES` unit samples `nodes`, `dt` long (`p`:
/// room for the derivatives at the nodes, every row written here); and its interpolant's
/// Chebyshev coefficients.
/// Component-major throughout (`p[k][c][m]`: derivative `k`, component `c`, node `m`), so
/// the products and the per-node arithmetic run over the nodes in vectors.
#[inline(always)]
fn segment_measure<const N: usize>(
    rule: &Lobatto<N>,
    nodes: &[Quat],
    dt: f64,
    p: &mut [[[f64; N]; 4]; ORDERS + 1],
) -> (SegmentMeasure, [[f64; 4]; N]) {
    // One hemisphere along the segment: the curve is continuous, its samples' signs are
    // not bound to be.
    let mut v = [[0.0; 4]; N];
    let mut prev = nodes.first().copied().unwrap_or(quat::IDENTITY);
    for (x, n) in v.iter_mut().zip(nodes) {
        *x = if quat::dot(&prev, n) < 0.0 {
            n.map(|c| -c)
        } else {
            *n
        };
        prev = *x;
    }
    // The values (`p[0]`), then the derivatives.
    for (c, row) in p[0].iter_mut().enumerate() {
        for (o, x) in row.iter_mut().zip(&v) {
            *o = x[c];
        }
    }
    for (pk, dk) in p[1..].iter_mut().zip(&rule.d) {
        for (c, row) in pk.iter_mut().enumerate() {
            let mut acc = [0.0; N];
            for (wj, x) in dk.iter().zip(&v) {
                let x = x[c];
                for m in 0..N {
                    acc[m] += wj[m] * x;
                }
            }
            *row = acc;
        }
    }
    // Per point: α = 2 vec(p'' p̄) / Δ², jerk = 2 vec(p''' p̄ + p'' p̄') / Δ³.
    let inv2 = 2.0 / (dt * dt);
    let inv3 = inv2 / dt;
    let [q0, q1, q2, q3] = &*p;
    let mut acc = [[0.0; N]; 3];
    let mut acc_deg = [0.0; N];
    let mut jerk_deg2 = [0.0; N];
    for m in 0..N {
        let conj = [-q0[0][m], -q0[1][m], -q0[2][m], q0[3][m]];
        let d1 = [-q1[0][m], -q1[1][m], -q1[2][m], q1[3][m]];
        let at = |q: &[[f64; N]; 4]| [q[0][m], q[1][m], q[2][m], q[3][m]];
        let (b2, b3) = (at(q2), at(q3));
        let a = quat::mul(&b2, &conj);
        let j3 = quat::mul(&b3, &conj);
        let j2 = quat::mul(&b2, &d1);
        let ac = [a[0] * inv2, a[1] * inv2, a[2] * inv2];
        let j = [
            (j3[0] + j2[0]) * inv3,
            (j3[1] + j2[1]) * inv3,
            (j3[2] + j2[2]) * inv3,
        ];
        for c in 0..3 {
            acc[c][m] = ac[c];
        }
        acc_deg[m] = norm3(&ac).to_degrees();
        let jd = norm3(&j).to_degrees();
        jerk_deg2[m] = jd * jd;
    }
    let mut out = SegmentMeasure::default();
    let mut jerk = 0.0;
    for m in 0..N {
        out.peak_deg = out.peak_deg.max(acc_deg[m]);
        jerk += rule.weights[m] * jerk_deg2[m];
    }
    out.first_acc = [acc[0][0], acc[1][0], acc[2][0]];
    let last = N - 1;
    out.last_acc = [acc[0][last], acc[1][last], acc[2][last]];
    out.jerk_integral = jerk * dt;
    // Component by component over the coefficients in vectors (`by_node[j][k]`), as the
    // derivatives above; then as `clenshaw` reads them, four components a coefficient.
    let mut coef = [[0.0; 4]; N];
    for c in 0..4 {
        let mut acc = [0.0; N];
        for (w, x) in rule.by_node.iter().zip(&v) {
            let x = x[c];
            for k in 0..N {
                acc[k] += w[k] * x;
            }
        }
        for (a, x) in coef.iter_mut().zip(acc) {
            a[c] = x;
        }
    }
    (out, coef)
}

/// `|v|` of three numbers.
#[inline(always)]
fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The rotation bake error: the largest angle between the slerp of neighbouring baked
/// samples and the curve. Inside each grid interval it is measured where a chord strays
/// most: at a quarter, half and three quarters of it (the smooth pieces' extremes), and at
/// every key time and domain end inside it (where the curve bends or stops).
struct RotationError<'a> {
    curve: &'a dyn Curve,
    key_times: &'a [f64],
    /// The key segments' interpolants, for the probes.
    interp: &'a Interpolants,
    /// Buffers of [`IntervalError::run`], reused from run to run.
    scratch: RefCell<Scratch>,
}

/// The buffers of one run of [`RotationError`].
#[derive(Default)]
struct Scratch {
    /// The run's grid times and the curve there (f32, as baked: the played slerps' ends).
    grid: Vec<f64>,
    grid_samples: Vec<f32>,
    /// Per probe: its interval (the index of the grid time ending it), its time and its
    /// fraction of the interval.
    probes: Vec<(usize, f64, f64)>,
    /// The curve at each probe (f32, as the curve's samples are stored).
    probe_samples: Vec<f32>,
    /// The probes from the interpolants: probe, key segment, fraction of the segment.
    poly: Vec<(usize, usize, f64)>,
    /// The probes no interpolant covers, sampled on the curve: time, probe, and samples.
    exact: Vec<f64>,
    exact_of: Vec<usize>,
    exact_samples: Vec<f32>,
    /// Per interval with probes, the slerp of its baked pair; per probe the index of its own.
    slerps: Vec<Slerp>,
    slerp_of: Vec<usize>,
    /// Per probe, [`quat::angle_parts`] of the played and the true rotation, and whether the
    /// true one had a usable length; then the parts and their `atan2`
    /// ([`kernels::atan2_pos_each`]).
    parts: Vec<(f64, f64, bool)>,
    angles: Vec<(f64, f64)>,
}

kernels::wide_vectors! {
    /// Each probe of `poly` (probe, key segment, fraction of it) from its segment's
    /// interpolant in `coef`, into `samples` as f32.
    fn interpolate(coef: &[[[f64; 4]; NODES]], poly: &[(usize, usize, f64)], samples: &mut [f32]) {
        for &(p, seg, s) in poly {
            let (Some(a), Some(o)) = (coef.get(seg), samples.get_mut(4 * p..4 * p + 4)) else {
                continue;
            };
            for (o, v) in o.iter_mut().zip(clenshaw(a, s)) {
                *o = v as f32;
            }
        }
    }
}

impl RotationError<'_> {
    /// Probe `p` at time `t`, which lies in key segment `seg` (when the run's key cursor
    /// says so; `None` before the first key): from the segment's interpolant where that
    /// resolves the curve, otherwise listed to be sampled on the curve.
    fn place_probe(&self, sc: &mut Scratch, p: usize, t: f64, seg: Option<usize>) {
        let keys = self.key_times;
        let seg = seg.map(|s| s.min(keys.len().saturating_sub(2)));
        if let Some(seg) = seg {
            if let (Some(&t0), Some(&t1), Some(true)) = (
                keys.get(seg),
                keys.get(seg + 1),
                self.interp.resolved.get(seg).copied(),
            ) {
                if t >= t0 && t <= t1 {
                    sc.poly
                        .push((p, seg, ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)));
                    return;
                }
            }
        }
        sc.exact.push(t);
        sc.exact_of.push(p);
    }
}

impl IntervalError for RotationError<'_> {
    fn run(&self, times: &[f64], worst: (f64, f64), _skip: f64) -> Option<(f64, f64)> {
        let c = self.curve;
        let key_times = self.key_times;
        let mut guard = self.scratch.borrow_mut();
        let sc = &mut *guard;
        sc.grid.clear();
        sc.probes.clear();
        sc.poly.clear();
        sc.exact.clear();
        sc.exact_of.clear();
        let (d0, d1) = c.domain();
        // The probes of each interval, in order, each with its key segment.
        let mut k = key_times.partition_point(|&x| x <= times.first().copied().unwrap_or(d0));
        for (j, p) in times.windows(2).enumerate() {
            let (ta, tb) = (p[0], p[1]);
            sc.grid.push(ta);
            if tb <= d0 || ta >= d1 {
                continue;
            }
            let quarters = [
                ta + 0.25 * (tb - ta),
                ta + 0.5 * (tb - ta),
                ta + 0.75 * (tb - ta),
            ];
            while k < key_times.len() && key_times[k] <= ta {
                k += 1;
            }
            // The quarters and the key times inside, merged in order (a quarter first on a
            // tie). The keys inside are counted from `k` on (rarely more than one): a
            // binary search over every later key cost more than the merge. A quarter after
            // `e` of them lies in segment `k - 1 + e`; the key `k + e` starts segment `k + e`.
            let inside = key_times.get(k..).unwrap_or_default();
            let inside = &inside[..inside.iter().take_while(|&&x| x < tb).count()];
            let (mut q, mut kk) = (quarters.iter().peekable(), inside.iter().peekable());
            let mut e = 0;
            loop {
                let (t, seg) = match (q.peek(), kk.peek()) {
                    (Some(&&f), Some(&&kt)) if kt.total_cmp(&f).is_lt() => {
                        kk.next();
                        e += 1;
                        (kt, Some(k + e - 1))
                    }
                    (Some(&&f), _) => {
                        q.next();
                        (f, (k + e).checked_sub(1))
                    }
                    (None, Some(&&kt)) => {
                        kk.next();
                        e += 1;
                        (kt, Some(k + e - 1))
                    }
                    (None, None) => break,
                };
                let n = sc.probes.len();
                sc.probes.push((j + 1, t, (t - ta) / (tb - ta)));
                self.place_probe(sc, n, t, seg);
            }
        }
        if let Some(&last) = times.last() {
            sc.grid.push(last);
        }
        // Every sample is written below: resized, not zeroed.
        sc.grid_samples.resize(sc.grid.len() * 4, 0.0);
        c.sample_grid(&sc.grid, &mut sc.grid_samples);
        sc.probe_samples.resize(sc.probes.len() * 4, 0.0);
        interpolate(&self.interp.coef, &sc.poly, &mut sc.probe_samples);
        sc.exact_samples.resize(sc.exact.len() * 4, 0.0);
        c.sample_grid(&sc.exact, &mut sc.exact_samples);
        for (&p, v) in sc.exact_of.iter().zip(sc.exact_samples.chunks_exact(4)) {
            if let Some(o) = sc.probe_samples.get_mut(4 * p..4 * p + 4) {
                o.copy_from_slice(v);
            }
        }
        // The slerp of each interval's baked pair, in order.
        sc.slerps.clear();
        sc.slerp_of.clear();
        let mut pair: Option<usize> = None;
        for &(j, _, _) in &sc.probes {
            if pair != Some(j) {
                let qa = quat::normalized(&quat_at_f32(&sc.grid_samples, j - 1))?;
                let qb = quat::normalized(&quat_at_f32(&sc.grid_samples, j))?;
                // What an engine plays: slerp along the shortest path.
                let qb = if quat::dot(&qa, &qb) < 0.0 {
                    qb.map(|x| -x)
                } else {
                    qb
                };
                sc.slerps.push(Slerp::new(qa, qb));
                pair = Some(j);
            }
            sc.slerp_of.push(sc.slerps.len() - 1);
        }
        sc.parts.clear();
        sc.parts.resize(sc.probes.len(), (0.0, 0.0, false));
        probe_parts(
            &sc.slerps,
            &sc.slerp_of,
            &sc.probes,
            &sc.probe_samples,
            &mut sc.parts,
        );
        // The `atan2` of `quat::angle_of_parts` in lanes, in a pass of its own.
        sc.angles.clear();
        sc.angles.extend(sc.parts.iter().map(|&(y, x, _)| (y, x)));
        kernels::atan2_pos_each(&mut sc.angles);
        let (mut worst, mut at) = worst;
        for ((&(_, t, _), &(_, _, usable)), &(_, half)) in
            sc.probes.iter().zip(&sc.parts).zip(&sc.angles)
        {
            if !usable {
                continue;
            }
            let err = (2.0 * quat::angle_of_half(half)).to_degrees();
            if err > worst {
                worst = err;
                at = t;
            }
        }
        Some((worst, at))
    }
}

kernels::wide_vectors! {
    /// Per probe, the played rotation (its interval's slerp at its fraction) against the
    /// curve's normalized sample: [`quat::angle_parts`] into `out`, with whether the sample
    /// had a usable length.
    fn probe_parts(slerps: &[Slerp], slerp_of: &[usize], probes: &[(usize, f64, f64)], samples: &[f32], out: &mut [(f64, f64, bool)]) {
        for (p, ((&n, &(_, _, s)), o)) in slerp_of.iter().zip(probes).zip(out.iter_mut()).enumerate() {
            let Some(sl) = slerps.get(n) else { continue };
            // s φ is within [0, π]: the lane form is the scalar one's own.
            let played = sl.at_by::<Lane>(s);
            let (q, usable) = quat::normalize(&quat_at_f32(samples, p));
            let (y, x) = quat::angle_parts(&played, &q);
            *o = (y, x, usable);
        }
    }
}

#[inline(always)]
fn quat_at_f32(v: &[f32], i: usize) -> Quat {
    let mut q = [0.0; 4];
    if let Some(s) = v.get(4 * i..4 * i + 4) {
        for (o, x) in q.iter_mut().zip(s) {
            *o = *x as f64;
        }
    }
    q
}

/// The bake's metrics of a rotation track (its curve `c`) at `opts.fps`, and the lowest fps within
/// `opts.tolerance`.
pub(super) fn rotation_bake(
    c: &dyn Curve,
    track: &Track,
    interp: &Interpolants,
    anim: (f64, f64),
    opts: &MetricOptions,
) -> Option<BakeMetrics> {
    let e = RotationError {
        curve: c,
        key_times: &track.times,
        interp,
        scratch: RefCell::default(),
    };
    bake_metrics(opts, &e, anim)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `segment_measure` of the curve `q(t)` over `[0, dt]`, sampled at the coarse rule's
    /// nodes (the closed forms below hold to 1e-6 relative; the corpus agrees with the fine
    /// rule to 3e-6 at worst).
    fn measure_curve(q: impl Fn(f64) -> Quat, dt: f64) -> SegmentMeasure {
        let rule = coarse();
        let nodes: Vec<Quat> = rule.nodes.iter().map(|&s| q(s * dt)).collect();
        segment_measure(rule, &nodes, dt, &mut [[[0.0; NODES]; 4]; ORDERS + 1]).0
    }

    /// `exp(θ(t) / 2 · axis)` for `θ = a t² + b t³` about a fixed axis: the angular
    /// acceleration is `θ''(t) = 2a + 6bt` along the axis and the jerk `6b`, exactly.
    #[test]
    fn a_turn_about_a_fixed_axis_gives_its_closed_forms() {
        let (a, b, dt) = (3.0, -40.0, 0.2);
        let axis = [0.6, 0.0, 0.8];
        let q = |t: f64| {
            let h = 0.5 * (a * t * t + b * t * t * t);
            quat::exp(&axis.map(|c| c * h))
        };
        let m = measure_curve(q, dt);
        let acc = |t: f64| 2.0 * a + 6.0 * b * t;
        let rel = |got: f64, want: f64| (got - want).abs() / want.abs().max(1e-300);
        // The largest |θ''| over [0, dt] is at an end: |6 - 48| = 42 rad/s² at dt.
        let peak = acc(0.0).abs().max(acc(dt).abs()).to_degrees();
        assert!(rel(m.peak_deg, peak) < 1e-6, "{} vs {peak}", m.peak_deg);
        for (got, t) in [(m.first_acc, 0.0), (m.last_acc, dt)] {
            for c in 0..3 {
                let want = axis[c] * acc(t);
                assert!((got[c] - want).abs() < 1e-6 * 42.0, "{got:?} at {t}");
            }
        }
        let jerk = (6.0 * b).to_degrees().powi(2) * dt;
        assert!(
            rel(m.jerk_integral, jerk) < 1e-6,
            "{} vs {jerk}",
            m.jerk_integral
        );
    }

    /// A body tilted by `k t` about its x axis while the whole turns at `Ω` about z:
    /// `q = exp(Ω t / 2 · z) exp(k t / 2 · x)`. Its angular velocity `Ω z + R_z(Ω t) k x`
    /// changes direction at a constant rate: `|α| = Ω k` and `|jerk| = Ω² k` at every time,
    /// which no fixed-axis shortcut gets right.
    #[test]
    fn a_coning_motion_gives_its_closed_forms() {
        let (om, k, dt) = (7.0, 2.5, 0.3);
        let q = |t: f64| {
            quat::mul(
                &quat::exp(&[0.0, 0.0, 0.5 * om * t]),
                &quat::exp(&[0.5 * k * t, 0.0, 0.0]),
            )
        };
        let m = measure_curve(q, dt);
        let rel = |got: f64, want: f64| (got - want).abs() / want;
        let peak = (om * k).to_degrees();
        assert!(rel(m.peak_deg, peak) < 1e-6, "{} vs {peak}", m.peak_deg);
        // α(0) = Ω k (z × x) = Ω k y.
        let want = [0.0, om * k, 0.0];
        for (got, want) in m.first_acc.iter().zip(want) {
            assert!((got - want).abs() < 1e-6 * om * k, "{:?}", m.first_acc);
        }
        let jerk = (om * om * k).to_degrees().powi(2) * dt;
        assert!(
            rel(m.jerk_integral, jerk) < 1e-6,
            "{} vs {jerk}",
            m.jerk_integral
        );
    }

    /// A fast coning spin (3 rad of turn in the segment): the coarse interpolant's last
    /// coefficients show it does not resolve the curve, so `rotation_smooth` measures such a
    /// segment with the fine rule, which meets the closed forms.
    #[test]
    fn a_fast_spin_is_left_to_the_fine_rule() {
        let (om, k, dt) = (10.0, 4.0, 0.3);
        let q = |t: f64| {
            quat::mul(
                &quat::exp(&[0.0, 0.0, 0.5 * om * t]),
                &quat::exp(&[0.5 * k * t, 0.0, 0.0]),
            )
        };
        let (c, f) = (coarse(), fine());
        let at = |nodes: &[f64]| -> Vec<Quat> { nodes.iter().map(|&s| q(s * dt)).collect() };
        let (_, a) = segment_measure(c, &at(&c.nodes), dt, &mut [[[0.0; NODES]; 4]; ORDERS + 1]);
        assert!(tail(&a) > RESOLVED, "{}", tail(&a));
        let (m, _) = segment_measure(f, &at(&f.nodes), dt, &mut [[[0.0; FINE]; 4]; ORDERS + 1]);
        let peak = (om * k).to_degrees();
        assert!(
            (m.peak_deg - peak).abs() < 1e-6 * peak,
            "{} vs {peak}",
            m.peak_deg
        );
        let jerk = (om * om * k).to_degrees().powi(2) * dt;
        assert!(
            (m.jerk_integral - jerk).abs() < 1e-6 * jerk,
            "{} vs {jerk}",
            m.jerk_integral
        );
    }

    /// The samples' signs do not matter: a curve whose stored samples flip hemisphere
    /// measures as the same curve.
    #[test]
    fn flipped_samples_measure_as_the_same_curve() {
        let rule = coarse();
        let dt = 0.25;
        let q = |t: f64| quat::exp(&[0.3 * t * t, -t, 0.2 * t * t * t]);
        let nodes: Vec<Quat> = rule.nodes.iter().map(|&s| q(s * dt)).collect();
        let flipped: Vec<Quat> = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| if i % 3 == 1 { n.map(|c| -c) } else { *n })
            .collect();
        let (a, b) = (
            segment_measure(rule, &nodes, dt, &mut [[[0.0; NODES]; 4]; ORDERS + 1]).0,
            segment_measure(rule, &flipped, dt, &mut [[[0.0; NODES]; 4]; ORDERS + 1]).0,
        );
        assert!((a.peak_deg - b.peak_deg).abs() <= 1e-12 * a.peak_deg);
        assert!((a.jerk_integral - b.jerk_integral).abs() <= 1e-12 * a.jerk_integral);
    }
    /// The bake error of `track` (under `--overshoot allow`) with the probes' values from
    /// the interpolants and with every probe sampled on the curve, on every grid from 1 to
    /// 240 fps; and how many of its segments the interpolants resolve.
    fn both_ways(times: Vec<f64>, rotations: &[[f64; 3]]) -> (Vec<[(f64, f64); 2]>, usize) {
        use crate::inspect::curves::Curves;
        use crate::options::{Overshoot, SplineOptions};
        use crate::track::{Interpolation, TargetPath};
        let values: Vec<f64> = rotations.iter().flat_map(quat::exp).collect();
        let track = Track::keyed(
            TargetPath::Rotation,
            Interpolation::Linear,
            4,
            times,
            values,
        );
        let spline = SplineOptions {
            overshoot: Overshoot::Allow,
            ..Default::default()
        };
        let curves = Curves::new(&track, &spline);
        let c = curves.curve().unwrap();
        let (_, interp) = rotation_smooth(c, &track);
        let used = interp.resolved.iter().filter(|&&ok| ok).count();
        let exact = Interpolants {
            coef: interp.coef.clone(),
            resolved: vec![false; interp.resolved.len()],
        };
        let (t0, t1) = (track.times[0] - 0.1, track.times[track.len() - 1] + 0.1);
        let error = |interp: &Interpolants, fps: f64| {
            let e = RotationError {
                curve: c,
                key_times: &track.times,
                interp,
                scratch: RefCell::default(),
            };
            let g = crate::grid::grid(t0, t1, fps).unwrap();
            e.run(&g.eval, (0.0, f64::NAN), 0.0).unwrap()
        };
        let runs = (1..=240)
            .map(|fps| [error(&interp, fps as f64), error(&exact, fps as f64)])
            .collect();
        (runs, used)
    }

    /// The probes' values from the interpolants give the bake error that sampling the curve
    /// at every probe gives: the same f32 samples but where the curve lies within the
    /// interpolant's error (~1e-12) of a rounding boundary, so at most one f32 step of a unit
    /// component (6e-8) apart, 1e-5° of angle; on these tracks to 1e-9 relative.
    #[test]
    fn interpolated_probes_give_the_curves_bake_error() {
        // A walk-like track: 30 fps keys turning a few degrees each; every segment resolved.
        let times: Vec<f64> = (0..40).map(|i| i as f64 / 30.0).collect();
        let walk: Vec<[f64; 3]> = (0..40)
            .map(|i| {
                let t = i as f64 / 30.0;
                [0.4 * (5.0 * t).sin(), 0.2 * (3.0 * t).cos(), 0.1 * t]
            })
            .collect();
        // Uneven keys, a hold, reversals and turns of more than a radian in a segment: the
        // interpolants of the widest turns do not resolve them, and the curve is sampled.
        let wild = [
            [0.0, 0.0, 0.0],
            [0.2, 0.1, 0.0],
            [0.2, 0.1, 1e-9],
            [0.1, 0.5, -0.3],
            [-0.4, 0.2, 0.9],
            [0.1, 0.5, -0.3],
            [0.0, 0.0, 0.0],
            [1.5, 0.1, 0.2],
            [1.2, -0.3, 0.4],
        ];
        let wild_times = vec![0.0, 0.3, 0.35, 0.9, 1.4, 2.0, 2.1, 2.13, 3.5];
        for (times, keys, resolved) in [(times, &walk[..], 39), (wild_times.clone(), &wild[..], 1)]
        {
            let (runs, used) = both_ways(times, keys);
            assert!(used >= resolved, "{used}");
            for (fps, [a, b]) in runs.iter().enumerate() {
                assert!((a.0 - b.0).abs() <= 1e-5, "{fps}: {a:?} {b:?}");
                assert!((a.0 - b.0).abs() <= 1e-9 * a.0, "{fps}: {a:?} {b:?}");
                assert_eq!(a.1, b.1, "{fps}: {a:?} {b:?}");
            }
        }
        // Some of the wild track's segments are left to the curve.
        let (_, used) = both_ways(wild_times, &wild);
        assert!(used < wild.len() - 1, "{used}");
    }
}
