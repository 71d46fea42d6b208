//! f64 quaternion arithmetic on `[x, y, z, w]` arrays: products, `log`/`exp` of the
//! half-angle rotation vector, normalization, hemisphere alignment, and great-circle arcs
//! (slerp with precomputed bases).

use super::fastmath;
use super::lanes;

/// A quaternion `[x, y, z, w]`.
pub type Quat = [f64; 4];

/// The identity rotation.
pub const IDENTITY: Quat = [0.0, 0.0, 0.0, 1.0];

/// Four-dimensional dot product.
#[inline(always)]
pub fn dot(a: &Quat, b: &Quat) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// The Hamilton product `a b` (apply `b`, then `a`).
#[inline]
pub fn mul(a: &Quat, b: &Quat) -> Quat {
    let [ax, ay, az, aw] = *a;
    let [bx, by, bz, bw] = *b;
    [
        aw * bx + bw * ax + (ay * bz - az * by),
        aw * by + bw * ay + (az * bx - ax * bz),
        aw * bz + bw * az + (ax * by - ay * bx),
        aw * bw - (ax * bx + ay * by + az * bz),
    ]
}

/// The conjugate (the inverse of a unit quaternion).
#[inline]
pub fn conj(q: &Quat) -> Quat {
    [-q[0], -q[1], -q[2], q[3]]
}

/// `q / |q|`, or `None` when `|q|` is zero or not finite.
#[inline]
pub fn normalized(q: &Quat) -> Option<Quat> {
    let n = dot(q, q).sqrt();
    if n > 1e-150 && n.is_finite() {
        Some([q[0] / n, q[1] / n, q[2] / n, q[3] / n])
    } else {
        None
    }
}

/// `log(v sinθ, cosθ) = v θ`: the half-angle rotation vector, for `w >= 0` (or any unit
/// quaternion, taking the angle as given).
#[inline]
pub fn log(q: &Quat) -> [f64; 3] {
    let sn = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    if sn == 0.0 {
        return [0.0; 3];
    }
    let k = sn.atan2(q[3]) / sn;
    [q[0] * k, q[1] * k, q[2] * k]
}

/// The inverse of [`log`]: `exp(v θ) = (v sinθ, cosθ)` for a unit axis `v`.
#[inline]
pub fn exp(v: &[f64; 3]) -> Quat {
    let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if th == 0.0 {
        return IDENTITY;
    }
    let (s, c) = th.sin_cos();
    let k = s / th;
    [v[0] * k, v[1] * k, v[2] * k, c]
}

/// [`log`] with the inline `atan2` of `fastmath.rs` (within 5e-16 of the library's).
#[inline]
pub(crate) fn log_fast(q: &Quat) -> [f64; 3] {
    let sn = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    if sn == 0.0 {
        return [0.0; 3];
    }
    let k = fastmath::atan2_pos(sn, q[3]) / sn;
    [q[0] * k, q[1] * k, q[2] * k]
}

/// [`exp`] with the inline `sin_cos` of `fastmath.rs` (within 5e-16 of the library's).
#[inline]
pub(crate) fn exp_fast(v: &[f64; 3]) -> Quat {
    let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if th == 0.0 {
        return IDENTITY;
    }
    let (s, c) = fastmath::sin_cos(th);
    let k = s / th;
    [v[0] * k, v[1] * k, v[2] * k, c]
}

/// Normalize `n` quaternion keys (`4 n` numbers) and align their hemispheres in order
/// (`q_i` becomes `-q_i` when `dot(q_{i-1}, q_i) < 0`). `Err(i)` names a key of zero (or
/// non-finite) length.
pub fn align(values: &[f64]) -> Result<Vec<f64>, usize> {
    let n = values.len() / 4;
    let keys = values.get(..4 * n).unwrap_or_default();
    let mut out = vec![0.0; 4 * n];
    // Every key normalized at once (the same operations as `normalized`, in the widest
    // vectors); the loop that names the first bad key runs only after a "no".
    let mut ok = true;
    normalize_keys(keys, &mut out, &mut ok);
    if !ok {
        let bad = keys
            .chunks_exact(4)
            .position(|k| normalized(&[k[0], k[1], k[2], k[3]]).is_none());
        return Err(bad.unwrap_or(0));
    }
    // The test is on the normalized keys before their flips: `dot(-p, q)` is exactly
    // `-dot(p, q)` (or a zero), so after a flipped key the flip condition is `dot > 0`. That
    // keeps the chain from key to key to one select.
    let mut prev = [0.0; 4];
    let mut flipped = false;
    for o in out.chunks_exact_mut(4) {
        let q = [o[0], o[1], o[2], o[3]];
        let d = dot(&prev, &q);
        flipped = if flipped { d > 0.0 } else { d < 0.0 };
        if flipped {
            o.iter_mut().for_each(|x| *x = -*x);
        }
        prev = q;
    }
    Ok(out)
}

lanes::wide_vectors! {
    /// [`normalized`] of every key of `keys` into `out` (as long); `ok` becomes false if
    /// any key has no usable length.
    fn normalize_keys(keys: &[f64], out: &mut [f64], ok: &mut bool) {
        let mut all = true;
        for (k, o) in keys.chunks_exact(4).zip(out.chunks_exact_mut(4)) {
            let q = [k[0], k[1], k[2], k[3]];
            let n = dot(&q, &q).sqrt();
            all &= n > 1e-150 && n.is_finite();
            for (o, x) in o.iter_mut().zip(q) {
                *o = x / n;
            }
        }
        *ok = all;
    }
}

/// The angle between two rotations, in radians, up to sign, well-conditioned:
/// `2 atan2(|a - b|, |a + b|)` after aligning `b` with `a` (the 4-D angle; the rotation
/// angle is twice it).
pub fn angle_between(a: &Quat, b: &Quat) -> f64 {
    let b = if dot(a, b) < 0.0 { b.map(|x| -x) } else { *b };
    let mut d = 0.0;
    let mut s = 0.0;
    for c in 0..4 {
        d += (a[c] - b[c]) * (a[c] - b[c]);
        s += (a[c] + b[c]) * (a[c] + b[c]);
    }
    2.0 * d.sqrt().atan2(s.sqrt())
}

/// The great-circle arc from unit `p` to unit `q`, precomputed so that a point on it costs
/// one `sin_cos`: `slerp(p, q, s) = p cos(s φ) + r sin(s φ)` with `r` the unit vector
/// orthogonal to `p` in the plane of `p, q`. No sign flip: the arc may be the long way.
/// A (nearly) degenerate arc is its chord, `p + s (q - p)`; both forms are evaluated by the
/// same branch-free expression `p cos(sφ) + r sin(sφ) + s chord`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    p: Quat,
    r: Quat,
    phi: f64,
    /// `q - p` for the degenerate arc (then `r = 0`, `φ = 0`), else zero.
    chord: Quat,
}

impl Arc {
    /// All zero: the chord of nothing, for placeholders.
    pub(crate) const ZERO: Arc = Arc {
        p: [0.0; 4],
        r: [0.0; 4],
        phi: 0.0,
        chord: [0.0; 4],
    };

    /// The arc from `p` to `q` (both unit length).
    pub fn new(p: &Quat, q: &Quat) -> Self {
        Arc::new_with(p, q, f64::atan2)
    }

    /// [`Arc::new`] with the inline `atan2` of `fastmath.rs` (within 5e-16 of the
    /// library's).
    #[inline]
    pub(crate) fn new_fast(p: &Quat, q: &Quat) -> Self {
        Arc::new_with(p, q, fastmath::atan2_pos)
    }

    /// [`Arc::new`] with `φ = atan2(|perp|, d)` computed by `atan2`.
    #[inline(always)]
    fn new_with(p: &Quat, q: &Quat, atan2: fn(f64, f64) -> f64) -> Self {
        let d = dot(p, q);
        let perp = [
            q[0] - p[0] * d,
            q[1] - p[1] * d,
            q[2] - p[2] * d,
            q[3] - p[3] * d,
        ];
        let len = dot(&perp, &perp).sqrt();
        // Coinciding ends (the chord is the arc), or antipodal ends without a defined
        // plane (no meaningful arc; the chord, normalized later, is the fallback).
        if (len < 1e-12 && d > 0.0) || len < 1e-300 {
            return Arc {
                p: *p,
                r: [0.0; 4],
                phi: 0.0,
                chord: [q[0] - p[0], q[1] - p[1], q[2] - p[2], q[3] - p[3]],
            };
        }
        Arc {
            p: *p,
            r: perp.map(|x| x / len),
            phi: atan2(len, d),
            chord: [0.0; 4],
        }
    }

    /// The arc from unit `p` to `q = exp(v) p` (`v` a half-angle rotation vector), from `v`
    /// rather than the two ends: `φ = |v|` and `r = v̂ p`, so no `atan2`. Outside
    /// `1e-12 < |v| <= 1.5` (tiny arcs, which are chords, and long ones) it is
    /// [`Arc::new`]`(p, q)`.
    #[inline]
    pub(crate) fn about(p: &Quat, v: &[f64; 3], q: &Quat) -> Self {
        let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if !(th > 1e-12 && th <= 1.5) {
            return Arc::new(p, q);
        }
        let axis = [v[0] / th, v[1] / th, v[2] / th, 0.0];
        Arc {
            p: *p,
            r: mul(&axis, p),
            phi: th,
            chord: [0.0; 4],
        }
    }

    /// The angle φ of the arc (0 for the degenerate chord).
    #[inline(always)]
    pub(crate) fn phi(&self) -> f64 {
        self.phi
    }

    /// The start `p`, the direction `r` and the chord, in the order [`Arc::point`] uses
    /// them.
    #[inline(always)]
    pub(crate) fn parts(&self) -> [&Quat; 3] {
        [&self.p, &self.r, &self.chord]
    }

    /// The point at fraction `s`, given `(sin sφ, cos sφ)`: [`Arc::at`] with the
    /// trigonometry done by the caller.
    #[inline(always)]
    pub(crate) fn point(&self, s: f64, sn: f64, cs: f64) -> Quat {
        let (p, r, c) = (&self.p, &self.r, &self.chord);
        [
            p[0] * cs + r[0] * sn + s * c[0],
            p[1] * cs + r[1] * sn + s * c[1],
            p[2] * cs + r[2] * sn + s * c[2],
            p[3] * cs + r[3] * sn + s * c[3],
        ]
    }

    /// The point at fraction `s` of the arc.
    #[inline(always)]
    pub fn at(&self, s: f64) -> Quat {
        let (sn, cs) = fastmath::sin_cos(s * self.phi);
        let (p, r, c) = (&self.p, &self.r, &self.chord);
        [
            p[0] * cs + r[0] * sn + s * c[0],
            p[1] * cs + r[1] * sn + s * c[1],
            p[2] * cs + r[2] * sn + s * c[2],
            p[3] * cs + r[3] * sn + s * c[3],
        ]
    }
}

/// `slerp(p, q, s)` for unit `p`, `q` with no sign flip (the arc may be the long way).
#[inline(always)]
pub fn slerp(p: &Quat, q: &Quat, s: f64) -> Quat {
    let d = dot(p, q).clamp(-1.0, 1.0);
    // sin φ from the same d as φ = acos d: 1 - d is exact for d >= 1/2, so this is accurate
    // to a few ulps and consistent with φ.
    let sin = ((1.0 - d) * (1.0 + d)).sqrt();
    let (a, b) = if sin < 1e-9 {
        (1.0 - s, s)
    } else {
        // sin((1 - s)φ) / sin φ = cos(sφ) - cos φ sin(sφ) / sin φ
        let (ss, cs) = fastmath::sin_cos(s * fastmath::acos(d));
        let b = ss / sin;
        (cs - d * b, b)
    };
    [
        a * p[0] + b * q[0],
        a * p[1] + b * q[1],
        a * p[2] + b * q[2],
        a * p[3] + b * q[3],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_exp_round_trip_and_product() {
        let v = [0.3, -0.2, 0.5];
        let q = exp(&v);
        let back = log(&q);
        for c in 0..3 {
            assert!((back[c] - v[c]).abs() < 1e-14);
        }
        let id = mul(&q, &conj(&q));
        assert!(angle_between(&id, &IDENTITY) < 1e-14);
        assert_eq!(log(&IDENTITY), [0.0; 3]);
    }

    #[test]
    fn arc_about_matches_arc_new() {
        let p = normalized(&[0.3, -0.2, 0.5, 0.8]).unwrap();
        for v in [
            [0.3, -0.1, 0.2],
            [1e-13, 0.0, 0.0],
            [0.0, 0.0, 1.4],
            [0.02, 0.01, -0.03],
        ] {
            let q = mul(&exp(&v), &p);
            let (a, b) = (Arc::about(&p, &v, &q), Arc::new(&p, &q));
            for k in 0..=10 {
                let s = k as f64 / 10.0;
                let (x, y) = (a.at(s), b.at(s));
                for c in 0..4 {
                    assert!((x[c] - y[c]).abs() < 1e-14, "{v:?} {s}: {x:?} {y:?}");
                }
            }
        }
    }

    #[test]
    fn arc_matches_slerp() {
        let p = exp(&[0.1, 0.2, 0.3]);
        let q = exp(&[-0.4, 0.2, 0.9]);
        let arc = Arc::new(&p, &q);
        for k in 0..=10 {
            let s = k as f64 / 10.0;
            assert!(angle_between(&arc.at(s), &slerp(&p, &q, s)) < 1e-13);
        }
        assert!(angle_between(&arc.at(1.0), &q) < 1e-13);
        let same = Arc::new(&p, &p);
        assert_eq!(same.at(0.5), p);
    }

    /// The formulation `align` replaced: each key tested against the previous key as
    /// flipped.
    fn align_reference(values: &[f64]) -> Result<Vec<f64>, usize> {
        let mut out = Vec::with_capacity(values.len());
        let mut prev: Option<Quat> = None;
        for (i, k) in values.chunks_exact(4).enumerate() {
            let mut q = normalized(&[k[0], k[1], k[2], k[3]]).ok_or(i)?;
            if let Some(p) = prev {
                if dot(&p, &q) < 0.0 {
                    q = q.map(|x| -x);
                }
            }
            out.extend_from_slice(&q);
            prev = Some(q);
        }
        Ok(out)
    }

    #[test]
    fn align_equals_the_reference() {
        let mut x = 0.61_f64;
        let mut next = || {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-9, 1.0 - 1e-9);
            x - 0.5
        };
        let mut v: Vec<f64> = (0..4000 * 4).map(|_| next()).collect();
        // Orthogonal neighbours (a zero dot product), repeats and sign flips.
        v[8..16].copy_from_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        v[16..20].copy_from_slice(&[0.0, -1.0, 0.0, 0.0]);
        v[20..24].copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        v.extend([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
        let bits = |r: Vec<f64>| r.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        for isa in lanes::ISAS {
            lanes::forcing(isa, || {
                let mut v = v.clone();
                assert_eq!(bits(align(&v).unwrap()), bits(align_reference(&v).unwrap()));
                v[4 * 17 + 2] = f64::NAN;
                assert_eq!(align(&v), Err(17));
                v[4 * 3..4 * 3 + 4].fill(0.0);
                assert_eq!(align(&v), Err(3));
                assert_eq!(align(&v[..7]).map(bits), align_reference(&v[..7]).map(bits));
            });
        }
    }

    #[test]
    fn align_flips_and_rejects_zero() {
        let v = [0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.1, -1.0];
        let a = align(&v).unwrap();
        assert_eq!(&a[..4], &[0.0, 0.0, 0.0, 1.0]);
        assert!(a[7] > 0.0);
        assert_eq!(align(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]), Err(1));
    }
}
