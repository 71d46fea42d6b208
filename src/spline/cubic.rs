//! glTF CUBICSPLINE samplers evaluated exactly as the glTF spec defines them
//! (SPLINES.md "Source interpolation"): per key an in-tangent `a_k`, a value `v_k` and an
//! out-tangent `b_k`, tangents scaled by the segment length,
//! `p(t) = h00 v_k + h10 Δ b_k + h01 v_{k+1} + h11 Δ a_{k+1}`. Rotations are normalized after
//! evaluation, with no hemisphere flips (the tangents belong to the stored signs).

use super::hermite::{power_basis, power_rows, Hermite};
use super::rotation::{unit, UnitHermite};
use super::walk::{by_columns, put_f32, row, walk, Columns, Piece, Segments};
use super::{check_keys, Curve};
use crate::error::{Code, Error, Result};

/// The CUBICSPLINE curve of `times` and `values` (`3 n width` numbers, per key `a_k v_k b_k`).
/// With `rotation` (width 4) the value is normalized after evaluation, and a value key of
/// zero length is an input error at `output`.
pub fn cubic_curve(
    times: &[f64],
    values: &[f64],
    width: usize,
    rotation: bool,
) -> Result<Box<dyn Curve>> {
    check(times, values, width, rotation)?;
    let value = |k: usize| cubic_part(values, width, k, Part::Value).unwrap_or_default();
    let (first, last) = (value(0), value(times.len().saturating_sub(1)));
    let curve = Hermite::new(times, width, first, last, |k, c, dt| {
        let [p0, d0, p1, d1] = cubic_segment::<1>(values, width, c, k, dt).unwrap_or_default();
        power_basis(p0[0], d0[0], p1[0], d1[0])
    });
    if rotation && width == 4 {
        Ok(Box::new(UnitHermite::new(curve)))
    } else {
        Ok(Box::new(curve))
    }
}

/// The parts of a CUBICSPLINE key, in the order glTF stores them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Part {
    /// The in-tangent `a_k`.
    In = 0,
    /// The value `v_k`.
    Value = 1,
    /// The out-tangent `b_k`.
    Out = 2,
}

/// `part` of key `k` of CUBICSPLINE `values` (`3 width` numbers per key: `a_k v_k b_k`),
/// `width` numbers; `None` where `values` is too short.
#[inline(always)]
pub(crate) fn cubic_part(values: &[f64], width: usize, k: usize, part: Part) -> Option<&[f64]> {
    let start = (3 * k + part as usize) * width;
    values.get(start..start + width)
}

/// Segment `k`'s Hermite data (the arguments of [`power_basis`]) of components
/// `c0 .. c0 + W` from CUBICSPLINE `values`, the tangents scaled by the segment length `dt`:
/// `[v_k, Δ b_k, v_{k+1}, Δ a_{k+1}]`; `None` where `values` is too short.
#[inline(always)]
pub(crate) fn cubic_segment<const W: usize>(
    values: &[f64],
    width: usize,
    c0: usize,
    k: usize,
    dt: f64,
) -> Option<[[f64; W]; 4]> {
    let get = |k: usize, part: Part| {
        let p = cubic_part(values, width, k, part)?;
        p.get(c0..)?.first_chunk::<W>().copied()
    };
    let (v0, b0) = (get(k, Part::Value)?, get(k, Part::Out)?);
    let (a1, v1) = (get(k + 1, Part::In)?, get(k + 1, Part::Value)?);
    Some([v0, b0.map(|b| dt * b), v1, a1.map(|a| dt * a)])
}

/// What [`cubic_curve`] checks: the keys, and with `rotation` that no value key has zero
/// length.
fn check(times: &[f64], values: &[f64], width: usize, rotation: bool) -> Result<()> {
    check_keys(times, values, width, 3)?;
    if rotation {
        for k in 0..times.len() {
            let v = cubic_part(values, width, k, Part::Value).unwrap_or_default();
            let len2: f64 = v.iter().map(|x| x * x).sum();
            if len2.is_nan() || len2 <= 0.0 {
                return Err(Error::new(
                    Code::RotationKeyZero,
                    "output",
                    format!("rotation key {k} has zero length and cannot be normalized"),
                ));
            }
        }
    }
    Ok(())
}

/// [`cubic_curve`] then its [`Curve::sample_grid`] in one pass, without building the curve:
/// each segment's coefficients are computed when the grid walk enters it. The same
/// operations, so the same bits; the same errors.
pub(crate) fn cubic_grid(
    times: &[f64],
    values: &[f64],
    width: usize,
    rotation: bool,
    grid: &[f64],
    out: &mut [f32],
) -> Result<()> {
    check(times, values, width, rotation)?;
    struct Job<'a> {
        times: &'a [f64],
        values: &'a [f64],
        width: usize,
        unit: bool,
        grid: &'a [f64],
        out: &'a mut [f32],
    }
    impl Columns for Job<'_> {
        fn run<const W: usize>(&mut self, c0: usize) {
            let (w, n) = (self.width, self.times.len());
            let value = |k: usize| {
                let v = cubic_part(self.values, w, k, Part::Value).unwrap_or_default();
                row::<W>(v, c0)
            };
            let (first, last) = (value(0), value(n.saturating_sub(1)));
            let mut segs = Stored {
                values: self.values,
                w,
                c0,
            };
            let (times, grid) = (self.times, self.grid);
            if self.unit {
                let put = |o: &mut [f32], v: [f64; W]| {
                    let q = unit(row::<4>(&v, 0));
                    put_f32(o, 0, q);
                };
                walk(times, first, last, &mut segs, grid, self.out, w, put);
            } else {
                let put = |o: &mut [f32], v| put_f32::<W>(o, c0, v);
                walk(times, first, last, &mut segs, grid, self.out, w, put);
            }
        }
    }
    let mut job = Job {
        times,
        values,
        width,
        unit: rotation && width == 4,
        grid,
        out,
    };
    by_columns(width, &mut job);
    Ok(())
}

/// The segments of CUBICSPLINE keys (`a_k v_k b_k` per key, `width` each), components
/// `c0 .. c0 + W`.
struct Stored<'a> {
    values: &'a [f64],
    w: usize,
    c0: usize,
}

impl<const W: usize> Segments<W> for Stored<'_> {
    #[inline(always)]
    fn piece(&mut self, seg: usize, t0: f64, t1: f64) -> Option<Piece<W>> {
        let dt = t1 - t0;
        let [p0, d0, p1, d1] = cubic_segment::<W>(self.values, self.w, self.c0, seg, dt)?;
        Some(Piece {
            coef: power_rows(&p0, &d0, &p1, &d1),
            k: 1.0 / dt,
        })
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
