//! The curve the bake writes for a track: its smooth curve ([`super::curve`]) with each
//! component held in the track's range ([`Track::value_range`]: a pointer property's Object
//! Model range), the way the bake clamps its samples ([`Range::clamp`]). `plot` draws this
//! curve and its samples; a track without a range gets its smooth curve as it is.

use super::{curve, Curve};
use crate::error::{Result, Warning};
use crate::options::SplineOptions;
use crate::track::pointer::Range;
use crate::track::Track;

/// A curve with every component held in a range.
struct InRange {
    inner: Box<dyn Curve>,
    range: Range,
    /// `range`'s bounds as written ([`Range::bounds`]), widened to f64.
    lo: f64,
    hi: f64,
}

impl InRange {
    fn hold(&self, out: &mut [f64]) {
        for v in out {
            if *v < self.lo {
                *v = self.lo;
            } else if *v > self.hi {
                *v = self.hi;
            }
        }
    }
}

impl Curve for InRange {
    fn width(&self) -> usize {
        self.inner.width()
    }
    fn domain(&self) -> (f64, f64) {
        self.inner.domain()
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        self.inner.sample_clamped(t, out);
        self.hold(out);
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        self.inner.sample_grid(times, out);
        self.range.clamp_samples(out, self.inner.width());
    }
    fn sample_many(&self, times: &[f64], out: &mut [f64]) {
        self.inner.sample_many(times, out);
        self.hold(out);
    }
}

/// The curve `bake` writes for `track` under `opts` (see the module doc), with
/// [`curve`]'s warnings and errors.
pub fn written_curve(
    track: &Track,
    opts: &SplineOptions,
) -> Result<(Box<dyn Curve>, Vec<Warning>)> {
    let (c, w) = curve(track, opts)?;
    let Some(range) = track.value_range() else {
        return Ok((c, w));
    };
    let (lo, hi) = range.bounds();
    let held = InRange {
        inner: c,
        range,
        lo: f64::from(lo),
        hi: f64::from(hi),
    };
    Ok((Box::new(held), w))
}
