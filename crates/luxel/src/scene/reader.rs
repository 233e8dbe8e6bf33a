//! The scene file reader: a [`Node`] tree to a validated [`Scene`].
//!
//! Every problem is collected (not only the first), each pointing at its
//! line and column, saying what is wrong and what would be right.
//! docs/scene-format.md is the user's reference for every key read here.

use super::diagnostic::{Diagnostic, SceneError};
use super::json::parse_json;
use super::value::{parse_toml, Entry, Node, Value};
use super::{IntegratorKind, RenderSettings, Scene};
use crate::camera::{Camera, Projection};
use crate::color::{parse_hex, Color};
use crate::film::{PixelFilter, Tonemap};
use crate::geometry::{Cuboid, Meshes, Object, Plane, Quad, Shape, Sphere, Transform, Triangle};
use crate::lights::{
    AmbientLight, ConeCurve, DirectionalLight, DistanceFalloff, FalloffCurve, Light, LightKind, PointLight, SpotLight,
};
use crate::materials::{Material, Model, SpecularModel};
use crate::textures::{Checker, CheckerSpace, ImageTexture, Texture, Wrap};
use crate::math::{Mat4, Vec3};
use std::ops::Range;
use std::path::Path;

/// The largest image side accepted, pixels.
pub const MAX_SIDE: u32 = 65_535;
/// The largest image accepted, pixels (3 GiB of film at 12 bytes a pixel).
pub const MAX_PIXELS: u64 = 1 << 28;
/// The most samples per pixel accepted.
pub const MAX_SPP: u32 = 1 << 20;

/// The syntax a scene file is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFormat {
    /// TOML (the usual).
    Toml,
    /// JSON with the same structure.
    Json,
}

/// Reads and validates a scene file; `.json` files are read as JSON,
/// everything else as TOML.
///
/// # Errors
/// [`SceneError`] with every problem found, or the I/O error.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    if super::import::is_model_file(path) {
        return super::scene_for_model(path);
    }
    parse(&read_source(path)?, &path.display().to_string(), format_of(path))
}

/// Reads and validates scene text; `file` names it in messages.
///
/// # Errors
/// [`SceneError`] with every problem found.
pub fn parse(src: &str, file: &str, format: SourceFormat) -> Result<Scene, SceneError> {
    read_tree(src, file, &parse_tree(src, file, format)?)
}

/// Parses scene text into its spanned value tree (syntax only).
///
/// # Errors
/// [`SceneError`] with the syntax error.
pub(crate) fn parse_tree(src: &str, file: &str, format: SourceFormat) -> Result<Node, SceneError> {
    let root = match format {
        SourceFormat::Toml => parse_toml(src),
        SourceFormat::Json => parse_json(src),
    };
    root.map_err(|(span, message)| {
        let what = if format == SourceFormat::Json { "JSON" } else { "TOML" };
        SceneError { file: file.to_string(), diagnostics: vec![Diagnostic::at(src, span, format!("{what} syntax error: {message}"), None)] }
    })
}

/// Validates a value tree read from `src` into a scene.
///
/// # Errors
/// [`SceneError`] with every problem found.
pub(crate) fn read_tree(src: &str, file: &str, root: &Node) -> Result<Scene, SceneError> {
    let mut r = Reader { src, diags: Vec::new() };
    match r.scene(root, file) {
        Some(scene) if r.diags.is_empty() => Ok(scene),
        _ => Err(SceneError { file: file.to_string(), diagnostics: r.diags }),
    }
}

/// The syntax of a file, by its extension: `.json` is JSON, anything else TOML.
#[must_use]
pub fn format_of(path: &Path) -> SourceFormat {
    let is_json = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if is_json { SourceFormat::Json } else { SourceFormat::Toml }
}

/// Reads a scene file's text, with a clear error for a missing or non-UTF-8 file.
///
/// # Errors
/// [`SceneError`] naming the file.
pub(crate) fn read_source(path: &Path) -> Result<String, SceneError> {
    let file = path.display().to_string();
    let fail = |message: String, help: Option<String>| SceneError {
        file: file.clone(),
        diagnostics: vec![Diagnostic::general(message, help)],
    };
    let bytes = std::fs::read(path).map_err(|e| {
        let help = (e.kind() == std::io::ErrorKind::NotFound)
            .then(|| "check the path; `luxel render` with no file renders the built-in scene".to_string());
        fail(format!("cannot read the scene file: {e}"), help)
    })?;
    String::from_utf8(bytes).map_err(|e| {
        fail(format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()), Some("save the scene file as UTF-8".into()))
    })
}

/// Checks an image size against [`MAX_SIDE`] and [`MAX_PIXELS`].
///
/// # Errors
/// What is wrong, as a sentence.
pub fn check_image_size(width: u32, height: u32) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("the image size {width}×{height} is empty; width and height must be at least 1"));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!("the image size {width}×{height} is too large; each side must be at most {MAX_SIDE}"));
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(format!(
            "the image {width}×{height} has {pixels} pixels and would need {} GiB; at most {MAX_PIXELS} pixels fit",
            (pixels * 12) >> 30
        ));
    }
    Ok(())
}

const TOP_KEYS: &[&str] = &["render", "camera", "materials", "objects", "lights"];
const RENDER_KEYS: &[&str] = &[
    "width", "height", "spp", "seed", "integrator", "background", "filter", "exposure", "tonemap", "max_depth", "transmissive_shadows",
    "rr_depth", "sampler", "shading", "shadow_maps", "shadow_map_size", "msaa", "glsl_exact", "sphere_stacks",
];
const PERSPECTIVE_KEYS: &[&str] = &["type", "position", "look_at", "up", "fov", "near", "far"];
const ORTHOGRAPHIC_KEYS: &[&str] = &["type", "position", "look_at", "up", "height", "near", "far"];
const MATRIX_CAMERA_KEYS: &[&str] = &["type", "view", "projection"];
const MATERIAL_KEYS: &[&str] = &[
    "ambient", "diffuse", "specular", "shininess", "specular_model", "two_sided", "emission", "reflectivity", "transmission", "ior",
    "fresnel", "absorption", "ambient_texture", "diffuse_texture", "specular_texture", "two_sided_emission", "model",
    "roughness", "metallic",
];
const OBJECT_KEYS: &[&str] = &["type", "name", "material", "transform"];
const MESH_KEYS: &[&str] = &["file"];
const TRANSFORM_KEYS: &[&str] = &["translate", "rotate", "scale", "matrix"];
const LIGHT_KEYS: &[&str] = &["type", "name", "color", "intensity", "shadows"];
const POINT_KEYS: &[&str] = &["position", "falloff", "range"];
const SPOT_KEYS: &[&str] = &["position", "falloff", "range", "direction", "inner_angle", "outer_angle", "cone"];
const SHAPE_TYPES: &[&str] = &["sphere", "plane", "quad", "triangle", "box", "mesh"];
const LIGHT_TYPES: &[&str] = &["ambient", "directional", "point", "spot", "environment"];

fn shape_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "sphere" => &["center", "radius"],
        "plane" => &["point", "normal"],
        "quad" => &["origin", "edge_u", "edge_v"],
        "triangle" => &["a", "b", "c"],
        "box" => &["min", "max"],
        "mesh" => MESH_KEYS,
        _ => &[],
    }
}

fn light_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "directional" => &["direction"],
        "point" => POINT_KEYS,
        "spot" => SPOT_KEYS,
        "environment" => &["file", "rotate"],
        _ => &[],
    }
}

/// What the objects list builds.
struct Built {
    textures: Vec<Texture>,
    materials: Vec<Material>,
    objects: Vec<Object>,
    meshes: Meshes,
    lights: Vec<Light>,
    warnings: Vec<String>,
}

/// A table being read: its entries and how messages name it.
struct Fields<'n> {
    entries: &'n [Entry],
    span: Range<usize>,
    what: String,
}

impl<'n> Fields<'n> {
    fn get(&self, key: &str) -> Option<&'n Node> {
        self.entries.iter().find(|e| e.key == key).map(|e| &e.node)
    }
}

struct Reader<'s> {
    src: &'s str,
    diags: Vec<Diagnostic>,
}

impl Reader<'_> {
    fn err(&mut self, span: &Range<usize>, message: String, help: Option<String>) {
        self.diags.push(Diagnostic::at(self.src, span.clone(), message, help));
    }

    /// Opens `node` as a table whose keys must be among `allowed`;
    /// `elsewhere` lists keys that are valid in a sibling kind (for a
    /// clearer message than "unknown").
    fn table<'n>(&mut self, node: &'n Node, what: &str, allowed: &[&str], elsewhere: &[(&str, &str)]) -> Option<Fields<'n>> {
        let Value::Table(entries) = &node.value else {
            self.err(&node.span, format!("{what} must be a table, found {}", node.value.type_name()), None);
            return None;
        };
        for e in entries {
            if allowed.contains(&e.key.as_str()) {
                continue;
            }
            if let Some((_, owner)) = elsewhere.iter().find(|(k, _)| *k == e.key) {
                self.err(&e.key_span, format!("key `{}` does not apply to {what}", e.key), Some(format!("`{}` belongs to {owner}", e.key)));
                continue;
            }
            let help = match closest(&e.key, allowed) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the keys of {what} are: {}", allowed.join(", ")),
            };
            self.err(&e.key_span, format!("unknown key `{}` in {what}", e.key), Some(help));
        }
        Some(Fields { entries, span: node.span.clone(), what: what.to_string() })
    }

    fn type_error(&mut self, node: &Node, key: &str, f: &Fields<'_>, want: &str, example: &str) {
        self.err(
            &node.span,
            format!("`{key}` of {} must be {want}, found {}", f.what, node.value.type_name()),
            Some(format!("for example `{key} = {example}`")),
        );
    }

    fn finite(&mut self, node: &Node, key: &str, f: &Fields<'_>) -> Option<f64> {
        let v = match node.value {
            Value::Int(i) => i as f64,
            Value::Float(x) => x,
            _ => return None,
        };
        if v.is_finite() {
            Some(v)
        } else {
            self.err(&node.span, format!("`{key}` of {} must be a finite number, found {v}", f.what), None);
            None
        }
    }

    fn number(&mut self, f: &Fields<'_>, key: &str) -> Option<f64> {
        let node = f.get(key)?;
        if !matches!(node.value, Value::Int(_) | Value::Float(_)) {
            self.type_error(node, key, f, "a number", "1.0");
            return None;
        }
        self.finite(node, key, f)
    }

    /// A number satisfying `ok`, described as `rule` in the message.
    fn number_where(&mut self, f: &Fields<'_>, key: &str, ok: impl Fn(f64) -> bool, rule: &str) -> Option<f64> {
        let v = self.number(f, key)?;
        if ok(v) {
            Some(v)
        } else {
            let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
            self.err(&span, format!("`{key}` of {} must be {rule}, got {v}", f.what), None);
            None
        }
    }

    fn integer(&mut self, f: &Fields<'_>, key: &str, min: i64, max: i64) -> Option<i64> {
        let node = f.get(key)?;
        match node.value {
            Value::Int(i) if (min..=max).contains(&i) => Some(i),
            Value::Int(i) => {
                self.err(&node.span, format!("`{key}` of {} must be between {min} and {max}, got {i}", f.what), None);
                None
            }
            // A whole number too large for an integer reaches here as a float.
            Value::Float(x) if x.fract() == 0.0 && !(min as f64..=max as f64).contains(&x) => {
                self.err(&node.span, format!("`{key}` of {} must be between {min} and {max}, got {x:e}", f.what), None);
                None
            }
            Value::Float(x) => {
                self.err(
                    &node.span,
                    format!("`{key}` of {} must be a whole number, found {}", f.what, node.value.type_name()),
                    x.is_finite().then(|| format!("write `{key} = {}`", x.round())),
                );
                None
            }
            _ => {
                self.type_error(node, key, f, "an integer", "16");
                None
            }
        }
    }

    fn boolean(&mut self, f: &Fields<'_>, key: &str) -> Option<bool> {
        let node = f.get(key)?;
        match node.value {
            Value::Bool(b) => Some(b),
            _ => {
                self.type_error(node, key, f, "true or false", "true");
                None
            }
        }
    }

    fn string<'n>(&mut self, f: &Fields<'n>, key: &str) -> Option<&'n str> {
        let node = f.get(key)?;
        match &node.value {
            Value::Str(s) => Some(s),
            _ => {
                self.type_error(node, key, f, "a string", "\"name\"");
                None
            }
        }
    }

    /// A string that must be one of `choices`.
    fn choice<'n>(&mut self, f: &Fields<'n>, key: &str, choices: &[&str]) -> Option<&'n str> {
        let s = self.string(f, key)?;
        if choices.contains(&s) {
            return Some(s);
        }
        let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
        let list = choices.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(", ");
        let help = match closest(s, choices) {
            Some(c) => format!("did you mean \"{c}\"? (one of {list})"),
            None => format!("use one of {list}"),
        };
        self.err(&span, format!("`{key}` of {} cannot be \"{s}\"", f.what), Some(help));
        None
    }

    fn numbers(&mut self, node: &Node, key: &str, f: &Fields<'_>, n: usize, want: &str, example: &str) -> Option<Vec<f64>> {
        let Value::Array(items) = &node.value else {
            self.type_error(node, key, f, want, example);
            return None;
        };
        if items.len() != n || !items.iter().all(|i| matches!(i.value, Value::Int(_) | Value::Float(_))) {
            self.err(
                &node.span,
                format!("`{key}` of {} must be {want}, found {} element(s)", f.what, items.len()),
                Some(format!("for example `{key} = {example}`")),
            );
            return None;
        }
        let mut out = Vec::with_capacity(n);
        for item in items {
            out.push(self.finite(item, key, f)?);
        }
        Some(out)
    }

    fn vec3(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        let node = f.get(key)?;
        let v = self.numbers(node, key, f, 3, "an array of 3 numbers [x, y, z]", "[0, 1, 0]")?;
        Some(Vec3::new(v[0], v[1], v[2]))
    }

    /// A vector that must not be zero; returned normalised.
    fn direction(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        let v = self.vec3(f, key)?;
        match v.try_normalize() {
            Some(d) => Some(d),
            None => {
                let span = f.get(key).map(|n| n.span.clone()).unwrap_or_default();
                self.err(&span, format!("`{key}` of {} must not be the zero vector", f.what), Some("give a direction such as [0, -1, 0]".into()));
                None
            }
        }
    }

    /// A colour: `[r, g, b]` (linear, each ≥ 0), `"#rrggbb"` (sRGB) or a grey number.
    fn color(&mut self, f: &Fields<'_>, key: &str) -> Option<Color> {
        let node = f.get(key)?;
        let want = "a colour: [r, g, b] (linear), \"#rrggbb\" (sRGB) or a grey level";
        let c = match &node.value {
            Value::Str(s) => match parse_hex(s) {
                Some(c) => c,
                None => {
                    self.err(&node.span, format!("`{key}` of {} is not a \"#rrggbb\" colour: \"{s}\"", f.what), Some("write six hex digits, e.g. \"#33ccff\", or linear [r, g, b]".into()));
                    return None;
                }
            },
            Value::Int(_) | Value::Float(_) => Color::splat(self.finite(node, key, f)?),
            Value::Array(_) => {
                let v = self.numbers(node, key, f, 3, want, "[0.8, 0.8, 0.8]")?;
                Color::new(v[0], v[1], v[2])
            }
            _ => {
                self.type_error(node, key, f, want, "[0.8, 0.8, 0.8]");
                return None;
            }
        };
        if c.min_element() < 0.0 {
            self.err(&node.span, format!("`{key}` of {} must not be negative", f.what), Some("colour components are ≥ 0".into()));
            return None;
        }
        Some(c)
    }

    fn missing(&mut self, f: &Fields<'_>, key: &str, example: &str) {
        self.err(&f.span, format!("{} needs `{key}`", f.what), Some(format!("add `{key} = {example}`")));
    }

    fn required_vec3(&mut self, f: &Fields<'_>, key: &str) -> Option<Vec3> {
        if f.get(key).is_none() {
            self.missing(f, key, "[x, y, z]");
            return None;
        }
        self.vec3(f, key)
    }

    // ---- the sections ----

    fn scene(&mut self, root: &Node, file: &str) -> Option<Scene> {
        let top = self.table(root, "the scene file", TOP_KEYS, &[])?;
        let render = match top.get("render") {
            Some(n) => self.render(n),
            None => Some(RenderSettings::default()),
        };
        let camera = match top.get("camera") {
            Some(n) => self.camera(n),
            None => Camera::new(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { fov: 45f64.to_radians() }),
        };
        let base = Path::new(file).parent().unwrap_or(Path::new(""));
        let mut textures = Vec::new();
        let materials = match top.get("materials") {
            Some(n) => self.materials(n, base, &mut textures),
            None => Vec::new(),
        };
        let mut lights = match top.get("lights") {
            Some(n) => self.list(n, "lights", |r, item, i| r.light(item, i, base)),
            None => Vec::new(),
        };
        let mut out = Built { materials, objects: Vec::new(), meshes: Meshes::default(), lights: Vec::new(), warnings: Vec::new(), textures };
        if let Some(n) = top.get("objects") {
            // One entry may add several objects (a mesh file's parts) to `out`.
            self.list(n, "objects", |r, item, i| r.object(item, i, base, &mut out));
        }
        lights.append(&mut out.lights);
        let mut scene = Scene::new(file.to_string(), render?, camera?, out.materials, out.objects, lights, out.meshes);
        scene.warnings = out.warnings;
        scene.textures = out.textures;
        Some(scene)
    }

    /// An array of tables (`[[objects]]`), each read by `read`.
    fn list<T>(&mut self, node: &Node, what: &str, mut read: impl FnMut(&mut Self, &Node, usize) -> Option<T>) -> Vec<T> {
        let Value::Array(items) = &node.value else {
            self.err(&node.span, format!("`{what}` must be an array of tables, found {}", node.value.type_name()), Some(format!("write each entry under a [[{what}]] header")));
            return Vec::new();
        };
        items.iter().enumerate().filter_map(|(i, item)| read(self, item, i)).collect()
    }

    fn render(&mut self, node: &Node) -> Option<RenderSettings> {
        let f = self.table(node, "[render]", RENDER_KEYS, &[])?;
        let d = RenderSettings::default();
        let max_side = i64::from(MAX_SIDE);
        let width = self.integer(&f, "width", 1, max_side).map_or(d.width, |v| v as u32);
        let height = self.integer(&f, "height", 1, max_side).map_or(d.height, |v| v as u32);
        if let Err(message) = check_image_size(width, height) {
            self.err(&f.get("height").map_or(f.span.clone(), |n| n.span.clone()), message, Some("lower width or height".into()));
        }
        let integrator = self.choice(&f, "integrator", &["phong", "whitted", "path", "raster"]).map(|s| match s {
                "whitted" => IntegratorKind::Whitted,
                "path" => IntegratorKind::Path,
                "raster" => IntegratorKind::Raster,
                _ => IntegratorKind::Phong,
            });
        let filter = self.choice(&f, "filter", &["box", "tent"]).map(|s| if s == "tent" { PixelFilter::Tent } else { PixelFilter::Box });
        let tonemap = self.choice(&f, "tonemap", &["clamp", "reinhard", "aces"]).map(|s| match s {
            "reinhard" => Tonemap::Reinhard,
            "aces" => Tonemap::Aces,
            _ => Tonemap::Clamp,
        });
        Some(RenderSettings {
            width,
            height,
            spp: self.integer(&f, "spp", 1, i64::from(MAX_SPP)).map_or(d.spp, |v| v as u32),
            seed: self.integer(&f, "seed", 0, i64::MAX).map_or(d.seed, |v| v as u64),
            integrator: integrator.unwrap_or(d.integrator),
            background: self.color(&f, "background").unwrap_or(d.background),
            filter: filter.unwrap_or(d.filter),
            exposure: self.number(&f, "exposure").unwrap_or(d.exposure),
            tonemap: tonemap.unwrap_or(d.tonemap),
            max_depth: self.integer(&f, "max_depth", 1, 64).map_or(d.max_depth, |v| v as u32),
            transmissive_shadows: self.boolean(&f, "transmissive_shadows").unwrap_or(d.transmissive_shadows),
            rr_depth: self.integer(&f, "rr_depth", 1, 1024).map_or(d.rr_depth, |v| v as u32),
            sampler: match self.choice(&f, "sampler", &["sobol", "independent"]) {
                Some("independent") => crate::sampling::SamplerKind::Independent,
                _ => d.sampler,
            },
            raster: self.raster_settings(&f),
        })
    }

    fn raster_settings(&mut self, f: &Fields<'_>) -> super::raster_settings::RasterSettings {
        use super::raster_settings::Shading;
        let d = super::raster_settings::RasterSettings::default();
        let msaa = self.integer(f, "msaa", 1, 4).map(|v| v as u32);
        if let (Some(m), Some(node)) = (msaa, f.get("msaa")) {
            if m != 1 && m != 4 {
                self.err(&node.span, format!("`msaa` of {} must be 1 or 4 samples per pixel, found {m}", f.what), Some("write msaa = 4 for 4× multisampling".into()));
            }
        }
        super::raster_settings::RasterSettings {
            shading: match self.choice(f, "shading", &["flat", "gouraud", "phong"]) {
                Some("flat") => Shading::Flat,
                Some("gouraud") => Shading::Gouraud,
                Some(_) => Shading::Phong,
                None => d.shading,
            },
            shadow_maps: self.boolean(f, "shadow_maps").unwrap_or(d.shadow_maps),
            shadow_map_size: self.integer(f, "shadow_map_size", 16, 16384).map_or(d.shadow_map_size, |v| v as u32),
            msaa: msaa.filter(|m| *m == 1 || *m == 4).unwrap_or(d.msaa),
            glsl_exact: self.boolean(f, "glsl_exact").unwrap_or(d.glsl_exact),
            sphere_stacks: self.integer(f, "sphere_stacks", 2, 4096).map_or(d.sphere_stacks, |v| v as u32),
        }
    }

    fn camera(&mut self, node: &Node) -> Option<Camera> {
        let kind = match node.value {
            Value::Table(ref t) => t.iter().find(|e| e.key == "type").map(|e| &e.node),
            _ => None,
        };
        let has = |key: &str| matches!(node.value, Value::Table(ref t) if t.iter().any(|e| e.key == key));
        let kind = match kind.map(|n| &n.value) {
            Some(Value::Str(s)) if s == "orthographic" => "orthographic",
            Some(Value::Str(s)) if s == "matrices" => "matrices",
            _ if has("view") || has("projection") => "matrices",
            _ => "perspective",
        };
        let (allowed, elsewhere): (&[&str], &[(&str, &str)]) = match kind {
            "orthographic" => (ORTHOGRAPHIC_KEYS, &[("fov", "perspective cameras"), ("view", "matrix cameras"), ("projection", "matrix cameras")]),
            "matrices" => (MATRIX_CAMERA_KEYS, &[("position", "perspective and orthographic cameras (a matrix camera's eye is in `view`)"), ("look_at", "perspective and orthographic cameras"), ("up", "perspective and orthographic cameras"), ("fov", "perspective cameras (a matrix camera's is in `projection`)"), ("height", "orthographic cameras"), ("near", "perspective and orthographic cameras (a matrix camera's are in `projection`)"), ("far", "perspective and orthographic cameras (a matrix camera's are in `projection`)")]),
            _ => (PERSPECTIVE_KEYS, &[("height", "orthographic cameras (the image height is [render] height)"), ("view", "matrix cameras"), ("projection", "matrix cameras")]),
        };
        let f = self.table(node, &format!("[camera] ({kind})"), allowed, elsewhere)?;
        self.choice(&f, "type", &["perspective", "orthographic", "matrices"]);
        if kind == "matrices" {
            let (Some(v), Some(p)) = (f.get("view"), f.get("projection")) else {
                self.err(&f.span, format!("{} needs both `view` and `projection`", f.what), Some("give both 4×4 matrices (row-major, column vectors), or a position, look_at and fov".into()));
                return None;
            };
            let view = Mat4::from_cols_array_2d(&self.matrix_rows(v, &f, "view")?).transpose();
            let projection = Mat4::from_cols_array_2d(&self.matrix_rows(p, &f, "projection")?).transpose();
            let camera = Camera::from_matrices(view, projection);
            if camera.is_none() {
                self.err(&f.span, format!("{}: `projection · view` is singular, so no ray can be cast through the pixels", f.what), Some("check the matrices are row-major with the translation in the last column".into()));
            }
            return camera;
        }
        let position = self.vec3(&f, "position").unwrap_or(Vec3::new(0.0, 0.0, 5.0));
        let look_at = self.vec3(&f, "look_at").unwrap_or(Vec3::ZERO);
        let up = self.direction(&f, "up").unwrap_or(Vec3::Y);
        let projection = if kind == "orthographic" {
            Projection::Orthographic { height: self.number_where(&f, "height", |h| h > 0.0, "> 0 (metres seen vertically)").unwrap_or(2.0) }
        } else {
            let fov = self.number_where(&f, "fov", |v| v > 0.0 && v < 180.0, "between 0 and 180 degrees (exclusive)").unwrap_or(45.0);
            Projection::Perspective { fov: fov.to_radians() }
        };
        let near = self.number_where(&f, "near", |v| v > 0.0, "> 0 (metres)").unwrap_or(0.01);
        let far = self.number_where(&f, "far", |v| v > near, "greater than `near` (metres)").unwrap_or(1e4_f64.max(2.0 * near));
        let camera = Camera::new(position, look_at, up, projection).map(|c| c.with_clip(near, far));
        if camera.is_none() {
            let (message, help) = if (look_at - position).length_squared() == 0.0 {
                ("`look_at` equals `position`: the camera has no viewing direction", "move `look_at` away from `position`")
            } else {
                ("`up` is parallel to the viewing direction", "choose an `up` that is not along look_at − position, e.g. [0, 1, 0] or [0, 0, -1]")
            };
            self.err(&f.span, format!("{message} in {}", f.what), Some(help.into()));
        }
        camera
    }

    fn materials(&mut self, node: &Node, base: &Path, textures: &mut Vec<Texture>) -> Vec<Material> {
        let Value::Table(entries) = &node.value else {
            self.err(&node.span, format!("`materials` must be a table of named materials, found {}", node.value.type_name()), Some("write each as [materials.NAME]".into()));
            return Vec::new();
        };
        let mut out = Vec::new();
        for e in entries {
            let what = format!("[materials.{}]", e.key);
            let Some(f) = self.table(&e.node, &what, MATERIAL_KEYS, &[]) else { continue };
            let d = Material::default();
            let model = self.choice(&f, "specular_model", &["phong", "blinn-phong"]).map(|s| {
                if s == "phong" { SpecularModel::Phong } else { SpecularModel::BlinnPhong }
            });
            out.push(Material {
                name: e.key.clone(),
                ambient: self.color(&f, "ambient").unwrap_or(d.ambient),
                diffuse: self.color(&f, "diffuse").unwrap_or(d.diffuse),
                specular: self.color(&f, "specular").unwrap_or(d.specular),
                shininess: self.number_where(&f, "shininess", |s| s >= 0.0, "≥ 0").unwrap_or(d.shininess),
                specular_model: model.unwrap_or(d.specular_model),
                two_sided: self.boolean(&f, "two_sided").unwrap_or(d.two_sided),
                emission: self.color(&f, "emission").unwrap_or(d.emission),
                reflectivity: self.color(&f, "reflectivity").unwrap_or(d.reflectivity),
                transmission: self.color(&f, "transmission").unwrap_or(d.transmission),
                ior: self.number_where(&f, "ior", |n| n > 0.0, "> 0 (1 = no bending, glass ≈ 1.5, water ≈ 1.33)").unwrap_or(d.ior),
                fresnel: self.boolean(&f, "fresnel").unwrap_or(d.fresnel),
                absorption: self.color(&f, "absorption").unwrap_or(d.absorption),
                two_sided_emission: self.boolean(&f, "two_sided_emission").unwrap_or(d.two_sided_emission),
                model: self.model(&f),
                ambient_texture: self.texture(&f, "ambient_texture", base, textures),
                diffuse_texture: self.texture(&f, "diffuse_texture", base, textures),
                specular_texture: self.texture(&f, "specular_texture", base, textures),
            });
        }
        out
    }

    /// The `model` key with its `roughness` and `metallic`.
    fn model(&mut self, f: &Fields<'_>) -> Model {
        let unit = "in [0, 1]";
        let roughness = self.number_where(f, "roughness", |r| (0.0..=1.0).contains(&r), unit).unwrap_or(0.5);
        let metallic = self.number_where(f, "metallic", |m| (0.0..=1.0).contains(&m), unit).unwrap_or(0.0);
        match self.choice(f, "model", &["classic", "ggx", "gltf"]) {
            Some("ggx") => Model::Ggx { roughness },
            Some("gltf") => Model::Gltf { metallic, roughness },
            _ => Model::Classic,
        }
    }

    /// A texture key: a file name, `{ file, wrap, srgb }` or
    /// `{ checker = [c1, c2], scale, space }`; its index in `textures`.
    fn texture(&mut self, f: &Fields<'_>, key: &str, base: &Path, textures: &mut Vec<Texture>) -> Option<u32> {
        let node = f.get(key)?;
        let what = format!("`{key}` of {}", f.what);
        let tex = match &node.value {
            Value::Str(file) => self.image_texture(node, &what, &base.join(file), true, Wrap::Repeat)?,
            Value::Table(entries) => {
                if entries.iter().any(|e| e.key == "checker") {
                    let t = self.table(node, &what, &["checker", "scale", "space"], &[])?;
                    let colors = match t.get("checker").map(|n| &n.value) {
                        Some(Value::Array(items)) if items.len() == 2 => {
                            let mut cs = [Color::ZERO; 2];
                            for (k, item) in items.iter().enumerate() {
                                let one = [Entry { key: "checker".into(), key_span: item.span.clone(), node: item.clone() }];
                                let fields = Fields { entries: &one, span: item.span.clone(), what: what.clone() };
                                cs[k] = self.color(&fields, "checker")?;
                            }
                            cs
                        }
                        _ => {
                            self.err(&node.span, format!("{what}: `checker` must be two colours"), Some("for example checker = [\"#ffffff\", \"#202020\"]".into()));
                            return None;
                        }
                    };
                    let scale = self.number_where(&t, "scale", |s| s > 0.0, "> 0 (squares per unit)").unwrap_or(1.0);
                    let space = match self.choice(&t, "space", &["uv", "world"]) {
                        Some("world") => CheckerSpace::World,
                        _ => CheckerSpace::Uv,
                    };
                    Texture::Checker(Checker { colors, scale, space })
                } else {
                    let t = self.table(node, &what, &["file", "wrap", "srgb"], &[])?;
                    let Some(file) = self.string(&t, "file") else {
                        self.missing(&t, "file", "\"wood.png\"");
                        return None;
                    };
                    let wrap = if self.choice(&t, "wrap", &["repeat", "clamp"]) == Some("clamp") { Wrap::Clamp } else { Wrap::Repeat };
                    let srgb = self.boolean(&t, "srgb").unwrap_or(true);
                    self.image_texture(node, &what, &base.join(file), srgb, wrap)?
                }
            }
            other => {
                self.err(&node.span, format!("{what} must be an image file name or a table, found {}", other.type_name()), Some(format!("for example `{key} = \"wood.png\"`")));
                return None;
            }
        };
        textures.push(tex);
        Some(textures.len() as u32 - 1)
    }

    fn image_texture(&mut self, node: &Node, what: &str, path: &Path, srgb: bool, wrap: Wrap) -> Option<Texture> {
        match ImageTexture::load(path, srgb, wrap) {
            Ok(t) => Some(Texture::Image(t)),
            Err(e) => {
                self.err(&node.span, format!("{what}: {}: {e}", path.display()), Some("image files are found relative to the scene file; PNG, JPEG and EXR are read".into()));
                None
            }
        }
    }

    /// The `type` of an `[[objects]]` or `[[lights]]` entry.
    fn kind<'n>(&mut self, node: &'n Node, what: &str, kinds: &[&str]) -> Option<&'n str> {
        let Value::Table(entries) = &node.value else {
            self.err(&node.span, format!("{what} must be a table, found {}", node.value.type_name()), None);
            return None;
        };
        if !entries.iter().any(|e| e.key == "type") {
            let list = kinds.iter().map(|k| format!("\"{k}\"")).collect::<Vec<_>>().join(", ");
            self.err(&node.span, format!("{what} needs a `type`"), Some(format!("add `type = ` one of {list}")));
            return None;
        }
        let f = Fields { entries, span: node.span.clone(), what: what.to_string() };
        self.choice(&f, "type", kinds)
    }

    fn object(&mut self, node: &Node, index: usize, base: &Path, out: &mut Built) -> Option<()> {
        let kind = self.kind(node, &format!("objects[{index}]"), SHAPE_TYPES)?;
        let mut allowed = OBJECT_KEYS.to_vec();
        allowed.extend_from_slice(shape_keys(kind));
        let elsewhere: Vec<(&str, &str)> = SHAPE_TYPES
            .iter()
            .filter(|k| **k != kind)
            .flat_map(|k| shape_keys(k).iter().map(move |key| (*key, *k)))
            .filter(|(key, _)| !allowed.contains(key))
            .map(|(key, k)| (key, match k { "sphere" => "spheres", "plane" => "planes", "quad" => "quads", "triangle" => "triangles", "mesh" => "meshes", _ => "boxes" }))
            .collect();
        let what = format!("objects[{index}] ({kind})");
        let f = self.table(node, &what, &allowed, &elsewhere)?;
        let transform = match f.get("transform") {
            Some(n) => self.transform(n, &what).map(Some),
            None => Some(None),
        };
        let name = self.string(&f, "name").map_or_else(|| format!("{kind} #{index}"), str::to_string);
        if kind == "mesh" {
            return self.mesh_object(&f, name, transform?, base, out);
        }
        let shape = self.shape(&f, kind);
        let material = self.material_ref(&f, &mut out.materials);
        out.objects.push(Object { name, shape: shape?, material: material?, transform: transform? });
        Some(())
    }

    /// A `type = "mesh"` entry: one object per part of the model file.
    fn mesh_object(&mut self, f: &Fields<'_>, name: String, transform: Option<Transform>, base: &Path, out: &mut Built) -> Option<()> {
        let Some(file_node) = f.get("file") else {
            self.missing(f, "file", "\"models/bunny.ply\"");
            return None;
        };
        let file = self.string(f, "file")?;
        let path = base.join(file);
        let override_material = if f.get("material").is_some() { Some(self.material_ref(f, &mut out.materials)?) } else { None };
        let model = match super::import::load(&path) {
            Ok(m) => m,
            Err(e) => {
                let at = e.position.map_or(String::new(), |(l, c)| format!(":{l}:{c}"));
                self.err(&file_node.span, format!("cannot load the mesh file {}{at}: {}", e.file, e.message), (!path.exists()).then(|| "mesh files are found relative to the scene file".to_string()));
                return None;
            }
        };
        out.warnings.extend(model.warnings.iter().cloned());
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let first_material = out.materials.len();
        let tex_base = out.textures.len() as u32;
        out.textures.extend(model.textures.iter().cloned());
        let shift = |t: Option<u32>| t.map(|i| i + tex_base);
        for m in &model.materials {
            out.materials.push(Material {
                name: format!("{stem}/{}", m.name),
                ambient_texture: shift(m.ambient_texture),
                diffuse_texture: shift(m.diffuse_texture),
                specular_texture: shift(m.specular_texture),
                ..m.clone()
            });
        }
        let default = self.default_material(&mut out.materials);
        for part in model.parts {
            let material = override_material.unwrap_or_else(|| part.material.map_or(default, |i| first_material + i));
            let mesh = match &transform {
                Some(t) => part.mesh.transformed(t),
                None => part.mesh,
            };
            let object = out.objects.len() as u32;
            let range = match out.meshes.add(&mesh, object) {
                Ok(r) => r,
                Err(m) => {
                    self.err(&file_node.span, m, None);
                    return None;
                }
            };
            out.objects.push(Object { name: format!("{name}: {}", mesh.name), shape: Shape::Mesh(range), material, transform: None });
        }
        for mut light in model.lights {
            if let Some(t) = &transform {
                light = light.transformed(t);
            }
            out.lights.push(light);
        }
        Some(())
    }

    fn default_material(&mut self, materials: &mut Vec<Material>) -> usize {
        if let Some(i) = materials.iter().position(|m| m.name == "default") {
            return i;
        }
        materials.push(Material::default());
        materials.len() - 1
    }

    fn shape(&mut self, f: &Fields<'_>, kind: &str) -> Option<Shape> {
        let span = f.span.clone();
        match kind {
            "sphere" => {
                let center = self.vec3(f, "center").unwrap_or(Vec3::ZERO);
                let radius = self.number_where(f, "radius", |r| r > 0.0, "> 0 (metres)")?;
                Some(Shape::Sphere(Sphere { center, radius }))
            }
            "plane" => {
                let point = self.vec3(f, "point").unwrap_or(Vec3::ZERO);
                let normal = if f.get("normal").is_some() { self.direction(f, "normal")? } else { Vec3::Y };
                Some(Shape::Plane(Plane { point, normal }))
            }
            "quad" => {
                let origin = self.required_vec3(f, "origin");
                let edge_u = self.required_vec3(f, "edge_u");
                let edge_v = self.required_vec3(f, "edge_v");
                let (origin, edge_u, edge_v) = (origin?, edge_u?, edge_v?);
                if edge_u.cross(edge_v).length_squared() == 0.0 {
                    self.err(&span, format!("{}: `edge_u` and `edge_v` are parallel (or zero), so the quad has no area", f.what), Some("give two edges that span a parallelogram".into()));
                    return None;
                }
                Some(Shape::Quad(Quad::new(origin, edge_u, edge_v)))
            }
            "triangle" => {
                let a = self.required_vec3(f, "a");
                let b = self.required_vec3(f, "b");
                let c = self.required_vec3(f, "c");
                let (a, b, c) = (a?, b?, c?);
                if (b - a).cross(c - a).length_squared() == 0.0 {
                    self.err(&span, format!("{}: the corners are collinear, so the triangle has no area", f.what), None);
                    return None;
                }
                Some(Shape::Triangle(Triangle { a, b, c }))
            }
            _ => {
                let min = self.required_vec3(f, "min");
                let max = self.required_vec3(f, "max");
                let (min, max) = (min?, max?);
                if !min.cmplt(max).all() {
                    let at = f.get("max").map_or(span, |n| n.span.clone());
                    self.err(&at, format!("{}: every component of `max` must exceed `min`'s, got min {min} and max {max}", f.what), None);
                    return None;
                }
                Some(Shape::Cuboid(Cuboid { min, max }))
            }
        }
    }

    /// The material an object names, by index; objects without one get
    /// the default material (added once).
    fn material_ref(&mut self, f: &Fields<'_>, materials: &mut Vec<Material>) -> Option<usize> {
        let Some(node) = f.get("material") else {
            return Some(self.default_material(materials));
        };
        let name = self.string(f, "material")?;
        if let Some(i) = materials.iter().position(|m| m.name == name) {
            return Some(i);
        }
        let names: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
        let help = match closest(name, &names) {
            Some(s) => format!("did you mean \"{s}\"?"),
            None if names.is_empty() => format!("no materials are defined; add a [materials.{name}] table"),
            None => format!("the materials defined are: {}", names.join(", ")),
        };
        self.err(&node.span, format!("unknown material \"{name}\" in {}", f.what), Some(help));
        None
    }

    fn transform(&mut self, node: &Node, owner: &str) -> Option<Transform> {
        let f = self.table(node, &format!("the transform of {owner}"), TRANSFORM_KEYS, &[])?;
        if let Some(m) = f.get("matrix") {
            if let Some(other) = ["translate", "rotate", "scale"].iter().find(|k| f.get(k).is_some()) {
                self.err(&m.span, format!("{}: `matrix` cannot be combined with `{other}`", f.what), Some("give either a 4×4 matrix or translate/rotate/scale".into()));
                return None;
            }
            let rows = self.matrix_rows(m, &f, "matrix")?;
            let mat = Mat4::from_cols_array_2d(&rows).transpose();
            if mat.row(3) != crate::math::Vec4::new(0.0, 0.0, 0.0, 1.0) {
                self.err(&m.span, format!("{}: the last row of `matrix` must be [0, 0, 0, 1] (an affine transform)", f.what), None);
                return None;
            }
            let t = Transform::from_matrix(mat);
            if t.is_none() {
                self.err(&m.span, format!("{}: `matrix` is singular (not invertible)", f.what), None);
            }
            return t;
        }
        let scale = match f.get("scale").map(|n| &n.value) {
            Some(Value::Int(_) | Value::Float(_)) => self.number(&f, "scale").map(Vec3::splat),
            Some(_) => self.vec3(&f, "scale"),
            None => Some(Vec3::ONE),
        };
        let rotate = self.vec3(&f, "rotate").unwrap_or(Vec3::ZERO);
        let translate = self.vec3(&f, "translate").unwrap_or(Vec3::ZERO);
        let scale = scale?;
        let t = Transform::from_srt(scale, rotate, translate);
        if t.is_none() {
            let span = f.get("scale").map_or(f.span.clone(), |n| n.span.clone());
            self.err(&span, format!("{}: a zero scale flattens the object", f.what), Some("every scale component must be non-zero".into()));
        }
        t
    }

    fn matrix_rows(&mut self, m: &Node, f: &Fields<'_>, key: &str) -> Option<[[f64; 4]; 4]> {
        let want = "4 rows of 4 numbers";
        let Value::Array(rows) = &m.value else {
            self.type_error(m, key, f, want, "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]");
            return None;
        };
        if rows.len() != 4 {
            self.err(&m.span, format!("`{key}` of {} must have 4 rows, found {}", f.what, rows.len()), None);
            return None;
        }
        let mut out = [[0.0; 4]; 4];
        for (i, row) in rows.iter().enumerate() {
            let v = self.numbers(row, key, f, 4, "a row of 4 numbers", "[1, 0, 0, 0]")?;
            out[i].copy_from_slice(&v);
        }
        Some(out)
    }

    fn light(&mut self, node: &Node, index: usize, base: &Path) -> Option<Light> {
        let kind = self.kind(node, &format!("lights[{index}]"), LIGHT_TYPES)?;
        let mut allowed = LIGHT_KEYS.to_vec();
        allowed.extend_from_slice(light_keys(kind));
        let elsewhere: Vec<(&str, &str)> = SPOT_KEYS
            .iter()
            .chain(["direction"].iter())
            .filter(|k| !allowed.contains(k))
            .map(|k| (*k, if POINT_KEYS.contains(k) { "point and spot lights" } else if *k == "direction" { "directional and spot lights" } else { "spot lights" }))
            .collect();
        let what = format!("lights[{index}] ({kind})");
        let f = self.table(node, &what, &allowed, &elsewhere)?;
        let color = self.color(&f, "color").unwrap_or(Color::ONE);
        let intensity = self.number_where(&f, "intensity", |i| i >= 0.0, "≥ 0").unwrap_or(1.0);
        let shadows = self.boolean(&f, "shadows").unwrap_or(true);
        let name = self.string(&f, "name").map_or_else(|| format!("{kind} #{index}"), str::to_string);
        let light_kind = match kind {
            "ambient" => Some(LightKind::Ambient(AmbientLight)),
            "directional" => {
                let direction = if f.get("direction").is_some() { self.direction(&f, "direction") } else { Some(Vec3::NEG_Y) };
                direction.map(|direction| LightKind::Directional(DirectionalLight { direction }))
            }
            "point" => {
                let position = self.vec3(&f, "position").unwrap_or(Vec3::ZERO);
                self.falloff(&f).map(|falloff| LightKind::Point(PointLight { position, falloff }))
            }
            "environment" => {
                let rotate = self.number(&f, "rotate").unwrap_or(0.0);
                match (f.get("file"), self.string(&f, "file")) {
                    (Some(node), Some(file)) => {
                        let path = base.join(file);
                        match crate::textures::ImageTexture::load(&path, false, crate::textures::Wrap::Repeat) {
                            Ok(img) => Some(LightKind::Environment(Box::new(crate::lights::EnvironmentMap::new(img, rotate)))),
                            Err(e) => {
                                self.err(&node.span, format!("{}: {}: {e}", f.what, path.display()), Some("an environment map is an equirectangular EXR or Radiance .hdr image, relative to the scene file".into()));
                                None
                            }
                        }
                    }
                    (None, _) => {
                        self.missing(&f, "file", "\"sky.exr\"");
                        None
                    }
                    _ => None,
                }
            }
            _ => self.spot(&f),
        };
        Some(Light { name, color, intensity, shadows, kind: light_kind? })
    }

    fn falloff(&mut self, f: &Fields<'_>) -> Option<DistanceFalloff> {
        let range = match f.get("range") {
            Some(_) => Some(self.number_where(f, "range", |r| r > 0.0, "> 0 (metres)")?),
            None => None,
        };
        let curve = match f.get("falloff") {
            None => FalloffCurve::InverseSquare,
            Some(node) if matches!(node.value, Value::Array(_)) => {
                let want = "[constant, linear, quadratic]";
                let v = self.numbers(node, "falloff", f, 3, want, "[1, 0.09, 0.032]")?;
                if v.iter().any(|&c| c < 0.0) || v.iter().all(|&c| c == 0.0) {
                    self.err(&node.span, format!("`falloff` of {} must have coefficients ≥ 0, not all zero", f.what), Some("OpenGL's default is [1, 0, 0]".into()));
                    return None;
                }
                FalloffCurve::Polynomial { constant: v[0], linear: v[1], quadratic: v[2] }
            }
            Some(_) => match self.choice(f, "falloff", &["inverse-square", "none"])? {
                "none" => FalloffCurve::None,
                _ => FalloffCurve::InverseSquare,
            },
        };
        Some(DistanceFalloff { curve, range })
    }

    fn spot(&mut self, f: &Fields<'_>) -> Option<LightKind> {
        let position = self.vec3(f, "position").unwrap_or(Vec3::ZERO);
        let direction = if f.get("direction").is_some() { self.direction(f, "direction") } else { Some(Vec3::NEG_Y) };
        let falloff = self.falloff(f);
        let cone = match f.get("cone") {
            None => Some(ConeCurve::Gltf),
            Some(node) if matches!(node.value, Value::Table(_)) => {
                let c = self.table(node, &format!("the cone of {}", f.what), &["exponent"], &[])?;
                if c.get("exponent").is_none() {
                    self.missing(&c, "exponent", "10");
                    return None;
                }
                self.number_where(&c, "exponent", |e| e >= 0.0, "≥ 0").map(ConeCurve::Exponent)
            }
            Some(_) => self.choice(f, "cone", &["gltf", "smoothstep"]).map(|s| if s == "gltf" { ConeCurve::Gltf } else { ConeCurve::Smoothstep }),
        };
        let outer = self.number_where(f, "outer_angle", |a| a > 0.0 && a <= 90.0, "in (0, 90] degrees (a half-angle)");
        let inner = self.number_where(f, "inner_angle", |a| a >= 0.0, "≥ 0 degrees");
        if f.get("outer_angle").is_some() && outer.is_none() || f.get("inner_angle").is_some() && inner.is_none() {
            return None;
        }
        let (outer, inner) = (outer.unwrap_or(45.0), inner.unwrap_or(0.0));
        if let (Some(ConeCurve::Exponent(_)), Some(node)) = (cone, f.get("inner_angle")) {
            self.err(&node.span, format!("`inner_angle` of {} has no effect with an exponent cone", f.what), Some("remove it (OpenGL's spot has only a cutoff, `outer_angle`), or use cone = \"gltf\" or \"smoothstep\"".into()));
            return None;
        }
        if !matches!(cone, Some(ConeCurve::Exponent(_))) && outer <= inner {
            let at = f.get("outer_angle").or(f.get("inner_angle")).map_or(f.span.clone(), |n| n.span.clone());
            self.err(&at, format!("`outer_angle` ({outer}°) of {} must be greater than `inner_angle` ({inner}°)", f.what), Some("the light fades from the inner to the outer half-angle".into()));
            return None;
        }
        Some(LightKind::Spot(SpotLight::new(position, direction?, inner.to_radians(), outer.to_radians(), cone?, falloff?)))
    }
}

/// The candidate closest to `word` by edit distance, if it is close enough
/// to be a likely typo.
fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).clamp(1, 3);
    candidates
        .iter()
        .map(|c| (edit_distance(&word.to_lowercase(), &c.to_lowercase()), *c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Edit distance counting an insertion, deletion, substitution or swap of
/// two neighbours as one edit (optimal string alignment).
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(closest("shinyness", MATERIAL_KEYS), Some("shininess"));
        assert_eq!(closest("difuse", MATERIAL_KEYS), Some("diffuse"));
        assert_eq!(closest("zzz", MATERIAL_KEYS), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("tael", "teal"), 1);
        assert_eq!(closest("tael", &["teal", "grey"]), Some("teal"));
    }

    #[test]
    fn image_size_limits() {
        assert!(check_image_size(1, 1).is_ok());
        assert!(check_image_size(0, 10).is_err());
        assert!(check_image_size(65_536, 1).is_err());
        assert!(check_image_size(65_535, 65_535).is_err());
        assert!(check_image_size(16_384, 16_384).is_ok());
    }
}
