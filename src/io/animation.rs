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
use crate::io::json;
use crate::io::source::Asset;
use crate::track::{Animation, AnimationSet, Interpolation, TargetPath, Track};

/// Decode every animation of `asset`: one track per sampler that a channel uses.
pub fn read_animations(asset: &Asset) -> Result<(AnimationSet, Vec<Warning>)> {
    read_animations_in(&asset.json, &asset.buffers).map_err(|e| e.in_file(&asset.path))
}

/// [`read_animations`] on a document and its buffers (`buffers[i]` = `buffers[i]`'s bytes).
pub fn read_animations_in(
    doc: &Value,
    buffers: &[Vec<u8>],
) -> Result<(AnimationSet, Vec<Warning>)> {
    let mut warnings = Vec::new();
    let mut set = AnimationSet::default();
    for (a, anim) in json::opt_array(doc, "animations", "")?.iter().enumerate() {
        set.animations
            .push(read_animation(doc, buffers, a, anim, &mut warnings)?);
    }
    Ok((set, warnings))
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
    buffers: &[Vec<u8>],
    a: usize,
    anim: &Value,
    warnings: &mut Vec<Warning>,
) -> Result<Animation> {
    let ap = format!("animations[{a}]");
    let anim = json::object(anim, &ap)?;
    let name = json::opt_str(anim, "name", &ap)?.map(str::to_string);
    let channels = json::opt_array(anim, "channels", &ap)?;
    let samplers = json::opt_array(anim, "samplers", &ap)?;
    if channels.is_empty() {
        warnings.push(Warning::new(&ap, "the animation has no channels"));
    }

    // Channels: resolve targets, refuse duplicates, group by sampler.
    let mut users: Vec<Vec<(usize, Target)>> = vec![Vec::new(); samplers.len()];
    let mut seen: HashMap<String, usize> = HashMap::new();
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
        if let Some(prev) = seen.insert(key.clone(), c) {
            return Err(Error::input(
                &tp,
                format!(
                    "animates {key}, which channels[{prev}] of this animation already animates"
                ),
            ));
        }
        slot.push((c, t));
    }

    let mut tracks = Vec::new();
    for (s, (sampler, users)) in samplers.iter().zip(users).enumerate() {
        if users.is_empty() {
            warnings.push(Warning::new(
                format!("{ap}.samplers[{s}]"),
                "the sampler is not used by any channel",
            ));
            continue;
        }
        tracks.push(read_track(doc, buffers, a, s, sampler, &users, warnings)?);
    }
    Ok(Animation {
        index: a,
        name,
        tracks,
    })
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
    let parent = pointer.rsplit_once('/').map_or("", |(p, _)| p);
    if doc.pointer(parent).is_none() {
        warnings.push(Warning::new(
            &pp,
            format!("\"{pointer}\" points into an object that is not in the document"),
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
    if let Some(w) = node.get("weights") {
        let len = w.as_array().map_or(0, Vec::len);
        if len != count {
            return Err(Error::input(
                json::join(&np, "weights"),
                format!("has {len} weights but meshes[{m}] has {count} morph targets"),
            ));
        }
    }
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
    if let Some(w) = mesh.get("weights") {
        let len = w.as_array().map_or(0, Vec::len);
        if len != count {
            return Err(Error::input(
                json::join(&mp, "weights"),
                format!("has {len} weights but the mesh has {count} morph targets"),
            ));
        }
    }
    Ok(count)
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
                if per_key > 0 && out.count % per_key == 0 {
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
    buffers: &[Vec<u8>],
    a: usize,
    s: usize,
    sampler: &Value,
    users: &[(usize, Target)],
    warnings: &mut Vec<Warning>,
) -> Result<Track> {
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

    // Every channel using the sampler must agree on what the values are.
    let (first_c, first) = match users.first() {
        Some(u) => u,
        None => return Err(Error::input(&sp, "the sampler is not used by any channel")),
    };
    let per_key = keys * mult;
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
                "has {} elements but {keys} keys{cubic}{morph} need {}",
                output.count,
                expected.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string())
            ),
        ));
    }

    let times = accessor::read_accessor(doc, buffers, input.index, &ip)?.values;
    check_times(&times, &ip)?;
    let values = accessor::read_accessor(doc, buffers, output.index, &op)?.values;
    if let Some(j) = values.iter().position(|v| !v.is_finite()) {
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

/// The header of the accessor `sampler[key]` refers to.
fn accessor_info(doc: &Value, sampler: &Value, key: &str, sp: &str) -> Result<AccessorInfo> {
    let index = json::req_usize(sampler, key, sp)?;
    accessor::accessor_info(doc, index, &json::join(sp, key))
}

/// Key times: finite, non-negative, strictly increasing.
fn check_times(times: &[f64], ip: &str) -> Result<()> {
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
