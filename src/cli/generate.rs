//! `gltf-resample completions SHELL` and `gltf-resample man [COMMAND]`: the shell completion
//! scripts (clap_complete) and the roff manual pages (clap_mangen), generated on stdout from
//! the same clap definitions as the parser ([`super::args`]), so they never fall behind it.

use std::io::Write;
use std::process::ExitCode;

use clap::CommandFactory;
use gltf_resample::error::{Code, Error};

use super::args::{Cli, CompletionsArgs, ManArgs};

/// The name the scripts complete and the pages describe.
const BIN: &str = "gltf-resample";

/// `completions`: the script for one shell on stdout.
pub fn completions_command(args: &CompletionsArgs) -> Result<ExitCode, Error> {
    let mut text = Vec::new();
    clap_complete::generate(args.shell, &mut Cli::command(), BIN, &mut text);
    emit(&text)
}

/// `man`: gltf-resample(1), or gltf-resample-COMMAND(1), as roff on stdout.
pub fn man_command(args: &ManArgs) -> Result<ExitCode, Error> {
    let mut root = Cli::command().disable_help_subcommand(true);
    // Building names each subcommand as its page does (gltf-resample-bake, usage
    // "gltf-resample bake").
    root.build();
    let page = match &args.command {
        None => root,
        Some(name) => root
            .find_subcommand(name)
            .cloned()
            .ok_or_else(|| Error::usage(Code::InvalidOption, format!("no subcommand {name}")))?,
    };
    let mut text = Vec::new();
    clap_mangen::Man::new(page)
        .source(format!("{BIN} {}", env!("CARGO_PKG_VERSION")))
        .render(&mut text)
        .map_err(|e| {
            Error::usage(
                Code::Internal,
                format!("cannot render the manual page: {e}"),
            )
        })?;
    emit(&text)
}

/// Writes `text` to stdout; a closed pipe (`| head`) is not an error worth a message.
fn emit(text: &[u8]) -> Result<ExitCode, Error> {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text).and_then(|()| out.flush());
    Ok(ExitCode::SUCCESS)
}
