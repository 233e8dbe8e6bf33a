//! Test helpers for files, shared by both crates' integration tests (the
//! command-line tests include this file by path).

use std::path::PathBuf;

/// The shared data folder `../shared` beside the repository. Fails when it
/// is missing and CI=true; otherwise says why the test is skipped.
pub fn shared(rel: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    let path = root.join(rel);
    if path.exists() {
        return Some(path);
    }
    let msg = format!("{} is missing: this test needs ../shared beside the repository", path.display());
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}");
    }
    eprintln!("SKIPPED: {msg}");
    None
}

/// The RGB pixels of an EXR file, top row first (read with the `exr` crate,
/// independently of Luxel's own loaders).
pub fn read_exr(path: &std::path::Path) -> Vec<[f32; 3]> {
    exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    .layer_data
    .channel_data
    .pixels
    .1
}
