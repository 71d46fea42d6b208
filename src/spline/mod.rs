//! Curves made from tracks: the baking math of SPLINES.md.
//!
//! PHASE-0 SCAFFOLD: the public API below is fixed; the implementation is being written.

use crate::error::{Result, Warning};
use crate::options::SplineOptions;
use crate::track::Track;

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
}

/// The curve a track becomes under `opts`, plus any warnings (e.g. `loop` on a non-cyclic track).
pub fn curve(track: &Track, opts: &SplineOptions) -> Result<(Box<dyn Curve>, Vec<Warning>)> {
    let _ = (track, opts);
    Err(crate::error::Error::input(
        track.place(),
        "spline module not written yet",
    ))
}
