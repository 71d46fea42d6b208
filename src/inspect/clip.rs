//! One row per animation: what an animator sees in a clip list (its duration, how many
//! channels and keys it has) and what `inspect` concluded about it as a whole (whether it
//! looks like a cycle, how many of its channels need more than `--fps`), and its animation
//! bytes before and after a bake, counted as `bake` counts them
//! ([`crate::io::anim_bytes`]).

use super::seam::looks_cyclic;
use super::{animation_range, ChannelReport, InspectOptions};
use crate::io::anim_bytes::animation_bytes_each;
use crate::track::AnimationSet;
use serde_json::Value;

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
    /// Its animation bytes in the input: the accessors its samplers use, each once
    /// ([`animation_bytes_each`]; an accessor another animation shares counts in both).
    pub bytes_in: u64,
    /// The same count after a bake with these options
    /// ([`baked_animation_bytes`](crate::process::baked_animation_bytes)); `None` where it
    /// was not worked out ([`inspect_set`](super::inspect_set) alone) or the bake would fail.
    pub bytes_out: Option<u64>,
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

/// The rows of `set`'s animations (decoded from the document `json`) with at least one
/// channel among `channels`, in document order; `bytes_out` is left `None`.
pub fn clip_reports(
    set: &AnimationSet,
    json: &Value,
    channels: &[ChannelReport],
    opts: &InspectOptions,
) -> Vec<ClipReport> {
    let bytes = animation_bytes_each(json);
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
                bytes_in: bytes.get(anim.index).copied().unwrap_or(0),
                bytes_out: None,
            })
        })
        .collect()
}
