//! Reading every channel of every animation into typed [`Track`]s.
//!
//! [`read_animations`] owns the animation part of the document: channel targets (node paths
//! and `KHR_animation_pointer`), samplers, and the checks that make a track safe to bake —
//! key times finite, non-negative and strictly increasing; output type and count matching the
//! target and interpolation; values finite; rotations non-zero; one channel per target.
//! Every error is placed (`animations[0].samplers[2].input`,
//! `animations[1].channels[0].target.node`, …).

use std::collections::HashMap;

use serde_json::Value;

use crate::error::{Error, Result, Warning};
use crate::io::accessor::{self, AccessorInfo, AccessorType, ComponentType};
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::io::source::Asset;
use crate::track::{Animation, AnimationSet, Interpolation, TargetPath, Track};

/// Decode every animation of `asset`: one track per sampler that a channel uses.
pub fn read_animations(asset: &Asset) -> Result<(AnimationSet, Vec<Warning>)> {
    read_animations_in(&asset.json, &asset.buffers).map_err(|e| e.in_file(&asset.path))
}

/// [`read_animations`] on a document and its buffers (`buffers[i]` = `buffers[i]`'s bytes).
pub fn read_animations_in(doc: &Value, buffers: &[Bytes]) -> Result<(AnimationSet, Vec<Warning>)> {
    let mut warnings = Vec::new();
    let mut set = AnimationSet::default();
    for (a, anim) in json::opt_array(doc, "animations", "")?.iter().enumerate() {
        set.animations
            .push(read_animation(doc, buffers, a, anim, &mut warnings)?);
    }
    Ok((set, warnings))
}

/// One step of [`plan_animations`], in the order [`read_animations_in`] would take it.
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
    /// A sampler that a channel uses: [`decode_track`] reads it.
    Track(TrackPlan<'a>),
    /// The error the eager reader stops at (nothing follows it).
    Error(Error),
}

/// A used sampler, its channels resolved, its accessors not yet read.
#[derive(Debug, Clone)]
pub(crate) struct TrackPlan<'a> {
    a: usize,
    s: usize,
    sampler: &'a Value,
    users: Vec<(usize, Target)>,
}

/// Everything [`read_animations_in`] does except decoding the samplers' accessors: the
/// channel targets resolved, and one [`PlanItem::Track`] per used sampler to decode later
/// (one at a time, in any order, on any thread) with [`decode_track`]. Walking the items in
/// order and decoding each track gives exactly the eager reader's tracks, warnings and
/// first error; the bake uses this to hold only the tracks its workers are baking.
pub(crate) fn plan_animations(doc: &Value) -> Vec<PlanItem<'_>> {
    let mut items = Vec::new();
    let list = match json::opt_array(doc, "animations", "") {
        Ok(l) => l,
        Err(e) => {
            items.push(PlanItem::Error(e));
            return items;
        }
    };
    for (a, anim) in list.iter().enumerate() {
        if let Err(e) = plan_animation(doc, a, anim, &mut items) {
            items.push(PlanItem::Error(e));
            break;
        }
    }
    items
}

/// Decode one planned track: the accessors read and checked as [`read_animations_in`] does.
pub(crate) fn decode_track(
    doc: &Value,
    buffers: &[Bytes],
    plan: &TrackPlan<'_>,
) -> Result<(Track, Vec<Warning>)> {
    let mut warnings = Vec::new();
    let t = read_track(doc, buffers, plan, Values::Decode, &mut warnings)?;
    Ok((t, warnings))
}

/// [`decode_track`] up to the values: the sampler, the key times (decoded and checked) and
/// the output accessor's header (type, count, packing) — every check but those of the
/// values themselves (their bytes in the buffer, finiteness, quaternion lengths), which
/// [`decode_track`] of the same plan makes. The track's `values` are empty. No warnings
/// come from this part.
pub(crate) fn check_track_times(
    doc: &Value,
    buffers: &[Bytes],
    plan: &TrackPlan<'_>,
) -> Result<Track> {
    read_track(doc, buffers, plan, Values::Skip, &mut Vec::new())
}

/// Whether [`read_track`] decodes the output values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Values {
    Decode,
    Skip,
}

/// What one channel animates, resolved.
#[derive(Debug, Clone)]
struct Target {
    node: Option<usize>,
    path: TargetPath,
    /// The morph-target count for weights (node path or a resolvable weights pointer).
    morph_count: Option<usize>,
    /// The place of the channel's target, for messages.
    place: String,
}

fn read_animation(
    doc: &Value,
    buffers: &[Bytes],
    a: usize,
    anim: &Value,
    warnings: &mut Vec<Warning>,
) -> Result<Animation> {
    let mut items = Vec::new();
    plan_animation(doc, a, anim, &mut items)?;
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

/// Resolve `animations[a]`'s channels and push its items (an error stops it: the items
/// pushed so far stay, as the eager reader would have taken them).
fn plan_animation<'a>(
    doc: &'a Value,
    a: usize,
    anim: &'a Value,
    items: &mut Vec<PlanItem<'a>>,
) -> Result<()> {
    let mut warnings = Vec::new();
    let r = plan_animation_inner(doc, a, anim, items, &mut warnings);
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
    a: usize,
    anim: &'a Value,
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
        warnings.push(Warning::new(&ap, "the animation has no channels"));
    }
    // Channels: resolve targets, refuse duplicates, group by sampler.
    let mut users: Vec<Vec<(usize, Target)>> = vec![Vec::new(); samplers.len()];
    let mut seen: HashMap<String, (usize, bool)> = HashMap::new();
    for (c, ch) in channels.iter().enumerate() {
        let cp = format!("{ap}.channels[{c}]");
        let ch = json::object(ch, &cp)?;
        let s = json::req_usize(ch, "sampler", &cp)?;
        let tp = json::join(&cp, "target");
        let target = json::object(
            ch.get("target")
                .ok_or_else(|| Error::input(&tp, "is required but missing"))?,
            &tp,
        )?;
        let Some((t, key)) = channel_target(doc, target, &tp, warnings)? else {
            continue;
        };
        let slot = users.get_mut(s).ok_or_else(|| {
            Error::input(
                json::join(&cp, "sampler"),
                format!(
                    "refers to samplers[{s}], but the animation has {} samplers",
                    samplers.len()
                ),
            )
        })?;
        if let Some((prev, prev_is_pointer)) = seen.insert(key.clone(), (c, t.node.is_none())) {
            let message = format!(
                "animates {key}, which channels[{prev}] of this animation already animates"
            );
            // glTF forbids a (node, path) target twice. Pointer duplicates are refused by the
            // extension too, but real exporters (UnityGLTF) write them: warn, keep both.
            if t.node.is_some() && !prev_is_pointer {
                return Err(Error::input(&tp, message));
            }
            warnings.push(Warning::new(&tp, message));
        }
        slot.push((c, t));
    }

    for (s, (sampler, users)) in samplers.iter().zip(users).enumerate() {
        if users.is_empty() {
            items.push(PlanItem::Warning(Warning::new(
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

/// Resolve a channel's target; `None` for a channel to ignore (no node). Also returns the
/// target's identity (`/nodes/3/rotation`, or the pointer) for the duplicate check.
fn channel_target(
    doc: &Value,
    target: &Value,
    tp: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Option<(Target, String)>> {
    let path = json::opt_str(target, "path", tp)?
        .ok_or_else(|| Error::input(json::join(tp, "path"), "is required but missing"))?;
    let node = json::opt_usize(target, "node", tp)?;
    let node_path = match path {
        "translation" => Some(TargetPath::Translation),
        "rotation" => Some(TargetPath::Rotation),
        "scale" => Some(TargetPath::Scale),
        "weights" => Some(TargetPath::Weights),
        "pointer" => None,
        other => {
            return Err(Error::input(
                json::join(tp, "path"),
                format!("unknown target path \"{other}\" (translation, rotation, scale, weights or pointer)"),
            ))
        }
    };
    if let Some(path_kind) = node_path {
        let np = json::join(tp, "node");
        let Some(n) = node else {
            warnings.push(Warning::new(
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
        .ok_or_else(|| Error::input(&pp, "is required for path \"pointer\" but missing"))?;
    let pointer = pointer
        .as_str()
        .ok_or_else(|| Error::input(&pp, "must be a string"))?;
    if !pointer.starts_with('/') {
        return Err(Error::input(
            &pp,
            format!("\"{pointer}\" is not a JSON pointer (it must start with '/')"),
        ));
    }
    if node.is_some() {
        warnings.push(Warning::new(
            json::join(tp, "node"),
            "a pointer channel must not have a node; the node is ignored",
        ));
    }
    if let Some(missing) = missing_array_item(doc, pointer) {
        warnings.push(Warning::new(
            &pp,
            format!("\"{pointer}\" refers to {missing}, which is not in the document"),
        ));
    }
    let morph_count = pointer_morph_count(doc, pointer, &pp)?;
    Ok(Some((
        Target {
            node: None,
            path: TargetPath::Pointer(pointer.to_string()),
            morph_count,
            place: tp.to_string(),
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
/// resolves to a mesh with targets.
fn pointer_morph_count(doc: &Value, pointer: &str, pp: &str) -> Result<Option<usize>> {
    let parts: Vec<&str> = pointer.split('/').collect();
    let (kind, index) = match parts.as_slice() {
        ["", kind @ ("nodes" | "meshes"), i, "weights"] => match i.parse::<usize>() {
            Ok(i) => (*kind, i),
            Err(_) => return Ok(None),
        },
        _ => return Ok(None),
    };
    let exists = json::opt_array(doc, kind, "")?.get(index).is_some();
    if !exists {
        return Err(Error::input(
            pp,
            format!("\"{pointer}\" refers to {kind}[{index}], which does not exist"),
        ));
    }
    Ok(Some(if kind == "nodes" {
        node_morph_count(doc, index, pp)?
    } else {
        mesh_morph_count(doc, index, pp)?
    }))
}

/// The morph-target count of `nodes[n]`'s mesh (error when it has none); `place` is the
/// property naming the node.
fn node_morph_count(doc: &Value, n: usize, place: &str) -> Result<usize> {
    let np = format!("nodes[{n}]");
    let node = json::item(doc, "nodes", n, place)?;
    let Some(m) = json::opt_usize(node, "mesh", &np)? else {
        return Err(Error::input(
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
                return Err(Error::input(
                    json::join(&pp, "targets"),
                    format!("has {n} morph targets but primitives[0] has {c}"),
                ))
            }
            Some(_) => {}
        }
    }
    let count = count.unwrap_or(0);
    if count == 0 {
        return Err(Error::input(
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
        Some(w) if w.as_array().map_or(0, Vec::len) != count => Err(Error::input(
            json::join(place, "weights"),
            format!(
                "has {} weights but {owner} has {count} morph targets",
                w.as_array().map_or(0, Vec::len)
            ),
        )),
        _ => Ok(()),
    }
}

/// Whether `info` is FLOAT or a normalized 8-/16-bit integer.
fn float_or_normalized(info: &AccessorInfo) -> bool {
    info.component_type == ComponentType::F32 || info.normalized
}

/// Check the output accessor's type against what `t` animates and return the track width
/// and the number of output elements per stored key value (1, or the width for SCALAR
/// weights). `per_key` is keys × (3 for CUBICSPLINE) for the weights-pointer fallback.
fn output_shape(
    t: &Target,
    out: &AccessorInfo,
    op: &str,
    per_key: usize,
) -> Result<(usize, usize)> {
    let bad = |want: &str| {
        Err(Error::input(
            op,
            format!(
                "is {} but {} ({}) needs {want}",
                out.describe(),
                t.path.as_gltf(),
                t.place
            ),
        ))
    };
    let comps = out.components();
    match &t.path {
        TargetPath::Translation | TargetPath::Scale => {
            if out.ty != AccessorType::Vec3 || out.component_type != ComponentType::F32 {
                return bad("VEC3 FLOAT");
            }
            Ok((3, 1))
        }
        TargetPath::Rotation => {
            if out.ty != AccessorType::Vec4 || !float_or_normalized(out) {
                return bad("VEC4 FLOAT or a normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT");
            }
            Ok((4, 1))
        }
        TargetPath::Weights => {
            if out.ty != AccessorType::Scalar || !float_or_normalized(out) {
                return bad("SCALAR FLOAT or a normalized BYTE/UNSIGNED_BYTE/SHORT/UNSIGNED_SHORT");
            }
            let n = t.morph_count.unwrap_or(1);
            Ok((n, n))
        }
        TargetPath::Pointer(p) => {
            if out.ty.is_matrix() || !float_or_normalized(out) {
                return bad("FLOAT (or normalized integer) SCALAR, VEC2, VEC3 or VEC4");
            }
            if let Some(n) = t.morph_count {
                if out.ty != AccessorType::Scalar {
                    return bad("SCALAR for morph weights");
                }
                return Ok((n, n));
            }
            if out.ty == AccessorType::Scalar && p.ends_with("/weights") {
                // An unresolvable weights pointer: the width is what the counts say.
                if per_key > 0 && out.count.is_multiple_of(per_key) {
                    let n = out.count / per_key;
                    return Ok((n, n));
                }
            }
            Ok((comps, 1))
        }
    }
}

fn read_track(
    doc: &Value,
    buffers: &[Bytes],
    plan: &TrackPlan<'_>,
    decode: Values,
    warnings: &mut Vec<Warning>,
) -> Result<Track> {
    let (a, s, sampler, users) = (plan.a, plan.s, plan.sampler, plan.users.as_slice());
    let sp = format!("animations[{a}].samplers[{s}]");
    let sampler = json::object(sampler, &sp)?;
    let interpolation = match json::opt_str(sampler, "interpolation", &sp)? {
        None => Interpolation::Linear,
        Some(name) => Interpolation::from_gltf(name).ok_or_else(|| {
            Error::input(
                json::join(&sp, "interpolation"),
                format!("unknown interpolation \"{name}\" (LINEAR, STEP or CUBICSPLINE)"),
            )
        })?,
    };
    let ip = json::join(&sp, "input");
    let op = json::join(&sp, "output");
    let input = accessor_info(doc, sampler, "input", &sp)?;
    if input.ty != AccessorType::Scalar
        || input.component_type != ComponentType::F32
        || input.normalized
    {
        return Err(Error::input(
            &ip,
            format!(
                "key times must be SCALAR FLOAT, found {} (accessors[{}])",
                input.describe(),
                input.index
            ),
        ));
    }
    check_packed(doc, &input, &ip)?;
    // Decoded first: its bounds are checked before anything is allocated, so a huge count
    // is refused as what it is, not as a mismatch with the output.
    let times = accessor::read_accessor(doc, buffers, input.index, &ip)?.values;
    check_times(&times, &ip)?;
    let keys = input.count;
    let mult = if interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    if interpolation == Interpolation::CubicSpline && keys < 2 {
        return Err(Error::input(
            &sp,
            format!("CUBICSPLINE needs at least 2 keys, the input has {keys}"),
        ));
    }
    let output = accessor_info(doc, sampler, "output", &sp)?;
    check_packed(doc, &output, &op)?;

    // Every channel using the sampler must agree on what the values are.
    let (first_c, first) = match users.first() {
        Some(u) => u,
        None => return Err(Error::input(&sp, "the sampler is not used by any channel")),
    };
    let per_key = keys.saturating_mul(mult);
    let (width, elems_per_value) = output_shape(first, &output, &op, per_key)?;
    for (c, t) in users.iter().skip(1) {
        let shape = output_shape(t, &output, &op, per_key)?;
        if shape.0 != width || t.path.is_rotation() != first.path.is_rotation() {
            return Err(Error::input(
                format!("animations[{a}].channels[{c}].sampler"),
                format!(
                    "samplers[{s}] is shared with channels[{first_c}], which animates {} values of width {width}; this channel needs {} of width {}",
                    first.path.as_gltf(),
                    t.path.as_gltf(),
                    shape.0
                ),
            ));
        }
    }

    let expected = keys
        .checked_mul(mult)
        .and_then(|n| n.checked_mul(elems_per_value));
    if expected != Some(output.count) {
        let morph = if elems_per_value > 1 {
            format!(" × {elems_per_value} morph targets")
        } else {
            String::new()
        };
        let cubic = if mult == 3 { " × 3 (CUBICSPLINE)" } else { "" };
        return Err(Error::input(
            &op,
            format!(
                "output count {} does not match the input: {keys} keys{cubic}{morph} need {}",
                output.count,
                expected.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string())
            ),
        ));
    }

    if decode == Values::Skip {
        return Ok(Track {
            animation: a,
            channel: *first_c,
            sampler: s,
            node: first.node,
            path: first.path.clone(),
            interpolation,
            times,
            width,
            values: Vec::new(),
        });
    }
    let values = accessor::read_accessor(doc, buffers, output.index, &op)?.values;
    // The fast scan answers for finite values (a search per value stopped vectorization
    // and was ~4 % of a reference bake); the search names the first bad one.
    let bad = if crate::scan::all_finite(&values) {
        None
    } else {
        values.iter().position(|v| !v.is_finite())
    };
    if let Some(j) = bad {
        return Err(Error::input(
            &op,
            format!(
                "value {j} (key {}) is {}, not a finite number",
                j / (width * mult).max(1),
                values.get(j).copied().unwrap_or(f64::NAN)
            ),
        ));
    }
    let path = first.path.clone();
    if path.is_rotation() && width == 4 {
        check_quaternions(&values, keys, mult, &output, &op, warnings)?;
    }
    Ok(Track {
        animation: a,
        channel: *first_c,
        sampler: s,
        node: first.node,
        path,
        interpolation,
        times,
        width,
        values,
    })
}

/// Animation data must be tightly packed: glTF 2.0 allows `byteStride` only on buffer views
/// of vertex attributes. A stride equal to the element size changes nothing and is accepted;
/// any other is refused rather than guessed at.
fn check_packed(doc: &Value, info: &AccessorInfo, user: &str) -> Result<()> {
    let view = doc
        .get("accessors")
        .and_then(|a| a.get(info.index))
        .and_then(|a| a.get("bufferView"))
        .and_then(Value::as_u64);
    let Some(v) = view else { return Ok(()) };
    let stride = doc
        .get("bufferViews")
        .and_then(|b| b.get(v as usize))
        .and_then(|b| b.get("byteStride"))
        .and_then(Value::as_u64);
    match stride {
        Some(s) if s as usize != info.element_size() => Err(Error::input(
            format!("bufferViews[{v}].byteStride"),
            format!(
                "byteStride {s} on animation data ({user} reads accessors[{}]): keyframe data must be tightly packed ({} bytes per element)",
                info.index,
                info.element_size()
            ),
        )),
        _ => Ok(()),
    }
}

/// The header of the accessor `sampler[key]` refers to.
fn accessor_info(doc: &Value, sampler: &Value, key: &str, sp: &str) -> Result<AccessorInfo> {
    let index = json::req_usize(sampler, key, sp)?;
    accessor::accessor_info(doc, index, &json::join(sp, key))
}

/// Key times: finite, non-negative, strictly increasing.
fn check_times(times: &[f64], ip: &str) -> Result<()> {
    // The fast scan answers for good times; the loop below names the first bad one.
    if times.first().is_none_or(|&t| t >= 0.0) && crate::scan::increasing_finite(times) {
        return Ok(());
    }
    let mut prev: Option<f64> = None;
    for (k, &t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(Error::input(
                ip,
                format!("key {k} time is {t}, not a finite number"),
            ));
        }
        if t < 0.0 {
            return Err(Error::input(ip, format!("key {k} time {t} is negative")));
        }
        if let Some(p) = prev {
            if t <= p {
                return Err(Error::input(
                    ip,
                    format!(
                        "times are not strictly increasing: key {k} at {t} s does not come after key {} at {p} s",
                        k - 1
                    ),
                ));
            }
        }
        prev = Some(t);
    }
    Ok(())
}

/// Rotation key values (not CUBICSPLINE tangents): a zero quaternion is an error, a non-unit
/// one a warning (the spline normalizes). Quantized keys get a tolerance of a few steps.
fn check_quaternions(
    values: &[f64],
    keys: usize,
    mult: usize,
    out: &AccessorInfo,
    op: &str,
    warnings: &mut Vec<Warning>,
) -> Result<()> {
    let tol = match out.component_type {
        ComponentType::I8 | ComponentType::U8 => 4.0 / 127.0,
        ComponentType::I16 | ComponentType::U16 => 4.0 / 32767.0,
        _ => 1e-3,
    };
    let value_slot = if mult == 3 { 1 } else { 0 };
    let mut off = 0usize;
    let mut worst = 0.0f64;
    for k in 0..keys {
        let at = (k * mult + value_slot) * 4;
        let q = values
            .get(at..at + 4)
            .ok_or_else(|| Error::input(op, format!("key {k} is missing")))?;
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if norm < 1e-12 {
            return Err(Error::input(
                op,
                format!("key {k} is a zero quaternion, which is no rotation"),
            ));
        }
        let d = (norm - 1.0).abs();
        if d > tol {
            off += 1;
            worst = worst.max(d);
        }
    }
    if off > 0 {
        warnings.push(Warning::new(
            op,
            format!("{off} of {keys} rotation keys are not unit length (off by up to {worst:.3}); they are normalized"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::source::parse_asset;
    use base64::Engine;
    use serde_json::json;
    use std::path::Path;

    /// A document under construction: every accessor gets its own 4-aligned buffer view.
    struct Doc {
        json: Value,
        buf: Vec<u8>,
    }

    impl Doc {
        /// Node 0 without a mesh, node 1 with mesh 0 (2 morph targets), mesh 1 without targets.
        fn new() -> Self {
            Doc {
                json: json!({
                    "asset": {"version": "2.0"},
                    "nodes": [{}, {"mesh": 0}, {"mesh": 1}],
                    "meshes": [
                        {"primitives": [{"attributes": {}, "targets": [{}, {}]}]},
                        {"primitives": [{"attributes": {}}]}
                    ],
                    "accessors": [], "bufferViews": [],
                    "animations": [{"channels": [], "samplers": []}]
                }),
                buf: Vec::new(),
            }
        }

        fn raw(
            &mut self,
            ty: &str,
            ct: u64,
            normalized: bool,
            count: usize,
            bytes: &[u8],
        ) -> usize {
            let views = self.json["bufferViews"].as_array_mut().unwrap();
            views.push(
                json!({"buffer": 0, "byteOffset": self.buf.len(), "byteLength": bytes.len()}),
            );
            let view = views.len() - 1;
            self.buf.extend_from_slice(bytes);
            while !self.buf.len().is_multiple_of(4) {
                self.buf.push(0);
            }
            let accs = self.json["accessors"].as_array_mut().unwrap();
            accs.push(json!({"bufferView": view, "componentType": ct, "normalized": normalized, "type": ty, "count": count}));
            accs.len() - 1
        }

        fn floats(&mut self, ty: &str, v: &[f32]) -> usize {
            let n = AccessorType::from_gltf(ty).unwrap().components();
            let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
            self.raw(ty, 5126, false, v.len() / n, &bytes)
        }

        /// Add a sampler and a channel using it; returns the sampler index.
        fn channel(
            &mut self,
            target: Value,
            interp: &str,
            times: &[f32],
            ty: &str,
            values: &[f32],
        ) -> usize {
            let input = self.floats("SCALAR", times);
            let output = self.floats(ty, values);
            self.channel_with(target, interp, input, output)
        }

        fn channel_with(
            &mut self,
            target: Value,
            interp: &str,
            input: usize,
            output: usize,
        ) -> usize {
            let anim = &mut self.json["animations"][0];
            let samplers = anim["samplers"].as_array_mut().unwrap();
            samplers.push(json!({"input": input, "output": output, "interpolation": interp}));
            let s = samplers.len() - 1;
            anim["channels"]
                .as_array_mut()
                .unwrap()
                .push(json!({"sampler": s, "target": target}));
            s
        }

        fn read(&self) -> Result<(AnimationSet, Vec<Warning>)> {
            read_animations_in(&self.json, &[self.buf.clone().into()])
        }

        fn err(&self) -> Error {
            self.read().unwrap_err()
        }
    }

    fn translation(node: usize) -> Value {
        json!({"node": node, "path": "translation"})
    }

    fn assert_err(e: &Error, place: &str, msg: &str) {
        assert_eq!(e.place, place, "{e}");
        assert!(e.message.contains(msg), "wanted '{msg}' in: {e}");
    }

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

    #[test]
    fn sampler_errors() {
        let mut d = Doc::new();
        d.channel(
            translation(0),
            "LINEAR",
            &[0.0, 1.0, 2.0],
            "VEC3",
            &[0.0; 9],
        );
        let base = d;
        let fresh = || Doc {
            json: base.json.clone(),
            buf: base.buf.clone(),
        };
        let sp = "animations[0].samplers[0]";

        let mut d = fresh();
        d.json["animations"][0]["samplers"][0]["interpolation"] = json!("SMOOTH");
        assert_err(
            &d.err(),
            &format!("{sp}.interpolation"),
            "unknown interpolation \"SMOOTH\"",
        );
        d.json["animations"][0]["samplers"][0]
            .as_object_mut()
            .unwrap()
            .remove("interpolation");
        assert_eq!(
            d.read().unwrap().0.animations[0].tracks[0].interpolation,
            Interpolation::Linear
        );

        let mut d = fresh();
        d.json["animations"][0]["samplers"][0]["input"] = json!(9);
        assert_err(
            &d.err(),
            &format!("{sp}.input"),
            "refers to accessors[9], but the document has 2",
        );
        let mut d = fresh();
        d.json["animations"][0]["samplers"][0]
            .as_object_mut()
            .unwrap()
            .remove("output");
        assert_err(&d.err(), &format!("{sp}.output"), "required");

        // Input: SCALAR FLOAT only.
        let mut d = fresh();
        d.json["accessors"][0]["type"] = json!("VEC3");
        d.json["accessors"][0]["count"] = json!(1);
        assert_err(
            &d.err(),
            &format!("{sp}.input"),
            "key times must be SCALAR FLOAT, found VEC3 FLOAT",
        );
        let mut d = fresh();
        d.json["accessors"][0]["componentType"] = json!(5123);
        assert_err(&d.err(), &format!("{sp}.input"), "SCALAR UNSIGNED_SHORT");

        // Output type and count.
        let mut d = fresh();
        d.json["accessors"][1]["type"] = json!("VEC4");
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "is VEC4 FLOAT but translation (animations[0].channels[0].target) needs VEC3 FLOAT",
        );
        let mut d = fresh();
        d.json["accessors"][1]["count"] = json!(2);
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "output count 2 does not match the input: 3 keys need 3",
        );
        let mut d = fresh();
        d.json["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "output count 3 does not match the input: 3 keys × 3 (CUBICSPLINE) need 9",
        );
    }

    #[test]
    fn time_and_value_errors() {
        let sp = "animations[0].samplers[0]";
        for (times, msg) in [
            (
                vec![0.0, 1.0, 1.0],
                "not strictly increasing: key 2 at 1 s does not come after key 1 at 1 s",
            ),
            (
                vec![0.0, 2.0, 1.0],
                "key 2 at 1 s does not come after key 1 at 2 s",
            ),
            (vec![-1.0, 0.0, 1.0], "key 0 time -1 is negative"),
            (
                vec![0.0, f32::NAN, 1.0],
                "key 1 time is NaN, not a finite number",
            ),
            (vec![0.0, 1.0, f32::INFINITY], "key 2 time is inf"),
        ] {
            let mut d = Doc::new();
            d.channel(translation(0), "LINEAR", &times, "VEC3", &[0.0; 9]);
            assert_err(&d.err(), &format!("{sp}.input"), msg);
        }
        let mut d = Doc::new();
        d.channel(
            translation(0),
            "LINEAR",
            &[0.0, 1.0],
            "VEC3",
            &[0.0, 0.0, 0.0, 0.0, f32::NAN, 0.0],
        );
        assert_err(&d.err(), &format!("{sp}.output"), "value 4 (key 1) is NaN");

        let mut d = Doc::new();
        d.channel(translation(0), "CUBICSPLINE", &[0.0], "VEC3", &[0.0; 9]);
        assert_err(
            &d.err(),
            sp,
            "CUBICSPLINE needs at least 2 keys, the input has 1",
        );
    }

    #[test]
    fn rotation_checks() {
        let sp = "animations[0].samplers[0]";
        let rot = json!({"node": 0, "path": "rotation"});
        let mut d = Doc::new();
        d.channel(
            rot.clone(),
            "LINEAR",
            &[0.0, 1.0],
            "VEC4",
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        );
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "key 1 is a zero quaternion",
        );

        let mut d = Doc::new();
        d.channel(
            rot.clone(),
            "LINEAR",
            &[0.0, 1.0],
            "VEC4",
            &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0],
        );
        let (_, w) = d.read().unwrap();
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].place, format!("{sp}.output"));
        assert!(
            w[0].message
                .starts_with("1 of 2 rotation keys are not unit length"),
            "{}",
            w[0]
        );

        // CUBICSPLINE: tangents may be anything (zero), only values are checked.
        let mut d = Doc::new();
        let mut v = vec![0.0f32; 24];
        v[7] = 1.0;
        v[19] = 1.0;
        d.channel(rot.clone(), "CUBICSPLINE", &[0.0, 1.0], "VEC4", &v);
        let (set, w) = d.read().unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(set.animations[0].tracks[0].key(1), &[0.0, 0.0, 0.0, 1.0]);

        // Normalized BYTE keys within quantization are not warned about.
        let mut d = Doc::new();
        let input = d.floats("SCALAR", &[0.0, 1.0]);
        let output = d.raw("VEC4", 5120, true, 2, &[0, 0, 0, 127, 90, 0, 0, 90]);
        d.channel_with(rot.clone(), "LINEAR", input, output);
        let (_, w) = d.read().unwrap();
        assert!(w.is_empty(), "{w:?}");
        // Not normalized bytes are refused.
        d.json["accessors"][1]["normalized"] = json!(false);
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "is VEC4 BYTE but rotation",
        );
        // Translation must be FLOAT even when normalized.
        let mut d = Doc::new();
        let input = d.floats("SCALAR", &[0.0]);
        let output = d.raw("VEC3", 5121, true, 1, &[1, 2, 3]);
        d.channel_with(translation(0), "LINEAR", input, output);
        assert_err(
            &d.err(),
            &format!("{sp}.output"),
            "VEC3 UNSIGNED_BYTE normalized but translation",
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

    #[test]
    fn shared_sampler_must_fit_every_channel() {
        let mut d = Doc::new();
        d.channel(translation(0), "LINEAR", &[0.0], "VEC3", &[1.0, 2.0, 3.0]);
        d.json["animations"][0]["channels"]
            .as_array_mut()
            .unwrap()
            .push(json!({"sampler": 0, "target": {"node": 0, "path": "rotation"}}));
        assert_err(&d.err(), "animations[0].samplers[0].output", "needs VEC4");
        d.json["animations"][0]["channels"][1]["target"] = json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/materials/0/emissiveFactor"}}});
        d.json["materials"] = json!([{}]);
        let (set, _) = d.read().unwrap();
        assert_eq!(set.animations[0].tracks.len(), 1);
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
        assert_eq!(e.to_string(), "walk.gltf: animations[0].samplers[0].interpolation: unknown interpolation \"HERMITE\" (LINEAR, STEP or CUBICSPLINE)");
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
