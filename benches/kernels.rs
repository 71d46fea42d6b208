//! Kernel throughput (issue 6): samples per second per core of each curve kind, measured on
//! one track of K keys at jittered ~30 fps times sampled on the 30 fps grid, as the bake does.
//!
//! `cargo bench --bench kernels` (criterion; `-- --quick` for a short run). Each kernel is
//! measured twice: `sample` is `Curve::sample_grid` alone on a prebuilt curve (the inner loop),
//! `build+sample` adds the curve's construction from the track (what a bake worker does per
//! track). Throughput is in samples (one sample = one time; a VEC3 sample is 3 components).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

use gltf_resample::grid::grid;
use gltf_resample::options::SplineOptions;
use gltf_resample::spline::{curve, sample_grid};
use gltf_resample::{Interpolation, RotationMode, TargetPath, Track};

/// Keys per track: the reference asset's K.
const KEYS: usize = 4800;

/// A deterministic generator (SplitMix64), so every run measures the same data.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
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

fn track(path: TargetPath, interpolation: Interpolation, width: usize, rng: &mut Rng) -> Track {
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

fn kernels(c: &mut Criterion) {
    let mut rng = Rng(1);
    let log = SplineOptions::default();
    let componentwise = SplineOptions {
        rotation: RotationMode::Componentwise,
        ..SplineOptions::default()
    };
    let cases = [
        (
            "vector catmull-rom (VEC3)",
            track(TargetPath::Translation, Interpolation::Linear, 3, &mut rng),
            log,
        ),
        (
            "rotation log",
            track(TargetPath::Rotation, Interpolation::Linear, 4, &mut rng),
            log,
        ),
        (
            "rotation componentwise",
            track(TargetPath::Rotation, Interpolation::Linear, 4, &mut rng),
            componentwise,
        ),
        (
            "cubicspline (VEC3)",
            track(
                TargetPath::Translation,
                Interpolation::CubicSpline,
                3,
                &mut rng,
            ),
            log,
        ),
        (
            "cubicspline rotation",
            track(
                TargetPath::Rotation,
                Interpolation::CubicSpline,
                4,
                &mut rng,
            ),
            log,
        ),
    ];
    let mut group = c.benchmark_group("kernels");
    for (name, track, opts) in &cases {
        let (t0, t1) = (track.times[0], track.times[KEYS - 1]);
        let g = grid(t0, t1, 30.0).expect("grid");
        let n = g.eval.len();
        let Ok((built, _)) = curve(track, opts) else {
            panic!("{name}: the curve does not build");
        };
        let mut out = vec![0f32; n * built.width()];
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("sample", name), &g.eval, |b, eval| {
            b.iter(|| built.sample_grid(black_box(eval), black_box(&mut out)))
        });
        group.bench_with_input(
            BenchmarkId::new("build+sample", name),
            &g.eval,
            |b, eval| {
                // What the bake runs: `spline::sample_grid` (one pass for vector tracks).
                b.iter(|| {
                    let Ok((v, _, _)) = sample_grid(black_box(track), opts, eval) else {
                        panic!("{name}: the curve does not build");
                    };
                    black_box(v)
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, kernels);
criterion_main!(benches);
