//! Which segment a time falls in: a binary search for single samples ([`locate`]) and a
//! forward walk for ascending grids ([`Walk`]), shared by every curve of this module.
//!
//! Segment `i` covers `t_i <= t < t_{i+1}`; a time at or before the first key is
//! [`At::Before`] and a time at or after the last key is [`At::After`], so a curve returns
//! its end keys exactly there. A NaN time counts as `Before`.

/// Where a time falls relative to a track's keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum At {
    /// At or before the first key (or NaN): the first key's value.
    Before,
    /// Strictly inside the domain, in segment `i` (`t_i <= t < t_{i+1}`), `i <= n - 2`.
    Segment(usize),
    /// At or after the last key: the last key's value.
    After,
}

impl At {
    /// The segment index, if the time is inside one.
    #[inline(always)]
    pub(crate) fn segment(self) -> Option<usize> {
        match self {
            At::Segment(i) => Some(i),
            _ => None,
        }
    }
}

/// The segment of `t` by binary search. `times` must be strictly increasing.
pub(crate) fn locate(times: &[f64], t: f64) -> At {
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return At::Before;
    };
    if t.is_nan() || t <= first {
        return At::Before;
    }
    if t >= last {
        return At::After;
    }
    // first < t < last, so n >= 2 and partition_point is in 1..n.
    let k = times.partition_point(|&x| x <= t);
    At::Segment(k.saturating_sub(1).min(times.len().saturating_sub(2)))
}

/// A cursor that walks the segments forward for ascending sample times; a time that goes
/// backwards falls back to a binary search, so any order is answered correctly.
pub(crate) struct Walk<'a> {
    times: &'a [f64],
    seg: usize,
}

impl<'a> Walk<'a> {
    /// A walk over `times` (strictly increasing), starting at the first segment.
    pub(crate) fn new(times: &'a [f64]) -> Self {
        Walk { times, seg: 0 }
    }

    /// The segment of `t`, moving forward from the previous answer.
    #[inline(always)]
    pub(crate) fn at(&mut self, t: f64) -> At {
        let times = self.times;
        let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
            return At::Before;
        };
        if t.is_nan() || t <= first {
            return At::Before;
        }
        if t >= last {
            return At::After;
        }
        At::Segment(self.inside(t))
    }

    /// Whether every one of `ts` lies strictly between the first and the last key (no
    /// NaN): then [`Walk::inside`] answers for each, as [`Walk::at`] would. Without an
    /// early exit, so that it vectorizes.
    #[inline(always)]
    pub(crate) fn all_inside(&self, ts: &[f64]) -> bool {
        let (Some(&first), Some(&last)) = (self.times.first(), self.times.last()) else {
            return false;
        };
        ts.iter()
            .fold(true, |all, &t| all & (t > first) & (t < last))
    }

    /// The segment of `t`, which must lie strictly between the first and the last key:
    /// [`Walk::at`] without its checks.
    #[inline(always)]
    pub(crate) fn inside(&mut self, t: f64) -> usize {
        // Here n >= 2 and first < t < last. The segments' start times, `times[..n - 1]`:
        // `seg` indexes them (an invariant).
        let times = self.times;
        let starts = times.split_last().map_or(&[][..], |(_, s)| s);
        match starts.get(self.seg) {
            Some(&start) if t >= start => {
                while let Some(&next) = starts.get(self.seg + 1) {
                    if t < next {
                        break;
                    }
                    self.seg += 1;
                }
            }
            _ => self.seg = back(times, t),
        }
        self.seg
    }
}

/// The segment of `t` (`first < t < last`) for a walk that went backwards, by binary
/// search: out of line, so that the forward walk stays small.
#[cold]
#[inline(never)]
fn back(times: &[f64], t: f64) -> usize {
    match locate(times, t) {
        At::Segment(i) => i,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_and_walk_agree() {
        let times = [0.0, 0.5, 1.0, 3.0];
        let probes = [-1.0, 0.0, 0.1, 0.5, 0.7, 1.0, 2.9, 3.0, 4.0, f64::NAN];
        let mut walk = Walk::new(&times);
        for &t in &probes {
            assert_eq!(walk.at(t), locate(&times, t), "t = {t}");
        }
        assert_eq!(locate(&times, 0.5), At::Segment(1));
        assert_eq!(locate(&times, 2.0), At::Segment(2));
        assert_eq!(locate(&times, 3.0), At::After);
        assert_eq!(locate(&times, 0.0), At::Before);
        // Backwards after forwards.
        assert_eq!(walk.at(0.2), At::Segment(0));
    }

    #[test]
    fn degenerate_key_counts() {
        assert_eq!(locate(&[], 1.0), At::Before);
        assert_eq!(locate(&[1.0], 0.0), At::Before);
        assert_eq!(locate(&[1.0], 2.0), At::After);
        assert_eq!(Walk::new(&[1.0]).at(1.0), At::Before);
    }
}
