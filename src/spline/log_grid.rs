//! Bulk sampling of the log rotation spline (`--rotation log`): the bake's inner loop.
//!
//! Samples go in blocks of [`BLOCK`]: each lane's segment is found by a forward walk, the
//! block is evaluated level by level across the lanes in structure-of-arrays form
//! ([`lanes`]), in an AVX2 copy where the CPU has it. Every lane does the operations of
//! [`RotationSpline`]'s scalar evaluation, so the results are the same bits as
//! `sample_clamped`.
//!
//! The segments come from a [`Segments`] source: a built spline's stored segments
//! ([`built_f32`], [`built_f64`]), or, for the one-pass bake ([`log_grid`]), each segment
//! built when the grid first reaches it into a buffer of one block, so a track's 330 bytes
//! per segment are never stored or read back from memory.

use super::lanes::{self, Lanes, BLOCK};
use super::locate::{At, Walk};
use super::quat::Quat;
use super::rotation::{quat_at, LogRates, LogSegment};
use crate::error::Result;
use crate::options::{Ends, Overshoot};

#[cfg(doc)]
use super::rotation::RotationSpline;

/// Where the block sampler gets the segment of each lane.
trait Segments {
    /// The segment of each lane, `idx[l]` (`None`: the lane's result is replaced, any
    /// segment will do).
    fn gather(&mut self, idx: &[Option<usize>; BLOCK]) -> [&LogSegment; BLOCK];
}

/// A built spline's segments.
struct Stored<'a>(&'a [LogSegment]);

impl Segments for Stored<'_> {
    #[inline(always)]
    fn gather(&mut self, idx: &[Option<usize>; BLOCK]) -> [&LogSegment; BLOCK] {
        let segs = self.0;
        std::array::from_fn(|l| {
            idx[l]
                .and_then(|i| segs.get(i))
                .unwrap_or(&LogSegment::ZERO)
        })
    }
}

/// Slot of [`OnDemand::buf`] that carries the last segment of a block into the next.
const CARRY: usize = BLOCK;

/// Segments built from the rates as the lanes need them: one per run of lanes in the same
/// segment, the last one carried to the next block.
struct OnDemand<'a> {
    times: &'a [f64],
    rates: &'a LogRates,
    buf: [LogSegment; BLOCK + 1],
    /// The last segment used, and its slot (moved to the carry slot by the next block).
    carried: Option<(usize, usize)>,
}

impl Segments for OnDemand<'_> {
    #[inline(always)]
    fn gather(&mut self, idx: &[Option<usize>; BLOCK]) -> [&LogSegment; BLOCK] {
        // The previous block's last segment moves to the carry slot now that none of
        // its lanes can still be looking at it.
        if let Some((i, ls)) = self.carried {
            if ls != CARRY {
                self.buf[CARRY] = self.buf[ls];
            }
            self.carried = Some((i, CARRY));
        }
        let mut slot = [CARRY; BLOCK];
        // The last (segment, slot) a lane used.
        let mut last = self.carried;
        for l in 0..BLOCK {
            let Some(i) = idx[l] else { continue };
            match last {
                Some((li, ls)) if li == i => slot[l] = ls,
                _ => {
                    self.buf[l] = match self.rates.segment(self.times, i) {
                        Some((_, seg)) => seg,
                        None => LogSegment::ZERO,
                    };
                    slot[l] = l;
                    last = Some((i, l));
                }
            }
        }
        self.carried = last;
        let buf = &self.buf;
        std::array::from_fn(|l| &buf[slot[l]])
    }
}

/// The value at a time outside the segments: the first key before, the last after.
#[inline(always)]
fn end_value(keys: &[f64], n: usize, at: At) -> Quat {
    match at {
        At::After => quat_at(keys, n.saturating_sub(1)),
        _ => quat_at(keys, 0),
    }
}

/// Sample the spline with key `times` and aligned `keys` at `grid` (any order; ascending
/// fastest) into `out`, four numbers per time stored through `conv`.
#[inline(always)]
fn sample_blocks<T>(
    times: &[f64],
    keys: &[f64],
    segments: &mut impl Segments,
    grid: &[f64],
    out: &mut [T],
    conv: impl Fn(f64) -> T + Copy,
) {
    let n = times.len();
    let mut walk = Walk::new(times);
    for (tc, oc) in grid.chunks(BLOCK).zip(out.chunks_mut(4 * BLOCK)) {
        let mut at = [At::Before; BLOCK];
        let mut idx = [None; BLOCK];
        for l in 0..BLOCK {
            let Some(&t) = tc.get(l) else { break };
            at[l] = walk.at(t);
            if let At::Segment(i) = at[l] {
                idx[l] = Some(i);
            }
        }
        let segs = segments.gather(&idx);
        // A lane outside the segments (or past the end of a short last block) evaluates
        // at s = 0, and is replaced below.
        let mut s = [0.0; BLOCK];
        for l in 0..BLOCK {
            if let (Some(_), Some(&t)) = (idx[l], tc.get(l)) {
                s[l] = (t - segs[l].t0) * segs[l].inv_dt;
            }
        }
        // Level 1 on the fixed arcs: the trigonometry across the lanes, then each lane's
        // three points from its segment's arcs (four components at once).
        let mut sc = [([0.0; BLOCK], [0.0; BLOCK]); 3];
        for (j, sc) in sc.iter_mut().enumerate() {
            let mut x = [0.0; BLOCK];
            for l in 0..BLOCK {
                x[l] = s[l] * segs[l].arcs[j].phi();
            }
            *sc = lanes::sin_cos(&x);
        }
        let mut level = [Lanes::ZERO; 3];
        for l in 0..BLOCK {
            for ((lv, arc), (sn, cs)) in level.iter_mut().zip(&segs[l].arcs).zip(&sc) {
                let q = arc.point(s[l], sn[l], cs[l]);
                for (lc, v) in lv.c.iter_mut().zip(q) {
                    lc[l] = v;
                }
            }
        }
        let [a, b, c] = &level;
        // Levels 2 and 3 by slerp, then normalize.
        let d = lanes::slerp(a, b, &s);
        let e = lanes::slerp(b, c, &s);
        let f = lanes::slerp(&d, &e, &s);
        let (unit, ok) = lanes::normalized(&f);
        for (l, o) in oc.chunks_exact_mut(4).enumerate().take(tc.len()) {
            let lane = |q: &Lanes| [q.c[0][l], q.c[1][l], q.c[2][l], q.c[3][l]];
            let q = match at[l] {
                At::Segment(_) if ok[l] => lane(&unit),
                At::Segment(_) => lane(a),
                other => end_value(keys, n, other),
            };
            o.iter_mut().zip(q).for_each(|(o, v)| *o = conv(v));
        }
    }
}

lanes::wide_vectors! {
    /// A built spline (key `times`, aligned `keys`, its `segments`) sampled at `grid` (any
    /// order) into `out` as f32: [`RotationSpline`]'s `sample_grid`.
    pub(super) fn built_f32(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f32]) {
        sample_blocks(times, keys, &mut Stored(segments), grid, out, |v| v as f32)
    }
}

lanes::wide_vectors! {
    /// [`built_f32`] in f64: [`RotationSpline`]'s `sample_many`.
    pub(super) fn built_f64(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f64]) {
        sample_blocks(times, keys, &mut Stored(segments), grid, out, |v| v)
    }
}

lanes::wide_vectors! {
    /// [`log_grid`]'s sampling, segments built on demand.
    fn on_demand_wide(times: &[f64], rates: &LogRates, grid: &[f64], out: &mut [f32]) {
        let mut segs = OnDemand {
            times,
            rates,
            buf: [LogSegment::ZERO; BLOCK + 1],
            carried: None,
        };
        sample_blocks(times, rates.keys(), &mut segs, grid, out, |v| v as f32)
    }
}

/// [`RotationSpline::new`] then its `sample_grid` at `grid` into `out`, in one
/// pass: each segment is built when the grid reaches it and is not kept. The same
/// operations, so the same bits; the same errors. Returns the end condition in effect.
pub(crate) fn log_grid(
    times: &[f64],
    values: &[f64],
    ends: Ends,
    overshoot: Overshoot,
    grid: &[f64],
    out: &mut [f32],
) -> Result<Ends> {
    let rates = LogRates::new(times, values, ends, overshoot)?;
    on_demand_wide(times, &rates, grid, out);
    Ok(rates.ends())
}

#[cfg(test)]
mod tests {
    use super::super::quat;
    use super::super::rotation::RotationSpline;
    use super::super::Curve;
    use super::*;

    /// Uneven keys, a reversal, a near-standstill and a long turn.
    fn track() -> (Vec<f64>, Vec<f64>) {
        let times = vec![0.0, 0.3, 0.35, 0.9, 1.4, 2.0, 2.1, 3.5];
        let mut values = Vec::new();
        for v in [
            [0.0, 0.0, 0.0],
            [0.2, 0.1, 0.0],
            [0.2, 0.1, 1e-13],
            [0.1, 0.5, -0.3],
            [-0.4, 0.2, 0.9],
            [0.1, 0.5, -0.3],
            [0.0, 0.0, 0.0],
            [1.2, -0.3, 0.4],
        ] {
            values.extend(quat::exp(&v));
        }
        (times, values)
    }

    /// Grids: before and after the keys, denser and sparser than them, not a multiple of
    /// the block, backwards, and repeated times.
    fn grids() -> Vec<Vec<f64>> {
        let dense: Vec<f64> = (0..5 * BLOCK + 3)
            .map(|k| -0.05 + k as f64 * 0.031)
            .collect();
        let sparse: Vec<f64> = (0..BLOCK + 1).map(|k| -0.2 + k as f64 * 0.25).collect();
        let back: Vec<f64> = dense.iter().rev().copied().collect();
        let repeated: Vec<f64> = (0..3 * BLOCK).map(|k| (k / 7) as f64 * 0.3).collect();
        vec![dense, sparse, back, repeated, vec![], vec![1.0]]
    }

    #[test]
    fn every_path_gives_the_bits_of_sample_clamped() {
        let (times, values) = track();
        for ends in [Ends::Reflect, Ends::Natural, Ends::Zero] {
            for o in [Overshoot::Allow, Overshoot::Clamp] {
                let sp = RotationSpline::new(&times, &values, ends, o).unwrap();
                let rates = LogRates::new(&times, &values, ends, o).unwrap();
                for grid in grids() {
                    let m = grid.len() * 4;
                    let (mut stored, mut one_pass, mut many) =
                        (vec![0f32; m], vec![0f32; m], vec![0.0; m]);
                    sp.sample_grid(&grid, &mut stored);
                    sp.sample_many(&grid, &mut many);
                    let got = log_grid(&times, &values, ends, o, &grid, &mut one_pass).unwrap();
                    assert_eq!(got, sp.ends());
                    // The sampler itself, compiled here without AVX2, both sources.
                    let (mut portable, mut portable_demand) = (vec![0f32; m], vec![0f32; m]);
                    let mut demand = OnDemand {
                        times: &times,
                        rates: &rates,
                        buf: [LogSegment::ZERO; BLOCK + 1],
                        carried: None,
                    };
                    sample_blocks(
                        &times,
                        rates.keys(),
                        &mut demand,
                        &grid,
                        &mut portable_demand,
                        |v| v as f32,
                    );
                    let segs: Vec<LogSegment> = (0..times.len() - 1)
                        .filter_map(|i| rates.segment(&times, i))
                        .map(|x| x.1)
                        .collect();
                    sample_blocks(
                        &times,
                        rates.keys(),
                        &mut Stored(&segs),
                        &grid,
                        &mut portable,
                        |v| v as f32,
                    );
                    for (k, &t) in grid.iter().enumerate() {
                        let mut q = [0.0; 4];
                        sp.sample_clamped(t, &mut q);
                        let want = q.map(|x| x as f32);
                        let at = 4 * k..4 * k + 4;
                        assert_eq!(many[at.clone()], q, "{ends:?} {o:?} t = {t}");
                        for (name, v) in [
                            ("stored", &stored),
                            ("one pass", &one_pass),
                            ("portable", &portable),
                            ("portable on demand", &portable_demand),
                        ] {
                            assert_eq!(v[at.clone()], want, "{name} {ends:?} {o:?} t = {t}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn one_key_and_errors() {
        let q = quat::exp(&[0.1, 0.2, 0.3]);
        let mut out = vec![0f32; 12];
        log_grid(
            &[1.0],
            &q,
            Ends::Loop,
            Overshoot::Clamp,
            &[0.0, 1.0, 2.0],
            &mut out,
        )
        .unwrap();
        for o in out.chunks_exact(4) {
            assert_eq!(o, q.map(|x| x as f32));
        }
        let e = log_grid(
            &[0.0, 1.0],
            &[0.0; 8],
            Ends::Reflect,
            Overshoot::Clamp,
            &[0.5],
            &mut out,
        )
        .unwrap_err();
        assert_eq!(e.place, "output");
        let e = log_grid(
            &[1.0, 0.0],
            &[q, q].concat(),
            Ends::Reflect,
            Overshoot::Clamp,
            &[0.5],
            &mut out,
        )
        .unwrap_err();
        assert_eq!(e.place, "input");
    }
}
