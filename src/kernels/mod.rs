//! What exists for speed, behind one door.

pub(crate) mod memory;
