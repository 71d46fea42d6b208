//! `inspect` and `plot` end to end: exit codes 0/1/2, the JSON document (parsed, every
//! field present), filters, the whole corpus, and well-formed SVG/HTML pictures (parsed
//! with a real XML parser) with one polyline per component.

mod common;

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(common::bin())
        .args(args)
        .output()
        .expect("run gltf-resample")
}

fn fixture(name: &str) -> String {
    common::fixtures_dir()
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn inspect_prints_a_table_worst_first_and_exits_0() {
    let o = run(&["inspect", &fixture("walk.gltf"), "--width", "0"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("== ") && lines[0].contains("walk.gltf"),
        "{text}"
    );
    assert!(
        lines[1].starts_with("ANIM")
            && lines[1].contains("BAKE ERR u")
            && lines[1].contains("MIN FPS")
            && lines[1].contains("KINK u/s")
            && lines[1].contains("PEAK ACC u/s²")
    );
    // 5 channels, a blank line, the animation's header and row, the worst errors, then a
    // line each: the gates, the channels over their tolerance, the remedy; the footer.
    assert_eq!(lines.len(), 2 + 5 + 3 + 1 + 3 + 1, "{text}");
    assert!(lines[8].starts_with("ANIMATION") && lines[8].contains("DURATION s"));
    assert!(lines[8].ends_with("BYTES  BAKED BYTES"), "{text}");
    assert!(
        lines[9].starts_with("walk") && lines[9].contains("2.5"),
        "{text}"
    );
    assert!(lines[10].starts_with("5 channels"), "{text}");
    assert_eq!(lines[11], "no gates set", "{text}");
    assert!(
        lines[12].starts_with("1 translation channel needs"),
        "{text}"
    );
    assert!(
        lines[13].starts_with(
            "remedy: bake with --reduce (within the tolerance at every time), or with --fps 57"
        ),
        "{text}"
    );
    assert!(lines[14].contains("inspect --explain"), "{text}");
    // Columns are aligned: every row has the header's width up to its last column.
    let flags_at = lines[1][..lines[1].find("FLAGS").unwrap()].chars().count();
    for row in &lines[2..7] {
        assert!(row.chars().count() >= flags_at - 2, "{row}");
    }
    // Sign flips stored in the fixture are reported.
    assert!(text.contains("sign-flips"), "{text}");
}

#[test]
fn a_threshold_exceeded_exits_1_and_marks_the_row() {
    let o = run(&[
        "inspect",
        &fixture("walk.gltf"),
        "--max-bake-error",
        "translation=1e-9",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let marked: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("EXCEEDS bake-error"))
        .collect();
    assert_eq!(
        marked.len(),
        1,
        "only the translation channel exceeds:\n{text}"
    );
    assert!(marked[0].contains("translation"));
    // Per kind: a loose rotation gate passes.
    let o = run(&[
        "inspect",
        &fixture("walk.gltf"),
        "--max-bake-error",
        "rotation=10",
        "--max-kink",
        "rotation=1000",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = run(&["inspect", &fixture("walk.gltf"), "--max-kink", "0.001"]);
    assert_eq!(code(&o), 1);
    let o = run(&[
        "inspect",
        &fixture("cubic.gltf"),
        "--max-overshoot",
        "scale=0.001",
    ]);
    assert_eq!(code(&o), 1, "the cubic fixture's scale overshoots its keys");
}

#[test]
fn an_unreadable_file_is_an_error_line_and_exit_2_but_others_are_reported() {
    let bad = common::fixtures_dir().join("bad/times_decreasing.gltf");
    let o = run(&["inspect", bad.to_str().unwrap(), &fixture("walk.gltf")]);
    assert_eq!(code(&o), 2);
    let err = stderr(&o);
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error: ")).collect();
    assert_eq!(errors.len(), 1, "{err}");
    assert!(
        errors[0].contains("times_decreasing.gltf: /animations/0/samplers/1/input: ")
            && errors[0].ends_with(" [TIMES_NOT_INCREASING]"),
        "{err}"
    );
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("walk.gltf"),
        "the readable file is still reported:\n{text}"
    );
    // Bad options are usage errors.
    for args in [
        vec!["--fps", "0"],
        vec!["--tolerance", "rotation=x"],
        vec!["--max-kink", "speed=1"],
    ] {
        let mut a = vec!["inspect", "x.gltf"];
        a.extend(args.iter().copied());
        let o = run(&a);
        assert_eq!(code(&o), 2, "{a:?}");
        assert_eq!(stderr(&o).lines().count(), 1, "{a:?}: {}", stderr(&o));
    }
}

fn json_of(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON document: {e}\n{}",
            String::from_utf8_lossy(&o.stdout)
        )
    })
}

#[test]
fn json_carries_every_field_and_nothing_else_is_on_stdout() {
    let o = run(&[
        "inspect",
        "--json",
        &fixture("walk.gltf"),
        &fixture("cubic.gltf"),
        &fixture("morph.glb"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_of(&o);
    assert_eq!(v["schema_version"], 2);
    assert_eq!(v["tool"], "gltf-resample");
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(v["options"]["fps"], 30.0);
    assert_eq!(v["options"]["tolerance"]["rotation"], 0.1);
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 3);
    let keys = [
        "animation",
        "animation_name",
        "channel",
        "sampler",
        "node",
        "node_name",
        "pointer",
        "path",
        "kind",
        "interpolation",
        "baked",
        "keys",
        "time_range",
        "spacing",
        "value_min",
        "value_max",
        "angle_from_first",
        "source",
        "smooth",
        "bake",
        "seam",
        "over_tolerance",
        "exceeded",
    ];
    let mut baked = 0;
    for f in files {
        assert_eq!(f["errors"], serde_json::json!([]));
        for ch in f["channels"].as_array().unwrap() {
            let obj = ch.as_object().unwrap();
            let got: Vec<&str> = obj.keys().map(String::as_str).collect();
            assert_eq!(got, keys, "stable key order");
            for k in [
                "max_kink",
                "tangent_breaks",
                "sign_flips",
                "non_unit_keys",
                "constant",
                "close_keys",
            ] {
                assert!(ch["source"].get(k).is_some(), "source.{k}");
            }
            if ch["baked"] == true {
                baked += 1;
                for k in [
                    "overshoot",
                    "peak_acceleration",
                    "max_c2_jump",
                    "jerk_integral",
                ] {
                    assert!(ch["smooth"].get(k).is_some(), "smooth.{k}");
                }
                for k in [
                    "fps",
                    "samples",
                    "max_error",
                    "at_time",
                    "unit",
                    "tolerance",
                    "min_fps",
                ] {
                    assert!(ch["bake"].get(k).is_some(), "bake.{k}");
                }
                assert!(ch["bake"]["max_error"].as_f64().unwrap() >= 0.0);
            } else {
                assert!(ch["bake"].is_null(), "kept channels are not baked");
            }
        }
    }
    assert_eq!(baked, 5 + 3 + 1);
    // Deterministic apart from nothing: two runs, same document.
    let again = json_of(&run(&[
        "inspect",
        "--json",
        &fixture("walk.gltf"),
        &fixture("cubic.gltf"),
        &fixture("morph.glb"),
    ]));
    assert_eq!(v, again);
}

#[test]
fn filters_select_animations_and_channels() {
    let count = |args: &[&str]| {
        let mut a = vec!["inspect", "--json"];
        a.extend_from_slice(args);
        let v = json_of(&run(&a));
        v["files"][0]["channels"].as_array().unwrap().len()
    };
    let walk = fixture("walk.gltf");
    assert_eq!(count(&[&walk]), 5);
    assert_eq!(count(&[&walk, "--channel", "rotation"]), 3);
    assert_eq!(count(&[&walk, "--channel", "mid"]), 2);
    assert_eq!(count(&[&walk, "--channel", "mid/rotation"]), 1);
    assert_eq!(count(&[&walk, "--animation", "walk"]), 5);
    assert_eq!(count(&[&walk, "--animation", "0"]), 5);
    assert_eq!(count(&[&walk, "--animation", "run"]), 0);
    let cubic = fixture("cubic.gltf");
    assert_eq!(count(&[&cubic, "--animation", "step"]), 2);
}

#[test]
fn inspect_runs_over_the_whole_corpus() {
    let files = common::corpus_files();
    if files.is_empty() {
        common::skip_note("shared corpus absent: inspect corpus test skipped");
        return;
    }
    let mut args = vec!["inspect".to_string(), "--json".to_string()];
    args.extend(files.iter().map(|p| p.to_string_lossy().into_owned()));
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = run(&a);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json_of(&o);
    let out = v["files"].as_array().unwrap();
    assert_eq!(out.len(), files.len());
    let channels: usize = out
        .iter()
        .map(|f| f["channels"].as_array().unwrap().len())
        .sum();
    // SOURCES.md: 225 channels across the corpus (KHR_animation_pointer ones included).
    assert!(channels >= 220, "{channels}");
    let pointers = out
        .iter()
        .flat_map(|f| f["channels"].as_array().unwrap())
        .filter(|c| c["path"] == "pointer")
        .count();
    assert!(
        pointers >= 60,
        "pointer channels are inspected too: {pointers}"
    );
    // And the table form over the corpus.
    a.iter().position(|s| *s == "--json");
    let mut t: Vec<&str> = a.clone();
    t.retain(|s| *s != "--json");
    let o = run(&t);
    assert_eq!(code(&o), 0);
}

fn parse_xml(text: &str) -> roxmltree::Document<'_> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(text, opts)
        .unwrap_or_else(|e| panic!("not well-formed: {e}"))
}

fn polylines<'a>(doc: &'a roxmltree::Document<'a>, class_prefix: &str) -> usize {
    doc.descendants()
        .filter(|n| {
            n.has_tag_name("polyline")
                && n.attribute("class")
                    .is_some_and(|c| c.starts_with(class_prefix))
        })
        .count()
}

#[test]
fn plot_writes_one_well_formed_svg_with_a_polyline_per_component() {
    let dir = tempfile::tempdir().unwrap();
    for (sel, components) in [
        ("mid/rotation", 3),
        ("root/translation", 3),
        ("mid/scale", 3),
    ] {
        let out = dir.path().join("c.svg");
        let o = run(&[
            "plot",
            &fixture("walk.gltf"),
            "--channel",
            sel,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        let doc = parse_xml(&text);
        assert!(doc.root_element().has_tag_name("svg"));
        for series in ["smooth ", "source ", "baked "] {
            assert_eq!(polylines(&doc, series), components, "{sel}: {series}");
        }
        assert!(
            text.contains(sel.split('/').next().unwrap()),
            "the title names the channel"
        );
    }
    // Weights: one per morph target.
    let out = dir.path().join("w.svg");
    let o = run(&[
        "plot",
        &fixture("morph.glb"),
        "--channel",
        "weights",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(polylines(&parse_xml(&text), "smooth "), 2);
    // A selector matching several channels is refused for an SVG, nothing written.
    let out = dir.path().join("many.svg");
    let o = run(&[
        "plot",
        &fixture("walk.gltf"),
        "--channel",
        "rotation",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 2);
    assert!(!out.exists());
}

#[test]
fn plot_html_is_one_self_contained_page_with_a_chart_per_channel() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.html");
    let o = run(&[
        "plot",
        &fixture("walk.gltf"),
        "--html",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = parse_xml(&text);
    let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
    assert_eq!(svgs, 5);
    assert_eq!(polylines(&doc, "smooth "), 5 * 3);
    for bad in ["<script", "<link", "src=\"http", "href=\"http", "url("] {
        assert!(!text.contains(bad), "no external resources: {bad}");
    }
    assert!(text.contains("BAKE ERR"), "each chart has its metrics row");
    let _ = Path::new(&out);
}
