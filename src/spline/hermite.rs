//! Cubic Hermite segments in power form (SPLINES.md "Vector tracks", "Source interpolation").
//!
//! [`power_basis`] is the one formula of a Hermite segment: `[p_i, Δ m_out, p_{i+1}, Δ m_in]`
//! to the coefficients of `c0 + s (c1 + s (c2 + s c3))` in `s = (t - t_i) / Δ_i`, which
//! [`eval`] evaluates; [`chord`] is the straight segment. `Hermite` is the built curve:
//! every segment's coefficients precomputed, so a sample costs three multiply-adds per
//! component. It is the curve of the vector spline (`vector.rs`), of glTF CUBICSPLINE
//! (`cubic.rs`), of `--linear keep` lerp (`linear.rs`) and of componentwise rotations.

use super::locate::{locate, At, Walk};
use super::Curve;

/// The power-basis coefficients `[c0, c1, c2, c3]` of the Hermite segment of one component
/// from `[p_i, Δ m_out, p_{i+1}, Δ m_in]` (the one formula of every Hermite segment here).
#[inline(always)]
pub fn power_basis(p0: f64, d0: f64, p1: f64, d1: f64) -> [f64; 4] {
    [
        p0,
        d0,
        3.0 * (p1 - p0) - 2.0 * d0 - d1,
        2.0 * (p0 - p1) + d0 + d1,
    ]
}

/// [`power_basis`] of `W` components, power-major (`[c0, c1, c2, c3]` rows of `W`).
#[inline(always)]
pub(crate) fn power_rows<const W: usize>(
    p0: &[f64; W],
    d0: &[f64; W],
    p1: &[f64; W],
    d1: &[f64; W],
) -> [[f64; W]; 4] {
    let q: [[f64; 4]; W] = std::array::from_fn(|c| power_basis(p0[c], d0[c], p1[c], d1[c]));
    std::array::from_fn(|j| std::array::from_fn(|c| q[c][j]))
}

/// The straight segment from `p0` to `p1` (lerp) in power form.
#[inline(always)]
pub fn chord(p0: f64, p1: f64) -> [f64; 4] {
    [p0, p1 - p0, 0.0, 0.0]
}

/// `c0 + c1 s + c2 s² + c3 s³`, as `c0 + s (c1 + s (c2 + s c3))`.
#[inline(always)]
pub fn eval(c: &[f64; 4], s: f64) -> f64 {
    c[0] + s * (c[1] + s * (c[2] + s * c[3]))
}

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
    /// the power-form coefficients given by `seg(i, c, Δ_i)` ([`power_basis`] of the
    /// segment's Hermite data, or a [`chord`]).
    pub(crate) fn new(
        times: &[f64],
        width: usize,
        first: &[f64],
        last: &[f64],
        mut seg: impl FnMut(usize, usize, f64) -> [f64; 4],
    ) -> Self {
        let nseg = times.len().saturating_sub(1);
        let mut coeffs = Vec::with_capacity(nseg * width);
        let mut inv_dt = Vec::with_capacity(nseg);
        for (i, t) in times.windows(2).enumerate() {
            let dt = t[1] - t[0];
            inv_dt.push(1.0 / dt);
            coeffs.extend((0..width).map(|c| seg(i, c, dt)));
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

    /// Straight segments between `keys` (`n * width`, key-major, at least one key): lerp.
    pub(crate) fn linear(times: &[f64], keys: &[f64], width: usize) -> Self {
        let key = |i: usize| keys.get(i * width..(i + 1) * width).unwrap_or_default();
        let (first, last) = (key(0), key(times.len().saturating_sub(1)));
        Hermite::new(times, width, first, last, |i, c, _| {
            let p = |k: usize| key(k).get(c).copied().unwrap_or(0.0);
            chord(p(i), p(i + 1))
        })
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
                    put(c, eval(q, s));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_basis_matches_the_hermite_basis() {
        let c = power_basis(1.0, 0.5, 3.0, -2.0);
        for s in [0.0, 0.3, 0.7, 1.0] {
            let h00 = 2.0 * s * s * s - 3.0 * s * s + 1.0;
            let h10 = s * s * s - 2.0 * s * s + s;
            let h01 = -2.0 * s * s * s + 3.0 * s * s;
            let h11 = s * s * s - s * s;
            let want = h00 * 1.0 + h10 * 0.5 + h01 * 3.0 + h11 * -2.0;
            assert!((eval(&c, s) - want).abs() < 1e-14);
        }
    }
}
