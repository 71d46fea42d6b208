//! The vector Catmull-Rom spline (SPLINES.md "Vector tracks"), built whole: [`VectorSpline`]
//! is a smoothed LINEAR track (slopes, key tangents by the rules of `tangents.rs`, Hermite
//! segments), keeping its tangents for closed-form metrics; [`is_cyclic`] decides
//! `--ends loop`. Every component is its own 1-D spline.

use super::hermite::{power_basis, Hermite};
use super::tangents::{key_tangents, slope};
use super::{check_keys, Curve};
use crate::error::Result;
use crate::options::{Ends, Overshoot};

/// A smoothed vector track: non-uniform Catmull-Rom through the keys, every component its
/// own 1-D spline, in Hermite form (`p_i`, `m_i` per key).
///
/// Segment `i` is `p(t) = h00(s) p_i + h10(s) Δ_i m_i + h01(s) p_{i+1} + h11(s) Δ_i m_{i+1}`
/// with `s = (t - t_i) / Δ_i`; [`VectorSpline::segment_coefficients`] gives the same cubic
/// in powers of `s`, for closed-form metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorSpline {
    keys: Vec<f64>,
    tangents: Vec<f64>,
    ends: Ends,
    curve: Hermite,
}

impl VectorSpline {
    /// The spline through `keys` (`times.len() * width` numbers, key-major) at `times`
    /// (strictly increasing, finite), under `ends` and `overshoot`.
    ///
    /// `Ends::Loop` applies only when the track is cyclic (n >= 3 and every component of
    /// the last key within 1e-5 of the first); otherwise `reflect` is used, and
    /// [`VectorSpline::ends`] says so. Errors (kind `Input`, place `input` or `output`, to be
    /// prefixed with the sampler's place) on an empty track, a length mismatch, times that
    /// are not finite and strictly increasing, or a value that is not finite.
    pub fn new(
        times: &[f64],
        keys: &[f64],
        width: usize,
        ends: Ends,
        overshoot: Overshoot,
    ) -> Result<Self> {
        check_keys(times, keys, width, 1)?;
        let n = times.len();
        let w = width;
        let ends = ends_in_effect(ends, keys, n, w);
        let mut slopes = Vec::with_capacity(n.saturating_sub(1) * w);
        for i in 0..n.saturating_sub(1) {
            let dt = times[i + 1] - times[i];
            for c in 0..w {
                slopes.push(slope(keys[i * w + c], keys[(i + 1) * w + c], dt));
            }
        }
        let tangents = key_tangents(times, &slopes, w, 1, ends, overshoot);
        let curve = Hermite::new(times, w, &keys[..w], &keys[(n - 1) * w..], |i, c, dt| {
            power_basis(
                keys[i * w + c],
                dt * tangents[i * w + c],
                keys[(i + 1) * w + c],
                dt * tangents[(i + 1) * w + c],
            )
        });
        Ok(VectorSpline {
            keys: keys.to_vec(),
            tangents,
            ends,
            curve,
        })
    }

    /// The key times `t_i`.
    pub fn times(&self) -> &[f64] {
        self.curve.times()
    }

    /// Components per key.
    pub fn width(&self) -> usize {
        self.curve.width()
    }

    /// The key values `p_i`, `n * width`, key-major.
    pub fn keys(&self) -> &[f64] {
        &self.keys
    }

    /// The key tangents `m_i` in value units per second, `n * width`, key-major
    /// (component `c` of key `i` at `i * width + c`).
    pub fn tangents(&self) -> &[f64] {
        &self.tangents
    }

    /// The tangent of key `i`, `width` numbers.
    pub fn tangent(&self, i: usize) -> Option<&[f64]> {
        let w = self.width();
        self.tangents.get(i * w..(i + 1) * w)
    }

    /// The end condition in effect: the requested one, except `Loop` on a track that is not
    /// cyclic, which became `Reflect`.
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// Segment `i`'s cubic per component as `[c0, c1, c2, c3]`, the value being
    /// `c0 + c1 s + c2 s² + c3 s³` with `s = (t - t_i) / Δ_i`; `None` past the last segment.
    pub fn segment_coefficients(&self, i: usize) -> Option<&[[f64; 4]]> {
        self.curve.segment(i)
    }

    /// The evaluator (shared with the componentwise rotation curve).
    pub(crate) fn hermite(&self) -> &Hermite {
        &self.curve
    }
}

impl Curve for VectorSpline {
    fn width(&self) -> usize {
        self.curve.width()
    }
    fn domain(&self) -> (f64, f64) {
        self.curve.domain()
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        self.curve.sample_into(t, out)
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        self.curve.grid_into(times, out)
    }
}

/// Whether a vector track is cyclic for `--ends loop`: n >= 3 and every component of the
/// last key within 1e-5 of the first.
pub fn is_cyclic(keys: &[f64], n: usize, width: usize) -> bool {
    if n < 3 {
        return false;
    }
    match (keys.get(..width), keys.get((n - 1) * width..n * width)) {
        (Some(a), Some(b)) => a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-5),
        _ => false,
    }
}

/// `ends` as it applies to a vector track: `Loop` becomes `Reflect` unless the track is
/// cyclic ([`is_cyclic`]).
pub(crate) fn ends_in_effect(ends: Ends, keys: &[f64], n: usize, width: usize) -> Ends {
    match ends {
        Ends::Loop if !is_cyclic(keys, n, width) => Ends::Reflect,
        e => e,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::locate::{locate, At};

    fn spline(t: &[f64], p: &[f64], w: usize, ends: Ends, o: Overshoot) -> VectorSpline {
        VectorSpline::new(t, p, w, ends, o).unwrap()
    }

    #[test]
    fn uniform_keys_give_the_uniform_catmull_rom_formula() {
        let t = [0.0, 0.5, 1.0, 1.5, 2.0];
        let p = [0.3, 1.0, -2.0, 2.5, 0.0];
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Allow);
        for seg in 1..3 {
            let (p0, p1, p2, p3) = (p[seg - 1], p[seg], p[seg + 1], p[seg + 2]);
            for k in 0..=20 {
                let s = k as f64 / 20.0;
                let q = 0.5
                    * (2.0 * p1
                        + (-p0 + p2) * s
                        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s * s
                        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * s * s * s);
                let mut out = [0.0];
                sp.sample_clamped(t[seg] + s * 0.5, &mut out);
                assert!(
                    (out[0] - q).abs() < 1e-12,
                    "seg {seg} s {s}: {} vs {q}",
                    out[0]
                );
            }
        }
    }

    #[test]
    fn keys_are_passed_through_exactly() {
        let t = [0.0, 0.1155, 0.4419, 0.7734, 1.2964];
        let p = [
            0.4, 0.2, 1.1, 0.19, 0.9, 1.07, 1.0, 0.35, -1.04, 0.46, -1.56, 1.27, -0.2, 1.26, 0.74,
        ];
        for o in [Overshoot::Allow, Overshoot::Clamp] {
            let sp = spline(&t, &p, 3, Ends::Natural, o);
            let mut out = [0.0; 3];
            for (i, &ti) in t.iter().enumerate() {
                sp.sample_clamped(ti, &mut out);
                for c in 0..3 {
                    assert!((out[c] - p[i * 3 + c]).abs() <= 1e-12);
                }
            }
        }
    }

    #[test]
    fn clamp_keeps_a_ramp_into_a_hold_flat_and_in_range() {
        let t = [0.0, 0.1, 1.1, 1.2, 1.5];
        let p = [0.0, 1.0, 1.0, 0.0, 0.5];
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Clamp);
        let mut out = [0.0];
        for k in 0..=1500 {
            let tt = k as f64 * 0.001;
            sp.sample_clamped(tt, &mut out);
            assert!((0.0..=1.0).contains(&out[0]), "t {tt}: {}", out[0]);
            if (0.1..=1.1).contains(&tt) {
                assert!((out[0] - 1.0).abs() < 1e-12, "hold at {tt}: {}", out[0]);
            }
            // Every segment stays within its two keys.
            if let At::Segment(i) = locate(&t, tt) {
                let (lo, hi) = (p[i].min(p[i + 1]), p[i].max(p[i + 1]));
                assert!(out[0] >= lo - 1e-12 && out[0] <= hi + 1e-12);
            }
        }
        // Without the clamp the same track overshoots.
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Allow);
        sp.sample_clamped(0.3, &mut out);
        assert!(out[0] > 1.0);
    }

    #[test]
    fn loop_gives_equal_end_tangents_and_falls_back_when_open() {
        let t = [0.0, 0.3, 0.5, 1.0, 1.2];
        let p = [0.0, 1.0, 1.0, 0.5, 0.5, -1.0, -1.0, 0.0, 0.0, 1.0];
        for o in [Overshoot::Allow, Overshoot::Clamp] {
            let sp = spline(&t, &p, 2, Ends::Loop, o);
            assert_eq!(sp.ends(), Ends::Loop);
            assert_eq!(sp.tangent(0), sp.tangent(4));
        }
        let open = [0.0, 1.0, 3.0, 2.0, 5.0];
        let sp = spline(&t, &open, 1, Ends::Loop, Overshoot::Allow);
        assert_eq!(sp.ends(), Ends::Reflect);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        assert!(VectorSpline::new(&[], &[], 3, Ends::Reflect, Overshoot::Clamp).is_err());
        assert!(
            VectorSpline::new(&[0.0, 1.0], &[1.0], 1, Ends::Reflect, Overshoot::Clamp).is_err()
        );
        assert!(
            VectorSpline::new(&[1.0, 0.0], &[1.0, 2.0], 1, Ends::Reflect, Overshoot::Clamp)
                .is_err()
        );
        assert!(VectorSpline::new(
            &[0.0, 1.0],
            &[1.0, f64::NAN],
            1,
            Ends::Reflect,
            Overshoot::Clamp
        )
        .is_err());
        assert!(VectorSpline::new(&[0.0], &[], 0, Ends::Reflect, Overshoot::Clamp).is_err());
    }
}
