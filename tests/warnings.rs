//! The warnings contract of `gltf-resample bake`, end to end: what is legal but suspicious
//! bakes (exit 0, output written) with one `warning: FILE: place: what` line on stderr.
//!
//! Each case starts from the valid control `fixtures/bad/ok_external.gltf` (its buffer in
//! `base.bin`), copied into a temporary folder with one thing changed: rotation keys of length
//! 2, `--ends loop` on tracks whose ends differ, times near 10^5 s where 1000 fps collides
//! after f32 rounding, an unknown extension in `extensionsUsed`, an unknown extension that
//! may hold an accessor index.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{json, Value};

fn bad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad")
}

/// The control document and its buffer.
fn control() -> (Value, Vec<u8>) {
    let text = std::fs::read(bad_dir().join("ok_external.gltf")).expect("read control");
    let doc = serde_json::from_slice(&text).expect("control is JSON");
    let bin = std::fs::read(bad_dir().join("base.bin")).expect("read base.bin");
    (doc, bin)
}

/// Apply `f` to every f32 of `accessors[a]` (tightly packed floats).
fn map_floats(doc: &Value, bin: &mut [u8], a: usize, f: impl Fn(f32) -> f32) {
    let acc = &doc["accessors"][a];
    let view = &doc["bufferViews"][acc["bufferView"].as_u64().expect("view") as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize
        + acc["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = view["byteLength"].as_u64().expect("length") as usize;
    for at in (start..start + len).step_by(4) {
        let x = f32::from_le_bytes(bin[at..at + 4].try_into().expect("4 bytes"));
        bin[at..at + 4].copy_from_slice(&f(x).to_le_bytes());
    }
}

/// Write `doc` + `bin` as `in.gltf` + `base.bin` in `dir`, bake it to `out.glb` with `args`,
/// and return the stderr lines; the bake must succeed and write its output.
fn bake(dir: &Path, doc: &Value, bin: &[u8], args: &[&str]) -> (PathBuf, Vec<String>) {
    let input = dir.join("in.gltf");
    std::fs::write(&input, serde_json::to_vec_pretty(doc).expect("json")).expect("write");
    std::fs::write(dir.join("base.bin"), bin).expect("write bin");
    let out = dir.join("out.glb");
    let run = Command::new(env!("CARGO_BIN_EXE_gltf-resample"))
        .arg("bake")
        .arg(&input)
        .arg("-o")
        .arg(&out)
        .args(args)
        .output()
        .expect("run the binary");
    let stderr = String::from_utf8_lossy(&run.stderr).to_string();
    assert!(
        run.status.success(),
        "a warning is no error: {:?}\n{stderr}",
        run.status
    );
    assert!(out.is_file(), "the output must be written\n{stderr}");
    (input, stderr.lines().map(str::to_string).collect())
}

/// Exactly one line must be `warning: IN: pointer: ...keyword... [CODE]`.
fn assert_warning(input: &Path, lines: &[String], pointer: &str, code: &str, keyword: &str) {
    let prefix = format!("warning: {}: {pointer}: ", input.display());
    let suffix = format!(" [{code}]");
    let hits: Vec<&String> = lines
        .iter()
        .filter(|l| l.starts_with(&prefix) && l.contains(keyword) && l.ends_with(&suffix))
        .collect();
    assert_eq!(
        hits.len(),
        1,
        "expected one `{prefix}…{keyword}…{suffix}` line, got:\n{}",
        lines.join("\n")
    );
}

#[test]
fn non_unit_rotation_keys_are_normalized_with_a_warning() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (doc, mut bin) = control();
    // samplers[1] (rotation) reads accessors[6]: every key twice as long.
    map_floats(&doc, &mut bin, 6, |x| 2.0 * x);
    let (input, lines) = bake(tmp.path(), &doc, &bin, &[]);
    assert_warning(
        &input,
        &lines,
        "/animations/0/samplers/1/output",
        "ROTATION_NOT_UNIT",
        "not unit length",
    );
}

#[test]
fn loop_on_tracks_whose_ends_differ_falls_back_to_reflect() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (doc, bin) = control();
    let (input, lines) = bake(tmp.path(), &doc, &bin, &["--ends", "loop"]);
    // The translation track's first and last keys differ.
    assert_warning(
        &input,
        &lines,
        "/animations/0/samplers/0",
        "LOOP_ENDS_DIFFER",
        "not cyclic",
    );
    assert!(lines.iter().any(|l| l.contains("reflect")));
}

#[test]
fn sample_times_colliding_after_f32_rounding_warn() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (mut doc, mut bin) = control();
    // Every time accessor shifted to 10^5 s, where f32 steps are 1/128 s: 1000 fps collides.
    for a in [3, 5, 7, 9] {
        map_floats(&doc, &mut bin, a, |t| 100_000.0 + t);
        doc["accessors"][a]["min"] = json!([100_000.0]);
        doc["accessors"][a]["max"] = json!([100_001.0]);
    }
    let (input, lines) = bake(tmp.path(), &doc, &bin, &["--fps", "1000"]);
    assert_warning(
        &input,
        &lines,
        "/animations/0",
        "SAMPLE_TIMES_COLLIDE",
        "collide after f32 rounding",
    );
}

#[test]
fn unknown_extensions_pass_through_with_a_warning() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (mut doc, bin) = control();
    doc["extensionsUsed"] = json!(["EXT_made_up_here"]);
    doc["nodes"][0]["extensions"] = json!({"EXT_made_up_here": {"kept": true}});
    let (input, lines) = bake(tmp.path(), &doc, &bin, &[]);
    assert_warning(
        &input,
        &lines,
        "/extensionsUsed/0",
        "EXTENSION_UNKNOWN",
        "EXT_made_up_here",
    );
    // Passed through: the output still carries it.
    let out = std::fs::read(tmp.path().join("out.glb")).expect("read output");
    let text = String::from_utf8_lossy(&out);
    assert!(
        text.contains("\"EXT_made_up_here\":{\"kept\":true}"),
        "{text}"
    );
}

#[test]
fn an_unknown_extension_that_may_hold_an_index_keeps_every_accessor_in_place() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (mut doc, bin) = control();
    // 10 is the weights sampler's old output: compaction would remove it (and 3..=10 with
    // it), and the extension's 10 would then name nothing, or something else.
    doc["extensionsUsed"] = json!(["VENDOR_outline"]);
    doc["nodes"][0]["extensions"] = json!({"VENDOR_outline": {"accessor": 10}});
    let (input, lines) = bake(tmp.path(), &doc, &bin, &[]);
    assert_warning(
        &input,
        &lines,
        "/nodes/0/extensions/VENDOR_outline",
        "EXTENSION_MAY_HOLD_INDICES",
        "so that no index changes",
    );
    let out = tmp.path().join("out.glb");
    let (before, after) = (common::gltf_io::load(&input), common::gltf_io::load(&out));
    let n = before.gltf.accessors().count();
    assert_eq!(n, 11, "the control changed");
    assert!(after.gltf.accessors().count() > n);
    for i in 0..n {
        assert_eq!(before.floats(i), after.floats(i), "accessor {i}");
    }
    assert_eq!(
        after.json["nodes"][0]["extensions"],
        json!({"VENDOR_outline": {"accessor": 10}})
    );
    if common::validator_available() {
        let reports = common::validate(&[input.as_path(), out.as_path()]);
        common::assert_no_new_findings(&reports[0], &reports[1]);
    }
}
