//! What a sampler's accessors hold: a track's key times and values, read and checked.
//!
//! A used sampler becomes one [`Track`]. This module owns everything between the sampler's
//! JSON and that track: the interpolation, the input accessor (SCALAR FLOAT key times:
//! finite, non-negative, strictly increasing), the output accessor's type against what each
//! channel using the sampler animates, its count against the keys (× 3 for CUBICSPLINE,
//! × the morph-target count for weights), tight packing, finite values, and rotation keys
//! that are quaternions (zero is an error, off unit length a warning). The key times and the
//! output header are checked before the values are decoded, so the bake can check a track's
//! times ([`check_track_times`]) without holding its values, and decode it
//! ([`decode_track`]) when a worker takes it.

use serde_json::Value;

use super::plan::TrackPlan;
use super::targets::Target;
use crate::error::{Code, Error, Result, Warning};
use crate::io::accessor::{self, AccessorInfo, AccessorType, ComponentType};
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::track::pointer::ValueType;
use crate::track::{Interpolation, TargetPath, Track};

/// Decode one planned track: the accessors read and checked as
/// [`read_animations_in`](super::read_animations_in) does.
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
pub(super) enum Values {
    /// Decode and check the values.
    Decode,
    /// Stop after the output accessor's header: the track's `values` stay empty.
    Skip,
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
        Err(Error::new(
            Code::OutputTypeMismatch,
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
        TargetPath::Pointer(_) if t.pointer_type.is_some() => typed_shape(t, out, op, per_key),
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

/// [`output_shape`] of a pointer with an Object Model type: the accessor type the
/// extension's table gives for it (SCALAR for `float`, `float[]`, `int` and `bool`, VEC2 to
/// VEC4 for `float2` to `float4`); float types take FLOAT or integer components (converted),
/// `int` a non-normalized integer, `bool` UNSIGNED_BYTE.
fn typed_shape(t: &Target, out: &AccessorInfo, op: &str, per_key: usize) -> Result<(usize, usize)> {
    let Some(ty) = t.pointer_type else {
        return Err(Error::new(
            Code::Internal,
            op,
            "internal: an untyped pointer",
        ));
    };
    let want = match ty.width() {
        Some(1) | None => AccessorType::Scalar,
        Some(2) => AccessorType::Vec2,
        Some(3) => AccessorType::Vec3,
        _ => AccessorType::Vec4,
    };
    let component_ok = match ty {
        ValueType::Int => !out.normalized && out.component_type != ComponentType::F32,
        ValueType::Bool => !out.normalized && out.component_type == ComponentType::U8,
        _ => true,
    };
    if out.ty != want || !component_ok {
        let comp = match ty {
            ValueType::Int => " of a non-normalized integer type",
            ValueType::Bool => " UNSIGNED_BYTE",
            _ => "",
        };
        return Err(Error::new(
            Code::PointerTypeMismatch,
            op,
            format!(
                "is {} but the pointer ({}) is a {} property, which needs {}{comp}",
                out.describe(),
                t.place,
                ty.name(),
                want.name()
            ),
        ));
    }
    match ty.width() {
        Some(w) => Ok((w, 1)),
        None => {
            // float[]: the morph-target count, or what the counts say.
            let n = t.morph_count.unwrap_or_else(|| {
                if per_key > 0 && out.count.is_multiple_of(per_key) {
                    out.count / per_key
                } else {
                    1
                }
            });
            Ok((n, n))
        }
    }
}

/// Read `plan`'s sampler into a track: the interpolation, the key times, the output
/// accessor's header and (with [`Values::Decode`]) its values, each checked as the module
/// doc says.
pub(super) fn read_track(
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
            Error::new(
                Code::UnknownInterpolation,
                json::join(&sp, "interpolation"),
                format!("unknown interpolation \"{name}\" (LINEAR, STEP or CUBICSPLINE)"),
            )
        })?,
    };
    let ip = json::join(&sp, "input");
    let op = json::join(&sp, "output");
    if interpolation != Interpolation::Step {
        let discrete = users
            .iter()
            .find_map(|(_, t)| t.pointer_type.filter(|ty| !ty.is_float()));
        if let Some(ty) = discrete {
            return Err(Error::new(
                Code::PointerTypeMismatch,
                json::join(&sp, "interpolation"),
                format!(
                    "is {} but a channel animates a {} property through KHR_animation_pointer, \
                     which must use STEP",
                    interpolation.as_gltf(),
                    ty.name()
                ),
            ));
        }
    }
    let input = accessor_info(doc, sampler, "input", &sp)?;
    if input.ty != AccessorType::Scalar
        || input.component_type != ComponentType::F32
        || input.normalized
    {
        return Err(Error::new(
            Code::InputNotScalarFloat,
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
        return Err(Error::new(
            Code::CubicTooFewKeys,
            &sp,
            format!("CUBICSPLINE needs at least 2 keys, the input has {keys}"),
        ));
    }
    let output = accessor_info(doc, sampler, "output", &sp)?;
    check_packed(doc, &output, &op)?;

    // Every channel using the sampler must agree on what the values are.
    let (first_c, first) = match users.first() {
        Some(u) => u,
        None => {
            return Err(Error::new(
                Code::Internal,
                &sp,
                "the sampler is not used by any channel",
            ))
        }
    };
    let per_key = keys.saturating_mul(mult);
    let (width, elems_per_value) = output_shape(first, &output, &op, per_key)?;
    for (c, t) in users.iter().skip(1) {
        let shape = output_shape(t, &output, &op, per_key)?;
        if shape.0 != width || t.path.is_rotation() != first.path.is_rotation() {
            return Err(Error::new(Code::SamplerSharedMismatch,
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
        return Err(Error::new(
            Code::OutputCountMismatch,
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
    // The fast scan answers for finite values (a search per value stops the loop from
    // vectorizing); the search names the first bad one.
    let bad = if crate::scan::all_finite(&values) {
        None
    } else {
        values.iter().position(|v| !v.is_finite())
    };
    if let Some(j) = bad {
        return Err(Error::new(
            Code::ValueNotFinite,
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
        Some(s) if s as usize != info.element_size() => Err(Error::new(Code::AnimationDataStrided,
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
            return Err(Error::new(
                Code::TimeNotFinite,
                ip,
                format!("key {k} time is {t}, not a finite number"),
            ));
        }
        if t < 0.0 {
            return Err(Error::new(
                Code::TimeNegative,
                ip,
                format!("key {k} time {t} is negative"),
            ));
        }
        if let Some(p) = prev {
            if t <= p {
                return Err(Error::new(Code::TimesNotIncreasing,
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
        let q = values.get(at..at + 4).ok_or_else(|| {
            Error::new(Code::OutputCountMismatch, op, format!("key {k} is missing"))
        })?;
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        if norm < 1e-12 {
            return Err(Error::new(
                Code::RotationKeyZero,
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
        warnings.push(Warning::new(Code::RotationNotUnit,
            op,
            format!("{off} of {keys} rotation keys are not unit length (off by up to {worst:.3}); they are normalized"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use crate::io::animation::test_doc::{assert_err, translation, Doc};
    use crate::track::Interpolation;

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
}
