//! The scene file reader: a [`Node`] tree to a validated [`Scene`].
//!
//! Every problem is collected (not only the first), each pointing at its
//! line and column, saying what is wrong and what would be right.
//! docs/scene-format.md is the user's reference for every key read here.

mod getters;
mod keyframes;
mod lights;
mod materials;
mod objects;
mod render_camera;
mod spectra;

use super::diagnostic::{Diagnostic, SceneError};
use super::json::parse_json;
use super::value::{parse_toml, Entry, Node, Value};
use super::{IntegratorKind, RenderSettings, Scene};
use crate::camera::{Camera, Projection};
use crate::color::{parse_hex, Color};
use crate::film::{PixelFilter, Tonemap};
use crate::geometry::{Cuboid, Meshes, Motion, Object, Plane, Quad, Shape, Sphere, Transform, Triangle};
use crate::lights::{
    AmbientLight, ConeCurve, DirectionalLight, DistanceFalloff, FalloffCurve, Light, LightKind, PointLight, SpotLight,
};
use crate::materials::{Material, Model, SpecularModel};
use crate::textures::{Checker, CheckerSpace, ImageTexture, Texture, Wrap};
use crate::math::{Mat4, Vec3};
use super::files::{Disk, FileSource};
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
    load_with(path, &Disk)
}

/// [`load`] with the scene file and every file it names read from `files`.
///
/// # Errors
/// [`SceneError`] with every problem found, or the I/O error.
pub fn load_with(path: &Path, files: &dyn FileSource) -> Result<Scene, SceneError> {
    if super::import::is_model_file(path) {
        return super::scene_for_model_with(path, files);
    }
    parse_with(&read_source(path, files)?, &path.display().to_string(), format_of(path), files)
}

/// Reads and validates scene text; `file` names it in messages.
///
/// # Errors
/// [`SceneError`] with every problem found.
pub fn parse(src: &str, file: &str, format: SourceFormat) -> Result<Scene, SceneError> {
    parse_with(src, file, format, &Disk)
}

/// [`parse`] with the files the scene names (relative to `file`'s folder)
/// read from `files`.
///
/// # Errors
/// [`SceneError`] with every problem found.
pub fn parse_with(src: &str, file: &str, format: SourceFormat, files: &dyn FileSource) -> Result<Scene, SceneError> {
    read_tree(src, file, &parse_tree(src, file, format)?, files)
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
pub(crate) fn read_tree(src: &str, file: &str, root: &Node, files: &dyn FileSource) -> Result<Scene, SceneError> {
    let mut r = Reader { src, files, diags: Vec::new() };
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
pub(crate) fn read_source(path: &Path, files: &dyn FileSource) -> Result<String, SceneError> {
    let file = path.display().to_string();
    let fail = |message: String, help: Option<String>| SceneError {
        file: file.clone(),
        diagnostics: vec![Diagnostic::general(message, help)],
    };
    let bytes = files.read(path).map_err(|e| {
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
    "rr_depth", "sampler", "light_sampler", "spectral", "shading", "shadow_maps", "shadow_map_size", "msaa", "glsl_exact", "sphere_stacks",
];
const PERSPECTIVE_KEYS: &[&str] = &["type", "position", "look_at", "up", "fov", "near", "far", "shutter"];
const ORTHOGRAPHIC_KEYS: &[&str] = &["type", "position", "look_at", "up", "height", "near", "far", "shutter"];
const MATRIX_CAMERA_KEYS: &[&str] = &["type", "view", "projection", "shutter"];
const MATERIAL_KEYS: &[&str] = &[
    "ambient", "diffuse", "specular", "shininess", "specular_model", "two_sided", "emission", "reflectivity", "transmission", "ior",
    "fresnel", "absorption", "ambient_texture", "diffuse_texture", "specular_texture", "two_sided_emission", "model",
    "roughness", "metallic",
];
const OBJECT_KEYS: &[&str] = &["type", "name", "material", "transform"];
const MESH_KEYS: &[&str] = &["file"];
const TRANSFORM_KEYS: &[&str] = &["translate", "rotate", "scale", "matrix"];
const LIGHT_KEYS: &[&str] = &["type", "name", "color", "intensity", "shadows", "temperature", "spectrum"];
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
    instances: Vec<crate::scene::instance::Instance>,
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
    /// Where the files the scene names are read.
    files: &'s dyn FileSource,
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
        let mut out = Built { materials, objects: Vec::new(), meshes: Meshes::default(), instances: Vec::new(), lights: Vec::new(), warnings: Vec::new(), textures };
        if let Some(n) = top.get("objects") {
            // One entry may add several objects (a mesh file's parts) to `out`.
            self.list(n, "objects", |r, item, i| r.object(item, i, base, &mut out));
        }
        lights.append(&mut out.lights);
        let mut scene = Scene::new(file.to_string(), render?, camera?, out.materials, out.objects, lights, out.meshes);
        scene.warnings = out.warnings;
        scene.textures = out.textures;
        scene.instances = out.instances;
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
