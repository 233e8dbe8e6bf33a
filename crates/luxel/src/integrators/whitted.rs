//! The `whitted` integrator (Whitted 1980): the Phong local term, plus
//! light from the mirror direction and through the surface, traced
//! recursively.
//!
//! ```text
//! L = local + kr · L(reflect(d, n)) + kt · L(refract(d, n, η))
//! ```
//!
//! - With `fresnel = false`: `kr = reflectivity`, `kt = transmission`.
//! - With `fresnel = true`: `kr = F`, `kt = (1 − F) · transmission` — `F`
//!   from the dielectric Fresnel equations ([`crate::materials::fresnel`]),
//!   so on a clear (`transmission = 1`) surface `kr + kt = 1`; an opaque one
//!   (`transmission = 0`) only reflects `F`.
//! - Refraction follows Snell's law with `ior` inside and 1 outside (the
//!   side is the geometric normal's); beyond the critical angle the light is
//!   totally reflected (its `kt` joins `kr`).
//! - Inside a medium with `absorption` σ, light fades as `exp(−σ·distance)`
//!   (Beer–Lambert).
//! - Paths stop after `[render] max_depth` surfaces (default 8; 1 = only
//!   the local term of what the camera sees).
//! - Shadow rays pass through transmissive surfaces, tinted by their
//!   `transmission`, unless `[render] transmissive_shadows = false`.

use super::phong::{shade, ShadingPoint, Shadows};
use super::RayCount;
use crate::color::Color;
use crate::materials::fresnel;
use crate::math::{reflect, refract, surface_epsilon, Ray};
use crate::scene::Scene;

/// The radiance the `whitted` integrator assigns to `ray`.
#[must_use]
pub fn radiance(scene: &Scene, ray: &Ray, rays: &mut RayCount) -> Color {
    trace(scene, ray, 1, None, rays)
}

/// The mirror and transmission weights at a surface, and whether the
/// refracted direction exists; exposed for tests of the split.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    /// Weight of the reflected ray.
    pub kr: Color,
    /// Weight of the refracted ray (zero on total internal reflection).
    pub kt: Color,
}

/// The reflection/refraction split for a ray with unit direction `d`
/// meeting a surface of `material` with unit normal `n` (facing against
/// `d`), going from index `eta_i` into `eta_t`.
#[must_use]
pub fn split(material: &crate::materials::Material, cos_i: f64, eta_i: f64, eta_t: f64) -> Split {
    let total_internal = eta_i > eta_t && (eta_i / eta_t) * (1.0 - cos_i * cos_i).max(0.0).sqrt() >= 1.0;
    if material.fresnel {
        let f = fresnel::dielectric(cos_i, eta_i, eta_t);
        let kt = if material.transmission == Color::ZERO { Color::ZERO } else { material.transmission * (1.0 - f) };
        Split { kr: Color::splat(f), kt }
    } else if total_internal {
        Split { kr: material.reflectivity + material.transmission, kt: Color::ZERO }
    } else {
        Split { kr: material.reflectivity, kt: material.transmission }
    }
}

fn trace(scene: &Scene, ray: &Ray, depth: u32, inside: Option<Color>, rays: &mut RayCount) -> Color {
    rays.camera_and_bounce += 1;
    let Some(hit) = scene.intersect(ray, 0.0, f64::INFINITY) else {
        return scene.escaped(ray.dir);
    };
    // Light crossing a medium fades on the way (Beer–Lambert).
    let fade = inside.map_or(Color::ONE, |sigma| (-sigma * hit.t).exp());
    let material = &scene.materials[scene.objects[hit.object].material];
    let point = ShadingPoint::new(hit, ray, material, scene);
    let shadows = if scene.render.transmissive_shadows { Shadows::Transmissive } else { Shadows::Opaque };
    let mut color = shade(scene, &point, material, shadows, rays, |_| {});
    if depth >= scene.render.max_depth || !material.is_specular() {
        return color * fade;
    }
    let d = ray.dir.normalize();
    // The normal on the side the ray comes from; entering when it meets the outside.
    let entering = hit.front_face;
    let n = if hit.shading_normal.dot(d) < 0.0 { hit.shading_normal } else { -hit.shading_normal };
    let ng = if hit.normal.dot(d) < 0.0 { hit.normal } else { -hit.normal };
    let (eta_i, eta_t) = if entering { (1.0, material.ior) } else { (material.ior, 1.0) };
    let cos_i = -n.dot(d);
    let w = split(material, cos_i, eta_i, eta_t);
    let eps = surface_epsilon(hit.point);
    let refracted = if w.kt == Color::ZERO { None } else { refract(d, n, eta_i / eta_t) };
    // Total internal reflection the Fresnel-free split did not foresee (shading normals).
    let kr = if refracted.is_none() { w.kr + w.kt } else { w.kr };
    if kr != Color::ZERO {
        let r = Ray::new(hit.point + ng * eps, reflect(d, n)).leaving(hit.prim);
        color += kr * trace(scene, &r, depth + 1, inside, rays);
    }
    if let Some(t) = refracted {
        let next_inside = if entering && material.absorption != Color::ZERO { Some(material.absorption) } else { None };
        let r = Ray::new(hit.point - ng * eps, t).leaving(hit.prim);
        color += w.kt * trace(scene, &r, depth + 1, next_inside, rays);
    }
    color * fade
}
