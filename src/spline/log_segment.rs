//! The log rotation spline's rules (SPLINES.md "Rotation tracks"), each written once: one
//! segment and each lane of a loop over many run the same code, with the trigonometry of
//! [`Scalar`] or [`Lane`].
//!
//! Keys are normalized and hemisphere-aligned first ([`aligned_keys`]); the segment rates
//! `ρ_i = log(q_{i+1} q_i⁻¹) / Δ_i` and the key rates that follow from them by the tangent
//! rules need the whole track ([`LogRates`]). A segment `i` then follows on its own: the
//! spherical Bézier `c0 = q_i`, `c1 = exp(Δ_i ω_i / 3) q_i`, `c2 = exp(-Δ_i ω_{i+1} / 3)
//! q_{i+1}`, `c3 = q_{i+1}` ([`controls`]), whose first De Casteljau level runs along three
//! fixed arcs ([`first_level`]), then two levels of slerp and a normalization
//! ([`de_casteljau`]).
//!
//! In a loop over lanes, a lane whose segment takes a branch the lane form does not compute (an outer
//! arc outside `Arc::about`'s range, an angle outside the polynomial `atan2`'s) is told by a
//! mask; its driver computes that lane with the `f64` form, which takes the branch.

use super::check_keys;
use super::quat::{self, quat_at, Arc, Quat};
use super::tangents::key_tangents;
use crate::error::{Code, Error, Result};
use crate::kernels::{self, Lane, Scalar, Trig, BLOCK};
use crate::options::{Ends, Overshoot};

/// Normalize and hemisphere-align `4 n` quaternion numbers; a zero-length key is an input
/// error at `output` naming the key.
pub fn aligned_keys(values: &[f64]) -> Result<Vec<f64>> {
    quat::align(values).map_err(|i| {
        Error::new(
            Code::RotationKeyZero,
            "output",
            format!("rotation key {i} has zero (or non-finite) length and cannot be normalized"),
        )
    })
}

/// Whether aligned rotation keys are cyclic for the log spline: n >= 3 and the last key
/// within 1e-5 (every component) of the first, up to sign.
pub fn is_cyclic_rotation(keys: &[f64], n: usize) -> bool {
    if n < 3 {
        return false;
    }
    let (Some(a), Some(b)) = (keys.get(..4), keys.get((n - 1) * 4..n * 4)) else {
        return false;
    };
    let same = a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-5);
    let flipped = a.iter().zip(b).all(|(x, y)| (x + y).abs() <= 1e-5);
    same || flipped
}

/// The segment rate `log(b a⁻¹) / Δ` from key `a` to key `b`, and whether `A`'s `atan2`
/// held.
#[inline(always)]
fn segment_rate<A: Trig>(a: &Quat, b: &Quat, dt: f64) -> ([f64; 3], bool) {
    let rel = quat::mul(b, &quat::conj(a));
    let (v, ok) = quat::log_by::<A>(&rel);
    ([v[0] / dt, v[1] / dt, v[2] / dt], ok)
}

/// A segment's spherical Bézier, as [`controls`] builds it.
pub(super) struct Controls {
    /// The control points `[c0, c1, c2, c3]`.
    pub(super) points: [Quat; 4],
    /// The first-level arcs `c0→c1`, `c1→c2`, `c2→c3`.
    pub(super) arcs: [Arc; 3],
    /// Whether each arc is right: the outer ones within [`Arc::about`]'s range, the middle
    /// one where `A`'s `atan2` held (always with [`Scalar`]).
    pub(super) ok: [bool; 3],
}

/// A segment's [`Controls`] from its keys `c0`, `c3`, their key rates `w0`, `w1` and its
/// length `dt`, with `A`'s trigonometry.
#[inline(always)]
pub(super) fn controls<A: Trig>(
    c0: &Quat,
    c3: &Quat,
    w0: &[f64; 3],
    w1: &[f64; 3],
    dt: f64,
) -> Controls {
    let (f0, f3) = (dt / 3.0, -dt / 3.0);
    let v0 = [w0[0] * f0, w0[1] * f0, w0[2] * f0];
    let v3 = [w1[0] * f3, w1[1] * f3, w1[2] * f3];
    let c1 = quat::mul(&quat::exp_by::<A>(&v0), c0);
    let c2 = quat::mul(&quat::exp_by::<A>(&v3), c3);
    // The outer arcs are the control points' own rotations: c1 = exp(v0) c0,
    // c3 = exp(-v3) c2.
    let (a0, ok0) = Arc::about(c0, &v0);
    let (a1, ok1) = Arc::new_by::<A>(&c1, &c2);
    let (a2, ok2) = Arc::about(&c2, &[-v3[0], -v3[1], -v3[2]]);
    Controls {
        points: [*c0, c1, c2, *c3],
        arcs: [a0, a1, a2],
        ok: [ok0, ok1, ok2],
    }
}

/// The first De Casteljau level: the point at fraction `s` on each arc.
#[inline(always)]
pub(super) fn first_level<A: Trig>(arcs: &[Arc; 3], s: f64) -> [Quat; 3] {
    [
        arcs[0].at_by::<A>(s),
        arcs[1].at_by::<A>(s),
        arcs[2].at_by::<A>(s),
    ]
}

/// Levels 2 and 3 by slerp from the first level's points, normalized, and whether the
/// result had a usable length (where not, the value is the first point, `level[0]`).
#[inline(always)]
pub(super) fn de_casteljau<A: Trig>(level: &[Quat; 3], s: f64) -> (Quat, bool) {
    let [a, b, c] = level;
    let d = quat::slerp_by::<A>(a, b, s);
    let e = quat::slerp_by::<A>(b, c, s);
    let f = quat::slerp_by::<A>(&d, &e, s);
    quat::normalize(&f)
}

/// One precomputed spherical Bézier segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LogSegment {
    /// The segment's first key time.
    pub(super) t0: f64,
    /// `1 / Δ`.
    pub(super) inv_dt: f64,
    /// `c0→c1`, `c1→c2`, `c2→c3`: the first De Casteljau level.
    pub(super) arcs: [Arc; 3],
}

impl LogSegment {
    /// A placeholder for lanes whose result is replaced (all zero: a chord of nothing).
    pub(super) const ZERO: LogSegment = LogSegment {
        t0: 0.0,
        inv_dt: 0.0,
        arcs: [Arc::ZERO; 3],
    };

    /// The value at `t` (inside the segment).
    #[inline(always)]
    pub(super) fn eval(&self, t: f64) -> Quat {
        let s = (t - self.t0) * self.inv_dt;
        let level = first_level::<Scalar>(&self.arcs, s);
        let (unit, ok) = de_casteljau::<Scalar>(&level, s);
        if ok {
            unit
        } else {
            level[0]
        }
    }
}

/// The part of a log spline that needs the whole track: aligned keys, segment rates and
/// key rates. Segments follow from it one at a time ([`LogRates::segment`]), so the bake
/// builds each one when the grid reaches it instead of storing them all.
pub(super) struct LogRates {
    /// The normalized, hemisphere-aligned keys, `4 n` numbers.
    pub(super) keys: Vec<f64>,
    /// The segment rates `ρ_i`, `3 (n - 1)` numbers.
    pub(super) rates: Vec<f64>,
    /// The key rates `ω_i` after end conditions and clamp, `3 n` numbers.
    pub(super) key_rates: Vec<f64>,
    /// The end condition in effect.
    pub(super) ends: Ends,
}

impl LogRates {
    /// Check and align the keys, resolve `ends`, and compute the rates (the errors of
    /// `RotationSpline::new`).
    pub(super) fn new(
        times: &[f64],
        values: &[f64],
        ends: Ends,
        overshoot: Overshoot,
    ) -> Result<Self> {
        check_keys(times, values, 4, 1)?;
        let keys = aligned_keys(values)?;
        let n = times.len();
        let ends = match ends {
            Ends::Loop if !is_cyclic_rotation(&keys, n) => Ends::Reflect,
            e => e,
        };
        let mut rates = vec![0.0; n.saturating_sub(1) * 3];
        segment_rates(times, &keys, &mut rates);
        let key_rates = key_tangents(times, &rates, 3, 3, ends, overshoot);
        Ok(LogRates {
            keys,
            rates,
            key_rates,
            ends,
        })
    }

    /// Segment `i`'s control points `[c0, c1, c2, c3]` and its precomputed form (`None`
    /// past the last segment).
    #[inline(always)]
    pub(super) fn segment(&self, times: &[f64], i: usize) -> Option<([Quat; 4], LogSegment)> {
        let (&t0, &t1) = (times.get(i)?, times.get(i + 1)?);
        let w0 = self.key_rates.get(i * 3..i * 3 + 3)?;
        let w1 = self.key_rates.get(i * 3 + 3..i * 3 + 6)?;
        let dt = t1 - t0;
        let (c0, c3) = (quat_at(&self.keys, i), quat_at(&self.keys, i + 1));
        let (w0, w1) = ([w0[0], w0[1], w0[2]], [w1[0], w1[1], w1[2]]);
        let Controls {
            points: c,
            arcs: [a0, a1, a2],
            ok: [ok0, _, ok2],
        } = controls::<Scalar>(&c0, &c3, &w0, &w1, dt);
        // Outer arcs outside `Arc::about`'s range go by their ends.
        let a0 = if ok0 { a0 } else { Arc::new(&c[0], &c[1]) };
        let a2 = if ok2 { a2 } else { Arc::new(&c[2], &c[3]) };
        let seg = LogSegment {
            t0,
            inv_dt: 1.0 / dt,
            arcs: [a0, a1, a2],
        };
        Some((c, seg))
    }
}

/// The segment rates of aligned `keys` at `times` into `rates` (`3 (n - 1)` numbers),
/// [`BLOCK`] segments at a time, one per lane ([`segment_rate`] with [`Lane`]'s
/// trigonometry); a lane the polynomial `atan2` does not cover (a zero rotation, a right
/// angle, a non-finite number) with [`Scalar`]'s.
#[inline(always)]
fn rate_blocks(times: &[f64], keys: &[f64], rates: &mut [f64]) {
    let segs = times.len().saturating_sub(1);
    // Each lane's keys. The lanes past a short last block keep the previous block's keys
    // (their rates are not stored), so the arrays are not cleared per block.
    let (mut q0, mut q1) = ([[0.0; 4]; BLOCK], [[0.0; 4]; BLOCK]);
    for (b, rc) in (0..segs).step_by(BLOCK).zip(rates.chunks_mut(3 * BLOCK)) {
        let count = BLOCK.min(segs - b);
        let ts = times.get(b..b + count + 1).unwrap_or_default();
        let ks = keys.get(4 * b..4 * (b + count + 1)).unwrap_or_default();
        let mut dt = [1.0; BLOCK];
        for (d, t) in dt.iter_mut().zip(ts.windows(2)) {
            *d = t[1] - t[0];
        }
        for ((a, b), (k0, k1)) in q0
            .iter_mut()
            .zip(&mut q1)
            .zip(ks.chunks_exact(4).zip(ks.chunks_exact(4).skip(1)))
        {
            a.copy_from_slice(k0);
            b.copy_from_slice(k1);
        }
        let mut v = [[0.0; 3]; BLOCK];
        let mut ok = [false; BLOCK];
        for l in 0..BLOCK {
            (v[l], ok[l]) = segment_rate::<Lane>(&q0[l], &q1[l], dt[l]);
        }
        for (l, r) in rc.chunks_exact_mut(3).enumerate().take(count) {
            let v = if ok[l] {
                v[l]
            } else {
                segment_rate::<Scalar>(&q0[l], &q1[l], dt[l]).0
            };
            r.copy_from_slice(&v);
        }
    }
}

kernels::wide_vectors! {
    /// [`rate_blocks`], compiled for the widest vectors the CPU has: [`LogRates::new`]'s
    /// segment rates.
    fn segment_rates(times: &[f64], keys: &[f64], rates: &mut [f64]) {
        rate_blocks(times, keys, rates)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `segment_rates` in every copy, against the `f64` form, bit for bit; with a repeated
    /// key (a zero rotation), a right angle (`w = 0`) and a track longer than a block.
    #[test]
    fn segment_rates_give_the_bits_of_the_scalar_formula() {
        let times: Vec<f64> = (0..40)
            .map(|i| if i == 39 { 4.5 } else { i as f64 * 0.1 })
            .collect();
        let mut values: Vec<f64> = Vec::new();
        for i in 0..40 {
            let q = match i {
                5 | 6 => [0.0, 0.0, 0.0, 1.0],
                7 => [1.0, 0.0, 0.0, 0.0],
                _ => quat::exp(&[0.05 * i as f64, 0.3, -0.02 * i as f64]),
            };
            values.extend(q);
        }
        let keys = aligned_keys(&values).unwrap();
        let mut want = Vec::new();
        for (i, t) in times.windows(2).enumerate() {
            let (a, b) = (quat_at(&keys, i), quat_at(&keys, i + 1));
            want.extend(segment_rate::<Scalar>(&a, &b, t[1] - t[0]).0);
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for isa in kernels::ISAS {
            let mut got = vec![0.0; want.len()];
            kernels::forcing(isa, || segment_rates(&times, &keys, &mut got));
            assert_eq!(bits(&got), bits(&want), "{isa:?}");
        }
        let mut portable = vec![0.0; want.len()];
        rate_blocks(&times, &keys, &mut portable);
        assert_eq!(bits(&portable), bits(&want));
    }
}
