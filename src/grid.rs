//! The per-animation sample grid (SPLINES.md "The sample grid").
//!
//! Times `T0 + k / fps` for `k = 0, 1, …` while `< T1 - 0.01 / fps`, then `T1` itself; each
//! computed in f64 and rounded to f32, and the curves are evaluated at the rounded times
//! (widened back to f64). A time that rounds to the one before it is dropped, with a
//! warning. The sample count is worked out, and refused over [`MAX_GRID_SAMPLES`], before
//! anything is allocated.
//!
//! It also owns the rule of `--fps source` ([`source_rate`]): which rate, if any, puts every
//! key of an animation on its grid.

use crate::error::{Code, Error, Result, Warning};
use crate::options::{Fps, FALLBACK_FPS};

/// Sample times of one animation.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The rate the grid was built at.
    pub fps: f64,
    /// The stored times (f32), strictly increasing.
    pub times: Vec<f32>,
    /// The same times widened to f64: where the curves are evaluated.
    pub eval: Vec<f64>,
    /// Warnings (times dropped because they collide after f32 rounding), with an empty
    /// place: the caller knows which animation the grid is for.
    pub warnings: Vec<Warning>,
}

/// The number of samples [`grid`] would compute from `t0` to `t1` at `fps` (an upper bound of
/// its length: times that collide after f32 rounding are dropped), without allocating; the
/// same errors as [`grid`]. Lets a caller check a whole document's size before any grid exists.
pub fn grid_len(t0: f64, t1: f64, fps: f64) -> Result<usize> {
    crate::options::check_fps(fps)?;
    if !(t0.is_finite() && t1.is_finite()) || t1 < t0 {
        return Err(Error::new(
            Code::TimeRangeInvalid,
            "",
            format!("the animation's time range {t0}..{t1} is not a finite, ordered range"),
        ));
    }
    let total = regular_count(t0, t1, fps).saturating_add(1);
    if total > MAX_GRID_SAMPLES as u64 {
        return Err(Error::new(
            Code::TooManySamples,
            "",
            format!(
                "{total} samples ({t0} s to {t1} s at {fps} fps) are more than the limit of \
                 {MAX_GRID_SAMPLES}; lower --fps"
            ),
        ));
    }
    // total <= MAX_GRID_SAMPLES, so it fits in usize.
    Ok(total as usize)
}

/// The grid from `t0` to `t1` at `fps`. Refuses grids over [`MAX_GRID_SAMPLES`].
///
/// Errors: `Usage` when `fps` is not finite or not in (0, 1000]; `Input` when `t0`/`t1`
/// are not finite or `t1 < t0`; `Limit` (before allocating) when the grid would have more
/// than [`MAX_GRID_SAMPLES`] samples. `t0 == t1` gives one sample.
pub fn grid(t0: f64, t1: f64, fps: f64) -> Result<Grid> {
    let cap = grid_len(t0, t1, fps)?;
    let regular = cap.saturating_sub(1) as u64;
    let mut times: Vec<f32> = Vec::with_capacity(cap);
    let mut dropped = 0usize;
    let mut push = |t: f32| match times.last() {
        Some(&prev) if t <= prev => dropped += 1,
        _ => times.push(t),
    };
    for k in 0..regular {
        push((t0 + k as f64 / fps) as f32);
    }
    push(t1 as f32);
    let eval: Vec<f64> = times.iter().map(|&t| f64::from(t)).collect();
    let mut warnings = Vec::new();
    if dropped > 0 {
        warnings.push(Warning::new(
            Code::SampleTimesCollide,
            "",
            format!("{dropped} sample times collide after f32 rounding at {fps} fps; dropped"),
        ));
    }
    Ok(Grid {
        fps,
        times,
        eval,
        warnings,
    })
}

/// The number of `k >= 0` with `t0 + k / fps < t1 - 0.01 / fps`, each computed exactly as the
/// grid computes it. Saturates (far above the limit) for absurd spans.
fn regular_count(t0: f64, t1: f64, fps: f64) -> u64 {
    let end = t1 - 0.01 / fps;
    let below = |k: u64| t0 + k as f64 / fps < end;
    if !below(0) {
        return 0;
    }
    let estimate = ((end - t0) * fps).ceil();
    if estimate.is_nan() || estimate >= 1e15 {
        return u64::MAX / 2;
    }
    // The estimate is within a step or two of the answer; settle it with the exact test.
    let mut k = estimate.max(1.0) as u64;
    while below(k) {
        k += 1;
    }
    while k > 1 && !below(k - 1) {
        k -= 1;
    }
    k
}

/// The largest number of samples one animation's grid may have.
pub const MAX_GRID_SAMPLES: usize = 100_000_000;

/// How far a key time may lie from its grid time and still count as on the grid: this many
/// f32 rounding steps (ULPs) at the larger of the key time and `T0`, or [`KEY_RATE_FRAME`]
/// of a frame, whichever is more.
pub const KEY_RATE_ULPS: f64 = 4.0;

/// The share of a frame (`1 / fps`) a key time may lie from its grid time and still count
/// as on the grid: exporters that print times to 6 significant digits or sum frame steps in
/// f32 put 24 and 30 fps keys 10 to 30 f32 steps off the grid, about 1e-4 of a frame.
pub const KEY_RATE_FRAME: f64 = 1e-3;

/// How far a key at `t` may be from its time on a grid from `t0` at `fps` (see
/// [`KEY_RATE_ULPS`] and [`KEY_RATE_FRAME`]).
fn key_tolerance(t: f64, t0: f64, fps: f64) -> f64 {
    (KEY_RATE_ULPS * f32_ulp(t.abs().max(t0.abs()))).max(KEY_RATE_FRAME / fps)
}

/// What [`source_rate`] found for one animation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SourceRate {
    /// Every key lies on `T0 + k / fps` (within [`KEY_RATE_ULPS`]); the lowest such rate.
    Regular(f64),
    /// Fewer than two distinct times: any rate puts every key on the grid.
    Single,
    /// No rate in (0, [`MAX_SOURCE_FPS`]] puts every key on one grid.
    Irregular,
}

/// The highest rate [`source_rate`] considers (the highest `--fps`).
pub const MAX_SOURCE_FPS: f64 = 1000.0;

/// Where an animation's grid rate came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RateOrigin {
    /// `--fps RATE`: the same for every animation.
    #[default]
    Fixed,
    /// `--fps source`: the animation's own key rate ([`SourceRate::Regular`]), or any rate
    /// when its keys are at one time ([`SourceRate::Single`], then [`FALLBACK_FPS`]).
    Source,
    /// `--fps source` on keys on no regular grid: [`FALLBACK_FPS`], with a warning.
    Fallback,
}

impl RateOrigin {
    /// `fixed`, `source` or `fallback`, as in the JSON reports.
    pub fn name(self) -> &'static str {
        match self {
            RateOrigin::Fixed => "fixed",
            RateOrigin::Source => "source",
            RateOrigin::Fallback => "fallback",
        }
    }
}

/// The rate of one animation's grid and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridRate {
    /// Samples per second, in (0, 1000] (never NaN).
    pub fps: f64,
    /// Where it came from.
    pub origin: RateOrigin,
}

// `fps` is checked finite before a GridRate exists, so equality is total.
impl Eq for GridRate {}

impl Default for GridRate {
    fn default() -> Self {
        GridRate {
            fps: FALLBACK_FPS,
            origin: RateOrigin::Fixed,
        }
    }
}

/// The grid rate of an animation starting at `t0` under `fps`: the rate itself, or with
/// [`Fps::Source`] [`source_rate`] of the key times `times()` gives (called only then:
/// the times of the keys that must be samples, the baked tracks'), with a
/// `NO_REGULAR_KEY_RATE` warning (place empty: the caller knows the animation) where it
/// falls back to [`FALLBACK_FPS`]. A fixed rate is taken as it is ([`grid`] checks it).
/// The third part is the key times the grid is to take ([`snap_to_keys`]): those of a
/// [`RateOrigin::Source`] rate, none otherwise.
pub fn animation_rate(
    fps: Fps,
    t0: f64,
    times: impl FnOnce() -> Result<Vec<f64>>,
) -> Result<(GridRate, Option<Warning>, Vec<f64>)> {
    let rate = |fps, origin| GridRate { fps, origin };
    let times = match fps {
        Fps::Rate(r) => return Ok((rate(r, RateOrigin::Fixed), None, Vec::new())),
        Fps::Source => times()?,
    };
    Ok(match source_rate(t0, &times) {
        SourceRate::Regular(r) => (rate(r, RateOrigin::Source), None, times),
        SourceRate::Single => (rate(FALLBACK_FPS, RateOrigin::Source), None, times),
        SourceRate::Irregular => (
            rate(FALLBACK_FPS, RateOrigin::Fallback),
            Some(Warning::new(
                Code::NoRegularKeyRate,
                "",
                format!(
                    "--fps source: the keys lie on no regular grid (within {KEY_RATE_ULPS} \
                         f32 steps, up to {MAX_SOURCE_FPS} fps); baked at {FALLBACK_FPS} fps"
                ),
            )),
            Vec::new(),
        ),
    })
}

/// With `--fps source`: each grid time that stands for a key of `keys` (within the
/// tolerance of [`source_rate`]) becomes that key's own time, so every key of a regular
/// source is a sample exactly, not a few f32 steps beside one. Times stay strictly
/// increasing (a key is never moved past a neighbour); keys off the grid are left alone.
pub fn snap_to_keys(g: &mut Grid, t0: f64, keys: &[f64]) {
    let fps = g.fps;
    for &t in keys {
        let k = ((t - t0) * fps).round();
        if !(k >= 0.0 && k < g.times.len() as f64) {
            continue;
        }
        let k = k as usize;
        let key = t as f32;
        let Some(&at) = g.times.get(k) else { continue };
        let before = k.checked_sub(1).and_then(|i| g.times.get(i)).copied();
        let after = g.times.get(k + 1).copied();
        let fits = (f64::from(at) - t).abs() <= key_tolerance(t, t0, fps)
            && before.is_none_or(|b| b < key)
            && after.is_none_or(|a| key < a);
        if fits {
            if let (Some(s), Some(e)) = (g.times.get_mut(k), g.eval.get_mut(k)) {
                *s = key;
                *e = f64::from(key);
            }
        }
    }
}

/// The f32 rounding step at `x` (the gap to the next f32 away from zero), at least the
/// smallest normal step.
fn f32_ulp(x: f64) -> f64 {
    let a = (x.abs() as f32).max(f32::MIN_POSITIVE);
    let next = f32::from_bits(a.to_bits().saturating_add(1));
    f64::from(next) - f64::from(a)
}

/// The rate of the regular grid `t0 + k / fps` that every time of `times` lies on, for
/// `--fps source`. `t0` is the grid's start (the animation's earliest key, of any track); it
/// is always on the grid. `times` are the keys that must be samples, in any order.
///
/// A time `t` lies on the grid when `|t - (t0 + k / fps)| <= max(KEY_RATE_ULPS ·
/// ulp_f32(max(|t|, |t0|)), KEY_RATE_FRAME / fps)` for a whole `k`: the keys were written as
/// f32, so a grid rate is only ever known to that rounding, and exporters round more. The
/// rate is the lowest that works (keys at every other frame of 24 fps give 12), found from
/// the smallest gap `d` between distinct times: `m / d` for `m = 1, 2, …` up to
/// [`MAX_SOURCE_FPS`], each fitted by least squares to all the keys, then tried as the
/// simplest nearby rate (`n / q` for `q` up to 12, then NTSC `n · 1000 / 1001`: 23.976,
/// 29.97, 59.94) before the fitted value itself, so an exporter's 24 comes back as exactly 24.
/// [`snap_to_keys`] then makes each key's own time the sample.
pub fn source_rate(t0: f64, times: &[f64]) -> SourceRate {
    let mut ts: Vec<f64> = times.iter().copied().filter(|t| t.is_finite()).collect();
    ts.push(t0);
    // Equal under `total_cmp` is equal bits: an unstable sort gives the same list.
    ts.sort_unstable_by(f64::total_cmp);
    ts.dedup();
    let gap = ts
        .windows(2)
        .filter_map(|w| match w {
            [a, b] => Some(b - a),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    if ts.len() < 2 || !(gap.is_finite() && gap > 0.0) {
        return SourceRate::Single;
    }
    let on_grid = |fps: f64| {
        fps.is_finite()
            && fps > 0.0
            && fps <= MAX_SOURCE_FPS
            && ts.iter().all(|&t| {
                let k = ((t - t0) * fps).round();
                (t - (t0 + k / fps)).abs() <= key_tolerance(t, t0, fps)
            })
    };
    let mut m = 1.0f64;
    // The smallest gap is itself off by up to a tolerance at each end: a guess a little
    // past the highest rate may still fit to it.
    let far = ts.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    let slack = 2.0 * key_tolerance(far, t0, MAX_SOURCE_FPS);
    while m / (gap + slack) <= MAX_SOURCE_FPS {
        let guess = m / gap;
        // Least squares of t - t0 = k · h over every key, with k from the guess.
        let (mut kt, mut kk) = (0.0f64, 0.0f64);
        for &t in &ts {
            let k = ((t - t0) * guess).round();
            kt += k * (t - t0);
            kk += k * k;
        }
        let fitted = if kt > 0.0 { kk / kt } else { guess };
        // The simplest rate that fits: whole, a fraction of a small whole (2.4 = 12 / 5),
        // NTSC, else the fitted value.
        let simple = (1..=12).map(|q| (fitted * f64::from(q)).round() / f64::from(q));
        let ntsc = (fitted * 1.001).round() * 1000.0 / 1001.0;
        if let Some(fps) = simple.chain([ntsc, fitted]).find(|&f| on_grid(f)) {
            return SourceRate::Regular(fps);
        }
        m += 1.0;
    }
    SourceRate::Irregular
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_exactly_at_t1_and_skips_a_near_duplicate() {
        let g = grid(0.0, 1.0, 30.0).unwrap();
        assert_eq!(g.times.len(), 31);
        assert_eq!(g.times.last(), Some(&1.0));
        assert_eq!(g.eval.len(), 31);
        // T1 just past a grid point (within 0.01 / fps): the grid point is left out.
        let g = grid(0.0, 1.0 + 0.001 / 30.0, 30.0).unwrap();
        assert_eq!(g.times.len(), 31);
        assert!(g.times.windows(2).all(|w| w[0] < w[1]));
        for (a, b) in g.times.iter().zip(&g.eval) {
            assert_eq!(f64::from(*a), *b);
        }
    }

    #[test]
    fn one_sample_when_t0_is_t1() {
        let g = grid(0.5, 0.5, 30.0).unwrap();
        assert_eq!(g.times, vec![0.5]);
        assert_eq!(g.eval, vec![0.5]);
    }

    #[test]
    fn fps_is_checked() {
        for fps in [0.0, -1.0, 1000.5, f64::NAN, f64::INFINITY] {
            let e = grid(0.0, 1.0, fps).unwrap_err();
            assert_eq!(e.kind, crate::error::ErrorKind::Usage, "{fps}");
        }
        assert!(grid(0.0, 1.0, 1000.0).is_ok());
        assert!(grid(1.0, 0.0, 30.0).is_err());
        assert!(grid(f64::NAN, 1.0, 30.0).is_err());
    }

    #[test]
    fn huge_grids_are_refused_before_allocating() {
        let e = grid(0.0, 1e9, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
        let e = grid(0.0, 1e300, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
        // Exactly at the limit is fine in count (not allocated here): 100 000 s at 1000 fps
        // is 100 000 001 samples, one over.
        let e = grid(0.0, 100_000.0, 1000.0).unwrap_err();
        assert_eq!(e.kind, crate::error::ErrorKind::Limit);
    }

    /// `n` keys at `fps` from `t0`, each rounded to f32 as an exporter stores it.
    fn keys(t0: f64, fps: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| f64::from((t0 + k as f64 / fps) as f32))
            .collect()
    }

    #[test]
    fn source_rate_finds_whole_ntsc_and_sparse_rates() {
        for fps in [24.0, 25.0, 30.0, 60.0, 120.0] {
            assert_eq!(
                source_rate(0.0, &keys(0.0, fps, 200)),
                SourceRate::Regular(fps)
            );
        }
        // Not at 0, and far enough out that f32 steps are coarse.
        let t0 = f64::from(1000.25f32);
        assert_eq!(
            source_rate(t0, &keys(t0, 24.0, 100)),
            SourceRate::Regular(24.0)
        );
        let ntsc = 30_000.0 / 1001.0;
        assert_eq!(
            source_rate(0.0, &keys(0.0, ntsc, 300)),
            SourceRate::Regular(ntsc)
        );
        // A rate that is neither whole nor NTSC, found as fitted.
        let SourceRate::Regular(r) = source_rate(0.0, &keys(0.0, 7.3, 50)) else {
            panic!("7.3 fps is regular");
        };
        assert!((r - 7.3).abs() < 1e-9, "{r}");
        // Every other frame of 24 fps, with one odd frame: 24 (the gaps are 1 and 2 frames).
        let mut k = keys(0.0, 12.0, 20);
        assert_eq!(source_rate(0.0, &k), SourceRate::Regular(12.0));
        k.push(f64::from((7.0 / 24.0) as f32));
        assert_eq!(source_rate(0.0, &k), SourceRate::Regular(24.0));
        // Keys of two tracks at 2/30 and 3/30 apart: 30 (a common grid, not either's own).
        let mut two = keys(0.0, 15.0, 10);
        two.extend(keys(0.0, 10.0, 7));
        assert_eq!(source_rate(0.0, &two), SourceRate::Regular(30.0));
    }

    #[test]
    fn source_rate_refuses_what_is_off_the_grid() {
        // One key off by 1 % of a frame: beyond the tolerance, and no rate up to 1000 fits.
        let mut k = keys(0.0, 24.0, 48);
        let t = k[30];
        k[30] = t + 0.01 / 24.0;
        assert_eq!(source_rate(0.0, &k), SourceRate::Irregular);
        // ... and by 0.05 %: still on it.
        k[30] = t + 0.0005 / 24.0;
        assert_eq!(source_rate(0.0, &k), SourceRate::Regular(24.0));
        // Far from 0, f32 steps rule: at 100 s a step is 7.6 µs, beyond 1e-3 of a frame
        // at 1000 fps, and a key 3 steps off is still on the grid.
        let far = f64::from(100.0f32);
        let mut k = keys(far, 1000.0, 10);
        k[5] += 3.0 * f32_ulp(far);
        assert_eq!(source_rate(far, &k), SourceRate::Regular(1000.0));
        // Irrational spacing.
        let odd: Vec<f64> = (0..20).map(|i| (i as f64).sqrt()).collect();
        assert_eq!(source_rate(0.0, &odd), SourceRate::Irregular);
        // A grid of 1/2000 s is above the highest rate.
        assert_eq!(
            source_rate(0.0, &keys(0.0, 2000.0, 10)),
            SourceRate::Irregular
        );
        assert_eq!(source_rate(0.5, &[0.5, 0.5]), SourceRate::Single);
        assert_eq!(source_rate(0.5, &[]), SourceRate::Single);
    }

    #[test]
    fn a_source_rate_grid_has_every_key_as_a_sample() {
        for (t0, fps) in [(0.0, 24.0), (f64::from(3.1f32), 30_000.0 / 1001.0)] {
            let k = keys(t0, fps, 97);
            let SourceRate::Regular(r) = source_rate(t0, &k) else {
                panic!("{fps} is regular");
            };
            let mut g = grid(t0, k[96], r).unwrap();
            assert_eq!(g.times.len(), 97);
            for (a, b) in g.times.iter().zip(&k) {
                assert!(
                    (f64::from(*a) - b).abs() <= KEY_RATE_ULPS * f32_ulp(*b),
                    "{a} {b}"
                );
            }
            snap_to_keys(&mut g, t0, &k);
            for (a, b) in g.times.iter().zip(&k) {
                assert_eq!(f64::from(*a), *b);
            }
        }
        // Keys printed to 6 significant digits (as CesiumMan's): 24 fps, and every key a
        // sample after snapping.
        let k: Vec<f64> = (0..49)
            .map(|i| {
                let t: f64 = format!("{:.6}", i as f64 / 24.0).parse().unwrap();
                f64::from(t as f32)
            })
            .collect();
        assert_eq!(source_rate(0.0, &k), SourceRate::Regular(24.0));
        let mut g = grid(0.0, k[48], 24.0).unwrap();
        snap_to_keys(&mut g, 0.0, &k);
        for (a, b) in g.times.iter().zip(&k) {
            assert_eq!(f64::from(*a), *b);
        }
    }

    #[test]
    fn collisions_after_rounding_are_dropped_with_a_warning() {
        // Near 1e6 s, f32 steps are 0.0625 s: 1000 fps collides.
        let g = grid(1.0e6, 1.0e6 + 0.5, 1000.0).unwrap();
        assert!(g.times.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(g.times.len(), 9);
        assert_eq!(g.warnings.len(), 1);
        assert!(g.warnings[0]
            .message
            .contains("collide after f32 rounding at 1000 fps"));
    }
}
