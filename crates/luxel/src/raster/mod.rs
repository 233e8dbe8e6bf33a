//! Rasterisation: triangles to fragments, the way OpenGL does it.
//!
//! | stage | module |
//! |---|---|
//! | clip space → window, snapping, triangle set-up, coverage rules | [`setup`] |
//! | near/far and guard-band clipping | [`clip`] |
//! | binning into tiles, visibility, fragment groups, MSAA resolve | [`tiles`] |
//! | the lecture's GLSL shaders, exactly | [`gl_exact`] |

pub mod clip;
pub mod gl_exact;
pub mod setup;
pub mod tiles;
