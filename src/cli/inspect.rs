//! `gltf-resample inspect`: the thresholds from the flags, each file measured by the library
//! and printed as a table (or gathered into one JSON document), and the exit code: 2 if a
//! file could not be read, 1 if a channel exceeds a threshold. Also the option parsing that
//! `plot` shares.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use gltf_resample::batch::Shard;
use gltf_resample::error::{Code, Error};
use gltf_resample::inspect::{inspect_file, report, InspectOptions, PerKind};

use super::args::{CurveArgs, InspectArgs};
use super::{pool, print_error, EXIT_ERROR, EXIT_FINDINGS};

/// `base` with each `KIND=VALUE,...` spec of `flag` parsed over it, in order; a usage error
/// naming the flag and the spec that does not parse.
fn per_kind(base: PerKind, specs: &[String], flag: &str) -> Result<PerKind, Error> {
    specs.iter().try_fold(base, |acc, s| {
        acc.parse_over(s)
            .map_err(|m| Error::usage(Code::InvalidOption, format!("{flag} {s}: {m}")))
    })
}

/// The FILEs in `shard` (all without one), in the order given; a file named directly is
/// keyed by its file name, as `bake` keys a file PATH.
fn shard_files(files: &[PathBuf], shard: Option<Shard>) -> Vec<PathBuf> {
    let Some(shard) = shard else {
        return files.to_vec();
    };
    files
        .iter()
        .filter(|f| shard.contains(f.file_name().map_or(f.as_path(), Path::new)))
        .cloned()
        .collect()
}

/// The options of `inspect` and `plot`: the curve flags and `--tolerance`, no gates.
pub fn inspect_options(curve: &CurveArgs, tolerance: &str) -> Result<InspectOptions, Error> {
    let bake = curve.options()?;
    let mut opts = InspectOptions::default();
    opts.spline = bake.spline;
    opts.fps = bake.fps;
    opts.tolerance = per_kind(PerKind::default(), &[tolerance.to_string()], "--tolerance")?;
    Ok(opts)
}

/// `inspect`: every file reported (an unreadable one as an error line), exit 2 if any could
/// not be read, else 1 if any channel exceeds a threshold, else 0.
pub fn inspect_command(args: &InspectArgs) -> Result<ExitCode, Error> {
    let mut opts = inspect_options(&args.curve, &args.tolerance)?
        .with_kept_samples(gltf_resample::reduce::kept_for_inspect);
    opts.gates.bake_error = per_kind(PerKind::default(), &args.max_bake_error, "--max-bake-error")?;
    opts.gates.overshoot = per_kind(PerKind::default(), &args.max_overshoot, "--max-overshoot")?;
    opts.gates.kink = per_kind(PerKind::default(), &args.max_kink, "--max-kink")?;
    let filter = args.filter.filter();
    let pool = pool(args.jobs)?;
    let (mut failed, mut exceeded) = (0usize, 0usize);
    let mut docs = Vec::new();
    let mut out = std::io::stdout().lock();
    let files = shard_files(&args.files, args.shard);
    for file in &files {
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
        let text = serde_json::to_string_pretty(&doc)
            .map_err(|e| Error::usage(Code::Internal, e.to_string()))?;
        let _ = writeln!(out, "{text}");
    } else if files.len() > 1 {
        let _ = writeln!(
            out,
            "{} files ({} unreadable), {} channels exceed thresholds",
            files.len(),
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
