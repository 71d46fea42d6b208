//! Curves made from tracks: the baking math of SPLINES.md.
//!
//! [`curve`] turns a [`Track`] into a boxed [`Curve`] by its interpolation and the options:
//! LINEAR keys are smoothed ([`smooth`]: vector Catmull-Rom, spherical log Catmull-Rom or
//! componentwise rotations) or kept (lerp / slerp); CUBICSPLINE is evaluated exactly; STEP
//! holds. The smoothed splines are public types ([`VectorSpline`], [`RotationSpline`]) so
//! closed-form metrics can read their key tangents, rates and control points.
//!
//! Files: `tangents.rs` (tangent rules), `hermite.rs` (Hermite segments), `vector.rs` (the
//! vector spline), `vector_grid.rs` (its one-pass bake), `walk.rs` (the one-pass grid walk),
//! `quat.rs` (quaternion math), `log_segment.rs` (the log rotation spline's rules, one
//! segment), `rotation.rs` (rotation curves), `log_grid.rs` (bulk sampling of the log
//! rotation spline), `cubic.rs` (CUBICSPLINE), `linear.rs` (lerp, hold), `locate.rs`
//! (segment search), `in_range.rs` (the curve held in a pointer property's range, as the
//! bake writes it: [`written_curve`]). What exists only for speed (blocks of lanes, polynomial
//! trigonometry, the choice of vector instructions) is `crate::kernels`'s, and no code here
//! is `unsafe`.

pub mod cubic;
pub mod hermite;
mod in_range;
pub mod linear;
mod locate;
mod log_grid;
mod log_segment;
pub mod quat;
pub mod rotation;
pub mod tangents;
pub mod vector;
mod vector_grid;
mod walk;

use std::borrow::Cow;

pub use in_range::written_curve;
pub use rotation::{componentwise_spline, is_cyclic_rotation, RotationSpline};
pub use vector::{is_cyclic, VectorSpline};

use crate::error::{Code, Error, Result, Warning};
use crate::options::{Ends, LinearMode, RotationMode, SplineOptions};
use crate::track::{Interpolation, Track};

/// A curve over a time domain with `width` components, in the vocabulary of bevy_math's
/// curve API: a `domain`, `sample_clamped` and a bulk `sample_grid`.
pub trait Curve: Send + Sync {
    /// Components per sample (3 for translation, 4 for rotation, N for weights).
    fn width(&self) -> usize;
    /// First and last key time.
    fn domain(&self) -> (f64, f64);
    /// The value at `t`; before the domain the first key's value, after it the last key's.
    /// `out.len() == width()`.
    fn sample_clamped(&self, t: f64, out: &mut [f64]);
    /// Sample at ascending `times` into `out` (`times.len() * width()` floats), walking the
    /// segments forward instead of searching per sample; no allocation per sample.
    fn sample_grid(&self, times: &[f64], out: &mut [f32]);
    /// [`Curve::sample_clamped`] at each of `times` (any order) into `out`
    /// (`times.len() * width()` numbers), in bulk: the same f64 values, for measurements
    /// that sample densely. Curves with a faster bulk path override it.
    fn sample_many(&self, times: &[f64], out: &mut [f64]) {
        sample_each(self, times, out)
    }
}

/// [`Curve::sample_many`] by [`Curve::sample_clamped`] at each time.
fn sample_each<C: Curve + ?Sized>(curve: &C, times: &[f64], out: &mut [f64]) {
    for (&t, o) in times.iter().zip(out.chunks_exact_mut(curve.width().max(1))) {
        curve.sample_clamped(t, o);
    }
}

/// The curve a track becomes under `opts`, plus any warnings (e.g. `loop` on a non-cyclic track).
///
/// Errors are located at the track's sampler (`animations[a].samplers[s].input` / `.output`).
pub fn curve(track: &Track, opts: &SplineOptions) -> Result<(Box<dyn Curve>, Vec<Warning>)> {
    let place = track.place();
    let rot = track.is_rotation();
    let boxed: Box<dyn Curve> = match track.interpolation {
        Interpolation::Step => Box::new(
            linear::Hold::new(&track.times, &track.values, track.width)
                .map_err(|e| e.at(&place))?,
        ),
        Interpolation::CubicSpline => {
            cubic::cubic_curve(&track.times, &track.values, track.width, rot)
                .map_err(|e| e.at(&place))?
        }
        Interpolation::Linear => match opts.linear {
            LinearMode::Keep if rot => Box::new(
                rotation::Slerp::new(&track.times, &track.values).map_err(|e| e.at(&place))?,
            ),
            LinearMode::Keep => Box::new(
                linear::lerp_curve(&track.times, &track.values, track.width)
                    .map_err(|e| e.at(&place))?,
            ),
            LinearMode::Smooth => {
                let (spline, warnings) = smooth(track, opts)?;
                return Ok((Box::new(spline), warnings));
            }
        },
    };
    Ok((boxed, Vec::new()))
}

/// A smoothed track: what `--linear smooth` makes of a track's keys.
#[derive(Debug, Clone, PartialEq)]
pub enum Spline {
    /// Vector Catmull-Rom, every component its own 1-D spline.
    Vector(VectorSpline),
    /// Spherical Catmull-Rom of a rotation (`--rotation log`).
    Rotation(RotationSpline),
    /// The vector rules on the aligned x y z w of a rotation, normalized on evaluation
    /// (`--rotation componentwise`); the [`VectorSpline`] is the unnormalized curve.
    Componentwise(VectorSpline),
}

impl Spline {
    /// The end condition in effect (`Loop` on a non-cyclic track became `Reflect`).
    pub fn ends(&self) -> Ends {
        match self {
            Spline::Vector(s) | Spline::Componentwise(s) => s.ends(),
            Spline::Rotation(s) => s.ends(),
        }
    }
}

impl Curve for Spline {
    fn width(&self) -> usize {
        match self {
            Spline::Vector(s) => s.width(),
            Spline::Rotation(_) | Spline::Componentwise(_) => 4,
        }
    }
    fn domain(&self) -> (f64, f64) {
        match self {
            Spline::Vector(s) | Spline::Componentwise(s) => domain_of(s.times()),
            Spline::Rotation(s) => domain_of(s.times()),
        }
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        match self {
            Spline::Vector(s) => s.sample_clamped(t, out),
            Spline::Rotation(s) => s.sample_clamped(t, out),
            Spline::Componentwise(s) => rotation::unit_sample_clamped(s.hermite(), t, out),
        }
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        match self {
            Spline::Vector(s) => s.sample_grid(times, out),
            Spline::Rotation(s) => s.sample_grid(times, out),
            Spline::Componentwise(s) => rotation::unit_sample_grid(s.hermite(), times, out),
        }
    }
    fn sample_many(&self, times: &[f64], out: &mut [f64]) {
        match self {
            Spline::Rotation(s) => s.sample_many(times, out),
            _ => sample_each(self, times, out),
        }
    }
}

/// The smoothed spline of a track's keys under `opts` (`ends`, `overshoot`, `rotation`;
/// `linear` is not consulted), whatever its interpolation: for CUBICSPLINE the value
/// elements are the keys. Rotation tracks (`track.is_rotation()`) become
/// [`Spline::Rotation`] or [`Spline::Componentwise`], all others [`Spline::Vector`].
/// Warns (at the sampler) when `loop` falls back to `reflect`.
pub fn smooth(track: &Track, opts: &SplineOptions) -> Result<(Spline, Vec<Warning>)> {
    let place = track.place();
    let keys = key_values(track).map_err(|e| e.at(&place))?;
    let spline = if track.is_rotation() {
        match opts.rotation {
            RotationMode::Log => Spline::Rotation(
                RotationSpline::new(&track.times, &keys, opts.ends, opts.overshoot)
                    .map_err(|e| e.at(&place))?,
            ),
            RotationMode::Componentwise => Spline::Componentwise(
                componentwise_spline(&track.times, &keys, opts.ends, opts.overshoot)
                    .map_err(|e| e.at(&place))?,
            ),
        }
    } else {
        Spline::Vector(
            VectorSpline::new(&track.times, &keys, track.width, opts.ends, opts.overshoot)
                .map_err(|e| e.at(&place))?,
        )
    };
    let kind = match &spline {
        Spline::Rotation(_) => NOT_CYCLIC_LOG,
        Spline::Componentwise(_) => NOT_CYCLIC_COMPONENTWISE,
        Spline::Vector(_) => NOT_CYCLIC_VECTOR,
    };
    let warnings = loop_warning(track, opts, spline.ends(), kind, place);
    Ok((spline, warnings))
}

/// Why `loop` fell back to `reflect` on a track of 3 or more keys, per kind of spline.
const NOT_CYCLIC_LOG: &str = "its last key is not its first (within 1e-5, up to sign)";
const NOT_CYCLIC_COMPONENTWISE: &str =
    "its aligned last key is not its first with the same sign (within 1e-5)";
const NOT_CYCLIC_VECTOR: &str = "its last key is not its first (within 1e-5)";

/// The warning of [`smooth`] when `loop` fell back to `reflect` (`kind`: why, for n >= 3).
fn loop_warning(
    track: &Track,
    opts: &SplineOptions,
    ends: Ends,
    kind: &str,
    place: String,
) -> Vec<Warning> {
    if opts.ends == Ends::Loop && ends != Ends::Loop && track.len() >= 2 {
        let why = if track.len() < 3 {
            "it has fewer than 3 keys"
        } else {
            kind
        };
        vec![Warning::new(
            Code::LoopEndsDiffer,
            place,
            format!("--ends loop: the track is not cyclic ({why}); its ends use reflect"),
        )]
    } else {
        Vec::new()
    }
}

/// The samples of `track`'s curve under `opts` at ascending `times` (f32, `times.len() *
/// width`), with [`curve`]'s warnings and errors: the same numbers as
/// `curve(track, opts)?.0.sample_grid(times, ..)`, but a smoothed vector track, a
/// smoothed rotation and a CUBICSPLINE track are baked in one pass without building
/// their curve (`vector_grid::vector_grid`, `log_grid::log_grid`).
pub fn sample_grid(
    track: &Track,
    opts: &SplineOptions,
    times: &[f64],
) -> Result<(Vec<f32>, usize, Vec<Warning>)> {
    let width = grid_width(track);
    let mut values = vec![0f32; times.len().saturating_mul(width)];
    let warnings = sample_grid_into(track, opts, times, &mut values)?;
    Ok((values, width, warnings))
}

/// The width of [`sample_grid`]'s samples of `track`: 4 for a rotation, else the track's.
pub fn grid_width(track: &Track) -> usize {
    if track.is_rotation() {
        4
    } else {
        track.width
    }
}

/// [`sample_grid`] into `out`, which has room for exactly `times.len() *`
/// [`grid_width`]`(track)` floats (the bake hands each track its run of one shared block).
pub fn sample_grid_into(
    track: &Track,
    opts: &SplineOptions,
    times: &[f64],
    out: &mut [f32],
) -> Result<Vec<Warning>> {
    let width = grid_width(track);
    if Some(out.len()) != times.len().checked_mul(width) {
        return Err(Error::new(
            Code::Internal,
            track.place(),
            format!(
                "internal: {} floats of room for {} times of width {width}",
                out.len(),
                times.len()
            ),
        ));
    }
    let smoothed =
        track.interpolation == Interpolation::Linear && opts.linear == LinearMode::Smooth;
    if smoothed && track.is_rotation() && opts.rotation == RotationMode::Log {
        // One pass: each segment built when the grid reaches it.
        let place = track.place();
        let (keys, ends, overshoot) = (&track.values, opts.ends, opts.overshoot);
        let ends = log_grid::log_grid(&track.times, keys, ends, overshoot, times, out)
            .map_err(|e| e.at(&place))?;
        return Ok(loop_warning(track, opts, ends, NOT_CYCLIC_LOG, place));
    }
    if smoothed {
        // Componentwise rotations and vector tracks: one pass without building the spline.
        let place = track.place();
        let rot = track.is_rotation();
        let kind = if rot {
            NOT_CYCLIC_COMPONENTWISE
        } else {
            NOT_CYCLIC_VECTOR
        };
        let (keys, ends, overshoot) = (&track.values, opts.ends, opts.overshoot);
        let ends = if rot {
            rotation::componentwise_grid(&track.times, keys, ends, overshoot, times, out)
        } else {
            vector_grid::vector_grid(&track.times, keys, width, ends, overshoot, times, out)
        }
        .map_err(|e| e.at(&place))?;
        return Ok(loop_warning(track, opts, ends, kind, place));
    }
    if track.interpolation == Interpolation::CubicSpline {
        // One pass too: the segments' coefficients as the walk enters them.
        let place = track.place();
        let rot = track.is_rotation();
        cubic::cubic_grid(&track.times, &track.values, width, rot, times, out)
            .map_err(|e| e.at(&place))?;
        return Ok(Vec::new());
    }
    // `--linear keep` (lerp / slerp) and STEP: the curve itself.
    let (c, w) = curve(track, opts)?;
    if c.width() != width {
        return Err(Error::new(
            Code::Internal,
            track.place(),
            format!("internal: a curve of width {} for width {width}", c.width()),
        ));
    }
    c.sample_grid(times, out);
    Ok(w)
}

/// The vector spline of a (non-rotation) track's keys: [`smooth`] for inspect's
/// closed-form metrics. A rotation track is refused (use [`rotation_spline`]).
pub fn vector_spline(track: &Track, opts: &SplineOptions) -> Result<(VectorSpline, Vec<Warning>)> {
    if track.is_rotation() {
        return Err(Error::usage(
            Code::WrongTrackKind,
            format!("{}: a rotation track has no vector spline", track.place()),
        ));
    }
    match smooth(track, opts)? {
        (Spline::Vector(s), w) => Ok((s, w)),
        _ => Err(Error::usage(Code::WrongTrackKind, "not a vector track")),
    }
}

/// The spherical log spline of a rotation track's keys (whatever `opts.rotation` says),
/// for inspect's closed-form metrics. A non-rotation track is refused.
pub fn rotation_spline(
    track: &Track,
    opts: &SplineOptions,
) -> Result<(RotationSpline, Vec<Warning>)> {
    if !track.is_rotation() {
        return Err(Error::usage(
            Code::WrongTrackKind,
            format!("{}: not a rotation track", track.place()),
        ));
    }
    let log = SplineOptions {
        rotation: RotationMode::Log,
        ..*opts
    };
    match smooth(track, &log)? {
        (Spline::Rotation(s), w) => Ok((s, w)),
        _ => Err(Error::usage(Code::WrongTrackKind, "not a rotation track")),
    }
}

/// A track's key values (`n width`): the values as stored, or for CUBICSPLINE the value
/// elements between the tangents.
fn key_values(track: &Track) -> Result<Cow<'_, [f64]>> {
    match track.interpolation {
        Interpolation::CubicSpline => {
            check_keys(&track.times, &track.values, track.width, 3)?;
            let w = track.width;
            Ok(Cow::Owned(
                track
                    .values
                    .chunks_exact(3 * w)
                    .flat_map(|k| k[w..2 * w].iter().copied())
                    .collect(),
            ))
        }
        _ => Ok(Cow::Borrowed(&track.values)),
    }
}

/// The `(first, last)` time of strictly increasing `times` (`(0, 0)` when empty).
pub(crate) fn domain_of(times: &[f64]) -> (f64, f64) {
    match (times.first(), times.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 0.0),
    }
}

/// Check what every constructor relies on: at least one key, `width >= 1`, finite and
/// strictly increasing times, `values.len() == n * width * per_key`, finite values.
/// Errors are `Input` at `input` or `output`, for the caller to prefix with the sampler.
pub(crate) fn check_keys(
    times: &[f64],
    values: &[f64],
    width: usize,
    per_key: usize,
) -> Result<()> {
    let n = times.len();
    if n == 0 {
        return Err(Error::new(Code::NoKeys, "input", "the sampler has no keys"));
    }
    if width == 0 {
        return Err(Error::new(
            Code::NoKeys,
            "output",
            "the values have no components",
        ));
    }
    // The fast scans answer for good keys; the loops below name the first bad one.
    if !crate::scan::increasing_finite(times) {
        for (i, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(Error::new(
                    Code::TimeNotFinite,
                    "input",
                    format!("key time {i} is not finite"),
                ));
            }
            if i > 0 && t <= times[i - 1] {
                return Err(Error::new(
                    Code::TimesNotIncreasing,
                    "input",
                    format!("times are not strictly increasing (key {i})"),
                ));
            }
        }
    }
    let want = n.checked_mul(width).and_then(|x| x.checked_mul(per_key));
    if want != Some(values.len()) {
        let each = if per_key == 3 {
            " × 3 (in-tangent, value, out-tangent)"
        } else {
            ""
        };
        let want = want.map_or_else(|| "too many".to_string(), |w| w.to_string());
        return Err(Error::new(
            Code::OutputCountMismatch,
            "output",
            format!(
                "expected {want} values ({n} keys × {width} components{each}), found {}",
                values.len()
            ),
        ));
    }
    if crate::scan::all_finite(values) {
        return Ok(());
    }
    if let Some(j) = values.iter().position(|v| !v.is_finite()) {
        return Err(Error::new(
            Code::ValueNotFinite,
            "output",
            format!(
                "value {} of key {} is not finite",
                j % width,
                j / (width * per_key)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
