//! Per-channel metrics: the source as an engine plays it, the smoothed curve, and the bake.
//!
//! Vector tracks use the closed forms of [`cubic`](super::cubic) (exact extremes, exact
//! chord error between samples). Rotation curves have no closed form for these quantities:
//! they are measured by sampling each segment (`ROTATION_STEPS` per segment, angles from a
//! well-conditioned `atan2` formula in f64), which the doc of each field says.

use super::cubic::{quadratic_roots_in, range_on, Piecewise};
use crate::grid::grid;
use crate::options::SplineOptions;
use crate::spline::cubic::{cubic_part, Part};
use crate::spline::hermite::eval;
use crate::spline::quat::{self, Quat};
use crate::spline::tangents::slope;
use crate::spline::{curve, Curve};
use crate::track::{Interpolation, TargetPath, Track};

/// Samples per key segment where rotation metrics are measured numerically.
pub const ROTATION_STEPS: usize = 32;
/// Keys closer than this (seconds) are flagged.
pub const CLOSE_KEYS: f64 = 1e-3;
/// A rotation key whose length differs from 1 by more than this is "not unit".
pub const UNIT_TOLERANCE: f64 = 1e-3;
/// Highest fps searched for the lowest fps that meets a tolerance.
pub const MAX_FPS: u32 = 1000;

/// The kind of quantity a channel animates: decides units and thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Translation, in scene units.
    Translation,
    /// Rotation, in degrees.
    Rotation,
    /// Scale, relative.
    Scale,
    /// Morph weights, in weight units.
    Weights,
    /// Other float targets (KHR_animation_pointer), in their units.
    Other,
}

impl Kind {
    /// The kind of a track.
    pub fn of(track: &Track) -> Self {
        if track.is_rotation() {
            return Kind::Rotation;
        }
        match &track.path {
            TargetPath::Translation => Kind::Translation,
            TargetPath::Scale => Kind::Scale,
            TargetPath::Weights => Kind::Weights,
            TargetPath::Pointer(p) if p.ends_with("/translation") => Kind::Translation,
            TargetPath::Pointer(p) if p.ends_with("/scale") => Kind::Scale,
            TargetPath::Pointer(p) if p.ends_with("/weights") => Kind::Weights,
            _ => Kind::Other,
        }
    }

    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Translation => "translation",
            Kind::Rotation => "rotation",
            Kind::Scale => "scale",
            Kind::Weights => "weights",
            Kind::Other => "other",
        }
    }

    /// All kinds, in display order.
    pub const ALL: [Kind; 5] = [
        Kind::Translation,
        Kind::Rotation,
        Kind::Scale,
        Kind::Weights,
        Kind::Other,
    ];
}

/// The source as an engine plays it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SourceMetrics {
    /// LINEAR: the largest velocity jump at a key — vectors `|S_i - S_{i-1}|` (units/s),
    /// rotations `|ω_i - ω_{i-1}|` of the angular velocity (degrees/s).
    pub max_kink: Option<f64>,
    /// The key where `max_kink` is.
    pub max_kink_key: Option<usize>,
    /// LINEAR rotations: the largest angle between incoming and outgoing angular velocity
    /// at a key (degrees).
    pub max_turn_deg: Option<f64>,
    /// LINEAR rotations: the largest jump of angular speed at a key (degrees/s).
    pub max_speed_jump: Option<f64>,
    /// CUBICSPLINE: keys whose in- and out-tangent differ (`a_k != b_k`).
    pub tangent_breaks: usize,
    /// CUBICSPLINE: the largest `|a_k - b_k|` (units/s).
    pub max_tangent_break: f64,
    /// Rotations: neighbouring stored keys in opposite hemispheres (`dot < 0`).
    pub sign_flips: usize,
    /// Rotations: keys whose length is not 1 (within 1e-3).
    pub non_unit_keys: usize,
    /// Every key equal.
    pub constant: bool,
    /// Neighbouring keys closer than 1 ms.
    pub close_keys: usize,
}

/// The smoothed curve (what `bake` samples).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SmoothMetrics {
    /// How far the curve leaves the range of the keys, per component, at most (units;
    /// vectors only, exact).
    pub overshoot: Option<f64>,
    /// `overshoot` as a share of the keys' range (of the component where it is largest).
    pub overshoot_share: Option<f64>,
    /// Scale keys are all positive (or all negative) but the curve reaches zero.
    pub crosses_zero: bool,
    /// Weight keys are in [0, 1] but the curve leaves it.
    pub leaves_unit_interval: bool,
    /// The largest |second derivative| (units/s², vectors exact; degrees/s² for rotations,
    /// sampled).
    pub peak_acceleration: f64,
    /// The largest jump of the second derivative at a key (Catmull-Rom is C1, not C2).
    pub max_c2_jump: f64,
    /// `∫ |p'''(t)|² dt` over the curve (units²/s⁵; degrees²/s⁵ for rotations, sampled).
    pub jerk_integral: f64,
}

/// The bake at one fps.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BakeMetrics {
    /// The fps of the grid.
    pub fps: f64,
    /// Samples on the animation's grid.
    pub samples: usize,
    /// The largest distance between what an engine plays (lerp of the baked samples; slerp
    /// for rotations) and the smooth curve, between samples: translation, weights and other
    /// in their units (Euclidean), scale relative to the scale's magnitude, rotation in
    /// degrees.
    pub max_error: f64,
    /// Where `max_error` is (seconds).
    pub at_time: f64,
    /// The lowest whole fps (1..=1000) whose bake error is within the tolerance; `None`
    /// when even 1000 fps is not enough.
    pub min_fps: Option<u32>,
    /// The tolerance `min_fps` was found for.
    pub tolerance: f64,
}

/// Everything measured about one channel.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelMetrics {
    /// Key count.
    pub keys: usize,
    /// First and last key time.
    pub time_range: (f64, f64),
    /// Smallest and largest spacing between keys (`None` for one key).
    pub spacing: Option<(f64, f64)>,
    /// Smallest and largest key value per component.
    pub value_min: Vec<f64>,
    /// See `value_min`.
    pub value_max: Vec<f64>,
    /// The source as an engine plays it.
    pub source: SourceMetrics,
    /// The smoothed curve (`None` for STEP: it is passed through).
    pub smooth: Option<SmoothMetrics>,
    /// The bake (`None` when the bake carries the channel through: STEP, pointer targets).
    pub bake: Option<BakeMetrics>,
}

impl ChannelMetrics {
    /// A placeholder before measuring (no keys, nothing measured).
    pub fn empty() -> Self {
        ChannelMetrics {
            keys: 0,
            time_range: (0.0, 0.0),
            spacing: None,
            value_min: Vec::new(),
            value_max: Vec::new(),
            source: SourceMetrics::default(),
            smooth: None,
            bake: None,
        }
    }
}

/// The options metrics are computed under.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricOptions {
    /// The curve.
    pub spline: SplineOptions,
    /// The fps of the bake error.
    pub fps: f64,
    /// The tolerance for the lowest fps.
    pub tolerance: f64,
}

/// Measure `track`, whose animation spans `anim_range` (the grid's `T0..T1`).
pub fn measure(
    track: &Track,
    anim_range: (f64, f64),
    baked: bool,
    opts: &MetricOptions,
) -> ChannelMetrics {
    let n = track.len();
    let w = track.width;
    let time_range = (
        track.times.first().copied().unwrap_or(0.0),
        track.times.last().copied().unwrap_or(0.0),
    );
    let spacing = track
        .times
        .windows(2)
        .fold(None, |acc: Option<(f64, f64)>, p| {
            let d = p[1] - p[0];
            Some(acc.map_or((d, d), |(a, b)| (a.min(d), b.max(d))))
        });
    let mut value_min = vec![f64::INFINITY; w];
    let mut value_max = vec![f64::NEG_INFINITY; w];
    for i in 0..n {
        for (c, v) in track.key(i).iter().enumerate() {
            if let (Some(lo), Some(hi)) = (value_min.get_mut(c), value_max.get_mut(c)) {
                *lo = lo.min(*v);
                *hi = hi.max(*v);
            }
        }
    }
    let rotation = track.is_rotation();
    let source = source_metrics(track, rotation);
    let kind = Kind::of(track);
    let (smooth, bake) = if track.interpolation == Interpolation::Step {
        (None, None)
    } else if rotation {
        let smooth = rotation_smooth(track, &opts.spline);
        let bake = baked
            .then(|| rotation_bake(track, anim_range, opts))
            .flatten();
        (smooth, bake)
    } else {
        match Piecewise::of_track(track, &opts.spline) {
            Some(pw) => {
                let sm = vector_smooth(&pw, kind, &value_min, &value_max);
                let bake = baked
                    .then(|| vector_bake(&pw, kind, anim_range, opts))
                    .flatten();
                (Some(sm), bake)
            }
            None => (None, None),
        }
    };
    ChannelMetrics {
        keys: n,
        time_range,
        spacing,
        value_min,
        value_max,
        source,
        smooth,
        bake,
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn quat_at(values: &[f64], i: usize) -> Quat {
    let mut q = [0.0; 4];
    if let Some(s) = values.get(4 * i..4 * i + 4) {
        q.copy_from_slice(s);
    }
    q
}

/// The angle between two 3-vectors (radians), `atan2(|a × b|, a · b)`: well-conditioned.
fn angle3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let cx = a[1] * b[2] - a[2] * b[1];
    let cy = a[2] * b[0] - a[0] * b[2];
    let cz = a[0] * b[1] - a[1] * b[0];
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    (cx * cx + cy * cy + cz * cz).sqrt().atan2(d)
}

/// The rotation angle between unit quaternions (radians, 0..π).
fn rotation_angle(a: &Quat, b: &Quat) -> f64 {
    2.0 * quat::angle_between(a, b)
}

/// The angular velocity (rad/s, full angle) from `a` to `b` over `dt`.
fn angular_velocity(a: &Quat, b: &Quat, dt: f64) -> [f64; 3] {
    let mut rel = quat::mul(b, &quat::conj(a));
    if rel[3] < 0.0 {
        rel = rel.map(|x| -x);
    }
    quat::log(&rel).map(|x| 2.0 * x / dt)
}

fn source_metrics(track: &Track, rotation: bool) -> SourceMetrics {
    let n = track.len();
    let w = track.width;
    let mut m = SourceMetrics {
        close_keys: track
            .times
            .windows(2)
            .filter(|p| p[1] - p[0] < CLOSE_KEYS)
            .count(),
        constant: (1..n).all(|i| {
            let (k, k0) = (track.key(i), track.key(0));
            k.iter()
                .zip(k0)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * b.abs().max(1.0))
        }),
        ..SourceMetrics::default()
    };
    // Keys as the engine reads them (rotations normalized and aligned).
    let keys: Vec<f64> = (0..n).flat_map(|i| track.key(i).iter().copied()).collect();
    if rotation {
        for i in 0..n {
            let q = quat_at(&keys, i);
            if (quat::dot(&q, &q).sqrt() - 1.0).abs() > UNIT_TOLERANCE {
                m.non_unit_keys += 1;
            }
            if i > 0 && quat::dot(&quat_at(&keys, i - 1), &q) < 0.0 {
                m.sign_flips += 1;
            }
        }
    }
    match track.interpolation {
        Interpolation::Linear if n >= 3 => {
            if rotation {
                let Ok(aligned) = quat::align(&keys) else {
                    return m;
                };
                let rates: Vec<[f64; 3]> = (0..n - 1)
                    .map(|i| {
                        let dt = track.times.get(i + 1).copied().unwrap_or(1.0)
                            - track.times.get(i).copied().unwrap_or(0.0);
                        angular_velocity(&quat_at(&aligned, i), &quat_at(&aligned, i + 1), dt)
                    })
                    .collect();
                let (mut kink, mut turn, mut jump, mut at) = (0.0f64, 0.0f64, 0.0f64, 1);
                for (k, p) in rates.windows(2).enumerate() {
                    let d = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
                    let kd = norm(&d).to_degrees();
                    if kd > kink {
                        kink = kd;
                        at = k + 1;
                    }
                    let (a, b) = (norm(&p[0]), norm(&p[1]));
                    if a > 1e-12 && b > 1e-12 {
                        turn = turn.max(angle3(&p[0], &p[1]).to_degrees());
                    }
                    jump = jump.max((b - a).abs().to_degrees());
                }
                m.max_kink = Some(kink);
                m.max_kink_key = Some(at);
                m.max_turn_deg = Some(turn);
                m.max_speed_jump = Some(jump);
            } else {
                let (mut kink, mut at) = (0.0f64, 1);
                let mut prev: Option<Vec<f64>> = None;
                for i in 0..n - 1 {
                    let dt = track.times.get(i + 1).copied().unwrap_or(1.0)
                        - track.times.get(i).copied().unwrap_or(0.0);
                    let val = |k: usize| keys.get(k).copied().unwrap_or(0.0);
                    let s: Vec<f64> = (0..w)
                        .map(|c| slope(val(i * w + c), val((i + 1) * w + c), dt))
                        .collect();
                    if let Some(p) = &prev {
                        let d: Vec<f64> = s.iter().zip(p).map(|(a, b)| a - b).collect();
                        let k = norm(&d);
                        if k > kink {
                            kink = k;
                            at = i;
                        }
                    }
                    prev = Some(s);
                }
                m.max_kink = Some(kink);
                m.max_kink_key = Some(at);
            }
        }
        Interpolation::Linear => {
            m.max_kink = Some(0.0);
        }
        Interpolation::CubicSpline => {
            for k in 0..n {
                let a = cubic_part(&track.values, w, k, Part::In);
                let b = cubic_part(&track.values, w, k, Part::Out);
                if let (Some(a), Some(b)) = (a, b) {
                    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
                    let gap = norm(&d);
                    let scale = norm(a).max(norm(b)).max(1e-12);
                    // Interior keys only: the end keys' outer tangents are never used.
                    if k > 0 && k + 1 < n && gap > 1e-6 * scale {
                        m.tangent_breaks += 1;
                        m.max_tangent_break = m.max_tangent_break.max(gap);
                    }
                }
            }
        }
        Interpolation::Step => {}
    }
    m
}

fn vector_smooth(pw: &Piecewise, kind: Kind, kmin: &[f64], kmax: &[f64]) -> SmoothMetrics {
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

fn vector_bake(
    pw: &Piecewise,
    kind: Kind,
    anim: (f64, f64),
    opts: &MetricOptions,
) -> Option<BakeMetrics> {
    let (max_error, at_time, samples) = vector_bake_error(pw, kind, anim, opts.fps)?;
    let min_fps = lowest_fps(opts.tolerance, |fps| {
        vector_bake_error(pw, kind, anim, fps).map(|r| r.0)
    });
    Some(BakeMetrics {
        fps: opts.fps,
        samples,
        max_error,
        at_time,
        min_fps,
        tolerance: opts.tolerance,
    })
}

/// The lowest whole fps in 1..=MAX_FPS whose measured error is within `tol`, searched
/// upward from 1 fps.
///
/// The chord error of a smooth curve sampled every `h` falls as `h²` (`h² max|p''| / 8` for a
/// parabola), so from a failing `fps` the search jumps to `fps · sqrt(error / tol)`, which
/// lands on the answer for such curves and short of it where the error falls more slowly
/// (a track that stops between two samples costs `O(h)`); it never jumps past an fps whose
/// error it has not measured as too large by that law. The result does not depend on `--fps`;
/// every fps it reports was measured.
fn lowest_fps(tol: f64, error: impl Fn(f64) -> Option<f64>) -> Option<u32> {
    let mut f = 1u32;
    for _ in 0..64 {
        let e = error(f as f64)?;
        if e <= tol {
            return Some(f);
        }
        if f == MAX_FPS || tol.is_nan() || tol <= 0.0 {
            return None;
        }
        let jump = (f as f64 * (e / tol).sqrt()).floor();
        let next = if jump.is_finite() {
            jump.min(MAX_FPS as f64) as u32
        } else {
            MAX_FPS
        };
        f = next.max(f + 1).min(MAX_FPS);
    }
    None
}

fn rotation_smooth(track: &Track, opts: &SplineOptions) -> Option<SmoothMetrics> {
    let (c, _) = curve(track, opts).ok()?;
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
            vel.clear();
            vel.extend(q.windows(2).map(|p| angular_velocity(&p[0], &p[1], h)));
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
    Some(m)
}

/// The rotation bake error at `fps`: the largest angle between the slerp of neighbouring
/// baked samples and the curve. Inside each grid interval it is measured where a chord strays
/// most: at a quarter, half and three quarters of it (the smooth pieces' extremes), and at
/// every key time and domain end inside it (where the curve bends or stops).
fn rotation_bake_error(
    c: &dyn Curve,
    key_times: &[f64],
    anim: (f64, f64),
    fps: f64,
) -> Option<(f64, f64, usize)> {
    let g = grid(anim.0, anim.1, fps).ok()?;
    let mut baked = vec![0f32; g.eval.len() * 4];
    c.sample_grid(&g.eval, &mut baked);
    let (d0, d1) = c.domain();
    // Probe times, ascending, each with its interval's index.
    let mut probes: Vec<(usize, f64)> = Vec::with_capacity(g.eval.len() * 3 + key_times.len());
    let mut k = 0;
    for (j, p) in g.eval.windows(2).enumerate() {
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
        // The quarters and the key times inside, merged in order (a quarter first on a tie).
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
    let times: Vec<f64> = probes.iter().map(|p| p.1).collect();
    let mut truth = vec![0f32; times.len() * 4];
    c.sample_grid(&times, &mut truth);
    let (mut worst, mut at) = (0.0f64, anim.0);
    // The baked pair of the interval of the previous probe.
    let mut pair: Option<(usize, Quat, Quat)> = None;
    for (n, &(j, t)) in probes.iter().enumerate() {
        let (Some(&ta), Some(&tb)) = (g.eval.get(j - 1), g.eval.get(j)) else {
            continue;
        };
        let (qa, qb) = match pair {
            Some((pj, qa, qb)) if pj == j => (qa, qb),
            _ => {
                let qa = quat::normalized(&quat_at_f32(&baked, j - 1))?;
                let qb = quat::normalized(&quat_at_f32(&baked, j))?;
                // What an engine plays: slerp along the shortest path.
                let qb = if quat::dot(&qa, &qb) < 0.0 {
                    qb.map(|x| -x)
                } else {
                    qb
                };
                pair = Some((j, qa, qb));
                (qa, qb)
            }
        };
        let played = quat::slerp(&qa, &qb, (t - ta) / (tb - ta));
        let Some(q) = quat::normalized(&quat_at_f32(&truth, n)) else {
            continue;
        };
        let err = rotation_angle(&played, &q).to_degrees();
        if err > worst {
            worst = err;
            at = t;
        }
    }
    Some((worst, at, g.eval.len()))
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

fn rotation_bake(track: &Track, anim: (f64, f64), opts: &MetricOptions) -> Option<BakeMetrics> {
    let (c, _) = curve(track, &opts.spline).ok()?;
    let (max_error, at_time, samples) =
        rotation_bake_error(c.as_ref(), &track.times, anim, opts.fps)?;
    let min_fps = lowest_fps(opts.tolerance, |fps| {
        rotation_bake_error(c.as_ref(), &track.times, anim, fps).map(|r| r.0)
    });
    Some(BakeMetrics {
        fps: opts.fps,
        samples,
        max_error,
        at_time,
        min_fps,
        tolerance: opts.tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{Ends, Overshoot};

    fn track(
        path: TargetPath,
        interp: Interpolation,
        times: &[f64],
        width: usize,
        values: &[f64],
    ) -> Track {
        Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: Some(0),
            path,
            interpolation: interp,
            times: times.to_vec(),
            width,
            values: values.to_vec(),
        }
    }

    fn opts(overshoot: Overshoot, fps: f64) -> MetricOptions {
        MetricOptions {
            spline: SplineOptions {
                overshoot,
                ends: Ends::Reflect,
                ..Default::default()
            },
            fps,
            tolerance: 1e-3,
        }
    }

    #[test]
    fn a_straight_line_has_no_kink_no_overshoot_no_bake_error() {
        let times = [0.0, 0.3, 1.0, 1.7, 2.0];
        let values: Vec<f64> = times.iter().flat_map(|t| [2.0 * t, -t, 0.5]).collect();
        let t = track(
            TargetPath::Translation,
            Interpolation::Linear,
            &times,
            3,
            &values,
        );
        let m = measure(&t, (0.0, 2.0), true, &opts(Overshoot::Allow, 30.0));
        assert!(m.source.max_kink.unwrap() < 1e-12);
        let sm = m.smooth.unwrap();
        assert!(sm.overshoot.unwrap() < 1e-12);
        assert!(sm.peak_acceleration < 1e-9);
        let b = m.bake.unwrap();
        assert!(b.max_error < 1e-6, "{}", b.max_error);
        assert_eq!(b.min_fps, Some(1));
    }

    #[test]
    fn ramp_into_hold_overshoots_only_when_allowed() {
        // vectors.json "ramp_hold_allow": the curve peaks at 3.2727... at t = 0.6.
        let times = [0.0, 0.1, 1.1, 1.2];
        let values = [0.0, 1.0, 1.0, 0.0];
        let t = track(
            TargetPath::Pointer("/x/y".into()),
            Interpolation::Linear,
            &times,
            1,
            &values,
        );
        let allow = measure(&t, (0.0, 1.2), true, &opts(Overshoot::Allow, 30.0));
        let sm = allow.smooth.unwrap();
        assert!(
            (sm.overshoot.unwrap() - 2.27272727273).abs() < 1e-9,
            "{:?}",
            sm.overshoot
        );
        assert!((sm.overshoot_share.unwrap() - 2.27272727273).abs() < 1e-9);
        let clamp = measure(&t, (0.0, 1.2), true, &opts(Overshoot::Clamp, 30.0));
        assert_eq!(clamp.smooth.unwrap().overshoot, Some(0.0));
    }

    #[test]
    fn weights_leaving_unit_interval_are_flagged() {
        let times = [0.0, 0.1, 1.1, 1.2];
        let values = [0.0, 1.0, 1.0, 0.0];
        let t = track(
            TargetPath::Weights,
            Interpolation::Linear,
            &times,
            1,
            &values,
        );
        let allow = measure(&t, (0.0, 1.2), true, &opts(Overshoot::Allow, 30.0));
        assert!(allow.smooth.unwrap().leaves_unit_interval);
        let clamp = measure(&t, (0.0, 1.2), true, &opts(Overshoot::Clamp, 30.0));
        assert!(!clamp.smooth.unwrap().leaves_unit_interval);
    }

    #[test]
    fn a_constant_rate_spin_has_no_kink() {
        // 30° per key about z, keys 0.5 s apart: ω = 60°/s throughout.
        let times = [0.0, 0.5, 1.0, 1.5, 2.0];
        let values: Vec<f64> = (0..5)
            .flat_map(|k| {
                let half = (30.0f64 * k as f64).to_radians() / 2.0;
                [0.0, 0.0, half.sin(), half.cos()]
            })
            .collect();
        let t = track(
            TargetPath::Rotation,
            Interpolation::Linear,
            &times,
            4,
            &values,
        );
        let m = measure(&t, (0.0, 2.0), true, &opts(Overshoot::Clamp, 30.0));
        assert!(m.source.max_kink.unwrap() < 1e-9, "{:?}", m.source.max_kink);
        assert!(m.source.max_turn_deg.unwrap() < 1e-9);
        assert!(m.source.max_speed_jump.unwrap() < 1e-9);
        // A constant-rate spin stays one: the bake error is slerp's, i.e. none.
        assert!(m.bake.unwrap().max_error < 1e-4);
        assert!(m.smooth.unwrap().peak_acceleration < 1e-3);
    }

    #[test]
    fn the_bake_error_of_a_parabola_is_h_squared_f2_over_8() {
        // CUBICSPLINE reproducing f(t) = 3 t² on [0, 2] exactly: f'' = 6.
        let f = |t: f64| 3.0 * t * t;
        let df = |t: f64| 6.0 * t;
        let times = [0.0, 1.0, 2.0];
        let mut values = Vec::new();
        for &t in &times {
            values.extend([df(t), 0.0, 0.0, f(t), 0.0, 0.0, df(t), 0.0, 0.0]);
        }
        let t = track(
            TargetPath::Translation,
            Interpolation::CubicSpline,
            &times,
            3,
            &values,
        );
        for fps in [10.0, 24.0, 30.0] {
            let m = measure(&t, (0.0, 2.0), true, &opts(Overshoot::Clamp, fps));
            let h = 1.0 / fps;
            let want = h * h * 6.0 / 8.0;
            let got = m.bake.unwrap().max_error;
            // f32 storage of values up to 12 adds at most ~1e-6.
            assert!((got - want).abs() < 2e-6, "fps {fps}: {got} vs {want}");
        }
        // Lowest fps for 1e-3: h² · 6 / 8 <= 1e-3  =>  fps >= 27.4 (the grid's last interval
        // may be shorter, never longer).
        let m = measure(&t, (0.0, 2.0), true, &opts(Overshoot::Clamp, 30.0));
        assert_eq!(m.bake.unwrap().min_fps, Some(28));
    }

    #[test]
    fn linear_kinks_are_slope_jumps() {
        let t = track(
            TargetPath::Translation,
            Interpolation::Linear,
            &[0.0, 1.0, 2.0],
            3,
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0, 0.0],
        );
        let m = measure(&t, (0.0, 2.0), true, &opts(Overshoot::Clamp, 30.0));
        // S0 = (1,0,0), S1 = (0,2,0): |S1 - S0| = √5.
        assert!((m.source.max_kink.unwrap() - 5f64.sqrt()).abs() < 1e-12);
        assert_eq!(m.source.max_kink_key, Some(1));
    }

    #[test]
    fn sign_flips_and_close_keys_are_counted() {
        let v = [
            0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, -0.1, -0.995,
        ];
        let t = track(
            TargetPath::Rotation,
            Interpolation::Linear,
            &[0.0, 0.0005, 1.0],
            4,
            &v,
        );
        let m = measure(&t, (0.0, 1.0), true, &opts(Overshoot::Clamp, 30.0));
        assert_eq!(m.source.sign_flips, 1);
        assert_eq!(m.source.close_keys, 1);
    }

    #[test]
    fn step_tracks_are_not_smoothed_or_baked() {
        let t = track(
            TargetPath::Scale,
            Interpolation::Step,
            &[0.0, 1.0],
            3,
            &[1.0; 6],
        );
        let m = measure(&t, (0.0, 1.0), false, &opts(Overshoot::Clamp, 30.0));
        assert!(m.smooth.is_none() && m.bake.is_none());
        assert!(m.source.constant);
    }
}
