//! gltf-resample: bake glTF 2.0 animations into dense LINEAR tracks that follow smooth curves.
//!
//! The data flows one way:
//!
//! ```text
//! io::source (bytes, buffers) ─► io::animation (tracks) ─► spline (curves) ─► bake (grid, rayon) ─► io::write
//! ```
//!
//! No module imports one to its right: what the bake hands the writer ([`baked`], with its
//! values' storage in [`samples`]) lives below both.
//!
//! [`process::bake_job`] runs that chain for one file, into a [`Sink`]: kept in memory,
//! written atomically, or (what [`process::bake_file`] and the CLI use) with the baked values
//! written straight into the output file. [`batch::plan`] and [`batch::run`] are
//! what the `gltf-resample bake` command does with its PATHs: find the inputs, decide each
//! output, then bake them in parallel with at most a few files in memory, reporting each
//! file in input order. Outputs are byte-identical whatever the thread count or input order.
//!
//! # Example: one file, step by step
//!
//! ```
//! use gltf_resample::{bake, encode, read_animations, read_asset, write_atomic};
//! use gltf_resample::{BakeOptions, OutputFormat};
//! use std::path::Path;
//!
//! # fn main() -> gltf_resample::Result<()> {
//! let input = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/walk.gltf"));
//! let out_dir = std::env::temp_dir().join(format!("gltf-resample-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&out_dir).map_err(|e| gltf_resample::Error::io(&out_dir, &e))?;
//!
//! // Load: the container, its buffers, then the animation tracks.
//! let asset = read_asset(input)?;
//! let (tracks, _warnings) = read_animations(&asset)?;
//!
//! // Bake with options: 60 samples per second instead of the default 30.
//! let opts = BakeOptions::default().with_fps(60.0);
//! let baked = bake(&tracks, &opts)?;
//! assert!(baked.stats.samples > baked.stats.keys);
//!
//! // Write: encode into output files (a .glb here), then write them atomically.
//! let out = out_dir.join("walk.glb");
//! let encoded = encode(&asset, &baked.animations, &out, OutputFormat::Glb)?;
//! let bytes = write_atomic(&encoded)?;
//! assert_eq!(std::fs::metadata(&out).map(|m| m.len()).ok(), Some(bytes));
//! # let _ = std::fs::remove_dir_all(&out_dir);
//! # Ok(())
//! # }
//! ```
//!
//! # Example: what the CLI does
//!
//! ```
//! use gltf_resample::batch::{plan, run, Destination, Mode, PlanOptions, RunOptions};
//! use gltf_resample::process::{bake_file, bake_job, Job};
//! use gltf_resample::{BakeOptions, Sink};
//! use std::path::Path;
//!
//! # fn main() -> gltf_resample::Result<()> {
//! let input = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/walk.gltf"));
//! let out_dir = std::env::temp_dir().join(format!("gltf-resample-doc-cli-{}", std::process::id()));
//! let opts = BakeOptions::default();
//!
//! // One file: the output name picks the format (.gltf here, so a walk.bin lands beside it).
//! std::fs::create_dir_all(&out_dir).map_err(|e| gltf_resample::Error::io(&out_dir, &e))?;
//! let report = bake_file(input, &out_dir.join("single.gltf"), &opts)?;
//! println!("{}", report.summary());
//! assert!(out_dir.join("single.bin").is_file());
//!
//! // The same bake into memory: the files it would write, and nothing written.
//! let single = out_dir.join("single.gltf");
//! let job = Job { input: input.to_path_buf(), output: single, format: None, in_place: false };
//! let baked = bake_job(&job, &opts, Sink::Memory)?;
//! assert_eq!(baked.report.bytes_out, report.bytes_out);
//! for (path, bytes) in &baked.files {
//!     let on_disk = std::fs::read(path).map_err(|e| gltf_resample::Error::io(path, &e))?;
//!     assert!(bytes.eq_bytes(&on_disk));
//! }
//!
//! // A batch: PATHs (files or folders) and a destination become jobs, run on rayon's pool.
//! // PlanOptions::default() keeps each input's format (`--format`, `--embed` otherwise).
//! let dest = Destination::OutDir(out_dir.join("baked"));
//! let jobs = plan(&[input.to_path_buf()], &dest, &PlanOptions::default())?;
//! // RunOptions::default() writes, one file in memory per thread of the rayon pool.
//! let outcomes = run(&jobs, &opts, &RunOptions::default(), &|_job| {}, &|outcome| {
//!     if let Err(e) = &outcome.result {
//!         eprintln!("error: {e}");
//!     }
//! });
//! assert!(outcomes.iter().all(|o| o.result.is_ok()));
//! assert!(out_dir.join("baked/walk.gltf").is_file());
//!
//! // Mode::Check bakes in memory and compares: the output just written is up to date.
//! let check = RunOptions::default().with_mode(Mode::Check).with_slots(Some(1));
//! let checked = run(&jobs, &opts, &check, &|_| {}, &|_| {});
//! assert_eq!(
//!     checked[0].freshness,
//!     Some(gltf_resample::batch::Freshness::UpToDate)
//! );
//! # let _ = std::fs::remove_dir_all(&out_dir);
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

// The public modules: what a library user reaches for by name. The crate root re-exports the
// one-file pipeline (read, bake, encode, write, or `bake_file` for all four) and its types.
pub mod batch;
pub mod error;
pub mod inspect;
pub mod options;
pub mod plot;
pub mod process;
pub mod reduce;
pub mod track;

// The machinery behind them: public only so the binary, the tests, the benches and the fuzz
// target can reach it, hidden from the documentation, and free to change in any release.
// What a library user needs from them is re-exported below.
#[doc(hidden)]
pub mod bake;
#[doc(hidden)]
pub mod baked;
#[doc(hidden)]
pub mod grid;
#[doc(hidden)]
pub mod io;
// What exists for speed; the only module allowed `unsafe`.
#[allow(unsafe_code)]
mod kernels;
#[doc(hidden)]
pub mod samples;
mod scan;
#[doc(hidden)]
pub mod spline;

pub use bake::{bake, AnimationStats, BakeStats, Baked};
pub use baked::{BakedAnimation, BakedSampler};
pub use error::{Error, ErrorKind, Result, Warning};
pub use io::animation::{read_animations, read_animations_with};
pub use io::source::{parse_asset, read_asset, Asset};
pub use io::write::{encode, write_atomic, Content, Encoded, OutputFormat, Sink};
pub use kernels::memory::tune_allocator;
pub use options::{
    BakeOptions, Ends, Fps, LinearMode, Overshoot, PointerMode, Quantize, RotationMode,
    SplineOptions, Tolerance,
};
pub use process::{bake_file, bake_job, BakedFile, FileReport, Job};
pub use samples::Samples;
pub use spline::{curve, Curve};
pub use track::{Animation, AnimationSet, Interpolation, TargetPath, Track};
