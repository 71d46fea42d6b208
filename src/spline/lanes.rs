//! Structure-of-arrays quaternion arithmetic for blocks of [`BLOCK`] samples: the inner
//! loop of the log rotation bake (`log_grid.rs`).
//!
//! A [`Lanes`] holds `BLOCK` quaternions as four arrays (all x, all y, …), so every step is
//! a plain loop over `BLOCK` independent lanes that the compiler turns into vector
//! instructions, where the earlier array-of-quaternions form mostly ran one lane at a time.
//! Each lane performs exactly the operations of the scalar functions it mirrors
//! ([`super::quat::slerp`], [`super::fastmath::sin_cos`], [`super::quat::normalized`]), in the
//! same order, so the results are the same bits.
//!
//! [`wide_vectors!`] defines a function compiled for AVX-512F or AVX2 when the CPU has it
//! (x86-64): the same operations on eight or four lanes per instruction instead of two. It
//! enables no FMA, so no rounding changes. Where AVX2 is the widest, `sin_cos` and `acos`
//! go to the intrinsic forms of `fastmath::x86` instead. [`Cpu`] is the detected instruction
//! set as a token that only detection makes, passed down so that each block does not ask
//! the CPU again; [`x86`] holds the four-lane loads and stores the intrinsic forms share.

// Lanes are indexed explicitly: every loop reads several arrays at the same lane, the
// form the vectorizer handles best.
#![allow(clippy::needless_range_loop)]

use super::fastmath;

/// Samples per block. Each loop over a block is unrolled completely; at 16 lanes the
/// rotation bake's block is about 18 KB of code, which stays in the instruction cache
/// (32 lanes took 58 KB and ran no faster than the earlier four-sample code).
pub(crate) const BLOCK: usize = 16;

/// One number per lane.
pub(crate) type Scalars = [f64; BLOCK];

/// `BLOCK` quaternions, component-major: `c[0]` holds every lane's x, … `c[3]` every w.
#[derive(Clone, Copy)]
pub(crate) struct Lanes {
    pub(crate) c: [Scalars; 4],
}

impl Lanes {
    /// All lanes zero.
    pub(crate) const ZERO: Lanes = Lanes {
        c: [[0.0; BLOCK]; 4],
    };
}

/// Per-lane `dot(p, q)` as [`super::quat::dot`] computes it.
#[inline(always)]
pub(crate) fn dot(p: &Lanes, q: &Lanes) -> Scalars {
    let mut d = [0.0; BLOCK];
    for l in 0..BLOCK {
        d[l] = p.c[0][l] * q.c[0][l]
            + p.c[1][l] * q.c[1][l]
            + p.c[2][l] * q.c[2][l]
            + p.c[3][l] * q.c[3][l];
    }
    d
}

/// Per-lane [`fastmath::sin_cos_lane`].
#[inline(always)]
pub(crate) fn sin_cos(cpu: Cpu, x: &Scalars) -> (Scalars, Scalars) {
    let mut sin = [0.0; BLOCK];
    let mut cos = [0.0; BLOCK];
    sin_cos_into(cpu, x, &mut sin, &mut cos);
    (sin, cos)
}

/// [`sin_cos`] into `sin` and `cos`.
#[inline(always)]
pub(crate) fn sin_cos_into(cpu: Cpu, x: &Scalars, sin: &mut Scalars, cos: &mut Scalars) {
    if cpu.avx2_only() {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: the CPU supports AVX2 (`Cpu` is made only by detection), the only
            // requirement of calling a function compiled with it enabled.
            unsafe { fastmath::x86::sin_cos(x, sin, cos) };
            return;
        }
    }
    for l in 0..BLOCK {
        (sin[l], cos[l]) = fastmath::sin_cos_lane(x[l]);
    }
}

/// Per-lane [`fastmath::acos_lane`].
#[inline(always)]
pub(crate) fn acos(cpu: Cpu, d: &Scalars) -> Scalars {
    let mut phi = [0.0; BLOCK];
    if cpu.avx2_only() {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as in `sin_cos`.
            unsafe { fastmath::x86::acos(d, &mut phi) };
            return phi;
        }
    }
    for l in 0..BLOCK {
        phi[l] = fastmath::acos_lane(d[l]);
    }
    phi
}

/// Per-lane [`super::quat::mul`]`(a, b)`, the same expression.
#[inline(always)]
pub(crate) fn mul(a: &Lanes, b: &Lanes) -> Lanes {
    let [ax, ay, az, aw] = &a.c;
    let [bx, by, bz, bw] = &b.c;
    let mut out = Lanes::ZERO;
    for l in 0..BLOCK {
        out.c[0][l] = aw[l] * bx[l] + bw[l] * ax[l] + (ay[l] * bz[l] - az[l] * by[l]);
        out.c[1][l] = aw[l] * by[l] + bw[l] * ay[l] + (az[l] * bx[l] - ax[l] * bz[l]);
        out.c[2][l] = aw[l] * bz[l] + bw[l] * az[l] + (ax[l] * by[l] - ay[l] * bx[l]);
        out.c[3][l] = aw[l] * bw[l] - (ax[l] * bx[l] + ay[l] * by[l] + az[l] * bz[l]);
    }
    out
}

/// Per-lane [`super::quat::slerp`]`(p, q, s)`, branch-free.
#[inline(always)]
pub(crate) fn slerp(cpu: Cpu, p: &Lanes, q: &Lanes, s: &Scalars) -> Lanes {
    let mut d = dot(p, q);
    for x in d.iter_mut() {
        *x = x.clamp(-1.0, 1.0);
    }
    let phi = acos(cpu, &d);
    let mut x = [0.0; BLOCK];
    for l in 0..BLOCK {
        x[l] = s[l] * phi[l];
    }
    let (ss, cs) = sin_cos(cpu, &x);
    let mut a = [0.0; BLOCK];
    let mut b = [0.0; BLOCK];
    for l in 0..BLOCK {
        let sin = ((1.0 - d[l]) * (1.0 + d[l])).sqrt();
        let small = sin < 1e-9;
        let bl = ss[l] / sin;
        a[l] = if small { 1.0 - s[l] } else { cs[l] - d[l] * bl };
        b[l] = if small { s[l] } else { bl };
    }
    let mut out = Lanes::ZERO;
    for c in 0..4 {
        let (pc, qc, o) = (&p.c[c], &q.c[c], &mut out.c[c]);
        for l in 0..BLOCK {
            o[l] = a[l] * pc[l] + b[l] * qc[l];
        }
    }
    out
}

/// Per-lane [`super::quat::normalized`]: the unit quaternions and whether each lane had a
/// usable length (non-zero, finite).
#[inline(always)]
pub(crate) fn normalized(q: &Lanes) -> (Lanes, [bool; BLOCK]) {
    let n = {
        let mut n = dot(q, q);
        for x in n.iter_mut() {
            *x = x.sqrt();
        }
        n
    };
    let mut out = Lanes::ZERO;
    for c in 0..4 {
        let (qc, o) = (&q.c[c], &mut out.c[c]);
        for l in 0..BLOCK {
            o[l] = qc[l] / n[l];
        }
    }
    let mut ok = [false; BLOCK];
    for l in 0..BLOCK {
        ok[l] = n[l] > 1e-150 && n[l].is_finite();
    }
    (out, ok)
}

/// AVX2 loads and stores of four lanes, for the intrinsic forms of `fastmath` and
/// `transpose`.
#[cfg(target_arch = "x86_64")]
pub(crate) mod x86 {
    use super::Scalars;
    use std::arch::x86_64::{__m256d, _mm256_loadu_pd, _mm256_storeu_pd};

    /// Lanes `g..g + 4` of `v` as one vector (`g + 4 <= BLOCK`; BLOCK is a multiple of 4).
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn load4(v: &Scalars, g: usize) -> __m256d {
        let four = &v[g..g + 4];
        // SAFETY: `four` is four readable f64; the load is unaligned.
        unsafe { _mm256_loadu_pd(four.as_ptr()) }
    }

    /// Store `x` into lanes `g..g + 4` of `v`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(crate) fn store4(v: &mut Scalars, g: usize, x: __m256d) {
        let four = &mut v[g..g + 4];
        // SAFETY: `four` is four writable f64; the store is unaligned.
        unsafe { _mm256_storeu_pd(four.as_mut_ptr(), x) }
    }
}

/// The instruction sets [`wide_vectors!`] compiles a copy for, in increasing order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Isa {
    /// The build's own target (SSE2 on x86-64): two lanes per instruction.
    Portable,
    /// AVX2: four lanes per instruction.
    Avx2,
    /// AVX-512F: eight lanes per instruction, and 32 vector registers instead of 16.
    Avx512,
}

/// The instruction set detected on this CPU, as a token: only [`Cpu::detect`] makes one
/// (the field is private), so a function given a `Cpu` may use what it names. Detected once
/// per call of a bake loop and passed down, because detection is an atomic load and a test:
/// too much for every block.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Cpu(Isa);

impl Cpu {
    /// [`isa`], now.
    #[inline(always)]
    pub(crate) fn detect() -> Cpu {
        Cpu(isa())
    }

    /// Whether the CPU runs AVX2 (x86-64).
    #[inline(always)]
    pub(crate) fn avx2(self) -> bool {
        cfg!(target_arch = "x86_64") && self.0 >= Isa::Avx2
    }

    /// Whether AVX2 is the widest it runs: where the AVX2 intrinsic forms beat the
    /// AVX-512 copy's auto-vectorized code, but not that copy's 8-lane vectors.
    #[inline(always)]
    pub(crate) fn avx2_only(self) -> bool {
        cfg!(target_arch = "x86_64") && self.0 == Isa::Avx2
    }
}

/// The widest [`Isa`] this CPU runs (the standard library caches the answer). Under
/// `cfg(test)`, `forcing` can lower it.
#[inline(always)]
pub(crate) fn isa() -> Isa {
    let best = detected();
    #[cfg(test)]
    if let Some(forced) = FORCED.with(|f| f.get()) {
        return forced.min(best);
    }
    best
}

#[inline(always)]
fn detected() -> Isa {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Isa::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Portable
}

#[cfg(test)]
thread_local! {
    static FORCED: std::cell::Cell<Option<Isa>> = const { std::cell::Cell::new(None) };
}

/// Run `f` with [`isa`] at most `level` on this thread, so that a test reaches every copy
/// the CPU can run.
#[cfg(test)]
pub(crate) fn forcing<R>(level: Isa, f: impl FnOnce() -> R) -> R {
    let before = FORCED.with(|c| c.replace(Some(level)));
    let r = f();
    FORCED.with(|c| c.set(before));
    r
}

/// Every [`Isa`], for tests that run each copy.
#[cfg(test)]
pub(crate) const ISAS: [Isa; 3] = [Isa::Portable, Isa::Avx2, Isa::Avx512];

/// Define `$name`, a function that runs the `#[inline(always)]` expression `$body` compiled
/// for the widest [`Isa`] the CPU has (x86-64) and as built otherwise. The copies do the
/// same operations, two, four or eight lanes per instruction; none enables FMA, so every
/// operation rounds the same way in all of them.
macro_rules! wide_vectors {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),*) $body:block) => {
        $(#[$doc])*
        $vis fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $body
                #[target_feature(enable = "avx512f")]
                fn avx512($($arg: $ty),*) $body
                match $crate::spline::lanes::isa() {
                    // SAFETY: the CPU supports AVX-512F (`isa` checked it), the only
                    // requirement of calling a function compiled with it enabled.
                    $crate::spline::lanes::Isa::Avx512 => return unsafe { avx512($($arg),*) },
                    // SAFETY: likewise for AVX2.
                    $crate::spline::lanes::Isa::Avx2 => return unsafe { avx2($($arg),*) },
                    $crate::spline::lanes::Isa::Portable => {}
                }
            }
            $body
        }
    };
}
pub(crate) use wide_vectors;

#[cfg(test)]
mod tests {
    use super::super::quat::{self, Quat};
    use super::*;

    fn lanes(qs: &[Quat]) -> Lanes {
        let mut out = Lanes::ZERO;
        for (l, q) in qs.iter().enumerate().take(BLOCK) {
            for c in 0..4 {
                out.c[c][l] = q[c];
            }
        }
        out
    }

    fn lane(q: &Lanes, l: usize) -> Quat {
        [q.c[0][l], q.c[1][l], q.c[2][l], q.c[3][l]]
    }

    /// Varied unit quaternions, including equal and nearly equal neighbours (slerp's small
    /// branch) and opposite ones.
    fn samples() -> (Vec<Quat>, Vec<Quat>, Scalars) {
        let mut p = Vec::new();
        let mut q = Vec::new();
        let mut s = [0.0; BLOCK];
        for l in 0..BLOCK {
            let x = l as f64;
            let a = quat::exp(&[0.1 * x.sin(), 0.3 - 0.02 * x, 0.05 * x.cos()]);
            let b = match l % 4 {
                0 => a,
                1 => quat::exp(&[0.1 * x.sin() + 1e-12, 0.3 - 0.02 * x, 0.05 * x.cos()]),
                2 => a.map(|v| -v),
                _ => quat::exp(&[-0.4, 0.2 * x.cos(), 0.9]),
            };
            p.push(a);
            q.push(b);
            s[l] = (l as f64 * 0.37).fract();
        }
        (p, q, s)
    }

    #[test]
    fn slerp_lanes_give_the_scalar_bits() {
        let (p, q, s) = samples();
        let out = slerp(Cpu::detect(), &lanes(&p), &lanes(&q), &s);
        for l in 0..BLOCK {
            assert_eq!(lane(&out, l), quat::slerp(&p[l], &q[l], s[l]), "lane {l}");
        }
    }

    #[test]
    fn mul_lanes_give_the_scalar_bits() {
        let (p, q, _) = samples();
        let out = mul(&lanes(&p), &lanes(&q));
        for l in 0..BLOCK {
            assert_eq!(lane(&out, l), quat::mul(&p[l], &q[l]), "lane {l}");
        }
    }

    #[test]
    fn sin_cos_lanes_give_the_scalar_bits() {
        let mut x = [0.0; BLOCK];
        for (l, x) in x.iter_mut().enumerate() {
            *x = (l as f64 - 7.5) * 0.83;
        }
        let (sn, cs) = sin_cos(Cpu::detect(), &x);
        for l in 0..BLOCK {
            assert_eq!((sn[l], cs[l]), fastmath::sin_cos(x[l]), "lane {l}");
        }
    }

    #[test]
    fn normalized_lanes_match_and_flag_zero() {
        let (mut p, _, _) = samples();
        p[3] = [0.0; 4];
        p[5] = [f64::INFINITY, 0.0, 0.0, 1.0];
        p[7] = [0.5, 0.5, 0.5, 0.6];
        let (out, ok) = normalized(&lanes(&p));
        for l in 0..BLOCK {
            match quat::normalized(&p[l]) {
                Some(u) => {
                    assert!(ok[l]);
                    assert_eq!(lane(&out, l), u);
                }
                None => assert!(!ok[l], "lane {l}"),
            }
        }
    }
}
