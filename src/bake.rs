//! Baking: every channel of an animation sampled on one grid, in parallel, deterministically.

use rayon::prelude::*;

use crate::baked::{BakedAnimation, BakedSampler};
use crate::error::{Code, Result, Warning};
use crate::grid::{Grid, GridRate};
use crate::io::animation::{check_track_times, decode_track, plan_animations, PlanItem, TrackPlan};
use crate::io::bytes::Bytes;
use crate::io::source::Asset;
use crate::options::{BakeOptions, PointerMode};
use crate::samples::{Block, Runs, Samples};
use crate::spline::sample_grid_into;
use crate::track::{is_baked_with, AnimationSet, TargetPath, Track};

mod plan;
mod reduced;

use plan::{plan_core, Plan};
use reduced::{bake_reduced, reduce_sampled};

/// Counts of one bake, for the summary line and JSON reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BakeStats {
    /// Animations that had at least one sampler baked.
    pub animations: usize,
    /// Samplers baked (LINEAR and CUBICSPLINE; pointer ones too unless kept).
    pub channels: usize,
    /// Of `channels`, those whose channel targets through KHR_animation_pointer.
    pub pointers: usize,
    /// Samplers passed through unchanged (STEP; `int`, `bool` and untyped pointers;
    /// every pointer with `--pointers keep`).
    pub kept: usize,
    /// Keys of the baked samplers, before.
    pub keys: usize,
    /// Sample times of the grid per baked sampler, summed: the "after" of `keys` (with
    /// `--reduce`, the samples the reduction started from).
    pub samples: usize,
    /// With `--reduce`, the sample times kept per baked sampler, summed (of `samples`);
    /// `None` without.
    pub reduced: Option<usize>,
}

/// Counts of one baked animation.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct AnimationStats {
    /// Index in `animations`.
    pub index: usize,
    /// The animation's name, if any.
    pub name: Option<String>,
    /// Samplers baked.
    pub channels: usize,
    /// Keys of the baked samplers, before.
    pub keys: usize,
    /// Times on the animation's grid.
    pub grid: usize,
    /// The grid's rate (with `--fps source`, this animation's own).
    pub rate: GridRate,
}

/// The result of baking one document's animations.
#[derive(Debug, Clone, PartialEq)]
pub struct Baked {
    /// One entry per animation that had something to bake, in document order.
    pub animations: Vec<BakedAnimation>,
    /// Warnings from the grid and the curves (in document order).
    pub warnings: Vec<Warning>,
    /// Counts.
    pub stats: BakeStats,
    /// Counts per baked animation, in document order.
    pub per_animation: Vec<AnimationStats>,
}

/// The most sample bytes one document's bake may produce (4 GiB), checked before work starts.
pub const MAX_BAKED_BYTES: u64 = 4 << 30;

/// The output accessor type of a baked track: a pointer's by its width (SCALAR for
/// morph weights, one element per weight, as for node weights).
fn accessor_type(track: &Track) -> &'static str {
    match &track.path {
        TargetPath::Rotation => "VEC4",
        TargetPath::Weights => "SCALAR",
        TargetPath::Pointer(p) if p.ends_with("/weights") => "SCALAR",
        TargetPath::Pointer(_) => match crate::spline::grid_width(track) {
            1 => "SCALAR",
            2 => "VEC2",
            3 => "VEC3",
            _ => "VEC4",
        },
        _ => "VEC3",
    }
}

/// What the bake needs of a track before its samples: where its keys start and end, and
/// how it is baked. Taken from a decoded [`Track`], or from one decoded and dropped.
#[derive(Debug, Clone)]
struct TrackMeta {
    animation: usize,
    sampler: usize,
    first: Option<f64>,
    last: Option<f64>,
    len: usize,
    /// Floats per sample time of the baked output.
    width: usize,
    accessor_type: &'static str,
    baked: bool,
    /// Whether the channel targets through KHR_animation_pointer.
    pointer: bool,
}

impl TrackMeta {
    fn of(track: &Track, pointers: PointerMode) -> Self {
        TrackMeta {
            animation: track.animation,
            sampler: track.sampler,
            first: track.times.first().copied(),
            last: track.times.last().copied(),
            len: track.len(),
            width: crate::spline::grid_width(track),
            accessor_type: accessor_type(track),
            baked: is_baked_with(track, pointers),
            pointer: matches!(track.path, TargetPath::Pointer(_)),
        }
    }
}

/// One animation's [`TrackMeta`]s.
#[derive(Debug, Clone)]
struct AnimMeta {
    index: usize,
    name: Option<String>,
    tracks: Vec<TrackMeta>,
}

/// Bake every animation of `set`: one grid per animation (SPLINES.md), every baked sampler
/// sampled on it. Tracks are baked in parallel on the current rayon pool; the result is
/// assembled in document order, so it is the same for any number of threads.
pub fn bake(set: &AnimationSet, opts: &BakeOptions) -> Result<Baked> {
    let metas: Vec<AnimMeta> = set
        .animations
        .iter()
        .map(|a| AnimMeta {
            index: a.index,
            name: a.name.clone(),
            tracks: a
                .tracks
                .iter()
                .map(|t| TrackMeta::of(t, opts.pointers))
                .collect(),
        })
        .collect();
    let times_of = |ai: usize| -> Result<Vec<f64>> {
        let (Some(a), Some(m)) = (set.animations.get(ai), metas.get(ai)) else {
            return Ok(Vec::new());
        };
        let baked = a.tracks.iter().zip(&m.tracks).filter(|(_, m)| m.baked);
        Ok(baked.flat_map(|(t, _)| t.times.iter().copied()).collect())
    };
    let plan = plan_core(&metas, opts, &times_of)?;
    let track_of = |ai: usize, ti: usize| {
        set.animations
            .get(ai)
            .and_then(|a| a.tracks.get(ti))
            .ok_or_else(|| crate::error::Error::new(Code::Internal, "", "internal: no such track"))
    };
    if let Some(tol) = &opts.reduce {
        return bake_reduced(&metas, &plan, &|ai, ti, g| {
            reduce_sampled(track_of(ai, ti)?, g, opts, tol)
        });
    }
    bake_plan(&metas, &plan, &|ai, ti, g, out| {
        sample_track(track_of(ai, ti)?, g, opts, out)
    })
}

/// The animations of an asset, checked and measured but not held ([`decode_asset`]):
/// [`bake_decoded`] decodes each baked track where it is baked, so at most one decoded
/// track per worker is in memory at once.
pub struct Decoded<'a> {
    doc: &'a serde_json::Value,
    buffers: &'a [Bytes],
    metas: Vec<AnimMeta>,
    plans: Vec<Vec<TrackPlan<'a>>>,
}

/// Check every animation of `asset` for the bake, in parallel on the current rayon pool,
/// keeping no decoded track.
///
/// A track the bake replaces is checked up to its values here (the key times decoded and
/// checked, the output accessor's type and count): that is all the grids need. Its values
/// are decoded, checked and warned about once, by [`bake_decoded`], where they are baked —
/// decoding them here as well would cost a second pass over most of the input. A track
/// that is kept as it is (STEP; pointer targets kept by the mode or untyped) is decoded and
/// checked completely here.
/// Every check of [`read_animations`](crate::read_animations) is made before anything is
/// written; a file with several faults may name a different one first.
pub fn decode_asset(asset: &Asset) -> Result<(Decoded<'_>, Vec<Warning>)> {
    decode_asset_with(asset, PointerMode::Bake)
}

/// [`decode_asset`] for a bake that treats pointer channels as `pointers` says (the bake
/// that follows must be given the same mode).
pub fn decode_asset_with(
    asset: &Asset,
    pointers: PointerMode,
) -> Result<(Decoded<'_>, Vec<Warning>)> {
    let doc = &asset.json;
    let buffers = asset.buffers.as_slice();
    let items = plan_animations(doc, buffers, pointers);
    let todo: Vec<&TrackPlan<'_>> = items
        .iter()
        .filter_map(|i| match i {
            PlanItem::Track(p) => Some(p),
            _ => None,
        })
        .collect();
    let mut checked = todo
        .par_iter()
        .map(|p| {
            let light = check_track_times(doc, buffers, p)?;
            if is_baked_with(&light, pointers) {
                return Ok((TrackMeta::of(&light, pointers), Vec::new()));
            }
            decode_track(doc, buffers, p).map(|(t, w)| (TrackMeta::of(&t, pointers), w))
        })
        .collect::<Vec<_>>()
        .into_iter();
    let mut warnings = Vec::new();
    let mut metas: Vec<AnimMeta> = Vec::new();
    let mut plans: Vec<Vec<TrackPlan<'_>>> = Vec::new();
    for item in items {
        match item {
            PlanItem::Animation { index, name } => {
                metas.push(AnimMeta {
                    index,
                    name,
                    tracks: Vec::new(),
                });
                plans.push(Vec::new());
            }
            PlanItem::Warning(w) => warnings.push(w),
            PlanItem::Track(p) => {
                let (meta, mut w) = match checked.next() {
                    Some(r) => r.map_err(|e| e.in_file(&asset.path))?,
                    None => {
                        return Err(crate::error::Error::new(
                            Code::Internal,
                            "",
                            "internal: track missing",
                        ))
                    }
                };
                warnings.append(&mut w);
                if let (Some(m), Some(pl)) = (metas.last_mut(), plans.last_mut()) {
                    m.tracks.push(meta);
                    pl.push(p);
                }
            }
            PlanItem::Error(e) => return Err(e.in_file(&asset.path)),
        }
    }
    Ok((
        Decoded {
            doc,
            buffers,
            metas,
            plans,
        },
        warnings,
    ))
}

/// [`bake`] of the animations [`decode_asset`] checked: the same result, each track decoded
/// again by the worker that bakes it and dropped after.
pub fn bake_decoded(decoded: &Decoded<'_>, opts: &BakeOptions) -> Result<Baked> {
    plan_decoded(decoded, opts)?.bake()
}

/// Track `ti` of animation `ai` of `decoded`, decoded and sampled into `out`.
fn sample_decoded(
    decoded: &Decoded<'_>,
    opts: &BakeOptions,
    ai: usize,
    ti: usize,
    g: &Grid,
    out: &mut [f32],
) -> Result<Vec<Warning>> {
    let plan = decoded
        .plans
        .get(ai)
        .and_then(|p| p.get(ti))
        .ok_or_else(|| crate::error::Error::new(Code::Internal, "", "internal: no such track"))?;
    // Only baked tracks come here: their values were not checked by decode_asset, so
    // their warnings are this decode's.
    let (track, mut warnings) = decode_track(decoded.doc, decoded.buffers, plan)?;
    warnings.extend(sample_track(&track, g, opts, out)?);
    Ok(warnings)
}

/// [`bake_decoded`] planned but not run: its grids and sizes known, no sample computed.
/// The pipeline bakes it into memory ([`PlannedBake::bake`]), or encodes the output's
/// layout from the plan's shape first and then runs the bake into the output file
/// ([`PlannedBake::run`], `io::write::fill`): the same values, warnings and errors.
pub(crate) struct PlannedBake<'d, 'a> {
    decoded: &'d Decoded<'a>,
    opts: &'d BakeOptions,
    plan: Plan<'d>,
}

/// Plan the bake of `decoded`: its grids and sizes, checked (the errors of
/// [`bake_decoded`] that come before any sample).
pub(crate) fn plan_decoded<'d, 'a>(
    decoded: &'d Decoded<'a>,
    opts: &'d BakeOptions,
) -> Result<PlannedBake<'d, 'a>> {
    // With --fps source: the baked tracks' key times, decoded again (decode_asset kept
    // only their ends).
    let times_of = |ai: usize| -> Result<Vec<f64>> {
        let (Some(m), Some(p)) = (decoded.metas.get(ai), decoded.plans.get(ai)) else {
            return Ok(Vec::new());
        };
        let mut times = Vec::new();
        for (_, plan) in m.tracks.iter().zip(p).filter(|(m, _)| m.baked) {
            times.extend(check_track_times(decoded.doc, decoded.buffers, plan)?.times);
        }
        Ok(times)
    };
    Ok(PlannedBake {
        decoded,
        opts,
        plan: plan_core(&decoded.metas, opts, &times_of)?,
    })
}

impl PlannedBake<'_, '_> {
    /// The floats each baked sampler writes, in document order.
    pub(crate) fn lens(&self) -> &[usize] {
        &self.plan.lens
    }

    /// The result of the bake with `values[j]` as the j-th baked sampler's values and only
    /// the grids' warnings (the sampling's come from [`PlannedBake::run`]).
    pub(crate) fn skeleton(&self, values: Vec<Samples>) -> Baked {
        skeleton(&self.decoded.metas, &self.plan, values)
    }

    /// Bake every sampler into its run of `runs` (the j-th: `lens()[j]` floats), in
    /// parallel on the current rayon pool: the warnings in document order, or the first
    /// error.
    pub(crate) fn run(&self, runs: &dyn Runs) -> Result<Vec<Warning>> {
        let (decoded, opts) = (self.decoded, self.opts);
        run_jobs(
            &self.plan,
            &|ai, ti, g, out| sample_decoded(decoded, opts, ai, ti, g, out),
            runs,
        )
    }

    /// Whether the bake can be computed into the output file, its layout known from the
    /// plan: not when `--reduce` decides the sizes from the values.
    pub(crate) fn fills_in_place(&self) -> bool {
        self.opts.reduce.is_none()
    }

    /// Bake every sampler into one block of memory ([`bake_decoded`] after its plan); with
    /// `--reduce`, each track sampled, reduced and its dense samples dropped.
    pub(crate) fn bake(&self) -> Result<Baked> {
        let (decoded, opts) = (self.decoded, self.opts);
        if let Some(tol) = &opts.reduce {
            return bake_reduced(&decoded.metas, &self.plan, &|ai, ti, g| {
                let plan = decoded
                    .plans
                    .get(ai)
                    .and_then(|p| p.get(ti))
                    .ok_or_else(|| {
                        crate::error::Error::new(Code::Internal, "", "internal: no such track")
                    })?;
                let (track, mut warnings) = decode_track(decoded.doc, decoded.buffers, plan)?;
                // The track is decoded: the input's pages it read may go. A reduction takes
                // far longer than a decode, so without this the whole input would come back
                // into memory over the bake and sit there beside the reduced tracks (the
                // plain bake's workers are done with the input far sooner). Another worker
                // that still reads maps its pages again, the same bytes.
                for b in decoded.buffers {
                    b.release_pages();
                }
                let (r, w) = reduce_sampled(&track, g, opts, tol)?;
                warnings.extend(w);
                Ok((r, warnings))
            });
        }
        bake_plan(&decoded.metas, &self.plan, &|ai, ti, g, out| {
            sample_decoded(decoded, opts, ai, ti, g, out)
        })
    }
}

/// One track's curve sampled on its animation's grid into `values` (`g.eval.len() *`
/// [`grid_width`](crate::spline::grid_width) floats); its warnings.
fn sample_track(
    track: &Track,
    g: &Grid,
    opts: &BakeOptions,
    values: &mut [f32],
) -> Result<Vec<Warning>> {
    let width = crate::spline::grid_width(track);
    let w = sample_grid_into(track, &opts.spline, &g.eval, values)?;
    // Plain tangents between keys a few ULPs apart can overshoot past f32's range:
    // refuse here, naming the time, rather than write (or hand the writer) infinities.
    // A pass without an early exit (it vectorizes); the position only when one is bad.
    let bad = if values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        None
    } else {
        values.iter().position(|v| !v.is_finite())
    };
    if let Some(bad) = bad {
        let t = g.times.get(bad / width.max(1)).copied().unwrap_or(f32::NAN);
        return Err(crate::error::Error::new(
            Code::CurveNotFinite,
            track.place(),
            format!(
                "the curve is not finite in f32 at t = {t} s (keys too close together \
                 overshoot without bound); use --overshoot clamp"
            ),
        ));
    }
    let mut w = w;
    w.extend(clamp_to_range(track, values, width));
    Ok(w)
}

/// A pointer property with a range in the Object Model (colors in [0, 1], `yfov` > 0, …)
/// never leaves it: each sample outside is moved onto the bound, and a warning counts the
/// samples so moved. With `--overshoot clamp` and keys within the range nothing moves.
fn clamp_to_range(track: &Track, values: &mut [f32], width: usize) -> Option<Warning> {
    let range = track.value_range()?;
    let TargetPath::Pointer(p) = &track.path else {
        return None;
    };
    let moved = range.clamp_samples(values, width);
    let total = values.len() / width.max(1);
    (moved > 0).then(|| {
        Warning::new(
            Code::RangeClamped,
            track.place(),
            format!(
                "{moved} of {total} samples of \"{p}\" left its range {} and were clamped to it",
                range.describe()
            ),
        )
    })
}

/// Samples track `ti` of animation `ai` on a grid into the given run of floats.
type SampleFn<'s> = dyn Fn(usize, usize, &Grid, &mut [f32]) -> Result<Vec<Warning>> + Sync + 's;

/// Bake `plan` of `anims` into memory, each job sampled by `sample`.
fn bake_plan(anims: &[AnimMeta], plan: &Plan<'_>, sample: &SampleFn<'_>) -> Result<Baked> {
    // Every job's values in one block, its memory mapped before the workers start
    // (src/samples.rs).
    let mut block = Block::new(plan.lens.clone());
    let run = run_jobs(plan, sample, &block.sink());
    let mut baked = skeleton(anims, plan, block.into_samples());
    baked.warnings.extend(run?);
    Ok(baked)
}

/// Sample every job of `plan` into its run of `runs` (the j-th has `plan.lens[j]` floats),
/// in parallel on the current rayon pool. Returns the jobs' warnings in document order, or
/// the first job's error in document order.
fn run_jobs(plan: &Plan<'_>, sample: &SampleFn<'_>, runs: &dyn Runs) -> Result<Vec<Warning>> {
    if runs.count() != plan.jobs.len() {
        return Err(crate::error::Error::new(
            Code::Internal,
            "animations",
            "internal: a run per baked track is missing",
        ));
    }
    let results: Vec<Result<Vec<Warning>>> = plan
        .jobs
        .par_iter()
        .enumerate()
        .map(|(j, &(ai, ti, track))| {
            let g = plan.grid(ai, track)?;
            runs.fill(j, &mut |run| sample(ai, ti, g, run))
        })
        .collect();
    let mut warnings = Vec::new();
    for r in results {
        warnings.extend(r?);
    }
    Ok(warnings)
}

/// The [`Baked`] of `plan` with `values[j]` as job `j`'s values and the grids' warnings
/// (the jobs' own come from [`run_jobs`]).
fn skeleton(anims: &[AnimMeta], plan: &Plan<'_>, values: Vec<Samples>) -> Baked {
    let warnings = plan.warnings.clone();
    let mut out: Vec<BakedAnimation> = Vec::new();
    let mut per_animation: Vec<AnimationStats> = Vec::new();
    let mut stats = BakeStats::default();
    for (&(ai, _, track), values) in plan.jobs.iter().zip(values) {
        let Some(anim) = anims.get(ai) else {
            continue;
        };
        if out.last().map(|b| b.index) != Some(anim.index) {
            let times = plan
                .grids
                .get(ai)
                .and_then(Option::as_ref)
                .map(|g| g.times.clone());
            let times = times.unwrap_or_default();
            per_animation.push(AnimationStats {
                index: anim.index,
                name: anim.name.clone(),
                grid: times.len(),
                rate: plan.rates.get(ai).copied().unwrap_or_default(),
                ..AnimationStats::default()
            });
            out.push(BakedAnimation {
                index: anim.index,
                times,
                samplers: Vec::new(),
            });
        }
        if let Some(a) = per_animation.last_mut() {
            a.channels += 1;
            a.keys += track.len;
        }
        stats.channels += 1;
        stats.pointers += usize::from(track.pointer);
        stats.keys += track.len;
        if let Some(b) = out.last_mut() {
            stats.samples += b.times.len();
            b.samplers.push(BakedSampler {
                sampler: track.sampler,
                accessor_type: track.accessor_type,
                width: track.width,
                values,
                times: None,
                quantized: false,
            });
        }
    }
    stats.animations = out.len();
    stats.kept = anims
        .iter()
        .flat_map(|a| a.tracks.iter())
        .filter(|t| !t.baked)
        .count();
    Baked {
        animations: out,
        warnings,
        stats,
        per_animation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::source::parse_asset;
    use base64::Engine as _;
    use std::path::Path;

    /// One node, one animation with one translation sampler of two keys whose second
    /// value's x is `x`, interpolated as `interpolation`.
    fn asset(interpolation: &str, x: f32) -> Asset {
        let mut bin = Vec::new();
        for v in [0.0f32, 1.0, 0.0, 0.0, 0.0, x, 0.0, 0.0] {
            bin.extend_from_slice(&v.to_le_bytes());
        }
        let uri = format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bin)
        );
        let doc = serde_json::json!({
            "asset": {"version": "2.0"},
            "nodes": [{}],
            "buffers": [{"byteLength": 32, "uri": uri}],
            "bufferViews": [
                {"buffer": 0, "byteOffset": 0, "byteLength": 8},
                {"buffer": 0, "byteOffset": 8, "byteLength": 24}
            ],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR",
                 "min": [0.0], "max": [1.0]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}
            ],
            "animations": [{
                "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                "samplers": [{"input": 0, "output": 1, "interpolation": interpolation}]
            }]
        });
        let bytes = serde_json::to_vec(&doc).unwrap();
        parse_asset(Path::new("t.gltf"), bytes).unwrap()
    }

    fn bake_asset(a: &Asset) -> Result<Baked> {
        let (decoded, _) = decode_asset(a)?;
        bake_decoded(&decoded, &BakeOptions::default())
    }

    #[test]
    fn values_are_checked_whether_baked_or_kept() {
        for interpolation in ["LINEAR", "STEP", "CUBICSPLINE"] {
            let ok = asset(interpolation, 2.0);
            if interpolation == "CUBICSPLINE" {
                // Two keys of CUBICSPLINE need six values: this one is refused for its count.
                assert!(bake_asset(&ok).is_err());
                continue;
            }
            let baked = bake_asset(&ok).unwrap();
            assert_eq!(baked.stats.channels + baked.stats.kept, 1);
            let bad = asset(interpolation, f32::NAN);
            let e = bake_asset(&bad).unwrap_err();
            assert_eq!(
                e.place, "animations[0].samplers[0].output",
                "{interpolation}"
            );
            assert!(e.message.contains("not a finite number"), "{}", e.message);
        }
    }
}
