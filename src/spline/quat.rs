//! Quaternion arithmetic on `[x, y, z, w]` arrays: products, `log`/`exp` of the half-angle
//! rotation vector, normalization, hemisphere alignment, slerp and great-circle arcs with
//! precomputed bases.
//!
//! Each rule is written once over `kernels::Real`, so the same code computes one quaternion
//! (`[f64; 4]`) or one lane of a loop over many (`[Lane; 4]`); a test that a
//! scalar code would branch on is a select, the same bits on the side kept.

use crate::kernels::{self, Real};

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
pub(crate) fn dot<T: Real>(a: &[T; 4], b: &[T; 4]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// The Hamilton product `a b` (apply `b`, then `a`).
#[inline(always)]
pub(crate) fn mul<T: Real>(a: &[T; 4], b: &[T; 4]) -> [T; 4] {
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
pub(crate) fn conj<T: Real>(q: &[T; 4]) -> [T; 4] {
    [-q[0], -q[1], -q[2], q[3]]
}

/// `q / |q|`, and whether `|q|` is usable (non-zero and finite; else the quotient means
/// nothing).
#[inline(always)]
pub(crate) fn normalize<T: Real>(q: &[T; 4]) -> ([T; 4], T::Mask) {
    let n = dot(q, q).sqrt();
    let ok = n.gt(1e-150) & n.is_finite();
    ([q[0] / n, q[1] / n, q[2] / n, q[3] / n], ok)
}

/// `q / |q|`, or `None` when `|q|` is zero or not finite.
#[inline]
pub fn normalized(q: &Quat) -> Option<Quat> {
    let (u, ok) = normalize(q);
    ok.then_some(u)
}

/// The trigonometry a rule takes: the polynomials of `kernels` ([`Fast`]) or the standard
/// library's ([`Std`], `f64` only). A type rather than a function argument, so that it is
/// inlined into the vector copies of its callers.
trait Angles<T: Real> {
    /// `(sin x, cos x)`.
    fn sin_cos(x: T) -> (T, T);
    /// `atan2(y, x)` for `y >= 0`, and where it held.
    fn atan2(y: T, x: T) -> (T, T::Mask);
}

/// [`Real`]'s own trigonometry.
struct Fast;

impl<T: Real> Angles<T> for Fast {
    #[inline(always)]
    fn sin_cos(x: T) -> (T, T) {
        x.sin_cos()
    }
    #[inline(always)]
    fn atan2(y: T, x: T) -> (T, T::Mask) {
        y.atan2_pos(x)
    }
}

/// The standard library's trigonometry.
struct Std;

impl Angles<f64> for Std {
    #[inline(always)]
    fn sin_cos(x: f64) -> (f64, f64) {
        x.sin_cos()
    }
    #[inline(always)]
    fn atan2(y: f64, x: f64) -> (f64, bool) {
        (y.atan2(x), true)
    }
}

/// `log(v sinθ, cosθ) = v θ` with `θ` from `atan2(sinθ, cosθ)`: the half-angle rotation
/// vector, for `w >= 0` (or any unit quaternion, taking the angle as given), and where
/// `atan2` held.
#[inline(always)]
fn log_by<T: Real, A: Angles<T>>(q: &[T; 4]) -> ([T; 3], T::Mask) {
    let sn = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
    let (angle, ok) = A::atan2(sn, q[3]);
    let k = angle / sn;
    let (zero, none) = (sn.eq(0.0), T::splat(0.0));
    let v = [
        T::select(zero, none, q[0] * k),
        T::select(zero, none, q[1] * k),
        T::select(zero, none, q[2] * k),
    ];
    (v, ok)
}

/// The half-angle rotation vector `v θ` of a unit `(v sinθ, cosθ)` (`θ` by the standard
/// library's `atan2`), for `w >= 0` or taking the angle as given.
#[inline]
pub fn log(q: &Quat) -> [f64; 3] {
    log_by::<f64, Std>(q).0
}

/// [`log`] with the polynomial `atan2` of `kernels` (within 5e-16 of the library's); on a
/// block, the lanes where it held.
#[inline(always)]
pub(crate) fn log_fast<T: Real>(q: &[T; 4]) -> ([T; 3], T::Mask) {
    log_by::<T, Fast>(q)
}

/// The inverse of [`log_by`]: `exp(v θ) = (v sinθ, cosθ)` for a unit axis `v`.
#[inline(always)]
fn exp_by<T: Real, A: Angles<T>>(v: &[T; 3]) -> [T; 4] {
    let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (s, c) = A::sin_cos(th);
    let k = s / th;
    let zero = th.eq(0.0);
    let (none, one) = (T::splat(0.0), T::splat(1.0));
    [
        T::select(zero, none, v[0] * k),
        T::select(zero, none, v[1] * k),
        T::select(zero, none, v[2] * k),
        T::select(zero, one, c),
    ]
}

/// The inverse of [`log`]: `exp(v θ) = (v sinθ, cosθ)` for a unit axis `v` (by the
/// standard library's `sin_cos`).
#[inline]
pub fn exp(v: &[f64; 3]) -> Quat {
    exp_by::<f64, Std>(v)
}

/// [`exp`] with the polynomial `sin_cos` of `kernels` (within 5e-16 of the library's).
#[inline(always)]
pub(crate) fn exp_fast<T: Real>(v: &[T; 3]) -> [T; 4] {
    exp_by::<T, Fast>(v)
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
pub(crate) struct Arc<T> {
    p: [T; 4],
    r: [T; 4],
    phi: T,
    /// `q - p` for the degenerate arc (then `r = 0`, `φ = 0`), else zero.
    chord: [T; 4],
}

impl<T: Real> Arc<T> {
    /// The arc from `p` to `q` (both unit length) with `φ = atan2(|perp|, d)` computed by
    /// `A`, and where its `atan2` held (a degenerate arc needs no angle).
    #[inline(always)]
    fn new_by<A: Angles<T>>(p: &[T; 4], q: &[T; 4]) -> (Self, T::Mask) {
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
        let chord = (len.lt(1e-12) & d.gt(0.0)) | len.lt(1e-300);
        let (phi, ok) = A::atan2(len, d);
        let none = T::splat(0.0);
        let arc = Arc {
            p: *p,
            r: [
                T::select(chord, none, perp[0] / len),
                T::select(chord, none, perp[1] / len),
                T::select(chord, none, perp[2] / len),
                T::select(chord, none, perp[3] / len),
            ],
            phi: T::select(chord, none, phi),
            chord: [
                T::select(chord, q[0] - p[0], none),
                T::select(chord, q[1] - p[1], none),
                T::select(chord, q[2] - p[2], none),
                T::select(chord, q[3] - p[3], none),
            ],
        };
        (arc, ok | chord)
    }

    /// [`Arc::new`] with the polynomial `atan2` of `kernels` (within 5e-16 of the
    /// library's); on a block, the lanes where it held.
    #[inline(always)]
    pub(crate) fn new_fast(p: &[T; 4], q: &[T; 4]) -> (Self, T::Mask) {
        Arc::new_by::<Fast>(p, q)
    }

    /// The arc from unit `p` to `exp(v) p` (`v` a half-angle rotation vector), from `v`
    /// rather than the two ends: `φ = |v|` and `r = v̂ p`, so no `atan2`; and whether
    /// `1e-12 < |v| <= 1.5`, where it applies (outside it, tiny arcs are chords and long ones
    /// are [`Arc::new`]'s).
    #[inline(always)]
    pub(crate) fn about(p: &[T; 4], v: &[T; 3]) -> (Self, T::Mask) {
        let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let ok = th.gt(1e-12) & th.le(1.5);
        let axis = [v[0] / th, v[1] / th, v[2] / th, T::splat(0.0)];
        let none = T::splat(0.0);
        let arc = Arc {
            p: *p,
            r: mul(&axis, p),
            phi: th,
            chord: [none; 4],
        };
        (arc, ok)
    }

    /// The point at fraction `s` of the arc.
    #[inline(always)]
    pub(crate) fn at(&self, s: T) -> [T; 4] {
        let (sn, cs) = (s * self.phi).sin_cos();
        let (p, r, c) = (&self.p, &self.r, &self.chord);
        [
            p[0] * cs + r[0] * sn + s * c[0],
            p[1] * cs + r[1] * sn + s * c[1],
            p[2] * cs + r[2] * sn + s * c[2],
            p[3] * cs + r[3] * sn + s * c[3],
        ]
    }
}

impl Arc<f64> {
    /// All zero: the chord of nothing, for placeholders.
    pub(crate) const ZERO: Arc<f64> = Arc {
        p: [0.0; 4],
        r: [0.0; 4],
        phi: 0.0,
        chord: [0.0; 4],
    };

    /// The arc from `p` to `q` (both unit length).
    pub(crate) fn new(p: &Quat, q: &Quat) -> Self {
        Arc::new_by::<Std>(p, q).0
    }

    /// This arc as one lane of a loop over lanes.
    #[inline(always)]
    pub(crate) fn lane(&self) -> Arc<kernels::Lane> {
        let q = |v: &Quat| v.map(kernels::Lane);
        Arc {
            p: q(&self.p),
            r: q(&self.r),
            phi: kernels::Lane(self.phi),
            chord: q(&self.chord),
        }
    }
}

/// `slerp(p, q, s)` for unit `p`, `q` with no sign flip (the arc may be the long way).
#[inline(always)]
pub(crate) fn slerp<T: Real>(p: &[T; 4], q: &[T; 4], s: T) -> [T; 4] {
    let d = dot(p, q).clamp(-1.0, 1.0);
    // sin φ from the same d as φ = acos d: 1 - d is exact for d >= 1/2, so this is accurate
    // to a few ulps and consistent with φ.
    let one = T::splat(1.0);
    let sin = ((one - d) * (one + d)).sqrt();
    let small = sin.lt(1e-9);
    // sin((1 - s)φ) / sin φ = cos(sφ) - cos φ sin(sφ) / sin φ
    let (ss, cs) = (s * d.acos()).sin_cos();
    let b = ss / sin;
    let a = T::select(small, one - s, cs - d * b);
    let b = T::select(small, s, b);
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
