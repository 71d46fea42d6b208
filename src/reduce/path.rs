//! The fewest kept samples: a shortest path over the dense samples, where a node is a
//! sample with one of a few candidate values (level 0: the sample itself; the others moved
//! off the curve, see the module above) and an edge `(i, a) → (j, b)` is a span whose chord
//! stays within the bound.
//!
//! Breadth first, layer by layer: layer `k` holds, per level, the interval of samples
//! reachable with `k` spans; the next layer reaches, per level, as far as the best span
//! from any node of the layer. A node's farthest span to a level is searched by doubling
//! then bisection with the cheap test (`screen`), and only a node that beats the layer's
//! best so far for that level is searched at all, so the search costs about one test per
//! node and level. A reach `screen` found is then proven (`prove`, shortened by bisection
//! where it fails) while a budget of proofs lasts, because a hopeful screen makes the
//! read-back fail more often than any other cause. The path is then read back from the last sample, each span proven
//! (`prove`) before it is kept; a span from sample `i` to `i + 1` at level 0 is always kept
//! (nothing shorter exists). This is the optimal path when a span that fails makes every
//! longer span from the same node to the same level fail, which holds for chords of a smooth
//! curve in practice; where it does not, the read-back may find no proven span, and a
//! greedy walk at level 0 (the farthest proven span from each kept sample) is the answer.

/// The nodes of one level that a layer searches from, its last ones (nearest the samples
/// not yet reached). A layer is as wide as the spans that reached it; where spans are long
/// (a hold, a slow curve) testing every node costs the track's length times the span's.
pub(super) const NODES_PER_LAYER: usize = 64;

/// A test of the span from sample `i` at level `a` to sample `j` at level `b`.
pub(super) type SpanTest<'a> = dyn FnMut(usize, usize, usize, usize) -> bool + 'a;

/// One searched span: from `(i, a)` the farthest sample `reach` found at level `b`.
#[derive(Debug, Clone, Copy)]
struct Reach {
    i: usize,
    a: usize,
    b: usize,
    reach: usize,
}

/// The kept `(sample, level)` nodes (first sample `0`, last `n - 1`, ascending) and how many
/// kept spans failed `prove` (spans of adjacent samples at level 0, kept anyway).
/// `screen` is a necessary condition of `prove`; `levels >= 1`; the search forward makes
/// at most `proofs_per_sample` proofs per sample (see below).
pub(super) fn shortest(
    n: usize,
    levels: usize,
    proofs_per_sample: usize,
    screen: &mut SpanTest<'_>,
    prove: &mut SpanTest<'_>,
) -> (Vec<(usize, usize)>, usize) {
    if n <= 1 {
        return ((0..n).map(|k| (k, 0)).collect(), 0);
    }
    let levels = levels.max(1);
    let last = n - 1;
    // Per layer: per level the reached interval `(lo, hi)` (empty when lo > hi), and the
    // spans searched from it.
    let mut layers: Vec<Vec<(usize, usize)>> = vec![vec![(0, 0); levels]];
    let mut searched: Vec<Vec<Reach>> = Vec::new();
    let mut best: Vec<usize> = vec![0; levels];
    let mut new_best: Vec<usize> = Vec::with_capacity(levels);
    // Proofs the search forward may spend (for a costly proof about as many as the
    // read-back needs per sample and level); past them it keeps the screened reach (the read-back proves it, or falls
    // back to the greedy walk), so a track whose every span fails costs no more than that.
    let mut budget = proofs_per_sample.saturating_mul(n);
    let mut done = false;
    while !done {
        let Some(front) = layers.last() else {
            break;
        };
        new_best.clear();
        new_best.extend_from_slice(&best);
        let mut spans = Vec::new();
        // Adjacent samples at level 0: always a span.
        if let Some((lo0, hi0)) = front.first().copied() {
            if lo0 <= hi0 && hi0 < last {
                new_best[0] = new_best[0].max(hi0 + 1);
            }
        }
        for (a, &(lo, hi)) in front.iter().enumerate() {
            if lo > hi {
                continue;
            }
            // The nearest nodes to the front's far end only: a node farther back needs a
            // longer span to beat them, and each test costs a pass over its span, so on a
            // long smooth stretch (wide layers) every node would make the search quadratic.
            for i in (lo..=hi).rev().take(NODES_PER_LAYER) {
                for (b, nb) in new_best.iter_mut().enumerate() {
                    let from = (*nb + 1).max(i + 1);
                    if from > last || !screen(i, a, from, b) {
                        continue;
                    }
                    let r = farthest(i, a, b, from, last, screen);
                    let r = if budget > 0 {
                        let mut counted = |i: usize, a: usize, j: usize, b: usize| {
                            budget = budget.saturating_sub(1);
                            prove(i, a, j, b)
                        };
                        match proven(i, a, b, from, r, &mut counted) {
                            Some(r) => r,
                            None => continue,
                        }
                    } else {
                        r
                    };
                    *nb = r;
                    spans.push(Reach { i, a, b, reach: r });
                }
            }
        }
        // Per level the samples first reached now (empty where `lo > hi`).
        let layer: Vec<(usize, usize)> = (0..levels).map(|b| (best[b] + 1, new_best[b])).collect();
        if layer.iter().all(|(lo, hi)| lo > hi) {
            break;
        }
        done = new_best.contains(&last);
        for (a, b) in best.iter_mut().zip(&new_best) {
            *a = (*a).max(*b);
        }
        searched.push(spans);
        layers.push(layer);
    }
    if let Some(path) = read_back(&layers, &searched, last, prove) {
        return path;
    }
    greedy(last, screen, prove)
}

/// From node `(i, a)`, whose span to `(from, b)` passes `screen`, the farthest `j <= last`
/// at level `b` found by doubling then bisection.
fn farthest(
    i: usize,
    a: usize,
    b: usize,
    from: usize,
    last: usize,
    screen: &mut SpanTest<'_>,
) -> usize {
    let (mut good, mut step) = (from, 1usize);
    let mut bad = None;
    while good < last {
        let probe = (good + step).min(last);
        if screen(i, a, probe, b) {
            good = probe;
            step = step.saturating_mul(2);
        } else {
            bad = Some(probe);
            break;
        }
    }
    if let Some(mut hi) = bad {
        while hi - good > 1 {
            let mid = good + (hi - good) / 2;
            if screen(i, a, mid, b) {
                good = mid;
            } else {
                hi = mid;
            }
        }
    }
    good
}

/// The farthest `j` in `from..=reach` whose span from `(i, a)` to `(j, b)` `prove`s, by
/// bisection (`reach` first): `None` where not even `from` does. The search forward keeps
/// only proven reaches, so the read-back finds a proven span where `screen` was too
/// hopeful.
fn proven(
    i: usize,
    a: usize,
    b: usize,
    from: usize,
    reach: usize,
    prove: &mut SpanTest<'_>,
) -> Option<usize> {
    if prove(i, a, reach, b) {
        return Some(reach);
    }
    if reach == from || !prove(i, a, from, b) {
        return None;
    }
    let (mut good, mut bad) = (from, reach);
    while bad - good > 1 {
        let mid = good + (bad - good) / 2;
        if prove(i, a, mid, b) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    Some(good)
}

/// The path read back from the last sample through the layers, every span proven; `None`
/// where no candidate of a layer has a proven span to the node after it.
fn read_back(
    layers: &[Vec<(usize, usize)>],
    searched: &[Vec<Reach>],
    last: usize,
    prove: &mut SpanTest<'_>,
) -> Option<(Vec<(usize, usize)>, usize)> {
    let top = layers.last()?;
    // The last sample at the first level that reached it.
    let mut x = (
        last,
        top.iter().position(|&(lo, hi)| lo <= last && last <= hi)?,
    );
    let mut path = vec![x];
    let mut unmet = 0usize;
    for (k, front) in layers.iter().enumerate().rev().skip(1) {
        let spans = searched.get(k)?;
        let mut cands: Vec<Reach> = spans
            .iter()
            .copied()
            .filter(|s| s.b == x.1 && s.reach >= x.0 && s.i < x.0)
            .collect();
        cands.sort_by_key(|s| (std::cmp::Reverse(s.reach), s.i, s.a));
        let mut found = cands
            .iter()
            .take(8)
            .find(|s| prove(s.i, s.a, x.0, x.1))
            .map(|s| (s.i, s.a));
        if found.is_none() && x.1 == 0 && x.0 >= 1 {
            if let Some(&(lo, hi)) = front.first() {
                if lo < x.0 && x.0 - 1 <= hi {
                    // The adjacent sample: nothing shorter exists, kept even unproven.
                    if !prove(x.0 - 1, 0, x.0, 0) {
                        unmet += 1;
                    }
                    found = Some((x.0 - 1, 0));
                }
            }
        }
        x = found?;
        path.push(x);
    }
    if x.0 != 0 {
        return None;
    }
    path.reverse();
    Some((path, unmet))
}

/// The greedy path at level 0: from each kept sample the farthest span `screen` finds,
/// shortened until it is proven.
fn greedy(
    last: usize,
    screen: &mut SpanTest<'_>,
    prove: &mut SpanTest<'_>,
) -> (Vec<(usize, usize)>, usize) {
    let mut path = vec![(0usize, 0usize)];
    let mut unmet = 0usize;
    let mut i = 0usize;
    while i < last {
        let mut j = if screen(i, 0, i + 1, 0) {
            farthest(i, 0, 0, i + 1, last, screen)
        } else {
            i + 1
        };
        while j > i + 1 && !prove(i, 0, j, 0) {
            j = i + 1 + (j - i - 1) / 2;
        }
        if j == i + 1 && !prove(i, 0, j, 0) {
            unmet += 1;
        }
        path.push((j, 0));
        i = j;
    }
    (path, unmet)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spans allowed by a fixed rule of the samples only.
    fn run(n: usize, len: &dyn Fn(usize) -> usize) -> Vec<usize> {
        let mut ok = |i: usize, _: usize, j: usize, _: usize| j - i <= len(i);
        let mut ok2 = |i: usize, _: usize, j: usize, _: usize| j - i <= len(i);
        shortest(n, 1, 4, &mut ok, &mut ok2)
            .0
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    }

    #[test]
    fn the_path_is_shorter_than_greedy() {
        // Greedy from 0 takes the span to 2 (len 2), then 2 → 3, 3 → 4 ... ; the best path
        // goes 0 → 1, then 1 → 9 in one span.
        let len = |i: usize| match i {
            0 => 2,
            1 => 8,
            _ => 1,
        };
        assert_eq!(run(10, &len), vec![0, 1, 9]);
        let mut ok = |i: usize, _: usize, j: usize, _: usize| j - i <= len(i);
        let mut ok2 = |i: usize, _: usize, j: usize, _: usize| j - i <= len(i);
        let (g, _) = greedy(9, &mut ok, &mut ok2);
        assert!(g.len() > 3, "{g:?}");
    }

    #[test]
    fn the_work_grows_with_the_track_not_with_its_spans() {
        // Spans of up to 2,000 samples over 40,000: a test's cost is its span's length (a
        // screen or a proof passes over each sample between its ends). Every node of the
        // wide layers tested once made that ~n × span (8e7 here); a few nodes per layer
        // keep it a small multiple of the track.
        let (n, span) = (40_000usize, 2_000usize);
        let work = std::cell::Cell::new(0usize);
        let mut screen = |i: usize, _: usize, j: usize, _: usize| {
            work.set(work.get() + (j - i));
            j - i <= span
        };
        let mut prove = |i: usize, _: usize, j: usize, _: usize| {
            work.set(work.get() + (j - i));
            j - i <= span
        };
        let (path, unmet) = shortest(n, 3, 4, &mut screen, &mut prove);
        assert_eq!(unmet, 0);
        assert_eq!(path.len(), n.div_ceil(span) + 1, "{:?}", &path[..4]);
        let per_sample = work.get() / n;
        // Measured: 562 per sample; testing every node, 24,339.
        assert!(per_sample <= 2_000, "{per_sample} per sample");
    }

    #[test]
    fn ends_are_kept_and_everything_fits_when_every_span_does() {
        assert_eq!(run(1, &|_| 1), vec![0]);
        assert_eq!(run(2, &|_| 1), vec![0, 1]);
        assert_eq!(run(50, &|_| 100), vec![0, 49]);
        let p = run(50, &|_| 1);
        assert_eq!(p, (0..50).collect::<Vec<_>>());
        let p = run(50, &|_| 7);
        assert_eq!(p.len(), 8, "{p:?}");
    }

    #[test]
    fn a_level_off_the_curve_is_taken_where_it_saves_spans() {
        // Level 1 allows spans of 10 samples, level 0 of 2, but only between level-1
        // nodes: the path uses level 1 throughout.
        let len = |a: usize, b: usize| if a == 1 && b == 1 { 10 } else { 2 };
        let mut ok = |i: usize, a: usize, j: usize, b: usize| j - i <= len(a, b);
        let mut ok2 = |i: usize, a: usize, j: usize, b: usize| j - i <= len(a, b);
        let (p, unmet) = shortest(31, 2, 4, &mut ok, &mut ok2);
        assert_eq!(unmet, 0);
        assert_eq!(p, vec![(0, 1), (10, 1), (20, 1), (30, 1)]);
    }
}
