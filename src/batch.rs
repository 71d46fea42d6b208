//! Batches: many inputs (files and folders) to many outputs, in parallel with bounded memory.
//!
//! [`plan`] turns the command line's PATHs and destination into a list of [`Job`]s (input →
//! output), refusing anything that could overwrite by surprise; [`run`] processes the jobs on
//! the current rayon pool, at most `slots` files (one per worker thread, in the CLI) in memory
//! at once, and hands each outcome to a callback in plan order.
//!
//! The walk: a PATH that is a file is one input; a folder is walked recursively for `*.gltf`
//! and `*.glb` (any case), in name order, skipping hidden folders (`.name`), the output folder,
//! and any folder already entered (symlinks are followed, each real folder once, so a link
//! back up the tree ends). Each input's output path is its path *relative to the PATH it was
//! found under*: `bake assets --out-dir out` writes `out/chars/walk.gltf`, while `bake
//! assets/chars --out-dir out` writes `out/walk.gltf`. Jobs are sorted by input path, so the
//! order of the PATHs changes nothing; two inputs that would write one output are refused.
//! [`PlanOptions::shard`] keeps one [`Shard`] of the inputs, by that relative path (see [`shard`]).

#![warn(missing_docs)]

pub mod shard;
pub use shard::Shard;

mod discover;
mod execute;
pub use discover::{inputs, is_asset_name, plan, Destination, Job, PlanOptions};
pub use execute::{run, run_one, Freshness, Mode, Outcome, RunOptions, Summary};

/// The version of the layout of `bake --json`'s lines (file lines and the summary line);
/// bumped on any incompatible change.
pub const SCHEMA_VERSION: u32 = 2;
