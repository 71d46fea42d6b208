//! glTF CUBICSPLINE samplers evaluated exactly as the glTF spec defines them
//! (SPLINES.md "Source interpolation"): per key an in-tangent `a_k`, a value `v_k` and an
//! out-tangent `b_k`, tangents scaled by the segment length,
//! `p(t) = h00 v_k + h10 Δ b_k + h01 v_{k+1} + h11 Δ a_{k+1}`. Rotations are normalized after
//! evaluation, with no hemisphere flips (the tangents belong to the stored signs).

use super::hermite::Hermite;
use super::rotation::UnitHermite;
use super::{check_keys, Curve};
use crate::error::{Error, Result};

/// The CUBICSPLINE curve of `times` and `values` (`3 n width` numbers, per key `a_k v_k b_k`).
/// With `rotation` (width 4) the value is normalized after evaluation, and a value key of
/// zero length is an input error at `output`.
pub fn cubic_curve(
    times: &[f64],
    values: &[f64],
    width: usize,
    rotation: bool,
) -> Result<Box<dyn Curve>> {
    check_keys(times, values, width, 3)?;
    let n = times.len();
    let w = width;
    let value = |k: usize, c: usize| values[(3 * k + 1) * w + c];
    if rotation {
        for k in 0..n {
            let len2: f64 = (0..w).map(|c| value(k, c) * value(k, c)).sum();
            if len2.is_nan() || len2 <= 0.0 {
                return Err(Error::input(
                    "output",
                    format!("rotation key {k} has zero length and cannot be normalized"),
                ));
            }
        }
    }
    let first: Vec<f64> = (0..w).map(|c| value(0, c)).collect();
    let last: Vec<f64> = (0..w).map(|c| value(n - 1, c)).collect();
    let curve = Hermite::new(times, w, &first, &last, |k, c| {
        let dt = times[k + 1] - times[k];
        [
            value(k, c),
            dt * values[(3 * k + 2) * w + c],
            value(k + 1, c),
            dt * values[3 * (k + 1) * w + c],
        ]
    });
    if rotation && w == 4 {
        Ok(Box::new(UnitHermite::new(curve)))
    } else {
        Ok(Box::new(curve))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_with_stored_tangents() {
        // One segment 0..2, v 0 -> 1, out-tangent 1, in-tangent 0.
        let v = [9.0, 0.0, 1.0, 0.0, 1.0, 9.0];
        let c = cubic_curve(&[0.0, 2.0], &v, 1, false).unwrap();
        let mut o = [0.0];
        c.sample_clamped(1.0, &mut o);
        // s = 0.5: h00 = .5, h10 = .125, h01 = .5, h11 = -.125; Δ = 2.
        assert!((o[0] - (0.125 * 2.0 * 1.0 + 0.5)).abs() < 1e-15);
        c.sample_clamped(3.0, &mut o);
        assert_eq!(o[0], 1.0);
        c.sample_clamped(-3.0, &mut o);
        assert_eq!(o[0], 0.0);
    }

    #[test]
    fn rotations_are_normalized_and_zero_keys_refused() {
        let v = [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, //
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let c = cubic_curve(&[0.0, 1.0], &v, 4, true).unwrap();
        let mut q = [0.0; 4];
        c.sample_clamped(0.5, &mut q);
        let n: f64 = q.iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-12);
        let mut z = v;
        z[7] = 0.0;
        assert!(cubic_curve(&[0.0, 1.0], &z, 4, true).is_err());
        assert!(cubic_curve(&[0.0, 1.0], &v[..20], 4, true).is_err());
    }
}
