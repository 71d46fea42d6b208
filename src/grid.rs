//! The per-animation sample grid (SPLINES.md "The sample grid").
//!
//! PHASE-0 SCAFFOLD: the public API below is fixed; the implementation is being written.

use crate::error::{Result, Warning};

/// Sample times of one animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The stored times (f32), strictly increasing.
    pub times: Vec<f32>,
    /// The same times widened to f64: where the curves are evaluated.
    pub eval: Vec<f64>,
    /// Warnings (times dropped because they collide after f32 rounding).
    pub warnings: Vec<Warning>,
}

/// The grid from `t0` to `t1` at `fps`. Refuses grids over [`MAX_GRID_SAMPLES`].
pub fn grid(t0: f64, t1: f64, fps: f64) -> Result<Grid> {
    let _ = (t0, t1, fps);
    Err(crate::error::Error::usage("grid not written yet"))
}

/// The largest number of samples one animation's grid may have.
pub const MAX_GRID_SAMPLES: usize = 100_000_000;
