//! Tests of the reduction as a whole (`reduce_track`), on tracks built here; the played
//! curve against an independent evaluation is in `tests/reduce.rs`.

use super::*;
use crate::track::{Interpolation, TargetPath};

/// A rotation about z through `angles` (degrees) at one key a second, sampled on the
/// 30 fps grid of its clip as the bake stores it.
fn spinning(angles: &[f64]) -> (Track, Vec<f32>, Vec<f32>) {
    let times: Vec<f64> = (0..angles.len()).map(|k| k as f64).collect();
    let values: Vec<f64> = angles
        .iter()
        .flat_map(|a| {
            let h = a.to_radians() / 2.0;
            [0.0, 0.0, h.sin(), h.cos()]
        })
        .collect();
    let track = Track::keyed(
        TargetPath::Rotation,
        Interpolation::Linear,
        4,
        times,
        values,
    );
    let end = (angles.len() - 1) as f64;
    let g = grid(0.0, end, 30.0).expect("a grid");
    let mut dense = vec![0f32; g.eval.len() * 4];
    sample_grid_into(&track, &SplineOptions::default(), &g.eval, &mut dense).expect("samples");
    (track, g.times, dense)
}

#[test]
fn a_rotation_bound_past_180_degrees_admits_every_rotation() {
    // Turns of about 25° between keys: the whole curve lies within 180° of one value, so
    // a bound of 180° or more folds the track to a constant; a bound wider than 720° once
    // made the chord bound negative, so that no span passed and the search walked every
    // pair of samples.
    let (track, times, dense) = spinning(&[0.0, 30.0, 5.0, 25.0, 10.0]);
    let reduced = |deg: f64| {
        let mut tol = default_tolerance();
        tol.rotation = deg;
        let opts = SplineOptions::default();
        reduce_track(&track, &opts, &tol, &times, &dense, false).expect("reduced")
    };
    for deg in [180.0, 400.0, 1000.0, 1e9] {
        let r = reduced(deg);
        assert!(r.constant, "{deg}°: {} samples kept", r.times.len());
        assert_eq!(r.unmet, 0, "{deg}°");
    }
    // 1° keeps more than the keys and meets the bound on this 30 fps grid.
    let r = reduced(1.0);
    assert!(!r.constant && r.times.len() > 4, "{}", r.times.len());
    assert_eq!(r.unmet, 0);
}

#[test]
fn a_value_wider_than_the_stack_reduces_within_the_bound() {
    // Six morph weights (wider than `STACK_WIDTH`, so the search's working values go to the
    // heap), each a smooth wave of its own over 4 s at 4 keys a second: the kept samples
    // are fewer than the baked ones, and the played line stays within the bound of the
    // curve at 16 times per grid interval (the curve as the bake samples it, f32; room for
    // that rounding).
    let w = 6;
    let times: Vec<f64> = (0..=16).map(|k| k as f64 / 4.0).collect();
    let values: Vec<f64> = times
        .iter()
        .flat_map(|&t| (0..w).map(move |c| 0.5 + 0.4 * (t * (0.7 + 0.3 * c as f64)).sin()))
        .collect();
    let track = Track::keyed(TargetPath::Weights, Interpolation::Linear, w, times, values);
    let opts = SplineOptions::default();
    let g = grid(0.0, 4.0, 30.0).expect("a grid");
    let mut dense = vec![0f32; g.eval.len() * w];
    sample_grid_into(&track, &opts, &g.eval, &mut dense).expect("samples");
    let tol = default_tolerance();
    let r = reduce_track(&track, &opts, &tol, &g.times, &dense, false).expect("reduced");
    assert!(!r.constant && r.unmet == 0);
    assert!(
        r.times.len() < g.times.len() / 2,
        "{} of {}",
        r.times.len(),
        g.times.len()
    );
    for (span, ends) in r
        .times
        .windows(2)
        .zip(r.values.chunks_exact(w).collect::<Vec<_>>().windows(2))
    {
        let (ta, tb) = (f64::from(span[0]), f64::from(span[1]));
        let steps = (((tb - ta) * 30.0).round() as usize).max(1) * 16;
        let at: Vec<f64> = (0..=steps)
            .map(|k| ta + (tb - ta) * k as f64 / steps as f64)
            .collect();
        let mut curve = vec![0f32; at.len() * w];
        sample_grid_into(&track, &opts, &at, &mut curve).expect("curve");
        for (k, want) in curve.chunks_exact(w).enumerate() {
            let u = k as f64 / steps as f64;
            let err = (0..w)
                .map(|c| {
                    let (a, b) = (f64::from(ends[0][c]), f64::from(ends[1][c]));
                    (a + (b - a) * u - f64::from(want[c])).powi(2)
                })
                .sum::<f64>()
                .sqrt();
            assert!(err <= tol.weights + 1e-6, "at {}: {err}", at[k]);
        }
    }
}
