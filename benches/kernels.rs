//! Kernel throughput: samples per second per core of each curve kind, measured on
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
use gltf_resample::{Interpolation, RotationMode, TargetPath};

#[path = "common/tracks.rs"]
mod tracks;
use tracks::{track, Rng, KEYS};

fn kernels(c: &mut Criterion) {
    let mut rng = Rng(1);
    let log = SplineOptions::default();
    let componentwise = SplineOptions::default().with_rotation(RotationMode::Componentwise);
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
