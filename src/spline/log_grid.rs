//! Bulk sampling of the log rotation spline (`--rotation log`) in blocks of [`BLOCK`]
//! lanes: a built spline's `sample_grid` and `sample_many` ([`built_f32`], [`built_f64`]),
//! and the bake's one pass ([`log_grid`]), which stores no segments at all: each lane
//! builds its own segment from the keys and key rates when the grid reaches it, so a
//! track's segments are never written or read back.
//!
//! Drivers only: each lane's segment is found by a forward walk, then loops over the lanes
//! run `log_segment.rs`'s functions with [`Lane`]'s trigonometry, in an AVX-512 or AVX2 copy
//! where the CPU has it. Those are the functions `RotationSpline`'s scalar evaluation runs on `f64`, so
//! the results are the same bits as `sample_clamped`.

// Lanes are indexed explicitly: every loop reads several arrays at the same lane, the form
// the vectorizer handles best.
#![allow(clippy::needless_range_loop)]

use super::locate::{locate, At, Walk};
use super::log_segment::{controls, de_casteljau, first_level, LogRates, LogSegment};
use super::quat::{quat_at, Quat};
use crate::error::Result;
use crate::kernels::{self, Lane, BLOCK};
use crate::options::{Ends, Overshoot};

/// Numbers of a block, one per lane.
type Scalars = [f64; BLOCK];

/// Quaternions of a block, component-major (`q[c][l]`: component `c` of lane `l`), the
/// form the vectorizer reads and writes whole vectors of.
type Quats = [Scalars; 4];

/// The first De Casteljau level of a block: three points per lane.
type Level = [Quats; 3];

/// The value at a time outside the segments: the first key before, the last after.
#[inline(always)]
fn end_value(keys: &[f64], n: usize, at: At) -> Quat {
    match at {
        At::After => quat_at(keys, n.saturating_sub(1)),
        _ => quat_at(keys, 0),
    }
}

/// Lane `l` of `N` component arrays.
#[inline(always)]
fn lane<const N: usize>(q: &[Scalars; N], l: usize) -> [f64; N] {
    let mut v = [0.0; N];
    for c in 0..N {
        v[c] = q[c][l];
    }
    v
}

/// Set lane `l` of `N` component arrays.
#[inline(always)]
fn put<const N: usize>(q: &mut [Scalars; N], l: usize, v: &[f64; N]) {
    for c in 0..N {
        q[c][l] = v[c];
    }
}

/// Lane `l` of a block of quaternions, as numbers.
#[inline(always)]
fn quat(q: &Quats, l: usize) -> Quat {
    [q[0][l], q[1][l], q[2][l], q[3][l]]
}

/// Sample the spline with key `times`, aligned `keys` and its `segments` at `grid` (any
/// order; ascending fastest) into `out`, four numbers per time: each lane on its own
/// segment's arcs.
#[inline(always)]
fn sample_blocks<T: Stored>(
    times: &[f64],
    keys: &[f64],
    segments: &[LogSegment],
    grid: &[f64],
    out: &mut [T],
) {
    let mut walk = Walk::new(times);
    let mut level = [[[0.0; BLOCK]; 4]; 3];
    for (tc, oc) in grid.chunks(BLOCK).zip(out.chunks_mut(4 * BLOCK)) {
        // A lane outside the segments (or past the end of a short last block) takes the
        // zero segment at t = 0, so s = 0, and is replaced in `finish_block`.
        let mut segs = [&LogSegment::ZERO; BLOCK];
        let mut t = [0.0; BLOCK];
        let mut inside = 0;
        if walk.all_inside(tc) {
            // The usual block: the checks of `Walk::at` once for all its times.
            for ((seg, tl), &time) in segs.iter_mut().zip(&mut t).zip(tc) {
                if let Some(found) = segments.get(walk.inside(time)) {
                    (*seg, *tl) = (found, time);
                    inside += 1;
                }
            }
        } else {
            for ((seg, tl), &time) in segs.iter_mut().zip(&mut t).zip(tc) {
                if let Some(found) = walk.at(time).segment().and_then(|i| segments.get(i)) {
                    (*seg, *tl) = (found, time);
                    inside += 1;
                }
            }
        }
        let mut s = [0.0; BLOCK];
        for l in 0..BLOCK {
            let seg = segs[l];
            s[l] = (t[l] - seg.t0) * seg.inv_dt;
            let points = first_level::<Lane>(&seg.arcs, s[l]);
            for (lv, p) in level.iter_mut().zip(&points) {
                put(lv, l, p);
            }
        }
        finish_block(&level, &s, times, keys, tc, inside, oc);
    }
}

/// The number types the blocks store: f32 (the bake's samples) and f64 (`sample_many`).
trait Stored: Copy {
    /// `v` rounded to this type.
    fn from_f64(v: f64) -> Self;
}

impl Stored for f32 {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
}

impl Stored for f64 {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v
    }
}

/// The rest of a block from the first level's points `level` ([`de_casteljau`]), stored
/// into the block's `out`, one sample per time of `block` (`inside` of which fall inside
/// the segments of key `times`); lanes outside the segments take the end keys.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn finish_block<T: Stored>(
    level: &Level,
    s: &[f64; BLOCK],
    times: &[f64],
    keys: &[f64],
    block: &[f64],
    inside: usize,
    out: &mut [T],
) {
    let mut unit = [[0.0; BLOCK]; 4];
    let mut ok = [false; BLOCK];
    for l in 0..BLOCK {
        let [a, b, c] = level;
        let (u, usable) = de_casteljau::<Lane>(&[lane(a, l), lane(b, l), lane(c, l)], s[l]);
        put(&mut unit, l, &u);
        ok[l] = usable;
    }
    // The usual block: every lane inside a segment with a usable length.
    if inside == BLOCK && ok.iter().all(|&ok| ok) {
        for (l, o) in out.chunks_exact_mut(4).enumerate() {
            for (o, u) in o.iter_mut().zip(&unit) {
                *o = T::from_f64(u[l]);
            }
        }
        return;
    }
    // Otherwise lane by lane, each time placed again (the walk's answer, as `locate` gives
    // the same).
    for (l, (o, &t)) in out.chunks_exact_mut(4).zip(block).enumerate() {
        let q = match locate(times, t) {
            At::Segment(_) if ok[l] => quat(&unit, l),
            At::Segment(_) => quat(&level[0], l),
            other => end_value(keys, times.len(), other),
        };
        o.iter_mut().zip(q).for_each(|(o, v)| *o = T::from_f64(v));
    }
}

/// The one-pass bake's blocks: each lane gathers its own segment's keys and key rates, then
/// builds its segment's arcs ([`controls`]) and samples them. A lane whose segment takes a
/// branch the lanes do not compute is computed by [`LogRates::segment`] instead.
#[inline(always)]
fn build_blocks(times: &[f64], rates: &LogRates, grid: &[f64], out: &mut [f32]) {
    let (keys, kr) = (&rates.keys, &rates.key_rates);
    let mut walk = Walk::new(times);
    let mut level = [[[0.0; BLOCK]; 4]; 3];
    // Each lane's keys and key rates. A lane without a segment keeps the previous
    // block's numbers: its result is replaced in `finish_block`, and the arrays are not
    // cleared per block (a block's worth of copies).
    let (mut c0, mut c3) = ([[0.0; BLOCK]; 4], [[0.0; BLOCK]; 4]);
    let (mut w0, mut w1) = ([[0.0; BLOCK]; 3], [[0.0; BLOCK]; 3]);
    for (tc, oc) in grid.chunks(BLOCK).zip(out.chunks_mut(4 * BLOCK)) {
        let mut idx = [usize::MAX; BLOCK];
        let (mut s, mut dt) = ([0.0; BLOCK], [1.0; BLOCK]);
        let mut inside = 0;
        for (l, &t) in tc.iter().enumerate().take(BLOCK) {
            let At::Segment(i) = walk.at(t) else { continue };
            inside += 1;
            let (Some(&t0), Some(&t1)) = (times.get(i), times.get(i + 1)) else {
                continue;
            };
            let (Some(q0), Some(q1)) = (keys.get(4 * i..4 * i + 4), keys.get(4 * i + 4..4 * i + 8))
            else {
                continue;
            };
            let (Some(r0), Some(r1)) = (kr.get(3 * i..3 * i + 3), kr.get(3 * i + 3..3 * i + 6))
            else {
                continue;
            };
            idx[l] = i;
            dt[l] = t1 - t0;
            s[l] = t - t0;
            for c in 0..4 {
                c0[c][l] = q0[c];
                c3[c][l] = q1[c];
            }
            for c in 0..3 {
                w0[c][l] = r0[c];
                w1[c][l] = r1[c];
            }
        }
        // The fractions, `(t - t0) / Δ` as `(t - t0) * (1 / Δ)`, in one loop: the divisions
        // of a block in vectors, not one by one in the walk (a lane without a segment: 0).
        for l in 0..BLOCK {
            s[l] *= 1.0 / dt[l];
        }
        let mut ok = [false; BLOCK];
        for l in 0..BLOCK {
            let (a, b) = (lane(&w0, l), lane(&w1, l));
            let seg = controls::<Lane>(&lane(&c0, l), &lane(&c3, l), &a, &b, dt[l]);
            let points = first_level::<Lane>(&seg.arcs, s[l]);
            for (lv, p) in level.iter_mut().zip(&points) {
                put(lv, l, p);
            }
            let [ok0, ok1, ok2] = seg.ok;
            ok[l] = ok0 & ok1 & ok2;
        }
        for l in 0..BLOCK {
            if idx[l] == usize::MAX || ok[l] {
                continue;
            }
            if let Some((_, seg)) = rates.segment(times, idx[l]) {
                for (lv, arc) in level.iter_mut().zip(&seg.arcs) {
                    let q = arc.at(s[l]);
                    for c in 0..4 {
                        lv[c][l] = q[c];
                    }
                }
            }
        }
        finish_block(&level, &s, times, keys, tc, inside, oc);
    }
}

kernels::wide_vectors! {
    /// A built spline (key `times`, aligned `keys`, its `segments`) sampled at `grid` (any
    /// order) into `out` as f32: `RotationSpline`'s `sample_grid`.
    pub(super) fn built_f32(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f32]) {
        sample_blocks(times, keys, segments, grid, out)
    }
}

kernels::wide_vectors! {
    /// [`built_f32`] in f64: `RotationSpline`'s `sample_many`.
    pub(super) fn built_f64(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f64]) {
        sample_blocks(times, keys, segments, grid, out)
    }
}

kernels::wide_vectors! {
    /// [`log_grid`]'s sampling, each lane building its own segment.
    fn built_in_lanes(times: &[f64], rates: &LogRates, grid: &[f64], out: &mut [f32]) {
        build_blocks(times, rates, grid, out)
    }
}

/// `RotationSpline::new` then its `sample_grid` at `grid` into `out`, in one
/// pass: each sample's segment is built in its lane and not kept. The same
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
    built_in_lanes(times, &rates, grid, out);
    Ok(rates.ends)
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

    /// A fast turn right before a long segment: under `allow` the long segment's outer
    /// arcs are longer than 1.5 rad (the branch the lanes leave to `Arc::about`).
    fn whip() -> (Vec<f64>, Vec<f64>) {
        let times = vec![0.0, 0.01, 2.0, 2.5];
        let mut values = Vec::new();
        for v in [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.3],
            [0.2, 0.0, 0.5],
            [0.2, 0.1, 0.5],
        ] {
            values.extend(quat::exp(&v));
        }
        (times, values)
    }

    #[test]
    fn the_whip_has_long_outer_arcs() {
        let (times, values) = whip();
        let rates = LogRates::new(&times, &values, Ends::Reflect, Overshoot::Allow).unwrap();
        let w = &rates.key_rates[3..6];
        let th = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt() * (times[2] - times[1]) / 3.0;
        assert!(th > 1.5, "{th}");
    }

    #[test]
    fn every_path_gives_the_bits_of_sample_clamped() {
        for (times, values) in [track(), whip()] {
            every_path(&times, &values);
        }
    }

    /// Every copy the CPU runs ([`kernels::forcing`]), and the bodies compiled in the test
    /// itself, against `sample_clamped`.
    fn every_path(times: &[f64], values: &[f64]) {
        let (times, values) = (times.to_vec(), values.to_vec());
        for ends in [Ends::Reflect, Ends::Natural, Ends::Zero] {
            for o in [Overshoot::Allow, Overshoot::Clamp] {
                let sp = RotationSpline::new(&times, &values, ends, o).unwrap();
                let rates = LogRates::new(&times, &values, ends, o).unwrap();
                for grid in grids() {
                    let m = grid.len() * 4;
                    let mut got: Vec<(String, Vec<f32>)> = Vec::new();
                    let mut many = Vec::new();
                    for isa in kernels::ISAS {
                        let (mut stored, mut one_pass, mut f64s) =
                            (vec![0f32; m], vec![0f32; m], vec![0.0; m]);
                        kernels::forcing(isa, || {
                            sp.sample_grid(&grid, &mut stored);
                            sp.sample_many(&grid, &mut f64s);
                            let e = log_grid(&times, &values, ends, o, &grid, &mut one_pass);
                            assert_eq!(e.unwrap(), sp.ends());
                        });
                        got.push((format!("stored, {isa:?}"), stored));
                        got.push((format!("one pass, {isa:?}"), one_pass));
                        many.push((isa, f64s));
                    }
                    // The samplers themselves, compiled here as the test is.
                    let (mut portable, mut portable_lanes) = (vec![0f32; m], vec![0f32; m]);
                    build_blocks(&times, &rates, &grid, &mut portable_lanes);
                    let segs: Vec<LogSegment> = (0..times.len() - 1)
                        .filter_map(|i| rates.segment(&times, i))
                        .map(|x| x.1)
                        .collect();
                    sample_blocks(&times, &rates.keys, &segs, &grid, &mut portable);
                    got.push(("portable".into(), portable));
                    got.push(("portable, built in lanes".into(), portable_lanes));
                    for (k, &t) in grid.iter().enumerate() {
                        let mut q = [0.0; 4];
                        sp.sample_clamped(t, &mut q);
                        let want = q.map(|x| x as f32);
                        let at = 4 * k..4 * k + 4;
                        for (isa, f64s) in &many {
                            assert_eq!(f64s[at.clone()], q, "{isa:?} {ends:?} {o:?} t = {t}");
                        }
                        for (name, v) in &got {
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
