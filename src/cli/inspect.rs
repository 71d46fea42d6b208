//! `gltf-resample inspect`: the thresholds from the flags, the PATHs walked into files as
//! `bake` walks them (the library's [`batch::inputs`]), each file measured by the library
//! and printed as a table, CSV or Markdown (or gathered into one JSON document), and the exit
//! code: 2 if a file could not be read, 1 if a channel exceeds a gate. Also the option
//! parsing that `plot` shares.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use gltf_resample::batch::{self, Shard};
use gltf_resample::error::{Code, Error};
use gltf_resample::inspect::report::{self, csv, legend, md};
use gltf_resample::inspect::{inspect_file, InspectOptions, PerKind};

use super::args::{CurveArgs, InspectArgs, ReportFormat};
use super::{pool, print_error, EXIT_ERROR, EXIT_FINDINGS};

/// `base` with each `KIND=VALUE,...` spec of `flag` parsed over it, in order; a usage error
/// naming the flag and the spec that does not parse.
fn per_kind(base: PerKind, specs: &[String], flag: &str) -> Result<PerKind, Error> {
    specs.iter().try_fold(base, |acc, s| {
        acc.parse_over(s)
            .map_err(|m| Error::usage(Code::InvalidOption, format!("{flag} {s}: {m}")))
    })
}

/// The files PATHs stand for, walked as `bake` walks them, in the order of the PATHs (each
/// folder's files sorted), those in `shard` (all without one; a file is keyed by its path
/// relative to the PATH it was found under, a file named directly by its file name, as
/// `bake` keys them). A PATH that cannot be walked is an error of its own, for that PATH.
pub fn walk(paths: &[PathBuf], shard: Option<Shard>) -> Vec<Result<PathBuf, (PathBuf, Error)>> {
    let mut out = Vec::new();
    for p in paths {
        match batch::inputs(std::slice::from_ref(p), None) {
            Ok(found) => out.extend(
                found
                    .into_iter()
                    .filter(|(_, rel)| shard.is_none_or(|s| s.contains(rel)))
                    .map(|(input, _)| Ok(input)),
            ),
            Err(e) => out.push(Err((p.clone(), e))),
        }
    }
    out
}

/// The options of `inspect` and `plot`: the curve flags and `--tolerance`, no gates, the
/// animation bytes after a bake worked out by the bake's own layout.
pub fn inspect_options(curve: &CurveArgs, tolerance: &str) -> Result<InspectOptions, Error> {
    let bake = curve.options()?;
    let mut opts =
        InspectOptions::default().with_baked_bytes(gltf_resample::process::baked_animation_bytes);
    opts.spline = bake.spline;
    opts.fps = bake.fps;
    opts.tolerance = per_kind(PerKind::default(), &[tolerance.to_string()], "--tolerance")?;
    Ok(opts)
}

/// The table's width: `--width`, else `$COLUMNS`, else the terminal's when stdout is one,
/// else no limit (0).
fn table_width(asked: Option<usize>) -> usize {
    if let Some(w) = asked {
        return w;
    }
    if let Some(w) = std::env::var("COLUMNS")
        .ok()
        .and_then(|c| c.trim().parse::<usize>().ok())
    {
        return w;
    }
    if std::io::stdout().is_terminal() {
        if let Some((terminal_size::Width(w), _)) = terminal_size::terminal_size() {
            return usize::from(w);
        }
    }
    0
}

/// `inspect`: every file reported (an unreadable one as an error line), exit 2 if any could
/// not be read, else 1 if any channel exceeds a gate, else 0.
pub fn inspect_command(args: &InspectArgs) -> Result<ExitCode, Error> {
    let mut out = std::io::stdout().lock();
    if args.explain {
        let _ = write!(out, "{}", legend::explain());
        return Ok(ExitCode::SUCCESS);
    }
    let format = match (args.json, args.format) {
        (true, _) => ReportFormat::Json,
        (false, f) => f.unwrap_or_default(),
    };
    let mut opts = inspect_options(&args.curve, &args.tolerance)?;
    if args.reduce {
        opts = opts.with_kept_samples(gltf_resample::reduce::kept_for_inspect);
    }
    opts.gates.bake_error = per_kind(PerKind::default(), &args.max_bake_error, "--max-bake-error")?;
    opts.gates.overshoot = per_kind(PerKind::default(), &args.max_overshoot, "--max-overshoot")?;
    opts.gates.kink = per_kind(PerKind::default(), &args.max_kink, "--max-kink")?;
    opts.gates.seam = per_kind(PerKind::default(), &args.max_seam, "--max-seam")?;
    let filter = args.filter.filter();
    let pool = pool(args.jobs)?;
    let width = table_width(args.width);
    let (mut failed, mut exceeded, mut over) = (0usize, 0usize, 0usize);
    let mut docs = Vec::new();
    let files = walk(&args.files, args.shard);
    if format == ReportFormat::Csv {
        let _ = write!(out, "{}", csv::header());
    }
    let count = files.len();
    let mut tables = 0usize;
    for found in files {
        let result = found.and_then(|file| {
            pool.install(|| inspect_file(&file, &opts, &filter))
                .map_err(|e| (file, e))
        });
        match result {
            Ok(f) => {
                for w in &f.warnings {
                    let _ = writeln!(std::io::stderr(), "warning: {}: {w}", f.file.display());
                }
                exceeded += f.channels.iter().filter(|r| !r.exceeded.is_empty()).count();
                over += f.channels.iter().filter(|r| r.over_tolerance()).count();
                let _ = match format {
                    ReportFormat::Json => {
                        docs.push(report::file_json(&f, &opts));
                        Ok(())
                    }
                    ReportFormat::Table => {
                        // A blank line between the files' reports.
                        let gap = if tables > 0 { "\n" } else { "" };
                        tables += 1;
                        write!(out, "{gap}{}", report::table(&f, &opts, width))
                    }
                    ReportFormat::Csv => write!(out, "{}", csv::lines(&f)),
                    ReportFormat::Md => write!(out, "{}", md::file_md(&f, &opts)),
                };
            }
            Err((path, e)) => {
                failed += 1;
                let e = e.in_file(&path);
                print_error(&e);
                if format == ReportFormat::Json {
                    docs.push(report::error_json(&path, &e));
                }
            }
        }
    }
    match format {
        ReportFormat::Json => {
            let doc = report::document_json(docs, &opts);
            let text = serde_json::to_string_pretty(&doc)
                .map_err(|e| Error::usage(Code::Internal, e.to_string()))?;
            let _ = writeln!(out, "{text}");
        }
        ReportFormat::Table | ReportFormat::Md if count > 1 => {
            let totals = format!(
                "{} files ({} unreadable); {}; {} over their tolerance at {}",
                count,
                failed,
                if !opts.gates.any() {
                    "no gates set".to_string()
                } else if exceeded == 1 {
                    "1 channel exceeds the gates".to_string()
                } else {
                    format!("{exceeded} channels exceed the gates")
                },
                report::plural(over, "channel"),
                report::fps_phrase(opts.fps)
            );
            let totals = if format == ReportFormat::Table {
                format!("\n{}", report::table::wrap(&totals, width))
            } else {
                format!("{totals}\n")
            };
            let _ = write!(out, "{totals}");
        }
        _ => {}
    }
    Ok(if failed > 0 {
        ExitCode::from(EXIT_ERROR)
    } else if exceeded > 0 {
        ExitCode::from(EXIT_FINDINGS)
    } else {
        ExitCode::SUCCESS
    })
}

/// Whether `p` is `-`, stdout.
pub fn is_stdout(p: &Path) -> bool {
    p.as_os_str() == "-"
}
