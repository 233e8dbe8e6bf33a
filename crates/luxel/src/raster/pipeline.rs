//! `--integrator raster`: the scene through the rasteriser — its triangles
//! ([`super::tessellate`]) through a vertex stage (the camera's OpenGL view
//! and projection matrices), clipping, the tiled rasteriser and a fragment
//! stage that evaluates the same lights and materials as the `phong`
//! integrator ([`crate::integrators::phong::shade`]).
//!
//! | `--shading` | the lecture's comparison |
//! |---|---|
//! | `flat` | lighting once per face, at its centroid, with the face normal |
//! | `gouraud` | lighting per vertex, the colour interpolated |
//! | `phong` (default) | lighting per fragment, normal and texture coordinates interpolated |
//!
//! A fragment's position is where its pixel's camera ray crosses the
//! triangle's plane (exact, as a ray caster finds it, however large the
//! triangle); the normal and texture coordinates are interpolated
//! perspective-correctly. Shadows are off unless `[render] shadow_maps`
//! (`--shadows`) turns on [`super::shadow_map`]s; `[render] msaa = 4`
//! (`--msaa 4`) takes four coverage samples per pixel. `[render]
//! glsl_exact` (`--glsl-exact`) runs the lecture's shaders instead
//! ([`super::gl_exact`]).

use super::clip::{clip_to_window, project, Lerp};
use super::gl_exact::{self, LectureLight, LectureMaterial};
use super::setup::Cull;
use super::shadow_map::ShadowMaps;
use super::tessellate::{tessellate, SceneTriangles};
use super::tiles::{FragmentShader, Fragments, Lanes, Rasterizer, Target, LANES};
use crate::color::Color;
use crate::film::Film;
use crate::geometry::Hit;
use crate::integrators::phong::{shade, ShadingPoint};
use crate::job::RayCount;
use crate::lights::LightKind;
use crate::math::{Mat4, Ray, Vec3};
use crate::job::{in_pool, report, RenderError, RenderOptions, RenderStats};
use crate::scene::Scene;
use rayon::prelude::*;
use web_time::Instant;

pub use crate::scene::raster_settings::{RasterSettings, Shading};

/// What is interpolated across a triangle.
#[derive(Clone, Copy, Debug, Default)]
struct Varyings {
    position: Vec3,
    normal: Vec3,
    uv: [f64; 2],
    color: Color,
}

impl Lerp for Varyings {
    fn lerp(&self, o: &Self, t: f32) -> Self {
        let t = f64::from(t);
        Self {
            position: self.position.lerp(o.position, t),
            normal: self.normal.lerp(o.normal, t),
            uv: [self.uv[0] + (o.uv[0] - self.uv[0]) * t, self.uv[1] + (o.uv[1] - self.uv[1]) * t],
            color: self.color.lerp(o.color, t),
        }
    }
}

/// Renders `scene` with the rasteriser at its `[render]` settings.
///
/// # Errors
/// [`RenderError`] when the film or the threads cannot be had.
pub fn render(scene: &Scene, options: &RenderOptions<'_>) -> Result<(Film, RenderStats), RenderError> {
    let (w, h) = (scene.render.width, scene.render.height);
    let mut film = Film::new(w, h).map_err(RenderError::Film)?;
    let start = Instant::now();
    let threads = in_pool(options, |pool| {
        pool.install(|| {
            let image = draw(scene, options.build());
            // Uncovered (or partly covered) pixels show what their camera ray escapes to.
            film.pixels_mut().par_chunks_mut(w as usize).zip(image.par_chunks(w as usize)).enumerate().for_each(|(y, (row, src))| {
                for (x, (px, c)) in row.iter_mut().zip(src).enumerate() {
                    let mut rgb = Color::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2]));
                    let uncovered = 1.0 - f64::from(c[3]);
                    if uncovered > 1e-6 {
                        let ray = scene.camera.ray(x as f64 + 0.5, y as f64 + 0.5, w, h);
                        rgb += scene.escaped(ray.dir) * uncovered;
                    }
                    *px = [rgb.x as f32, rgb.y as f32, rgb.z as f32];
                }
            });
        });
        pool.current_num_threads()
    })?;
    if report(options, h, h).is_break() {
        return Err(RenderError::Cancelled);
    }
    let stats = RenderStats {
        seconds: start.elapsed().as_secs_f64(),
        samples: u64::from(w) * u64::from(h) * u64::from(scene.render.raster.msaa.max(1)),
        rays: RayCount::default(),
        threads,
    };
    Ok((film, stats))
}

/// The frame as RGBA (alpha = coverage), top row first.
fn draw(scene: &Scene, build: crate::simd::Build) -> Vec<[f32; 4]> {
    let settings = scene.render.raster;
    let tris = tessellate(scene, settings.sphere_stacks, settings.shading != Shading::Phong);
    if settings.glsl_exact {
        return draw_glsl_exact(scene, &tris, build);
    }
    let (w, h) = (scene.render.width, scene.render.height);
    let view_projection = scene.camera.projection_matrix(w, h) * scene.camera.view_matrix();
    let maps = settings.shadow_maps.then(|| ShadowMaps::build(scene, &tris, settings.shadow_map_size, build));
    // No maps: unshadowed.
    let shadows = maps.as_ref();
    // Per-vertex lighting for Gouraud shading: each corner belongs to one object.
    let mut corner_object = vec![0u32; tris.positions.len()];
    for (t, tri) in tris.triangles.iter().enumerate() {
        for &i in tri {
            corner_object[i as usize] = tris.faces[t].object;
        }
    }
    let mut varyings: Vec<Varyings> = (0..tris.positions.len())
        .into_par_iter()
        .map(|i| {
            let (p, n) = (tris.positions[i], tris.normals[i]);
            let color = if settings.shading == Shading::Gouraud { shade_at(scene, corner_object[i] as usize, p, n, n, tris.uvs[i], shadows) } else { Color::ZERO };
            Varyings { position: p, normal: n, uv: tris.uvs[i], color }
        })
        .collect();
    let flat: Vec<Color> = if settings.shading == Shading::Flat {
        (0..tris.triangles.len())
            .into_par_iter()
            .map(|t| {
                let f = &tris.faces[t];
                let [a, b, c] = tris.triangles[t].map(|i| i as usize);
                let p = (tris.positions[a] + tris.positions[b] + tris.positions[c]) / 3.0;
                let uv = [(tris.uvs[a][0] + tris.uvs[b][0] + tris.uvs[c][0]) / 3.0, (tris.uvs[a][1] + tris.uvs[b][1] + tris.uvs[c][1]) / 3.0];
                shade_at(scene, f.object as usize, p, f.plane, f.plane, uv, shadows)
            })
            .collect()
    } else {
        Vec::new()
    };
    let clipped = clip_to_window(project(&view_projection, &tris.positions), &mut varyings, &tris.triangles, w, h);
    let shader = SceneShader { scene, tris: &tris, varyings: &varyings, source: &clipped.source, flat: &flat, shading: settings.shading, shadows, width: w, height: h };
    let target = Target { width: w, height: h, cull: Cull::None, samples: settings.msaa, background: [0.0; 4], build };
    let mut image = vec![[0f32; 4]; w as usize * h as usize];
    Rasterizer::new().draw(&clipped.screen, &clipped.triangles, &target, &shader, &mut image);
    image
}

/// The `phong` integrator's colour at a point of object `object` seen from
/// the camera (for vertices and face centroids).
fn shade_at(scene: &Scene, object: usize, p: Vec3, normal: Vec3, shading_normal: Vec3, uv: [f64; 2], shadows: Option<&ShadowMaps>) -> Color {
    let ray = scene.camera.ray_to(p);
    shade_hit(scene, &ray, object, p, normal.normalize_or_zero(), shading_normal.normalize_or_zero(), uv, shadows)
}

#[allow(clippy::too_many_arguments)]
#[inline]
fn shade_hit(scene: &Scene, ray: &Ray, object: usize, p: Vec3, normal: Vec3, shading_normal: Vec3, uv: [f64; 2], shadows: Option<&ShadowMaps>) -> Color {
    let material = &scene.materials[scene.objects[object].material];
    let hit = Hit { t: (p - ray.origin).length(), point: p, normal, shading_normal, uv, front_face: normal.dot(ray.dir) < 0.0, object, prim: crate::math::PrimKey::NONE };
    let point = ShadingPoint::new(hit, ray, material, scene);
    shade(scene, &point, material, shadows, &mut RayCount::default(), |_| {})
}

/// The fragment stage of the scene's materials and lights.
struct SceneShader<'a> {
    scene: &'a Scene,
    tris: &'a SceneTriangles,
    varyings: &'a [Varyings],
    source: &'a [u32],
    flat: &'a [Color],
    shading: Shading,
    shadows: Option<&'a ShadowMaps>,
    width: u32,
    height: u32,
}

impl FragmentShader for SceneShader<'_> {
    fn shade(&self, f: &Fragments<'_>) -> [Lanes; 4] {
        let mut colors = [[0f32; LANES]; 4];
        for i in f.lanes() {
            let src = self.source[f.triangle(i) as usize] as usize;
            let w = [f.weights[0][i], f.weights[1][i], f.weights[2][i]].map(f64::from);
            let v = f.vertices(i).map(|k| &self.varyings[k as usize]);
            let c = match self.shading {
                Shading::Flat => self.flat[src],
                Shading::Gouraud => v[0].color * w[0] + v[1].color * w[1] + v[2].color * w[2],
                Shading::Phong => {
                    let face = &self.tris.faces[src];
                    let ray = self.scene.camera.ray(f64::from(f.window[0][i]), f64::from(self.height as f32 - f.window[1][i]), self.width, self.height);
                    let denom = ray.dir.dot(face.plane);
                    let t = (face.point - ray.origin).dot(face.plane) / denom;
                    // Edge-on to the ray: the interpolated position instead.
                    let p = if denom.abs() > 1e-12 && t.is_finite() && t > 0.0 { ray.at(t) } else { v[0].position * w[0] + v[1].position * w[1] + v[2].position * w[2] };
                    let n = (v[0].normal * w[0] + v[1].normal * w[1] + v[2].normal * w[2]).try_normalize().unwrap_or(face.plane);
                    let uv = match face.plane_uv {
                        Some((o, a, b)) => [(p - o).dot(a), (p - o).dot(b)],
                        None => [0, 1].map(|k| v[0].uv[k] * w[0] + v[1].uv[k] * w[1] + v[2].uv[k] * w[2]),
                    };
                    shade_hit(self.scene, &ray, face.object as usize, p, face.normal.unwrap_or(n), n, uv, self.shadows)
                }
            };
            colors[0][i] = c.x as f32;
            colors[1][i] = c.y as f32;
            colors[2][i] = c.z as f32;
            colors[3][i] = 1.0;
        }
        colors
    }
}

/// What the lecture's shaders are given for a scene: its triangles in
/// `f32` (world space, so the model matrix is the identity), the camera's
/// view and projection matrices, the lights the shader knows (point and
/// directional) and each object's `ka·Ia`, `kd`, `ks`, shininess. Both
/// `--glsl-exact` and a real GPU (the browser's WebGL2 view) draw from it.
#[derive(Clone, Debug, PartialEq)]
pub struct LectureScene {
    /// Corner positions, world space.
    pub positions: Vec<[f32; 3]>,
    /// Corner normals, world space.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise = front.
    pub indices: Vec<[u32; 3]>,
    /// Each triangle's index into `materials`.
    pub triangle_material: Vec<u32>,
    /// The view matrix (`m[row][col]`, column vectors).
    pub v: gl_exact::Mat4f,
    /// The projection matrix for the scene's image size.
    pub p: gl_exact::Mat4f,
    /// The point and directional lights (others have no place in the shader).
    pub lights: Vec<LectureLight>,
    /// One per scene material, ambient already times the ambient light.
    pub materials: Vec<LectureMaterial>,
}

impl LectureScene {
    /// The shader inputs for `scene`, its surfaces as [`tessellate`] makes
    /// them at the scene's `[render] sphere_stacks`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let settings = scene.render.raster;
        Self::from_triangles(scene, &tessellate(scene, settings.sphere_stacks, settings.shading != Shading::Phong))
    }

    fn from_triangles(scene: &Scene, tris: &SceneTriangles) -> Self {
        let (w, h) = (scene.render.width, scene.render.height);
        let to_f32 = |m: Mat4| -> gl_exact::Mat4f { std::array::from_fn(|r| std::array::from_fn(|c| m.row(r)[c] as f32)) };
        let ambient = scene.ambient_light();
        let lights = scene
            .lights
            .iter()
            .filter_map(|l| {
                let color = (l.color * l.intensity).as_vec3().to_array();
                match l.kind_at(scene.camera.shutter[0]) {
                    LightKind::Point(pt) => Some(LectureLight::Point { position: pt.position.as_vec3().to_array(), color }),
                    LightKind::Directional(d) => Some(LectureLight::Directional { direction: d.direction.as_vec3().to_array(), color }),
                    _ => None,
                }
            })
            .collect();
        let materials = scene
            .materials
            .iter()
            .map(|m| LectureMaterial {
                ambient: (m.ambient * ambient).as_vec3().to_array(),
                diffuse: m.diffuse.as_vec3().to_array(),
                specular: m.specular.as_vec3().to_array(),
                shininess: m.shininess as f32,
            })
            .collect();
        Self {
            positions: tris.positions.iter().map(|q| q.as_vec3().to_array()).collect(),
            normals: tris.normals.iter().map(|q| q.as_vec3().to_array()).collect(),
            indices: tris.triangles.clone(),
            triangle_material: tris.faces.iter().map(|f| scene.objects[f.object as usize].material as u32).collect(),
            v: to_f32(scene.camera.view_matrix()),
            p: to_f32(scene.camera.projection_matrix(w, h)),
            lights,
            materials,
        }
    }
}

/// The lecture's shaders over the scene ([`LectureScene`]).
fn draw_glsl_exact(scene: &Scene, tris: &SceneTriangles, build: crate::simd::Build) -> Vec<[f32; 4]> {
    let (w, h) = (scene.render.width, scene.render.height);
    let lecture = LectureScene::from_triangles(scene, tris);
    let identity = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let frame = gl_exact::Frame {
        positions: &lecture.positions,
        normals: &lecture.normals,
        indices: &lecture.indices,
        m: identity,
        v: lecture.v,
        mvp: gl_exact::mul(&lecture.p, &lecture.v),
        lights: &lecture.lights,
        materials: &lecture.materials,
        triangle_material: &lecture.triangle_material,
        width: w,
        height: h,
        build,
    };
    let mut image = vec![[0f32; 4]; w as usize * h as usize];
    gl_exact::GlExact::new().draw(&frame, &mut image);
    // Coverage: the lecture's alpha is not a coverage value.
    for px in &mut image {
        px[3] = if px[3] > 0.0 { 1.0 } else { 0.0 };
    }
    image
}
