//! Tests of the whole module: every case of `shared/vectors.json`, and the curve-level
//! properties of SPLINES.md (grid sampling equals single sampling, dispatch by interpolation).

use super::*;
use crate::options::{Overshoot, RotationMode};
use crate::track::TargetPath;
use serde_json::Value;

fn track(
    path: TargetPath,
    interp: Interpolation,
    times: Vec<f64>,
    width: usize,
    values: Vec<f64>,
) -> Track {
    Track {
        animation: 2,
        channel: 0,
        sampler: 5,
        node: Some(0),
        path,
        interpolation: interp,
        times,
        width,
        values,
    }
}

fn nums(v: &Value) -> Vec<f64> {
    let mut out = Vec::new();
    fn walk(v: &Value, out: &mut Vec<f64>) {
        match v {
            Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            Value::Number(n) => out.push(n.as_f64().unwrap()),
            _ => panic!("not a number: {v}"),
        }
    }
    walk(v, &mut out);
    out
}

fn opts_of(case: &Value) -> SplineOptions {
    let ends = match case["ends"].as_str() {
        Some("natural") => Ends::Natural,
        Some("zero") => Ends::Zero,
        Some("loop") => Ends::Loop,
        _ => Ends::Reflect,
    };
    let overshoot = match case["overshoot"].as_str() {
        Some("allow") => Overshoot::Allow,
        _ => Overshoot::Clamp,
    };
    let rotation = match case["rotation"].as_str() {
        Some("componentwise") => RotationMode::Componentwise,
        _ => RotationMode::Log,
    };
    SplineOptions {
        ends,
        overshoot,
        rotation,
        linear: LinearMode::Smooth,
    }
}

/// Sample `c` at `at` one by one, and through `sample_grid` in ascending order; the two must
/// agree exactly as f32.
fn sample_both(c: &dyn Curve, at: &[f64]) -> Vec<Vec<f64>> {
    let w = c.width();
    let singles: Vec<Vec<f64>> = at
        .iter()
        .map(|&t| {
            let mut o = vec![0.0; w];
            c.sample_clamped(t, &mut o);
            o
        })
        .collect();
    let mut order: Vec<usize> = (0..at.len()).collect();
    order.sort_by(|&a, &b| at[a].total_cmp(&at[b]));
    let sorted: Vec<f64> = order.iter().map(|&i| at[i]).collect();
    let mut grid = vec![0f32; sorted.len() * w];
    c.sample_grid(&sorted, &mut grid);
    for (j, &i) in order.iter().enumerate() {
        for k in 0..w {
            assert_eq!(
                grid[j * w + k],
                singles[i][k] as f32,
                "grid vs single at {}",
                at[i]
            );
        }
    }
    singles
}

#[test]
fn vectors_json_every_case() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/vectors.json");
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            assert!(
                std::env::var("CI").map(|v| v != "true").unwrap_or(true),
                "CI=true but {path} is missing: {e}"
            );
            println!("skipped: {path} not readable ({e})");
            return;
        }
    };
    let doc: Value = serde_json::from_str(&text).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    let mut checked = 0;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        match case["kind"].as_str().unwrap() {
            "vector" | "rotation" | "cubicspline" => {
                let kind = case["kind"].as_str().unwrap();
                let times = nums(&case["times"]);
                let values = nums(&case["values"]);
                let n = times.len();
                let per = if kind == "cubicspline" { 3 } else { 1 };
                let width = values.len() / (n * per);
                let (path, interp) = match kind {
                    "rotation" => (TargetPath::Rotation, Interpolation::Linear),
                    "cubicspline" => (TargetPath::Weights, Interpolation::CubicSpline),
                    _ => (
                        TargetPath::Pointer("/extensions/x/value".into()),
                        Interpolation::Linear,
                    ),
                };
                let tr = track(path, interp, times, width, values);
                let (c, warnings) = curve(&tr, &opts_of(case)).unwrap();
                assert_eq!(c.width(), width);
                let at = nums(&case["at"]);
                let expect = case["expect"].as_array().unwrap();
                assert_eq!(expect.len(), at.len(), "{name}");
                let got = sample_both(c.as_ref(), &at);
                for ((g, e), &t) in got.iter().zip(expect).zip(&at) {
                    let e = nums(e);
                    if kind == "rotation" {
                        let ang = quat::angle_between(
                            &[g[0], g[1], g[2], g[3]],
                            &[e[0], e[1], e[2], e[3]],
                        );
                        assert!(ang < 1e-6, "{name} at {t}: {g:?} vs {e:?} ({ang} rad)");
                    } else {
                        for (a, b) in g.iter().zip(&e) {
                            assert!((a - b).abs() < 1e-6, "{name} at {t}: {g:?} vs {e:?}");
                        }
                    }
                }
                if name == "uniform_loop_allow" {
                    assert_eq!(warnings.len(), 1, "{name}: the open track warns");
                    assert_eq!(warnings[0].place, "animations[2].samplers[5]");
                } else {
                    assert!(warnings.is_empty(), "{name}: {warnings:?}");
                }
            }
            "grid" => {
                let g = crate::grid::grid(
                    case["t0"].as_f64().unwrap(),
                    case["t1"].as_f64().unwrap(),
                    case["fps"].as_f64().unwrap(),
                )
                .unwrap();
                assert_eq!(
                    g.times.len(),
                    case["count"].as_u64().unwrap() as usize,
                    "{name}"
                );
                let first: Vec<f32> = nums(&case["first"]).iter().map(|&x| x as f32).collect();
                let last: Vec<f32> = nums(&case["last"]).iter().map(|&x| x as f32).collect();
                assert_eq!(&g.times[..first.len()], &first[..], "{name}");
                assert_eq!(&g.times[g.times.len() - last.len()..], &last[..], "{name}");
                assert!(g.warnings.is_empty(), "{name}");
            }
            other => panic!("{name}: unknown kind {other}"),
        }
        checked += 1;
    }
    assert_eq!(checked, cases.len());
    println!("vectors.json: {checked} cases checked");
}

#[test]
fn dispatch_by_interpolation_and_mode() {
    let times = vec![0.0, 1.0, 2.0, 3.0];
    let vals = vec![0.0, 1.0, 3.0, 2.0];
    let opts = SplineOptions::default();
    let keep = SplineOptions {
        linear: LinearMode::Keep,
        ..opts
    };
    let mut o = [0.0];
    let t = track(
        TargetPath::Weights,
        Interpolation::Linear,
        times.clone(),
        1,
        vals.clone(),
    );
    curve(&t, &keep).unwrap().0.sample_clamped(1.5, &mut o);
    assert_eq!(o[0], 2.0);
    let t = track(
        TargetPath::Weights,
        Interpolation::Step,
        times.clone(),
        1,
        vals.clone(),
    );
    curve(&t, &opts).unwrap().0.sample_clamped(1.5, &mut o);
    assert_eq!(o[0], 1.0);
    let t = track(
        TargetPath::Weights,
        Interpolation::Linear,
        times.clone(),
        1,
        vals,
    );
    let (c, _) = curve(&t, &opts).unwrap();
    assert_eq!(c.domain(), (0.0, 3.0));
    c.sample_clamped(1.5, &mut o);
    assert!(o[0] > 2.0 && o[0] <= 3.0);

    // Rotations: keep is slerp, componentwise is normalized.
    let mut q = Vec::new();
    for v in [
        [0.0, 0.0, 0.0],
        [0.0, 0.4, 0.0],
        [0.3, 0.4, 0.0],
        [0.3, 0.4, 0.2],
    ] {
        q.extend(quat::exp(&v));
    }
    let t = track(TargetPath::Rotation, Interpolation::Linear, times, 4, q);
    for mode in [RotationMode::Log, RotationMode::Componentwise] {
        for linear in [LinearMode::Smooth, LinearMode::Keep] {
            let o = SplineOptions {
                rotation: mode,
                linear,
                ..opts
            };
            let (c, _) = curve(&t, &o).unwrap();
            let at: Vec<f64> = (0..=40).map(|k| k as f64 * 0.08 - 0.1).collect();
            for s in sample_both(c.as_ref(), &at) {
                let n: f64 = s.iter().map(|x| x * x).sum();
                assert!((n - 1.0).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn errors_name_the_sampler() {
    let t = track(
        TargetPath::Rotation,
        Interpolation::Linear,
        vec![0.0, 1.0],
        4,
        vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
    );
    let e = curve(&t, &SplineOptions::default()).err().unwrap();
    assert_eq!(e.place, "animations[2].samplers[5].output");
    assert!(e.message.contains("key 1"));
    let empty = track(
        TargetPath::Translation,
        Interpolation::Linear,
        vec![],
        3,
        vec![],
    );
    for interp in [
        Interpolation::Linear,
        Interpolation::Step,
        Interpolation::CubicSpline,
    ] {
        let e = curve(
            &Track {
                interpolation: interp,
                ..empty.clone()
            },
            &SplineOptions::default(),
        )
        .err()
        .unwrap();
        assert_eq!(e.place, "animations[2].samplers[5].input");
    }
}

#[test]
fn inspect_accessors() {
    let times = vec![0.0, 0.5, 1.5, 2.0];
    let tr = track(
        TargetPath::Translation,
        Interpolation::Linear,
        times.clone(),
        3,
        (0..12).map(|x| (x as f64 * 0.7).sin()).collect(),
    );
    let (vs, _) = vector_spline(&tr, &SplineOptions::default()).unwrap();
    assert_eq!(vs.tangents().len(), 12);
    assert_eq!(vs.segment_coefficients(2).map(|c| c.len()), Some(3));
    assert!(vs.segment_coefficients(3).is_none());
    assert!(rotation_spline(&tr, &SplineOptions::default()).is_err());
    let mut q = Vec::new();
    for v in [
        [0.0, 0.0, 0.0],
        [0.0, 0.4, 0.0],
        [0.3, 0.4, 0.0],
        [0.3, 0.4, 0.2],
    ] {
        q.extend(quat::exp(&v));
    }
    let rt = track(TargetPath::Rotation, Interpolation::Linear, times, 4, q);
    let (rs, _) = rotation_spline(&rt, &SplineOptions::default()).unwrap();
    assert_eq!(rs.key_rates().len(), 12);
    assert_eq!(rs.segment_rates().len(), 9);
    let c = rs.control_points(0).unwrap();
    assert_eq!(c[0], [0.0, 0.0, 0.0, 1.0]);
    assert!(vector_spline(&rt, &SplineOptions::default()).is_err());
}

/// Throughput check (run with `cargo test --release -- --ignored --nocapture throughput`);
/// best of several runs, as the machine is shared.
#[test]
#[ignore]
fn throughput() {
    use std::time::Instant;
    // The fastest of many short runs (20 000 samples each), so time slices lost to other
    // processes on a shared machine do not count; scaled to the whole grid.
    fn best(c: &dyn Curve, times: &[f64], out: &mut [f32]) -> f64 {
        let w = c.width();
        let chunk = 20_000.min(times.len());
        let mut total = 0.0;
        for (tc, oc) in times.chunks(chunk).zip(out.chunks_mut(chunk * w)) {
            let fastest = (0..15)
                .map(|_| {
                    let start = Instant::now();
                    c.sample_grid(tc, oc);
                    start.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min);
            total += fastest;
        }
        total
    }
    let n = 2000;
    let times: Vec<f64> = (0..n)
        .map(|i| i as f64 * 0.1 + (i as f64 * 0.37).sin() * 0.02)
        .collect();
    let vals: Vec<f64> = (0..n * 3).map(|i| (i as f64 * 0.7).sin()).collect();
    let grid = crate::grid::grid(times[0], times[n - 1], 1000.0).unwrap();
    let t = track(
        TargetPath::Translation,
        Interpolation::Linear,
        times.clone(),
        3,
        vals,
    );
    let (c, _) = curve(&t, &SplineOptions::default()).unwrap();
    let mut out = vec![0f32; grid.eval.len() * 3];
    let secs = best(c.as_ref(), &grid.eval, &mut out);
    println!(
        "vector: {:.1} M component-samples/s",
        out.len() as f64 / secs / 1e6
    );
    let mut q = Vec::new();
    for i in 0..n {
        let x = i as f64 * 0.05;
        q.extend(quat::exp(&[x.sin() * 0.8, (x * 1.3).cos() * 0.5, x * 0.2]));
    }
    for mode in [RotationMode::Log, RotationMode::Componentwise] {
        let t = track(
            TargetPath::Rotation,
            Interpolation::Linear,
            times.clone(),
            4,
            q.clone(),
        );
        let o = SplineOptions {
            rotation: mode,
            ..SplineOptions::default()
        };
        let (c, _) = curve(&t, &o).unwrap();
        let mut out = vec![0f32; grid.eval.len() * 4];
        let secs = best(c.as_ref(), &grid.eval, &mut out);
        println!(
            "rotation {mode:?}: {:.1} M samples/s",
            grid.eval.len() as f64 / secs / 1e6
        );
    }
}

/// Random tracks under every option: no panic, finite samples, unit rotations, grid equal to
/// single samples, keys passed through, and short or mismatched output buffers tolerated.
#[test]
fn random_tracks_under_every_option() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let all_ends = [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop];
    for trial in 0..120 {
        let n = 1 + (rnd() * 7.0) as usize;
        let mut times = Vec::with_capacity(n);
        let mut t = rnd();
        for _ in 0..n {
            times.push(t);
            // Mixed scales of key spacing, down to 1e-6 s.
            t += 10f64.powf(-6.0 * rnd()) + 1e-9;
        }
        let rotation = trial % 2 == 0;
        let width = if rotation { 4 } else { 1 + trial % 5 };
        let interp = match trial % 6 {
            0 | 1 => Interpolation::CubicSpline,
            2 => Interpolation::Step,
            _ => Interpolation::Linear,
        };
        let per = if interp == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let mut values: Vec<f64> = (0..n * width * per).map(|_| rnd() * 4.0 - 2.0).collect();
        if trial % 7 == 3 && n >= 3 {
            // Make it cyclic (and for rotations, flipped in sign at the seam).
            let k = if per == 3 { width } else { 0 };
            let first: Vec<f64> = values[k..k + width].to_vec();
            let last = (n - 1) * width * per + k;
            let sign = if rotation { -1.0 } else { 1.0 };
            for c in 0..width {
                values[last + c] = sign * first[c];
            }
        }
        let path = if rotation {
            TargetPath::Rotation
        } else {
            TargetPath::Weights
        };
        let tr = track(path, interp, times.clone(), width, values);
        for ends in all_ends {
            for overshoot in [Overshoot::Allow, Overshoot::Clamp] {
                for rot in [RotationMode::Log, RotationMode::Componentwise] {
                    for linear in [LinearMode::Smooth, LinearMode::Keep] {
                        let opts = SplineOptions {
                            ends,
                            overshoot,
                            rotation: rot,
                            linear,
                        };
                        let (c, warned) = curve(&tr, &opts).unwrap();
                        let (t0, t1) = c.domain();
                        let at: Vec<f64> = (0..=50)
                            .map(|k| t0 - 0.1 + (t1 - t0 + 0.2) * k as f64 / 50.0)
                            .chain(times.iter().copied())
                            .collect();
                        // The bake's `sample_grid` (one pass where it can) gives the bits
                        // and the warnings of the built curve.
                        let w = c.width();
                        let mut built = vec![0f32; at.len() * w];
                        c.sample_grid(&at, &mut built);
                        let (baked, bw, bwarned) = sample_grid(&tr, &opts, &at).unwrap();
                        assert_eq!(bw, w);
                        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                        assert_eq!(bits(&baked), bits(&built), "{trial} {opts:?}");
                        assert_eq!(bwarned, warned);
                        for s in sample_both(c.as_ref(), &at) {
                            assert!(s.iter().all(|x| x.is_finite()), "{trial} {opts:?}: {s:?}");
                            if rotation && interp != Interpolation::Step {
                                let len: f64 = s.iter().map(|x| x * x).sum();
                                assert!((len - 1.0).abs() < 1e-9, "{trial} {opts:?}: {s:?}");
                            }
                        }
                        // Buffers of the wrong size: no panic.
                        c.sample_grid(&at, &mut [0.0; 3]);
                        c.sample_clamped(0.5, &mut []);
                        // Descending times still answer correctly.
                        let rev: Vec<f64> = at.iter().rev().copied().collect();
                        let mut out = vec![0f32; rev.len() * w];
                        c.sample_grid(&rev, &mut out);
                        let mut one = vec![0.0; w];
                        c.sample_clamped(rev[3], &mut one);
                        let got: Vec<f32> = one.iter().map(|&x| x as f32).collect();
                        assert_eq!(&out[3 * w..4 * w], &got[..]);
                    }
                }
            }
        }
    }
}

#[test]
fn smoothed_keys_are_passed_through() {
    let times = vec![0.0, 0.13, 0.5, 0.51, 1.4];
    let vals: Vec<f64> = (0..10).map(|i| (i as f64 * 1.3).cos()).collect();
    let mut q = Vec::new();
    for i in 0..5 {
        let x = i as f64;
        q.extend(quat::exp(&[x.sin(), (2.0 * x).cos() * 0.7, 0.3 * x]));
    }
    for ends in [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop] {
        for overshoot in [Overshoot::Allow, Overshoot::Clamp] {
            for rotation in [RotationMode::Log, RotationMode::Componentwise] {
                let opts = SplineOptions {
                    ends,
                    overshoot,
                    rotation,
                    linear: LinearMode::Smooth,
                };
                let v = track(
                    TargetPath::Weights,
                    Interpolation::Linear,
                    times.clone(),
                    2,
                    vals.clone(),
                );
                let r = track(
                    TargetPath::Rotation,
                    Interpolation::Linear,
                    times.clone(),
                    4,
                    q.clone(),
                );
                let (cv, _) = curve(&v, &opts).unwrap();
                let (cr, _) = curve(&r, &opts).unwrap();
                let aligned = rotation::aligned_keys(&q).unwrap();
                for (i, &t) in times.iter().enumerate() {
                    let mut o = [0.0; 2];
                    cv.sample_clamped(t, &mut o);
                    assert!(
                        (o[0] - vals[2 * i]).abs() <= 1e-12
                            && (o[1] - vals[2 * i + 1]).abs() <= 1e-12
                    );
                    let mut o = [0.0; 4];
                    cr.sample_clamped(t, &mut o);
                    for c in 0..4 {
                        assert!(
                            (o[c] - aligned[4 * i + c]).abs() <= 1e-12,
                            "{opts:?} key {i}"
                        );
                    }
                }
            }
        }
    }
}
