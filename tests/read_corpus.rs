//! The reader on real assets (`../shared/corpus`): every file loads to the animations and
//! channels SOURCES.md states, its tracks agree with the independent `gltf` crate's decoding
//! (sparse accessors included), and a file read as `.gltf` or rewritten as `.glb` gives the
//! same buffers and tracks. Missing corpus: skipped, except under `CI=true`, where it fails.

mod common;

use std::path::{Path, PathBuf};

use gltf_resample::io::{accessor, glb, source::parse_asset};
use gltf_resample::{read_animations, read_asset, Interpolation};

/// The corpus folder and its `.gltf` files, or `None` (with a skip note) when it is absent.
fn corpus(test: &str) -> Option<(PathBuf, Vec<PathBuf>)> {
    let Some(dir) = common::corpus_dir() else {
        common::skip_note(&format!("{test}: ../shared/corpus not found"));
        return None;
    };
    let files = common::corpus_files()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|x| x == "gltf"))
        .collect();
    Some((dir, files))
}

/// `file -> (animations, channels)` from SOURCES.md's table.
fn stated_counts(dir: &Path) -> Vec<(String, usize, usize)> {
    let text = std::fs::read_to_string(dir.join("SOURCES.md")).unwrap();
    let mut out = Vec::new();
    for line in text
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains(".gltf"))
    {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let (a, c) = cells[4].split_once('/').unwrap();
        out.push((
            cells[1].to_string(),
            a.trim().parse().unwrap(),
            c.trim().parse().unwrap(),
        ));
    }
    out
}

#[test]
fn corpus_loads_and_matches_sources_md() {
    let Some((dir, files)) = corpus("corpus_loads_and_matches_sources_md") else {
        return;
    };
    let stated = stated_counts(&dir);
    let mut count = 0;
    for path in files {
        count += 1;
        let asset = read_asset(&path).unwrap_or_else(|e| panic!("{e}"));
        let (set, warnings) = read_animations(&asset).unwrap_or_else(|e| panic!("{e}"));
        for w in asset.warnings.iter().chain(&warnings) {
            eprintln!("{}: warning: {w}", path.display());
        }
        let name = path.file_name().unwrap().to_str().unwrap();
        let (_, anims, channels) = stated
            .iter()
            .find(|(f, _, _)| f == name)
            .unwrap_or_else(|| panic!("{name} is not in SOURCES.md"));
        assert_eq!(set.animations.len(), *anims, "{name}");
        let tracks: usize = set.animations.iter().map(|a| a.tracks.len()).sum();
        // Every corpus channel has its own sampler, so tracks = channels.
        assert_eq!(tracks, *channels, "{name}");
        for t in set.animations.iter().flat_map(|a| &a.tracks) {
            let mult = if t.interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            assert_eq!(
                t.values.len(),
                t.times.len() * t.width * mult,
                "{name} {}",
                t.place()
            );
        }
    }
    assert_eq!(count, stated.len());
}

/// The `gltf` crate as an independent decoder of the corpus's node-path channels.
#[test]
fn corpus_matches_the_gltf_crate() {
    use gltf::animation::util::ReadOutputs;
    let Some((_, files)) = corpus("corpus_matches_the_gltf_crate") else {
        return;
    };
    let mut compared = 0;
    for path in files {
        let asset = read_asset(&path).unwrap();
        // Our buffers, its accessor decoding (it has no data-URI loader without `import`).
        let buffers = &asset.buffers;
        let Ok(doc) = gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()) else {
            continue; // e.g. KHR_animation_pointer channels, which it cannot parse
        };
        let (set, _) = read_animations(&asset).unwrap();
        for anim in doc.animations() {
            let ours = &set.animations[anim.index()];
            for ch in anim.channels() {
                let r = ch.reader(|b| Some(&buffers[b.index()]));
                let track = ours
                    .tracks
                    .iter()
                    .find(|t| t.sampler == ch.sampler().index())
                    .unwrap();
                let times: Vec<f64> = r.read_inputs().unwrap().map(f64::from).collect();
                assert_eq!(track.times, times);
                let values: Vec<f64> = match r.read_outputs().unwrap() {
                    ReadOutputs::Translations(i) => i.flatten().map(f64::from).collect(),
                    ReadOutputs::Scales(i) => i.flatten().map(f64::from).collect(),
                    ReadOutputs::Rotations(i) => i.into_f32().flatten().map(f64::from).collect(),
                    ReadOutputs::MorphTargetWeights(i) => i.into_f32().map(f64::from).collect(),
                };
                assert_eq!(track.values, values, "{}", path.display());
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "compared only {compared} channels");
}

#[test]
fn sparse_accessor_of_the_corpus() {
    let Some((dir, _)) = corpus("sparse_accessor_of_the_corpus") else {
        return;
    };
    let path = dir.join("SimpleSparseAccessor.gltf");
    let asset = read_asset(&path).unwrap();
    let ours = accessor::read(&asset, 1, "test").unwrap();
    let buffers = &asset.buffers;
    let doc = gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let acc = doc.accessors().nth(1).unwrap();
    let theirs: Vec<f64> =
        gltf::accessor::Iter::<[f32; 3]>::new(acc, |b| Some(&buffers[b.index()][..]))
            .unwrap()
            .flatten()
            .map(f64::from)
            .collect();
    assert_eq!(ours.values, theirs);
    // The sparse part replaces vertices 8, 10 and 12 of a 7 × 2 grid.
    assert_eq!(&ours.values[8 * 3..9 * 3], &[1.0, 2.0, 0.0]);
    assert_eq!(&ours.values[9 * 3..10 * 3], &[2.0, 1.0, 0.0]);
    assert_eq!(&ours.values[10 * 3..11 * 3], &[3.0, 3.0, 0.0]);
    assert_eq!(&ours.values[12 * 3..13 * 3], &[5.0, 4.0, 0.0]);
    assert_eq!(&ours.values[13 * 3..14 * 3], &[6.0, 1.0, 0.0]);
}

/// Every single-buffer corpus file, rewritten as a GLB with its buffer in the BIN chunk,
/// loads to the same buffers and tracks.
#[test]
fn corpus_as_glb_matches_gltf() {
    let Some((_, files)) = corpus("corpus_as_glb_matches_gltf") else {
        return;
    };
    let mut converted = 0;
    for path in files {
        let gltf = read_asset(&path).unwrap();
        if gltf.buffers.len() != 1 {
            continue;
        }
        let mut doc = gltf.json.clone();
        doc["buffers"][0].as_object_mut().unwrap().remove("uri");
        let file = glb::build(&serde_json::to_vec(&doc).unwrap(), Some(&gltf.buffers[0]));
        let glb = parse_asset(&path.with_extension("glb"), file).unwrap();
        assert_eq!(glb.buffers, gltf.buffers);
        let a = read_animations(&gltf).unwrap().0;
        let b = read_animations(&glb).unwrap().0;
        assert_eq!(a, b, "{}", path.display());
        converted += 1;
    }
    assert!(converted >= 15, "{converted}");
}
