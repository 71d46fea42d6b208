//! Batches: many inputs (files and folders) to many outputs, in parallel with bounded memory.
//!
//! [`plan`] turns the command line's PATHs and destination into a list of [`Job`]s (input →
//! output), refusing anything that could overwrite by surprise; [`run`] processes the jobs on
//! the current rayon pool, at most `slots` files (one per worker thread, in the CLI) in memory
//! at once, and hands each outcome to a callback in plan order.
//!
//! The walk: a PATH that is a file is one input; a folder is walked recursively for `*.gltf`
//! and `*.glb` (any case), in name order, skipping hidden folders (`.name`), the output folder,
//! and any folder already entered (symlinks are followed, each real folder once, so a link
//! back up the tree ends). Each input's output path is its path *relative to the PATH it was
//! found under*: `bake assets --out-dir out` writes `out/chars/walk.gltf`, while `bake
//! assets/chars --out-dir out` writes `out/walk.gltf`. Jobs are sorted by input path, so the
//! order of the PATHs changes nothing; two inputs that would write one output are refused.
//! [`PlanOptions::shard`] keeps one [`Shard`] of the inputs, by that relative path (see [`shard`]).

#![warn(missing_docs)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::error::{Code, Error, Result};
use crate::io::write::{Content, OutputFormat, Sink};
use crate::options::BakeOptions;
use crate::process::{bake_job, FileReport};

pub mod shard;
pub use shard::Shard;
/// The version of the layout of `bake --json`'s lines (file lines and the summary line);
/// bumped on any incompatible change.
pub const SCHEMA_VERSION: u32 = 2;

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

/// One input and where its output goes (what [`plan`] makes and [`run`] bakes).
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

/// What to do with each job.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Mode {
    /// Bake and write.
    #[default]
    Write,
    /// Bake in memory and compare with the files on disk; write nothing.
    Check,
}

/// `--check`'s verdict on one output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Freshness {
    /// Every output file exists with exactly the bytes a bake gives now.
    UpToDate,
    /// These output files are missing.
    Missing(Vec<PathBuf>),
    /// These output files differ from what a bake gives now.
    Stale(Vec<PathBuf>),
}

/// The outcome of one job.
#[derive(Debug)]
pub struct Outcome {
    /// The job's position in the plan.
    pub index: usize,
    /// The job.
    pub job: Job,
    /// The report, or the error that stopped this file.
    pub result: Result<FileReport>,
    /// With [`Mode::Check`]: whether the outputs are up to date.
    pub freshness: Option<Freshness>,
}

fn check_outputs(files: &[(PathBuf, Content)]) -> Freshness {
    let mut missing = Vec::new();
    let mut stale = Vec::new();
    for (path, bytes) in files {
        match std::fs::read(path) {
            Ok(disk) if bytes.eq_bytes(&disk) => {}
            Ok(_) => stale.push(path.clone()),
            Err(_) => missing.push(path.clone()),
        }
    }
    if !missing.is_empty() {
        Freshness::Missing(missing)
    } else if !stale.is_empty() {
        Freshness::Stale(stale)
    } else {
        Freshness::UpToDate
    }
}

/// Process one job (the per-file unit of [`run`]).
pub fn run_one(
    job: &Job,
    mode: Mode,
    opts: &BakeOptions,
) -> (Result<FileReport>, Option<Freshness>) {
    match mode {
        Mode::Check => match bake_job(job, opts, Sink::Memory) {
            Err(e) => (Err(e), None),
            Ok(baked) => (Ok(baked.report), Some(check_outputs(&baked.files))),
        },
        Mode::Write => (bake_job(job, opts, Sink::Mapped).map(|b| b.report), None),
    }
}

/// How [`run`] processes a batch: the command line's `--check`, `-j` and `--fail-fast`.
///
/// `#[non_exhaustive]`: start from [`RunOptions::default`] (write, one file in memory per
/// thread of the current rayon pool, keep going after an error) and set what differs, e.g.
/// `RunOptions::default().with_mode(Mode::Check)`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct RunOptions {
    /// Write the outputs, or check them ([`Mode`]).
    pub mode: Mode,
    /// At most this many files in memory at once (at least 1, at most one per job);
    /// `None`: one per thread of the current rayon pool.
    pub slots: Option<usize>,
    /// Start no new file after the first error.
    pub fail_fast: bool,
}

impl RunOptions {
    /// These options with [`RunOptions::mode`] set.
    pub fn with_mode(mut self, mode: Mode) -> Self {
        self.mode = mode;
        self
    }

    /// These options with [`RunOptions::slots`] set.
    pub fn with_slots(mut self, slots: Option<usize>) -> Self {
        self.slots = slots;
        self
    }

    /// These options with [`RunOptions::fail_fast`] set.
    pub fn with_fail_fast(mut self, fail_fast: bool) -> Self {
        self.fail_fast = fail_fast;
        self
    }
}

/// Run every job on the current rayon pool: [`RunOptions::slots`] files at most in memory
/// at once, per-channel work shared on the same pool. `on_start` sees each job as it starts;
/// `on_done` sees each outcome in plan order, as soon as it and all before it are done
/// (both may be called from any worker thread, never two `on_done` at once). With
/// [`RunOptions::fail_fast`], no new file is started after the first error. Returns the
/// outcomes in plan order (jobs never started are left out).
pub fn run(
    jobs: &[Job],
    opts: &BakeOptions,
    options: &RunOptions,
    on_start: &(dyn Fn(&Job) + Sync),
    on_done: &(dyn Fn(&Outcome) + Sync),
) -> Vec<Outcome> {
    let RunOptions {
        mode,
        slots,
        fail_fast,
    } = *options;
    let slots = slots.unwrap_or_else(rayon::current_num_threads);
    let state = RunState {
        jobs,
        mode,
        opts,
        fail_fast,
        on_start,
        on_done,
        next: AtomicUsize::new(0),
        stop: AtomicBool::new(false),
        pending: Mutex::new(Pending::default()),
    };
    // The memory bound. A file is only ever processed inside a *slot task*, and there are
    // exactly `slots` of them alive at any moment: each task takes one job, processes it,
    // and as its very last act spawns its successor (the same slot) for the next job. A
    // task holds one file; the spawn happens after the file's data is dropped.
    //
    // Work stealing cannot break this. While a file's per-channel `par_iter` waits for its
    // pieces, the waiting worker may steal any queued rayon job, including a queued slot
    // task, and run it on top of its stack, so one thread can hold two files. But that
    // stolen task is one of the `slots` tokens, not a new one: the total number of slot
    // tasks (queued or running, on whatever stack) never grows, so at most `slots` files
    // are in memory, whatever the batch size and however the pool schedules. Because a
    // slot task is one file, not a loop over the remaining files, a stolen slot returns
    // after that one file and the file beneath it resumes soon (a loop would pin the
    // suspended file in memory until the whole batch is done).
    let slots = slots.clamp(1, jobs.len().max(1));
    rayon::scope(|s| {
        for _ in 0..slots {
            s.spawn(|s| state.slot(s));
        }
    });
    let pending = state
        .pending
        .into_inner()
        .unwrap_or_else(|p| p.into_inner());
    let mut done = pending.done;
    // Under --fail-fast, later jobs may have finished while an earlier one was never started.
    for (_, o) in pending.waiting {
        on_done(&o);
        done.push(o);
    }
    done
}

/// Outcomes waiting for their predecessors, and those already handed to `on_done`.
#[derive(Default)]
struct Pending {
    /// The index `on_done` wants next.
    want: usize,
    /// Finished outcomes whose predecessors are not all finished.
    waiting: BTreeMap<usize, Outcome>,
    /// Outcomes handed to `on_done`, in plan order.
    done: Vec<Outcome>,
}

/// What the slot tasks of one [`run`] share.
struct RunState<'a> {
    jobs: &'a [Job],
    mode: Mode,
    opts: &'a BakeOptions,
    fail_fast: bool,
    on_start: &'a (dyn Fn(&Job) + Sync),
    on_done: &'a (dyn Fn(&Outcome) + Sync),
    next: AtomicUsize,
    stop: AtomicBool,
    pending: Mutex<Pending>,
}

impl<'a> RunState<'a> {
    /// One slot task: process the next job, then hand the slot on to a new task.
    fn slot<'s>(&'s self, scope: &rayon::Scope<'s>) {
        if self.stop.load(Ordering::SeqCst) {
            return;
        }
        let i = self.next.fetch_add(1, Ordering::SeqCst);
        let Some(job) = self.jobs.get(i) else { return };
        (self.on_start)(job);
        // Everything this file holds in memory lives inside run_one and is dropped when it
        // returns; only the small report travels on.
        let (result, freshness) = run_one(job, self.mode, self.opts);
        if result.is_err() && self.fail_fast {
            self.stop.store(true, Ordering::SeqCst);
        }
        let outcome = Outcome {
            index: i,
            job: job.clone(),
            result,
            freshness,
        };
        {
            let Ok(mut guard) = self.pending.lock() else {
                return;
            };
            let p = &mut *guard;
            p.waiting.insert(i, outcome);
            while let Some(o) = p.waiting.remove(&p.want) {
                (self.on_done)(&o);
                p.done.push(o);
                p.want += 1;
            }
        }
        scope.spawn(move |s| self.slot(s));
    }
}

/// Totals over a batch, for the closing summary line and JSON object.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Summary {
    /// Files processed (started and finished).
    pub files: usize,
    /// Files that failed with an error.
    pub failed: usize,
    /// With `--check`: outputs missing or stale.
    pub not_fresh: usize,
    /// Samplers baked.
    pub channels: usize,
    /// Keys of the baked samplers.
    pub keys: usize,
    /// Samples written.
    pub samples: usize,
    /// With `--reduce`, the samples kept (of `samples`).
    pub samples_kept: Option<usize>,
    /// Input bytes.
    pub bytes_in: u64,
    /// Output bytes.
    pub bytes_out: u64,
    /// Animation bytes of the inputs ([`FileReport::animation_bytes_in`]).
    pub animation_bytes_in: u64,
    /// Animation bytes of the outputs.
    pub animation_bytes_out: u64,
    /// Wall time of the batch.
    pub elapsed: std::time::Duration,
}

impl Summary {
    /// The totals of `outcomes`, which took `elapsed`.
    pub fn of(outcomes: &[Outcome], elapsed: std::time::Duration) -> Self {
        let mut s = Summary {
            elapsed,
            ..Summary::default()
        };
        for o in outcomes {
            s.files += 1;
            match &o.result {
                Ok(r) => {
                    s.channels += r.stats.channels;
                    s.keys += r.stats.keys;
                    s.samples += r.stats.samples;
                    if let Some(k) = r.stats.reduced {
                        s.samples_kept = Some(s.samples_kept.unwrap_or(0) + k);
                    }
                    s.bytes_in += r.bytes_in;
                    s.bytes_out += r.bytes_out;
                    s.animation_bytes_in += r.animation_bytes_in;
                    s.animation_bytes_out += r.animation_bytes_out;
                }
                Err(_) => s.failed += 1,
            }
            if matches!(
                o.freshness,
                Some(Freshness::Missing(_)) | Some(Freshness::Stale(_))
            ) {
                s.not_fresh += 1;
            }
        }
        s
    }
}

impl Outcome {
    /// The JSON Lines object of this file (stable key order, described by
    /// `docs/bake-line.schema.json`): `schema_version` ([`SCHEMA_VERSION`]), `input`,
    /// `output`, `status` (`ok`, `up-to-date`, `missing`, `stale`, `error`), then for an
    /// error `errors` (one diagnostic object) and empty `warnings`, or the per-animation
    /// counts, sizes, timings, empty `errors` and the `warnings` (diagnostic objects, see
    /// [`crate::error::Diagnostic::to_json`]), and `differs` for a stale or missing check.
    pub fn to_json(&self) -> serde_json::Value {
        let o = self;
        use serde_json::{json, Value};
        let status = match (&o.result, &o.freshness) {
            (Err(_), _) => "error",
            (Ok(_), Some(Freshness::UpToDate)) => "up-to-date",
            (Ok(_), Some(Freshness::Missing(_))) => "missing",
            (Ok(_), Some(Freshness::Stale(_))) => "stale",
            (Ok(_), None) => "ok",
        };
        let mut v = json!({"schema_version": SCHEMA_VERSION, "input": o.job.input,
                           "output": o.job.output, "status": status});
        let Value::Object(m) = &mut v else { return v };
        match &o.result {
            Err(e) => {
                m.insert("errors".into(), json!([e.to_json(&o.job.input)]));
                m.insert("warnings".into(), json!([]));
            }
            Ok(r) => {
                let anims: Vec<Value> = r
                    .per_animation
                    .iter()
                    .map(|a| {
                        json!({"index": a.index, "name": a.name, "channels": a.channels,
                           "keys": a.keys, "samples": a.grid, "fps": a.rate.fps,
                           "fps_origin": a.rate.origin.name()})
                    })
                    .collect();
                m.insert("animations".into(), Value::Array(anims));
                m.insert("channels".into(), json!(r.stats.channels));
                if r.stats.pointers > 0 {
                    m.insert("pointers".into(), json!(r.stats.pointers));
                }
                m.insert("kept".into(), json!(r.stats.kept));
                m.insert("keys".into(), json!(r.stats.keys));
                m.insert("samples".into(), json!(r.stats.samples));
                if let Some(k) = r.stats.reduced {
                    m.insert("samples_kept".into(), json!(k));
                }
                m.insert("bytes_in".into(), json!(r.bytes_in));
                m.insert("bytes_out".into(), json!(r.bytes_out));
                m.insert("animation_bytes_in".into(), json!(r.animation_bytes_in));
                m.insert("animation_bytes_out".into(), json!(r.animation_bytes_out));
                let t = &r.timings;
                m.insert(
                "timings_ms".into(),
                json!({"read": t.read.as_secs_f64() * 1e3, "decode": t.decode.as_secs_f64() * 1e3,
                       "bake": t.bake.as_secs_f64() * 1e3, "encode": t.encode.as_secs_f64() * 1e3,
                       "write": t.write.as_secs_f64() * 1e3}),
            );
                m.insert("errors".into(), json!([]));
                let w: Vec<Value> = r
                    .warnings
                    .iter()
                    .map(|w| w.diagnostic().to_json())
                    .collect();
                m.insert("warnings".into(), json!(w));
            }
        }
        if let Some(Freshness::Missing(p) | Freshness::Stale(p)) = &o.freshness {
            m.insert("differs".into(), json!(p));
        }
        v
    }
}
