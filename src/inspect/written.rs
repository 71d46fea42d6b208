//! The curve the bake writes for a vector track, as a piecewise cubic: the smooth curve
//! ([`Piecewise::of_track`]) held in the track's range ([`Track::value_range`], a pointer
//! property's Object Model range), so `inspect` and `plot` measure what an engine plays.
//!
//! Clamping one component of a cubic to `[lo, hi]` gives a curve that is the cubic where it
//! is inside and the bound where it is outside. [`written`] splits each segment that leaves
//! the range at the times a component meets a bound (roots of `p(s) = bound`, found on the
//! cubic's monotone pieces by bisection to the last bit), and gives each piece the cubic
//! re-expanded on it, or the bound as a constant, per component: every closed form of
//! [`cubic`](super::cubic) (extremes, derivatives, the chord error of the bake) then holds on
//! the written curve unchanged. A track whose curve stays inside its range, or leaves it by
//! rounding only (within 1e-12 of a bound of magnitude at most 1), and every track without a
//! range, is returned as [`Piecewise::of_track`] builds it, to the bit.

use super::cubic::{quadratic_roots_in, range_on, Piecewise};
use crate::options::SplineOptions;
use crate::spline::hermite::eval;
use crate::track::Track;

/// The written curve of a vector track, and where the range clamp acts on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The curve as written: the smooth curve held in the track's range.
    pub curve: Piecewise,
    /// `None` when the clamp never moves the curve; otherwise the largest jump of the
    /// velocity (units/s, Euclidean over the components) where a component comes onto its
    /// bound or leaves it: the kinks the clamp makes.
    pub range_kink: Option<f64>,
}

/// The curve `bake` writes for `track` under `opts` (see the module doc); `None` where
/// [`Piecewise::of_track`] is `None`.
pub fn written(track: &Track, opts: &SplineOptions) -> Option<Written> {
    let pw = Piecewise::of_track(track, opts)?;
    let Some(range) = track.value_range() else {
        return Some(Written {
            curve: pw,
            range_kink: None,
        });
    };
    let (lo, hi) = range.bounds();
    Some(clamped(pw, f64::from(lo), f64::from(hi)))
}

/// The keys' values as written: each component moved into the track's range (unchanged
/// without one).
pub fn written_key(track: &Track, key: &[f64]) -> Vec<f64> {
    match track.value_range() {
        Some(range) => {
            let (lo, hi) = range.bounds();
            key.iter()
                .map(|&v| clamp(v, f64::from(lo), f64::from(hi)))
                .collect()
        }
        None => key.to_vec(),
    }
}

/// `x` in `[lo, hi]`.
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// Whether component `co` of a segment leaves `[lo, hi]` on `s ∈ [0, 1]` by more than
/// rounding: an excursion within `1e-12 · max(1, |lo|, |hi|)` of a bound (a curve whose keys
/// sit on the bound dipping by 1e-19 through the sums of its coefficients) is measured as it
/// is, unclamped; it differs from the written curve by less than any figure shows.
fn leaves(co: &[f64; 4], lo: f64, hi: f64) -> bool {
    let scale = [1.0, lo.abs(), hi.abs()]
        .into_iter()
        .filter(|x| x.is_finite())
        .fold(1.0, f64::max);
    let eps = 1e-12 * scale;
    let (mn, mx) = range_on(co, 0.0, 1.0);
    mn < lo - eps || mx > hi + eps
}

/// `pw` with every component held in `[lo, hi]`.
pub(crate) fn clamped(pw: Piecewise, lo: f64, hi: f64) -> Written {
    let w = pw.width;
    let segs = pw.segments();
    let touched = (0..segs).any(|i| {
        pw.dt(i) > 0.0
            && pw
                .segment(i)
                .is_some_and(|seg| seg.iter().any(|co| leaves(co, lo, hi)))
    });
    if !touched || w == 0 {
        return Written {
            curve: pw,
            range_kink: None,
        };
    }
    let mut times = Vec::with_capacity(pw.times.len() + 8);
    let mut coeffs = Vec::with_capacity(pw.coeffs.len() + 8 * w);
    // Per piece and component: whether the component is held on a bound there.
    let mut held: Vec<bool> = Vec::with_capacity(pw.coeffs.len() + 8 * w);
    let mut cuts = Vec::new();
    // Per component of the segment: whether it leaves the range (and is clamped).
    let mut out: Vec<bool> = Vec::with_capacity(w);
    for i in 0..segs {
        let (Some(seg), Some(&t0)) = (pw.segment(i), pw.times.get(i)) else {
            continue;
        };
        let dt = pw.dt(i);
        cuts.clear();
        cuts.push(0.0);
        out.clear();
        out.extend(seg.iter().map(|co| dt > 0.0 && leaves(co, lo, hi)));
        for (co, _) in seg.iter().zip(&out).filter(|(_, o)| **o) {
            crossings(co, lo, hi, &mut cuts);
        }
        cuts.push(1.0);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        for p in cuts.windows(2) {
            let (a, b) = (p[0], p[1]);
            times.push(t0 + a * dt);
            let mid = 0.5 * (a + b);
            for (co, &clamp) in seg.iter().zip(&out) {
                let m = eval(co, mid);
                if clamp && (m > hi || m < lo) {
                    coeffs.push([if m > hi { hi } else { lo }, 0.0, 0.0, 0.0]);
                    held.push(true);
                } else if a == 0.0 && b == 1.0 {
                    coeffs.push(*co);
                    held.push(false);
                } else {
                    coeffs.push(restricted(co, a, b));
                    held.push(false);
                }
            }
        }
    }
    if let Some(&last) = pw.times.last() {
        times.push(last);
    }
    let curve = Piecewise {
        times,
        width: w,
        coeffs,
    };
    let range_kink = Some(clamp_kinks(&curve, &held));
    Written { curve, range_kink }
}

/// The largest velocity jump at a breakpoint of `curve` made by the clamp: per component, the
/// jump where it is held on one side and not on the other.
fn clamp_kinks(curve: &Piecewise, held: &[bool]) -> f64 {
    let w = curve.width;
    let mut worst = 0.0f64;
    for j in 1..curve.segments() {
        let (Some(a), Some(b)) = (curve.segment(j - 1), curve.segment(j)) else {
            continue;
        };
        let (da, db) = (curve.dt(j - 1), curve.dt(j));
        if !(da > 0.0 && db > 0.0) {
            continue;
        }
        let mut sq = 0.0;
        for c in 0..w {
            let (ha, hb) = (
                held.get((j - 1) * w + c).copied().unwrap_or(false),
                held.get(j * w + c).copied().unwrap_or(false),
            );
            if ha != hb {
                let va = (a[c][1] + 2.0 * a[c][2] + 3.0 * a[c][3]) / da;
                let vb = b[c][1] / db;
                sq += (vb - va) * (vb - va);
            }
        }
        worst = worst.max(sq.sqrt());
    }
    worst
}

/// The cubic `co` on `s ∈ [a, b]` re-expanded in `u = (s - a) / (b - a) ∈ [0, 1]`.
fn restricted(co: &[f64; 4], a: f64, b: f64) -> [f64; 4] {
    let d = b - a;
    let [_, c1, c2, c3] = *co;
    [
        eval(co, a),
        (c1 + a * (2.0 * c2 + 3.0 * c3 * a)) * d,
        (c2 + 3.0 * c3 * a) * d * d,
        c3 * d * d * d,
    ]
}

/// Push the `s ∈ (0, 1)` where `co` meets `lo` or `hi`: on each monotone piece of the cubic
/// (split at the roots of its derivative), a sign change of `p - bound` is bisected.
fn crossings(co: &[f64; 4], lo: f64, hi: f64, out: &mut Vec<f64>) {
    let (r, k) = quadratic_roots_in(co[1], 2.0 * co[2], 3.0 * co[3], 0.0, 1.0);
    let mut ends = [0.0, 1.0, 1.0, 1.0];
    let mut roots = [r[0].min(r[1]), r[0].max(r[1])];
    if k == 1 {
        roots[0] = r[0];
    }
    let n = k + 2;
    for (e, r) in ends.iter_mut().skip(1).zip(roots.iter().take(k)) {
        *e = *r;
    }
    for p in ends.get(..n).unwrap_or_default().windows(2) {
        let (a, b) = (p[0], p[1]);
        if b <= a {
            continue;
        }
        for bound in [lo, hi] {
            if !bound.is_finite() {
                continue;
            }
            let (fa, fb) = (eval(co, a) - bound, eval(co, b) - bound);
            if fa * fb < 0.0 {
                out.push(bisect(co, bound, a, b, fa < 0.0));
            } else if fb == 0.0 && b < 1.0 {
                // Touching the bound at a turn of the cubic: a piece ends there.
                out.push(b);
            }
        }
    }
}

/// The `s ∈ (a, b)` where the monotone `co` meets `bound` (`rising`: below it at `a`),
/// to the last bit of `s`.
fn bisect(co: &[f64; 4], bound: f64, mut a: f64, mut b: f64, rising: bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let below = eval(co, m) < bound;
        if below == rising {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense evaluation of a piecewise cubic at `t` (clamped to its domain).
    fn at(pw: &Piecewise, t: f64, c: usize) -> f64 {
        let (d0, d1) = (pw.times[0], *pw.times.last().unwrap());
        let t = t.clamp(d0, d1);
        let i = pw.locate(t);
        let s = if pw.dt(i) > 0.0 {
            (t - pw.times[i]) / pw.dt(i)
        } else {
            0.0
        };
        eval(&pw.segment(i).unwrap()[c], s)
    }

    #[test]
    fn the_written_curve_is_the_clamped_curve_everywhere() {
        // Two components, one swinging through both bounds, one inside throughout.
        let pw = Piecewise {
            times: vec![0.0, 1.0, 3.0],
            width: 2,
            coeffs: vec![
                [0.5, 3.0, -1.0, -4.0],
                [0.4, 0.1, 0.0, 0.0],
                [-1.5, 0.0, 6.0, -3.5],
                [0.5, 0.0, 0.0, 0.0],
            ],
        };
        let w = clamped(pw.clone(), 0.0, 1.0);
        assert!(w.range_kink.is_some_and(|k| k > 0.0));
        assert!(w.curve.segments() > pw.segments());
        for k in 0..=3000 {
            let t = k as f64 * 1e-3;
            for c in 0..2 {
                let want = at(&pw, t, c).clamp(0.0, 1.0);
                let got = at(&w.curve, t, c);
                assert!((got - want).abs() < 1e-12, "t {t} c {c}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn a_dip_of_rounding_below_a_bound_is_not_clamped() {
        // Keys on 0 at both ends, a dip of 1e-19 between: rounding, not an overshoot.
        let pw = Piecewise {
            times: vec![0.0, 1.0],
            width: 1,
            coeffs: vec![[0.0, -4e-19, 4e-19, 0.0]],
        };
        let w = clamped(pw.clone(), 0.0, 1.0);
        assert_eq!(w.curve, pw);
        assert_eq!(w.range_kink, None);
    }

    #[test]
    fn a_curve_inside_its_range_is_returned_as_it_is() {
        let pw = Piecewise {
            times: vec![0.0, 1.0],
            width: 1,
            coeffs: vec![[0.2, 0.3, 0.1, -0.1]],
        };
        let w = clamped(pw.clone(), 0.0, 1.0);
        assert_eq!(w.curve, pw);
        assert_eq!(w.range_kink, None);
    }
}
