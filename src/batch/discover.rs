//! The plan of a batch: the PATHs walked for inputs, each input's output path, and the
//! refusals of anything that could overwrite by surprise (see the module above).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::error::{Code, Error, Result};
use crate::io::write::OutputFormat;

use super::Shard;

/// Where outputs go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// `-o FILE`: exactly one input file.
    File(PathBuf),
    /// `--out-dir DIR`: each output at the input's relative path under DIR.
    OutDir(PathBuf),
    /// `--in-place`: each input replaced atomically.
    InPlace,
}

/// One input and where its output goes (what [`plan`] makes and [`run`](super::run) bakes).
pub use crate::process::Job;

/// The inputs a PATH stands for: itself if it is a file, or every `*.gltf` / `*.glb` below
/// it (hidden folders and `skip` not entered), each with its path relative to the PATH's root.
fn discover(path: &Path, skip: Option<&Path>, out: &mut Vec<(PathBuf, PathBuf)>) -> Result<()> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, &e))?;
    if meta.is_file() {
        let name = path
            .file_name()
            .map(PathBuf::from)
            .unwrap_or_else(|| path.to_path_buf());
        out.push((path.to_path_buf(), name));
        return Ok(());
    }
    let skip = skip.and_then(|s| s.canonicalize().ok());
    // Every folder entered, by canonical path: a symlink back up the tree (or two links to
    // one folder) is entered once, so the walk ends and no file is found twice.
    let mut visited: BTreeSet<PathBuf> = BTreeSet::new();
    let mut stack = vec![path.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let canonical = dir.canonicalize().map_err(|e| Error::io(&dir, &e))?;
        if skip.as_ref() == Some(&canonical) || !visited.insert(canonical) {
            continue;
        }
        let mut entries: Vec<_> = std::fs::read_dir(&dir)
            .map_err(|e| Error::io(&dir, &e))?
            .filter_map(|e| e.ok())
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for entry in entries {
            let p = entry.path();
            let name = entry.file_name();
            let name = name.to_string_lossy();
            let Ok(ft) = entry.file_type() else { continue };
            let is_dir = ft.is_dir() || (ft.is_symlink() && p.is_dir());
            if is_dir {
                if !name.starts_with('.') {
                    stack.push(p);
                }
            } else if is_asset_name(&p) {
                let rel = p
                    .strip_prefix(path)
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|_| p.clone());
                out.push((p, rel));
            }
        }
    }
    Ok(())
}

/// Whether a file name ends in `.gltf` or `.glb` (any case).
pub fn is_asset_name(p: &Path) -> bool {
    matches!(
        p.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Some("gltf") | Some("glb")
    )
}

/// The extension an output of `format` has (`None`: the input's own).
fn with_format_extension(p: &Path, format: Option<OutputFormat>) -> PathBuf {
    match format {
        Some(OutputFormat::Glb) => p.with_extension("glb"),
        Some(OutputFormat::Gltf) | Some(OutputFormat::Embedded) => p.with_extension("gltf"),
        None => p.to_path_buf(),
    }
}

/// How [`plan`] chooses each output's format: the command line's `--format` and `--embed`.
///
/// `#[non_exhaustive]`: start from [`PlanOptions::default`] (each input keeps its format)
/// and set what differs, e.g. `PlanOptions::default().with_format(Some(OutputFormat::Glb))`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct PlanOptions {
    /// `--format`: every output in this format (`None`: keep each input's; with
    /// [`Destination::File`] the output name decides, and this must agree with it).
    pub format: Option<OutputFormat>,
    /// `--embed`: a `.gltf` output carries its buffers as `data:` URIs.
    pub embed: bool,
    /// `--shard K/N`: keep only the inputs in this share (each decided by its path relative
    /// to the PATH it was found under); everything [`plan`] refuses is still checked over the
    /// whole batch, so every shard of one batch refuses the same things.
    pub shard: Shard,
}

impl PlanOptions {
    /// These options with [`PlanOptions::format`] set.
    pub fn with_format(mut self, format: Option<OutputFormat>) -> Self {
        self.format = format;
        self
    }

    /// These options with [`PlanOptions::embed`] set.
    pub fn with_embed(mut self, embed: bool) -> Self {
        self.embed = embed;
        self
    }

    /// These options with [`PlanOptions::shard`] set.
    pub fn with_shard(mut self, shard: Shard) -> Self {
        self.shard = shard;
        self
    }
}

/// The inputs PATHs stand for, by the walk of this module's documentation: each as
/// `(input, path relative to the PATH it was found under)`, sorted by input, each file once
/// (a file named twice, or through its folder, is one input). Folders `skip` (the output
/// folder) are not entered. `inspect` and `plot` take their FILEs through this too.
pub fn inputs(paths: &[PathBuf], skip: Option<&Path>) -> Result<Vec<(PathBuf, PathBuf)>> {
    if paths.is_empty() {
        return Err(Error::usage(Code::NoInput, "no input given"));
    }
    let mut found = Vec::new();
    for p in paths {
        discover(p, skip, &mut found)?;
    }
    // The same input named twice (a file and its folder) is one job.
    let mut by_key: BTreeMap<PathBuf, (PathBuf, PathBuf)> = BTreeMap::new();
    for (input, rel) in found {
        let key = input.canonicalize().unwrap_or_else(|_| input.clone());
        by_key.entry(key).or_insert((input, rel));
    }
    // Inputs as the user named them (for messages), in a stable order.
    let by_input: BTreeMap<PathBuf, PathBuf> = by_key.into_values().collect();
    Ok(by_input.into_iter().collect())
}

/// Turn PATHs and a destination into jobs, sorted by input path and free of collisions.
///
/// `options` gives the output format ([`PlanOptions`]); with `Destination::File` the output
/// name decides the format (`embed` selects embedded for `.gltf`).
pub fn plan(paths: &[PathBuf], dest: &Destination, options: &PlanOptions) -> Result<Vec<Job>> {
    let PlanOptions {
        format,
        embed,
        shard,
    } = *options;
    let skip = match dest {
        Destination::OutDir(d) => Some(d.as_path()),
        _ => None,
    };
    let by_input: BTreeMap<PathBuf, PathBuf> = inputs(paths, skip)?.into_iter().collect();
    // The shard is taken last, so every check below sees the whole batch: two inputs that
    // would write one output, or share one .bin, are refused on every machine alike.
    let kept: BTreeSet<PathBuf> = by_input
        .iter()
        .filter(|(_, rel)| shard.contains(rel))
        .map(|(input, _)| input.clone())
        .collect();
    let mut jobs = Vec::with_capacity(by_input.len());
    match dest {
        Destination::File(out) => {
            let mut inputs = by_input.into_keys();
            let (Some(input), None) = (inputs.next(), inputs.next()) else {
                return Err(Error::usage(
                    Code::OptionConflict,
                    "-o takes exactly one input file; use --out-dir DIR or --in-place for several",
                ));
            };
            let fmt = match format {
                Some(f) => {
                    let named = OutputFormat::from_path(out, f == OutputFormat::Embedded)?;
                    if named != f {
                        return Err(Error::usage(
                            Code::OptionConflict,
                            format!(
                                "--format {} does not match the output name {}",
                                f.name(),
                                out.display()
                            ),
                        ));
                    }
                    f
                }
                None => OutputFormat::from_path(out, embed)?,
            };
            jobs.push(Job {
                input,
                output: out.clone(),
                format: Some(fmt),
                in_place: false,
            });
        }
        Destination::OutDir(dir) => {
            let format = format.or(if embed {
                Some(OutputFormat::Embedded)
            } else {
                None
            });
            for (input, rel) in by_input {
                let output = with_format_extension(&dir.join(rel), format);
                jobs.push(Job {
                    input,
                    output,
                    format,
                    in_place: false,
                });
            }
        }
        Destination::InPlace => {
            if let Some(f) = format {
                return Err(Error::usage(
                    Code::OptionConflict,
                    format!(
                        "--in-place keeps each file's format; --format {} would write a new file",
                        f.name()
                    ),
                ));
            }
            for input in by_input.into_keys() {
                jobs.push(Job {
                    output: input.clone(),
                    input,
                    format: None,
                    in_place: true,
                });
            }
            refuse_shared_bins(&jobs)?;
        }
    }
    // Two inputs that would write the same output (a.gltf and a.glb with --format glb).
    let mut seen: BTreeMap<&Path, &Path> = BTreeMap::new();
    for j in &jobs {
        if let Some(other) = seen.insert(&j.output, &j.input) {
            return Err(Error::usage(
                Code::OutputCollision,
                format!(
                    "{} and {} would both be written to {}",
                    other.display(),
                    j.input.display(),
                    j.output.display()
                ),
            ));
        }
    }
    jobs.retain(|j| kept.contains(&j.input));
    Ok(jobs)
}

/// Largest `.gltf` (or `.glb` JSON chunk) whose JSON [`refuse_shared_bins`] reads; bigger
/// ones are left to the bake (which reads them under its own limits) and not looked at here.
const PEEK_MAX_BYTES: u64 = 64 << 20;

/// The JSON of a `.gltf`, or of a `.glb`'s JSON chunk (only the chunk is read); `None`
/// when it cannot be read or parsed (the bake reports that) or is larger than
/// [`PEEK_MAX_BYTES`].
fn peek_json(input: &Path) -> Option<serde_json::Value> {
    use std::io::Read;
    let ext = input
        .extension()
        .and_then(|e| e.to_str())?
        .to_ascii_lowercase();
    let meta = std::fs::metadata(input).ok()?;
    if !meta.is_file() {
        return None;
    }
    let text = match ext.as_str() {
        "gltf" if meta.len() <= PEEK_MAX_BYTES => std::fs::read(input).ok()?,
        "glb" => {
            // Header (magic, version, length), then the first chunk's length and type.
            let mut file = std::fs::File::open(input).ok()?;
            let mut head = [0u8; 20];
            file.read_exact(&mut head).ok()?;
            let word =
                |i: usize| u32::from_le_bytes([head[i], head[i + 1], head[i + 2], head[i + 3]]);
            if &head[..4] != crate::io::glb::MAGIC || word(16) != crate::io::glb::CHUNK_JSON {
                return None;
            }
            let len = u64::from(word(12));
            if len > PEEK_MAX_BYTES {
                return None;
            }
            let mut json = Vec::new();
            file.take(len).read_to_end(&mut json).ok()?;
            json
        }
        _ => return None,
    };
    serde_json::from_slice(&text).ok()
}

/// The external buffer files a `.gltf` or `.glb` reads, canonical; empty when its JSON
/// cannot be peeked at ([`peek_json`]).
fn buffer_files(input: &Path) -> Vec<PathBuf> {
    let Some(dir) = input
        .canonicalize()
        .ok()
        .and_then(|c| c.parent().map(Path::to_path_buf))
    else {
        return Vec::new();
    };
    let Some(doc) = peek_json(input) else {
        return Vec::new();
    };
    doc.get("buffers")
        .and_then(serde_json::Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|b| b.get("uri").and_then(serde_json::Value::as_str))
        .filter(|u| !crate::io::uri::is_data_uri(u))
        .filter_map(|u| crate::io::uri::resolve_relative(&dir, u).ok())
        .collect()
}

/// `--in-place` on `a.gltf` rewrites `a.bin` with a new layout. If another input of the
/// batch (a `.gltf`, or a `.glb` with an external buffer) also reads `a.bin`, it would be
/// baked from the old or the new bytes depending on timing, and left pointing at a file that
/// no longer matches it. Refused before anything is written, naming both assets. (Assets outside the batch that share the `.bin` cannot
/// be seen; `--out-dir` is the safe choice for shared buffers.)
fn refuse_shared_bins(jobs: &[Job]) -> Result<()> {
    let mut readers: BTreeMap<PathBuf, Vec<&Path>> = BTreeMap::new();
    for j in jobs {
        for b in buffer_files(&j.input) {
            readers.entry(b).or_default().push(&j.input);
        }
    }
    for j in jobs {
        let Some(stem) = j.output.file_stem() else {
            continue;
        };
        let mut name = stem.to_os_string();
        name.push(".bin");
        let Ok(bin) = j.output.with_file_name(name).canonicalize() else {
            continue;
        };
        let Some(users) = readers.get(&bin) else {
            continue;
        };
        if let Some(other) = users.iter().find(|u| **u != j.input.as_path()) {
            return Err(Error::usage(
                Code::OutputOverwritesInput,
                format!(
                    "--in-place would rewrite {} for {}, but {} reads it too; bake shared buffers \
                 with --out-dir",
                    bin.display(),
                    j.input.display(),
                    other.display()
                ),
            ));
        }
    }
    Ok(())
}
