//! Integrators: how the light arriving along a camera ray is computed.
//!
//! | `integrator` | model | module |
//! |--------------|-------|--------|
//! | `"phong"`    | the lecture's local model, ambient + Σ (diffuse + specular), shadow rays | [`phong`] |
//! | `"whitted"`  | Phong plus recursive mirror reflection and refraction (Snell, Fresnel) | [`whitted`] |
//! | `"path"`     | the rendering equation by Monte Carlo path tracing (NEE + MIS) | [`path`]; [`packet`] traces the scenes it covers eight samples at a time |

pub mod packet;
#[cfg(target_arch = "x86_64")]
mod packet_avx512;
pub mod path;
pub mod phong;
pub mod whitted;

use crate::color::Color;
use crate::math::Ray;
use crate::scene::{IntegratorKind, Scene};

/// Counters an integrator keeps while it works.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCount {
    /// Rays traced from the camera and on from each surface (reflected,
    /// refracted and path-bounce rays).
    pub camera_and_bounce: u64,
    /// Shadow rays traced.
    pub shadow: u64,
    /// Samples dropped because they were NaN or infinite.
    pub discarded: u64,
}

impl RayCount {
    /// All rays.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.camera_and_bounce + self.shadow
    }

    /// Adds another count to this one.
    pub fn add(&mut self, other: RayCount) {
        self.camera_and_bounce += other.camera_and_bounce;
        self.shadow += other.shadow;
        self.discarded += other.discarded;
    }
}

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
