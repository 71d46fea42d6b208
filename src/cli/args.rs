//! The command line's grammar: the clap definitions of every subcommand and flag, whose doc
//! comments are the `--help` text, and the step from the curve flags to [`BakeOptions`]. What
//! a command does with its arguments is in the module named after it.
//!
//! Help follows clap's two lengths: `-h` gives each option its first doc line, `--help` the
//! whole doc comment, and each value of a choice its variant's doc (src/options.rs). Options
//! are grouped under headings ([`OUTPUT`], [`BATCH`], [`CURVE`], ...) and each command ends
//! with examples.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueHint};

use gltf_resample::batch::Shard;
use gltf_resample::inspect::Filter;
use gltf_resample::options::{
    BakeOptions, Ends, Fps, LinearMode, Overshoot, PointerMode, RotationMode, SplineOptions,
};
use gltf_resample::{Error, OutputFormat};

/// Help heading of the options that say where and how outputs are written.
pub const OUTPUT: &str = "Output";
/// Help heading of the options about many files: checking, listing, threads, shards.
pub const BATCH: &str = "Batch";
/// Help heading of the options that shape the curve and its grid (shared by every command).
pub const CURVE: &str = "Curve";
/// Help heading of the options about what is printed.
pub const REPORT: &str = "Report";
/// Help heading of the options that pick channels.
pub const CHANNELS: &str = "Channels";
/// Help heading of inspect's thresholds (exit 1 when exceeded).
pub const GATES: &str = "Gates";

/// Bake glTF 2.0 animations: smooth Catmull-Rom curves sampled into dense LINEAR tracks.
#[derive(Parser, Debug)]
#[command(
    name = "gltf-resample",
    version,
    about,
    long_about = None,
    after_help = ROOT_EXAMPLES,
    max_term_width = 100,
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Bake every LINEAR and CUBICSPLINE sampler into dense LINEAR samples of the smooth curve.
    #[command(after_help = BAKE_EXAMPLES)]
    Bake(BakeArgs),
    /// Measure each channel: the source's kinks, the smooth curve, the bake error (a table or JSON).
    #[command(after_help = INSPECT_EXAMPLES)]
    Inspect(InspectArgs),
    /// Draw a channel as SVG, or every channel on one HTML review page.
    #[command(after_help = PLOT_EXAMPLES)]
    Plot(PlotArgs),
    /// Print a shell completion script to stdout.
    #[command(after_help = COMPLETIONS_EXAMPLES)]
    Completions(CompletionsArgs),
    /// Print the manual page (roff) to stdout: the command's, or one subcommand's.
    #[command(after_help = MAN_EXAMPLES)]
    Man(ManArgs),
}

/// `gltf-resample completions`.
#[derive(Args, Debug)]
pub struct CompletionsArgs {
    /// The shell to complete in.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// `gltf-resample man`.
#[derive(Args, Debug)]
pub struct ManArgs {
    /// The subcommand whose page to print (gltf-resample-COMMAND(1)); none: gltf-resample(1).
    #[arg(value_name = "COMMAND", value_parser = ["bake", "inspect", "plot", "completions", "man"])]
    pub command: Option<String>,
}

/// Which channels: shared by inspect and plot.
#[derive(Args, Debug, Clone)]
pub struct FilterArgs {
    /// Only the animation with this name or index.
    #[arg(long, value_name = "NAME|INDEX", help_heading = CHANNELS)]
    pub animation: Option<String>,
    /// Only channels matching: a node name or index, a path, NODE/PATH, or a pointer substring.
    ///
    /// A node name or index (`Hips`, `3`), a path (`rotation`), both (`Hips/rotation`), or a
    /// substring of a KHR_animation_pointer channel's pointer.
    #[arg(long, value_name = "SELECTOR", help_heading = CHANNELS)]
    pub channel: Option<String>,
}

/// What `inspect` prints.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReportFormat {
    /// An aligned table per file, fitted to the terminal's width.
    #[default]
    Table,
    /// One JSON document (docs/inspect.schema.json).
    Json,
    /// One CSV table of every channel of every file, for a spreadsheet.
    Csv,
    /// Markdown tables per file, for a pull-request comment.
    Md,
}

/// `gltf-resample inspect`.
#[derive(Args, Debug)]
pub struct InspectArgs {
    /// Assets (.gltf, .glb) or folders, walked recursively for *.gltf and *.glb as by bake.
    ///
    /// Hidden folders and folders already seen through a symlink are skipped; each file
    /// gets its own report.
    #[arg(
        required_unless_present = "explain",
        value_name = "PATH",
        value_hint = ValueHint::AnyPath
    )]
    pub files: Vec<PathBuf>,
    /// How the results are printed: table, json, csv or md.
    #[arg(long, value_enum, value_name = "FORMAT", conflicts_with = "json", help_heading = REPORT)]
    pub format: Option<ReportFormat>,
    /// Write one JSON document to stdout instead of the table (--format json).
    ///
    /// The document has `schema_version`, the tool's `version`, the options, one object
    /// per file with its channels and animations, and the summary's counts, in a stable key
    /// order.
    #[arg(long, help_heading = REPORT)]
    pub json: bool,
    /// Print what each column of the table means, and exit.
    #[arg(long, help_heading = REPORT)]
    pub explain: bool,
    /// Fit the table to N columns (0: no limit; default: the terminal's width, or no limit
    /// when stdout is not a terminal).
    #[arg(long, value_name = "N", help_heading = REPORT)]
    pub width: Option<usize>,
    /// Also count, per channel, the samples `bake --reduce` with this --tolerance would
    /// keep (the REDUCE column, `bake.reduce_kept` in JSON).
    ///
    /// Off by default: it runs the reduction of every channel, which on a large asset takes
    /// far longer than the other metrics.
    #[arg(long, help_heading = REPORT)]
    pub reduce: bool,
    /// Bake-error tolerance for the lowest-fps column (VALUE or KIND=VALUE,...).
    ///
    /// One number for every kind, or KIND=VALUE,... with kinds translation (units), rotation
    /// (degrees), scale (relative), weights, other.
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE,
        help_heading = REPORT
    )]
    pub tolerance: String,
    /// Exit 1 when a channel's bake error exceeds this (VALUE or KIND=VALUE,...).
    ///
    /// The row is marked EXCEEDS. Kinds and units as in --tolerance; may be repeated, later
    /// specs overriding earlier ones kind by kind.
    #[arg(long, value_name = "SPEC", help_heading = GATES)]
    pub max_bake_error: Vec<String>,
    /// Exit 1 when a channel's smooth curve overshoots its keys by more than this (units).
    #[arg(long, value_name = "SPEC", help_heading = GATES)]
    pub max_overshoot: Vec<String>,
    /// Exit 1 when a LINEAR source kinks more than this at a key (units/s; rotation deg/s).
    #[arg(long, value_name = "SPEC", help_heading = GATES)]
    pub max_kink: Vec<String>,
    /// Exit 1 when a channel's value jumps more than this where a loop wraps (units).
    ///
    /// The jump from the value at the animation's end back to its start: translation in
    /// scene units, rotation in degrees, scale relative. Checked on every channel when set.
    #[arg(long, value_name = "SPEC", help_heading = GATES)]
    pub max_seam: Vec<String>,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Worker threads (default: all cores).
    #[arg(short, long, value_name = "N", help_heading = BATCH)]
    pub jobs: Option<usize>,
    /// Inspect only share K of N of the FILEs (1 <= K <= N), for N machines.
    ///
    /// Each file is in exactly one share, chosen by a fixed hash of its file name, so the N
    /// shares together are all the files and adding a file moves no other.
    #[arg(long, value_name = "K/N", help_heading = BATCH)]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub curve: CurveArgs,
}

/// `gltf-resample plot`: exactly one of `-o` and `--html`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("plot_out").args(["output", "html"]).required(true)))]
pub struct PlotArgs {
    /// The asset (.gltf, .glb); with --html also several, or folders walked as by bake.
    #[arg(required = true, value_name = "PATH", value_hint = ValueHint::AnyPath)]
    pub inputs: Vec<PathBuf>,
    /// Write one channel's chart as SVG (--channel must select exactly one); `-`: stdout.
    #[arg(short, long, value_name = "OUT.svg", value_hint = ValueHint::FilePath, help_heading = OUTPUT)]
    pub output: Option<PathBuf>,
    /// Write a self-contained review page with a chart per channel, worst first; `-`: stdout.
    ///
    /// No scripts and no network resources: the page can be attached to a review as it is.
    /// Its header has the options, a table of contents links each channel's worst figure to
    /// its chart, figures over their tolerance are marked, and each chart marks the time of
    /// its worst bake error.
    #[arg(long, value_name = "OUT.html", value_hint = ValueHint::FilePath, help_heading = OUTPUT)]
    pub html: Option<PathBuf>,
    /// Chart size in pixels, WIDTHxHEIGHT (default 900x360 for -o, 720x260 for --html).
    #[arg(long, value_name = "WxH", help_heading = OUTPUT)]
    pub size: Option<String>,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Bake-error tolerance for the lowest-fps metric (as in inspect).
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE,
        help_heading = REPORT
    )]
    pub tolerance: String,
    #[command(flatten)]
    pub curve: CurveArgs,
}

/// The curve options shared by every command that builds curves.
#[derive(Args, Debug, Clone)]
pub struct CurveArgs {
    /// End condition of each track.
    #[arg(long, value_enum, default_value_t = Ends::Reflect, help_heading = CURVE)]
    pub ends: Ends,
    /// Whether a segment may leave the range of its two keys.
    #[arg(long, value_enum, default_value_t = Overshoot::Clamp, help_heading = CURVE)]
    pub overshoot: Overshoot,
    /// How rotations are smoothed.
    #[arg(long, value_enum, default_value_t = RotationMode::Log, help_heading = CURVE)]
    pub rotation: RotationMode,
    /// What LINEAR source samplers become: smoothed, or resampled as the straight segments.
    #[arg(long, value_enum, default_value_t = LinearMode::Smooth, help_heading = CURVE)]
    pub linear: LinearMode,
    /// Samples per second of the baked grid, in (0, 1000], or `source`.
    ///
    /// Per animation the grid is T0 + k/fps from its first key to its last, which is always
    /// a sample. `source`: per animation, the rate of the regular grid its keys lie on, so
    /// every key is a sample (30, with a warning, where they lie on none).
    #[arg(long, value_name = "FPS", default_value_t = Fps::default(), help_heading = CURVE)]
    pub fps: Fps,
}

/// `gltf-resample bake`: at most one destination.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("dest").args(["output", "out_dir", "in_place"])))]
pub struct BakeArgs {
    /// Input assets (.gltf, .glb) or folders, walked recursively for *.gltf and *.glb.
    ///
    /// Hidden folders, the output folder and folders already seen through a symlink are
    /// skipped.
    #[arg(required = true, value_name = "PATH", value_hint = ValueHint::AnyPath)]
    pub inputs: Vec<PathBuf>,
    /// The output file, for a single input: .glb, or .gltf (a .bin beside it, or --embed).
    #[arg(short, long, value_name = "OUT", value_hint = ValueHint::FilePath, help_heading = OUTPUT)]
    pub output: Option<PathBuf>,
    /// Write each output at the input's relative path under DIR (folders created).
    ///
    /// The path is relative to the PATH the input was found under: `bake assets --out-dir
    /// out` writes out/chars/walk.gltf, `bake assets/chars --out-dir out` writes
    /// out/walk.gltf.
    #[arg(long, value_name = "DIR", value_hint = ValueHint::DirPath, help_heading = OUTPUT)]
    pub out_dir: Option<PathBuf>,
    /// Replace each input atomically.
    #[arg(long, help_heading = OUTPUT)]
    pub in_place: bool,
    /// Output encoding with --out-dir (default: each input's own).
    #[arg(long, value_enum, value_name = "FORMAT", help_heading = OUTPUT)]
    pub format: Option<OutputFormat>,
    /// With a .gltf output: embed the buffer as a data: URI instead of writing a .bin.
    #[arg(long, help_heading = OUTPUT)]
    pub embed: bool,
    /// Bake in memory and compare with the existing outputs; write nothing.
    ///
    /// Exit 0 if every output is up to date, 1 if any is missing or differs (each listed on
    /// stderr), 2 on an error.
    #[arg(long, help_heading = BATCH)]
    pub check: bool,
    /// List what would be written, and write nothing.
    ///
    /// With the .bin of a .gltf output: certain with --format gltf, "if its buffers are
    /// external" when a .gltf keeps its format.
    #[arg(long, help_heading = BATCH)]
    pub dry_run: bool,
    /// Stop at the first file that fails (default: report it, bake the rest, exit 2).
    #[arg(long, help_heading = BATCH)]
    pub fail_fast: bool,
    /// Worker threads (default: all cores). The output is the same for any count.
    #[arg(short, long, value_name = "N", help_heading = BATCH)]
    pub jobs: Option<usize>,
    /// Bake only share K of N of the discovered files (1 <= K <= N), for N machines.
    ///
    /// Each file is in exactly one share, chosen by a fixed hash of its path relative to the
    /// PATH it was found under, so the N shares together are the whole batch, the same on
    /// every machine, and adding a file moves no other. Needs --out-dir or --in-place.
    #[arg(long, value_name = "K/N", help_heading = BATCH)]
    pub shard: Option<Shard>,
    /// KHR_animation_pointer channels: baked like node channels, or kept unchanged.
    #[arg(long, value_enum, default_value_t = PointerMode::Bake, help_heading = CURVE)]
    pub pointers: PointerMode,
    /// Keep only the samples needed to play within SPEC of the smooth curve (as --tolerance).
    ///
    /// Each baked track becomes the fewest LINEAR samples of its grid such that what an engine
    /// plays (lerp, slerp for rotations) stays within SPEC of the smooth curve at every time
    /// of the clip; a track that fits one value becomes a constant. SPEC is inspect's
    /// --tolerance: VALUE, or KIND=VALUE,... with kinds translation, rotation (degrees),
    /// scale (relative), weights, other; a kind not given keeps its default
    /// (translation=0.001,rotation=0.1,scale=0.001,weights=0.001,other=0.001). Without SPEC,
    /// the defaults. Put it after the PATHs, or write --reduce=SPEC.
    #[arg(
        long,
        value_name = "SPEC",
        num_args = 0..=1,
        default_missing_value = "",
        help_heading = CURVE
    )]
    pub reduce: Option<String>,
    /// With --reduce: store these outputs as normalized int16, the rounding within SPEC.
    ///
    /// `rotation`, `weights` or both (`rotation,weights`), as core glTF allows; a weights
    /// track with a value outside [-1, 1] stays float.
    #[arg(
        long,
        value_name = "KIND,...",
        value_delimiter = ',',
        value_parser = ["rotation", "weights"],
        requires = "reduce",
        help_heading = CURVE
    )]
    pub quantize: Vec<String>,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// One JSON object per file on stdout (JSON Lines), then a summary object.
    #[arg(long, help_heading = REPORT)]
    pub json: bool,
    /// Print the time of each phase (read, decode, bake, encode, write) to stderr.
    #[arg(long, help_heading = REPORT)]
    pub timings: bool,
    /// Print nothing on success (errors and warnings still go to stderr).
    #[arg(short, long, help_heading = REPORT)]
    pub quiet: bool,
}

impl CurveArgs {
    /// The bake options these flags ask for; a usage error when `--fps` is out of range.
    pub fn options(&self) -> Result<BakeOptions, Error> {
        self.fps.check()?;
        let spline = SplineOptions::default()
            .with_ends(self.ends)
            .with_overshoot(self.overshoot)
            .with_rotation(self.rotation)
            .with_linear(self.linear);
        Ok(BakeOptions::default()
            .with_spline(spline)
            .with_fps_mode(self.fps))
    }
}

/// `--tolerance` when not given: 1 mm-scale for translation, scale and weights, 0.1° rotation.
const DEFAULT_TOLERANCE: &str =
    "translation=0.001,rotation=0.1,scale=0.001,weights=0.001,other=0.001";

impl FilterArgs {
    /// The library's channel filter.
    pub fn filter(&self) -> Filter {
        Filter::default()
            .with_animation(self.animation.clone())
            .with_channel(self.channel.clone())
    }
}

/// The examples after the top-level help.
const ROOT_EXAMPLES: &str = "\
Examples:
  gltf-resample bake walk.glb -o walk_baked.glb
  gltf-resample bake assets/ --out-dir baked/ --check
  gltf-resample inspect walk.glb --max-bake-error rotation=0.5
  gltf-resample plot walk.glb --html review.html

Exit codes: 0 ok, 1 a check or gate found something, 2 an error.
Run 'gltf-resample COMMAND --help' for a command's options and their values.";

/// The examples after `bake --help`.
const BAKE_EXAMPLES: &str = "\
Examples:
  gltf-resample bake walk.glb -o walk_baked.glb
  gltf-resample bake walk.gltf -o out/walk.gltf --fps 60 --ends loop
  gltf-resample bake assets/ --out-dir baked/ --format glb
  gltf-resample bake assets/ --out-dir baked/ --check --shard 2/4";

/// The examples after `inspect --help`.
const INSPECT_EXAMPLES: &str = "\
Examples:
  gltf-resample inspect walk.glb
  gltf-resample inspect walk.glb --channel Hips/rotation --fps 60
  gltf-resample inspect assets/ --format md --ends loop --max-seam rotation=0.5
  gltf-resample inspect assets/*.glb --json --max-bake-error translation=0.001,rotation=0.1
  gltf-resample inspect --explain";

/// The examples after `plot --help`.
const PLOT_EXAMPLES: &str = "\
Examples:
  gltf-resample plot walk.glb --channel mid/rotation -o mid-rotation.svg
  gltf-resample plot walk.glb --html review.html --ends loop
  gltf-resample plot assets/ --html - --size 600x220 > review.html";

/// The examples after `completions --help`.
const COMPLETIONS_EXAMPLES: &str = "\
Examples:
  gltf-resample completions bash > ~/.local/share/bash-completion/completions/gltf-resample
  gltf-resample completions zsh > ~/.zfunc/_gltf-resample
  gltf-resample completions fish > ~/.config/fish/completions/gltf-resample.fish";

/// The examples after `man --help`.
const MAN_EXAMPLES: &str = "\
Examples:
  gltf-resample man > ~/.local/share/man/man1/gltf-resample.1
  gltf-resample man bake > ~/.local/share/man/man1/gltf-resample-bake.1
  man gltf-resample";

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    #[test]
    fn the_grammar_passes_clap_s_own_checks() {
        Cli::command().debug_assert();
    }

    #[test]
    fn man_offers_exactly_the_subcommands() {
        let cmd = Cli::command();
        let subcommands: Vec<&str> = cmd.get_subcommands().map(|c| c.get_name()).collect();
        let man = cmd.find_subcommand("man").expect("man");
        let arg = man
            .get_arguments()
            .find(|a| a.get_id() == "command")
            .expect("COMMAND");
        let offered: Vec<String> = arg
            .get_possible_values()
            .iter()
            .map(|v| v.get_name().to_string())
            .collect();
        assert_eq!(offered, subcommands);
    }
}
