//! Baking: every channel of an animation sampled on one grid, in parallel, deterministically.

/// One animation after the bake.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedAnimation {
    /// Index in `animations`.
    pub index: usize,
    /// The shared sample times (the new input accessor), strictly increasing.
    pub times: Vec<f32>,
    /// The samplers that were baked; samplers not listed (STEP, pointer channels, unused
    /// samplers) are kept as they are.
    pub samplers: Vec<BakedSampler>,
}

/// One baked sampler: LINEAR, float32 outputs on the animation's shared times.
#[derive(Debug, Clone, PartialEq)]
pub struct BakedSampler {
    /// Index in `animations[a].samplers`.
    pub sampler: usize,
    /// The accessor type of the output: `VEC3`, `VEC4` or `SCALAR` (weights).
    pub accessor_type: &'static str,
    /// Components per sample time (3, 4, or the morph-target count for weights).
    pub width: usize,
    /// `times.len() * width` floats, sample-major.
    pub values: Vec<f32>,
}

use rayon::prelude::*;

use crate::error::{Result, Warning};
use crate::grid::{grid, grid_len, Grid};
use crate::options::BakeOptions;
use crate::spline::curve;
use crate::track::{AnimationSet, Interpolation, TargetPath, Track};

/// Counts of one bake, for the summary line and JSON reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BakeStats {
    /// Animations that had at least one sampler baked.
    pub animations: usize,
    /// Samplers baked (LINEAR and CUBICSPLINE node channels).
    pub channels: usize,
    /// Samplers passed through unchanged (STEP, KHR_animation_pointer).
    pub kept: usize,
    /// Keys of the baked samplers, before.
    pub keys: usize,
    /// Sample times written per baked sampler, summed: the "after" of `keys`.
    pub samples: usize,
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

/// Whether the bake replaces this track's sampler (STEP and pointer targets are carried through).
pub fn is_baked(track: &Track) -> bool {
    !matches!(track.path, TargetPath::Pointer(_)) && track.interpolation != Interpolation::Step
}

/// The output accessor type of a baked track.
fn accessor_type(track: &Track) -> &'static str {
    match track.path {
        TargetPath::Rotation => "VEC4",
        TargetPath::Weights => "SCALAR",
        _ => "VEC3",
    }
}

/// Bake every animation of `set`: one grid per animation (SPLINES.md), every baked sampler
/// sampled on it. Tracks are baked in parallel on the current rayon pool; the result is
/// assembled in document order, so it is the same for any number of threads.
pub fn bake(set: &AnimationSet, opts: &BakeOptions) -> Result<Baked> {
    // The time range of every animation that has anything to bake.
    let ranges: Vec<Option<(f64, f64)>> = set
        .animations
        .iter()
        .map(|anim| {
            if !anim.tracks.iter().any(is_baked) {
                return None;
            }
            let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
            for t in &anim.tracks {
                if let (Some(first), Some(last)) = (t.times.first(), t.times.last()) {
                    t0 = t0.min(*first);
                    t1 = t1.max(*last);
                }
            }
            Some((t0, t1))
        })
        .collect();

    // Refuse before any grid is allocated or sample computed: the output must stay a sane
    // size. Grid lengths are upper bounds (collisions after f32 rounding only drop times).
    let mut out_bytes: u64 = 0;
    for (anim, range) in set.animations.iter().zip(&ranges) {
        let Some((t0, t1)) = *range else { continue };
        let n =
            grid_len(t0, t1, opts.fps).map_err(|e| e.at(&format!("animations[{}]", anim.index)))?;
        let width: u64 = anim
            .tracks
            .iter()
            .filter(|t| is_baked(t))
            .map(|t| t.width as u64)
            .fold(0, u64::saturating_add);
        out_bytes = out_bytes.saturating_add((n as u64).saturating_mul(width.saturating_mul(4)));
    }
    if out_bytes > MAX_BAKED_BYTES {
        return Err(crate::error::Error::limit(
            "animations",
            format!(
                "the bake at {} fps would write {out_bytes} bytes of samples, over the limit of {MAX_BAKED_BYTES} (4 GiB); lower --fps",
                opts.fps
            ),
        ));
    }

    // One grid per animation that has anything to bake.
    let mut grids: Vec<Option<Grid>> = Vec::with_capacity(set.animations.len());
    let mut warnings = Vec::new();
    for (anim, range) in set.animations.iter().zip(&ranges) {
        let Some((t0, t1)) = *range else {
            grids.push(None);
            continue;
        };
        let g = grid(t0, t1, opts.fps).map_err(|e| e.at(&format!("animations[{}]", anim.index)))?;
        for w in &g.warnings {
            warnings.push(Warning::new(
                format!("animations[{}]", anim.index),
                w.to_string(),
            ));
        }
        grids.push(Some(g));
    }

    // Every (animation, track) to bake, flattened so the pool balances across animations.
    let jobs: Vec<(usize, &Track)> = set
        .animations
        .iter()
        .enumerate()
        .filter(|(ai, _)| grids.get(*ai).is_some_and(Option::is_some))
        .flat_map(|(ai, a)| {
            a.tracks
                .iter()
                .filter(|t| is_baked(t))
                .map(move |t| (ai, t))
        })
        .collect();

    let results: Vec<Result<(BakedSampler, Vec<Warning>)>> = jobs
        .par_iter()
        .map(|&(ai, track)| {
            let g = grids.get(ai).and_then(Option::as_ref).ok_or_else(|| {
                crate::error::Error::input(track.place(), "internal: no grid for this animation")
            })?;
            let (c, w) = curve(track, &opts.spline)?;
            let width = c.width();
            let mut values = vec![0f32; g.eval.len() * width];
            c.sample_grid(&g.eval, &mut values);
            // Plain tangents between keys a few ULPs apart can overshoot past f32's range:
            // refuse here, naming the time, rather than write (or hand the writer) infinities.
            if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
                let t = g.times.get(bad / width.max(1)).copied().unwrap_or(f32::NAN);
                return Err(crate::error::Error::input(
                    track.place(),
                    format!(
                        "the curve is not finite in f32 at t = {t} s (keys too close together \
                         overshoot without bound); use --overshoot clamp"
                    ),
                ));
            }
            let sampler = BakedSampler {
                sampler: track.sampler,
                accessor_type: accessor_type(track),
                width,
                values,
            };
            Ok((sampler, w))
        })
        .collect();

    let mut out: Vec<BakedAnimation> = Vec::new();
    let mut per_animation: Vec<AnimationStats> = Vec::new();
    let mut stats = BakeStats::default();
    for (&(ai, track), res) in jobs.iter().zip(results) {
        let (sampler, w) = res?;
        warnings.extend(w);
        let Some(anim) = set.animations.get(ai) else {
            continue;
        };
        if out.last().map(|b| b.index) != Some(anim.index) {
            let times = grids
                .get(ai)
                .and_then(Option::as_ref)
                .map(|g| g.times.clone());
            let times = times.unwrap_or_default();
            per_animation.push(AnimationStats {
                index: anim.index,
                name: anim.name.clone(),
                grid: times.len(),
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
            a.keys += track.len();
        }
        stats.channels += 1;
        stats.keys += track.len();
        if let Some(b) = out.last_mut() {
            stats.samples += b.times.len();
            b.samplers.push(sampler);
        }
    }
    stats.animations = out.len();
    stats.kept = set
        .animations
        .iter()
        .flat_map(|a| a.tracks.iter())
        .filter(|t| !is_baked(t))
        .count();
    Ok(Baked {
        animations: out,
        warnings,
        stats,
        per_animation,
    })
}
