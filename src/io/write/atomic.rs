//! Writing output files atomically: each file to a temporary beside its destination, then
//! every temporary renamed over its destination, the main file last, so that a reader never
//! sees a half-written asset or a new `.gltf` beside an old `.bin`. Also the fault-injection
//! hook the tests of that promise use.

use std::fs::{self, OpenOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::uri::folder_of;
use super::{Content, Encoded};
use crate::error::{Error, Result};

/// Makes temporary names unique within this process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Write `bytes` to a new temporary file beside `dest`; returns its path.
///
/// No fsync: the promise is that a reader never sees a half-written asset, even if this
/// process is killed mid-write, and renaming a complete temporary over the destination
/// keeps it (the kernel has every byte once `write` returns). Surviving a power cut or a
/// kernel crash is a different promise (durability), which would cost an fsync of every
/// output, waiting on the disk, and is left to the caller (`sync`, or the build system that
/// owns the files).
pub(super) fn write_temp(dest: &Path, content: &Content) -> Result<PathBuf> {
    let (tmp, mut file) = create_temp(dest)?;
    let written = content.write_to(&mut file);
    drop(file);
    match written {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(Error::io(dest, &e))
        }
    }
}

/// A new, empty temporary file beside `dest` (`.NAME.tmp-PID-N`), open for reading and
/// writing (a mapping of it needs both), and its path.
pub(super) fn create_temp(dest: &Path) -> Result<(PathBuf, fs::File)> {
    let name = dest.file_name().ok_or_else(|| {
        Error::io(
            dest,
            &std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        )
    })?;
    let dir = folder_of(dest);
    let pid = std::process::id();
    let mut attempts = 0;
    loop {
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{}.tmp-{pid}-{n}", name.to_string_lossy()));
        match OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempts < 100 => {
                attempts += 1;
            }
            Err(e) => return Err(Error::io(dest, &e)),
        }
    }
}

/// The environment variable of the fault-injection hook in [`write_atomic`].
pub const FAULT_ENV: &str = "GLTF_RESAMPLE_FAULT";

/// Fault injection for tests of the kill guarantee: with `GLTF_RESAMPLE_FAULT=abort-before-rename`
/// the process aborts (`std::process::abort`, as abrupt as a `kill -9`: no destructors, no
/// clean-up) once every temporary file of a [`write_atomic`] call is written (not synced) and
/// before the first rename. What is left is what a kill at the worst moment leaves: the
/// destinations untouched and `.NAME.tmp-PID-N` files beside them. Any other value, or no
/// variable, does nothing.
fn fault_before_rename() {
    if std::env::var_os(FAULT_ENV).is_some_and(|v| v == "abort-before-rename") {
        std::process::abort();
    }
}

/// Write every file of `encoded` (temporary file in the same folder, then rename).
/// Returns the total bytes written.
///
/// All temporaries are written before the first rename (not fsynced: see `write_temp`); the main file (the
/// first) is renamed last, so a reader never sees a new `.gltf` pointing at an old `.bin`.
/// On failure every temporary not yet renamed is removed and the error names the
/// destination.
///
/// Temporary files are named `.NAME.tmp-PID-N` (NAME the destination's file name, PID this
/// process, N a counter). If the process is killed before a rename, such a file may be left
/// beside the destination, which itself is untouched; the leftover is safe to delete. Files
/// of that name from other runs are never touched. See [`FAULT_ENV`] for the test hook.
pub fn write_atomic(encoded: &Encoded) -> Result<u64> {
    let mut temps: Vec<(PathBuf, &Path)> = Vec::with_capacity(encoded.files.len());
    let mut result = Ok(());
    for (dest, content) in &encoded.files {
        match write_temp(dest, content) {
            Ok(tmp) => temps.push((tmp, dest)),
            Err(e) => {
                result = Err(e);
                break;
            }
        }
    }
    rename_all(result, temps)?;
    Ok(encoded.files.iter().map(|(_, b)| b.len() as u64).sum())
}

/// The end of [`write_atomic`]: when `written` is Ok, rename every temporary over its
/// destination, the first (the main file) last; then remove any temporary left.
pub(super) fn rename_all(written: Result<()>, mut temps: Vec<(PathBuf, &Path)>) -> Result<()> {
    let mut result = written;
    if result.is_ok() {
        fault_before_rename();
        while let Some((tmp, dest)) = temps.pop() {
            if let Err(e) = fs::rename(&tmp, dest) {
                let _ = fs::remove_file(&tmp);
                result = Err(Error::io(dest, &e));
                break;
            }
        }
    }
    for (tmp, _) in temps {
        let _ = fs::remove_file(tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names in `dir`, sorted.
    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn write_atomic_replaces_and_leaves_no_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        let main = dir.path().join("o.gltf");
        let bin = dir.path().join("o.bin");
        fs::write(&main, b"old").unwrap();
        let enc = Encoded {
            files: vec![
                (main.clone(), b"new main".to_vec().into()),
                (bin.clone(), vec![1, 2, 3].into()),
            ],
            warnings: Vec::new(),
        };
        assert_eq!(write_atomic(&enc).unwrap(), 11);
        assert_eq!(fs::read(&main).unwrap(), b"new main");
        assert_eq!(fs::read(&bin).unwrap(), [1, 2, 3]);
        assert_eq!(listing(dir.path()), ["o.bin", "o.gltf"]);
        // Again over the existing files.
        assert_eq!(write_atomic(&enc).unwrap(), 11);
        assert_eq!(listing(dir.path()), ["o.bin", "o.gltf"]);
    }

    #[test]
    fn write_atomic_failure_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let main = dir.path().join("o.gltf");
        let missing = dir.path().join("no such folder").join("o.bin");
        let enc = Encoded {
            files: vec![
                (main.clone(), b"main".to_vec().into()),
                (missing.clone(), vec![1].into()),
            ],
            warnings: Vec::new(),
        };
        let e = write_atomic(&enc).unwrap_err();
        assert_eq!(e.kind, crate::ErrorKind::Io);
        assert_eq!(e.file.as_deref(), Some(missing.as_path()));
        assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));

        // Renaming onto a folder fails after the temporaries exist: they are removed, and the
        // main file (renamed last) was not replaced.
        fs::write(&main, b"old").unwrap();
        let blocker = dir.path().join("o.bin");
        fs::create_dir(&blocker).unwrap();
        fs::write(blocker.join("x"), b"x").unwrap();
        let enc = Encoded {
            files: vec![
                (main.clone(), b"main".to_vec().into()),
                (blocker.clone(), vec![1].into()),
            ],
            warnings: Vec::new(),
        };
        let e = write_atomic(&enc).unwrap_err();
        assert_eq!(e.file.as_deref(), Some(blocker.as_path()));
        assert_eq!(fs::read(&main).unwrap(), b"old");
        assert_eq!(listing(dir.path()), ["o.bin", "o.gltf"]);
    }
}
