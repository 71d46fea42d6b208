//! Rotation values as an animator reads them: how far a rotation channel turns away from
//! its first key, in degrees.
//!
//! Quaternion component ranges (`-0.67..0.99`) say nothing to a person, and Euler ranges
//! depend on an axis order and jump at gimbal lock; the largest angle between any key and
//! the first one is a single, convention-free figure: "this joint swings up to 38° from its
//! rest pose in this clip".

use crate::spline::quat::{self, Quat};
use crate::track::Track;

/// The largest rotation angle (degrees, 0..180) between a key of the rotation `track` and
/// its first key, up to sign; `None` for a track that is not a rotation or has no key that
/// normalises.
pub fn angle_from_first(track: &Track) -> Option<f64> {
    if !track.is_rotation() {
        return None;
    }
    let unit = |v: &[f64]| -> Option<Quat> {
        match v {
            &[x, y, z, w] => quat::normalized(&[x, y, z, w]),
            _ => None,
        }
    };
    let first = unit(track.key(0))?;
    let mut most = 0.0f64;
    for i in 1..track.len() {
        if let Some(q) = unit(track.key(i)) {
            most = most.max((2.0 * quat::angle_between(&first, &q)).to_degrees());
        }
    }
    Some(most)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{Interpolation, TargetPath};

    #[test]
    fn the_largest_turn_from_the_first_key_in_degrees() {
        let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
        // 0 deg, 60 deg about x, then 0 deg stored with the opposite sign.
        let t = Track {
            animation: 0,
            channel: 0,
            sampler: 0,
            node: Some(0),
            path: TargetPath::Rotation,
            interpolation: Interpolation::Linear,
            times: vec![0.0, 1.0, 2.0],
            width: 4,
            values: vec![0.0, 0.0, 0.0, 1.0, s, 0.0, 0.0, c, 0.0, 0.0, 0.0, -1.0],
        };
        let a = angle_from_first(&t).unwrap();
        assert!((a - 60.0).abs() < 1e-9, "{a}");
    }
}
