//! Bytes in: `.gltf` / `.glb` containers and their buffers (data: URIs and files, folder-confined).
//!
//! PHASE-0 SCAFFOLD: the public API below is fixed; the implementation is being written.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Result, Warning};

/// The container the asset came in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    /// JSON text, buffers as files or data: URIs.
    Gltf,
    /// Binary glTF: a JSON chunk and an optional BIN chunk.
    Glb,
}

/// A loaded asset: the document as JSON and every buffer's bytes.
#[derive(Debug, Clone)]
pub struct Asset {
    /// The input file.
    pub path: PathBuf,
    /// The folder relative URIs resolve against (and may not leave).
    pub dir: PathBuf,
    /// The input container.
    pub container: Container,
    /// The document, key order preserved.
    pub json: Value,
    /// `buffers[i]`'s bytes, exactly `byteLength` long (a GLB BIN chunk's padding cut).
    pub buffers: Vec<Vec<u8>>,
    /// Size of the input file in bytes.
    pub byte_len: u64,
    /// Legal but suspicious findings while reading.
    pub warnings: Vec<Warning>,
}

/// Read and parse the asset at `path`, resolving its buffers.
pub fn read_asset(path: &Path) -> Result<Asset> {
    let bytes = std::fs::read(path).map_err(|e| crate::error::Error::io(path, &e))?;
    parse_asset(path, bytes)
}

/// Parse `bytes` as the asset at `path` (buffers resolve relative to `path`'s folder).
pub fn parse_asset(path: &Path, bytes: Vec<u8>) -> Result<Asset> {
    let _ = bytes;
    Err(crate::error::Error::input("", "loader not written yet").in_file(path))
}
