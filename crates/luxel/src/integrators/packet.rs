//! The `path` integrator eight samples at a time: the same estimator as
//! [`super::path`] (next-event estimation with MIS, Russian roulette,
//! Mitsuba's `max_depth`), with the paths of a pixel's samples advanced
//! together, bounce by bounce, as structure-of-arrays lanes.
//!
//! - A pixel's samples (up to 64) form a wavefront of path states. At each
//!   depth the paths still alive, kept packed at its front, are taken eight
//!   at a time into a packet, advanced one bounce, and written back packed;
//!   so the lanes stay full as paths end.
//! - Every stage is a loop over lanes the compiler vectorises ([`crate::simd`]:
//!   AVX2, or AVX-512 where the processor has it): the ray–surface tests,
//!   the light samples and their shadow tests, the cosine-weighted BSDF
//!   samples, and the sampler ([`LaneSampler`]: every path at a depth has
//!   drawn the same dimensions, so one run of dimensions serves them all).
//! - The AVX-512 build chooses surfaces in `f32`, two primitives per register
//!   (`packet_avx512`); every build takes the distance to the chosen
//!   surface from its plane in `f64`.
//!
//! Render uses it, where the processor has AVX2 ([`crate::render::packets_for`]),
//! for the scenes it covers, and [`super::path`] for all others
//! ([`PacketScene::new`] decides):
//! - at most [`MAX_PRIMITIVES`] planar primitives — quads, triangles and
//!   flat-shaded meshes, untransformed — tested all at once, each surface
//!   against all eight rays (no hierarchy: below this size one pass over the
//!   list costs less than a traversal);
//! - Lambertian materials (`diffuse` only: no `specular`, mirror, glass or
//!   texture), emitting or not;
//! - light from at most [`MAX_EMITTERS`] emitting quads and triangles (no
//!   point, spot, directional or environment lights, black background),
//!   each sampled at every vertex: one emitter, or several with
//!   `light_sampler = "all"`.
//!
//! That is the Cornell box class of scene (`luxel bench render` says which
//! way a scene was traced), in RGB or spectrally: a path carries three
//! channels or its four wavelengths (`C` = 3 or 4), each surface's `kd`
//! and emission made into spectra once ([`Albedo`], [`Illuminant`]) and
//! evaluated at a path's wavelengths (its sample's, drawn as
//! [`crate::render::spectral_sample`] draws them) once, when it starts
//! (at most [`MAX_TINTS`] distinct colours). Lane `l` of a packet is a sample with the
//! numbers [`crate::sampling::Sampler`] would give it, so an image depends
//! only on (seed, pixel, sample) as before, whatever the packets or
//! threads. The results differ from [`super::path`]'s only in rounding: a
//! ray leaving a surface ignores that (planar) surface instead of starting
//! a small offset away from it.

use super::{RayCount, VertexNumbers};
use crate::color::Color;
use crate::geometry::{Quad, Shape};
use crate::lights::EmitterShape;
use crate::materials::bsdf::Energy;
use crate::materials::Model;
use crate::math::Vec3;
use crate::sampling::{cosine_hemisphere, power_heuristic, Frame, LaneSampler};
use crate::scene::Scene;
use crate::spectrum::{Albedo, Illuminant, SampledSpectrum, SampledWavelengths};
use std::f64::consts::FRAC_1_PI;
use std::ops::Range;

/// Paths per packet.
pub const LANES: usize = 8;
/// The builds of the lane code ([`crate::simd`]): plain SSE2, AVX2 with
/// FMA, AVX-512 (which chooses surfaces in `f32`, `packet_avx512`).
const PORTABLE: u8 = 0;
const AVX2: u8 = 1;
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
const AVX512: u8 = 2;
/// The most paths in a wavefront (the samples of one pixel traced together).
const WAVE: usize = 64;
/// The most numbers a bounce draws: those of every emitter, then six (the
/// light choice, the BSDF sample, Russian roulette, one unused), as
/// `VertexNumbers` lays them out ([`PacketScene::new`] limits the emitters).
const MAX_NUMBERS: usize = EMITTER_NUMBERS * MAX_EMITTERS + VertexNumbers::AFTER_LIGHTS;
/// An area light's numbers a sample: its `LightSource::dimensions`, three,
/// padded to two pairs.
const EMITTER_NUMBERS: usize = VertexNumbers::padded(3);
/// The most emitters a scene may have to be traced in packets.
pub const MAX_EMITTERS: usize = 8;
/// The most primitives a scene may have to be traced in packets.
pub const MAX_PRIMITIVES: usize = 64;
/// No primitive.
pub(super) const NONE: u64 = u64::MAX;

pub(super) type Lanes = [f64; LANES];
pub(super) type Mask = [bool; LANES];
/// A primitive index per lane (64-bit, as wide as the `f64` lanes they are
/// selected with).
pub(super) type Ids = [u64; LANES];
/// A vector per lane, as three coordinate arrays.
pub(super) type Vec3s = [Lanes; 3];
/// A path's `C` channels per lane: RGB (3) or four wavelengths.
type Channels<const C: usize> = [Lanes; C];

/// Lane `l` of `v`.
#[inline(always)]
fn lane(v: &Vec3s, l: usize) -> Vec3 {
    Vec3::new(v[0][l], v[1][l], v[2][l])
}

/// Sets lane `l` of `v` to `x`.
#[inline(always)]
fn set_lane(v: &mut Vec3s, l: usize, x: Vec3) {
    for a in 0..3 {
        v[a][l] = x[a];
    }
}

/// A planar primitive as the lane tests see it: the parallelogram or
/// triangle `origin + a·edge_u + b·edge_v` with `a, b ≥ 0`, `a, b ≤ 1` and
/// `a + b ≤ limit` (2 for a parallelogram, 1 for a triangle), tested with
/// [`Quad::intersect`]'s normal and dual basis as planes `x·n = n·origin`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Planar {
    pub(super) normal: Vec3,
    pub(super) dual_u: Vec3,
    pub(super) dual_v: Vec3,
    /// `origin` · (`normal`, `dual_u`, `dual_v`).
    pub(super) offsets: [f64; 3],
    pub(super) limit: f64,
}

/// `rgb` in a path's `C` channels: as it is (C = 3), or the spectrum
/// `spectral` gives at the path's wavelengths (C = 4; called only then).
#[inline(always)]
fn channels<const C: usize>(rgb: Color, spectral: impl FnOnce() -> SampledSpectrum) -> [f64; C] {
    if C == 3 {
        std::array::from_fn(|c| rgb[c])
    } else {
        let v = spectral();
        std::array::from_fn(|c| v[c])
    }
}

/// The most distinct colours (reflectances and emissions) a spectral scene
/// may have to be traced in packets.
pub const MAX_TINTS: usize = 8;

/// A colour of the scene as a spectrum, made once: each path evaluates
/// every one at its wavelengths when it starts ([`Tints`]).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tint {
    Reflectance(Albedo),
    Light(Illuminant),
}

/// The index of `t` among the distinct `tints`, added if new (`None`
/// past 256 of them).
fn tint_index(tints: &mut Vec<Tint>, t: Tint) -> Option<u8> {
    let i = tints.iter().position(|&u| u == t).unwrap_or_else(|| {
        tints.push(t);
        tints.len() - 1
    });
    u8::try_from(i).ok()
}

/// Each of a path's [`Tint`]s at its wavelengths, and the wavelengths.
#[derive(Clone, Copy, Debug)]
struct Tints {
    wavelengths: SampledWavelengths,
    at: [SampledSpectrum; MAX_TINTS],
}

impl Tints {
    /// Where a wavefront's paths are yet to draw theirs.
    const UNSET: Self = Self { wavelengths: SampledWavelengths::UNSET, at: [SampledSpectrum::ZERO; MAX_TINTS] };
}

/// What shading needs of a primitive.
#[derive(Clone, Copy, Debug)]
struct Surface {
    /// The unit geometric normal (`edge_u × edge_v`, normalised).
    normal: Vec3,
    /// `kd`, scaled down where a channel exceeds 1 (as [`crate::materials::bsdf::Bsdf`] does).
    kd: Color,
    /// Whether the surface reflects nothing (the path ends there).
    black: bool,
    emission: Color,
    /// `kd` and `emission` among the scene's [`Tint`]s.
    kd_tint: u8,
    emission_tint: u8,
    two_sided_emission: bool,
    /// The area of the emitter the primitive belongs to, for the MIS weight
    /// of a path that hits it; 0 where it is not a sampled emitter.
    emitter_area: f64,
}

/// A sampled emitter: a parallelogram or a triangle.
#[derive(Clone, Copy, Debug)]
struct Emitter {
    /// Its primitive (which its shadow rays ignore: they end on it).
    primitive: u64,
    origin: Vec3,
    edge_u: Vec3,
    edge_v: Vec3,
    triangle: bool,
    normal: Vec3,
    area: f64,
    emission: Color,
    /// `emission` among the scene's [`Tint`]s.
    tint: u8,
    two_sided: bool,
}

/// The states of a wavefront of paths: those alive first, in order; and
/// each sample's result once its path has ended.
#[derive(Clone, Copy, Debug)]
struct Paths<const C: usize> {
    o: [[f64; WAVE]; 3],
    d: [[f64; WAVE]; 3],
    beta: [[f64; WAVE]; C],
    radiance: [[f64; WAVE]; C],
    prev_point: [[f64; WAVE]; 3],
    prev_pdf: [f64; WAVE],
    exclude: [u64; WAVE],
    key: [u64; WAVE],
    /// Which sample of the wavefront the path is.
    sample: [u8; WAVE],
    /// The radiance of each sample whose path has ended.
    result: [[f64; C]; WAVE],
}

impl<const C: usize> Default for Paths<C> {
    fn default() -> Self {
        Self {
            o: [[0.0; WAVE]; 3],
            d: [[0.0; WAVE]; 3],
            beta: [[0.0; WAVE]; C],
            radiance: [[0.0; WAVE]; C],
            prev_point: [[0.0; WAVE]; 3],
            prev_pdf: [0.0; WAVE],
            exclude: [NONE; WAVE],
            key: [0; WAVE],
            sample: [0; WAVE],
            result: [[0.0; C]; WAVE],
        }
    }
}

impl<const C: usize> Paths<C> {
    /// Path `i` (sample `i` of the wavefront) leaves the camera at `o`
    /// along the unit `d`; `key` names its sample for the sampler.
    fn start(&mut self, i: usize, o: Vec3, d: Vec3, key: u64) {
        for a in 0..3 {
            self.o[a][i] = o[a];
            self.d[a][i] = d[a];
            self.prev_point[a][i] = o[a];
        }
        for c in 0..C {
            self.beta[c][i] = 1.0;
            self.radiance[c][i] = 0.0;
        }
        self.prev_pdf[i] = 0.0;
        self.exclude[i] = NONE;
        self.key[i] = key;
        self.sample[i] = i as u8;
    }

    /// Sample `sample`'s path has ended with radiance `c`.
    #[inline(always)]
    fn finish(&mut self, sample: u8, c: [f64; C]) {
        self.result[sample as usize] = c;
    }
}

/// Eight paths of a wavefront in lanes (fewer at its end: the rest are dead).
#[derive(Clone, Copy, Debug)]
struct Packet<const C: usize> {
    o: Vec3s,
    d: Vec3s,
    beta: Channels<C>,
    radiance: Channels<C>,
    prev_point: Vec3s,
    prev_pdf: Lanes,
    exclude: Ids,
    key: [u64; LANES],
    sample: [u8; LANES],
    alive: Mask,
}

impl<const C: usize> Packet<C> {
    /// Paths `from .. from + lanes` (`lanes` ≤ [`LANES`]) of `paths`; the
    /// lanes past them are copies of whatever follows, and dead. (Whole
    /// lanes are copied: a copy of a varying length is a `memcpy` call.)
    #[inline(always)]
    fn load(paths: &Paths<C>, from: usize, lanes: usize) -> Self {
        let lanes8 = |a: &[f64; WAVE]| -> Lanes { a[from..from + LANES].try_into().unwrap() };
        let v = |a: &[[f64; WAVE]; 3]| -> Vec3s { [lanes8(&a[0]), lanes8(&a[1]), lanes8(&a[2])] };
        let ch = |a: &[[f64; WAVE]; C]| -> Channels<C> { std::array::from_fn(|c| lanes8(&a[c])) };
        Packet {
            o: v(&paths.o),
            d: v(&paths.d),
            beta: ch(&paths.beta),
            radiance: ch(&paths.radiance),
            prev_point: v(&paths.prev_point),
            prev_pdf: lanes8(&paths.prev_pdf),
            exclude: paths.exclude[from..from + LANES].try_into().unwrap(),
            key: paths.key[from..from + LANES].try_into().unwrap(),
            sample: paths.sample[from..from + LANES].try_into().unwrap(),
            alive: std::array::from_fn(|l| l < lanes),
        }
    }

    /// Writes all eight lanes back to paths `from .. from + 8`.
    #[inline(always)]
    fn store_all(&self, paths: &mut Paths<C>, from: usize) {
        let r = from..from + LANES;
        for a in 0..3 {
            paths.o[a][r.clone()].copy_from_slice(&self.o[a]);
            paths.d[a][r.clone()].copy_from_slice(&self.d[a]);
            paths.prev_point[a][r.clone()].copy_from_slice(&self.prev_point[a]);
        }
        for c in 0..C {
            paths.beta[c][r.clone()].copy_from_slice(&self.beta[c]);
            paths.radiance[c][r.clone()].copy_from_slice(&self.radiance[c]);
        }
        paths.prev_pdf[r.clone()].copy_from_slice(&self.prev_pdf);
        paths.exclude[r.clone()].copy_from_slice(&self.exclude);
        paths.key[r.clone()].copy_from_slice(&self.key);
        paths.sample[r].copy_from_slice(&self.sample);
    }

    /// Writes lane `l` back as path `i`.
    #[inline(always)]
    fn store(&self, l: usize, paths: &mut Paths<C>, i: usize) {
        for a in 0..3 {
            paths.o[a][i] = self.o[a][l];
            paths.d[a][i] = self.d[a][l];
            paths.prev_point[a][i] = self.prev_point[a][l];
        }
        for c in 0..C {
            paths.beta[c][i] = self.beta[c][l];
            paths.radiance[c][i] = self.radiance[c][l];
        }
        paths.prev_pdf[i] = self.prev_pdf[l];
        paths.exclude[i] = self.exclude[l];
        paths.key[i] = self.key[l];
        paths.sample[i] = self.sample[l];
    }
}

/// A scene as the packet tracer holds it (built per render: it copies the
/// few numbers it needs).
#[derive(Clone, Debug)]
pub struct PacketScene {
    planar: Vec<Planar>,
    /// The primitives that can block a shadow ray, with their indices:
    /// all but those whose plane has the whole scene on one side (the walls
    /// of a room), which no segment between two points of the scene crosses.
    occluders: Vec<(u64, Planar)>,
    /// `planar` and `occluders` two by two in `f32`, for the AVX-512 build.
    #[cfg(target_arch = "x86_64")]
    pairs: [Vec<super::packet_avx512::PlanarPair>; 2],
    surfaces: Vec<Surface>,
    /// The distinct colours of surfaces and emitters, as spectra.
    tints: Vec<Tint>,
    emitters: Vec<Emitter>,
    max_depth: u32,
    rr_depth: u32,
    /// Where a vertex's numbers go (each emitter's, padded to two pairs,
    /// in order; then the pick, the BSDF's, Russian roulette's and one
    /// unused).
    numbers: VertexNumbers,
    /// The numbers of a bounce that are drawn but not used, as bits: each
    /// light sample's third (for a mesh's triangle choice) and its
    /// padding, the pick (every emitter is sampled), the BSDF's lobe
    /// choice (Lambert is the only lobe) and the number after roulette's.
    /// A pair of dimensions both unused is not computed.
    unused: u64,
    /// Which build of the lane loops traces the packets.
    build: crate::simd::Build,
    /// Whether paths carry four wavelengths (`[render] spectral`).
    spectral: bool,
}

impl PacketScene {
    /// The packet form of `scene`, or `None` when the scene has something
    /// the packets do not cover (see the module documentation).
    #[must_use]
    pub fn new(scene: &Scene) -> Option<Self> {
        if !scene.lights.is_empty() || scene.environment() != Color::ZERO {
            return None;
        }
        let meshes = scene.meshes();
        if meshes.triangles.len() > MAX_PRIMITIVES {
            return None;
        }
        // Each mesh object's triangles, chosen by owner: the scene keeps
        // triangles in BVH leaf order, where objects' triangles mix.
        let mut triangles_of = vec![Vec::new(); scene.objects.len()];
        for t in 0..meshes.triangles.len() as u32 {
            triangles_of[meshes.owner(t) as usize].push(t);
        }
        let mut planar = Vec::new();
        let mut surfaces = Vec::new();
        let mut tints = Vec::new();
        let mut corners = Vec::new();
        let mut first_primitive = Vec::with_capacity(scene.objects.len());
        for (index, object) in scene.objects.iter().enumerate() {
            first_primitive.push(planar.len() as u64);
            let m = &scene.materials[object.material];
            let lambertian = matches!(m.model, Model::Classic)
                && m.specular == Color::ZERO
                && m.specular_texture.is_none()
                && m.diffuse_texture.is_none()
                && !m.fresnel
                && m.reflectivity == Color::ZERO
                && m.transmission == Color::ZERO;
            if object.transform.is_some() || object.motion.is_some() || !lambertian {
                return None;
            }
            // What every primitive of the object shares.
            let kd = m.diffuse * Energy::of(m, m.diffuse, m.specular).scale();
            let kd_tint = tint_index(&mut tints, Tint::Reflectance(Albedo::of(kd)))?;
            let emission_tint = tint_index(&mut tints, Tint::Light(Illuminant::of(m.emission)))?;
            let mut add = |origin: Vec3, edge_u: Vec3, edge_v: Vec3, limit: f64| {
                corners.extend([origin, origin + edge_u, origin + edge_v]);
                if limit > 1.0 {
                    corners.push(origin + edge_u + edge_v);
                }
                let p = Planar::new(origin, edge_u, edge_v, limit);
                let normal = p.normal;
                planar.push(p);
                surfaces.push(Surface {
                    normal: normal.normalize(),
                    kd,
                    black: crate::color::luminance(kd) <= 0.0,
                    emission: m.emission,
                    kd_tint,
                    emission_tint,
                    two_sided_emission: m.two_sided_emission,
                    emitter_area: 0.0,
                });
            };
            match &object.shape {
                Shape::Quad(q) => add(q.origin, q.edge_u, q.edge_v, 2.0),
                Shape::Triangle(t) => add(t.a, t.b - t.a, t.c - t.a, 1.0),
                Shape::Mesh(range) if !range.smooth => {
                    for &t in &triangles_of[index] {
                        let [a, b, c] = meshes.corners(t);
                        add(a, b - a, c - a, 1.0);
                    }
                }
                _ => return None,
            }
            if planar.len() > MAX_PRIMITIVES {
                return None;
            }
        }
        if scene.emitters.len() > MAX_EMITTERS {
            return None;
        }
        let mut emitters = Vec::new();
        for e in &scene.emitters {
            let m = &scene.materials[scene.objects[e.object].material];
            let (origin, edge_u, edge_v, triangle, normal) = match &e.shape {
                EmitterShape::Parallelogram { origin, u, v, normal } => (*origin, *u, *v, false, *normal),
                EmitterShape::Triangle([a, b, c]) => (*a, *b - *a, *c - *a, true, (*b - *a).cross(*c - *a).normalize()),
                _ => return None,
            };
            let primitive = first_primitive[e.object];
            surfaces[primitive as usize].emitter_area = e.area;
            emitters.push(Emitter { primitive, origin, edge_u, edge_v, triangle, normal, area: e.area, emission: m.emission, tint: surfaces[primitive as usize].emission_tint, two_sided: m.two_sided_emission });
        }
        // A corner within 1e-9 of the scene's size of a plane counts as on
        // it: a segment that crosses the plane by less than that is grazing
        // it (the scalar integrator's ray offsets are 100 times larger).
        let scale = corners.iter().fold(1.0f64, |m, c| m.max(c.abs().max_element()));
        let occluders: Vec<(u64, Planar)> = planar
            .iter()
            .enumerate()
            .filter(|(_, p)| {
                let side = |c: &Vec3| (p.normal.dot(*c) - p.offsets[0]) / p.normal.length();
                let bounding = corners.iter().all(|c| side(c) >= -1e-9 * scale) || corners.iter().all(|c| side(c) <= 1e-9 * scale);
                !bounding
            })
            .map(|(k, p)| (k as u64, *p))
            .collect();
        #[cfg(target_arch = "x86_64")]
        let pairs = {
            use super::packet_avx512::PlanarPair;
            let all: Vec<(u64, Planar)> = planar.iter().enumerate().map(|(k, p)| (k as u64, *p)).collect();
            [PlanarPair::pairs(&all), PlanarPair::pairs(&occluders)]
        };
        if scene.render.spectral && tints.len() > MAX_TINTS {
            return None;
        }
        // The lights are the emitters alone, each sampled at every vertex
        // with its numbers.
        let numbers = VertexNumbers::of(scene);
        if numbers.choice().picks_one() || numbers.lights() != EMITTER_NUMBERS * emitters.len() {
            return None;
        }
        Some(Self {
            build: crate::simd::Build::best(),
            #[cfg(target_arch = "x86_64")]
            pairs,
            planar,
            occluders,
            surfaces,
            tints,
            // Each emitter's third and fourth numbers, the light choice's,
            // the BSDF's first (the lobe: Lambert is the only one) and the
            // one after roulette's.
            unused: (0..emitters.len()).fold(1 << numbers.pick() | 1 << numbers.bsdf() | 1 << (numbers.roulette() + 1), |m, k| m | 0b11 << (EMITTER_NUMBERS * k + 2)),
            numbers,
            emitters,
            max_depth: scene.render.max_depth,
            rr_depth: scene.render.rr_depth,
            spectral: scene.render.spectral,
        })
    }

    /// These packets traced by `build` instead of the best build.
    #[must_use]
    pub fn with_build(mut self, build: crate::simd::Build) -> Self {
        self.build = build;
        self
    }

    /// Which build traces the packets: `"AVX-512"`, `"AVX2"` or
    /// `"portable"` (see [`crate::simd`]).
    #[must_use]
    pub fn build_name(&self) -> &'static str {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            return if avx512() { "AVX-512" } else { "AVX2" };
        }
        "portable"
    }

    /// Calls `sink` with the radiance of each of samples `samples` of pixel
    /// (x, y), in order, sample `s` taken at film point `place(s)`. A sample
    /// that is NaN or infinite gives black and is counted as discarded.
    /// Runs the AVX2 or AVX-512 build where the processor has it.
    #[allow(unsafe_code)]
    pub fn pixel(&self, scene: &Scene, xy: (u32, u32), samples: Range<u32>, place: impl Fn(u32) -> (f64, f64), rays: &mut RayCount, sink: impl FnMut(Color)) {
        if self.spectral {
            self.pixel_in::<4>(scene, xy, samples, place, rays, sink);
        } else {
            self.pixel_in::<3>(scene, xy, samples, place, rays, sink);
        }
    }

    /// [`Self::pixel`] with paths of `C` channels, in the best build.
    #[inline(always)]
    #[allow(unsafe_code)]
    fn pixel_in<const C: usize>(&self, scene: &Scene, xy: (u32, u32), samples: Range<u32>, place: impl Fn(u32) -> (f64, f64), rays: &mut RayCount, sink: impl FnMut(Color)) {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            if avx512() {
                // SAFETY: the processor has the features `pixel_avx512` is compiled for.
                return unsafe { self.pixel_avx512::<C>(scene, xy, samples, place, rays, sink) };
            }
            // SAFETY: the processor has the features `pixel_avx2` is compiled for.
            return unsafe { self.pixel_avx2::<C>(scene, xy, samples, place, rays, sink) };
        }
        self.pixel_lanes::<PORTABLE, C>(scene, xy, samples, place, rays, sink);
    }

    /// [`Self::pixel_lanes`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn pixel_avx2<const C: usize>(&self, scene: &Scene, xy: (u32, u32), samples: Range<u32>, place: impl Fn(u32) -> (f64, f64), rays: &mut RayCount, sink: impl FnMut(Color)) {
        self.pixel_lanes::<AVX2, C>(scene, xy, samples, place, rays, sink);
    }

    /// [`Self::pixel_lanes`] compiled for AVX-512: eight `f64` lanes are
    /// one register, and there are 32 of them.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq,avx512bw")]
    fn pixel_avx512<const C: usize>(&self, scene: &Scene, xy: (u32, u32), samples: Range<u32>, place: impl Fn(u32) -> (f64, f64), rays: &mut RayCount, sink: impl FnMut(Color)) {
        self.pixel_lanes::<AVX512, C>(scene, xy, samples, place, rays, sink);
    }

    /// [`Self::pixel`]: the samples' camera rays, then their paths as
    /// wavefronts of up to 64.
    #[inline(always)]
    fn pixel_lanes<const BUILD: u8, const C: usize>(&self, scene: &Scene, (x, y): (u32, u32), samples: Range<u32>, place: impl Fn(u32) -> (f64, f64), rays: &mut RayCount, mut sink: impl FnMut(Color)) {
        let (w, h) = (scene.render.width, scene.render.height);
        let sampler = LaneSampler::new(scene.render.sampler, scene.render.seed, x, y);
        let mut paths = Paths::<C>::default();
        // Each sample's wavelengths and the scene's colours there: a
        // spectral render's only (RGB renders neither fill nor read them).
        let mut store: [Tints; WAVE];
        let tints: &mut [Tints] = if C == 4 {
            store = [Tints::UNSET; WAVE];
            &mut store
        } else {
            &mut []
        };
        let mut first = samples.start;
        while first < samples.end {
            let n = ((samples.end - first) as usize).min(WAVE);
            for i in 0..n {
                let s = first + i as u32;
                let at = place(s);
                let ray = scene.camera.ray(at.0, at.1, w, h);
                // (Camera rays are unit length.)
                paths.start(i, ray.origin, ray.dir, sampler.key(s));
            }
            // A loop of its own: the samples' spectra are independent, so
            // their long chains (a logarithm, square roots) overlap.
            if C == 4 {
                self.tints_of_samples(scene, (x, y), first, &mut tints[..n]);
            }
            self.trace_wave::<BUILD, C>(&mut paths, tints, n, &sampler, rays);
            let mut rgb = [Color::ZERO; WAVE];
            for i in 0..n {
                let r = &paths.result[i];
                rgb[i] = if C == 3 {
                    Vec3::new(r[0], r[1], r[2])
                } else {
                    tints[i].wavelengths.to_rgb(SampledSpectrum::new(r[0], r[1], r[2], r.get(3).copied().unwrap_or(0.0)))
                };
            }
            for &c in &rgb[..n] {
                if c.is_finite() {
                    sink(c);
                } else {
                    rays.discarded += 1;
                    sink(Color::ZERO);
                }
            }
            first += n as u32;
        }
    }

    /// Samples `first ..`'s wavelengths (one for each of `tints`), drawn as
    /// `render::spectral_sample` draws them, and the scene's colours there,
    /// eight samples at a time.
    #[inline(always)]
    fn tints_of_samples(&self, scene: &Scene, (x, y): (u32, u32), first: u32, tints: &mut [Tints]) {
        for (c, chunk) in tints.chunks_mut(LANES).enumerate() {
            let s0 = first + (c * LANES) as u32;
            let mut u = [0.0; LANES];
            for (i, u) in u.iter_mut().enumerate() {
                *u = crate::sampling::time_and_wavelength(scene.render.sampler, scene.render.seed, x, y, s0 + i as u32).1;
            }
            let wavelengths = SampledWavelengths::sample_many(u);
            for (t, wavelengths) in chunk.iter_mut().zip(wavelengths) {
                t.wavelengths = wavelengths;
                for (at, tint) in t.at.iter_mut().zip(&self.tints) {
                    *at = match tint {
                        Tint::Reflectance(a) => wavelengths.albedo_of(a),
                        Tint::Light(e) => wavelengths.illuminant_of(e),
                    };
                }
            }
        }
    }

    /// The bounce loop of [`super::path`] over a wavefront of paths: at each
    /// depth the paths still alive, kept at the front of `paths`, are taken
    /// eight at a time into a [`Packet`] and advanced one bounce; the
    /// survivors are written back packed, the others' radiance is put in
    /// their sample's slot. Every path at a depth has drawn the same
    /// dimensions, so one run of dimensions serves all.
    #[inline(always)]
    fn trace_wave<const BUILD: u8, const C: usize>(&self, paths: &mut Paths<C>, tints: &[Tints], n: usize, sampler: &LaneSampler, rays: &mut RayCount) {
        let mut count = n;
        let mut dim = 0u32;
        let mut u = [[0.0; LANES]; MAX_NUMBERS];
        for depth in 1..=self.max_depth {
            if count == 0 {
                break;
            }
            rays.camera_and_bounce += count as u64;
            let numbers = if depth == self.max_depth { 0 } else { self.numbers.count() };
            // Russian roulette's number waits for `rr_depth`.
            let unused = self.unused | u64::from(depth < self.rr_depth) << self.numbers.roulette();
            let mut still = 0;
            for from in (0..count).step_by(LANES) {
                let lanes = (count - from).min(LANES);
                let mut packet = Packet::load(paths, from, lanes);
                sampler.fill(dim, &packet.key, &mut u[..numbers], unused);
                self.bounce::<BUILD, C>(&mut packet, tints, depth, &u, rays);
                // Survivors go back packed (never ahead of where they were read).
                if still == from && lanes == LANES && packet.alive == [true; LANES] {
                    packet.store_all(paths, from);
                    still += LANES;
                    continue;
                }
                for l in 0..lanes {
                    if packet.alive[l] {
                        packet.store(l, paths, still);
                        still += 1;
                    } else {
                        paths.finish(packet.sample[l], std::array::from_fn(|c| packet.radiance[c][l]));
                    }
                }
            }
            count = still;
            dim += numbers as u32;
        }
        for i in 0..count {
            let c = std::array::from_fn(|c| paths.radiance[c][i]);
            paths.finish(paths.sample[i], c);
        }
    }

    /// One bounce of a packet at depth `depth`, with this depth's numbers `u`.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)]
    fn bounce<const BUILD: u8, const C: usize>(&self, pk: &mut Packet<C>, tints: &[Tints], depth: u32, u: &[Lanes; MAX_NUMBERS], rays: &mut RayCount) {
        // Per-lane values of the vertex.
        let mut point = [[0.0; LANES]; 3];
        let mut n = [[0.0; LANES]; 3];
        let mut kd = [[0.0; LANES]; C];
        let tints_of = |l: usize| &tints[pk.sample[l] as usize];
        let id = self.nearest::<BUILD>(&pk.o, &pk.d, &pk.exclude, &pk.alive);
        // Gather the surfaces hit; add what they emit toward the path.
        for l in 0..LANES {
            pk.alive[l] &= id[l] != NONE;
            let k = if id[l] == NONE { 0 } else { id[l] as usize };
            let (s, plane) = (&self.surfaces[k], &self.planar[k]);
            let (ray_o, ray_d) = (lane(&pk.o, l), lane(&pk.d, l));
            // The distance from the chosen surface's plane, in `f64`.
            let t = (plane.offsets[0] - dot(plane.normal, ray_o, BUILD >= AVX2)) / dot(plane.normal, ray_d, BUILD >= AVX2);
            let p = ray_o + t * ray_d;
            let wo = -ray_d;
            let cos_o = s.normal.dot(wo);
            if pk.alive[l] && s.emission != Color::ZERO && (s.two_sided_emission || cos_o > 0.0) {
                let w = if depth == 1 || s.emitter_area == 0.0 {
                    1.0
                } else {
                    let to = p - lane(&pk.prev_point, l);
                    let cos = s.normal.dot(-to.normalize()).abs();
                    let pdf = if cos == 0.0 { 0.0 } else { to.length_squared() / (cos * s.emitter_area) };
                    power_heuristic(pk.prev_pdf[l], pdf)
                };
                let e = channels::<C>(s.emission, || tints_of(l).at[s.emission_tint as usize]);
                for c in 0..C {
                    pk.radiance[c][l] += pk.beta[c][l] * e[c] * w;
                }
            }
            pk.alive[l] &= !s.black & (depth < self.max_depth);
            set_lane(&mut point, l, p);
            set_lane(&mut n, l, if cos_o < 0.0 { -s.normal } else { s.normal });
            let kd_l = channels::<C>(s.kd, || tints_of(l).at[s.kd_tint as usize]);
            for c in 0..C {
                kd[c][l] = kd_l[c];
            }
        }
        if depth == self.max_depth {
            return;
        }
        for (k, e) in self.emitters.iter().enumerate() {
            self.next_event::<BUILD, C>(e, tints, &pk.sample, &point, &n, &kd, &pk.beta, &id, &pk.alive, [&u[EMITTER_NUMBERS * k], &u[EMITTER_NUMBERS * k + 1]], &mut pk.radiance, rays);
        }
        // Cosine-weighted BSDF sample (the lobe choice is drawn, as in
        // `Bsdf::sample`, though Lambert is the only lobe).
        let b0 = self.numbers.bsdf();
        let (u1, u2) = (&u[b0 + 1], &u[b0 + 2]);
        for l in 0..LANES {
            let nl = lane(&n, l);
            let wi = Frame::new(nl).to_world(cosine_hemisphere(u1[l], u2[l]));
            let cos = nl.dot(wi);
            let pdf = if cos > 0.0 { cos * FRAC_1_PI } else { 0.0 };
            // f cos / pdf = (kd / π) cos / (cos / π) = kd.
            pk.alive[l] &= pdf > 0.0;
            for c in 0..C {
                pk.beta[c][l] *= kd[c][l];
            }
            set_lane(&mut pk.d, l, wi);
            pk.prev_pdf[l] = pdf;
        }
        // Russian roulette: end dim paths, reweighting the survivors.
        if depth >= self.rr_depth {
            let u = &u[self.numbers.roulette()];
            for l in 0..LANES {
                // As `max_element` takes it: x.max(y.max(z)).
                let brightest = (0..C - 1).rev().fold(pk.beta[C - 1][l], |m, c| pk.beta[c][l].max(m));
                let q = (1.0 - brightest).max(0.05);
                pk.alive[l] &= u[l] >= q;
                for c in 0..C {
                    pk.beta[c][l] /= 1.0 - q;
                }
            }
        }
        pk.o = point;
        pk.prev_point = point;
        pk.exclude = id;
    }

    /// The nearest surface along each `alive` lane's ray (`NONE` where
    /// there is none or the lane is dead), ignoring primitive `exclude`.
    /// The distances are kept as fractions (the nearest compared by cross
    /// multiplication), so the loop over primitives divides nothing.
    #[inline(always)]
    #[allow(unsafe_code)]
    fn nearest<const BUILD: u8>(&self, o: &Vec3s, d: &Vec3s, exclude: &Ids, alive: &Mask) -> Ids {
        #[cfg(target_arch = "x86_64")]
        if BUILD == AVX512 {
            // SAFETY: `BUILD` is `AVX512` only inside `pixel_avx512`, which runs
            // where the processor has those features.
            return unsafe { super::packet_avx512::nearest(&self.pairs[0], o, d, exclude, alive) };
        }
        let mut num: Lanes = std::array::from_fn(|l| if alive[l] { f64::INFINITY } else { -1.0 });
        let mut den = [1.0; LANES];
        let mut id = [NONE; LANES];
        for (k, p) in self.planar.iter().enumerate() {
            let k = k as u64;
            for l in 0..LANES {
                let (t_num, t_den, inside) = p.hit(o, d, l, BUILD >= AVX2);
                let hit = inside & (t_num * den[l] < num[l] * t_den) & (exclude[l] != k);
                num[l] = if hit { t_num } else { num[l] };
                den[l] = if hit { t_den } else { den[l] };
                id[l] = if hit { k } else { id[l] };
            }
        }
        id
    }

    /// The shadow test: each lane's `dist` becomes −1 where a primitive that
    /// can block (`occluders`), other than `skip` and the lane's own `id`,
    /// lies on its segment `o + t·d`, `0 < t < dist` (so that nothing
    /// further blocks it, and the flag stays in the `f64` lanes).
    #[inline(always)]
    #[allow(unsafe_code)]
    fn occlude<const BUILD: u8>(&self, skip: u64, o: &Vec3s, d: &Vec3s, id: &Ids, dist: &mut Lanes) {
        #[cfg(target_arch = "x86_64")]
        if BUILD == AVX512 {
            // SAFETY: as in `nearest`.
            return unsafe { super::packet_avx512::occlude(&self.pairs[1], skip, o, d, id, dist) };
        }
        for &(k, ref p) in &self.occluders {
            if k == skip {
                continue;
            }
            for l in 0..LANES {
                let (t_num, t_den, inside) = p.hit(o, d, l, BUILD >= AVX2);
                let blocked = inside & (t_num < dist[l] * t_den) & (id[l] != k);
                dist[l] = if blocked { -1.0 } else { dist[l] };
            }
        }
    }

    /// Next-event estimation from each lane's vertex to emitter `e`, at
    /// the uniform numbers `u`: adds `beta · f · Le · cos / pdf` with the
    /// power heuristic against BSDF sampling where the shadow ray is clear.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn next_event<const BUILD: u8, const C: usize>(
        &self,
        e: &Emitter,
        tints: &[Tints],
        sample: &[u8; LANES],
        point: &Vec3s,
        n: &Vec3s,
        kd: &Channels<C>,
        beta: &Channels<C>,
        id: &Ids,
        alive: &Mask,
        u: [&Lanes; 2],
        radiance: &mut Channels<C>,
        rays: &mut RayCount,
    ) {
        let mut to_light = [[0.0; LANES]; 3];
        let mut dist = [0.0; LANES];
        let mut add = [[0.0; LANES]; C];
        let mut valid = [false; LANES];
        // The emitter's light in each lane's channels.
        let mut le = [[0.0; LANES]; C];
        for l in 0..LANES {
            let v = channels::<C>(e.emission, || tints[sample[l] as usize].at[e.tint as usize]);
            for c in 0..C {
                le[c][l] = v[c];
            }
        }
        for l in 0..LANES {
            let (p, nl) = (lane(point, l), lane(n, l));
            let (a, b) = if e.triangle {
                // Uniform on the triangle (as `AreaLight::sample` draws it).
                let s = u[0][l].sqrt();
                (u[1][l] * s, s - u[1][l] * s)
            } else {
                (u[0][l], u[1][l])
            };
            let q = e.origin + e.edge_u * a + e.edge_v * b;
            // The shadow ray runs along `to` itself, to t = 1. With
            // d² = |to|², c = n·to and c_e = |n_e·to|, the light's density
            // (by area, in solid angle) is d³ / (c_e A), the BSDF's
            // c / (π d), and f · Le · cos / pdf · (power heuristic) is
            // f · Le · c c_e A d⁴ / (d⁸ + (c c_e A / π)²): one division, no root.
            let to = q - p;
            let d2 = to.length_squared();
            let c = nl.dot(to);
            let facing = e.normal.dot(to);
            let g = c * facing.abs() * e.area;
            let d8 = (d2 * d2) * (d2 * d2);
            let weight = g * (d2 * d2) / (d8 + (g * FRAC_1_PI) * (g * FRAC_1_PI));
            valid[l] = alive[l] & (facing != 0.0) & (d2 > 0.0) & (c > 0.0) & (e.two_sided | (facing < 0.0));
            set_lane(&mut to_light, l, to);
            for c in 0..C {
                add[c][l] = kd[c][l] * FRAC_1_PI * le[c][l] * weight * beta[c][l];
            }
            dist[l] = if valid[l] { 1.0 } else { -1.0 };
        }
        rays.shadow += valid.iter().filter(|&&v| v).count() as u64;
        self.occlude::<BUILD>(e.primitive, point, &to_light, id, &mut dist);
        for l in 0..LANES {
            let clear = dist[l] > 0.0;
            for c in 0..C {
                radiance[c][l] += if clear { add[c][l] } else { 0.0 };
            }
        }
    }
}

/// Whether the processor has the AVX-512 features `pixel_avx512` is compiled for.
#[cfg(target_arch = "x86_64")]
fn avx512() -> bool {
    is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl") && is_x86_feature_detected!("avx512dq") && is_x86_feature_detected!("avx512bw")
}

impl Planar {
    /// A primitive `origin + a·edge_u + b·edge_v` as [`Quad::new`] sets it up.
    fn new(origin: Vec3, edge_u: Vec3, edge_v: Vec3, limit: f64) -> Self {
        let (normal, dual_u, dual_v) = Quad::new(origin, edge_u, edge_v).basis();
        Self { normal, dual_u, dual_v, offsets: [dot(normal, origin, true), dot(dual_u, origin, true), dot(dual_v, origin, true)], limit }
    }

    /// Lane `l`'s ray against the primitive: the distance to its plane as a
    /// fraction `t_num / t_den` with `t_den ≥ 0`, and whether the ray meets
    /// the primitive at a positive distance. The point's coordinates
    /// `(a, b)` in the edge basis are tested scaled by `t_den`, so nothing
    /// is divided. `fused`: by fused multiply-adds (the builds that have them).
    #[inline(always)]
    fn hit(&self, o: &Vec3s, d: &Vec3s, l: usize, fused: bool) -> (f64, f64, bool) {
        let (ro, rd) = (lane(o, l), lane(d, l));
        let den = dot(self.normal, rd, fused);
        let sign = 1f64.copysign(den);
        let (t_num, t_den) = ((self.offsets[0] - dot(self.normal, ro, fused)) * sign, den.abs());
        // (ro + t·rd − origin)·dual, times t_den.
        let a = mul_add(dot(self.dual_u, ro, fused) - self.offsets[1], t_den, t_num * dot(self.dual_u, rd, fused), fused);
        let b = mul_add(dot(self.dual_v, ro, fused) - self.offsets[2], t_den, t_num * dot(self.dual_v, rd, fused), fused);
        (t_num, t_den, (t_num > 0.0) & (a >= 0.0) & (b >= 0.0) & (a <= t_den) & (b <= t_den) & (a + b <= self.limit * t_den))
    }
}

/// `a · b`: with `fused`, `(a.x b.x + a.y b.y) + a.z b.z` by fused
/// multiply-adds, rounded twice instead of four times (one instruction per
/// term where the processor has FMA); else by plain products and sums.
#[inline(always)]
pub(super) fn dot(a: Vec3, b: Vec3, fused: bool) -> f64 {
    mul_add(a.z, b.z, mul_add(a.y, b.y, a.x * b.x, fused), fused)
}

/// `a·b + c`, fused (one rounding) or not. (The portable build has no FMA
/// instruction; its software `mul_add` would be slower than all else.)
#[inline(always)]
fn mul_add(a: f64, b: f64, c: f64, fused: bool) -> f64 {
    if fused { a.mul_add(b, c) } else { a * b + c }
}
