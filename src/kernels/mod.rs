//! What exists for speed, behind one door: short polynomials for `sin_cos`, `acos` and
//! `atan2` and the choice between their scalar and lane forms (`trig.rs`), and the choice
//! of the widest vector instructions the CPU runs ([`wide_vectors!`], `cpu.rs`); and the
//! operating system's memory services: maps of files, page advice, allocator thresholds
//! (`memory.rs`).
//!
//! The curve math above is written once; a loop over lanes runs the same rules on each lane
//! with [`Lane`]'s trigonometry, which the compiler turns into vector instructions. Every
//! form gives the same bits, so the outputs do not depend on the machine or on which form
//! ran. The `unsafe` of calling a function compiled for an instruction set (in
//! [`wide_vectors!`]) and of the system calls (`memory.rs`) lives here and nowhere in the
//! modules that use them: `unsafe_code` is denied everywhere else.

mod cpu;
pub(crate) mod memory;
mod trig;

#[cfg(test)]
pub(crate) use cpu::{forcing, ISAS};
pub(crate) use cpu::{isa, wide_vectors, Isa};
pub(crate) use trig::{acos, atan2_pos_each, Lane, Scalar, Trig};

/// Lanes per block of a loop over lanes. At 16 lanes the rotation bake's block stays in the
/// instruction cache, and each loop's vectors are full in every copy of [`wide_vectors!`].
pub(crate) const BLOCK: usize = 16;

/// `a` if `m`, else `b`, component by component: a choice between two computed values, the
/// form in which a loop over lanes vectorizes (a choice of whole arrays can stay a branch).
#[inline(always)]
pub(crate) fn select<const N: usize>(m: bool, a: [f64; N], b: [f64; N]) -> [f64; N] {
    let mut out = b;
    for c in 0..N {
        out[c] = if m { a[c] } else { b[c] };
    }
    out
}
