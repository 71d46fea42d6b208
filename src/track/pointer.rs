//! What a `KHR_animation_pointer` target is: its value type and range, from the glTF 2.0
//! Asset Object Model.
//!
//! The Object Model (`specification/2.0/ObjectModel.adoc`) lists the mutable properties of
//! a glTF asset as JSON-pointer templates (`/materials/{}/emissiveFactor`) with a type
//! (`float`, `float2`, `float3`, `float4`, `float[]`), and each extension adds its own
//! (KHR_texture_transform under every `textureInfo`, KHR_lights_punctual, the
//! KHR_materials_* family, KHR_node_visibility's `bool`, …). This module owns that table,
//! with two facts the table does not give but the schemas do: the property's valid range
//! (colors and factors in [0, 1], intensities ≥ 0, `yfov` > 0, …) and whether it has a
//! default value (a pointer to a property without one is valid only when the document
//! states it). A pointer is [`lookup`]ed by its text alone: the bake decides from it how a
//! sampler is baked (vector rules, rotation rules, STEP only), the reader checks the
//! document against it.

/// The Object Model data type of an animated property.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    /// One float (SCALAR accessor).
    Float,
    /// Two floats (VEC2).
    Float2,
    /// Three floats (VEC3).
    Float3,
    /// Four floats (VEC4) that are not a rotation.
    Float4,
    /// A unit quaternion stored as `float4` (`/nodes/{}/rotation`): the rotation rules.
    Quaternion,
    /// A `float[]` of morph-target weights (SCALAR, one per morph target).
    FloatArray,
    /// A signed integer (SCALAR, non-normalized integer accessor, STEP only).
    Int,
    /// A boolean (SCALAR UNSIGNED_BYTE, STEP only).
    Bool,
}

impl ValueType {
    /// Components per value (`None` for `float[]`, whose width is the morph-target count).
    pub fn width(self) -> Option<usize> {
        match self {
            ValueType::Float | ValueType::Int | ValueType::Bool => Some(1),
            ValueType::Float2 => Some(2),
            ValueType::Float3 => Some(3),
            ValueType::Float4 | ValueType::Quaternion => Some(4),
            ValueType::FloatArray => None,
        }
    }

    /// Whether the type is interpolated (a float type); `int` and `bool` are STEP only.
    pub fn is_float(self) -> bool {
        !matches!(self, ValueType::Int | ValueType::Bool)
    }

    /// The Object Model's name of the type.
    pub fn name(self) -> &'static str {
        match self {
            ValueType::Float => "float",
            ValueType::Float2 => "float2",
            ValueType::Float3 => "float3",
            ValueType::Float4 | ValueType::Quaternion => "float4",
            ValueType::FloatArray => "float[]",
            ValueType::Int => "int",
            ValueType::Bool => "bool",
        }
    }
}

/// The valid values of each component of a property: `[min, max]`, with an exclusive
/// lower bound where the schema has one (`yfov` > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The lower bound.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_exclusive: bool,
    /// The upper bound (infinite when there is none).
    pub max: f64,
}

impl Range {
    /// `[min, max]`.
    const fn closed(min: f64, max: f64) -> Self {
        Range {
            min,
            min_exclusive: false,
            max,
        }
    }

    /// `[0, 1]`: colors and factors.
    const UNIT: Range = Range::closed(0.0, 1.0);
    /// `[0, ∞)`: intensities, thicknesses, strengths.
    const NON_NEGATIVE: Range = Range::closed(0.0, f64::INFINITY);
    /// `(0, ∞)`: field of view, clip distances, light range.
    const POSITIVE: Range = Range {
        min: 0.0,
        min_exclusive: true,
        max: f64::INFINITY,
    };

    /// The range as the written f32 values hold it: `(lo, hi)`, an excluded lower bound
    /// as the smallest f32 above it, an upper bound rounded to f32 (infinite when there is
    /// none). [`Range::clamp`] moves values onto these, and `inspect` clamps its f64 curve
    /// to them, so both hold the same numbers.
    pub fn bounds(&self) -> (f32, f32) {
        let lo = if self.min_exclusive {
            next_up(self.min as f32)
        } else {
            self.min as f32
        };
        (lo, self.max as f32)
    }

    /// `x` moved into the range (unchanged when it is in it): an excluded lower bound
    /// becomes the smallest f32 above it.
    pub fn clamp(&self, x: f32) -> f32 {
        let (lo, hi) = self.bounds();
        if x < lo || (self.min_exclusive && x <= self.min as f32) {
            lo
        } else if x > hi {
            hi
        } else {
            x
        }
    }

    /// Every component of `values` (`width` per sample) moved into the range; how many
    /// samples had a component moved.
    pub fn clamp_samples(&self, values: &mut [f32], width: usize) -> usize {
        let mut moved = 0;
        for sample in values.chunks_exact_mut(width.max(1)) {
            let mut out = false;
            for v in sample.iter_mut() {
                let c = self.clamp(*v);
                if c.to_bits() != v.to_bits() {
                    out = true;
                    *v = c;
                }
            }
            moved += usize::from(out);
        }
        moved
    }

    /// The range as text (`[0, 1]`, `(0, inf)`).
    pub fn describe(&self) -> String {
        let open = if self.min_exclusive { '(' } else { '[' };
        let close = if self.max.is_finite() { ']' } else { ')' };
        format!("{open}{}, {}{close}", self.min, self.max)
    }
}

/// The smallest f32 above `x` (for finite non-negative `x`).
fn next_up(x: f32) -> f32 {
    if x == 0.0 {
        f32::MIN_POSITIVE
    } else {
        f32::from_bits(x.to_bits() + 1)
    }
}

/// One mutable property of the Object Model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Property {
    /// The template, `{}` for an array index.
    pub template: &'static str,
    /// Its type.
    pub ty: ValueType,
    /// The range of each component, when the schema limits it.
    pub range: Option<Range>,
    /// Whether the property has a default value (so it may be absent when its enclosing
    /// object is present).
    pub has_default: bool,
}

/// What a pointer is, by its text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Lookup<'a> {
    /// A property of the Object Model.
    Known(Property),
    /// A pointer into an extension (or `extras`) the table does not cover: its type is
    /// unknown. Holds the extension's name (`extras` for extras).
    Unknown(&'a str),
    /// A pointer inside the core document or a covered extension that names no mutable
    /// property of the Object Model.
    NotInModel,
}

const fn p(template: &'static str, ty: ValueType, range: Option<Range>) -> Property {
    Property {
        template,
        ty,
        range,
        has_default: true,
    }
}

const fn no_default(template: &'static str, ty: ValueType, range: Option<Range>) -> Property {
    Property {
        template,
        ty,
        range,
        has_default: false,
    }
}

use ValueType::{Bool, Float, Float2, Float3, Float4, FloatArray, Quaternion};

const UNIT: Option<Range> = Some(Range::UNIT);
const NON_NEGATIVE: Option<Range> = Some(Range::NON_NEGATIVE);
const POSITIVE: Option<Range> = Some(Range::POSITIVE);
/// `[0, π/2]`: spot cone angles.
const CONE: Option<Range> = Some(Range::closed(0.0, std::f64::consts::FRAC_PI_2));
/// `[1, ∞)`: iridescence index of refraction.
const AT_LEAST_ONE: Option<Range> = Some(Range::closed(1.0, f64::INFINITY));

/// The Object Model's core and extension pointers (texture transforms are matched by
/// rule, see [`lookup`]). Ranges and defaults from the glTF 2.0 and extension schemas.
pub const PROPERTIES: &[Property] = &[
    p("/nodes/{}/translation", Float3, None),
    p("/nodes/{}/rotation", Quaternion, None),
    p("/nodes/{}/scale", Float3, None),
    p("/nodes/{}/weights", FloatArray, None),
    p("/nodes/{}/weights/{}", Float, None),
    p("/meshes/{}/weights", FloatArray, None),
    p("/meshes/{}/weights/{}", Float, None),
    no_default("/cameras/{}/orthographic/xmag", Float, None),
    no_default("/cameras/{}/orthographic/ymag", Float, None),
    no_default("/cameras/{}/orthographic/zfar", Float, POSITIVE),
    no_default("/cameras/{}/orthographic/znear", Float, NON_NEGATIVE),
    no_default("/cameras/{}/perspective/aspectRatio", Float, POSITIVE),
    no_default("/cameras/{}/perspective/yfov", Float, POSITIVE),
    no_default("/cameras/{}/perspective/zfar", Float, POSITIVE),
    no_default("/cameras/{}/perspective/znear", Float, POSITIVE),
    p("/materials/{}/alphaCutoff", Float, NON_NEGATIVE),
    p("/materials/{}/emissiveFactor", Float3, UNIT),
    p("/materials/{}/normalTexture/scale", Float, None),
    p("/materials/{}/occlusionTexture/strength", Float, UNIT),
    p(
        "/materials/{}/pbrMetallicRoughness/baseColorFactor",
        Float4,
        UNIT,
    ),
    p(
        "/materials/{}/pbrMetallicRoughness/metallicFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/pbrMetallicRoughness/roughnessFactor",
        Float,
        UNIT,
    ),
    p(
        "/extensions/KHR_lights_punctual/lights/{}/color",
        Float3,
        UNIT,
    ),
    p(
        "/extensions/KHR_lights_punctual/lights/{}/intensity",
        Float,
        NON_NEGATIVE,
    ),
    no_default(
        "/extensions/KHR_lights_punctual/lights/{}/range",
        Float,
        POSITIVE,
    ),
    p(
        "/extensions/KHR_lights_punctual/lights/{}/spot/innerConeAngle",
        Float,
        CONE,
    ),
    p(
        "/extensions/KHR_lights_punctual/lights/{}/spot/outerConeAngle",
        Float,
        CONE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_anisotropy/anisotropyStrength",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_anisotropy/anisotropyRotation",
        Float,
        None,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_clearcoat/clearcoatFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_clearcoat/clearcoatRoughnessFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_clearcoat/clearcoatNormalTexture/scale",
        Float,
        None,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_dispersion/dispersion",
        Float,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_emissive_strength/emissiveStrength",
        Float,
        NON_NEGATIVE,
    ),
    // 0 is valid too (an ior of 0 is the schema's special case), so no lower bound here.
    p(
        "/materials/{}/extensions/KHR_materials_ior/ior",
        Float,
        None,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_iridescence/iridescenceFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_iridescence/iridescenceIor",
        Float,
        AT_LEAST_ONE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_iridescence/iridescenceThicknessMinimum",
        Float,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_iridescence/iridescenceThicknessMaximum",
        Float,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_sheen/sheenColorFactor",
        Float3,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_sheen/sheenRoughnessFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_specular/specularFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_specular/specularColorFactor",
        Float3,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_transmission/transmissionFactor",
        Float,
        UNIT,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_volume/thicknessFactor",
        Float,
        NON_NEGATIVE,
    ),
    // The extension defines its default as +infinity (no JSON number can state it).
    p(
        "/materials/{}/extensions/KHR_materials_volume/attenuationDistance",
        Float,
        POSITIVE,
    ),
    p(
        "/materials/{}/extensions/KHR_materials_volume/attenuationColor",
        Float3,
        UNIT,
    ),
    p(
        "/nodes/{}/extensions/KHR_node_visibility/visible",
        Bool,
        None,
    ),
    p(
        "/nodes/{}/extensions/EXT_lights_ies/multiplier",
        Float,
        NON_NEGATIVE,
    ),
    p("/nodes/{}/extensions/EXT_lights_ies/color", Float3, UNIT),
    p(
        "/extensions/EXT_lights_image_based/lights/{}/rotation",
        Quaternion,
        None,
    ),
    p(
        "/extensions/EXT_lights_image_based/lights/{}/intensity",
        Float,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/ADOBE_materials_clearcoat_specular/clearcoatIor",
        Float,
        AT_LEAST_ONE,
    ),
    p(
        "/materials/{}/extensions/ADOBE_materials_clearcoat_specular/clearcoatSpecularFactor",
        Float,
        NON_NEGATIVE,
    ),
    p(
        "/materials/{}/extensions/ADOBE_materials_clearcoat_tint/clearcoatTintFactor",
        Float3,
        NON_NEGATIVE,
    ),
];

/// The extensions whose pointers [`PROPERTIES`] lists (with KHR_texture_transform): a
/// pointer into one of these that matches nothing names no property of the Object Model.
pub const EXTENSIONS: &[&str] = &[
    "KHR_texture_transform",
    "KHR_lights_punctual",
    "KHR_materials_anisotropy",
    "KHR_materials_clearcoat",
    "KHR_materials_dispersion",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_iridescence",
    "KHR_materials_sheen",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_node_visibility",
    "EXT_lights_ies",
    "EXT_lights_image_based",
    "ADOBE_materials_clearcoat_specular",
    "ADOBE_materials_clearcoat_tint",
];

/// KHR_texture_transform's properties, which apply to every `textureInfo`.
const TEXTURE_TRANSFORM: &[Property] = &[
    p("*/extensions/KHR_texture_transform/offset", Float2, None),
    p("*/extensions/KHR_texture_transform/rotation", Float, None),
    p("*/extensions/KHR_texture_transform/scale", Float2, None),
];

/// Whether `seg` is an array index as JSON pointers write one (`0`, or digits without a
/// leading zero).
pub fn is_index(seg: &str) -> bool {
    !seg.is_empty()
        && seg.bytes().all(|b| b.is_ascii_digit())
        && (seg == "0" || !seg.starts_with('0'))
}

/// Whether `pointer` matches `template` (`{}` matching one array index).
fn matches(template: &str, pointer: &str) -> bool {
    let mut t = template.split('/');
    let mut s = pointer.split('/');
    loop {
        match (t.next(), s.next()) {
            (None, None) => return true,
            (Some("{}"), Some(seg)) if is_index(seg) => {}
            (Some(a), Some(b)) if a == b => {}
            _ => return false,
        }
    }
}

/// What `pointer` is: a property of the Object Model (by the table, or KHR_texture_transform
/// under any material texture whose name ends in `Texture`), a pointer into an extension
/// the table does not know or into `extras` (its type unknown), or a pointer the Object
/// Model has no property for.
pub fn lookup(pointer: &str) -> Lookup<'_> {
    if let Some(prop) = PROPERTIES.iter().find(|p| matches(p.template, pointer)) {
        return Lookup::Known(*prop);
    }
    let segs: Vec<&str> = pointer.split('/').collect();
    if let [rest @ .., tex, "extensions", "KHR_texture_transform", leaf] = segs.as_slice() {
        let in_material = matches!(rest, ["", "materials", i, ..] if is_index(i));
        if in_material && tex.ends_with("Texture") {
            if let Some(prop) = TEXTURE_TRANSFORM
                .iter()
                .find(|p| p.template.rsplit('/').next() == Some(leaf))
            {
                return Lookup::Known(*prop);
            }
        }
    }
    if segs.contains(&"extras") {
        return Lookup::Unknown("extras");
    }
    // The innermost extension on the way decides whether the table covers it.
    let ext = segs
        .windows(2)
        .filter(|w| w.first() == Some(&"extensions"))
        .filter_map(|w| w.get(1).copied())
        .next_back();
    match ext {
        Some(name) if !EXTENSIONS.contains(&name) => Lookup::Unknown(name),
        _ => Lookup::NotInModel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ty(p: &str) -> Option<ValueType> {
        match lookup(p) {
            Lookup::Known(prop) => Some(prop.ty),
            _ => None,
        }
    }

    #[test]
    fn core_and_extension_pointers_have_their_types() {
        assert_eq!(ty("/nodes/3/rotation"), Some(Quaternion));
        assert_eq!(ty("/nodes/3/translation"), Some(Float3));
        assert_eq!(ty("/meshes/0/weights"), Some(FloatArray));
        assert_eq!(ty("/meshes/0/weights/2"), Some(Float));
        assert_eq!(
            ty("/materials/12/pbrMetallicRoughness/baseColorFactor"),
            Some(Float4)
        );
        assert_eq!(ty("/cameras/0/perspective/yfov"), Some(Float));
        assert_eq!(
            ty("/extensions/KHR_lights_punctual/lights/1/spot/outerConeAngle"),
            Some(Float)
        );
        assert_eq!(
            ty("/materials/5/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/offset"),
            Some(Float2)
        );
        assert_eq!(
            ty("/materials/0/extensions/KHR_materials_sheen/sheenColorTexture/extensions/KHR_texture_transform/rotation"),
            Some(Float)
        );
        assert_eq!(
            ty("/nodes/0/extensions/KHR_node_visibility/visible"),
            Some(Bool)
        );
        // Indices are decimal without leading zeros.
        assert_eq!(ty("/nodes/01/rotation"), None);
        assert_eq!(ty("/nodes/x/rotation"), None);
    }

    #[test]
    fn unknown_extensions_and_missing_properties_are_told_apart() {
        assert_eq!(
            lookup("/materials/0/extensions/EXT_foo/bar"),
            Lookup::Unknown("EXT_foo")
        );
        assert_eq!(lookup("/nodes/0/extras/glow"), Lookup::Unknown("extras"));
        assert_eq!(
            lookup("/materials/5/normalTexture/offset"),
            Lookup::NotInModel
        );
        assert_eq!(
            lookup("/materials/0/extensions/KHR_materials_ior/iorr"),
            Lookup::NotInModel
        );
        assert_eq!(lookup("/nodes/0/matrix"), Lookup::NotInModel);
        // A texture transform outside a texture info is no property either.
        assert_eq!(
            lookup("/materials/0/extensions/KHR_texture_transform/offset"),
            Lookup::NotInModel
        );
    }

    #[test]
    fn ranges_clamp_into_their_bounds() {
        let unit = Range::UNIT;
        assert_eq!(unit.clamp(1.5), 1.0);
        assert_eq!(unit.clamp(-0.25), 0.0);
        assert_eq!(unit.clamp(0.5), 0.5);
        let pos = Range::POSITIVE;
        assert_eq!(pos.clamp(0.0), f32::MIN_POSITIVE);
        assert_eq!(pos.clamp(-1.0), f32::MIN_POSITIVE);
        assert_eq!(pos.clamp(3.0), 3.0);
        assert_eq!(pos.describe(), "(0, inf)");
        let mut v = [0.5, 1.5, -1.0, 0.25, 0.0, 1.0];
        assert_eq!(unit.clamp_samples(&mut v, 2), 2);
        assert_eq!(v, [0.5, 1.0, 0.0, 0.25, 0.0, 1.0]);
        assert_eq!(unit.describe(), "[0, 1]");
        for prop in PROPERTIES {
            assert!(prop.template.starts_with('/'), "{}", prop.template);
        }
    }
}
