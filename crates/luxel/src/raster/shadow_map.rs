//! Shadow maps: the rasteriser's shadows for directional and spot lights.
//!
//! Each such light (with `shadows = true`) gets a depth image of the scene
//! seen from the light — an orthographic view fitted round the bounded
//! objects for a directional light, a perspective view filling the outer
//! cone for a spot light — `[render] shadow_map_size` pixels square
//! (default 2048). A shading point is in shadow when something in the map is
//! nearer the light than the point, after two biases that keep a surface
//! from shadowing itself ("acne"):
//!
//! - **normal offset**: the point is looked up one map texel (its world
//!   size at that depth) out along its normal;
//! - **slope-scaled bias**: the depth comparison allows `texel × (1 + tan θ)`
//!   (θ the angle between normal and light, tan capped at 10), since a
//!   surface at a grazing angle crosses many depths within one texel.
//!
//! Point lights are not shadowed by the rasteriser (a cube map would be
//! needed); the ray tracers shadow every light.

use super::clip::{clip_to_window, project};
use super::setup::Cull;
use super::tessellate::SceneTriangles;
use super::tiles::{FragmentShader, Fragments, Lanes, Rasterizer, Target};
use crate::color::Color;
use crate::lights::LightKind;
use crate::math::{Mat4, Vec3, Vec4};
use crate::scene::Scene;

/// One light's depth image.
#[derive(Clone, Debug)]
pub struct ShadowMap {
    view: Mat4,
    view_projection: Mat4,
    /// `Some(half extent)` for orthographic maps, `None` for perspective.
    ortho_half: Option<f64>,
    /// `tan(fov/2)` of perspective maps.
    tan_half: f64,
    near: f64,
    far: f64,
    size: u32,
    /// Normalised-device depth, top row first (∞ where nothing is).
    depth: Vec<f32>,
}

/// The shadow maps of a scene's lights, by light index.
#[derive(Clone, Debug, Default)]
pub struct ShadowMaps {
    maps: Vec<Option<ShadowMap>>,
}

/// Returns each fragment's depth.
struct DepthShader;

impl FragmentShader for DepthShader {
    fn shade(&self, f: &Fragments<'_>) -> [Lanes; 4] {
        [f.depth; 4]
    }
}

impl ShadowMaps {
    /// Renders a map for every directional and spot light of `scene` that
    /// casts shadows, from the scene's triangles `tris`.
    #[must_use]
    pub fn build(scene: &Scene, tris: &SceneTriangles, size: u32, simd: crate::simd::Build) -> Self {
        let bounds = scene.accel().bounds();
        let (lo, hi) = bounds.corners();
        let finite = lo.is_finite() && hi.is_finite() && hi.cmpge(lo).all();
        let (center, radius) = if finite { ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-6)) } else { (Vec3::ZERO, 1.0) };
        let mut raster = Rasterizer::new();
        let maps = scene
            .lights
            .iter()
            .map(|light| {
                if !light.shadows || !finite {
                    return None;
                }
                let (view, projection, ortho_half, tan_half, near, far) = match &light.kind {
                    LightKind::Directional(d) => {
                        let eye = center - d.direction * (2.0 * radius);
                        let view = Mat4::look_at_rh(eye, center, any_up(d.direction));
                        let (near, far) = (0.5 * radius, 3.5 * radius);
                        (view, Mat4::orthographic_rh_gl(-radius, radius, -radius, radius, near, far), Some(radius), 0.0, near, far)
                    }
                    LightKind::Spot(s) => {
                        let far = (0..8)
                            .map(|i| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }))
                            .map(|c| (c - s.position).length())
                            .fold(1e-3, f64::max)
                            * 1.01;
                        let near = far * 1e-3;
                        let fov = (2.0 * s.outer_angle).min(170f64.to_radians());
                        let view = Mat4::look_at_rh(s.position, s.position + s.direction, any_up(s.direction));
                        (view, Mat4::perspective_rh_gl(fov, 1.0, near, far), None, (0.5 * fov).tan(), near, far)
                    }
                    _ => return None,
                };
                let view_projection = projection * view;
                let depth = render_depth(&mut raster, tris, &view_projection, size, simd);
                Some(ShadowMap { view, view_projection, ortho_half, tan_half, near, far, size, depth })
            })
            .collect();
        Self { maps }
    }

    /// How much of light `light` reaches `p` (unit normal `n`, unit
    /// direction to the light `l`): 0 in shadow, 1 lit or without a map.
    #[must_use]
    pub fn visibility(&self, light: usize, p: Vec3, n: Vec3, l: Vec3) -> Color {
        let Some(Some(map)) = self.maps.get(light) else { return Color::ONE };
        if map.lit(p, n, l) {
            Color::ONE
        } else {
            Color::ZERO
        }
    }
}

impl ShadowMap {
    /// World size of one texel at view depth `d`.
    fn texel(&self, d: f64) -> f64 {
        match self.ortho_half {
            Some(h) => 2.0 * h / f64::from(self.size),
            None => 2.0 * d * self.tan_half / f64::from(self.size),
        }
    }

    /// View depth of a normalised-device depth.
    fn linear(&self, z: f64) -> f64 {
        let (n, f) = (self.near, self.far);
        match self.ortho_half {
            Some(_) => 0.5 * (z * (f - n) + (f + n)),
            None => 2.0 * f * n / ((f + n) - z * (f - n)),
        }
    }

    fn lit(&self, p: Vec3, n: Vec3, l: Vec3) -> bool {
        let d = -self.view.transform_point3(p).z;
        let q = p + n * self.texel(d.max(self.near));
        let c = self.view_projection * Vec4::new(q.x, q.y, q.z, 1.0);
        if c.w <= 0.0 {
            return true;
        }
        let (x, y) = (c.x / c.w, c.y / c.w);
        if !(-1.0..1.0).contains(&x) || !(-1.0..1.0).contains(&y) {
            return true;
        }
        let size = f64::from(self.size);
        let (ix, iy) = (((x * 0.5 + 0.5) * size) as usize, ((y * 0.5 + 0.5) * size) as usize);
        let stored = self.depth[(self.size as usize - 1 - iy.min(self.size as usize - 1)) * self.size as usize + ix.min(self.size as usize - 1)];
        if !stored.is_finite() {
            return true;
        }
        let dq = -self.view.transform_point3(q).z;
        let cos = n.dot(l).clamp(1e-3, 1.0);
        let slope = ((1.0 - cos * cos).sqrt() / cos).min(10.0);
        dq - self.texel(dq) * (1.0 + slope) <= self.linear(f64::from(stored))
    }
}

/// An up vector not parallel to `d`.
fn any_up(d: Vec3) -> Vec3 {
    if d.y.abs() < 0.99 {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

/// The depth image of `tris` through `view_projection`.
fn render_depth(raster: &mut Rasterizer, tris: &SceneTriangles, view_projection: &Mat4, size: u32, simd: crate::simd::Build) -> Vec<f32> {
    let clipped = clip_to_window(project(view_projection, &tris.positions), &mut vec![(); tris.positions.len()], &tris.triangles, size, size);
    let mut depth = vec![f32::INFINITY; size as usize * size as usize];
    let target = Target { width: size, height: size, cull: Cull::None, samples: 1, background: [f32::INFINITY; 4], build: simd };
    raster.draw(&clipped.screen, &clipped.triangles, &target, &DepthShader, &mut depth);
    depth
}

/// Shadow maps as the local model's visibility: lights without a map (and
/// no maps at all, `None`) are unshadowed.
impl crate::integrators::phong::Visibility for Option<&ShadowMaps> {
    #[inline]
    fn visibility(&self, _: &crate::scene::Scene, point: &crate::integrators::phong::ShadingPoint, light: usize, incident: &crate::lights::Incident, _: &mut crate::job::RayCount) -> (Option<usize>, crate::color::Color) {
        match self {
            Some(maps) => (None, maps.visibility(light, point.hit.point, point.n, incident.l)),
            None => (None, crate::color::Color::ONE),
        }
    }
}
