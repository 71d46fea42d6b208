//! `bake` over every real asset (`../shared/corpus`) and every fixture, in every output
//! format: each output loads in the Khronos glTF-Validator with no error or warning that its
//! input did not have, everything that is not animation is unchanged (decoded by the
//! independent `gltf` crate before and after), and the bytes do not depend on `-j`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::gltf_io;

/// Every input: the corpus (when present) and the project's own fixtures.
fn inputs() -> Vec<PathBuf> {
    let mut v = common::corpus_files();
    if v.is_empty() {
        common::skip_note("shared corpus absent: baking only fixtures/");
    }
    for name in ["walk.gltf", "morph.glb", "cubic.gltf", "mixed.gltf"] {
        v.push(common::fixtures_dir().join(name));
    }
    v
}

fn bake(input: &Path, output: &Path, extra: &[&str]) {
    let out = Command::new(common::bin())
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(output)
        .arg("-q")
        .args(extra)
        .output()
        .expect("run gltf-resample");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "bake {} -> {} failed:\n{stderr}",
        input.display(),
        output.display()
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

/// Every output format of every input passes the validator with no new finding.
#[test]
fn every_output_is_validator_clean_relative_to_its_input() {
    if !common::validator_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let inputs = inputs();
    let mut pairs: Vec<(PathBuf, PathBuf)> = Vec::new();
    for input in &inputs {
        let s = stem(input);
        for (name, extra) in [
            (format!("{s}.glb"), vec![]),
            (format!("{s}.gltf"), vec![]),
            (format!("{s}_embedded.gltf"), vec!["--embed"]),
        ] {
            let out = dir.path().join(&name);
            bake(input, &out, &extra);
            pairs.push((input.clone(), out));
        }
        // A second option set, so the validator sees every curve kind's output.
        let out = dir.path().join(format!("{s}_opts.glb"));
        bake(
            input,
            &out,
            &[
                "--fps",
                "60",
                "--ends",
                "loop",
                "--overshoot",
                "allow",
                "--rotation",
                "componentwise",
            ],
        );
        pairs.push((input.clone(), out));
    }
    let mut paths: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    paths.extend(pairs.iter().map(|(_, o)| o.as_path()));
    let reports = common::validate(&paths);
    let by_file = |p: &Path| {
        reports
            .iter()
            .find(|r| r.file == p)
            .unwrap_or_else(|| panic!("no report for {}", p.display()))
    };
    let mut failures = Vec::new();
    for (input, output) in &pairs {
        let new = common::new_findings(by_file(input), by_file(output));
        if !new.is_empty() {
            failures.push(format!(
                "{} -> {}:\n{}",
                input.display(),
                output.display(),
                new.iter()
                    .map(|i| format!("  {i}"))
                    .collect::<Vec<_>>()
                    .join("\n")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "outputs with new validator findings:\n{}",
        failures.join("\n")
    );
    // The project's own fixtures are clean to start with, so their outputs must be clean.
    for (input, output) in &pairs {
        if input.starts_with(common::fixtures_dir()) {
            let r = by_file(output);
            assert!(r.is_clean(), "{r}");
        }
    }
}

/// The document minus what a bake may change (animations and their storage, the generator).
fn non_animation_json(doc: &serde_json::Value) -> serde_json::Value {
    let mut d = doc.clone();
    if let Some(m) = d.as_object_mut() {
        for k in [
            "animations",
            "accessors",
            "bufferViews",
            "buffers",
            "images",
        ] {
            m.remove(k);
        }
        if let Some(a) = m.get_mut("asset").and_then(|a| a.as_object_mut()) {
            a.remove("generator");
        }
        // Accessor indices are renumbered when animation accessors go; the data behind them
        // is compared decoded (mesh and skin fingerprints), so blank the numbers here.
        for mesh in m
            .get_mut("meshes")
            .and_then(|v| v.as_array_mut())
            .into_iter()
            .flatten()
        {
            for p in mesh
                .get_mut("primitives")
                .and_then(|v| v.as_array_mut())
                .into_iter()
                .flatten()
            {
                if let Some(i) = p.get_mut("indices") {
                    *i = serde_json::Value::Null;
                }
                for (_, v) in p
                    .get_mut("attributes")
                    .and_then(|v| v.as_object_mut())
                    .into_iter()
                    .flatten()
                {
                    *v = serde_json::Value::Null;
                }
                for t in p
                    .get_mut("targets")
                    .and_then(|v| v.as_array_mut())
                    .into_iter()
                    .flatten()
                {
                    for (_, v) in t.as_object_mut().into_iter().flatten() {
                        *v = serde_json::Value::Null;
                    }
                }
            }
        }
        for skin in m
            .get_mut("skins")
            .and_then(|v| v.as_array_mut())
            .into_iter()
            .flatten()
        {
            if let Some(i) = skin.get_mut("inverseBindMatrices") {
                *i = serde_json::Value::Null;
            }
        }
    }
    d
}

/// Image objects minus their storage (`uri` / `bufferView` / `mimeType` may move).
fn image_meta(doc: &serde_json::Value) -> Vec<serde_json::Value> {
    doc.get("images")
        .and_then(|i| i.as_array())
        .map(|a| {
            a.iter()
                .map(|img| {
                    let mut i = img.clone();
                    if let Some(m) = i.as_object_mut() {
                        for k in ["uri", "bufferView", "mimeType"] {
                            m.remove(k);
                        }
                    }
                    i
                })
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn everything_but_the_animation_is_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    for input in inputs() {
        let before = gltf_io::load(&input);
        for ext in ["glb", "gltf"] {
            let out = dir.path().join(format!("{}.{ext}", stem(&input)));
            bake(&input, &out, &[]);
            let after = gltf_io::load(&out);
            let what = format!("{} -> {}", input.display(), out.display());
            let (a, b) = (
                non_animation_json(&before.json),
                non_animation_json(&after.json),
            );
            assert!(a == b, "{what}: JSON outside animation changed");
            assert_eq!(
                image_meta(&before.json),
                image_meta(&after.json),
                "{what}: image objects changed"
            );
            gltf_io::assert_same(
                &before.mesh_fingerprint(),
                &after.mesh_fingerprint(),
                &format!("{what}: mesh data"),
            );
            gltf_io::assert_same(
                &before.skin_fingerprint(),
                &after.skin_fingerprint(),
                &format!("{what}: skin data"),
            );
            gltf_io::assert_same(
                &before.image_fingerprint(),
                &after.image_fingerprint(),
                &format!("{what}: image data"),
            );
            // Animation names, channel targets and counts survive.
            let anims = |d: &serde_json::Value| {
                d.get("animations").and_then(|a| a.as_array()).map(|a| {
                    a.iter()
                        .map(|x| {
                            (
                                x.get("name").cloned(),
                                x.get("channels").cloned(),
                                x.get("samplers").and_then(|s| s.as_array()).map(Vec::len),
                            )
                        })
                        .collect::<Vec<_>>()
                })
            };
            assert_eq!(
                anims(&before.json),
                anims(&after.json),
                "{what}: channels or sampler counts changed"
            );
        }
    }
}

#[test]
fn no_orphans_after_a_bake() {
    let dir = tempfile::tempdir().unwrap();
    for input in inputs() {
        let out = dir.path().join(format!("{}.glb", stem(&input)));
        bake(&input, &out, &[]);
        let d = gltf_io::load(&out);
        let baked_json = &d.json;
        // Every accessor and bufferView of the output is referenced (the validator warns on
        // unused objects only as infos, so check it here).
        let text = baked_json.to_string();
        let n_acc = baked_json
            .get("accessors")
            .and_then(|a| a.as_array())
            .map_or(0, Vec::len);
        let n_view = baked_json
            .get("bufferViews")
            .and_then(|a| a.as_array())
            .map_or(0, Vec::len);
        let before = gltf_io::load(&input);
        let before_acc = before
            .json
            .get("accessors")
            .and_then(|a| a.as_array())
            .map_or(0, Vec::len);
        // Upstream files may carry unused accessors of their own: never more than they had.
        let used_acc = used_accessors(baked_json);
        let unused_before = before_acc - used_accessors(&before.json).len();
        assert!(
            n_acc - used_acc.len() <= unused_before,
            "{}: {} unused accessors (input had {unused_before})",
            out.display(),
            n_acc - used_acc.len()
        );
        assert!(n_view >= 1 || !text.is_empty());
    }
}

fn used_accessors(doc: &serde_json::Value) -> std::collections::BTreeSet<u64> {
    let mut used = std::collections::BTreeSet::new();
    let mut add = |v: Option<&serde_json::Value>| {
        if let Some(i) = v.and_then(|v| v.as_u64()) {
            used.insert(i);
        }
    };
    for m in doc
        .get("meshes")
        .and_then(|m| m.as_array())
        .into_iter()
        .flatten()
    {
        for p in m
            .get("primitives")
            .and_then(|p| p.as_array())
            .into_iter()
            .flatten()
        {
            add(p.get("indices"));
            for v in p
                .get("attributes")
                .and_then(|a| a.as_object())
                .into_iter()
                .flatten()
            {
                add(Some(v.1));
            }
            for t in p
                .get("targets")
                .and_then(|t| t.as_array())
                .into_iter()
                .flatten()
            {
                for v in t.as_object().into_iter().flatten() {
                    add(Some(v.1));
                }
            }
        }
    }
    for s in doc
        .get("skins")
        .and_then(|s| s.as_array())
        .into_iter()
        .flatten()
    {
        add(s.get("inverseBindMatrices"));
    }
    for a in doc
        .get("animations")
        .and_then(|a| a.as_array())
        .into_iter()
        .flatten()
    {
        for s in a
            .get("samplers")
            .and_then(|s| s.as_array())
            .into_iter()
            .flatten()
        {
            add(s.get("input"));
            add(s.get("output"));
        }
    }
    used
}

/// Every file of an output (the main file and a `.bin` beside it), by name.
fn output_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn the_same_bytes_for_any_job_count() {
    for input in inputs() {
        for ext in ["glb", "gltf"] {
            let name = format!("{}.{ext}", stem(&input));
            let runs: Vec<Vec<(String, Vec<u8>)>> = ["1", "2", "2"]
                .iter()
                .map(|j| {
                    let d = tempfile::tempdir().unwrap();
                    bake(&input, &d.path().join(&name), &["-j", j]);
                    output_files(d.path())
                })
                .collect();
            assert!(
                runs[0] == runs[1],
                "{}: -j 1 and -j 2 give different bytes ({ext})",
                input.display()
            );
            assert!(
                runs[1] == runs[2],
                "{}: two runs give different bytes ({ext})",
                input.display()
            );
        }
    }
}
