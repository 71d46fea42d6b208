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
                coeffs.push([
                    p0,
                    d0,
                    3.0 * (p1 - p0) - 2.0 * d0 - d1,
                    2.0 * (p0 - p1) + d0 + d1,
                ]);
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
/// the grid walk enters it (the previous segment's right tangent reused), then its samples
/// are written. The same operations in the same order as the two steps, so the same bits;
/// the same errors. Returns the end condition in effect (see [`VectorSpline::ends`]).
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
    let n = times.len();
    let w = width;
    let ends = match ends {
        Ends::Loop if !is_cyclic(keys, n, w) => Ends::Reflect,
        e => e,
    };
    let tan = KeyTangents {
        times,
        keys,
        w,
        ends,
        clamp: overshoot == Overshoot::Clamp,
    };
    let (Some(&first_t), Some(&last_t)) = (times.first(), times.last()) else {
        return Ok(ends);
    };
    let first = keys.get(..w).unwrap_or_default();
    let last = keys.get((n - 1) * w..n * w).unwrap_or_default();
    let mut ml = vec![0.0; w];
    let mut mr = vec![0.0; w];
    // Slopes of segment `s_seg` (`sr`) and a buffer: a key's right slopes are the next key's
    // left ones.
    let mut sl = vec![0.0; w];
    let mut sr = vec![0.0; w];
    let mut s_seg: Option<usize> = None;
    let mut coef = vec![[0.0; 4]; w];
    let mut cur: Option<usize> = None;
    let (mut t0, mut k) = (0.0, 0.0);
    let mut seg = 0usize;
    for (&t, o) in grid.iter().zip(out.chunks_exact_mut(w)) {
        if t.is_nan() || t <= first_t {
            o.iter_mut().zip(first).for_each(|(x, &v)| *x = v as f32);
            continue;
        }
        if t >= last_t {
            o.iter_mut().zip(last).for_each(|(x, &v)| *x = v as f32);
            continue;
        }
        // n >= 2 and first < t < last here; `seg <= n - 2`.
        match times.get(seg) {
            Some(&start) if t >= start => {
                while seg + 2 < n && times.get(seg + 1).is_some_and(|&x| t >= x) {
                    seg += 1;
                }
            }
            _ => {
                if let At::Segment(i) = locate(times, t) {
                    seg = i;
                }
            }
        }
        if cur != Some(seg) {
            let (Some(&a), Some(&b)) = (times.get(seg), times.get(seg + 1)) else {
                continue;
            };
            if cur.is_some_and(|c| c + 1 == seg) {
                std::mem::swap(&mut ml, &mut mr);
            } else {
                tan.at(seg, &mut ml);
            }
            if seg + 2 < n {
                // Key seg + 1 is interior: its left slopes are segment seg's.
                if s_seg == Some(seg) {
                    std::mem::swap(&mut sl, &mut sr);
                } else {
                    tan.slopes(seg, &mut sl);
                }
                tan.slopes(seg + 1, &mut sr);
                s_seg = Some(seg + 1);
                tan.interior_from(tan.dt(seg), tan.dt(seg + 1), &sl, &sr, &mut mr);
            } else {
                tan.at(seg + 1, &mut mr);
            }
            let dt = b - a;
            let (Some(p0s), Some(p1s)) = (
                keys.get(seg * w..(seg + 1) * w),
                keys.get((seg + 1) * w..(seg + 2) * w),
            ) else {
                continue;
            };
            for ((((q, &p0), &p1), &m0), &m1) in coef.iter_mut().zip(p0s).zip(p1s).zip(&ml).zip(&mr)
            {
                let (d0, d1) = (dt * m0, dt * m1);
                *q = [
                    p0,
                    d0,
                    3.0 * (p1 - p0) - 2.0 * d0 - d1,
                    2.0 * (p0 - p1) + d0 + d1,
                ];
            }
            t0 = a;
            k = 1.0 / (b - a);
            cur = Some(seg);
        }
        let s = (t - t0) * k;
        for (x, q) in o.iter_mut().zip(&coef) {
            *x = (q[0] + s * (q[1] + s * (q[2] + s * q[3]))) as f32;
        }
    }
    Ok(ends)
}

/// One key's tangent on demand: [`key_tangents`] with one-component groups, key by key
/// (the same operations, so the same bits).
struct KeyTangents<'a> {
    times: &'a [f64],
    keys: &'a [f64],
    w: usize,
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

    /// Segment `i`'s slope of component `c`.
    #[inline(always)]
    fn slope(&self, i: usize, c: usize, dt: f64) -> f64 {
        let w = self.w;
        match (self.keys.get(i * w + c), self.keys.get((i + 1) * w + c)) {
            (Some(a), Some(b)) => (b - a) / dt,
            _ => 0.0,
        }
    }

    /// Segment `i`'s slopes into `out` (zeros past the end).
    #[inline(always)]
    fn slopes(&self, i: usize, out: &mut [f64]) {
        let w = self.w;
        let dt = self.dt(i);
        match (
            self.keys.get(i * w..(i + 1) * w),
            self.keys.get((i + 1) * w..(i + 2) * w),
        ) {
            (Some(a), Some(b)) => {
                for ((o, &a), &b) in out.iter_mut().zip(a).zip(b) {
                    *o = (b - a) / dt;
                }
            }
            _ => out.fill(0.0),
        }
    }

    /// The interior tangent from the left slopes `sl` over `dl` and the right slopes `sr`
    /// over `dr` (the arithmetic of [`KeyTangents::interior`]).
    #[inline(always)]
    fn interior_from(&self, dl: f64, dr: f64, sl: &[f64], sr: &[f64], out: &mut [f64]) {
        let sum = dl + dr;
        for ((o, &l), &r) in out.iter_mut().zip(sl).zip(sr) {
            *o = scalar_tangent(dl, dr, sum, l, r, self.clamp);
        }
    }

    /// The interior tangent of key `i` (`1 <= i <= n - 2`) from segments `l` and `r`.
    #[inline(always)]
    fn interior(&self, l_seg: usize, r_seg: usize, out: &mut [f64]) {
        let (dl, dr) = (self.dt(l_seg), self.dt(r_seg));
        let sum = dl + dr;
        for (c, o) in out.iter_mut().enumerate() {
            let l = self.slope(l_seg, c, dl);
            let r = self.slope(r_seg, c, dr);
            *o = scalar_tangent(dl, dr, sum, l, r, self.clamp);
        }
    }

    /// The tangent of key `i` into `out` (`w` numbers).
    fn at(&self, i: usize, out: &mut [f64]) {
        let n = self.times.len();
        if n < 2 {
            out.fill(0.0);
            return;
        }
        let last = n - 1;
        if n == 2 {
            let d = self.dt(0);
            for (c, o) in out.iter_mut().enumerate() {
                *o = self.slope(0, c, d);
            }
            return;
        }
        if i > 0 && i < last {
            self.interior(i - 1, i, out);
            return;
        }
        let (seg, nb) = if i == 0 { (0, 1) } else { (n - 2, n - 2) };
        match self.ends {
            Ends::Reflect => {
                let d = self.dt(seg);
                for (c, o) in out.iter_mut().enumerate() {
                    *o = self.slope(seg, c, d);
                }
            }
            Ends::Zero => out.fill(0.0),
            Ends::Loop => self.interior(n - 2, 0, out),
            Ends::Natural => {
                // `(3 S - m_nb) / 2`, then (when clamping) zero against `S`, capped at 3 |S|.
                self.interior(nb - 1, nb, out);
                let d = self.dt(seg);
                for (c, o) in out.iter_mut().enumerate() {
                    let s = self.slope(seg, c, d);
                    let mut e = (3.0 * s - *o) / 2.0;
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
                    *o = e;
                }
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

    #[test]
    fn vector_grid_gives_the_bits_of_the_spline() {
        let t = [0.0, 0.3, 0.5, 1.0, 1.2, 1.25, 2.0];
        let p = [
            0.0, 1.0, 1.0, 0.5, 0.5, -1.0, -1.0, 0.0, 0.0, 1.0, 0.2, 0.3, 0.01, 1.0,
        ];
        // Ascending with repeats, outside the domain, and one step back.
        let mut grid: Vec<f64> = (-3..=70).map(|k| k as f64 * 0.03).collect();
        grid.extend([0.4, 0.0, 2.0, f64::NAN, 1.1]);
        for n in [1, 2, 3, 7] {
            for ends in [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop] {
                for o in [Overshoot::Allow, Overshoot::Clamp] {
                    let (t, p) = (&t[..n], &p[..2 * n]);
                    let sp = spline(t, p, 2, ends, o);
                    let mut want = vec![0f32; grid.len() * 2];
                    sp.sample_grid(&grid, &mut want);
                    let mut got = vec![0f32; grid.len() * 2];
                    let e = vector_grid(t, p, 2, ends, o, &grid, &mut got).unwrap();
                    assert_eq!(e, sp.ends());
                    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&got), bits(&want), "n {n} {ends:?} {o:?}");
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
