//! Closed forms on piecewise cubics in power form, the shape every vector curve of the tool
//! takes (Catmull-Rom, glTF CUBICSPLINE, lerp): per segment and component
//! `p(s) = c0 + c1 s + c2 s² + c3 s³` with `s = (t - t_i) / Δ_i`.
//!
//! Extremes, derivatives in time units and the bake error of a straight chord are exact
//! here (roots of quadratics), not sampled.

use crate::options::{LinearMode, SplineOptions};
use crate::spline::cubic::cubic_segment;
use crate::spline::hermite::{chord, eval, power_basis};
use crate::spline::VectorSpline;
use crate::track::{Interpolation, Track};

/// A vector track as a piecewise cubic in power form.
#[derive(Debug, Clone, PartialEq)]
pub struct Piecewise {
    /// Key times, `n`.
    pub times: Vec<f64>,
    /// Components.
    pub width: usize,
    /// Per segment, per component `[c0, c1, c2, c3]`: `(n - 1) * width` entries.
    pub coeffs: Vec<[f64; 4]>,
}

impl Piecewise {
    /// The smooth curve a vector track becomes under `opts` (the curve `bake` samples),
    /// or `None` for STEP tracks and tracks that do not build (the bake reports those).
    pub fn of_track(track: &Track, opts: &SplineOptions) -> Option<Self> {
        let w = track.width;
        let n = track.len();
        if n == 0 || w == 0 {
            return None;
        }
        let mut coeffs = Vec::with_capacity(n.saturating_sub(1) * w);
        match (track.interpolation, opts.linear) {
            (Interpolation::Step, _) => return None,
            (Interpolation::Linear, LinearMode::Smooth) => {
                let s =
                    VectorSpline::new(&track.times, &track.values, w, opts.ends, opts.overshoot)
                        .ok()?;
                for i in 0..n.saturating_sub(1) {
                    coeffs.extend_from_slice(s.segment_coefficients(i)?);
                }
            }
            (Interpolation::Linear, LinearMode::Keep) => {
                for i in 0..n.saturating_sub(1) {
                    for c in 0..w {
                        let p0 = *track.values.get(i * w + c)?;
                        let p1 = *track.values.get((i + 1) * w + c)?;
                        coeffs.push(chord(p0, p1));
                    }
                }
            }
            (Interpolation::CubicSpline, _) => {
                let v = &track.values;
                for i in 0..n.saturating_sub(1) {
                    let dt = track.times.get(i + 1)? - track.times.get(i)?;
                    for c in 0..w {
                        let [p0, d0, p1, d1] = cubic_segment::<1>(v, w, c, i, dt)?;
                        coeffs.push(power_basis(p0[0], d0[0], p1[0], d1[0]));
                    }
                }
            }
        }
        Some(Piecewise {
            times: track.times.clone(),
            width: w,
            coeffs,
        })
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.times.len().saturating_sub(1)
    }

    /// Segment `i`'s coefficients per component.
    pub fn segment(&self, i: usize) -> Option<&[[f64; 4]]> {
        self.coeffs.get(i * self.width..(i + 1) * self.width)
    }

    /// Segment `i`'s duration `Δ_i`.
    pub fn dt(&self, i: usize) -> f64 {
        match (self.times.get(i), self.times.get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// The segment containing `t` (the last segment for `t` at or after the last key).
    pub fn locate(&self, t: f64) -> usize {
        let k = self.times.partition_point(|&x| x <= t);
        k.saturating_sub(1).min(self.segments().saturating_sub(1))
    }
}

/// Roots of `a + b s + c s²` strictly inside `(lo, hi)` (at most two), stable form:
/// [`quadratic_roots`] kept where they fall inside, in the same order.
pub fn quadratic_roots_in(a: f64, b: f64, c: f64, lo: f64, hi: f64) -> ([f64; 2], usize) {
    let (all, n) = quadratic_roots(a, b, c);
    roots_inside(&all, n, lo, hi)
}

/// Up to two roots and how many of them there are.
pub type Roots = ([f64; 2], usize);

/// The real roots of `a + b s + c s²` (at most two, not sorted; none where all three are
/// zero), stable form: for a caller that keeps the ones inside several intervals
/// ([`roots_inside`]) without solving again.
pub fn quadratic_roots(a: f64, b: f64, c: f64) -> Roots {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return ([0.0; 2], 0);
    }
    if c.abs() <= 1e-14 * scale {
        if b.abs() > 1e-14 * scale {
            return ([-a / b, 0.0], 1);
        }
        return ([0.0; 2], 0);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return ([0.0; 2], 0);
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q != 0.0 {
        ([q / c, a / q], 2)
    } else {
        ([0.0; 2], 1)
    }
}

/// The first `n` of `roots` that are finite and strictly inside `(lo, hi)`, in order.
pub fn roots_inside(roots: &[f64; 2], n: usize, lo: f64, hi: f64) -> Roots {
    let mut out = [0.0; 2];
    let mut k = 0;
    for &r in roots.iter().take(n) {
        if r.is_finite() && r > lo && r < hi {
            out[k] = r;
            k += 1;
        }
    }
    (out, k)
}

/// The smallest and largest value of one component's cubic on `s ∈ [lo, hi]`.
pub fn range_on(c: &[f64; 4], lo: f64, hi: f64) -> (f64, f64) {
    range_with(c, &quadratic_roots(c[1], 2.0 * c[2], 3.0 * c[3]), lo, hi)
}

/// [`range_on`] with the real roots of the cubic's derivative already solved
/// ([`quadratic_roots`]), for a caller that ranges one cubic over many intervals.
pub fn range_with(c: &[f64; 4], roots: &Roots, lo: f64, hi: f64) -> (f64, f64) {
    let (mut mn, mut mx) = (eval(c, lo).min(eval(c, hi)), eval(c, lo).max(eval(c, hi)));
    let (roots, k) = roots_inside(&roots.0, roots.1, lo, hi);
    for r in roots.iter().take(k) {
        let v = eval(c, *r);
        mn = mn.min(v);
        mx = mx.max(v);
    }
    (mn, mx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_finds_interior_extreme() {
        // p(s) = 4 s (1 - s) = 4s - 4s²: max 1 at s = 0.5.
        let (mn, mx) = range_on(&[0.0, 4.0, -4.0, 0.0], 0.0, 1.0);
        assert!((mx - 1.0).abs() < 1e-15 && mn.abs() < 1e-15);
    }

    #[test]
    fn quadratic_roots_are_stable() {
        let (r, k) = quadratic_roots_in(1e-8, -1.0, 1.0, -10.0, 10.0);
        assert_eq!(k, 2);
        let small = r[0].min(r[1]);
        // The small root (≈ 1e-8 + 1e-16) keeps full relative precision.
        assert!(((small - 1e-8) / 1e-8).abs() < 1e-7, "{small}");
    }
}
