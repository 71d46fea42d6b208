//! The bake's output as data: per animation, the shared sample times and the values of each
//! sampler it replaces. The bake produces these and the writer consumes them; they live
//! below both so that neither depends on the other.

use crate::samples::Samples;

/// One animation after the bake.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedAnimation {
    /// Index in `animations`.
    pub index: usize,
    /// The shared sample times (the new input accessor), strictly increasing.
    pub times: Vec<f32>,
    /// The samplers that were baked; samplers not listed (STEP, kept pointer channels, unused
    /// samplers) are kept as they are.
    pub samplers: Vec<BakedSampler>,
}

/// One baked sampler: LINEAR, float32 outputs on the animation's shared times, or on times
/// of its own (a reduced track, `--reduce`).
#[derive(Debug, Clone, PartialEq)]
pub struct BakedSampler {
    /// Index in `animations[a].samplers`.
    pub sampler: usize,
    /// The accessor type of the output: `VEC3`, `VEC4` or `SCALAR` (weights).
    pub accessor_type: &'static str,
    /// Components per sample time (3, 4, or the morph-target count for weights).
    pub width: usize,
    /// `times.len() * width` floats, sample-major (a run of the bake's one shared block:
    /// [`Samples`]), `times` being [`BakedSampler::times`] when set.
    pub values: Samples,
    /// The sampler's own sample times, strictly increasing (a reduced track); `None`: the
    /// animation's shared times. Samplers of one animation with equal times share one input
    /// accessor.
    pub times: Option<Vec<f32>>,
    /// Whether the output is stored as normalized int16 (`--quantize`): every value is then
    /// `k / 32767` for an integer `k` in `-32767..=32767`, rounded to f32.
    pub quantized: bool,
}
