//! [`Real`]: the numbers a rule of the curve math is written once for, and run on one lane
//! (`f64`) or on a [`Block`] of [`BLOCK`] lanes.
//!
//! A rule written over `T: Real` reads as scalar code: `a * b + c`, `x.sqrt()`, and a
//! [`Real::select`] where scalar code would branch (both sides computed, one kept: the same
//! bits as the branch on the side kept). On a `Block` every operation is a plain loop over
//! independent lanes, which the compiler turns into vector instructions (two, four or eight
//! lanes each, in the copies of `wide_vectors!`); each lane does exactly the operations of
//! the `f64` form, in the same order, so the results are the same bits.

// Lanes are indexed explicitly: the form the vectorizer handles best.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::trig;

/// Lanes per [`Block`]. Each loop over a block is unrolled completely; at 16 lanes the
/// rotation bake's block stays in the instruction cache.
pub(crate) const BLOCK: usize = 16;

/// A number type of the curve math: `f64`, or a [`Block`] of lanes.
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
    /// [`trig::sin_cos`]; a lane of a block takes [`trig::sin_cos_near`] (|x| <= 1e5: a
    /// lane whose argument is not bounded so is the caller's to replace).
    fn sin_cos(self) -> (Self, Self);
    /// [`trig::acos`].
    fn acos(self) -> Self;
    /// [`trig::atan2_pos`]`(self, x)` and where it holds: everywhere for `f64`; for a block,
    /// the lanes [`trig::atan2_pos_covers`], which take [`trig::atan2_pos_near`] (the others
    /// are the caller's to replace).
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

/// [`BLOCK`] numbers, one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Block(pub(crate) [f64; BLOCK]);

/// A truth value per lane of a [`Block`], as the vector compares give it: every bit set
/// (true) or none (false), so that a select is three bitwise operations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lanes([u64; BLOCK]);

impl Block {
    /// Every lane zero.
    pub(crate) const ZERO: Block = Block([0.0; BLOCK]);
}

/// `$e` of each lane's number `$x` of block `$v`, into a new array of `$zero`s (a loop,
/// not a closure: a closure is compiled without the caller's vector instructions).
macro_rules! each {
    ($v:expr, $zero:expr, |$x:ident| $e:expr) => {{
        let mut out = [$zero; BLOCK];
        for l in 0..BLOCK {
            let $x = $v.0[l];
            out[l] = $e;
        }
        out
    }};
}

impl Lanes {
    /// Whether every lane holds.
    #[inline(always)]
    pub(crate) fn all(self) -> bool {
        self.0.iter().all(|&x| x == TRUE)
    }

    /// Whether lane `l` holds (false past the last lane).
    #[inline(always)]
    pub(crate) fn lane(self, l: usize) -> bool {
        self.0.get(l) == Some(&TRUE)
    }
}

/// A lane's truth: every bit set.
const TRUE: u64 = u64::MAX;

/// `b` as a lane's truth.
#[inline(always)]
fn truth(b: bool) -> u64 {
    if b {
        TRUE
    } else {
        0
    }
}

/// `Block op Block`, lane by lane.
macro_rules! lanewise {
    ($($op:ident $f:ident),*) => {$(
        impl $op for Block {
            type Output = Block;
            #[inline(always)]
            fn $f(self, b: Block) -> Block {
                let mut out = [0.0; BLOCK];
                for l in 0..BLOCK {
                    out[l] = self.0[l].$f(b.0[l]);
                }
                Block(out)
            }
        }
    )*};
}
lanewise!(Add add, Sub sub, Mul mul, Div div);

impl Neg for Block {
    type Output = Block;
    #[inline(always)]
    fn neg(self) -> Block {
        Block(each!(self, 0.0, |x| -x))
    }
}

/// `Lanes op Lanes`, lane by lane.
macro_rules! maskwise {
    ($($op:ident $f:ident),*) => {$(
        impl $op for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $f(self, b: Lanes) -> Lanes {
                let mut out = [0; BLOCK];
                for l in 0..BLOCK {
                    out[l] = self.0[l].$f(b.0[l]);
                }
                Lanes(out)
            }
        }
    )*};
}
maskwise!(BitAnd bitand, BitOr bitor);

impl Not for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn not(self) -> Lanes {
        let mut out = [0; BLOCK];
        for l in 0..BLOCK {
            out[l] = !self.0[l];
        }
        Lanes(out)
    }
}

impl Real for Block {
    type Mask = Lanes;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Block([x; BLOCK])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Block(each!(self, 0.0, |x| x.sqrt()))
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        Block(each!(self, 0.0, |x| x.clamp(lo, hi)))
    }
    #[inline(always)]
    fn lt(self, x: f64) -> Lanes {
        Lanes(each!(self, 0, |v| truth(v < x)))
    }
    #[inline(always)]
    fn gt(self, x: f64) -> Lanes {
        Lanes(each!(self, 0, |v| truth(v > x)))
    }
    #[inline(always)]
    fn le(self, x: f64) -> Lanes {
        Lanes(each!(self, 0, |v| truth(v <= x)))
    }
    #[inline(always)]
    fn eq(self, x: f64) -> Lanes {
        Lanes(each!(self, 0, |v| truth(v == x)))
    }
    #[inline(always)]
    fn is_finite(self) -> Lanes {
        Lanes(each!(self, 0, |v| truth(v.is_finite())))
    }
    #[inline(always)]
    fn select(m: Lanes, a: Self, b: Self) -> Self {
        let mut out = [0.0; BLOCK];
        for l in 0..BLOCK {
            let (a, b, m) = (a.0[l].to_bits(), b.0[l].to_bits(), m.0[l]);
            out[l] = f64::from_bits((a & m) | (b & !m));
        }
        Block(out)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (mut sin, mut cos) = ([0.0; BLOCK], [0.0; BLOCK]);
        for l in 0..BLOCK {
            (sin[l], cos[l]) = trig::sin_cos_near(self.0[l]);
        }
        (Block(sin), Block(cos))
    }
    #[inline(always)]
    fn acos(self) -> Self {
        Block(each!(self, 0.0, |x| trig::acos(x)))
    }
    #[inline(always)]
    fn atan2_pos(self, x: Self) -> (Self, Lanes) {
        let mut out = [0.0; BLOCK];
        let mut ok = [0; BLOCK];
        for l in 0..BLOCK {
            out[l] = trig::atan2_pos_near(self.0[l], x.0[l]);
            ok[l] = truth(trig::atan2_pos_covers(self.0[l], x.0[l]));
        }
        (Block(out), Lanes(ok))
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
    fn every_lane_gives_the_bits_of_f64() {
        let xs = arguments();
        let bits = |x: f64| x.to_bits();
        for chunk in xs.chunks(BLOCK) {
            let mut x = Block::splat(0.25);
            x.0[..chunk.len()].copy_from_slice(chunk);
            let y = Block(std::array::from_fn(|l| 0.3 + (l as f64 * 0.7).sin().abs()));
            let (sn, cs) = x.sin_cos();
            let (at, ok) = y.atan2_pos(x);
            let ac = x.acos();
            let arith = x * y + (x - y) / y;
            for l in 0..BLOCK {
                let (s0, c0) = Real::sin_cos(x.0[l]);
                assert_eq!(
                    (bits(sn.0[l]), bits(cs.0[l])),
                    (bits(s0), bits(c0)),
                    "{}",
                    x.0[l]
                );
                assert_eq!(bits(ac.0[l]), bits(Real::acos(x.0[l])), "{}", x.0[l]);
                let a0 = Real::atan2_pos(y.0[l], x.0[l]).0;
                assert_eq!(ok.lane(l), trig::atan2_pos_covers(y.0[l], x.0[l]));
                if ok.lane(l) {
                    assert_eq!(bits(at.0[l]), bits(a0), "{} {}", y.0[l], x.0[l]);
                }
                let (xl, yl) = (x.0[l], y.0[l]);
                assert_eq!(bits(arith.0[l]), bits(xl * yl + (xl - yl) / yl));
            }
        }
    }

    #[test]
    fn masks_and_selects_are_lane_by_lane() {
        let x = Block(std::array::from_fn(|l| l as f64 - 7.5));
        let m = x.lt(0.0) & !x.eq(-0.5) | x.gt(6.0);
        let picked = Block::select(m, x, -x);
        for l in 0..BLOCK {
            let v = x.0[l];
            let want = (v < 0.0 && v != -0.5) || v > 6.0;
            assert_eq!(m.lane(l), want);
            assert_eq!(picked.0[l], if want { v } else { -v });
        }
        assert!(Block::splat(1.0).le(1.0).all());
        assert!(x.is_finite().all());
        assert!(!Block::splat(f64::NAN).is_finite().lane(0));
        assert!(!m.lane(BLOCK));
    }
}
