//! Component images: the picture the scene's integrator renders, taken
//! apart into parts that add up to it, plus the first surface's normal,
//! depth and albedo — all from the same samples, in one pass.
//!
//! Each integrator's parts are what it really computes. Two sets of them
//! each add up to the picture (to float rounding): the parts **by term**
//! and the parts **by source**.
//!
//! | integrator | by term | by source |
//! |---|---|---|
//! | `phong`, `raster` | `emission`, `ambient` (`ka·Ia`), `diffuse` (`Σ kd·I·max(0, n·l)`), `specular` (`Σ ks·I·max(0, v·r)^α`), `background` | `emission`, `ambient`, `background`, `light-N-NAME` (light N's diffuse + specular) |
//! | `whitted` | the same local terms (with whitted's shadows), and `reflection-refraction`: the light of the reflected and refracted rays | the same, by light |
//! | `path` | `emission` and `background` seen directly; `direct-diffuse`, `direct-specular` (light reaching the first surface straight from a source, split by the first surface's Lambert lobe and its glossy and delta lobes); `indirect-diffuse`, `indirect-specular` (everything that bounced more) | `light-N-NAME` (point, spot, directional lights, environment maps), `emitter-N-NAME` (object N's emission: area lights), `environment` (`background` plus the ambient lights) |
//!
//! The rasteriser's parts are the `phong` integrator's (the ray-traced
//! local model at the same samples): `picture` is then the `phong` picture,
//! not the rasterised one, and the command line says so.
//!
//! Besides: `normal` (the first surface's shading normal, world space, in
//! [−1, 1]), `depth` (distance along the camera's viewing axis, metres, all
//! channels) and `albedo` (`kd` there); 0 where the ray escapes. Every
//! image is the mean over the pixel's samples.

use crate::color::Color;
use crate::film::{write_image, Film, OutputError, OutputOptions};
use crate::integrators::path::{self, Source, Tally};
use crate::integrators::phong::{ambient_term, first_hit, shade, FirstHit, ShadingPoint, Shadows};
use crate::integrators::{whitted, RayCount};
use crate::geometry::Hit;
use crate::lights::LightKind;
use crate::math::Ray;
use crate::render::{for_each_row, sample_position, RenderError, RenderOptions, RenderStats};
use crate::sampling::Sampler;
use crate::scene::{IntegratorKind, Scene};
use std::path::{Path, PathBuf};

/// Which sums an image belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sums {
    /// One of the parts by term.
    pub by_term: bool,
    /// One of the parts by source.
    pub by_source: bool,
}

const TERM: Sums = Sums { by_term: true, by_source: false };
const SOURCE: Sums = Sums { by_term: false, by_source: true };
const BOTH: Sums = Sums { by_term: true, by_source: true };
const NEITHER: Sums = Sums { by_term: false, by_source: false };

/// One component image.
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Its file stem (`diffuse`, `light-2-key`, …).
    pub name: String,
    /// Which sums it belongs to.
    pub sums: Sums,
    /// The image.
    pub film: Film,
}

/// The component images of one render.
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    /// The picture the parts add up to (the `phong` picture for `raster`).
    pub picture: Film,
    /// The parts, then `normal`, `depth` and `albedo`.
    pub images: Vec<Component>,
}

impl Components {
    /// The image named `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&Film> {
        self.images.iter().find(|c| c.name == name).map(|c| &c.film)
    }

    /// The sum of the images in one set (`by_term` or else `by_source`) at pixel `i`.
    #[must_use]
    pub fn sum_at(&self, i: usize, by_term: bool) -> Color {
        self.images
            .iter()
            .filter(|c| if by_term { c.sums.by_term } else { c.sums.by_source })
            .map(|c| {
                let p = c.film.pixels()[i];
                Color::new(p[0].into(), p[1].into(), p[2].into())
            })
            .sum()
    }

    /// Writes `picture` and every component as `DIR/<name>.<extension>`
    /// (`exr` keeps the linear values; `png` applies `options`, with depth
    /// scaled so its farthest point is white) and returns the paths.
    ///
    /// # Errors
    /// [`OutputError`] for the first file that cannot be written.
    pub fn write(&self, dir: &Path, extension: &str, options: &OutputOptions) -> Result<Vec<PathBuf>, OutputError> {
        std::fs::create_dir_all(dir).map_err(|e| OutputError::Io(dir.into(), e.to_string()))?;
        let mut paths = Vec::new();
        for (name, film) in std::iter::once(("picture", &self.picture)).chain(self.images.iter().map(|c| (c.name.as_str(), &c.film))) {
            let path = dir.join(format!("{name}.{extension}"));
            if extension == "png" {
                let (film, options) = for_display(name, film, options);
                write_image(&film, &path, &options)?;
            } else {
                write_image(film, &path, options)?;
            }
            paths.push(path);
        }
        Ok(paths)
    }

    /// The 8-bit sRGB bytes (RGB, top row first) of `picture` or the
    /// component `name` as its PNG file holds them; `None` for no such image.
    #[must_use]
    pub fn srgb8(&self, name: &str, options: &OutputOptions) -> Option<Vec<u8>> {
        let film = if name == "picture" { &self.picture } else { self.get(name)? };
        let (film, options) = for_display(name, film, options);
        Some(crate::film::to_srgb8(&film, &options))
    }
}

/// An image as an 8-bit file shows it: depth scaled so its farthest point
/// is white, every other image at the render's exposure and tone map.
fn for_display(name: &str, film: &Film, options: &OutputOptions) -> (Film, OutputOptions) {
    if name == "depth" {
        (normalised(film), OutputOptions { exposure: 0.0, tonemap: crate::film::Tonemap::Clamp, ..*options })
    } else {
        (film.clone(), *options)
    }
}

/// `film` divided by its largest finite value (a preview of depth).
fn normalised(film: &Film) -> Film {
    let top = film.pixels().iter().flat_map(|p| p.iter()).copied().filter(|v| v.is_finite()).fold(0f32, f32::max);
    let mut out = film.clone();
    if top > 0.0 {
        for p in out.pixels_mut() {
            for v in p.iter_mut() {
                *v /= top;
            }
        }
    }
    out
}

// The term images come first in every record, in this order (`layout`).
const EMISSION: usize = 0;
// The local model's (`phong`, `raster`, `whitted`).
const AMBIENT: usize = 1;
const BACKGROUND: usize = 2;
const DIFFUSE: usize = 3;
const SPECULAR: usize = 4;
const TRANSPORTED: usize = 5;
// The path tracer's: what escapes seen directly, then diffuse and specular
// of direct light and of indirect light.
const SEEN_BACKGROUND: usize = 1;
const DIRECT: usize = 2;
const INDIRECT: usize = 4;

/// The images an integrator gives, in order, and where each part of a
/// sample goes in a pixel's record of colours.
fn layout(scene: &Scene) -> (Vec<(String, Sums)>, Slots) {
    let mut names: Vec<(String, Sums)> = Vec::new();
    let mut push = |name: String, sums: Sums| {
        names.push((name, sums));
        names.len() - 1
    };
    let path = scene.render.integrator == IntegratorKind::Path;
    let terms: &[(&str, Sums)] = if path {
        &[("emission", TERM), ("background", TERM), ("direct-diffuse", TERM), ("direct-specular", TERM), ("indirect-diffuse", TERM), ("indirect-specular", TERM)]
    } else if scene.render.integrator == IntegratorKind::Whitted {
        &[("emission", BOTH), ("ambient", BOTH), ("background", BOTH), ("diffuse", TERM), ("specular", TERM), ("reflection-refraction", BOTH)]
    } else {
        &[("emission", BOTH), ("ambient", BOTH), ("background", BOTH), ("diffuse", TERM), ("specular", TERM)]
    };
    for &(name, sums) in terms {
        push(name.into(), sums);
    }
    // Ambient lights have no image of their own: their share is `ambient`
    // (for `path`, the environment's).
    let light = scene
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| (!matches!(l.kind, LightKind::Ambient(_))).then(|| push(format!("light-{i}-{}", file_safe(&l.name, l.kind_name())), SOURCE)))
        .collect();
    let (emitter, environment) = if path {
        let emitter = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| (scene.materials[o.material].emission != Color::ZERO).then(|| push(format!("emitter-{i}-{}", file_safe(&o.name, "object")), SOURCE)))
            .collect();
        (emitter, Some(push("environment".into(), SOURCE)))
    } else {
        (Vec::new(), None)
    };
    let (normal, depth, albedo) = (push("normal".into(), NEITHER), push("depth".into(), NEITHER), push("albedo".into(), NEITHER));
    let slots = Slots { light, emitter, environment, normal, depth, albedo, picture: names.len() };
    (names, slots)
}

/// Where each part of one sample goes in a pixel's record of colours,
/// beside the term images at the indices above.
struct Slots {
    /// Each light's slot, by index in `Scene::lights` (ambient lights: none).
    light: Vec<Option<usize>>,
    /// Each emitting object's slot, by index in `Scene::objects` (`path`).
    emitter: Vec<Option<usize>>,
    /// The uniform environment's slot (`path`).
    environment: Option<usize>,
    normal: usize,
    depth: usize,
    albedo: usize,
    /// The picture's slot (last; not one of `Components::images`).
    picture: usize,
}

/// Renders the scene's component images and its picture, in one pass.
///
/// # Errors
/// [`RenderError`] when memory or threads cannot be had.
pub fn render_components(scene: &Scene, options: &RenderOptions<'_>) -> Result<(Components, RenderStats), RenderError> {
    let (w, h) = (scene.render.width, scene.render.height);
    let (names, slots) = layout(scene);
    let per_pixel = names.len() + 1;
    let per_row = w as usize * per_pixel;
    let total = per_row * h as usize;
    let mut buffer: Vec<[f32; 3]> = Vec::new();
    buffer
        .try_reserve_exact(total)
        .map_err(|_| RenderError::Film(crate::film::FilmAllocError { bytes: total as u64 * 12 }))?;
    buffer.resize(total, [0.0; 3]);
    let stats = for_each_row(scene, &mut buffer, per_row, options, |y, row, rays, stop| {
        let mut acc = vec![Color::ZERO; per_pixel];
        let mut sample = vec![Color::ZERO; per_pixel];
        for (x, out) in row.chunks_exact_mut(per_pixel).enumerate() {
            if stop.now(x as u32) {
                return;
            }
            acc.fill(Color::ZERO);
            let spp = scene.render.spp.max(1);
            for s in 0..spp {
                let (fx, fy) = sample_position(scene, x as u32, y, s);
                sample.fill(Color::ZERO);
                accumulate(scene, (x as u32, y, s), (fx, fy), &slots, &mut sample, rays);
                // A NaN or infinite path is left out of every image, as the render leaves it out.
                if sample[slots.picture].is_finite() {
                    for (a, c) in acc.iter_mut().zip(&sample) {
                        *a += *c;
                    }
                } else {
                    rays.discarded += 1;
                }
            }
            for (o, a) in out.iter_mut().zip(&acc) {
                let m = *a / f64::from(spp);
                *o = [m.x as f32, m.y as f32, m.z as f32];
            }
        }
    })?;
    let mut films = Vec::with_capacity(per_pixel);
    for slot in 0..per_pixel {
        let mut film = Film::new(w, h).map_err(RenderError::Film)?;
        for (px, record) in film.pixels_mut().iter_mut().zip(buffer.chunks_exact(per_pixel)) {
            *px = record[slot];
        }
        films.push(film);
    }
    let picture = films.pop().expect("the picture's slot");
    let images = names.into_iter().zip(films).map(|((name, sums), film)| Component { name, sums, film }).collect();
    Ok((Components { picture, images }, stats))
}

/// Adds one camera sample's parts to `acc` (slots as [`Slots`] says).
fn accumulate(scene: &Scene, (x, y, s): (u32, u32, u32), (fx, fy): (f64, f64), slots: &Slots, acc: &mut [Color], rays: &mut RayCount) {
    let ray = scene.camera.ray(fx, fy, scene.render.width, scene.render.height);
    if scene.render.integrator == IntegratorKind::Path {
        let mut sampler = Sampler::new(scene.render.sampler, scene.render.seed, x, y, s);
        path::trace(scene, &ray, rays, &mut sampler, &crate::spectrum::Rgb, &mut PathParts { scene, ray: &ray, slots, acc });
        return;
    }
    let (point, material) = match first_hit(scene, &ray, &mut RayCount::default()) {
        FirstHit::Surface(point, material) => (point, material),
        FirstHit::Escaped(c) => {
            rays.camera_and_bounce += 1;
            acc[BACKGROUND] += c;
            acc[slots.picture] += c;
            return;
        }
    };
    let whitted = scene.render.integrator == IntegratorKind::Whitted;
    let shadows = if whitted && scene.render.transmissive_shadows { Shadows::Transmissive } else { Shadows::Opaque };
    let (mut diffuse, mut specular) = (Color::ZERO, Color::ZERO);
    let mut local_rays = RayCount::default();
    let local = shade(scene, &point, material, shadows, &mut local_rays, |term| {
        diffuse += term.diffuse;
        specular += term.specular;
        if let Some(slot) = slots.light[term.light] {
            acc[slot] += term.diffuse + term.specular;
        }
    });
    // The picture, and the rays, as the integrator itself traces them.
    let picture = if whitted {
        whitted::radiance(scene, &ray, rays)
    } else {
        rays.camera_and_bounce += 1;
        rays.add(local_rays);
        local
    };
    acc[EMISSION] += material.emission;
    acc[AMBIENT] += ambient_term(scene, point.colors.ka);
    acc[DIFFUSE] += diffuse;
    acc[SPECULAR] += specular;
    if whitted {
        acc[TRANSPORTED] += picture - local;
    }
    acc[slots.picture] += picture;
    surface(scene, &point, point.colors.kd, slots, acc);
}

/// The first surface's normal, depth and albedo.
fn surface(scene: &Scene, point: &ShadingPoint, kd: Color, slots: &Slots, acc: &mut [Color]) {
    acc[slots.normal] += point.n;
    acc[slots.depth] += Color::splat((point.hit.point - scene.camera.position).dot(scene.camera.forward()));
    acc[slots.albedo] += kd;
}

/// The path integrator's shares, by term and by source, and its first surface.
struct PathParts<'a> {
    scene: &'a Scene,
    ray: &'a Ray,
    slots: &'a Slots,
    acc: &'a mut [Color],
}

impl Tally for PathParts<'_> {
    fn add(&mut self, c: Color, source: Source, bounce: u32, diffuse: Color) {
        match bounce {
            0 => match source {
                Source::Emitter(_) => self.acc[EMISSION] += c,
                Source::Light(_) | Source::Environment => self.acc[SEEN_BACKGROUND] += c,
            },
            _ => {
                let k = if bounce == 1 { DIRECT } else { INDIRECT };
                self.acc[k] += c * diffuse;
                self.acc[k + 1] += c * (Color::ONE - diffuse);
            }
        }
        let slot = match source {
            Source::Light(i) => self.slots.light[i],
            Source::Emitter(o) => self.slots.emitter[o],
            Source::Environment => self.slots.environment,
        };
        // Every source has its slot: the layout lists each light and emitting object.
        if let Some(s) = slot {
            self.acc[s] += c;
        }
        self.acc[self.slots.picture] += c;
    }

    fn first_surface(&mut self, hit: &Hit) {
        let scene = self.scene;
        let material = &scene.materials[scene.objects[hit.object].material];
        let point = ShadingPoint::new(*hit, self.ray, material, scene);
        surface(scene, &point, material.colors_at(&scene.textures, hit.uv, hit.point).kd, self.slots, self.acc);
    }
}

/// A light or object name made safe for a file name: ASCII letters, digits
/// and `-`, each other run of characters one `_`; `fallback` when nothing is left.
fn file_safe(name: &str, fallback: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '-' {
            s.push(c);
        } else if !s.ends_with('_') {
            s.push('_');
        }
    }
    let s = s.trim_matches('_');
    if s.is_empty() { fallback.to_string() } else { s.to_string() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_are_safe_and_readable() {
        assert_eq!(file_safe("point #1", "point"), "point_1");
        assert_eq!(file_safe("  key light!! ", "spot"), "key_light");
        assert_eq!(file_safe("#", "point"), "point");
        assert_eq!(file_safe("fill-2", "x"), "fill-2");
    }

    #[test]
    fn the_depth_preview_spans_black_to_white() {
        let mut f = Film::new(2, 1).unwrap();
        f.pixels_mut().copy_from_slice(&[[2.0; 3], [8.0; 3]]);
        let n = normalised(&f);
        assert_eq!(n.pixels(), &[[0.25; 3], [1.0; 3]]);
    }
}
