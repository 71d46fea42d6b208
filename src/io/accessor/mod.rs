//! Typed, bounds-checked accessor decoding (floats, normalized integers, sparse).
//!
//! [`accessor_info`] reads and checks an accessor's header (component type, type, count,
//! normalization) without touching data, so callers can check counts before decoding.
//! [`read_accessor`] decodes it to `f64`s: every offset and length is computed with checked
//! arithmetic and compared with the buffer view and buffer before anything is allocated.
//! Errors are placed at `accessors[i]…` and name the numbers involved. Sparse substitution,
//! which has rules of its own (its indices and values, their packing and order), is in
//! `sparse.rs`.

use serde_json::Value;

use crate::error::{Code, Error, Result};
use crate::io::bytes::Bytes;
use crate::io::json;
use crate::io::source::Asset;

mod sparse;

/// The most values (components) an accessor without a `bufferView` may expand to. Such an
/// accessor is all zeros (plus sparse substitutions), so its size is not backed by any data;
/// this bounds the allocation (2^26 values, 512 MiB of `f64`).
pub const MAX_ZERO_FILLED_VALUES: usize = 1 << 26;

/// An accessor's `componentType`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ComponentType {
    /// 5120 BYTE.
    I8,
    /// 5121 UNSIGNED_BYTE.
    U8,
    /// 5122 SHORT.
    I16,
    /// 5123 UNSIGNED_SHORT.
    U16,
    /// 5125 UNSIGNED_INT.
    U32,
    /// 5126 FLOAT.
    F32,
}

impl ComponentType {
    /// From the glTF enum value.
    pub fn from_gltf(code: u64) -> Option<Self> {
        Some(match code {
            5120 => ComponentType::I8,
            5121 => ComponentType::U8,
            5122 => ComponentType::I16,
            5123 => ComponentType::U16,
            5125 => ComponentType::U32,
            5126 => ComponentType::F32,
            _ => return None,
        })
    }

    /// The glTF name (`FLOAT`, `UNSIGNED_SHORT`, …).
    pub fn name(self) -> &'static str {
        match self {
            ComponentType::I8 => "BYTE",
            ComponentType::U8 => "UNSIGNED_BYTE",
            ComponentType::I16 => "SHORT",
            ComponentType::U16 => "UNSIGNED_SHORT",
            ComponentType::U32 => "UNSIGNED_INT",
            ComponentType::F32 => "FLOAT",
        }
    }

    /// Size of one component in bytes.
    pub fn size(self) -> usize {
        match self {
            ComponentType::I8 | ComponentType::U8 => 1,
            ComponentType::I16 | ComponentType::U16 => 2,
            ComponentType::U32 | ComponentType::F32 => 4,
        }
    }

    /// Whether `normalized: true` is allowed with this type (8- and 16-bit integers).
    pub fn can_normalize(self) -> bool {
        !matches!(self, ComponentType::U32 | ComponentType::F32)
    }

    /// Decode one little-endian component from `b` (exactly `size()` bytes), applying the
    /// glTF 2.0 normalization formulas when `normalized`.
    fn decode(self, b: &[u8], normalized: bool) -> Option<f64> {
        Some(match self {
            ComponentType::I8 => {
                let c = f64::from(i8::from_le_bytes(b.try_into().ok()?));
                if normalized {
                    (c / 127.0).max(-1.0)
                } else {
                    c
                }
            }
            ComponentType::U8 => {
                let c = f64::from(u8::from_le_bytes(b.try_into().ok()?));
                if normalized {
                    c / 255.0
                } else {
                    c
                }
            }
            ComponentType::I16 => {
                let c = f64::from(i16::from_le_bytes(b.try_into().ok()?));
                if normalized {
                    (c / 32767.0).max(-1.0)
                } else {
                    c
                }
            }
            ComponentType::U16 => {
                let c = f64::from(u16::from_le_bytes(b.try_into().ok()?));
                if normalized {
                    c / 65535.0
                } else {
                    c
                }
            }
            ComponentType::U32 => f64::from(u32::from_le_bytes(b.try_into().ok()?)),
            ComponentType::F32 => f64::from(f32::from_le_bytes(b.try_into().ok()?)),
        })
    }
}

/// An accessor's `type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AccessorType {
    /// One component.
    Scalar,
    /// Two components.
    Vec2,
    /// Three components.
    Vec3,
    /// Four components.
    Vec4,
    /// 2×2 matrix, column-major.
    Mat2,
    /// 3×3 matrix, column-major.
    Mat3,
    /// 4×4 matrix, column-major.
    Mat4,
}

impl AccessorType {
    /// From the glTF name.
    pub fn from_gltf(name: &str) -> Option<Self> {
        Some(match name {
            "SCALAR" => AccessorType::Scalar,
            "VEC2" => AccessorType::Vec2,
            "VEC3" => AccessorType::Vec3,
            "VEC4" => AccessorType::Vec4,
            "MAT2" => AccessorType::Mat2,
            "MAT3" => AccessorType::Mat3,
            "MAT4" => AccessorType::Mat4,
            _ => return None,
        })
    }

    /// The glTF name.
    pub fn name(self) -> &'static str {
        match self {
            AccessorType::Scalar => "SCALAR",
            AccessorType::Vec2 => "VEC2",
            AccessorType::Vec3 => "VEC3",
            AccessorType::Vec4 => "VEC4",
            AccessorType::Mat2 => "MAT2",
            AccessorType::Mat3 => "MAT3",
            AccessorType::Mat4 => "MAT4",
        }
    }

    /// (columns, rows): a vector is one column.
    fn shape(self) -> (usize, usize) {
        match self {
            AccessorType::Scalar => (1, 1),
            AccessorType::Vec2 => (1, 2),
            AccessorType::Vec3 => (1, 3),
            AccessorType::Vec4 => (1, 4),
            AccessorType::Mat2 => (2, 2),
            AccessorType::Mat3 => (3, 3),
            AccessorType::Mat4 => (4, 4),
        }
    }

    /// Components per element.
    pub fn components(self) -> usize {
        let (c, r) = self.shape();
        c * r
    }

    /// Whether this is a matrix type.
    pub fn is_matrix(self) -> bool {
        matches!(
            self,
            AccessorType::Mat2 | AccessorType::Mat3 | AccessorType::Mat4
        )
    }
}

/// An accessor's header, checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AccessorInfo {
    /// Index in `accessors`.
    pub index: usize,
    /// The component type.
    pub component_type: ComponentType,
    /// Whether integer components are normalized to [0, 1] / [-1, 1].
    pub normalized: bool,
    /// The element type.
    pub ty: AccessorType,
    /// Number of elements (at least 1).
    pub count: usize,
}

impl AccessorInfo {
    /// Components per element.
    pub fn components(&self) -> usize {
        self.ty.components()
    }

    /// `VEC3 FLOAT`, `VEC4 SHORT normalized`, … for messages.
    pub fn describe(&self) -> String {
        format!(
            "{} {}{}",
            self.ty.name(),
            self.component_type.name(),
            if self.normalized { " normalized" } else { "" }
        )
    }

    /// Bytes of one element, with the column padding glTF requires for matrices of 1- and
    /// 2-byte components (each column starts on a 4-byte boundary).
    pub fn element_size(&self) -> usize {
        let (cols, _) = self.ty.shape();
        cols * self.column_stride()
    }

    fn column_stride(&self) -> usize {
        let (_, rows) = self.ty.shape();
        let raw = rows * self.component_type.size();
        if self.ty.is_matrix() {
            raw.div_ceil(4) * 4
        } else {
            raw
        }
    }
}

/// A decoded accessor: `count * components` values, element-major (matrices column-major,
/// padding dropped), normalized integers converted.
#[derive(Debug, Clone, PartialEq)]
pub struct Accessor {
    /// The header.
    pub info: AccessorInfo,
    /// The values.
    pub values: Vec<f64>,
}

/// The place of `accessors[index]`.
fn place_of(index: usize) -> String {
    format!("accessors[{index}]")
}

/// Read and check the header of `accessors[index]` (no data is touched). `user` is the place
/// of the property referring to the accessor, used when the accessor does not exist.
pub fn accessor_info(doc: &Value, index: usize, user: &str) -> Result<AccessorInfo> {
    let acc = json::item(doc, "accessors", index, user)?;
    let place = place_of(index);
    let code = json::opt_u64(acc, "componentType", &place)?.ok_or_else(|| {
        Error::new(
            Code::RequiredMissing,
            json::join(&place, "componentType"),
            "is required but missing",
        )
    })?;
    let component_type = ComponentType::from_gltf(code).ok_or_else(|| {
        Error::new(
            Code::ComponentTypeInvalid,
            json::join(&place, "componentType"),
            format!("{code} is not a glTF component type"),
        )
    })?;
    let ty_name = json::opt_str(acc, "type", &place)?.ok_or_else(|| {
        Error::new(
            Code::RequiredMissing,
            json::join(&place, "type"),
            "is required but missing",
        )
    })?;
    let ty = AccessorType::from_gltf(ty_name).ok_or_else(|| {
        Error::new(
            Code::AccessorTypeInvalid,
            json::join(&place, "type"),
            format!("\"{ty_name}\" is not a glTF accessor type"),
        )
    })?;
    let count = json::req_usize(acc, "count", &place)?;
    if count == 0 {
        return Err(Error::new(
            Code::AccessorCountZero,
            json::join(&place, "count"),
            "is 0; an accessor has at least one element",
        ));
    }
    let normalized = json::opt_bool(acc, "normalized", &place)?;
    if normalized && !component_type.can_normalize() {
        return Err(Error::new(
            Code::NormalizedInvalid,
            json::join(&place, "normalized"),
            format!(
                "is true, but {} cannot be normalized",
                component_type.name()
            ),
        ));
    }
    Ok(AccessorInfo {
        index,
        component_type,
        normalized,
        ty,
        count,
    })
}

/// A buffer view's bytes and stride.
struct View<'a> {
    /// The view's bytes.
    bytes: &'a [u8],
    /// Offset of the view in its buffer (for alignment checks).
    offset: usize,
    stride: Option<usize>,
}

/// `bufferViews[index]`, checked against its buffer. `user` refers to it.
fn view<'a>(doc: &Value, buffers: &'a [Bytes], index: usize, user: &str) -> Result<View<'a>> {
    let bv = json::item(doc, "bufferViews", index, user)?;
    let place = format!("bufferViews[{index}]");
    let buffer = json::req_usize(bv, "buffer", &place)?;
    let data = buffers.get(buffer).ok_or_else(|| {
        Error::new(
            Code::IndexOutOfRange,
            json::join(&place, "buffer"),
            format!(
                "refers to buffers[{buffer}], but the document has {} buffers",
                buffers.len()
            ),
        )
    })?;
    let offset = json::opt_usize(bv, "byteOffset", &place)?.unwrap_or(0);
    let length = json::req_usize(bv, "byteLength", &place)?;
    let stride = json::opt_usize(bv, "byteStride", &place)?;
    if let Some(s) = stride {
        if !(4..=252).contains(&s) || s % 4 != 0 {
            return Err(Error::new(
                Code::ByteStrideInvalid,
                json::join(&place, "byteStride"),
                format!("is {s}; it must be a multiple of 4 between 4 and 252"),
            ));
        }
    }
    if data.is_empty() {
        if let Some(ext) = ["EXT_meshopt_compression", "KHR_meshopt_compression"]
            .into_iter()
            .find(|e| bv.get("extensions").and_then(|x| x.get(e)).is_some())
        {
            return Err(Error::new(
                Code::ExtensionUnsupported,
                place,
                format!("is compressed with {ext}, which this tool cannot decode"),
            ));
        }
    }
    let bytes = offset
        .checked_add(length)
        .and_then(|end| data.get(offset..end))
        .ok_or_else(|| {
            Error::new(Code::BufferViewOutOfBounds,
                &place,
                format!(
                    "byteOffset {offset} + byteLength {length} exceeds buffers[{buffer}], which has {} bytes",
                    data.len()
                ),
            )
        })?;
    Ok(View {
        bytes,
        offset,
        stride,
    })
}

/// Decode `accessors[index]` of a loaded asset. See [`read_accessor`].
pub fn read(asset: &Asset, index: usize, user: &str) -> Result<Accessor> {
    read_accessor(&asset.json, &asset.buffers, index, user)
}

/// Decode `accessors[index]` of `doc` with its `buffers` to `f64`: strides, offsets, matrix
/// column padding, normalization and sparse substitution applied. `user` is the place of the
/// property referring to the accessor (for a missing accessor's message).
pub fn read_accessor(doc: &Value, buffers: &[Bytes], index: usize, user: &str) -> Result<Accessor> {
    let info = accessor_info(doc, index, user)?;
    let acc = json::item(doc, "accessors", index, user)?;
    let place = place_of(index);
    let ncomp = info.components();
    let total = info.count.checked_mul(ncomp).ok_or_else(|| {
        Error::new(
            Code::AccessorTooLarge,
            json::join(&place, "count"),
            format!("{} elements of {} overflow", info.count, info.ty.name()),
        )
    })?;
    let csize = info.component_type.size();
    let elem = info.element_size();
    let offset = json::opt_usize(acc, "byteOffset", &place)?.unwrap_or(0);

    let mut values = match json::opt_usize(acc, "bufferView", &place)? {
        Some(vi) => {
            let v = view(doc, buffers, vi, &json::join(&place, "bufferView"))?;
            if offset % csize != 0 || v.offset.checked_add(offset).is_none_or(|o| o % csize != 0) {
                return Err(Error::new(Code::AccessorMisaligned,
                    json::join(&place, "byteOffset"),
                    format!(
                        "{offset} (at byte {} of the buffer) is not a multiple of the {csize}-byte {} component size",
                        v.offset.saturating_add(offset),
                        info.component_type.name()
                    ),
                ));
            }
            let stride = match v.stride {
                Some(s) if s < elem => {
                    return Err(Error::new(Code::ByteStrideInvalid,
                        &place,
                        format!(
                            "bufferViews[{vi}].byteStride {s} is smaller than one {} element ({elem} bytes)",
                            info.describe()
                        ),
                    ))
                }
                Some(s) if s % csize != 0 => {
                    return Err(Error::new(Code::ByteStrideInvalid,
                        &place,
                        format!(
                            "bufferViews[{vi}].byteStride {s} is not a multiple of the {csize}-byte component size"
                        ),
                    ))
                }
                Some(s) => s,
                None => elem,
            };
            let needed = info
                .count
                .saturating_sub(1)
                .checked_mul(stride)
                .and_then(|n| n.checked_add(elem));
            let fits = needed
                .and_then(|n| n.checked_add(offset))
                .is_some_and(|end| end <= v.bytes.len());
            if !fits {
                return Err(Error::new(
                    Code::AccessorOutOfBounds,
                    &place,
                    format!(
                        "count {} needs {} bytes at offset {offset} but bufferViews[{vi}] has {}",
                        info.count,
                        needed.map_or_else(|| "more than 2^64".to_string(), |n| n.to_string()),
                        v.bytes.len()
                    ),
                ));
            }
            v.bytes
                .get(offset..)
                .and_then(|b| decode_strided(b, &info, stride, total))
                .ok_or_else(|| Error::new(Code::AccessorOutOfBounds, &place, "data out of range"))?
        }
        None => {
            if total > MAX_ZERO_FILLED_VALUES {
                return Err(Error::new(Code::AccessorTooLarge,
                    json::join(&place, "count"),
                    format!(
                        "{} elements without a bufferView would be {total} zeros, over the limit of {MAX_ZERO_FILLED_VALUES}",
                        info.count
                    ),
                ));
            }
            vec![0.0; total]
        }
    };

    if let Some(sparse) = acc.get("sparse") {
        sparse::apply_sparse(doc, buffers, &info, sparse, &mut values)?;
    }
    Ok(Accessor { info, values })
}

crate::kernels::wide_vectors! {
    /// Append the little-endian float32 numbers of `bytes` to `out` as f64 (exact), in the
    /// widest vectors the CPU runs.
    fn widen_f32(bytes: &[u8], out: &mut Vec<f64>) {
        out.extend(
            bytes
                .chunks_exact(4)
                .map(|b| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))),
        )
    }
}

/// Decode `info.count` elements starting at `bytes[0]`, `stride` apart. Bounds were checked
/// by the caller; a failed check here returns `None` instead of panicking.
fn decode_strided(
    bytes: &[u8],
    info: &AccessorInfo,
    stride: usize,
    total: usize,
) -> Option<Vec<f64>> {
    let csize = info.component_type.size();
    let (cols, rows) = info.ty.shape();
    let col_stride = info.column_stride();
    // Tightly packed float32 (all animation data the big exporters write): one pass over
    // the bytes that vectorizes, the same values as the general loop below (f32 -> f64 is
    // exact).
    if info.component_type == ComponentType::F32
        && stride == cols * rows * 4
        && col_stride == rows * 4
    {
        let bytes = bytes.get(..total.checked_mul(4)?)?;
        let mut out = Vec::with_capacity(total);
        widen_f32(bytes, &mut out);
        return Some(out);
    }
    let mut out = Vec::with_capacity(total);
    for e in 0..info.count {
        let base = e.checked_mul(stride)?;
        for c in 0..cols {
            for r in 0..rows {
                let at = base + c * col_stride + r * csize;
                let b = bytes.get(at..at.checked_add(csize)?)?;
                out.push(info.component_type.decode(b, info.normalized)?);
            }
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;
    use serde_json::json;

    fn doc_with(accessor: Value, view: Value) -> Value {
        json!({"accessors": [accessor], "bufferViews": [view]})
    }

    fn read1(doc: &Value, buf: &[u8]) -> Result<Accessor> {
        read_accessor(doc, &[buf.to_vec().into()], 0, "test")
    }

    fn f32s(v: &[f32]) -> Vec<u8> {
        v.iter().flat_map(|x| x.to_le_bytes()).collect()
    }

    /// Every copy of the float32 widening gives each number exactly, at lengths around the
    /// vector widths, with the special values kept (NaN as NaN).
    #[test]
    fn float32_widening_is_exact_in_every_copy() {
        let mut v: Vec<f32> = (0..37).map(|i| i as f32 * 0.37 - 5.0).collect();
        v.extend([f32::MIN_POSITIVE / 4.0, -0.0, f32::INFINITY, f32::MAX]);
        for len in [0, 1, 3, 4, 7, 8, 9, 16, 17, v.len()] {
            let bytes = f32s(&v[..len]);
            for isa in crate::kernels::ISAS {
                let mut out = Vec::new();
                crate::kernels::forcing(isa, || widen_f32(&bytes, &mut out));
                let want: Vec<u64> = v[..len].iter().map(|&x| f64::from(x).to_bits()).collect();
                let got: Vec<u64> = out.iter().map(|x| x.to_bits()).collect();
                assert_eq!(got, want, "{isa:?} {len}");
            }
        }
        let mut out = Vec::new();
        widen_f32(&f32s(&[f32::NAN]), &mut out);
        assert!(out.len() == 1 && out[0].is_nan());
    }

    #[test]
    fn floats_with_offsets_and_stride() {
        let buf = f32s(&[9.0, 1.0, 2.0, 9.0, 3.0, 4.0, 9.0]);
        let doc = doc_with(
            json!({"bufferView": 0, "byteOffset": 4, "componentType": 5126, "type": "VEC2", "count": 2}),
            json!({"buffer": 0, "byteLength": 28, "byteStride": 12}),
        );
        assert_eq!(read1(&doc, &buf).unwrap().values, vec![1.0, 2.0, 3.0, 4.0]);
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "SCALAR", "count": 3}),
            json!({"buffer": 0, "byteOffset": 4, "byteLength": 12}),
        );
        assert_eq!(read1(&doc, &buf).unwrap().values, vec![1.0, 2.0, 9.0]);
    }

    #[test]
    fn normalized_exact_values() {
        let cases: [(u64, Vec<u8>, Vec<f64>); 4] = [
            (5120, vec![127, 0x81, 0x80, 0], vec![1.0, -1.0, -1.0, 0.0]),
            (5121, vec![255, 0, 51, 1], vec![1.0, 0.0, 0.2, 1.0 / 255.0]),
            (
                5122,
                [32767i16, -32767, -32768, 1]
                    .iter()
                    .flat_map(|x| x.to_le_bytes())
                    .collect(),
                vec![1.0, -1.0, -1.0, 1.0 / 32767.0],
            ),
            (
                5123,
                [65535u16, 0, 13107, 1]
                    .iter()
                    .flat_map(|x| x.to_le_bytes())
                    .collect(),
                vec![1.0, 0.0, 0.2, 1.0 / 65535.0],
            ),
        ];
        for (ct, bytes, want) in cases {
            let doc = doc_with(
                json!({"bufferView": 0, "componentType": ct, "normalized": true, "type": "VEC4", "count": 1}),
                json!({"buffer": 0, "byteLength": bytes.len()}),
            );
            assert_eq!(
                read1(&doc, &bytes).unwrap().values,
                want,
                "componentType {ct}"
            );
        }
        // Not normalized: the integers themselves.
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5120, "type": "VEC2", "count": 1}),
            json!({"buffer": 0, "byteLength": 2}),
        );
        assert_eq!(read1(&doc, &[0xFF, 5]).unwrap().values, vec![-1.0, 5.0]);
    }

    #[test]
    fn matrix_columns_are_padded() {
        // MAT2 of bytes: each 2-byte column padded to 4.
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5121, "type": "MAT2", "count": 2}),
            json!({"buffer": 0, "byteLength": 16}),
        );
        let buf = [1, 2, 0, 0, 3, 4, 0, 0, 5, 6, 0, 0, 7, 8, 0, 0];
        assert_eq!(
            read1(&doc, &buf).unwrap().values,
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
        );
    }

    #[test]
    fn header_errors() {
        let view = json!({"buffer": 0, "byteLength": 4});
        for (acc, place, msg) in [
            (
                json!({"componentType": 5124, "type": "SCALAR", "count": 1}),
                "accessors[0].componentType",
                "5124",
            ),
            (
                json!({"componentType": 5126, "type": "VEC5", "count": 1}),
                "accessors[0].type",
                "VEC5",
            ),
            (
                json!({"componentType": 5126, "type": "SCALAR", "count": 0}),
                "accessors[0].count",
                "is 0",
            ),
            (
                json!({"componentType": 5126, "type": "SCALAR"}),
                "accessors[0].count",
                "missing",
            ),
            (
                json!({"componentType": 5126, "type": "SCALAR", "count": 1, "normalized": true}),
                "accessors[0].normalized",
                "FLOAT cannot be normalized",
            ),
            (
                json!({"bufferView": 3, "componentType": 5126, "type": "SCALAR", "count": 1}),
                "accessors[0].bufferView",
                "bufferViews[3]",
            ),
        ] {
            let e = read1(&doc_with(acc, view.clone()), &[0; 4]).unwrap_err();
            assert_eq!(e.place, place);
            assert!(e.message.contains(msg), "{e}");
        }
        let e = read_accessor(&json!({}), &[], 7, "animations[0].samplers[0].input").unwrap_err();
        assert_eq!(e.place, "animations[0].samplers[0].input");
    }

    #[test]
    fn bounds_and_alignment_errors() {
        let buf = vec![0u8; 104];
        let doc = json!({
            "accessors": [{"bufferView": 2, "byteOffset": 40, "componentType": 5126, "type": "VEC3", "count": 8}],
            "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 40, "byteLength": 64}]
        });
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0]");
        assert_eq!(
            e.message,
            "count 8 needs 96 bytes at offset 40 but bufferViews[2] has 64"
        );

        // A count of 2^31 is refused from the sizes alone.
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "MAT4", "count": 1u64 << 31}),
            json!({"buffer": 0, "byteLength": 64}),
        );
        let e = read1(&doc, &buf).unwrap_err();
        assert!(e.message.contains("needs 137438953472 bytes"), "{e}");
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "MAT4", "count": u64::MAX / 2}),
            json!({"buffer": 0, "byteLength": 64}),
        );
        assert!(read1(&doc, &buf).is_err());

        let doc = doc_with(
            json!({"bufferView": 0, "byteOffset": 2, "componentType": 5126, "type": "SCALAR", "count": 1}),
            json!({"buffer": 0, "byteLength": 8}),
        );
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "accessors[0].byteOffset");
        assert!(
            e.message.contains("not a multiple of the 4-byte FLOAT"),
            "{e}"
        );
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "SCALAR", "count": 1}),
            json!({"buffer": 0, "byteOffset": 1, "byteLength": 8}),
        );
        assert_eq!(
            read1(&doc, &buf).unwrap_err().place,
            "accessors[0].byteOffset"
        );

        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "VEC3", "count": 2}),
            json!({"buffer": 0, "byteLength": 24, "byteStride": 8}),
        );
        let e = read1(&doc, &buf).unwrap_err();
        assert!(
            e.message
                .contains("smaller than one VEC3 FLOAT element (12 bytes)"),
            "{e}"
        );
        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "SCALAR", "count": 2}),
            json!({"buffer": 0, "byteLength": 24, "byteStride": 6}),
        );
        assert_eq!(
            read1(&doc, &buf).unwrap_err().place,
            "bufferViews[0].byteStride"
        );

        let doc = doc_with(
            json!({"bufferView": 0, "componentType": 5126, "type": "SCALAR", "count": 1}),
            json!({"buffer": 0, "byteOffset": 100, "byteLength": 8}),
        );
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.place, "bufferViews[0]");
        assert!(
            e.message
                .contains("exceeds buffers[0], which has 104 bytes"),
            "{e}"
        );

        let doc = doc_with(
            json!({"componentType": 5126, "type": "MAT4", "count": 1u64 << 31}),
            json!({"buffer": 0, "byteLength": 8}),
        );
        let e = read1(&doc, &buf).unwrap_err();
        assert_eq!(e.kind, ErrorKind::Limit);
    }
}
