//! The command line's grammar: the clap definitions of every subcommand and flag, whose doc
//! comments are the `--help` text, and the step from the curve flags to [`BakeOptions`]. What
//! a command does with its arguments is in the module named after it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use gltf_resample::inspect::Filter;
use gltf_resample::options::{
    check_fps, BakeOptions, Ends, LinearMode, Overshoot, PointerMode, RotationMode, SplineOptions,
};
use gltf_resample::{Error, OutputFormat};

/// Bake glTF 2.0 animations: smooth Catmull-Rom curves sampled into dense LINEAR tracks.
#[derive(Parser, Debug)]
#[command(name = "gltf-resample", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Bake every LINEAR and CUBICSPLINE sampler into dense LINEAR samples of the smooth curve.
    Bake(BakeArgs),
    /// Measure each channel: the source's kinks, the smooth curve, the bake error (a table or JSON).
    Inspect(InspectArgs),
    /// Draw a channel as SVG, or every channel on one HTML review page.
    Plot(PlotArgs),
}

/// Which channels: shared by inspect and plot.
#[derive(Args, Debug, Clone)]
pub struct FilterArgs {
    /// Only the animation with this name or index.
    #[arg(long, value_name = "NAME|INDEX")]
    pub animation: Option<String>,
    /// Only channels matching: a node name or index, a path, NODE/PATH, or a pointer substring.
    #[arg(long, value_name = "SELECTOR")]
    pub channel: Option<String>,
}

/// `gltf-resample inspect`.
#[derive(Args, Debug)]
pub struct InspectArgs {
    /// Assets to inspect (.gltf, .glb).
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Write one JSON document to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Bake-error tolerance for the lowest-fps column: VALUE, or KIND=VALUE,... with kinds
    /// translation (units), rotation (degrees), scale (relative), weights, other.
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE
    )]
    pub tolerance: String,
    /// Exit 1 when a channel's bake error exceeds this (VALUE or KIND=VALUE,...).
    #[arg(long, value_name = "SPEC")]
    pub max_bake_error: Vec<String>,
    /// Exit 1 when a channel's smooth curve overshoots its keys by more than this (units).
    #[arg(long, value_name = "SPEC")]
    pub max_overshoot: Vec<String>,
    /// Exit 1 when a LINEAR source kinks more than this at a key (units/s; rotation deg/s).
    #[arg(long, value_name = "SPEC")]
    pub max_kink: Vec<String>,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Worker threads (default: all cores).
    #[arg(short, long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub curve: CurveArgs,
}

/// `gltf-resample plot`: exactly one of `-o` and `--html`.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("plot_out").args(["output", "html"]).required(true)))]
pub struct PlotArgs {
    /// The asset (.gltf, .glb).
    pub file: PathBuf,
    /// Write one channel's chart as SVG (--channel must select exactly one).
    #[arg(short, long, value_name = "OUT.svg")]
    pub output: Option<PathBuf>,
    /// Write a self-contained review page with a chart per channel, worst first.
    #[arg(long, value_name = "OUT.html")]
    pub html: Option<PathBuf>,
    /// SVG size in pixels, WIDTHxHEIGHT.
    #[arg(long, default_value = "900x360", value_name = "WxH")]
    pub size: String,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Bake-error tolerance for the lowest-fps metric (as in inspect).
    #[arg(
        long,
        value_name = "SPEC",
        default_value = DEFAULT_TOLERANCE
    )]
    pub tolerance: String,
    #[command(flatten)]
    pub curve: CurveArgs,
}

/// The curve options shared by every command that builds curves.
#[derive(Args, Debug, Clone)]
pub struct CurveArgs {
    /// End condition of each track.
    #[arg(long, value_enum, default_value_t = Ends::Reflect)]
    pub ends: Ends,
    /// Whether a segment may leave the range of its two keys.
    #[arg(long, value_enum, default_value_t = Overshoot::Clamp)]
    pub overshoot: Overshoot,
    /// How rotations are smoothed.
    #[arg(long, value_enum, default_value_t = RotationMode::Log)]
    pub rotation: RotationMode,
    /// What LINEAR source samplers become: smoothed, or resampled as the straight segments.
    #[arg(long, value_enum, default_value_t = LinearMode::Smooth)]
    pub linear: LinearMode,
    /// Samples per second of the baked grid, in (0, 1000].
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
}

/// `gltf-resample bake`: at most one destination.
#[derive(Args, Debug)]
#[command(group(clap::ArgGroup::new("dest").args(["output", "out_dir", "in_place"])))]
pub struct BakeArgs {
    /// Input assets (.gltf, .glb) or folders, walked recursively for *.gltf and *.glb.
    #[arg(required = true, value_name = "PATH")]
    pub inputs: Vec<PathBuf>,
    /// The output file, for a single input: .glb, or .gltf (a .bin beside it, or --embed).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Write each output at the input's relative path under DIR (folders created).
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Replace each input atomically.
    #[arg(long)]
    pub in_place: bool,
    /// Output encoding with --out-dir (default: each input's own).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<OutputFormat>,
    /// With a .gltf output: embed the buffer as a data: URI instead of writing a .bin.
    #[arg(long)]
    pub embed: bool,
    /// Stop at the first file that fails (default: report it, bake the rest, exit 2).
    #[arg(long)]
    pub fail_fast: bool,
    /// Bake in memory and compare with the existing outputs: exit 0 if all are up to date,
    /// 1 if any is missing or differs. Writes nothing.
    #[arg(long)]
    pub check: bool,
    /// List what would be written (with the .bin of a .gltf output: certain with --format
    /// gltf, "if its buffers are external" when a .gltf keeps its format), and write nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// One JSON object per file on stdout (JSON Lines), then a summary object.
    #[arg(long)]
    pub json: bool,
    /// Print the time of each phase (read, decode, bake, encode, write) to stderr.
    #[arg(long)]
    pub timings: bool,
    /// Worker threads (default: all cores). The output is the same for any count.
    #[arg(short, long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Print nothing on success (errors and warnings still go to stderr).
    #[arg(short, long)]
    pub quiet: bool,
    /// KHR_animation_pointer channels: baked like node channels, or kept unchanged.
    #[arg(long, value_enum, default_value_t = PointerMode::Bake)]
    pub pointers: PointerMode,
    #[command(flatten)]
    pub curve: CurveArgs,
}

impl CurveArgs {
    /// The bake options these flags ask for; a usage error when `--fps` is out of range.
    pub fn options(&self) -> Result<BakeOptions, Error> {
        check_fps(self.fps)?;
        Ok(BakeOptions {
            spline: SplineOptions {
                ends: self.ends,
                overshoot: self.overshoot,
                rotation: self.rotation,
                linear: self.linear,
            },
            fps: self.fps,
            ..BakeOptions::default()
        })
    }
}

/// `--tolerance` when not given: 1 mm-scale for translation, scale and weights, 0.1° rotation.
const DEFAULT_TOLERANCE: &str =
    "translation=0.001,rotation=0.1,scale=0.001,weights=0.001,other=0.001";

impl FilterArgs {
    /// The library's channel filter.
    pub fn filter(&self) -> Filter {
        Filter {
            animation: self.animation.clone(),
            channel: self.channel.clone(),
        }
    }
}
