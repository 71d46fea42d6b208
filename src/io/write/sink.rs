//! Where an output goes: kept in memory, written atomically from memory, or written with the
//! baked values computed as the output file is written. The bake pipeline
//! (`process::bake_job`) takes the destination as a value and runs the same steps for each;
//! this module names the three and delivers encoded files to the first two (the third is
//! `fill`, with `atomic` where the file cannot be filled so).

use std::path::{Path, PathBuf};

use super::{write_atomic, Content, Encoded};
use crate::error::{Error, Result};

/// Where a bake's output files go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sink {
    /// Kept in memory and handed back; nothing is written (`bake --check`, a caller that
    /// wants the bytes).
    Memory,
    /// Written from memory, atomically ([`write_atomic`]), the output's folder created first.
    Files,
    /// As [`Sink::Files`], except that the baked values go straight into the output file, a
    /// run at a time from a worker's own small buffer, instead of into memory for the whole
    /// bake first. Where that cannot be done (not Unix, an embedded output), the output is
    /// written as [`Sink::Files`] writes it: the bytes are the same either way.
    #[default]
    Direct,
}

/// The folder of `output`, created if missing.
pub(crate) fn create_output_dir(output: &Path) -> Result<()> {
    match output.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) => std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, &e)),
        None => Ok(()),
    }
}

/// Hand `encoded` to `sink`: its files back for [`Sink::Memory`]; otherwise the main
/// output's folder created, every file written atomically, and nothing handed back.
pub(crate) fn deliver(encoded: Encoded, sink: Sink) -> Result<Vec<(PathBuf, Content)>> {
    match sink {
        Sink::Memory => Ok(encoded.files),
        Sink::Files | Sink::Direct => {
            if let Some((main, _)) = encoded.files.first() {
                create_output_dir(main)?;
            }
            write_atomic(&encoded)?;
            Ok(Vec::new())
        }
    }
}
