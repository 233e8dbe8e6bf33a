//! Component images: the picture taken apart into the terms that add up to
//! it, plus the surface's normal, depth and albedo.
//!
//! | image | holds | where a ray escapes |
//! |---|---|---|
//! | `ambient` | `ka·Ia` | 0 |
//! | `diffuse` | `Σ kd·I·max(0, n·l)` | 0 |
//! | `specular` | `Σ ks·I·max(0, v·r)^α` | 0 |
//! | `background` | the background colour | `[render] background` |
//! | `emission` | the material's own light | 0 |
//! | `light-N-NAME` | light N's diffuse + specular | 0 |
//! | `normal` | the shading normal `n` (world space, components in [−1, 1]) | 0 |
//! | `depth` | distance along the camera's viewing axis, metres (all channels) | 0 |
//! | `albedo` | the diffuse colour `kd` | 0 |
//!
//! Every image is the average over the pixel's samples, so
//! `emission + ambient + diffuse + specular + background` equals the
//! picture, and so does `emission + ambient + background + Σ light-N`.

use crate::color::Color;
use crate::film::{write_image, Film, OutputError, OutputOptions};
use crate::geometry::Hit;
use crate::integrators::phong::{ambient_term, shade, ShadingPoint, Shadows};
use crate::integrators::RayCount;
use crate::lights::LightKind;
use crate::render::{for_each_row, sample_position, RenderError, RenderOptions, RenderStats};
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// The component images of one render.
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    /// `ka·Ia`.
    pub ambient: Film,
    /// All lights' diffuse terms.
    pub diffuse: Film,
    /// All lights' specular terms.
    pub specular: Film,
    /// The background where rays escape.
    pub background: Film,
    /// The materials' own light.
    pub emission: Film,
    /// One image per light (diffuse + specular), indexed like `Scene::lights`;
    /// ambient lights' images are black (their share is in `ambient`).
    pub lights: Vec<Film>,
    /// Shading normal.
    pub normal: Film,
    /// Camera-space depth, metres.
    pub depth: Film,
    /// Diffuse colour `kd`.
    pub albedo: Film,
}

/// Channel offsets (in colours of 3 floats) of one pixel's record.
const AMBIENT: usize = 0;
const DIFFUSE: usize = 1;
const SPECULAR: usize = 2;
const BACKGROUND: usize = 3;
const NORMAL: usize = 4;
const DEPTH: usize = 5;
const ALBEDO: usize = 6;
const EMISSION: usize = 7;
const LIGHTS: usize = 8;

/// Renders the scene's component images (the `phong` integrator's terms).
///
/// # Errors
/// [`RenderError`] when memory or threads cannot be had.
pub fn render_components(scene: &Scene, options: &RenderOptions<'_>) -> Result<(Components, RenderStats), RenderError> {
    let (w, h) = (scene.render.width, scene.render.height);
    let slots = LIGHTS + scene.lights.len();
    let per_row = w as usize * slots;
    let total = per_row * h as usize;
    let mut buffer: Vec<[f32; 3]> = Vec::new();
    buffer
        .try_reserve_exact(total)
        .map_err(|_| RenderError::Film(crate::film::FilmAllocError { bytes: total as u64 * 12 }))?;
    buffer.resize(total, [0.0; 3]);
    let stats = for_each_row(scene, &mut buffer, per_row, options, |y, row, rays| {
        let mut acc = vec![Color::ZERO; slots];
        for (x, out) in row.chunks_exact_mut(slots).enumerate() {
            acc.fill(Color::ZERO);
            let spp = scene.render.spp.max(1);
            for s in 0..spp {
                let (fx, fy) = sample_position(scene, x as u32, y, s);
                accumulate(scene, fx, fy, &mut acc, rays);
            }
            for (o, a) in out.iter_mut().zip(&acc) {
                let m = *a / f64::from(spp);
                *o = [m.x as f32, m.y as f32, m.z as f32];
            }
        }
    })?;
    let mut films: Vec<Film> = Vec::with_capacity(slots);
    for slot in 0..slots {
        let mut film = Film::new(w, h).map_err(RenderError::Film)?;
        for (px, record) in film.pixels_mut().iter_mut().zip(buffer.chunks_exact(slots)) {
            *px = record[slot];
        }
        films.push(film);
    }
    let lights = films.split_off(LIGHTS);
    let mut it = films.into_iter();
    let mut next = || it.next().expect("one film per slot");
    let components = Components {
        ambient: next(),
        diffuse: next(),
        specular: next(),
        background: next(),
        normal: next(),
        depth: next(),
        albedo: next(),
        emission: next(),
        lights,
    };
    Ok((components, stats))
}

/// Adds one camera sample's terms to the pixel's record.
fn accumulate(scene: &Scene, fx: f64, fy: f64, acc: &mut [Color], rays: &mut RayCount) {
    let ray = scene.camera.ray(fx, fy, scene.render.width, scene.render.height);
    rays.primary += 1;
    let Some(hit): Option<Hit> = scene.intersect(&ray, 0.0, f64::INFINITY) else {
        acc[BACKGROUND] += scene.render.background;
        return;
    };
    let material = &scene.materials[scene.objects[hit.object].material];
    let point = ShadingPoint::new(hit, &ray, material, scene);
    acc[AMBIENT] += ambient_term(scene, point.colors.ka);
    acc[EMISSION] += material.emission;
    let (mut diffuse, mut specular) = (Color::ZERO, Color::ZERO);
    shade(scene, &point, material, Shadows::Opaque, rays, |term| {
        diffuse += term.diffuse;
        specular += term.specular;
        acc[LIGHTS + term.light] += term.diffuse + term.specular;
    });
    acc[DIFFUSE] += diffuse;
    acc[SPECULAR] += specular;
    acc[NORMAL] += point.n;
    acc[DEPTH] += Color::splat((hit.point - scene.camera.position).dot(scene.camera.forward()));
    acc[ALBEDO] += point.colors.kd;
}

impl Components {
    /// `(file stem, image)` for every component, in a stable order.
    #[must_use]
    pub fn named(&self, scene: &Scene) -> Vec<(String, &Film)> {
        let mut out = vec![
            ("ambient".to_string(), &self.ambient),
            ("diffuse".to_string(), &self.diffuse),
            ("specular".to_string(), &self.specular),
            ("background".to_string(), &self.background),
            ("emission".to_string(), &self.emission),
        ];
        for (i, (light, film)) in scene.lights.iter().zip(&self.lights).enumerate() {
            if !matches!(light.kind, LightKind::Ambient(_)) {
                out.push((format!("light-{i}-{}", file_safe(&light.name)), film));
            }
        }
        out.push(("normal".to_string(), &self.normal));
        out.push(("depth".to_string(), &self.depth));
        out.push(("albedo".to_string(), &self.albedo));
        out
    }

    /// Writes every component as `DIR/<name>.<extension>` (`exr` keeps the
    /// linear values; `png` applies `options`) and returns the paths.
    ///
    /// # Errors
    /// [`OutputError`] for the first file that cannot be written.
    pub fn write(&self, scene: &Scene, dir: &Path, extension: &str, options: &OutputOptions) -> Result<Vec<PathBuf>, OutputError> {
        std::fs::create_dir_all(dir).map_err(|e| OutputError::Io(dir.into(), e.to_string()))?;
        let mut paths = Vec::new();
        for (name, film) in self.named(scene) {
            let path = dir.join(format!("{name}.{extension}"));
            write_image(film, &path, options)?;
            paths.push(path);
        }
        Ok(paths)
    }
}

/// A light name made safe for a file name: ASCII letters, digits, `-`, `_`.
fn file_safe(name: &str) -> String {
    let s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
    s.trim_matches('_').to_string()
}
