//! One kernel of `benches/kernels.rs`, timed in a plain loop: for alternating runs of two
//! builds (`benches/kernel_ab.sh`) and for counting instructions per sample under
//! cachegrind, where criterion's own work would blur the count.
//!
//! ```sh
//! cargo run --release --example kernel_rate -- sample rotation-log 2000
//! ```
//!
//! MODE is `sample` (a prebuilt curve's `sample_grid`) or `build` (the curve built from the
//! track, then sampled: what a bake worker does); KERNEL is `rotation-log` or `vec3`; REPS
//! the number of passes over the track's 30 fps grid. Prints one line to stdout:
//! `MODE KERNEL: R M samples/s (N samples x REPS)`. Exit status 2 on bad arguments.

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use gltf_resample::grid::grid;
use gltf_resample::options::SplineOptions;
use gltf_resample::spline::{curve, sample_grid};
use gltf_resample::{Interpolation, TargetPath};

#[path = "../benches/common/tracks.rs"]
mod tracks;
use tracks::{track, Rng, KEYS};

const USAGE: &str = "usage: kernel_rate sample|build rotation-log|vec3 REPS";

fn run(mode: &str, kernel: &str, reps: usize) -> Result<String, String> {
    // The bench's own order of tracks, so that each kernel sees the bench's data.
    let mut rng = Rng(1);
    let vec3 = track(TargetPath::Translation, Interpolation::Linear, 3, &mut rng);
    let rotation = track(TargetPath::Rotation, Interpolation::Linear, 4, &mut rng);
    let tr = match kernel {
        "rotation-log" => rotation,
        "vec3" => vec3,
        _ => return Err(USAGE.into()),
    };
    let (Some(&t0), Some(&t1)) = (tr.times.first(), tr.times.get(KEYS - 1)) else {
        return Err("no keys".into());
    };
    let g = grid(t0, t1, 30.0).map_err(|e| e.to_string())?;
    let opts = SplineOptions::default();
    let (built, _) = curve(&tr, &opts).map_err(|e| e.to_string())?;
    let mut out = vec![0f32; g.eval.len() * built.width()];
    let start = Instant::now();
    for _ in 0..reps {
        match mode {
            "sample" => built.sample_grid(black_box(&g.eval), black_box(&mut out)),
            "build" => {
                let (v, _, _) =
                    sample_grid(black_box(&tr), &opts, &g.eval).map_err(|e| e.to_string())?;
                black_box(v);
            }
            _ => return Err(USAGE.into()),
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let n = g.eval.len();
    Ok(format!(
        "{mode} {kernel}: {:.2} M samples/s ({n} samples x {reps})",
        (n * reps) as f64 / secs / 1e6
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(mode), Some(kernel), Some(Ok(reps))) = (
        args.first(),
        args.get(1),
        args.get(2).map(|r| r.parse::<usize>()),
    ) else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    match run(mode, kernel, reps) {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("kernel_rate: {e}");
            ExitCode::from(2)
        }
    }
}
