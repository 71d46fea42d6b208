//! `bake --reduce`: each track sampled into memory of its own, reduced (`crate::reduce`),
//! and the kept samples assembled in document order, with the warning for spans the grid
//! itself cannot hold within the bound.

use rayon::prelude::*;

use crate::error::{Code, Result, Warning};
use crate::grid::Grid;
use crate::options::{BakeOptions, Tolerance};
use crate::reduce::{reduce_track, Reduced};
use crate::samples::Samples;
use crate::track::Track;

use super::plan::Plan;
use super::{sample_track, skeleton, AnimMeta, Baked};

/// Track `track` sampled on `g` into memory of its own, then reduced within `tol`; the
/// sampling's warnings, and one when some span of the grid itself exceeds the bound.
pub(super) fn reduce_sampled(
    track: &Track,
    g: &Grid,
    opts: &BakeOptions,
    tol: &Tolerance,
) -> Result<(Reduced, Vec<Warning>)> {
    let width = crate::spline::grid_width(track);
    let mut dense = vec![0f32; g.eval.len().saturating_mul(width)];
    let mut warnings = sample_track(track, g, opts, &mut dense)?;
    let quantize = crate::reduce::quantizes(track, &opts.quantize);
    let r = reduce_track(track, &opts.spline, tol, &g.times, &dense, quantize)?;
    if r.unmet > 0 {
        warnings.push(Warning::new(
            Code::ReduceBoundUnmet,
            track.place(),
            format!(
                "--reduce: {} of {} spans between neighbouring samples at {} fps stray further \
                 than the bound ({}) from the curve and are kept as they are; raise --fps",
                r.unmet,
                g.times.len().saturating_sub(1),
                opts.fps,
                crate::reduce::bound_for(track, tol)
            ),
        ));
    }
    Ok((r, warnings))
}

/// Reduces track `ti` of animation `ai` on a grid.
pub(super) type ReduceFn<'s> =
    dyn Fn(usize, usize, &Grid) -> Result<(Reduced, Vec<Warning>)> + Sync + 's;

/// Bake `plan` of `anims` with `--reduce`: each job sampled and reduced by `reduce`, in
/// parallel on the current rayon pool, the result assembled in document order. A constant
/// track is one key where its animation has a track that is not constant (which spans the
/// clip), else two, at the clip's ends.
pub(super) fn bake_reduced(
    anims: &[AnimMeta],
    plan: &Plan<'_>,
    reduce: &ReduceFn<'_>,
) -> Result<Baked> {
    let results: Vec<Result<(Reduced, Vec<Warning>)>> = plan
        .jobs
        .par_iter()
        .map(|&(ai, ti, track)| {
            let g = plan.grid(ai, track)?;
            reduce(ai, ti, g)
        })
        .collect();
    let mut reduced = Vec::with_capacity(results.len());
    let mut warnings = Vec::new();
    for r in results {
        let (r, w) = r?;
        warnings.extend(w);
        reduced.push(r);
    }
    let values: Vec<Samples> = reduced
        .iter_mut()
        .map(|r| Samples::from(std::mem::take(&mut r.values)))
        .collect();
    let mut baked = skeleton(anims, plan, values);
    baked.warnings.extend(warnings);
    let mut reduced = reduced.into_iter();
    let mut kept = 0usize;
    for anim in &mut baked.animations {
        let mine: Vec<Reduced> = reduced.by_ref().take(anim.samplers.len()).collect();
        let spans = mine.iter().any(|r| !r.constant);
        for (s, r) in anim.samplers.iter_mut().zip(mine) {
            let mut times = r.times;
            if r.constant && spans {
                times.truncate(1);
                s.values = Samples::from(s.values.get(..s.width).unwrap_or_default().to_vec());
            }
            kept += times.len();
            s.times = Some(times);
            s.quantized = r.quantized;
        }
    }
    baked.stats.reduced = Some(kept);
    Ok(baked)
}
