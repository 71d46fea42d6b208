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

// ---- inspect and plot measure the curve the bake writes (the range clamp included) ----

/// `gltf-resample ARGS...` that must succeed: its stdout.
fn run_ok(args: &[std::ffi::OsString]) -> Vec<u8> {
    let out = Command::new(common::bin()).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// `words` as arguments, with `input` after the first.
fn cli(words: &[&str], input: &Path) -> Vec<std::ffi::OsString> {
    let mut args: Vec<std::ffi::OsString> = words.iter().map(|w| w.into()).collect();
    args.insert(1.min(args.len()), input.into());
    args
}

/// `inspect --json` of the one channel whose pointer contains `sel`, with `extra` options.
fn inspect_channel(input: &Path, sel: &str, extra: &[&str]) -> Value {
    let mut words = vec!["inspect", "--json", "--channel", sel];
    words.extend(extra);
    let doc: Value = serde_json::from_slice(&run_ok(&cli(&words, input))).unwrap();
    let channels = doc["files"][0]["channels"].as_array().unwrap().clone();
    assert_eq!(channels.len(), 1, "{sel}: {channels:?}");
    channels[0].clone()
}

/// The track of the channel whose pointer contains `sel`.
fn pointer_track(input: &Path, sel: &str) -> gltf_resample::Track {
    let asset = read_asset(input).unwrap();
    let (set, _) = read_animations(&asset).unwrap();
    set.animations
        .into_iter()
        .flat_map(|a| a.tracks)
        .find(|t| matches!(&t.path, TargetPath::Pointer(p) if p.contains(sel)))
        .unwrap()
}

/// Dense evaluation, independent of inspect's closed forms: the largest distance between what
/// an engine plays (lerp of the baked samples) and the smooth curve clamped to `[0, 1]` per
/// component, at `STEPS` points per grid interval. A lower bound of the true largest error;
/// with the curve's velocity below 10 units/s it is within `10 h / STEPS / 2` of it.
fn dense_error(
    track: &gltf_resample::Track,
    spline: &gltf_resample::SplineOptions,
    times: &[f32],
    values: &[f32],
) -> f64 {
    const STEPS: usize = 2000;
    let w = track.width;
    let (curve, _) = gltf_resample::spline::curve(track, spline).unwrap();
    let mut p = vec![0.0; w];
    let mut worst = 0.0f64;
    for k in 0..times.len() - 1 {
        let (ta, tb) = (f64::from(times[k]), f64::from(times[k + 1]));
        for j in 0..=STEPS {
            let u = j as f64 / STEPS as f64;
            let t = ta + u * (tb - ta);
            curve.sample_clamped(t, &mut p);
            let e: f64 = (0..w)
                .map(|c| {
                    let a = f64::from(values[k * w + c]);
                    let b = f64::from(values[(k + 1) * w + c]);
                    let d = a + u * (b - a) - p[c].clamp(0.0, 1.0);
                    d * d
                })
                .sum();
            worst = worst.max(e.sqrt());
        }
    }
    worst
}

/// The baked grid and values of the channel whose pointer contains `sel` in a bake of
/// `input` with `extra` options.
fn baked_channel(input: &Path, out: &Path, sel: &str, extra: &[&str]) -> (Vec<f32>, Vec<f32>) {
    bake(input, out, extra);
    let o = Out::read(out);
    let ch = o.doc["animations"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| {
            c["target"]["extensions"]["KHR_animation_pointer"]["pointer"]
                .as_str()
                .is_some_and(|p| p.contains(sel))
        })
        .unwrap()
        .clone();
    let s = &o.doc["animations"][0]["samplers"][ch["sampler"].as_u64().unwrap() as usize];
    assert_eq!(s["interpolation"], "LINEAR", "{sel}");
    let (times, _) = o.floats(s["input"].as_u64().unwrap());
    let (values, _) = o.floats(s["output"].as_u64().unwrap());
    (times, values)
}

/// The y values of the SVG polylines of class `smooth` and `baked`, in the chart's units (the
/// y axis labels give the scale).
fn drawn_values(svg: &str) -> Vec<f64> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    // (value, pixel) of each y axis label: the label's baseline is 4 px below its grid line.
    let ticks: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("axis y"))
        .flat_map(|g| g.children().filter(|c| c.is_element()))
        .map(|t| {
            let v: f64 = t.text().unwrap().parse().unwrap();
            let y: f64 = t.attribute("y").unwrap().parse().unwrap();
            (v, y - 4.0)
        })
        .collect();
    assert!(ticks.len() >= 2, "{ticks:?}");
    let ((v0, p0), (v1, p1)) = (ticks[0], ticks[ticks.len() - 1]);
    let mut out = Vec::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let class = n.attribute("class").unwrap_or("");
        if !(class.starts_with("smooth") || class.starts_with("baked")) {
            continue;
        }
        for pt in n.attribute("points").unwrap().split_whitespace() {
            let y: f64 = pt.split(',').nth(1).unwrap().parse().unwrap();
            out.push(v0 + (y - p0) * (v1 - v0) / (p1 - p0));
        }
    }
    out
}

/// `inspect --json --overshoot FLAG` of the channel `sel` of `input` against a bake with the
/// same flag into `out`: every `VALUES` component and every baked sample within [0, 1], and
/// inspect's bake error the one [`dense_error`] finds (a lower bound within
/// 10 u/s · (1/30 s) / 2000 / 2 ≈ 1e-4 of the exact value; both see the same f32 samples to
/// ~1e-7). The channel's JSON.
fn check_written(input: &Path, out: &Path, sel: &str, overshoot: Overshoot, flag: &str) -> Value {
    let track = pointer_track(input, sel);
    let mut spline = gltf_resample::SplineOptions::default();
    spline.overshoot = overshoot;
    let ch = inspect_channel(input, sel, &["--overshoot", flag]);
    for v in ["value_min", "value_max"] {
        for (c, x) in ch[v].as_array().unwrap().iter().enumerate() {
            let x = x.as_f64().unwrap();
            assert!((0.0..=1.0).contains(&x), "{flag}: {v}[{c}] {x}");
        }
    }
    let (times, values) = baked_channel(input, out, sel, &["--overshoot", flag]);
    assert!(values.iter().all(|v| (0.0..=1.0).contains(v)), "{flag}");
    let dense = dense_error(&track, &spline, &times, &values);
    let exact = ch["bake"]["max_error"].as_f64().unwrap();
    assert!(
        dense <= exact + 1e-6 && exact - dense < 1e-4,
        "{flag}: inspect says {exact}, the dense check finds {dense}"
    );
    ch
}

/// The fixture's LINEAR metallic factor: plain Catmull-Rom (`--overshoot allow`) overshoots
/// its [0, 1] at the hold, and the bake writes the curve clamped to it. `inspect` measures
/// that written curve: its values within [0, 1], its bake error the one an independent dense
/// evaluation of lerp(baked samples) against clamp(curve) finds, at `--fps` and at the
/// `MIN FPS` it names; `plot` draws it within [0, 1]. Under `--overshoot clamp` the curve
/// stays inside and nothing is clamped.
#[test]
fn inspect_and_plot_measure_the_clamped_metallic_factor() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::fixtures_dir().join("pointers.gltf");
    let sel = "metallicFactor";
    let track = pointer_track(&input, sel);
    for (flag, overshoot) in [("allow", Overshoot::Allow), ("clamp", Overshoot::Clamp)] {
        let mut spline = gltf_resample::SplineOptions::default();
        spline.overshoot = overshoot;
        let out = dir.path().join(format!("m_{flag}.gltf"));
        let ch = check_written(&input, &out, sel, overshoot, flag);
        // The keys span [0, 1] exactly: the written curve never leaves it.
        assert_eq!(ch["smooth"]["overshoot"], 0.0, "{flag}: {ch}");
        let clamped = ch["smooth"].get("range_kink").is_some();
        assert_eq!(clamped, overshoot == Overshoot::Allow, "{flag}: {ch}");
        // MIN FPS: a bake at that rate is within the tolerance, by the same check.
        let min_fps = ch["bake"]["min_fps"].as_u64().unwrap().to_string();
        let tol = ch["bake"]["tolerance"].as_f64().unwrap();
        let out = dir.path().join(format!("m_{flag}_min.gltf"));
        let extra = ["--overshoot", flag, "--fps", &min_fps];
        let (times, values) = baked_channel(&input, &out, sel, &extra);
        let at_min = dense_error(&track, &spline, &times, &values);
        assert!(at_min <= tol + 1e-6, "{flag}: {at_min} at {min_fps} fps");
        // plot draws the curve and the samples within the range (2-decimal pixels: 1e-4).
        let words = ["plot", "--channel", sel, "--overshoot", flag, "-o", "-"];
        let svg = String::from_utf8(run_ok(&cli(&words, &input))).unwrap();
        let drawn = drawn_values(&svg);
        assert!(drawn.len() > 100, "{flag}: {} points", drawn.len());
        let (lo, hi) = drawn
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        assert!(lo >= -1e-4 && hi <= 1.0 + 1e-4, "{flag}: drawn {lo}..{hi}");
    }
}

/// A CUBICSPLINE base color made here whose stored tangents swing it out of [0, 1] (one
/// component above, one below): `--overshoot` does not limit stored tangents, so the bake
/// clamps it under either mode, and `inspect` measures the clamped curve under either.
#[test]
fn inspect_measures_a_cubicspline_base_color_clamped_to_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let times = [0.0f32, 1.0, 2.0];
    // Per key: in-tangent, value, out-tangent (VEC4 each).
    let keys: [[[f32; 4]; 3]; 3] = [
        [[0.0; 4], [0.5, 0.6, 0.2, 1.0], [3.0, -2.5, 0.0, 0.0]],
        [
            [0.0, 0.0, 0.5, 0.0],
            [0.9, 0.2, 0.7, 1.0],
            [1.5, -1.0, 0.5, 0.0],
        ],
        [[-2.0, 2.0, 0.0, 0.0], [0.4, 0.3, 0.9, 1.0], [0.0; 4]],
    ];
    let mut bin: Vec<u8> = times.iter().flat_map(|t| t.to_le_bytes()).collect();
    for k in &keys {
        for e in k {
            bin.extend(e.iter().flat_map(|v| v.to_le_bytes()));
        }
    }
    std::fs::write(dir.path().join("c.bin"), &bin).unwrap();
    let doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_animation_pointer"],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.6, 0.2, 1.0]}}],
        "buffers": [{"uri": "c.bin", "byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 12},
            {"buffer": 0, "byteOffset": 12, "byteLength": 144}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR",
             "min": [0.0], "max": [2.0]},
            {"bufferView": 1, "componentType": 5126, "count": 9, "type": "VEC4"}
        ],
        "animations": [{
            "samplers": [{"input": 0, "output": 1, "interpolation": "CUBICSPLINE"}],
            "channels": [{"sampler": 0, "target": {"path": "pointer", "extensions": {
                "KHR_animation_pointer": {
                    "pointer": "/materials/0/pbrMetallicRoughness/baseColorFactor"}}}}]
        }]
    });
    let input = dir.path().join("c.gltf");
    std::fs::write(&input, serde_json::to_vec_pretty(&doc).unwrap()).unwrap();
    let sel = "baseColorFactor";
    let track = pointer_track(&input, sel);
    let spline = gltf_resample::SplineOptions::default();
    // The smooth curve itself leaves [0, 1] (else this test would prove nothing).
    let (curve, _) = gltf_resample::spline::curve(&track, &spline).unwrap();
    let mut p = [0.0; 4];
    let mut reach = (f64::INFINITY, f64::NEG_INFINITY);
    for j in 0..=2000 {
        curve.sample_clamped(j as f64 * 1e-3, &mut p);
        reach = (reach.0.min(p[0].min(p[1])), reach.1.max(p[0].max(p[1])));
    }
    assert!(reach.0 < -0.05 && reach.1 > 1.05, "{reach:?}");
    let mut seen = Vec::new();
    for (flag, overshoot) in [("allow", Overshoot::Allow), ("clamp", Overshoot::Clamp)] {
        let out = dir.path().join(format!("c_{flag}.gltf"));
        let ch = check_written(&input, &out, sel, overshoot, flag);
        assert!(ch["smooth"]["range_kink"].as_f64().unwrap() > 0.0, "{ch}");
        if common::validator_available() {
            let report = common::validate_one(&out);
            assert!(report.is_clean(), "{report}");
        }
        seen.push((ch["bake"].clone(), ch["smooth"].clone()));
    }
    // A stored curve is the same under either --overshoot: so is what inspect measures.
    assert_eq!(seen[0], seen[1]);
}
