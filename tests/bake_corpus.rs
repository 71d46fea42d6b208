//! `bake` over every real asset (`../shared/corpus`) and every fixture, in every output
//! format: each output loads in the Khronos glTF-Validator with no error or warning that its
//! input did not have, everything that is not animation is unchanged (decoded by the
//! independent `gltf` crate before and after), and the bytes do not depend on `-j`.

mod common;

use std::path::{Path, PathBuf};

use common::gltf_io;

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
    let inputs = common::bake_inputs();
    let mut pairs: Vec<(PathBuf, PathBuf)> = Vec::new();
    for input in &inputs {
        let s = stem(input);
        for (name, extra) in [
            (format!("{s}.glb"), vec![]),
            (format!("{s}.gltf"), vec![]),
            (format!("{s}_embedded.gltf"), vec!["--embed"]),
        ] {
            let out = dir.path().join(&name);
            common::bake_ok(input, &out, &extra);
            pairs.push((input.clone(), out));
        }
        // A second option set, so the validator sees every curve kind's output.
        let out = dir.path().join(format!("{s}_opts.glb"));
        common::bake_ok(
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
    for input in common::bake_inputs() {
        let before = gltf_io::load(&input);
        for ext in ["glb", "gltf"] {
            let out = dir.path().join(format!("{}.{ext}", stem(&input)));
            common::bake_ok(&input, &out, &[]);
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

fn count(doc: &serde_json::Value, key: &str) -> usize {
    doc.get(key).and_then(|a| a.as_array()).map_or(0, Vec::len)
}

/// bufferViews referenced by accessors (and their sparse parts) and images.
fn used_views(doc: &serde_json::Value) -> std::collections::BTreeSet<u64> {
    let mut used = std::collections::BTreeSet::new();
    for a in doc
        .get("accessors")
        .and_then(|a| a.as_array())
        .into_iter()
        .flatten()
    {
        for v in [
            a.get("bufferView"),
            a.pointer("/sparse/indices/bufferView"),
            a.pointer("/sparse/values/bufferView"),
        ]
        .into_iter()
        .flatten()
        {
            used.extend(v.as_u64());
        }
    }
    for i in doc
        .get("images")
        .and_then(|a| a.as_array())
        .into_iter()
        .flatten()
    {
        used.extend(i.get("bufferView").and_then(|v| v.as_u64()));
    }
    used
}

/// The old animation storage is gone: an output has no more unused accessors or bufferViews
/// than its input already had (upstream files may carry unused ones of their own).
#[test]
fn no_orphans_after_a_bake() {
    let dir = tempfile::tempdir().unwrap();
    for input in common::bake_inputs() {
        let out = dir.path().join(format!("{}.glb", stem(&input)));
        common::bake_ok(&input, &out, &[]);
        let after = gltf_io::load(&out).json;
        let before = gltf_io::load(&input).json;
        let unused_acc = |d: &serde_json::Value| count(d, "accessors") - used_accessors(d).len();
        let unused_views = |d: &serde_json::Value| count(d, "bufferViews") - used_views(d).len();
        assert!(
            unused_acc(&after) <= unused_acc(&before),
            "{}: {} unused accessors (input had {})",
            out.display(),
            unused_acc(&after),
            unused_acc(&before)
        );
        assert!(
            unused_views(&after) <= unused_views(&before),
            "{}: {} unused bufferViews (input had {})",
            out.display(),
            unused_views(&after),
            unused_views(&before)
        );
        // And no index points past its array.
        assert!(used_accessors(&after)
            .iter()
            .all(|i| (*i as usize) < count(&after, "accessors")));
        assert!(used_views(&after)
            .iter()
            .all(|i| (*i as usize) < count(&after, "bufferViews")));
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
    for input in common::bake_inputs() {
        for ext in ["glb", "gltf"] {
            let name = format!("{}.{ext}", stem(&input));
            let runs: Vec<Vec<(String, Vec<u8>)>> = ["1", "2", "2"]
                .iter()
                .map(|j| {
                    let d = tempfile::tempdir().unwrap();
                    common::bake_ok(&input, &d.path().join(&name), &["-j", j]);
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
