//! The JSON outputs keep the promise of their schemas: every line `bake --json` prints and
//! every document `inspect --json` prints, over the shared corpus, the fixtures and the bad
//! fixtures, is valid against `docs/bake-line.schema.json` and `docs/inspect.schema.json`
//! (checked by a JSON Schema validator, not by hand), and the schemas' list of diagnostic
//! codes is the library's code table.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use gltf_resample::error::Code;
use serde_json::Value;

fn schema(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("docs")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn validator(name: &str) -> jsonschema::Validator {
    jsonschema::draft202012::new(&schema(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every violation of `value`, one per line; empty when valid.
fn violations(v: &jsonschema::Validator, value: &Value) -> String {
    v.iter_errors(value)
        .map(|e| format!("  {} at {}", e, e.instance_path()))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The shared corpus (when present) and fixtures/, or fixtures/ alone; fixtures/ holds
/// fixtures/bad/: good files, warnings and every kind of error.
fn inputs(corpus: bool) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = Vec::new();
    if corpus {
        v.extend(common::corpus_dir());
        if v.is_empty() {
            common::skip_note("shared corpus absent: schemas checked on fixtures/ only");
        }
    }
    v.push(common::fixtures_dir());
    v
}

/// Run `bake INPUTS --json ARGS` and return its stdout lines as JSON.
fn bake_json(corpus: bool, args: &[&str]) -> Vec<Value> {
    let out = Command::new(common::bin())
        .arg("bake")
        .args(inputs(corpus))
        .arg("--json")
        .args(args)
        .output()
        .expect("run gltf-resample");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("not JSON ({e}): {l}")))
        .collect()
}

#[test]
fn every_bake_json_line_matches_the_schema() {
    let v = validator("bake-line.schema.json");
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("out");
    let out_s = out.to_str().expect("utf-8 temp path");
    let empty = tmp.path().join("empty");
    let empty_s = empty.to_str().expect("utf-8 temp path");
    // Written (ok, error; the corpus too), checked against nothing (missing), then against
    // themselves (up-to-date) and, after one output is changed, stale; --ends loop warns.
    let mut lines = bake_json(true, &["--out-dir", out_s, "--ends", "loop", "-j", "2"]);
    let check = ["--check", "--ends", "loop", "-j", "2"];
    lines.extend(bake_json(
        false,
        &[&["--out-dir", empty_s][..], &check].concat(),
    ));
    lines.extend(bake_json(
        false,
        &[&["--out-dir", out_s][..], &check].concat(),
    ));
    let walk = out.join("walk.gltf");
    let mut doc: Value = serde_json::from_slice(&std::fs::read(&walk).expect("read output"))
        .expect("output is JSON");
    doc["asset"]["copyright"] = Value::from("changed by the test");
    std::fs::write(&walk, serde_json::to_vec(&doc).expect("json")).expect("write");
    lines.extend(bake_json(
        false,
        &[&["--out-dir", out_s][..], &check].concat(),
    ));
    // --fps source: the rates per animation (source, and fallback on the fixtures).
    let source = tmp.path().join("source");
    let source_s = source.to_str().expect("utf-8 temp path");
    lines.extend(bake_json(true, &["--out-dir", source_s, "--fps", "source"]));

    let mut statuses = std::collections::BTreeSet::new();
    let (mut errors, mut warnings, mut summaries) = (0, 0, 0);
    for line in &lines {
        let bad = violations(&v, line);
        assert!(bad.is_empty(), "{line}\n{bad}");
        if line["summary"] == true {
            summaries += 1;
            continue;
        }
        statuses.insert(line["status"].as_str().unwrap_or_default().to_string());
        errors += line["errors"].as_array().map_or(0, Vec::len);
        warnings += line["warnings"].as_array().map_or(0, Vec::len);
    }
    assert_eq!(summaries, 5, "one summary line per run");
    let all: Vec<&str> = statuses.iter().map(String::as_str).collect();
    assert_eq!(all, ["error", "missing", "ok", "stale", "up-to-date"]);
    assert!(errors >= 4 * 50, "the bad fixtures' errors: {errors}");
    assert!(warnings > 0, "--ends loop on the fixtures warns");
}

#[test]
fn inspect_json_matches_the_schema() {
    let v = validator("inspect.schema.json");
    let mut files: Vec<PathBuf> = common::corpus_files();
    for dir in [common::fixtures_dir(), common::fixtures_dir().join("bad")] {
        let mut here: Vec<PathBuf> = std::fs::read_dir(&dir)
            .expect("read fixtures")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "gltf" || x == "glb"))
            .collect();
        here.sort();
        files.extend(here);
    }
    for args in [
        &[][..],
        &["--ends", "loop", "--rotation", "componentwise"][..],
        &["--fps", "source"][..],
    ] {
        let out = Command::new(common::bin())
            .arg("inspect")
            .arg("--json")
            .args(&files)
            .args(args)
            .output()
            .expect("run gltf-resample");
        assert_eq!(out.status.code(), Some(2), "the bad fixtures are errors");
        let doc: Value = serde_json::from_slice(&out.stdout).expect("one JSON document");
        let bad = violations(&v, &doc);
        assert!(bad.is_empty(), "{bad}");
        let entries = doc["files"].as_array().expect("files");
        assert_eq!(entries.len(), files.len());
        let failed = entries
            .iter()
            .filter(|f| f["errors"] != Value::Array(vec![]));
        assert!(failed.count() >= 45, "the bad fixtures carry their errors");
    }
}

/// A made-up error object the schema must refuse: the validator is really applied.
#[test]
fn the_schemas_refuse_what_they_do_not_describe() {
    let v = validator("bake-line.schema.json");
    let line = serde_json::json!({"schema_version": 2, "input": "a.gltf", "output": "b.gltf",
        "status": "error", "warnings": [],
        "errors": [{"code": "NOT_A_CODE", "severity": "error", "pointer": "a/b", "message": "x"}]});
    let bad = violations(&v, &line);
    assert!(bad.contains("NOT_A_CODE") && bad.contains("a/b"), "{bad}");
    let old = serde_json::json!({"input": "a.gltf", "output": "b.gltf", "status": "error",
        "error": "a.gltf: animations[0]: bad"});
    assert!(
        !violations(&v, &old).is_empty(),
        "schema_version 1 lines are not version 2"
    );
}

#[test]
fn the_schemas_list_the_code_table() {
    let bake = schema("bake-line.schema.json");
    let inspect = schema("inspect.schema.json");
    let diagnostic = &bake["$defs"]["diagnostic"];
    assert_eq!(
        diagnostic, &inspect["$defs"]["diagnostic"],
        "one diagnostic object"
    );
    let listed: Vec<&str> = diagnostic["properties"]["code"]["enum"]
        .as_array()
        .expect("an enum of codes")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    let table: Vec<&str> = Code::ALL.iter().map(|c| c.name()).collect();
    assert_eq!(listed, table, "docs/*.schema.json and src/error/code.rs");
}
