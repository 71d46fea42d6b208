//! Bulk sampling of the log rotation spline (`--rotation log`): the bake's inner loop.
//!
//! Samples go in blocks of [`BLOCK`]: each lane's segment is found by a forward walk, the
//! block is evaluated level by level across the lanes in structure-of-arrays form
//! ([`lanes`]), in an AVX-512 or AVX2 copy where the CPU has it. Every lane does the operations of
//! [`RotationSpline`]'s scalar evaluation, so the results are the same bits as
//! `sample_clamped`.
//!
//! A built spline's lanes gather their segments' precomputed arcs ([`built_f32`],
//! [`built_f64`]; the gathers and the f32 stores are `transpose.rs`'s). The one-pass bake
//! ([`log_grid`]) stores no segments at all: each lane builds its own segment's first level
//! from the keys and key rates, across the lanes too, so a track's 330 bytes per segment are
//! never written or read back.

// Lanes are indexed explicitly, as in `lanes.rs`: the form the vectorizer handles best.
#![allow(clippy::needless_range_loop)]

use super::fastmath;
use super::lanes::{self, Cpu, Lanes, Scalars, BLOCK};
use super::locate::{locate, At, Walk};
use super::quat::Quat;
use super::rotation::{quat_at, LogRates, LogSegment};
use super::transpose;
use crate::error::Result;
use crate::options::{Ends, Overshoot};

#[cfg(doc)]
use super::rotation::RotationSpline;

/// The value at a time outside the segments: the first key before, the last after.
#[inline(always)]
fn end_value(keys: &[f64], n: usize, at: At) -> Quat {
    match at {
        At::After => quat_at(keys, n.saturating_sub(1)),
        _ => quat_at(keys, 0),
    }
}

/// Sample the spline with key `times` and aligned `keys` at `grid` (any order; ascending
/// fastest) into `out`, four numbers per time.
#[inline(always)]
fn sample_blocks<T: Stored>(
    times: &[f64],
    keys: &[f64],
    segments: &[LogSegment],
    grid: &[f64],
    out: &mut [T],
) {
    let cpu = Cpu::detect();
    let mut walk = Walk::new(times);
    // Every block writes all of these (made once: zeroing the level per block cost 9
    // instructions per sample).
    let mut level = [Lanes::ZERO; 3];
    let mut trig = [([0.0; BLOCK], [0.0; BLOCK]); 3];
    for (tc, oc) in grid.chunks(BLOCK).zip(out.chunks_mut(4 * BLOCK)) {
        // A lane outside the segments (or past the end of a short last block) takes the
        // zero segment at t = 0, so s = 0, and is replaced in `finish_block`.
        let mut segs = [&LogSegment::ZERO; BLOCK];
        let mut t = [0.0; BLOCK];
        let mut inside = 0;
        if walk.all_inside(tc) {
            // The usual block: the checks of `Walk::at` once for all its times (one loop
            // per case: a test of the case in one loop cost 2 instructions per sample).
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
        let s = transpose::fractions(cpu, &segs, &t);
        // Level 1 on the fixed arcs: the angles and their trigonometry across the lanes,
        // then the points.
        for (j, (sn, cs)) in trig.iter_mut().enumerate() {
            let x = transpose::angles(cpu, &segs, j, &s);
            lanes::sin_cos_into(cpu, &x, sn, cs);
        }
        transpose::points(cpu, &segs, &s, &trig, &mut level);
        finish_block(cpu, &level, &s, times, keys, tc, inside, oc);
    }
}

/// The number types the blocks store: f32 (the bake's samples) and f64 (`sample_many`).
trait Stored: Copy {
    /// `v` rounded to this type.
    fn from_f64(v: f64) -> Self;
    /// Store a whole block of quaternions `q` into `out` (`4 * BLOCK` numbers) in one go,
    /// if this type has such a form; false if not (nothing written).
    fn store_block(cpu: Cpu, q: &Lanes, out: &mut [Self]) -> bool;
}

impl Stored for f32 {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn store_block(cpu: Cpu, q: &Lanes, out: &mut [Self]) -> bool {
        transpose::store_f32(cpu, q, out);
        true
    }
}

impl Stored for f64 {
    #[inline(always)]
    fn from_f64(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn store_block(_: Cpu, _: &Lanes, _: &mut [Self]) -> bool {
        false
    }
}

/// Levels 2 and 3 of a block by slerp from the first level's points `level`, normalized,
/// stored into the block's `out`, one sample per time of `block` (`inside` of which fall
/// inside the segments of key `times`); lanes outside the segments take the end keys.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn finish_block<T: Stored>(
    cpu: Cpu,
    level: &[Lanes; 3],
    s: &[f64; BLOCK],
    times: &[f64],
    keys: &[f64],
    block: &[f64],
    inside: usize,
    out: &mut [T],
) {
    let [a, b, c] = level;
    let d = lanes::slerp(cpu, a, b, s);
    let e = lanes::slerp(cpu, b, c, s);
    let f = lanes::slerp(cpu, &d, &e, s);
    let (unit, ok) = lanes::normalized(&f);
    // The usual block: every lane inside a segment with a usable length.
    if inside == BLOCK && ok.iter().all(|&ok| ok) && T::store_block(cpu, &unit, out) {
        return;
    }
    // Otherwise lane by lane, each time placed again (the walk's answer, as `locate`
    // gives the same).
    for (l, (o, &t)) in out.chunks_exact_mut(4).zip(block).enumerate() {
        let lane = |q: &Lanes| [q.c[0][l], q.c[1][l], q.c[2][l], q.c[3][l]];
        let q = match locate(times, t) {
            At::Segment(_) if ok.get(l) == Some(&true) => lane(&unit),
            At::Segment(_) => lane(a),
            other => end_value(keys, times.len(), other),
        };
        o.iter_mut().zip(q).for_each(|(o, v)| *o = T::from_f64(v));
    }
}

/// Per-lane `quat::exp_fast` of the rotation vectors `v` with lengths `th`.
// A function, not a closure: a closure is compiled without the caller's AVX2 or AVX-512.
#[inline(always)]
fn exp_lanes(cpu: Cpu, v: &[Scalars; 3], th: &Scalars) -> Lanes {
    let (sn, cs) = lanes::sin_cos(cpu, th);
    let mut e = Lanes::ZERO;
    for l in 0..BLOCK {
        let k = sn[l] / th[l];
        for c in 0..3 {
            e.c[c][l] = v[c][l] * k;
        }
        e.c[3][l] = cs[l];
    }
    e
}

/// Per-lane `Arc::about`'s direction: the unit axis `sign · v / th` times `p`.
#[inline(always)]
fn about_lanes(v: &[Scalars; 3], th: &Scalars, sign: f64, p: &Lanes) -> Lanes {
    let mut axis = Lanes::ZERO;
    for l in 0..BLOCK {
        for c in 0..3 {
            // `sign` is ±1: negating is exact, as `v3.map(|x| -x)` is.
            let x = if sign < 0.0 { -v[c][l] } else { v[c][l] };
            axis.c[c][l] = x / th[l];
        }
    }
    lanes::mul(&axis, p)
}

/// Per-lane [`super::quat::Arc::at`]`(s)` of arcs with zero chords, the same operations:
/// `p cos(sφ) + r sin(sφ) + s·0`. A function returning a new block, so that nothing it
/// writes can alias what it reads.
#[inline(always)]
fn arc_points(cpu: Cpu, p: &Lanes, r: &Lanes, phi: &Scalars, s: &Scalars) -> Lanes {
    let mut x = [0.0; BLOCK];
    for l in 0..BLOCK {
        x[l] = s[l] * phi[l];
    }
    let (sn, cs) = lanes::sin_cos(cpu, &x);
    let mut out = Lanes::ZERO;
    for c in 0..4 {
        for l in 0..BLOCK {
            out.c[c][l] = p.c[c][l] * cs[l] + r.c[c][l] * sn[l] + s[l] * 0.0;
        }
    }
    out
}

/// The one-pass bake's blocks: each lane builds its own segment's first De Casteljau level
/// from the keys and key rates, across the lanes ([`LogRates::segment`] and
/// [`super::quat::Arc::at`], operation for operation). A lane whose segment takes one of
/// their other branches — an outer arc shorter than 1e-12 or longer than 1.5 rad, a
/// degenerate middle arc, an `atan2` outside `atan2_pos_lane`'s range — is computed by
/// those functions instead.
#[inline(always)]
fn build_blocks(times: &[f64], rates: &LogRates, grid: &[f64], out: &mut [f32]) {
    let (keys, kr) = (rates.keys(), rates.key_rates());
    let cpu = Cpu::detect();
    let mut walk = Walk::new(times);
    for (tc, oc) in grid.chunks(BLOCK).zip(out.chunks_mut(4 * BLOCK)) {
        let mut idx = [usize::MAX; BLOCK];
        let mut s = [0.0; BLOCK];
        let mut dt = [0.0; BLOCK];
        let (mut c0, mut c3) = (Lanes::ZERO, Lanes::ZERO);
        let (mut w0, mut w1) = ([[0.0; BLOCK]; 3], [[0.0; BLOCK]; 3]);
        let mut inside = 0;
        for l in 0..BLOCK {
            let Some(&t) = tc.get(l) else { break };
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
            s[l] = (t - t0) * (1.0 / dt[l]);
            for c in 0..4 {
                c0.c[c][l] = q0[c];
                c3.c[c][l] = q1[c];
            }
            for c in 0..3 {
                w0[c][l] = r0[c];
                w1[c][l] = r1[c];
            }
        }
        // The control points: v0 = Δ ω_i / 3, v3 = -Δ ω_{i+1} / 3, c1 = exp(v0) c0,
        // c2 = exp(v3) c3 (`quat::exp_fast`).
        let (mut v0, mut v3) = ([[0.0; BLOCK]; 3], [[0.0; BLOCK]; 3]);
        let (mut th0, mut th3) = ([0.0; BLOCK], [0.0; BLOCK]);
        for l in 0..BLOCK {
            let (f0, f3) = (dt[l] / 3.0, -dt[l] / 3.0);
            for c in 0..3 {
                v0[c][l] = w0[c][l] * f0;
                v3[c][l] = w1[c][l] * f3;
            }
            th0[l] = (v0[0][l] * v0[0][l] + v0[1][l] * v0[1][l] + v0[2][l] * v0[2][l]).sqrt();
            th3[l] = (v3[0][l] * v3[0][l] + v3[1][l] * v3[1][l] + v3[2][l] * v3[2][l]).sqrt();
        }
        let c1 = lanes::mul(&exp_lanes(cpu, &v0, &th0), &c0);
        let c2 = lanes::mul(&exp_lanes(cpu, &v3, &th3), &c3);
        // The outer arcs about their rotation vectors (`Arc::about`): r = v̂ p, φ = |v|.
        let r0 = about_lanes(&v0, &th0, 1.0, &c0);
        let r2 = about_lanes(&v3, &th3, -1.0, &c2);
        // The middle arc from c1 to c2 (`Arc::new_fast`).
        let d = lanes::dot(&c1, &c2);
        let mut perp = Lanes::ZERO;
        for c in 0..4 {
            for l in 0..BLOCK {
                perp.c[c][l] = c2.c[c][l] - c1.c[c][l] * d[l];
            }
        }
        let len = {
            let mut len = lanes::dot(&perp, &perp);
            for x in len.iter_mut() {
                *x = x.sqrt();
            }
            len
        };
        let mut r1 = Lanes::ZERO;
        let mut phi1 = [0.0; BLOCK];
        for l in 0..BLOCK {
            for c in 0..4 {
                r1.c[c][l] = perp.c[c][l] / len[l];
            }
            phi1[l] = fastmath::atan2_pos_lane(len[l], d[l]);
        }
        // Which lanes took the branches computed here.
        let mut fallback = [false; BLOCK];
        for l in 0..BLOCK {
            let outer = |th: f64| th > 1e-12 && th <= 1.5;
            let degenerate = (len[l] < 1e-12 && d[l] > 0.0) || len[l] < 1e-300;
            let atan_ok = len[l].is_finite() && d[l].is_finite() && d[l] != 0.0;
            fallback[l] =
                idx[l] != usize::MAX && !(outer(th0[l]) && outer(th3[l]) && !degenerate && atan_ok);
        }
        // The first level: a point on each arc at s (`Arc::at`; the chords are zero).
        let mut level = [
            arc_points(cpu, &c0, &r0, &th0, &s),
            arc_points(cpu, &c1, &r1, &phi1, &s),
            arc_points(cpu, &c2, &r2, &th3, &s),
        ];
        for l in 0..BLOCK {
            if !fallback[l] {
                continue;
            }
            if let Some((_, seg)) = rates.segment(times, idx[l]) {
                for (lv, arc) in level.iter_mut().zip(&seg.arcs) {
                    let q = arc.at(s[l]);
                    for (lc, v) in lv.c.iter_mut().zip(q) {
                        lc[l] = v;
                    }
                }
            }
        }
        finish_block(cpu, &level, &s, times, keys, tc, inside, oc);
    }
}

/// The segment rates `ρ_i = log(q_{i+1} q_i⁻¹) / Δ_i` of aligned `keys` at `times` into
/// `rates` (`3 (n - 1)` numbers), [`BLOCK`] segments at a time across the lanes: the
/// operations of `quat::mul`, `quat::conj` and `quat::log_fast`, so the same bits. A lane
/// whose `atan2` `atan2_pos_lane` does not cover (a zero rotation, a right angle, a
/// non-finite number) is computed by `log_fast` itself.
#[inline(always)]
fn rate_blocks(times: &[f64], keys: &[f64], rates: &mut [f64]) {
    let segs = times.len().saturating_sub(1);
    for (b, rc) in (0..segs).step_by(BLOCK).zip(rates.chunks_mut(3 * BLOCK)) {
        let (mut q0, mut q1) = (Lanes::ZERO, Lanes::ZERO);
        let mut dt = [1.0; BLOCK];
        let count = BLOCK.min(segs - b);
        let ts = times.get(b..b + count + 1).unwrap_or_default();
        for (l, t) in ts.windows(2).enumerate() {
            dt[l] = t[1] - t[0];
        }
        let ks = keys.get(4 * b..4 * (b + count + 1)).unwrap_or_default();
        for (l, (k0, k1)) in ks
            .chunks_exact(4)
            .zip(ks.chunks_exact(4).skip(1))
            .enumerate()
        {
            for c in 0..4 {
                // The conjugate: negating is exact.
                q0.c[c][l] = if c < 3 { -k0[c] } else { k0[c] };
                q1.c[c][l] = k1[c];
            }
        }
        let rel = lanes::mul(&q1, &q0);
        let mut k = [0.0; BLOCK];
        let mut fallback = [false; BLOCK];
        for l in 0..BLOCK {
            let (x, y, z, w) = (rel.c[0][l], rel.c[1][l], rel.c[2][l], rel.c[3][l]);
            let sn = (x * x + y * y + z * z).sqrt();
            k[l] = fastmath::atan2_pos_lane(sn, w) / sn;
            fallback[l] = !(sn > 0.0 && sn.is_finite() && w.is_finite() && w != 0.0);
        }
        for (l, r) in rc.chunks_exact_mut(3).enumerate().take(count) {
            let q = [rel.c[0][l], rel.c[1][l], rel.c[2][l], rel.c[3][l]];
            let v = if fallback[l] {
                super::quat::log_fast(&q)
            } else {
                [q[0] * k[l], q[1] * k[l], q[2] * k[l]]
            };
            for (r, v) in r.iter_mut().zip(v) {
                *r = v / dt[l];
            }
        }
    }
}

lanes::wide_vectors! {
    /// [`rate_blocks`], compiled for the widest vectors the CPU has: `LogRates::new`'s
    /// segment rates.
    pub(super) fn segment_rates(times: &[f64], keys: &[f64], rates: &mut [f64]) {
        rate_blocks(times, keys, rates)
    }
}

lanes::wide_vectors! {
    /// A built spline (key `times`, aligned `keys`, its `segments`) sampled at `grid` (any
    /// order) into `out` as f32: [`RotationSpline`]'s `sample_grid`.
    pub(super) fn built_f32(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f32]) {
        sample_blocks(times, keys, segments, grid, out)
    }
}

lanes::wide_vectors! {
    /// [`built_f32`] in f64: [`RotationSpline`]'s `sample_many`.
    pub(super) fn built_f64(times: &[f64], keys: &[f64], segments: &[LogSegment], grid: &[f64], out: &mut [f64]) {
        sample_blocks(times, keys, segments, grid, out)
    }
}

lanes::wide_vectors! {
    /// [`log_grid`]'s sampling, each lane building its own segment.
    fn built_in_lanes(times: &[f64], rates: &LogRates, grid: &[f64], out: &mut [f32]) {
        build_blocks(times, rates, grid, out)
    }
}

/// [`RotationSpline::new`] then its `sample_grid` at `grid` into `out`, in one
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
        let w = &rates.key_rates()[3..6];
        let th = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt() * (times[2] - times[1]) / 3.0;
        assert!(th > 1.5, "{th}");
    }

    #[test]
    fn every_path_gives_the_bits_of_sample_clamped() {
        for (times, values) in [track(), whip()] {
            every_path(&times, &values);
        }
    }

    /// Every copy the CPU runs ([`lanes::forcing`]), and the bodies compiled in the test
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
                    for isa in lanes::ISAS {
                        let (mut stored, mut one_pass, mut f64s) =
                            (vec![0f32; m], vec![0f32; m], vec![0.0; m]);
                        lanes::forcing(isa, || {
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
                    sample_blocks(&times, rates.keys(), &segs, &grid, &mut portable);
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

    /// `segment_rates` in every copy, against the scalar formula, bit for bit; with a
    /// repeated key (a zero rotation), a right angle (`w = 0`) and tracks longer than a
    /// block.
    #[test]
    fn segment_rates_give_the_bits_of_the_scalar_formula() {
        let (t1, v1) = track();
        let (t2, v2) = whip();
        let mut t3: Vec<f64> = (0..40).map(|i| i as f64 * 0.1).collect();
        let mut v3: Vec<f64> = Vec::new();
        for i in 0..40 {
            let q = match i {
                5 | 6 => [0.0, 0.0, 0.0, 1.0],
                7 => [1.0, 0.0, 0.0, 0.0],
                _ => quat::exp(&[0.05 * i as f64, 0.3, -0.02 * i as f64]),
            };
            v3.extend(q);
        }
        t3[39] = 4.5;
        for (times, values) in [(t1, v1), (t2, v2), (t3, v3)] {
            let keys = super::super::rotation::aligned_keys(&values).unwrap();
            let mut want = Vec::new();
            for (i, t) in times.windows(2).enumerate() {
                let (a, b) = (quat_at(&keys, i), quat_at(&keys, i + 1));
                let rel = quat::mul(&b, &quat::conj(&a));
                want.extend(quat::log_fast(&rel).map(|x| x / (t[1] - t[0])));
            }
            for isa in lanes::ISAS {
                let mut got = vec![0.0; want.len()];
                lanes::forcing(isa, || segment_rates(&times, &keys, &mut got));
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "{isa:?}");
            }
            let mut portable = vec![0.0; want.len()];
            rate_blocks(&times, &keys, &mut portable);
            assert_eq!(portable, want);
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
