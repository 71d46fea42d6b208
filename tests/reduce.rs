//! `bake --reduce`: what an engine plays from the kept samples (lerp, slerp for rotations,
//! evaluated here with glam in f64, from the output's own bytes) stays within the tolerance
//! of the smooth curve (the library's `curve`, the contract of SPLINES.md) at densely
//! sampled times between every pair of kept samples, for every kind of channel; constants
//! fold; STEP is untouched; outputs are validator-clean, the same for any `-j`, and
//! `--check` holds them.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use base64::Engine as _;
use glam::{DQuat, DVec4};
use gltf_resample::inspect::metrics::Kind;
use gltf_resample::{curve, read_animations, read_asset, Interpolation, SplineOptions, Track};
use serde_json::{json, Value};

/// A `.gltf` output's document and its one buffer (the `.bin` beside it).
struct Out {
    doc: Value,
    bin: Vec<u8>,
}

impl Out {
    fn read(path: &Path) -> Out {
        let doc: Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        let uri = doc["buffers"][0]["uri"].as_str().unwrap().to_string();
        let bin = std::fs::read(path.parent().unwrap().join(uri)).unwrap();
        Out { doc, bin }
    }

    /// The values of FLOAT or normalized SHORT accessor `i` (decoded as glTF says:
    /// `max(k / 32767, -1)`), and its components per element.
    fn floats(&self, i: u64) -> (Vec<f64>, usize) {
        let a = &self.doc["accessors"][i as usize];
        let short = a["componentType"] == 5122;
        assert!(
            a["componentType"] == 5126 || (short && a["normalized"] == true),
            "accessors[{i}] is neither FLOAT nor normalized SHORT"
        );
        let comps = match a["type"].as_str().unwrap() {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            t => panic!("accessors[{i}] type {t}"),
        };
        let v = &self.doc["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let start = v["byteOffset"].as_u64().unwrap_or(0) + a["byteOffset"].as_u64().unwrap_or(0);
        let n = a["count"].as_u64().unwrap() as usize * comps;
        let size = if short { 2 } else { 4 };
        let bytes = &self.bin[start as usize..start as usize + size * n];
        let vals = if short {
            bytes
                .chunks_exact(2)
                .map(|c| (f64::from(i16::from_le_bytes([c[0], c[1]])) / 32767.0).max(-1.0))
                .collect()
        } else {
            bytes
                .chunks_exact(4)
                .map(|c| f64::from(f32::from_le_bytes([c[0], c[1], c[2], c[3]])))
                .collect()
        };
        (vals, comps)
    }
}

/// `gltf-resample bake INPUT -o OUTPUT EXTRA...`: its stderr, success required.
fn bake(input: &Path, output: &Path, extra: &[&str]) -> String {
    let out = Command::new(common::bin())
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(output)
        .args(extra)
        .output()
        .expect("run gltf-resample");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "bake failed:\n{stderr}");
    stderr
}

/// The tolerance of a kind under the default `--reduce`, scaled by `k`.
fn tolerance(kind: Kind, k: f64) -> f64 {
    k * match kind {
        Kind::Rotation => 0.1,
        _ => 0.001,
    }
}

/// The played value at `u` in [0, 1] between kept values `a` and `b`: lerp, or for a
/// rotation the shortest-path slerp (glam, f64).
fn played(rotation: bool, a: &[f64], b: &[f64], u: f64) -> Vec<f64> {
    if rotation {
        let qa = DQuat::from_vec4(DVec4::from_slice(a)).normalize();
        let mut qb = DQuat::from_vec4(DVec4::from_slice(b)).normalize();
        if qa.dot(qb) < 0.0 {
            qb = -qb;
        }
        let q = qa.slerp(qb, u);
        vec![q.x, q.y, q.z, q.w]
    } else {
        a.iter().zip(b).map(|(x, y)| x + (y - x) * u).collect()
    }
}

/// The error of `got` against the curve's `want`, in the kind's units.
fn error(kind: Kind, got: &[f64], want: &[f64]) -> f64 {
    match kind {
        Kind::Rotation => {
            let a = DQuat::from_vec4(DVec4::from_slice(got)).normalize();
            let b = DQuat::from_vec4(DVec4::from_slice(want)).normalize();
            a.angle_between(b).to_degrees()
        }
        _ => {
            let d: f64 = got.iter().zip(want).map(|(x, y)| (x - y) * (x - y)).sum();
            let len: f64 = want.iter().map(|y| y * y).sum::<f64>().sqrt();
            if kind == Kind::Scale {
                d.sqrt() / len.max(1e-6)
            } else {
                d.sqrt()
            }
        }
    }
}

/// Every reduced sampler of `output` (baked from `input` with `opts`' curve at tolerance
/// scale `k`) played at `per_span` times between each pair of kept samples and at its own
/// samples: the worst error relative to its tolerance, per kind, and the number of samplers
/// checked. Holds every sampler within its tolerance.
fn assert_within(input: &Path, output: &Path, opts: &SplineOptions, k: f64) -> Vec<(Kind, f64)> {
    let asset = read_asset(input).unwrap();
    let (set, _) = read_animations(&asset).unwrap();
    let out = Out::read(output);
    let mut worst: Vec<(Kind, f64)> = Vec::new();
    for anim in &set.animations {
        for track in &anim.tracks {
            if track.interpolation == Interpolation::Step {
                continue;
            }
            let kind = Kind::of(track);
            let tol = tolerance(kind, k);
            let s = &out.doc["animations"][anim.index]["samplers"][track.sampler];
            assert_eq!(s["interpolation"], "LINEAR");
            let (times, _) = out.floats(s["input"].as_u64().unwrap());
            let (values, _) = out.floats(s["output"].as_u64().unwrap());
            let rotation = track.is_rotation();
            let w = if rotation { 4 } else { track.width };
            assert_eq!(values.len(), times.len() * w, "{}", track.place());
            let (c, _) = curve(track, opts).unwrap();
            let mut want = vec![0.0; w];
            let mut check = |t: f64, got: &[f64], worst_here: &mut f64| {
                c.sample_clamped(t, &mut want);
                let e = error(kind, got, &want);
                assert!(
                    e <= tol * (1.0 + 1e-6) + 1e-9,
                    "{}: {kind:?} error {e} at t = {t} over the tolerance {tol}",
                    track.place()
                );
                *worst_here = worst_here.max(e / tol);
            };
            let mut w_here = 0.0f64;
            // The clip: a one-key (constant) track holds its value over all of it.
            let clip = out.doc["animations"][anim.index]["samplers"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| out.floats(s["input"].as_u64().unwrap()).0)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                    (lo.min(t[0]), hi.max(*t.last().unwrap()))
                });
            if times.len() == 1 {
                for i in 0..=400 {
                    let t = clip.0 + (clip.1 - clip.0) * i as f64 / 400.0;
                    check(t, &values[..w], &mut w_here);
                }
            }
            for j in 0..times.len().saturating_sub(1) {
                let (ta, tb) = (times[j], times[j + 1]);
                let (a, b) = (
                    &values[j * w..(j + 1) * w],
                    &values[(j + 1) * w..(j + 2) * w],
                );
                let per_span = 64;
                for i in 0..=per_span {
                    let u = i as f64 / per_span as f64;
                    let t = ta + (tb - ta) * u;
                    check(t, &played(rotation, a, b, u), &mut w_here);
                }
            }
            match worst.iter_mut().find(|(k, _)| *k == kind) {
                Some((_, v)) => *v = v.max(w_here),
                None => worst.push((kind, w_here)),
            }
        }
    }
    worst
}

/// A glTF of nodes without meshes and one animation of LINEAR tracks `(node, path, times,
/// values)`, its buffer a data: URI.
fn asset(tracks: &[(usize, &str, Vec<f32>, Vec<f32>)], nodes: usize) -> String {
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut samplers, mut channels) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (i, (node, path, times, values)) in tracks.iter().enumerate() {
        let ty = match *path {
            "rotation" => "VEC4",
            _ => "VEC3",
        };
        for (data, ty, mm) in [(times, "SCALAR", true), (values, ty, false)] {
            let offset = bin.len();
            for v in data.iter() {
                bin.extend_from_slice(&v.to_le_bytes());
            }
            views.push(json!({"buffer": 0, "byteOffset": offset, "byteLength": data.len() * 4}));
            let comps = if ty == "VEC4" {
                4
            } else if ty == "VEC3" {
                3
            } else {
                1
            };
            let mut a = json!({"bufferView": views.len() - 1, "componentType": 5126,
                               "count": data.len() / comps, "type": ty});
            if mm {
                a["min"] = json!([data[0]]);
                a["max"] = json!([data[data.len() - 1]]);
            }
            accessors.push(a);
        }
        samplers.push(json!({"input": 2 * i, "output": 2 * i + 1, "interpolation": "LINEAR"}));
        channels.push(json!({"sampler": i, "target": {"node": node, "path": path}}));
    }
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&bin)
    );
    let nodes: Vec<Value> = (0..nodes)
        .map(|i| json!({"name": format!("n{i}")}))
        .collect();
    serde_json::to_string_pretty(&json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "buffers": [{"byteLength": bin.len(), "uri": uri}],
        "bufferViews": views,
        "accessors": accessors,
        "animations": [{"name": "a", "samplers": samplers, "channels": channels}]
    }))
    .unwrap()
}

/// A small deterministic noise in [-1, 1].
fn noise(i: usize) -> f32 {
    let x = (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
    (x as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
}

/// The synthetic asset: a fast spin of 170° per key segment, a wavy translation, a
/// near-constant translation and rotation with noise below the tolerance.
fn synthetic(dir: &Path) -> PathBuf {
    let times: Vec<f32> = (0..9).map(|i| i as f32 * 0.25).collect();
    let spin: Vec<f32> = times
        .iter()
        .enumerate()
        .flat_map(|(i, _)| {
            let half = (170.0f32.to_radians() * i as f32) / 2.0;
            let axis = glam::Vec3::new(0.3, 1.0, 0.2).normalize();
            let q = glam::Quat::from_axis_angle(axis, 2.0 * half);
            [q.x, q.y, q.z, q.w]
        })
        .collect();
    let wave: Vec<f32> = times
        .iter()
        .flat_map(|&t| [t.sin(), (2.0 * t).cos() * 0.5, 0.1 * t])
        .collect();
    let dense: Vec<f32> = (0..61).map(|i| i as f32 / 30.0).collect();
    let flat: Vec<f32> = (0..61)
        .flat_map(|i| {
            [
                1.0 + 0.0002 * noise(3 * i),
                2.0,
                3.0 + 0.0002 * noise(3 * i + 1),
            ]
        })
        .collect();
    let still: Vec<f32> = (0..61)
        .flat_map(|i| {
            let a = 0.02f32.to_radians() * noise(i);
            let q = glam::Quat::from_rotation_z(0.5 + a);
            [q.x, q.y, q.z, q.w]
        })
        .collect();
    let text = asset(
        &[
            (0, "rotation", times.clone(), spin),
            (1, "translation", times, wave),
            (2, "translation", dense.clone(), flat),
            (2, "rotation", dense, still),
        ],
        3,
    );
    let path = dir.join("synthetic.gltf");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn every_kind_plays_within_the_tolerance_between_kept_samples() {
    let dir = tempfile::tempdir().unwrap();
    let fx = common::fixtures_dir();
    let synth = synthetic(dir.path());
    // walk: translation, scale, rotation; morph: weights (and a STEP track); pointers:
    // pointer floats. 120 fps: every span of the grid itself within the default tolerance.
    let cases: Vec<(PathBuf, &str)> = vec![
        (fx.join("walk.gltf"), "walk"),
        (fx.join("morph.glb"), "morph"),
        (fx.join("pointers.gltf"), "pointers"),
        (synth, "synthetic"),
    ];
    let mut kinds: Vec<Kind> = Vec::new();
    for (input, name) in &cases {
        let ten = "--reduce=translation=0.01,rotation=1,scale=0.01,weights=0.01,other=0.01";
        for (k, spec, quantize) in [
            (1.0, "--reduce", false),
            (10.0, ten, false),
            (1.0, "--reduce", true),
        ] {
            let out = dir.path().join(format!("{name}-{k}-{quantize}.gltf"));
            let mut args = vec!["--fps", "120", spec];
            if quantize {
                args.extend(["--quantize", "rotation,weights"]);
            }
            let stderr = bake(input, &out, &args);
            if quantize {
                // Every case has a rotation or weights channel: some output is SHORT.
                let o = Out::read(&out);
                let shorts = o.doc["accessors"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|a| a["componentType"] == 5122 && a["normalized"] == true)
                    .count();
                assert!(shorts > 0, "{name}: no quantized output");
                if common::validator_available() {
                    common::assert_no_new_findings(
                        &common::validate_one(input),
                        &common::validate_one(&out),
                    );
                }
            }
            assert!(!stderr.contains("REDUCE_BOUND_UNMET"), "{name}: {stderr}");
            assert!(stderr.contains("kept by --reduce"), "{stderr}");
            let worst = assert_within(input, &out, &SplineOptions::default(), k);
            for (kind, w) in worst {
                assert!(w <= 1.0 + 1e-6, "{name} {kind:?} {w}");
                if !kinds.contains(&kind) {
                    kinds.push(kind);
                }
            }
        }
    }
    for kind in [
        Kind::Translation,
        Kind::Rotation,
        Kind::Scale,
        Kind::Weights,
        Kind::Other,
    ] {
        assert!(kinds.contains(&kind), "no {kind:?} channel was checked");
    }
}

#[test]
fn every_curve_option_holds_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::fixtures_dir().join("walk.gltf");
    let synth = synthetic(dir.path());
    let cubic = common::fixtures_dir().join("cubic.gltf");
    use gltf_resample::{Ends, LinearMode, Overshoot, RotationMode};
    let variants: Vec<(Vec<&str>, SplineOptions)> = vec![
        (
            vec!["--ends", "natural"],
            SplineOptions::default().with_ends(Ends::Natural),
        ),
        (
            vec!["--ends", "zero"],
            SplineOptions::default().with_ends(Ends::Zero),
        ),
        (
            vec!["--ends", "loop"],
            SplineOptions::default().with_ends(Ends::Loop),
        ),
        (
            vec!["--overshoot", "allow"],
            SplineOptions::default().with_overshoot(Overshoot::Allow),
        ),
        (
            vec!["--rotation", "componentwise"],
            SplineOptions::default().with_rotation(RotationMode::Componentwise),
        ),
        (
            vec!["--linear", "keep"],
            SplineOptions::default().with_linear(LinearMode::Keep),
        ),
    ];
    for src in [&input, &synth, &cubic] {
        for (i, (flags, opts)) in variants.iter().enumerate() {
            let out = dir.path().join(format!("v{i}.gltf"));
            let mut args = flags.clone();
            args.extend(["--fps", "120", "--reduce=rotation=0.5"]);
            bake(src, &out, &args);
            // rotation 0.5°, the other kinds at their defaults.
            let asset = read_asset(src).unwrap();
            let (set, _) = read_animations(&asset).unwrap();
            let o = Out::read(&out);
            for t in set.animations.iter().flat_map(|a| &a.tracks) {
                if t.interpolation == Interpolation::Step {
                    continue;
                }
                check_track(&o, t, opts, if t.is_rotation() { 0.5 } else { 0.001 });
            }
        }
    }
}

/// One track of output `o` against its curve under `opts`, within `tol`.
fn check_track(o: &Out, track: &Track, opts: &SplineOptions, tol: f64) {
    let s = &o.doc["animations"][track.animation]["samplers"][track.sampler];
    let (times, _) = o.floats(s["input"].as_u64().unwrap());
    let (values, _) = o.floats(s["output"].as_u64().unwrap());
    let rotation = track.is_rotation();
    let w = if rotation { 4 } else { track.width };
    let kind = Kind::of(track);
    let (c, _) = curve(track, opts).unwrap();
    let mut want = vec![0.0; w];
    for j in 0..times.len().saturating_sub(1) {
        for i in 0..=48 {
            let u = i as f64 / 48.0;
            let t = times[j] + (times[j + 1] - times[j]) * u;
            c.sample_clamped(t, &mut want);
            let got = played(
                rotation,
                &values[j * w..(j + 1) * w],
                &values[(j + 1) * w..(j + 2) * w],
                u,
            );
            let e = error(kind, &got, &want);
            assert!(
                e <= tol * (1.0 + 1e-6) + 1e-9,
                "{}: {e} > {tol} at {t}",
                track.place()
            );
        }
    }
}

#[test]
fn constants_fold_and_the_clip_keeps_its_ends() {
    let dir = tempfile::tempdir().unwrap();
    let synth = synthetic(dir.path());
    let out = dir.path().join("c.gltf");
    bake(&synth, &out, &["--reduce"]);
    let o = Out::read(&out);
    let samplers = o.doc["animations"][0]["samplers"]
        .as_array()
        .unwrap()
        .clone();
    let counts: Vec<usize> = samplers
        .iter()
        .map(|s| {
            o.doc["accessors"][s["input"].as_u64().unwrap() as usize]["count"]
                .as_u64()
                .unwrap() as usize
        })
        .collect();
    // The near-constant translation and rotation (noise below the tolerance) are one key
    // each; the spin and the wave span the clip from its first to its last time.
    assert_eq!(counts[2], 1, "{counts:?}");
    assert_eq!(counts[3], 1, "{counts:?}");
    assert!(counts[0] > 2 && counts[1] > 2, "{counts:?}");
    for s in &samplers[..2] {
        let (t, _) = o.floats(s["input"].as_u64().unwrap());
        assert_eq!(t[0], 0.0);
        assert_eq!(*t.last().unwrap(), 2.0);
    }
    // The two one-key tracks share one input accessor.
    assert_eq!(samplers[2]["input"], samplers[3]["input"]);

    // An animation of constants only keeps its length: two keys, at its ends.
    let only = asset(
        &[(
            0,
            "translation",
            vec![0.0, 1.0, 2.0],
            vec![1.0, 2.0, 3.0, 1.0, 2.0, 3.0, 1.0, 2.0, 3.0],
        )],
        1,
    );
    let p = dir.path().join("only.gltf");
    std::fs::write(&p, only).unwrap();
    let out = dir.path().join("only-out.gltf");
    bake(&p, &out, &["--reduce"]);
    let o = Out::read(&out);
    let s = &o.doc["animations"][0]["samplers"][0];
    assert_eq!(o.floats(s["input"].as_u64().unwrap()).0, vec![0.0, 2.0]);
    assert_eq!(
        o.floats(s["output"].as_u64().unwrap()).0,
        vec![1.0, 2.0, 3.0, 1.0, 2.0, 3.0]
    );
}

#[test]
fn step_is_untouched_and_outputs_are_clean_deterministic_and_checkable() {
    let dir = tempfile::tempdir().unwrap();
    let mixed = common::fixtures_dir().join("mixed.gltf");
    let plain = dir.path().join("plain.gltf");
    let red = dir.path().join("red.gltf");
    bake(&mixed, &plain, &[]);
    bake(&mixed, &red, &["--reduce"]);
    let (p, r) = (Out::read(&plain), Out::read(&red));
    let step = |o: &Out| -> Vec<(Vec<f64>, Vec<f64>)> {
        o.doc["animations"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|a| a["samplers"].as_array().unwrap().clone())
            .filter(|s| s["interpolation"] == "STEP")
            .map(|s| {
                (
                    o.floats(s["input"].as_u64().unwrap()).0,
                    o.floats(s["output"].as_u64().unwrap()).0,
                )
            })
            .collect()
    };
    assert!(!step(&p).is_empty());
    assert_eq!(step(&p), step(&r));

    // The same bytes for any -j; --check finds them up to date.
    let synth = synthetic(dir.path());
    for input in [
        &mixed,
        &synth,
        &common::fixtures_dir().join("pointers.gltf"),
    ] {
        let a = dir.path().join("j1.glb");
        let b = dir.path().join("j2.glb");
        bake(input, &a, &["--reduce", "-j", "1"]);
        bake(input, &b, &["--reduce", "-j", "2"]);
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let check = Command::new(common::bin())
            .args(["bake", "--check", "--reduce", "-o"])
            .arg(&a)
            .arg(input)
            .output()
            .unwrap();
        assert!(
            check.status.success(),
            "{}",
            String::from_utf8_lossy(&check.stderr)
        );
        let stale = Command::new(common::bin())
            .args(["bake", "--check", "-o"])
            .arg(&a)
            .arg(input)
            .output()
            .unwrap();
        assert_eq!(
            stale.status.code(),
            Some(1),
            "a plain bake differs from the reduced one"
        );
        if common::validator_available() {
            common::assert_no_new_findings(&common::validate_one(input), &common::validate_one(&a));
        }
    }
}

/// A 24 fps source of a wave (amplitude `amp`) and a turn about a tilted axis, keys every
/// 1/24 s over 2 s, baked `--fps source --reduce`: the bake's stderr and the output's path.
fn bake_24_fps_source(dir: &Path, amp: f32) -> (String, std::path::PathBuf, std::path::PathBuf) {
    let times: Vec<f32> = (0..=48).map(|i| i as f32 / 24.0).collect();
    let wave: Vec<f32> = times
        .iter()
        .flat_map(|&t| [amp * (2.0 * t).sin(), amp * (3.0 * t).cos() * 0.5, 0.2 * t])
        .collect();
    let turn: Vec<f32> = times
        .iter()
        .flat_map(|&t| {
            let q =
                glam::Quat::from_axis_angle(glam::Vec3::new(0.2, 1.0, 0.4).normalize(), 2.0 * t);
            [q.x, q.y, q.z, q.w]
        })
        .collect();
    let input = dir.join(format!("k24-{amp}.gltf"));
    std::fs::write(
        &input,
        asset(
            &[
                (0, "translation", times.clone(), wave),
                (0, "rotation", times, turn),
            ],
            1,
        ),
    )
    .unwrap();
    let out = dir.join(format!("k24-{amp}-out.gltf"));
    let stderr = bake(&input, &out, &["--fps", "source", "--reduce"]);
    (stderr, input, out)
}

#[test]
fn a_24_fps_source_under_fps_source_keeps_its_grid_and_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    // Amplitude 0.5: every chord of neighbouring 24 fps keys is within 0.001 of the curve
    // (about h²/8 · |x''| = 0.0005), so the bound can hold everywhere.
    let (stderr, input, out) = bake_24_fps_source(dir.path(), 0.5);
    assert!(!stderr.contains("NO_REGULAR_KEY_RATE"), "{stderr}");
    assert!(!stderr.contains("REDUCE_BOUND_UNMET"), "{stderr}");
    let o = Out::read(&out);
    for s in o.doc["animations"][0]["samplers"].as_array().unwrap() {
        let (t, _) = o.floats(s["input"].as_u64().unwrap());
        // Fewer samples than the 49 keys, every kept one on the source's 24 fps grid, the
        // first and the last at the clip's ends.
        assert!(t.len() > 2 && t.len() < 49, "{} samples", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (0.0, 2.0));
        for x in &t {
            assert!(
                (x * 24.0 - (x * 24.0).round()).abs() < 1e-3,
                "{x} is off the grid"
            );
        }
    }
    let worst = assert_within(&input, &out, &SplineOptions::default(), 1.0);
    assert_eq!(worst.len(), 2, "{worst:?}");
}

/// Where the source's own rate is too coarse for the bound (amplitude 1: chords of
/// neighbouring keys stray up to about 0.0013 from the curve), the bake says so, names the
/// sampler, and keeps those spans as they are; the rotation, slow enough, gets no warning.
#[test]
fn a_24_fps_source_too_coarse_for_the_bound_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let (stderr, _, out) = bake_24_fps_source(dir.path(), 1.0);
    let unmet: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("REDUCE_BOUND_UNMET"))
        .collect();
    assert_eq!(unmet.len(), 1, "{stderr}");
    assert!(unmet[0].contains("/animations/0/samplers/0"), "{stderr}");
    assert!(unmet[0].contains("raise --fps"), "{stderr}");
    let o = Out::read(&out);
    let s = &o.doc["animations"][0]["samplers"][0];
    let (t, _) = o.floats(s["input"].as_u64().unwrap());
    assert!(t.len() < 49, "{} samples", t.len());
}

#[test]
fn the_same_bytes_in_any_order_of_the_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let fx = common::fixtures_dir();
    let (a, b) = (fx.join("walk.gltf"), fx.join("morph.glb"));
    let run = |first: &Path, second: &Path, out: &Path| {
        let st = Command::new(common::bin())
            .arg("bake")
            .arg(first)
            .arg(second)
            .arg("--out-dir")
            .arg(out)
            .args(["--format", "glb", "--reduce", "-q"])
            .status()
            .unwrap();
        assert!(st.success());
    };
    let (x, y) = (dir.path().join("x"), dir.path().join("y"));
    run(&a, &b, &x);
    run(&b, &a, &y);
    for name in ["walk.glb", "morph.glb"] {
        let p = std::fs::read(x.join(name)).unwrap();
        let q = std::fs::read(y.join(name)).unwrap();
        assert_eq!(p, q, "{name} differs with the order of the inputs");
    }
}

/// `inspect --reduce` counts per channel what a `bake --reduce` keeps: on the walk fixture
/// and a corpus file their sum is the bake's `samples_kept`; without the flag there is no
/// REDUCE column and no count.
#[test]
fn inspect_reduce_counts_what_the_bake_keeps() {
    let mut inputs = vec![common::fixtures_dir().join("walk.gltf")];
    inputs.extend(
        common::corpus_files()
            .into_iter()
            .filter(|p| p.file_name().is_some_and(|n| n == "CesiumMan.gltf")),
    );
    let dir = tempfile::tempdir().unwrap();
    for input in &inputs {
        let run = |args: &[&str]| {
            let o = Command::new(common::bin()).args(args).output().unwrap();
            assert!(
                o.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            String::from_utf8(o.stdout).unwrap()
        };
        let inp = input.to_str().unwrap();
        let out = dir.path().join("out.gltf");
        let line = run(&[
            "bake",
            inp,
            "-o",
            out.to_str().unwrap(),
            "--reduce",
            "--json",
        ]);
        let file: Value = serde_json::from_str(line.lines().next().unwrap()).unwrap();
        let doc: Value =
            serde_json::from_str(&run(&["inspect", inp, "--reduce", "--json"])).unwrap();
        let channels = doc["files"][0]["channels"].as_array().unwrap();
        let counted: u64 = channels
            .iter()
            .map(|c| c["bake"]["reduce_kept"].as_u64().expect("reduce_kept"))
            .sum();
        assert_eq!(counted, file["samples_kept"].as_u64().unwrap(), "{inp}");
        let plain: Value = serde_json::from_str(&run(&["inspect", inp, "--json"])).unwrap();
        for c in plain["files"][0]["channels"].as_array().unwrap() {
            assert!(c["bake"]["reduce_kept"].is_null(), "{inp}: {c}");
        }
        let table = run(&["inspect", inp, "--width", "0"]);
        assert!(!table.contains("REDUCE"), "{table}");
        let table = run(&["inspect", inp, "--reduce", "--width", "0"]);
        assert!(table.lines().nth(1).unwrap().contains("REDUCE"), "{table}");
    }
}
