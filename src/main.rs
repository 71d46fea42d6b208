//! The `gltf-resample` binary: parses the command line, runs the command it names and exits
//! with that command's code (0 ok, 1 findings, 2 error). The commands are in [`cli`].

mod cli;

use std::process::ExitCode;

use clap::Parser;

use cli::args::{Cli, Command};

fn main() -> ExitCode {
    gltf_resample::tune_allocator();
    let command = match Cli::try_parse() {
        Ok(cli) => cli.command,
        Err(e) => return cli::clap_error(&e),
    };
    cli::exit_code(match command {
        Command::Bake(args) => cli::bake::bake_command(&args),
        Command::Inspect(args) => cli::inspect::inspect_command(&args),
        Command::Plot(args) => cli::plot::plot_command(&args),
        Command::Completions(args) => cli::generate::completions_command(&args),
        Command::Man(args) => cli::generate::man_command(&args),
    })
}
