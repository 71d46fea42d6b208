//! Whole-slice checks of key data that run at memory speed: every value finite, times
//! finite and strictly increasing. They answer only yes or no, without stopping early, so
//! that the loops vectorize (in the widest copy the CPU runs, `kernels::wide_vectors!`); the
//! callers' own scans, which name the first bad key, run only after a "no".

/// Lanes of one step of the scans: wide enough for two AVX-512 or four AVX2 registers.
const LANES: usize = 16;

crate::kernels::wide_vectors! {
    /// Whether every number in `v` is finite (no NaN, no infinity).
    pub(crate) fn all_finite(v: &[f64]) -> bool {
        finite_lanes(v)
    }
}

/// [`all_finite`]'s loop.
#[inline(always)]
fn finite_lanes(v: &[f64]) -> bool {
    // `0 * x` is ±0 for a finite `x` and NaN for a NaN or an infinity, and a NaN stays in a
    // sum: one sum per lane keeps whether any of its numbers was not finite.
    let mut acc = [0.0f64; LANES];
    let mut chunks = v.chunks_exact(LANES);
    for c in &mut chunks {
        for (a, &x) in acc.iter_mut().zip(c) {
            *a += x * 0.0;
        }
    }
    let tail = chunks.remainder().iter().all(|x| x.is_finite());
    tail && acc.iter().all(|a| *a == 0.0)
}

crate::kernels::wide_vectors! {
    /// Whether `times` are all finite and each is greater than the one before (true when
    /// empty).
    pub(crate) fn increasing_finite(times: &[f64]) -> bool {
        increasing_lanes(times)
    }
}

/// [`increasing_finite`]'s loops.
#[inline(always)]
fn increasing_lanes(times: &[f64]) -> bool {
    if !finite_lanes(times) {
        return false;
    }
    let (Some(head), Some(tail)) = (times.get(..times.len().saturating_sub(1)), times.get(1..))
    else {
        return true;
    };
    // Counted, not short-circuited, so that the comparisons vectorize; counters as wide as
    // the numbers, so a comparison's mask adds without narrowing.
    let mut bad = [0u64; LANES];
    let mut pairs = head.chunks_exact(LANES).zip(tail.chunks_exact(LANES));
    for (a, b) in &mut pairs {
        for l in 0..LANES {
            bad[l] += u64::from(b[l] <= a[l]);
        }
    }
    let done = head.len() / LANES * LANES;
    let rest = head.iter().zip(tail).skip(done).all(|(a, b)| b > a);
    rest && bad.iter().all(|&b| b == 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference_finite(v: &[f64]) -> bool {
        v.iter().all(|x| x.is_finite())
    }

    fn reference_increasing(t: &[f64]) -> bool {
        reference_finite(t) && t.windows(2).all(|w| w[1] > w[0])
    }

    /// In every copy the CPU runs (`forcing` lowers the instruction set).
    #[test]
    fn every_position_and_kind_of_bad_number_is_found() {
        for isa in crate::kernels::ISAS {
            crate::kernels::forcing(isa, every_position_and_kind);
        }
    }

    fn every_position_and_kind() {
        for len in [0, 1, 2, 15, 16, 17, 31, 32, 33, 100] {
            let good: Vec<f64> = (0..len).map(|i| i as f64 * 0.5 - 3.0).collect();
            assert!(all_finite(&good), "{len}");
            assert!(increasing_finite(&good), "{len}");
            for at in 0..len {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 1e300] {
                    let mut v = good.clone();
                    v[at] = bad;
                    assert_eq!(all_finite(&v), reference_finite(&v), "{len} {at} {bad}");
                    assert_eq!(
                        increasing_finite(&v),
                        reference_increasing(&v),
                        "{len} {at} {bad}"
                    );
                }
                // A repeat (not strictly increasing) and a step back.
                let mut v = good.clone();
                if at > 0 {
                    v[at] = v[at - 1];
                    assert!(!increasing_finite(&v), "{len} {at} repeat");
                    v[at] = v[at - 1] - 1e-9;
                    assert!(!increasing_finite(&v), "{len} {at} back");
                }
            }
        }
    }
}
