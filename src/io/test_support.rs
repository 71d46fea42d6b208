//! Test helpers shared by the loader's unit tests: where the shared corpus is.

use std::path::PathBuf;

/// The shared corpus (`../shared/corpus`), or `None` (the caller skips) when it is absent.
/// Absent on CI (`CI=true`) is a failure: the corpus tests must run there.
pub fn corpus_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/corpus"));
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "corpus folder {} is missing on CI",
        dir.display()
    );
    eprintln!("skip: corpus folder {} is absent", dir.display());
    None
}

/// The `.gltf` files of the corpus, sorted.
pub fn corpus_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("corpus folder is readable")
        .map(|e| e.expect("corpus entry").path())
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("gltf"))
        .collect();
    files.sort();
    files
}
