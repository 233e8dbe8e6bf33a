//! # Luxel — the lighting models of a first graphics course, exact and fast
//!
//! Luxel takes a scene (camera, shapes, materials, lights) and computes the
//! light that reaches the eye. This crate is the engine; the `luxel`
//! command (crate `luxel-cli`) drives it.
//!
//! ## Where each lighting concept lives
//!
//! | concept (as the lecture names it) | module |
//! |---|---|
//! | the Phong reflection model: ambient + Lambertian diffuse + specular `max(0, v·r)^α` | [`materials::phong`] |
//! | Blinn-Phong's half-vector highlight `max(0, n·h)^α` | [`materials::blinn_phong`] |
//! | material coefficients `ka`, `kd`, `ks`, shininess `α` | [`materials`] |
//! | ambient light `Ia` | [`lights::AmbientLight`] |
//! | directional light (the sun) | [`lights::DirectionalLight`] |
//! | point light, distance falloff (1/d², none, OpenGL's polynomial, glTF range) | [`lights::PointLight`], [`lights::DistanceFalloff`] |
//! | spot light and its cone (glTF, smoothstep, OpenGL exponent) | [`lights::SpotLight`], [`lights::ConeCurve`] |
//! | shadows (shadow rays) | [`scene::Scene::occluder`], [`integrators::phong`] |
//! | `reflect(−l, n)`, `clamp`, `smoothstep` with GLSL semantics | [`math`] |
//! | the per-pixel local model with shadows | [`integrators::phong`] |
//! | reflection (`reflect(d, n)`) and refraction (Snell, total internal reflection), recursively | [`integrators::whitted`], [`math::refract`] |
//! | the Fresnel equations | [`materials::fresnel`] |
//! | textures: images and checkerboards | [`textures`] |
//! | the rendering equation by path tracing (NEE, MIS, Russian roulette) | [`integrators::path`]; eight samples at a time in SIMD lanes for scenes of flat Lambertian surfaces and area lights, in RGB or spectrally: [`integrators::packet`] |
//! | BRDFs: Lambert, normalised Phong and Blinn-Phong, GGX, glTF metallic-roughness, mirror, dielectric | [`materials::bsdf`] and one module each |
//! | area lights and environment maps | [`lights::AreaLight`], [`lights::EnvironmentMap`] |
//! | every light sampled through one interface: `sample_li`, `pdf_li`, `le` (pbrt-v4's) | [`lights::LightSource`], [`scene::Scene::light_sources`] |
//! | which lights a vertex samples: one chosen uniformly, or all (pbrt-v4's light sampler) | [`lights::LightSampler`], [`lights::LightChoice`] |
//! | low-discrepancy sampling (Owen-scrambled Sobol) | [`sampling::Sampler`], in lanes [`sampling::LaneSampler`] |
//! | the hot loops compiled for AVX2 / AVX-512 as well, chosen at run time | [`simd`] |
//! | the lecture's GLSL shader, rasterised exactly as OpenGL does | [`raster::gl_exact`] |
//! | shapes: sphere, plane, quad, triangle, box; transforms | [`geometry`] |
//! | triangle meshes, the watertight ray–triangle test | [`geometry::TriangleMesh`], [`geometry::RayFrame`] |
//! | the bounding volume hierarchy: the SAH build | [`geometry::bvh`] |
//! | the ray engine: 8-wide `f32` nodes, four-triangle `f32` leaves with exact `f64` hits, packets and streams | [`accel`] |
//! | OBJ/MTL, PLY and glTF (with KHR_lights_punctual) import | [`scene::import`] |
//! | warnings for what a black or odd image hides (an unlit scene, an empty one, dimmed materials, exposure) | [`advice`] |
//! | ray-throughput benchmarks | [`bench`](mod@bench) |
//! | pinhole and orthographic cameras | [`camera`] |
//! | linear RGB, sRGB, `#rrggbb` | [`color`] |
//! | stratified pixel samples, determinism | [`sampling`], [`render`] |
//! | pixel filters, exposure, tone maps, PNG / EXR / PFM | [`film`] |
//! | the scene file (TOML or JSON) and its errors | [`scene`] |
//! | where a scene's files are read: the disk, memory, a recording | [`scene::files`] |
//! | a render as a program embedding the engine runs it: cancellable progress, the caller's thread pool, bands of rows, images as bytes | [`job`], [`render::render_rows`], [`film::encode`] |
//! | one pixel explained term by term | [`inspect::explain`] |
//! | component images (ambient, diffuse, specular, per light, normal, depth, albedo) | [`inspect::components`] |
//! | parameter sweeps and contact sheets | [`inspect::sweep`] |
//! | BRDF lobes, falloff and cone curves | [`inspect::plot_brdf`], [`inspect::plot_light`] |
//!
//! ## Conventions
//!
//! Right-handed, +Y up, cameras look down −Z; metres; degrees in files,
//! radians in code; linear RGB inside, sRGB only in PNG files and
//! `"#rrggbb"` strings. `n`, `l`, `v`, `r`, `h` are the lecture's unit
//! vectors: normal, toward the light, toward the viewer, mirrored light,
//! half vector.
//!
//! ## Example
//!
//! ```
//! use luxel::prelude::*;
//!
//! let mut scene = scene::default_scene();
//! scene.render.width = 32;
//! scene.render.height = 18;
//! scene.render.spp = 1;
//! let (film, stats) = render::render(&scene, &RenderOptions::default()).unwrap();
//! assert_eq!(film.width(), 32);
//! assert!(stats.rays.camera_and_bounce == 32 * 18);
//! ```

#![deny(unsafe_code)]
#![warn(missing_docs)]
// `!(a <= b)` is how the geometry code says "false for NaN too", on purpose;
// index loops over fixed 3- and 4-lane arrays read as the maths does.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod accel;
pub mod advice;
pub mod bench;
pub mod camera;
pub mod color;
pub mod film;
pub mod inspect;
pub mod geometry;
mod huge_pages;
pub mod integrators;
pub mod job;
pub mod lights;
pub mod materials;
pub mod math;
pub mod raster;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod simd;
pub mod spectrum;
pub mod textures;

/// The names most programs need.
pub mod prelude {
    pub use crate::color::Color;
    pub use crate::film::{write_image, Film, OutputOptions, Tonemap};
    pub use crate::math::{Ray, Vec3};
    pub use crate::render::{self, RenderOptions};
    pub use crate::scene::{self, Scene};
}
