//! Textures: colours that vary over a surface, multiplying a material's
//! `ambient`, `diffuse` or `specular` colour (as glTF multiplies its factors).
//!
//! | key (in `[materials.NAME]`) | value |
//! |---|---|
//! | `diffuse_texture`, `specular_texture`, `ambient_texture` | `"file.png"` (PNG, JPEG or EXR), or `{ file = "…", wrap = "repeat" \| "clamp", srgb = true }`, or `{ checker = [colour, colour], scale = 8, space = "uv" \| "world" }` |
//!
//! Image files are found relative to the scene file; 8-bit images are
//! sRGB-decoded unless `srgb = false` (EXR is linear). Lookups are bilinear.
//! Texture coordinates: quads `(a, b)` along `edge_u`, `edge_v`; triangles
//! the barycentrics of `b` and `c`; spheres longitude–latitude; planes metres
//! along two directions in the plane; boxes each face's two axes; meshes their
//! own. `(0, 0)` is the image's bottom-left corner (OpenGL's convention;
//! glTF's top-left origin is flipped on import).
//!
//! ```toml
//! [materials.floor]
//! diffuse = 1
//! diffuse_texture = { checker = ["#e0e0e0", "#202020"], scale = 1, space = "world" }
//! ```

mod checker;
mod image;

pub use checker::{Checker, CheckerSpace};
pub use image::{ImageTexture, Wrap, MAX_TEXELS};

use crate::color::Color;
use crate::math::Vec3;

/// A texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// An image, bilinearly filtered.
    Image(ImageTexture),
    /// A procedural checkerboard.
    Checker(Checker),
}

impl Texture {
    /// The colour at texture coordinates `uv` and world point `p`.
    #[inline]
    #[must_use]
    pub fn eval(&self, uv: [f64; 2], p: Vec3) -> Color {
        match self {
            Texture::Image(t) => t.eval(uv),
            Texture::Checker(c) => c.eval(uv, p),
        }
    }
}
