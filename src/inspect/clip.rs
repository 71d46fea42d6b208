//! One row per animation: what an animator sees in a clip list (its duration, how many
//! channels and keys it has) and what `inspect` concluded about it as a whole (whether it
//! looks like a cycle, how many of its channels need more than `--fps`).

use super::seam::looks_cyclic;
use super::{animation_range, ChannelReport, InspectOptions};
use crate::track::AnimationSet;

/// One animation's row.
#[derive(Debug, Clone, PartialEq)]
pub struct ClipReport {
    /// Animation index.
    pub animation: usize,
    /// Animation name.
    pub name: Option<String>,
    /// First and last key time over its tracks (the grid's `T0..T1`); `(0, 0)` without keys.
    pub time_range: (f64, f64),
    /// Channels inspected (those the filter kept).
    pub channels: usize,
    /// Keys over those channels.
    pub keys: usize,
    /// Whether the clip looks cyclic: most of its moving channels end within their
    /// tolerance of where they start (see [`looks_cyclic`]).
    pub cyclic: bool,
    /// Channels whose bake at `--fps` is beyond their tolerance.
    pub over_tolerance: usize,
}

impl ClipReport {
    /// The animation shown as its name, or its index.
    pub fn label(&self) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| self.animation.to_string())
    }

    /// `T1 - T0`, seconds.
    pub fn duration(&self) -> f64 {
        self.time_range.1 - self.time_range.0
    }
}

/// The rows of `set`'s animations with at least one channel among `channels`, in document
/// order.
pub fn clip_reports(
    set: &AnimationSet,
    channels: &[ChannelReport],
    opts: &InspectOptions,
) -> Vec<ClipReport> {
    set.animations
        .iter()
        .filter_map(|anim| {
            let mine: Vec<&ChannelReport> = channels
                .iter()
                .filter(|r| r.animation == anim.index)
                .collect();
            if mine.is_empty() {
                return None;
            }
            let (t0, t1) = animation_range(anim);
            let time_range = if t0.is_finite() && t1.is_finite() {
                (t0, t1)
            } else {
                (0.0, 0.0)
            };
            let cyclic = looks_cyclic(mine.iter().map(|r| {
                (
                    r.seam.as_ref(),
                    r.metrics.source.constant,
                    opts.tolerance.get(r.kind).unwrap_or(1e-3),
                )
            }));
            Some(ClipReport {
                animation: anim.index,
                name: anim.name.clone(),
                time_range,
                channels: mine.len(),
                keys: mine.iter().map(|r| r.metrics.keys).sum(),
                cyclic,
                over_tolerance: mine.iter().filter(|r| r.over_tolerance()).count(),
            })
        })
        .collect()
}
