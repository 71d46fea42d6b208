//! The output's one buffer: the bytes of every kept bufferView copied in (each at its old
//! offset modulo 4, meshopt-compressed bytes with them), then the baked animations' new
//! storage (a FLOAT accessor in its own bufferView per sample-time list and per baked
//! sampler, the sampler re-pointed at them; one per distinct list of a reduced animation's
//! own times), and the `buffers` entry that describes it.

use rayon::prelude::*;
use serde_json::{Map, Value};

use super::{uri, Content, OutputFormat};
use crate::baked::BakedAnimation;
use crate::error::{Code, Error, Result};
use crate::io::bytes::Bytes;
use crate::io::json::index_of;
use crate::samples::Samples;

/// `componentType` FLOAT.
const FLOAT: u32 = 5126;

/// The `usize` at `obj[key]`, or `default` when absent.
fn usize_field(obj: &Value, key: &str, default: Option<usize>, place: &str) -> Result<usize> {
    match obj.get(key) {
        None => default
            .ok_or_else(|| Error::new(Code::RequiredMissing, place, format!("{key} is missing"))),
        Some(v) => v
            .as_u64()
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| {
                Error::new(
                    Code::WrongType,
                    format!("{place}.{key}"),
                    format!("not a byte count: {v}"),
                )
            }),
    }
}

/// The extensions whose bufferView object carries its own `buffer` / `byteOffset` /
/// `byteLength` (the compressed bytes; the view's own range is the uncompressed fallback).
pub(super) const MESHOPT: [&str; 2] = ["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// Copy the `byteOffset` / `byteLength` range of `buffers[obj.buffer]` to the end of `bin`
/// (keeping its offset modulo 4) and point `obj` at the copy in buffer 0.
fn copy_range(obj: &mut Value, place: &str, buffers: &[Bytes], bin: &mut Content) -> Result<()> {
    let b = index_of(
        obj.get("buffer").unwrap_or(&Value::Null),
        &format!("{place}.buffer"),
        "buffer",
        buffers.len(),
    )?;
    let offset = usize_field(obj, "byteOffset", Some(0), place)?;
    let length = usize_field(obj, "byteLength", None, place)?;
    let src = buffers.get(b).map_or(&[][..], Bytes::as_slice);
    let bytes = offset
        .checked_add(length)
        .and_then(|end| src.get(offset..end))
        .ok_or_else(|| {
            Error::new(
                Code::BufferViewOutOfBounds,
                place,
                format!(
                    "bytes {offset}..{} are outside buffer {b} ({} bytes)",
                    offset.saturating_add(length),
                    src.len()
                ),
            )
        })?;
    bin.pad_to(offset);
    let new_offset = bin.len();
    bin.push_bytes(bytes);
    let Some(map) = obj.as_object_mut() else {
        return Err(Error::new(Code::WrongType, place, "not an object"));
    };
    map.insert("buffer".into(), Value::from(0));
    map.insert("byteOffset".into(), Value::from(new_offset));
    Ok(())
}

/// Copy every kept bufferView's bytes into `bin` and point the view at them (buffer 0).
/// A meshopt-compressed view's compressed bytes are copied right after its own, and its
/// extension object re-pointed the same way.
pub(super) fn copy_kept_views(
    doc: &mut Value,
    views_map: &[Option<usize>],
    buffers: &[Bytes],
    bin: &mut Content,
) -> Result<()> {
    let Some(views) = doc.get_mut("bufferViews").and_then(Value::as_array_mut) else {
        return Ok(());
    };
    for (i, view) in views.iter_mut().enumerate() {
        if views_map.get(i).copied().flatten().is_none() {
            continue;
        }
        let place = format!("bufferViews[{i}]");
        copy_range(view, &place, buffers, bin)?;
        for ext in MESHOPT {
            if let Some(obj) = view.get_mut("extensions").and_then(|e| e.get_mut(ext)) {
                copy_range(obj, &format!("{place}.extensions.{ext}"), buffers, bin)?;
            }
        }
    }
    Ok(())
}

/// The top-level array `key`, created when absent.
pub(super) fn array_mut<'a>(doc: &'a mut Value, key: &str) -> Result<&'a mut Vec<Value>> {
    let obj = doc
        .as_object_mut()
        .ok_or_else(|| Error::new(Code::JsonNotObject, "", "the document is not a JSON object"))?;
    obj.entry(key)
        .or_insert_with(|| Value::Array(Vec::new()))
        .as_array_mut()
        .ok_or_else(|| Error::new(Code::WrongType, key, "not an array"))
}

/// Append `values` as a new bufferView (4-aligned, little-endian f32) and a FLOAT accessor
/// over it; returns the accessor's index.
fn push_floats(
    doc: &mut Value,
    bin: &mut Content,
    values: impl Into<Samples>,
    count: usize,
    ty: &str,
    min_max: Option<(f32, f32)>,
) -> Result<usize> {
    bin.pad_to(0);
    let offset = bin.len();
    let values = values.into();
    let byte_length = values.len() * 4;
    bin.push_floats(values);
    let view = push_view(doc, offset, byte_length)?;

    let accessors = array_mut(doc, "accessors")?;
    let index = accessors.len();
    let mut a = Map::new();
    a.insert("bufferView".into(), Value::from(view));
    a.insert("componentType".into(), Value::from(FLOAT));
    a.insert("count".into(), Value::from(count));
    a.insert("type".into(), Value::from(ty));
    if let Some((min, max)) = min_max {
        a.insert("min".into(), Value::from(vec![f64::from(min)]));
        a.insert("max".into(), Value::from(vec![f64::from(max)]));
    }
    accessors.push(Value::Object(a));
    Ok(index)
}

/// Append a bufferView of buffer 0 over `byte_length` bytes at `offset`; returns its index.
fn push_view(doc: &mut Value, offset: usize, byte_length: usize) -> Result<usize> {
    let views = array_mut(doc, "bufferViews")?;
    let view = views.len();
    let mut v = Map::new();
    v.insert("buffer".into(), Value::from(0));
    v.insert("byteOffset".into(), Value::from(offset));
    v.insert("byteLength".into(), Value::from(byte_length));
    views.push(Value::Object(v));
    Ok(view)
}

/// `componentType` SHORT.
const SHORT: u32 = 5122;

/// Append `values` (each `k / 32767` rounded to f32, `--quantize`) as a new bufferView of
/// little-endian int16 `k` and a normalized SHORT accessor over it; returns the accessor's
/// index.
fn push_shorts(
    doc: &mut Value,
    bin: &mut Content,
    values: &[f32],
    count: usize,
    ty: &str,
) -> Result<usize> {
    bin.pad_to(0);
    let offset = bin.len();
    let bytes: Vec<u8> = values
        .iter()
        .flat_map(|&v| {
            let k = (f64::from(v) * 32767.0).round().clamp(-32767.0, 32767.0) as i16;
            k.to_le_bytes()
        })
        .collect();
    let byte_length = bytes.len();
    bin.push_vec(bytes);
    let view = push_view(doc, offset, byte_length)?;

    let accessors = array_mut(doc, "accessors")?;
    let index = accessors.len();
    let mut a = Map::new();
    a.insert("bufferView".into(), Value::from(view));
    a.insert("componentType".into(), Value::from(SHORT));
    a.insert("normalized".into(), Value::from(true));
    a.insert("count".into(), Value::from(count));
    a.insert("type".into(), Value::from(ty));
    accessors.push(Value::Object(a));
    Ok(index)
}

/// Whether each baked sampler's values are all finite, sampler by sampler in document
/// order, the samplers in parallel (one pass each without an early exit: it vectorizes).
pub(super) fn all_finite(baked: &[BakedAnimation]) -> Vec<bool> {
    baked
        .par_iter()
        .flat_map_iter(|a| a.samplers.iter())
        .map(|s| s.values.iter().fold(true, |ok, v| ok & v.is_finite()))
        .collect()
}

/// Write the baked animations' storage and point their samplers at it. `finite` is
/// [`all_finite`] of `baked`.
pub(super) fn append_baked(
    doc: &mut Value,
    baked: Vec<BakedAnimation>,
    finite: &[bool],
    bin: &mut Content,
) -> Result<()> {
    let mut finite = finite.iter();
    for anim in baked {
        if anim.samplers.is_empty() {
            continue;
        }
        let place = format!("animations[{}]", anim.index);
        let (Some(&first), Some(&last)) = (anim.times.first(), anim.times.last()) else {
            return Err(Error::new(
                Code::BakedDataInvalid,
                place,
                "baked animation has no sample times",
            ));
        };
        let increasing = anim.times.windows(2).all(|w| matches!(w, [a, b] if a < b));
        if !first.is_finite() || !last.is_finite() || !increasing {
            return Err(Error::new(
                Code::BakedDataInvalid,
                place,
                "baked sample times are not finite and strictly increasing",
            ));
        }
        // The shared input, written before the first sampler that uses it (a bake without
        // `--reduce` has only that one, first); a reduced sampler's own times are written
        // before its output, once per distinct list of times in the animation.
        let mut shared: Option<usize> = None;
        let mut own: Vec<(Vec<f32>, usize)> = Vec::new();
        for s in anim.samplers {
            let place = format!("animations[{}].samplers[{}]", anim.index, s.sampler);
            let (input, n) = match s.times {
                None => {
                    let n = anim.times.len();
                    let input = match shared {
                        Some(i) => i,
                        None => {
                            let i = push_floats(
                                doc,
                                bin,
                                anim.times.clone(),
                                n,
                                "SCALAR",
                                Some((first, last)),
                            )?;
                            shared = Some(i);
                            i
                        }
                    };
                    (input, n)
                }
                Some(times) => {
                    let n = times.len();
                    let (Some(&a), Some(&b)) = (times.first(), times.last()) else {
                        return Err(Error::new(
                            Code::BakedDataInvalid,
                            place,
                            "baked sampler has no sample times",
                        ));
                    };
                    let increasing = times.windows(2).all(|w| matches!(w, [a, b] if a < b));
                    if !a.is_finite() || !b.is_finite() || !increasing {
                        return Err(Error::new(
                            Code::BakedDataInvalid,
                            place,
                            "baked sample times are not finite and strictly increasing",
                        ));
                    }
                    match own.iter().find(|(t, _)| *t == times) {
                        Some(&(_, i)) => (i, n),
                        None => {
                            let i =
                                push_floats(doc, bin, times.clone(), n, "SCALAR", Some((a, b)))?;
                            own.push((times, i));
                            (i, n)
                        }
                    }
                }
            };
            let (count, ok_width) = match s.accessor_type {
                "VEC2" => (n, s.width == 2),
                "VEC3" => (n, s.width == 3),
                "VEC4" => (n, s.width == 4),
                "SCALAR" => (n.saturating_mul(s.width), s.width >= 1),
                other => {
                    return Err(Error::new(
                        Code::BakedDataInvalid,
                        place,
                        format!("unsupported baked accessor type {other}"),
                    ))
                }
            };
            if !ok_width || n.checked_mul(s.width) != Some(s.values.len()) {
                return Err(Error::new(
                    Code::BakedDataInvalid,
                    place,
                    format!(
                        "baked output has {} values, expected {n} times × {} ({})",
                        s.values.len(),
                        s.width,
                        s.accessor_type
                    ),
                ));
            }
            if finite.next() != Some(&true) {
                return Err(Error::new(
                    Code::BakedDataInvalid,
                    place,
                    "baked output values are not finite",
                ));
            }
            let output = if s.quantized {
                push_shorts(doc, bin, &s.values, count, s.accessor_type)?
            } else {
                push_floats(doc, bin, s.values, count, s.accessor_type, None)?
            };
            let sampler = doc
                .get_mut("animations")
                .and_then(|a| a.get_mut(anim.index))
                .and_then(|a| a.get_mut("samplers"))
                .and_then(|a| a.get_mut(s.sampler))
                .and_then(Value::as_object_mut)
                .ok_or_else(|| {
                    Error::new(
                        Code::BakedDataInvalid,
                        place.as_str(),
                        "baked sampler does not exist",
                    )
                })?;
            sampler.insert("input".into(), Value::from(input));
            sampler.insert("output".into(), Value::from(output));
            sampler.insert("interpolation".into(), Value::from("LINEAR"));
        }
    }
    Ok(())
}

/// Make `buffers` the one merged buffer (or remove it when there is no data).
pub(super) fn set_buffer(
    doc: &mut Value,
    format: OutputFormat,
    bin_uri: Option<&str>,
    bin: &Content,
) {
    let Some(obj) = doc.as_object_mut() else {
        return;
    };
    if bin.is_empty() {
        obj.shift_remove("buffers");
        return;
    }
    let mut buf = obj
        .get("buffers")
        .and_then(|b| b.get(0))
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let uri = match format {
        OutputFormat::Glb => None,
        OutputFormat::Gltf => bin_uri.map(str::to_owned),
        OutputFormat::Embedded => Some(uri::data_uri("application/octet-stream", &bin.to_vec())),
    };
    match uri {
        None => {
            buf.shift_remove("uri");
        }
        Some(u) if buf.contains_key("uri") => {
            buf.insert("uri".into(), Value::from(u));
        }
        Some(u) => {
            buf.shift_insert(0, "uri".into(), Value::from(u));
        }
    }
    buf.insert("byteLength".into(), Value::from(bin.len()));
    obj.insert("buffers".into(), Value::Array(vec![Value::Object(buf)]));
}
