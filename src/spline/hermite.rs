//! Cubic Hermite segments and the vector Catmull-Rom spline (SPLINES.md "Vector tracks").
//!
//! `Hermite` is the evaluator: per segment and component the cubic in `s = (t - t_i) / Δ_i`
//! is precomputed as four coefficients, so a sample costs three multiply-adds per component.
//! It also serves glTF CUBICSPLINE (`cubic.rs`) and `--linear keep` lerp (`linear.rs`).
//! [`VectorSpline`] is the smoothed LINEAR track: key tangents from `tangents.rs`, end
//! conditions, overshoot clamp, and the tangents kept for closed-form metrics.

use super::locate::{locate, At, Walk};
use super::tangents::{key_tangents, scalar_tangent};
use super::{check_keys, Curve};
use crate::error::Result;
use crate::kernels as lanes;
use crate::options::{Ends, Overshoot};

/// Piecewise cubic Hermite curve with precomputed power-basis coefficients.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Hermite {
    times: Vec<f64>,
    width: usize,
    /// `1 / Δ_i` per segment.
    inv_dt: Vec<f64>,
    /// Per segment, per component: `[c0, c1, c2, c3]` of `c0 + s (c1 + s (c2 + s c3))`.
    coeffs: Vec<[f64; 4]>,
    /// The first and last key values (held outside the domain).
    first: Vec<f64>,
    last: Vec<f64>,
}

impl Hermite {
    /// Segments from `n` times, the end key values, and per segment `i` and component `c`
    /// the Hermite data `[p_i, Δ_i m_out, p_{i+1}, Δ_i m_in]` given by `seg(i, c)`.
    pub(crate) fn new(
        times: &[f64],
        width: usize,
        first: &[f64],
        last: &[f64],
        mut seg: impl FnMut(usize, usize) -> [f64; 4],
    ) -> Self {
        let nseg = times.len().saturating_sub(1);
        let mut coeffs = Vec::with_capacity(nseg * width);
        let mut inv_dt = Vec::with_capacity(nseg);
        for i in 0..nseg {
            inv_dt.push(1.0 / (times[i + 1] - times[i]));
            for c in 0..width {
                let [p0, d0, p1, d1] = seg(i, c);
                coeffs.push(power_basis(p0, d0, p1, d1));
            }
        }
        Hermite {
            times: times.to_vec(),
            width,
            inv_dt,
            coeffs,
            first: first.to_vec(),
            last: last.to_vec(),
        }
    }

    /// Straight segments between `keys` (`n * width`, key-major): lerp.
    pub(crate) fn linear(times: &[f64], keys: &[f64], width: usize) -> Self {
        let n = times.len();
        let w = width;
        let nseg = n.saturating_sub(1);
        let mut coeffs = Vec::with_capacity(nseg * w);
        let mut inv_dt = Vec::with_capacity(nseg);
        for i in 0..nseg {
            inv_dt.push(1.0 / (times[i + 1] - times[i]));
            for c in 0..w {
                let (p0, p1) = (keys[i * w + c], keys[(i + 1) * w + c]);
                coeffs.push([p0, p1 - p0, 0.0, 0.0]);
            }
        }
        Hermite {
            times: times.to_vec(),
            width,
            inv_dt,
            coeffs,
            first: keys[..w].to_vec(),
            last: keys[nseg * w..n * w].to_vec(),
        }
    }

    /// The key times.
    pub(crate) fn times(&self) -> &[f64] {
        &self.times
    }

    /// The four power-basis coefficients of every component of segment `i`.
    pub(crate) fn segment(&self, i: usize) -> Option<&[[f64; 4]]> {
        self.coeffs.get(i * self.width..(i + 1) * self.width)
    }

    /// Write the value at `at` (for time `t`) through `put(component, value)`.
    #[inline(always)]
    fn eval(&self, at: At, t: f64, mut put: impl FnMut(usize, f64)) {
        match at {
            At::Before => self.first.iter().enumerate().for_each(|(c, &v)| put(c, v)),
            At::After => self.last.iter().enumerate().for_each(|(c, &v)| put(c, v)),
            At::Segment(i) => {
                let (Some(&t0), Some(&k), Some(cs)) =
                    (self.times.get(i), self.inv_dt.get(i), self.segment(i))
                else {
                    return;
                };
                let s = (t - t0) * k;
                for (c, q) in cs.iter().enumerate() {
                    put(c, q[0] + s * (q[1] + s * (q[2] + s * q[3])));
                }
            }
        }
    }

    /// The value at `t` into `out` (f64); the end keys outside the domain.
    pub(crate) fn sample_into(&self, t: f64, out: &mut [f64]) {
        self.eval(locate(&self.times, t), t, |c, v| {
            if let Some(o) = out.get_mut(c) {
                *o = v;
            }
        });
    }

    /// The values at ascending `times` into `out` (f32), walking the segments forward.
    pub(crate) fn grid_into(&self, times: &[f64], out: &mut [f32]) {
        let w = self.width;
        if w == 0 {
            return;
        }
        let mut walk = Walk::new(&self.times);
        for (&t, o) in times.iter().zip(out.chunks_exact_mut(w)) {
            self.eval(walk.at(t), t, |c, v| {
                if let Some(x) = o.get_mut(c) {
                    *x = v as f32;
                }
            });
        }
    }

    /// Evaluate at ascending `times` into 4-wide f64 samples, handing each to `emit`
    /// (used by the normalizing quaternion curves).
    pub(crate) fn grid4(&self, times: &[f64], mut emit: impl FnMut(usize, [f64; 4])) {
        let mut walk = Walk::new(&self.times);
        for (j, &t) in times.iter().enumerate() {
            let mut q = [0.0; 4];
            self.eval(walk.at(t), t, |c, v| {
                if let Some(x) = q.get_mut(c) {
                    *x = v;
                }
            });
            emit(j, q);
        }
    }

    /// The value at `t` as a 4-wide f64 sample (for quaternion curves).
    pub(crate) fn sample4(&self, t: f64) -> [f64; 4] {
        let mut q = [0.0; 4];
        self.sample_into(t, &mut q);
        q
    }
}

impl Curve for Hermite {
    fn width(&self) -> usize {
        self.width
    }
    fn domain(&self) -> (f64, f64) {
        super::domain_of(&self.times)
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        self.sample_into(t, out)
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        self.grid_into(times, out)
    }
}

/// A smoothed vector track: non-uniform Catmull-Rom through the keys, every component its
/// own 1-D spline, in Hermite form (`p_i`, `m_i` per key).
///
/// Segment `i` is `p(t) = h00(s) p_i + h10(s) Δ_i m_i + h01(s) p_{i+1} + h11(s) Δ_i m_{i+1}`
/// with `s = (t - t_i) / Δ_i`; [`VectorSpline::segment_coefficients`] gives the same cubic
/// in powers of `s`, for closed-form metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorSpline {
    keys: Vec<f64>,
    tangents: Vec<f64>,
    ends: Ends,
    curve: Hermite,
}

impl VectorSpline {
    /// The spline through `keys` (`times.len() * width` numbers, key-major) at `times`
    /// (strictly increasing, finite), under `ends` and `overshoot`.
    ///
    /// `Ends::Loop` applies only when the track is cyclic (n >= 3 and every component of
    /// the last key within 1e-5 of the first); otherwise `reflect` is used, and
    /// [`VectorSpline::ends`] says so. Errors (kind `Input`, place `input` or `output`, to be
    /// prefixed with the sampler's place) on an empty track, a length mismatch, times that
    /// are not finite and strictly increasing, or a value that is not finite.
    pub fn new(
        times: &[f64],
        keys: &[f64],
        width: usize,
        ends: Ends,
        overshoot: Overshoot,
    ) -> Result<Self> {
        check_keys(times, keys, width, 1)?;
        let n = times.len();
        let w = width;
        let ends = match ends {
            Ends::Loop if !is_cyclic(keys, n, w) => Ends::Reflect,
            e => e,
        };
        let mut slopes = Vec::with_capacity(n.saturating_sub(1) * w);
        for i in 0..n.saturating_sub(1) {
            let dt = times[i + 1] - times[i];
            for c in 0..w {
                slopes.push((keys[(i + 1) * w + c] - keys[i * w + c]) / dt);
            }
        }
        let tangents = key_tangents(times, &slopes, w, 1, ends, overshoot);
        let curve = Hermite::new(times, w, &keys[..w], &keys[(n - 1) * w..], |i, c| {
            let dt = times[i + 1] - times[i];
            [
                keys[i * w + c],
                dt * tangents[i * w + c],
                keys[(i + 1) * w + c],
                dt * tangents[(i + 1) * w + c],
            ]
        });
        Ok(VectorSpline {
            keys: keys.to_vec(),
            tangents,
            ends,
            curve,
        })
    }

    /// The key times `t_i`.
    pub fn times(&self) -> &[f64] {
        self.curve.times()
    }

    /// Components per key.
    pub fn width(&self) -> usize {
        self.curve.width
    }

    /// The key values `p_i`, `n * width`, key-major.
    pub fn keys(&self) -> &[f64] {
        &self.keys
    }

    /// The key tangents `m_i` in value units per second, `n * width`, key-major
    /// (component `c` of key `i` at `i * width + c`).
    pub fn tangents(&self) -> &[f64] {
        &self.tangents
    }

    /// The tangent of key `i`, `width` numbers.
    pub fn tangent(&self, i: usize) -> Option<&[f64]> {
        let w = self.width();
        self.tangents.get(i * w..(i + 1) * w)
    }

    /// The end condition in effect: the requested one, except `Loop` on a track that is not
    /// cyclic, which became `Reflect`.
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// Segment `i`'s cubic per component as `[c0, c1, c2, c3]`, the value being
    /// `c0 + c1 s + c2 s² + c3 s³` with `s = (t - t_i) / Δ_i`; `None` past the last segment.
    pub fn segment_coefficients(&self, i: usize) -> Option<&[[f64; 4]]> {
        self.curve.segment(i)
    }

    /// The evaluator (shared with the componentwise rotation curve).
    pub(crate) fn hermite(&self) -> &Hermite {
        &self.curve
    }
}

impl Curve for VectorSpline {
    fn width(&self) -> usize {
        self.curve.width
    }
    fn domain(&self) -> (f64, f64) {
        self.curve.domain()
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        self.curve.sample_into(t, out)
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        self.curve.grid_into(times, out)
    }
}

/// [`VectorSpline::new`] then [`Curve::sample_grid`] in one pass, without building the
/// spline: the key tangents and the power-basis coefficients of a segment are computed when
/// the grid walk enters it ([`CatmullRom`], each slope and tangent once, rolled forward),
/// then its samples are written, in an AVX-512 or AVX2 copy where the CPU has it
/// ([`lanes::wide_vectors!`]). The same operations in the same order as the two steps,
/// so the same bits; the same errors. Returns the end condition in effect (see
/// [`VectorSpline::ends`]).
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
    let ends = match ends {
        Ends::Loop if !is_cyclic(keys, times.len(), width) => Ends::Reflect,
        e => e,
    };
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

/// Components `c0 .. c0 + W` of `v` (zeros where `v` is too short).
#[inline(always)]
pub(crate) fn row<const W: usize>(v: &[f64], c0: usize) -> [f64; W] {
    match v.get(c0..).and_then(|r| r.first_chunk::<W>()) {
        Some(r) => *r,
        None => std::array::from_fn(|c| v.get(c0 + c).copied().unwrap_or(0.0)),
    }
}

/// Write `v` as f32 into components `c0 .. c0 + W` of the output row `o`.
#[inline(always)]
pub(crate) fn put_f32<const W: usize>(o: &mut [f32], c0: usize, v: [f64; W]) {
    if let Some(d) = o.get_mut(c0..).and_then(|d| d.first_chunk_mut::<W>()) {
        *d = v.map(|x| x as f32);
    }
}

/// A job over the columns of a track, run in chunks of a width known at compile time.
pub(crate) trait Columns {
    /// Handle components `c0 .. c0 + W`.
    fn run<const W: usize>(&mut self, c0: usize);
}

/// Run `job` over the components of a `width`-wide track: widths 1 to 4 in one go (fixed-size
/// arrays that stay in registers), wider ones (morph weights) in the fewest chunks of at
/// most 4, as even as can be (5 = 3 + 2, 9 = 3 + 3 + 3), so that no pass carries a lone
/// component. Every component of these curves is independent, so the chunking changes no
/// operation on any component.
#[inline(always)]
pub(crate) fn by_columns(width: usize, job: &mut impl Columns) {
    let passes = width.div_ceil(4);
    let mut c0 = 0;
    for p in 0..passes {
        // The first `width % passes` chunks take one more component.
        let size = width / passes + usize::from(p < width % passes);
        match size {
            1 => job.run::<1>(c0),
            2 => job.run::<2>(c0),
            3 => job.run::<3>(c0),
            4 => job.run::<4>(c0),
            _ => {}
        }
        c0 += size;
    }
}

/// One segment for [`walk`]: the power-basis coefficients `c0, c1, c2, c3` of
/// `c0 + s (c1 + s (c2 + s c3))` per component, and `1 / Δ`.
pub(crate) struct Piece<const W: usize> {
    /// `coef[j][c]`: the coefficient of `s^j` of component `c` (power-major, so a sample is
    /// `W`-wide arithmetic on whole rows).
    pub(crate) coef: [[f64; W]; 4],
    /// `1 / (t_{i+1} - t_i)`.
    pub(crate) k: f64,
}

/// Where [`walk`] gets a segment when the grid enters it: computed on the spot (the one-pass
/// bakes) or looked up (a built [`Hermite`]).
pub(crate) trait Segments<const W: usize> {
    /// Segment `seg` (`seg <= n - 2`) from `t0 = t_seg` to `t1 = t_{seg+1}`; `None` when its
    /// data is missing (never for checked keys).
    fn piece(&mut self, seg: usize, t0: f64, t1: f64) -> Option<Piece<W>>;
}

/// The Hermite power-basis coefficients of one component from `[p_i, Δ m_out, p_{i+1},
/// Δ m_in]` (the one formula of every Hermite segment here).
#[inline(always)]
pub(crate) fn power_basis(p0: f64, d0: f64, p1: f64, d1: f64) -> [f64; 4] {
    [
        p0,
        d0,
        3.0 * (p1 - p0) - 2.0 * d0 - d1,
        2.0 * (p0 - p1) + d0 + d1,
    ]
}

/// [`power_basis`] of `W` components, power-major (`[c0, c1, c2, c3]` rows of `W`).
#[inline(always)]
pub(crate) fn power_rows<const W: usize>(
    p0: &[f64; W],
    d0: &[f64; W],
    p1: &[f64; W],
    d1: &[f64; W],
) -> [[f64; W]; 4] {
    let q: [[f64; 4]; W] = std::array::from_fn(|c| power_basis(p0[c], d0[c], p1[c], d1[c]));
    std::array::from_fn(|j| std::array::from_fn(|c| q[c][j]))
}

/// Evaluate `W` components at the ascending `grid` times: a forward walk finds each time's
/// segment, `segs` gives the segment once when the walk enters it, and every value goes with
/// its row of `out` (`stride` floats per time) to `put`; at or before the first key (or
/// NaN) the value is `first`, at or after the last `last`. A time that goes backwards is
/// found by binary search (the segment is then fetched again).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn walk<const W: usize>(
    times: &[f64],
    first: [f64; W],
    last: [f64; W],
    segs: &mut impl Segments<W>,
    grid: &[f64],
    out: &mut [f32],
    stride: usize,
    mut put: impl FnMut(&mut [f32], [f64; W]),
) {
    if stride == 0 {
        return;
    }
    let mut at = Walk::new(times);
    let mut cur: Option<usize> = None;
    let mut piece = Piece {
        coef: [[0.0; W]; 4],
        k: 0.0,
    };
    let mut t0 = 0.0;
    for (&t, o) in grid.iter().zip(out.chunks_exact_mut(stride)) {
        match at.at(t) {
            At::Before => put(o, first),
            At::After => put(o, last),
            At::Segment(i) => {
                if cur != Some(i) {
                    let (Some(&a), Some(&b)) = (times.get(i), times.get(i + 1)) else {
                        continue;
                    };
                    let Some(p) = segs.piece(i, a, b) else {
                        continue;
                    };
                    piece = p;
                    t0 = a;
                    cur = Some(i);
                }
                let s = (t - t0) * piece.k;
                let [a, b, c, d] = &piece.coef;
                put(
                    o,
                    std::array::from_fn(|i| a[i] + s * (b[i] + s * (c[i] + s * d[i]))),
                );
            }
        }
    }
}

/// Keys whose tangents [`CatmullRom`] computes at a time.
const BLOCK: usize = 32;

/// The vector Catmull-Rom segments of one chunk of components, computed as the walk enters
/// them. The key tangents are computed a block of [`BLOCK`] keys at a time, component by
/// component over the block's keys (component-major arrays, so each loop is a run of
/// independent lanes that vectorizes, divisions included), each slope and tangent once per
/// block; the power-basis coefficients are computed for the segments the grid lands in. A
/// segment outside the block (the walk moved on, or jumped back) starts a new block at it.
/// Every tangent is the rule of [`KeyTangents::at`], so the same bits wherever a block
/// starts.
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
                s[c][j] = (v[c][j + 1] - v[c][j]) / d[j];
            }
        }
        // `m[c][j]`: component `c` of the tangent of key `first + j`.
        let clamp = tan.clamp;
        let mut m = [[0.0; BLOCK + 1]; W];
        for c in 0..W {
            for j in 0..BLOCK {
                let (dl, dr) = (d[j], d[j + 1]);
                m[c][j] = scalar_tangent(dl, dr, dl + dr, s[c][j], s[c][j + 1], clamp);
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

/// One key's tangent on demand, components `c0 .. c0 + W` at a time: [`key_tangents`] with
/// one-component groups, key by key (the same operations, so the same bits).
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
    /// `Δ_i`, or NaN past the end (never reached: callers stay within `0..n-1`).
    #[inline(always)]
    fn dt(&self, i: usize) -> f64 {
        match (self.times.get(i), self.times.get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        }
    }

    /// Key `i`'s components `c0 .. c0 + W`.
    #[inline(always)]
    fn key<const W: usize>(&self, i: usize) -> Option<&[f64; W]> {
        self.keys.get(i * self.w + self.c0..)?.first_chunk::<W>()
    }

    /// Segment `i`'s slopes (zeros past the end).
    #[inline(always)]
    fn slopes<const W: usize>(&self, i: usize) -> [f64; W] {
        let dt = self.dt(i);
        match (self.key::<W>(i), self.key::<W>(i + 1)) {
            (Some(a), Some(b)) => std::array::from_fn(|c| (b[c] - a[c]) / dt),
            _ => [0.0; W],
        }
    }

    /// The interior tangent from the left slopes `sl` over `dl` and the right slopes `sr`
    /// over `dr`.
    #[inline(always)]
    fn interior<const W: usize>(&self, dl: f64, dr: f64, sl: &[f64; W], sr: &[f64; W]) -> [f64; W] {
        let sum = dl + dr;
        std::array::from_fn(|c| scalar_tangent(dl, dr, sum, sl[c], sr[c], self.clamp))
    }

    /// The interior tangent of a key from segments `l_seg` and `r_seg`.
    #[inline(always)]
    fn interior_of<const W: usize>(&self, l_seg: usize, r_seg: usize) -> [f64; W] {
        let (sl, sr) = (self.slopes::<W>(l_seg), self.slopes::<W>(r_seg));
        self.interior(self.dt(l_seg), self.dt(r_seg), &sl, &sr)
    }

    /// The tangent of key `i`.
    fn at<const W: usize>(&self, i: usize) -> [f64; W] {
        let n = self.times.len();
        if n < 2 {
            return [0.0; W];
        }
        let last = n - 1;
        if n == 2 {
            return self.slopes::<W>(0);
        }
        if i > 0 && i < last {
            return self.interior_of::<W>(i - 1, i);
        }
        let (seg, nb) = if i == 0 { (0, 1) } else { (n - 2, n - 2) };
        match self.ends {
            Ends::Reflect => self.slopes::<W>(seg),
            Ends::Zero => [0.0; W],
            Ends::Loop => self.interior_of::<W>(n - 2, 0),
            Ends::Natural => {
                // `(3 S - m_nb) / 2`, then (when clamping) zero against `S`, capped at 3 |S|.
                let m = self.interior_of::<W>(nb - 1, nb);
                let s = self.slopes::<W>(seg);
                std::array::from_fn(|c| {
                    let (s, m) = (s[c], m[c]);
                    let mut e = (3.0 * s - m) / 2.0;
                    if self.clamp {
                        let dot = e * s;
                        if dot <= 0.0 {
                            e = 0.0;
                        } else {
                            let cap = 3.0 * (s * s).sqrt();
                            let len = (e * e).sqrt();
                            if len > cap && len > 0.0 {
                                e *= cap / len;
                            }
                        }
                    }
                    e
                })
            }
        }
    }
}

/// Whether a vector track is cyclic for `--ends loop`: n >= 3 and every component of the
/// last key within 1e-5 of the first.
pub fn is_cyclic(keys: &[f64], n: usize, width: usize) -> bool {
    if n < 3 {
        return false;
    }
    match (keys.get(..width), keys.get((n - 1) * width..n * width)) {
        (Some(a), Some(b)) => a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-5),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spline(t: &[f64], p: &[f64], w: usize, ends: Ends, o: Overshoot) -> VectorSpline {
        VectorSpline::new(t, p, w, ends, o).unwrap()
    }

    #[test]
    fn uniform_keys_give_the_uniform_catmull_rom_formula() {
        let t = [0.0, 0.5, 1.0, 1.5, 2.0];
        let p = [0.3, 1.0, -2.0, 2.5, 0.0];
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Allow);
        for seg in 1..3 {
            let (p0, p1, p2, p3) = (p[seg - 1], p[seg], p[seg + 1], p[seg + 2]);
            for k in 0..=20 {
                let s = k as f64 / 20.0;
                let q = 0.5
                    * (2.0 * p1
                        + (-p0 + p2) * s
                        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s * s
                        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * s * s * s);
                let mut out = [0.0];
                sp.sample_clamped(t[seg] + s * 0.5, &mut out);
                assert!(
                    (out[0] - q).abs() < 1e-12,
                    "seg {seg} s {s}: {} vs {q}",
                    out[0]
                );
            }
        }
    }

    #[test]
    fn keys_are_passed_through_exactly() {
        let t = [0.0, 0.1155, 0.4419, 0.7734, 1.2964];
        let p = [
            0.4, 0.2, 1.1, 0.19, 0.9, 1.07, 1.0, 0.35, -1.04, 0.46, -1.56, 1.27, -0.2, 1.26, 0.74,
        ];
        for o in [Overshoot::Allow, Overshoot::Clamp] {
            let sp = spline(&t, &p, 3, Ends::Natural, o);
            let mut out = [0.0; 3];
            for (i, &ti) in t.iter().enumerate() {
                sp.sample_clamped(ti, &mut out);
                for c in 0..3 {
                    assert!((out[c] - p[i * 3 + c]).abs() <= 1e-12);
                }
            }
        }
    }

    #[test]
    fn clamp_keeps_a_ramp_into_a_hold_flat_and_in_range() {
        let t = [0.0, 0.1, 1.1, 1.2, 1.5];
        let p = [0.0, 1.0, 1.0, 0.0, 0.5];
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Clamp);
        let mut out = [0.0];
        for k in 0..=1500 {
            let tt = k as f64 * 0.001;
            sp.sample_clamped(tt, &mut out);
            assert!((0.0..=1.0).contains(&out[0]), "t {tt}: {}", out[0]);
            if (0.1..=1.1).contains(&tt) {
                assert!((out[0] - 1.0).abs() < 1e-12, "hold at {tt}: {}", out[0]);
            }
            // Every segment stays within its two keys.
            if let At::Segment(i) = locate(&t, tt) {
                let (lo, hi) = (p[i].min(p[i + 1]), p[i].max(p[i + 1]));
                assert!(out[0] >= lo - 1e-12 && out[0] <= hi + 1e-12);
            }
        }
        // Without the clamp the same track overshoots.
        let sp = spline(&t, &p, 1, Ends::Reflect, Overshoot::Allow);
        sp.sample_clamped(0.3, &mut out);
        assert!(out[0] > 1.0);
    }

    #[test]
    fn loop_gives_equal_end_tangents_and_falls_back_when_open() {
        let t = [0.0, 0.3, 0.5, 1.0, 1.2];
        let p = [0.0, 1.0, 1.0, 0.5, 0.5, -1.0, -1.0, 0.0, 0.0, 1.0];
        for o in [Overshoot::Allow, Overshoot::Clamp] {
            let sp = spline(&t, &p, 2, Ends::Loop, o);
            assert_eq!(sp.ends(), Ends::Loop);
            assert_eq!(sp.tangent(0), sp.tangent(4));
        }
        let open = [0.0, 1.0, 3.0, 2.0, 5.0];
        let sp = spline(&t, &open, 1, Ends::Loop, Overshoot::Allow);
        assert_eq!(sp.ends(), Ends::Reflect);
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

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        assert!(VectorSpline::new(&[], &[], 3, Ends::Reflect, Overshoot::Clamp).is_err());
        assert!(
            VectorSpline::new(&[0.0, 1.0], &[1.0], 1, Ends::Reflect, Overshoot::Clamp).is_err()
        );
        assert!(
            VectorSpline::new(&[1.0, 0.0], &[1.0, 2.0], 1, Ends::Reflect, Overshoot::Clamp)
                .is_err()
        );
        assert!(VectorSpline::new(
            &[0.0, 1.0],
            &[1.0, f64::NAN],
            1,
            Ends::Reflect,
            Overshoot::Clamp
        )
        .is_err());
        assert!(VectorSpline::new(&[0.0], &[], 0, Ends::Reflect, Overshoot::Clamp).is_err());
    }
}
