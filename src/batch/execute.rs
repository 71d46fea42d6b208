//! Running a batch's jobs: at most `slots` files in memory at once on the current rayon
//! pool, each written or checked (`--check`), the outcomes handed on in plan order, and the
//! summary of them all.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::error::Result;
use crate::io::write::{Content, Sink};
use crate::options::BakeOptions;
use crate::process::{bake_job, FileReport};

use super::{Job, SCHEMA_VERSION};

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
        Mode::Write => (bake_job(job, opts, Sink::Direct).map(|b| b.report), None),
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
