//! The one-pass bake of a vector Catmull-Rom track: [`vector_grid`] gives the samples of
//! the built spline without building it, each segment's tangents and coefficients computed
//! when the grid walk enters it; [`catmull_rom_grid`] is the same walk for callers that
//! post-process the values (the componentwise rotation). The tangents are the rules of
//! `tangents.rs`, the segments [`power_basis`], the walk `walk.rs`: the operations of the
//! built spline, so its bits.

use super::check_keys;
use super::hermite::power_basis;
use super::tangents::{interior, slope, tangent, Slopes};
use super::vector::ends_in_effect;
use super::walk::{by_columns, put_f32, row, walk, Columns, Piece, Segments};
use crate::error::Result;
use crate::kernels as lanes;
use crate::options::{Ends, Overshoot};

/// [`VectorSpline::new`](super::VectorSpline::new) then
/// [`Curve::sample_grid`](super::Curve::sample_grid) in one pass, without building the
/// spline: the key tangents and the power-basis coefficients of a segment are computed when
/// the grid walk enters it ([`CatmullRom`], each slope and tangent once, rolled forward),
/// then its samples are written, in an AVX-512 or AVX2 copy where the CPU has it
/// ([`lanes::wide_vectors!`]). The same operations in the same order as the two steps,
/// so the same bits; the same errors. Returns the end condition in effect (see
/// [`VectorSpline::ends`](super::VectorSpline::ends)).
pub(crate) fn vector_grid(
    times: &[f64],
    keys: &[f64],
    width: usize,
    ends: Ends,
    overshoot: Overshoot,
    grid: &[f64],
    out: &mut [f32],
) -> Result<Ends> {
    check_keys(times, keys, width, 1)?;
    let ends = ends_in_effect(ends, keys, times.len(), width);
    struct Job<'a> {
        times: &'a [f64],
        keys: &'a [f64],
        width: usize,
        ends: Ends,
        overshoot: Overshoot,
        grid: &'a [f64],
        out: &'a mut [f32],
    }
    impl Columns for Job<'_> {
        #[inline(always)]
        fn run<const W: usize>(&mut self, c0: usize) {
            let w = self.width;
            catmull_rom_grid::<W>(
                self.times,
                self.keys,
                w,
                c0,
                self.ends,
                self.overshoot,
                self.grid,
                self.out,
                |o, v| put_f32(o, c0, v),
            );
        }
    }
    lanes::wide_vectors! {
        /// The walks of every column, compiled for the widest vectors the CPU has.
        fn walks(job: &mut Job) {
            by_columns(job.width, job)
        }
    }
    walks(&mut Job {
        times,
        keys,
        width,
        ends,
        overshoot,
        grid,
        out,
    });
    Ok(ends)
}

/// Components `c0 .. c0 + W` of a vector Catmull-Rom track (`keys` key-major, `width` per
/// key; `ends` already resolved: `Loop` only on a cyclic track) at the ascending `grid`
/// times, each value handed with its row of `out` (`width` floats) to `put`: the one-pass
/// walk of [`vector_grid`], for callers that post-process the values (the componentwise
/// rotation normalizes them). Keys must have passed [`check_keys`]; missing data gives no
/// output rather than a panic.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn catmull_rom_grid<const W: usize>(
    times: &[f64],
    keys: &[f64],
    width: usize,
    c0: usize,
    ends: Ends,
    overshoot: Overshoot,
    grid: &[f64],
    out: &mut [f32],
    put: impl FnMut(&mut [f32], [f64; W]),
) {
    let n = times.len();
    let tan = KeyTangents {
        times,
        keys,
        w: width,
        c0,
        ends,
        clamp: overshoot == Overshoot::Clamp,
    };
    let first = row::<W>(keys, c0);
    let last = row::<W>(
        keys.get(n.saturating_sub(1) * width..).unwrap_or_default(),
        c0,
    );
    let mut segs = CatmullRom::<W>::new(tan);
    walk(times, first, last, &mut segs, grid, out, width, put);
}

/// Keys whose tangents [`CatmullRom`] computes at a time.
const BLOCK: usize = 32;

/// The vector Catmull-Rom segments of one chunk of components, computed as the walk enters
/// them. The key tangents are computed a block of [`BLOCK`] keys at a time, component by
/// component over the block's keys (component-major arrays, so each loop is a run of
/// independent lanes that vectorizes, divisions included), each slope and tangent once per
/// block; the power-basis coefficients are computed for the segments the grid lands in. A
/// segment outside the block (the walk moved on, or jumped back) starts a new block at it.
/// Every tangent is the rule of [`tangent`], so the same bits wherever a block starts.
struct CatmullRom<'a, const W: usize> {
    tan: KeyTangents<'a>,
    /// The first key of the block and the number of keys in it (0: none yet).
    start: usize,
    len: usize,
    /// `coef[p][c][j]`: the coefficient of `s^p` of component `c` of segment `start + j`,
    /// for `j + 1 < len` (the [`Piece`] rows, lane by lane).
    coef: [[[f64; BLOCK]; W]; 4],
    /// `k[j]`: `1 / Δ` of segment `start + j`.
    k: [f64; BLOCK],
}

impl<'a, const W: usize> CatmullRom<'a, W> {
    fn new(tan: KeyTangents<'a>) -> Self {
        CatmullRom {
            tan,
            start: 0,
            len: 0,
            coef: [[[0.0; BLOCK]; W]; 4],
            k: [0.0; BLOCK],
        }
    }

    /// The block of keys `first ..` (up to [`BLOCK`] of them, `first <= n - 1`).
    // Lanes are indexed explicitly: each loop reads several arrays at the same lane.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn fill(&mut self, first: usize) {
        let tan = &self.tan;
        let n = tan.times.len();
        let len = BLOCK.min(n.saturating_sub(first));
        // `d[j]`, `s[c][j]`: the length and slopes of segment `first + j - 1` (the one that
        // ends at key `first + j`), where it exists (else 0 and NaN, never used);
        // `v[c][j]`: component `c` of key `first + j - 1`, where it exists.
        let mut d = [0.0; BLOCK + 1];
        let mut v = [[0.0; BLOCK + 2]; W];
        // The keys in reach, `lo ..= hi`; key `lo` goes to `v[_][base]`.
        let (lo, hi) = (
            first.saturating_sub(1),
            (first + len).min(n.saturating_sub(1)),
        );
        let base = lo + 1 - first;
        if let Some(ts) = tan.times.get(lo..=hi) {
            for (dj, t) in d.iter_mut().skip(base).zip(ts.windows(2)) {
                *dj = t[1] - t[0];
            }
        }
        let rows = tan
            .keys
            .get(lo * tan.w..(hi + 1) * tan.w)
            .unwrap_or_default();
        for (j, row) in rows.chunks_exact(tan.w).enumerate() {
            if let Some(k) = row.get(tan.c0..).and_then(|r| r.first_chunk::<W>()) {
                for c in 0..W {
                    if let Some(x) = v[c].get_mut(base + j) {
                        *x = k[c];
                    }
                }
            }
        }
        let mut s = [[0.0; BLOCK + 1]; W];
        for c in 0..W {
            for j in 0..BLOCK + 1 {
                s[c][j] = slope(v[c][j], v[c][j + 1], d[j]);
            }
        }
        // `m[c][j]`: component `c` of the tangent of key `first + j`.
        let clamp = tan.clamp;
        let mut m = [[0.0; BLOCK + 1]; W];
        for c in 0..W {
            for j in 0..BLOCK {
                let [t] = interior(d[j], d[j + 1], &[s[c][j]], &[s[c][j + 1]], clamp);
                m[c][j] = t;
            }
        }
        // The keys without two segments: the ends, by their rules.
        for key in [0, n.saturating_sub(1)] {
            if let Some(j) = key.checked_sub(first).filter(|&j| j < len) {
                let e = tan.at::<W>(key);
                for c in 0..W {
                    m[c][j] = e[c];
                }
            }
        }
        // The segments' power-basis rows ([`power_basis`] with Δ m as the end tangents):
        // segment `first + j` runs from key `first + j` (`v[c][j + 1]`) over `d[j + 1]`.
        for j in 0..BLOCK {
            self.k[j] = 1.0 / d[j + 1];
        }
        for c in 0..W {
            for j in 0..BLOCK {
                let dt = d[j + 1];
                let (d0, d1) = (dt * m[c][j], dt * m[c][j + 1]);
                let [a, b, cc, e] = power_basis(v[c][j + 1], d0, v[c][j + 2], d1);
                self.coef[0][c][j] = a;
                self.coef[1][c][j] = b;
                self.coef[2][c][j] = cc;
                self.coef[3][c][j] = e;
            }
        }
        self.start = first;
        self.len = len;
    }
}

impl<const W: usize> Segments<W> for CatmullRom<'_, W> {
    #[inline(always)]
    fn piece(&mut self, seg: usize, _t0: f64, _t1: f64) -> Option<Piece<W>> {
        if seg < self.start || seg + 1 >= self.start + self.len {
            self.fill(seg);
        }
        let j = seg - self.start;
        if j + 1 >= self.len.min(BLOCK) {
            return None;
        }
        Some(Piece {
            coef: std::array::from_fn(|p| std::array::from_fn(|c| self.coef[p][c][j])),
            k: self.k[j],
        })
    }
}

/// The key tangents of components `c0 .. c0 + W` of a key-major track on demand, one
/// component at a time: the slopes from the keys, the rules of [`tangent`] (one-component
/// groups, as [`key_tangents`](super::tangents::key_tangents) for a vector track).
struct KeyTangents<'a> {
    times: &'a [f64],
    keys: &'a [f64],
    /// Components per key.
    w: usize,
    /// The first component handled.
    c0: usize,
    ends: Ends,
    clamp: bool,
}

impl KeyTangents<'_> {
    /// The tangent of key `i` (out of line: only the two end keys come here).
    fn at<const W: usize>(&self, i: usize) -> [f64; W] {
        std::array::from_fn(|c| {
            let column = Column {
                times: self.times,
                keys: self.keys,
                w: self.w,
                c: self.c0 + c,
            };
            let [t] = tangent(&column, i, self.ends, self.clamp);
            t
        })
    }
}

/// Component `c` of a key-major track (`w` per key) as [`Slopes`].
struct Column<'a> {
    times: &'a [f64],
    keys: &'a [f64],
    w: usize,
    c: usize,
}

impl Slopes<1> for Column<'_> {
    #[inline(always)]
    fn times(&self) -> &[f64] {
        self.times
    }
    /// Segment `i`'s slope (zero past the end).
    #[inline(always)]
    fn slope(&self, i: usize) -> [f64; 1] {
        let key = |k: usize| self.keys.get(k * self.w + self.c).copied();
        match (key(i), key(i + 1)) {
            (Some(a), Some(b)) => [slope(a, b, self.dt(i))],
            _ => [0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::vector::VectorSpline;
    use crate::spline::Curve;

    fn spline(t: &[f64], p: &[f64], w: usize, ends: Ends, o: Overshoot) -> VectorSpline {
        VectorSpline::new(t, p, w, ends, o).unwrap()
    }

    /// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
    fn noise(seed: u64, count: usize) -> Vec<f64> {
        let mut x = seed;
        (0..count)
            .map(|_| {
                x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = x;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476C_E5B9_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 53) as f64
            })
            .collect()
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn vector_grid_gives_the_bits_of_the_spline() {
        let t = [0.0, 0.3, 0.5, 1.0, 1.2, 1.25, 2.0];
        // Ascending with repeats, outside the domain, and one step back.
        let mut grid: Vec<f64> = (-3..=70).map(|k| k as f64 * 0.03).collect();
        grid.extend([0.4, 0.0, 2.0, f64::NAN, 1.1]);
        // Every width the const-width code has (1..=4), chunks of 4 plus a remainder (5, 9),
        // and whole chunks (8).
        for w in [1, 2, 3, 4, 5, 8, 9] {
            let p: Vec<f64> = noise(w as u64, t.len() * w)
                .iter()
                .map(|x| 2.0 * x - 1.0)
                .collect();
            for n in [1, 2, 3, 4, 7] {
                for ends in [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop] {
                    for o in [Overshoot::Allow, Overshoot::Clamp] {
                        let (t, mut p) = (&t[..n], p[..w * n].to_vec());
                        if ends == Ends::Loop && n >= 3 {
                            // Cyclic, so the loop tangents are used.
                            let head = p[..w].to_vec();
                            p[(n - 1) * w..].copy_from_slice(&head);
                        }
                        let sp = spline(t, &p, w, ends, o);
                        let mut want = vec![0f32; grid.len() * w];
                        sp.sample_grid(&grid, &mut want);
                        let mut got = vec![0f32; grid.len() * w];
                        let e = vector_grid(t, &p, w, ends, o, &grid, &mut got).unwrap();
                        assert_eq!(e, sp.ends());
                        assert_eq!(bits(&got), bits(&want), "w {w} n {n} {ends:?} {o:?}");
                    }
                }
            }
        }
        let mut out = [0f32; 2];
        assert!(vector_grid(
            &[1.0, 0.0],
            &[0.0; 4],
            2,
            Ends::Zero,
            Overshoot::Clamp,
            &[0.5],
            &mut out
        )
        .is_err());
    }

    /// Long tracks at jittered times (blocks of tangents end mid-track), grids denser and
    /// sparser than the keys (segments skipped, several samples per segment) and going
    /// backwards: the rolled tangents and the walk give the bits of the built spline, and the built spline's grid the bits of
    /// its single samples.
    #[test]
    fn vector_grid_matches_on_long_tracks_and_any_grid() {
        let n = 300;
        let jitter = noise(7, n);
        let mut t = Vec::with_capacity(n);
        let mut x = 0.0;
        for j in &jitter {
            t.push(x);
            x += (1.0 + 0.6 * (j - 0.5)) / 30.0;
        }
        let span = t[n - 1];
        let mut grids: Vec<Vec<f64>> = [7.0, 30.0, 31.0, 120.0]
            .iter()
            .map(|fps| {
                (0..=(span * fps) as usize + 1)
                    .map(|k| k as f64 / fps)
                    .collect()
            })
            .collect();
        // Random order: every jump back and forth.
        grids.push(
            noise(9, 400)
                .iter()
                .map(|u| u * 1.1 * span - 0.05)
                .collect(),
        );
        for w in [1, 3, 4, 5] {
            let p: Vec<f64> = noise(20 + w as u64, n * w)
                .iter()
                .enumerate()
                .map(|(i, u)| ((i / w) as f64 * 0.1 + (i % w) as f64).sin() + 0.2 * u)
                .collect();
            for ends in [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop] {
                for o in [Overshoot::Allow, Overshoot::Clamp] {
                    let sp = spline(&t, &p, w, ends, o);
                    for g in &grids {
                        let mut want = vec![0f32; g.len() * w];
                        let mut one = [0.0; 5];
                        for (k, &tt) in g.iter().enumerate() {
                            sp.sample_clamped(tt, &mut one[..w]);
                            for c in 0..w {
                                want[k * w + c] = one[c] as f32;
                            }
                        }
                        let mut built = vec![0f32; g.len() * w];
                        sp.sample_grid(g, &mut built);
                        assert_eq!(bits(&built), bits(&want), "w {w} {ends:?} {o:?}");
                        // The one-pass bake, in every copy the CPU runs.
                        for isa in lanes::ISAS {
                            let mut got = vec![0f32; g.len() * w];
                            lanes::forcing(isa, || {
                                vector_grid(&t, &p, w, ends, o, g, &mut got).unwrap()
                            });
                            assert_eq!(bits(&got), bits(&want), "{isa:?} w {w} {ends:?} {o:?}");
                        }
                    }
                }
            }
        }
    }
}
