//! The options that shape a bake, shared by `bake`, `inspect` and `plot`, and the rule on
//! their one number (`fps`).
//!
//! With the `cli` feature the enums are also clap's `ValueEnum`s, so the command line parses
//! straight into them: the `--ends`, `--overshoot`, `--rotation` and `--linear` values are the
//! variant names in kebab case, the `--format` values [`crate::OutputFormat::name`]. A
//! variant's doc comment is also its help in `--help`, so it is written for the user of the
//! command line first (its first line is what the value list shows).

use crate::error::{Code, Error, Result};

/// Refuses a grid rate outside (0, 1000] samples per second (NaN and infinities included),
/// as a usage error naming `--fps`.
pub fn check_fps(fps: f64) -> Result<()> {
    if fps.is_finite() && fps > 0.0 && fps <= 1000.0 {
        Ok(())
    } else {
        Err(Error::usage(
            Code::InvalidOption,
            format!("--fps {fps} is outside (0, 1000]"),
        ))
    }
}

/// The grid rate of a bake (`--fps`): a fixed rate, or each animation's own key rate.
///
/// Parsed from the command line as a number or `source`; [`Fps::check`] holds a rate to
/// (0, 1000].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fps {
    /// This many samples per second for every animation.
    Rate(f64),
    /// Per animation, the rate of the regular grid its keys lie on
    /// ([`crate::grid::source_rate`]), so every key is a sample; where they lie on none,
    /// [`FALLBACK_FPS`] with a warning (`NO_REGULAR_KEY_RATE`).
    Source,
}

/// The rate `--fps source` falls back to for an animation whose keys lie on no regular grid,
/// and the default `--fps`.
pub const FALLBACK_FPS: f64 = 30.0;

impl Default for Fps {
    fn default() -> Self {
        Fps::Rate(FALLBACK_FPS)
    }
}

impl Fps {
    /// A usage error naming `--fps` when this is a rate outside (0, 1000].
    pub fn check(&self) -> Result<()> {
        match *self {
            Fps::Rate(r) => check_fps(r),
            Fps::Source => Ok(()),
        }
    }
}

impl std::fmt::Display for Fps {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Fps::Rate(r) => write!(f, "{r}"),
            Fps::Source => f.write_str("source"),
        }
    }
}

impl std::str::FromStr for Fps {
    type Err = String;

    /// `source`, or a number (range-checked by [`Fps::check`], not here, so that the
    /// refusal is the tool's own usage error).
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s == "source" {
            return Ok(Fps::Source);
        }
        s.parse::<f64>()
            .map(Fps::Rate)
            .map_err(|_| format!("`{s}` is neither a number nor `source`"))
    }
}

/// End conditions of a Catmull-Rom track (SPLINES.md "End tangents").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Ends {
    /// An end key takes the slope of its segment (a phantom key mirrored through it).
    #[default]
    Reflect,
    /// Zero second derivative at the ends: the curve runs straight into its end keys.
    Natural,
    /// Zero tangent at the ends: the curve eases in and out.
    Zero,
    /// For cycles: both ends take the interior rule, with the keys across the seam as
    /// neighbours (a track whose ends differ falls back to reflect, with a warning).
    Loop,
}

/// Whether tangents are limited so a segment never leaves its keys' range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Overshoot {
    /// No segment leaves its two keys' range, as auto-clamped handles: holds stay flat.
    #[default]
    Clamp,
    /// Plain Catmull-Rom tangents, which may swing past a peak or a hold.
    Allow,
}

/// How rotation tracks are smoothed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum RotationMode {
    /// Spherical Catmull-Rom on angular rates: a constant-rate spin stays one.
    #[default]
    Log,
    /// The vector rules on x y z w, then normalize: cheaper, as several engines play.
    Componentwise,
}

/// What to do with LINEAR source samplers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum LinearMode {
    /// Smooth the keys with the curve, as CUBICSPLINE sources are.
    #[default]
    Smooth,
    /// Resample the straight segments as they play (lerp; slerp for rotations).
    Keep,
}

/// What `bake` does with `KHR_animation_pointer` channels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum PointerMode {
    /// Bake them like node channels, typed by the glTF Asset Object Model.
    #[default]
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Bake,
    /// Carry them through unchanged, unread beyond what the reader checks of every channel.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Keep,
}

/// The curve a track becomes: everything the spline module needs to know.
///
/// `#[non_exhaustive]`: start from [`SplineOptions::default`] and set what differs, e.g.
/// `SplineOptions::default().with_ends(Ends::Loop)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct SplineOptions {
    /// End conditions.
    pub ends: Ends,
    /// Tangent clamping.
    pub overshoot: Overshoot,
    /// Rotation smoothing.
    pub rotation: RotationMode,
    /// LINEAR source handling.
    pub linear: LinearMode,
}

/// Options of a bake: the curve, the grid, the pointer channels.
///
/// `#[non_exhaustive]`: start from [`BakeOptions::default`] and set what differs, e.g.
/// `BakeOptions::default().with_fps(60.0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct BakeOptions {
    /// The curve each track becomes.
    pub spline: SplineOptions,
    /// Samples per second of the grid: a rate in (0, 1000], or each animation's own.
    pub fps: Fps,
    /// Whether `KHR_animation_pointer` channels are baked or kept.
    pub pointers: PointerMode,
    /// `--reduce`: each baked track reduced to as few LINEAR samples as keep what an engine
    /// plays within these bounds of the smooth curve (`None`: every grid sample is kept).
    pub reduce: Option<Tolerance>,
    /// `--quantize`: which reduced outputs are stored as normalized 16-bit integers, their
    /// rounding counted inside the `reduce` bound (no effect without `reduce`).
    pub quantize: Quantize,
}

/// Which outputs of a reduced bake are stored as normalized int16 (`componentType` SHORT,
/// `normalized: true`), as core glTF allows for rotations and morph weights.
///
/// `#[non_exhaustive]`: start from [`Quantize::default`] (nothing quantized).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct Quantize {
    /// Rotation outputs (unit quaternions).
    pub rotation: bool,
    /// Morph weights outputs (a track with a weight outside [-1, 1] stays float).
    pub weights: bool,
}

impl Quantize {
    /// These settings with [`Quantize::rotation`] set.
    pub fn with_rotation(mut self, on: bool) -> Self {
        self.rotation = on;
        self
    }

    /// These settings with [`Quantize::weights`] set.
    pub fn with_weights(mut self, on: bool) -> Self {
        self.weights = on;
        self
    }
}

/// The error bound of a reduced bake, per kind of channel, in `inspect --tolerance`'s units:
/// translation, weights and other values in their own units (the distance between the played
/// and the smooth value, all components together), scale relative, rotation in degrees.
///
/// `#[non_exhaustive]`: start from [`Tolerance::all`] or from `inspect`'s defaults
/// (`gltf_resample::reduce::default_tolerance`) and set what differs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Tolerance {
    /// Translation, in scene units.
    pub translation: f64,
    /// Rotation, in degrees.
    pub rotation: f64,
    /// Scale, relative to the scale's length.
    pub scale: f64,
    /// Morph weights.
    pub weights: f64,
    /// Every other baked value (pointer channels), in its own units.
    pub other: f64,
}

impl Tolerance {
    /// The same bound for every kind (rotation in degrees).
    pub fn all(v: f64) -> Self {
        Tolerance {
            translation: v,
            rotation: v,
            scale: v,
            weights: v,
            other: v,
        }
    }
}

impl SplineOptions {
    /// These options with [`SplineOptions::ends`] set.
    pub fn with_ends(mut self, ends: Ends) -> Self {
        self.ends = ends;
        self
    }

    /// These options with [`SplineOptions::overshoot`] set.
    pub fn with_overshoot(mut self, overshoot: Overshoot) -> Self {
        self.overshoot = overshoot;
        self
    }

    /// These options with [`SplineOptions::rotation`] set.
    pub fn with_rotation(mut self, rotation: RotationMode) -> Self {
        self.rotation = rotation;
        self
    }

    /// These options with [`SplineOptions::linear`] set.
    pub fn with_linear(mut self, linear: LinearMode) -> Self {
        self.linear = linear;
        self
    }
}

impl BakeOptions {
    /// These options with [`BakeOptions::spline`] set.
    pub fn with_spline(mut self, spline: SplineOptions) -> Self {
        self.spline = spline;
        self
    }

    /// These options with [`BakeOptions::fps`] set to the fixed rate `fps` (checked when the
    /// bake builds its grid).
    pub fn with_fps(mut self, fps: f64) -> Self {
        self.fps = Fps::Rate(fps);
        self
    }

    /// These options with [`BakeOptions::fps`] set: a rate, or [`Fps::Source`].
    pub fn with_fps_mode(mut self, fps: Fps) -> Self {
        self.fps = fps;
        self
    }

    /// These options with [`BakeOptions::pointers`] set.
    pub fn with_pointers(mut self, pointers: PointerMode) -> Self {
        self.pointers = pointers;
        self
    }

    /// These options with [`BakeOptions::quantize`] set.
    pub fn with_quantize(mut self, quantize: Quantize) -> Self {
        self.quantize = quantize;
        self
    }

    /// These options with [`BakeOptions::reduce`] set.
    pub fn with_reduce(mut self, reduce: Option<Tolerance>) -> Self {
        self.reduce = reduce;
        self
    }
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            spline: SplineOptions::default(),
            fps: Fps::default(),
            pointers: PointerMode::Bake,
            reduce: None,
            quantize: Quantize::default(),
        }
    }
}

/// `--format`: the formats in the order `--help` lists them, each by its [`name`].
///
/// [`name`]: crate::OutputFormat::name
#[cfg(feature = "cli")]
impl clap::ValueEnum for crate::OutputFormat {
    fn value_variants<'a>() -> &'a [Self] {
        use crate::OutputFormat::{Embedded, Glb, Gltf};
        &[Glb, Gltf, Embedded]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        use crate::OutputFormat::{Embedded, Glb, Gltf};
        let help = match self {
            Glb => "One binary file: the JSON and one BIN chunk (.glb)",
            Gltf => "The JSON (.gltf) with its buffer in a .bin beside it",
            Embedded => "The JSON (.gltf) with its buffer inside, as a data: URI",
        };
        Some(clap::builder::PossibleValue::new(self.name()).help(help))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fps_outside_the_range_is_a_usage_error_naming_the_value() {
        for fps in [0.0, -1.0, 1000.5, f64::NAN, f64::INFINITY] {
            let e = check_fps(fps).unwrap_err();
            assert_eq!(e.kind, crate::ErrorKind::Usage);
            assert_eq!(
                e.to_string(),
                format!("--fps {fps} is outside (0, 1000] [INVALID_OPTION]")
            );
        }
        for fps in [1e-9, 30.0, 1000.0] {
            assert!(check_fps(fps).is_ok(), "{fps}");
        }
    }

    #[test]
    fn fps_parses_a_number_or_source_and_checks_the_number() {
        assert_eq!("source".parse::<Fps>(), Ok(Fps::Source));
        assert_eq!("29.97".parse::<Fps>(), Ok(Fps::Rate(29.97)));
        assert!("Source".parse::<Fps>().is_err());
        assert!("fast".parse::<Fps>().is_err());
        assert!(Fps::Rate(0.0).check().is_err());
        assert!(Fps::Source.check().is_ok());
        assert_eq!(Fps::Source.to_string(), "source");
        assert_eq!(Fps::Rate(24.0).to_string(), "24");
        let o = BakeOptions::default().with_fps(60.0);
        assert_eq!(o.fps, Fps::Rate(60.0));
        assert_eq!(BakeOptions::default().fps, Fps::Rate(30.0));
    }
}
