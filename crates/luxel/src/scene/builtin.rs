//! The built-in scene that `luxel render` draws when given no file: the
//! lecture's picture of three identical teal spheres with shininess 2, 16
//! and 64, under an ambient, a directional, a point and a spot light.

use super::{parse, Scene, SourceFormat};

/// The text of `scenes/default.toml`, embedded in the binary.
pub const DEFAULT_SCENE_TOML: &str = include_str!("../../../../scenes/default.toml");

/// The built-in scene.
///
/// # Panics
/// Never: the embedded file is checked by the test suite.
#[must_use]
pub fn default_scene() -> Scene {
    parse(DEFAULT_SCENE_TOML, "<built-in scene>", SourceFormat::Toml).expect("the built-in scene is valid")
}
