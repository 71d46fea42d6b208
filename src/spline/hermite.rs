//! Cubic Hermite segments and the vector Catmull-Rom spline (SPLINES.md "Vector tracks").
//!
//! `Hermite` is the evaluator: per segment and component the cubic in `s = (t - t_i) / Δ_i`
//! is precomputed as four coefficients, so a sample costs three multiply-adds per component.
//! It also serves glTF CUBICSPLINE (`cubic.rs`) and `--linear keep` lerp (`linear.rs`).
//! [`VectorSpline`] is the smoothed LINEAR track: key tangents from `tangents.rs`, end
//! conditions, overshoot clamp, and the tangents kept for closed-form metrics.

use super::locate::{locate, At, Walk};
use super::tangents::key_tangents;
use super::{check_keys, Curve};
use crate::error::Result;
use crate::options::{Ends, Overshoot};

/// Piecewise cubic Hermite curve with precomputed power-basis coefficients.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Hermite {
    times: Vec<f64>,
    width: usize,
    /// `1 / Δ_i` per segment.
    inv_dt: Vec<f64>,
    /// Per segment, per component: `[c0, c1, c2, c3]` of `c0 + s (c1 + s (c2 + s c3))`.
    coeffs: Vec<[f64; 4]>,
    /// The first and last key values (held outside the domain).
    first: Vec<f64>,
    last: Vec<f64>,
}

impl Hermite {
    /// Segments from `n` times, the end key values, and per segment `i` and component `c`
    /// the Hermite data `[p_i, Δ_i m_out, p_{i+1}, Δ_i m_in]` given by `seg(i, c)`.
    pub(crate) fn new(
        times: &[f64],
        width: usize,
        first: &[f64],
        last: &[f64],
        mut seg: impl FnMut(usize, usize) -> [f64; 4],
    ) -> Self {
        let nseg = times.len().saturating_sub(1);
        let mut coeffs = Vec::with_capacity(nseg * width);
        let mut inv_dt = Vec::with_capacity(nseg);
        for i in 0..nseg {
            inv_dt.push(1.0 / (times[i + 1] - times[i]));
            for c in 0..width {
                let [p0, d0, p1, d1] = seg(i, c);
                coeffs.push([
                    p0,
                    d0,
                    3.0 * (p1 - p0) - 2.0 * d0 - d1,
                    2.0 * (p0 - p1) + d0 + d1,
                ]);
            }
        }
        Hermite {
            times: times.to_vec(),
            width,
            inv_dt,
            coeffs,
            first: first.to_vec(),
            last: last.to_vec(),
        }
    }

    /// Straight segments between `keys` (`n * width`, key-major): lerp.
    pub(crate) fn linear(times: &[f64], keys: &[f64], width: usize) -> Self {
        let n = times.len();
        let w = width;
        let nseg = n.saturating_sub(1);
        let mut coeffs = Vec::with_capacity(nseg * w);
        let mut inv_dt = Vec::with_capacity(nseg);
        for i in 0..nseg {
            inv_dt.push(1.0 / (times[i + 1] - times[i]));
            for c in 0..w {
                let (p0, p1) = (keys[i * w + c], keys[(i + 1) * w + c]);
                coeffs.push([p0, p1 - p0, 0.0, 0.0]);
            }
        }
        Hermite {
            times: times.to_vec(),
            width,
            inv_dt,
            coeffs,
            first: keys[..w].to_vec(),
            last: keys[nseg * w..n * w].to_vec(),
        }
    }

    /// The key times.
    pub(crate) fn times(&self) -> &[f64] {
        &self.times
    }

    /// The four power-basis coefficients of every component of segment `i`.
    pub(crate) fn segment(&self, i: usize) -> Option<&[[f64; 4]]> {
        self.coeffs.get(i * self.width..(i + 1) * self.width)
    }

    /// Write the value at `at` (for time `t`) through `put(component, value)`.
    #[inline(always)]
    fn eval(&self, at: At, t: f64, mut put: impl FnMut(usize, f64)) {
        match at {
            At::Before => self.first.iter().enumerate().for_each(|(c, &v)| put(c, v)),
            At::After => self.last.iter().enumerate().for_each(|(c, &v)| put(c, v)),
            At::Segment(i) => {
                let (Some(&t0), Some(&k), Some(cs)) =
                    (self.times.get(i), self.inv_dt.get(i), self.segment(i))
                else {
                    return;
                };
                let s = (t - t0) * k;
                for (c, q) in cs.iter().enumerate() {
                    put(c, q[0] + s * (q[1] + s * (q[2] + s * q[3])));
                }
            }
        }
    }

    /// The value at `t` into `out` (f64); the end keys outside the domain.
    pub(crate) fn sample_into(&self, t: f64, out: &mut [f64]) {
        self.eval(locate(&self.times, t), t, |c, v| {
            if let Some(o) = out.get_mut(c) {
                *o = v;
            }
        });
    }

    /// The values at ascending `times` into `out` (f32), walking the segments forward.
    pub(crate) fn grid_into(&self, times: &[f64], out: &mut [f32]) {
        let w = self.width;
        if w == 0 {
            return;
        }
        let mut walk = Walk::new(&self.times);
        for (&t, o) in times.iter().zip(out.chunks_exact_mut(w)) {
            self.eval(walk.at(t), t, |c, v| {
                if let Some(x) = o.get_mut(c) {
                    *x = v as f32;
                }
            });
        }
    }

    /// Evaluate at ascending `times` into 4-wide f64 samples, handing each to `emit`
    /// (used by the normalizing quaternion curves).
    pub(crate) fn grid4(&self, times: &[f64], mut emit: impl FnMut(usize, [f64; 4])) {
        let mut walk = Walk::new(&self.times);
        for (j, &t) in times.iter().enumerate() {
            let mut q = [0.0; 4];
            self.eval(walk.at(t), t, |c, v| {
                if let Some(x) = q.get_mut(c) {
                    *x = v;
                }
            });
            emit(j, q);
        }
    }

    /// The value at `t` as a 4-wide f64 sample (for quaternion curves).
    pub(crate) fn sample4(&self, t: f64) -> [f64; 4] {
        let mut q = [0.0; 4];
        self.sample_into(t, &mut q);
        q
    }
}

impl Curve for Hermite {
    fn width(&self) -> usize {
        self.width
    }
    fn domain(&self) -> (f64, f64) {
        super::domain_of(&self.times)
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        self.sample_into(t, out)
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        self.grid_into(times, out)
    }
}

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
        let ends = match ends {
            Ends::Loop if !is_cyclic(keys, n, w) => Ends::Reflect,
            e => e,
        };
        let mut slopes = Vec::with_capacity(n.saturating_sub(1) * w);
        for i in 0..n.saturating_sub(1) {
            let dt = times[i + 1] - times[i];
            for c in 0..w {
                slopes.push((keys[(i + 1) * w + c] - keys[i * w + c]) / dt);
            }
        }
        let tangents = key_tangents(times, &slopes, w, 1, ends, overshoot);
        let curve = Hermite::new(times, w, &keys[..w], &keys[(n - 1) * w..], |i, c| {
            let dt = times[i + 1] - times[i];
            [
                keys[i * w + c],
                dt * tangents[i * w + c],
                keys[(i + 1) * w + c],
                dt * tangents[(i + 1) * w + c],
            ]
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
        self.curve.width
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
        self.curve.width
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

#[cfg(test)]
mod tests {
    use super::*;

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
