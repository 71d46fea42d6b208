//! Typed animation tracks: what the loader produces and the spline module consumes.
//!
//! A [`Track`] is one sampler as a channel uses it: its key times (f64 seconds), its values
//! in one flat `Vec<f64>` (no per-key allocation), and what it animates. Values keep the
//! stored layout: `width` components per key, and for CUBICSPLINE three elements per key
//! (in-tangent `a_k`, value `v_k`, out-tangent `b_k`), each `width` wide. What a
//! `KHR_animation_pointer` target is (its type and range) is in [`mod@pointer`].

pub mod pointer;

use crate::options::PointerMode;
use pointer::{Lookup, ValueType};

/// The sampler's interpolation, as stored in the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Straight segments (slerp for rotations): the sparse keys the bake smooths.
    Linear,
    /// Hold each key until the next: passed through unchanged.
    Step,
    /// glTF cubic Hermite with stored tangents: evaluated exactly.
    CubicSpline,
}

impl Interpolation {
    /// Parse the glTF name (`LINEAR`, `STEP`, `CUBICSPLINE`).
    pub fn from_gltf(name: &str) -> Option<Self> {
        match name {
            "LINEAR" => Some(Interpolation::Linear),
            "STEP" => Some(Interpolation::Step),
            "CUBICSPLINE" => Some(Interpolation::CubicSpline),
            _ => None,
        }
    }

    /// The glTF name.
    pub fn as_gltf(self) -> &'static str {
        match self {
            Interpolation::Linear => "LINEAR",
            Interpolation::Step => "STEP",
            Interpolation::CubicSpline => "CUBICSPLINE",
        }
    }
}

/// What a channel animates.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum TargetPath {
    /// Node translation, VEC3.
    Translation,
    /// Node rotation, unit quaternion x y z w.
    Rotation,
    /// Node scale, VEC3.
    Scale,
    /// Morph-target weights: `width` = the number of morph targets.
    Weights,
    /// `KHR_animation_pointer`: a JSON pointer such as `/materials/0/pbrMetallicRoughness/baseColorFactor`.
    Pointer(String),
}

impl TargetPath {
    /// The glTF `target.path` string (`pointer` for KHR_animation_pointer).
    pub fn as_gltf(&self) -> &str {
        match self {
            TargetPath::Translation => "translation",
            TargetPath::Rotation => "rotation",
            TargetPath::Scale => "scale",
            TargetPath::Weights => "weights",
            TargetPath::Pointer(_) => "pointer",
        }
    }

    /// Whether the values are unit quaternions (node rotation, or a pointer the Object
    /// Model types as a quaternion: `/nodes/N/rotation`).
    pub fn is_rotation(&self) -> bool {
        match self {
            TargetPath::Rotation => true,
            TargetPath::Pointer(p) => matches!(
                pointer::lookup(p),
                Lookup::Known(prop) if prop.ty == ValueType::Quaternion
            ),
            _ => false,
        }
    }
}

/// One channel's sampler, decoded.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Index of the animation in `animations`.
    pub animation: usize,
    /// Index of the (first) channel in `animations[a].channels` that uses this sampler.
    pub channel: usize,
    /// Index of the sampler in `animations[a].samplers`.
    pub sampler: usize,
    /// The target node, when the channel has one (`None` for KHR_animation_pointer).
    pub node: Option<usize>,
    /// What is animated.
    pub path: TargetPath,
    /// How the source is interpolated.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing, finite, non-negative.
    pub times: Vec<f64>,
    /// Components per key value (3, 4, morph-target count, or a pointer target's width).
    pub width: usize,
    /// Flat key values: `times.len() * width` numbers, or `3 * times.len() * width` for
    /// CUBICSPLINE (per key: in-tangent, value, out-tangent). Normalized integers are
    /// already converted to floats.
    pub values: Vec<f64>,
}

impl Track {
    /// Number of keys.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether the track has no key (never true for a loaded track).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Whether the values are unit quaternions.
    pub fn is_rotation(&self) -> bool {
        self.path.is_rotation() && self.width == 4
    }

    /// The value of key `i` (for CUBICSPLINE, the value element, not a tangent); empty when
    /// `i >= len()` or the values are shorter than the track says.
    pub fn key(&self, i: usize) -> &[f64] {
        let w = self.width;
        let range = match self.interpolation {
            Interpolation::CubicSpline => (3 * i + 1) * w..(3 * i + 2) * w,
            _ => i * w..(i + 1) * w,
        };
        self.values.get(range).unwrap_or(&[])
    }

    /// The range the bake holds this track's written values in: the Object Model range of
    /// a pointer property that has one (colors and factors in [0, 1], intensities >= 0,
    /// `yfov` > 0, ...), `None` for every other track. The curve the bake writes is the
    /// smooth curve with each component moved into this range ([`pointer::Range::clamp`]);
    /// `bake`, `bake --reduce`, `inspect` and `plot` all take the rule from here.
    pub fn value_range(&self) -> Option<pointer::Range> {
        let TargetPath::Pointer(p) = &self.path else {
            return None;
        };
        match pointer::lookup(p) {
            Lookup::Known(prop) => prop.range,
            _ => None,
        }
    }

    /// `document`-style location of this track's sampler, for messages.
    pub fn place(&self) -> String {
        format!("animations[{}].samplers[{}]", self.animation, self.sampler)
    }
}

/// Whether the default bake replaces this track's sampler ([`is_baked_with`] of
/// [`PointerMode::Bake`]).
pub fn is_baked(track: &Track) -> bool {
    is_baked_with(track, PointerMode::Bake)
}

/// Whether the bake replaces this track's sampler: LINEAR and CUBICSPLINE samplers of node
/// paths, and with [`PointerMode::Bake`] of pointers to float properties (typed by the
/// Object Model, or of an extension it does not list). STEP samplers, `int` and `bool`
/// pointers, and pointers the Object Model has no property for are carried through.
pub fn is_baked_with(track: &Track, pointers: PointerMode) -> bool {
    if track.interpolation == Interpolation::Step {
        return false;
    }
    match &track.path {
        TargetPath::Pointer(p) => {
            pointers == PointerMode::Bake
                && match pointer::lookup(p) {
                    Lookup::Known(prop) => prop.ty.is_float(),
                    Lookup::Unknown(_) => true,
                    Lookup::NotInModel => false,
                }
        }
        _ => true,
    }
}

/// The decoded animations of one document.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AnimationSet {
    /// One entry per `animations[i]`, in document order.
    pub animations: Vec<Animation>,
}

/// One animation's tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Index in `animations`.
    pub index: usize,
    /// The animation's `name`, if any.
    pub name: Option<String>,
    /// One track per sampler that a channel uses, in sampler order.
    pub tracks: Vec<Track>,
}

/// A track of animation 0, channel 0, sampler 0 on node 0 with the given keys: what unit
/// tests across the crate build their curves from.
#[cfg(test)]
impl Track {
    pub(crate) fn keyed(
        path: TargetPath,
        interpolation: Interpolation,
        width: usize,
        times: Vec<f64>,
        values: Vec<f64>,
    ) -> Track {
        Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: Some(0),
            path,
            interpolation,
            times,
            width,
            values,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_skips_cubic_tangents() {
        let t = Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: Some(0),
            path: TargetPath::Scale,
            interpolation: Interpolation::CubicSpline,
            times: vec![0.0, 1.0],
            width: 1,
            values: vec![9.0, 1.0, 8.0, 7.0, 2.0, 6.0],
        };
        assert_eq!(t.key(0), &[1.0]);
        assert_eq!(t.key(1), &[2.0]);
    }

    #[test]
    fn pointers_are_baked_by_their_type_and_the_mode() {
        let t = |p: &str, interpolation| Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: None,
            path: TargetPath::Pointer(p.into()),
            interpolation,
            times: vec![0.0],
            width: 1,
            values: vec![0.0],
        };
        let lin = Interpolation::Linear;
        let metal = "/materials/0/pbrMetallicRoughness/metallicFactor";
        assert!(is_baked(&t(metal, lin)));
        assert!(is_baked(&t(metal, Interpolation::CubicSpline)));
        assert!(!is_baked(&t(metal, Interpolation::Step)));
        assert!(!is_baked_with(&t(metal, lin), PointerMode::Keep));
        // Untyped: baked as floats; not in the Object Model: kept.
        assert!(is_baked(&t(
            "/materials/0/extensions/EXT_glow/strength",
            lin
        )));
        assert!(!is_baked(&t("/materials/0/normalTexture/offset", lin)));
        let vis = "/nodes/0/extensions/KHR_node_visibility/visible";
        assert!(!is_baked(&t(vis, lin)));
        assert!(TargetPath::Pointer("/nodes/3/rotation".into()).is_rotation());
        let tex = "/materials/0/emissiveTexture/extensions/KHR_texture_transform/rotation";
        assert!(!TargetPath::Pointer(tex.into()).is_rotation());
    }

    #[test]
    fn interpolation_names_round_trip() {
        for i in [
            Interpolation::Linear,
            Interpolation::Step,
            Interpolation::CubicSpline,
        ] {
            assert_eq!(Interpolation::from_gltf(i.as_gltf()), Some(i));
        }
        assert_eq!(Interpolation::from_gltf("linear"), None);
    }
}
