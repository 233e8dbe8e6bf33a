//! Rasterisation: triangles to fragments, the way OpenGL does it.

pub mod gl_exact;
