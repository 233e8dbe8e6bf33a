//! The rasteriser's `[render]` settings: scene data, read by the scene
//! reader and used by [`crate::raster::pipeline`].

/// Where lighting is evaluated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shading {
    /// Once per face.
    Flat,
    /// Once per vertex, colours interpolated.
    Gouraud,
    /// Once per fragment, normals interpolated.
    #[default]
    Phong,
}

impl Shading {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
    }
}

/// The rasteriser's `[render]` settings.
///
/// | key | type | default |
/// |---|---|---|
/// | `shading` | `"flat"`, `"gouraud"` or `"phong"` | `"phong"` |
/// | `shadow_maps` | boolean | `false` |
/// | `shadow_map_size` | 16 to 16384 pixels | `2048` |
/// | `msaa` | 1 or 4 samples per pixel | `1` |
/// | `glsl_exact` | boolean | `false` |
/// | `sphere_stacks` | 2 to 4096 | `64` |
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RasterSettings {
    /// Where lighting is evaluated.
    pub shading: Shading,
    /// Shadow maps for directional and spot lights.
    pub shadow_maps: bool,
    /// Shadow map side in pixels.
    pub shadow_map_size: u32,
    /// Coverage samples per pixel (1 or 4).
    pub msaa: u32,
    /// Run the lecture's GLSL shaders exactly (see [`crate::raster::gl_exact`]).
    pub glsl_exact: bool,
    /// Stacks of tessellated spheres (slices are twice as many).
    pub sphere_stacks: u32,
}

impl Default for RasterSettings {
    fn default() -> Self {
        Self { shading: Shading::Phong, shadow_maps: false, shadow_map_size: 2048, msaa: 1, glsl_exact: false, sphere_stacks: 64 }
    }
}

