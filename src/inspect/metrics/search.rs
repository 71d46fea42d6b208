//! The bake error of a channel on a whole grid, and the lowest fps that meets a tolerance.
//!
//! A kind's error code ([`IntervalError`]) measures a run of consecutive grid times; this
//! driver owns how the grid is cut into runs and which runs are measured:
//!
//! - [`measure_at`] measures every interval of the grid at one fps (runs of [`RUN`] grid
//!   times, combined in order, so the result is the single pass's, value and place);
//! - [`lowest_fps`] tries every whole fps from 1 upward. An fps fails as soon as one grid
//!   interval's error is measured above the tolerance: first the intervals at the places
//!   where earlier fps failed (their times are kept as hints; [`GridLaw`] finds the interval
//!   of one fps containing a time without building the grid), then the whole grid run by run,
//!   stopping at the first interval above. The runs are visited worst first by the error
//!   profile of [`measure_at`] (the worst error of each of its runs, by time), so that a failing
//!   fps meets its failing interval early; whether an fps passes does not depend on the
//!   order, since every run is measured before it does. The first fps whose whole grid is
//!   within the tolerance is the answer: every lower fps was shown to fail by a measured
//!   interval.

use crate::grid::{grid, grid_len};

use super::MAX_FPS;

/// Grid times per run of [`measure_at`] and of the sweeps of [`lowest_fps`].
pub(super) const RUN: usize = 64;

/// Most hints kept by [`lowest_fps`].
pub(super) const HINTS: usize = 32;

/// A kind's bake error between consecutive grid times.
pub(super) trait IntervalError {
    /// The largest error over the grid intervals between consecutive `times` (a run of one
    /// grid's times, ascending), folded into `worst` (error, time): an interval replaces it
    /// only when its error is strictly larger, so runs folded in order give the single pass's
    /// answer. Intervals that cannot exceed `max(worst.0, skip)` may be left out (the error
    /// code proves it by a bound). `None` when the curve cannot be measured.
    fn run(&self, times: &[f64], worst: (f64, f64), skip: f64) -> Option<(f64, f64)>;
}

/// The bake error on one grid.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Measured {
    /// The largest error (0 when no interval has one).
    pub max_error: f64,
    /// Where it is (the grid's start when no interval has an error).
    pub at_time: f64,
    /// Samples of the grid.
    pub samples: usize,
    /// Where the worst runs' errors are, worst first (at most [`HINTS`]): where a finer grid
    /// most likely fails too.
    pub hot: Vec<f64>,
    /// Every run's first time and worst error, in time order: where another grid's runs are
    /// likely worst ([`lowest_fps`] visits them in this order).
    pub profile: Vec<(f64, f64)>,
}

/// The bake error on the grid of `anim` at `fps`.
pub(super) fn measure_at(e: &impl IntervalError, anim: (f64, f64), fps: f64) -> Option<Measured> {
    let g = grid(anim.0, anim.1, fps).ok()?;
    let mut runs = Vec::new();
    let mut profile = Vec::new();
    let (max_error, at_time) = sweep(e, &g.eval, (0.0, anim.0), &mut runs, &mut profile)?;
    runs.sort_by(|a, b| b.0.total_cmp(&a.0));
    Some(Measured {
        max_error,
        at_time,
        samples: g.eval.len(),
        hot: runs.iter().take(HINTS).map(|r| r.1).collect(),
        profile,
    })
}

/// The first index of each run of `len` grid times: runs of [`RUN`] times, neighbours
/// sharing their end time, the last one ending at the grid's end.
fn run_starts(len: usize) -> impl Iterator<Item = usize> {
    (0..len.saturating_sub(1)).step_by(RUN)
}

/// The run of `eval` starting at index `start` (see [`run_starts`]).
fn run_at(eval: &[f64], start: usize) -> Option<&[f64]> {
    let end = (start + RUN).min(eval.len().checked_sub(1)?);
    eval.get(start..=end)
}

/// Every interval of `eval` (a grid's times) in runs of [`RUN`] times, folded into `worst`;
/// each run's own worst (when above 0) pushed to `runs`, and each run's first time and own
/// worst error to `profile`.
fn sweep(
    e: &impl IntervalError,
    eval: &[f64],
    mut worst: (f64, f64),
    runs: &mut Vec<(f64, f64)>,
    profile: &mut Vec<(f64, f64)>,
) -> Option<(f64, f64)> {
    for start in run_starts(eval.len()) {
        let run = run_at(eval, start)?;
        // The run alone, leaving out what cannot beat the worst so far: the first interval
        // with the largest error stays the one reported, as in one pass.
        let own = e.run(run, (0.0, f64::NAN), worst.0)?;
        if own.0 > 0.0 {
            runs.push(own);
        }
        profile.push((run.first().copied().unwrap_or(f64::NAN), own.0));
        if own.0 > worst.0 {
            worst = own;
        }
    }
    Some(worst)
}

/// Whether every interval of `eval` (a grid's times) is within `tol`: `Ok(())` when it is,
/// else `Err(at)` with where the worst interval measured is. The runs are visited worst
/// first by `profile` (see [`Measured::profile`]; ties and an empty profile in time order)
/// and the first run above `tol` ends the search. `None` when the curve cannot be measured.
fn within(
    e: &impl IntervalError,
    eval: &[f64],
    tol: f64,
    profile: &[(f64, f64)],
) -> Option<Result<(), f64>> {
    // The profile's worst error over the span `[a, b]` of a run (0 for an empty profile).
    let worst_over = |a: f64, b: f64| {
        let first = profile.partition_point(|p| p.0 <= a).saturating_sub(1);
        let last = profile.partition_point(|p| p.0 <= b);
        profile
            .get(first..last.max(first))
            .unwrap_or_default()
            .iter()
            .fold(0.0f64, |m, p| m.max(p.1))
    };
    let mut order: Vec<(f64, usize)> = run_starts(eval.len())
        .filter_map(|start| {
            let run = run_at(eval, start)?;
            let (&a, &b) = (run.first()?, run.last()?);
            Some((worst_over(a, b), start))
        })
        .collect();
    // Stable: equal priorities stay in time order.
    order.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut worst = (0.0, f64::NAN);
    for (_, start) in order {
        let run = run_at(eval, start)?;
        let own = e.run(run, (0.0, f64::NAN), tol.max(worst.0))?;
        if own.0 > worst.0 {
            worst = own;
        }
        if worst.0 > tol {
            return Some(Err(worst.1));
        }
    }
    Some(Ok(()))
}

/// The grid's times at one fps computed one at a time, the way [`grid`] computes them:
/// `T0 + k / fps` rounded to f32 for `k < regular`, then `T1`. [`grid`] keeps the distinct
/// values of this non-decreasing sequence, so two neighbouring values that differ bound one
/// of its intervals.
#[derive(Debug, Clone, Copy)]
pub(super) struct GridLaw {
    t0: f64,
    t1: f64,
    fps: f64,
    regular: u64,
}

impl GridLaw {
    /// The law of `grid(t0, t1, fps)`; `None` where [`grid`] refuses.
    pub(super) fn new(t0: f64, t1: f64, fps: f64) -> Option<Self> {
        let cap = grid_len(t0, t1, fps).ok()?;
        Some(GridLaw {
            t0,
            t1,
            fps,
            regular: cap.saturating_sub(1) as u64,
        })
    }

    /// Time `k` (`k <= regular`), widened back to f64 as the curves are evaluated.
    fn time(&self, k: u64) -> f64 {
        if k < self.regular {
            f64::from((self.t0 + k as f64 / self.fps) as f32)
        } else {
            f64::from(self.t1 as f32)
        }
    }

    /// The grid interval `[a, b]` with `a <= t < b` (the first or last interval for `t`
    /// outside the grid); `None` for a one-sample grid or where rounding makes neighbouring
    /// times collide.
    pub(super) fn interval_at(&self, t: f64) -> Option<[f64; 2]> {
        if self.regular == 0 || !t.is_finite() {
            return None;
        }
        let last = self.regular - 1;
        let guess = ((t - self.t0) * self.fps).floor();
        let mut k = if guess.is_nan() || guess <= 0.0 {
            0
        } else {
            (guess as u64).min(last)
        };
        while k > 0 && self.time(k) > t {
            k -= 1;
        }
        while k < last && self.time(k + 1) <= t {
            k += 1;
        }
        let (a, b) = (self.time(k), self.time(k + 1));
        (a < b).then_some([a, b])
    }
}

/// The lowest whole fps in `1..=MAX_FPS` whose bake error on the grid of `anim` is within
/// `tol`, or `None` (none is, or the curve cannot be measured). `hints`: times where the
/// error is likely largest (e.g. where it is largest at `--fps`); `profile`: the worst
/// error of each run of another grid, by time ([`Measured::profile`]), the order in which
/// the runs of a grid are measured.
///
/// Every fps from 1 up is tried, so the answer is the lowest: each lower fps has a grid
/// interval whose measured error is above `tol`. Only the answer's grid is measured whole; a
/// failing fps usually stops at the first hint.
pub(super) fn lowest_fps(
    e: &impl IntervalError,
    anim: (f64, f64),
    tol: f64,
    mut hints: Vec<f64>,
    profile: &[(f64, f64)],
) -> Option<u32> {
    if tol.is_nan() || tol <= 0.0 {
        let m = measure_at(e, anim, 1.0)?;
        return (m.max_error <= tol).then_some(1);
    }
    hints.truncate(HINTS);
    'fps: for f in 1..=MAX_FPS {
        let fps = f64::from(f);
        let law = GridLaw::new(anim.0, anim.1, fps)?;
        for (n, &t) in hints.iter().enumerate() {
            let Some(ab) = law.interval_at(t) else {
                continue;
            };
            if e.run(&ab, (0.0, anim.0), tol)?.0 > tol {
                // Most recent witness first.
                hints[..=n].rotate_right(1);
                continue 'fps;
            }
        }
        let g = grid(anim.0, anim.1, fps).ok()?;
        let Err(at) = within(e, &g.eval, tol, profile)? else {
            return Some(f);
        };
        if hints.len() == HINTS {
            hints.pop();
        }
        hints.insert(0, at);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_law_finds_every_interval_of_the_grid() {
        for (t0, t1, fps) in [
            (0.0, 1.0, 30.0),
            (0.0008226771606132388, 159.9604949951172, 7.0),
            (0.25, 3.0, 999.0),
            (-1.5, 2.004, 24.0),
            (1e4, 1e4 + 2.0, 1000.0),
        ] {
            let g = grid(t0, t1, fps).unwrap();
            let law = GridLaw::new(t0, t1, fps).unwrap();
            for p in g.eval.windows(2) {
                for t in [p[0], 0.5 * (p[0] + p[1])] {
                    assert_eq!(
                        law.interval_at(t),
                        Some([p[0], p[1]]),
                        "{t0} {t1} {fps} {t}"
                    );
                }
            }
            // Outside the grid: its first and last interval.
            let n = g.eval.len();
            assert_eq!(law.interval_at(t0 - 5.0), Some([g.eval[0], g.eval[1]]));
            assert_eq!(
                law.interval_at(t1 + 5.0),
                Some([g.eval[n - 2], g.eval[n - 1]])
            );
        }
        assert_eq!(GridLaw::new(1.0, 1.0, 30.0).unwrap().interval_at(1.0), None);
    }

    /// An error that is not monotone in the fps: the grid error of a made-up curve whose
    /// error is `1 / fps`, except at a few fps listed as passing or failing.
    struct Table {
        pass: Vec<u32>,
        calls: std::cell::Cell<usize>,
    }

    impl IntervalError for Table {
        fn run(&self, times: &[f64], worst: (f64, f64), _skip: f64) -> Option<(f64, f64)> {
            self.calls
                .set(self.calls.get() + times.len().saturating_sub(1));
            let mut worst = worst;
            for p in times.windows(2) {
                // The fps of this grid, from its spacing.
                let fps = (1.0 / (p[1] - p[0])).round() as u32;
                let err = if self.pass.contains(&fps) { 0.0 } else { 1.0 };
                if err > worst.0 {
                    worst = (err, p[0]);
                }
            }
            Some(worst)
        }
    }

    /// An error above the tolerance only late in the grid (`t >= 16`) and only below 50
    /// fps.
    struct Late {
        calls: std::cell::Cell<usize>,
    }

    impl IntervalError for Late {
        fn run(&self, times: &[f64], worst: (f64, f64), _skip: f64) -> Option<(f64, f64)> {
            self.calls
                .set(self.calls.get() + times.len().saturating_sub(1));
            let mut worst = worst;
            for p in times.windows(2) {
                let fps = (1.0 / (p[1] - p[0])).round();
                let err = if p[0] >= 16.0 && fps < 50.0 { 1.0 } else { 0.0 };
                if err > worst.0 {
                    worst = (err, p[0]);
                }
            }
            Some(worst)
        }
    }

    #[test]
    fn the_profile_orders_the_runs_not_the_answer() {
        let tol = 0.5;
        // The worst of each 2 s, worst late.
        let profile: Vec<(f64, f64)> = (0..10)
            .map(|k| (2.0 * k as f64, if k >= 8 { 1.0 } else { 0.1 }))
            .collect();
        for (fps, passes) in [(30.0, false), (49.0, false), (50.0, true), (60.0, true)] {
            let g = grid(0.0, 20.0, fps).unwrap();
            let (flat, hot) = (Late { calls: 0.into() }, Late { calls: 0.into() });
            let a = within(&flat, &g.eval, tol, &[]).unwrap();
            let b = within(&hot, &g.eval, tol, &profile).unwrap();
            assert_eq!((a.is_ok(), b.is_ok()), (passes, passes), "{fps}");
            if passes {
                // Every run measured either way.
                assert_eq!(hot.calls.get(), flat.calls.get());
            } else {
                // The late runs first: the failure in the first run, not after 16 s of them.
                assert!(b.unwrap_err() >= 16.0);
                assert!(hot.calls.get() <= RUN, "{fps}: {}", hot.calls.get());
                assert!(flat.calls.get() > 4 * RUN, "{fps}: {}", flat.calls.get());
            }
        }
        let late = Late { calls: 0.into() };
        assert_eq!(
            lowest_fps(&late, (0.0, 20.0), tol, vec![], &profile),
            Some(50)
        );
    }

    #[test]
    fn the_lowest_passing_fps_is_found_even_between_failures() {
        let t = Table {
            pass: vec![71, 90],
            calls: 0.into(),
        };
        assert_eq!(lowest_fps(&t, (0.0, 1.0), 0.5, vec![0.3], &[]), Some(71));
        let none = Table {
            pass: vec![],
            calls: 0.into(),
        };
        assert_eq!(lowest_fps(&none, (0.0, 1.0), 0.5, vec![0.3], &[]), None);
        // Every failing fps stopped at its hint: about one interval each, plus the
        // sweeps of the fps that passed... here none did.
        assert!(
            none.calls.get() < 2 * MAX_FPS as usize,
            "{}",
            none.calls.get()
        );
    }
}
