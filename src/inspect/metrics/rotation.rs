//! The smoothed curve and the bake of a rotation track, measured by sampling: rotation
//! curves have no closed form for these quantities, so each key segment is sampled
//! (`ROTATION_STEPS` per segment) and each grid interval probed where a chord strays most.

use super::search::IntervalError;
use super::{
    angular_velocities, bake_metrics, norm, BakeMetrics, MetricOptions, SmoothMetrics,
    ROTATION_STEPS,
};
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

/// The smoothed curve's metrics of a rotation track (its curve `c`), sampled
/// `ROTATION_STEPS` times per key segment.
pub(super) fn rotation_smooth(c: &dyn Curve, track: &Track) -> SmoothMetrics {
    let mut m = SmoothMetrics {
        overshoot: None,
        overshoot_share: None,
        ..Default::default()
    };
    let steps = ROTATION_STEPS;
    let mut prev_end_acc: Option<[f64; 3]> = None;
    // The samples of SEGMENTS segments at a time, in one bulk call, each pass over all of
    // them; all buffers reused.
    const SEGMENTS: usize = 64;
    let n_seg = track.len().saturating_sub(1);
    let mut times: Vec<f64> = Vec::with_capacity(SEGMENTS * (steps + 1));
    let mut hs: Vec<f64> = Vec::with_capacity(SEGMENTS);
    let mut raw: Vec<f64> = Vec::new();
    let mut q: Vec<Quat> = Vec::new();
    let mut vel: Vec<[f64; 3]> = Vec::new();
    let (mut rel, mut sin) = (Vec::new(), Vec::new());
    let (mut acc, mut acc_deg, mut jerk) = (Vec::new(), Vec::new(), Vec::new());
    for chunk in (0..n_seg).step_by(SEGMENTS) {
        let segs = chunk..(chunk + SEGMENTS).min(n_seg);
        times.clear();
        hs.clear();
        for i in segs {
            let (Some(&t0), Some(&t1)) = (track.times.get(i), track.times.get(i + 1)) else {
                break;
            };
            let h = (t1 - t0) / steps as f64;
            hs.push(h);
            times.extend((0..=steps).map(|k| t0 + h * k as f64));
        }
        // Buffers resized, not cleared: every element is written below, so the old
        // contents need no zeroing.
        raw.resize(times.len() * 4, 0.0);
        c.sample_many(&times, &mut raw);
        q.resize(times.len(), quat::IDENTITY);
        unit_samples(&raw, &mut q);
        angular_velocities(&q, steps, &hs, &mut rel, &mut sin, &mut vel);
        let n_acc = hs.len() * (steps - 1);
        acc.resize(n_acc, [0.0; 3]);
        acc_deg.resize(n_acc, 0.0);
        jerk.resize(hs.len() * (steps - 2), 0.0);
        differences(&vel, steps, &hs, &mut acc, &mut acc_deg, &mut jerk);
        for &a in &acc_deg {
            m.peak_acceleration = m.peak_acceleration.max(a);
        }
        // In segment order, as one pass adds them.
        for &j in &jerk {
            m.jerk_integral += j;
        }
        for seg in acc.chunks_exact(steps - 1) {
            if let (Some(first), Some(prev)) = (seg.first(), prev_end_acc) {
                let d = [first[0] - prev[0], first[1] - prev[1], first[2] - prev[2]];
                m.max_c2_jump = m.max_c2_jump.max(norm(&d).to_degrees());
            }
            prev_end_acc = seg.last().copied();
        }
    }
    m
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
    /// From the velocities `vel` (`steps` per segment, segment `r` `hs[r]` apart): each
    /// segment's accelerations by differences into `acc` (`steps - 1` per segment) with their
    /// size in degrees into `acc_deg`, and each jerk's share of the jerk integral,
    /// `|j|² h` in degrees, into `jerk` (`steps - 2` per segment).
    fn differences(vel: &[[f64; 3]], steps: usize, hs: &[f64], acc: &mut [[f64; 3]], acc_deg: &mut [f64], jerk: &mut [f64]) {
        let segs = vel.chunks_exact(steps).zip(acc.chunks_exact_mut(steps - 1));
        for ((v, a), &h) in segs.zip(hs) {
            for (p, o) in v.windows(2).zip(a.iter_mut()) {
                *o = [
                    (p[1][0] - p[0][0]) / h,
                    (p[1][1] - p[0][1]) / h,
                    (p[1][2] - p[0][2]) / h,
                ];
            }
        }
        for (a, o) in acc.iter().zip(acc_deg.iter_mut()) {
            *o = norm3(a).to_degrees();
        }
        let segs = acc.chunks_exact(steps - 1).zip(jerk.chunks_exact_mut(steps - 2));
        for ((a, o), &h) in segs.zip(hs) {
            for (p, o) in a.windows(2).zip(o.iter_mut()) {
                let j = [
                    (p[1][0] - p[0][0]) / h,
                    (p[1][1] - p[0][1]) / h,
                    (p[1][2] - p[0][2]) / h,
                ];
                let jd = norm3(&j).to_degrees();
                *o = jd * jd * h;
            }
        }
    }
}

/// [`norm`] of three numbers, the same sum in the same order.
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
    /// Buffers of [`IntervalError::run`], reused from run to run.
    scratch: RefCell<Scratch>,
}

/// The buffers of one run of [`RotationError`].
#[derive(Default)]
struct Scratch {
    /// The times sampled, ascending: each grid time, followed by the probes of the interval
    /// it starts.
    times: Vec<f64>,
    /// The curve at `times` (f32, as baked).
    samples: Vec<f32>,
    /// Per grid time, its index in `times`.
    grid: Vec<usize>,
    /// Per probe: its interval (the index of the grid time ending it), its index in `times`,
    /// and its fraction of the interval.
    probes: Vec<(usize, usize, f64)>,
    /// Per interval with probes, the slerp of its baked pair; per probe the index of its own.
    slerps: Vec<Slerp>,
    slerp_of: Vec<usize>,
    /// Per probe, [`quat::angle_parts`] of the played and the true rotation, and whether the
    /// true one had a usable length; then the parts and their `atan2`
    /// ([`kernels::atan2_pos_each`]).
    parts: Vec<(f64, f64, bool)>,
    angles: Vec<(f64, f64)>,
}

impl IntervalError for RotationError<'_> {
    fn run(&self, times: &[f64], worst: (f64, f64), _skip: f64) -> Option<(f64, f64)> {
        let c = self.curve;
        let key_times = self.key_times;
        let mut guard = self.scratch.borrow_mut();
        let sc = &mut *guard;
        sc.times.clear();
        sc.grid.clear();
        sc.probes.clear();
        let (d0, d1) = c.domain();
        // The grid times and the probe times, ascending, in one list sampled once.
        let mut k = key_times.partition_point(|&x| x <= times.first().copied().unwrap_or(d0));
        for (j, p) in times.windows(2).enumerate() {
            let (ta, tb) = (p[0], p[1]);
            sc.grid.push(sc.times.len());
            sc.times.push(ta);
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
            // binary search over every later key cost more than the merge.
            let inside = key_times.get(k..).unwrap_or_default();
            let inside = &inside[..inside.iter().take_while(|&&x| x < tb).count()];
            let (mut q, mut kk) = (quarters.iter().peekable(), inside.iter().peekable());
            loop {
                let next = match (q.peek(), kk.peek()) {
                    (Some(&&f), Some(&&kt)) if kt.total_cmp(&f).is_lt() => kk.next(),
                    (Some(_), _) => q.next(),
                    (None, Some(_)) => kk.next(),
                    (None, None) => break,
                };
                if let Some(&t) = next {
                    sc.probes
                        .push((j + 1, sc.times.len(), (t - ta) / (tb - ta)));
                    sc.times.push(t);
                }
            }
        }
        if let Some(&last) = times.last() {
            sc.grid.push(sc.times.len());
            sc.times.push(last);
        }
        // Every sample is written by `sample_grid`: resized, not zeroed.
        sc.samples.resize(sc.times.len() * 4, 0.0);
        c.sample_grid(&sc.times, &mut sc.samples);
        // The slerp of each interval's baked pair, in order.
        sc.slerps.clear();
        sc.slerp_of.clear();
        let mut pair: Option<usize> = None;
        for &(j, _, _) in &sc.probes {
            if pair != Some(j) {
                let (Some(&a), Some(&b)) = (sc.grid.get(j - 1), sc.grid.get(j)) else {
                    return None;
                };
                let qa = quat::normalized(&quat_at_f32(&sc.samples, a))?;
                let qb = quat::normalized(&quat_at_f32(&sc.samples, b))?;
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
            &sc.samples,
            &mut sc.parts,
        );
        // The `atan2` of `quat::angle_of_parts` in lanes, in a pass of its own.
        sc.angles.clear();
        sc.angles.extend(sc.parts.iter().map(|&(y, x, _)| (y, x)));
        kernels::atan2_pos_each(&mut sc.angles);
        let (mut worst, mut at) = worst;
        for ((&(_, i, _), &(_, _, usable)), &(_, half)) in
            sc.probes.iter().zip(&sc.parts).zip(&sc.angles)
        {
            if !usable {
                continue;
            }
            let err = (2.0 * quat::angle_of_half(half)).to_degrees();
            if err > worst {
                worst = err;
                at = sc.times.get(i).copied().unwrap_or(at);
            }
        }
        Some((worst, at))
    }
}

kernels::wide_vectors! {
    /// Per probe, the played rotation (its interval's slerp at its fraction) against the
    /// curve's normalized sample: [`quat::angle_parts`] into `out`, with whether the sample
    /// had a usable length.
    fn probe_parts(slerps: &[Slerp], slerp_of: &[usize], probes: &[(usize, usize, f64)], samples: &[f32], out: &mut [(f64, f64, bool)]) {
        for ((&n, &(_, i, s)), o) in slerp_of.iter().zip(probes).zip(out.iter_mut()) {
            let Some(sl) = slerps.get(n) else { continue };
            // s φ is within [0, π]: the lane form is the scalar one's own.
            let played = sl.at_by::<Lane>(s);
            let (q, usable) = quat::normalize(&quat_at_f32(samples, i));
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
    anim: (f64, f64),
    opts: &MetricOptions,
) -> Option<BakeMetrics> {
    let e = RotationError {
        curve: c,
        key_times: &track.times,
        scratch: RefCell::default(),
    };
    bake_metrics(opts, &e, anim)
}
