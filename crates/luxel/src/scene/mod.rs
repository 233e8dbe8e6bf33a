//! The in-memory scene, and the scene file that describes it.
//!
//! A scene file (TOML, or the same structure as JSON) has five parts:
//! `[render]` settings, a `[camera]`, named `[materials.NAME]`,
//! `[[objects]]` and `[[lights]]`. docs/scene-format.md documents every
//! key; [`load`] reads a file and [`parse`] a string.

mod builtin;
mod model_scene;
mod diagnostic;
mod document;
pub mod files;
pub mod instance;
mod json;
pub mod import;
mod reader;
pub mod raster_settings;
mod value;

pub use builtin::{default_scene, DEFAULT_SCENE_TOML};
pub use model_scene::{framing_camera, scene_for_model, scene_for_model_with, scene_from_model};
pub use diagnostic::{Diagnostic, SceneError};
pub use document::Document;
pub use reader::{check_image_size, format_of, load, load_with, parse, parse_with, SourceFormat, MAX_PIXELS, MAX_SIDE, MAX_SPP};

use crate::camera::Camera;
use crate::color::Color;
use crate::film::{PixelFilter, Tonemap};
use crate::accel::{Accel, Found, Prim, Traversal};
use crate::geometry::{Hit, Meshes, Object, Shape};
use crate::lights::{Light, LightKind, LightSource, Source};
use crate::materials::Material;
use crate::math::{surface_epsilon, PrimKey, Ray, Vec3};

/// A shadow ray's origin: `p` moved off its surface (geometric normal
/// `normal`) to the side the ray leaves toward (`l`), so it cannot hit the
/// surface it starts on.
#[inline]
fn leave_surface(p: Vec3, normal: Vec3, l: Vec3) -> Vec3 {
    p + normal * (surface_epsilon(p) * normal.dot(l).signum())
}

/// What a closest-hit query's object tests found nearest: an analytic
/// shape's hit, or a moving mesh's triangle with the mesh's placement then.
#[derive(Clone, Copy, Debug, Default)]
struct Nearest {
    object: Option<crate::geometry::ShapeHit>,
    instance: Option<(crate::geometry::Keyframe, u32, crate::geometry::TriangleHit, [Vec3; 3])>,
}

/// What [`Scene::intersect_stream`] and [`Scene::occluded_stream`] work
/// in, kept by the caller from one stream to the next.
#[derive(Clone, Debug, Default)]
pub struct StreamBuffers {
    best: Vec<Nearest>,
    found: Vec<Option<Found>>,
    t_max: Vec<f64>,
    first: Vec<Option<Prim>>,
}

/// A ray from `from` (on primitive `prim`, geometric normal `normal`)
/// along the unit vector `l` and its `t_max`: from just off the surface,
/// stopping just short of the point `distance` away.
#[inline]
fn ray_between(from: Vec3, normal: Vec3, prim: PrimKey, l: Vec3, distance: f64, time: f64) -> (Ray, f64) {
    let origin = leave_surface(from, normal, l);
    (Ray::new(origin, l).at_time(time).leaving(prim), short_of(from, origin, l, distance))
}

/// The `t_max` that stops a ray from `origin` along `l` just short of the
/// point `distance` from `from` (the un-offset start): measured from where
/// the ray really starts, so the target surface itself never blocks.
#[inline]
fn short_of(from: Vec3, origin: Vec3, l: Vec3, distance: f64) -> f64 {
    if distance.is_finite() {
        let target = from + l * distance;
        (target - origin).dot(l) - surface_epsilon(target)
    } else {
        f64::INFINITY
    }
}

/// Which integrator computes the light reaching the eye.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum IntegratorKind {
    /// The lecture's local Phong model with shadow rays.
    #[default]
    Phong,
    /// Phong plus recursive mirror reflection and refraction (Whitted 1980).
    Whitted,
    /// Monte Carlo path tracing of the rendering equation.
    Path,
    /// The rasteriser: the scene's triangles through vertex and fragment
    /// stages, as OpenGL draws them ([`crate::raster::pipeline`]).
    Raster,
}

impl IntegratorKind {
    /// Every integrator, in the order the scene format lists them.
    pub const ALL: [IntegratorKind; 4] = [IntegratorKind::Phong, IntegratorKind::Whitted, IntegratorKind::Path, IntegratorKind::Raster];

    /// The integrator a scene file spells `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Phong => "phong",
            IntegratorKind::Whitted => "whitted",
            IntegratorKind::Path => "path",
            IntegratorKind::Raster => "raster",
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
    /// Longest path of reflections and refractions (`whitted`), counting the camera ray.
    pub max_depth: u32,
    /// Whether shadow rays pass through transmissive surfaces, tinted by
    /// their `transmission` (`whitted`).
    pub transmissive_shadows: bool,
    /// `path`: the depth after which Russian roulette may end a path.
    pub rr_depth: u32,
    /// `path`: the sequence its random decisions come from.
    pub sampler: crate::sampling::SamplerKind,
    /// `path`: which lights next-event estimation samples at a vertex.
    pub light_sampler: crate::lights::LightSampler,
    /// `path`: whether paths carry four wavelengths (360–830 nm) instead
    /// of RGB ([`crate::spectrum`]).
    pub spectral: bool,
    /// The rasteriser's settings (`shading`, `shadow_maps`, `msaa`, …).
    pub raster: raster_settings::RasterSettings,
}

impl RenderSettings {
    /// How these settings' images are written: their exposure and tone map
    /// for PNG, `f32` EXR, and linear PNG values for the lecture shader's
    /// exact frames (as an OpenGL framebuffer holds them).
    #[must_use]
    pub fn output_options(&self) -> crate::film::OutputOptions {
        crate::film::OutputOptions {
            exposure: self.exposure,
            tonemap: self.tonemap,
            linear_png: self.raster.glsl_exact && self.integrator == IntegratorKind::Raster,
            ..crate::film::OutputOptions::default()
        }
    }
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
            max_depth: 8,
            transmissive_shadows: true,
            rr_depth: 5,
            sampler: crate::sampling::SamplerKind::Sobol,
            light_sampler: crate::lights::LightSampler::Uniform,
            spectral: false,
            raster: raster_settings::RasterSettings::default(),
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
    /// Objects, in file order (a mesh file may add several).
    pub objects: Vec<Object>,
    /// Lights, in file order (then those model files bring).
    pub lights: Vec<Light>,
    /// Things worth telling the user that did not stop the load.
    pub warnings: Vec<String>,
    /// Textures materials refer to by index.
    pub textures: Vec<crate::textures::Texture>,
    /// Every mesh object's triangles, world space.
    meshes: Meshes,
    /// The moving meshes, each in its own space ([`Shape::Instance`]).
    pub instances: Vec<instance::Instance>,
    /// The ray engine over all of the scene's geometry.
    accel: Accel,
    /// The emitting objects' sampling shapes ([`Scene::light_sources`]
    /// gives them, with every other light, as the integrators see them).
    pub emitters: Vec<crate::lights::AreaLight>,
    /// For each object, its index in `emitters`.
    emitter_of: Vec<Option<u32>>,
}

impl Scene {
    /// A scene, with its BVH built over every triangle and bounded object.
    #[must_use]
    pub fn new(
        source: String,
        render: RenderSettings,
        camera: Camera,
        materials: Vec<Material>,
        objects: Vec<Object>,
        lights: Vec<Light>,
        mut meshes: Meshes,
    ) -> Self {
        let shapes: Vec<(u32, Option<crate::geometry::Aabb>)> = objects
            .iter()
            .enumerate()
            .filter(|(_, o)| !matches!(o.shape, Shape::Mesh(_)))
            .map(|(i, o)| (i as u32, match &o.motion {
                Some(m) => o.shape.bounds(None).map(|b| m.bounds(&b)),
                None => o.shape.bounds(o.transform.as_ref()),
            }))
            .collect();
        let accel = Accel::new(&mut meshes, &shapes, crate::simd::Build::best());
        let mut emitters = Vec::new();
        let mut emitter_of = vec![None; objects.len()];
        for (i, o) in objects.iter().enumerate() {
            if materials[o.material].emission != Color::ZERO {
                if let Some(e) = crate::lights::AreaLight::new(i, o, &meshes) {
                    emitter_of[i] = Some(emitters.len() as u32);
                    emitters.push(e);
                }
            }
        }
        Self { source, render, camera, materials, objects, lights, warnings: Vec::new(), textures: Vec::new(), meshes, instances: Vec::new(), accel, emitters, emitter_of }
    }

    /// The scene's triangles.
    #[must_use]
    pub fn meshes(&self) -> &Meshes {
        &self.meshes
    }

    /// Queries the scene's ray engines (its own and its moving meshes')
    /// with `build` (to compare the builds' speeds: hits are the same).
    pub fn set_ray_engine_build(&mut self, build: crate::simd::Build) {
        self.accel = std::mem::take(&mut self.accel).with_simd(build);
        self.instances = std::mem::take(&mut self.instances).into_iter().map(|i| i.with_simd(build)).collect();
    }

    /// The scene's ray engine.
    #[must_use]
    pub fn accel(&self) -> &Accel {
        &self.accel
    }

    /// The nearest surface hit by `ray` with `t_min < t < t_max`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let mut best = Nearest::default();
        let found = self.accel.closest(ray, t_min, t_max, |i, t_max| self.object_closest(ray, i, t_min, t_max, &mut best))?;
        self.hit_of(ray, found, best)
    }

    /// The nearest surface hit by each ray `rays[i]` beyond 0, into
    /// `out[i]`: [`Scene::intersect`] on each, traced as a stream
    /// ([`Accel::closest_stream`]) as `how` says, in `buffers` (kept from
    /// one stream to the next, so a stream allocates nothing).
    pub fn intersect_stream(&self, rays: &[Ray], how: Traversal, out: &mut [Option<Hit>], buffers: &mut StreamBuffers) {
        let n = rays.len();
        let StreamBuffers { best, found, t_max, .. } = buffers;
        best.clear();
        best.resize(n, Nearest::default());
        found.clear();
        found.resize(n, None);
        t_max.clear();
        t_max.resize(n, f64::INFINITY);
        self.accel.closest_stream(rays, 0.0, t_max, how, |r, i, t_max| self.object_closest(&rays[r], i, 0.0, t_max, &mut best[r]), found);
        for (((o, r), f), b) in out.iter_mut().zip(rays).zip(found.iter()).zip(best.iter()) {
            *o = f.and_then(|f| self.hit_of(r, f, *b));
        }
    }

    /// Object `i`'s hit by `ray` within `(t_min, t_max)`, kept in `best`
    /// (the ray engine asks only with a bound below every hit found, so
    /// the last one kept is the nearest).
    #[inline(always)]
    fn object_closest(&self, ray: &Ray, i: u32, t_min: f64, t_max: f64, best: &mut Nearest) -> Option<f64> {
        let o = &self.objects[i as usize];
        if let (Shape::Instance(r), Some(m)) = (&o.shape, &o.motion) {
            let place = m.at(ray.time);
            let (tri, h, corners) = self.instances[r.index as usize].closest(&place.ray_to_object(ray), t_min, t_max)?;
            best.instance = Some((place, tri, h, corners));
            return Some(h.t);
        }
        let h = o.shape_hit(ray, t_min, t_max)?;
        best.object = Some(h);
        Some(h.t)
    }

    /// The hit record of what the ray engine found along `ray`.
    #[inline]
    fn hit_of(&self, ray: &Ray, found: Found, best: Nearest) -> Option<Hit> {
        match found {
            Found::Triangle(t, h, at) => Some(self.triangle_hit(&self.meshes, None, self.meshes.owner(t) as usize, ray, (t, h, self.accel.corners(at)))),
            Found::Object(i, _) => match &self.objects[i as usize].shape {
                Shape::Instance(r) => best.instance.map(|(place, tri, h, corners)| self.triangle_hit(self.instances[r.index as usize].meshes(), Some(&place), i as usize, ray, (tri, h, corners))),
                _ => best.object.map(|h| self.objects[i as usize].hit(ray, h, i as usize)),
            },
        }
    }

    /// The full hit record for triangle `t` of `meshes` (hit `h`, corners
    /// `[a, b, c]`, as the ray engine gives them), part of `object` (placed
    /// by `place` for a moving mesh, whose triangles are in its own space).
    /// A flat mesh without texture coordinates reads none of `meshes`'s arrays.
    fn triangle_hit(&self, meshes: &Meshes, place: Option<&crate::geometry::Keyframe>, object: usize, ray: &Ray, (t, h, [a, b, c]): (u32, crate::geometry::TriangleHit, [Vec3; 3])) -> Hit {
        let to_world = |n: Vec3| place.map_or(n, |p| p.normal_to_world(n));
        let point = match place {
            None => a * h.bary[0] + b * h.bary[1] + c * h.bary[2],
            Some(_) => ray.at(h.t),
        };
        let mut normal = to_world((b - a).cross(c - a)).normalize();
        let smooth = match self.objects[object].shape {
            Shape::Mesh(m) => m.smooth,
            Shape::Instance(m) => m.smooth,
            _ => false,
        };
        let shading_normal = if smooth {
            match to_world(meshes.normal_at(t, h.bary)).try_normalize() {
                Some(n) => {
                    // The geometric normal faces the side the vertex normals say is outside.
                    if n.dot(normal) < 0.0 {
                        normal = -normal;
                    }
                    n
                }
                None => normal,
            }
        } else {
            normal
        };
        let uv = if meshes.uvs.is_empty() {
            [0.0; 2]
        } else {
            let tri = meshes.triangles[t as usize];
            let mut uv = [0.0; 2];
            for k in 0..3 {
                let w = meshes.uvs[tri[k] as usize];
                uv[0] += f64::from(w[0]) * h.bary[k];
                uv[1] += f64::from(w[1]) * h.bary[k];
            }
            uv
        };
        // A moving mesh's triangles are not the scene ray engine's.
        let prim = if place.is_none() { PrimKey::triangle(t) } else { PrimKey::NONE };
        Hit { t: h.t, point, normal, shading_normal, uv, front_face: normal.dot(ray.dir) < 0.0, object, prim }
    }

    /// The first object found between `from` (a surface point with
    /// geometric normal `normal`) and the point `distance` away along the
    /// unit vector `l`, if any: an any-hit shadow query.
    #[inline]
    #[must_use]
    pub fn occluder(&self, from: Vec3, normal: Vec3, l: Vec3, distance: f64) -> Option<usize> {
        let (ray, t_max) = ray_between(from, normal, PrimKey::NONE, l, distance, 0.0);
        self.occluded(&ray, t_max)
    }

    /// [`Scene::occluder`] from `hit`'s point at instant `time` (moving
    /// objects where they are then).
    #[must_use]
    pub fn occluder_at(&self, hit: &Hit, l: Vec3, distance: f64, time: f64) -> Option<usize> {
        let (ray, t_max) = self.shadow_ray(hit, l, distance, time);
        self.occluded(&ray, t_max)
    }

    /// The shadow ray of [`Scene::occluder_at`] and its `t_max`: from just
    /// off the surface, stopping just short of the point it aims at.
    #[inline]
    #[must_use]
    pub fn shadow_ray(&self, hit: &Hit, l: Vec3, distance: f64, time: f64) -> (Ray, f64) {
        ray_between(hit.point, hit.normal, hit.prim, l, distance, time)
    }

    /// The first object found along `ray` within `(0, t_max)`, if any.
    #[inline]
    #[must_use]
    pub fn occluded(&self, ray: &Ray, t_max: f64) -> Option<usize> {
        let hit = self.accel.any(ray, 0.0, t_max, |i, t_max| self.object_any(ray, i, t_max))?;
        Some(self.owner_of(hit))
    }

    /// [`Scene::occluded`] for each ray `rays[i]` within `(0, t_max[i])`,
    /// into `out[i]`, traced as a stream ([`Accel::any_stream`]) as `how`
    /// says, in `buffers`.
    pub fn occluded_stream(&self, rays: &[Ray], t_max: &[f64], how: Traversal, out: &mut [Option<usize>], buffers: &mut StreamBuffers) {
        let first = &mut buffers.first;
        first.clear();
        first.resize(rays.len(), None);
        self.accel.any_stream(rays, 0.0, t_max, how, |r, i, t_max| self.object_any(&rays[r], i, t_max), first);
        for (o, p) in out.iter_mut().zip(first.iter()) {
            *o = p.map(|p| self.owner_of(p));
        }
    }

    /// Whether object `i` lies along `ray` within `(0, t_max)`.
    #[inline(always)]
    fn object_any(&self, ray: &Ray, i: u32, t_max: f64) -> bool {
        let o = &self.objects[i as usize];
        match (&o.shape, &o.motion) {
            (Shape::Instance(r), Some(m)) => self.instances[r.index as usize].any(&m.at(ray.time).ray_to_object(ray), 0.0, t_max),
            _ => o.shape_hit(ray, 0.0, t_max).is_some(),
        }
    }

    /// The object a primitive the ray engine found belongs to.
    #[inline]
    fn owner_of(&self, p: Prim) -> usize {
        match p {
            Prim::Triangle(t) => self.meshes.owner(t) as usize,
            Prim::Object(i) => i as usize,
        }
    }

    /// How much light travelling from `from` (geometric normal `normal`)
    /// along `l` for `distance` gets through: surfaces with a
    /// `transmission` pass that fraction, others stop it. Returns the first
    /// object met, if any, and the transmitted fraction.
    #[must_use]
    pub fn transmittance(&self, hit: &Hit, l: Vec3, distance: f64, time: f64, rays: &mut crate::job::RayCount) -> (Option<usize>, Color) {
        let mut first = None;
        let mut through = Color::ONE;
        let from = hit.point;
        let (mut origin, mut leaving) = (leave_surface(from, hit.normal, l), hit.prim);
        for _ in 0..32 {
            rays.shadow += 1;
            let t_max = short_of(from, origin, l, distance);
            let Some(hit) = self.intersect(&Ray::new(origin, l).at_time(time).leaving(leaving), 0.0, t_max) else { return (first, through) };
            first.get_or_insert(hit.object);
            through *= self.materials[self.objects[hit.object].material].transmission;
            if through == Color::ZERO {
                return (first, Color::ZERO);
            }
            (origin, leaving) = (leave_surface(hit.point, hit.normal, l), hit.prim);
        }
        (first, Color::ZERO)
    }

    /// Every light a path samples, in the order it samples them, each with
    /// the [`Source`] its shares are told by: the scene's lights in file
    /// order (the ambient ones as part of the uniform environment), the
    /// uniform environment where it is not black, then each emitting object.
    pub fn light_sources(&self) -> impl Iterator<Item = (Source, LightSource<'_>)> + '_ {
        self.lights_not_area().chain(self.emitters.iter().map(|e| (Source::Emitter(e.object), self.area_source(e))))
    }

    /// The `k`-th of [`Scene::light_sources`], in one pass over the
    /// scene's lights (next-event estimation asks for one a vertex); an
    /// emitter without walking the emitters.
    #[must_use]
    pub fn light_source(&self, k: usize) -> Option<(Source, LightSource<'_>)> {
        let mut not_area = 0;
        for light in self.lights_not_area() {
            if not_area == k {
                return Some(light);
            }
            not_area += 1;
        }
        self.emitters.get(k - not_area).map(|e| (Source::Emitter(e.object), self.area_source(e)))
    }

    /// How many lights [`Scene::light_sources`] gives.
    #[must_use]
    pub fn light_count(&self) -> usize {
        self.lights_not_area().count() + self.emitters.len()
    }

    /// How next-event estimation chooses among the scene's lights
    /// (`[render] light_sampler`).
    #[must_use]
    pub fn light_choice(&self) -> crate::lights::LightChoice {
        crate::lights::LightChoice::new(self.render.light_sampler, self.light_count())
    }

    /// The lights at infinity, which rays that escape the scene see.
    pub fn infinite_lights(&self) -> impl Iterator<Item = (Source, LightSource<'_>)> + '_ {
        self.lights_not_area().filter(|(_, l)| l.is_infinite())
    }

    /// The area light object `object` is, if it is one.
    #[must_use]
    pub fn area_light(&self, object: usize) -> Option<LightSource<'_>> {
        self.emitter_of.get(object).copied().flatten().map(|i| self.area_source(&self.emitters[i as usize]))
    }

    fn lights_not_area(&self) -> impl Iterator<Item = (Source, LightSource<'_>)> + '_ {
        // The environment is worked out only once the scene's own lights are passed.
        let uniform = std::iter::once_with(|| (self.environment() != Color::ZERO).then(|| (Source::Environment, self.uniform_source()))).flatten();
        self.lights.iter().enumerate().filter_map(|(i, l)| Some((Source::Light(i), LightSource::of(l)?))).chain(uniform)
    }

    /// The uniform environment as a light.
    fn uniform_source(&self) -> LightSource<'_> {
        LightSource::Uniform { background: self.render.background, lights: &self.lights }
    }

    fn area_source<'a>(&'a self, e: &'a crate::lights::AreaLight) -> LightSource<'a> {
        let m = &self.materials[self.objects[e.object].material];
        LightSource::Area { light: e, emission: m.emission, two_sided: m.two_sided_emission, meshes: &self.meshes }
    }

    /// The uniform part of the environment for the `path` integrator: the
    /// background plus every ambient light.
    #[must_use]
    pub fn environment(&self) -> Color {
        self.environment_in(&crate::spectrum::Rgb)
    }

    /// [`Scene::environment`] in `basis` (the spectral path's values).
    #[must_use]
    pub fn environment_in<B: crate::spectrum::Basis>(&self, basis: &B) -> B::Value {
        crate::lights::uniform_environment(self.render.background, &self.lights, basis)
    }

    /// The environment maps' radiance from direction `d` (unit).
    #[must_use]
    pub fn environment_maps(&self, d: Vec3) -> Color {
        self.lights
            .iter()
            .filter_map(|l| match &l.kind {
                LightKind::Environment(e) => Some(l.strength() * e.radiance(d)),
                _ => None,
            })
            .sum()
    }

    /// What the classic integrators see where a ray escapes along `d`: the
    /// background and the environment maps.
    #[must_use]
    pub fn escaped(&self, d: Vec3) -> Color {
        self.render.background + self.environment_maps(d.normalize())
    }

    /// The classic model's `Ia`: `Σ color × intensity` of the ambient
    /// lights, plus each environment map's mean radiance.
    #[must_use]
    pub fn ambient_light(&self) -> Color {
        self.lights
            .iter()
            .map(|l| match &l.kind {
                LightKind::Ambient(_) => l.strength(),
                LightKind::Environment(e) => l.strength() * e.mean(),
                _ => Color::ZERO,
            })
            .sum()
    }
}
