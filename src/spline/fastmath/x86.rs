//! AVX2 forms of the lane functions [`super::sin_cos_lane`] and [`super::acos_lane`] for a
//! block of lanes, written with intrinsics so that their constants are memory operands.
//!
//! Auto-vectorized, every constant of these polynomials costs a broadcast instruction
//! before the operation that uses it (AVX2 cannot fold a broadcast into an arithmetic
//! instruction, and 16 registers cannot hold 20 constants): about 40 instructions per
//! sample of the rotation bake. Here the constants sit in a table of full vectors that the
//! compiler is not allowed to see into ([`std::hint::black_box`]), so each one is loaded
//! by the instruction that uses it.
//!
//! Each lane performs exactly the operations of the scalar lane functions, in the same
//! order, and no FMA: the same bits (the tests check every lane against them).

use super::super::lanes::x86::{load4 as lanes_at, store4 as store_at};
use super::super::lanes::{Scalars, BLOCK};

const _: () = assert!(BLOCK == 16);
use super::{ASIN, C, FRAC_2_PI, PIO2_HI, PIO2_LO, ROUND, S};
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_and_pd, _mm256_blendv_pd, _mm256_castpd_si256,
    _mm256_castsi256_pd, _mm256_cmp_pd, _mm256_loadu_pd, _mm256_max_pd, _mm256_min_pd,
    _mm256_mul_pd, _mm256_slli_epi64, _mm256_sqrt_pd, _mm256_sub_pd, _mm256_xor_pd, _CMP_GE_OQ,
    _CMP_LT_OQ,
};
use std::f64::consts::{FRAC_PI_2, PI};

/// One number in every lane of a vector.
type Splat = [f64; 4];

/// `[c; 4]` of every coefficient.
const fn splat<const N: usize>(c: [f64; N]) -> [Splat; N] {
    let mut out = [[0.0; 4]; N];
    let mut i = 0;
    while i < N {
        out[i] = [c[i]; 4];
        i += 1;
    }
    out
}

/// The constants, one full vector each.
#[repr(C, align(32))]
struct Table {
    s: [Splat; 6],
    c: [Splat; 6],
    asin: [Splat; 13],
    frac_2_pi: Splat,
    round: Splat,
    pio2_hi: Splat,
    pio2_lo: Splat,
    one: Splat,
    minus_one: Splat,
    half: Splat,
    two: Splat,
    pi: Splat,
    frac_pi_2: Splat,
    zero: Splat,
    /// `-0.0`: the sign bit alone.
    sign: Splat,
    /// Every bit but the sign.
    magnitude: Splat,
}

static TABLE: Table = Table {
    s: splat(S),
    c: splat(C),
    asin: splat(ASIN),
    frac_2_pi: [FRAC_2_PI; 4],
    round: [ROUND; 4],
    pio2_hi: [PIO2_HI; 4],
    pio2_lo: [PIO2_LO; 4],
    one: [1.0; 4],
    minus_one: [-1.0; 4],
    half: [0.5; 4],
    two: [2.0; 4],
    pi: [PI; 4],
    frac_pi_2: [FRAC_PI_2; 4],
    zero: [0.0; 4],
    sign: [-0.0; 4],
    magnitude: [f64::from_bits(!(1 << 63)); 4],
};

/// The table, through a reference the optimizer cannot see into: loads from it stay
/// loads, which fold into the instructions that use them.
#[inline(always)]
fn table() -> &'static Table {
    std::hint::black_box(&TABLE)
}

/// The four numbers of `v` as a vector (unaligned).
#[target_feature(enable = "avx2")]
#[inline]
fn load(v: &[f64; 4]) -> __m256d {
    // SAFETY: `v` is four readable f64.
    unsafe { _mm256_loadu_pd(v.as_ptr()) }
}

/// [`super::poly`] on vectors: the same pairs in the same order ([`super::estrin!`]).
#[target_feature(enable = "avx2")]
#[inline]
fn poly<const N: usize>(u: __m256d, c: &[Splat; N]) -> __m256d {
    let buf: [__m256d; N] = std::array::from_fn(|i| load(&c[i]));
    super::estrin!(u, buf, _mm256_add_pd, _mm256_mul_pd)
}

/// [`super::sin_cos_lane`] of four lanes.
#[target_feature(enable = "avx2")]
#[inline]
fn sin_cos4(k: &Table, x: __m256d) -> (__m256d, __m256d) {
    let shifted = _mm256_add_pd(_mm256_mul_pd(x, load(&k.frac_2_pi)), load(&k.round));
    let q = _mm256_sub_pd(shifted, load(&k.round));
    let r = _mm256_sub_pd(
        _mm256_sub_pd(x, _mm256_mul_pd(q, load(&k.pio2_hi))),
        _mm256_mul_pd(q, load(&k.pio2_lo)),
    );
    // `kernel`: r + (r r²) S(r²), and (1 - r²/2) + (r² r²) C(r²).
    let r2 = _mm256_mul_pd(r, r);
    let ps = poly(r2, &k.s);
    let pc = poly(r2, &k.c);
    let s = _mm256_add_pd(r, _mm256_mul_pd(_mm256_mul_pd(r, r2), ps));
    let c = _mm256_add_pd(
        _mm256_sub_pd(load(&k.one), _mm256_mul_pd(load(&k.half), r2)),
        _mm256_mul_pd(_mm256_mul_pd(r2, r2), pc),
    );
    // The quadrant's bits 0 and 1 at the sign; a blend selects by the sign bit.
    let bits = _mm256_castpd_si256(shifted);
    let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(bits));
    let flip2 = _mm256_and_pd(
        _mm256_castsi256_pd(_mm256_slli_epi64::<62>(bits)),
        load(&k.sign),
    );
    let a = _mm256_blendv_pd(s, c, odd);
    let b = _mm256_blendv_pd(c, s, odd);
    (
        _mm256_xor_pd(a, flip2),
        _mm256_xor_pd(_mm256_xor_pd(b, flip2), odd),
    )
}

/// [`super::sin_cos_lane`] of every lane of `x` into `sin` and `cos`.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn sin_cos(x: &Scalars, sin: &mut Scalars, cos: &mut Scalars) {
    for g in [0, 4, 8, 12] {
        // A new opaque reference per vector: loaded once and shared, the constants would
        // be spilled to the stack and reloaded, which costs as much as the broadcasts.
        let (s, c) = sin_cos4(table(), lanes_at(x, g));
        store_at(sin, g, s);
        store_at(cos, g, c);
    }
}

/// [`super::acos_lane`] of four lanes.
#[target_feature(enable = "avx2")]
#[inline]
fn acos4(k: &Table, d: __m256d) -> __m256d {
    // `clamp(-1, 1)`: max then min, each returning its second operand for a NaN, as
    // `clamp` returns a NaN.
    let d = _mm256_min_pd(load(&k.one), _mm256_max_pd(load(&k.minus_one), d));
    let a = _mm256_and_pd(d, load(&k.magnitude));
    let big = _mm256_cmp_pd::<_CMP_GE_OQ>(a, load(&k.half));
    let z = _mm256_sqrt_pd(_mm256_mul_pd(_mm256_sub_pd(load(&k.one), a), load(&k.half)));
    let x = _mm256_blendv_pd(d, z, big);
    // `asin_small`: x + (x u) P(u), u = x².
    let u = _mm256_mul_pd(x, x);
    let s = _mm256_add_pd(x, _mm256_mul_pd(_mm256_mul_pd(x, u), poly(u, &k.asin)));
    let t = _mm256_mul_pd(load(&k.two), s);
    let negative = _mm256_cmp_pd::<_CMP_LT_OQ>(d, load(&k.zero));
    let wide = _mm256_blendv_pd(t, _mm256_sub_pd(load(&k.pi), t), negative);
    _mm256_blendv_pd(_mm256_sub_pd(load(&k.frac_pi_2), s), wide, big)
}

/// [`super::acos_lane`] of every lane of `d` into `out`.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn acos(d: &Scalars, out: &mut Scalars) {
    for g in [0, 4, 8, 12] {
        // A new opaque reference per vector, as in `sin_cos`.
        store_at(out, g, acos4(table(), lanes_at(d, g)));
    }
}

#[cfg(test)]
mod tests {
    use super::super::{acos_lane, sin_cos_lane};
    use super::*;

    /// Whether this CPU runs the functions under test.
    fn avx2() -> bool {
        std::arch::is_x86_feature_detected!("avx2")
    }

    #[test]
    fn sin_cos_gives_the_bits_of_the_lane_function() {
        if !avx2() {
            return;
        }
        let mut values: Vec<f64> = (-20_000..=20_000).map(|i| i as f64 * 0.000_37).collect();
        values.extend([0.0, -0.0, 1e-300, -1e-300, 99_999.0, -99_999.0, f64::NAN]);
        for &x in &[FRAC_PI_2, PI, 2.0 * PI] {
            values.extend([x, x.next_up(), x.next_down(), -x]);
        }
        for chunk in values.chunks(BLOCK) {
            let mut x = [0.0; BLOCK];
            x[..chunk.len()].copy_from_slice(chunk);
            let (mut s, mut c) = ([0.0; BLOCK], [0.0; BLOCK]);
            // SAFETY: the CPU has AVX2 (checked above).
            unsafe { sin_cos(&x, &mut s, &mut c) };
            for l in 0..BLOCK {
                let (s0, c0) = sin_cos_lane(x[l]);
                assert_eq!(
                    (s[l].to_bits(), c[l].to_bits()),
                    (s0.to_bits(), c0.to_bits()),
                    "{}",
                    x[l]
                );
            }
        }
    }

    #[test]
    fn acos_gives_the_bits_of_the_lane_function() {
        if !avx2() {
            return;
        }
        let mut values: Vec<f64> = (-20_000..=20_000).map(|i| i as f64 / 19_000.0).collect();
        values.extend([0.0, -0.0, 0.5, -0.5, 1.0, -1.0, f64::NAN, f64::INFINITY]);
        values.extend([
            0.5f64.next_down(),
            (-0.5f64).next_up(),
            1.0 - 1e-16,
            -1.0 + 1e-16,
        ]);
        for chunk in values.chunks(BLOCK) {
            let mut d = [0.0; BLOCK];
            d[..chunk.len()].copy_from_slice(chunk);
            let mut a = [0.0; BLOCK];
            // SAFETY: the CPU has AVX2 (checked above).
            unsafe { acos(&d, &mut a) };
            for l in 0..BLOCK {
                assert_eq!(a[l].to_bits(), acos_lane(d[l]).to_bits(), "{}", d[l]);
            }
        }
    }
}
