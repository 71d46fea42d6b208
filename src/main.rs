//! The `gltf-resample` command line: parses arguments, calls the library, maps the outcome
//! to an exit code (0 ok, 1 findings, 2 error). No logic of its own.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use gltf_resample::options::{
    BakeOptions, Ends, LinearMode, Overshoot, RotationMode, SplineOptions,
};
use gltf_resample::{bake_file, Error, OutputFormat};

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
}

/// The curve options shared by every command that builds curves.
#[derive(Args, Debug, Clone)]
struct CurveArgs {
    /// End condition of each track.
    #[arg(long, value_enum, default_value_t = EndsArg::Reflect)]
    ends: EndsArg,
    /// Whether a segment may leave the range of its two keys.
    #[arg(long, value_enum, default_value_t = OvershootArg::Clamp)]
    overshoot: OvershootArg,
    /// How rotations are smoothed.
    #[arg(long, value_enum, default_value_t = RotationArg::Log)]
    rotation: RotationArg,
    /// What LINEAR source samplers become: smoothed, or resampled as the straight segments.
    #[arg(long, value_enum, default_value_t = LinearArg::Smooth)]
    linear: LinearArg,
    /// Samples per second of the baked grid, in (0, 1000].
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
}

#[derive(Args, Debug)]
struct BakeArgs {
    /// The input asset (.gltf or .glb).
    input: PathBuf,
    /// The output file: .glb, or .gltf (with a .bin beside it, or --embed).
    #[arg(short, long)]
    output: PathBuf,
    /// With a .gltf output: embed the buffer as a data: URI instead of writing a .bin.
    #[arg(long)]
    embed: bool,
    /// Worker threads (default: all cores). The output is the same for any count.
    #[arg(short, long)]
    jobs: Option<usize>,
    /// Print nothing on success (errors and warnings still go to stderr).
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    curve: CurveArgs,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum EndsArg {
    Reflect,
    Natural,
    Zero,
    Loop,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum OvershootArg {
    Clamp,
    Allow,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum RotationArg {
    Log,
    Componentwise,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum LinearArg {
    Smooth,
    Keep,
}

impl CurveArgs {
    fn options(&self) -> Result<BakeOptions, Error> {
        if !(self.fps.is_finite() && self.fps > 0.0 && self.fps <= 1000.0) {
            return Err(Error::usage(format!(
                "--fps {} is outside (0, 1000]",
                self.fps
            )));
        }
        let spline = SplineOptions {
            ends: match self.ends {
                EndsArg::Reflect => Ends::Reflect,
                EndsArg::Natural => Ends::Natural,
                EndsArg::Zero => Ends::Zero,
                EndsArg::Loop => Ends::Loop,
            },
            overshoot: match self.overshoot {
                OvershootArg::Clamp => Overshoot::Clamp,
                OvershootArg::Allow => Overshoot::Allow,
            },
            rotation: match self.rotation {
                RotationArg::Log => RotationMode::Log,
                RotationArg::Componentwise => RotationMode::Componentwise,
            },
            linear: match self.linear {
                LinearArg::Smooth => LinearMode::Smooth,
                LinearArg::Keep => LinearMode::Keep,
            },
        };
        Ok(BakeOptions {
            spline,
            fps: self.fps,
        })
    }
}

/// Exit code of a run that failed on an error.
const EXIT_ERROR: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Bake(args) => run_bake(&args),
    }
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

fn run_bake(args: &BakeArgs) -> ExitCode {
    let outcome = (|| -> Result<gltf_resample::FileReport, Error> {
        let opts = args.curve.options()?;
        let format = OutputFormat::from_path(&args.output, args.embed)?;
        let pool = pool(args.jobs)?;
        pool.install(|| bake_file(&args.input, &args.output, format, &opts))
    })();
    match outcome {
        Ok(report) => {
            let mut err = std::io::stderr().lock();
            for w in &report.warnings {
                let _ = writeln!(err, "warning: {}: {w}", report.input.display());
            }
            if !args.quiet {
                let _ = writeln!(err, "{}", report.summary());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            print_error(&e);
            ExitCode::from(EXIT_ERROR)
        }
    }
}
