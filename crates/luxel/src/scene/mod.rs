//! The in-memory scene, and the scene file that describes it.
//!
//! A scene file (TOML, or the same structure as JSON) has five parts:
//! `[render]` settings, a `[camera]`, named `[materials.NAME]`,
//! `[[objects]]` and `[[lights]]`. docs/scene-format.md documents every
//! key; [`load`] reads a file and [`parse`] a string.

mod builtin;
mod diagnostic;
mod document;
mod json;
mod reader;
mod value;

pub use builtin::{default_scene, DEFAULT_SCENE_TOML};
pub use diagnostic::{Diagnostic, SceneError};
pub use document::Document;
pub use reader::{check_image_size, format_of, load, parse, SourceFormat, MAX_PIXELS, MAX_SIDE, MAX_SPP};

use crate::camera::Camera;
use crate::color::Color;
use crate::film::{PixelFilter, Tonemap};
use crate::geometry::{Hit, Object};
use crate::lights::{Light, LightKind};
use crate::materials::Material;
use crate::math::{surface_epsilon, Ray, Vec3};

/// Which integrator computes the light reaching the eye.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// The lecture's local Phong model with shadow rays.
    #[default]
    Phong,
}

impl IntegratorKind {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Phong => "phong",
        }
    }
}

/// The `[render]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Seed of every random decision.
    pub seed: u64,
    /// The integrator.
    pub integrator: IntegratorKind,
    /// Radiance seen where a ray escapes.
    pub background: Color,
    /// Pixel reconstruction filter.
    pub filter: PixelFilter,
    /// Exposure in stops (PNG output).
    pub exposure: f64,
    /// Tone map (PNG output).
    pub tonemap: Tonemap,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            spp: 1,
            seed: 0,
            integrator: IntegratorKind::Phong,
            background: Color::ZERO,
            filter: PixelFilter::Box,
            exposure: 0.0,
            tonemap: Tonemap::Clamp,
        }
    }
}

/// Everything needed to render one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Where the scene came from (file name or `<built-in>`).
    pub source: String,
    /// The `[render]` settings.
    pub render: RenderSettings,
    /// The camera.
    pub camera: Camera,
    /// Materials, in file order; objects refer to them by index.
    pub materials: Vec<Material>,
    /// Objects, in file order.
    pub objects: Vec<Object>,
    /// Lights, in file order.
    pub lights: Vec<Light>,
}

impl Scene {
    /// The nearest surface hit by `ray` with `t_min < t < t_max`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut closest = t_max;
        let mut best = None;
        for (i, object) in self.objects.iter().enumerate() {
            if let Some(hit) = object.intersect(ray, t_min, closest, i) {
                closest = hit.t;
                best = Some(hit);
            }
        }
        best
    }

    /// The first object found between `from` (a surface point with
    /// geometric normal `normal`) and the point `distance` away along the
    /// unit vector `l`, if any: an any-hit shadow query.
    #[inline]
    #[must_use]
    pub fn occluder(&self, from: Vec3, normal: Vec3, l: Vec3, distance: f64) -> Option<usize> {
        let eps = surface_epsilon(from);
        // Leave the surface on the side the light is on.
        let origin = from + normal * (eps * normal.dot(l).signum());
        let ray = Ray::new(origin, l);
        let t_max = if distance.is_finite() { distance * (1.0 - 1e-9) - eps } else { f64::INFINITY };
        self.objects.iter().enumerate().find_map(|(i, o)| o.intersect(&ray, 0.0, t_max, i).map(|_| i))
    }

    /// The total ambient light `Σ color × intensity` of the ambient lights.
    #[must_use]
    pub fn ambient_light(&self) -> Color {
        self.lights
            .iter()
            .filter(|l| matches!(l.kind, LightKind::Ambient(_)))
            .map(Light::strength)
            .sum()
    }
}
