//! `bake --fps source` end to end, and the animation bytes `bake` reports: Fox.gltf (keys at
//! 24 fps) baked at its keys' own rates with every key a sample holding the key's value; a
//! source whose keys lie on no regular grid baked at 30 with `NO_REGULAR_KEY_RATE`; both
//! validator-clean. The animation bytes of `--json` against an independent count by the
//! `gltf` crate's reader, on every input and output.

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::gltf_io;
use serde_json::Value;

/// `gltf-resample bake INPUT -o OUTPUT --json ARGS`: the file's JSON line (the bake must
/// succeed).
fn bake_json(input: &Path, output: &Path, args: &[&str]) -> Value {
    let out = Command::new(common::bin())
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(output)
        .arg("--json")
        .args(args)
        .output()
        .expect("run gltf-resample");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "bake {}: {stderr}", input.display());
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().next().expect("a JSON line");
    serde_json::from_str(line).expect("JSON")
}

/// The f32 values of accessor `i` of the input document `doc` (its buffers beside `path`):
/// read through the `gltf` crate, as the test reads outputs.
fn input_floats(path: &Path, i: usize) -> Vec<f32> {
    let doc = gltf_io::load(path);
    doc.floats(i)
}

fn index(v: &Value, key: &str) -> usize {
    v[key].as_u64().expect("an index") as usize
}

#[test]
fn fox_at_its_own_rate_has_every_key_as_a_sample() {
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("fox_at_its_own_rate...: ../shared/corpus not found");
        return;
    };
    let input = corpus.join("Fox.gltf");
    let dir = tempfile::tempdir().expect("tempdir");
    let output = dir.path().join("fox.glb");
    let line = bake_json(&input, &output, &["--fps", "source"]);
    // Survey and Walk are keyed at 24 fps; Run at 24 fps with its last keys 0.2 s (4.8
    // frames) later, so 120 is the lowest rate that holds them all.
    let rates: Vec<(f64, &str)> = line["animations"]
        .as_array()
        .expect("animations")
        .iter()
        .map(|a| {
            let fps = a["fps"].as_f64().expect("fps");
            (fps, a["fps_origin"].as_str().expect("origin"))
        })
        .collect();
    assert_eq!(
        rates,
        [(24.0, "source"), (24.0, "source"), (120.0, "source")]
    );
    assert_eq!(line["warnings"], serde_json::json!([]));

    let src: Value = serde_json::from_slice(&std::fs::read(&input).expect("read")).expect("json");
    let out = gltf_io::load(&output);
    let mut keys_checked = 0;
    for (ai, anim) in src["animations"]
        .as_array()
        .expect("animations")
        .iter()
        .enumerate()
    {
        let grid_fps = rates[ai].0;
        for (si, s) in anim["samplers"]
            .as_array()
            .expect("samplers")
            .iter()
            .enumerate()
        {
            let key_times = input_floats(&input, index(s, "input"));
            let key_values = input_floats(&input, index(s, "output"));
            let o = &out.json["animations"][ai]["samplers"][si];
            let times = out.floats(index(o, "input"));
            let values = out.floats(index(o, "output"));
            let width = values.len() / times.len();
            // The output is the grid at the animation's rate: consecutive samples 1/fps
            // apart (within f32 rounding at 4 s).
            for w in times.windows(2) {
                let step = f64::from(w[1] - w[0]);
                assert!(
                    (step * grid_fps - 1.0).abs() < 1e-4,
                    "step {step} at {grid_fps} fps"
                );
            }
            for (k, t) in key_times.iter().enumerate() {
                let at = times.iter().position(|x| x == t);
                let Some(at) = at else {
                    panic!("animation {ai} sampler {si}: key {k} at {t} s is not a sample");
                };
                let key = &key_values[k * width..(k + 1) * width];
                let got = &values[at * width..(at + 1) * width];
                // The curve passes through its keys: equal within f32 rounding (1e-6
                // relative); a rotation up to sign (q and -q are one rotation).
                let sign = if width == 4 {
                    let dot: f32 = key.iter().zip(got).map(|(a, b)| a * b).sum();
                    dot.signum()
                } else {
                    1.0
                };
                for (a, b) in key.iter().zip(got) {
                    let tol = 1e-6 * a.abs().max(1.0);
                    assert!(
                        (a - sign * b).abs() <= tol,
                        "animation {ai} sampler {si} key {k}: {key:?} vs sample {got:?}"
                    );
                }
                keys_checked += 1;
            }
        }
    }
    assert!(keys_checked > 2000, "{keys_checked} keys checked");

    if common::validator_available() {
        let reports = common::validate(&[&input, &output]);
        common::assert_no_new_findings(&reports[0], &reports[1]);
    }
}

/// fixtures/walk.gltf (keys at 8 fps) copied into `dir` with its root translation's times
/// moved off any grid (`t + 0.05 sin(π t / 2.5)`: the ends stay, the order too).
fn irregular_walk(dir: &Path) -> PathBuf {
    let fixtures = common::fixtures_dir();
    let mut doc: Value =
        serde_json::from_slice(&std::fs::read(fixtures.join("walk.gltf")).expect("read"))
            .expect("json");
    let mut bin = std::fs::read(fixtures.join("walk.bin")).expect("read bin");
    let acc = &doc["accessors"][index(&doc["animations"][0]["samplers"][0], "input")];
    let view = &doc["bufferViews"][index(acc, "bufferView")];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize;
    for k in 0..acc["count"].as_u64().expect("count") as usize {
        let at = start + 4 * k;
        let t = f32::from_le_bytes(bin[at..at + 4].try_into().expect("4 bytes"));
        let moved = t + 0.05 * (std::f32::consts::PI * t / 2.5).sin();
        bin[at..at + 4].copy_from_slice(&moved.to_le_bytes());
    }
    doc["asset"]["generator"] = Value::from("fps_source test");
    let path = dir.join("irregular.gltf");
    std::fs::write(&path, serde_json::to_vec(&doc).expect("json")).expect("write");
    std::fs::write(dir.join("walk.bin"), bin).expect("write bin");
    path
}

#[test]
fn keys_on_no_grid_bake_at_30_with_a_warning() {
    let dir = tempfile::tempdir().expect("tempdir");
    let input = irregular_walk(dir.path());
    let output = dir.path().join("out.glb");
    let line = bake_json(&input, &output, &["--fps", "source"]);
    let warnings = line["warnings"].as_array().expect("warnings");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0]["code"], "NO_REGULAR_KEY_RATE");
    assert_eq!(warnings[0]["pointer"], "/animations/0");
    let a = &line["animations"][0];
    assert_eq!(
        (a["fps"].as_f64(), a["fps_origin"].as_str()),
        (Some(30.0), Some("fallback"))
    );
    // The same output as a plain 30 fps bake.
    let plain = dir.path().join("plain.glb");
    let plain_line = bake_json(&input, &plain, &["--fps", "30"]);
    assert_eq!(plain_line["animations"][0]["fps_origin"], "fixed");
    assert_eq!(std::fs::read(&output).ok(), std::fs::read(&plain).ok());
    // ... and the untouched fixture has a rate of its own.
    let walk = dir.path().join("walk.glb");
    let walk_line = bake_json(
        &common::fixtures_dir().join("walk.gltf"),
        &walk,
        &["--fps", "source"],
    );
    assert_eq!(walk_line["animations"][0]["fps"], 8.0);
    assert_eq!(walk_line["warnings"], serde_json::json!([]));

    if common::validator_available() {
        let reports = common::validate(&[&input, &output, &walk]);
        common::assert_no_new_findings(&reports[0], &reports[1]);
        common::assert_clean(&reports[2]);
    }
}

/// The animation bytes of a document by the `gltf` crate: every accessor some animation
/// sampler uses, once, at `count ×` the crate's element size.
fn oracle_animation_bytes(path: &Path) -> u64 {
    let bytes = std::fs::read(path).expect("read");
    let g = gltf::Gltf::from_slice_without_validation(&bytes).expect("gltf parses");
    let mut used = BTreeSet::new();
    for a in g.animations() {
        for s in a.samplers() {
            used.insert(s.input().index());
            used.insert(s.output().index());
        }
    }
    let accessors: Vec<_> = g.accessors().collect();
    used.iter()
        .map(|&i| (accessors[i].count() * accessors[i].size()) as u64)
        .sum()
}

#[test]
fn animation_bytes_match_an_independent_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut files = 0;
    for input in common::bake_inputs() {
        let text = std::fs::read(&input).expect("read");
        // The gltf crate cannot represent KHR_animation_pointer channels.
        if text.windows(9).any(|w| w == b"\"pointer\"") {
            continue;
        }
        let stem = input
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .to_string();
        for (fmt, args) in [("glb", &[][..]), ("gltf", &["--fps", "source"][..])] {
            let output = dir.path().join(format!("{stem}.{fmt}"));
            let line = bake_json(&input, &output, args);
            let what = format!("{} -> {fmt} {args:?}", input.display());
            assert_eq!(
                line["animation_bytes_in"].as_u64(),
                Some(oracle_animation_bytes(&input)),
                "{what}: input"
            );
            assert_eq!(
                line["animation_bytes_out"].as_u64(),
                Some(oracle_animation_bytes(&output)),
                "{what}: output"
            );
            files += 1;
        }
    }
    assert!(files >= 8, "{files} bakes checked");
}

/// `inspect --fps source`: the options say `source`, every file lists its animations' own
/// rates, and each channel's bake error is measured at its animation's rate.
#[test]
fn inspect_measures_at_each_animations_own_rate() {
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("inspect_measures...: ../shared/corpus not found");
        return;
    };
    let run = |args: &[&str]| -> Value {
        let out = Command::new(common::bin())
            .arg("inspect")
            .arg("--json")
            .arg(corpus.join("Fox.gltf"))
            .args(args)
            .output()
            .expect("run gltf-resample");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("JSON")
    };
    let doc = run(&["--fps", "source"]);
    assert_eq!(doc["options"]["fps"], "source");
    let file = &doc["files"][0];
    let rates: Vec<(u64, f64)> = file["key_rates"]
        .as_array()
        .expect("key_rates")
        .iter()
        .map(|r| {
            (
                r["animation"].as_u64().expect("index"),
                r["fps"].as_f64().expect("fps"),
            )
        })
        .collect();
    assert_eq!(rates, [(0, 24.0), (1, 24.0), (2, 120.0)]);
    for c in file["channels"].as_array().expect("channels") {
        let want = rates[c["animation"].as_u64().expect("animation") as usize].1;
        assert_eq!(c["bake"]["fps"].as_f64(), Some(want), "{}", c["node_name"]);
    }
    // The key rates are listed whatever --fps is; the bake error is at --fps then.
    let plain = run(&[]);
    assert_eq!(plain["files"][0]["key_rates"], file["key_rates"]);
    assert_eq!(plain["files"][0]["channels"][0]["bake"]["fps"], 30.0);
}
