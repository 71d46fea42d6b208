//! Smoke test of the validator harness (`tests/common`, `tests/validator/validate.mjs`):
//! reports parse, known corpus problems show up, and a deliberately broken file fails — so a
//! passing "validator-clean" check elsewhere means something.

mod common;

use common::{new_findings, Issue, Report};
use std::path::Path;

/// A one-triangle glTF whose POSITION accessor runs past its 36-byte buffer.
fn broken_gltf() -> String {
    // 3 vec3 floats = 36 bytes of zeros, base64.
    let data = "A".repeat(48);
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "buffers": [{{"byteLength": 36, "uri": "data:application/octet-stream;base64,{data}"}}],
  "bufferViews": [{{"buffer": 0, "byteLength": 36, "target": 34962}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 30, "type": "VEC3",
                  "min": [0, 0, 0], "max": [0, 0, 0]}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
  "nodes": [{{"mesh": 0}}],
  "scenes": [{{"nodes": [0]}}],
  "scene": 0
}}"#
    )
}

#[test]
fn broken_file_yields_an_error_and_a_new_finding() {
    if !common::validator_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.gltf");
    std::fs::write(&bad, broken_gltf()).unwrap();
    let report = common::validate_one(&bad);
    assert!(
        report.errors.iter().any(|i| i.code == "ACCESSOR_TOO_LONG"),
        "expected ACCESSOR_TOO_LONG for an accessor past its bufferView:\n{report}"
    );
    assert_eq!(report.file, bad);

    let clean = Report::default();
    let new = new_findings(&clean, &report);
    assert!(
        !new.is_empty(),
        "a broken output must count as new findings"
    );
    assert!(new_findings(&report, &report).is_empty());
}

#[test]
fn corpus_reports_parse() {
    if !common::validator_available() {
        return;
    }
    let Some(corpus) = common::corpus_dir() else {
        common::skip_note("corpus_reports_parse: ../shared/corpus not found");
        return;
    };
    let box_animated = corpus.join("BoxAnimated.gltf");
    let cesium_man = corpus.join("CesiumMan.gltf");
    let reports = common::validate(&[box_animated.as_path(), cesium_man.as_path()]);
    assert_eq!(reports.len(), 2);
    common::assert_clean(&reports[0]);
    // Upstream CesiumMan's skin weights don't sum to 1: the validator must say so.
    let weights: Vec<&Issue> = reports[1]
        .errors
        .iter()
        .filter(|i| i.code == "ACCESSOR_WEIGHTS_NON_NORMALIZED")
        .collect();
    assert!(!weights.is_empty(), "{}", reports[1]);
    assert!(weights.iter().all(|i| i
        .pointer
        .as_deref()
        .is_some_and(|p| p.ends_with("/attributes/WEIGHTS_0"))));
    // An input compared with itself has nothing new.
    assert!(new_findings(&reports[1], &reports[1]).is_empty());
}

#[test]
fn missing_external_resource_is_reported_not_fatal() {
    if !common::validator_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("ext.gltf");
    std::fs::write(
        &f,
        r#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"absent.bin"}]}"#,
    )
    .unwrap();
    let r = common::validate(&[Path::new(&f)]).remove(0);
    assert!(r.errors.iter().any(|i| i.code == "IO_ERROR"), "{r}");
}

fn issue(code: &str, pointer: &str) -> Issue {
    Issue {
        code: code.into(),
        pointer: Some(pointer.into()),
        message: String::new(),
    }
}

#[test]
fn new_findings_compares_codes_and_counts_not_pointers() {
    let input = Report {
        errors: vec![issue("A", "/accessors/1"), issue("B", "/meshes/0")],
        warnings: vec![issue("W", "/nodes/0")],
        ..Report::default()
    };
    // Same codes and counts, renumbered pointers: nothing new.
    let renumbered = Report {
        errors: vec![issue("A", "/accessors/7"), issue("B", "/meshes/0")],
        warnings: vec![issue("W", "/nodes/0")],
        ..Report::default()
    };
    assert!(new_findings(&input, &renumbered).is_empty());
    // One more A (the one at a pointer the input lacked is reported), and a new warning code.
    let worse = Report {
        errors: vec![issue("A", "/accessors/1"), issue("A", "/accessors/9")],
        warnings: vec![issue("W", "/nodes/0"), issue("X", "/animations/0")],
        ..Report::default()
    };
    let new = new_findings(&input, &worse);
    assert_eq!(
        new,
        vec![issue("A", "/accessors/9"), issue("X", "/animations/0")]
    );
    // Fewer issues is never a finding.
    assert!(new_findings(&input, &Report::default()).is_empty());
}
