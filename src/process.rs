//! One file, end to end: read → decode tracks → plan → bake → encode → deliver. One
//! pipeline whatever the destination ([`Sink`]): the output kept in memory, written
//! atomically, or baked straight into the output file. The function the CLI calls
//! for every input, and the one a build script calls.

#![warn(missing_docs)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::bake::{decode_asset_with, plan_decoded, AnimationStats, BakeStats, PlannedBake};
use crate::error::{Code, Error, Result, Warning};
use crate::io::source::{read_asset, Asset};
use crate::io::write::{
    create_output_dir, deliver, encode_with, same_file, write_filling, Content, Encoded, Filled,
    OutputFormat, Sink, Values,
};
use crate::options::BakeOptions;
use crate::samples::{placeholders, Runs};

/// Wall time spent in each phase of one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Timings {
    /// Reading the container and its buffers.
    pub read: Duration,
    /// Decoding and checking every track (in parallel; each is dropped once checked).
    pub decode: Duration,
    /// Planning the grids, then decoding each track again where it is baked, building its
    /// curve and sampling it.
    pub bake: Duration,
    /// Building the output document and bytes.
    pub encode: Duration,
    /// Writing the files. When the bake goes straight into the output file
    /// ([`Sink::Direct`]), this is the writing around it: the bytes before and after the
    /// baked values, and the renames.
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
    /// The input's animation data: the bytes of every accessor an animation sampler uses,
    /// each counted once ([`animation_bytes`](crate::io::anim_bytes::animation_bytes)).
    pub animation_bytes_in: u64,
    /// The same count of the output.
    pub animation_bytes_out: u64,
    /// Warnings, in the order they were found.
    pub warnings: Vec<Warning>,
    /// Per-phase wall time.
    pub timings: Timings,
}

/// One file to bake: where from, where to, in which encoding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    /// The input asset.
    pub input: PathBuf,
    /// The main output file.
    pub output: PathBuf,
    /// The output encoding; `None` keeps the input's ([`OutputFormat::of_asset`]).
    pub format: Option<OutputFormat>,
    /// Whether the output may replace the input (`--in-place`); otherwise OUT = IN is refused.
    pub in_place: bool,
}

/// What [`bake_job`] gives back.
#[derive(Debug)]
pub struct BakedFile {
    /// What happened.
    pub report: FileReport,
    /// With [`Sink::Memory`], every output file (`(path, bytes)`, the main file first);
    /// otherwise empty: the files are on disk.
    pub files: Vec<(PathBuf, Content)>,
}

/// Bake `job`'s input and deliver its output files to `sink`: read the asset, check and
/// measure its tracks, plan the grids, bake, encode, then keep the files in memory or write
/// them atomically (nothing is written on error). The files, the report and the errors are
/// the same for every sink; every error names the input file.
pub fn bake_job(job: &Job, opts: &BakeOptions, sink: Sink) -> Result<BakedFile> {
    let run = || -> Result<BakedFile> {
        if !job.in_place && same_file(&job.input, &job.output) {
            return Err(Error::usage(
                Code::OutputOverwritesInput,
                "the output is the input; choose another output path",
            ));
        }
        let mut timings = Timings::default();
        let t = Instant::now();
        let asset = read_asset(&job.input)?;
        timings.read = t.elapsed();

        let t = Instant::now();
        // Tracks are checked here and decoded again where they are baked, one per worker,
        // so the decoded tracks never all sit in memory at once. The copy of the document
        // the encoder edits is made meanwhile, on the same pool: the encode is one thread,
        // the decode many.
        let (decoded, doc) = rayon::join(
            || decode_asset_with(&asset, opts.pointers),
            || asset.json.clone(),
        );
        let (decoded, mut decode_warnings) = decoded?;
        let mut warnings = asset.warnings.clone();
        warnings.append(&mut decode_warnings);
        timings.decode = t.elapsed();

        let t = Instant::now();
        let planned = plan_decoded(&decoded, opts)?;
        // The checks have read every key time: those pages go until the bake reads them
        // again, so the input does not sit in memory whole while the output is filled.
        for b in &asset.buffers {
            b.release_pages();
        }
        timings.bake = t.elapsed();
        let file = Stage {
            job,
            asset: &asset,
            format: job.format.unwrap_or_else(|| OutputFormat::of_asset(&asset)),
            warnings,
            timings,
        };
        let mut doc = Some(doc);
        if sink == Sink::Direct && planned.fills_in_place() {
            if let Some(report) = file.fill_in_place(&planned, &mut doc)? {
                return Ok(BakedFile {
                    report,
                    files: Vec::new(),
                });
            }
        }
        let (encoded, mut report) = file.in_memory(&planned, doc)?;
        let t = Instant::now();
        let files = deliver(encoded, sink)?;
        if sink != Sink::Memory {
            report.timings.write = t.elapsed();
        }
        Ok(BakedFile { report, files })
    };
    run().map_err(|e| e.in_file(&job.input))
}

/// Bake `input` and write the result to `output` atomically (nothing is written on error):
/// [`bake_job`] into [`Sink::Direct`]. The output name decides the format (see
/// [`OutputFormat::from_path`]).
pub fn bake_file(input: &Path, output: &Path, opts: &BakeOptions) -> Result<FileReport> {
    let format = OutputFormat::from_path(output, false).map_err(|e| e.in_file(output))?;
    let job = Job {
        input: input.to_path_buf(),
        output: output.to_path_buf(),
        format: Some(format),
        in_place: false,
    };
    bake_job(&job, opts, Sink::Direct).map(|b| b.report)
}

/// The animation bytes each of `asset`'s animations would have after a bake with `opts`, in
/// document order: [`AnimationBytes::each`](crate::io::anim_bytes::AnimationBytes::each) of
/// the output document the writer lays out from the bake's shape (no sample is computed and
/// nothing is written). `inspect` shows these beside the input's own count; an error is one
/// the bake itself would give.
pub fn baked_animation_bytes(asset: &Asset, opts: &BakeOptions) -> Result<Vec<u64>> {
    let (decoded, _) = decode_asset_with(asset, opts.pointers)?;
    let planned = plan_decoded(&decoded, opts)?;
    let skeleton = planned.skeleton(placeholders(planned.lens()));
    // The layout is the same in every format; a .gltf's leaves images as they are.
    let out = asset.dir.join("gltf-resample-layout.gltf");
    let (_, bytes) = encode_with(
        asset,
        None,
        skeleton.animations,
        Values::Placeholders,
        &out,
        OutputFormat::Gltf,
    )?;
    Ok(bytes.each)
}

/// A file read, its tracks checked and its bake planned: what both ways of baking it take.
struct Stage<'s> {
    job: &'s Job,
    asset: &'s Asset,
    /// The output encoding, the job's or the input's own.
    format: OutputFormat,
    /// The input's warnings, then the decode's.
    warnings: Vec<Warning>,
    /// The phases so far.
    timings: Timings,
}

impl Stage<'_> {
    /// The bake into memory and the encoding of its values; `doc` is the copy of the
    /// document to edit, if one is left.
    fn in_memory(
        &self,
        planned: &PlannedBake<'_, '_>,
        doc: Option<Value>,
    ) -> Result<(Encoded, FileReport)> {
        let mut timings = self.timings;
        let t = Instant::now();
        let baked = planned.bake()?;
        timings.bake += t.elapsed();

        let t = Instant::now();
        let (asset, job) = (self.asset, self.job);
        let (encoded, animation_bytes) = encode_with(
            asset,
            doc,
            baked.animations,
            Values::Baked,
            &job.output,
            self.format,
        )?;
        timings.encode = t.elapsed();
        if job.in_place {
            refuse_clobbering_beside(asset, &encoded)?;
        }
        let report = self.report(
            baked.stats,
            baked.per_animation,
            baked.warnings,
            (&encoded, animation_bytes.total),
            timings,
        );
        Ok((encoded, report))
    }

    /// The bake into the output file ([`Sink::Direct`]): the output encoded from the bake's
    /// shape, then its values computed in place. `None` when anything stands in the way
    /// before the bake starts (an encoding or folder error, an embedded output, a file that
    /// cannot be filled so): then nothing was written, and [`Stage::in_memory`] gives the
    /// result and the error the user would have had, in their order.
    fn fill_in_place(
        &self,
        planned: &PlannedBake<'_, '_>,
        doc: &mut Option<Value>,
    ) -> Result<Option<FileReport>> {
        let (asset, job) = (self.asset, self.job);
        if self.format == OutputFormat::Embedded {
            return Ok(None);
        }
        let mut timings = self.timings;
        let t = Instant::now();
        let shape = placeholders(planned.lens());
        let Some(marker) = shape.first().cloned() else {
            return Ok(None);
        };
        let skeleton = planned.skeleton(shape);
        // The copy of the document is used up here: a fallback after this copies again.
        let layout = encode_with(
            asset,
            doc.take(),
            skeleton.animations,
            Values::Placeholders,
            &job.output,
            self.format,
        );
        let Ok((encoded, animation_bytes)) = layout else {
            return Ok(None);
        };
        if job.in_place && refuse_clobbering_beside(asset, &encoded).is_err() {
            return Ok(None);
        }
        if create_output_dir(&job.output).is_err() {
            return Ok(None);
        }
        timings.encode = t.elapsed();
        let t = Instant::now();
        let runs = planned.lens().len();
        let mut fill = |runs: &dyn Runs| planned.run(runs);
        let (fill_warnings, fill_time) = match write_filling(&encoded, &marker, runs, &mut fill)? {
            Filled::Done { warnings, fill } => (warnings, fill),
            Filled::Unavailable => return Ok(None),
        };
        timings.bake += fill_time;
        timings.write = t.elapsed().saturating_sub(fill_time);
        // The bake's warnings as the bake into memory gives them: the grids', then the
        // samplers'.
        let mut bake_warnings = skeleton.warnings;
        bake_warnings.extend(fill_warnings);
        Ok(Some(self.report(
            skeleton.stats,
            skeleton.per_animation,
            bake_warnings,
            (&encoded, animation_bytes.total),
            timings,
        )))
    }

    /// The report of this file: the bake's counts, every warning in the order found (the
    /// input's and the decode's, the bake's, the encoder's) and the size of `encoded`, with
    /// its animation bytes.
    fn report(
        &self,
        stats: BakeStats,
        per_animation: Vec<AnimationStats>,
        bake_warnings: Vec<Warning>,
        (encoded, animation_bytes_out): (&Encoded, u64),
        timings: Timings,
    ) -> FileReport {
        let mut warnings = self.warnings.clone();
        warnings.extend(bake_warnings);
        warnings.extend(encoded.warnings.iter().cloned());
        FileReport {
            input: self.job.input.clone(),
            output: self.job.output.clone(),
            stats,
            per_animation,
            bytes_in: self.asset.byte_len,
            bytes_out: encoded.files.iter().map(|(_, b)| b.len() as u64).sum(),
            animation_bytes_in: crate::io::anim_bytes::animation_bytes(&self.asset.json),
            animation_bytes_out,
            warnings,
            timings,
        }
    }
}

/// `--in-place` must replace the input and nothing else by surprise: a `.gltf` whose buffer
/// is `data.bin` gets a new `NAME.bin` beside it, and if a `NAME.bin` already exists that
/// the input does not read (another asset's buffer, say), replacing it would break that
/// other file. The input's own buffer files may be replaced (the new document is their only
/// reader here).
fn refuse_clobbering_beside(asset: &Asset, encoded: &Encoded) -> Result<()> {
    let own: Vec<PathBuf> = asset
        .json
        .get("buffers")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(|b| b.get("uri").and_then(Value::as_str))
        .filter(|u| !crate::io::uri::is_data_uri(u))
        .filter_map(|u| crate::io::uri::resolve_relative(&asset.dir, u).ok())
        .collect();
    for (path, _) in encoded.files.iter().skip(1) {
        if path.exists() && !own.iter().any(|o| same_file(o, path)) {
            return Err(Error::usage(
                Code::InPlaceForeignFile,
                format!(
                    "--in-place would replace {}, which this asset does not read (another asset's \
                 buffer?); bake it with --out-dir instead",
                    path.display()
                ),
            ));
        }
    }
    Ok(())
}

impl FileReport {
    /// The one-line summary the CLI prints on success: `walk.gltf -> walk.glb: 1 animation,
    /// 5 channels baked (1 kept), 48 keys -> 155 samples, 12.3 kB -> 20.1 kB (animation data
    /// 1.0 kB -> 2.9 kB)`, and with `--fps source` the rates the animations got
    /// ([`FileReport::rates`]).
    pub fn summary(&self) -> String {
        let s = &self.stats;
        let kept = match (s.pointers, s.kept) {
            (0, 0) => String::new(),
            (0, k) => format!(" ({k} kept)"),
            (p, 0) => format!(" ({p} through pointers)"),
            (p, k) => format!(" ({p} through pointers, {k} kept)"),
        };
        let reduced = s
            .reduced
            .map(|k| format!(", {k} kept by --reduce"))
            .unwrap_or_default();
        format!(
            "{} -> {}: {} {}, {} {} baked{kept}, {} keys -> {} samples{reduced}, {} -> {}",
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
        ) + &format!(
            " (animation data {} -> {}){}",
            human_bytes(self.animation_bytes_in),
            human_bytes(self.animation_bytes_out),
            self.rates()
        )
    }

    /// With `--fps source`, `; fps source: 24 (2 animations), 30 fallback (1 animation)`:
    /// each rate the animations got and how many got it, in order of first use, a fallback
    /// marked; empty when every animation has the fixed `--fps`.
    pub fn rates(&self) -> String {
        use crate::grid::RateOrigin;
        let mut groups: Vec<(crate::grid::GridRate, usize)> = Vec::new();
        for a in &self.per_animation {
            match groups.iter_mut().find(|(r, _)| *r == a.rate) {
                Some((_, n)) => *n += 1,
                None => groups.push((a.rate, 1)),
            }
        }
        if groups.iter().all(|(r, _)| r.origin == RateOrigin::Fixed) {
            return String::new();
        }
        let parts: Vec<String> = groups
            .iter()
            .map(|(r, n)| {
                let fallback = if r.origin == RateOrigin::Fallback {
                    " fallback"
                } else {
                    ""
                };
                let what = plural(*n, "animation", "animations");
                format!("{}{fallback} ({n} {what})", r.fps)
            })
            .collect();
        format!("; fps source: {}", parts.join(", "))
    }
}

fn plural<'a>(n: usize, one: &'a str, many: &'a str) -> &'a str {
    if n == 1 {
        one
    } else {
        many
    }
}

pub use crate::io::anim_bytes::human_bytes;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::Overshoot;

    fn fixture(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fixtures")
            .join(rel)
    }

    /// Every file of `dir`, by name, with its bytes.
    fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    }

    /// The files [`Sink::Memory`] gives for `job`, by name.
    fn in_memory(job: &Job, opts: &BakeOptions) -> (Vec<(String, Vec<u8>)>, FileReport) {
        let baked = bake_job(job, opts, Sink::Memory).unwrap();
        let mut v: Vec<(String, Vec<u8>)> = baked
            .files
            .iter()
            .map(|(p, c)| {
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                (name, c.to_vec())
            })
            .collect();
        v.sort();
        (v, baked.report)
    }

    /// Whether files in `dir` can be filled in place here: on Unix (by positioned writes).
    /// Where not, the writer falls back to the in-memory bake, and the tests expect that.
    fn can_fill(_dir: &Path) -> bool {
        cfg!(unix)
    }

    /// [`Stage::fill_in_place`] of `job` from the start: read, decode, plan, then the bake into
    /// the file.
    fn fill_in_place(job: &Job, opts: &BakeOptions) -> Result<Option<FileReport>> {
        let asset = read_asset(&job.input).unwrap();
        let (decoded, w) = decode_asset_with(&asset, opts.pointers).unwrap();
        let planned = plan_decoded(&decoded, opts).unwrap();
        let stage = Stage {
            job,
            asset: &asset,
            format: job.format.unwrap_or_else(|| OutputFormat::of_asset(&asset)),
            warnings: [asset.warnings.clone(), w].concat(),
            timings: Timings::default(),
        };
        stage.fill_in_place(&planned, &mut None)
    }

    /// What a user reads of two reports of one file: all but the timings.
    fn counts(r: &FileReport) -> impl PartialEq + std::fmt::Debug + '_ {
        (
            &r.stats,
            &r.per_animation,
            r.bytes_in,
            r.bytes_out,
            (r.animation_bytes_in, r.animation_bytes_out),
            &r.warnings,
        )
    }

    /// walk.gltf with its animation twice, in `dir`: two baked animations, so the second's
    /// sample times lie between baked values in the output (inside the span the bake fills
    /// in the file).
    fn two_animations(dir: &Path) -> PathBuf {
        let mut doc: serde_json::Value =
            serde_json::from_slice(&std::fs::read(fixture("walk.gltf")).unwrap()).unwrap();
        let anim = doc["animations"][0].clone();
        doc["animations"].as_array_mut().unwrap().push(anim);
        std::fs::copy(fixture("walk.bin"), dir.join("walk.bin")).unwrap();
        let path = dir.join("two.gltf");
        std::fs::write(&path, serde_json::to_vec(&doc).unwrap()).unwrap();
        path
    }

    #[test]
    fn baking_into_the_file_writes_the_bytes_of_the_in_memory_bake() {
        let src = tempfile::tempdir().unwrap();
        let two = two_animations(src.path());
        let inputs = [
            fixture("walk.gltf"),
            fixture("morph.glb"),
            fixture("mixed.gltf"),
            fixture("cubic.gltf"),
            two,
        ];
        let formats = [
            OutputFormat::Glb,
            OutputFormat::Gltf,
            OutputFormat::Embedded,
        ];
        // Default options, and --ends loop, which warns per sampler during the bake.
        let loop_ends = BakeOptions {
            spline: crate::options::SplineOptions {
                ends: crate::options::Ends::Loop,
                ..Default::default()
            },
            ..Default::default()
        };
        for (input, opts) in inputs
            .iter()
            .flat_map(|i| [(i, BakeOptions::default()), (i, loop_ends)])
        {
            let name = input.file_name().unwrap().to_string_lossy();
            for format in formats {
                let dir = tempfile::tempdir().unwrap();
                let out = dir.path().join(match format {
                    OutputFormat::Glb => "out.glb",
                    _ => "out.gltf",
                });
                let job = Job {
                    input: input.clone(),
                    output: out.clone(),
                    format: Some(format),
                    in_place: false,
                };
                let (want, want_report) = in_memory(&job, &opts);
                let report = fill_in_place(&job, &opts).unwrap();
                // Where files can be filled (Linux), the values are computed in the file for
                // .glb and .gltf + .bin; an embedded output (base64 in the JSON) is baked in
                // memory.
                let filled = can_fill(dir.path()) && format != OutputFormat::Embedded;
                assert_eq!(report.is_some(), filled, "{name} {format:?}");
                let report = match report {
                    Some(r) => r,
                    None => bake_job(&job, &opts, Sink::Direct).unwrap().report,
                };
                assert_eq!(files_in(dir.path()), want, "{name} {format:?}");
                // The same report: counts, sizes and warnings, in their order.
                assert_eq!(counts(&report), counts(&want_report), "{name} {format:?}");
                // And the same files and report written from memory.
                let files = tempfile::tempdir().unwrap();
                let out = files.path().join(out.file_name().unwrap());
                let job = Job { output: out, ..job };
                let report = bake_job(&job, &opts, Sink::Files).unwrap().report;
                assert_eq!(files_in(files.path()), want, "{name} {format:?}");
                assert_eq!(counts(&report), counts(&want_report), "{name} {format:?}");
            }
        }
    }

    #[test]
    fn a_bake_error_in_the_file_is_the_in_memory_error_and_leaves_nothing() {
        let input = fixture("bad/keys_denormal_apart.gltf");
        let opts = BakeOptions {
            spline: crate::options::SplineOptions {
                overshoot: Overshoot::Allow,
                ..Default::default()
            },
            ..Default::default()
        };
        for (out, format) in [
            ("out.glb", OutputFormat::Glb),
            ("out.gltf", OutputFormat::Gltf),
        ] {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().join(out);
            let job = Job {
                input: input.clone(),
                output: out.clone(),
                format: Some(format),
                in_place: false,
            };
            let want = bake_job(&job, &opts, Sink::Memory).unwrap_err();
            // The error comes from the bake into the file (on Linux), not from a fallback.
            let direct = fill_in_place(&job, &opts);
            if can_fill(dir.path()) {
                let e = direct.expect_err("the fill fails");
                assert_eq!(e.in_file(&input).to_string(), want.to_string());
                assert_eq!(files_in(dir.path()), Vec::new(), "no output, no temporary");
            }
            let want = bake_job(&job, &opts, Sink::Memory).unwrap_err();
            for sink in [Sink::Direct, Sink::Files] {
                let got = bake_job(&job, &opts, sink).unwrap_err();
                assert_eq!(got.to_string(), want.to_string(), "{sink:?}");
                assert!(got.message.contains("not finite"), "{got}");
                assert_eq!(files_in(dir.path()), Vec::new(), "no output, no temporary");
            }
        }
    }

    #[test]
    fn human_bytes_uses_decimal_units() {
        assert_eq!(human_bytes(999), "999 B");
        assert_eq!(human_bytes(1234), "1.2 kB");
        assert_eq!(human_bytes(106_000_000), "106.0 MB");
    }
}
