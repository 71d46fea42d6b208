//! Key tangents from segment slopes: the non-uniform Catmull-Rom interior formula
//! (Barry-Goldman), the end conditions and the overshoot clamp of SPLINES.md.
//!
//! The same rules serve vector tracks (slopes `S_i` per component, one-component groups)
//! and log rotations (angular rates `ρ_i`, three-component groups): the clamp compares a
//! group's two neighbouring slopes by their dot product and caps the tangent's length. For
//! a one-component group that is exactly the scalar rule (`Sl * Sr <= 0` gives 0, else
//! `sign(Sr) * min(|m|, 3 min(|Sl|, |Sr|))`).

use crate::kernels as lanes;
use crate::options::{Ends, Overshoot};

/// The tangent `m_i` (value units per second) of every key.
///
/// - `times`: the `n` key times, strictly increasing.
/// - `slopes`: `(n - 1) * width` numbers, segment-major: `S_i` (or `ρ_i`) per component.
/// - `group`: components clamped together (1 for vectors, 3 for rotation rates); a group
///   that does not divide `width` is treated as 1.
/// - `ends`: [`Ends::Loop`] means the caller has found the track cyclic; the ends then take
///   the interior formula across the seam and `m_0 = m_{n-1}`.
///
/// Returns `n * width` numbers, key-major. `n = 1` gives zeros (a constant) and `n = 2` gives
/// `S_0` at both keys (a straight line), whatever the options. Slices that are too short
/// give zero tangents where data is missing instead of panicking.
pub fn key_tangents(
    times: &[f64],
    slopes: &[f64],
    width: usize,
    group: usize,
    ends: Ends,
    overshoot: Overshoot,
) -> Vec<f64> {
    let n = times.len();
    let w = width;
    let mut m = vec![0.0; n * w];
    if n < 2 || w == 0 || slopes.len() < (n - 1) * w {
        return m;
    }
    let g = if group == 0 || !w.is_multiple_of(group) {
        1
    } else {
        group
    };
    let clamp = overshoot == Overshoot::Clamp;
    let dt = |i: usize| times[i + 1] - times[i];
    let slope = |i: usize| &slopes[i * w..(i + 1) * w];

    if n == 2 {
        m[..w].copy_from_slice(slope(0));
        m[w..].copy_from_slice(slope(0));
        return m;
    }

    if w == 3 && g == 3 {
        // Rotation rates: a fixed-size, branch-free body, across the lanes of a block of
        // keys in the widest vectors the CPU has.
        interior3_wide(times, slopes, m.get_mut(3..).unwrap_or_default(), clamp);
    } else {
        for i in 1..n - 1 {
            let out = &mut m[i * w..(i + 1) * w];
            interior(dt(i - 1), slope(i - 1), dt(i), slope(i), g, clamp, out);
        }
    }

    let last = n - 1;
    match ends {
        Ends::Reflect => {
            m[..w].copy_from_slice(slope(0));
            m[last * w..].copy_from_slice(slope(n - 2));
        }
        Ends::Zero => {}
        Ends::Natural => {
            natural_end(slope(0), 1, &mut m, w, 0, g, clamp);
            natural_end(slope(n - 2), n - 2, &mut m, w, last, g, clamp);
        }
        Ends::Loop => {
            // Key 0's predecessor is key n-2 one last-segment before t_0; key n-1's successor
            // is key 1 one first-segment after t_{n-1}: the same pair of slopes at both ends.
            let (head, tail) = m.split_at_mut(last * w);
            interior(
                dt(n - 2),
                slope(n - 2),
                dt(0),
                slope(0),
                g,
                clamp,
                &mut head[..w],
            );
            tail.copy_from_slice(&head[..w]);
        }
    }
    m
}

/// The interior Catmull-Rom tangent of one component from its left slope `l` over `dl` and
/// right slope `r` over `dr` (`sum = dl + dr`), clamped when `clamp`: the one scalar rule,
/// shared by the tangent pass and the one-pass vector bake.
#[inline(always)]
pub(crate) fn scalar_tangent(dl: f64, dr: f64, sum: f64, l: f64, r: f64, clamp: bool) -> f64 {
    let m = (dr * l + dl * r) / sum;
    if !clamp {
        return m;
    }
    // Zero at an extremum (`l r <= 0`), else `sign(r) min(|m|, 3 min(|l|, |r|))` with
    // `|x| = sqrt(x²)` (the one-element norm of the grouped rule). Both sides are computed
    // and one is selected, so the rule is branch-free and vectorizes across components;
    // `min(sqrt(l²), sqrt(r²))` takes one root, as the correctly rounded square root is
    // monotone (the root of the smaller square is the smaller root; a NaN is dropped by
    // `min` the same way in both forms): the same bits as the two roots.
    let cap = 3.0 * (l * l).min(r * r).sqrt();
    let capped = r.signum() * m.abs().min(cap);
    if l * r <= 0.0 {
        0.0
    } else {
        capped
    }
}

/// The interior tangent from the left slope `sl` over `dl` and the right slope `sr` over
/// `dr`, clamped per group when `clamp`.
fn interior(dl: f64, sl: &[f64], dr: f64, sr: &[f64], g: usize, clamp: bool, out: &mut [f64]) {
    let sum = dl + dr;
    if g == 1 {
        // The scalar rule in one pass: the same operations as the grouped code below
        // (a one-element dot product is `l r`, a one-element norm `sqrt(l l)`), so the
        // same bits, without the second pass and the group iterators.
        for ((o, &l), &r) in out.iter_mut().zip(sl).zip(sr) {
            *o = scalar_tangent(dl, dr, sum, l, r, clamp);
        }
        return;
    }
    for ((o, &l), &r) in out.iter_mut().zip(sl).zip(sr) {
        *o = (dr * l + dl * r) / sum;
    }
    if !clamp {
        return;
    }
    for ((o, l), r) in out
        .chunks_exact_mut(g)
        .zip(sl.chunks_exact(g))
        .zip(sr.chunks_exact(g))
    {
        let dot: f64 = l.iter().zip(r).map(|(a, b)| a * b).sum();
        if dot <= 0.0 {
            o.fill(0.0);
            continue;
        }
        let cap = 3.0 * norm(l).min(norm(r));
        if g == 1 {
            o[0] = r[0].signum() * o[0].abs().min(cap);
        } else {
            cap_length(o, cap);
        }
    }
}

/// The interior tangents of keys `1 ..= n - 2` of a track of three-component groups
/// (rotation rates) into `out` (from key 1 on), [`lanes::BLOCK`] keys at a time: each lane
/// does the operations of [`interior`] on one group, in the same order (a sum over three
/// elements is `(a + b) + c` either way; the dot product's zero sign does not matter to
/// `<= 0`), with both outcomes of each test computed and one selected: the same bits.
#[inline(always)]
#[allow(clippy::needless_range_loop)]
fn interior3_blocks(times: &[f64], slopes: &[f64], out: &mut [f64], clamp: bool) {
    const B: usize = lanes::BLOCK;
    let keys = times.len().saturating_sub(2);
    for (b, oc) in (0..keys).step_by(B).zip(out.chunks_mut(3 * B)) {
        let count = B.min(keys - b);
        // Key `b + 1 + l` in lane `l`: its left segment `b + l`, its right `b + l + 1`.
        let (mut dl, mut dr) = ([1.0; B], [1.0; B]);
        for (l, t) in times
            .get(b..b + count + 2)
            .unwrap_or_default()
            .windows(3)
            .enumerate()
        {
            dl[l] = t[1] - t[0];
            dr[l] = t[2] - t[1];
        }
        let (mut sl, mut sr) = ([[0.0; B]; 3], [[0.0; B]; 3]);
        let rows = slopes.get(3 * b..3 * (b + count + 1)).unwrap_or_default();
        for (l, (a, z)) in rows
            .chunks_exact(3)
            .zip(rows.chunks_exact(3).skip(1))
            .enumerate()
        {
            for c in 0..3 {
                sl[c][l] = a[c];
                sr[c][l] = z[c];
            }
        }
        let mut m = [[0.0; B]; 3];
        for l in 0..B {
            let sum = dl[l] + dr[l];
            for c in 0..3 {
                m[c][l] = (dr[l] * sl[c][l] + dl[l] * sr[c][l]) / sum;
            }
        }
        if clamp {
            for l in 0..B {
                let (lv, rv) = (
                    [sl[0][l], sl[1][l], sl[2][l]],
                    [sr[0][l], sr[1][l], sr[2][l]],
                );
                let dot = lv[0] * rv[0] + lv[1] * rv[1] + lv[2] * rv[2];
                let norm3 = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let cap = 3.0 * norm3(&lv).min(norm3(&rv));
                let mv = [m[0][l], m[1][l], m[2][l]];
                let len = norm3(&mv);
                let k = cap / len;
                let scale = len > cap && len > 0.0;
                for c in 0..3 {
                    let capped = if scale { mv[c] * k } else { mv[c] };
                    m[c][l] = if dot <= 0.0 { 0.0 } else { capped };
                }
            }
        }
        for (l, o) in oc.chunks_exact_mut(3).enumerate().take(count) {
            for c in 0..3 {
                o[c] = m[c][l];
            }
        }
    }
}

lanes::wide_vectors! {
    /// [`interior3_blocks`] in the widest vectors the CPU has.
    fn interior3_wide(times: &[f64], slopes: &[f64], out: &mut [f64], clamp: bool) {
        interior3_blocks(times, slopes, out, clamp)
    }
}

/// The `natural` end tangent at key `key` from its segment slope `s` and the neighbouring
/// key `nb`'s tangent: `(3 S - m_nb) / 2`, then (when `clamp`) zero if it points against
/// `S`, capped at `3 |S|`.
fn natural_end(s: &[f64], nb: usize, m: &mut [f64], w: usize, key: usize, g: usize, clamp: bool) {
    let mut end = vec![0.0; w];
    for ((e, &sv), &mn) in end.iter_mut().zip(s).zip(&m[nb * w..(nb + 1) * w]) {
        *e = (3.0 * sv - mn) / 2.0;
    }
    if clamp {
        for (e, sg) in end.chunks_exact_mut(g).zip(s.chunks_exact(g)) {
            let dot: f64 = e.iter().zip(sg).map(|(a, b)| a * b).sum();
            if dot <= 0.0 {
                e.fill(0.0);
            } else {
                cap_length(e, 3.0 * norm(sg));
            }
        }
    }
    m[key * w..(key + 1) * w].copy_from_slice(&end);
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn cap_length(v: &mut [f64], cap: f64) {
    let len = norm(v);
    if len > cap && len > 0.0 {
        let k = cap / len;
        v.iter_mut().for_each(|x| *x *= k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slopes(times: &[f64], p: &[f64]) -> Vec<f64> {
        (0..times.len() - 1)
            .map(|i| (p[i + 1] - p[i]) / (times[i + 1] - times[i]))
            .collect()
    }

    #[test]
    fn uniform_interior_is_half_the_central_difference() {
        let t = [0.0, 0.5, 1.0, 1.5];
        let p = [0.0, 1.0, 3.0, 2.0];
        let m = key_tangents(&t, &slopes(&t, &p), 1, 1, Ends::Reflect, Overshoot::Allow);
        // Δ m_1 = (p_2 - p_0) / 2
        assert!((0.5 * m[1] - 1.5).abs() < 1e-12);
        assert!((m[0] - 2.0).abs() < 1e-12);
        assert!((m[3] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn clamp_zeroes_extrema_and_caps() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let p = [0.0, 1.0, 1.0, 0.0];
        let m = key_tangents(&t, &slopes(&t, &p), 1, 1, Ends::Reflect, Overshoot::Clamp);
        assert_eq!(&m[1..3], &[0.0, 0.0]);
        // Nearly flat then steep: the interior tangent is capped at 3 * the small slope.
        let t = [0.0, 1.0, 1.01];
        let p = [0.0, 0.01, 1.0];
        let m = key_tangents(&t, &slopes(&t, &p), 1, 1, Ends::Reflect, Overshoot::Clamp);
        assert!((m[1] - 0.03).abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn loop_ends_are_equal_and_natural_ends_have_no_curvature() {
        let t = [0.0, 0.3, 0.5, 1.0, 1.2];
        let p = [0.0, 1.0, 0.5, -1.0, 0.0];
        let s = slopes(&t, &p);
        let m = key_tangents(&t, &s, 1, 1, Ends::Loop, Overshoot::Allow);
        assert_eq!(m[0], m[4]);
        let m = key_tangents(&t, &s, 1, 1, Ends::Natural, Overshoot::Allow);
        // Second derivative at s = 0 of a Hermite segment: 6(p1 - p0)/Δ² - (4 m0 + 2 m1)/Δ.
        let d = t[1] - t[0];
        let c2 = 6.0 * (p[1] - p[0]) / (d * d) - (4.0 * m[0] + 2.0 * m[1]) / d;
        assert!(c2.abs() < 1e-9, "{c2}");
    }

    #[test]
    fn interior3_blocks_equal_the_grouped_rule() {
        // Rates of all sizes and signs, including zeros, reversals and lengths past the cap,
        // over more keys than a block, in every copy the CPU runs.
        let mut x = 0.37_f64;
        let mut next = || {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-9, 1.0 - 1e-9);
            x
        };
        for n in [3, 4, 17, 18, 19, 2000] {
            let mut times = vec![0.0];
            for _ in 1..n {
                let t = times[times.len() - 1] + 0.01 + next();
                times.push(t);
            }
            let mut slopes: Vec<f64> = Vec::new();
            for seg in 0..n - 1 {
                let mut r = [0.0; 3].map(|_| (next() - 0.5) * 4.0);
                let l: [f64; 3] = match slopes.get(3 * seg.max(1) - 3..3 * seg.max(1)) {
                    Some(l) if seg > 0 => [l[0], l[1], l[2]],
                    _ => r,
                };
                match seg % 5 {
                    0 => r = l.map(|v| v * (0.01 + next())),
                    1 => r = [0.0; 3],
                    2 => r[1] = 0.0,
                    3 => r = l.map(|v| v * 100.0 * next()),
                    _ => {}
                }
                slopes.extend(r);
            }
            for clamp in [false, true] {
                let mut want = vec![0.0; 3 * (n - 2)];
                for (k, o) in want.chunks_exact_mut(3).enumerate() {
                    let (dl, dr) = (times[k + 1] - times[k], times[k + 2] - times[k + 1]);
                    let (l, r) = (&slopes[3 * k..3 * k + 3], &slopes[3 * k + 3..3 * k + 6]);
                    interior(dl, l, dr, r, 3, clamp, o);
                }
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                for isa in lanes::ISAS {
                    let mut got = vec![0.0; 3 * (n - 2)];
                    lanes::forcing(isa, || interior3_wide(&times, &slopes, &mut got, clamp));
                    assert_eq!(bits(&got), bits(&want), "{isa:?} n {n} clamp {clamp}");
                }
                let mut got = vec![0.0; 3 * (n - 2)];
                interior3_blocks(&times, &slopes, &mut got, clamp);
                assert_eq!(bits(&got), bits(&want), "portable n {n} clamp {clamp}");
            }
        }
    }

    #[test]
    fn short_tracks() {
        assert_eq!(
            key_tangents(&[1.0], &[], 2, 1, Ends::Zero, Overshoot::Clamp),
            vec![0.0, 0.0]
        );
        assert_eq!(
            key_tangents(&[0.0, 2.0], &[2.0], 1, 1, Ends::Zero, Overshoot::Clamp),
            vec![2.0, 2.0]
        );
        // Too few slopes: zeros, no panic.
        assert_eq!(
            key_tangents(
                &[0.0, 1.0, 2.0],
                &[1.0],
                1,
                1,
                Ends::Reflect,
                Overshoot::Clamp
            ),
            vec![0.0; 3]
        );
    }
}
