//! Bytes out: the document edit (new animation storage, compaction, index remapping) and the
//! `.glb` / `.gltf` + `.bin` / embedded encodings, written atomically.
//!
//! PHASE-0 SCAFFOLD: the public API below is fixed; the implementation is being written.

use std::path::{Path, PathBuf};

use crate::bake::BakedAnimation;
use crate::error::{Result, Warning};
use crate::io::source::Asset;

/// The output encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// Binary glTF with one BIN chunk.
    Glb,
    /// `.gltf` JSON with a `.bin` beside it.
    Gltf,
    /// `.gltf` JSON with every buffer as a data: URI.
    Embedded,
}

impl OutputFormat {
    /// The encoding `asset` itself is in: GLB, embedded (every buffer a data: URI), or `.gltf`.
    pub fn of_asset(asset: &Asset) -> Self {
        let _ = asset;
        OutputFormat::Gltf
    }

    /// The `--format` name: `glb`, `gltf`, `embedded`.
    pub fn name(self) -> &'static str {
        match self {
            OutputFormat::Glb => "glb",
            OutputFormat::Gltf => "gltf",
            OutputFormat::Embedded => "embedded",
        }
    }

    /// The format an output name asks for: `.glb` → Glb, `.gltf` → Gltf (Embedded with `embed`).
    pub fn from_path(out: &Path, embed: bool) -> Result<Self> {
        let _ = (out, embed);
        Err(crate::error::Error::usage("writer not written yet"))
    }
}

/// The files an output consists of, in memory: the main file first, then a `.bin` and any
/// copied images. Nothing is on disk until [`write_atomic`].
#[derive(Debug, Clone)]
pub struct Encoded {
    /// `(path, bytes)` of every file to write.
    pub files: Vec<(PathBuf, Vec<u8>)>,
    /// Warnings (e.g. an external image that could not be found).
    pub warnings: Vec<Warning>,
}

/// Build the output document for `asset` with the baked animations replacing their samplers.
pub fn encode(
    asset: &Asset,
    baked: &[BakedAnimation],
    out: &Path,
    format: OutputFormat,
) -> Result<Encoded> {
    let _ = (asset, baked, out, format);
    Err(crate::error::Error::usage("writer not written yet"))
}

/// Write every file of `encoded` (temporary file in the same folder, then rename).
/// Returns the total bytes written.
pub fn write_atomic(encoded: &Encoded) -> Result<u64> {
    let _ = encoded;
    Err(crate::error::Error::usage("writer not written yet"))
}

/// Whether `a` and `b` name the same file (canonical paths when both exist).
pub fn same_file(a: &Path, b: &Path) -> bool {
    let _ = (a, b);
    false
}
