//! Per-channel metrics: the source as an engine plays it, the smoothed curve, and the bake.
//!
//! This file has what is measured ([`ChannelMetrics`] and its parts, the units of each
//! field) and [`measure`], which dispatches by track kind: the source metrics are in
//! `source.rs`; vector tracks use the closed forms of [`cubic`](super::cubic) (exact
//! extremes, exact chord error between samples, `vector.rs`); rotation curves have no
//! closed form for these quantities: each segment is sampled at a few points and
//! differentiated through their interpolating polynomial ([`chebyshev`](super::chebyshev),
//! `rotation.rs`), which the doc of each field says.

mod rotation;
mod search;
mod source;
mod vector;

use super::curves::Curves;
use super::written::{written_key, Written};
use crate::options::SplineOptions;
use crate::spline::quat::{self, Quat};
use crate::track::pointer::{lookup, Lookup};
use crate::track::{Interpolation, TargetPath, Track};
use rotation::{rotation_bake, rotation_smooth};
use search::{lowest_fps, measure_at, IntervalError};
use source::source_metrics;
use vector::{vector_bake, vector_smooth};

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
            // A pointer by its Object Model property: a texture transform's `scale` is no
            // node scale.
            TargetPath::Pointer(p) => match lookup(p) {
                Lookup::Known(prop) => match prop.template {
                    "/nodes/{}/translation" => Kind::Translation,
                    "/nodes/{}/scale" => Kind::Scale,
                    "/nodes/{}/weights"
                    | "/meshes/{}/weights"
                    | "/nodes/{}/weights/{}"
                    | "/meshes/{}/weights/{}" => Kind::Weights,
                    _ => Kind::Other,
                },
                _ => Kind::Other,
            },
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
    /// The largest |second derivative| (units/s², vectors exact; for rotations the angular
    /// acceleration in degrees/s², the largest at each segment's Chebyshev–Lobatto nodes,
    /// its ends among them).
    pub peak_acceleration: f64,
    /// The largest jump of the second derivative at a key (Catmull-Rom is C1, not C2;
    /// rotations: of the angular acceleration, from each side's value at the key).
    pub max_c2_jump: f64,
    /// `∫ |p'''(t)|² dt` over the curve (units²/s⁵; degrees²/s⁵ for rotations, the integral
    /// of each segment's interpolant by Clenshaw–Curtis on its nodes).
    pub jerk_integral: f64,
    /// A pointer property held in its range ([`crate::track::Track::value_range`]): `None`
    /// when the range clamp never moves the curve; otherwise the largest jump of the written
    /// curve's velocity (units/s) where a component comes onto its bound or leaves it.
    pub range_kink: Option<f64>,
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
    /// The samples a `--reduce` bake at `fps` and the inspect tolerances would keep (of
    /// `samples`; a constant counts 1), [`crate::reduce::kept_samples`]; `None` until set.
    pub reduce_kept: Option<usize>,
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
    measure_with(&Curves::new(track, &opts.spline), anim_range, baked, opts)
}

/// [`measure`] on the curves of `curves` (built under `opts.spline`), which other readers of
/// the same channel may share.
pub fn measure_with(
    curves: &Curves,
    anim_range: (f64, f64),
    baked: bool,
    opts: &MetricOptions,
) -> ChannelMetrics {
    let track = curves.track();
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
    // The keys as written: a pointer property's held in its range (the clamp is monotone,
    // so the clamped extremes are the extremes of the clamped keys).
    let (value_min, value_max) = (
        written_key(track, &value_min),
        written_key(track, &value_max),
    );
    let rotation = track.is_rotation();
    let source = source_metrics(track, rotation);
    let kind = Kind::of(track);
    let (smooth, bake) = if track.interpolation == Interpolation::Step {
        (None, None)
    } else if rotation {
        // One curve for both: the one the bake builds.
        match curves.curve() {
            Some(c) => {
                let (smooth, interp) = rotation_smooth(c, track);
                let bake = baked
                    .then(|| rotation_bake(c, track, &interp, anim_range, opts))
                    .flatten();
                (Some(smooth), bake)
            }
            None => (None, None),
        }
    } else {
        // The curve the bake writes: the smooth curve, held in a pointer property's range.
        match curves.written() {
            Some(Written {
                curve: pw,
                range_kink,
            }) => {
                let mut sm = vector_smooth(pw, kind, &value_min, &value_max);
                sm.range_kink = *range_kink;
                let bake = baked
                    .then(|| vector_bake(pw, kind, anim_range, opts))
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

/// `|v|`.
pub(super) fn norm(v: &[f64]) -> f64 {
    norm_of(v.iter().copied())
}

/// `|v|` of the components `v` (the sum in their order), for a vector not stored.
pub(super) fn norm_of(v: impl Iterator<Item = f64>) -> f64 {
    v.map(|x| x * x).sum::<f64>().sqrt()
}

/// Key `i` of 4-wide `values` (zeros past the end).
pub(super) fn quat_at(values: &[f64], i: usize) -> Quat {
    let mut q = [0.0; 4];
    if let Some(s) = values.get(4 * i..4 * i + 4) {
        q.copy_from_slice(s);
    }
    q
}

/// The angular velocity (rad/s, full angle) from `a` to `b` over `dt`.
pub(super) fn angular_velocity(a: &Quat, b: &Quat, dt: f64) -> [f64; 3] {
    let rel = relative(a, b);
    velocity_of(quat::log(&rel), dt)
}

/// `b a⁻¹` in the hemisphere of `w >= 0`: the step of [`angular_velocity`] before its log.
#[inline(always)]
fn relative(a: &Quat, b: &Quat) -> Quat {
    let rel = quat::mul(b, &quat::conj(a));
    if rel[3] < 0.0 {
        rel.map(|x| -x)
    } else {
        rel
    }
}

/// The step of [`angular_velocity`] after the log `log` of the relative rotation.
#[inline(always)]
fn velocity_of(log: [f64; 3], dt: f64) -> [f64; 3] {
    log.map(|x| 2.0 * x / dt)
}

/// The bake's metrics at `opts.fps` of the error `e` on the grids of `anim`, and the lowest
/// fps whose error is within `opts.tolerance` (searched from where the error at `opts.fps`
/// is largest).
fn bake_metrics(
    opts: &MetricOptions,
    e: &impl IntervalError,
    anim: (f64, f64),
) -> Option<BakeMetrics> {
    let m = measure_at(e, anim, opts.fps)?;
    let min_fps = lowest_fps(e, anim, opts.tolerance, m.hot, &m.profile);
    Some(BakeMetrics {
        fps: opts.fps,
        samples: m.samples,
        max_error: m.max_error,
        at_time: m.at_time,
        min_fps,
        tolerance: opts.tolerance,
        reduce_kept: None,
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
        Track::keyed(path, interp, width, times.to_vec(), values.to_vec())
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

    /// A pointer is measured in its property's units: a node rotation through a pointer in
    /// degrees, a node translation in units, a texture transform's `scale` as a plain value.
    #[test]
    fn pointer_kinds_follow_the_object_model() {
        let kind = |p: &str, width: usize| {
            let values = vec![0.0; width];
            Kind::of(&track(
                TargetPath::Pointer(p.into()),
                Interpolation::Linear,
                &[0.0],
                width,
                &values,
            ))
        };
        assert_eq!(kind("/nodes/2/rotation", 4), Kind::Rotation);
        assert_eq!(kind("/nodes/2/translation", 3), Kind::Translation);
        assert_eq!(kind("/nodes/2/scale", 3), Kind::Scale);
        assert_eq!(kind("/meshes/0/weights", 2), Kind::Weights);
        let tex =
            "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform";
        assert_eq!(kind(&format!("{tex}/scale"), 2), Kind::Other);
        assert_eq!(kind(&format!("{tex}/rotation"), 1), Kind::Other);
        assert_eq!(kind("/extensions/EXT_x/lights/0/rotation", 4), Kind::Other);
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
