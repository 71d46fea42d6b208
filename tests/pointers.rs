//! `KHR_animation_pointer` channels through `bake`: baked by default onto the animation's
//! shared grid, no CUBICSPLINE left, every baked value the smooth curve at its grid time
//! (read back by this file's own JSON + accessor-bytes reader: the `gltf` crate cannot parse
//! pointer channels), ranges held, `--pointers keep` carrying them through, and pointers to
//! nothing refused.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use gltf_resample::track::pointer::{lookup, Lookup};
use gltf_resample::{read_animations, read_asset, BakeOptions, Overshoot, TargetPath};
use serde_json::Value;

/// A baked output's document and its one buffer.
struct Out {
    doc: Value,
    bin: Vec<u8>,
}

impl Out {
    /// Read a `.gltf` output whose buffer is the `.bin` beside it.
    fn read(path: &Path) -> Out {
        let doc: Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        let uri = doc["buffers"][0]["uri"].as_str().unwrap().to_string();
        let bin = std::fs::read(path.parent().unwrap().join(uri)).unwrap();
        Out { doc, bin }
    }

    /// The floats of float accessor `i`, and its component count.
    fn floats(&self, i: u64) -> (Vec<f32>, usize) {
        let a = &self.doc["accessors"][i as usize];
        assert_eq!(a["componentType"], 5126, "accessors[{i}] is not FLOAT");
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
        let bytes = &self.bin[start as usize..start as usize + 4 * n];
        let vals = bytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        (vals, comps)
    }
}

fn bake(input: &Path, output: &Path, extra: &[&str]) -> String {
    let out = Command::new(common::bin())
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(output)
        .args(extra)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{}: {stderr}", input.display());
    stderr
}

fn corpus_file() -> Option<PathBuf> {
    let p = common::corpus_dir()?.join("BlenderIO_24_animation_pointer.gltf");
    p.is_file().then_some(p)
}

/// Every pointer channel of `input` baked with `opts`'s curve options into `output`: a
/// LINEAR sampler on the animation's one grid (the first LINEAR sampler's input), each
/// value equal to the library's curve at that grid time, moved into the property's range.
/// Returns the number of pointer channels compared.
fn assert_pointers_follow_the_curve(input: &Path, output: &Path, opts: &BakeOptions) -> usize {
    let out = Out::read(output);
    let asset = read_asset(input).unwrap();
    let (set, _) = read_animations(&asset).unwrap();
    let mut compared = 0;
    for anim in &set.animations {
        let oa = &out.doc["animations"][anim.index];
        let samplers = oa["samplers"].as_array().unwrap();
        assert!(
            samplers.iter().all(|s| s["interpolation"] != "CUBICSPLINE"),
            "{}: a CUBICSPLINE sampler is left",
            input.display()
        );
        let grid_input = samplers
            .iter()
            .find(|s| s["interpolation"] == "LINEAR")
            .map(|s| s["input"].clone());
        for track in &anim.tracks {
            let TargetPath::Pointer(p) = &track.path else {
                continue;
            };
            let s = &samplers[track.sampler];
            let kept = track.interpolation == gltf_resample::Interpolation::Step
                || lookup(p) == Lookup::NotInModel;
            if kept {
                assert_eq!(s["interpolation"], track.interpolation.as_gltf(), "{p}");
                continue;
            }
            assert_eq!(s["interpolation"], "LINEAR", "{p}");
            assert_eq!(
                Some(&s["input"]),
                grid_input.as_ref(),
                "{p}: not the shared grid"
            );
            let (times, _) = out.floats(s["input"].as_u64().unwrap());
            let (values, comps) = out.floats(s["output"].as_u64().unwrap());
            let width = values.len() / times.len();
            assert_eq!(width, track.width, "{p}");
            assert!(comps == width || comps == 1, "{p}");
            let (curve, _) = gltf_resample::spline::curve(track, &opts.spline).unwrap();
            let range = match lookup(p) {
                Lookup::Known(prop) => prop.range,
                _ => None,
            };
            let mut want = vec![0.0f64; width];
            for (k, &t) in times.iter().enumerate() {
                curve.sample_clamped(f64::from(t), &mut want);
                for (c, &w) in want.iter().enumerate() {
                    let w = range.map_or(w as f32, |r| r.clamp(w as f32));
                    let got = values[k * width + c];
                    // The bake evaluates in f64 (rotations with fast trigonometry) and
                    // stores f32: a few f32 ulps of the value.
                    let tol = 2e-6 * f32::max(1.0, w.abs());
                    assert!(
                        (got - w).abs() <= tol,
                        "{p} at t = {t}: component {c} is {got}, the curve gives {w}"
                    );
                }
            }
            compared += 1;
        }
    }
    compared
}

#[test]
fn the_fixture_pointers_are_baked_onto_the_curve() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::fixtures_dir().join("pointers.gltf");
    for (overshoot, flag) in [(Overshoot::Clamp, "clamp"), (Overshoot::Allow, "allow")] {
        let out = dir.path().join(format!("p_{flag}.gltf"));
        let stderr = bake(&input, &out, &["--overshoot", flag]);
        let mut opts = BakeOptions::default();
        opts.spline.overshoot = overshoot;
        // Base color, metallic, texture offset and rotation, light color and intensity,
        // yfov, two node rotations; the bool visibility stays STEP.
        assert_eq!(assert_pointers_follow_the_curve(&input, &out, &opts), 9);
        assert!(
            stderr.contains("9 channels baked (9 through pointers, 1 kept)"),
            "{stderr}"
        );
        // Plain Catmull-Rom leaves the metallic factor's [0, 1] at its hold: clamped, counted.
        let clamped = stderr.contains(
            "/animations/0/samplers/1: 11 of 61 samples of \
             \"/materials/0/pbrMetallicRoughness/metallicFactor\" left its range [0, 1]",
        );
        assert_eq!(clamped, overshoot == Overshoot::Allow, "{stderr}");
    }
}

#[test]
fn keep_carries_pointer_channels_through() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::fixtures_dir().join("pointers.gltf");
    let out = dir.path().join("keep.gltf");
    let stderr = bake(&input, &out, &["--pointers", "keep"]);
    assert!(stderr.contains("0 channels baked (10 kept)"), "{stderr}");
    let before: Value = serde_json::from_slice(&std::fs::read(&input).unwrap()).unwrap();
    let after = Out::read(&out);
    assert_eq!(
        before["animations"][0]["samplers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["interpolation"].clone())
            .collect::<Vec<_>>(),
        after.doc["animations"][0]["samplers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["interpolation"].clone())
            .collect::<Vec<_>>()
    );
}

#[test]
fn the_corpus_pointer_file_is_baked_validator_clean_onto_the_curve() {
    let Some(input) = corpus_file() else {
        common::skip_note("BlenderIO_24_animation_pointer.gltf absent");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b24.gltf");
    let stderr = bake(&input, &out, &[]);
    // 70 channels: one names no Object Model property (normalTexture/offset), kept; the
    // duplicate on occlusionTexture/strength has the same keys, so both are baked.
    assert!(
        stderr.contains("69 channels baked (69 through pointers, 1 kept)"),
        "{stderr}"
    );
    assert!(
        stderr.contains("\"/materials/5/normalTexture/offset\" is no animatable property"),
        "{stderr}"
    );
    assert!(
        stderr.contains("with the same keys: both are baked"),
        "{stderr}"
    );
    let compared = assert_pointers_follow_the_curve(&input, &out, &BakeOptions::default());
    assert_eq!(compared, 69);
    if common::validator_available() {
        let before = common::validate_one(&input);
        let after = common::validate_one(&out);
        common::assert_no_new_findings(&before, &after);
    }
}

#[test]
fn outputs_with_pointers_do_not_depend_on_jobs_or_order_and_check_is_green() {
    let mut inputs = vec![common::fixtures_dir().join("pointers.gltf")];
    inputs.extend(corpus_file());
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, jobs: &str, order: &[PathBuf]| {
        let dest = dir.path().join(name);
        let out = Command::new(common::bin())
            .args(["bake", "-q", "-j", jobs, "--out-dir"])
            .arg(&dest)
            .args(order)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        dest
    };
    let a = run("a", "1", &inputs);
    let reversed: Vec<PathBuf> = inputs.iter().rev().cloned().collect();
    let b = run("b", "2", &reversed);
    for input in &inputs {
        let name = input.file_name().unwrap();
        assert_eq!(
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
            "{}",
            name.to_string_lossy()
        );
    }
    let check = Command::new(common::bin())
        .args(["bake", "-q", "--check", "--out-dir"])
        .arg(&a)
        .args(&inputs)
        .output()
        .unwrap();
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    // --json counts the pointer channels.
    let json = Command::new(common::bin())
        .args(["bake", "--json", "--out-dir"])
        .arg(dir.path().join("c"))
        .arg(&inputs[0])
        .output()
        .unwrap();
    let first: Value =
        serde_json::from_slice(json.stdout.split(|&b| b == b'\n').next().unwrap()).unwrap();
    assert_eq!(first["pointers"], 9, "{first}");
    assert_eq!(first["channels"], 9, "{first}");
}
