//! The `path` integrator: the rendering equation
//! `L_o = L_e + ∫ f_r L_i cos θ_i dω_i` solved by Monte Carlo path tracing.
//!
//! - Next-event estimation at every vertex with a smooth lobe: one sample
//!   of one light chosen uniformly, or of every light
//!   (`[render] light_sampler`, [`crate::lights::LightSampler`]), through
//!   one interface ([`crate::lights::LightSource`], in the order of
//!   [`Scene::light_sources`]): each point, spot and directional light
//!   (delta lights: light sampling only), each area light (sampled by area
//!   or solid angle), the uniform environment (`background` + the ambient
//!   lights, a radiance that objects occlude; cosine-sampled) and each
//!   environment map (luminance importance sampling).
//! - Multiple importance sampling with the power heuristic between BSDF and
//!   light sampling for every light that is not a delta light.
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

use super::{RayCount, VertexNumbers};
use crate::color::Color;
use crate::geometry::Hit;
use crate::lights::{LightChoice, LightContext, LightSource};
use crate::materials::bsdf::{Bsdf, LobeColors};
use crate::math::{surface_epsilon, Ray, Vec3};
use crate::sampling::{power_heuristic, Sampler};
use crate::scene::Scene;
use crate::spectrum::{Basis, Channels, Rgb, SampledSpectrum, SampledWavelengths};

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

pub use crate::lights::Source;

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
#[derive(Clone, Copy, Debug)]
struct Previous {
    /// The vertex, as the lights' `pdf_li` take it.
    at: LightContext,
    /// The BSDF sample's density.
    pdf: f64,
    delta: bool,
}

/// Traces the path of a camera ray in `basis`, handing each share of its
/// radiance to `tally`: the estimator's reference driver, one vertex after
/// the other, each shadow ray traced as it is asked for.
pub fn trace<B: Basis, T: Tally<B::Value>>(scene: &Scene, camera_ray: &Ray, rays: &mut RayCount, rng: &mut Sampler, basis: &B, tally: &mut T) {
    let Some(mut path) = Path::start(scene, camera_ray) else { return };
    // On the stack but for scenes of many lights, all sampled.
    let (mut stack, mut heap) = ([0.0; 16], Vec::new());
    let numbers: &mut [f64] = match path.numbers.count() {
        n if n <= stack.len() => &mut stack[..n],
        n => {
            heap.resize(n, 0.0);
            &mut heap
        }
    };
    loop {
        let hit = scene.intersect(&path.ray, 0.0, f64::INFINITY);
        path.draw_numbers(scene, hit.is_some(), rng, numbers);
        if !path.vertex(scene, basis, hit.as_ref(), rays, numbers, tally, &mut Traced) {
            return;
        }
    }
}

/// A path between two of its vertices: the ray whose nearest surface is
/// its next vertex, and what that vertex's estimate needs. The estimator
/// is [`Path::vertex`]; a driver only traces the rays (one by one in
/// [`trace`], in streams in [`super::wavefront`]).
#[derive(Clone, Copy, Debug)]
pub struct Path<C> {
    /// The ray the path goes on along.
    pub ray: Ray,
    beta: C,
    prev: Previous,
    /// The first surface's Lambert share of the path's throughput.
    split: C,
    /// Whether a dispersive refraction has left only the hero wavelength.
    hero_only: bool,
    /// The next vertex's depth (1: the camera ray's surface).
    depth: u32,
    /// The random-number layout of its vertices.
    pub numbers: VertexNumbers,
}

impl<C: Channels> Path<C> {
    /// The path of `camera_ray`; `None` where `max_depth` is 0.
    #[must_use]
    pub fn start(scene: &Scene, camera_ray: &Ray) -> Option<Self> {
        let ray = *camera_ray;
        let prev = Previous { at: LightContext { p: ray.origin, n: Vec3::ZERO, time: ray.time }, pdf: 0.0, delta: true };
        (scene.render.max_depth >= 1).then_some(Self { ray, beta: C::ONE, prev, split: C::ZERO, hero_only: false, depth: 1, numbers: VertexNumbers::of(scene) })
    }

    /// How many of the next vertex's numbers ([`Path::numbers`]) it
    /// uses, from the first, where its ray meets a surface (`hit`) or not:
    /// none where it escapes or is the last (`max_depth`), all but
    /// roulette's pair before `rr_depth`. A driver need work out only those
    /// (and pass over the rest, [`Sampler::skip`]).
    #[must_use]
    pub fn numbers_used(&self, scene: &Scene, hit: bool) -> usize {
        if !hit || self.depth == scene.render.max_depth {
            0
        } else if self.depth < scene.render.rr_depth {
            self.numbers.roulette()
        } else {
            self.numbers.count()
        }
    }

    /// The next vertex's numbers from `rng` into `u` (as long as
    /// [`Path::numbers`] counts), those it uses ([`Path::numbers_used`])
    /// worked out and the rest passed over: what both drivers draw.
    pub fn draw_numbers(&self, scene: &Scene, hit: bool, rng: &mut Sampler, u: &mut [f64]) {
        let used = self.numbers_used(scene, hit);
        rng.fill(&mut u[..used]);
        rng.skip(u.len() - used);
    }

    /// The path's next vertex, where `hit` is what [`Path::ray`] meets
    /// (`None`: it escapes): the light it sees there, next-event
    /// estimation (each light sample's share handed to `shadows` with its
    /// shadow ray), the BSDF's sample and Russian roulette, from the
    /// vertex's numbers `u` (laid out as [`Path::numbers`] says). Whether
    /// the path goes on, along its new [`Path::ray`].
    #[allow(clippy::too_many_arguments)]
    pub fn vertex<B: Basis<Value = C>, T: Tally<C>>(&mut self, scene: &Scene, basis: &B, hit: Option<&Hit>, rays: &mut RayCount, u: &[f64], tally: &mut T, shadows: &mut impl Shadows<C>) -> bool {
        let zero = C::ZERO;
        let (depth, beta, prev, split, ray) = (self.depth, self.beta, self.prev, self.split, self.ray);
        rays.camera_and_bounce += 1;
        let bounce = depth - 1;
        let Some(hit) = hit else {
            let d = ray.dir.normalize();
            let chosen = self.numbers.choice().probability();
            for (source, light) in scene.infinite_lights() {
                let w = if prev.delta { 1.0 } else { power_heuristic(prev.pdf, chosen * light.pdf_li(&prev.at, d, Vec3::ZERO, Vec3::ZERO)) };
                tally.add(beta * light.le(d, basis) * w, source, bounce, split);
            }
            return false;
        };
        if T::PARTS && depth == 1 {
            tally.first_surface(hit);
        }
        let material = &scene.materials[scene.objects[hit.object].material];
        let wo = -ray.dir.normalize();
        // Light the surface gives off toward the path.
        if material.emission != Color::ZERO && (material.two_sided_emission || hit.normal.dot(wo) > 0.0) {
            let w = match (prev.delta, scene.area_light(hit.object)) {
                (false, Some(light)) => power_heuristic(prev.pdf, self.numbers.choice().probability() * light.pdf_li(&prev.at, -wo, hit.point, hit.normal)),
                _ => 1.0,
            };
            tally.add(beta * basis.illuminant(material.emission) * w, Source::Emitter(hit.object), bounce, split);
        }
        if depth == scene.render.max_depth {
            return false;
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
            return false;
        }
        let first = depth == 1;
        if bsdf.has_smooth() {
            let vertex = Vertex { bsdf: &bsdf, hit, n, wo, beta, bounce: depth, time: ray.time, split: if first { None } else { Some(split) } };
            let picked = (self.numbers.choice(), u[self.numbers.pick()]);
            direct(scene, basis, &vertex, rays, &u[..self.numbers.lights()], picked, tally, shadows);
        }
        let b = self.numbers.bsdf();
        let Some(s) = bsdf.sample(wo, u[b], u[b + 1], u[b + 2]) else { return false };
        if s.weight == zero {
            return false;
        }
        if first && T::PARTS {
            self.split = if s.delta { zero } else { bsdf.diffuse_share(wo, s.wi) };
        }
        let mut beta = beta * s.weight;
        if s.dispersed && !self.hero_only {
            beta = basis.hero_only(beta);
            self.hero_only = true;
        }
        // Russian roulette: end dim paths, reweighting the survivors.
        if depth >= scene.render.rr_depth {
            let q = (1.0 - beta.max_element()).max(0.05);
            if u[self.numbers.roulette()] < q {
                return false;
            }
            beta /= 1.0 - q;
        }
        let side = if hit.normal.dot(s.wi) > 0.0 { hit.normal } else { -hit.normal };
        self.beta = beta;
        self.prev = Previous { at: LightContext { p: hit.point, n, time: ray.time }, pdf: s.pdf, delta: s.delta };
        self.ray = Ray::new(hit.point + side * surface_epsilon(hit.point), s.wi).at_time(ray.time).leaving(hit.prim);
        self.depth = depth + 1;
        true
    }
}

/// A light sample's share of a path's radiance, as [`Tally::add`] takes it.
#[derive(Clone, Copy, Debug)]
pub struct Share<C> {
    /// The radiance.
    pub c: C,
    /// Where it was emitted.
    pub source: Source,
    /// Surfaces from the camera.
    pub bounce: u32,
    /// The first surface's Lambert share of it.
    pub split: C,
}

/// How next-event estimation learns whether its light samples are seen:
/// shadow rays traced as they are asked for ([`Traced`]), or gathered and
/// traced together (the wavefront driver).
pub trait Shadows<C: Channels> {
    /// Hands `share` to `tally` unless something lies along the shadow
    /// ray `ray` within `(0, t_max)` (from [`Scene::shadow_ray`]).
    fn unless_occluded<T: Tally<C>>(&mut self, scene: &Scene, ray: Ray, t_max: f64, share: Share<C>, tally: &mut T);
}

/// Each shadow ray traced when it is asked for.
pub struct Traced;

impl<C: Channels> Shadows<C> for Traced {
    #[inline]
    fn unless_occluded<T: Tally<C>>(&mut self, scene: &Scene, ray: Ray, t_max: f64, share: Share<C>, tally: &mut T) {
        if scene.occluded(&ray, t_max).is_none() {
            tally.add(share.c, share.source, share.bounce, share.split);
        }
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
    /// The share `f · x` (f the BSDF toward `wi`) of the path's radiance.
    #[inline]
    fn share<T: Tally<C>>(&self, f: C, x: C, wi: Vec3, source: Source) -> Share<C> {
        let split = match self.split {
            Some(split) => split,
            None if T::PARTS => self.bsdf.diffuse_share(self.wo, wi),
            None => C::ZERO,
        };
        Share { c: self.beta * f * x, source, bounce: self.bounce, split }
    }
}

/// Next-event estimation, as the scene's [`crate::lights::LightChoice`]
/// `choice` says, from the vertex's light numbers `u`: one sample of the
/// one light that the number `pick` picks, or of every light
/// ([`Scene::light_sources`], in order, each taking its own numbers in
/// turn). Each sample's share goes to `shadows` with its shadow ray.
#[allow(clippy::too_many_arguments)]
fn direct<B: Basis, T: Tally<B::Value>>(scene: &Scene, basis: &B, v: &Vertex<'_, B::Value>, rays: &mut RayCount, u: &[f64], (choice, pick): (LightChoice, f64), tally: &mut T, shadows: &mut impl Shadows<B::Value>) {
    let mut numbers = [0.0; LightChoice::DIMENSIONS];
    if choice.picks_one() {
        numbers.copy_from_slice(u);
        if let Some((source, light)) = scene.light_source(choice.pick(pick)) {
            sample_light(scene, basis, v, source, &light, &numbers, choice.probability(), rays, tally, shadows);
        }
        return;
    }
    let mut at = 0;
    for (source, light) in scene.light_sources() {
        let d = light.dimensions();
        numbers[..d].copy_from_slice(&u[at..at + d]);
        at += VertexNumbers::padded(d);
        sample_light(scene, basis, v, source, &light, &numbers, 1.0, rays, tally, shadows);
    }
}

/// One sample of `light`, which the vertex chose with probability
/// `chosen`, from the numbers `u`. Lights that BSDF sampling also finds
/// take the power heuristic's weight, against the density of the choice
/// and the sample together.
#[allow(clippy::too_many_arguments)]
#[inline]
fn sample_light<B: Basis, T: Tally<B::Value>>(scene: &Scene, basis: &B, v: &Vertex<'_, B::Value>, source: Source, light: &LightSource<'_>, u: &[f64; LightChoice::DIMENSIONS], chosen: f64, rays: &mut RayCount, tally: &mut T, shadows: &mut impl Shadows<B::Value>) {
    let (bsdf, hit, n, wo) = (v.bsdf, v.hit, v.n, v.wo);
    let ctx = LightContext { p: hit.point, n, time: v.time };
    let Some(s) = light.sample_li(&ctx, u, basis) else { return };
    let cos = n.dot(s.wi);
    if cos <= 0.0 {
        return;
    }
    let f = bsdf.eval(wo, s.wi);
    if f == B::Value::ZERO {
        return;
    }
    let pdf = chosen * s.pdf;
    let w = if s.delta { 1.0 } else { power_heuristic(pdf, bsdf.pdf(wo, s.wi)) };
    let share = v.share::<T>(f, s.li * (cos / pdf) * w, s.wi, source);
    if s.shadows {
        rays.shadow += 1;
        let (ray, t_max) = scene.shadow_ray(hit, s.wi, s.distance, v.time);
        shadows.unless_occluded(scene, ray, t_max, share, tally);
    } else {
        tally.add(share.c, share.source, share.bounce, share.split);
    }
}
