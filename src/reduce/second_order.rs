//! The second-order proof of a rotation chord: a bound of the curve's acceleration per key
//! segment, so that the check between two kept samples steps by the square root of the
//! room left under the bound instead of by the room itself.
//!
//! # The piece bound
//!
//! Unit quaternions are points of the unit sphere in R⁴. Let `q(t)` be the curve (with one
//! sign for the whole span) and `s(t)` the played slerp, and `f = q - s` in R⁴. On a piece
//! `[u, v]` where `f` is twice differentiable with `|f''| <= S`, let `L` be the straight
//! line from `f(u)` to `f(v)` and `g = f - L` (`g(u) = g(v) = 0`, `g'' = f''`). For a time
//! `t` and the fixed unit vector `n = g(t) / |g(t)|`, `φ(τ) = <g(τ), n>` is a real function
//! with `φ(u) = φ(v) = 0` and `|φ''| <= S`, so `|g(t)| = φ(t) <= (t - u)(v - t) S / 2`
//! (the error of linear interpolation). `|L|` is largest at an end, so
//!
//! `|f(t)| <= max(|f(u)|, |f(v)|) + (v - u)² S / 8` on the whole piece (or, tighter, at the
//! fraction `λ` of the piece, `(1 - λ)|f(u)| + λ|f(v)| + λ (1 - λ)(v - u)² S / 2`: `|L|` is at
//! most the convex combination of its ends, [`piece_bound`]).
//!
//! Two unit vectors at chord distance `|q - s| <= c = 2 sin(tol / 4)` have
//! `q · s = 1 - |q - s|² / 2 >= cos(tol / 2) > 0`, so the rotation angle between them,
//! `2 acos |q · s|`, is at most `tol`. The check covers `[ta, tb]` with such pieces, split
//! at the key times (where the curve is only C¹), each piece as long as its bound allows:
//! from `u`, a piece of length `sqrt(8 (c - |f(u)|) / S)`, shortened where the far end's
//! `|f|` leaves less room. `S = A + σ²`: `σ` is the slerp's constant speed on its great
//! circle (sphere radians per second, half the rotation angle's rate), whose acceleration
//! is `σ²`; `A` bounds `|q''|` on the key segment (zero before the first key and after
//! the last, where the curve holds).
//!
//! # The acceleration of a spherical Bézier (`--rotation log`)
//!
//! Derivatives below are by the segment's parameter `σ ∈ [0, 1]`; per second they are
//! divided by `Δ²`. The norm of a product of quaternions is the product of the norms.
//!
//! *The exponential.* `E(v) = (sin r v̂, cos r)` for `v ∈ R³`, `r = |v|`. With
//! `w = α v̂ + β û` (`û ⊥ v̂` unit), `DE(v)[w] = (α cos r v̂ + β (sin r / r) û, -α sin r)`, so
//! `|w| sin r / r <= |DE(v)[w]| <= |w|`. Along the line `v + τ w` (`r' = α`,
//! `r'' = β² / r`), with `S(r) = sin r / r`:
//! `D²E(v)[w, w] = (-α² sin r v̂, -α² cos r) + (S'(r) β² v̂ + 2 S'(r) α β û, -β² S(r))`,
//! and `|S'(r)| = (sin r - r cos r) / r² <= r / 3` on `[0, π]` (the numerator's derivative
//! is `r sin r <= r²`), so `|D²E(v)[w, w]| <= α² + β² + (r / 3)(β² + 2|αβ|)
//! <= (1 + 2r/3) |w|²`.
//!
//! *A slerp of moving ends.* Let `x(σ)`, `y(σ)` be unit curves with `|x'|, |y'| <= V1`,
//! `|x''|, |y''| <= V2` and sphere angle between them at most `Φ < π/2`. Then
//! `slerp(x, y, σ) = x E(σ v)` with `v = log(x* y)`, `|v| <= Φ`. `r = x* y` has
//! `|r'| <= 2 V1 =: R1`, `|r''| <= 2 V2 + 2 V1² =: R2`; `v' = DE(v)⁻¹[r']` and
//! `DE(v)[v''] = r'' - D²E(v)[v', v']`, so with `k = Φ / sin Φ` and `m = 1 + 2Φ/3`:
//! `|v'| <= k R1 =: P1`, `|v''| <= k (R2 + m P1²) =: P2`. With `z = σ v`, `|z'| <= Φ + P1
//! =: W` and `|z''| <= 2 P1 + P2`, and `g = x E(z)`:
//! `g' = x' E + x DE[z']`, `g'' = x'' E + 2 x' DE[z'] + x (D²E[z', z'] + DE[z''])`, so
//! `|g'| <= V1 + W` and `|g''| <= V2 + 2 V1 W + m W² + 2 P1 + P2` ([`moving_slerp`]).
//!
//! *The segment.* Its control points `c0..c3` are joined by arcs of at most `Θ`; the first
//! De Casteljau level runs along them at constant speeds (`|a'| <= Θ`, `|a''| <= Θ²`: a
//! great circle at speed `θ` accelerates at `θ²`). Each later level's two points are within
//! `Θ` of each other (through the shared point of the level before: `(1 - σ) Θ + σ Θ`), so
//! the lemma applies twice with `Φ = Θ`, and the curve's acceleration is at most the second
//! application's `|g''|` ([`bezier_accel`]). Where `Θ >= π/4` none is claimed.
//!
//! `--linear keep` slerps between keys: `A = (θ_i / Δ_i)²` exactly.

use crate::spline::quat::{self, Arc, Quat};

/// The largest arc `Θ` (sphere radians) for which [`bezier_accel`] claims a bound.
const MAX_ARC: f64 = std::f64::consts::FRAC_PI_4;

/// The lemma of the module doc: for a slerp between unit curves with speeds at most `v1`,
/// accelerations at most `v2` and sphere angle at most `phi < π/2`, the bounds of its
/// speed and acceleration.
fn moving_slerp(v1: f64, v2: f64, phi: f64) -> (f64, f64) {
    let k = if phi > 0.0 { phi / phi.sin() } else { 1.0 };
    let m = 1.0 + 2.0 * phi / 3.0;
    let (r1, r2) = (2.0 * v1, 2.0 * v2 + 2.0 * v1 * v1);
    let p1 = k * r1;
    let p2 = k * (r2 + m * p1 * p1);
    let w = phi + p1;
    (v1 + w, v2 + 2.0 * v1 * w + m * w * w + 2.0 * p1 + p2)
}

/// A bound of the acceleration in R⁴ (per unit of the parameter, squared) of a De Casteljau
/// spherical Bézier whose control arcs are at most `theta` sphere radians; infinity from
/// `π/4` on.
pub(super) fn bezier_accel(theta: f64) -> f64 {
    if !(0.0..MAX_ARC).contains(&theta) {
        return f64::INFINITY;
    }
    let (d1, d2) = moving_slerp(theta, theta * theta, theta);
    moving_slerp(d1, d2, theta).1
}

/// The part of the room under the bound that a piece's bend may take: the rest is for the
/// error's change between its ends.
const FILL: f64 = 0.7;

/// The bound of `|f|` on a piece whose ends have `|f| = fu, fv` and whose `|f''| <= S`, with
/// `bend = (v - u)² S / 2`: at the fraction `λ` of the piece, `|f| <= (1 - λ) fu + λ fv +
/// λ (1 - λ) bend` (the line between the ends, a convex combination, plus the module
/// doc's `(t - u)(v - t) S / 2`), whose largest value is this.
pub(super) fn piece_bound(fu: f64, fv: f64, bend: f64) -> f64 {
    if bend <= 0.0 {
        return fu.max(fv);
    }
    let lambda = (fv - fu + bend) / (2.0 * bend);
    if lambda <= 0.0 {
        fu
    } else if lambda >= 1.0 {
        fv
    } else {
        fu + (fv - fu + bend).powi(2) / (4.0 * bend)
    }
}

/// The pieces a proof may spend per dense sample it spans (plus a base) before it gives
/// up.
const STEPS_PER_SAMPLE: usize = 64;

/// See [`STEPS_PER_SAMPLE`].
const BASE_STEPS: usize = 64;

/// The second-order proof of the module doc for the slerp from `(ta, va)` to `(tb, vb)`
/// (unit, `vb` aligned with `va`): whether every time of `[ta, tb]` is within `tol` radians
/// of rotation angle of `curve`. `breaks` are the key times inside `(ta, tb)`, ascending,
/// each with the acceleration bound of the segment that starts there; `first` the bound
/// of the piece before the first break. Spends at most a budget of evaluations scaled by
/// `samples`, the dense samples the span covers.
/// `curve(t, k)` is the curve at `t` in the `k`-th piece (0 before the first break, `k`
/// after the `k`-th), so that it need not look up the segment; `ends` are its values at
/// `ta` and `tb` where the caller has them (else they are evaluated).
#[allow(clippy::too_many_arguments)]
pub(super) fn prove(
    curve: &dyn Fn(f64, usize) -> Quat,
    ends: (Option<&Quat>, Option<&Quat>),
    ta: f64,
    va: &Quat,
    tb: f64,
    vb: &Quat,
    tol: f64,
    first: f64,
    breaks: &[(f64, f64)],
    samples: usize,
) -> bool {
    let span = tb - ta;
    if span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || !first.is_finite() {
        return false;
    }
    let sigma = arc(va, vb) / span;
    let c = 2.0 * (tol / 4.0).sin() * (1.0 - 1e-9);
    let at = |t: f64, piece: usize| -> Quat {
        match ends {
            (Some(q), _) if t == ta => *q,
            (_, Some(q)) if t == tb => *q,
            _ => curve(t, piece),
        }
    };
    let sign = if quat::dot(&at(ta, 0), va) < 0.0 {
        -1.0
    } else {
        1.0
    };
    let played_arc = Arc::new(va, vb);
    // `|f(t)|`: the chord distance between the curve (one sign) and the played slerp.
    let chord = |t: f64, piece: usize| -> f64 {
        let q = at(t, piece);
        let played = played_arc.at(((t - ta) / span).clamp(0.0, 1.0));
        let played = quat::normalized(&played).unwrap_or(*va);
        let mut d = 0.0;
        for k in 0..4 {
            d += (sign * q[k] - played[k]).powi(2);
        }
        d.sqrt()
    };
    let mut budget = BASE_STEPS.saturating_add(STEPS_PER_SAMPLE.saturating_mul(samples));
    let (mut u, mut fu) = (ta, chord(ta, 0));
    if fu > c {
        return false;
    }
    for (_, end, accel, piece) in parts(ta, tb, first, breaks) {
        let s = accel + sigma * sigma;
        if !s.is_finite() {
            return false;
        }
        // Walk `[u, end]`, one segment of the curve.
        while u < end {
            // A piece whose bend takes most of the room, so that a far end a little above
            // `|f(u)|` still fits.
            let mut room = FILL * (c - fu);
            loop {
                if budget == 0 || room <= 0.0 {
                    return false;
                }
                let h = if s > 0.0 {
                    (8.0 * room / s).sqrt()
                } else {
                    f64::INFINITY
                };
                let v = if u + h >= end { end } else { u + h };
                let fv = chord(v, piece);
                budget -= 1;
                if fv > c {
                    return false;
                }
                if piece_bound(fu, fv, (v - u) * (v - u) * s / 2.0) <= c {
                    (u, fu) = (v, fv);
                    break;
                }
                // The far end leaves less room: a shorter piece.
                room = FILL * (c - fu.max(fv));
            }
        }
    }
    true
}

/// The parts of `[ta, tb]` between the key times `breaks` inside it (ascending, each with
/// the acceleration bound of the segment that starts there; `first` the bound before the
/// first): per part its start, its end, its bound and its index (0 before the first break,
/// `k` after the `k`-th), the pieces [`prove`] and [`sub_times`] walk.
fn parts(
    ta: f64,
    tb: f64,
    first: f64,
    breaks: &[(f64, f64)],
) -> impl Iterator<Item = (f64, f64, f64, usize)> + '_ {
    let inside = breaks.iter().take_while(move |&&(t, _)| t < tb);
    let starts = std::iter::once((ta, first)).chain(inside.clone().copied());
    let ends = inside.map(|&(t, _)| t).chain(std::iter::once(tb));
    starts
        .zip(ends)
        .enumerate()
        .map(|(k, ((start, accel), end))| (start, end, accel, k))
}

/// The share of the chord bound `c` that a piece's bend may add in [`sub_times`]: pieces as
/// long as `sqrt(8 SUB_BEND c / S)` (at most [`SUB_PIECES`] per segment of the interval).
const SUB_BEND: f64 = 0.08;

/// See [`SUB_BEND`].
const SUB_PIECES: usize = 12;

/// The times of a fixed subdivision of `[ta, tb]` (one grid interval): split at `breaks`
/// (as for [`prove`]) and each part into pieces short enough that, under the acceleration
/// bound `S = A + σ²` (`A` the segment's, `σ` a typical speed of the slerps to be measured
/// against it), a piece's bend adds at most a small share of the chord bound `c`. Pushes to
/// `out`, for each point after `ta` up to `tb`, its time and the bound `A` of the piece that
/// ends there; false where a segment has no acceleration bound. With the curve's values at
/// these times, [`pieces_bound`] then bounds a chord's distance from the curve on the whole
/// interval.
pub(super) fn sub_times(
    ta: f64,
    tb: f64,
    sigma: f64,
    c: f64,
    first: f64,
    breaks: &[(f64, f64)],
    out: &mut Vec<(f64, f64)>,
) -> bool {
    if tb.partial_cmp(&ta) != Some(std::cmp::Ordering::Greater) || !first.is_finite() {
        return false;
    }
    for (u, end, accel, _) in parts(ta, tb, first, breaks) {
        let s = accel + sigma * sigma;
        if !s.is_finite() {
            return false;
        }
        let len = end - u;
        let pieces = if s > 0.0 && len > 0.0 {
            let h = (8.0 * SUB_BEND * c / s).sqrt();
            ((len / h).ceil() as usize).clamp(1, SUB_PIECES)
        } else {
            1
        };
        for p in 1..=pieces {
            let v = if p == pieces {
                end
            } else {
                u + len * (p as f64 / pieces as f64)
            };
            out.push((v, accel));
        }
    }
    true
}

/// The bound of `|f|` on an interval covered by pieces, `f` the difference of the curve and
/// a great-circle arc at constant speed `σ` (`sigma_sq = σ²`): `points` are, from the
/// interval's start, each piece end's time, `|f|` there and the curve's acceleration bound
/// `A` on the piece that ends there (the start's is not used); each piece's bound is
/// [`piece_bound`] with `S = A + σ²`, the module doc's.
pub(super) fn pieces_bound(points: impl Iterator<Item = (f64, f64, f64)>, sigma_sq: f64) -> f64 {
    let mut worst = 0.0f64;
    let mut prev: Option<(f64, f64)> = None;
    for (t, f, a) in points {
        worst = worst.max(match prev {
            Some((u, fu)) => piece_bound(fu, f, (t - u) * (t - u) * (a + sigma_sq) / 2.0),
            None => f,
        });
        prev = Some((t, f));
    }
    worst
}

/// The angle of the arc from unit `a` to unit `b` on the unit sphere, without a sign flip
/// (the long way when `a · b < 0`), in radians.
pub(super) fn arc(a: &Quat, b: &Quat) -> f64 {
    let (mut d, mut s) = (0.0, 0.0);
    for c in 0..4 {
        d += (a[c] - b[c]) * (a[c] - b[c]);
        s += (a[c] + b[c]) * (a[c] + b[c]);
    }
    2.0 * d.sqrt().atan2(s.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{Ends, Overshoot};
    use crate::spline::{Curve, RotationSpline};

    /// The largest second difference (R⁴, per unit of the parameter squared) of `f` on
    /// `[0, 1]` at `n` points, step `h`.
    fn second_difference(f: &dyn Fn(f64) -> Quat, n: usize, h: f64) -> f64 {
        (1..n)
            .map(|k| {
                let s = k as f64 / n as f64;
                let (a, b, c) = (f(s - h), f(s), f(s + h));
                (0..4)
                    .map(|i| ((a[i] - 2.0 * b[i] + c[i]) / (h * h)).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_exponential_bends_no_more_than_its_bound() {
        // |D²E(v)[w, w]| <= (1 + 2|v|/3) |w|², by central differences along lines.
        for (v, w) in [
            ([0.3, -0.2, 0.5], [1.0, 0.4, -0.3]),
            ([1.2, 0.1, 0.0], [0.0, 1.0, 0.0]),
            ([0.0, 0.0, 0.01], [0.5, 0.5, 0.5]),
            ([0.7, 0.7, 0.1], [-0.7, 0.7, 0.0]),
        ] {
            let h = 1e-4;
            let at = |t: f64| quat::exp(&[v[0] + t * w[0], v[1] + t * w[1], v[2] + t * w[2]]);
            let (a, b, c) = (at(-h), at(0.0), at(h));
            let d2 = (0..4)
                .map(|i| ((a[i] - 2.0 * b[i] + c[i]) / (h * h)).powi(2))
                .sum::<f64>()
                .sqrt();
            let r = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            assert!(d2 <= (1.0 + 2.0 * r / 3.0) * ww * (1.0 + 1e-6), "{d2}");
        }
    }

    #[test]
    fn a_spline_segment_accelerates_within_its_bound() {
        // Wobbling keys, uneven times: each segment's measured acceleration stays under
        // `bezier_accel` of its control arcs.
        let times: Vec<f64> = (0..12)
            .map(|k| k as f64 * 0.1 + 0.03 * (k % 3) as f64)
            .collect();
        let values: Vec<f64> = times
            .iter()
            .enumerate()
            .flat_map(|(k, &t)| {
                let a = 0.9 * (3.0 * t).sin() + 0.2 * (k % 2) as f64;
                quat::exp(&[0.5 * a, 0.3 * (5.0 * t).cos(), 0.2 * a * a])
            })
            .collect();
        let spline = RotationSpline::new(&times, &values, Ends::Reflect, Overshoot::Allow).unwrap();
        for i in 0..times.len() - 1 {
            let c = spline.control_points(i).unwrap();
            let theta = arc(&c[0], &c[1])
                .max(arc(&c[1], &c[2]))
                .max(arc(&c[2], &c[3]));
            let bound = bezier_accel(theta);
            let (t0, dt) = (times[i], times[i + 1] - times[i]);
            let f = |s: f64| {
                let mut q = [0.0; 4];
                spline.sample_clamped(t0 + s * dt, &mut q);
                q
            };
            let got = second_difference(&f, 200, 1e-4);
            assert!(
                bound.is_finite() && got <= bound,
                "segment {i}: {got} > {bound}"
            );
        }
    }

    #[test]
    fn the_proof_accepts_what_holds_and_rejects_a_peak_between_its_checks() {
        // A uniform spin: the slerp between two of its points is the curve itself.
        let spin = |t: f64| quat::exp(&[0.0, 0.0, 1.5 * t]);
        let (va, vb) = (spin(0.0), spin(0.4));
        let tol = 0.1f64.to_radians();
        let accel = 0.2f64.to_radians() / 1e-4 * 4.0;
        // A bump of `half_deg` half-angle degrees (0: none) at t = 0.3, 0.01 s wide, on the spin;
        // the proof under `accel`.
        let holds = |half_deg: f64, accel: f64| {
            let bump = move |t: f64| {
                let b = half_deg.to_radians() * (-((t - 0.3) / 0.01).powi(2)).exp();
                quat::mul(&quat::exp(&[b, 0.0, 0.0]), &spin(t))
            };
            prove(
                &|t, _| bump(t),
                (None, None),
                0.0,
                &va,
                0.4,
                &vb,
                tol,
                accel,
                &[],
                12,
            )
        };
        assert!(holds(0.0, 0.0));
        // A bump of 0.2° (rotation angle): the bound (a bump that narrow accelerates at
        // ~ 0.2° / 0.01² s) is given, and the proof finds it; a bump of 0.08° is within
        // the bound, proven with the same acceleration bound.
        assert!(!holds(0.1, accel));
        assert!(holds(0.04, accel));
    }
}
