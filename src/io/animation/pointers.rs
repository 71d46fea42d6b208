//! A `KHR_animation_pointer` pointer resolved against its document, as the extension says.
//!
//! The extension requires that "the JSON Pointer MUST point to a property defined in the
//! asset", where a property is defined "if it is present in the asset explicitly or if it
//! has a default value and its enclosing object is present", and that the output accessor
//! be compatible with the property's Object Model type; `int` and `bool` properties "MUST
//! use STEP interpolation". This module owns those checks for a channel the bake will
//! interpret ([`crate::PointerMode::Bake`]), with the type and defaults of
//! [`crate::track::pointer`]:
//!
//! - a pointer through an array element the document lacks (`/materials/99/…`), through an
//!   object the document lacks (an extension object, a camera's `perspective`, a light's
//!   `spot`, a texture info), or to a property without a default that is absent
//!   (`/cameras/0/perspective/zfar`): the file is invalid, an error placed at the pointer;
//! - a pointer the Object Model has no property for (`/materials/5/normalTexture/offset`):
//!   kept unbaked, with a warning — there is nothing to type it by, and engines ignore it;
//! - a pointer into an extension the table does not list, or into `extras`: its type is
//!   unknown, so a float sampler on it is baked component-wise, with a warning.
//!
//! `pbrMetallicRoughness` and a node's `weights` may be absent: the specification gives
//! their contents defaults (the material's factors, the mesh's weights).

use serde_json::Value;

use crate::error::{Code, Error, Result, Warning};
use crate::track::pointer::{self, is_index, Lookup, ValueType};

/// Check `pointer` (at `pp`, the place of the channel's pointer) against `doc`: its type
/// when the Object Model gives one (`None` for a pointer kept or baked untyped), an error
/// when the pointer makes the file invalid, and the warnings of the module doc.
pub(super) fn resolve(
    doc: &Value,
    pointer: &str,
    pp: &str,
    warnings: &mut Vec<Warning>,
) -> Result<Option<ValueType>> {
    match pointer::lookup(pointer) {
        Lookup::Known(prop) => {
            walk(doc, pointer, pp, prop.has_default)?;
            Ok(Some(prop.ty))
        }
        Lookup::Unknown(owner) => {
            walk_items(doc, pointer, pp)?;
            warnings.push(Warning::new(
                Code::PointerUntyped,
                pp,
                format!(
                    "no Object Model type is known for \"{pointer}\" ({owner}): a LINEAR or \
                     CUBICSPLINE sampler on it is baked component-wise as a float vector"
                ),
            ));
            Ok(None)
        }
        Lookup::NotInModel => {
            walk_items(doc, pointer, pp)?;
            warnings.push(Warning::new(
                Code::PointerNotInObjectModel,
                pp,
                format!(
                    "\"{pointer}\" is no animatable property of the glTF Asset Object Model; \
                     the channel is kept as it is"
                ),
            ));
            Ok(None)
        }
    }
}

/// The segments of a JSON pointer, unescaped (`~1` is `/`, `~0` is `~`).
fn segments(pointer: &str) -> impl Iterator<Item = String> + '_ {
    pointer
        .split('/')
        .skip(1)
        .map(|s| s.replace("~1", "/").replace("~0", "~"))
}

/// Follow a typed pointer through `doc`: every array element and enclosing object must
/// exist (but for the defaulted objects of the module doc); the property itself may be
/// absent only when it `has_default`.
fn walk(doc: &Value, pointer: &str, pp: &str, has_default: bool) -> Result<()> {
    let segs: Vec<String> = segments(pointer).collect();
    let mut cur = doc;
    let mut walked = String::new();
    for (i, seg) in segs.iter().enumerate() {
        let last = i + 1 == segs.len();
        let parent = walked.clone();
        walked.push('/');
        walked.push_str(seg);
        cur = match cur {
            Value::Array(items) => match seg.parse::<usize>().ok().and_then(|k| items.get(k)) {
                Some(v) => v,
                None => return Err(missing(pointer, pp, &walked, items.len(), &parent)),
            },
            Value::Object(map) => match map.get(seg.as_str()) {
                Some(v) => v,
                None if last && has_default => return Ok(()),
                None if last => {
                    return Err(Error::new(
                        Code::PointerUnresolved,
                        pp,
                        format!(
                            "\"{pointer}\" is not in the document, and the property has no \
                             default value to animate"
                        ),
                    ))
                }
                // Its factors default; a texture inside it does not.
                None if defaults_when_absent(seg) && i + 2 == segs.len() => return Ok(()),
                None => {
                    return Err(Error::new(
                        Code::PointerUnresolved,
                        pp,
                        format!("\"{pointer}\" needs {walked}, which is not in the document"),
                    ))
                }
            },
            _ => {
                return Err(Error::new(
                    Code::PointerUnresolved,
                    pp,
                    format!("\"{pointer}\" goes through {parent}, which is not an object"),
                ))
            }
        };
    }
    Ok(())
}

/// Whether an absent object means its contents' defaults.
fn defaults_when_absent(seg: &str) -> bool {
    seg == "pbrMetallicRoughness" || seg == "weights"
}

/// The error for an array element `walked` that an array of `len` items lacks.
fn missing(pointer: &str, pp: &str, walked: &str, len: usize, parent: &str) -> Error {
    let of = if parent.is_empty() { "/" } else { parent };
    Error::new(
        Code::PointerUnresolved,
        pp,
        format!("\"{pointer}\" refers to {walked}, but {of} has {len} items"),
    )
}

/// Follow an untyped pointer as far as the document goes: an array element it lacks is an
/// error (no property of any extension lives there), a missing key is not.
fn walk_items(doc: &Value, pointer: &str, pp: &str) -> Result<()> {
    let mut cur = doc;
    let mut walked = String::new();
    for seg in segments(pointer) {
        let parent = walked.clone();
        walked.push('/');
        walked.push_str(&seg);
        cur = match cur {
            Value::Array(items) => match seg.parse::<usize>().ok().and_then(|k| items.get(k)) {
                Some(v) if is_index(&seg) => v,
                _ => return Err(missing(pointer, pp, &walked, items.len(), &parent)),
            },
            Value::Object(map) => match map.get(seg.as_str()) {
                Some(v) => v,
                None => return Ok(()),
            },
            _ => return Ok(()),
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn doc() -> Value {
        json!({
            "materials": [
                {"pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
                    "extensions": {"KHR_texture_transform": {}}}}},
                {"extensions": {"KHR_materials_volume": {}}}
            ],
            "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1}}],
            "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point"}]}}
        })
    }

    fn check(p: &str) -> (Result<Option<ValueType>>, Vec<Warning>) {
        let mut w = Vec::new();
        let r = resolve(&doc(), p, "pp", &mut w);
        (r, w)
    }

    fn err(p: &str) -> String {
        match check(p).0 {
            Err(e) => e.message,
            Ok(t) => panic!("{p} resolved to {t:?}"),
        }
    }

    #[test]
    fn defined_properties_resolve_to_their_types() {
        for (p, ty) in [
            ("/materials/0/pbrMetallicRoughness/metallicFactor", ValueType::Float),
            ("/materials/1/pbrMetallicRoughness/baseColorFactor", ValueType::Float4),
            ("/materials/0/emissiveFactor", ValueType::Float3),
            (
                "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset",
                ValueType::Float2,
            ),
            ("/materials/1/extensions/KHR_materials_volume/attenuationColor", ValueType::Float3),
            ("/cameras/0/perspective/yfov", ValueType::Float),
            ("/extensions/KHR_lights_punctual/lights/0/intensity", ValueType::Float),
        ] {
            let (r, w) = check(p);
            assert_eq!(r.unwrap(), Some(ty), "{p}");
            assert!(w.is_empty(), "{p}: {w:?}");
        }
    }

    #[test]
    fn pointers_to_nothing_make_the_file_invalid() {
        assert!(err("/materials/9/alphaCutoff")
            .contains("refers to /materials/9, but /materials has 2 items"));
        assert!(
            err("/extensions/KHR_lights_punctual/lights/3/color").contains("lights has 1 items")
        );
        // No default, not stated.
        assert!(err("/cameras/0/perspective/zfar").contains("has no default value"));
        // An enclosing object the document lacks.
        assert!(err("/materials/0/extensions/KHR_materials_ior/ior")
            .contains("needs /materials/0/extensions"));
        assert!(
            err("/extensions/KHR_lights_punctual/lights/0/spot/innerConeAngle")
                .contains("needs /extensions/KHR_lights_punctual/lights/0/spot")
        );
        assert!(
            err("/materials/1/normalTexture/scale").contains("needs /materials/1/normalTexture")
        );
        assert!(err("/materials/7/normalTexture/offset").contains("/materials has 2 items"));
        // An absent pbrMetallicRoughness gives defaults to its factors, not a texture.
        let tex = "/materials/1/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset";
        assert!(err(tex).contains("needs /materials/1/pbrMetallicRoughness"));
    }

    #[test]
    fn untyped_pointers_warn() {
        let (r, w) = check("/materials/0/normalTexture/offset");
        assert_eq!(r.unwrap(), None);
        assert!(
            w[0].message.contains("is no animatable property"),
            "{}",
            w[0]
        );
        let (r, w) = check("/materials/0/extensions/EXT_glow/strength");
        assert_eq!(r.unwrap(), None);
        assert!(
            w[0].message.contains("(EXT_glow): a LINEAR or CUBICSPLINE"),
            "{}",
            w[0]
        );
        assert!(err("/materials/5/extensions/EXT_glow/strength").contains("/materials has 2 items"));
    }
}
