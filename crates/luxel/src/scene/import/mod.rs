//! Model files: Wavefront OBJ + MTL, PLY and glTF 2.0, read into triangle
//! meshes with their materials (and, for glTF, lights and cameras).
//!
//! Every importer refuses a broken file with an error that names the file
//! and the problem (with the line and column where the format has lines),
//! never panics, and never allocates more than the file's size justifies.
//! docs/importers.md describes what each reads and how it maps.

pub mod gltf;
pub mod mtl;
pub mod obj;
pub mod ply;

use crate::camera::Camera;
use crate::geometry::TriangleMesh;
use crate::lights::Light;
use crate::materials::Material;
use super::files::{Disk, FileSource};
use std::path::Path;

/// One mesh of a model and the index of its material in [`Model::materials`]
/// (`None`: the default material).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelPart {
    /// The triangles.
    pub mesh: TriangleMesh,
    /// The material.
    pub material: Option<usize>,
}

/// What a model file holds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    /// Meshes, one per material (and group, where the format has groups).
    pub parts: Vec<ModelPart>,
    /// Materials as Luxel materials.
    pub materials: Vec<Material>,
    /// Lights the file defines (glTF KHR_lights_punctual).
    pub lights: Vec<Light>,
    /// The first camera the file defines, if any.
    pub camera: Option<Camera>,
    /// Textures the materials refer to by index.
    pub textures: Vec<crate::textures::Texture>,
    /// Things worth saying that do not stop the import.
    pub warnings: Vec<String>,
}

/// A model file that cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    /// The file.
    pub file: String,
    /// 1-based line and column, where the format has lines.
    pub position: Option<(usize, usize)>,
    /// What is wrong (and what would be right, where it can be said).
    pub message: String,
}

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.position {
            Some((l, c)) => write!(f, "error: {}:{l}:{c}: {}", self.file, self.message),
            None => write!(f, "error: {}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for ImportError {}

impl ImportError {
    /// An error with no position.
    #[must_use]
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        Self { file: file.display().to_string(), position: None, message: message.into() }
    }

    /// An error at a line and column.
    #[must_use]
    pub fn at(file: &Path, line: usize, column: usize, message: impl Into<String>) -> Self {
        Self { file: file.display().to_string(), position: Some((line, column)), message: message.into() }
    }
}

/// The model formats, by extension.
#[must_use]
pub fn is_model_file(path: &Path) -> bool {
    matches!(extension(path).as_str(), "obj" | "ply" | "gltf" | "glb")
}

fn extension(path: &Path) -> String {
    path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase()
}

/// Reads a model file by its extension.
///
/// # Errors
/// [`ImportError`] naming the file and the problem.
pub fn load(path: &Path) -> Result<Model, ImportError> {
    load_with(path, &Disk)
}

/// [`load`] with the model and the files it names (material libraries,
/// textures, buffers) read from `files`.
///
/// # Errors
/// [`ImportError`] naming the file and the problem.
pub fn load_with(path: &Path, files: &dyn FileSource) -> Result<Model, ImportError> {
    let model = match extension(path).as_str() {
        "obj" => obj::parse(&obj::decode(&read(path, files)?), path, files)?,
        "ply" => ply::parse(&read(path, files)?, path)?,
        "gltf" | "glb" => gltf::parse(&read(path, files)?, path, files)?,
        other => return Err(ImportError::new(path, format!("unknown model format `.{other}`; Luxel reads .obj, .ply, .gltf and .glb"))),
    };
    for part in &model.parts {
        part.mesh.validate().map_err(|m| ImportError::new(path, format!("mesh \"{}\": {m}", part.mesh.name)))?;
    }
    Ok(model)
}

/// Reads a whole file, with an error that names it.
fn read(path: &Path, files: &dyn FileSource) -> Result<Vec<u8>, ImportError> {
    files.read(path).map_err(|e| ImportError::new(path, format!("cannot read the file: {e}")))
}
