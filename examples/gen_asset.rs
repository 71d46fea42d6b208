//! Owns: the benchmark asset generator (`cargo run --release --example gen_asset`).
//!
//! Writes a large, realistic, deterministic animated character for timing `gltf-resample
//! bake`: a chain skeleton of J joints (each node the child of the previous one), a skin
//! with inverseBindMatrices, a small skinned ribbon mesh (POSITION / JOINTS_0 / WEIGHTS_0 /
//! indices, weights summing to 1), and one animation with translation + rotation + scale
//! on every joint: 3J LINEAR channels of K keys each.
//!
//! * Times: `t_k = k/30 + jitter`, jitter uniform in ±0.3/30 s, clamped to `>= 0`, and made
//!   strictly increasing after f32 rounding (a key that rounds onto or below its
//!   predecessor is bumped to the next f32 up; the generator then re-checks every input).
//! * Inputs: by default every sampler has its own input accessor with its own jitter, as
//!   Blender and most DCC exporters write (one accessor per sampler); `--inputs joint`
//!   shares one input per joint between its three samplers instead.
//! * Values: sums of a few sines with per-joint frequencies and phases. Rotations are unit
//!   quaternions from the axis-angle of a smooth angle (|angle| < pi, so w > 0 and
//!   neighbouring keys stay in one hemisphere) about a smoothly wobbling axis, normalized
//!   in f64 and stored as f32. Scales stay within [0.8, 1.2].
//! * Deterministic per `--seed` (splitmix64); same arguments, same bytes.
//! * `-o x.gltf` writes `x.gltf` + `x.bin`; `-o x.glb` writes one binary file.
//!
//! Only std + serde_json are used.
//!
//! Usage: gen_asset [--joints J] [--keys K] [--seed S] [--inputs channel|joint] -o OUT

use std::f64::consts::TAU;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde_json::{json, Value};

const FPS: f64 = 30.0;
/// Bone length of the chain, in metres.
const BONE: f64 = 0.1;
const FLOAT: u32 = 5126;
const UNSIGNED_BYTE: u32 = 5121;
const UNSIGNED_SHORT: u32 = 5123;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Inputs {
    /// One input accessor per sampler (Blender-like).
    PerChannel,
    /// One input accessor per joint, shared by its T, R and S samplers.
    PerJoint,
}

struct Args {
    joints: usize,
    keys: usize,
    seed: u64,
    inputs: Inputs,
    out: PathBuf,
}

const USAGE: &str = "usage: gen_asset [--joints J] [--keys K] [--seed S] \
[--inputs channel|joint] -o OUT.{gltf,glb}";

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        joints: 500,
        keys: 4800,
        seed: 1,
        inputs: Inputs::PerChannel,
        out: PathBuf::new(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Err(USAGE.into());
        }
        let val = it
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        let num = |v: &str| -> Result<u64, String> {
            v.parse::<u64>()
                .map_err(|_| format!("{flag}: not a non-negative integer: {v}"))
        };
        match flag.as_str() {
            "--joints" | "-j" => a.joints = num(&val)? as usize,
            "--keys" | "-k" => a.keys = num(&val)? as usize,
            "--seed" | "-s" => a.seed = num(&val)?,
            "--inputs" => {
                a.inputs = match val.as_str() {
                    "channel" => Inputs::PerChannel,
                    "joint" => Inputs::PerJoint,
                    _ => return Err(format!("--inputs: channel or joint, not {val}")),
                }
            }
            "-o" | "--output" => a.out = PathBuf::from(val),
            _ => return Err(format!("unknown argument {flag}\n{USAGE}")),
        }
    }
    if a.out.as_os_str().is_empty() {
        return Err(format!("-o OUT is required\n{USAGE}"));
    }
    if a.joints < 1 || a.joints > 65535 {
        return Err("--joints must be in 1..=65535".into());
    }
    if a.keys < 2 {
        return Err("--keys must be at least 2".into());
    }
    Ok(a)
}

/// splitmix64: tiny, fast, and good enough for phases and jitter.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// An independent stream for a sub-object, so one joint's draws do not shift another's.
    fn fork(&mut self, tag: u64) -> Rng {
        Rng(self.next_u64() ^ tag.wrapping_mul(0xD6E8_FEB8_6659_FD93))
    }
}

/// A smooth signal: a sum of three sines with decreasing amplitude.
#[derive(Clone, Copy)]
struct Wave {
    freq: [f64; 3],
    phase: [f64; 3],
}

impl Wave {
    fn new(rng: &mut Rng) -> Wave {
        let base = rng.range(0.1, 0.6);
        Wave {
            freq: [base, base * rng.range(1.7, 2.3), base * rng.range(2.9, 3.6)],
            phase: [
                rng.range(0.0, TAU),
                rng.range(0.0, TAU),
                rng.range(0.0, TAU),
            ],
        }
    }
    /// In [-1, 1].
    fn at(&self, t: f64) -> f64 {
        let mut s = 0.0;
        for h in 0..3 {
            s += (TAU * self.freq[h] * t + self.phase[h]).sin() / (h + 1) as f64;
        }
        s / (1.0 + 0.5 + 1.0 / 3.0)
    }
}

/// The motion of one joint.
struct Motion {
    trans: [Wave; 3],
    trans_amp: f64,
    rest: [f64; 3],
    angle: Wave,
    angle_amp: f64,
    axis0: [f64; 3],
    axis_wobble: [Wave; 3],
    scale: [Wave; 3],
}

impl Motion {
    fn new(rng: &mut Rng, joint: usize) -> Motion {
        let w = |rng: &mut Rng| [Wave::new(rng), Wave::new(rng), Wave::new(rng)];
        // A random unit axis (rejection sampling in the unit ball).
        let axis0 = loop {
            let v = [
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ];
            let n = norm3(v);
            if n > 0.1 && n <= 1.0 {
                break [v[0] / n, v[1] / n, v[2] / n];
            }
        };
        Motion {
            trans: w(rng),
            trans_amp: if joint == 0 { 0.5 } else { 0.01 },
            rest: if joint == 0 {
                [0.0; 3]
            } else {
                [0.0, BONE, 0.0]
            },
            angle: Wave::new(rng),
            angle_amp: rng.range(0.2, 1.2),
            axis0,
            axis_wobble: w(rng),
            scale: w(rng),
        }
    }
    fn translation(&self, t: f64) -> [f64; 3] {
        let mut out = self.rest;
        for (c, o) in out.iter_mut().enumerate() {
            *o += self.trans_amp * self.trans[c].at(t);
        }
        out
    }
    /// A unit quaternion (x, y, z, w) with w > 0.
    fn rotation(&self, t: f64) -> [f64; 4] {
        let mut axis = self.axis0;
        for (c, a) in axis.iter_mut().enumerate() {
            *a += 0.3 * self.axis_wobble[c].at(t); // |wobble| <= 0.52 < 1: never zero
        }
        let n = norm3(axis);
        let half = 0.5 * self.angle_amp * self.angle.at(t); // |half| <= 0.6 < pi/2
        let s = half.sin() / n;
        let q = [axis[0] * s, axis[1] * s, axis[2] * s, half.cos()];
        let qn = (q.iter().map(|x| x * x).sum::<f64>()).sqrt();
        [q[0] / qn, q[1] / qn, q[2] / qn, q[3] / qn]
    }
    fn scale(&self, t: f64) -> [f64; 3] {
        let mut out = [1.0; 3];
        for (c, o) in out.iter_mut().enumerate() {
            *o += 0.2 * self.scale[c].at(t);
        }
        out
    }
}

fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The next f32 above a finite non-negative `x`.
fn next_up(x: f32) -> f32 {
    debug_assert!(x >= 0.0 && x.is_finite());
    if x == 0.0 {
        f32::from_bits(1)
    } else {
        f32::from_bits(x.to_bits() + 1)
    }
}

/// K jittered key times around 30 fps, as f32, strictly increasing and >= 0.
fn key_times(rng: &mut Rng, keys: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(keys);
    let mut prev: Option<f32> = None;
    for k in 0..keys {
        let jitter = rng.range(-0.3, 0.3) / FPS;
        let t = (k as f64 / FPS + jitter).max(0.0) as f32;
        let t = match prev {
            Some(p) if t <= p => next_up(p),
            _ => t,
        };
        out.push(t);
        prev = Some(t);
    }
    out
}

/// The binary buffer and the JSON arrays that describe it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Appends `bytes` as a new bufferView (4-byte aligned) and returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }
    /// Adds an accessor over a whole bufferView and returns its index.
    fn accessor(&mut self, view: usize, component: u32, count: usize, ty: &str) -> usize {
        self.accessors.push(json!({
            "bufferView": view, "componentType": component, "count": count, "type": ty
        }));
        self.accessors.len() - 1
    }
    /// An f32 accessor of `width` components per element, with optional min/max.
    fn floats(&mut self, data: &[f32], ty: &str, width: usize, bounds: bool) -> usize {
        let mut bytes = Vec::with_capacity(data.len() * 4);
        for x in data {
            bytes.extend_from_slice(&x.to_le_bytes());
        }
        let view = self.view(&bytes, None);
        let a = self.accessor(view, FLOAT, data.len() / width, ty);
        if bounds {
            let mut lo = vec![f32::INFINITY; width];
            let mut hi = vec![f32::NEG_INFINITY; width];
            for e in data.chunks_exact(width) {
                for c in 0..width {
                    lo[c] = lo[c].min(e[c]);
                    hi[c] = hi[c].max(e[c]);
                }
            }
            self.accessors[a]["min"] = json!(lo);
            self.accessors[a]["max"] = json!(hi);
        }
        a
    }
}

fn to_f32<const N: usize>(v: [f64; N], out: &mut Vec<f32>) {
    out.extend(v.iter().map(|&x| x as f32));
}

/// Builds the whole asset: (glTF JSON, binary buffer).
fn build(a: &Args) -> (Value, Vec<u8>) {
    let j_count = a.joints;
    let mut rng = Rng(a.seed);
    let mut b = Builder::default();

    // Skeleton: joint i at (0, BONE, 0) under joint i-1, so its bind pose is at (0, i*BONE, 0).
    let mut nodes: Vec<Value> = (0..j_count)
        .map(|i| {
            let mut n = json!({"name": format!("joint_{i:04}")});
            if i > 0 {
                n["translation"] = json!([0.0, BONE as f32, 0.0]);
            }
            if i + 1 < j_count {
                n["children"] = json!([i + 1]);
            }
            n
        })
        .collect();

    // Ribbon mesh along the chain: rings of 2 vertices at heights spread over the chain,
    // each weighted between the two nearest joints (weights sum to 1 exactly in f32).
    let rings = j_count.clamp(2, 17);
    let height = (j_count - 1).max(1) as f64 * BONE;
    let mut pos = Vec::new();
    let mut joints: Vec<u16> = Vec::new();
    let mut weights: Vec<f32> = Vec::new();
    for r in 0..rings {
        let y = height * r as f64 / (rings - 1) as f64;
        let at = (y / BONE).min((j_count - 1) as f64);
        let lo = (at.floor() as usize).min(j_count.saturating_sub(2));
        let f = (at - lo as f64).clamp(0.0, 1.0) as f32;
        for x in [-0.05f32, 0.05] {
            pos.extend_from_slice(&[x, y as f32, 0.0]);
            // Two influences; a slot with weight 0 must name joint 0 (validator:
            // ACCESSOR_JOINTS_USED_ZERO_WEIGHT), so a vertex on a joint has one influence.
            let (js, ws) = if j_count == 1 || f == 0.0 {
                ([lo, 0], [1.0, 0.0])
            } else if f == 1.0 {
                ([lo + 1, 0], [1.0, 0.0])
            } else {
                ([lo, lo + 1], [1.0 - f, f])
            };
            joints.extend_from_slice(&[js[0] as u16, js[1] as u16, 0, 0]);
            weights.extend_from_slice(&[ws[0], ws[1], 0.0, 0.0]);
        }
    }
    let mut indices: Vec<u16> = Vec::new();
    for r in 0..rings as u16 - 1 {
        let (a0, a1, b0, b1) = (2 * r, 2 * r + 1, 2 * r + 2, 2 * r + 3);
        indices.extend_from_slice(&[a0, a1, b1, a0, b1, b0]);
    }
    let pos_view = {
        let bytes: Vec<u8> = pos.iter().flat_map(|x| x.to_le_bytes()).collect();
        b.view(&bytes, Some(ARRAY_BUFFER))
    };
    let pos_acc = b.accessor(pos_view, FLOAT, pos.len() / 3, "VEC3");
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in pos.chunks_exact(3) {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    b.accessors[pos_acc]["min"] = json!(lo);
    b.accessors[pos_acc]["max"] = json!(hi);
    let joints_acc = if j_count <= 256 {
        let bytes: Vec<u8> = joints.iter().map(|&j| j as u8).collect();
        let v = b.view(&bytes, Some(ARRAY_BUFFER));
        b.accessor(v, UNSIGNED_BYTE, joints.len() / 4, "VEC4")
    } else {
        let bytes: Vec<u8> = joints.iter().flat_map(|j| j.to_le_bytes()).collect();
        let v = b.view(&bytes, Some(ARRAY_BUFFER));
        b.accessor(v, UNSIGNED_SHORT, joints.len() / 4, "VEC4")
    };
    let weights_view = {
        let bytes: Vec<u8> = weights.iter().flat_map(|x| x.to_le_bytes()).collect();
        b.view(&bytes, Some(ARRAY_BUFFER))
    };
    let weights_acc = b.accessor(weights_view, FLOAT, weights.len() / 4, "VEC4");
    let idx_view = {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        b.view(&bytes, Some(ELEMENT_ARRAY_BUFFER))
    };
    let idx_acc = b.accessor(idx_view, UNSIGNED_SHORT, indices.len(), "SCALAR");

    // Inverse bind matrices: translate(0, -i*BONE, 0), column-major.
    let mut ibm = Vec::with_capacity(16 * j_count);
    for i in 0..j_count {
        let mut m = [0f32; 16];
        m[0] = 1.0;
        m[5] = 1.0;
        m[10] = 1.0;
        m[15] = 1.0;
        m[13] = -((i as f64 * BONE) as f32);
        ibm.extend_from_slice(&m);
    }
    let ibm_acc = b.floats(&ibm, "MAT4", 16, false);

    let mesh_node = nodes.len();
    nodes.push(json!({"name": "body", "mesh": 0, "skin": 0}));

    // The animation.
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut vals = Vec::new();
    for j in 0..j_count {
        let mut jr = rng.fork(j as u64);
        let motion = Motion::new(&mut jr, j);
        let shared = key_times(&mut jr, a.keys);
        let shared_acc = match a.inputs {
            Inputs::PerJoint => Some(b.floats(&shared, "SCALAR", 1, true)),
            Inputs::PerChannel => None,
        };
        for (p, path) in ["translation", "rotation", "scale"].iter().enumerate() {
            let times = match a.inputs {
                Inputs::PerJoint => shared.clone(),
                // The first sampler reuses the joint's draw; the others get their own jitter.
                Inputs::PerChannel if p == 0 => shared.clone(),
                Inputs::PerChannel => key_times(&mut jr.fork(p as u64), a.keys),
            };
            // Checked in release builds too: the bake's input must be strictly increasing.
            assert!(times[0] >= 0.0 && times.windows(2).all(|w| w[0] < w[1]));
            let input = shared_acc.unwrap_or_else(|| b.floats(&times, "SCALAR", 1, true));
            vals.clear();
            for &t in &times {
                let t = t as f64;
                match p {
                    0 => to_f32(motion.translation(t), &mut vals),
                    1 => to_f32(motion.rotation(t), &mut vals),
                    _ => to_f32(motion.scale(t), &mut vals),
                }
            }
            if p == 1 {
                for q in vals.chunks_exact(4) {
                    let n = q.iter().map(|&x| x as f64 * x as f64).sum::<f64>().sqrt();
                    assert!((n - 1.0).abs() < 1e-6, "non-unit quaternion {q:?}");
                }
            }
            let (ty, width) = if p == 1 { ("VEC4", 4) } else { ("VEC3", 3) };
            let output = b.floats(&vals, ty, width, false);
            samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
            channels.push(json!({
                "sampler": samplers.len() - 1,
                "target": {"node": j, "path": path}
            }));
        }
    }

    let doc = json!({
        "asset": {"version": "2.0", "generator": "gltf-resample examples/gen_asset"},
        "scene": 0,
        "scenes": [{"nodes": [0, mesh_node]}],
        "nodes": nodes,
        "meshes": [{
            "name": "body",
            "primitives": [{
                "attributes": {"POSITION": pos_acc, "JOINTS_0": joints_acc, "WEIGHTS_0": weights_acc},
                "indices": idx_acc,
                "mode": 4
            }]
        }],
        "skins": [{"inverseBindMatrices": ibm_acc, "skeleton": 0, "joints": (0..j_count).collect::<Vec<_>>()}],
        "animations": [{"name": "bench", "samplers": samplers, "channels": channels}],
        "accessors": std::mem::take(&mut b.accessors),
        "bufferViews": std::mem::take(&mut b.views),
        "buffers": [{"byteLength": b.bin.len()}],
    });
    (doc, b.bin)
}

/// Percent-encodes a file name for a glTF URI (RFC 3986 unreserved characters pass).
fn uri_encode(name: &str) -> String {
    let mut s = String::new();
    for byte in name.bytes() {
        if byte.is_ascii_alphanumeric() || b"-._~".contains(&byte) {
            s.push(byte as char);
        } else {
            s.push_str(&format!("%{byte:02X}"));
        }
    }
    s
}

fn write(out: &Path, mut doc: Value, bin: Vec<u8>) -> std::io::Result<u64> {
    let glb = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    if glb {
        let mut json = serde_json::to_vec(&doc)?;
        while json.len() % 4 != 0 {
            json.push(b' ');
        }
        let mut bin = bin;
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let total32 = u32::try_from(total)
            .map_err(|_| std::io::Error::other("asset too large for GLB (4 GiB)"))?;
        let mut f = Vec::with_capacity(total);
        f.extend_from_slice(b"glTF");
        f.extend_from_slice(&2u32.to_le_bytes());
        f.extend_from_slice(&total32.to_le_bytes());
        f.extend_from_slice(&(json.len() as u32).to_le_bytes());
        f.extend_from_slice(b"JSON");
        f.extend_from_slice(&json);
        f.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        f.extend_from_slice(b"BIN\0");
        f.extend_from_slice(&bin);
        fs::write(out, &f)?;
        Ok(f.len() as u64)
    } else {
        let stem = out
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| std::io::Error::other("output name is not valid UTF-8"))?;
        let bin_name = format!("{stem}.bin");
        doc["buffers"][0]["uri"] = json!(uri_encode(&bin_name));
        let json = serde_json::to_vec(&doc)?;
        fs::write(out, &json)?;
        fs::write(out.with_file_name(&bin_name), &bin)?;
        Ok((json.len() + bin.len()) as u64)
    }
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("gen_asset: {e}");
            return ExitCode::from(2);
        }
    };
    let (doc, bin) = build(&args);
    let channels = doc["animations"][0]["channels"].as_array().unwrap().len();
    let keys = channels * args.keys;
    match write(&args.out, doc, bin) {
        Ok(bytes) => {
            eprintln!(
                "gen_asset: wrote {}: {} joints, {channels} channels, {keys} keys, {bytes} bytes",
                args.out.display(),
                args.joints
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gen_asset: {}: {e}", args.out.display());
            ExitCode::from(2)
        }
    }
}
