//! The tracks the kernel measurements run on (shared by `benches/kernels.rs` and
//! `examples/kernel_rate.rs`): K keys at jittered ~30 fps times, smooth values, unit
//! quaternions with random stored signs, deterministic.

use gltf_resample::{Interpolation, TargetPath, Track};

/// Keys per track: the reference asset's K.
pub const KEYS: usize = 4800;

/// A deterministic generator (SplitMix64), so every run measures the same data.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476C_E5B9_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Key times around 30 fps, jittered by up to 30 %, exact in f32 (as decoded tracks are).
fn key_times(rng: &mut Rng) -> Vec<f64> {
    let mut t = 0.0f64;
    (0..KEYS)
        .map(|_| {
            let here = f64::from(t as f32);
            t += (1.0 + 0.6 * (rng.next() - 0.5)) / 30.0;
            here
        })
        .collect()
}

/// Smooth values: a few sines per component, with a little noise.
fn smooth(times: &[f64], width: usize, rng: &mut Rng) -> Vec<f64> {
    let phase: Vec<f64> = (0..width).map(|_| rng.next() * 6.0).collect();
    let mut v = Vec::with_capacity(times.len() * width);
    for &t in times {
        for (c, p) in phase.iter().enumerate() {
            let x = (t * (0.7 + c as f64 * 0.3) + p).sin() + 0.3 * (t * 2.9 + p).cos();
            v.push(x + 0.01 * (rng.next() - 0.5));
        }
    }
    v
}

/// Unit quaternions exp(v / 2) of smooth rotation vectors, with random stored signs.
fn rotations(times: &[f64], rng: &mut Rng) -> Vec<f64> {
    let vecs = smooth(times, 3, rng);
    let mut v = Vec::with_capacity(times.len() * 4);
    for r in vecs.chunks_exact(3) {
        let (x, y, z) = (r[0] * 0.8, r[1] * 0.8, r[2] * 0.8);
        let a = (x * x + y * y + z * z).sqrt();
        let (s, c) = if a > 0.0 {
            ((a.sin()) / a, a.cos())
        } else {
            (1.0, 1.0)
        };
        let sign = if rng.next() < 0.5 { -1.0 } else { 1.0 };
        v.extend([x * s * sign, y * s * sign, z * s * sign, c * sign]);
    }
    v
}

pub fn track(path: TargetPath, interpolation: Interpolation, width: usize, rng: &mut Rng) -> Track {
    let times = key_times(rng);
    let values = match (&path, interpolation) {
        (TargetPath::Rotation, Interpolation::CubicSpline) => {
            // Tangents around the rotation keys: in, value, out per key.
            let keys = rotations(&times, rng);
            let tang = smooth(&times, 4, rng);
            let mut v = Vec::with_capacity(keys.len() * 3);
            for (k, t) in keys.chunks_exact(4).zip(tang.chunks_exact(4)) {
                v.extend(t.iter().map(|x| x * 0.1));
                v.extend_from_slice(k);
                v.extend(t.iter().map(|x| x * 0.1));
            }
            v
        }
        (TargetPath::Rotation, _) => rotations(&times, rng),
        (_, Interpolation::CubicSpline) => {
            let keys = smooth(&times, width, rng);
            let tang = smooth(&times, width, rng);
            let mut v = Vec::with_capacity(keys.len() * 3);
            for (k, t) in keys.chunks_exact(width).zip(tang.chunks_exact(width)) {
                v.extend_from_slice(t);
                v.extend_from_slice(k);
                v.extend_from_slice(t);
            }
            v
        }
        _ => smooth(&times, width, rng),
    };
    Track {
        animation: 0,
        channel: 0,
        sampler: 0,
        node: Some(0),
        path,
        interpolation,
        times,
        width,
        values,
    }
}
