//! The options that shape a bake, shared by `bake`, `inspect` and `plot`, and the rule on
//! their one number (`fps`).
//!
//! With the `cli` feature the enums are also clap's `ValueEnum`s, so the command line parses
//! straight into them: the `--ends`, `--overshoot`, `--rotation` and `--linear` values are the
//! variant names in kebab case, the `--format` values [`crate::OutputFormat::name`]. A
//! variant's doc comment would become its help in `--help`; `value(help = None)` keeps that
//! help a plain list of names.

use crate::error::{Error, Result};

/// Refuses a grid rate outside (0, 1000] samples per second (NaN and infinities included),
/// as a usage error naming `--fps`.
pub fn check_fps(fps: f64) -> Result<()> {
    if fps.is_finite() && fps > 0.0 && fps <= 1000.0 {
        Ok(())
    } else {
        Err(Error::usage(format!("--fps {fps} is outside (0, 1000]")))
    }
}

/// End conditions of a Catmull-Rom track (SPLINES.md "End tangents").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Ends {
    /// A phantom key mirrored through the end key: `m_0 = S_0`.
    #[default]
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Reflect,
    /// Zero second derivative at the ends.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Natural,
    /// Zero tangent: ease in and out.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Zero,
    /// Cyclic track: the ends use the interior formula across the seam.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Loop,
}

/// Whether tangents are limited so a segment never leaves its keys' range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Overshoot {
    /// Monotone segments (auto-clamped handles).
    #[default]
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Clamp,
    /// Plain Catmull-Rom tangents.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Allow,
}

/// How rotation tracks are smoothed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum RotationMode {
    /// Spherical Catmull-Rom (log/exp rates, spherical Bézier segments).
    #[default]
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Log,
    /// The vector rules on x y z w, then normalize.
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Componentwise,
}

/// What to do with LINEAR source samplers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum LinearMode {
    /// Smooth the sparse keys with Catmull-Rom.
    #[default]
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
    Smooth,
    /// Resample the straight segments (lerp; slerp for rotations).
    #[cfg_attr(feature = "cli", value(help = None::<&str>))]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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

/// Options of a bake: the curve, the grid, the parallelism.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BakeOptions {
    /// The curve each track becomes.
    pub spline: SplineOptions,
    /// Samples per second of the grid, in (0, 1000].
    pub fps: f64,
    /// Whether `KHR_animation_pointer` channels are baked or kept.
    pub pointers: PointerMode,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            spline: SplineOptions::default(),
            fps: 30.0,
            pointers: PointerMode::Bake,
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
        Some(clap::builder::PossibleValue::new(self.name()))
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
            assert_eq!(e.to_string(), format!("--fps {fps} is outside (0, 1000]"));
        }
        for fps in [1e-9, 30.0, 1000.0] {
            assert!(check_fps(fps).is_ok(), "{fps}");
        }
    }
}
