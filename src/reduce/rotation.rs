//! The chord bound of a rotation track: how far the slerp between two kept samples strays
//! from the smooth curve, checked densely enough that no peak can be missed.
//!
//! Where every key segment of a span has a bound of the curve's acceleration (the log
//! spline, `--linear keep`), the proof is second order ([`second_order`]): pieces as long
//! as the square root of the room under the bound, far fewer evaluations than the walk
//! below, which stays for the componentwise spline and CUBICSPLINE sources.
//!
//! Rotation curves have no closed form for this, so the check samples the error
//! `e(t)` = the rotation angle between the curve and the slerp (shortest path, as glTF
//! plays it), and steps by a proven bound on how fast `e` can change. Both are unit
//! quaternions; the rotation-angle distance obeys the triangle inequality, so
//! `|e(t) - e(t')| <= (M + ω) |t - t'|`, with `ω` the slerp's constant angular speed and `M`
//! a bound of the curve's angular speed on `[t, t']`. From a time `t` with error `e(t)`,
//! nothing in the next `(tol - e(t)) / (M + ω)` seconds can exceed `tol`: the check walks
//! `[ta, tb]` in such steps and fails where the room runs out. A step first tries further,
//! to a time `u`: with `e` known at both ends, no time of `[t, u]` exceeds the tent
//! `(e(t) + e(u) + (M + ω)(u - t)) / 2` (the meeting of the two ends' Lipschitz cones),
//! which reaches past the cone of `t` alone wherever `e` changes slower than `M + ω` allows
//! (most of the time: the slerp turns with the curve). That is a proof, not a sampling:
//! the chord is accepted only when every time of it is covered.
//!
//! `M` per key segment, in rotation-angle radians per second (twice the speed on the unit
//! sphere of quaternions):
//! - `--rotation log`: the segment is a De Casteljau spherical Bézier of control points
//!   `c0..c3` with arcs of at most `Θ` (on the unit sphere). A first-level point runs along
//!   its arc at speed `θ_j <= Θ` per unit of the parameter. A slerp `γ(s) = slerp(x(s),
//!   y(s), s)` moves at most at `L + sec(L/2) max(|x'|, |y'|)`, with `L` the length of its arc
//!   (the parameter's own motion, plus the Jacobi field of the sphere, whose endpoints
//!   weights `sin((1-s)L)/sin L + sin(sL)/sin L` are at most `sec(L/2)`); the arcs of the
//!   later levels are no longer than `Θ` (the triangle inequality through the shared middle
//!   point). So the curve moves at most at `Θ (1 + sec(Θ/2) + sec²(Θ/2))` per unit of the
//!   parameter, `3Θ` for small arcs like a Euclidean cubic Bézier; over `Δ` seconds, times 2.
//!   Where `Θ` reaches `0.9 π` no bound is claimed and the check fails.
//! - `--rotation componentwise` and CUBICSPLINE sources: the curve is `p / |p|` with `p` a
//!   cubic per component, which moves at most at `|p'| / |p|`; `|p'|` is bounded by each
//!   component's largest derivative on the segment (a quadratic's, exact), `|p|` from below
//!   by each component's smallest magnitude (its range) and by `|p(0)|` minus the distance
//!   `p` can travel.
//! - `--linear keep`: slerp between the keys, at exactly the key arc's speed.
//!
//! Before a screening test is worth a proof, [`RotationBound::screen`] compares the chord
//! with the dense samples (the curve at the grid's times) only: a necessary condition,
//! cheap, used while searching; the proof ([`RotationBound::within`]) is made for the spans
//! that are kept. A proof first looks for a disproof: the error at a few times of the span
//! (its middle, quarters, ...); one at the bound is a time the walk could never step past,
//! so the span fails there at once instead of after the walk's whole budget of steps.

use crate::error::Result;
use crate::inspect::cubic::{range_on, Piecewise};
use crate::options::{LinearMode, SplineOptions};
use crate::spline::quat::{self, Arc, Quat};
use crate::spline::{curve, smooth, Curve, RotationSpline, Spline};

use super::second_order::{self, arc, bezier_accel};
use crate::track::{Interpolation, Track};

/// The error evaluations one proof may take before it gives up (and fails): this many, plus
/// [`STEPS_PER_SAMPLE`] per dense sample the span covers, so a long span of a smooth curve
/// gets the steps it needs and a short span whose error sits at the bound (a grid too
/// coarse for the curve) fails soon.
const BASE_STEPS: usize = 200;

/// See [`BASE_STEPS`].
const STEPS_PER_SAMPLE: usize = 250;

/// The bound of one rotation track.
pub(super) struct RotationBound {
    curve: Box<dyn Curve>,
    /// Key times.
    times: Vec<f64>,
    /// Per key segment, the bound `M` of the curve's angular speed (rad/s; infinite where
    /// none is claimed).
    speed: Vec<f64>,
    /// The log spline itself, when it is the curve (its segments evaluated directly).
    log: Option<RotationSpline>,
    /// Per key segment, the bound of the curve's acceleration in R⁴ (1/s²; infinite where
    /// none is claimed), for the second-order proof (`second_order`).
    accel: Vec<f64>,
    /// The bound, radians of rotation angle.
    tol: f64,
}

/// The rotation angle between two unit quaternions (radians, `0..π`).
pub(super) fn rotation_angle(a: &Quat, b: &Quat) -> f64 {
    2.0 * quat::angle_between(a, b)
}

/// The spherical Bézier's speed bound per unit of its parameter (sphere radians), or
/// infinity.
fn bezier_speed(c: &[Quat; 4]) -> f64 {
    let theta = arc(&c[0], &c[1])
        .max(arc(&c[1], &c[2]))
        .max(arc(&c[2], &c[3]));
    if theta >= 0.9 * std::f64::consts::PI {
        return f64::INFINITY;
    }
    let sec = 1.0 / (theta / 2.0).cos();
    theta * (1.0 + sec + sec * sec)
}

/// Segment `i`'s largest control arc `Θ` (sphere radians) of the log spline `r`: the outer
/// arcs as the key rates make them (`|ω| Δ / 3`) or as their ends are apart, whichever is
/// longer, the middle one between its ends.
fn control_arc(r: &RotationSpline, dts: &[f64], i: usize) -> Option<f64> {
    let c = r.control_points(i)?;
    let dt = *dts.get(i)?;
    let rate = |k: usize| -> Option<f64> {
        let w = r.key_rates().get(3 * k..3 * k + 3)?;
        Some((w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt() * dt.abs() / 3.0)
    };
    let first = arc(&c[0], &c[1]).max(rate(i)?);
    let last = arc(&c[2], &c[3]).max(rate(i + 1)?);
    Some(first.max(arc(&c[1], &c[2])).max(last))
}

/// `p / |p|`'s speed bound per unit of the parameter for a cubic `p` (four components),
/// or infinity where `|p|` may come near zero.
fn normalized_cubic_speed(seg: &[[f64; 4]]) -> f64 {
    let (mut dsq, mut low_sq, mut p0_sq) = (0.0, 0.0, 0.0);
    for co in seg {
        // p' = c1 + 2 c2 s + 3 c3 s², largest magnitude at an end or at its vertex.
        let d = |s: f64| co[1] + 2.0 * co[2] * s + 3.0 * co[3] * s * s;
        let mut m = d(0.0).abs().max(d(1.0).abs());
        if co[3] != 0.0 {
            let v = -co[2] / (3.0 * co[3]);
            if v > 0.0 && v < 1.0 {
                m = m.max(d(v).abs());
            }
        }
        dsq += m * m;
        let (mn, mx) = range_on(co, 0.0, 1.0);
        let small = if mn <= 0.0 && mx >= 0.0 {
            0.0
        } else {
            mn.abs().min(mx.abs())
        };
        low_sq += small * small;
        p0_sq += co[0] * co[0];
    }
    let dmax = dsq.sqrt();
    let low = low_sq.sqrt().max(p0_sq.sqrt() - dmax);
    if low <= 1e-3 {
        f64::INFINITY
    } else {
        dmax / low
    }
}

impl RotationBound {
    /// The bound of rotation `track`'s curve under `opts`, `tol_deg` degrees.
    pub(super) fn new(track: &Track, opts: &SplineOptions, tol_deg: f64) -> Result<Self> {
        let times = track.times.clone();
        let dts: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // Per unit of a segment's parameter to per second: divided by `Δ^power`, times 2
        // for speeds (rotation angle is twice the sphere's).
        let per = |per_s: Vec<f64>, factor: f64, power: i32| -> Vec<f64> {
            per_s
                .iter()
                .zip(&dts)
                .map(|(v, dt)| {
                    if *dt > 0.0 {
                        factor * v / dt.powi(power)
                    } else {
                        f64::INFINITY
                    }
                })
                .collect()
        };
        let per_second = |per_s: Vec<f64>| per(per_s, 2.0, 1);
        let per_second_sq = |per_s: Vec<f64>| per(per_s, 1.0, 2);
        let mut accel = vec![f64::INFINITY; dts.len()];
        let mut log = None;
        let (curve, speed): (Box<dyn Curve>, Vec<f64>) = match (track.interpolation, opts.linear) {
            (Interpolation::Linear, LinearMode::Smooth) => {
                let (s, _) = smooth(track, opts)?;
                let per_s: Vec<f64> = match &s {
                    Spline::Rotation(r) => {
                        log = Some(r.clone());
                        accel = per_second_sq(
                            (0..dts.len())
                                .map(|i| {
                                    control_arc(r, &dts, i).map_or(f64::INFINITY, bezier_accel)
                                })
                                .collect(),
                        );
                        (0..dts.len())
                            .map(|i| r.control_points(i).map_or(f64::INFINITY, bezier_speed))
                            .collect()
                    }
                    Spline::Componentwise(v) | Spline::Vector(v) => (0..dts.len())
                        .map(|i| {
                            v.segment_coefficients(i)
                                .map_or(f64::INFINITY, normalized_cubic_speed)
                        })
                        .collect(),
                };
                (Box::new(s), per_second(per_s))
            }
            (Interpolation::Linear, LinearMode::Keep) => {
                let keys = quat::align(&track.values).unwrap_or_default();
                let per_s = (0..dts.len())
                    .map(
                        |i| match (keys.get(4 * i..4 * i + 4), keys.get(4 * i + 4..4 * i + 8)) {
                            (Some(a), Some(b)) => {
                                let (a, b) = (quat_of(a), quat_of(b));
                                arc(&a, &b)
                            }
                            _ => f64::INFINITY,
                        },
                    )
                    .collect::<Vec<f64>>();
                // A slerp at constant speed `θ / Δ` accelerates at its square.
                accel = per_second_sq(per_s.iter().map(|th| th * th).collect());
                (curve(track, opts)?.0, per_second(per_s))
            }
            _ => {
                let pw = Piecewise::of_track(track, opts);
                let per_s = (0..dts.len())
                    .map(|i| {
                        pw.as_ref()
                            .and_then(|p| p.segment(i))
                            .map_or(f64::INFINITY, normalized_cubic_speed)
                    })
                    .collect();
                (curve(track, opts)?.0, per_second(per_s))
            }
        };
        Ok(RotationBound {
            curve,
            times,
            speed,
            log,
            accel,
            tol: tol_deg.to_radians(),
        })
    }

    /// The largest curve speed bound over `[ta, tb]` (0 outside the keys, where it holds).
    fn speed_over(&self, ta: f64, tb: f64) -> f64 {
        let n = self.times.len();
        if n < 2 {
            return 0.0;
        }
        let first = self.times.partition_point(|&x| x <= ta).saturating_sub(1);
        let mut m = 0.0f64;
        for i in first..n - 1 {
            let (Some(&a), Some(&b)) = (self.times.get(i), self.times.get(i + 1)) else {
                break;
            };
            if a >= tb {
                break;
            }
            if b <= ta {
                continue;
            }
            m = m.max(self.speed.get(i).copied().unwrap_or(f64::INFINITY));
        }
        m
    }

    /// The pieces of `[ta, tb]` for [`second_order::prove`]: the acceleration bound at
    /// `ta` (returned), and into `breaks` each key time inside `(ta, tb)` with the bound of
    /// the segment that starts there (0 past the last key, where the curve holds). `None`
    /// where some segment of the span has no bound.
    /// Also the segment of the first piece (`None` before the first key or after the
    /// last): the `k`-th piece's is `k` after it.
    fn pieces(&self, ta: f64, tb: f64, breaks: &mut Vec<(f64, f64)>) -> Option<(f64, usize)> {
        let n = self.times.len();
        let seg = |k: usize| -> f64 {
            if k + 1 < n {
                self.accel.get(k).copied().unwrap_or(f64::INFINITY)
            } else {
                0.0
            }
        };
        let idx = self.times.partition_point(|&x| x <= ta);
        let first = if idx == 0 { 0.0 } else { seg(idx - 1) };
        if !first.is_finite() {
            return None;
        }
        breaks.clear();
        for k in idx..n {
            let Some(&t) = self.times.get(k) else { break };
            if t >= tb {
                break;
            }
            let a = seg(k);
            if !a.is_finite() {
                return None;
            }
            breaks.push((t, a));
        }
        Some((first, idx))
    }

    /// The curve at `t` in key segment `k - 1` (`k` keys at or before `t`), by the log
    /// spline's segment itself where there is one, else [`RotationBound::at`].
    fn at_after(&self, keys_before: usize, t: f64) -> Quat {
        match (&self.log, keys_before.checked_sub(1)) {
            (Some(r), Some(i)) if keys_before < self.times.len() => {
                quat::normalized(&r.sample_on_segment(i, t)).unwrap_or(quat::IDENTITY)
            }
            _ => self.at(t),
        }
    }

    /// The curve at `t`, normalized.
    pub(super) fn at(&self, t: f64) -> Quat {
        let mut out = [0.0; 4];
        self.curve.sample_clamped(t, &mut out);
        quat::normalized(&out).unwrap_or(quat::IDENTITY)
    }

    /// Whether the slerp from `(ta, va)` to `(tb, vb)` (unit quaternions), a span over
    /// `samples` dense samples, stays within the bound at every time of `[ta, tb]`: the
    /// proof of the module doc.
    pub(super) fn within(&self, ta: f64, va: &Quat, tb: f64, vb: &Quat, samples: usize) -> bool {
        self.within_known((None, None), ta, va, tb, vb, samples)
    }

    /// [`RotationBound::within`] with the curve's values at `ta` and `tb` where the caller
    /// has them ([`RotationBound::at`] of those times).
    pub(super) fn within_known(
        &self,
        ends: (Option<&Quat>, Option<&Quat>),
        ta: f64,
        va: &Quat,
        tb: f64,
        vb: &Quat,
        samples: usize,
    ) -> bool {
        if tb.partial_cmp(&ta) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let vb = aligned(va, vb);
        let mut breaks = Vec::new();
        if let Some((first, keys_before)) = self.pieces(ta, tb, &mut breaks) {
            // The middle first: where a chord's error peaks, most likely.
            let mid = 0.5 * (ta + tb);
            let played = quat::normalized(&quat::slerp(va, &vb, 0.5)).unwrap_or(*va);
            if rotation_angle(&self.at(mid), &played) >= self.tol {
                return false;
            }
            let at = |t: f64, piece: usize| self.at_after(keys_before + piece, t);
            return second_order::prove(
                &at, ends, ta, va, tb, &vb, self.tol, first, &breaks, samples,
            );
        }
        let omega = rotation_angle(va, &vb) / (tb - ta);
        let lip = self.speed_over(ta, tb) + omega;
        if !lip.is_finite() {
            return false;
        }
        let tol = self.tol * (1.0 - 1e-9);
        let error = |t: f64| {
            let played = quat::slerp(va, &vb, (t - ta) / (tb - ta));
            let played = quat::normalized(&played).unwrap_or(*va);
            rotation_angle(&self.at(t), &played)
        };
        // The disproof first: a time of the span where the error reaches the bound is one
        // the walk below cannot pass (each of its steps ends where the error is below the
        // bound), so the walk would fail there, but only after crawling up to it.
        if disproved(ta, tb, samples, |t| error(t) >= tol) {
            return false;
        }
        let steps = BASE_STEPS.saturating_add(STEPS_PER_SAMPLE.saturating_mul(samples));
        let (mut t, mut e) = (ta, error(ta));
        // Whether the next step first tries the tent's longer reach (see below).
        let mut ahead = true;
        let mut spent = 1usize;
        while spent < steps {
            let room = tol - e;
            if room <= 0.0 {
                return false;
            }
            if lip == 0.0 {
                return true;
            }
            let h = room / lip;
            if t + h >= tb {
                return true;
            }
            if ahead {
                // The tent: with the error known at `t` and `u`, no time of `[t, u]` is
                // above `(e(t) + e(u) + lip (u - t)) / 2` (each end's Lipschitz cone).
                // The curve turns with the slerp, so `e` changes far slower than `lip`
                // allows and the tent usually reaches well past the cone of `t` alone.
                let u = (t + TENT_REACH * h).min(tb);
                let eu = error(u);
                spent += 1;
                if eu >= tol {
                    return false;
                }
                if e + eu + lip * (u - t) < 2.0 * tol {
                    if u >= tb {
                        return true;
                    }
                    (t, e) = (u, eu);
                    continue;
                }
                // The error rises here: plain steps for a while.
                ahead = false;
            } else {
                ahead = true;
            }
            t += h;
            e = error(t);
            spent += 1;
        }
        false
    }

    /// The second-order proof alone ([`second_order::prove`]) of the slerp from `(ta, va)`
    /// to `(tb, vb)` (unit, aligned) on a piece inside one key segment (or before the first
    /// key or after the last), whose acceleration bound is `accel`, with the curve's values
    /// at both ends known.
    pub(super) fn within_piece(
        &self,
        ends: (&Quat, &Quat),
        ta: f64,
        va: &Quat,
        tb: f64,
        vb: &Quat,
        accel: f64,
    ) -> bool {
        // The piece lies inside one segment: the one that starts at the last key at or
        // before `ta`, evaluated without a lookup per time.
        let keys_before = self.times.partition_point(|&x| x <= ta);
        let at = |t: f64, _: usize| self.at_after(keys_before, t);
        second_order::prove(
            &at,
            (Some(ends.0), Some(ends.1)),
            ta,
            va,
            tb,
            vb,
            self.tol,
            accel,
            &[],
            0,
        )
    }

    /// The times of the fixed subdivision of grid interval `[ta, tb]` that
    /// [`second_order::sub_times`] makes (`sigma` a typical slerp speed there, `c` the chord
    /// bound), each with its piece's acceleration bound, pushed to `out`; false where some
    /// segment of the interval has no acceleration bound (the componentwise spline,
    /// CUBICSPLINE sources).
    pub(super) fn sub_times(
        &self,
        ta: f64,
        tb: f64,
        sigma: f64,
        c: f64,
        out: &mut Vec<(f64, f64)>,
    ) -> bool {
        let mut breaks = Vec::new();
        match self.pieces(ta, tb, &mut breaks) {
            Some((first, _)) => second_order::sub_times(ta, tb, sigma, c, first, &breaks, out),
            None => false,
        }
    }

    /// [`RotationBound::at`] at each of `times` (ascending), in one bulk pass over the
    /// curve.
    pub(super) fn at_each(&self, times: &[f64]) -> Vec<Quat> {
        let mut raw = vec![0.0; times.len() * 4];
        self.curve.sample_many(times, &mut raw);
        raw.chunks_exact(4)
            .map(|v| quat::normalized(&[v[0], v[1], v[2], v[3]]).unwrap_or(quat::IDENTITY))
            .collect()
    }

    /// A necessary condition for [`RotationBound::within`] (up to rounding): the slerp
    /// within the bound at the dense samples `(times[k], values[k])` strictly between its
    /// ends, the rotation angle compared by its cosine (`|q · p| >= cos(tol / 2)`). The
    /// caller passes the middle sample first, where a chord strays most, so that most
    /// spans that fail cost one comparison.
    pub(super) fn screen(
        &self,
        ta: f64,
        va: &Quat,
        tb: f64,
        vb: &Quat,
        inside: impl Iterator<Item = (f64, Quat)>,
    ) -> bool {
        let vb = aligned(va, vb);
        let arc = Arc::new(va, &vb);
        let cos_half = (self.tol / 2.0).cos();
        for (t, q) in inside {
            let played = quat::normalized(&arc.at((t - ta) / (tb - ta))).unwrap_or(*va);
            if quat::dot(&q, &played).abs() < cos_half {
                return false;
            }
        }
        true
    }
}

/// How far a step of [`RotationBound::within`] first tries to reach past `t`, in multiples
/// of the room `(tol - e(t)) / lip` that the cone of `t` alone covers: the tent of `t` and
/// the far end covers it when the error rises by less than `2 - TENT_REACH` of the room.
const TENT_REACH: f64 = 1.6;

/// The probes of the disproof per dense sample a span covers (at most [`MAX_PROBES`]).
const PROBES_PER_SAMPLE: usize = 4;

/// See [`PROBES_PER_SAMPLE`].
const MAX_PROBES: usize = 64;

/// Whether `over` holds at one of a few times strictly inside `[ta, tb]`: the middle first,
/// then the quarters, the eighths, ... (where a chord's error peaks, most likely first),
/// about [`PROBES_PER_SAMPLE`] per dense sample of the span.
fn disproved(ta: f64, tb: f64, samples: usize, mut over: impl FnMut(f64) -> bool) -> bool {
    let probes = PROBES_PER_SAMPLE
        .saturating_mul(samples.max(1))
        .min(MAX_PROBES);
    let (mut made, mut parts) = (0usize, 2usize);
    while made < probes {
        for j in (1..parts).step_by(2) {
            if over(ta + (tb - ta) * (j as f64 / parts as f64)) {
                return true;
            }
            made += 1;
        }
        parts = parts.saturating_mul(2);
    }
    false
}

/// `b` or `-b`, whichever is nearer `a` (the slerp glTF plays takes the shortest path).
pub(super) fn aligned(a: &Quat, b: &Quat) -> Quat {
    if quat::dot(a, b) < 0.0 {
        b.map(|x| -x)
    } else {
        *b
    }
}

/// A stored sample (four f32, zeros past the end) as a unit quaternion in f64 (the
/// identity where it has no length).
pub(super) fn unit_of(v: &[f32]) -> Quat {
    let mut q = [0.0; 4];
    for (o, &x) in q.iter_mut().zip(v) {
        *o = f64::from(x);
    }
    quat::normalized(&q).unwrap_or(quat::IDENTITY)
}

/// Four numbers as a quaternion (zeros past the end).
pub(super) fn quat_of(v: &[f64]) -> Quat {
    let mut q = [0.0; 4];
    for (o, x) in q.iter_mut().zip(v) {
        *o = *x;
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bezier_with_equal_arcs_moves_at_most_three_times_its_arc() {
        let c: [Quat; 4] = std::array::from_fn(|k| quat::exp(&[0.01 * k as f64, 0.0, 0.0]));
        let v = bezier_speed(&c);
        assert!((3.0 * 0.01..3.0 * 0.01 * 1.001).contains(&v), "{v}");
    }
}
