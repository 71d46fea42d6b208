//! Quaternion arithmetic on `[x, y, z, w]` arrays: products, `log`/`exp` of the half-angle
//! rotation vector, normalization, hemisphere alignment, slerp and great-circle arcs with
//! precomputed bases.
//!
//! Each rule is written once. The ones with trigonometry take it as a type
//! (`kernels::Trig`): the polynomials for one value (`Scalar`) or for one lane of a loop
//! over many (`Lane`), or the standard library's. A test scalar code would branch on is a select between two
//! computed sides, the same bits as the branch, so that a loop of a rule vectorizes.

use crate::kernels::{self, Scalar, Trig};

/// A quaternion `[x, y, z, w]`.
pub type Quat = [f64; 4];

/// The identity rotation.
pub const IDENTITY: Quat = [0.0, 0.0, 0.0, 1.0];

/// Key `i` of `4 n` quaternion numbers (the identity when missing).
pub(crate) fn quat_at(keys: &[f64], i: usize) -> Quat {
    match keys.get(i * 4..i * 4 + 4) {
        Some(k) => [k[0], k[1], k[2], k[3]],
        None => IDENTITY,
    }
}

/// Four-dimensional dot product.
#[inline(always)]
pub fn dot(a: &Quat, b: &Quat) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// The Hamilton product `a b` (apply `b`, then `a`).
#[inline(always)]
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
#[inline(always)]
pub fn conj(q: &Quat) -> Quat {
    [-q[0], -q[1], -q[2], q[3]]
}

/// `q / |q|`, and whether `|q|` is usable (non-zero and finite; else the quotient means
/// nothing).
#[inline(always)]
pub(crate) fn normalize(q: &Quat) -> (Quat, bool) {
    let n = dot(q, q).sqrt();
    let ok = (n > 1e-150) & n.is_finite();
    ([q[0] / n, q[1] / n, q[2] / n, q[3] / n], ok)
}

/// `q / |q|`, or `None` when `|q|` is zero or not finite.
#[inline]
pub fn normalized(q: &Quat) -> Option<Quat> {
    let (u, ok) = normalize(q);
    ok.then_some(u)
}

/// The standard library's trigonometry.
struct Std;

impl Trig for Std {
    #[inline(always)]
    fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    #[inline(always)]
    fn atan2_pos(y: f64, x: f64) -> (f64, bool) {
        (y.atan2(x), true)
    }
}

/// `log(v sinθ, cosθ) = v θ` with `θ = atan2(sinθ, cosθ)` by `A`: the half-angle rotation
/// vector, for `w >= 0` (or any unit quaternion, taking the angle as given), and whether
/// `A`'s `atan2` held.
#[inline(always)]
pub(crate) fn log_by<A: Trig>(q: &Quat) -> ([f64; 3], bool) {
    let sn = log_sin(q);
    let (angle, ok) = A::atan2_pos(sn, q[3]);
    (log_from(q, sn, angle), ok)
}

/// The first step of [`log_by`]: `sinθ = |(x, y, z)|`.
#[inline(always)]
pub(crate) fn log_sin(q: &Quat) -> f64 {
    (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt()
}

/// The last step of [`log_by`]: `v θ` from `q`, its [`log_sin`] `sn` and `angle = atan2(sn, w)`.
#[inline(always)]
pub(crate) fn log_from(q: &Quat, sn: f64, angle: f64) -> [f64; 3] {
    let k = angle / sn;
    let v = [q[0] * k, q[1] * k, q[2] * k];
    kernels::select(sn == 0.0, [0.0; 3], v)
}

/// The half-angle rotation vector `v θ` of a unit `(v sinθ, cosθ)`, `θ` by the standard
/// library's `atan2`, for `w >= 0` (or any unit quaternion, taking the angle as given).
#[inline]
pub fn log(q: &Quat) -> [f64; 3] {
    log_by::<Std>(q).0
}

/// The inverse of [`log_by`]: `exp(v θ) = (v sinθ, cosθ)` for a unit axis `v`, with `A`'s
/// `sin_cos`.
#[inline(always)]
pub(crate) fn exp_by<A: Trig>(v: &[f64; 3]) -> Quat {
    let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (s, c) = A::sin_cos(th);
    let k = s / th;
    let e = [v[0] * k, v[1] * k, v[2] * k, c];
    kernels::select(th == 0.0, IDENTITY, e)
}

/// The inverse of [`log`]: `exp(v θ) = (v sinθ, cosθ)` for a unit axis `v`, by the
/// standard library's `sin_cos`.
#[inline]
pub fn exp(v: &[f64; 3]) -> Quat {
    exp_by::<Std>(v)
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

kernels::wide_vectors! {
    /// [`normalized`] of every key of `keys` into `out` (as long); `ok` becomes false if
    /// any key has no usable length.
    fn normalize_keys(keys: &[f64], out: &mut [f64], ok: &mut bool) {
        let mut all = true;
        for (k, o) in keys.chunks_exact(4).zip(out.chunks_exact_mut(4)) {
            let (u, usable) = normalize(&[k[0], k[1], k[2], k[3]]);
            all &= usable;
            o.copy_from_slice(&u);
        }
        *ok = all;
    }
}

/// The angle between two rotations, in radians, up to sign, well-conditioned:
/// `2 atan2(|a - b|, |a + b|)` after aligning `b` with `a` (the 4-D angle; the rotation
/// angle is twice it).
pub fn angle_between(a: &Quat, b: &Quat) -> f64 {
    let (y, x) = angle_parts(a, b);
    angle_of_parts(y, x)
}

/// [`angle_between`] before its `atan2`: `(|a - b|, |a + b|)` after aligning `b` with `a`,
/// for loops that take the `atan2` in a pass of their own.
#[inline(always)]
pub(crate) fn angle_parts(a: &Quat, b: &Quat) -> (f64, f64) {
    let b = if dot(a, b) < 0.0 { b.map(|x| -x) } else { *b };
    let mut d = 0.0;
    let mut s = 0.0;
    for c in 0..4 {
        d += (a[c] - b[c]) * (a[c] - b[c]);
        s += (a[c] + b[c]) * (a[c] + b[c]);
    }
    (d.sqrt(), s.sqrt())
}

/// [`angle_between`] from its [`angle_parts`].
#[inline(always)]
pub(crate) fn angle_of_parts(y: f64, x: f64) -> f64 {
    angle_of_half(y.atan2(x))
}

/// [`angle_of_parts`] from the `atan2` of its parts (for loops that take it in lanes).
#[inline(always)]
pub(crate) fn angle_of_half(half: f64) -> f64 {
    2.0 * half
}

/// The great-circle arc from unit `p` to unit `q`, precomputed so that a point on it costs
/// one `sin_cos`: `slerp(p, q, s) = p cos(s φ) + r sin(s φ)` with `r` the unit vector
/// orthogonal to `p` in the plane of `p, q`. No sign flip: the arc may be the long way.
/// A (nearly) degenerate arc is its chord, `p + s (q - p)`; both forms are evaluated by the
/// same branch-free expression `p cos(sφ) + r sin(sφ) + s chord`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Arc {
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

    /// The arc from `p` to `q` (both unit length) with `φ = atan2(|perp|, d)` by `A`, and
    /// whether `A`'s `atan2` held (a degenerate arc needs no angle).
    #[inline(always)]
    pub(crate) fn new_by<A: Trig>(p: &Quat, q: &Quat) -> (Self, bool) {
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
        let chord = ((len < 1e-12) & (d > 0.0)) | (len < 1e-300);
        let (phi, ok) = A::atan2_pos(len, d);
        let r = [perp[0] / len, perp[1] / len, perp[2] / len, perp[3] / len];
        let diff = [q[0] - p[0], q[1] - p[1], q[2] - p[2], q[3] - p[3]];
        let arc = Arc {
            p: *p,
            r: kernels::select(chord, [0.0; 4], r),
            phi: kernels::select(chord, [0.0], [phi])[0],
            chord: kernels::select(chord, diff, [0.0; 4]),
        };
        (arc, ok | chord)
    }

    /// The arc from `p` to `q` (both unit length).
    pub(crate) fn new(p: &Quat, q: &Quat) -> Self {
        Arc::new_by::<Std>(p, q).0
    }

    /// The arc from unit `p` to `exp(v) p` (`v` a half-angle rotation vector), from `v`
    /// rather than the two ends: `φ = |v|` and `r = v̂ p`, so no `atan2`; and whether
    /// `1e-12 < |v| <= 1.5`, where it applies (outside it, tiny arcs are chords and long ones
    /// are [`Arc::new`]'s).
    #[inline(always)]
    pub(crate) fn about(p: &Quat, v: &[f64; 3]) -> (Self, bool) {
        let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let ok = (th > 1e-12) & (th <= 1.5);
        let axis = [v[0] / th, v[1] / th, v[2] / th, 0.0];
        let arc = Arc {
            p: *p,
            r: mul(&axis, p),
            phi: th,
            chord: [0.0; 4],
        };
        (arc, ok)
    }

    /// The point at fraction `s` of the arc, by `A`'s `sin_cos`.
    #[inline(always)]
    pub(crate) fn at_by<A: Trig>(&self, s: f64) -> Quat {
        let (sn, cs) = A::sin_cos(s * self.phi);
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
    pub(crate) fn at(&self, s: f64) -> Quat {
        self.at_by::<Scalar>(s)
    }
}

/// `slerp(p, q, s)` for unit `p`, `q` with no sign flip (the arc may be the long way), by
/// `A`'s trigonometry.
#[inline(always)]
pub(crate) fn slerp_by<A: Trig>(p: &Quat, q: &Quat, s: f64) -> Quat {
    let d = dot(p, q).clamp(-1.0, 1.0);
    // sin φ from the same d as φ = acos d: 1 - d is exact for d >= 1/2, so this is accurate
    // to a few ulps and consistent with φ.
    let sin = ((1.0 - d) * (1.0 + d)).sqrt();
    // sin((1 - s)φ) / sin φ = cos(sφ) - cos φ sin(sφ) / sin φ
    let (ss, cs) = A::sin_cos(s * kernels::acos(d));
    let b = ss / sin;
    let [a, b] = kernels::select(sin < 1e-9, [1.0 - s, s], [cs - d * b, b]);
    [
        a * p[0] + b * q[0],
        a * p[1] + b * q[1],
        a * p[2] + b * q[2],
        a * p[3] + b * q[3],
    ]
}

/// `slerp(p, q, s)` for unit `p`, `q` with no sign flip (the arc may be the long way), by
/// the polynomial trigonometry of `kernels` (within 5e-16 of the standard library's).
#[inline(always)]
pub fn slerp(p: &Quat, q: &Quat, s: f64) -> Quat {
    slerp_by::<Scalar>(p, q, s)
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
            let ((a, ok), b) = (Arc::about(&p, &v), Arc::new(&p, &q));
            // A tiny rotation is left to `Arc::new`.
            assert_eq!(ok, v[0] != 1e-13);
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
        for isa in kernels::ISAS {
            kernels::forcing(isa, || {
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
