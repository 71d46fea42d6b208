//! The order of the reader's work: channels resolved first, samplers decoded one at a time.
//!
//! [`plan_animations`] walks the document's animations as the eager reader does but stops
//! short of the samplers' accessors: it resolves every channel's target, puts each warning
//! where the eager reader would have pushed it, and leaves one [`TrackPlan`] per used
//! sampler, which `samplers.rs` turns into its track later ([`decode_track`]), in any order
//! and on any thread. The bake works from the plan so that it holds only the tracks its
//! workers are baking; [`read_animations_in`] walks the same plan eagerly, so both see the
//! same tracks, warnings and first error.
//!
//! [`read_animations_in`]: super::read_animations_in
//! [`decode_track`]: super::decode_track

use serde_json::Value;

use super::targets::{self, Target};
use crate::error::{Code, Error, Result, Warning};
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::options::PointerMode;

/// One step of [`plan_animations`], in the order the eager reader
/// ([`read_animations_in`](super::read_animations_in)) would take it.
#[derive(Debug, Clone)]
pub(crate) enum PlanItem<'a> {
    /// `animations[index]` starts.
    Animation {
        /// Index in `animations`.
        index: usize,
        /// Its `name`.
        name: Option<String>,
    },
    /// A warning, where the eager reader would have pushed it.
    Warning(Warning),
    /// A sampler that a channel uses: [`decode_track`](super::decode_track) reads it.
    Track(TrackPlan<'a>),
    /// The error the eager reader stops at (nothing follows it).
    Error(Error),
}

/// A used sampler, its channels resolved, its accessors not yet read.
#[derive(Debug, Clone)]
pub(crate) struct TrackPlan<'a> {
    /// Index of the animation in `animations`.
    pub(super) a: usize,
    /// Index of the sampler in the animation's `samplers`.
    pub(super) s: usize,
    /// The sampler's JSON.
    pub(super) sampler: &'a Value,
    /// The channels using the sampler: `(channel index, target)`, in channel order.
    pub(super) users: Vec<(usize, Target)>,
}

/// Everything [`read_animations_in`](super::read_animations_in) does except decoding the
/// samplers' accessors: the channel targets resolved, and one [`PlanItem::Track`] per used
/// sampler to decode later (one at a time, in any order, on any thread) with
/// [`decode_track`](super::decode_track). Walking the items in order and decoding each
/// track gives exactly the eager reader's tracks, warnings and first error; the bake uses
/// this to hold only the tracks its workers are baking.
/// `mode` says whether pointers are resolved for the bake (see `targets.rs`).
pub(crate) fn plan_animations<'a>(
    doc: &'a Value,
    buffers: &[Bytes],
    mode: PointerMode,
) -> Vec<PlanItem<'a>> {
    let mut items = Vec::new();
    let list = match json::opt_array(doc, "animations", "") {
        Ok(l) => l,
        Err(e) => {
            items.push(PlanItem::Error(e));
            return items;
        }
    };
    for (a, anim) in list.iter().enumerate() {
        if let Err(e) = plan_animation(doc, buffers, a, anim, mode, &mut items) {
            items.push(PlanItem::Error(e));
            break;
        }
    }
    items
}

/// Resolve `animations[a]`'s channels and push its items (an error stops it: the items
/// pushed so far stay, as the eager reader would have taken them).
pub(super) fn plan_animation<'a>(
    doc: &'a Value,
    buffers: &[Bytes],
    a: usize,
    anim: &'a Value,
    mode: PointerMode,
    items: &mut Vec<PlanItem<'a>>,
) -> Result<()> {
    let mut warnings = Vec::new();
    let r = plan_animation_inner(doc, buffers, (a, anim), mode, items, &mut warnings);
    // Channel warnings come before the samplers' items.
    let at = items
        .iter()
        .rposition(|i| matches!(i, PlanItem::Animation { index, .. } if *index == a))
        .map_or(items.len(), |p| p + 1);
    items.splice(at..at, warnings.into_iter().map(PlanItem::Warning));
    r
}

fn plan_animation_inner<'a>(
    doc: &'a Value,
    buffers: &[Bytes],
    (a, anim): (usize, &'a Value),
    mode: PointerMode,
    items: &mut Vec<PlanItem<'a>>,
    warnings: &mut Vec<Warning>,
) -> Result<()> {
    let ap = format!("animations[{a}]");
    let anim = json::object(anim, &ap)?;
    let name = json::opt_str(anim, "name", &ap)?.map(str::to_string);
    let channels = json::opt_array(anim, "channels", &ap)?;
    let samplers = json::opt_array(anim, "samplers", &ap)?;
    items.push(PlanItem::Animation { index: a, name });
    if channels.is_empty() {
        warnings.push(Warning::new(
            Code::AnimationNoChannels,
            &ap,
            "the animation has no channels",
        ));
    }
    // Channels: resolve targets, refuse duplicates, group by sampler.
    let users = targets::resolve_channels(doc, buffers, &ap, (channels, samplers), mode, warnings)?;

    for (s, (sampler, users)) in samplers.iter().zip(users).enumerate() {
        if users.is_empty() {
            items.push(PlanItem::Warning(Warning::new(
                Code::SamplerUnused,
                format!("{ap}.samplers[{s}]"),
                "the sampler is not used by any channel",
            )));
            continue;
        }
        items.push(PlanItem::Track(TrackPlan {
            a,
            s,
            sampler,
            users,
        }));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use crate::io::animation::test_doc::{translation, Doc};
    use crate::track::Interpolation;

    #[test]
    fn one_track_per_used_sampler_in_sampler_order() {
        let mut d = Doc::new();
        let s0 = d.channel(translation(2), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        // A channel on node 1 reusing sampler 1, listed before it in a new order.
        let chans = d.json["animations"][0]["channels"].as_array_mut().unwrap();
        chans.insert(0, json!({"sampler": 1, "target": translation(1)}));
        // An unused sampler.
        let input = d.floats("SCALAR", &[0.0]);
        let output = d.floats("VEC3", &[0.0, 0.0, 0.0]);
        d.json["animations"][0]["samplers"]
            .as_array_mut()
            .unwrap()
            .push(json!({"input": input, "output": output}));
        let (set, warnings) = d.read().unwrap();
        let t = &set.animations[0].tracks;
        assert_eq!(t.len(), 2);
        assert_eq!((t[0].sampler, t[0].channel, t[0].node), (s0, 1, Some(2)));
        assert_eq!((t[1].sampler, t[1].channel, t[1].node), (1, 0, Some(1)));
        assert_eq!(t[0].interpolation, Interpolation::Linear);
        assert_eq!(warnings.len(), 1);
        assert_eq!(warnings[0].place, "animations[0].samplers[2]");
    }
}
