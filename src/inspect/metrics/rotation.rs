//! The smoothed curve and the bake of a rotation track, measured by sampling: rotation
//! curves have no closed form for these quantities, so each key segment is sampled
//! (`ROTATION_STEPS` per segment) and each grid interval probed where a chord strays most.

use super::search::IntervalError;
use super::{
    angular_velocities, bake_metrics, norm, BakeMetrics, MetricOptions, SmoothMetrics,
    ROTATION_STEPS,
};
use crate::kernels::{self, Scalar, Trig};
use crate::spline::quat::{self, Quat};
use crate::spline::Curve;
use crate::track::Track;

/// The rotation angle between unit quaternions (radians, 0..π).
fn rotation_angle(a: &Quat, b: &Quat) -> f64 {
    2.0 * quat::angle_between(a, b)
}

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

    /// `slerp(p, q, s)`.
    fn at(&self, s: f64) -> Quat {
        let (ss, cs) = Scalar::sin_cos(s * self.phi);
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
    // The samples of SEGMENTS segments at a time, in one bulk call; all buffers reused.
    const SEGMENTS: usize = 64;
    let n_seg = track.len().saturating_sub(1);
    let mut times: Vec<f64> = Vec::with_capacity(SEGMENTS * (steps + 1));
    let mut raw: Vec<f64> = Vec::new();
    let mut q: Vec<Quat> = Vec::with_capacity(steps + 1);
    let mut vel: Vec<[f64; 3]> = Vec::with_capacity(steps);
    let (mut rel, mut sin) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    let mut acc: Vec<[f64; 3]> = Vec::with_capacity(steps);
    for chunk in (0..n_seg).step_by(SEGMENTS) {
        let segs = chunk..(chunk + SEGMENTS).min(n_seg);
        times.clear();
        for i in segs.clone() {
            let (Some(&t0), Some(&t1)) = (track.times.get(i), track.times.get(i + 1)) else {
                break;
            };
            let h = (t1 - t0) / steps as f64;
            times.extend((0..=steps).map(|k| t0 + h * k as f64));
        }
        raw.clear();
        raw.resize(times.len() * 4, 0.0);
        c.sample_many(&times, &mut raw);
        let mut per_seg = raw.chunks_exact(4 * (steps + 1));
        for i in segs {
            let (Some(&t0), Some(&t1), Some(seg)) =
                (track.times.get(i), track.times.get(i + 1), per_seg.next())
            else {
                break;
            };
            let h = (t1 - t0) / steps as f64;
            q.clear();
            q.extend(
                seg.chunks_exact(4)
                    .map(|v| quat::normalized(&[v[0], v[1], v[2], v[3]]).unwrap_or(quat::IDENTITY)),
            );
            angular_velocities(&q, h, &mut rel, &mut sin, &mut vel);
            acc.clear();
            acc.extend(vel.windows(2).map(|p| {
                [
                    (p[1][0] - p[0][0]) / h,
                    (p[1][1] - p[0][1]) / h,
                    (p[1][2] - p[0][2]) / h,
                ]
            }));
            for a in &acc {
                m.peak_acceleration = m.peak_acceleration.max(norm(a).to_degrees());
            }
            for p in acc.windows(2) {
                let j = [
                    (p[1][0] - p[0][0]) / h,
                    (p[1][1] - p[0][1]) / h,
                    (p[1][2] - p[0][2]) / h,
                ];
                let jd = norm(&j).to_degrees();
                m.jerk_integral += jd * jd * h;
            }
            if let (Some(first), Some(prev)) = (acc.first(), prev_end_acc) {
                let d = [first[0] - prev[0], first[1] - prev[1], first[2] - prev[2]];
                m.max_c2_jump = m.max_c2_jump.max(norm(&d).to_degrees());
            }
            prev_end_acc = acc.last().copied();
        }
    }
    m
}

/// The rotation bake error: the largest angle between the slerp of neighbouring baked
/// samples and the curve. Inside each grid interval it is measured where a chord strays
/// most: at a quarter, half and three quarters of it (the smooth pieces' extremes), and at
/// every key time and domain end inside it (where the curve bends or stops).
struct RotationError<'a> {
    curve: &'a dyn Curve,
    key_times: &'a [f64],
}

impl IntervalError for RotationError<'_> {
    fn run(&self, times: &[f64], worst: (f64, f64), _skip: f64) -> Option<(f64, f64)> {
        let c = self.curve;
        let key_times = self.key_times;
        let mut baked = vec![0f32; times.len() * 4];
        c.sample_grid(times, &mut baked);
        let (d0, d1) = c.domain();
        // Probe times, ascending, each with its interval's index.
        let mut probes: Vec<(usize, f64)> = Vec::with_capacity(times.len() * 3 + 8);
        let mut k = key_times.partition_point(|&x| x <= times.first().copied().unwrap_or(d0));
        for (j, p) in times.windows(2).enumerate() {
            let (ta, tb) = (p[0], p[1]);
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
            // tie).
            let inside = key_times.get(k..).unwrap_or_default();
            let inside = &inside[..inside.partition_point(|&x| x < tb)];
            let (mut q, mut kk) = (quarters.iter().peekable(), inside.iter().peekable());
            loop {
                let next = match (q.peek(), kk.peek()) {
                    (Some(&&f), Some(&&kt)) if kt.total_cmp(&f).is_lt() => kk.next(),
                    (Some(_), _) => q.next(),
                    (None, Some(_)) => kk.next(),
                    (None, None) => break,
                };
                if let Some(&t) = next {
                    probes.push((j + 1, t));
                }
            }
        }
        let probe_times: Vec<f64> = probes.iter().map(|p| p.1).collect();
        let mut truth = vec![0f32; probe_times.len() * 4];
        c.sample_grid(&probe_times, &mut truth);
        let (mut worst, mut at) = worst;
        // The slerp of the baked pair of the interval of the previous probe.
        let mut pair: Option<(usize, Slerp)> = None;
        for (n, &(j, t)) in probes.iter().enumerate() {
            let (Some(&ta), Some(&tb)) = (times.get(j - 1), times.get(j)) else {
                continue;
            };
            let slerp = match pair {
                Some((pj, sl)) if pj == j => sl,
                _ => {
                    let qa = quat::normalized(&quat_at_f32(&baked, j - 1))?;
                    let qb = quat::normalized(&quat_at_f32(&baked, j))?;
                    // What an engine plays: slerp along the shortest path.
                    let qb = if quat::dot(&qa, &qb) < 0.0 {
                        qb.map(|x| -x)
                    } else {
                        qb
                    };
                    let sl = Slerp::new(qa, qb);
                    pair = Some((j, sl));
                    sl
                }
            };
            let played = slerp.at((t - ta) / (tb - ta));
            let Some(q) = quat::normalized(&quat_at_f32(&truth, n)) else {
                continue;
            };
            let err = rotation_angle(&played, &q).to_degrees();
            if err > worst {
                worst = err;
                at = t;
            }
        }
        Some((worst, at))
    }
}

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
    };
    bake_metrics(opts, &e, anim)
}
