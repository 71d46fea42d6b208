//! The fewest kept samples: a shortest path over the dense samples, where an edge `i → j`
//! is a span whose chord stays within the bound.
//!
//! Breadth first, layer by layer: layer `k` is the samples reachable with `k` spans, an
//! interval of indices; the next layer reaches as far as the best of its samples' spans.
//! A sample's farthest span is searched by doubling then bisection with the cheap test
//! (`screen`), and only a sample that beats the layer's best so far is searched at all, so
//! the search costs about one test per sample. The path is then read back from the last
//! sample, each span proven (`prove`) before it is kept; a span from sample `i` to `i + 1`
//! is always kept (nothing shorter exists). This is the optimal path when a span that fails
//! makes every longer span from the same start fail, which holds for chords of a smooth curve
//! in practice; where it does not, the read-back may find no proven span, and a greedy walk
//! (the farthest proven span from each kept sample) is the answer instead.

/// The kept sample indices (first `0`, last `n - 1`, ascending) and how many kept spans
/// failed `prove` (spans of adjacent samples, kept anyway). `screen(i, j)` is a necessary
/// condition of `prove(i, j)`.
pub(super) fn shortest(
    n: usize,
    screen: &mut dyn FnMut(usize, usize) -> bool,
    prove: &mut dyn FnMut(usize, usize) -> bool,
) -> (Vec<usize>, usize) {
    if n <= 1 {
        return ((0..n).collect(), 0);
    }
    let last = n - 1;
    // The farthest index each searched sample reaches (by `screen`), 0 when not searched.
    let mut reach = vec![0usize; n];
    let mut layers: Vec<(usize, usize)> = vec![(0, 0)];
    let (mut lo, mut hi) = (0usize, 0usize);
    while hi < last {
        let mut best = hi + 1;
        reach[hi] = reach[hi].max(hi + 1);
        for i in (lo..=hi).rev() {
            if best < last && screen(i, best + 1) {
                best = farthest(i, best + 1, last, screen);
                reach[i] = best;
            }
        }
        layers.push((hi + 1, best));
        lo = hi + 1;
        hi = best;
    }
    if let Some(path) = read_back(&layers, &reach, last, prove) {
        return path;
    }
    greedy(last, screen, prove)
}

/// From a start `i` whose span to `from` passes `screen`, the farthest `j <= last` found by
/// doubling then bisection.
fn farthest(
    i: usize,
    from: usize,
    last: usize,
    screen: &mut dyn FnMut(usize, usize) -> bool,
) -> usize {
    let (mut good, mut step) = (from, 1usize);
    let mut bad = None;
    while good < last {
        let probe = (good + step).min(last);
        if screen(i, probe) {
            good = probe;
            step = step.saturating_mul(2);
        } else {
            bad = Some(probe);
            break;
        }
    }
    if let Some(mut b) = bad {
        while b - good > 1 {
            let mid = good + (b - good) / 2;
            if screen(i, mid) {
                good = mid;
            } else {
                b = mid;
            }
        }
    }
    good
}

/// The path read back from `last` through the layers, every span proven; `None` where no
/// candidate of a layer has a proven span to the sample after it.
fn read_back(
    layers: &[(usize, usize)],
    reach: &[usize],
    last: usize,
    prove: &mut dyn FnMut(usize, usize) -> bool,
) -> Option<(Vec<usize>, usize)> {
    let mut path = vec![last];
    let mut unmet = 0usize;
    let mut x = last;
    for &(lo, hi) in layers.iter().rev().skip(1) {
        // Candidates: the layer's samples that reach x, farthest reach first, then the
        // adjacent one.
        let mut cands: Vec<usize> = (lo..=hi).filter(|&i| reach[i] >= x && i < x).collect();
        cands.sort_by_key(|&i| (std::cmp::Reverse(reach[i]), i));
        let mut found = cands.iter().take(8).copied().find(|&i| prove(i, x));
        if found.is_none() && x >= 1 && (lo..=hi).contains(&(x - 1)) {
            // The adjacent sample: nothing shorter exists, kept even unproven.
            if !cands.contains(&(x - 1)) && prove(x - 1, x) {
            } else {
                unmet += 1;
            }
            found = Some(x - 1);
        }
        x = found?;
        path.push(x);
    }
    if x != 0 {
        return None;
    }
    path.reverse();
    Some((path, unmet))
}

/// The greedy path: from each kept sample the farthest span `screen` finds, shortened until
/// it is proven.
fn greedy(
    last: usize,
    screen: &mut dyn FnMut(usize, usize) -> bool,
    prove: &mut dyn FnMut(usize, usize) -> bool,
) -> (Vec<usize>, usize) {
    let mut path = vec![0usize];
    let mut unmet = 0usize;
    let mut i = 0usize;
    while i < last {
        let mut j = if screen(i, i + 1) {
            farthest(i, i + 1, last, screen)
        } else {
            i + 1
        };
        while j > i + 1 && !prove(i, j) {
            j = i + 1 + (j - i - 1) / 2;
        }
        if j == i + 1 && !prove(i, j) {
            unmet += 1;
        }
        path.push(j);
        i = j;
    }
    (path, unmet)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spans allowed by a fixed rule: `i → j` when `j - i <= len(i)`.
    fn run(n: usize, len: &dyn Fn(usize) -> usize) -> Vec<usize> {
        let mut ok = |i: usize, j: usize| j - i <= len(i);
        let mut ok2 = |i: usize, j: usize| j - i <= len(i);
        shortest(n, &mut ok, &mut ok2).0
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
        let mut ok = |i: usize, j: usize| j - i <= len(i);
        let mut ok2 = |i: usize, j: usize| j - i <= len(i);
        let (g, _) = greedy(9, &mut ok, &mut ok2);
        assert!(g.len() > 3, "{g:?}");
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
}
