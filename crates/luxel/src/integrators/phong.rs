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
use crate::materials::{Material, Reflection, SurfaceColors};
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
    /// The first object on the shadow ray, if any.
    pub occluder: Option<usize>,
    /// How much of the light gets through to the point: 1 unblocked, 0
    /// blocked, between for transmissive occluders (`whitted`).
    pub visibility: Color,
    /// `n·l`, the lobe axis and its cosine.
    pub reflection: Reflection,
    /// `kd·I·max(0, n·l)` (zero when gated off).
    pub diffuse: Color,
    /// `ks·I·max(0, v·r)^α` (zero when gated off).
    pub specular: Color,
}

/// The shading frame of a hit: the lecture's `n` and `v`, and the
/// material's colours there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingPoint {
    /// The hit.
    pub hit: Hit,
    /// Unit normal used for shading.
    pub n: Vec3,
    /// Unit vector toward the viewer.
    pub v: Vec3,
    /// `ka`, `kd`, `ks` at the point (textures applied).
    pub colors: SurfaceColors,
    /// The instant of the ray that found it (where moving lights and occluders are).
    pub time: f64,
}

impl ShadingPoint {
    /// The frame for `hit` seen along `ray` with `material`: two-sided
    /// materials turn `n` toward the viewer.
    #[inline]
    #[must_use]
    pub fn new(hit: Hit, ray: &Ray, material: &Material, scene: &Scene) -> Self {
        let v = -ray.dir.normalize();
        let n = if material.two_sided && !hit.front_face { -hit.shading_normal } else { hit.shading_normal };
        Self { hit, n, v, colors: material.local_colors_at(&scene.textures, hit.uv, hit.point), time: ray.time }
    }
}

/// How much of a light reaches a shading point: the lecture's shadow rays
/// ([`Shadows`]) or, in the rasteriser, shadow maps. `shade` is generic over
/// it, so the local model never names a renderer above it.
pub trait Visibility {
    /// The first occluder, where one is known, and the fraction of light
    /// `light` (its index in `Scene::lights`) arriving along `incident` that
    /// reaches `point` (1 unblocked, 0 blocked, between for transmissive
    /// occluders).
    fn visibility(&self, scene: &Scene, point: &ShadingPoint, light: usize, incident: &Incident, rays: &mut RayCount) -> (Option<usize>, Color);
}

/// Shadow rays, or none.
#[derive(Clone, Copy, Debug)]
pub enum Shadows {
    /// A shadow ray; anything blocks the light (the lecture's model).
    Opaque,
    /// A shadow ray; transmissive surfaces let their `transmission` through.
    Transmissive,
    /// No shadows: every light reaches every point that faces it.
    Off,
}

impl Visibility for Shadows {
    #[inline]
    fn visibility(&self, scene: &Scene, point: &ShadingPoint, _light: usize, incident: &Incident, rays: &mut RayCount) -> (Option<usize>, Color) {
        match self {
            Shadows::Opaque => {
                rays.shadow += 1;
                let o = scene.occluder_at(&point.hit, incident.l, incident.distance, point.time);
                (o, if o.is_some() { Color::ZERO } else { Color::ONE })
            }
            Shadows::Transmissive => scene.transmittance(&point.hit, incident.l, incident.distance, point.time, rays),
            Shadows::Off => (None, Color::ONE),
        }
    }
}

/// The radiance the `phong` integrator assigns to `ray`.
#[inline]
#[must_use]
pub fn radiance(scene: &Scene, ray: &Ray, rays: &mut RayCount) -> Color {
    match first_hit(scene, ray, rays) {
        FirstHit::Escaped(c) => c,
        FirstHit::Surface(point, material) => shade(scene, &point, material, Shadows::Opaque, rays, |_| {}),
    }
}

/// What a ray meets first, as the `phong` integrator sees it and the tools
/// that take its picture apart (explain, components) see it too.
// Returned and matched at once, never stored: no box for the large variant.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug)]
pub enum FirstHit<'s> {
    /// The nearest surface: its shading frame and material.
    Surface(ShadingPoint, &'s Material),
    /// Nothing: the radiance where the ray escapes ([`Scene::escaped`]:
    /// the background and the environment maps).
    Escaped(Color),
}

/// The first thing `ray` meets (counted as one camera ray).
#[inline]
#[must_use]
pub fn first_hit<'s>(scene: &'s Scene, ray: &Ray, rays: &mut RayCount) -> FirstHit<'s> {
    rays.camera_and_bounce += 1;
    match scene.intersect(ray, 0.0, f64::INFINITY) {
        None => FirstHit::Escaped(scene.escaped(ray.dir)),
        Some(hit) => {
            let material = &scene.materials[scene.objects[hit.object].material];
            FirstHit::Surface(ShadingPoint::new(hit, ray, material, scene), material)
        }
    }
}

/// The ambient term `ka·Ia`.
#[inline]
#[must_use]
pub fn ambient_term(scene: &Scene, ka: Color) -> Color {
    ka * scene.ambient_light()
}

/// The colour at a shading point: emission, the ambient term and every light's
/// term, each of which is also handed to `visit` (for `luxel explain`).
#[inline]
pub fn shade(
    scene: &Scene,
    point: &ShadingPoint,
    material: &Material,
    shadows: impl Visibility,
    rays: &mut RayCount,
    mut visit: impl FnMut(&LightTerm),
) -> Color {
    let c = &point.colors;
    let mut color = material.emission + ambient_term(scene, c.ka);
    for (index, light) in scene.lights.iter().enumerate() {
        let Some(incident) = light.incident_at(point.hit.point, point.time) else { continue };
        let reflection = material.reflection(point.n, incident.l, point.v);
        let lit = reflection.n_dot_l > 0.0 && incident.intensity != Color::ZERO;
        let (occluder, visibility) = if lit && light.shadows {
            shadows.visibility(scene, point, index, &incident, rays)
        } else {
            (None, if lit { Color::ONE } else { Color::ZERO })
        };
        let (diffuse, specular) = if lit && visibility != Color::ZERO {
            let i = incident.intensity * visibility;
            (c.kd * i * reflection.n_dot_l, c.ks * i * reflection.specular_factor)
        } else {
            (Color::ZERO, Color::ZERO)
        };
        color += diffuse + specular;
        visit(&LightTerm { light: index, incident, occluder, visibility, reflection, diffuse, specular });
    }
    color
}
