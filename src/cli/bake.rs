//! `gltf-resample bake`: the destination from the flags, the plan, then either the dry-run
//! list or the batch run on a pool of `-j` threads, reported file by file, and the exit code
//! from the summary (2 if a file failed, 1 if a check found an output not up to date).

use std::process::ExitCode;
use std::time::Instant;

use gltf_resample::batch::{plan, run, Destination, Mode, PlanOptions, RunOptions, Shard, Summary};
use gltf_resample::error::{Code, Error};

use super::args::BakeArgs;
use super::report::{self, Reporter};
use super::{dry_run, pool, EXIT_ERROR, EXIT_FINDINGS};

/// Plan, run, report. Errors here are usage errors (nothing was processed).
pub fn bake_command(args: &BakeArgs) -> Result<ExitCode, Error> {
    let mut opts = args.curve.options()?;
    opts.pointers = args.pointers;
    if let Some(spec) = &args.reduce {
        let per = gltf_resample::inspect::PerKind::default_tolerance()
            .parse_over(spec)
            .map_err(|m| Error::usage(Code::InvalidOption, format!("--reduce {spec}: {m}")))?;
        opts.reduce = Some(gltf_resample::reduce::tolerance_of(&per));
    }
    opts.quantize = gltf_resample::Quantize::default()
        .with_rotation(args.quantize.iter().any(|k| k == "rotation"))
        .with_weights(args.quantize.iter().any(|k| k == "weights"));
    let dest = match (&args.output, &args.out_dir, args.in_place) {
        (Some(o), _, _) => Destination::File(o.clone()),
        (_, Some(d), _) => Destination::OutDir(d.clone()),
        (_, _, true) => Destination::InPlace,
        _ if args.check || args.dry_run => {
            return Err(Error::usage(
                Code::MissingOption,
                "--check and --dry-run need -o OUT, --out-dir DIR or --in-place",
            ))
        }
        _ => {
            return Err(Error::usage(
                Code::MissingOption,
                "no destination: give -o OUT (one input), --out-dir DIR or --in-place",
            ))
        }
    };
    if args.shard.is_some() && matches!(dest, Destination::File(_)) {
        return Err(Error::usage(
            Code::OptionConflict,
            "--shard splits a batch among machines: use it with --out-dir DIR or --in-place, not -o",
        ));
    }
    let plan_options = PlanOptions::default()
        .with_format(args.format)
        .with_embed(args.embed)
        .with_shard(args.shard.unwrap_or(Shard::ALL));
    let jobs = plan(&args.inputs, &dest, &plan_options)?;
    if args.dry_run {
        dry_run::list(&jobs, args.json);
        return Ok(ExitCode::SUCCESS);
    }
    let pool = pool(args.jobs)?;
    let mode = if args.check { Mode::Check } else { Mode::Write };
    let bar = report::progress_bar(args, jobs.len());
    let started = Instant::now();
    let reporter = Reporter { args, bar: &bar };
    let outcomes = pool.install(|| {
        let run_options = RunOptions::default()
            .with_mode(mode)
            .with_slots(Some(pool.current_num_threads()))
            .with_fail_fast(args.fail_fast);
        run(
            &jobs,
            &opts,
            &run_options,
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
