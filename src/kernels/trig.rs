//! `sin_cos`, `acos` and `atan2` as short polynomials: no calls and no branches, so that a
//! loop of them vectorizes and the work of neighbouring lanes overlaps. Accurate to a few
//! ulps; the tests hold them to the standard library within 5e-16. Each is one form: the
//! scalar functions guard the few arguments the polynomials do not cover with a call of
//! the standard library, which would keep a loop from vectorizing, so a loop over lanes
//! takes the polynomials alone and leaves those lanes to its caller.
//!
//! [`Trig`] names the choice, so that a rule of the curve math is written once and takes
//! its trigonometry as a type: [`Scalar`] for one value, [`Lane`] for one lane of a loop
//! over [`BLOCK`](super::BLOCK) lanes (the standard library's is the rule's own to add).

// The constants keep the digits they were derived with (fdlibm's split of π/2 and its atan,
// a 40-digit Chebyshev fit); f64 rounds them.
#![allow(clippy::excessive_precision)]

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// π/2 in two parts: the high part has 33 significant bits, so `k * PIO2_HI` is exact for
/// the small quotients `k` used here.
const PIO2_HI: f64 = 1.570_796_326_734_125_614_17;
const PIO2_LO: f64 = 6.077_100_506_506_192_249_32e-11;
/// The sign bit of an f64.
const SIGN: u64 = 1 << 63;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)`; arguments beyond ±1e5 (never met here) and NaN go to the standard
/// library.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > 1.0e5 || x.is_nan() {
        return x.sin_cos();
    }
    sin_cos_near(x)
}

/// [`sin_cos`] for |x| <= 1e5, branch-free (the quadrant comes from the rounding trick's
/// low bits).
#[inline(always)]
pub(crate) fn sin_cos_near(x: f64) -> (f64, f64) {
    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    // ROUND + k lies in [2^52, 2^53), whose ulp is 1: the low bits are k mod 4.
    // Odd q swaps (s, c) to (c, -s), q & 2 negates both.
    let q = shifted.to_bits();
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let (s, c) = kernel(r);
    // The quadrant's bits at the sign: `odd` is q's bit 0 there, `flip2` its bit 1. A
    // select on a sign bit is one blend instruction per pair.
    let odd = q << 63;
    let flip2 = (q << 62) & SIGN;
    let (a, b) = if (odd as i64) < 0 { (c, s) } else { (s, c) };
    (
        f64::from_bits(a.to_bits() ^ flip2),
        f64::from_bits(b.to_bits() ^ flip2 ^ odd),
    )
}

/// The polynomials of [`kernel`]: `S` for sin, `C` for cos.
const S: [f64; 6] = [
    -0.166_666_666_666_666_646_22,
    0.008_333_333_333_330_947_294_5,
    -0.000_198_412_698_367_567_725_28,
    2.755_731_610_161_787_443_7e-6,
    -2.505_113_165_023_518_147e-8,
    1.591_811_526_326_597_519_5e-10,
];
const C: [f64; 6] = [
    0.041_666_666_666_666_665_388,
    -0.001_388_888_888_888_739_649_2,
    0.000_024_801_587_298_764_560_771,
    -2.755_731_727_114_514_596_2e-7,
    2.087_614_614_655_861_158_2e-9,
    -1.138_262_364_747_460_463e-11,
];

/// sin and cos on |r| <= π/4 (plus rounding): `sin r = r + r³ S(r²)`,
/// `cos r = 1 - r²/2 + r⁴ C(r²)`, with `S` and `C` Chebyshev fits of degree 5 on
/// [0, (π/4)²], whose errors in sin and cos are below 1e-17.
#[inline(always)]
fn kernel(r: f64) -> (f64, f64) {
    let r2 = r * r;
    let ps = poly(r2, &S);
    let pc = poly(r2, &C);
    (r + r * r2 * ps, 1.0 - 0.5 * r2 + r2 * r2 * pc)
}

/// `c[0] + c[1] u + c[2] u² + …` by Estrin's scheme: pairs first, so the dependency chain
/// is logarithmic in the degree (the loops unroll; the length is a constant).
#[inline(always)]
fn poly<const N: usize>(u: f64, c: &[f64; N]) -> f64 {
    let mut buf = *c;
    let mut len = N;
    let mut p = u;
    while len > 1 {
        let half = len.div_ceil(2);
        for i in 0..half {
            // An odd length's last term has no partner: kept as is (`+ 0 p` would cost a
            // multiply and an add, and IEEE rules do not let the compiler drop it).
            buf[i] = if 2 * i + 1 < len {
                buf[2 * i] + buf[2 * i + 1] * p
            } else {
                buf[2 * i]
            };
        }
        len = half;
        p = p * p;
    }
    buf[0]
}

/// `(asin(x) / x - 1) / x²` as a polynomial in `u = x²` on [0, 1/4]: a Chebyshev fit of
/// degree 12 with error below 2e-17.
const ASIN: [f64; 13] = [
    0.166_666_666_666_666_678_27,
    0.074_999_999_999_984_329_332,
    0.044_642_857_146_355_429_783,
    0.030_381_944_138_531_247_287,
    0.022_372_172_942_149_887_875,
    0.017_352_392_720_869_972_942,
    0.013_971_212_973_552_933_304,
    0.011_479_177_415_184_905_896,
    0.010_322_814_350_185_779_287,
    0.005_457_506_718_640_358_300_4,
    0.017_400_879_442_694_022_443,
    -0.014_851_887_071_247_203_224,
    0.028_757_851_367_421_564_708,
];

/// asin on |x| <= 1/2.
#[inline(always)]
fn asin_small(x: f64) -> f64 {
    let u = x * x;
    x + x * u * poly(u, &ASIN)
}

/// `acos d` for `d` in [-1, 1] (clamped), branch-free: one polynomial on the argument that
/// applies (`acos a = 2 asin(sqrt((1 - a) / 2))` for |a| >= 1/2, where 1 - a is exact).
#[inline(always)]
pub(crate) fn acos(d: f64) -> f64 {
    let d = d.clamp(-1.0, 1.0);
    let a = d.abs();
    let big = a >= 0.5;
    let z = ((1.0 - a) * 0.5).sqrt();
    let x = if big { z } else { d };
    let s = asin_small(x);
    let t = 2.0 * s;
    let wide = if d < 0.0 { PI - t } else { t };
    if big {
        wide
    } else {
        FRAC_PI_2 - s
    }
}

/// fdlibm's `atan` at its breakpoints 1/2, 1, 3/2 and ∞, each in a high and a low part (the
/// high parts of `atan(1)` and `atan(∞)` are f64's π/4 and π/2).
const ATAN_HI: [f64; 4] = [
    4.636_476_090_008_060_935_15e-01,
    FRAC_PI_4,
    9.827_937_232_473_290_540_82e-01,
    FRAC_PI_2,
];
const ATAN_LO: [f64; 4] = [
    2.269_877_745_296_168_709_24e-17,
    3.061_616_997_868_383_017_93e-17,
    1.390_331_103_123_099_845_16e-17,
    6.123_233_995_736_766_035_87e-17,
];
/// fdlibm's odd polynomial for atan on |x| < 7/16.
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-01,
    -1.999_999_999_987_648_324_76e-01,
    1.428_571_427_250_346_637_11e-01,
    -1.111_111_040_546_235_578_80e-01,
    9.090_887_133_436_506_561_96e-02,
    -7.691_876_205_044_829_994_95e-02,
    6.661_073_137_387_531_206_69e-02,
    -5.833_570_133_790_573_486_45e-02,
    4.976_877_994_615_932_360_17e-02,
    -3.653_157_274_421_691_552_70e-02,
    1.628_582_011_536_578_236_23e-02,
];
/// The low part of π (π = `PI + PI_LO` to about 2^-106).
const PI_LO: f64 = 1.224_646_799_147_353_177_2e-16;

/// `atan2(y, x)` for finite `y >= 0` (the angles of the rotation curves: a length over a
/// cosine), as fdlibm computes it; what [`atan2_pos_covers`] does not cover goes to the
/// standard library.
#[inline(always)]
pub(crate) fn atan2_pos(y: f64, x: f64) -> f64 {
    if !atan2_pos_covers(y, x) {
        return y.atan2(x);
    }
    atan2_pos_near(y, x)
}

/// Whether [`atan2_pos_near`] computes `atan2(y, x)`: `y > 0` finite, `x` finite and
/// non-zero.
#[inline(always)]
pub(crate) fn atan2_pos_covers(y: f64, x: f64) -> bool {
    y > 0.0 && y.is_finite() && x.is_finite() && x != 0.0
}

/// [`atan2_pos`] where [`atan2_pos_covers`] holds, branch-free: fdlibm's reduction (x
/// itself, or `(x - c) / (1 + c x)` about c = 1/2, 1, 3/2, ∞) chosen by selects, then one
/// division and its odd polynomial.
#[inline(always)]
pub(crate) fn atan2_pos_near(y: f64, x: f64) -> f64 {
    let a = y / x.abs();
    let (num, den, id) = if a < 0.6875 {
        (2.0 * a - 1.0, 2.0 + a, 0)
    } else if a < 1.1875 {
        (a - 1.0, a + 1.0, 1)
    } else if a < 2.4375 {
        (a - 1.5, 1.0 + 1.5 * a, 2)
    } else {
        (-1.0, a, 3)
    };
    let small = a < 0.4375;
    let r = if small { a } else { num / den };
    let z = r * r;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let (hi, lo) = (ATAN_HI[id & 3], ATAN_LO[id & 3]);
    let reduced = hi - ((r * (s1 + s2) - lo) - r);
    let at = if small { r - r * (s1 + s2) } else { reduced };
    if x > 0.0 {
        at
    } else {
        PI - (at - PI_LO)
    }
}

/// The trigonometry a rule of the curve math takes. A type rather than a function
/// argument, so that it is inlined into the vector copies of its callers.
pub(crate) trait Trig {
    /// `(sin x, cos x)`.
    fn sin_cos(x: f64) -> (f64, f64);
    /// `atan2(y, x)` for `y >= 0`, and whether this form computed it.
    fn atan2_pos(y: f64, x: f64) -> (f64, bool);
}

/// The polynomials for one value: [`sin_cos`] and [`atan2_pos`], any argument.
pub(crate) struct Scalar;

impl Trig for Scalar {
    #[inline(always)]
    fn sin_cos(x: f64) -> (f64, f64) {
        sin_cos(x)
    }
    #[inline(always)]
    fn atan2_pos(y: f64, x: f64) -> (f64, bool) {
        (atan2_pos(y, x), true)
    }
}

/// The polynomials alone, for one lane of a loop over lanes: [`sin_cos_near`] (|x| <= 1e5:
/// a lane whose argument is not bounded so is the caller's to replace) and
/// [`atan2_pos_near`], which computes `atan2` where [`atan2_pos_covers`].
pub(crate) struct Lane;

impl Trig for Lane {
    #[inline(always)]
    fn sin_cos(x: f64) -> (f64, f64) {
        sin_cos_near(x)
    }
    #[inline(always)]
    fn atan2_pos(y: f64, x: f64) -> (f64, bool) {
        (atan2_pos_near(y, x), atan2_pos_covers(y, x))
    }
}

/// Pairs per block of [`atan2_pos_each`]: a block whose pairs the polynomial all covers
/// is taken in lanes, any other one pair by pair.
const ATAN2_BLOCK: usize = 16;

super::wide_vectors! {
    /// Each pair `(y, x)` of `yx` (`y >= 0`) into `(y, atan2(y, x))`, by [`atan2_pos`]: in
    /// blocks, each taken by the polynomial alone in lanes when it covers every pair of the
    /// block, else pair by pair (the standard library's where it does not cover). The same
    /// numbers as `atan2_pos` of each pair.
    pub(crate) fn atan2_pos_each(yx: &mut [(f64, f64)]) {
        for block in yx.chunks_mut(ATAN2_BLOCK) {
            let mut out = [0.0; ATAN2_BLOCK];
            let mut all = true;
            for (o, &(y, x)) in out.iter_mut().zip(block.iter()) {
                *o = atan2_pos_near(y, x);
                all &= atan2_pos_covers(y, x);
            }
            if all {
                for (p, o) in block.iter_mut().zip(out) {
                    p.1 = o;
                }
            } else {
                for p in block.iter_mut() {
                    p.1 = atan2_pos(p.0, p.1);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_pos_each_is_atan2_pos_of_each_pair() {
        // Blocks covered whole, and blocks with a zero `y`, a zero `x` or a non-finite pair.
        let mut pairs: Vec<(f64, f64)> = (0..100)
            .map(|k| {
                let a = k as f64 * 0.031;
                (a.sin().abs(), a.cos())
            })
            .collect();
        pairs[20] = (0.0, 1.0);
        pairs[40] = (0.5, 0.0);
        pairs[60] = (f64::INFINITY, 1.0);
        pairs[61] = (1.0, f64::NAN);
        for isa in super::super::ISAS {
            let mut got = pairs.clone();
            super::super::forcing(isa, || atan2_pos_each(&mut got));
            for (&(y, x), &(gy, a)) in pairs.iter().zip(&got) {
                assert_eq!(gy.to_bits(), y.to_bits());
                assert_eq!(a.to_bits(), atan2_pos(y, x).to_bits(), "{isa:?} {y} {x}");
            }
        }
    }

    #[test]
    fn a_lane_gives_the_bits_of_a_scalar_where_it_holds() {
        let mut xs: Vec<f64> = (-4000..=4000).map(|i| i as f64 * 0.000_9).collect();
        xs.extend([
            0.0, -0.0, 0.4375, 0.6875, 1.1875, 2.4375, 1e-300, 99_999.0, -99_999.0,
        ]);
        let bits = |(a, b): (f64, f64)| (a.to_bits(), b.to_bits());
        for (i, &x) in xs.iter().enumerate() {
            assert_eq!(bits(Lane::sin_cos(x)), bits(Scalar::sin_cos(x)), "{x}");
            let y = 0.3 + (i as f64 * 0.7).sin().abs();
            for (y, x) in [(y, x), (x, y)] {
                let ((a, ok), (a0, _)) = (Lane::atan2_pos(y, x), Scalar::atan2_pos(y, x));
                assert_eq!(ok, atan2_pos_covers(y, x));
                if ok {
                    assert_eq!(a.to_bits(), a0.to_bits(), "{y} {x}");
                }
            }
        }
    }

    #[test]
    fn sin_cos_matches_std() {
        assert_eq!(PIO2_HI + PIO2_LO, FRAC_PI_2);
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1.7e-4 + (i as f64 * 0.61).sin() * 1e-5;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 5e-16, "{worst}");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(3.0e6), 3.0e6f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn acos_matches_std() {
        let mut worst: f64 = 0.0;
        let mut worst_rel: f64 = 0.0;
        for i in -400_000..=400_000 {
            let d = i as f64 / 400_000.0;
            let (a, a0) = (acos(d), d.acos());
            worst = worst.max((a - a0).abs());
            if a0 > 0.0 {
                worst_rel = worst_rel.max((a - a0).abs() / a0);
            }
        }
        // Near d = 1 (tiny angles), relative accuracy matters.
        for k in 1..200 {
            let d = 1.0 - (k as f64) * 1e-14 * (k as f64);
            let (a, a0) = (acos(d), d.acos());
            worst_rel = worst_rel.max((a - a0).abs() / a0);
        }
        assert!(worst < 5e-16, "{worst}");
        assert!(worst_rel < 5e-16, "{worst_rel}");
        assert_eq!(acos(1.0), 0.0);
        assert_eq!(acos(-1.0), PI);
        assert_eq!(acos(2.0), 0.0);
    }

    #[test]
    fn atan2_pos_matches_std() {
        let mut worst: f64 = 0.0;
        let mut worst_rel: f64 = 0.0;
        for i in 0..=200_000 {
            let a = i as f64 * (PI / 200_000.0);
            for r in [1.0, 0.37, 3.1e-7, 2.9e5] {
                let (y, x) = (r * a.sin(), r * a.cos());
                let (z, z0) = (atan2_pos(y, x), y.atan2(x));
                worst = worst.max((z - z0).abs());
                if z0 > 0.0 {
                    worst_rel = worst_rel.max((z - z0).abs() / z0);
                }
            }
        }
        // Tiny angles, as between neighbouring keys, where relative accuracy matters.
        for k in 1..2000 {
            let y = k as f64 * 1.3e-9;
            let (z, z0) = (atan2_pos(y, 1.0 - y * y / 2.0), y.atan2(1.0 - y * y / 2.0));
            worst_rel = worst_rel.max((z - z0).abs() / z0);
        }
        assert!(worst < 5e-16, "{worst}");
        assert!(worst_rel < 5e-16, "{worst_rel}");
        assert_eq!(atan2_pos(0.0, -1.0), PI);
        assert_eq!(atan2_pos(0.0, 1.0), 0.0);
        assert_eq!(atan2_pos(1.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2_pos(1e300, 1e-300), FRAC_PI_2);
        assert!(atan2_pos(f64::NAN, 1.0).is_nan());
        assert_eq!(atan2_pos(-1.0, 1.0), (-1.0f64).atan2(1.0));
    }
}
