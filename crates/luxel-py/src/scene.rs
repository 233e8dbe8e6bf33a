//! `luxel.Scene`: a scene read exactly as `luxel render` reads it, its
//! values set by the key paths of `luxel sweep`, rendered, explained and
//! taken apart into components. A scene keeps the files it read (models,
//! textures, environment maps), so a copy of it — pickled to another
//! process or machine — renders the same image without the disk.

use crate::errors::{key_error, scene_error};
use crate::image::{output_for, Image};
use crate::run::cancellable;
use crate::settings::{threads as check_threads, Overrides};
use luxel::inspect::components::render_components;
use luxel::render::{render, render_for, render_rows, time_budget};
use luxel::scene::files::{Disk, FileSource, InMemory, Recording};
use luxel::scene::{format_of, import, load_with, Document, SourceFormat};
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use std::path::{Path, PathBuf};

/// What a scene was read from, so that it can be read again elsewhere.
#[derive(Clone)]
enum Origin {
    /// A scene file or text, as parsed (keys set later are replayed on it).
    Document { doc: Document, format: SourceFormat },
    /// A model file (OBJ, PLY, glTF) on its own.
    Model(PathBuf),
}

/// A scene: camera, materials, objects and lights, with its `[render]`
/// settings.
///
/// `luxel.Scene()` is the built-in scene (three teal spheres); read files
/// with `luxel.load(path)`, text with `luxel.loads(text)`, a dict with
/// `luxel.Scene.from_dict(d)`. `scene["materials.teal.shininess"] = 16`
/// sets a value by its key path, validated as the file is (a
/// `luxel.SceneError` leaves the scene as it was).
#[pyclass(module = "luxel")]
pub struct Scene {
    origin: Origin,
    /// The keys set since reading, in order, as TOML values.
    sets: Vec<(String, String)>,
    /// Every file the scene read, by path.
    files: InMemory,
    scene: luxel::scene::Scene,
}

impl Scene {
    /// The engine's scene.
    pub fn inner(&self) -> &luxel::scene::Scene {
        &self.scene
    }

    /// The scene's document, when it was read from scene text.
    pub fn document(&self) -> Option<&Document> {
        match &self.origin {
            Origin::Document { doc, .. } => Some(doc),
            Origin::Model(_) => None,
        }
    }

    /// The files the scene read.
    pub fn files(&self) -> &InMemory {
        &self.files
    }

    /// Reads a document's scene, keeping the files it names.
    fn from_document(py: Python<'_>, doc: Document, format: SourceFormat, source: &dyn FileSource, mut files: InMemory) -> PyResult<Self> {
        let recording = Recording::new(source);
        let scene = doc.scene_with(&recording).map_err(|e| scene_error(py, &e, Some(&doc), None))?;
        files.extend(recording.into_files());
        Ok(Self { origin: Origin::Document { doc, format }, sets: Vec::new(), files, scene })
    }

    /// Reads a file (scene or model) from `source`.
    fn read(py: Python<'_>, path: &Path, source: &dyn FileSource) -> PyResult<Self> {
        if import::is_model_file(path) {
            let recording = Recording::new(source);
            let scene = load_with(path, &recording).map_err(|e| scene_error(py, &e, None, None))?;
            return Ok(Self { origin: Origin::Model(path.to_path_buf()), sets: Vec::new(), files: recording.into_files(), scene });
        }
        let recording = Recording::new(source);
        let doc = Document::load_with(path, &recording).map_err(|e| scene_error(py, &e, None, None))?;
        let format = format_of(path);
        Self::from_document(py, doc, format, source, recording.into_files())
    }

    /// The file name messages give.
    fn file(&self) -> String {
        match &self.origin {
            Origin::Document { doc, .. } => doc.file().to_string(),
            Origin::Model(p) => p.display().to_string(),
        }
    }

    /// Sets `key` to the TOML value `value` and rebuilds the scene; on any
    /// error the scene is left as it was.
    fn set(&mut self, py: Python<'_>, key: &str, value: &str) -> PyResult<()> {
        let Origin::Document { doc, format } = &self.origin else {
            return Err(key_error(py, &self.file(), key, "a model file on its own has no scene keys; name it in a scene file (type = \"mesh\") to set values"));
        };
        let mut changed = doc.clone();
        changed.set(key, value).map_err(|m| key_error(py, doc.file(), key, &m))?;
        let known = KnownThenDisk(&self.files);
        let recording = Recording::new(&known);
        let scene = changed.scene_with(&recording).map_err(|e| scene_error(py, &e, Some(&changed), Some(key)))?;
        self.files.extend(recording.into_files());
        self.origin = Origin::Document { doc: changed, format: *format };
        self.scene = scene;
        self.sets.push((key.to_string(), value.to_string()));
        Ok(())
    }

    /// Runs `work` on the scene with `overrides` applied to its `[render]`
    /// settings for the call.
    fn with_settings<T>(&mut self, overrides: &Overrides, work: impl FnOnce(&mut Self) -> PyResult<T>) -> PyResult<T> {
        let settings = overrides.applied(&self.scene.render)?;
        let saved = std::mem::replace(&mut self.scene.render, settings);
        let result = work(self);
        self.scene.render = saved;
        result
    }
}

/// The files a scene has read, then the disk (for files a changed value
/// names for the first time).
struct KnownThenDisk<'a>(&'a InMemory);

impl FileSource for KnownThenDisk<'_> {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        if self.0.is_file(path) { self.0.read(path) } else { Disk.read(path) }
    }

    fn is_file(&self, path: &Path) -> bool {
        self.0.is_file(path) || Disk.is_file(path)
    }
}

/// Reads a scene file (TOML, or JSON by its `.json` extension) or a model
/// file (OBJ, PLY, glTF, GLB) exactly as `luxel render` does; the files it
/// names are found relative to it.
///
/// Raises `luxel.SceneError` (with `.file`, `.line`, `.column`, `.key`) for
/// a missing or invalid file.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
    Scene::read(py, &path, &Disk)
}

/// Reads scene text: `format` is "toml" (default) or "json"; `name` is the
/// file name messages give (default "<string>"), and the files the scene
/// names are found relative to its folder (the working directory when it
/// has none).
#[pyfunction]
#[pyo3(signature = (text, format = "toml", name = None))]
pub fn loads(py: Python<'_>, text: &str, format: &str, name: Option<String>) -> PyResult<Scene> {
    let format = match format.to_ascii_lowercase().as_str() {
        "toml" => SourceFormat::Toml,
        "json" => SourceFormat::Json,
        other => return Err(PyValueError::new_err(format!("format must be \"toml\" or \"json\", got {other:?}"))),
    };
    let name = name.unwrap_or_else(|| "<string>".to_string());
    let doc = Document::parse(text, &name, format).map_err(|e| scene_error(py, &e, None, None))?;
    Scene::from_document(py, doc, format, &Disk, InMemory::new())
}

#[pymethods]
impl Scene {
    /// The built-in scene: three teal spheres of shininess 2, 16 and 64
    /// under a key and a fill light.
    #[new]
    fn new(py: Python<'_>) -> PyResult<Self> {
        let doc = Document::parse(luxel::scene::DEFAULT_SCENE_TOML, "<built-in scene>", SourceFormat::Toml).map_err(|e| scene_error(py, &e, None, None))?;
        Self::from_document(py, doc, SourceFormat::Toml, &Disk, InMemory::new())
    }

    /// A scene from a dict with the scene file's keys (`{"render": {...},
    /// "camera": {...}, "materials": {...}, "objects": [...], "lights":
    /// [...]}`), validated as a file is; files it names are found relative
    /// to the working directory.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("indent", 2)?;
        let text: String = py.import("json")?.getattr("dumps")?.call((d,), Some(&kwargs))?.extract()?;
        loads(py, &text, "json", Some("<dict>".to_string()))
    }

    /// The value at a key path (`"materials.teal.shininess"`,
    /// `"lights.1.intensity"`), as the file (with the keys set since) has
    /// it: numbers, strings, lists and dicts.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let Some(doc) = self.document() else {
            return Err(key_error(py, &self.file(), key, "a model file on its own has no scene keys"));
        };
        let value = doc.get(key).map_err(|m| key_error(py, doc.file(), key, &m))?;
        py.import("json")?.getattr("loads")?.call1((value.to_string(),))
    }

    /// Sets the value at a key path, as `luxel sweep --set KEY=VALUE`
    /// does (missing table keys are added); the scene is validated again
    /// and a `luxel.SceneError` leaves it as it was.
    fn __setitem__(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = crate::values::toml_value(value)?;
        self.set(py, key, &text)
    }

    /// Renders the scene and returns the image (linear RGB).
    ///
    /// Every argument overrides the scene's `[render]` table for this call
    /// (`None`, the default, keeps the scene's value):
    /// - `spp`: samples per pixel, 1 to 1048576;
    /// - `integrator`: "phong", "whitted", "path" or "raster";
    /// - `width`, `height`: the image size in pixels;
    /// - `seed`: the seed of every random choice, an integer (the image is
    ///   a function of the scene and the seed, on any number of threads);
    /// - `threads`: worker threads (default: every core); threads are kept
    ///   between calls;
    /// - `time`: seconds to render for, progressively, instead of a fixed
    ///   `spp` (the image's `spp` says how many were reached);
    /// - `progress`: a tqdm bar where tqdm is installed (default), `False`
    ///   for none, or a callable `f(done, total)` that cancels the render
    ///   by returning `False`;
    /// - `rows`: `(first, end)` renders only image rows first..end (a band,
    ///   exactly those rows of the whole image; not with `time` or the
    ///   raster integrator) — how `luxel.distributed` splits a still.
    ///
    /// The GIL is released while the render runs; Ctrl-C (KeyboardInterrupt)
    /// cancels it within a few pixels' time. Raises `luxel.RenderCancelled` when
    /// the progress callable cancels, `ValueError` for a bad argument.
    #[pyo3(signature = (*, spp = None, integrator = None, width = None, height = None, seed = None, threads = None, time = None, progress = None, rows = None))]
    #[allow(clippy::too_many_arguments)]
    fn render(
        &mut self,
        py: Python<'_>,
        spp: Option<u32>,
        integrator: Option<String>,
        width: Option<u32>,
        height: Option<u32>,
        seed: Option<u64>,
        threads: Option<usize>,
        time: Option<f64>,
        progress: Option<Bound<'_, PyAny>>,
        rows: Option<(u32, u32)>,
    ) -> PyResult<Image> {
        if rows.is_some() && time.is_some() {
            return Err(PyValueError::new_err("rows and time cannot be combined: a band of rows takes the scene's spp"));
        }
        let threads = check_threads(threads)?;
        let budget = time.map(|t| time_budget(t).map_err(|m| PyValueError::new_err(format!("time={t} is no time to render for: {m}")))).transpose()?;
        let overrides = Overrides { spp, integrator, width, height, seed };
        self.with_settings(&overrides, |me| {
            let output = output_for(&me.scene);
            let scene = &me.scene;
            let steps = rows.map_or(scene.render.height, |(a, b)| b.saturating_sub(a));
            let (film, reached) = cancellable(py, threads, progress.as_ref(), "rendering", steps, |options| match (budget, rows) {
                (Some(b), _) => render_for(scene, options, b).map(|p| (p.film, p.spp)),
                (None, Some((a, b))) => render_rows(scene, options, a..b).map(|(film, _)| (film, scene.render.spp)),
                (None, None) => render(scene, options).map(|(film, _)| (film, scene.render.spp)),
            })?;
            Ok(Image::new(film, output, reached))
        })
    }

    /// The integrator's parts of the picture, from the same samples, as a
    /// dict of (H, W, 3) `float32` arrays: "picture" and the parts by term
    /// and by source that add up to it (`luxel render --components`: e.g.
    /// "ambient", "diffuse", "specular", "light-1-key"), and "normal",
    /// "depth", "albedo". Takes the arguments of `render` (but `time`).
    #[pyo3(signature = (*, spp = None, integrator = None, width = None, height = None, seed = None, threads = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn components<'py>(
        &mut self,
        py: Python<'py>,
        spp: Option<u32>,
        integrator: Option<String>,
        width: Option<u32>,
        height: Option<u32>,
        seed: Option<u64>,
        threads: Option<usize>,
        progress: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let threads = check_threads(threads)?;
        let overrides = Overrides { spp, integrator, width, height, seed };
        self.with_settings(&overrides, |me| {
            let output = output_for(&me.scene);
            let scene = &me.scene;
            let (parts, _) = cancellable(py, threads, progress.as_ref(), "components", scene.render.height, |options| render_components(scene, options))?;
            let out = PyDict::new(py);
            let asarray = py.import("numpy")?.getattr("asarray")?;
            let spp = scene.render.spp;
            out.set_item("picture", asarray.call1((Image::new(parts.picture, output, spp),))?)?;
            for c in parts.images {
                out.set_item(c.name, asarray.call1((Image::new(c.film, output, spp),))?)?;
            }
            Ok(out)
        })
    }

    /// Every term of the lighting at pixel (x, y), counted from the
    /// top-left corner: the same structure as `luxel explain --json`, as a
    /// dict. `width`, `height`, `spp` and `integrator` override the scene's
    /// for the question (they decide which ray the pixel is, and what the
    /// notes say the render sums).
    #[pyo3(signature = (x, y, *, width = None, height = None, spp = None, integrator = None))]
    #[allow(clippy::too_many_arguments)]
    fn explain<'py>(&mut self, py: Python<'py>, x: u32, y: u32, width: Option<u32>, height: Option<u32>, spp: Option<u32>, integrator: Option<String>) -> PyResult<Bound<'py, PyAny>> {
        let overrides = Overrides { spp, integrator, width, height, seed: None };
        self.with_settings(&overrides, |me| {
            let scene = &me.scene;
            let (w, h) = (scene.render.width, scene.render.height);
            if x >= w || y >= h {
                return Err(PyIndexError::new_err(format!("pixel ({x}, {y}) is outside the {w}×{h} image; x must be < {w} and y < {h}")));
            }
            let json = luxel::inspect::explain::explain(scene, x, y).to_json(scene).to_string();
            py.import("json")?.getattr("loads")?.call1((json,))
        })
    }

    /// Image width in pixels (`render.width`).
    #[getter]
    fn width(&self) -> u32 {
        self.scene.render.width
    }

    /// Image height in pixels (`render.height`).
    #[getter]
    fn height(&self) -> u32 {
        self.scene.render.height
    }

    /// Samples per pixel (`render.spp`).
    #[getter]
    fn spp(&self) -> u32 {
        self.scene.render.spp
    }

    /// The integrator's name (`render.integrator`).
    #[getter]
    fn integrator(&self) -> &'static str {
        self.scene.render.integrator.name()
    }

    /// The file the scene was read from, as messages name it.
    #[getter]
    fn source(&self) -> String {
        self.file()
    }

    /// The materials' names, in file order.
    #[getter]
    fn materials(&self) -> Vec<String> {
        self.scene.materials.iter().map(|m| m.name.clone()).collect()
    }

    /// The lights as (name, kind) pairs, in file order (numbered from 0 as
    /// `lights.N` keys number them).
    #[getter]
    fn lights(&self) -> Vec<(String, &'static str)> {
        self.scene.lights.iter().map(|l| (l.name.clone(), l.kind_name())).collect()
    }

    /// What the load found worth telling that did not stop it.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.scene.warnings.clone()
    }

    /// The paths of the files the scene read (models, textures, …), which
    /// travel with a pickled copy.
    #[getter]
    fn files_read(&self) -> Vec<String> {
        let mut paths: Vec<String> = self.files.files().keys().map(|p| p.display().to_string()).collect();
        paths.sort();
        paths
    }

    /// A copy (the same scene; keys set on it leave this one alone).
    fn copy(&self) -> Self {
        Self { origin: self.origin.clone(), sets: self.sets.clone(), files: self.files.clone(), scene: self.scene.clone() }
    }

    fn __repr__(&self) -> String {
        let s = &self.scene;
        format!(
            "<luxel.Scene {:?}: {}×{}, {} spp, {}, {} object(s), {} light(s)>",
            self.file(),
            s.render.width,
            s.render.height,
            s.render.spp,
            s.render.integrator.name(),
            s.objects.len(),
            s.lights.len()
        )
    }

    /// Pickling: the scene text (or model path), the keys set since, and
    /// the bytes of every file it read.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let py = slf.py();
        let me = slf.borrow();
        let files = PyDict::new(py);
        for (path, bytes) in me.files.files() {
            files.set_item(path.display().to_string(), PyBytes::new(py, bytes))?;
        }
        let (kind, text, file) = match &me.origin {
            Origin::Document { doc, format } => (if *format == SourceFormat::Json { "json" } else { "toml" }, doc.source().to_string(), doc.file().to_string()),
            Origin::Model(p) => ("model", String::new(), p.display().to_string()),
        };
        let args = (kind, text, file, me.sets.clone(), files).into_pyobject(py)?;
        Ok((slf.get_type().getattr("_rebuild")?, args))
    }

    /// A scene from [`Scene::__reduce__`]'s parts, reading only the files given.
    #[staticmethod]
    fn _rebuild(py: Python<'_>, kind: &str, text: &str, file: &str, sets: Vec<(String, String)>, files: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut memory = InMemory::new();
        for (path, bytes) in files.iter() {
            memory.insert(path.extract::<String>()?, bytes.extract::<Vec<u8>>()?);
        }
        let mut scene = match kind {
            "model" => Self::read(py, Path::new(file), &memory)?,
            "toml" | "json" => {
                let format = if kind == "json" { SourceFormat::Json } else { SourceFormat::Toml };
                let doc = Document::parse(text, file, format).map_err(|e| scene_error(py, &e, None, None))?;
                Self::from_document(py, doc, format, &memory.clone(), memory)?
            }
            other => return Err(PyValueError::new_err(format!("unknown scene origin {other:?}"))),
        };
        for (key, value) in &sets {
            scene.set(py, key, value)?;
        }
        Ok(scene)
    }
}
