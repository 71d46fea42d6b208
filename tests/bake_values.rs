//! The baked numbers: read back from the written file by the independent `gltf` crate
//! reader, they equal the project's own curve evaluation at the grid times (SPLINES.md),
//! pass through the keys that fall on the grid, are unit quaternions for rotations, and
//! leave STEP samplers untouched. With `--fps source`, every key of an animation baked at
//! its keys' own rate is a sample, and the sample there is the key.

mod common;

use common::gltf_io;
use gltf_resample::grid::{grid, snap_to_keys, RateOrigin};
use gltf_resample::options::{BakeOptions, Ends, Fps, Overshoot, RotationMode, SplineOptions};
use gltf_resample::spline::curve;
use gltf_resample::track::pointer::{lookup, Lookup};
use gltf_resample::{read_animations, read_asset, TargetPath};

fn json_index(v: &serde_json::Value, key: &str) -> usize {
    v.get(key).and_then(|x| x.as_u64()).unwrap() as usize
}

/// Bake every input under `opts` (given as CLI args too) and check every sampler; the number
/// of keys checked to be samples of an animation at its keys' own rate.
fn check_all(args: &[&str], opts: &BakeOptions) -> usize {
    let mut source_keys = 0usize;
    let source_keys = &mut source_keys;
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for input in common::bake_inputs() {
        let out = dir.path().join(format!(
            "{}.glb",
            input.file_stem().unwrap().to_string_lossy()
        ));
        common::bake_ok(&input, &out, args);
        let asset = read_asset(&input).unwrap();
        let (set, _) = read_animations(&asset).unwrap();
        let doc = gltf_io::load(&out);
        for anim in &set.animations {
            let t0 = anim
                .tracks
                .iter()
                .map(|t| t.times[0])
                .fold(f64::INFINITY, f64::min);
            let t1 = anim
                .tracks
                .iter()
                .map(|t| *t.times.last().unwrap())
                .fold(f64::NEG_INFINITY, f64::max);
            let (rate, _, keys) = gltf_resample::inspect::animation_fps(anim, opts.fps);
            let mut g = grid(t0, t1, rate.fps).unwrap();
            snap_to_keys(&mut g, t0, &keys);
            let every_key_a_sample = rate.origin == RateOrigin::Source;
            let samplers = &doc.json["animations"][anim.index]["samplers"];
            for track in &anim.tracks {
                let s = &samplers[track.sampler];
                let what = format!("{} {}", input.display(), track.place());
                let times = doc.floats(json_index(s, "input"));
                let baked = gltf_resample::track::is_baked(track);
                let output = &doc.json["accessors"][json_index(s, "output")];
                if !baked && output["componentType"] != 5126 {
                    // A kept int or bool pointer (integer accessor): its keys' times.
                    let want_t: Vec<f32> = track.times.iter().map(|t| *t as f32).collect();
                    assert_eq!(times, want_t, "{what}: kept sampler's times changed");
                    continue;
                }
                let values = doc.floats(json_index(s, "output"));
                if !baked {
                    // Carried through: same interpolation, same times and values.
                    assert_eq!(
                        s["interpolation"].as_str().unwrap_or("LINEAR"),
                        track.interpolation.as_gltf(),
                        "{what}"
                    );
                    let want_t: Vec<f32> = track.times.iter().map(|t| *t as f32).collect();
                    assert_eq!(times, want_t, "{what}: kept sampler's times changed");
                    let want_v: Vec<f32> = track.values.iter().map(|v| *v as f32).collect();
                    if track.path == TargetPath::Rotation
                        || matches!(track.path, TargetPath::Pointer(_))
                    {
                        // Normalized-integer rotations decode to the same floats only when stored as float.
                        assert_eq!(values.len(), want_v.len(), "{what}");
                    } else {
                        assert_eq!(values, want_v, "{what}: kept sampler's values changed");
                    }
                    continue;
                }
                checked += 1;
                assert_eq!(s["interpolation"], "LINEAR", "{what}");
                // The grid, exactly, as f32.
                assert_eq!(times, g.times, "{what}: times are not the animation's grid");
                let (c, _) = curve(track, &opts.spline).unwrap();
                let w = track.width;
                assert_eq!(values.len(), g.eval.len() * w, "{what}: output count");
                let mut want = vec![0.0; w];
                // A pointer property with a range is held within it.
                let range = match &track.path {
                    TargetPath::Pointer(p) => match lookup(p) {
                        Lookup::Known(prop) => prop.range,
                        _ => None,
                    },
                    _ => None,
                };
                for (k, t) in g.eval.iter().enumerate() {
                    c.sample_clamped(*t, &mut want);
                    if let Some(r) = range {
                        want.iter_mut()
                            .for_each(|v| *v = f64::from(r.clamp(*v as f32)));
                    }
                    for comp in 0..w {
                        let got = values[k * w + comp] as f64;
                        let tol = 1e-6 * want[comp].abs().max(1.0);
                        assert!(
                            (got - want[comp]).abs() <= tol,
                            "{what}: sample {k} (t = {t}) component {comp}: {got} vs curve {}",
                            want[comp]
                        );
                    }
                    if track.is_rotation() {
                        let q = &values[k * 4..k * 4 + 4];
                        let n = q.iter().map(|x| (*x as f64).powi(2)).sum::<f64>().sqrt();
                        assert!(
                            (n - 1.0).abs() < 1e-6,
                            "{what}: sample {k} is not unit length ({n})"
                        );
                    }
                }
                // Keys that fall on the grid are passed through (the curve interpolates keys);
                // at the keys' own rate (--fps source), every key does, at its exact time.
                for i in 0..track.len() {
                    let tk = track.times[i];
                    let at = g.eval.iter().position(|t| *t == tk);
                    if every_key_a_sample {
                        assert!(at.is_some(), "{what}: key {i} at t = {tk} is not a sample");
                        *source_keys += 1;
                    }
                    if let Some(k) = at {
                        let mut key: Vec<f64> = track.key(i).to_vec();
                        if track.is_rotation() {
                            let n = key.iter().map(|x| x * x).sum::<f64>().sqrt();
                            key.iter_mut().for_each(|x| *x /= n);
                            // Up to sign: q and -q are one rotation.
                            let dot: f64 = (0..4).map(|c| key[c] * values[k * 4 + c] as f64).sum();
                            assert!(
                                dot.abs() > 1.0 - 1e-6,
                                "{what}: key {i} at t = {tk} not passed through"
                            );
                            continue;
                        }
                        for comp in 0..w {
                            let got = values[k * w + comp] as f64;
                            assert!(
                                (got - key[comp]).abs() <= 1e-6 * key[comp].abs().max(1.0),
                                "{what}: key {i} at t = {tk}: {got} vs {}",
                                key[comp]
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 5, "only {checked} baked samplers checked");
    *source_keys
}

#[test]
fn baked_values_follow_the_default_curve() {
    assert_eq!(check_all(&[], &BakeOptions::default()), 0);
}

/// `--fps source`: each animation's grid at its keys' own rate (30 where they lie on no
/// regular grid), every key of the former a sample whose values are the key's (within 1e-6
/// relative, f32 rounding of the curve at a knot; rotations up to sign).
#[test]
fn at_the_source_rate_every_key_is_a_sample() {
    let opts = BakeOptions::default().with_fps_mode(Fps::Source);
    let keys = check_all(&["--fps", "source"], &opts);
    // The fixtures alone have hundreds of keys on a regular grid; the corpus thousands.
    assert!(keys > 100, "only {keys} keys at a source rate");
}

#[test]
fn baked_values_follow_the_curve_under_other_options() {
    let spline = SplineOptions::default()
        .with_ends(Ends::Natural)
        .with_overshoot(Overshoot::Allow)
        .with_rotation(RotationMode::Componentwise);
    let _ = check_all(
        &[
            "--fps",
            "24",
            "--ends",
            "natural",
            "--overshoot",
            "allow",
            "--rotation",
            "componentwise",
        ],
        &BakeOptions::default().with_spline(spline).with_fps(24.0),
    );
}

/// The walk fixture stores sign flips between keys: the baked rotation must not flip
/// (neighbouring samples in one hemisphere, no 360° detour).
#[test]
fn stored_sign_flips_do_not_reach_the_bake() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.glb");
    common::bake_ok(&common::fixtures_dir().join("walk.gltf"), &out, &[]);
    let doc = gltf_io::load(&out);
    let mut rotations = 0;
    for (si, s) in doc.json["animations"][0]["samplers"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let acc = &doc.json["accessors"][json_index(s, "output")];
        if acc["type"] != "VEC4" {
            continue;
        }
        rotations += 1;
        let v = doc.floats(json_index(s, "output"));
        for (k, p) in v.chunks(4).collect::<Vec<_>>().windows(2).enumerate() {
            let dot: f32 = (0..4).map(|c| p[0][c] * p[1][c]).sum();
            assert!(
                dot > 0.9,
                "sampler {si}: samples {k} and {} are {dot} apart (a flip or a jump)",
                k + 1
            );
        }
    }
    assert_eq!(rotations, 3);
}
