//! Helpers shared by the integration tests.
#![allow(dead_code)]

use luxel::film::Film;
use luxel::render::{render, RenderOptions};
use luxel::scene::{parse, Scene, SourceFormat};

/// A scene from TOML text; panics with the scene errors if it is invalid.
pub fn scene(toml: &str) -> Scene {
    parse(toml, "test.toml", SourceFormat::Toml).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders on `threads` threads (all cores when `None`).
pub fn render_with(scene: &Scene, threads: Option<usize>) -> Film {
    render(scene, &RenderOptions { threads, ..RenderOptions::default() }).expect("render").0
}

// `../shared` and the EXR reader, also used by the command-line tests.
mod files;
#[allow(unused_imports)]
pub use files::{read_exr, shared};
