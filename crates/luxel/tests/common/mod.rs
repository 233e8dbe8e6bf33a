//! Helpers shared by the integration tests.
#![allow(dead_code)]

use luxel::film::Film;
use luxel::render::{render, RenderOptions};
use luxel::scene::{parse, Scene, SourceFormat};
use std::path::PathBuf;

/// A scene from TOML text; panics with the scene errors if it is invalid.
pub fn scene(toml: &str) -> Scene {
    parse(toml, "test.toml", SourceFormat::Toml).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders on `threads` threads (all cores when `None`).
pub fn render_with(scene: &Scene, threads: Option<usize>) -> Film {
    render(scene, &RenderOptions { threads, progress: None }).expect("render").0
}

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
