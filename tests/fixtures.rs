//! Owns the guarantees about `fixtures/`: the checked-in files are exactly what
//! `examples/make_fixtures.rs` generates, each passes the Khronos glTF-Validator with 0 errors
//! and 0 warnings, and each has the features the README table promises (read back with the
//! independent `gltf` crate).

mod common;

#[allow(dead_code)] // its `main` and `write` are for `cargo run --example make_fixtures`
#[path = "../examples/make_fixtures.rs"]
mod make_fixtures;

use base64::Engine as _;
use gltf::animation::util::ReadOutputs;
use gltf::animation::{Interpolation, Property};
use std::path::{Path, PathBuf};

const MODELS: [&str; 5] = [
    "walk.gltf",
    "morph.glb",
    "cubic.gltf",
    "mixed.gltf",
    "pointers.gltf",
];

fn fixture(name: &str) -> PathBuf {
    common::fixtures_dir().join(name)
}

#[test]
fn checked_in_fixtures_match_the_generator() {
    for (name, bytes) in make_fixtures::generate() {
        let path = fixture(name);
        let on_disk = std::fs::read(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run `cargo run --example make_fixtures`)",
                path.display()
            )
        });
        assert!(
            on_disk == bytes,
            "{} differs from what examples/make_fixtures.rs generates; rerun \
             `cargo run --example make_fixtures` and commit the result",
            path.display()
        );
    }
}

#[test]
fn generator_is_deterministic() {
    assert_eq!(make_fixtures::generate(), make_fixtures::generate());
}

#[test]
fn fixtures_are_validator_clean() {
    if !common::validator_available() {
        return;
    }
    let paths: Vec<PathBuf> = MODELS.iter().map(|m| fixture(m)).collect();
    let refs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
    for report in common::validate(&refs) {
        common::assert_clean(&report);
    }
}

/// A parsed fixture with its buffers' bytes.
struct Loaded {
    doc: gltf::Document,
    buffers: Vec<Vec<u8>>,
}

fn load(name: &str) -> Loaded {
    let path = fixture(name);
    let bytes = std::fs::read(&path).unwrap();
    let gltf::Gltf { document, mut blob } = gltf::Gltf::from_slice(&bytes)
        .unwrap_or_else(|e| panic!("gltf crate rejects {}: {e}", path.display()));
    let buffers = document
        .buffers()
        .map(|b| match b.source() {
            gltf::buffer::Source::Bin => blob.take().expect("GLB BIN chunk"),
            gltf::buffer::Source::Uri(uri) => {
                if let Some(rest) = uri.strip_prefix("data:") {
                    let b64 = rest.split_once(";base64,").expect("base64 data URI").1;
                    base64::engine::general_purpose::STANDARD
                        .decode(b64)
                        .unwrap()
                } else {
                    std::fs::read(path.parent().unwrap().join(uri)).unwrap()
                }
            }
        })
        .collect();
    Loaded {
        doc: document,
        buffers,
    }
}

/// (path, interpolation, inputs, rotation outputs if any) of one channel.
type Chan = (Property, Interpolation, Vec<f32>, Vec<[f32; 4]>);

/// Every channel of `anim`.
fn channels(l: &Loaded, anim: &str) -> Vec<Chan> {
    let a = l
        .doc
        .animations()
        .find(|a| a.name() == Some(anim))
        .unwrap_or_else(|| panic!("no animation {anim}"));
    a.channels()
        .map(|c| {
            let r = c.reader(|b| Some(&l.buffers[b.index()]));
            let times: Vec<f32> = r.read_inputs().unwrap().collect();
            let rots = match r.read_outputs().unwrap() {
                ReadOutputs::Rotations(q) => q.into_f32().collect(),
                _ => Vec::new(),
            };
            (
                c.target().property(),
                c.sampler().interpolation(),
                times,
                rots,
            )
        })
        .collect()
}

fn assert_times_and_rotations(name: &str, chans: &[Chan]) {
    for (prop, interp, times, rots) in chans {
        assert!(times.len() >= 2, "{name} {prop:?}: {} keys", times.len());
        assert!(
            times.windows(2).all(|w| w[0] < w[1]),
            "{name} {prop:?}: times not strictly increasing: {times:?}"
        );
        let values: Vec<[f32; 4]> = if *interp == Interpolation::CubicSpline {
            rots.chunks(3).map(|k| k[1]).collect()
        } else {
            rots.clone()
        };
        for q in values {
            let len = q.iter().map(|x| x * x).sum::<f32>().sqrt();
            assert!((len - 1.0).abs() < 1e-6, "{name}: non-unit rotation {q:?}");
        }
    }
}

#[test]
fn walk_is_a_skinned_chain_with_sign_flipped_rotations() {
    let l = load("walk.gltf");
    let skin = l.doc.skins().next().expect("a skin");
    assert_eq!(skin.joints().count(), 3);
    assert!(skin.inverse_bind_matrices().is_some());
    let prim = l.doc.meshes().next().unwrap().primitives().next().unwrap();
    let r = prim.reader(|b| Some(&l.buffers[b.index()]));
    assert!(r.read_joints(0).is_some());
    for w in r.read_weights(0).unwrap().into_f32() {
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "weights {w:?}");
    }

    let chans = channels(&l, "walk");
    assert_times_and_rotations("walk", &chans);
    assert!(chans.iter().all(|c| c.1 == Interpolation::Linear));
    let rotations: Vec<&Vec<[f32; 4]>> = chans
        .iter()
        .filter(|c| c.0 == Property::Rotation)
        .map(|c| &c.3)
        .collect();
    assert_eq!(rotations.len(), 3, "a rotation track per joint");
    for q in rotations {
        let dot = |a: &[f32; 4], b: &[f32; 4]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f32>();
        assert!(
            q.windows(2).any(|w| dot(&w[0], &w[1]) < 0.0),
            "each rotation track stores a hemisphere flip"
        );
    }
    assert!(chans.iter().any(|c| c.0 == Property::Scale));
    let t = chans.iter().find(|c| c.0 == Property::Translation).unwrap();
    let steps: Vec<f32> = t.2.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps.iter().any(|s| *s != steps[0]), "non-uniform times");
}

#[test]
fn morph_is_a_glb_with_two_targets_weights_and_step() {
    let bytes = std::fs::read(fixture("morph.glb")).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    let l = load("morph.glb");
    let prim = l.doc.meshes().next().unwrap().primitives().next().unwrap();
    assert_eq!(prim.morph_targets().count(), 2);
    let chans = channels(&l, "morph");
    assert_times_and_rotations("morph", &chans);
    assert!(chans
        .iter()
        .any(|c| c.0 == Property::MorphTargetWeights && c.1 == Interpolation::Linear));
    assert!(chans
        .iter()
        .any(|c| c.0 == Property::Translation && c.1 == Interpolation::Step));
}

#[test]
fn cubic_has_cubicspline_trs_and_a_step_animation() {
    let l = load("cubic.gltf");
    let chans = channels(&l, "cubic");
    assert_times_and_rotations("cubic", &chans);
    for p in [Property::Translation, Property::Rotation, Property::Scale] {
        assert!(chans
            .iter()
            .any(|c| c.0 == p && c.1 == Interpolation::CubicSpline));
    }
    let step = channels(&l, "step");
    assert_times_and_rotations("step", &step);
    assert!(step.iter().all(|c| c.1 == Interpolation::Step));
}

#[test]
fn mixed_has_all_interpolations_extras_extension_camera_material_image() {
    let l = load("mixed.gltf");
    let chans = channels(&l, "mixed");
    assert_times_and_rotations("mixed", &chans);
    for i in [
        Interpolation::Linear,
        Interpolation::Step,
        Interpolation::CubicSpline,
    ] {
        assert!(chans.iter().any(|c| c.1 == i), "{i:?}");
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fixture("mixed.gltf")).unwrap()).unwrap();
    assert_eq!(json["extensionsUsed"][0], "EXT_unknown_example");
    assert!(json.get("extensionsRequired").is_none());
    for ptr in [
        "/extensions/EXT_unknown_example",
        "/nodes/0/extensions/EXT_unknown_example",
        "/meshes/0/extensions/EXT_unknown_example",
        "/materials/0/extensions/EXT_unknown_example",
        "/animations/0/extensions/EXT_unknown_example",
        "/nodes/0/extras",
        "/animations/0/extras",
    ] {
        assert!(json.pointer(ptr).is_some(), "missing {ptr}");
    }
    assert_eq!(l.doc.cameras().count(), 1);
    assert_eq!(l.doc.materials().count(), 1);
    let uri = json["images"][0]["uri"].as_str().unwrap();
    assert!(uri.starts_with("data:image/png;base64,"));
}
