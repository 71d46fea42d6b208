//! The per-animation sample grid (SPLINES.md "The sample grid").
//!
//! Times `T0 + k / fps` for `k = 0, 1, …` while `< T1 - 0.01 / fps`, then `T1` itself; each
//! computed in f64 and rounded to f32, and the curves are evaluated at the rounded times
//! (widened back to f64). A time that rounds to the one before it is dropped, with a
//! warning. The sample count is worked out, and refused over [`MAX_GRID_SAMPLES`], before
//! anything is allocated.

use crate::error::{Code, Error, Result, Warning};

/// Sample times of one animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The stored times (f32), strictly increasing.
    pub times: Vec<f32>,
    /// The same times widened to f64: where the curves are evaluated.
    pub eval: Vec<f64>,
    /// Warnings (times dropped because they collide after f32 rounding), with an empty
    /// place: the caller knows which animation the grid is for.
    pub warnings: Vec<Warning>,
}

/// The number of samples [`grid`] would compute from `t0` to `t1` at `fps` (an upper bound of
/// its length: times that collide after f32 rounding are dropped), without allocating; the
/// same errors as [`grid`]. Lets a caller check a whole document's size before any grid exists.
pub fn grid_len(t0: f64, t1: f64, fps: f64) -> Result<usize> {
    crate::options::check_fps(fps)?;
    if !(t0.is_finite() && t1.is_finite()) || t1 < t0 {
        return Err(Error::new(
            Code::TimeRangeInvalid,
            "",
            format!("the animation's time range {t0}..{t1} is not a finite, ordered range"),
        ));
    }
    let total = regular_count(t0, t1, fps).saturating_add(1);
    if total > MAX_GRID_SAMPLES as u64 {
        return Err(Error::new(
            Code::TooManySamples,
            "",
            format!(
                "{total} samples ({t0} s to {t1} s at {fps} fps) are more than the limit of \
                 {MAX_GRID_SAMPLES}; lower --fps"
            ),
        ));
    }
    // total <= MAX_GRID_SAMPLES, so it fits in usize.
    Ok(total as usize)
}

/// The grid from `t0` to `t1` at `fps`. Refuses grids over [`MAX_GRID_SAMPLES`].
///
/// Errors: `Usage` when `fps` is not finite or not in (0, 1000]; `Input` when `t0`/`t1`
/// are not finite or `t1 < t0`; `Limit` (before allocating) when the grid would have more
/// than [`MAX_GRID_SAMPLES`] samples. `t0 == t1` gives one sample.
pub fn grid(t0: f64, t1: f64, fps: f64) -> Result<Grid> {
    let cap = grid_len(t0, t1, fps)?;
    let regular = cap.saturating_sub(1) as u64;
    let mut times: Vec<f32> = Vec::with_capacity(cap);
    let mut dropped = 0usize;
    let mut push = |t: f32| match times.last() {
        Some(&prev) if t <= prev => dropped += 1,
        _ => times.push(t),
    };
    for k in 0..regular {
        push((t0 + k as f64 / fps) as f32);
    }
    push(t1 as f32);
    let eval: Vec<f64> = times.iter().map(|&t| f64::from(t)).collect();
    let mut warnings = Vec::new();
    if dropped > 0 {
        warnings.push(Warning::new(
            Code::SampleTimesCollide,
            "",
            format!("{dropped} sample times collide after f32 rounding at {fps} fps; dropped"),
        ));
    }
    Ok(Grid {
        times,
        eval,
        warnings,
    })
}

/// The number of `k >= 0` with `t0 + k / fps < t1 - 0.01 / fps`, each computed exactly as the
/// grid computes it. Saturates (far above the limit) for absurd spans.
fn regular_count(t0: f64, t1: f64, fps: f64) -> u64 {
    let end = t1 - 0.01 / fps;
    let below = |k: u64| t0 + k as f64 / fps < end;
    if !below(0) {
        return 0;
    }
    let estimate = ((end - t0) * fps).ceil();
    if estimate.is_nan() || estimate >= 1e15 {
        return u64::MAX / 2;
    }
    // The estimate is within a step or two of the answer; settle it with the exact test.
    let mut k = estimate.max(1.0) as u64;
    while below(k) {
        k += 1;
    }
    while k > 1 && !below(k - 1) {
        k -= 1;
    }
    k
}

/// The largest number of samples one animation's grid may have.
pub const MAX_GRID_SAMPLES: usize = 100_000_000;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_exactly_at_t1_and_skips_a_near_duplicate() {
        let g = grid(0.0, 1.0, 30.0).unwrap();
        assert_eq!(g.times.len(), 31);
        assert_eq!(g.times.last(), Some(&1.0));
        assert_eq!(g.eval.len(), 31);
        // T1 just past a grid point (within 0.01 / fps): the grid point is left out.
        let g = grid(0.0, 1.0 + 0.001 / 30.0, 30.0).unwrap();
        assert_eq!(g.times.len(), 31);
        assert!(g.times.windows(2).all(|w| w[0] < w[1]));
        for (a, b) in g.times.iter().zip(&g.eval) {
            assert_eq!(f64::from(*a), *b);
        }
    }

    #[test]
    fn one_sample_when_t0_is_t1() {
        let g = grid(0.5, 0.5, 30.0).unwrap();
        assert_eq!(g.times, vec![0.5]);
        assert_eq!(g.eval, vec![0.5]);
    }

    #[test]
    fn fps_is_checked() {
        for fps in [0.0, -1.0, 1000.5, f64::NAN, f64::INFINITY] {
            let e = grid(0.0, 1.0, fps).unwrap_err();
            assert_eq!(e.kind, crate::error::ErrorKind::Usage, "{fps}");
        }
        assert!(grid(0.0, 1.0, 1000.0).is_ok());
        assert!(grid(1.0, 0.0, 30.0).is_err());
        assert!(grid(f64::NAN, 1.0, 30.0).is_err());
    }

    #[test]
    fn huge_grids_are_refused_before_allocating() {
        let e = grid(0.0, 1e9, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
        let e = grid(0.0, 1e300, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
        // Exactly at the limit is fine in count (not allocated here): 100 000 s at 1000 fps
        // is 100 000 001 samples, one over.
        let e = grid(0.0, 100_000.0, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
    }

    #[test]
    fn collisions_after_rounding_are_dropped_with_a_warning() {
        // Near 1e6 s, f32 steps are 0.0625 s: 1000 fps collides.
        let g = grid(1.0e6, 1.0e6 + 0.5, 1000.0).unwrap();
        assert!(g.times.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(g.times.len(), 9);
        assert_eq!(g.warnings.len(), 1);
        assert!(g.warnings[0]
            .message
            .contains("collide after f32 rounding at 1000 fps"));
    }
}
