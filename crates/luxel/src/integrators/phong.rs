//! The `phong` integrator: the lecture's Phong reflection model at the
//! first surface a camera ray meets, with a shadow ray to every light that
//! has a position or direction.
//!
//! ```text
//! colour = emission + ka·Ia + Σ_lights [ kd·I·max(0, n·l) + ks·I·max(0, v·r)^α ]
//! ```
//!
//! - `emission` is the material's own light (zero unless it says so).
//! - `Ia` is the sum of the ambient lights (`color × intensity`).
//! - `I` is the light's `color × intensity × falloff × cone`.
//! - `n` is the unit surface normal, turned toward the viewer on two-sided
//!   materials; `l` points to the light; `v` to the eye; `r = reflect(−l, n)`
//!   (GLSL); Blinn-Phong uses `n·h` with `h = normalize(l + v)` instead of `v·r`.
//! - A light contributes only where `n·l > 0` and its shadow ray reaches it.
//!
//! Where the ray escapes, the result is `[render] background`.

use super::RayCount;
use crate::color::Color;
use crate::geometry::Hit;
use crate::lights::Incident;
use crate::materials::{Material, Reflection};
use crate::math::{Ray, Vec3};
use crate::scene::Scene;

/// One light's share of the colour at a surface point — every quantity the
/// lecture names, for explaining a pixel as well as computing it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerm {
    /// Index in [`Scene::lights`].
    pub light: usize,
    /// Direction, distance, falloff, cone and `I`.
    pub incident: Incident,
    /// The object blocking the shadow ray, if any.
    pub occluder: Option<usize>,
    /// `n·l`, the lobe axis and its cosine.
    pub reflection: Reflection,
    /// `kd·I·max(0, n·l)` (zero when gated off).
    pub diffuse: Color,
    /// `ks·I·max(0, v·r)^α` (zero when gated off).
    pub specular: Color,
}

/// The shading frame of a hit: the lecture's `n` and `v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingPoint {
    /// The hit.
    pub hit: Hit,
    /// Unit normal used for shading.
    pub n: Vec3,
    /// Unit vector toward the viewer.
    pub v: Vec3,
}

impl ShadingPoint {
    /// The frame for `hit` seen along `ray` with `material`: two-sided
    /// materials turn `n` toward the viewer.
    #[inline]
    #[must_use]
    pub fn new(hit: Hit, ray: &Ray, material: &Material) -> Self {
        let v = -ray.dir.normalize();
        let n = if material.two_sided && !hit.front_face { -hit.shading_normal } else { hit.shading_normal };
        Self { hit, n, v }
    }
}

/// The radiance the `phong` integrator assigns to `ray`.
#[inline]
#[must_use]
pub fn radiance(scene: &Scene, ray: &Ray, rays: &mut RayCount) -> Color {
    rays.primary += 1;
    match scene.intersect(ray, 0.0, f64::INFINITY) {
        None => scene.render.background,
        Some(hit) => {
            let material = &scene.materials[scene.objects[hit.object].material];
            let point = ShadingPoint::new(hit, ray, material);
            shade(scene, &point, material, rays, |_| {})
        }
    }
}

/// The ambient term `ka·Ia`.
#[inline]
#[must_use]
pub fn ambient_term(scene: &Scene, material: &Material) -> Color {
    material.ambient * scene.ambient_light()
}

/// The colour at a shading point: emission, the ambient term and every light's
/// term, each of which is also handed to `visit` (for `luxel explain`).
#[inline]
pub fn shade(
    scene: &Scene,
    point: &ShadingPoint,
    material: &Material,
    rays: &mut RayCount,
    mut visit: impl FnMut(&LightTerm),
) -> Color {
    let mut color = material.emission + ambient_term(scene, material);
    for (index, light) in scene.lights.iter().enumerate() {
        let Some(incident) = light.incident(point.hit.point) else { continue };
        let reflection = material.reflection(point.n, incident.l, point.v);
        let lit = reflection.n_dot_l > 0.0 && incident.intensity != Color::ZERO;
        let occluder = if lit && light.shadows {
            rays.shadow += 1;
            scene.occluder(point.hit.point, point.hit.normal, incident.l, incident.distance)
        } else {
            None
        };
        let (diffuse, specular) = if lit && occluder.is_none() {
            (
                material.diffuse * incident.intensity * reflection.n_dot_l,
                material.specular * incident.intensity * reflection.specular_factor,
            )
        } else {
            (Color::ZERO, Color::ZERO)
        };
        color += diffuse + specular;
        visit(&LightTerm { light: index, incident, occluder, reflection, diffuse, specular });
    }
    color
}
