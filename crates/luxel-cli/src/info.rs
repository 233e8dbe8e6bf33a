//! `luxel info`: what a scene contains, every parameter resolved.

use crate::{load_scene, Failure};
use clap::Args;
use luxel::geometry::Shape;
use luxel::lights::{ConeCurve, LightKind};
use luxel::math::Vec3;
use luxel::scene::Scene;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct InfoArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
}

pub fn run(args: &InfoArgs) -> Result<(), Failure> {
    let scene = load_scene(args.scene.as_deref())?;
    out!("{}", describe(&scene));
    Ok(())
}

fn v(v: Vec3) -> String {
    format!("[{}, {}, {}]", v.x, v.y, v.z)
}

/// The report `luxel info` prints.
pub fn describe(scene: &Scene) -> String {
    let mut s = String::new();
    let r = &scene.render;
    let _ = writeln!(s, "scene: {}", scene.source);
    let _ = writeln!(
        s,
        "render: {}×{} pixels, {} spp, seed {}, integrator {}, filter {}, background {}, exposure {} stops, tonemap {}, max_depth {}, transmissive_shadows {}",
        r.width, r.height, r.spp, r.seed, r.integrator.name(), r.filter.name(), v(r.background), r.exposure, r.tonemap.name(), r.max_depth, r.transmissive_shadows
    );
    if r.integrator == luxel::scene::IntegratorKind::Path {
        let each = match scene.light_count() {
            0 => "no lights to sample: emitters are found by BSDF samples alone".to_string(),
            1 => "its one light sampled at every vertex".to_string(),
            n if scene.light_choice().picks_one() => format!("one of its {n} lights sampled a vertex, each with probability 1/{n}"),
            n => format!("all {n} of its lights sampled at every vertex"),
        };
        let _ = writeln!(s, "path: light_sampler {} ({each}), rr_depth {}", r.light_sampler.name(), r.rr_depth);
    }
    let c = &scene.camera;
    let projection = match c.projection {
        luxel::camera::Projection::Perspective { fov } => format!("perspective, vertical fov {}°", fov.to_degrees()),
        luxel::camera::Projection::Orthographic { height } => format!("orthographic, {height} m high"),
        luxel::camera::Projection::Matrices { .. } => "OpenGL view and projection matrices".to_string(),
    };
    let _ = writeln!(s, "camera: {projection}, position {}, look_at {}, up {}", v(c.position), v(c.look_at), v(c.up));
    let _ = writeln!(s, "materials ({}):", scene.materials.len());
    for m in &scene.materials {
        let _ = writeln!(
            s,
            "  {}: ambient {}, diffuse {}, specular {}, shininess {}, specular_model {}, two_sided {}, emission {}",
            m.name, v(m.ambient), v(m.diffuse), v(m.specular), m.shininess, m.specular_model.name(), m.two_sided, v(m.emission)
        );
        if let luxel::materials::Model::Gltf { metallic, roughness } = m.model {
            let _ = writeln!(s, "    model gltf (metallic {metallic}, roughness {roughness}): phong, whitted and raster use kd = {} ((1 − metallic) × base), ks = {}, ka = {}", v(m.diffuse * (1.0 - metallic)), v(m.specular), v(m.ambient));
        }
        let energy = luxel::materials::bsdf::Energy::of(m, m.diffuse, m.specular);
        if energy.total() > 1.0 + 1e-9 {
            let _ = writeln!(s, "    path: its lobes add up to {:.3} in the brightest channel, so each is scaled by {:.3}", energy.total(), energy.scale());
        }
        if m.is_specular() {
            let _ = writeln!(
                s,
                "    reflectivity {}, transmission {}, ior {}, fresnel {}, absorption {}",
                v(m.reflectivity), v(m.transmission), m.ior, m.fresnel, v(m.absorption)
            );
        }
        for (slot, t) in [("ambient", m.ambient_texture), ("diffuse", m.diffuse_texture), ("specular", m.specular_texture)] {
            if let Some(i) = t {
                let what = match &scene.textures[i as usize] {
                    luxel::textures::Texture::Image(img) => format!("{}×{} image", img.width, img.height),
                    luxel::textures::Texture::Checker(c) => format!("checker, scale {}", c.scale),
                };
                let _ = writeln!(s, "    {slot}_texture: {what}");
            }
        }
    }
    let _ = writeln!(s, "objects ({}):", scene.objects.len());
    for (i, o) in scene.objects.iter().enumerate() {
        let shape = match &o.shape {
            Shape::Sphere(x) => format!("center {}, radius {}", v(x.center), x.radius),
            Shape::Plane(x) => format!("point {}, normal {}", v(x.point), v(x.normal)),
            Shape::Quad(x) => format!("origin {}, edge_u {}, edge_v {}", v(x.origin), v(x.edge_u), v(x.edge_v)),
            Shape::Triangle(x) => format!("a {}, b {}, c {}", v(x.a), v(x.b), v(x.c)),
            Shape::Cuboid(x) => format!("min {}, max {}", v(x.min), v(x.max)),
            Shape::Mesh(m) => format!("{} triangles, {} vertices, {} shading", m.count, m.vertices, if m.smooth { "smooth" } else { "flat" }),
            Shape::Instance(m) => format!("{} triangles, {} shading, moving", m.triangles, if m.smooth { "smooth" } else { "flat" }),
        };
        let placed = if o.transform.is_some() { ", transformed" } else { "" };
        let _ = writeln!(s, "  [{i}] {} ({}): {shape}, material {}{placed}", o.name, o.shape.kind(), scene.materials[o.material].name);
    }
    let _ = writeln!(s, "lights ({}):", scene.lights.len());
    for (i, l) in scene.lights.iter().enumerate() {
        let detail = match &l.kind {
            LightKind::Ambient(_) => "no direction, no shadows".to_string(),
            LightKind::Environment(e) => format!("environment map, mean radiance {} W/(m²·sr)", v(e.mean())),
            LightKind::Directional(d) => format!("direction {} (W/m²)", v(d.direction)),
            LightKind::Point(p) => format!("position {}, falloff {} (W/sr)", v(p.position), p.falloff.describe()),
            LightKind::Spot(sp) => {
                let cone = match sp.cone {
                    ConeCurve::Gltf => format!("glTF cone, inner {}°, outer {}°", sp.inner_angle.to_degrees(), sp.outer_angle.to_degrees()),
                    ConeCurve::Smoothstep => format!("smoothstep cone, inner {}°, outer {}°", sp.inner_angle.to_degrees(), sp.outer_angle.to_degrees()),
                    ConeCurve::Exponent(e) => format!("OpenGL cone, exponent {e}, cutoff {}°", sp.outer_angle.to_degrees()),
                };
                format!("position {}, direction {}, {cone}, falloff {} (W/sr)", v(sp.position), v(sp.direction), sp.falloff.describe())
            }
        };
        let shadows = if matches!(l.kind, LightKind::Ambient(_) | LightKind::Environment(_)) { "" } else if l.shadows { ", shadows" } else { ", no shadows" };
        let _ = writeln!(s, "  [{i}] {} ({}): color {}, intensity {}, {detail}{shadows}", l.name, l.kind_name(), v(l.color), l.intensity);
    }
    s
}
