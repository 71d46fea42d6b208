//! gltf-resample: bake glTF 2.0 animations into dense LINEAR tracks that follow smooth curves.
//!
//! The data flows one way:
//!
//! ```text
//! io::source (bytes, buffers) ─► io::animation (tracks) ─► spline (curves) ─► bake (grid, rayon) ─► io::write
//! ```
//!
//! [`process::bake_file`] runs that chain for one file; it is what the `gltf-resample bake`
//! command calls for each input.

pub mod bake;
pub mod batch;
pub mod error;
pub mod grid;
pub mod inspect;
pub mod io;
pub mod options;
pub mod plot;
pub mod process;
pub mod spline;
pub mod track;

pub use bake::{bake, BakeStats, Baked, BakedAnimation, BakedSampler};
pub use error::{Error, ErrorKind, Result, Warning};
pub use io::animation::read_animations;
pub use io::source::{read_asset, Asset};
pub use io::write::{encode, write_atomic, OutputFormat};
pub use options::{BakeOptions, Ends, LinearMode, Overshoot, RotationMode, SplineOptions};
pub use process::{bake_file, bake_to_memory, FileReport};
pub use track::{Animation, AnimationSet, Interpolation, TargetPath, Track};
