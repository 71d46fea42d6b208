//! [`Real`]: the numbers a rule of the curve math is written once for: `f64`, for one
//! value, and [`Lane`], for one lane of a loop over [`BLOCK`] lanes that the compiler turns
//! into vector instructions (two, four or eight lanes each, in the copies of
//! `wide_vectors!`).
//!
//! A rule written over `T: Real` reads as scalar code: `a * b + c`, `x.sqrt()`, and a
//! [`Real::select`] where scalar code would branch (both sides computed, one kept: the same
//! bits as the branch on the side kept), so that a loop of it has no branch and
//! vectorizes. The two types differ only where the `f64` form guards the arguments a
//! polynomial does not cover with a call of the standard library: a `Lane` takes the
//! polynomial and tells its caller which lanes to compute by the `f64` form instead.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::trig;

/// Lanes per block of a loop over lanes. At 16 lanes the rotation bake's block stays in the
/// instruction cache.
pub(crate) const BLOCK: usize = 16;

/// A number type of the curve math: `f64`, or a [`Lane`].
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A truth value per lane.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// The square root.
    fn sqrt(self) -> Self;
    /// `f64::clamp` to `[lo, hi]`.
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// `self < x`.
    fn lt(self, x: f64) -> Self::Mask;
    /// `self > x`.
    fn gt(self, x: f64) -> Self::Mask;
    /// `self <= x`.
    fn le(self, x: f64) -> Self::Mask;
    /// `self == x`.
    fn eq(self, x: f64) -> Self::Mask;
    /// Finite (not infinite, not NaN).
    fn is_finite(self) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// [`trig::sin_cos`]; a [`Lane`] takes [`trig::sin_cos_near`] (|x| <= 1e5: a lane whose
    /// argument is not bounded so is the caller's to replace).
    fn sin_cos(self) -> (Self, Self);
    /// [`trig::acos`].
    fn acos(self) -> Self;
    /// [`trig::atan2_pos`]`(self, x)` and where it holds: everywhere for `f64`; for a
    /// [`Lane`], where [`trig::atan2_pos_covers`], which takes [`trig::atan2_pos_near`] (the
    /// other lanes are the caller's to replace).
    fn atan2_pos(self, x: Self) -> (Self, Self::Mask);
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn lt(self, x: f64) -> bool {
        self < x
    }
    #[inline(always)]
    fn gt(self, x: f64) -> bool {
        self > x
    }
    #[inline(always)]
    fn le(self, x: f64) -> bool {
        self <= x
    }
    #[inline(always)]
    fn eq(self, x: f64) -> bool {
        self == x
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        trig::sin_cos(self)
    }
    #[inline(always)]
    fn acos(self) -> Self {
        trig::acos(self)
    }
    #[inline(always)]
    fn atan2_pos(self, x: Self) -> (Self, bool) {
        (trig::atan2_pos(self, x), true)
    }
}

/// One lane of a loop over lanes: an `f64` whose trigonometry is the polynomials alone.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub(crate) struct Lane(pub(crate) f64);

/// `Lane op Lane`, as `f64 op f64`.
macro_rules! lanewise {
    ($($op:ident $f:ident),*) => {$(
        impl $op for Lane {
            type Output = Lane;
            #[inline(always)]
            fn $f(self, b: Lane) -> Lane {
                Lane(self.0.$f(b.0))
            }
        }
    )*};
}
lanewise!(Add add, Sub sub, Mul mul, Div div);

impl Neg for Lane {
    type Output = Lane;
    #[inline(always)]
    fn neg(self) -> Lane {
        Lane(-self.0)
    }
}

impl Real for Lane {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Lane(x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lane(self.0.sqrt())
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        Lane(self.0.clamp(lo, hi))
    }
    #[inline(always)]
    fn lt(self, x: f64) -> bool {
        self.0 < x
    }
    #[inline(always)]
    fn gt(self, x: f64) -> bool {
        self.0 > x
    }
    #[inline(always)]
    fn le(self, x: f64) -> bool {
        self.0 <= x
    }
    #[inline(always)]
    fn eq(self, x: f64) -> bool {
        self.0 == x
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.0.is_finite()
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = trig::sin_cos_near(self.0);
        (Lane(s), Lane(c))
    }
    #[inline(always)]
    fn acos(self) -> Self {
        Lane(trig::acos(self.0))
    }
    #[inline(always)]
    fn atan2_pos(self, x: Self) -> (Self, bool) {
        let (y, x) = (self.0, x.0);
        (
            Lane(trig::atan2_pos_near(y, x)),
            trig::atan2_pos_covers(y, x),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Arguments of every kind a lane meets: ordinary, at the polynomials' breakpoints, signed
    /// zeros, and the ones the `f64` forms leave to the standard library.
    fn arguments() -> Vec<f64> {
        let mut v: Vec<f64> = (-4000..=4000).map(|i| i as f64 * 0.000_9).collect();
        v.extend([
            0.0, -0.0, 0.4375, 0.6875, 1.1875, 2.4375, 0.5, -0.5, 1.0, -1.0,
        ]);
        v.extend([1e-300, 99_999.0, -99_999.0]);
        v
    }

    #[test]
    fn a_lane_gives_the_bits_of_f64_where_it_holds() {
        let bits = |x: f64| x.to_bits();
        for (i, &x) in arguments().iter().enumerate() {
            let y = 0.3 + (i as f64 * 0.7).sin().abs();
            let (sn, cs) = Lane(x).sin_cos();
            let (s0, c0) = Real::sin_cos(x);
            assert_eq!((bits(sn.0), bits(cs.0)), (bits(s0), bits(c0)), "{x}");
            assert_eq!(bits(Lane(x).acos().0), bits(Real::acos(x)), "{x}");
            let (at, ok) = Lane(y).atan2_pos(Lane(x));
            assert_eq!(ok, trig::atan2_pos_covers(y, x));
            if ok {
                assert_eq!(bits(at.0), bits(Real::atan2_pos(y, x).0), "{y} {x}");
            }
            let (a, b) = (Lane(x), Lane(y));
            assert_eq!(bits((a * b + (a - b) / b).0), bits(x * y + (x - y) / y));
        }
    }
}
