//! The `path` integrator: the rendering equation
//! `L_o = L_e + ∫ f_r L_i cos θ_i dω_i` solved by Monte Carlo path tracing.
//!
//! - Next-event estimation at every vertex with a smooth lobe: each point,
//!   spot and directional light (delta lights: light sampling only), each
//!   area light (sampled by area or solid angle), the uniform environment
//!   (`background` + the ambient lights, a radiance that objects occlude;
//!   cosine-sampled) and each environment map (luminance importance sampling).
//! - Multiple importance sampling with the power heuristic between BSDF and
//!   light sampling for area lights and the environment.
//! - Russian roulette after `[render] rr_depth` vertices (default 5).
//! - `[render] max_depth` counts as Mitsuba counts it: 1 = only emitters seen
//!   directly, 2 = direct lighting, … (default 8).
//! - A sample that is NaN or infinite never reaches the film: it is dropped
//!   and counted (`RayCount::discarded`).
//!
//! Materials become BSDFs as [`crate::materials::bsdf`] describes; point
//! and spot intensities are radiometric (W/sr, irradiance I/d²).
//!
//! One estimator for both bases ([`crate::spectrum::Basis`]): RGB, or the
//! four wavelengths of a spectral render (`[render] spectral = true`),
//! where every RGB input is upsampled at the path's wavelengths and a
//! dispersive refraction leaves only the hero wavelength to go on.

use super::RayCount;
use crate::color::Color;
use crate::geometry::Hit;
use crate::lights::LightKind;
use crate::materials::bsdf::{Bsdf, LobeColors};
use crate::math::{surface_epsilon, Ray, Vec3};
use crate::sampling::{cosine_hemisphere, power_heuristic, Frame, Sampler};
use crate::scene::Scene;
use crate::spectrum::{Basis, Channels, Rgb, SampledSpectrum, SampledWavelengths};
use std::f64::consts::FRAC_1_PI;

/// The radiance (linear RGB) arriving along a camera `ray`.
#[must_use]
pub fn radiance(scene: &Scene, ray: &Ray, rays: &mut RayCount, rng: &mut Sampler) -> Color {
    estimate(scene, ray, rays, rng, &Rgb)
}

/// The spectral radiance arriving along a camera `ray` at the four
/// wavelengths `wl` (`wl.to_rgb` makes it a colour).
#[must_use]
pub fn spectral_radiance(scene: &Scene, ray: &Ray, rays: &mut RayCount, rng: &mut Sampler, wl: &SampledWavelengths) -> SampledSpectrum {
    estimate(scene, ray, rays, rng, wl)
}

/// The path's radiance in `basis`, or 0 (counted as discarded) where it is
/// NaN or infinite.
fn estimate<B: Basis>(scene: &Scene, ray: &Ray, rays: &mut RayCount, rng: &mut Sampler, basis: &B) -> B::Value {
    let mut l = B::Value::ZERO;
    trace(scene, ray, rays, rng, basis, &mut l);
    if l.is_finite() {
        l
    } else {
        rays.discarded += 1;
        B::Value::ZERO
    }
}

/// Where a share of a path's radiance was emitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// `Scene::lights[i]` (a point, spot, directional light or environment map).
    Light(usize),
    /// The emitting object `Scene::objects[i]` (an area light).
    Emitter(usize),
    /// The uniform environment: `background` plus the ambient lights.
    Environment,
}

/// Whoever adds up the radiance of a path, share by share: the render
/// (a plain sum) or the component images (by term and by source). The
/// shares of one path add up to exactly what [`radiance`] returns for it.
pub trait Tally<C: Channels = Color> {
    /// Whether `add` uses its `source`, `bounce` and `diffuse` (the plain
    /// sum does not, and the shares are then not worked out).
    const PARTS: bool = true;

    /// Adds `c`, emitted by `source`, gathered `bounce` surfaces after the
    /// camera (0: seen along the camera ray; 1: direct light at the first
    /// surface; 2 and more: indirect light). `diffuse` is, per channel, the
    /// share of it that the first surface's Lambert lobe reflected (the rest
    /// its glossy and delta lobes; 0 at bounce 0).
    fn add(&mut self, c: C, source: Source, bounce: u32, diffuse: C);

    /// The surface the camera ray meets first (called only where `PARTS`).
    fn first_surface(&mut self, _hit: &Hit) {}
}

impl<C: Channels> Tally<C> for C {
    const PARTS: bool = false;

    #[inline(always)]
    fn add(&mut self, c: C, _: Source, _: u32, _: C) {
        *self += c;
    }
}

/// Where the previous bounce left from, for the MIS weight of what the next ray hits.
struct Previous {
    point: Vec3,
    normal: Vec3,
    pdf: f64,
    delta: bool,
}

/// Traces the path of a camera ray in `basis`, handing each share of its
/// radiance to `tally`.
pub fn trace<B: Basis, T: Tally<B::Value>>(scene: &Scene, camera_ray: &Ray, rays: &mut RayCount, rng: &mut Sampler, basis: &B, tally: &mut T) {
    let zero = B::Value::ZERO;
    let env = scene.environment_in(basis);
    let mut beta = B::Value::ONE;
    let mut ray = *camera_ray;
    let mut prev = Previous { point: ray.origin, normal: Vec3::ZERO, pdf: 0.0, delta: true };
    // The first surface's Lambert share of the path's throughput.
    let mut split = zero;
    // Whether a dispersive refraction has left only the hero wavelength.
    let mut hero_only = false;
    for depth in 1..=scene.render.max_depth {
        rays.camera_and_bounce += 1;
        let bounce = depth - 1;
        let Some(hit) = scene.intersect(&ray, 0.0, f64::INFINITY) else {
            let d = ray.dir.normalize();
            if env != zero {
                let w = if prev.delta { 1.0 } else { power_heuristic(prev.pdf, env_pdf(prev.normal, d)) };
                tally.add(beta * env * w, Source::Environment, bounce, split);
            }
            for (i, light) in scene.lights.iter().enumerate() {
                if let LightKind::Environment(map) = &light.kind {
                    let w = if prev.delta { 1.0 } else { power_heuristic(prev.pdf, map.pdf(d)) };
                    tally.add(beta * basis.illuminant(light.strength() * map.radiance(d)) * w, Source::Light(i), bounce, split);
                }
            }
            break;
        };
        if T::PARTS && depth == 1 {
            tally.first_surface(&hit);
        }
        let material = &scene.materials[scene.objects[hit.object].material];
        let wo = -ray.dir.normalize();
        // Light the surface gives off toward the path.
        if material.emission != Color::ZERO && (material.two_sided_emission || hit.normal.dot(wo) > 0.0) {
            let w = match (prev.delta, scene.emitter_of(hit.object)) {
                (false, Some(e)) => power_heuristic(prev.pdf, e.pdf(prev.point, hit.point, hit.normal, ray.time)),
                _ => 1.0,
            };
            tally.add(beta * basis.illuminant(material.emission) * w, Source::Emitter(hit.object), bounce, split);
        }
        if depth == scene.render.max_depth {
            break;
        }
        let colors = material.colors_at(&scene.textures, hit.uv, hit.point);
        let n = if hit.shading_normal.dot(wo) < 0.0 { -hit.shading_normal } else { hit.shading_normal };
        let lobes = LobeColors {
            kd: basis.reflectance(colors.kd),
            ks: basis.reflectance(colors.ks),
            reflectivity: basis.reflectance(material.reflectivity),
            transmission: basis.reflectance(material.transmission),
        };
        let bsdf = Bsdf::from_lobes(material, lobes, basis.ior(material.ior, material.dispersion.as_ref()), n, hit.front_face);
        if bsdf.is_black() {
            break;
        }
        let first = depth == 1;
        if bsdf.has_smooth() {
            let vertex = Vertex { bsdf: &bsdf, hit: &hit, n, wo, beta, bounce: depth, time: ray.time, split: if first { None } else { Some(split) } };
            direct(scene, basis, &vertex, env, rays, rng, tally);
        }
        let Some(s) = bsdf.sample(wo, rng.next_f64(), rng.next_f64(), rng.next_f64()) else { break };
        if s.weight == zero {
            break;
        }
        if first && T::PARTS {
            split = if s.delta { zero } else { bsdf.diffuse_share(wo, s.wi) };
        }
        beta *= s.weight;
        if s.dispersed && !hero_only {
            beta = basis.hero_only(beta);
            hero_only = true;
        }
        // Russian roulette: end dim paths, reweighting the survivors.
        if depth >= scene.render.rr_depth {
            let q = (1.0 - beta.max_element()).max(0.05);
            if rng.next_f64() < q {
                break;
            }
            beta /= 1.0 - q;
        }
        let side = if hit.normal.dot(s.wi) > 0.0 { hit.normal } else { -hit.normal };
        prev = Previous { point: hit.point, normal: n, pdf: s.pdf, delta: s.delta };
        ray = Ray::new(hit.point + side * surface_epsilon(hit.point), s.wi).at_time(ray.time);
    }
}

/// A path's surface vertex, as next-event estimation needs it.
struct Vertex<'a, C> {
    bsdf: &'a Bsdf<C>,
    hit: &'a Hit,
    /// The shading normal, on the side of `wo`.
    n: Vec3,
    wo: Vec3,
    /// The path's throughput up to here.
    beta: C,
    /// Surfaces from the camera (1: the first).
    bounce: u32,
    /// The path's instant.
    time: f64,
    /// The first surface's Lambert share of `beta`; `None` at the first
    /// surface itself, where each light's share is this BSDF's own.
    split: Option<C>,
}

impl<C: Channels> Vertex<'_, C> {
    /// Hands `f · x` (f the BSDF toward `wi`) to the tally.
    #[inline]
    fn add<T: Tally<C>>(&self, tally: &mut T, f: C, x: C, wi: Vec3, source: Source) {
        let split = match self.split {
            Some(split) => split,
            None if T::PARTS => self.bsdf.diffuse_share(self.wo, wi),
            None => C::ZERO,
        };
        tally.add(self.beta * f * x, source, self.bounce, split);
    }
}

/// The density of environment sampling (cosine around `n`) in direction `d`.
fn env_pdf(n: Vec3, d: Vec3) -> f64 {
    n.dot(d.normalize()).max(0.0) * FRAC_1_PI
}

/// Next-event estimation: light arriving directly from every light.
fn direct<B: Basis>(scene: &Scene, basis: &B, v: &Vertex<'_, B::Value>, env: B::Value, rays: &mut RayCount, rng: &mut Sampler, tally: &mut impl Tally<B::Value>) {
    let zero = B::Value::ZERO;
    let (bsdf, hit, n, wo) = (v.bsdf, v.hit, v.n, v.wo);
    let p = hit.point;
    let visible = |wi: Vec3, dist: f64, rays: &mut RayCount| {
        rays.shadow += 1;
        scene.occluder_at(p, hit.normal, wi, dist, v.time).is_none()
    };
    for (i, light) in scene.lights.iter().enumerate() {
        if let LightKind::Environment(map) = &light.kind {
            let (wi, pdf) = map.sample(rng.next_f64(), rng.next_f64(), rng.next_f64(), rng.next_f64());
            let cos = n.dot(wi);
            let f = bsdf.eval(wo, wi);
            if pdf > 0.0 && cos > 0.0 && f != zero && visible(wi, f64::INFINITY, rays) {
                v.add(tally, f, basis.illuminant(light.strength() * map.radiance(wi)) * (cos / pdf) * power_heuristic(pdf, bsdf.pdf(wo, wi)), wi, Source::Light(i));
            }
            continue;
        }
        if matches!(light.kind, LightKind::Ambient(_)) {
            continue;
        }
        let Some(inc) = light.incident_at(p, v.time) else { continue };
        let cos = n.dot(inc.l);
        if cos <= 0.0 || inc.intensity == Color::ZERO {
            continue;
        }
        let f = bsdf.eval(wo, inc.l);
        if f != zero && (!light.shadows || visible(inc.l, inc.distance, rays)) {
            v.add(tally, f, light.emitted(basis) * (inc.falloff * inc.cone) * cos, inc.l, Source::Light(i));
        }
    }
    if env != zero {
        let wi = Frame::new(n).to_world(cosine_hemisphere(rng.next_f64(), rng.next_f64()));
        let pdf = env_pdf(n, wi);
        let f = bsdf.eval(wo, wi);
        if pdf > 0.0 && f != zero && visible(wi, f64::INFINITY, rays) {
            v.add(tally, f, env * (n.dot(wi) / pdf) * power_heuristic(pdf, bsdf.pdf(wo, wi)), wi, Source::Environment);
        }
    }
    for e in &scene.emitters {
        let u = [rng.next_f64(), rng.next_f64(), rng.next_f64()];
        let Some(s) = e.sample(scene.meshes(), p, u, v.time) else { continue };
        let to = s.point - p;
        let dist = to.length();
        let wi = to / dist;
        let cos = n.dot(wi);
        let m = &scene.materials[scene.objects[e.object].material];
        if cos <= 0.0 || !(m.two_sided_emission || s.normal.dot(-wi) > 0.0) {
            continue;
        }
        let f = bsdf.eval(wo, wi);
        if f != zero && visible(wi, dist, rays) {
            v.add(tally, f, basis.illuminant(m.emission) * (cos / s.pdf) * power_heuristic(s.pdf, bsdf.pdf(wo, wi)), wi, Source::Emitter(e.object));
        }
    }
}
