//! Integrators: how the light arriving along a camera ray is computed.
//!
//! | `integrator` | model | module |
//! |--------------|-------|--------|
//! | `"phong"`    | the lecture's local model, ambient + Σ (diffuse + specular), shadow rays | [`phong`] |
//! | `"whitted"`  | Phong plus recursive mirror reflection and refraction (Snell, Fresnel) | [`whitted`] |
//! | `"path"`     | the rendering equation by Monte Carlo path tracing (NEE + MIS) | [`path`] (the estimator, traced one path at a time); [`wavefront`] traces a row's paths together in streams; [`packet`] the scenes it covers eight samples at a time; [`VertexNumbers`] the random numbers of a vertex, which both samplers follow |

pub mod packet;
#[cfg(target_arch = "x86_64")]
mod packet_avx512;
pub mod path;
pub mod phong;
mod vertex_numbers;
pub mod wavefront;
pub mod whitted;

use crate::color::Color;
use crate::math::Ray;
use crate::scene::{IntegratorKind, Scene};

pub use crate::job::RayCount;
pub use vertex_numbers::VertexNumbers;

/// The radiance arriving at the camera along `ray`, by the scene's
/// integrator; `rng` serves the integrators that make random choices.
#[inline]
#[must_use]
pub fn radiance(kind: IntegratorKind, scene: &Scene, ray: &Ray, rays: &mut RayCount, rng: &mut crate::sampling::Sampler) -> Color {
    match kind {
        // Per-pixel tools (explain, components) see the rasteriser's
        // lighting as the `phong` model it evaluates.
        IntegratorKind::Phong | IntegratorKind::Raster => phong::radiance(scene, ray, rays),
        IntegratorKind::Whitted => whitted::radiance(scene, ray, rays),
        IntegratorKind::Path => path::radiance(scene, ray, rays, rng),
    }
}
