//! Sparse accessors: a few elements of an accessor replaced by values stored apart.
//!
//! glTF lets an accessor (with or without a `bufferView`) carry `sparse`: a count, the
//! indices of the elements it replaces and their new values, each in a buffer view of its
//! own. This module owns those rules: the count between 1 and the accessor's count, indices
//! unsigned, strictly increasing and below the count, both parts tightly packed, aligned and
//! inside their views. The dense decoding and the buffer views are the parent module's.

use serde_json::Value;

use super::{decode_strided, place_of, view, AccessorInfo, ComponentType};
use crate::error::{Code, Error, Result};
use crate::io::bytes::Bytes;
use crate::io::json;

/// Apply `accessors[i].sparse`: strictly increasing indices below `count`, tightly packed values.
pub(super) fn apply_sparse(
    doc: &Value,
    buffers: &[Bytes],
    info: &AccessorInfo,
    sparse: &Value,
    values: &mut [f64],
) -> Result<()> {
    let place = format!("{}.sparse", place_of(info.index));
    let sparse = json::object(sparse, &place)?;
    let n = json::req_usize(sparse, "count", &place)?;
    if n == 0 || n > info.count {
        return Err(Error::new(
            Code::SparseCountInvalid,
            json::join(&place, "count"),
            format!(
                "is {n}; it must be between 1 and the accessor's count {}",
                info.count
            ),
        ));
    }
    let ncomp = info.components();

    // Indices.
    let ip = json::join(&place, "indices");
    let indices = json::object(
        sparse
            .get("indices")
            .ok_or_else(|| Error::new(Code::RequiredMissing, &ip, "is required but missing"))?,
        &ip,
    )?;
    let code = json::opt_u64(indices, "componentType", &ip)?.ok_or_else(|| {
        Error::new(
            Code::RequiredMissing,
            json::join(&ip, "componentType"),
            "is required but missing",
        )
    })?;
    let ict = match ComponentType::from_gltf(code) {
        Some(t @ (ComponentType::U8 | ComponentType::U16 | ComponentType::U32)) => t,
        _ => {
            return Err(Error::new(
                Code::ComponentTypeInvalid,
                json::join(&ip, "componentType"),
                format!("{code} is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT"),
            ))
        }
    };
    let idx_bytes = packed(doc, buffers, indices, &ip, n, ict.size(), ict.size())?;

    // Values.
    let vp = json::join(&place, "values");
    let vals = json::object(
        sparse
            .get("values")
            .ok_or_else(|| Error::new(Code::RequiredMissing, &vp, "is required but missing"))?,
        &vp,
    )?;
    let elem = info.element_size();
    let val_bytes = packed(doc, buffers, vals, &vp, n, elem, info.component_type.size())?;
    let sub_info = AccessorInfo { count: n, ..*info };
    let sub = decode_strided(val_bytes, &sub_info, elem, n * ncomp)
        .ok_or_else(|| Error::new(Code::AccessorOutOfBounds, &vp, "data out of range"))?;

    let mut prev: Option<usize> = None;
    for k in 0..n {
        let at = k * ict.size();
        let raw = idx_bytes
            .get(at..at + ict.size())
            .and_then(|b| ict.decode(b, false))
            .ok_or_else(|| Error::new(Code::AccessorOutOfBounds, &ip, "data out of range"))?;
        // Indices are unsigned integers below 2^32: exact in f64.
        let i = raw as usize;
        if i >= info.count {
            return Err(Error::new(
                Code::SparseIndexOutOfRange,
                &ip,
                format!(
                    "index {i} (entry {k}) is not below the accessor's count {}",
                    info.count
                ),
            ));
        }
        if prev.is_some_and(|p| i <= p) {
            return Err(Error::new(
                Code::SparseIndicesNotIncreasing,
                &ip,
                format!(
                    "indices must be strictly increasing: entry {k} is {i} after {}",
                    prev.unwrap_or(0)
                ),
            ));
        }
        prev = Some(i);
        let dst = values
            .get_mut(i * ncomp..(i + 1) * ncomp)
            .ok_or_else(|| Error::new(Code::AccessorOutOfBounds, &ip, "index out of range"))?;
        let src = sub
            .get(k * ncomp..(k + 1) * ncomp)
            .ok_or_else(|| Error::new(Code::AccessorOutOfBounds, &vp, "data out of range"))?;
        dst.copy_from_slice(src);
    }
    Ok(())
}

/// The `n * elem` tightly packed bytes a sparse `indices` / `values` object refers to.
fn packed<'a>(
    doc: &Value,
    buffers: &'a [Bytes],
    obj: &Value,
    place: &str,
    n: usize,
    elem: usize,
    align: usize,
) -> Result<&'a [u8]> {
    let vi = json::req_usize(obj, "bufferView", place)?;
    let v = view(doc, buffers, vi, &json::join(place, "bufferView"))?;
    if v.stride.is_some() {
        return Err(Error::new(
            Code::SparseStrided,
            json::join(place, "bufferView"),
            format!("bufferViews[{vi}] has a byteStride; sparse data must be tightly packed"),
        ));
    }
    let offset = json::opt_usize(obj, "byteOffset", place)?.unwrap_or(0);
    if v.offset.checked_add(offset).is_none_or(|o| o % align != 0) {
        return Err(Error::new(
            Code::AccessorMisaligned,
            json::join(place, "byteOffset"),
            format!("{offset} is not a multiple of the {align}-byte component size"),
        ));
    }
    let needed = n.checked_mul(elem);
    needed
        .and_then(|len| offset.checked_add(len))
        .and_then(|end| v.bytes.get(offset..end))
        .ok_or_else(|| {
            Error::new(
                Code::AccessorOutOfBounds,
                place,
                format!(
                    "needs {} bytes at offset {offset} but bufferViews[{vi}] has {}",
                    needed.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string()),
                    v.bytes.len()
                ),
            )
        })
}

#[cfg(test)]
mod tests {
    use serde_json::{json, Value};

    use crate::error::Result;
    use crate::io::accessor::{read_accessor, Accessor};

    fn read1(doc: &Value, buf: &[u8]) -> Result<Accessor> {
        read_accessor(doc, &[buf.to_vec().into()], 0, "test")
    }

    fn f32s(v: &[f32]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }

    fn sparse_doc(indices: &[u16]) -> (Value, Vec<u8>) {
        // Base: 4 floats 1..4; sparse replaces given indices with 10, 20, ...
        let mut buf = f32s(&[1.0, 2.0, 3.0, 4.0]);
        let idx_at = buf.len();
        buf.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
        while !buf.len().is_multiple_of(4) {
            buf.push(0);
        }
        let val_at = buf.len();
        let vals: Vec<f32> = (1..=indices.len()).map(|k| 10.0 * k as f32).collect();
        buf.extend(f32s(&vals));
        let doc = json!({
            "accessors": [{"bufferView": 0, "componentType": 5126, "type": "SCALAR", "count": 4,
                "sparse": {"count": indices.len(),
                    "indices": {"bufferView": 1, "componentType": 5123},
                    "values": {"bufferView": 2}}}],
            "bufferViews": [
                {"buffer": 0, "byteLength": 16},
                {"buffer": 0, "byteOffset": idx_at, "byteLength": 2 * indices.len()},
                {"buffer": 0, "byteOffset": val_at, "byteLength": 4 * indices.len()}]
        });
        (doc, buf)
    }

    #[test]
    fn sparse_substitution_and_errors() {
        let (doc, buf) = sparse_doc(&[1, 3]);
        assert_eq!(
            read1(&doc, &buf).unwrap().values,
            vec![1.0, 10.0, 3.0, 20.0]
        );

        let (mut doc, buf) = sparse_doc(&[2]);
        doc["accessors"][0]
            .as_object_mut()
            .unwrap()
            .remove("bufferView");
        assert_eq!(read1(&doc, &buf).unwrap().values, vec![0.0, 0.0, 10.0, 0.0]);

        let (doc, buf) = sparse_doc(&[2, 2]);
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].sparse.indices");
        assert!(
            e.message
                .contains("strictly increasing: entry 1 is 2 after 2"),
            "{e}"
        );
        let (doc, buf) = sparse_doc(&[1, 4]);
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].sparse.indices");
        assert!(
            e.message
                .contains("index 4 (entry 1) is not below the accessor's count 4"),
            "{e}"
        );

        let (mut doc, buf) = sparse_doc(&[1]);
        doc["accessors"][0]["sparse"]["count"] = json!(3);
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].sparse.indices");
        assert!(e.message.contains("needs 6 bytes"), "{e}");
        doc["accessors"][0]["sparse"]["count"] = json!(9);
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].sparse.count");
        doc["accessors"][0]["sparse"]["count"] = json!(1);
        doc["accessors"][0]["sparse"]["indices"]["componentType"] = json!(5126);
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].sparse.indices.componentType");
    }
}
