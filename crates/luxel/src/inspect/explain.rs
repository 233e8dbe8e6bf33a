//! `luxel explain`: every term of the lighting equation at one pixel.
//!
//! The explanation follows the ray through the pixel's centre — exactly the
//! sample a render with `spp = 1` takes — so its sum is that render's pixel.

use crate::color::Color;
use crate::integrators::phong::{ambient_term, first_hit, shade, FirstHit, LightTerm, ShadingPoint, Shadows};
use crate::integrators::RayCount;
use crate::lights::LightKind;
use crate::materials::SpecularModel;
use crate::math::{Ray, Vec3};
use crate::scene::Scene;
use serde_json::{json, Value};
use std::fmt::Write;

/// What one pixel shows, term by term.
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation {
    /// The pixel, (0, 0) top-left.
    pub pixel: (u32, u32),
    /// The ray through its centre.
    pub ray: Ray,
    /// The surface seen, or `None` where the ray escapes.
    pub surface: Option<Surface>,
    /// The pixel's value: the sum of the terms (or the background).
    pub total: Color,
    /// In a spectral render, the pixel's samples at their wavelengths.
    pub spectral: Option<SpectralPixel>,
}

/// What a spectral render's pixel is made of: each sample's four
/// wavelengths (the hero first) and the CIE XYZ it estimates.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralPixel {
    /// `(λ in nm, XYZ)` of each sample, in order.
    pub samples: Vec<([f64; 4], Vec3)>,
    /// Their mean: the pixel's XYZ.
    pub xyz: Vec3,
    /// The pixel's linear sRGB (what the render stores, up to rounding to `f32`).
    pub rgb: Color,
}

/// The samples of pixel (x, y) of a spectral render.
fn spectral_pixel(scene: &Scene, x: u32, y: u32) -> SpectralPixel {
    let at = crate::render::PixelSamples::new(scene, x, y);
    let spp = scene.render.spp.max(1);
    let mut rays = RayCount::default();
    let samples: Vec<([f64; 4], Vec3)> = (0..spp)
        .map(|s| {
            let (wl, l) = crate::render::spectral_sample(scene, x, y, s, at.position(s), &mut rays);
            (wl.lambda, if l.is_finite() { wl.to_xyz(l) } else { Vec3::ZERO })
        })
        .collect();
    let xyz = samples.iter().map(|s| s.1).sum::<Vec3>() / f64::from(spp);
    SpectralPixel { samples, xyz, rgb: crate::spectrum::cie::xyz_to_srgb(xyz) }
}

/// The surface a pixel sees, and the light it reflects.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    /// Index of the object.
    pub object: usize,
    /// Ray parameter (distance, the ray being unit length).
    pub t: f64,
    /// The shading frame: hit point, `n`, `v`.
    pub point: ShadingPoint,
    /// The material's own light.
    pub emission: Color,
    /// `Ia`, the sum of the ambient lights.
    pub ambient_light: Color,
    /// `ka·Ia`.
    pub ambient: Color,
    /// One entry per non-ambient light, in scene order.
    pub lights: Vec<LightTerm>,
}

/// Explains pixel (x, y) of the scene.
///
/// # Panics
/// If the pixel is outside the image (check first with the scene's size).
#[must_use]
pub fn explain(scene: &Scene, x: u32, y: u32) -> Explanation {
    assert!(x < scene.render.width && y < scene.render.height, "pixel outside the image");
    let ray = scene.camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, scene.render.width, scene.render.height);
    let spectral = scene.render.spectral.then(|| spectral_pixel(scene, x, y));
    let (point, material) = match first_hit(scene, &ray, &mut RayCount::default()) {
        FirstHit::Surface(point, material) => (point, material),
        FirstHit::Escaped(total) => return Explanation { pixel: (x, y), ray, surface: None, total, spectral },
    };
    let hit = point.hit;
    let mut lights = Vec::new();
    let total = shade(scene, &point, material, Shadows::Opaque, &mut RayCount::default(), |term| lights.push(*term));
    let surface = Surface {
        object: hit.object,
        t: hit.t,
        point,
        emission: material.emission,
        ambient_light: scene.ambient_light(),
        ambient: ambient_term(scene, point.colors.ka),
        lights,
    };
    Explanation { pixel: (x, y), ray, surface: Some(surface), total, spectral }
}

fn v3(v: Vec3) -> String {
    format!("({:.6}, {:.6}, {:.6})", v.x, v.y, v.z)
}

fn j3(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

fn num(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { json!(x.to_string()) }
}

impl Explanation {
    /// The explanation as text, with the lecture's names.
    #[must_use]
    pub fn to_text(&self, scene: &Scene) -> String {
        let mut s = String::new();
        let (x, y) = self.pixel;
        let _ = writeln!(s, "pixel ({x}, {y}) of {}×{}: the ray through its centre starts at {} along {}", scene.render.width, scene.render.height, v3(self.ray.origin), v3(self.ray.dir));
        let Some(surf) = &self.surface else {
            let _ = writeln!(s, "the ray escapes: it sees the background and the environment maps, {}", v3(self.total));
            for note in self.notes(scene) {
                let _ = writeln!(s, "({note})");
            }
            return s;
        };
        let object = &scene.objects[surf.object];
        let m = &scene.materials[object.material];
        let side = if surf.point.hit.front_face { "front" } else { "back" };
        let _ = writeln!(s, "it meets object [{}] \"{}\" ({}) on its {side} side, at distance t = {:.6}", surf.object, object.name, object.shape.kind(), surf.t);
        let _ = writeln!(
            s,
            "material \"{}\": ka = {}, kd = {}, ks = {}, α = {}, {}{}",
            m.name,
            v3(m.ambient),
            v3(m.diffuse),
            v3(m.specular),
            m.shininess,
            m.specular_model.name(),
            if m.two_sided { ", two-sided" } else { ", one-sided" }
        );
        let _ = writeln!(s, "hit point p = {}", v3(surf.point.hit.point));
        let _ = writeln!(s, "normal    n = {}", v3(surf.point.n));
        let _ = writeln!(s, "to eye    v = {}", v3(surf.point.v));
        if m.emission != crate::color::Color::ZERO {
            let _ = writeln!(s, "\nemission: {}", v3(m.emission));
        }
        let _ = writeln!(s, "\nambient: ka·Ia = {} · {} = {}", v3(m.ambient), v3(surf.ambient_light), v3(surf.ambient));
        let phong = m.specular_model == SpecularModel::Phong;
        for term in &surf.lights {
            let light = &scene.lights[term.light];
            let inc = &term.incident;
            let _ = writeln!(s, "\nlight [{}] \"{}\" ({}):", term.light, light.name, light.kind_name());
            let _ = writeln!(s, "  l = {}, distance {}", v3(inc.l), if inc.distance.is_finite() { format!("{:.6}", inc.distance) } else { "∞".into() });
            let _ = writeln!(s, "  falloff {:.6}, cone {:.6}, I = color·intensity·falloff·cone = {}", inc.falloff, inc.cone, v3(inc.intensity));
            let r = &term.reflection;
            let _ = writeln!(s, "  n·l = {:.6}", r.n_dot_l);
            let shadow = match (light.shadows, term.occluder) {
                (false, _) => "shadows off for this light".to_string(),
                (true, Some(o)) => format!("blocked by object [{o}] \"{}\"", scene.objects[o].name),
                (true, None) if r.n_dot_l <= 0.0 => "not traced (n·l ≤ 0)".to_string(),
                (true, None) => "unblocked".to_string(),
            };
            let _ = writeln!(s, "  shadow ray: {shadow}");
            if phong {
                let _ = writeln!(s, "  r = reflect(−l, n) = {}, v·r = {:.6}, max(0, v·r)^α = {:.6}", v3(r.lobe_axis), r.lobe_cos, r.specular_factor);
            } else {
                let _ = writeln!(s, "  h = normalize(l + v) = {}, n·h = {:.6}, max(0, n·h)^α = {:.6}", v3(r.lobe_axis), r.lobe_cos, r.specular_factor);
            }
            let why = if r.n_dot_l <= 0.0 {
                " (n·l ≤ 0: the light is behind the surface)"
            } else if term.occluder.is_some() {
                " (in shadow)"
            } else {
                ""
            };
            let _ = writeln!(s, "  diffuse  kd·I·max(0, n·l) = {}{why}", v3(term.diffuse));
            let spec_name = if phong { "ks·I·max(0, v·r)^α" } else { "ks·I·max(0, n·h)^α" };
            let _ = writeln!(s, "  specular {spec_name} = {}{why}", v3(term.specular));
        }
        let ambient_lights = scene.lights.iter().filter(|l| matches!(l.kind, LightKind::Ambient(_))).count();
        let _ = writeln!(s, "\n({ambient_lights} ambient light(s) make up Ia; they cast no shadow)");
        let _ = writeln!(s, "sum = {}ambient + Σ (diffuse + specular) = {}", if m.emission == crate::color::Color::ZERO { "" } else { "emission + " }, v3(self.total));
        if m.diffuse_texture.is_some() || m.specular_texture.is_some() || m.ambient_texture.is_some() {
            let c = &surf.point.colors;
            let _ = writeln!(s, "(textured: here ka = {}, kd = {}, ks = {}, at uv = ({:.4}, {:.4}))", v3(c.ka), v3(c.kd), v3(c.ks), surf.point.hit.uv[0], surf.point.hit.uv[1]);
        }
        for note in self.notes(scene) {
            let _ = writeln!(s, "({note})");
        }
        s
    }

    /// What the sum above is, for the scene's integrator and samples: each
    /// a sentence that is true of this pixel.
    #[must_use]
    pub fn notes(&self, scene: &Scene) -> Vec<String> {
        use crate::raster::pipeline::Shading;
        use crate::scene::IntegratorKind;
        let mut notes = Vec::new();
        let material = self.surface.as_ref().map(|s| &scene.materials[scene.objects[s.object].material]);
        let integrator = scene.render.integrator;
        let ambient_lights = scene.lights.iter().any(|l| matches!(l.kind, crate::lights::LightKind::Ambient(_)) && l.strength() != crate::color::Color::ZERO);
        match integrator {
            // Where the ray escapes, phong, whitted and the rasteriser show exactly this.
            _ if self.surface.is_none() => {
                if integrator == IntegratorKind::Path && ambient_lights {
                    notes.push("the path integrator also sees the ambient lights here: they are light from the environment, added to what escaping rays see".to_string());
                }
            }
            IntegratorKind::Phong => {}
            IntegratorKind::Whitted => match material {
                Some(m) if m.is_specular() => notes.push(
                    "the whitted integrator adds to these local terms the light of the reflected and refracted rays it traces from this surface (reflectivity, transmission, fresnel), and its shadow rays pass through transmissive surfaces: its pixel is not this sum".to_string(),
                ),
                Some(_) if scene.render.transmissive_shadows && scene.materials.iter().any(|m| m.transmission != crate::color::Color::ZERO) => notes.push(
                    "the whitted integrator computes these local terms here, but its shadow rays pass through transmissive surfaces, tinted, where these count any surface as blocking".to_string(),
                ),
                _ => notes.push("the whitted integrator computes exactly these terms here: this surface neither reflects nor refracts".to_string()),
            },
            IntegratorKind::Raster => {
                let r = &scene.render.raster;
                let how = match r.shading {
                    Shading::Phong => "evaluates these terms per fragment at the pixel's centre, on the tessellated surface (spheres and planes as triangles), so its pixel is close to but not exactly this sum",
                    Shading::Gouraud => "evaluates these terms at the triangles' corners and interpolates the colours (Gouraud shading): its pixel differs from this sum",
                    Shading::Flat => "evaluates these terms once per triangle, at its centroid with the face normal (flat shading): its pixel differs from this sum",
                };
                notes.push(format!("the raster integrator {how}"));
                notes.push(if r.shadow_maps {
                    "the rasteriser's shadows come from shadow maps, where these come from shadow rays".to_string()
                } else {
                    "the rasteriser draws no shadows (shadow_maps = false), where these terms come with shadow rays".to_string()
                });
            }
            IntegratorKind::Path => notes.push(
                "these are the lecture's local Phong terms; the path integrator solves the rendering equation instead (normalised BRDFs, area lights, indirect light), so its pixel is not this sum — `luxel render --components` gives the path tracer's own parts".to_string(),
            ),
        }
        if let Some(sp) = &self.spectral {
            let heroes: Vec<String> = sp.samples.iter().take(8).map(|s| format!("{:.1}", s.0[0])).collect();
            notes.push(format!(
                "a spectral render: the pixel's {} sample(s) carry four wavelengths each (hero wavelengths {}{} nm); their mean is XYZ = ({:.6}, {:.6}, {:.6}), linear sRGB ({:.6}, {:.6}, {:.6}) — the rendered pixel",
                sp.samples.len(),
                heroes.join(", "),
                if sp.samples.len() > 8 { ", …" } else { "" },
                sp.xyz.x, sp.xyz.y, sp.xyz.z, sp.rgb.x, sp.rgb.y, sp.rgb.z
            ));
        }
        if scene.render.spp > 1 || integrator == IntegratorKind::Path {
            notes.push(format!(
                "this follows the one ray through the pixel's centre; the render averages {} sample(s) spread over the pixel{}",
                scene.render.spp,
                if integrator == IntegratorKind::Path { ", each a random path" } else { "" }
            ));
        }
        notes
    }

    /// The explanation as one JSON document.
    #[must_use]
    pub fn to_json(&self, scene: &Scene) -> Value {
        let mut doc = json!({
            "pixel": [self.pixel.0, self.pixel.1],
            "image": [scene.render.width, scene.render.height],
            "ray": { "origin": j3(self.ray.origin), "direction": j3(self.ray.dir) },
            "total": j3(self.total),
        });
        doc["integrator"] = json!(scene.render.integrator.name());
        doc["notes"] = json!(self.notes(scene));
        if let Some(sp) = &self.spectral {
            doc["spectral"] = json!({
                "xyz": j3(sp.xyz),
                "rgb": j3(sp.rgb),
                "samples": sp.samples.iter().map(|(l, xyz)| json!({"wavelengths_nm": l, "xyz": j3(*xyz)})).collect::<Vec<_>>(),
            });
        }
        let Some(surf) = &self.surface else {
            doc["background"] = json!(true);
            return doc;
        };
        let object = &scene.objects[surf.object];
        let m = &scene.materials[object.material];
        let lights: Vec<Value> = surf
            .lights
            .iter()
            .map(|term| {
                let light = &scene.lights[term.light];
                let r = &term.reflection;
                let mut t = json!({
                    "index": term.light,
                    "name": light.name,
                    "type": light.kind_name(),
                    "l": j3(term.incident.l),
                    "distance": num(term.incident.distance),
                    "falloff": term.incident.falloff,
                    "cone": term.incident.cone,
                    "I": j3(term.incident.intensity),
                    "shadows": light.shadows,
                    "blocked_by": term.occluder.map(|o| json!({"index": o, "name": scene.objects[o].name})),
                    "n_dot_l": r.n_dot_l,
                    "specular_factor": r.specular_factor,
                    "diffuse": j3(term.diffuse),
                    "specular": j3(term.specular),
                });
                if m.specular_model == SpecularModel::Phong {
                    t["r"] = j3(r.lobe_axis);
                    t["v_dot_r"] = json!(r.lobe_cos);
                } else {
                    t["h"] = j3(r.lobe_axis);
                    t["n_dot_h"] = json!(r.lobe_cos);
                }
                t
            })
            .collect();
        doc["background"] = json!(false);
        doc["object"] = json!({"index": surf.object, "name": object.name, "type": object.shape.kind()});
        doc["material"] = json!({
            "name": m.name, "ambient": j3(m.ambient), "diffuse": j3(m.diffuse), "specular": j3(m.specular),
            "shininess": m.shininess, "specular_model": m.specular_model.name(), "two_sided": m.two_sided, "emission": j3(m.emission),
        });
        doc["t"] = json!(surf.t);
        doc["front_face"] = json!(surf.point.hit.front_face);
        doc["p"] = j3(surf.point.hit.point);
        doc["n"] = j3(surf.point.n);
        doc["v"] = j3(surf.point.v);
        doc["ambient"] = json!({"Ia": j3(surf.ambient_light), "term": j3(surf.ambient)});
        doc["lights"] = Value::Array(lights);
        doc
    }
}
