//! Rasterisation: triangles to fragments, the way OpenGL does it.
//!
//! | stage | module |
//! |---|---|
//! | clip space → window, snapping, triangle set-up, coverage rules | [`setup`] |
//! | near/far and guard-band clipping | [`clip`] |
//! | binning into tiles, visibility, fragment groups, MSAA resolve | [`tiles`] |
//! | the lecture's GLSL shaders, exactly | [`gl_exact`] |
//! | a scene's surfaces as triangles | [`tessellate`] |
//! | shadows for directional and spot lights | [`shadow_map`] |
//! | `--integrator raster`: flat, Gouraud and Phong shading of a scene | [`pipeline`] |
//! | the hot loops compiled for AVX2 too, chosen at run time | [`simd`] |

pub mod clip;
pub mod gl_exact;
pub mod pipeline;
pub mod setup;
pub mod shadow_map;
pub mod simd;
pub mod tessellate;
pub mod tiles;
