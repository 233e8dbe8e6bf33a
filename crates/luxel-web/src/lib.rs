//! # Luxel in the browser
//!
//! The engine compiled to WebAssembly (`wasm32-unknown-unknown`, through
//! wasm-bindgen) for the lighting playground in `web/`. One [`Engine`]
//! holds one scene; a page runs one engine in each of its Web Workers
//! (plain WebAssembly has no threads) and gives each a band of rows.
//!
//! | what the page does | here |
//! |---|---|
//! | read scene text (errors with line and column), keeping the last good scene | [`Engine::load`] |
//! | move a slider: change one value of the scene text, all else as written | [`Engine::edit_text`] |
//! | a dropped OBJ, PLY or glTF file | [`Engine::add_file`], [`Engine::model_scene`] |
//! | render a band of rows (`phong`, `whitted`, `path`), pass by pass | [`Engine::pass`] |
//! | the rasteriser's frame | [`Engine::raster`] |
//! | click a pixel: every term | [`Engine::explain`] |
//! | the component images | [`Engine::components`] |
//! | the real-time WebGL2 view's triangles, matrices, lights, materials | [`Engine::lecture`] |
//!
//! Every image is the native engine's, to the bit: a band is exactly those
//! rows of `luxel render`'s image, a component exactly its PNG file.
//! Fallible calls return `Err` with a JSON text (a thrown string in
//! JavaScript); a scene error is `{"file", "message", "diagnostics":
//! [{"line", "column", "message", "help"}]}`.

#![deny(unsafe_code)]

use luxel::film::{to_srgb8, Film};
use luxel::inspect::components::render_components;
use luxel::inspect::explain::explain;
use luxel::lights::LightKind;
use luxel::raster::pipeline::LectureScene;
use luxel::raster::gl_exact::LectureLight;
use luxel::render::{add_samples, RenderOptions};
use luxel::scene::files::InMemory;
use luxel::scene::{Document, IntegratorKind, Scene, SceneError, SourceFormat, DEFAULT_SCENE_TOML};
use serde_json::{json, Value};
use std::ops::Range;
use std::path::Path;
use wasm_bindgen::prelude::*;

/// The pool every render runs in. Plain WebAssembly has no threads: there
/// it is the calling thread itself, made a pool before anything else uses
/// rayon (a thread can belong to one pool only), and kept for good.
fn pool() -> &'static rayon::ThreadPool {
    thread_local! {
        static POOL: &'static rayon::ThreadPool = {
            let builder = rayon::ThreadPoolBuilder::new();
            #[cfg(target_family = "wasm")]
            let builder = builder.num_threads(1).use_current_thread();
            Box::leak(Box::new(builder.build().expect("a pool of the calling thread")))
        };
    }
    POOL.with(|p| *p)
}

/// How every render runs: in [`pool`].
fn options() -> RenderOptions<'static> {
    RenderOptions { pool: Some(pool()), ..RenderOptions::default() }
}

/// The name scene text is read under (and model files are relative to).
const SCENE_FILE: &str = "scene.toml";

/// One scene and what has been rendered of it.
#[wasm_bindgen]
pub struct Engine {
    files: InMemory,
    doc: Document,
    scene: Scene,
    band: Option<Band>,
}

/// A band of rows being rendered pass by pass: the sums of its pixels'
/// first `done` samples.
struct Band {
    rows: Range<u32>,
    done: u32,
    sums: Vec<[f64; 3]>,
}

impl Default for Engine {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen]
impl Engine {
    /// An engine holding the built-in scene.
    #[wasm_bindgen(constructor)]
    #[must_use]
    pub fn new() -> Engine {
        pool();
        let doc = Document::parse(DEFAULT_SCENE_TOML, SCENE_FILE, SourceFormat::Toml).expect("the built-in scene parses");
        let scene = doc.scene_with(&InMemory::new()).expect("the built-in scene is valid");
        Engine { files: InMemory::new(), doc, scene, band: None }
    }

    /// The text of the built-in scene (`scenes/default.toml`).
    #[wasm_bindgen(js_name = defaultScene)]
    #[must_use]
    pub fn default_scene() -> String {
        DEFAULT_SCENE_TOML.to_string()
    }

    /// Makes `bytes` the file `name` (a model, texture or `.mtl`), which
    /// scene text names relative to itself.
    #[wasm_bindgen(js_name = addFile)]
    pub fn add_file(&mut self, name: &str, bytes: Vec<u8>) {
        self.files.insert(name, bytes);
    }

    /// Reads scene text and makes it the scene; returns [`Engine::info`].
    ///
    /// # Errors
    /// The scene error's JSON; the last good scene stays.
    pub fn load(&mut self, text: &str) -> Result<String, String> {
        let doc = Document::parse(text, SCENE_FILE, SourceFormat::Toml).map_err(|e| scene_error(&e))?;
        let scene = doc.scene_with(&self.files).map_err(|e| scene_error(&e))?;
        self.doc = doc;
        self.scene = scene;
        self.band = None;
        Ok(self.info())
    }

    /// Scene text `text` with the value at key path `key`
    /// (`materials.teal_64.shininess`, `lights.2.position`) set to `value`
    /// (a TOML value), everything else as written (what a slider does).
    ///
    /// # Errors
    /// The scene error's JSON for text that is not TOML; `{"message"}` for
    /// a value that is not TOML or a path not in the text.
    #[wasm_bindgen(js_name = editText)]
    pub fn edit_text(text: &str, key: &str, value: &str) -> Result<String, String> {
        let doc = Document::parse(text, SCENE_FILE, SourceFormat::Toml).map_err(|e| scene_error(&e))?;
        doc.edited(key, value).map_err(|m| json!({ "message": m }).to_string())
    }

    /// Scene text for the model file `name` (added with
    /// [`Engine::add_file`]) on its own: a camera that frames it and the
    /// light rig `luxel render MODEL` gives it, or its own lights.
    ///
    /// # Errors
    /// The importer's error, as a scene error's JSON.
    #[wasm_bindgen(js_name = modelScene)]
    pub fn model_scene(&self, name: &str) -> Result<String, String> {
        let scene = luxel::scene::scene_for_model_with(Path::new(name), &self.files).map_err(|e| scene_error(&e))?;
        Ok(model_scene_text(&scene, name))
    }

    /// The scene as the page shows it, JSON: `width`, `height`, `spp`,
    /// `integrator`, `background`, `camera` (`position`, `look_at`, `up`,
    /// `fov` in degrees or null), `materials` (`name`, `key` — its key path in the
    /// text, or null — `ambient`, `diffuse`, `specular`, `shininess`,
    /// `specular_model`), `lights` (`name`, `key`, `type`, `color`,
    /// `intensity`, `shadows`, and `position`, `direction`, `inner_angle`,
    /// `outer_angle` where the kind has them) and `warnings`.
    #[must_use]
    pub fn info(&self) -> String {
        let s = &self.scene;
        let written_lights = self.doc.get("lights").ok().and_then(|l| l.as_array().map(Vec::len)).unwrap_or(0);
        let materials: Vec<Value> = s
            .materials
            .iter()
            .map(|m| {
                let key = format!("materials.{}", m.name);
                json!({
                    "name": m.name,
                    "key": self.doc.get(&key).is_ok().then_some(key),
                    "ambient": m.ambient.to_array(),
                    "diffuse": m.diffuse.to_array(),
                    "specular": m.specular.to_array(),
                    "shininess": m.shininess,
                    "specular_model": m.specular_model.name(),
                })
            })
            .collect();
        let lights: Vec<Value> = s
            .lights
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let mut v = json!({
                    "name": l.name,
                    "key": (i < written_lights).then(|| format!("lights.{i}")),
                    "color": l.color.to_array(),
                    "intensity": l.intensity,
                    "shadows": l.shadows,
                });
                let o = v.as_object_mut().expect("an object");
                let kind = match &l.kind {
                    LightKind::Ambient(_) => "ambient",
                    LightKind::Directional(d) => {
                        o.insert("direction".into(), json!(d.direction.to_array()));
                        "directional"
                    }
                    LightKind::Point(p) => {
                        o.insert("position".into(), json!(p.position.to_array()));
                        "point"
                    }
                    LightKind::Spot(p) => {
                        o.insert("position".into(), json!(p.position.to_array()));
                        o.insert("direction".into(), json!(p.direction.to_array()));
                        o.insert("inner_angle".into(), json!(p.inner_angle.to_degrees()));
                        o.insert("outer_angle".into(), json!(p.outer_angle.to_degrees()));
                        "spot"
                    }
                    LightKind::Environment(_) => "environment",
                };
                o.insert("type".into(), json!(kind));
                v
            })
            .collect();
        json!({
            "width": s.render.width,
            "height": s.render.height,
            "spp": s.render.spp.max(1),
            "integrator": s.render.integrator.name(),
            "background": s.render.background.to_array(),
            "camera": {
                "position": s.camera.position.to_array(),
                "look_at": s.camera.look_at.to_array(),
                "up": s.camera.up.to_array(),
                "fov": match s.camera.projection { luxel::camera::Projection::Perspective { fov } => Some(fov.to_degrees()), _ => None },
            },
            "materials": materials,
            "lights": lights,
            "warnings": s.warnings,
        })
        .to_string()
    }

    /// Renders rows `y0..y1` on to sample `samples` (at most the scene's
    /// `spp`), going on from the band's earlier passes when the band is
    /// the same, and returns the band's image so far as RGBA8: after the
    /// pass to `spp`, exactly those rows of `luxel render`'s PNG.
    ///
    /// # Errors
    /// `{"message"}` for rows or samples the scene does not have, or the
    /// `raster` integrator (see [`Engine::raster`]).
    pub fn pass(&mut self, y0: u32, y1: u32, samples: u32) -> Result<Vec<u8>, String> {
        let w = self.scene.render.width as usize;
        let fresh = self.band.as_ref().is_none_or(|b| b.rows != (y0..y1) || b.done > samples);
        if fresh {
            let n = w * y1.saturating_sub(y0) as usize;
            self.band = Some(Band { rows: y0..y1, done: 0, sums: vec![[0.0; 3]; n] });
        }
        let band = self.band.as_mut().expect("a band");
        if samples > band.done {
            add_samples(&self.scene, &options(), y0..y1, band.done..samples, &mut band.sums).map_err(message)?;
            band.done = samples;
        }
        let k = f64::from(band.done.max(1));
        let mut film = Film::new(w as u32, y1 - y0).map_err(message)?;
        for (px, s) in film.pixels_mut().iter_mut().zip(&band.sums) {
            *px = s.map(|c| (c / k) as f32);
        }
        Ok(rgba(&to_srgb8(&film, &self.scene.render.output_options())))
    }

    /// The `raster` integrator's whole frame as RGBA8 (`luxel render
    /// --integrator raster`'s PNG), whatever the scene's integrator.
    ///
    /// # Errors
    /// `{"message"}` when the frame cannot be had.
    pub fn raster(&self) -> Result<Vec<u8>, String> {
        let mut scene = self.scene.clone();
        scene.render.integrator = IntegratorKind::Raster;
        let (film, _) = luxel::render::render(&scene, &options()).map_err(message)?;
        Ok(rgba(&to_srgb8(&film, &scene.render.output_options())))
    }

    /// Every term of the lighting at pixel (x, y): `luxel explain --json`'s document.
    ///
    /// # Errors
    /// `{"message"}` for a pixel outside the image.
    pub fn explain(&self, x: u32, y: u32) -> Result<String, String> {
        let (w, h) = (self.scene.render.width, self.scene.render.height);
        if x >= w || y >= h {
            return Err(json!({ "message": format!("pixel {x},{y} is outside the {w}×{h} image") }).to_string());
        }
        Ok(explain(&self.scene, x, y).to_json(&self.scene).to_string())
    }

    /// The component images of the scene's render (`luxel render
    /// --components`): the picture, then every part, each as its PNG shows it.
    ///
    /// # Errors
    /// `{"message"}` when the render cannot run.
    pub fn components(&self) -> Result<ComponentImages, String> {
        let (parts, _) = render_components(&self.scene, &options()).map_err(message)?;
        let options = self.scene.render.output_options();
        let mut images = ComponentImages { width: self.scene.render.width, height: self.scene.render.height, ..ComponentImages::default() };
        let names = std::iter::once(("picture".to_string(), "picture")).chain(parts.images.iter().map(|c| {
            let set = match (c.sums.by_term, c.sums.by_source) {
                (true, true) => "both",
                (true, false) => "term",
                (false, true) => "source",
                (false, false) => "",
            };
            (c.name.clone(), set)
        }));
        for (name, set) in names {
            let bytes = parts.srgb8(&name, &options).unwrap_or_default();
            images.rgba.push(rgba(&bytes));
            images.names.push(name);
            images.sets.push(set.to_string());
        }
        Ok(images)
    }

    /// What the lecture's shaders draw the scene from, for the WebGL2 view.
    #[must_use]
    pub fn lecture(&self) -> Lecture {
        Lecture(LectureScene::of(&self.scene))
    }
}

/// The component images: `count` of them, each with a name, the sum it
/// belongs to (`term`, `source`, `both`, or empty) and RGBA8 pixels.
#[wasm_bindgen]
#[derive(Default)]
pub struct ComponentImages {
    width: u32,
    height: u32,
    names: Vec<String>,
    sets: Vec<String>,
    rgba: Vec<Vec<u8>>,
}

#[wasm_bindgen]
impl ComponentImages {
    /// How many images.
    #[must_use]
    pub fn count(&self) -> usize {
        self.names.len()
    }
    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }
    /// Image `i`'s name (`picture`, `diffuse`, `light-2-bulb`, …).
    #[must_use]
    pub fn name(&self, i: usize) -> String {
        self.names.get(i).cloned().unwrap_or_default()
    }
    /// Which sum image `i` is part of: `term`, `source`, `both`, `picture` or empty.
    #[must_use]
    pub fn set(&self, i: usize) -> String {
        self.sets.get(i).cloned().unwrap_or_default()
    }
    /// Image `i`'s RGBA8 pixels, top row first.
    #[must_use]
    pub fn rgba(&self, i: usize) -> Vec<u8> {
        self.rgba.get(i).cloned().unwrap_or_default()
    }
}

/// The lecture's shader inputs ([`LectureScene`]) as typed arrays.
#[wasm_bindgen]
pub struct Lecture(LectureScene);

#[wasm_bindgen]
impl Lecture {
    /// Corner positions, world space, xyz.
    #[must_use]
    pub fn positions(&self) -> Vec<f32> {
        self.0.positions.iter().flatten().copied().collect()
    }
    /// Corner normals, world space, xyz.
    #[must_use]
    pub fn normals(&self) -> Vec<f32> {
        self.0.normals.iter().flatten().copied().collect()
    }
    /// Triangle corner indices.
    #[must_use]
    pub fn indices(&self) -> Vec<u32> {
        self.0.indices.iter().flatten().copied().collect()
    }
    /// Each corner's material (a corner belongs to one object).
    #[wasm_bindgen(js_name = cornerMaterials)]
    #[must_use]
    pub fn corner_materials(&self) -> Vec<f32> {
        let mut m = vec![0f32; self.0.positions.len()];
        for (tri, &mat) in self.0.indices.iter().zip(&self.0.triangle_material) {
            for &i in tri {
                m[i as usize] = mat as f32;
            }
        }
        m
    }
    /// The view matrix, column-major (as `uniformMatrix4fv` takes it).
    #[must_use]
    pub fn view(&self) -> Vec<f32> {
        column_major(&self.0.v)
    }
    /// The projection times the view matrix in `f32`, as `--glsl-exact`
    /// multiplies them, column-major.
    #[must_use]
    pub fn mvp(&self) -> Vec<f32> {
        column_major(&luxel::raster::gl_exact::mul(&self.0.p, &self.0.v))
    }
    /// The projection matrix, column-major.
    #[must_use]
    pub fn projection(&self) -> Vec<f32> {
        column_major(&self.0.p)
    }
    /// The materials as the shader's `vec4`s, 12 floats each: `ka·Ia` and
    /// the shininess, `kd` and 0, `ks` and 0.
    #[must_use]
    pub fn materials(&self) -> Vec<f32> {
        self.0.materials.iter().flat_map(|m| m.ambient.into_iter().chain([m.shininess]).chain(m.diffuse).chain([0.0]).chain(m.specular).chain([0.0])).collect()
    }
    /// The lights, 8 floats each: kind (0 point, 1 directional), position
    /// or direction (3), colour × intensity (3), 0.
    #[must_use]
    pub fn lights(&self) -> Vec<f32> {
        self.0
            .lights
            .iter()
            .flat_map(|l| match *l {
                LectureLight::Point { position, color } => [0.0, position[0], position[1], position[2], color[0], color[1], color[2], 0.0],
                LectureLight::Directional { direction, color } => [1.0, direction[0], direction[1], direction[2], color[0], color[1], color[2], 0.0],
            })
            .collect()
    }
}

fn column_major(m: &[[f32; 4]; 4]) -> Vec<f32> {
    (0..16).map(|i| m[i % 4][i / 4]).collect()
}

/// RGB8 to RGBA8, opaque.
fn rgba(rgb: &[u8]) -> Vec<u8> {
    rgb.chunks_exact(3).flat_map(|p| [p[0], p[1], p[2], 255]).collect()
}

fn message(e: impl std::fmt::Display) -> String {
    json!({ "message": e.to_string() }).to_string()
}

/// A scene error as JSON: the whole message and each problem's place.
fn scene_error(e: &SceneError) -> String {
    let diagnostics: Vec<Value> = e
        .diagnostics
        .iter()
        .map(|d| json!({ "line": d.position.map(|p| p.0), "column": d.position.map(|p| p.1), "message": d.message, "help": d.help }))
        .collect();
    json!({ "file": e.file, "message": e.to_string(), "diagnostics": diagnostics }).to_string()
}

/// Scene text for a model file rendered on its own: its scene's camera
/// and lights written out, and the model as a mesh object.
fn model_scene_text(scene: &Scene, name: &str) -> String {
    use std::fmt::Write;
    let v = |p: luxel::math::Vec3| format!("[{}, {}, {}]", p.x, p.y, p.z);
    let c = &scene.camera;
    let mut s = format!(
        "# {name}, framed by the camera `luxel render {name}` gives it.\n\n[render]\nwidth = {}\nheight = {}\nspp = 4\nintegrator = \"phong\"\n\n[camera]\ntype = \"perspective\"\nposition = {}\nlook_at = {}\nup = {}\nfov = {}\n\n[[objects]]\ntype = \"mesh\"\nfile = {name:?}\n",
        scene.render.width.min(640),
        (f64::from(scene.render.height) * f64::from(scene.render.width.min(640)) / f64::from(scene.render.width.max(1))).round() as u32,
        v(c.position),
        v(c.look_at),
        v(c.up),
        match c.projection {
            luxel::camera::Projection::Perspective { fov } => fov.to_degrees(),
            _ => 45.0,
        },
    );
    for l in scene.lights.iter().filter(|l| !l.name.starts_with(name)) {
        let _ = write!(s, "\n[[lights]]\nname = {:?}\ncolor = {}\nintensity = {}\n", l.name, v(l.color), l.intensity);
        match &l.kind {
            LightKind::Ambient(_) => s.push_str("type = \"ambient\"\n"),
            LightKind::Directional(d) => {
                let _ = write!(s, "type = \"directional\"\ndirection = {}\n", v(d.direction));
            }
            LightKind::Point(p) => {
                let _ = write!(s, "type = \"point\"\nposition = {}\n", v(p.position));
            }
            _ => {}
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_passed_to_spp_is_those_rows_of_the_native_render() {
        let mut engine = Engine::new();
        let text = Engine::edit_text(&Engine::default_scene(), "render.width", "48").unwrap();
        engine.load(&text).unwrap();
        let text = Engine::edit_text(&text, "render.height", "27").unwrap();
        engine.load(&text).unwrap();
        let (film, _) = luxel::render::render(&engine.scene, &options()).unwrap();
        let native = rgba(&to_srgb8(&film, &engine.scene.render.output_options()));
        let spp = engine.scene.render.spp;
        let mut image = Vec::new();
        for (y0, y1) in [(0, 10), (10, 27)] {
            engine.pass(y0, y1, 1).unwrap();
            let partial = engine.pass(y0, y1, spp / 2).unwrap();
            let band = engine.pass(y0, y1, spp).unwrap();
            assert_ne!(partial, band, "the passes add samples");
            image.extend(band);
        }
        assert_eq!(image, native);
    }

    #[test]
    fn a_bad_scene_is_refused_with_its_place_and_the_last_good_one_stays() {
        let mut engine = Engine::new();
        let before = engine.info();
        let text = Engine::default_scene().replace("shininess = 16", "shininess = 16x");
        let err: Value = serde_json::from_str(&engine.load(&text).unwrap_err()).unwrap();
        let line = Engine::default_scene().lines().position(|l| l == "shininess = 16").unwrap() + 1;
        assert_eq!(err["diagnostics"][0]["line"], json!(line));
        assert_eq!(err["diagnostics"][0]["column"], json!(13));
        assert!(err["message"].as_str().unwrap().contains(&format!("scene.toml:{line}:")));
        assert_eq!(engine.info(), before);
    }

    #[test]
    fn info_names_the_key_paths_that_sliders_edit() {
        let mut engine = Engine::new();
        let info: Value = serde_json::from_str(&engine.info()).unwrap();
        assert_eq!(info["materials"][2]["key"], json!("materials.teal_64"));
        assert_eq!(info["lights"][3]["type"], json!("spot"));
        assert_eq!(info["lights"][3]["outer_angle"].as_f64().unwrap().round(), 16.0);
        let text = Engine::edit_text(&Engine::default_scene(), "materials.teal_64.shininess", "8").unwrap();
        let info: Value = serde_json::from_str(&engine.load(&text).unwrap()).unwrap();
        assert_eq!(info["materials"][2]["shininess"], json!(8.0));
    }

    #[test]
    fn a_dropped_model_becomes_a_scene_that_frames_it() {
        let mut engine = Engine::new();
        engine.add_file("tri.obj", b"v -1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec());
        let text = engine.model_scene("tri.obj").unwrap();
        engine.load(&text).unwrap();
        let image = engine.pass(0, engine.scene.render.height, 1).unwrap();
        assert!(image.chunks(4).any(|p| p[..3] != image[..3]), "the model is seen");
        assert!(engine.model_scene("none.obj").is_err());
    }

    #[test]
    fn the_lecture_inputs_are_the_glsl_exact_frame() {
        let engine = Engine::new();
        let l = engine.lecture();
        assert_eq!(l.positions().len(), l.normals().len());
        assert_eq!(l.corner_materials().len() * 3, l.positions().len());
        assert_eq!(l.materials().len(), 12 * engine.scene.materials.len());
        let (m, mats) = (&engine.scene.materials[0], l.materials());
        assert_eq!(mats[3], m.shininess as f32, "α beside ka·Ia");
        assert_eq!(mats[4..7], m.diffuse.as_vec3().to_array(), "kd in the second vec4");
        // The default scene's point and directional lights.
        assert_eq!(l.lights().len(), 8 * 2);
        let v = engine.scene.camera.view_matrix();
        let translation: Vec<f32> = (0..3).map(|r| v.row(r)[3] as f32).collect();
        assert_eq!(l.view()[12..15], translation[..], "column-major: the translation last");
    }
}
