//! Rasterisation: triangles to fragments, the way OpenGL does it.
//!
//! | stage | module |
//! |---|---|
//! | clip space → window, snapping, triangle set-up, coverage rules | [`setup`] |
//! | near/far and guard-band clipping | [`clip`] |
//! | binning into tiles, visibility, fragment groups, MSAA resolve | [`tiles`] |
//! | the lecture's GLSL shaders, exactly | [`gl_exact`] |
//! | lecture.frag for a row group of a few triangles, in AVX2 intrinsics | `lecture_avx2` |
//! | a scene's surfaces as triangles | [`tessellate`] |
//! | shadows for directional and spot lights | [`shadow_map`] |
//! | `--integrator raster`: flat, Gouraud and Phong shading of a scene | [`pipeline`] |
//! | the hot loops compiled for AVX2 too, chosen at run time | [`crate::simd`] |

pub mod clip;
pub mod gl_exact;
#[cfg(target_arch = "x86_64")]
mod lecture_avx2;
pub mod pipeline;
pub mod setup;
pub mod shadow_map;
pub mod tessellate;
pub mod tiles;
