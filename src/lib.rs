//! gltf-resample: bake glTF 2.0 animations into dense LINEAR tracks that follow smooth curves.

pub mod bake;
pub mod error;
pub mod grid;
pub mod io;
pub mod options;
pub mod spline;
pub mod track;

pub use error::{Error, ErrorKind, Result, Warning};
