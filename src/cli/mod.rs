//! The command line's side of every command: its grammar ([`args`]), what each subcommand does
//! with its arguments ([`bake`], [`inspect`], [`plot`], [`generate`] for the completion
//! scripts and the manual pages), how a bake is reported ([`report`], [`dry_run`]), and what
//! the commands share: the exit codes (0 ok, 1 findings, 2 error), how an error is printed,
//! the worker pool. The library does the work; nothing here computes an output.

pub mod args;
pub mod bake;
mod dry_run;
pub mod generate;
pub mod inspect;
pub mod plot;
mod report;

use std::io::Write;
use std::process::ExitCode;

use gltf_resample::error::{Code, Error};

/// Exit code of a run whose check found something (a stale output, a threshold exceeded).
pub const EXIT_FINDINGS: u8 = 1;
/// Exit code of a run that failed on an error.
pub const EXIT_ERROR: u8 = 2;

/// A command's exit code: its own, or [`EXIT_ERROR`] after printing the error that stopped it.
pub fn exit_code(outcome: Result<ExitCode, Error>) -> ExitCode {
    match outcome {
        Ok(code) => code,
        Err(e) => {
            print_error(&e);
            ExitCode::from(EXIT_ERROR)
        }
    }
}

/// A parse that did not give a command, as clap reports it: help and version on stdout with
/// exit 0; any other refusal whole on stderr (clap's own words: the tip naming a similar
/// argument, the possible values, the usage line) with exit 2, [`EXIT_ERROR`] as for every
/// usage error.
pub fn clap_error(e: &clap::Error) -> ExitCode {
    let _ = e.print();
    if e.use_stderr() {
        ExitCode::from(EXIT_ERROR)
    } else {
        ExitCode::SUCCESS
    }
}

/// An error as one `error: ...` line on stderr.
pub fn print_error(err: &Error) {
    let _ = writeln!(std::io::stderr(), "error: {err}");
}

/// A thread pool of `jobs` threads (all cores when `None`).
pub fn pool(jobs: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = jobs {
        if n == 0 {
            return Err(Error::usage(
                Code::InvalidOption,
                "-j/--jobs must be at least 1",
            ));
        }
        b = b.num_threads(n);
    }
    b.build().map_err(|e| {
        Error::usage(
            Code::ThreadPoolFailed,
            format!("cannot start {jobs:?} threads: {e}"),
        )
    })
}
