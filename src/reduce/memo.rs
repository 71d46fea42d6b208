//! The proofs already made, by span: the read-back of the shortest path proves again spans
//! that the search forward proved, and a proof is the costly test (a rotation's evaluates
//! the curve many times, a vector's solves exact errors), so each answer is kept.
//!
//! A span is four small integers (its first sample and level, its last sample and level),
//! so the table hashes them with one multiply per word (the Fx hash of rustc) instead of
//! the standard library's SipHash, which is built to resist chosen keys: these keys come
//! from the search, not from the input file.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// One span: `(i, a, j, b)`, from sample `i` at level `a` to sample `j` at level `b`.
pub(super) type Span = (usize, usize, usize, usize);

/// The answers of the proofs made so far.
#[derive(Default)]
pub(super) struct Memo {
    done: HashMap<Span, bool, BuildHasherDefault<SpanHasher>>,
}

impl Memo {
    /// The answer for `span`: the one kept, else `prove()`'s, kept.
    pub(super) fn get_or(&mut self, span: Span, prove: impl FnOnce() -> bool) -> bool {
        *self.done.entry(span).or_insert_with(prove)
    }
}

/// The Fx hash: per word, rotate, xor, multiply.
#[derive(Default)]
pub(super) struct SpanHasher(u64);

/// Fx's multiplier (from the fractional part of the golden ratio).
const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl Hasher for SpanHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            for (w, b) in word.iter_mut().zip(chunk) {
                *w = *b;
            }
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(SEED);
    }

    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_span_is_proven_once_and_answers_stay_apart() {
        let mut memo = Memo::default();
        let mut calls = 0;
        for round in 0..2 {
            for i in 0..50 {
                for a in 0..3 {
                    let span = (i, a, i + 1 + a, 2 - a);
                    let got = memo.get_or(span, || {
                        calls += 1;
                        (i + a) % 3 == 0
                    });
                    assert_eq!(got, (i + a) % 3 == 0, "round {round}, span {span:?}");
                }
            }
        }
        assert_eq!(calls, 150);
    }
}
