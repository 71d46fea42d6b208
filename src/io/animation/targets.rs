//! What a channel animates: its target resolved and checked.
//!
//! A channel names a node and a path (`translation`, `rotation`, `scale`, `weights`) or,
//! with `KHR_animation_pointer`, a JSON pointer into the document. This module owns turning
//! that into a [`Target`]: the node checked to exist, the morph-target count that gives a
//! weights track its width (from the node's mesh, or from a `/nodes/N/weights` or
//! `/meshes/M/weights` pointer), the default `weights` checked against that count, and the
//! rule of one channel per target within an animation. The sampler's data is not read here
//! (see `samplers.rs`): a target is known before any accessor is touched, so the plan can
//! be made without decoding.

use std::collections::HashMap;

use serde_json::Value;

use super::pointers;
use crate::error::{Code, Error, Result, Warning};
use crate::io::accessor;
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::options::PointerMode;
use crate::track::pointer::ValueType;
use crate::track::TargetPath;

/// What one channel animates, resolved.
#[derive(Debug, Clone)]
pub(super) struct Target {
    /// The target node (`None` for a pointer).
    pub(super) node: Option<usize>,
    /// The animated property.
    pub(super) path: TargetPath,
    /// The morph-target count for weights (node path or a resolvable weights pointer).
    pub(super) morph_count: Option<usize>,
    /// The place of the channel's target, for messages.
    pub(super) place: String,
    /// A pointer's Object Model type, when the bake interprets pointers and the table
    /// gives one.
    pub(super) pointer_type: Option<ValueType>,
}

/// Resolve the channels of the animation at `ap` and group them by the sampler they use:
/// `users[s]` lists `(channel index, target)` of the channels of `samplers[s]`, in channel
/// order (the animation has `sampler_count` samplers). A channel without a node is left
/// out with a warning. With `pointers` [`PointerMode::Keep`], a second channel on a node's
/// (node, path) is an error, a second one on a pointer a warning; with
/// [`PointerMode::Bake`] pointers are resolved (`pointers.rs`) and a second channel on one
/// target, node path or pointer alike, is an error unless both give the same curve
/// (see [`same_curve`]), then a warning.
pub(super) fn resolve_channels(
    doc: &Value,
    buffers: &[Bytes],
    ap: &str,
    (channels, samplers): (&[Value], &[Value]),
    mode: PointerMode,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<Vec<(usize, Target)>>> {
    let sampler_count = samplers.len();
    let mut users: Vec<Vec<(usize, Target)>> = vec![Vec::new(); sampler_count];
    let mut seen: HashMap<String, (usize, bool)> = HashMap::new();
    for (c, ch) in channels.iter().enumerate() {
        let cp = format!("{ap}.channels[{c}]");
        let ch = json::object(ch, &cp)?;
        let s = json::req_usize(ch, "sampler", &cp)?;
        let tp = json::join(&cp, "target");
        let target = json::object(
            ch.get("target")
                .ok_or_else(|| Error::new(Code::RequiredMissing, &tp, "is required but missing"))?,
            &tp,
        )?;
        let Some((t, key)) = channel_target(doc, target, &tp, mode, warnings)? else {
            continue;
        };
        let slot = users.get_mut(s).ok_or_else(|| {
            Error::new(
                Code::IndexOutOfRange,
                json::join(&cp, "sampler"),
                format!("refers to samplers[{s}], but the animation has {sampler_count} samplers"),
            )
        })?;
        if mode == PointerMode::Bake && key.contains("/weights") {
            // A weights array and one of its elements are one target too.
            // The earliest such channel, whatever the map's order.
            let overlap = seen
                .iter()
                .filter(|(k, _)| {
                    key.strip_prefix(k.as_str())
                        .is_some_and(|r| r.starts_with('/'))
                        || k.strip_prefix(key.as_str())
                            .is_some_and(|r| r.starts_with('/'))
                })
                .min_by_key(|(_, (prev, _))| *prev);
            if let Some((k, (prev, _))) = overlap {
                return Err(Error::new(
                    Code::DuplicateTarget,
                    &tp,
                    format!(
                        "animates {key}, which overlaps {k}, which channels[{prev}] of this \
                         animation already animates"
                    ),
                ));
            }
        }
        if let Some((prev, prev_is_pointer)) = seen.insert(key.clone(), (c, t.node.is_none())) {
            let message = format!(
                "animates {key}, which channels[{prev}] of this animation already animates"
            );
            if mode == PointerMode::Bake {
                // glTF and KHR_animation_pointer both forbid one target twice in an
                // animation: there is no single curve to bake. Unless both channels give
                // the same one (exporters write such copies): then it is a warning.
                let prev_sampler = channels
                    .get(prev)
                    .and_then(|p| p.get("sampler"))
                    .and_then(Value::as_u64);
                let same = prev_sampler
                    .is_some_and(|ps| same_curve(doc, buffers, samplers, ps as usize, s));
                if !same {
                    return Err(Error::new(Code::DuplicateTarget, &tp, message));
                }
                warnings.push(Warning::new(
                    Code::DuplicateTargetSameKeys,
                    &tp,
                    format!("{message}, with the same keys: both are baked"),
                ));
            } else {
                // glTF forbids a (node, path) target twice. Pointer duplicates are refused by
                // the extension too, but real exporters (UnityGLTF) write them: warn, keep both.
                if t.node.is_some() && !prev_is_pointer {
                    return Err(Error::new(Code::DuplicateTarget, &tp, message));
                }
                warnings.push(Warning::new(Code::DuplicatePointerTarget, &tp, message));
            }
        }
        slot.push((c, t));
    }
    Ok(users)
}

/// Whether `samplers[a]` and `samplers[b]` give the same curve: the same sampler, or the
/// same interpolation with input and output accessors of the same type and values. An
/// accessor that cannot be read counts as different (its error comes with its sampler).
fn same_curve(doc: &Value, buffers: &[Bytes], samplers: &[Value], a: usize, b: usize) -> bool {
    if a == b {
        return true;
    }
    let (Some(sa), Some(sb)) = (samplers.get(a), samplers.get(b)) else {
        return false;
    };
    let interp = |s: &Value| {
        s.get("interpolation")
            .and_then(Value::as_str)
            .unwrap_or("LINEAR")
            .to_string()
    };
    if interp(sa) != interp(sb) {
        return false;
    }
    ["input", "output"].iter().all(|key| {
        let (Some(ia), Some(ib)) = (
            sa.get(*key).and_then(Value::as_u64),
            sb.get(*key).and_then(Value::as_u64),
        ) else {
            return false;
        };
        if ia == ib {
            return true;
        }
        let read = |i: u64| {
            let info = accessor::accessor_info(doc, i as usize, "").ok()?;
            let values = accessor::read_accessor(doc, buffers, i as usize, "")
                .ok()?
                .values;
            Some((info.ty, info.component_type, info.normalized, values))
        };
        match (read(ia), read(ib)) {
            (Some(x), Some(y)) => x == y,
            _ => false,
        }
    })
}

/// Resolve a channel's target; `None` for a channel to ignore (no node). Also returns the
/// target's identity (`/nodes/3/rotation`, or the pointer) for the duplicate check.
fn channel_target(
    doc: &Value,
    target: &Value,
    tp: &str,
    mode: PointerMode,
    warnings: &mut Vec<Warning>,
) -> Result<Option<(Target, String)>> {
    let path = json::opt_str(target, "path", tp)?.ok_or_else(|| {
        Error::new(
            Code::RequiredMissing,
            json::join(tp, "path"),
            "is required but missing",
        )
    })?;
    let node = json::opt_usize(target, "node", tp)?;
    let node_path = match path {
        "translation" => Some(TargetPath::Translation),
        "rotation" => Some(TargetPath::Rotation),
        "scale" => Some(TargetPath::Scale),
        "weights" => Some(TargetPath::Weights),
        "pointer" => None,
        other => {
            return Err(Error::new(Code::UnknownTargetPath,
                json::join(tp, "path"),
                format!("unknown target path \"{other}\" (translation, rotation, scale, weights or pointer)"),
            ))
        }
    };
    if let Some(path_kind) = node_path {
        let np = json::join(tp, "node");
        let Some(n) = node else {
            warnings.push(Warning::new(
                Code::ChannelNoNode,
                tp,
                "the channel has no target node and is ignored",
            ));
            return Ok(None);
        };
        json::item(doc, "nodes", n, &np)?;
        let morph_count = match path_kind {
            TargetPath::Weights => Some(node_morph_count(doc, n, &np)?),
            _ => None,
        };
        let key = format!("/nodes/{n}/{path}");
        return Ok(Some((
            Target {
                node: Some(n),
                path: path_kind,
                morph_count,
                place: tp.to_string(),
                pointer_type: None,
            },
            key,
        )));
    }

    // KHR_animation_pointer.
    let pp = json::join(tp, "extensions.KHR_animation_pointer.pointer");
    let pointer = target
        .get("extensions")
        .and_then(|e| e.get("KHR_animation_pointer"))
        .and_then(|e| e.get("pointer"))
        .ok_or_else(|| {
            Error::new(
                Code::RequiredMissing,
                &pp,
                "is required for path \"pointer\" but missing",
            )
        })?;
    let pointer = pointer
        .as_str()
        .ok_or_else(|| Error::new(Code::WrongType, &pp, "must be a string"))?;
    if !pointer.starts_with('/') {
        return Err(Error::new(
            Code::PointerInvalid,
            &pp,
            format!("\"{pointer}\" is not a JSON pointer (it must start with '/')"),
        ));
    }
    if node.is_some() {
        warnings.push(Warning::new(
            Code::PointerWithNode,
            json::join(tp, "node"),
            "a pointer channel must not have a node; the node is ignored",
        ));
    }
    let pointer_type = if mode == PointerMode::Bake {
        pointers::resolve(doc, pointer, &pp, warnings)?
    } else {
        if let Some(missing) = missing_array_item(doc, pointer) {
            warnings.push(Warning::new(
                Code::PointerTargetMissing,
                &pp,
                format!("\"{pointer}\" refers to {missing}, which is not in the document"),
            ));
        }
        // `int` and `bool` properties are read from their integer accessors even when
        // kept: they are valid input, and nothing of them is interpreted.
        match crate::track::pointer::lookup(pointer) {
            crate::track::pointer::Lookup::Known(prop) if !prop.ty.is_float() => Some(prop.ty),
            _ => None,
        }
    };
    let morph_count = pointer_morph_count(doc, pointer, &pp, mode == PointerMode::Bake)?;
    Ok(Some((
        Target {
            node: None,
            path: TargetPath::Pointer(pointer.to_string()),
            morph_count,
            place: tp.to_string(),
            pointer_type,
        },
        pointer.to_string(),
    )))
}

/// The first array element on the way to `pointer` that does not exist (`/materials/4`), if
/// any, or a missing top-level property. Missing nested keys are fine: properties with
/// defaults (`pbrMetallicRoughness`, …) may be absent.
fn missing_array_item(doc: &Value, pointer: &str) -> Option<String> {
    let mut cur = doc;
    let mut walked = String::new();
    for seg in pointer.split('/').skip(1) {
        walked.push('/');
        walked.push_str(seg);
        cur = match cur {
            Value::Array(items) => match seg.parse::<usize>().ok().and_then(|i| items.get(i)) {
                Some(v) => v,
                None => return Some(walked),
            },
            Value::Object(map) => match map.get(&seg.replace("~1", "/").replace("~0", "~")) {
                Some(v) => v,
                // Top-level arrays and extensions are never implied by defaults.
                None if std::ptr::eq(cur, doc) => return Some(walked),
                None => return None,
            },
            _ => return None,
        };
    }
    None
}

/// Morph-target count of a `/nodes/N/weights` or `/meshes/M/weights` pointer, when it
/// resolves to a mesh with targets. With `check_element`, a `/nodes/N/weights/K` pointer
/// (one weight, a scalar track) must name one of those targets.
fn pointer_morph_count(
    doc: &Value,
    pointer: &str,
    pp: &str,
    check_element: bool,
) -> Result<Option<usize>> {
    let parts: Vec<&str> = pointer.split('/').collect();
    let (kind, index, element) = match parts.as_slice() {
        ["", kind @ ("nodes" | "meshes"), i, "weights"] => match i.parse::<usize>() {
            Ok(i) => (*kind, i, None),
            Err(_) => return Ok(None),
        },
        ["", kind @ ("nodes" | "meshes"), i, "weights", k] if check_element => {
            match (i.parse::<usize>(), k.parse::<usize>()) {
                (Ok(i), Ok(k)) => (*kind, i, Some(k)),
                _ => return Ok(None),
            }
        }
        _ => return Ok(None),
    };
    let exists = json::opt_array(doc, kind, "")?.get(index).is_some();
    if !exists {
        return Err(Error::new(
            Code::PointerIndexOutOfRange,
            pp,
            format!("\"{pointer}\" refers to {kind}[{index}], which does not exist"),
        ));
    }
    let count = if kind == "nodes" {
        node_morph_count(doc, index, pp)?
    } else {
        mesh_morph_count(doc, index, pp)?
    };
    match element {
        None => Ok(Some(count)),
        // One weight: a scalar track, defined only for an existing morph target.
        Some(k) if k < count => Ok(None),
        Some(k) => Err(Error::new(
            Code::PointerUnresolved,
            pp,
            format!(
                "\"{pointer}\" refers to weight {k}, but {kind}[{index}] has {count} morph \
                 targets"
            ),
        )),
    }
}

/// The morph-target count of `nodes[n]`'s mesh (error when it has none); `place` is the
/// property naming the node.
fn node_morph_count(doc: &Value, n: usize, place: &str) -> Result<usize> {
    let np = format!("nodes[{n}]");
    let node = json::item(doc, "nodes", n, place)?;
    let Some(m) = json::opt_usize(node, "mesh", &np)? else {
        return Err(Error::new(
            Code::WeightsWithoutTargets,
            place,
            format!("nodes[{n}] has no mesh, so it has no morph weights to animate"),
        ));
    };
    let count = mesh_morph_count(doc, m, &json::join(&np, "mesh"))?;
    check_default_weights(node, &np, count, &format!("meshes[{m}]"))?;
    Ok(count)
}

/// The morph-target count of `meshes[m]` (`primitives[0].targets`), checked against the other
/// primitives and `weights`; no targets is an error at `place`.
fn mesh_morph_count(doc: &Value, m: usize, place: &str) -> Result<usize> {
    let mp = format!("meshes[{m}]");
    let mesh = json::item(doc, "meshes", m, place)?;
    let prims = json::opt_array(mesh, "primitives", &mp)?;
    let mut count = None;
    for (k, prim) in prims.iter().enumerate() {
        let pp = format!("{mp}.primitives[{k}]");
        let n = json::opt_array(json::object(prim, &pp)?, "targets", &pp)?.len();
        match count {
            None => count = Some(n),
            Some(c) if c != n => {
                return Err(Error::new(
                    Code::MorphTargetCountMismatch,
                    json::join(&pp, "targets"),
                    format!("has {n} morph targets but primitives[0] has {c}"),
                ))
            }
            Some(_) => {}
        }
    }
    let count = count.unwrap_or(0);
    if count == 0 {
        return Err(Error::new(
            Code::WeightsWithoutTargets,
            place,
            format!("meshes[{m}] has no morph targets, so it has no weights to animate"),
        ));
    }
    check_default_weights(mesh, &mp, count, "the mesh")?;
    Ok(count)
}

/// A node's or mesh's default `weights`, when present, must have one entry per morph target
/// (`owner` names the mesh in the message).
fn check_default_weights(obj: &Value, place: &str, count: usize, owner: &str) -> Result<()> {
    match obj.get("weights") {
        Some(w) if w.as_array().map_or(0, Vec::len) != count => Err(Error::new(
            Code::MorphTargetCountMismatch,
            json::join(place, "weights"),
            format!(
                "has {} weights but {owner} has {count} morph targets",
                w.as_array().map_or(0, Vec::len)
            ),
        )),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use crate::io::animation::test_doc::{assert_err, translation, Doc};

    #[test]
    fn channel_errors() {
        let mut d = Doc::new();
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        let base = d;

        let mut d = Doc {
            json: base.json.clone(),
            buf: base.buf.clone(),
        };
        d.json["animations"][0]["channels"][0]["sampler"] = json!(5);
        assert_err(
            &d.err(),
            "animations[0].channels[0].sampler",
            "samplers[5], but the animation has 1",
        );

        d.json["animations"][0]["channels"][0]["sampler"] = json!(-1);
        assert_err(
            &d.err(),
            "animations[0].channels[0].sampler",
            "non-negative integer",
        );

        let mut d = Doc {
            json: base.json.clone(),
            buf: base.buf.clone(),
        };
        d.json["animations"][0]["channels"][0]["target"]["node"] = json!(7);
        assert_err(
            &d.err(),
            "animations[0].channels[0].target.node",
            "nodes[7], but the document has 3",
        );

        d.json["animations"][0]["channels"][0]["target"] = json!({"node": 0, "path": "colour"});
        assert_err(
            &d.err(),
            "animations[0].channels[0].target.path",
            "unknown target path \"colour\"",
        );

        d.json["animations"][0]["channels"][0]["target"] = json!({"path": "pointer"});
        assert_err(
            &d.err(),
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            "required",
        );

        d.json["animations"][0]["channels"][0]["target"] = json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "nodes/0/translation"}}});
        assert_err(
            &d.err(),
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            "not a JSON pointer",
        );

        // No node: ignored with a warning, no track.
        d.json["animations"][0]["channels"][0]["target"] = json!({"path": "translation"});
        let (set, w) = d.read().unwrap();
        assert!(set.animations[0].tracks.is_empty());
        assert_eq!(w[0].place, "animations[0].channels[0].target");

        // Two channels on one (node, path).
        let mut d = Doc {
            json: base.json.clone(),
            buf: base.buf.clone(),
        };
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        assert_err(
            &d.err(),
            "animations[0].channels[1].target",
            "animates /nodes/0/translation, which channels[0]",
        );
        // The same pointer twice: warned, both kept (a real exporter writes this).
        let p = json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/0/translation"}}});
        d.json["animations"][0]["channels"][0]["target"] = p.clone();
        d.json["animations"][0]["channels"][1]["target"] = p;
        let (set, w) = d.read().unwrap();
        assert_eq!(set.animations[0].tracks.len(), 2);
        assert_eq!(w.len(), 1);
        // Other animations may animate the same target.
        let mut d = Doc {
            json: base.json.clone(),
            buf: base.buf.clone(),
        };
        let second = d.json["animations"][0].clone();
        d.json["animations"].as_array_mut().unwrap().push(second);
        assert_eq!(d.read().unwrap().0.animations.len(), 2);
    }

    fn ptr(p: &str) -> serde_json::Value {
        json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": p}}})
    }

    /// For the bake, one target twice is an error unless both channels give the same curve,
    /// for node paths and pointers alike; pointers are typed and resolved.
    #[test]
    fn the_bake_resolves_pointers_and_refuses_different_duplicates() {
        use crate::options::PointerMode::Bake;
        let tp1 = "animations[0].channels[1].target";
        // A pointer and a node path on one property, different keys: an error.
        let mut d = Doc::new();
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        d.channel(
            ptr("/nodes/0/translation"),
            "LINEAR",
            &[0.0],
            "VEC3",
            &[1.0, 2.0, 4.0],
        );
        assert_err(
            &d.bake_err(),
            tp1,
            "animates /nodes/0/translation, which channels[0]",
        );
        // Kept, it is today's warning.
        assert_eq!(d.read().unwrap().1.len(), 1);
        // The same keys in other accessors: a warning, both baked.
        let mut d = Doc::new();
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        d.channel(
            ptr("/nodes/0/translation"),
            "LINEAR",
            &[0.0],
            "VEC3",
            &[1.0, 2.0, 3.0],
        );
        let (set, w) = d.read_with(Bake).unwrap();
        assert_eq!(set.animations[0].tracks.len(), 2);
        assert_eq!(w.len(), 1);
        assert!(
            w[0].message.ends_with("with the same keys: both are baked"),
            "{}",
            w[0]
        );
        // Two node paths with different keys stay an error.
        let mut d = Doc::new();
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        d.channel(translation(0), "STEP", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        assert_err(&d.bake_err(), tp1, "which channels[0]");

        // A weights array and one of its elements overlap.
        let mut d = Doc::new();
        d.channel(
            json!({"node": 1, "path": "weights"}),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.0, 1.0],
        );
        d.channel(
            ptr("/nodes/1/weights/1"),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.5],
        );
        assert_err(
            &d.bake_err(),
            tp1,
            "/nodes/1/weights/1, which overlaps /nodes/1/weights",
        );

        // One weight through a pointer must name a morph target the mesh has (the node
        // states no weights: they default to the mesh's); kept, it is not interpreted.
        let weight = |k: usize| {
            let mut d = Doc::new();
            d.channel(
                ptr(&format!("/nodes/1/weights/{k}")),
                "LINEAR",
                &[0.0],
                "SCALAR",
                &[0.5],
            );
            d
        };
        assert!(weight(1).read_with(Bake).is_ok());
        assert_err(
            &weight(2).bake_err(),
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            "refers to weight 2, but nodes[1] has 2 morph targets",
        );
        assert!(weight(2).read().is_ok());

        // Typed pointers: the accessor must have the Object Model's type.
        let pp = "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer";
        let sp = "animations[0].samplers[0]";
        let mut d = Doc::new();
        d.json["materials"] = json!([{}]);
        d.channel(
            ptr("/materials/0/emissiveFactor"),
            "LINEAR",
            &[0.0],
            "VEC4",
            &[0.0; 4],
        );
        assert_err(
            &d.bake_err(),
            &format!("{sp}.output"),
            "is a float3 property, which needs VEC3",
        );
        // Pointers to nothing make the file invalid.
        d.json["animations"][0]["channels"][0]["target"] = ptr("/materials/3/emissiveFactor");
        assert_err(
            &d.bake_err(),
            pp,
            "refers to /materials/3, but /materials has 1 items",
        );
        // A bool property is STEP only, from an UNSIGNED_BYTE accessor.
        let mut d = Doc::new();
        let input = d.floats("SCALAR", &[0.0, 1.0]);
        let output = d.raw("SCALAR", 5121, false, 2, &[1, 0]);
        let vis = ptr("/nodes/0/extensions/KHR_node_visibility/visible");
        d.channel_with(vis, "LINEAR", input, output);
        d.json["nodes"][0]["extensions"] = json!({"KHR_node_visibility": {}});
        assert_err(
            &d.bake_err(),
            &format!("{sp}.interpolation"),
            "a bool property",
        );
        d.json["animations"][0]["samplers"][0]["interpolation"] = json!("STEP");
        let (set, w) = d.read_with(Bake).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(set.animations[0].tracks[0].values, vec![1.0, 0.0]);
        assert!(!crate::track::is_baked(&set.animations[0].tracks[0]));
        d.json["accessors"][1]["componentType"] = json!(5126);
        d.json["accessors"][1]["byteOffset"] = json!(0);
        assert_err(
            &d.bake_err(),
            &format!("{sp}.output"),
            "needs SCALAR UNSIGNED_BYTE",
        );
    }

    #[test]
    fn weights_checks() {
        let sp = "animations[0].samplers[0]";
        let tp = "animations[0].channels[0].target.node";
        let mut d = Doc::new();
        d.channel(
            json!({"node": 0, "path": "weights"}),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.0, 1.0],
        );
        assert_err(
            &d.err(),
            tp,
            "nodes[0] has no mesh, so it has no morph weights",
        );
        let mut d = Doc::new();
        d.channel(
            json!({"node": 2, "path": "weights"}),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.0],
        );
        assert_err(&d.err(), "nodes[2].mesh", "meshes[1] has no morph targets");
        let mut d = Doc::new();
        d.channel(
            json!({"node": 1, "path": "weights"}),
            "LINEAR",
            &[0.0, 1.0],
            "SCALAR",
            &[0.0, 1.0, 0.5],
        );
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "output count 3 does not match the input: 2 keys × 2 morph targets need 4",
        );
        d.json["accessors"][1]["count"] = json!(4);
        d.json["accessors"][1]["type"] = json!("VEC2");
        d.json["accessors"][1]["count"] = json!(2);
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "needs SCALAR FLOAT or a normalized",
        );

        let mut d = Doc::new();
        d.channel(
            json!({"node": 1, "path": "weights"}),
            "LINEAR",
            &[0.0],
            "SCALAR",
            &[0.0, 1.0],
        );
        d.json["meshes"][0]["weights"] = json!([0.0, 0.0, 0.0]);
        assert_err(
            &d.err(),
            "meshes[0].weights",
            "has 3 weights but the mesh has 2 morph targets",
        );
        d.json["meshes"][0]["weights"] = json!([0.0, 0.0]);
        assert!(d.read().is_ok());
        d.json["nodes"][1]["weights"] = json!([0.0]);
        assert_err(
            &d.err(),
            "nodes[1].weights",
            "has 1 weights but meshes[0] has 2 morph targets",
        );
        d.json["nodes"][1]
            .as_object_mut()
            .unwrap()
            .remove("weights");
        d.json["meshes"][0]["primitives"]
            .as_array_mut()
            .unwrap()
            .push(json!({"attributes": {}, "targets": [{}]}));
        assert_err(
            &d.err(),
            "meshes[0].primitives[1].targets",
            "has 1 morph targets but primitives[0] has 2",
        );

        // A weights pointer takes its width from the node's mesh.
        let mut d = Doc::new();
        d.channel(json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/nodes/1/weights"}}}),
            "LINEAR", &[0.0, 1.0], "SCALAR", &[0.0, 1.0, 1.0, 0.0]);
        let (set, _) = d.read().unwrap();
        assert_eq!(set.animations[0].tracks[0].width, 2);
        d.json["animations"][0]["channels"][0]["target"]["extensions"]["KHR_animation_pointer"]
            ["pointer"] = json!("/nodes/9/weights");
        assert_err(
            &d.err(),
            "animations[0].channels[0].target.extensions.KHR_animation_pointer.pointer",
            "nodes[9], which does not exist",
        );
    }
}
