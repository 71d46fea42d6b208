//! The `gltf-resample` command line: parses arguments, calls the library, maps the outcome
//! to an exit code (0 ok, 1 findings, 2 error). No logic of its own.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, Parser, Subcommand};

use gltf_resample::batch::{plan, run, Destination, Freshness, Mode, Outcome, Summary};
use gltf_resample::inspect::{inspect_file, report, Filter, Gates, InspectOptions, PerKind};
use gltf_resample::io::write::{write_atomic, Content, Encoded};
use gltf_resample::options::{
    check_fps, BakeOptions, Ends, LinearMode, Overshoot, RotationMode, SplineOptions,
};
use gltf_resample::plot::{plot_file, PlotKind};
use gltf_resample::process::human_bytes;
use gltf_resample::{Error, OutputFormat};
use indicatif::{ProgressBar, ProgressStyle};

/// Bake glTF 2.0 animations: smooth Catmull-Rom curves sampled into dense LINEAR tracks.
#[derive(Parser, Debug)]
#[command(name = "gltf-resample", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Bake every LINEAR and CUBICSPLINE sampler into dense LINEAR samples of the smooth curve.
    Bake(BakeArgs),
    /// Measure each channel: the source's kinks, the smooth curve, the bake error (a table or JSON).
    Inspect(InspectArgs),
    /// Draw a channel as SVG, or every channel on one HTML review page.
    Plot(PlotArgs),
}

/// Which channels: shared by inspect and plot.
#[derive(Args, Debug, Clone)]
struct FilterArgs {
    /// Only the animation with this name or index.
    #[arg(long, value_name = "NAME|INDEX")]
    animation: Option<String>,
    /// Only channels matching: a node name or index, a path, NODE/PATH, or a pointer substring.
    #[arg(long, value_name = "SELECTOR")]
    channel: Option<String>,
}

#[derive(Args, Debug)]
struct InspectArgs {
    /// Assets to inspect (.gltf, .glb).
    #[arg(required = true, value_name = "FILE")]
    files: Vec<PathBuf>,
    /// Write one JSON document to stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// Bake-error tolerance for the lowest-fps column: VALUE, or KIND=VALUE,... with kinds
    /// translation (units), rotation (degrees), scale (relative), weights, other.
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE
    )]
    tolerance: String,
    /// Exit 1 when a channel's bake error exceeds this (VALUE or KIND=VALUE,...).
    #[arg(long, value_name = "SPEC")]
    max_bake_error: Vec<String>,
    /// Exit 1 when a channel's smooth curve overshoots its keys by more than this (units).
    #[arg(long, value_name = "SPEC")]
    max_overshoot: Vec<String>,
    /// Exit 1 when a LINEAR source kinks more than this at a key (units/s; rotation deg/s).
    #[arg(long, value_name = "SPEC")]
    max_kink: Vec<String>,
    #[command(flatten)]
    filter: FilterArgs,
    /// Worker threads (default: all cores).
    #[arg(short, long, value_name = "N")]
    jobs: Option<usize>,
    #[command(flatten)]
    curve: CurveArgs,
}

#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("plot_out").args(["output", "html"]).required(true)))]
struct PlotArgs {
    /// The asset (.gltf, .glb).
    file: PathBuf,
    /// Write one channel's chart as SVG (--channel must select exactly one).
    #[arg(short, long, value_name = "OUT.svg")]
    output: Option<PathBuf>,
    /// Write a self-contained review page with a chart per channel, worst first.
    #[arg(long, value_name = "OUT.html")]
    html: Option<PathBuf>,
    /// SVG size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "900x360", value_name = "WxH")]
    size: String,
    #[command(flatten)]
    filter: FilterArgs,
    /// Bake-error tolerance for the lowest-fps metric (as in inspect).
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE
    )]
    tolerance: String,
    #[command(flatten)]
    curve: CurveArgs,
}

/// The curve options shared by every command that builds curves.
#[derive(Args, Debug, Clone)]
struct CurveArgs {
    /// End condition of each track.
    #[arg(long, value_enum, default_value_t = Ends::Reflect)]
    ends: Ends,
    /// Whether a segment may leave the range of its two keys.
    #[arg(long, value_enum, default_value_t = Overshoot::Clamp)]
    overshoot: Overshoot,
    /// How rotations are smoothed.
    #[arg(long, value_enum, default_value_t = RotationMode::Log)]
    rotation: RotationMode,
    /// What LINEAR source samplers become: smoothed, or resampled as the straight segments.
    #[arg(long, value_enum, default_value_t = LinearMode::Smooth)]
    linear: LinearMode,
    /// Samples per second of the baked grid, in (0, 1000].
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
}

#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("dest").args(["output", "out_dir", "in_place"])))]
struct BakeArgs {
    /// Input assets (.gltf, .glb) or folders, walked recursively for *.gltf and *.glb.
    #[arg(required = true, value_name = "PATH")]
    inputs: Vec<PathBuf>,
    /// The output file, for a single input: .glb, or .gltf (a .bin beside it, or --embed).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Write each output at the input's relative path under DIR (folders created).
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// Replace each input atomically.
    #[arg(long)]
    in_place: bool,
    /// Output encoding with --out-dir (default: each input's own).
    #[arg(long, value_enum, value_name = "FORMAT")]
    format: Option<OutputFormat>,
    /// With a .gltf output: embed the buffer as a data: URI instead of writing a .bin.
    #[arg(long)]
    embed: bool,
    /// Stop at the first file that fails (default: report it, bake the rest, exit 2).
    #[arg(long)]
    fail_fast: bool,
    /// Bake in memory and compare with the existing outputs: exit 0 if all are up to date,
    /// 1 if any is missing or differs. Writes nothing.
    #[arg(long)]
    check: bool,
    /// List what would be written (with the .bin of a .gltf output: certain with --format
    /// gltf, "if its buffers are external" when a .gltf keeps its format), and write nothing.
    #[arg(long)]
    dry_run: bool,
    /// One JSON object per file on stdout (JSON Lines), then a summary object.
    #[arg(long)]
    json: bool,
    /// Print the time of each phase (read, decode, bake, encode, write) to stderr.
    #[arg(long)]
    timings: bool,
    /// Worker threads (default: all cores). The output is the same for any count.
    #[arg(short, long, value_name = "N")]
    jobs: Option<usize>,
    /// Print nothing on success (errors and warnings still go to stderr).
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    curve: CurveArgs,
}

impl CurveArgs {
    fn options(&self) -> Result<BakeOptions, Error> {
        check_fps(self.fps)?;
        Ok(BakeOptions {
            spline: SplineOptions {
                ends: self.ends,
                overshoot: self.overshoot,
                rotation: self.rotation,
                linear: self.linear,
            },
            fps: self.fps,
        })
    }
}

/// `--tolerance` when not given: 1 mm-scale for translation, scale and weights, 0.1° rotation.
const DEFAULT_TOLERANCE: &str =
    "translation=0.001,rotation=0.1,scale=0.001,weights=0.001,other=0.001";

/// Exit code of a run whose check found something (a stale output, a threshold exceeded).
const EXIT_FINDINGS: u8 = 1;
/// Exit code of a run that failed on an error.
const EXIT_ERROR: u8 = 2;

fn main() -> ExitCode {
    tune_allocator();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_error(&e),
    };
    let outcome = match cli.command {
        Command::Bake(args) => bake_command(&args),
        Command::Inspect(args) => inspect_command(&args),
        Command::Plot(args) => plot_command(&args),
    };
    match outcome {
        Ok(code) => code,
        Err(e) => {
            print_error(&e);
            ExitCode::from(EXIT_ERROR)
        }
    }
}

/// Keep freed memory for reuse instead of handing it back to the kernel.
///
/// A bake frees and reallocates per-track buffers of a few hundred KB thousands of times.
/// glibc's defaults give such blocks back (a heap top over 128 KB is trimmed; the mmap
/// threshold moves with each free), so the next track's buffer is fresh memory and every
/// 4 KB page of it costs a page fault: 87 k faults and 0.34–0.51 s of system time for the
/// reference asset. Blocks up to 32 MB now come from the heaps and up to 256 MB of free heap
/// is kept; buffers larger than 32 MB (a whole input file) are still mapped and unmapped on
/// their own. The output does not depend on it; peak RSS does not grow, since a kept block is
/// reused before new memory is asked for.
fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets allocator parameters; it is called before any other thread
    // exists, and both values are within glibc's documented ranges.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}

/// Help and version as clap prints them (exit 0); any parse error as one line (exit 2).
fn clap_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        let _ = e.print();
        return ExitCode::from(EXIT_ERROR);
    }
    let text = e.render().to_string();
    let first = text.lines().next().unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let _ = writeln!(std::io::stderr(), "error: {first} (see --help)");
    ExitCode::from(EXIT_ERROR)
}

fn print_error(err: &Error) {
    let _ = writeln!(std::io::stderr(), "error: {err}");
}

/// A thread pool of `jobs` threads (all cores when `None`).
fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = jobs {
        if n == 0 {
            return Err(Error::usage("-j/--jobs must be at least 1"));
        }
        b = b.num_threads(n);
    }
    b.build()
        .map_err(|e| Error::usage(format!("cannot start {jobs:?} threads: {e}")))
}

/// Plan, run, report. Errors here are usage errors (nothing was processed).
fn bake_command(args: &BakeArgs) -> Result<ExitCode, Error> {
    let opts = args.curve.options()?;
    let dest = match (&args.output, &args.out_dir, args.in_place) {
        (Some(o), _, _) => Destination::File(o.clone()),
        (_, Some(d), _) => Destination::OutDir(d.clone()),
        (_, _, true) => Destination::InPlace,
        _ if args.check || args.dry_run => {
            return Err(Error::usage(
                "--check and --dry-run need -o OUT, --out-dir DIR or --in-place",
            ))
        }
        _ => {
            return Err(Error::usage(
                "no destination: give -o OUT (one input), --out-dir DIR or --in-place",
            ))
        }
    };
    let jobs = plan(&args.inputs, &dest, args.format, args.embed)?;
    if args.dry_run {
        let mut out = std::io::stdout().lock();
        for j in &jobs {
            let bin = dry_run_bin(j);
            let line = if args.json {
                let mut v = serde_json::json!({"input": j.input, "output": j.output,
                                               "status": "would-write"});
                if let (Some((bin, sure)), Some(m)) = (&bin, v.as_object_mut()) {
                    let key = if *sure { "bin" } else { "bin_if_external" };
                    m.insert(key.into(), serde_json::json!(bin));
                }
                v.to_string()
            } else {
                let extra = match &bin {
                    Some((b, true)) => format!(" + {}", b.display()),
                    Some((b, false)) => format!(" (+ {} if its buffers are external)", b.display()),
                    None => String::new(),
                };
                format!("{} -> {}{extra}", j.input.display(), j.output.display())
            };
            let _ = writeln!(out, "{line}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let pool = pool(args.jobs)?;
    let mode = if args.check { Mode::Check } else { Mode::Write };
    let show_bar = !args.quiet && !args.json && std::io::stderr().is_terminal() && jobs.len() > 1;
    let bar = if show_bar {
        let b = ProgressBar::new(jobs.len() as u64);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:30} {pos}/{len} files {elapsed} {wide_msg}")
        {
            b.set_style(style);
        }
        b
    } else {
        ProgressBar::hidden()
    };
    let started = Instant::now();
    let reporter = Reporter { args, bar: &bar };
    let outcomes = pool.install(|| {
        run(
            &jobs,
            mode,
            &opts,
            pool.current_num_threads(),
            args.fail_fast,
            &|job| bar.set_message(job.input.display().to_string()),
            &|o| reporter.file(o),
        )
    });
    bar.finish_and_clear();
    let summary = Summary::of(&outcomes, started.elapsed());
    reporter.summary(&summary, jobs.len());
    Ok(if summary.failed > 0 {
        ExitCode::from(EXIT_ERROR)
    } else if summary.not_fresh > 0 {
        ExitCode::from(EXIT_FINDINGS)
    } else {
        ExitCode::SUCCESS
    })
}

/// The `.bin` a job's `.gltf` output would get, without reading the input: `(path, true)`
/// with `--format gltf` (written whenever the asset has any binary data), `(path, false)` when
/// a `.gltf` input keeps its format (written only if its buffers are external, which only
/// reading it would tell), `None` for GLB and embedded outputs.
fn dry_run_bin(j: &gltf_resample::batch::Job) -> Option<(PathBuf, bool)> {
    let stem = j.output.file_stem()?.to_str()?;
    let bin = j.output.with_file_name(format!("{stem}.bin"));
    match j.format {
        Some(OutputFormat::Gltf) => Some((bin, true)),
        Some(_) => None,
        None if OutputFormat::from_path(&j.input, false).ok() == Some(OutputFormat::Gltf) => {
            Some((bin, false))
        }
        None => None,
    }
}

/// Prints outcomes as they arrive: text lines on stderr, or JSON Lines on stdout.
struct Reporter<'a> {
    args: &'a BakeArgs,
    bar: &'a ProgressBar,
}

impl Reporter<'_> {
    /// Print a line to stderr without tearing the progress bar.
    fn err_line(&self, line: &str) {
        if self.bar.is_hidden() {
            let _ = writeln!(std::io::stderr(), "{line}");
        } else {
            self.bar.println(line);
        }
    }

    fn file(&self, o: &Outcome) {
        self.bar.inc(1);
        let input = o.job.input.display();
        match &o.result {
            Ok(r) => {
                for w in &r.warnings {
                    self.err_line(&format!("warning: {input}: {w}"));
                }
                if self.args.timings {
                    let t = &r.timings;
                    self.err_line(&format!(
                        "timings: {input}: read {}, decode {}, bake {}, encode {}, write {}",
                        ms(t.read),
                        ms(t.decode),
                        ms(t.bake),
                        ms(t.encode),
                        ms(t.write)
                    ));
                }
            }
            Err(e) => self.err_line(&format!("error: {e}")),
        }
        if self.args.json {
            let _ = writeln!(std::io::stdout().lock(), "{}", o.to_json());
            return;
        }
        match &o.freshness {
            Some(Freshness::Missing(p)) => {
                self.err_line(&format!("missing: {}", join_paths(p)));
            }
            Some(Freshness::Stale(p)) => self.err_line(&format!("stale: {}", join_paths(p))),
            Some(Freshness::UpToDate) if !self.args.quiet => {
                self.err_line(&format!("up to date: {}", o.job.output.display()));
            }
            _ => {
                if let (Ok(r), false) = (&o.result, self.args.quiet) {
                    self.err_line(&r.summary());
                }
            }
        }
    }

    fn summary(&self, s: &Summary, planned: usize) {
        if self.args.json {
            let v = serde_json::json!({
                "summary": true,
                "files": s.files,
                "planned": planned,
                "failed": s.failed,
                "not_up_to_date": s.not_fresh,
                "channels": s.channels,
                "keys": s.keys,
                "samples": s.samples,
                "bytes_in": s.bytes_in,
                "bytes_out": s.bytes_out,
                "seconds": s.elapsed.as_secs_f64(),
            });
            let _ = writeln!(std::io::stdout().lock(), "{v}");
            return;
        }
        if self.args.quiet || planned <= 1 {
            return;
        }
        let failed = if s.failed > 0 {
            format!(" ({} failed)", s.failed)
        } else {
            String::new()
        };
        let skipped = planned.saturating_sub(s.files);
        let skipped = if skipped > 0 {
            format!(" ({skipped} not started)")
        } else {
            String::new()
        };
        self.err_line(&format!(
            "{} files{failed}{skipped}, {} channels, {} keys -> {} samples, {} -> {}, {:.2} s",
            s.files,
            s.channels,
            s.keys,
            s.samples,
            human_bytes(s.bytes_in),
            human_bytes(s.bytes_out),
            s.elapsed.as_secs_f64()
        ));
    }
}

fn join_paths(p: &[PathBuf]) -> String {
    p.iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1000.0)
}

fn per_kind(base: PerKind, specs: &[String], flag: &str) -> Result<PerKind, Error> {
    specs.iter().try_fold(base, |acc, s| {
        acc.parse_over(s)
            .map_err(|m| Error::usage(format!("{flag} {s}: {m}")))
    })
}

fn inspect_options(curve: &CurveArgs, tolerance: &str) -> Result<InspectOptions, Error> {
    let bake = curve.options()?;
    Ok(InspectOptions {
        spline: bake.spline,
        fps: bake.fps,
        tolerance: per_kind(PerKind::default(), &[tolerance.to_string()], "--tolerance")?,
        gates: Gates::default(),
    })
}

fn filter(f: &FilterArgs) -> Filter {
    Filter {
        animation: f.animation.clone(),
        channel: f.channel.clone(),
    }
}

/// `inspect`: every file reported (an unreadable one as an error line), exit 2 if any could
/// not be read, else 1 if any channel exceeds a threshold, else 0.
fn inspect_command(args: &InspectArgs) -> Result<ExitCode, Error> {
    let mut opts = inspect_options(&args.curve, &args.tolerance)?;
    opts.gates = Gates {
        bake_error: per_kind(PerKind::default(), &args.max_bake_error, "--max-bake-error")?,
        overshoot: per_kind(PerKind::default(), &args.max_overshoot, "--max-overshoot")?,
        kink: per_kind(PerKind::default(), &args.max_kink, "--max-kink")?,
    };
    let filter = filter(&args.filter);
    let pool = pool(args.jobs)?;
    let (mut failed, mut exceeded) = (0usize, 0usize);
    let mut docs = Vec::new();
    let mut out = std::io::stdout().lock();
    for file in &args.files {
        match pool.install(|| inspect_file(file, &opts, &filter)) {
            Ok(f) => {
                for w in &f.warnings {
                    let _ = writeln!(std::io::stderr(), "warning: {}: {w}", file.display());
                }
                exceeded += f.channels.iter().filter(|r| !r.exceeded.is_empty()).count();
                if args.json {
                    docs.push(report::file_json(&f));
                } else {
                    let _ = write!(out, "{}", report::table(&f, &opts));
                }
            }
            Err(e) => {
                failed += 1;
                print_error(&e);
                if args.json {
                    docs.push(report::error_json(file, &e));
                }
            }
        }
    }
    if args.json {
        let doc = report::document_json(docs, &opts);
        let text = serde_json::to_string_pretty(&doc).map_err(|e| Error::usage(e.to_string()))?;
        let _ = writeln!(out, "{text}");
    } else if args.files.len() > 1 {
        let _ = writeln!(
            out,
            "{} files ({} unreadable), {} channels exceed thresholds",
            args.files.len(),
            failed,
            exceeded
        );
    }
    Ok(if failed > 0 {
        ExitCode::from(EXIT_ERROR)
    } else if exceeded > 0 {
        ExitCode::from(EXIT_FINDINGS)
    } else {
        ExitCode::SUCCESS
    })
}

fn parse_size(s: &str) -> Result<(u32, u32), Error> {
    let bad = || Error::usage(format!("--size {s}: expected WIDTHxHEIGHT, e.g. 900x360"));
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let (w, h): (u32, u32) = (
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    );
    if !(64..=10_000).contains(&w) || !(64..=10_000).contains(&h) {
        return Err(Error::usage(format!(
            "--size {s}: each side must be 64..10000 pixels"
        )));
    }
    Ok((w, h))
}

/// `plot`: one SVG or one HTML page, written atomically.
fn plot_command(args: &PlotArgs) -> Result<ExitCode, Error> {
    let opts = inspect_options(&args.curve, &args.tolerance)?;
    let filter = filter(&args.filter);
    let (kind, out) = match (&args.output, &args.html) {
        (Some(o), _) => {
            if args.filter.channel.is_none() {
                return Err(Error::usage(
                    "an SVG shows one channel: give --channel SELECTOR (or use --html)",
                ));
            }
            (
                PlotKind::Svg(parse_size(&args.size)?.0, parse_size(&args.size)?.1),
                o,
            )
        }
        (None, Some(h)) => (PlotKind::Html, h),
        (None, None) => return Err(Error::usage("give -o OUT.svg or --html OUT.html")),
    };
    let text = plot_file(&args.file, &opts, &filter, kind)?;
    let encoded = Encoded {
        files: vec![(out.clone(), Content::from(text.into_bytes()))],
        warnings: Vec::new(),
    };
    write_atomic(&encoded)?;
    Ok(ExitCode::SUCCESS)
}
