//! Typed, bounds-checked accessor decoding (floats, normalized integers, sparse).
//!
//! PHASE-0 SCAFFOLD: being written.
