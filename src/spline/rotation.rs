//! Rotation curves (SPLINES.md "Rotation tracks"): the spherical Catmull-Rom spline
//! (`--rotation log`), the componentwise spline, slerp for `--linear keep`, and the
//! normalizing wrapper that CUBICSPLINE rotations share.
//!
//! The rules of the log spline (keys, rates, one segment) are `log_segment.rs`'s; a built
//! [`RotationSpline`] stores its segments' precomputed arcs and evaluates one sample by
//! them, and samples in bulk by `log_grid.rs`'s blocks of lanes, which give the same bits.

pub use super::log_segment::{aligned_keys, is_cyclic_rotation};

use super::locate::{locate, At, Walk};
use super::log_grid;
use super::log_segment::{LogRates, LogSegment};
use super::quat::{self, quat_at, Arc, Quat};
use super::{check_keys, Curve};
use super::{
    hermite::Hermite,
    vector::{is_cyclic, VectorSpline},
    vector_grid::catmull_rom_grid,
    walk::put_f32,
};
use crate::error::Result;
use crate::options::{Ends, Overshoot};

/// A spherical Catmull-Rom rotation spline (`--rotation log`).
///
/// Key rates `ω_i` follow the vector tangent rules with the segment rates
/// `ρ_i = log(q_{i+1} q_i⁻¹) / Δ_i` (half-angle rotation vectors per second) in place of
/// slopes; the clamp compares neighbouring rates by their dot product and caps lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct RotationSpline {
    times: Vec<f64>,
    keys: Vec<f64>,
    rates: Vec<f64>,
    key_rates: Vec<f64>,
    controls: Vec<[Quat; 4]>,
    segments: Vec<LogSegment>,
    ends: Ends,
}

impl RotationSpline {
    /// The spline through `n` rotation keys (`values`: `4 n` numbers, x y z w, any length but
    /// zero) at `times`. `Ends::Loop` applies only to a cyclic track
    /// ([`is_cyclic_rotation`]), else `reflect` ([`RotationSpline::ends`] tells).
    /// Errors as [`VectorSpline::new`], plus a zero-length key (place `output`).
    pub fn new(times: &[f64], values: &[f64], ends: Ends, overshoot: Overshoot) -> Result<Self> {
        let rates = LogRates::new(times, values, ends, overshoot)?;
        let n = times.len();
        let mut controls = Vec::with_capacity(n.saturating_sub(1));
        let mut segments = Vec::with_capacity(n.saturating_sub(1));
        for i in 0..n.saturating_sub(1) {
            let Some((c, seg)) = rates.segment(times, i) else {
                break;
            };
            controls.push(c);
            segments.push(seg);
        }
        let LogRates {
            keys,
            rates,
            key_rates,
            ends,
        } = rates;
        Ok(RotationSpline {
            times: times.to_vec(),
            keys,
            rates,
            key_rates,
            controls,
            segments,
            ends,
        })
    }

    /// The key times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The normalized, hemisphere-aligned keys `q_i`, `4 n` numbers (x y z w).
    pub fn keys(&self) -> &[f64] {
        &self.keys
    }

    /// The segment rates `ρ_i = log(q_{i+1} q_i⁻¹) / Δ_i`, `3 (n - 1)` numbers (half-angle
    /// rotation vector per second; the angular velocity is twice it).
    pub fn segment_rates(&self) -> &[f64] {
        &self.rates
    }

    /// The key rates `ω_i` after end conditions and clamp, `3 n` numbers.
    pub fn key_rates(&self) -> &[f64] {
        &self.key_rates
    }

    /// Segment `i`'s spherical Bézier control points `[c0, c1, c2, c3]`.
    pub fn control_points(&self, i: usize) -> Option<&[Quat; 4]> {
        self.controls.get(i)
    }

    /// The end condition in effect (`Loop` on a non-cyclic track became `Reflect`).
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// The value at `t` by segment `i`'s own formula (for `t` inside the segment; the
    /// first key where there is no segment `i`), not normalized: [`Curve::sample_clamped`]
    /// without looking the segment up.
    pub fn sample_on_segment(&self, i: usize, t: f64) -> Quat {
        self.eval(At::Segment(i), t)
    }

    #[inline(always)]
    fn eval(&self, at: At, t: f64) -> Quat {
        match at {
            At::Before => quat_at(&self.keys, 0),
            At::After => quat_at(&self.keys, self.times.len().saturating_sub(1)),
            At::Segment(i) => match self.segments.get(i) {
                Some(seg) => seg.eval(t),
                None => quat_at(&self.keys, 0),
            },
        }
    }
}

impl Curve for RotationSpline {
    fn width(&self) -> usize {
        4
    }
    fn domain(&self) -> (f64, f64) {
        super::domain_of(&self.times)
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        let q = self.eval(locate(&self.times, t), t);
        out.iter_mut().zip(q).for_each(|(o, v)| *o = v);
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        log_grid::built_f32(&self.times, &self.keys, &self.segments, times, out)
    }
    fn sample_many(&self, times: &[f64], out: &mut [f64]) {
        log_grid::built_f64(&self.times, &self.keys, &self.segments, times, out)
    }
}

/// A quaternion curve that is a 4-wide Hermite curve normalized after evaluation: the
/// componentwise spline and glTF CUBICSPLINE rotations.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UnitHermite {
    curve: Hermite,
}

impl UnitHermite {
    /// Wrap a 4-wide Hermite curve.
    pub(crate) fn new(curve: Hermite) -> Self {
        UnitHermite { curve }
    }
}

impl Curve for UnitHermite {
    fn width(&self) -> usize {
        4
    }
    fn domain(&self) -> (f64, f64) {
        self.curve.domain()
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        unit_sample_clamped(&self.curve, t, out)
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        unit_sample_grid(&self.curve, times, out)
    }
}

/// A zero-length value (possible with odd stored tangents) has no direction: identity.
#[inline]
pub(crate) fn unit(q: Quat) -> Quat {
    quat::normalized(&q).unwrap_or(quat::IDENTITY)
}

/// [`Curve::sample_clamped`] of a 4-wide Hermite curve, normalized.
pub(crate) fn unit_sample_clamped(curve: &Hermite, t: f64, out: &mut [f64]) {
    let q = unit(curve.sample4(t));
    out.iter_mut().zip(q).for_each(|(o, v)| *o = v);
}

/// [`Curve::sample_grid`] of a 4-wide Hermite curve, normalized.
pub(crate) fn unit_sample_grid(curve: &Hermite, times: &[f64], out: &mut [f32]) {
    let mut chunks = out.chunks_exact_mut(4);
    curve.grid4(times, |_, q| {
        if let Some(o) = chunks.next() {
            o.iter_mut().zip(unit(q)).for_each(|(o, v)| *o = v as f32);
        }
    });
}

/// The componentwise rotation spline: the vector rules on x y z w of the aligned keys,
/// normalized after. `Ends::Loop` needs the aligned last key equal to the first with the
/// same sign (within 1e-5), else `reflect`.
pub fn componentwise_spline(
    times: &[f64],
    values: &[f64],
    ends: Ends,
    overshoot: Overshoot,
) -> Result<VectorSpline> {
    check_keys(times, values, 4, 1)?;
    let keys = aligned_keys(values)?;
    VectorSpline::new(times, &keys, 4, ends, overshoot)
}

/// [`componentwise_spline`] then its [`Curve::sample_grid`] in one pass, without building
/// the spline: the one-pass vector bake ([`catmull_rom_grid`]) on the aligned keys, each
/// sample normalized. The same operations, so the same bits; the same errors. Returns the
/// end condition in effect.
pub(crate) fn componentwise_grid(
    times: &[f64],
    values: &[f64],
    ends: Ends,
    overshoot: Overshoot,
    grid: &[f64],
    out: &mut [f32],
) -> Result<Ends> {
    check_keys(times, values, 4, 1)?;
    let keys = aligned_keys(values)?;
    // What `VectorSpline::new` checks of the aligned keys.
    check_keys(times, &keys, 4, 1)?;
    let ends = match ends {
        Ends::Loop if !is_cyclic(&keys, times.len(), 4) => Ends::Reflect,
        e => e,
    };
    let put = |o: &mut [f32], q| put_f32(o, 0, unit(q));
    catmull_rom_grid::<4>(times, &keys, 4, 0, ends, overshoot, grid, out, put);
    Ok(ends)
}

/// `--linear keep` for rotations: slerp between aligned keys (shortest path).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Slerp {
    times: Vec<f64>,
    keys: Vec<f64>,
    arcs: Vec<Arc>,
}

impl Slerp {
    /// Slerp through `4 n` quaternion numbers at `times`.
    pub(crate) fn new(times: &[f64], values: &[f64]) -> Result<Self> {
        check_keys(times, values, 4, 1)?;
        let keys = aligned_keys(values)?;
        let arcs = (0..times.len().saturating_sub(1))
            .map(|i| Arc::new(&quat_at(&keys, i), &quat_at(&keys, i + 1)))
            .collect();
        Ok(Slerp {
            times: times.to_vec(),
            keys,
            arcs,
        })
    }

    #[inline]
    fn eval(&self, at: At, t: f64) -> Quat {
        match at {
            At::Before => quat_at(&self.keys, 0),
            At::After => quat_at(&self.keys, self.times.len().saturating_sub(1)),
            At::Segment(i) => {
                let (Some(arc), Some(&t0), Some(&t1)) =
                    (self.arcs.get(i), self.times.get(i), self.times.get(i + 1))
                else {
                    return quat_at(&self.keys, 0);
                };
                let p = arc.at((t - t0) / (t1 - t0));
                quat::normalized(&p).unwrap_or_else(|| quat_at(&self.keys, i))
            }
        }
    }
}

impl Curve for Slerp {
    fn width(&self) -> usize {
        4
    }
    fn domain(&self) -> (f64, f64) {
        super::domain_of(&self.times)
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        let q = self.eval(locate(&self.times, t), t);
        out.iter_mut().zip(q).for_each(|(o, v)| *o = v);
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        let mut walk = Walk::new(&self.times);
        for (&t, o) in times.iter().zip(out.chunks_exact_mut(4)) {
            let q = self.eval(walk.at(t), t);
            o.iter_mut().zip(q).for_each(|(o, v)| *o = v as f32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spin(axis: [f64; 3], rate: f64, times: &[f64]) -> Vec<f64> {
        // Half-angle rate `rate` rad/s about `axis`, with alternating stored signs.
        let mut v = Vec::new();
        for (i, &t) in times.iter().enumerate() {
            let q = quat::exp(&axis.map(|a| a * rate * t));
            let sign = if i % 2 == 1 { -1.0 } else { 1.0 };
            v.extend(q.map(|x| x * sign));
        }
        v
    }

    #[test]
    fn constant_rate_spin_stays_constant_rate() {
        let ax = {
            let a: [f64; 3] = [0.3, -0.5, 0.8];
            let n = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
            a.map(|x| x / n.sqrt())
        };
        // Non-uniform key times: the rate must still be constant.
        let times = [0.0, 0.2, 0.7, 0.9, 1.6, 2.0];
        let rate = 1.3;
        let values = spin(ax, rate, &times);
        for ends in [Ends::Reflect, Ends::Natural] {
            for o in [Overshoot::Allow, Overshoot::Clamp] {
                let sp = RotationSpline::new(&times, &values, ends, o).unwrap();
                let h = 1e-4;
                let mut prev = [0.0; 4];
                sp.sample_clamped(0.0, &mut prev);
                let mut k = 1;
                while (k as f64) * h <= 2.0 {
                    let mut q = [0.0; 4];
                    sp.sample_clamped(k as f64 * h, &mut q);
                    // Angle between consecutive samples / h = the 4-D angular speed.
                    let speed = quat::angle_between(&prev, &q) / h;
                    assert!(
                        (speed - rate).abs() < 1e-9,
                        "{ends:?} {o:?} at {}: {speed}",
                        k as f64 * h
                    );
                    // And it is exactly the spin.
                    let want = quat::exp(&ax.map(|a| a * rate * k as f64 * h));
                    assert!(quat::angle_between(&q, &want) < 1e-12);
                    prev = q;
                    k += 1;
                }
            }
        }
    }

    #[test]
    fn keys_pass_through_and_loop_rates_match() {
        let times = [0.0, 0.4, 0.9, 1.5];
        let mut values = Vec::new();
        for v in [
            [0.0, 0.0, 0.0],
            [0.2, 0.1, 0.0],
            [0.1, 0.5, -0.3],
            [0.0, 0.0, 0.0],
        ] {
            values.extend(quat::exp(&v));
        }
        let sp = RotationSpline::new(&times, &values, Ends::Loop, Overshoot::Allow).unwrap();
        assert_eq!(sp.ends(), Ends::Loop);
        assert_eq!(sp.key_rates()[..3], sp.key_rates()[9..]);
        for (i, &t) in times.iter().enumerate() {
            let mut q = [0.0; 4];
            sp.sample_clamped(t, &mut q);
            for (a, b) in q.iter().zip(&sp.keys()[i * 4..i * 4 + 4]) {
                assert!((a - b).abs() <= 1e-12);
            }
        }
        // The last key stored with the other sign is still cyclic for log.
        let mut flipped = values.clone();
        flipped[12..].iter_mut().for_each(|x| *x = -*x);
        let sp = RotationSpline::new(&times, &flipped, Ends::Loop, Overshoot::Allow).unwrap();
        assert_eq!(sp.ends(), Ends::Loop);
    }

    #[test]
    fn clamp_stops_at_a_reversal() {
        // Turn one way, then back: the middle key rate is zero under clamp.
        let times = [0.0, 1.0, 2.0];
        let mut values = Vec::new();
        for v in [[0.0, 0.0, 0.0], [0.0, 0.0, 0.3], [0.0, 0.0, 0.0]] {
            values.extend(quat::exp(&v));
        }
        let sp = RotationSpline::new(&times, &values, Ends::Reflect, Overshoot::Clamp).unwrap();
        assert_eq!(&sp.key_rates()[3..6], &[0.0, 0.0, 0.0]);
        // Never past the turning point.
        for k in 0..=200 {
            let mut q = [0.0; 4];
            sp.sample_clamped(k as f64 * 0.01, &mut q);
            assert!(quat::log(&q)[2] <= 0.3 + 1e-12);
        }
    }

    #[test]
    fn zero_key_is_an_error_at_output() {
        let e = RotationSpline::new(
            &[0.0, 1.0],
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            Ends::Reflect,
            Overshoot::Clamp,
        )
        .unwrap_err();
        assert_eq!(e.place, "output");
        assert!(e.message.contains("key 1"), "{}", e.message);
    }

    #[test]
    fn slerp_keep_takes_the_short_way() {
        let a = quat::exp(&[0.0, 0.0, 0.0]);
        let b = quat::exp(&[0.0, 0.0, 1.0]).map(|x| -x);
        let mut v = a.to_vec();
        v.extend(b);
        let c = Slerp::new(&[0.0, 1.0], &v).unwrap();
        let mut q = [0.0; 4];
        c.sample_clamped(0.5, &mut q);
        assert!(quat::angle_between(&q, &quat::exp(&[0.0, 0.0, 0.5])) < 1e-12);
    }
}
