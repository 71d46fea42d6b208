//! Loop seams: what a channel does where a looping clip wraps from its last time back to its
//! first, and whether a clip looks like a cycle at all.
//!
//! Walk and run cycles are played looping, and the wrap is where they pop. Per channel,
//! [`measure`] gives the jump of the value and the jump of the velocity across the wrap of
//! the animation's range `T0..T1` (a track whose keys end before `T1`, or start after `T0`,
//! holds its end value there, so its velocity at that end is zero), on the curve the bake
//! builds under the curve options (so `--ends loop` shows what it does to the velocity
//! jump). Units are the kind's: translation, weights and other targets in their units
//! (Euclidean over the components), rotation in degrees (the angle between the end and the
//! start orientation; angular velocity in degrees/s), scale relative to the start scale's
//! magnitude.
//!
//! [`looks_cyclic`] is the rule that decides whether seams are shown without `--ends loop`:
//! a clip looks cyclic when more than half of its animated (non-constant) channels end
//! within their tolerance of where they start.

use super::cubic::Piecewise;
use super::curves::Curves;
use super::metrics::{angular_velocity, norm, Kind};
use super::written::written_key;
use crate::options::SplineOptions;
use crate::spline::quat::{self, Quat};
use crate::track::{Interpolation, Track};

/// One channel's seam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seam {
    /// How far the value at the end is from the value at the start (the kind's unit).
    pub value_jump: f64,
    /// How much the velocity changes across the wrap (the kind's unit per second); `None`
    /// for STEP tracks (held values have no velocity) and curves that do not build.
    pub velocity_jump: Option<f64>,
}

/// Whether `t` is before `limit` by more than rounding.
fn short_of(t: f64, limit: f64) -> bool {
    (limit - t) > 1e-9 * limit.abs().max(1.0)
}

/// `track`'s seam over its animation's range `anim_range`; `None` with fewer than two keys
/// (nothing moves, nothing to wrap).
pub fn measure(track: &Track, anim_range: (f64, f64), spline: &SplineOptions) -> Option<Seam> {
    measure_with(&Curves::new(track, spline), anim_range)
}

/// [`measure`] on the curves of `curves`, which other readers of the channel may share.
pub fn measure_with(curves: &Curves, anim_range: (f64, f64)) -> Option<Seam> {
    let track = curves.track();
    let n = track.len();
    if n < 2 {
        return None;
    }
    let kind = Kind::of(track);
    // The keys as written (a pointer property's held in its range).
    let first = &written_key(track, track.key(0))[..];
    let last = &written_key(track, track.key(n - 1))[..];
    if first.len() != track.width || last.len() != track.width {
        return None;
    }
    let (t_first, t_last) = (*track.times.first()?, *track.times.last()?);
    let held_start = short_of(anim_range.0, t_first);
    let held_end = short_of(t_last, anim_range.1);
    if kind == Kind::Rotation {
        let (a, b) = (unit(first)?, unit(last)?);
        let value_jump = (2.0 * quat::angle_between(&a, &b)).to_degrees();
        let velocity_jump = if track.interpolation == Interpolation::Step {
            None
        } else {
            rotation_velocity_jump(curves, held_start, held_end)
        };
        return Some(Seam {
            value_jump,
            velocity_jump,
        });
    }
    let diff: Vec<f64> = last.iter().zip(first).map(|(b, a)| b - a).collect();
    // Scale is relative to the start's magnitude, as its bake error is.
    let scale = if kind == Kind::Scale {
        let m = norm(first);
        if m > 1e-12 {
            m
        } else {
            1.0
        }
    } else {
        1.0
    };
    let value_jump = norm(&diff) / scale;
    let velocity_jump = curves
        .written()
        .and_then(|w| vector_velocity_jump(&w.curve, held_start, held_end))
        .map(|v| v / scale);
    Some(Seam {
        value_jump,
        velocity_jump,
    })
}

/// A key as a unit quaternion.
fn unit(v: &[f64]) -> Option<Quat> {
    match v {
        &[x, y, z, w] => quat::normalized(&[x, y, z, w]),
        _ => None,
    }
}

/// `|v(T1) - v(T0)|` of a piecewise cubic: the derivative at the end of its last segment
/// against the one at the start of its first (zero where the track holds).
fn vector_velocity_jump(pw: &Piecewise, held_start: bool, held_end: bool) -> Option<f64> {
    let segs = pw.segments();
    if segs == 0 {
        return None;
    }
    let (d0, d1) = (pw.dt(0), pw.dt(segs - 1));
    if !(d0 > 0.0 && d1 > 0.0) {
        return None;
    }
    let start = pw.segment(0)?;
    let end = pw.segment(segs - 1)?;
    let jump: Vec<f64> = start
        .iter()
        .zip(end)
        .map(|(s, e)| {
            let v0 = if held_start { 0.0 } else { s[1] / d0 };
            let v1 = if held_end {
                0.0
            } else {
                (e[1] + 2.0 * e[2] + 3.0 * e[3]) / d1
            };
            v1 - v0
        })
        .collect();
    Some(norm(&jump))
}

/// `|ω(T1) - ω(T0)|` of the rotation curve, in degrees/s: the angular velocity over a step
/// of a thousandth of the end segment (one-sided, inside the curve), zero where the track
/// holds.
fn rotation_velocity_jump(curves: &Curves, held_start: bool, held_end: bool) -> Option<f64> {
    let track = curves.track();
    let c = curves.curve()?;
    let n = track.times.len();
    let (t0, t1) = (*track.times.first()?, *track.times.last()?);
    let h0 = (track.times.get(1)? - t0) * 1e-3;
    let h1 = (t1 - track.times.get(n.checked_sub(2)?)?) * 1e-3;
    if !(h0 > 0.0 && h1 > 0.0) {
        return None;
    }
    let at = |t: f64| -> Quat {
        let mut q = [0.0; 4];
        c.sample_clamped(t, &mut q);
        q
    };
    let w0 = if held_start {
        [0.0; 3]
    } else {
        angular_velocity(&at(t0), &at(t0 + h0), h0)
    };
    let w1 = if held_end {
        [0.0; 3]
    } else {
        angular_velocity(&at(t1 - h1), &at(t1), h1)
    };
    let d = [w1[0] - w0[0], w1[1] - w0[1], w1[2] - w0[2]];
    let v = norm(&d).to_degrees();
    v.is_finite().then_some(v)
}

/// Whether a clip looks cyclic: of its channels `(seam, constant, tolerance)`, more than
/// half of the non-constant ones with a seam have a value jump within their tolerance.
/// A clip with no animated channel is not a cycle.
pub fn looks_cyclic<'a>(channels: impl IntoIterator<Item = (Option<&'a Seam>, bool, f64)>) -> bool {
    let (mut moving, mut closed) = (0usize, 0usize);
    for (seam, constant, tol) in channels {
        let Some(s) = seam else { continue };
        if constant {
            continue;
        }
        moving += 1;
        if s.value_jump <= tol {
            closed += 1;
        }
    }
    moving > 0 && 2 * closed > moving
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::Ends;
    use crate::track::TargetPath;

    fn track(path: TargetPath, width: usize, times: Vec<f64>, values: Vec<f64>) -> Track {
        Track::keyed(path, Interpolation::Linear, width, times, values)
    }

    #[test]
    fn a_closed_translation_cycle_has_no_value_jump_and_loop_ends_remove_the_velocity_jump() {
        // x goes 0 -> 2 -> 0 -> -1 -> 0: a cycle leaving faster than it comes back.
        let t = track(
            TargetPath::Translation,
            3,
            vec![0.0, 1.0, 2.0, 3.0, 4.0],
            vec![
                0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            ],
        );
        let reflect = measure(&t, (0.0, 4.0), &SplineOptions::default()).unwrap();
        assert!(reflect.value_jump.abs() < 1e-12);
        let looped = measure(
            &t,
            (0.0, 4.0),
            &SplineOptions::default().with_ends(Ends::Loop),
        )
        .unwrap();
        assert!(looped.value_jump.abs() < 1e-12);
        // Loop ends give the same tangent at both ends.
        assert!(looped.velocity_jump.unwrap() < 1e-9, "{looped:?}");
        assert!(
            reflect.velocity_jump.unwrap() > looped.velocity_jump.unwrap() + 0.1,
            "{reflect:?}"
        );
    }

    #[test]
    fn an_open_translation_jumps_by_its_travel_and_a_held_end_has_no_velocity() {
        let t = track(
            TargetPath::Translation,
            3,
            vec![0.0, 1.0],
            vec![0.0, 0.0, 0.0, 3.0, 4.0, 0.0],
        );
        let s = measure(&t, (0.0, 1.0), &SplineOptions::default()).unwrap();
        assert!((s.value_jump - 5.0).abs() < 1e-12);
        // Held from 1 s to 2 s: the end velocity is zero, the start one is the slope.
        let held = measure(&t, (0.0, 2.0), &SplineOptions::default()).unwrap();
        let start_speed = Piecewise::of_track(&t, &SplineOptions::default())
            .map(|pw| {
                let c = pw.segment(0).unwrap();
                norm(&c.iter().map(|c| c[1]).collect::<Vec<_>>())
            })
            .unwrap();
        assert!((held.velocity_jump.unwrap() - start_speed).abs() < 1e-9);
    }

    #[test]
    fn a_rotation_seam_is_in_degrees_and_sign_blind() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // 0 -> 90 deg about z, then back to identity stored as -1 (the same rotation).
        let t = track(
            TargetPath::Rotation,
            4,
            vec![0.0, 1.0, 2.0],
            vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h, 0.0, 0.0, 0.0, -1.0],
        );
        let s = measure(&t, (0.0, 2.0), &SplineOptions::default()).unwrap();
        assert!(s.value_jump < 1e-6, "{s:?}");
        let open = track(
            TargetPath::Rotation,
            4,
            vec![0.0, 1.0],
            vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h],
        );
        let s = measure(&open, (0.0, 1.0), &SplineOptions::default()).unwrap();
        assert!((s.value_jump - 90.0).abs() < 1e-9, "{s:?}");
        // Straight slerp at 90 deg/s at both ends: the same angular velocity, no jump.
        let keep = SplineOptions::default().with_linear(crate::options::LinearMode::Keep);
        let s = measure(&open, (0.0, 1.0), &keep).unwrap();
        assert!(s.velocity_jump.unwrap() < 1e-6, "{s:?}");
    }

    #[test]
    fn cyclic_means_most_moving_channels_close() {
        let closed = Seam {
            value_jump: 0.0,
            velocity_jump: None,
        };
        let open = Seam {
            value_jump: 1.0,
            velocity_jump: None,
        };
        assert!(looks_cyclic([
            (Some(&closed), false, 1e-3),
            (Some(&closed), false, 1e-3),
            (Some(&open), false, 1e-3),
        ]));
        assert!(!looks_cyclic([
            (Some(&closed), false, 1e-3),
            (Some(&open), false, 1e-3),
        ]));
        // Constant channels do not count; none moving is no cycle.
        assert!(!looks_cyclic([
            (Some(&closed), true, 1e-3),
            (None, false, 1e-3)
        ]));
    }
}
