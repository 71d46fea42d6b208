//! What exists for speed, behind one door: a number type for loops over lanes that
//! vectorize ([`Real`], [`Lane`]), short polynomials for `sin_cos`, `acos` and `atan2` (`trig.rs`), and the
//! choice of the widest vector instructions the CPU runs ([`wide_vectors!`], `cpu.rs`).
//!
//! The curve math above is written once over [`Real`] and runs on `f64` or on a [`Lane`];
//! every form gives the same bits, so the outputs do not depend on the machine or on which
//! form ran. The `unsafe` of calling a function compiled for an instruction set lives here
//! (in [`wide_vectors!`]) and nowhere in the modules that use it.

mod cpu;
mod real;
mod trig;

#[cfg(test)]
pub(crate) use cpu::{forcing, ISAS};
pub(crate) use cpu::{isa, wide_vectors, Isa};
pub(crate) use real::{Lane, Real, BLOCK};
