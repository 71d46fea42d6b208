//! Moving numbers between per-lane records and the structure-of-arrays blocks of the log
//! rotation bake (`log_grid.rs`): the first De Casteljau level of a built spline gathered
//! from each lane's own precomputed segment (the fraction `s`, the angles `s φ` of the
//! three arcs, the points on them), and a finished block stored as f32 samples.
//!
//! Each lane computes what [`LogSegment`]'s fields and [`Arc::point`] define, operation for
//! operation, and f32 conversion rounds as `as f32` does, so the results are the same bits
//! in every form. The portable form works lane by lane, one number at a time. With
//! AVX2 (x86-64), four lanes' numbers are gathered into one vector, a point's four
//! components are computed in one vector, and four lanes are transposed at once: about a
//! third of the instructions.

// Lanes are indexed explicitly, as in `lanes.rs`.
#![allow(clippy::needless_range_loop)]

use super::lanes::{Cpu, Lanes, Scalars, BLOCK};
use super::rotation::LogSegment;

#[cfg(doc)]
use super::quat::Arc;

/// Per lane `l`, the fraction `(t[l] - t0) / Δ` (as `(t - t0) · (1/Δ)`) of its segment
/// `segs[l]`.
#[inline(always)]
pub(crate) fn fractions(cpu: Cpu, segs: &[&LogSegment; BLOCK], t: &Scalars) -> Scalars {
    let mut s = [0.0; BLOCK];
    if cpu.avx2() {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: the CPU supports AVX2 (`Cpu` is made only by detection), the only
            // requirement of calling a function compiled with it enabled.
            unsafe { x86::fractions(segs, t, &mut s) };
            return s;
        }
    }
    for l in 0..BLOCK {
        s[l] = (t[l] - segs[l].t0) * segs[l].inv_dt;
    }
    s
}

/// Per lane `l`, `s[l] φ` of arc `j` of its segment.
#[inline(always)]
pub(crate) fn angles(cpu: Cpu, segs: &[&LogSegment; BLOCK], j: usize, s: &Scalars) -> Scalars {
    let mut x = [0.0; BLOCK];
    if cpu.avx2() {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as in `fractions`.
            unsafe { x86::angles(segs, j, s, &mut x) };
            return x;
        }
    }
    for l in 0..BLOCK {
        if let Some(arc) = segs[l].arcs.get(j) {
            x[l] = s[l] * arc.phi();
        }
    }
    x
}

/// Per lane `l` and arc `j` of its segment, the point at `s[l]` given `(sin, cos)` of its
/// angle in `trig[j]`: [`Arc::point`]`(s[l], sin[l], cos[l])`, into lane `l` of `out[j]`
/// (an out parameter: a returned block is copied, which costs more than the points).
#[inline(always)]
pub(crate) fn points(
    cpu: Cpu,
    segs: &[&LogSegment; BLOCK],
    s: &Scalars,
    trig: &[(Scalars, Scalars); 3],
    out: &mut [Lanes; 3],
) {
    if cpu.avx2() {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as in `fractions`.
            unsafe { x86::points(segs, s, trig, out) };
            return;
        }
    }
    for l in 0..BLOCK {
        for ((arc, (sn, cs)), lv) in segs[l].arcs.iter().zip(trig).zip(out.iter_mut()) {
            let q = arc.point(s[l], sn[l], cs[l]);
            for (oc, v) in lv.c.iter_mut().zip(q) {
                oc[l] = v;
            }
        }
    }
}

/// A block of quaternions `q` as f32 samples, four numbers per lane, into `out` (which
/// holds `4 * BLOCK`; shorter, only its whole samples are written).
#[inline(always)]
pub(crate) fn store_f32(cpu: Cpu, q: &Lanes, out: &mut [f32]) {
    if cpu.avx2() {
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(out) = out.get_mut(..4 * BLOCK) {
                // SAFETY: as in `fractions`.
                unsafe { x86::store_f32(q, out) };
                return;
            }
        }
    }
    for (l, o) in out.chunks_exact_mut(4).enumerate().take(BLOCK) {
        for (o, qc) in o.iter_mut().zip(&q.c) {
            *o = qc[l] as f32;
        }
    }
}

/// The AVX2 forms, four lanes per vector. No FMA: every operation rounds as the portable
/// form's.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::super::lanes::x86::{load4 as load, store4 as store};
    use super::super::lanes::{Lanes, Scalars, BLOCK};
    use super::super::quat::Arc;
    use super::super::rotation::LogSegment;
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_cvtpd_ps, _mm256_loadu_pd, _mm256_mul_pd,
        _mm256_permute2f128_pd, _mm256_set1_pd, _mm256_set_pd, _mm256_sub_pd, _mm256_unpackhi_pd,
        _mm256_unpacklo_pd, _mm_movehl_ps, _mm_movelh_ps, _mm_storeu_ps, _mm_unpackhi_ps,
        _mm_unpacklo_ps,
    };

    const _: () = assert!(BLOCK.is_multiple_of(4));

    /// `f` of the four lanes from `g`, as one vector (lane `g` lowest).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn gather(segs: &[&LogSegment; BLOCK], g: usize, f: impl Fn(&LogSegment) -> f64) -> __m256d {
        _mm256_set_pd(f(segs[g + 3]), f(segs[g + 2]), f(segs[g + 1]), f(segs[g]))
    }

    /// Arc `j` of a segment, or the zero arc.
    #[inline(always)]
    fn arc(seg: &LogSegment, j: usize) -> &Arc {
        seg.arcs.get(j).unwrap_or(&Arc::ZERO)
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn fractions(segs: &[&LogSegment; BLOCK], t: &Scalars, s: &mut Scalars) {
        for g in (0..BLOCK).step_by(4) {
            let t0 = gather(segs, g, |seg| seg.t0);
            let inv_dt = gather(segs, g, |seg| seg.inv_dt);
            store(s, g, _mm256_mul_pd(_mm256_sub_pd(load(t, g), t0), inv_dt));
        }
    }

    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn angles(segs: &[&LogSegment; BLOCK], j: usize, s: &Scalars, x: &mut Scalars) {
        for g in (0..BLOCK).step_by(4) {
            let phi = gather(segs, g, |seg| arc(seg, j).phi());
            store(x, g, _mm256_mul_pd(load(s, g), phi));
        }
    }

    /// Per lane `(p cs + r sn) + s chord` on all four components in one vector (the
    /// operations and order of [`Arc::point`]), then each four lanes' quaternions
    /// transposed into the block's component arrays; the three arcs of a lane share its
    /// `s`.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn points(
        segs: &[&LogSegment; BLOCK],
        s: &Scalars,
        trig: &[(Scalars, Scalars); 3],
        out: &mut [Lanes; 3],
    ) {
        for g in [0, 4, 8, 12] {
            let sb: [__m256d; 4] = std::array::from_fn(|k| _mm256_set1_pd(s[g + k]));
            for (j, ((sn, cs), lv)) in trig.iter().zip(out.iter_mut()).enumerate() {
                let q: [__m256d; 4] = std::array::from_fn(|k| {
                    let l = g + k;
                    let [p, r, c] = arc(segs[l], j).parts();
                    // SAFETY: each part is a `[f64; 4]`: four readable f64, unaligned
                    // loads.
                    let (p, r, c) = unsafe {
                        (
                            _mm256_loadu_pd(p.as_ptr()),
                            _mm256_loadu_pd(r.as_ptr()),
                            _mm256_loadu_pd(c.as_ptr()),
                        )
                    };
                    let pc = _mm256_mul_pd(p, _mm256_set1_pd(cs[l]));
                    let rs = _mm256_mul_pd(r, _mm256_set1_pd(sn[l]));
                    let sc = _mm256_mul_pd(sb[k], c);
                    _mm256_add_pd(_mm256_add_pd(pc, rs), sc)
                });
                // [x0 x1 z0 z1], [y0 y1 w0 w1] and the same of lanes 2 and 3 …
                let xz01 = _mm256_unpacklo_pd(q[0], q[1]);
                let yw01 = _mm256_unpackhi_pd(q[0], q[1]);
                let xz23 = _mm256_unpacklo_pd(q[2], q[3]);
                let yw23 = _mm256_unpackhi_pd(q[2], q[3]);
                // … then the low halves together (x, y) and the high halves (z, w).
                let [x, y, z, w] = &mut lv.c;
                store(x, g, _mm256_permute2f128_pd::<0x20>(xz01, xz23));
                store(y, g, _mm256_permute2f128_pd::<0x20>(yw01, yw23));
                store(z, g, _mm256_permute2f128_pd::<0x31>(xz01, xz23));
                store(w, g, _mm256_permute2f128_pd::<0x31>(yw01, yw23));
            }
        }
    }

    /// Each four lanes' components rounded to f32 (`vcvtpd2ps` rounds to nearest, as
    /// `as f32` does), then transposed into four samples.
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) fn store_f32(q: &Lanes, out: &mut [f32]) {
        let [x, y, z, w] = &q.c;
        for (g, o) in (0..BLOCK).step_by(4).zip(out.chunks_exact_mut(16)) {
            let [x, y, z, w] = [x, y, z, w].map(|c| _mm256_cvtpd_ps(load(c, g)));
            // [x0 y0 x1 y1], [x2 y2 x3 y3], [z0 w0 z1 w1], [z2 w2 z3 w3] …
            let (xy01, xy23) = (_mm_unpacklo_ps(x, y), _mm_unpackhi_ps(x, y));
            let (zw01, zw23) = (_mm_unpacklo_ps(z, w), _mm_unpackhi_ps(z, w));
            // … then each sample's halves side by side.
            let samples = [
                _mm_movelh_ps(xy01, zw01),
                _mm_movehl_ps(zw01, xy01),
                _mm_movelh_ps(xy23, zw23),
                _mm_movehl_ps(zw23, xy23),
            ];
            for (o, v) in o.chunks_exact_mut(4).zip(samples) {
                // SAFETY: `o` is four writable f32; unaligned store.
                unsafe { _mm_storeu_ps(o.as_mut_ptr(), v) };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::lanes::{forcing, ISAS};
    use super::super::quat::{self, Arc};
    use super::*;

    /// Segments with arcs of every kind: long, short, degenerate (a chord: tiny, or
    /// between antipodes), with signed zeros; and the zero placeholder.
    fn segments() -> Vec<LogSegment> {
        (0..BLOCK)
            .map(|l| {
                let x = l as f64;
                let p = quat::exp(&[0.1 * x.sin(), 0.3 - 0.02 * x, 0.05 * x.cos()]);
                let q = match l % 4 {
                    // Antipodal ends: no plane, the chord `q - p` is the arc.
                    _ if l == 6 => p.map(|v| -v),
                    0 => p,
                    1 => quat::exp(&[0.1 * x.sin() + 1e-13, 0.3 - 0.02 * x, 0.05 * x.cos()]),
                    2 => quat::exp(&[0.0, -0.0, 0.9 * x.cos()]),
                    _ => quat::exp(&[-0.4, 0.2 * x.cos(), 0.9]),
                };
                let o = quat::exp(&[0.3, -0.2 * x, 0.1]);
                if l == 5 {
                    return LogSegment::ZERO;
                }
                LogSegment {
                    t0: 0.1 * x,
                    inv_dt: 1.0 / (0.03 + 0.001 * x),
                    arcs: [Arc::new(&p, &q), Arc::new(&q, &o), Arc::new(&o, &p)],
                }
            })
            .collect()
    }

    #[test]
    fn every_isa_gives_the_bits_of_the_segments_and_arcs() {
        let segments = segments();
        let segs: [&LogSegment; BLOCK] = std::array::from_fn(|l| &segments[l]);
        let t: Scalars = std::array::from_fn(|l| 0.1 * l as f64 + 0.0007 * (l * l) as f64);
        for isa in ISAS {
            let cpu = forcing(isa, Cpu::detect);
            let s = fractions(cpu, &segs, &t);
            for l in 0..BLOCK {
                let want = (t[l] - segs[l].t0) * segs[l].inv_dt;
                assert_eq!(s[l].to_bits(), want.to_bits(), "{isa:?} s lane {l}");
            }
            let mut trig = [([0.0; BLOCK], [0.0; BLOCK]); 3];
            for (j, (sn, cs)) in trig.iter_mut().enumerate() {
                let x = angles(cpu, &segs, j, &s);
                for l in 0..BLOCK {
                    assert_eq!(
                        x[l].to_bits(),
                        (s[l] * segs[l].arcs[j].phi()).to_bits(),
                        "{isa:?} x"
                    );
                    (sn[l], cs[l]) = (x[l].sin(), x[l].cos());
                }
            }
            let mut level = [Lanes::ZERO; 3];
            points(cpu, &segs, &s, &trig, &mut level);
            for (j, (out, (sn, cs))) in level.iter().zip(&trig).enumerate() {
                for l in 0..BLOCK {
                    let want = segs[l].arcs[j].point(s[l], sn[l], cs[l]);
                    for c in 0..4 {
                        assert_eq!(
                            out.c[c][l].to_bits(),
                            want[c].to_bits(),
                            "{isa:?} arc {j} lane {l} component {c}"
                        );
                    }
                }
                let mut stored = vec![0f32; 4 * BLOCK + 3];
                store_f32(cpu, out, &mut stored);
                let mut short = vec![0f32; 4 * BLOCK - 5];
                store_f32(cpu, out, &mut short);
                for l in 0..BLOCK {
                    for c in 0..4 {
                        let want = (out.c[c][l] as f32).to_bits();
                        assert_eq!(stored[4 * l + c].to_bits(), want, "{isa:?} stored {l}");
                        if let Some(v) = short.get(4 * l + c).filter(|_| l < BLOCK - 2) {
                            assert_eq!(v.to_bits(), want, "{isa:?} short {l}");
                        }
                    }
                }
                assert_eq!(&stored[4 * BLOCK..], &[0.0; 3], "{isa:?}");
                assert_eq!(&short[4 * (BLOCK - 2)..], &[0.0; 3], "{isa:?}");
            }
        }
    }
}
