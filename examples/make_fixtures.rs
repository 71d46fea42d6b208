//! Owns: the project's own test assets in `fixtures/` — writes them deterministically.
//!
//!     cargo run --example make_fixtures            # writes into fixtures/
//!     cargo run --example make_fixtures -- DIR     # writes into DIR (tests compare)
//!
//! Uses only serde_json, base64 and std. What each file holds is in `fixtures/README.md`;
//! every file must pass the Khronos glTF-Validator with 0 errors and 0 warnings
//! (`tests/fixtures.rs` checks that, and that the checked-in files match [`generate`]).
//!
//! Conventions kept throughout: all binary data little-endian, every bufferView 4-byte
//! aligned; mesh data bufferViews carry a `target`, animation/skin data ones don't; POSITION
//! and animation-input accessors carry exact min/max (the f32 values, widened); key times are
//! strictly increasing f32; rotation values are unit quaternions after f32 rounding.

use base64::Engine as _;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_BYTE: u32 = 5121;
const UNSIGNED_SHORT: u32 = 5123;

/// Accumulates one buffer plus its bufferViews and accessors.
#[derive(Default)]
struct Buf {
    bytes: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Buf {
    fn view(&mut self, data: &[u8], target: Option<u32>) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let mut v = json!({
            "buffer": 0,
            "byteOffset": self.bytes.len(),
            "byteLength": data.len(),
        });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bytes.extend_from_slice(data);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A float accessor of `ty` ("SCALAR", "VEC3", ...) over `data`, with min/max if asked.
    fn floats(&mut self, data: &[f32], ty: &str, target: Option<u32>, min_max: bool) -> usize {
        let n = components(ty);
        assert_eq!(data.len() % n, 0, "{ty} data length");
        let raw: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&raw, target);
        let mut a = json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": data.len() / n,
            "type": ty,
        });
        if min_max {
            let (min, max) = bounds(data, n);
            a["min"] = json!(min);
            a["max"] = json!(max);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// Key times: strictly increasing after f32 rounding, always with min/max.
    fn times(&mut self, t: &[f32]) -> usize {
        assert!(
            t.windows(2).all(|w| w[0] < w[1]),
            "times must increase: {t:?}"
        );
        self.floats(t, "SCALAR", None, true)
    }

    fn indices(&mut self, idx: &[u16]) -> usize {
        let raw: Vec<u8> = idx.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&raw, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_SHORT,
            "count": idx.len(),
            "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }

    fn joints(&mut self, j: &[[u8; 4]]) -> usize {
        let raw: Vec<u8> = j.iter().flatten().copied().collect();
        let view = self.view(&raw, Some(ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_BYTE,
            "count": j.len(),
            "type": "VEC4",
        }));
        self.accessors.len() - 1
    }

    fn padded(&self) -> Vec<u8> {
        let mut b = self.bytes.clone();
        while !b.len().is_multiple_of(4) {
            b.push(0);
        }
        b
    }

    /// Moves views/accessors into `doc` with one buffer of the given `uri` (None: GLB).
    fn finish(self, doc: &mut Value, uri: Option<String>) -> Vec<u8> {
        let bytes = self.padded();
        let mut buffer = json!({ "byteLength": bytes.len() });
        if let Some(u) = uri {
            buffer["uri"] = json!(u);
        }
        doc["buffers"] = json!([buffer]);
        doc["bufferViews"] = Value::Array(self.views);
        doc["accessors"] = Value::Array(self.accessors);
        bytes
    }
}

fn components(ty: &str) -> usize {
    match ty {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        _ => panic!("type {ty}"),
    }
}

fn bounds(data: &[f32], n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut min = vec![f64::INFINITY; n];
    let mut max = vec![f64::NEG_INFINITY; n];
    for chunk in data.chunks(n) {
        for (i, &x) in chunk.iter().enumerate() {
            min[i] = min[i].min(f64::from(x));
            max[i] = max[i].max(f64::from(x));
        }
    }
    (min, max)
}

fn flat<const N: usize>(v: &[[f32; N]]) -> Vec<f32> {
    v.iter().flatten().copied().collect()
}

/// Unit quaternion [x, y, z, w] for `angle` radians about `axis`, normalized in f64 and then
/// once more after rounding to f32 so the stored value is as unit as f32 allows.
fn quat(axis: [f64; 3], angle: f64) -> [f32; 4] {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let (s, c) = (angle / 2.0).sin_cos();
    let q = [axis[0] / len * s, axis[1] / len * s, axis[2] / len * s, c];
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    q.map(|x| (x / n) as f32)
}

/// (axis, swing amplitude in radians, which keys are stored negated).
type RotationSpec = ([f64; 3], f64, fn(usize) -> bool);

fn neg(q: [f32; 4]) -> [f32; 4] {
    q.map(|x| -x)
}

fn translation_matrix(t: [f32; 3]) -> [f32; 16] {
    let mut m = [0.0; 16];
    m[0] = 1.0;
    m[5] = 1.0;
    m[10] = 1.0;
    m[15] = 1.0;
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m
}

fn asset() -> Value {
    json!({
        "version": "2.0",
        "generator": "gltf-resample examples/make_fixtures.rs",
        "copyright": "gltf-resample project; CC0-1.0"
    })
}

fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!(
        "data:{mime};base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

fn pretty(doc: &Value) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(doc).expect("serialize");
    s.push('\n');
    s.into_bytes()
}

// ---------------------------------------------------------------------------------------
// walk.gltf + walk.bin

fn walk() -> (Vec<u8>, Vec<u8>) {
    let mut b = Buf::default();

    // A strip 0.5 wide from y=0 to y=2.5 around the chain root(0) -> mid(1) -> tip(2).
    let ys = [0.0f32, 1.0, 2.0, 2.5];
    let mut pos = Vec::new();
    for &y in &ys {
        pos.push([-0.25f32, y, 0.0]);
        pos.push([0.25f32, y, 0.0]);
    }
    let normals = vec![[0.0f32, 0.0, 1.0]; pos.len()];
    // Rows 0..3: root only; root/mid blend; mid/tip blend; tip only.
    let row_joints: [[u8; 4]; 4] = [[0, 0, 0, 0], [1, 0, 0, 0], [2, 1, 0, 0], [2, 0, 0, 0]];
    let row_weights: [[f32; 4]; 4] = [
        [1.0, 0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0, 0.0],
        [0.75, 0.25, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
    ];
    let joints: Vec<[u8; 4]> = row_joints.iter().flat_map(|j| [*j, *j]).collect();
    let weights: Vec<[f32; 4]> = row_weights.iter().flat_map(|w| [*w, *w]).collect();
    let mut idx = Vec::new();
    for r in 0..3u16 {
        let (a, c) = (2 * r, 2 * r + 2);
        idx.extend_from_slice(&[a, a + 1, c + 1, a, c + 1, c]);
    }

    let a_pos = b.floats(&flat(&pos), "VEC3", Some(ARRAY_BUFFER), true);
    let a_nrm = b.floats(&flat(&normals), "VEC3", Some(ARRAY_BUFFER), false);
    let a_jnt = b.joints(&joints);
    let a_wgt = b.floats(&flat(&weights), "VEC4", Some(ARRAY_BUFFER), false);
    let a_idx = b.indices(&idx);

    // Bind pose: root at y=0, mid at y=1, tip at y=2 (no rotation/scale).
    let ibm: Vec<f32> = [0.0f32, 1.0, 2.0]
        .iter()
        .flat_map(|&y| translation_matrix([0.0, -y, 0.0]))
        .collect();
    let a_ibm = b.floats(&ibm, "MAT4", None, false);

    // Root translation: 10 keys, non-uniform times.
    let t_times = [0.0f32, 0.25, 0.5, 0.625, 1.0, 1.25, 1.5, 2.0, 2.25, 2.5];
    let t_values: Vec<[f32; 3]> = t_times
        .iter()
        .map(|&t| {
            let t = f64::from(t);
            [
                (0.5 * t) as f32,
                (0.125 * (std::f64::consts::PI * 2.0 * t).sin().abs()) as f32,
                0.0,
            ]
        })
        .collect();
    let a_t_in = b.times(&t_times);
    let a_t_out = b.floats(&flat(&t_values), "VEC3", None, false);

    // Rotations: 9 keys shared by the three joints; each stored track has at least one
    // neighbouring pair in opposite hemispheres (q then -q'), which a baker must unflip.
    let r_times = [0.0f32, 0.375, 0.5, 0.875, 1.0, 1.5, 1.75, 2.125, 2.5];
    let a_r_in = b.times(&r_times);
    let mut a_r_out = Vec::new();
    let specs: [RotationSpec; 3] = [
        // root: swing about Z, every other key stored negated
        ([0.0, 0.0, 1.0], 0.35, |k| k % 2 == 1),
        // mid: bend about a tilted axis, stored negated from key 4 on
        ([0.25, 0.0, 1.0], 0.6, |k| k >= 4),
        // tip: bend about X, only key 5 stored negated
        ([1.0, 0.0, 0.0], 0.5, |k| k == 5),
    ];
    for (axis, amp, flip) in specs {
        let keys: Vec<[f32; 4]> = r_times
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let q = quat(axis, amp * (std::f64::consts::PI * f64::from(t)).sin());
                if flip(k) {
                    neg(q)
                } else {
                    q
                }
            })
            .collect();
        a_r_out.push(b.floats(&flat(&keys), "VEC4", None, false));
    }

    // Scale on mid: 8 keys.
    let s_times = [0.0f32, 0.25, 0.75, 1.0, 1.25, 1.75, 2.0, 2.5];
    let s_values: Vec<[f32; 3]> = s_times
        .iter()
        .map(|&t| {
            let s = (0.125 * (std::f64::consts::PI * f64::from(t)).sin()) as f32;
            [1.0 + s, 1.0 - s, 1.0 + s]
        })
        .collect();
    let a_s_in = b.times(&s_times);
    let a_s_out = b.floats(&flat(&s_values), "VEC3", None, false);

    let mut doc = json!({
        "asset": asset(),
        "scene": 0,
        "scenes": [{"name": "walk", "nodes": [0, 1]}],
        "nodes": [
            {"name": "body", "mesh": 0, "skin": 0},
            {"name": "root", "children": [2]},
            {"name": "mid", "translation": [0.0, 1.0, 0.0], "children": [3]},
            {"name": "tip", "translation": [0.0, 1.0, 0.0]}
        ],
        "skins": [{"name": "chain", "inverseBindMatrices": a_ibm, "skeleton": 1, "joints": [1, 2, 3]}],
        "meshes": [{
            "name": "strip",
            "primitives": [{
                "attributes": {"POSITION": a_pos, "NORMAL": a_nrm, "JOINTS_0": a_jnt, "WEIGHTS_0": a_wgt},
                "indices": a_idx,
                "material": 0
            }]
        }],
        "materials": [{"name": "skin", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.5, 1.0], "metallicFactor": 0.0}, "doubleSided": true}],
        "animations": [{
            "name": "walk",
            "samplers": [
                {"input": a_t_in, "output": a_t_out, "interpolation": "LINEAR"},
                {"input": a_r_in, "output": a_r_out[0], "interpolation": "LINEAR"},
                {"input": a_r_in, "output": a_r_out[1], "interpolation": "LINEAR"},
                {"input": a_r_in, "output": a_r_out[2], "interpolation": "LINEAR"},
                {"input": a_s_in, "output": a_s_out, "interpolation": "LINEAR"}
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 1, "path": "translation"}},
                {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
                {"sampler": 2, "target": {"node": 2, "path": "rotation"}},
                {"sampler": 3, "target": {"node": 3, "path": "rotation"}},
                {"sampler": 4, "target": {"node": 2, "path": "scale"}}
            ]
        }]
    });
    let bin = b.finish(&mut doc, Some("walk.bin".into()));
    (pretty(&doc), bin)
}

// ---------------------------------------------------------------------------------------
// morph.glb

fn glb(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).expect("serialize");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

fn morph() -> Vec<u8> {
    let mut b = Buf::default();
    // A unit quad in XY split into 4 triangles around a centre vertex.
    let pos: [[f32; 3]; 5] = [
        [-0.5, -0.5, 0.0],
        [0.5, -0.5, 0.0],
        [0.5, 0.5, 0.0],
        [-0.5, 0.5, 0.0],
        [0.0, 0.0, 0.0],
    ];
    let normals = [[0.0f32, 0.0, 1.0]; 5];
    // Target 0 "bulge": centre out along +Z. Target 1 "shear": top edge slides along +X.
    let bulge: [[f32; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.5],
    ];
    let shear: [[f32; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.125, 0.0, 0.0],
    ];
    let idx: [u16; 12] = [0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4];
    let a_pos = b.floats(&flat(&pos), "VEC3", Some(ARRAY_BUFFER), true);
    let a_nrm = b.floats(&flat(&normals), "VEC3", Some(ARRAY_BUFFER), false);
    let a_bulge = b.floats(&flat(&bulge), "VEC3", Some(ARRAY_BUFFER), true);
    let a_shear = b.floats(&flat(&shear), "VEC3", Some(ARRAY_BUFFER), true);
    let a_idx = b.indices(&idx);

    // Weights: 7 keys x 2 targets, non-uniform times.
    let w_times = [0.0f32, 0.5, 0.75, 1.0, 1.5, 1.75, 2.0];
    let w_values: [[f32; 2]; 7] = [
        [0.0, 0.0],
        [0.5, 0.25],
        [1.0, 0.5],
        [0.75, 1.0],
        [0.25, 0.75],
        [0.0, 0.5],
        [0.0, 0.0],
    ];
    let a_w_in = b.times(&w_times);
    let a_w_out = b.floats(&flat(&w_values), "SCALAR", None, false);

    // STEP translation: the quad hops between 4 spots.
    let t_times = [0.0f32, 0.5, 1.25, 2.0];
    let t_values: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.0, 0.5, 0.0],
    ];
    let a_t_in = b.times(&t_times);
    let a_t_out = b.floats(&flat(&t_values), "VEC3", None, false);

    let mut doc = json!({
        "asset": asset(),
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "quad", "mesh": 0}],
        "meshes": [{
            "name": "quad",
            "primitives": [{
                "attributes": {"POSITION": a_pos, "NORMAL": a_nrm},
                "indices": a_idx,
                "targets": [{"POSITION": a_bulge}, {"POSITION": a_shear}]
            }],
            "weights": [0.0, 0.0],
            "extras": {"targetNames": ["bulge", "shear"]}
        }],
        "animations": [{
            "name": "morph",
            "samplers": [
                {"input": a_w_in, "output": a_w_out, "interpolation": "LINEAR"},
                {"input": a_t_in, "output": a_t_out, "interpolation": "STEP"}
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 0, "path": "weights"}},
                {"sampler": 1, "target": {"node": 0, "path": "translation"}}
            ]
        }]
    });
    let bin = b.finish(&mut doc, None);
    glb(&doc, &bin)
}

// ---------------------------------------------------------------------------------------
// cubic.gltf

/// A triangle in XY; returns (POSITION, indices) accessors.
fn triangle(b: &mut Buf) -> (usize, usize) {
    let pos: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let a_pos = b.floats(&flat(&pos), "VEC3", Some(ARRAY_BUFFER), true);
    let a_idx = b.indices(&[0, 1, 2]);
    (a_pos, a_idx)
}

/// CUBICSPLINE output: for each key, [in-tangent, value, out-tangent].
fn cubic_output<const N: usize>(keys: &[([f32; N], [f32; N], [f32; N])]) -> Vec<f32> {
    keys.iter()
        .flat_map(|(a, v, b)| a.iter().chain(v).chain(b).copied().collect::<Vec<_>>())
        .collect()
}

fn cubic() -> Vec<u8> {
    let mut b = Buf::default();
    let (a_pos, a_idx) = triangle(&mut b);

    let times = [0.0f32, 0.5, 1.25, 2.0, 2.5];
    let a_in = b.times(&times);

    // Translation: a hop along X with non-zero tangents (units per second).
    let tr: Vec<([f32; 3], [f32; 3], [f32; 3])> = vec![
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 2.0, 0.0]),
        ([1.0, 0.5, 0.0], [0.5, 0.75, 0.0], [1.0, -0.5, 0.0]),
        ([0.5, -1.0, 0.0], [1.25, 0.25, 0.0], [0.5, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [1.5, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [1.0, 0.5, 0.0], [0.0, 0.0, 0.0]),
    ];
    // Rotation about Y; values unit, tangents are angular-rate-like (need not be unit).
    let angles = [0.0f64, 0.75, 1.5, 0.75, 0.0];
    let rot: Vec<([f32; 4], [f32; 4], [f32; 4])> = angles
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let q = quat([0.0, 1.0, 0.0], a);
            let slope = if k == 0 || k + 1 == angles.len() {
                0.0
            } else {
                0.25
            };
            let tan = [0.0, slope, 0.0, -slope * 0.5];
            (tan, q, tan)
        })
        .collect();
    let sc: Vec<([f32; 3], [f32; 3], [f32; 3])> = vec![
        ([0.0; 3], [1.0, 1.0, 1.0], [0.5, 0.5, 0.5]),
        ([0.5, 0.5, 0.5], [1.25, 1.25, 1.0], [0.0, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [1.5, 1.0, 1.0], [-0.5, 0.0, 0.0]),
        ([-0.5, 0.0, 0.0], [1.0, 0.75, 1.0], [0.0, 0.25, 0.0]),
        ([0.0; 3], [1.0, 1.0, 1.0], [0.0; 3]),
    ];
    let a_tr = b.floats(&cubic_output(&tr), "VEC3", None, false);
    let a_rot = b.floats(&cubic_output(&rot), "VEC4", None, false);
    let a_sc = b.floats(&cubic_output(&sc), "VEC3", None, false);

    // Second animation: STEP translation + rotation of the other node.
    let s_times = [0.0f32, 0.375, 1.0, 1.625];
    let a_s_in = b.times(&s_times);
    let s_tr: [[f32; 3]; 4] = [
        [2.0, 0.0, 0.0],
        [2.0, 0.5, 0.0],
        [2.5, 0.5, 0.0],
        [2.5, 0.0, 0.0],
    ];
    let s_rot: Vec<[f32; 4]> = [0.0f64, 0.5, 1.0, 1.5]
        .iter()
        .map(|&a| quat([0.0, 0.0, 1.0], a))
        .collect();
    let a_s_tr = b.floats(&flat(&s_tr), "VEC3", None, false);
    let a_s_rot = b.floats(&flat(&s_rot), "VEC4", None, false);

    let mut doc = json!({
        "asset": asset(),
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "smooth", "mesh": 0},
            {"name": "stepper", "mesh": 0, "translation": [2.0, 0.0, 0.0]}
        ],
        "meshes": [{"name": "triangle", "primitives": [{"attributes": {"POSITION": a_pos}, "indices": a_idx}]}],
        "animations": [
            {
                "name": "cubic",
                "samplers": [
                    {"input": a_in, "output": a_tr, "interpolation": "CUBICSPLINE"},
                    {"input": a_in, "output": a_rot, "interpolation": "CUBICSPLINE"},
                    {"input": a_in, "output": a_sc, "interpolation": "CUBICSPLINE"}
                ],
                "channels": [
                    {"sampler": 0, "target": {"node": 0, "path": "translation"}},
                    {"sampler": 1, "target": {"node": 0, "path": "rotation"}},
                    {"sampler": 2, "target": {"node": 0, "path": "scale"}}
                ]
            },
            {
                "name": "step",
                "samplers": [
                    {"input": a_s_in, "output": a_s_tr, "interpolation": "STEP"},
                    {"input": a_s_in, "output": a_s_rot, "interpolation": "STEP"}
                ],
                "channels": [
                    {"sampler": 0, "target": {"node": 1, "path": "translation"}},
                    {"sampler": 1, "target": {"node": 1, "path": "rotation"}}
                ]
            }
        ]
    });
    let bin = b.padded();
    b.finish(&mut doc, Some(data_uri("application/octet-stream", &bin)));
    pretty(&doc)
}

// ---------------------------------------------------------------------------------------
// mixed.gltf

fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn adler32(data: &[u8]) -> u32 {
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + u32::from(x)) % 65521;
        b = (b + a) % 65521;
    }
    (b << 16) | a
}

/// A valid 1x1 RGBA PNG of one colour: IHDR, one zlib "stored" IDAT block, IEND.
fn png_1x1(rgba: [u8; 4]) -> Vec<u8> {
    fn chunk(out: &mut Vec<u8>, ty: &[u8; 4], data: &[u8]) {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut crc_input = ty.to_vec();
        crc_input.extend_from_slice(data);
        out.extend_from_slice(&crc_input);
        out.extend_from_slice(&crc32(&crc_input).to_be_bytes());
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&1u32.to_be_bytes()); // width
    ihdr.extend_from_slice(&1u32.to_be_bytes()); // height
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]); // 8-bit RGBA, deflate, adaptive filter, no interlace
    chunk(&mut out, b"IHDR", &ihdr);
    let raw = [0u8, rgba[0], rgba[1], rgba[2], rgba[3]]; // filter type 0 + one pixel
    let mut z = vec![0x78, 0x01, 0x01]; // zlib header; final stored block
    z.extend_from_slice(&(raw.len() as u16).to_le_bytes());
    z.extend_from_slice(&(!(raw.len() as u16)).to_le_bytes());
    z.extend_from_slice(&raw);
    z.extend_from_slice(&adler32(&raw).to_be_bytes());
    chunk(&mut out, b"IDAT", &z);
    chunk(&mut out, b"IEND", &[]);
    out
}

fn unknown_ext(level: &str) -> Value {
    json!({ "EXT_unknown_example": { "level": level, "keep": true } })
}

fn mixed() -> Vec<u8> {
    let mut b = Buf::default();
    let pos: [[f32; 3]; 4] = [
        [-0.5, -0.5, 0.0],
        [0.5, -0.5, 0.0],
        [0.5, 0.5, 0.0],
        [-0.5, 0.5, 0.0],
    ];
    let uv: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let a_pos = b.floats(&flat(&pos), "VEC3", Some(ARRAY_BUFFER), true);
    let a_uv = b.floats(&flat(&uv), "VEC2", Some(ARRAY_BUFFER), false);
    let a_idx = b.indices(&[0, 1, 2, 0, 2, 3]);

    // LINEAR translation, 6 keys.
    let t_times = [0.0f32, 0.25, 0.75, 1.0, 1.75, 2.0];
    let t_values: [[f32; 3]; 6] = [
        [0.0, 0.0, 0.0],
        [0.25, 0.125, 0.0],
        [0.5, 0.5, 0.0],
        [0.75, 0.5, 0.25],
        [0.5, 0.25, 0.25],
        [0.0, 0.0, 0.0],
    ];
    let a_t_in = b.times(&t_times);
    let a_t_out = b.floats(&flat(&t_values), "VEC3", None, false);

    // STEP scale, 4 keys.
    let s_times = [0.0f32, 0.5, 1.125, 1.5];
    let s_values: [[f32; 3]; 4] = [
        [1.0, 1.0, 1.0],
        [1.5, 1.5, 1.5],
        [0.75, 1.25, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let a_s_in = b.times(&s_times);
    let a_s_out = b.floats(&flat(&s_values), "VEC3", None, false);

    // CUBICSPLINE rotation of the child, 4 keys with zero tangents except the middle ones.
    let r_times = [0.0f32, 0.625, 1.375, 2.0];
    let r_angles = [0.0f64, 1.0, 2.0, 3.0];
    let r_keys: Vec<([f32; 4], [f32; 4], [f32; 4])> = r_angles
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let q = quat([1.0, 1.0, 0.0], a);
            let tan = if k == 1 || k == 2 {
                [0.125, 0.125, 0.0, -0.125]
            } else {
                [0.0; 4]
            };
            (tan, q, tan)
        })
        .collect();
    let a_r_in = b.times(&r_times);
    let a_r_out = b.floats(&cubic_output(&r_keys), "VEC4", None, false);

    let png = png_1x1([255, 128, 0, 255]);
    let mut doc = json!({
        "asset": asset(),
        "extensionsUsed": ["EXT_unknown_example"],
        "extensions": unknown_ext("root"),
        "extras": {"fixture": "mixed", "note": "extras and unknown extensions must pass through"},
        "scene": 0,
        "scenes": [{"name": "mixed", "nodes": [0, 2], "extras": {"level": "scene"}}],
        "nodes": [
            {
                "name": "mover",
                "mesh": 0,
                "children": [1],
                "extras": {"role": "animated parent", "tags": ["a", "b"]},
                "extensions": unknown_ext("node")
            },
            {"name": "spinner", "mesh": 0, "translation": [1.5, 0.0, 0.0], "extras": {"role": "cubic child"}},
            {"name": "eye", "camera": 0, "translation": [0.0, 0.0, 4.0]}
        ],
        "cameras": [{
            "name": "eye",
            "type": "perspective",
            "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100.0, "aspectRatio": 1.5}
        }],
        "meshes": [{
            "name": "card",
            "primitives": [{
                "attributes": {"POSITION": a_pos, "TEXCOORD_0": a_uv},
                "indices": a_idx,
                "material": 0
            }],
            "extensions": unknown_ext("mesh")
        }],
        "materials": [{
            "name": "orange",
            "pbrMetallicRoughness": {
                "baseColorTexture": {"index": 0},
                "metallicFactor": 0.0,
                "roughnessFactor": 0.5
            },
            "doubleSided": true,
            "extensions": unknown_ext("material")
        }],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}],
        "images": [{"name": "orange-1x1", "uri": data_uri("image/png", &png)}],
        "animations": [{
            "name": "mixed",
            "samplers": [
                {"input": a_t_in, "output": a_t_out, "interpolation": "LINEAR"},
                {"input": a_s_in, "output": a_s_out, "interpolation": "STEP"},
                {"input": a_r_in, "output": a_r_out, "interpolation": "CUBICSPLINE"}
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 0, "path": "translation"}},
                {"sampler": 1, "target": {"node": 0, "path": "scale"}, "extras": {"level": "channel"}},
                {"sampler": 2, "target": {"node": 1, "path": "rotation"}}
            ],
            "extras": {"level": "animation"},
            "extensions": unknown_ext("animation")
        }]
    });
    let bin = b.padded();
    b.finish(&mut doc, Some(data_uri("application/octet-stream", &bin)));
    pretty(&doc)
}

// ---------------------------------------------------------------------------------------
// pointers.gltf

/// A pointer channel target.
fn pointer(p: &str) -> Value {
    json!({"path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": p}}})
}

/// CUBICSPLINE output of scalar keys `(in-tangent, value, out-tangent)`.
fn cubic_scalar(keys: &[(f32, f32, f32)]) -> Vec<f32> {
    keys.iter().flat_map(|&(a, v, b)| [a, v, b]).collect()
}

fn pointers() -> Vec<u8> {
    let mut b = Buf::default();
    let pos: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let uv: [[f32; 2]; 3] = [[0.0, 1.0], [1.0, 1.0], [0.0, 0.0]];
    let a_pos = b.floats(&flat(&pos), "VEC3", Some(ARRAY_BUFFER), true);
    let a_uv = b.floats(&flat(&uv), "VEC2", Some(ARRAY_BUFFER), false);
    let a_idx = b.indices(&[0, 1, 2]);

    let t4 = [0.0f32, 0.5, 1.25, 2.0];
    let a_t4 = b.times(&t4);
    let t3 = [0.0f32, 0.75, 2.0];
    let a_t3 = b.times(&t3);
    let t6 = [0.0f32, 0.25, 0.5, 1.0, 1.5, 2.0];
    let a_t6 = b.times(&t6);

    // CUBICSPLINE base color, tangents small enough to stay in [0, 1].
    let color: Vec<([f32; 4], [f32; 4], [f32; 4])> = vec![
        ([0.0; 4], [1.0, 0.25, 0.0, 1.0], [-0.25, 0.25, 0.25, 0.0]),
        (
            [-0.25, 0.25, 0.25, 0.0],
            [0.5, 0.5, 0.5, 1.0],
            [-0.25, 0.0, 0.25, 0.0],
        ),
        ([0.0; 4], [0.25, 0.5, 1.0, 1.0], [0.0; 4]),
    ];
    let a_color = b.floats(&cubic_output(&color), "VEC4", None, false);
    // LINEAR metallic factor with a hold at 1: plain Catmull-Rom (--overshoot allow) leaves
    // [0, 1] there, and the bake clamps it back.
    let a_metal = b.floats(&[0.0, 1.0, 1.0, 0.0, 0.25, 0.0], "SCALAR", None, false);
    // LINEAR texture offset, CUBICSPLINE texture rotation.
    let offset: [[f32; 2]; 4] = [[0.0, 0.0], [0.25, 0.0], [0.25, 0.5], [0.0, 0.75]];
    let a_offset = b.floats(&flat(&offset), "VEC2", None, false);
    let a_tex_rot = b.floats(
        &cubic_scalar(&[(0.0, 0.0, 1.0), (0.5, 0.75, 0.5), (0.0, 1.5, 0.0)]),
        "SCALAR",
        None,
        false,
    );
    // LINEAR light color, CUBICSPLINE light intensity.
    let light: [[f32; 3]; 4] = [
        [1.0, 1.0, 1.0],
        [1.0, 0.5, 0.25],
        [0.25, 0.5, 1.0],
        [1.0, 1.0, 1.0],
    ];
    let a_light = b.floats(&flat(&light), "VEC3", None, false);
    let a_intensity = b.floats(
        &cubic_scalar(&[(0.0, 1.0, 2.0), (0.0, 4.0, -1.0), (0.0, 2.0, 0.0)]),
        "SCALAR",
        None,
        false,
    );
    // LINEAR camera field of view.
    let a_yfov = b.floats(&[0.8, 0.6, 0.6, 0.4, 0.7, 0.8], "SCALAR", None, false);
    // A node's rotation through a pointer: CUBICSPLINE on the lamp, LINEAR on the camera.
    let rot_c: Vec<([f32; 4], [f32; 4], [f32; 4])> = [0.0f64, 1.0, 2.0]
        .iter()
        .map(|&a| {
            let tan = [0.0, 0.25, 0.0, -0.125];
            (tan, quat([0.0, 1.0, 0.0], a), tan)
        })
        .collect();
    let a_rot_c = b.floats(&cubic_output(&rot_c), "VEC4", None, false);
    let rot_l: Vec<[f32; 4]> = [0.0f64, 0.5, 1.5, 2.0]
        .iter()
        .map(|&a| quat([1.0, 0.0, 0.0], a))
        .collect();
    let a_rot_l = b.floats(&flat(&rot_l), "VEC4", None, false);
    // STEP visibility (bool: UNSIGNED_BYTE).
    let view = b.view(&[1, 0, 1, 0], None);
    b.accessors
        .push(json!({"bufferView": view, "componentType": UNSIGNED_BYTE,
        "count": 4, "type": "SCALAR"}));
    let a_visible = b.accessors.len() - 1;

    let tex = "/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform";
    let light0 = "/extensions/KHR_lights_punctual/lights/0";
    let png = png_1x1([255, 255, 255, 255]);
    let mut doc = json!({
        "asset": asset(),
        "extensionsUsed": ["KHR_animation_pointer", "KHR_lights_punctual",
            "KHR_texture_transform", "KHR_node_visibility"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "lamp", "type": "point", "color": [1.0, 1.0, 1.0], "intensity": 1.0}
        ]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"name": "lamp", "mesh": 0, "extensions": {
                "KHR_lights_punctual": {"light": 0},
                "KHR_node_visibility": {"visible": true}
            }},
            {"name": "eye", "camera": 0, "translation": [0.0, 0.0, 4.0]}
        ],
        "cameras": [{"name": "eye", "type": "perspective",
            "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100.0}}],
        "meshes": [{"name": "triangle", "primitives": [{
            "attributes": {"POSITION": a_pos, "TEXCOORD_0": a_uv},
            "indices": a_idx, "material": 0
        }]}],
        "materials": [{"name": "tinted", "pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.25, 0.0, 1.0],
            "baseColorTexture": {"index": 0, "extensions": {
                "KHR_texture_transform": {"offset": [0.0, 0.0], "rotation": 0.0}
            }},
            "metallicFactor": 0.0
        }}],
        "textures": [{"sampler": 0, "source": 0}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "images": [{"name": "white-1x1", "uri": data_uri("image/png", &png)}],
        "animations": [{
            "name": "pointers",
            "samplers": [
                {"input": a_t3, "output": a_color, "interpolation": "CUBICSPLINE"},
                {"input": a_t6, "output": a_metal, "interpolation": "LINEAR"},
                {"input": a_t4, "output": a_offset, "interpolation": "LINEAR"},
                {"input": a_t3, "output": a_tex_rot, "interpolation": "CUBICSPLINE"},
                {"input": a_t4, "output": a_light, "interpolation": "LINEAR"},
                {"input": a_t3, "output": a_intensity, "interpolation": "CUBICSPLINE"},
                {"input": a_t6, "output": a_yfov, "interpolation": "LINEAR"},
                {"input": a_t3, "output": a_rot_c, "interpolation": "CUBICSPLINE"},
                {"input": a_t4, "output": a_rot_l, "interpolation": "LINEAR"},
                {"input": a_t4, "output": a_visible, "interpolation": "STEP"}
            ],
            "channels": [
                {"sampler": 0, "target": pointer("/materials/0/pbrMetallicRoughness/baseColorFactor")},
                {"sampler": 1, "target": pointer("/materials/0/pbrMetallicRoughness/metallicFactor")},
                {"sampler": 2, "target": pointer(&format!("{tex}/offset"))},
                {"sampler": 3, "target": pointer(&format!("{tex}/rotation"))},
                {"sampler": 4, "target": pointer(&format!("{light0}/color"))},
                {"sampler": 5, "target": pointer(&format!("{light0}/intensity"))},
                {"sampler": 6, "target": pointer("/cameras/0/perspective/yfov")},
                {"sampler": 7, "target": pointer("/nodes/0/rotation")},
                {"sampler": 8, "target": pointer("/nodes/1/rotation")},
                {"sampler": 9, "target": pointer("/nodes/0/extensions/KHR_node_visibility/visible")}
            ]
        }]
    });
    let bin = b.padded();
    b.finish(&mut doc, Some(data_uri("application/octet-stream", &bin)));
    pretty(&doc)
}

// ---------------------------------------------------------------------------------------

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
    println!("wrote {} ({} bytes)", path.display(), bytes.len());
}

/// Every fixture as (file name, bytes), in a fixed order. `tests/fixtures.rs` includes this
/// file as a module and compares `generate()` with the checked-in files.
pub fn generate() -> Vec<(&'static str, Vec<u8>)> {
    let (walk_gltf, walk_bin) = walk();
    vec![
        ("walk.gltf", walk_gltf),
        ("walk.bin", walk_bin),
        ("morph.glb", morph()),
        ("cubic.gltf", cubic()),
        ("mixed.gltf", mixed()),
        ("pointers.gltf", pointers()),
    ]
}

fn main() {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("creating {}: {e}", dir.display()));
    for (name, bytes) in generate() {
        write(&dir, name, &bytes);
    }
}
