//! A model file rendered on its own (`luxel render bunny.ply`): its meshes
//! and materials, its own camera and lights where it has them, otherwise a
//! camera that frames its bounds and a default light rig (which the scene's
//! warnings say).

use super::diagnostic::{Diagnostic, SceneError};
use super::import::{self, Model};
use super::{RenderSettings, Scene};
use crate::camera::{Camera, Projection};
use crate::color::Color;
use crate::geometry::{Aabb, Meshes, Object, Shape};
use crate::lights::{AmbientLight, DirectionalLight, Light, LightKind};
use crate::materials::Material;
use crate::math::Vec3;
use std::path::Path;

/// The scene for a model file.
///
/// # Errors
/// [`SceneError`] carrying the importer's error.
pub fn scene_for_model(path: &Path) -> Result<Scene, SceneError> {
    scene_for_model_with(path, &super::files::Disk)
}

/// [`scene_for_model`] with the model and the files it names read from `files`.
///
/// # Errors
/// [`SceneError`] carrying the importer's error.
pub fn scene_for_model_with(path: &Path, files: &dyn super::files::FileSource) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let model = import::load_with(path, files).map_err(|e| SceneError {
        file: e.file.clone(),
        diagnostics: vec![match e.position {
            Some((l, c)) => Diagnostic::at_line(l, c, e.message, None),
            None => Diagnostic::general(e.message, None),
        }],
    })?;
    Ok(scene_from_model(model, &file))
}

/// The scene for an already-imported model (`file` names it); builds the BVH.
#[must_use]
pub fn scene_from_model(model: Model, file: &str) -> Scene {
    let Model { parts, mut materials, lights, camera, mut warnings, textures } = model;
    let default = materials.len();
    materials.push(Material { name: "default".into(), ..Material::default() });
    let mut meshes = Meshes::default();
    let mut objects = Vec::new();
    let mut bounds = Aabb::EMPTY;
    for part in &parts {
        bounds = bounds.union(&part.mesh.bounds());
    }
    let radius = bounding_radius(&bounds, parts.iter().flat_map(|p| p.mesh.positions.iter()));
    for part in parts {
        let object = objects.len() as u32;
        match meshes.add(&part.mesh, object) {
            Ok(range) => objects.push(Object { name: part.mesh.name.clone(), shape: Shape::Mesh(range), motion: None, material: part.material.unwrap_or(default), transform: None }),
            Err(m) => warnings.push(format!("{file}: {m}; the rest of the model is left out")),
        }
    }
    if objects.is_empty() {
        warnings.push(format!("{file}: the model has no faces (an empty file, or only points and lines, which Luxel does not draw): there is nothing to render"));
    }
    let render = RenderSettings { width: 800, height: 600, spp: 4, background: Color::splat(0.05), ..RenderSettings::default() };
    let camera = camera.unwrap_or_else(|| framing_camera(&bounds, radius));
    let lights = if lights.is_empty() && !objects.is_empty() {
        warnings.push(format!("{file} brings no lights: using the default light rig (ambient 0.15, a key and a fill directional light from the camera's side)"));
        default_rig(&camera)
    } else {
        lights
    };
    let mut scene = Scene::new(file.to_string(), render, camera, materials, objects, lights, meshes);
    scene.warnings = warnings;
    scene.textures = textures;
    scene
}

/// The distance from the box's centre to the farthest point.
fn bounding_radius<'a>(bounds: &Aabb, points: impl Iterator<Item = &'a [f32; 3]>) -> f64 {
    let (lo, hi) = bounds.corners();
    let c = 0.5 * (lo + hi);
    points.map(|p| (Vec3::new(p[0].into(), p[1].into(), p[2].into()) - c).length()).fold(0.0, f64::max)
}

/// A perspective camera (40° vertical) looking at the centre of `bounds`
/// from the front, above and to the right, far enough that a sphere of
/// `radius` around the centre (everything in view) fills the image height.
#[must_use]
pub fn framing_camera(bounds: &Aabb, radius: f64) -> Camera {
    let fov = 40f64.to_radians();
    let (lo, hi) = if bounds.is_empty() { (Vec3::splat(-1.0), Vec3::splat(1.0)) } else { bounds.corners() };
    let center = 0.5 * (lo + hi);
    let radius = if radius > 0.0 { radius } else { 0.5 * (hi - lo).length() }.max(1e-3);
    let dir = Vec3::new(0.45, 0.35, 1.0).normalize();
    let distance = radius / (0.5 * fov).sin() * 1.05;
    Camera::new(center + dir * distance, center, Vec3::Y, Projection::Perspective { fov }).unwrap_or_else(|| {
        Camera::new(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { fov }).expect("a fixed camera is valid")
    })
}

fn default_rig(camera: &Camera) -> Vec<Light> {
    let f = camera.forward();
    let right = f.cross(Vec3::Y).try_normalize().unwrap_or(Vec3::X);
    let light = |name: &str, intensity: f64, kind: LightKind| Light { name: name.into(), color: Color::ONE, intensity, shadows: true, spectrum: None, moves: None, kind };
    vec![
        light("ambient", 0.15, LightKind::Ambient(AmbientLight)),
        light("key", 0.85, LightKind::Directional(DirectionalLight { direction: (f - right * 0.6 - Vec3::Y * 0.9).normalize() })),
        light("fill", 0.3, LightKind::Directional(DirectionalLight { direction: (f + right * 0.8 - Vec3::Y * 0.2).normalize() })),
    ]
}
