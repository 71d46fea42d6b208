//! Reading every channel of every animation into typed [`Track`](crate::track::Track)s.
//!
//! [`read_animations`] owns the animation part of the document, in three parts, each in its
//! own file: `targets.rs` resolves what a channel animates (node paths and
//! `KHR_animation_pointer` pointers, morph-target counts, one channel per target);
//! `samplers.rs` reads what a sampler's accessors hold and makes a track safe to bake (key
//! times finite, non-negative and strictly increasing; output type and count matching the
//! target and interpolation; values finite; rotations non-zero); `plan.rs` orders the work,
//! the channels first and each used sampler after, so that the bake can decode one track at
//! a time while this eager reader walks the same plan. Every error is placed
//! (`animations[0].samplers[2].input`, `animations[1].channels[0].target.node`, …).

mod plan;
mod pointers;
mod samplers;
mod targets;

pub(crate) use plan::{plan_animations, PlanItem, TrackPlan};
pub(crate) use samplers::{check_track_times, decode_track};

use serde_json::Value;

use crate::error::{Result, Warning};
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::io::source::Asset;
use crate::options::PointerMode;
use crate::track::{Animation, AnimationSet};
use plan::plan_animation;
use samplers::{read_track, Values};

/// Decode every animation of `asset`: one track per sampler that a channel uses, pointers
/// resolved as the default bake interprets them ([`PointerMode::Bake`]).
pub fn read_animations(asset: &Asset) -> Result<(AnimationSet, Vec<Warning>)> {
    read_animations_with(asset, PointerMode::Bake)
}

/// [`read_animations`], with `KHR_animation_pointer` channels checked as `mode` needs:
/// resolved against the Object Model for [`PointerMode::Bake`], only as far as every
/// channel is for [`PointerMode::Keep`].
pub fn read_animations_with(
    asset: &Asset,
    mode: PointerMode,
) -> Result<(AnimationSet, Vec<Warning>)> {
    read_animations_in(&asset.json, &asset.buffers, mode).map_err(|e| e.in_file(&asset.path))
}

/// [`read_animations_with`] on a document and its buffers (`buffers[i]` = `buffers[i]`'s
/// bytes).
pub fn read_animations_in(
    doc: &Value,
    buffers: &[Bytes],
    mode: PointerMode,
) -> Result<(AnimationSet, Vec<Warning>)> {
    let mut warnings = Vec::new();
    let mut set = AnimationSet::default();
    for (a, anim) in json::opt_array(doc, "animations", "")?.iter().enumerate() {
        set.animations.push(read_animation(
            doc,
            buffers,
            (a, anim),
            mode,
            &mut warnings,
        )?);
    }
    Ok((set, warnings))
}

/// `animations[a]` read eagerly: its plan walked, each track decoded as it comes.
fn read_animation(
    doc: &Value,
    buffers: &[Bytes],
    (a, anim): (usize, &Value),
    mode: PointerMode,
    warnings: &mut Vec<Warning>,
) -> Result<Animation> {
    let mut items = Vec::new();
    plan_animation(doc, buffers, a, anim, mode, &mut items)?;
    let mut name = None;
    let mut tracks = Vec::new();
    for item in items {
        match item {
            PlanItem::Animation { name: n, .. } => name = n,
            PlanItem::Warning(w) => warnings.push(w),
            PlanItem::Track(plan) => {
                tracks.push(read_track(doc, buffers, &plan, Values::Decode, warnings)?);
            }
            PlanItem::Error(e) => return Err(e),
        }
    }
    Ok(Animation {
        index: a,
        name,
        tracks,
    })
}

#[cfg(test)]
mod test_doc;

#[cfg(test)]
mod tests {
    use super::test_doc::{translation, Doc};
    use super::*;
    use crate::io::source::parse_asset;
    use crate::track::{Interpolation, TargetPath};
    use base64::Engine;
    use serde_json::json;
    use std::path::Path;

    #[test]
    fn tracks_of_every_path() {
        let mut d = Doc::new();
        d.channel(
            translation(0),
            "LINEAR",
            &[0.0, 1.0],
            "VEC3",
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        );
        // Rotation as normalized SHORT.
        let q: Vec<u8> = [0i16, 0, 0, 32767, 0, 32767, 0, 0]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let input = d.floats("SCALAR", &[0.0, 0.5]);
        let output = d.raw("VEC4", 5122, true, 2, &q);
        d.channel_with(
            json!({"node": 0, "path": "rotation"}),
            "STEP",
            input,
            output,
        );
        d.channel(
            json!({"node": 1, "path": "weights"}),
            "LINEAR",
            &[0.0, 1.0, 2.0],
            "SCALAR",
            &[0.0, 1.0, 0.5, 0.5, 1.0, 0.0],
        );
        d.channel(
            json!({"node": 0, "path": "scale"}),
            "CUBICSPLINE",
            &[0.0, 1.0],
            "VEC3",
            &[
                0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 0.0,
                0.0, 0.0,
            ],
        );
        d.channel(json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/materials/0/pbrMetallicRoughness/baseColorFactor"}}}),
            "LINEAR", &[0.0], "VEC4", &[1.0, 0.5, 0.25, 1.0]);
        d.json["materials"] = json!([{}]);
        d.json["animations"][0]["name"] = json!("walk");
        let (set, warnings) = d.read().unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        let anim = &set.animations[0];
        assert_eq!(anim.name.as_deref(), Some("walk"));
        let t = &anim.tracks;
        assert_eq!(t.len(), 5);
        assert_eq!(
            (t[0].path.clone(), t[0].width, t[0].node),
            (TargetPath::Translation, 3, Some(0))
        );
        assert_eq!(t[0].values, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(t[1].values, vec![0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0]);
        assert_eq!(t[1].interpolation, Interpolation::Step);
        assert_eq!(t[1].times, vec![0.0, 0.5]);
        assert_eq!((t[2].path.clone(), t[2].width), (TargetPath::Weights, 2));
        assert_eq!(t[2].key(1), &[0.5, 0.5]);
        assert_eq!(t[3].interpolation, Interpolation::CubicSpline);
        assert_eq!(t[3].key(1), &[2.0, 2.0, 2.0]);
        assert_eq!(t[4].node, None);
        assert_eq!(t[4].width, 4);
        assert!(matches!(&t[4].path, TargetPath::Pointer(p) if p.ends_with("baseColorFactor")));
        d.json["materials"] = json!([]);
        let (_, w) = d.read().unwrap();
        assert_eq!(w.len(), 1);
        assert!(
            w[0].message
                .contains("refers to /materials/0, which is not"),
            "{}",
            w[0]
        );
        d.json.as_object_mut().unwrap().remove("materials");
        assert!(d.read().unwrap().1[0]
            .message
            .contains("refers to /materials,"));
        assert_eq!((t[4].sampler, t[4].channel), (4, 4));
    }

    #[test]
    fn glb_end_to_end() {
        let mut d = Doc::new();
        d.channel(
            translation(0),
            "LINEAR",
            &[0.0, 1.0],
            "VEC3",
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        );
        d.json["buffers"] = json!([{"byteLength": d.buf.len()}]);
        let file = crate::io::glb::build(&serde_json::to_vec(&d.json).unwrap(), Some(&d.buf));
        let asset = parse_asset(Path::new("walk.glb"), file).unwrap();
        let (set, _) = read_animations(&asset).unwrap();
        assert_eq!(
            set.animations[0].tracks[0].values,
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );

        // The same as .gltf with a data: URI; errors carry the file name.
        d.json["buffers"] = json!([{"byteLength": d.buf.len(), "uri": format!(
            "data:application/gltf-buffer;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&d.buf))}]);
        d.json["animations"][0]["samplers"][0]["interpolation"] = json!("HERMITE");
        let asset =
            parse_asset(Path::new("walk.gltf"), serde_json::to_vec(&d.json).unwrap()).unwrap();
        let e = read_animations(&asset).unwrap_err();
        assert_eq!(e.to_string(), "walk.gltf: /animations/0/samplers/0/interpolation: unknown interpolation \"HERMITE\" (LINEAR, STEP or CUBICSPLINE) [UNKNOWN_INTERPOLATION]");
    }

    /// A document using every feature: node paths, normalized rotation, weights, CUBICSPLINE,
    /// a pointer, a sparse output.
    fn rich_doc() -> Doc {
        let mut d = Doc::new();
        d.channel(
            translation(0),
            "LINEAR",
            &[0.0, 1.0],
            "VEC3",
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        );
        let q: Vec<u8> = [0i16, 0, 0, 32767]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let input = d.floats("SCALAR", &[0.0]);
        let output = d.raw("VEC4", 5122, true, 1, &q);
        d.channel_with(
            json!({"node": 0, "path": "rotation"}),
            "STEP",
            input,
            output,
        );
        d.channel(
            json!({"node": 1, "path": "weights"}),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.0, 1.0],
        );
        d.channel(
            json!({"node": 0, "path": "scale"}),
            "CUBICSPLINE",
            &[0.0, 1.0],
            "VEC3",
            &[1.0; 18],
        );
        let s = d.channel(
            json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/2/translation"}}}),
            "LINEAR", &[0.0, 1.0, 2.0], "VEC3", &[0.0; 9]);
        let out = d.json["animations"][0]["samplers"][s]["output"]
            .as_u64()
            .unwrap() as usize;
        let idx = d.raw("SCALAR", 5121, false, 1, &[1]);
        let val = d.floats("VEC3", &[7.0, 8.0, 9.0]);
        let views = (
            d.json["accessors"][idx]["bufferView"].clone(),
            d.json["accessors"][val]["bufferView"].clone(),
        );
        d.json["accessors"][out]["sparse"] = json!({"count": 1,
            "indices": {"bufferView": views.0, "componentType": 5121},
            "values": {"bufferView": views.1}});
        d
    }

    fn leaf_pointers(v: &Value, at: String, out: &mut Vec<String>) {
        match v {
            Value::Object(m) => m
                .iter()
                .for_each(|(k, v)| leaf_pointers(v, format!("{at}/{k}"), out)),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, v)| leaf_pointers(v, format!("{at}/{i}"), out)),
            _ => {}
        }
        out.push(at);
    }

    /// Whatever a property is replaced with, loading ends in a value or an error, never a panic.
    #[test]
    fn mutated_documents_never_panic() {
        let d = rich_doc();
        let (set, _) = d.read().unwrap();
        assert_eq!(set.animations[0].tracks.len(), 5);
        assert_eq!(set.animations[0].tracks[4].key(0), &[0.0, 0.0, 0.0]);
        assert_eq!(set.animations[0].tracks[4].key(1), &[7.0, 8.0, 9.0]);
        let mut doc = d.json.clone();
        doc["buffers"] = json!([{"byteLength": d.buf.len(), "uri": format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&d.buf))}]);
        let mut pointers = Vec::new();
        leaf_pointers(&doc, String::new(), &mut pointers);
        let replacements = [
            json!(null),
            json!(-1),
            json!(0),
            json!(1),
            json!(3),
            json!(-0.5),
            json!(1e300),
            json!(4294967296u64),
            json!(u64::MAX),
            json!("x"),
            json!([]),
            json!({}),
            json!(true),
            json!("data:application/octet-stream;base64,AA"),
            json!("../x.bin"),
        ];
        let mut errors = 0;
        for p in pointers.iter().filter(|p| !p.is_empty()) {
            for r in replacements.iter().cloned() {
                let mut m = doc.clone();
                *m.pointer_mut(p).unwrap() = r;
                let bytes = serde_json::to_vec(&m).unwrap();
                match parse_asset(Path::new("m.gltf"), bytes) {
                    Ok(asset) => errors += usize::from(read_animations(&asset).is_err()),
                    Err(_) => errors += 1,
                }
            }
        }
        assert!(
            errors > pointers.len(),
            "only {errors} mutations were refused"
        );
    }

    /// Truncating or flipping any byte of a GLB file never panics.
    #[test]
    fn mutated_glb_bytes_never_panic() {
        let mut d = rich_doc();
        d.json["buffers"] = json!([{"byteLength": d.buf.len()}]);
        let file = crate::io::glb::build(&serde_json::to_vec(&d.json).unwrap(), Some(&d.buf));
        let load = |bytes: Vec<u8>| {
            parse_asset(Path::new("m.glb"), bytes).and_then(|a| read_animations(&a).map(|_| ()))
        };
        assert!(load(file.clone()).is_ok());
        for len in 0..file.len() {
            assert!(load(file[..len].to_vec()).is_err(), "truncated to {len}");
        }
        for at in 0..file.len() {
            for x in [0x01u8, 0x80, 0xFF] {
                let mut f = file.clone();
                f[at] ^= x;
                let _ = load(f);
            }
        }
    }
}
