//! The source as an engine plays it ([`SourceMetrics`]): velocity kinks at LINEAR keys
//! (slope jumps for vectors, angular-velocity jumps and turns for rotations), CUBICSPLINE
//! tangent breaks, hemisphere flips, non-unit and close keys, constancy.

use super::{angular_velocity, norm, norm_of, quat_at, SourceMetrics, CLOSE_KEYS, UNIT_TOLERANCE};
use crate::spline::cubic::{cubic_part, Part};
use crate::spline::quat;
use crate::spline::tangents::slope;
use crate::track::{Interpolation, Track};

/// The angle between two 3-vectors (radians), `atan2(|a × b|, a · b)`: well-conditioned.
fn angle3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let cx = a[1] * b[2] - a[2] * b[1];
    let cy = a[2] * b[0] - a[0] * b[2];
    let cz = a[0] * b[1] - a[1] * b[0];
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    (cx * cx + cy * cy + cz * cz).sqrt().atan2(d)
}

/// The source metrics of `track` (`rotation`: read as unit quaternions).
pub(super) fn source_metrics(track: &Track, rotation: bool) -> SourceMetrics {
    let n = track.len();
    let w = track.width;
    let mut m = SourceMetrics {
        close_keys: track
            .times
            .windows(2)
            .filter(|p| p[1] - p[0] < CLOSE_KEYS)
            .count(),
        constant: (1..n).all(|i| {
            let (k, k0) = (track.key(i), track.key(0));
            k.iter()
                .zip(k0)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * b.abs().max(1.0))
        }),
        ..SourceMetrics::default()
    };
    // Keys as the engine reads them (rotations normalized and aligned).
    let keys: Vec<f64> = (0..n).flat_map(|i| track.key(i).iter().copied()).collect();
    if rotation {
        for i in 0..n {
            let q = quat_at(&keys, i);
            if (quat::dot(&q, &q).sqrt() - 1.0).abs() > UNIT_TOLERANCE {
                m.non_unit_keys += 1;
            }
            if i > 0 && quat::dot(&quat_at(&keys, i - 1), &q) < 0.0 {
                m.sign_flips += 1;
            }
        }
    }
    match track.interpolation {
        Interpolation::Linear if n >= 3 => {
            if rotation {
                let Ok(aligned) = quat::align(&keys) else {
                    return m;
                };
                let rates: Vec<[f64; 3]> = (0..n - 1)
                    .map(|i| {
                        let dt = track.times.get(i + 1).copied().unwrap_or(1.0)
                            - track.times.get(i).copied().unwrap_or(0.0);
                        angular_velocity(&quat_at(&aligned, i), &quat_at(&aligned, i + 1), dt)
                    })
                    .collect();
                let (mut kink, mut turn, mut jump, mut at) = (0.0f64, 0.0f64, 0.0f64, 1);
                for (k, p) in rates.windows(2).enumerate() {
                    let d = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
                    let kd = norm(&d).to_degrees();
                    if kd > kink {
                        kink = kd;
                        at = k + 1;
                    }
                    let (a, b) = (norm(&p[0]), norm(&p[1]));
                    if a > 1e-12 && b > 1e-12 {
                        turn = turn.max(angle3(&p[0], &p[1]).to_degrees());
                    }
                    jump = jump.max((b - a).abs().to_degrees());
                }
                m.max_kink = Some(kink);
                m.max_kink_key = Some(at);
                m.max_turn_deg = Some(turn);
                m.max_speed_jump = Some(jump);
            } else {
                let (mut kink, mut at) = (0.0f64, 1);
                // Each segment's slope, and the one before: two buffers for the whole track.
                let (mut s, mut prev) = (vec![0.0; w], vec![0.0; w]);
                for i in 0..n - 1 {
                    let dt = track.times.get(i + 1).copied().unwrap_or(1.0)
                        - track.times.get(i).copied().unwrap_or(0.0);
                    let val = |k: usize| keys.get(k).copied().unwrap_or(0.0);
                    for (c, o) in s.iter_mut().enumerate() {
                        *o = slope(val(i * w + c), val((i + 1) * w + c), dt);
                    }
                    if i > 0 {
                        let k = norm_of(s.iter().zip(&prev).map(|(a, b)| a - b));
                        if k > kink {
                            kink = k;
                            at = i;
                        }
                    }
                    std::mem::swap(&mut s, &mut prev);
                }
                m.max_kink = Some(kink);
                m.max_kink_key = Some(at);
            }
        }
        Interpolation::Linear => {
            m.max_kink = Some(0.0);
        }
        Interpolation::CubicSpline => {
            for k in 0..n {
                let a = cubic_part(&track.values, w, k, Part::In);
                let b = cubic_part(&track.values, w, k, Part::Out);
                if let (Some(a), Some(b)) = (a, b) {
                    let gap = norm_of(a.iter().zip(b).map(|(x, y)| x - y));
                    let scale = norm(a).max(norm(b)).max(1e-12);
                    // Interior keys only: the end keys' outer tangents are never used.
                    if k > 0 && k + 1 < n && gap > 1e-6 * scale {
                        m.tangent_breaks += 1;
                        m.max_tangent_break = m.max_tangent_break.max(gap);
                    }
                }
            }
        }
        Interpolation::Step => {}
    }
    m
}
