//! Property tests of the bake (proptest): random valid tracks — vector widths 1..8 (weights),
//! translation/scale, rotations with random signs, strictly increasing f32 times with very
//! close (a few ULPs) and very far (hundreds of seconds) keys, LINEAR / STEP / CUBICSPLINE —
//! under every `--ends`, `--overshoot`, `--rotation` and `--linear` choice.
//!
//! Properties: the bake never panics and succeeds; output times are strictly increasing f32;
//! every output has `grid × width` values; rotations are unit length (1e-6); under
//! `--overshoot clamp` a LINEAR source's smoothed values stay within its keys' range per
//! component; STEP tracks are passed through, not baked. And the writer round-trips: the
//! baked document, encoded as `.glb` and read back with `parse_asset` + `read_animations`,
//! holds exactly the baked times and values.
//!
//! The grid is kept under ~20 000 samples per case (fps lowered for very long tracks) so the
//! default 256 cases run in a few seconds.

use std::path::Path;

use base64::Engine as _;
use gltf_resample::io::source::parse_asset;
use gltf_resample::{
    bake, encode, read_animations, Animation, AnimationSet, BakeOptions, Ends, Interpolation,
    LinearMode, OutputFormat, Overshoot, RotationMode, SplineOptions, TargetPath, Track,
};
use proptest::prelude::*;
use serde_json::{json, Value};

/// Largest grid one case may produce.
const MAX_CASE_SAMPLES: f64 = 20_000.0;

/// What a random track animates.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Translation,
    Scale,
    Rotation,
    /// Morph weights with this many targets.
    Weights(usize),
}

impl Kind {
    fn width(self) -> usize {
        match self {
            Kind::Translation | Kind::Scale => 3,
            Kind::Rotation => 4,
            Kind::Weights(w) => w,
        }
    }
    fn path(self) -> TargetPath {
        match self {
            Kind::Translation => TargetPath::Translation,
            Kind::Scale => TargetPath::Scale,
            Kind::Rotation => TargetPath::Rotation,
            Kind::Weights(_) => TargetPath::Weights,
        }
    }
}

/// One random track, stored as f32 (what a file holds).
#[derive(Debug, Clone)]
struct Spec {
    kind: Kind,
    interp: Interpolation,
    times: Vec<f32>,
    /// `times × width` (×3 for CUBICSPLINE: in-tangent, value, out-tangent per key).
    values: Vec<f32>,
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        Just(Kind::Translation),
        Just(Kind::Scale),
        Just(Kind::Rotation),
        (1usize..=8).prop_map(Kind::Weights),
    ]
}

fn interpolation() -> impl Strategy<Value = Interpolation> {
    prop_oneof![
        3 => Just(Interpolation::Linear),
        1 => Just(Interpolation::Step),
        2 => Just(Interpolation::CubicSpline),
    ]
}

/// A gap between keys: a few ULPs, an ordinary step, or a very long pause.
#[derive(Debug, Clone, Copy)]
enum Gap {
    Ulps(u32),
    Seconds(f32),
}

fn gap() -> impl Strategy<Value = Gap> {
    prop_oneof![
        1 => (1u32..4).prop_map(Gap::Ulps),
        6 => (0.005f32..2.0).prop_map(Gap::Seconds),
        1 => (10.0f32..300.0).prop_map(Gap::Seconds),
    ]
}

/// Strictly increasing, finite, non-negative f32 times from a start and gaps.
fn times_from(start: f32, gaps: &[Gap]) -> Vec<f32> {
    let mut t = vec![start];
    for g in gaps {
        let prev = *t.last().unwrap_or(&start);
        let next = match *g {
            Gap::Ulps(k) => f32::from_bits(prev.to_bits() + k),
            Gap::Seconds(s) => prev + s,
        };
        // A gap of seconds can round to nothing far from 0: step one ULP instead.
        t.push(if next > prev {
            next
        } else {
            f32::from_bits(prev.to_bits() + 1)
        });
    }
    t
}

/// A unit quaternion (in f32) from four numbers, with the sign chosen by `flip`.
fn unit_quat(c: [f32; 4], flip: bool) -> [f32; 4] {
    let n = c.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>().sqrt();
    let s = if flip { -1.0 } else { 1.0 };
    c.map(|x| (s * f64::from(x) / n) as f32)
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        kind(),
        interpolation(),
        prop_oneof![Just(0.0f32), 0.0f32..10.0],
        prop::collection::vec(gap(), 1..8),
    )
        .prop_flat_map(|(kind, interp, start, gaps)| {
            let times = times_from(start, &gaps);
            let n = times.len();
            let per = if interp == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            let w = kind.width();
            let comps = prop::collection::vec(-100.0f32..100.0, n * per * w);
            // Rotation keys: four numbers away from zero, and a sign, per key.
            let quats = prop::collection::vec(
                (
                    prop::array::uniform4(-1.0f32..1.0).prop_filter("not near zero", |c| {
                        c.iter().map(|x| x * x).sum::<f32>() > 0.05
                    }),
                    any::<bool>(),
                ),
                n,
            );
            (Just(kind), Just(interp), Just(times), comps, quats)
        })
        .prop_map(|(kind, interp, times, mut values, quats)| {
            if kind == Kind::Rotation {
                let per = if interp == Interpolation::CubicSpline {
                    3
                } else {
                    1
                };
                let slot = if per == 3 { 1 } else { 0 };
                for (k, (c, flip)) in quats.iter().enumerate() {
                    let q = unit_quat(*c, *flip);
                    let at = (k * per + slot) * 4;
                    values[at..at + 4].copy_from_slice(&q);
                }
                if per == 3 {
                    // Tangents of a rotation: keep them small.
                    for (i, v) in values.iter_mut().enumerate() {
                        if (i / 4) % 3 != 1 {
                            *v /= 100.0;
                        }
                    }
                }
            }
            Spec {
                kind,
                interp,
                times,
                values,
            }
        })
}

fn options() -> impl Strategy<Value = BakeOptions> {
    (
        prop_oneof![
            Just(Ends::Reflect),
            Just(Ends::Natural),
            Just(Ends::Zero),
            Just(Ends::Loop)
        ],
        prop_oneof![Just(Overshoot::Clamp), Just(Overshoot::Allow)],
        prop_oneof![Just(RotationMode::Log), Just(RotationMode::Componentwise)],
        prop_oneof![Just(LinearMode::Smooth), Just(LinearMode::Keep)],
        prop_oneof![Just(1.0), Just(24.0), Just(30.0), Just(60.0), Just(1000.0)],
    )
        .prop_map(|(ends, overshoot, rotation, linear, fps)| {
            let spline = SplineOptions::default()
                .with_ends(ends)
                .with_overshoot(overshoot)
                .with_rotation(rotation)
                .with_linear(linear);
            BakeOptions::default().with_spline(spline).with_fps(fps)
        })
}

/// `opts` with the fps lowered so the track's grid stays small.
fn bounded(spec: &Spec, mut opts: BakeOptions) -> BakeOptions {
    let span = f64::from(*spec.times.last().unwrap_or(&0.0)) - f64::from(spec.times[0]);
    let gltf_resample::Fps::Rate(fps) = opts.fps else {
        return opts;
    };
    if span * fps > MAX_CASE_SAMPLES {
        opts = opts.with_fps(MAX_CASE_SAMPLES / span);
    }
    opts
}

fn track(spec: &Spec) -> Track {
    Track {
        animation: 0,
        channel: 0,
        sampler: 0,
        node: Some(0),
        path: spec.kind.path(),
        interpolation: spec.interp,
        times: spec.times.iter().map(|&t| f64::from(t)).collect(),
        width: spec.kind.width(),
        values: spec.values.iter().map(|&v| f64::from(v)).collect(),
    }
}

fn set_of(spec: &Spec) -> AnimationSet {
    AnimationSet {
        animations: vec![Animation {
            index: 0,
            name: None,
            tracks: vec![track(spec)],
        }],
    }
}

fn le_bytes(xs: &[f32]) -> Vec<u8> {
    xs.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A one-node, one-channel document holding `spec`, its buffer a data: URI.
fn document(spec: &Spec) -> Vec<u8> {
    let n = spec.times.len();
    let mut bin = le_bytes(&spec.times);
    let out_offset = bin.len();
    bin.extend(le_bytes(&spec.values));
    let (ty, count) = match spec.kind {
        Kind::Weights(_) => ("SCALAR", spec.values.len()),
        Kind::Rotation => ("VEC4", spec.values.len() / 4),
        _ => ("VEC3", spec.values.len() / 3),
    };
    let mut node = json!({});
    let mut meshes = json!([]);
    if let Kind::Weights(targets) = spec.kind {
        node = json!({"mesh": 0});
        let targets: Vec<Value> = (0..targets).map(|_| json!({})).collect();
        meshes = json!([{"primitives": [{"attributes": {}, "targets": targets}]}]);
    }
    let path = spec.kind.path().as_gltf().to_string();
    let doc = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [node],
        "meshes": meshes,
        "buffers": [{
            "byteLength": bin.len(),
            "uri": format!(
                "data:application/octet-stream;base64,{}",
                base64::engine::general_purpose::STANDARD.encode(&bin)
            ),
        }],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 4 * n},
            {"buffer": 0, "byteOffset": out_offset, "byteLength": bin.len() - out_offset},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "SCALAR",
             "min": [spec.times[0]], "max": [spec.times[n - 1]]},
            {"bufferView": 1, "componentType": 5126, "count": count, "type": ty},
        ],
        "animations": [{
            "channels": [{"sampler": 0, "target": {"node": 0, "path": path}}],
            "samplers": [{"input": 0, "output": 1, "interpolation": spec.interp.as_gltf()}],
        }],
    });
    serde_json::to_vec(&doc).expect("serialize")
}

/// Per-component range of a track's key values (not CUBICSPLINE tangents).
fn key_ranges(t: &Track) -> Vec<(f64, f64)> {
    let mut r = vec![(f64::INFINITY, f64::NEG_INFINITY); t.width];
    for k in 0..t.len() {
        for (c, v) in t.key(k).iter().enumerate() {
            r[c] = (r[c].0.min(*v), r[c].1.max(*v));
        }
    }
    r
}

proptest! {
    // Default case count (256, or PROPTEST_CASES); no regression file (failures print the
    // minimal input, which belongs in a named test).
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn bake_keeps_its_promises(spec in spec(), opts in options()) {
        let opts = bounded(&spec, opts);
        let set = set_of(&spec);
        let baked = match bake(&set, &opts) {
            Ok(b) => b,
            // Plain tangents may overshoot past f32 between keys a few ULPs apart: the one
            // refusal a valid track may get, and only without clamping.
            Err(e) if opts.spline.overshoot == Overshoot::Allow
                && e.message.contains("not finite") => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("bake refused a valid track: {e}"))),
        };
        if spec.interp == Interpolation::Step {
            prop_assert!(baked.animations.is_empty(), "a STEP track must be passed through");
            return Ok(());
        }
        prop_assert_eq!(baked.animations.len(), 1);
        let a = &baked.animations[0];
        prop_assert!(!a.times.is_empty());
        prop_assert!(
            a.times.windows(2).all(|p| p[0] < p[1]),
            "times not strictly increasing: {:?}", a.times
        );
        prop_assert_eq!(a.samplers.len(), 1);
        let s = &a.samplers[0];
        let w = spec.kind.width();
        prop_assert_eq!(s.width, w);
        prop_assert_eq!(s.values.len(), a.times.len() * w);
        prop_assert!(s.values.iter().all(|v| v.is_finite()), "non-finite output");
        if spec.kind == Kind::Rotation {
            for (i, q) in s.values.chunks(4).enumerate() {
                let n = q.iter().map(|c| f64::from(*c).powi(2)).sum::<f64>().sqrt();
                prop_assert!((n - 1.0).abs() <= 1e-6, "sample {i} has length {n}: {q:?}");
            }
        } else if spec.interp == Interpolation::Linear && opts.spline.overshoot == Overshoot::Clamp {
            let ranges = key_ranges(&track(&spec));
            for (i, sample) in s.values.chunks(w).enumerate() {
                for (c, v) in sample.iter().enumerate() {
                    let (lo, hi) = ranges[c];
                    let tol = 1e-5 * (1.0 + lo.abs().max(hi.abs()));
                    let v = f64::from(*v);
                    prop_assert!(
                        v >= lo - tol && v <= hi + tol,
                        "sample {i} component {c} = {v} outside the keys' range [{lo}, {hi}]"
                    );
                }
            }
        }
    }

    #[test]
    fn written_bake_reads_back_exactly(spec in spec(), opts in options()) {
        let opts = bounded(&spec, opts);
        let dir = tempfile::tempdir().expect("tempdir");
        let asset = parse_asset(&dir.path().join("in.gltf"), document(&spec));
        prop_assert!(asset.is_ok(), "the document is refused: {:?}", asset.err());
        let asset = asset.unwrap();
        let (set, _) = read_animations(&asset).expect("read tracks");
        prop_assert_eq!(&set, &set_of(&spec), "the loaded track is not the spec");
        let baked = match bake(&set, &opts) {
            Ok(b) => b,
            Err(e) if opts.spline.overshoot == Overshoot::Allow
                && e.message.contains("not finite") => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("bake refused a valid track: {e}"))),
        };
        let out = dir.path().join("out.glb");
        let encoded = encode(&asset, &baked.animations, &out, OutputFormat::Glb).expect("encode");
        let (path, bytes) = &encoded.files[0];
        prop_assert_eq!(path.as_path(), out.as_path());
        let back = parse_asset(Path::new(&out), bytes.to_vec()).expect("parse the output");
        let (back_set, _) = read_animations(&back).expect("read the output's tracks");
        let t = &back_set.animations[0].tracks[0];
        match baked.animations.first() {
            None => {
                // STEP: the original sampler survives as it was.
                prop_assert_eq!(t, &track(&spec));
            }
            Some(a) => {
                let s = &a.samplers[0];
                prop_assert_eq!(t.interpolation, Interpolation::Linear);
                prop_assert_eq!(t.width, s.width);
                let times: Vec<f64> = a.times.iter().map(|&x| f64::from(x)).collect();
                let values: Vec<f64> = s.values.iter().map(|&x| f64::from(x)).collect();
                prop_assert_eq!(&t.times, &times);
                prop_assert_eq!(&t.values, &values);
            }
        }
    }
}

/// Found by `bake_keeps_its_promises`: keys 1e-45 s apart with plain tangents overshoot past
/// f32's range. The bake refuses that with a placed error (it used to hand the writer
/// infinities); clamped tangents stay finite and in range.
#[test]
fn keys_a_denormal_apart_overshoot_refused_not_infinite() {
    let spec = Spec {
        kind: Kind::Translation,
        interp: Interpolation::Linear,
        times: vec![0.0, 1e-45, 0.769_477_84],
        values: vec![0.0, 0.0, 0.0, 0.0, 0.0, 66.0016, 0.0, 0.0, 0.0],
    };
    let mut opts = BakeOptions::default();
    opts.spline.overshoot = Overshoot::Allow;
    let e = bake(&set_of(&spec), &opts).expect_err("must be refused");
    assert_eq!(e.place, "animations[0].samplers[0]");
    assert!(e.message.contains("not finite"), "{e}");
    opts.spline.overshoot = Overshoot::Clamp;
    let b = bake(&set_of(&spec), &opts).expect("clamped bake");
    assert!(b.animations[0].samplers[0]
        .values
        .iter()
        .all(|v| v.is_finite() && (0.0..=66.0017).contains(v)));
}
