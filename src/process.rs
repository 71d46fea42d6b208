//! One file, end to end: read → decode tracks → bake → encode → write. The function the CLI
//! calls for every input, and the one a build script calls.

#![warn(missing_docs)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::bake::{bake_decoded, decode_asset, AnimationStats, BakeStats};
use crate::error::{Error, Result, Warning};
use crate::io::source::read_asset;
use crate::io::write::{encode_owned, same_file, write_atomic, Encoded, OutputFormat};
use crate::options::BakeOptions;

/// Wall time spent in each phase of one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Timings {
    /// Reading the container and its buffers.
    pub read: Duration,
    /// Decoding and checking every track (in parallel; each is dropped once checked).
    pub decode: Duration,
    /// Decoding each track again where it is baked, building its curve and sampling it.
    pub bake: Duration,
    /// Building the output document and bytes.
    pub encode: Duration,
    /// Writing the files.
    pub write: Duration,
}

/// What happened to one file.
#[derive(Debug, Clone, PartialEq)]
pub struct FileReport {
    /// The input asset.
    pub input: PathBuf,
    /// The main output file.
    pub output: PathBuf,
    /// Counts of the bake.
    pub stats: BakeStats,
    /// Counts per baked animation.
    pub per_animation: Vec<AnimationStats>,
    /// Size of the input file (its main file; buffers not counted).
    pub bytes_in: u64,
    /// Bytes of every output file together.
    pub bytes_out: u64,
    /// Warnings, in the order they were found.
    pub warnings: Vec<Warning>,
    /// Per-phase wall time.
    pub timings: Timings,
}

/// One file to bake: where from, where to, in which encoding.
#[derive(Debug, Clone, Copy)]
pub struct FileJob<'a> {
    /// The input asset.
    pub input: &'a Path,
    /// The main output file.
    pub output: &'a Path,
    /// The output encoding; `None` keeps the input's ([`OutputFormat::of_asset`]).
    pub format: Option<OutputFormat>,
    /// Whether the output may replace the input (`--in-place`); otherwise OUT = IN is refused.
    pub in_place: bool,
}

/// Bake a file in memory: everything but the write. The returned [`Encoded`] holds the
/// output files; the report's `bytes_out` is their total size.
pub fn bake_to_memory(job: &FileJob<'_>, opts: &BakeOptions) -> Result<(Encoded, FileReport)> {
    let (input, output) = (job.input, job.output);
    let run = || -> Result<(Encoded, FileReport)> {
        if !job.in_place && same_file(input, output) {
            return Err(Error::usage(
                "the output is the input; choose another output path",
            ));
        }
        let mut timings = Timings::default();
        let t = Instant::now();
        let asset = read_asset(input)?;
        timings.read = t.elapsed();

        let t = Instant::now();
        // Tracks are checked here and decoded again where they are baked, one per worker,
        // so the decoded tracks never all sit in memory at once (issue 6).
        let (decoded, mut warnings) = decode_asset(&asset)?;
        let mut all = asset.warnings.clone();
        all.append(&mut warnings);
        timings.decode = t.elapsed();

        let t = Instant::now();
        let baked = bake_decoded(&decoded, opts)?;
        drop(decoded);
        all.extend(baked.warnings.iter().cloned());
        timings.bake = t.elapsed();

        let t = Instant::now();
        let format = job.format.unwrap_or_else(|| OutputFormat::of_asset(&asset));
        let encoded = encode_owned(&asset, baked.animations, output, format)?;
        all.extend(encoded.warnings.iter().cloned());
        timings.encode = t.elapsed();
        if job.in_place {
            refuse_clobbering_beside(&asset, &encoded)?;
        }

        let bytes_out = encoded.files.iter().map(|(_, b)| b.len() as u64).sum();
        let report = FileReport {
            input: input.to_path_buf(),
            output: output.to_path_buf(),
            stats: baked.stats,
            per_animation: baked.per_animation,
            bytes_in: asset.byte_len,
            bytes_out,
            warnings: all,
            timings,
        };
        Ok((encoded, report))
    };
    run().map_err(|e| e.in_file(input))
}

/// `--in-place` must replace the input and nothing else by surprise: a `.gltf` whose buffer
/// is `data.bin` gets a new `NAME.bin` beside it, and if a `NAME.bin` already exists that
/// the input does not read (another asset's buffer, say), replacing it would break that
/// other file. The input's own buffer files may be replaced (the new document is their only
/// reader here).
fn refuse_clobbering_beside(asset: &crate::io::source::Asset, encoded: &Encoded) -> Result<()> {
    let own: Vec<PathBuf> = asset
        .json
        .get("buffers")
        .and_then(serde_json::Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|b| b.get("uri").and_then(serde_json::Value::as_str))
        .filter(|u| !crate::io::uri::is_data_uri(u))
        .filter_map(|u| crate::io::uri::resolve_relative(&asset.dir, u).ok())
        .collect();
    for (path, _) in encoded.files.iter().skip(1) {
        if path.exists() && !own.iter().any(|o| same_file(o, path)) {
            return Err(Error::usage(format!(
                "--in-place would replace {}, which this asset does not read (another asset's \
                 buffer?); bake it with --out-dir instead",
                path.display()
            )));
        }
    }
    Ok(())
}

/// Bake `input` and write the result to `output` atomically (nothing is written on error).
/// The output name decides the format (see [`OutputFormat::from_path`]).
pub fn bake_file(input: &Path, output: &Path, opts: &BakeOptions) -> Result<FileReport> {
    let format = OutputFormat::from_path(output, false).map_err(|e| e.in_file(output))?;
    let job = FileJob {
        input,
        output,
        format: Some(format),
        in_place: false,
    };
    let (encoded, mut report) = bake_to_memory(&job, opts)?;
    let t = Instant::now();
    write_atomic(&encoded)?;
    report.timings.write = t.elapsed();
    Ok(report)
}

impl FileReport {
    /// The one-line summary the CLI prints on success:
    /// `walk.gltf -> walk.glb: 1 animation, 5 channels baked (1 kept), 48 keys -> 155 samples, 12.3 kB -> 20.1 kB`.
    pub fn summary(&self) -> String {
        let s = &self.stats;
        let kept = if s.kept > 0 {
            format!(" ({} kept)", s.kept)
        } else {
            String::new()
        };
        format!(
            "{} -> {}: {} {}, {} {} baked{kept}, {} keys -> {} samples, {} -> {}",
            self.input.display(),
            self.output.display(),
            s.animations,
            plural(s.animations, "animation", "animations"),
            s.channels,
            plural(s.channels, "channel", "channels"),
            s.keys,
            s.samples,
            human_bytes(self.bytes_in),
            human_bytes(self.bytes_out),
        )
    }
}

fn plural<'a>(n: usize, one: &'a str, many: &'a str) -> &'a str {
    if n == 1 {
        one
    } else {
        many
    }
}

/// `1234` → `1.2 kB` (decimal units, one decimal place).
pub fn human_bytes(n: u64) -> String {
    const UNITS: [&str; 4] = ["kB", "MB", "GB", "TB"];
    if n < 1000 {
        return format!("{n} B");
    }
    let mut v = n as f64 / 1000.0;
    let mut unit = UNITS[0];
    for u in UNITS.iter().skip(1) {
        if v < 1000.0 {
            break;
        }
        v /= 1000.0;
        unit = u;
    }
    format!("{v:.1} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human_bytes_uses_decimal_units() {
        assert_eq!(human_bytes(999), "999 B");
        assert_eq!(human_bytes(1234), "1.2 kB");
        assert_eq!(human_bytes(106_000_000), "106.0 MB");
    }
}
