//! The source's own interpolation for vector tracks: `--linear keep` (straight segments,
//! lerp) and STEP (hold each key until the next). Rotation slerp lives in `rotation.rs`.

use super::hermite::Hermite;
use super::locate::{locate, At, Walk};
use super::{check_keys, Curve};
use crate::error::Result;

/// Straight segments through `keys` (`n width` numbers) at `times`.
pub(crate) fn lerp_curve(times: &[f64], keys: &[f64], width: usize) -> Result<Hermite> {
    check_keys(times, keys, width, 1)?;
    Ok(Hermite::linear(times, keys, width))
}

/// A STEP track: key `i`'s value on `t_i <= t < t_{i+1}`, the last key from `t_{n-1}` on.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Hold {
    times: Vec<f64>,
    keys: Vec<f64>,
    width: usize,
}

impl Hold {
    /// The hold curve of `keys` (`n width` numbers, as stored) at `times`.
    pub(crate) fn new(times: &[f64], keys: &[f64], width: usize) -> Result<Self> {
        check_keys(times, keys, width, 1)?;
        Ok(Hold {
            times: times.to_vec(),
            keys: keys.to_vec(),
            width,
        })
    }

    #[inline]
    fn key(&self, at: At) -> &[f64] {
        let i = match at {
            At::Before => 0,
            At::Segment(i) => i,
            At::After => self.times.len().saturating_sub(1),
        };
        self.keys
            .get(i * self.width..(i + 1) * self.width)
            .unwrap_or(&[])
    }
}

impl Curve for Hold {
    fn width(&self) -> usize {
        self.width
    }
    fn domain(&self) -> (f64, f64) {
        super::domain_of(&self.times)
    }
    fn sample_clamped(&self, t: f64, out: &mut [f64]) {
        out.iter_mut()
            .zip(self.key(locate(&self.times, t)))
            .for_each(|(o, &v)| *o = v);
    }
    fn sample_grid(&self, times: &[f64], out: &mut [f32]) {
        if self.width == 0 {
            return;
        }
        let mut walk = Walk::new(&self.times);
        for (&t, o) in times.iter().zip(out.chunks_exact_mut(self.width)) {
            o.iter_mut()
                .zip(self.key(walk.at(t)))
                .for_each(|(o, &v)| *o = v as f32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lerp_and_hold() {
        let t = [0.0, 1.0, 3.0];
        let k = [0.0, 2.0, 4.0];
        let l = lerp_curve(&t, &k, 1).unwrap();
        let h = Hold::new(&t, &k, 1).unwrap();
        let mut o = [0.0];
        l.sample_clamped(2.0, &mut o);
        assert_eq!(o[0], 3.0);
        h.sample_clamped(2.0, &mut o);
        assert_eq!(o[0], 2.0);
        h.sample_clamped(1.0, &mut o);
        assert_eq!(o[0], 2.0);
        h.sample_clamped(0.999, &mut o);
        assert_eq!(o[0], 0.0);
        let mut g = [0.0f32; 4];
        h.sample_grid(&[-1.0, 0.5, 1.0, 5.0], &mut g);
        assert_eq!(g, [0.0, 0.0, 2.0, 4.0]);
    }
}
