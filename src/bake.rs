//! Baking: every channel of an animation sampled on one grid, in parallel, deterministically.

/// One animation after the bake.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedAnimation {
    /// Index in `animations`.
    pub index: usize,
    /// The shared sample times (the new input accessor), strictly increasing.
    pub times: Vec<f32>,
    /// The samplers that were baked; samplers not listed (STEP, pointer channels, unused
    /// samplers) are kept as they are.
    pub samplers: Vec<BakedSampler>,
}

/// One baked sampler: LINEAR, float32 outputs on the animation's shared times.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedSampler {
    /// Index in `animations[a].samplers`.
    pub sampler: usize,
    /// The accessor type of the output: `VEC3`, `VEC4` or `SCALAR` (weights).
    pub accessor_type: &'static str,
    /// Components per sample time (3, 4, or the morph-target count for weights).
    pub width: usize,
    /// `times.len() * width` floats, sample-major.
    pub values: Vec<f32>,
}
