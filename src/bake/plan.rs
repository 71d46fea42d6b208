//! The plan of a bake, made before any sample is computed: each animation's rate and grid
//! (with `--fps source`, its keys' own), the size check that refuses an output too large,
//! and the tracks to bake in document order with the floats each will write.

use crate::error::{Code, Result, Warning};
use crate::grid::{animation_rate, grid, grid_len, snap_to_keys, Grid, GridRate};
use crate::options::BakeOptions;

use super::{AnimMeta, TrackMeta, MAX_BAKED_BYTES};

/// What a bake will do before any sample is computed: one grid per animation, the
/// tracks to bake in document order, and the floats each will write.
pub(super) struct Plan<'m> {
    /// Each animation's grid (`None` where it has nothing to bake).
    pub(super) grids: Vec<Option<Grid>>,
    /// Each animation's grid rate.
    pub(super) rates: Vec<GridRate>,
    /// `(animation, track, meta)` of every baked track, in document order.
    pub(super) jobs: Vec<(usize, usize, &'m TrackMeta)>,
    /// `grid × width` floats per job.
    pub(super) lens: Vec<usize>,
    /// The grids' warnings.
    pub(super) warnings: Vec<Warning>,
}

impl Plan<'_> {
    /// The grid of animation `ai`, which every baked track of it has (an internal error
    /// naming `track`'s sampler if not).
    pub(super) fn grid(&self, ai: usize, track: &TrackMeta) -> Result<&Grid> {
        self.grids.get(ai).and_then(Option::as_ref).ok_or_else(|| {
            crate::error::Error::new(
                Code::Internal,
                format!(
                    "animations[{}].samplers[{}]",
                    track.animation, track.sampler
                ),
                "internal: no grid for this animation",
            )
        })
    }
}

/// The key times of animation `ai`'s baked tracks (what `--fps source` must put on the grid).
pub(super) type TimesFn<'s> = dyn Fn(usize) -> Result<Vec<f64>> + 's;

/// The [`Plan`] of baking `anims`: the grids, with every size check made; `times_of` is
/// asked for an animation's key times only with `--fps source`.
pub(super) fn plan_core<'m>(
    anims: &'m [AnimMeta],
    opts: &BakeOptions,
    times_of: &TimesFn<'_>,
) -> Result<Plan<'m>> {
    // The time range of every animation that has anything to bake.
    let ranges: Vec<Option<(f64, f64)>> = anims
        .iter()
        .map(|anim| {
            if !anim.tracks.iter().any(|t| t.baked) {
                return None;
            }
            let (mut t0, mut t1) = (f64::INFINITY, f64::NEG_INFINITY);
            for t in &anim.tracks {
                if let (Some(first), Some(last)) = (t.first, t.last) {
                    t0 = t0.min(first);
                    t1 = t1.max(last);
                }
            }
            Some((t0, t1))
        })
        .collect();

    // Each animation's rate: --fps, or with --fps source its keys' own (and the key times,
    // which its grid then takes as they are: grid::snap_to_keys).
    let mut warnings = Vec::new();
    let mut rates: Vec<GridRate> = Vec::with_capacity(anims.len());
    let mut keys: Vec<Vec<f64>> = Vec::with_capacity(anims.len());
    for (ai, (anim, range)) in anims.iter().zip(&ranges).enumerate() {
        let (rate, w, times) = if let Some((t0, _)) = *range {
            animation_rate(opts.fps, t0, || times_of(ai))?
        } else {
            (GridRate::default(), None, Vec::new())
        };
        warnings.extend(w.map(|w| w.at(&format!("animations[{}]", anim.index))));
        rates.push(rate);
        keys.push(times);
    }

    // Refuse before any grid is allocated or sample computed: the output must stay a sane
    // size. Grid lengths are upper bounds (collisions after f32 rounding only drop times).
    let mut out_bytes: u64 = 0;
    for ((anim, range), rate) in anims.iter().zip(&ranges).zip(&rates) {
        let Some((t0, t1)) = *range else { continue };
        let n =
            grid_len(t0, t1, rate.fps).map_err(|e| e.at(&format!("animations[{}]", anim.index)))?;
        let width: u64 = anim
            .tracks
            .iter()
            .filter(|t| t.baked)
            .map(|t| t.width as u64)
            .fold(0, u64::saturating_add);
        out_bytes = out_bytes.saturating_add((n as u64).saturating_mul(width.saturating_mul(4)));
        if opts.reduce.is_some() && width > 0 {
            crate::reduce::check_grid_len(
                n,
                Some(rate.fps),
                &format!("animations[{}]", anim.index),
            )?;
        }
    }
    if out_bytes > MAX_BAKED_BYTES {
        return Err(crate::error::Error::new(Code::TooManySamples,
            "animations",
            format!(
                "the bake at {} fps would write {out_bytes} bytes of samples, over the limit of {MAX_BAKED_BYTES} (4 GiB); lower --fps",
                opts.fps
            ),
        ));
    }

    // One grid per animation that has anything to bake.
    let mut grids: Vec<Option<Grid>> = Vec::with_capacity(anims.len());
    for (((anim, range), rate), keys) in anims.iter().zip(&ranges).zip(&rates).zip(&keys) {
        let Some((t0, t1)) = *range else {
            grids.push(None);
            continue;
        };
        let mut g =
            grid(t0, t1, rate.fps).map_err(|e| e.at(&format!("animations[{}]", anim.index)))?;
        snap_to_keys(&mut g, t0, keys);
        for w in &g.warnings {
            warnings.push(w.clone().at(&format!("animations[{}]", anim.index)));
        }
        grids.push(Some(g));
    }

    // Every (animation, track) to bake, flattened so the pool balances across animations.
    let jobs: Vec<(usize, usize, &TrackMeta)> = anims
        .iter()
        .enumerate()
        .filter(|(ai, _)| grids.get(*ai).is_some_and(Option::is_some))
        .flat_map(|(ai, a)| {
            a.tracks
                .iter()
                .enumerate()
                .filter(|(_, t)| t.baked)
                .map(move |(ti, t)| (ai, ti, t))
        })
        .collect();

    let lens: Vec<usize> = jobs
        .iter()
        .map(|&(ai, _, t)| {
            let n = grids
                .get(ai)
                .and_then(Option::as_ref)
                .map_or(0, |g| g.eval.len());
            n.saturating_mul(t.width)
        })
        .collect();
    Ok(Plan {
        grids,
        rates,
        jobs,
        lens,
        warnings,
    })
}
