//! Reading every channel of every animation into typed [`Track`](crate::track::Track)s.
//!
//! PHASE-0 SCAFFOLD: the public API below is fixed; the implementation is being written.

use crate::error::{Result, Warning};
use crate::io::source::Asset;
use crate::track::AnimationSet;

/// Decode every animation of `asset`: one track per sampler that a channel uses.
pub fn read_animations(asset: &Asset) -> Result<(AnimationSet, Vec<Warning>)> {
    let _ = asset;
    Err(crate::error::Error::input(
        "animations",
        "track reader not written yet",
    ))
}
