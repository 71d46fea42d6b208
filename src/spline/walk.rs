//! The one-pass grid walk of the piecewise cubics: [`walk`] samples `W` components at
//! ascending times, taking a segment's power-basis rows from a [`Segments`] source when the
//! grid enters it, and [`by_columns`] runs a job over a wide track in chunks of a width
//! known at compile time (fixed-size arrays that stay in registers). The one-pass bakes of
//! vector tracks, componentwise rotations and CUBICSPLINE drive it.

use super::locate::{At, Walk};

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

/// Where [`walk`] gets a segment when the grid enters it, computed on the spot (from the
/// keys' Catmull-Rom tangents, or from stored CUBICSPLINE tangents).
pub(crate) trait Segments<const W: usize> {
    /// Segment `seg` (`seg <= n - 2`) from `t0 = t_seg` to `t1 = t_{seg+1}`; `None` when its
    /// data is missing (never for checked keys).
    fn piece(&mut self, seg: usize, t0: f64, t1: f64) -> Option<Piece<W>>;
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
