//! Key tangents from segment slopes: the non-uniform Catmull-Rom interior formula
//! (Barry-Goldman), the end conditions and the overshoot clamp of SPLINES.md, each written
//! once, per key and per group of components.
//!
//! The same rules serve vector tracks (slopes `S_i`, one-component groups) and log rotations
//! (angular rates `ρ_i`, three-component groups). [`interior`], [`natural`] and `tangent`
//! (which picks the rule of a key: interior, an end mode, the short tracks) are the rules;
//! [`key_tangents`] (every key of a stored slope track, in lanes for rotation rates) and the
//! vector one-pass bake (the keys of a block, as the grid reaches them) drive them.

use std::array::from_fn;

use crate::kernels as lanes;
use crate::options::{Ends, Overshoot};

/// The slope `S_i = (p_{i+1} - p_i) / Δ_i` of one component over one segment.
#[inline(always)]
pub(crate) fn slope(p0: f64, p1: f64, dt: f64) -> f64 {
    (p1 - p0) / dt
}

/// The interior tangent of a key from its left slopes `sl` over `dl` and its right slopes
/// `sr` over `dr`: `(Δ_r S_l + Δ_l S_r) / (Δ_l + Δ_r)` per component, then, when `clamp`,
/// the overshoot clamp. With one component (vectors) the clamp is the scalar rule: 0 when
/// `S_l S_r <= 0`, else `sign(S_r) min(|m|, 3 min(|S_l|, |S_r|))`. With a group (rotation
/// rates) it is the grouped rule: 0 when `S_l · S_r <= 0`, else the length capped at
/// `3 min(|S_l|, |S_r|)`.
///
/// Both outcomes of every test are computed and one is selected, so a loop of this over
/// lanes vectorizes.
#[inline(always)]
pub fn interior<const G: usize>(
    dl: f64,
    dr: f64,
    sl: &[f64; G],
    sr: &[f64; G],
    clamp: bool,
) -> [f64; G] {
    let sum = dl + dr;
    let m: [f64; G] = from_fn(|c| (dr * sl[c] + dl * sr[c]) / sum);
    if !clamp {
        return m;
    }
    if G == 1 {
        // `|x| = sqrt(x²)` (the one-element norm); `min(sqrt(l²), sqrt(r²))` takes one
        // root, as the correctly rounded square root is monotone (the root of the smaller
        // square is the smaller root; a NaN is dropped by `min` the same way in both
        // forms): the bits of the grouped cap, in one root.
        return from_fn(|c| {
            let (l, r) = (sl[c], sr[c]);
            let cap = 3.0 * (l * l).min(r * r).sqrt();
            let capped = r.signum() * m[c].abs().min(cap);
            if l * r <= 0.0 {
                0.0
            } else {
                capped
            }
        });
    }
    let dot = dot(sl, sr);
    let capped = cap_length(&m, 3.0 * norm(sl).min(norm(sr)));
    from_fn(|c| if dot <= 0.0 { 0.0 } else { capped[c] })
}

/// The `natural` end tangent from the end segment's slopes `s` and the neighbouring key's
/// tangent `nb`: `(3 S - m_nb) / 2`, then, when `clamp`, 0 if it points against `S`
/// (`e · S <= 0`), else its length capped at `3 |S|` (for one component and for a group).
#[inline(always)]
pub fn natural<const G: usize>(s: &[f64; G], nb: &[f64; G], clamp: bool) -> [f64; G] {
    let e: [f64; G] = from_fn(|c| (3.0 * s[c] - nb[c]) / 2.0);
    if !clamp {
        return e;
    }
    let dot = dot(&e, s);
    let capped = cap_length(&e, 3.0 * norm(s));
    from_fn(|c| if dot <= 0.0 { 0.0 } else { capped[c] })
}

/// Where the tangent rules read a track: its key times and the slopes of one group of `G`
/// components per segment.
pub(crate) trait Slopes<const G: usize> {
    /// The key times `t_i`.
    fn times(&self) -> &[f64];
    /// The group's slopes over segment `i` (callers stay within `0 ..= n - 2`).
    fn slope(&self, i: usize) -> [f64; G];
    /// The number of keys `n`.
    #[inline(always)]
    fn keys(&self) -> usize {
        self.times().len()
    }
    /// `Δ_i = t_{i+1} - t_i`, NaN past the end.
    #[inline(always)]
    fn dt(&self, i: usize) -> f64 {
        match (self.times().get(i), self.times().get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        }
    }
}

/// The tangent of key `i` of `track` under `ends` (`Loop` only when the caller has found the
/// track cyclic), clamped when `clamp`: the interior formula for `0 < i < n - 1`; at the ends
/// `reflect` (`m = S` of the end segment), `zero`, `natural` ([`natural`] with the
/// neighbouring key's interior tangent) or `loop` (the interior formula across the seam: key
/// 0's predecessor is key `n - 2` one last-segment before `t_0`, key `n - 1`'s successor is
/// key 1 one first-segment after `t_{n-1}`, the same slopes at both ends, so
/// `m_0 = m_{n-1}`). `n = 1` gives zeros (a constant) and `n = 2` gives `S_0` at both keys
/// (a straight line), whatever the options; an `i` past the end is the last key.
#[inline(always)]
pub(crate) fn tangent<const G: usize>(
    track: &impl Slopes<G>,
    i: usize,
    ends: Ends,
    clamp: bool,
) -> [f64; G] {
    let n = track.keys();
    if n < 2 {
        return [0.0; G];
    }
    if n == 2 {
        return track.slope(0);
    }
    let inner = |l: usize, r: usize| {
        interior(
            track.dt(l),
            track.dt(r),
            &track.slope(l),
            &track.slope(r),
            clamp,
        )
    };
    if i > 0 && i < n - 1 {
        return inner(i - 1, i);
    }
    let (seg, nb) = if i == 0 { (0, 1) } else { (n - 2, n - 2) };
    match ends {
        Ends::Reflect => track.slope(seg),
        Ends::Zero => [0.0; G],
        Ends::Natural => natural(&track.slope(seg), &inner(nb - 1, nb), clamp),
        Ends::Loop => inner(n - 2, 0),
    }
}

/// The interior tangents of keys `1 ..= n - 2` of the group at components `c0 .. c0 + G` of
/// stored slopes (`width` per segment) into `m` (`width` per key), [`lanes::BLOCK`] keys at
/// a time: the lengths and slopes of a block are copied component-major and each lane is
/// [`interior`] of one key, so the loop over the lanes is plain arithmetic that vectorizes.
// Lanes are indexed explicitly: each loop reads several arrays at the same lane.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn interior_blocks<const G: usize>(
    times: &[f64],
    slopes: &[f64],
    width: usize,
    c0: usize,
    clamp: bool,
    m: &mut [f64],
) {
    const B: usize = lanes::BLOCK;
    let keys = times.len().saturating_sub(2);
    let group = |row: &[f64]| row.get(c0..).and_then(|r| r.first_chunk::<G>()).copied();
    for b in (0..keys).step_by(B) {
        let count = B.min(keys - b);
        // Key `b + 1 + l` in lane `l`: its left segment `b + l`, its right `b + l + 1`.
        let (mut dl, mut dr) = ([1.0; B], [1.0; B]);
        let ts = times.get(b..b + count + 2).unwrap_or_default();
        for (l, t) in ts.windows(3).enumerate() {
            (dl[l], dr[l]) = (t[1] - t[0], t[2] - t[1]);
        }
        let (mut sl, mut sr) = ([[0.0; B]; G], [[0.0; B]; G]);
        let rows = slopes.get(width * b..width * (b + count + 1));
        let rows = rows.unwrap_or_default().chunks_exact(width);
        for (l, (a, z)) in rows.clone().zip(rows.skip(1)).enumerate() {
            if let (Some(a), Some(z)) = (group(a), group(z)) {
                for c in 0..G {
                    (sl[c][l], sr[c][l]) = (a[c], z[c]);
                }
            }
        }
        let mut t = [[0.0; B]; G];
        let mut lanes = |clamp: bool| {
            for l in 0..B {
                let (a, z) = (from_fn(|c| sl[c][l]), from_fn(|c| sr[c][l]));
                let v = interior::<G>(dl[l], dr[l], &a, &z, clamp);
                for c in 0..G {
                    t[c][l] = v[c];
                }
            }
        };
        // The test out of the lanes: each loop is one case.
        if clamp {
            lanes(true)
        } else {
            lanes(false)
        }
        let out = m.get_mut(width * (b + 1)..).unwrap_or_default();
        for (l, o) in out.chunks_exact_mut(width).take(count).enumerate() {
            if let Some(o) = o.get_mut(c0..).and_then(|o| o.first_chunk_mut::<G>()) {
                *o = from_fn(|c| t[c][l]);
            }
        }
    }
}

/// Slopes stored segment-major (`width` per segment), the group at components
/// `c0 .. c0 + G`; zeros where the slice is too short.
struct Stored<'a> {
    times: &'a [f64],
    slopes: &'a [f64],
    width: usize,
    c0: usize,
}

impl<const G: usize> Slopes<G> for Stored<'_> {
    #[inline(always)]
    fn times(&self) -> &[f64] {
        self.times
    }
    #[inline(always)]
    fn slope(&self, i: usize) -> [f64; G] {
        let s = self.slopes.get(i * self.width + self.c0..);
        s.and_then(|s| s.first_chunk::<G>())
            .copied()
            .unwrap_or([0.0; G])
    }
}

/// The tangent `m_i` (value units per second) of every key.
///
/// - `times`: the `n` key times, strictly increasing.
/// - `slopes`: `(n - 1) * width` numbers, segment-major: `S_i` (or `ρ_i`) per component.
/// - `group`: 3 for rotation rates (three components clamped together, when 3 divides
///   `width`); anything else clamps each component on its own.
/// - `ends`: [`Ends::Loop`] means the caller has found the track cyclic.
///
/// Returns `n * width` numbers, key-major: `tangent` of every key and group. Slices that
/// are too short give zero tangents instead of panicking.
pub fn key_tangents(
    times: &[f64],
    slopes: &[f64],
    width: usize,
    group: usize,
    ends: Ends,
    overshoot: Overshoot,
) -> Vec<f64> {
    let n = times.len();
    let mut m = vec![0.0; n * width];
    if n < 2 || width == 0 || slopes.len() < (n - 1) * width {
        return m;
    }
    let clamp = overshoot == Overshoot::Clamp;
    if group == 3 && width.is_multiple_of(3) {
        groups3_wide(times, slopes, width, ends, clamp, &mut m);
    } else {
        groups::<1>(times, slopes, width, ends, clamp, &mut m);
    }
    m
}

/// [`key_tangents`] for groups of `G` components into `m`: the interior keys in lanes
/// ([`interior_blocks`]), the two end keys by [`tangent`].
#[inline(always)]
fn groups<const G: usize>(
    times: &[f64],
    slopes: &[f64],
    width: usize,
    ends: Ends,
    clamp: bool,
    m: &mut [f64],
) {
    let n = times.len();
    for c0 in (0..width).step_by(G) {
        let track = Stored {
            times,
            slopes,
            width,
            c0,
        };
        interior_blocks::<G>(times, slopes, width, c0, clamp, m);
        for i in [0, n.saturating_sub(1)] {
            let t = tangent(&track, i, ends, clamp);
            if let Some(o) = m
                .get_mut(i * width + c0..)
                .and_then(|o| o.first_chunk_mut::<G>())
            {
                *o = t;
            }
        }
    }
}

lanes::wide_vectors! {
    /// [`groups`] of three components (rotation rates) in the widest vectors the CPU has.
    fn groups3_wide(
        times: &[f64],
        slopes: &[f64],
        width: usize,
        ends: Ends,
        clamp: bool,
        m: &mut [f64]
    ) {
        groups::<3>(times, slopes, width, ends, clamp, m)
    }
}

/// `a · b`, summed in component order.
#[inline(always)]
fn dot<const G: usize>(a: &[f64; G], b: &[f64; G]) -> f64 {
    let terms = a.iter().zip(b).map(|(x, y)| x * y);
    terms.reduce(|s, x| s + x).unwrap_or(0.0)
}

/// `|v|`.
#[inline(always)]
fn norm<const G: usize>(v: &[f64; G]) -> f64 {
    dot(v, v).sqrt()
}

/// `v` with its length capped at `cap` (scaled by `cap / |v|` when longer).
#[inline(always)]
fn cap_length<const G: usize>(v: &[f64; G], cap: f64) -> [f64; G] {
    let len = norm(v);
    let k = cap / len;
    let scale = len > cap && len > 0.0;
    from_fn(|c| if scale { v[c] * k } else { v[c] })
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
    fn rate_lanes_equal_the_per_key_rule() {
        // Rates of all sizes and signs, including zeros, reversals and lengths past the cap,
        // over more keys than a block, under every end mode, in every copy the CPU runs:
        // the lanes give the bits of [`tangent`] key by key.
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
                for ends in [Ends::Reflect, Ends::Natural, Ends::Zero, Ends::Loop] {
                    let track = Stored {
                        times: &times,
                        slopes: &slopes,
                        width: 3,
                        c0: 0,
                    };
                    let want: Vec<f64> = (0..n)
                        .flat_map(|i| tangent::<3>(&track, i, ends, clamp))
                        .collect();
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    for isa in lanes::ISAS {
                        let mut got = vec![0.0; 3 * n];
                        lanes::forcing(isa, || {
                            groups3_wide(&times, &slopes, 3, ends, clamp, &mut got)
                        });
                        assert_eq!(bits(&got), bits(&want), "{isa:?} n {n} {clamp} {ends:?}");
                    }
                    let mut got = vec![0.0; 3 * n];
                    groups::<3>(&times, &slopes, 3, ends, clamp, &mut got);
                    assert_eq!(bits(&got), bits(&want), "portable n {n} {clamp} {ends:?}");
                }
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
