//! The `gltf-resample` command line.
fn main() {}
