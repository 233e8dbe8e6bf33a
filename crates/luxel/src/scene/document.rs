//! A scene file held as its value tree, so that values can be changed by
//! key path (`materials.teal.shininess`, `lights.1.outer_angle`) before the
//! scene is built — what `luxel sweep` does.

use super::diagnostic::SceneError;
use super::reader::{format_of, parse_tree, read_source, read_tree, SourceFormat};
use super::value::{parse_toml, Entry, Node, Value};
use super::Scene;
use super::files::{Disk, FileSource};
use std::path::Path;

/// A parsed, not yet validated, scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    src: String,
    file: String,
    root: Node,
}

impl Document {
    /// Reads a scene file (`.json` as JSON, else TOML).
    ///
    /// # Errors
    /// [`SceneError`] for a missing file or a syntax error.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        Self::load_with(path, &Disk)
    }

    /// [`Document::load`] with the file read from `files`.
    ///
    /// # Errors
    /// [`SceneError`] for a missing file or a syntax error.
    pub fn load_with(path: &Path, files: &dyn FileSource) -> Result<Self, SceneError> {
        let src = read_source(path, files)?;
        let file = path.display().to_string();
        let root = parse_tree(&src, &file, format_of(path))?;
        Ok(Self { src, file, root })
    }

    /// Parses scene text; `file` names it in messages.
    ///
    /// # Errors
    /// [`SceneError`] for a syntax error.
    pub fn parse(src: &str, file: &str, format: SourceFormat) -> Result<Self, SceneError> {
        Ok(Self { src: src.to_string(), file: file.to_string(), root: parse_tree(src, file, format)? })
    }

    /// Validates the (possibly changed) document into a scene.
    ///
    /// # Errors
    /// [`SceneError`] with every problem found.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        self.scene_with(&Disk)
    }

    /// [`Document::scene`] with the files the scene names read from `files`.
    ///
    /// # Errors
    /// [`SceneError`] with every problem found.
    pub fn scene_with(&self, files: &dyn FileSource) -> Result<Scene, SceneError> {
        read_tree(&self.src, &self.file, &self.root, files)
    }

    /// The file name messages give.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The scene text as read (before any [`Document::set`]).
    #[must_use]
    pub fn source(&self) -> &str {
        &self.src
    }

    /// Sets the value at a dot-separated `key` path to `value`, written as
    /// a TOML value (`64`, `[1, 0, 0]`, `"blinn-phong"`); text that is not
    /// a TOML value is taken as a string. Array elements are addressed by
    /// index (`lights.1`); missing table keys are added.
    ///
    /// # Errors
    /// What is wrong with the path, as a sentence.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let new = parse_value(value);
        let segments: Vec<&str> = key.split('.').collect();
        if segments.iter().any(|s| s.is_empty()) {
            return Err(format!("`{key}` is not a key path; write e.g. materials.teal.shininess or lights.1.outer_angle"));
        }
        let mut node = &mut self.root;
        for (depth, seg) in segments.iter().enumerate() {
            let last = depth + 1 == segments.len();
            let here = segments[..depth].join(".");
            let span = node.span.clone();
            node = match &mut node.value {
                Value::Table(entries) => {
                    let pos = match entries.iter().position(|e| e.key == *seg) {
                        Some(p) => p,
                        None => {
                            let fresh = if last { Value::Str(String::new()) } else { Value::Table(Vec::new()) };
                            entries.push(Entry { key: (*seg).to_string(), key_span: span.clone(), node: Node { value: fresh, span: span.clone() } });
                            entries.len() - 1
                        }
                    };
                    &mut entries[pos].node
                }
                Value::Array(items) => {
                    let len = items.len();
                    let i: usize = seg.parse().map_err(|_| format!("`{here}` is an array: address its elements by index, e.g. {here}.0"))?;
                    items.get_mut(i).ok_or_else(|| format!("`{here}` has {len} element(s); index {i} is out of range"))?
                }
                other => return Err(format!("`{here}` is {}, not a table or array, so it has no `{seg}`", other.type_name())),
            };
        }
        node.value = new;
        Ok(())
    }
}

impl Document {
    /// The value at a dot-separated `key` path (as [`Document::set`] takes
    /// it), as JSON.
    ///
    /// # Errors
    /// What is wrong with the path, as a sentence.
    pub fn get(&self, key: &str) -> Result<serde_json::Value, String> {
        let mut node = &self.root;
        for (depth, seg) in key.split('.').enumerate() {
            let here = key.split('.').take(depth).collect::<Vec<_>>().join(".");
            let within = if here.is_empty() { "the scene".to_string() } else { format!("`{here}`") };
            node = match &node.value {
                Value::Table(entries) => &entries.iter().find(|e| e.key == seg).ok_or_else(|| format!("{within} has no key `{seg}`"))?.node,
                Value::Array(items) => {
                    let i: usize = seg.parse().map_err(|_| format!("{within} is an array: address its elements by index, e.g. {here}.0"))?;
                    items.get(i).ok_or_else(|| format!("{within} has {} element(s); index {i} is out of range", items.len()))?
                }
                other => return Err(format!("{within} is {}, not a table or array, so it has no `{seg}`", other.type_name())),
            };
        }
        Ok(to_json(&node.value))
    }

    /// The key path (`materials.teal.shininess`) of the innermost value
    /// written at 1-based `line` and `column` (in characters) of the source,
    /// so an error's place can be named by key.
    #[must_use]
    pub fn key_at(&self, line: usize, column: usize) -> Option<String> {
        let start = self.src.split_inclusive('\n').take(line.checked_sub(1)?).map(str::len).sum::<usize>();
        let rest = self.src.get(start..)?;
        let at = start + rest.char_indices().nth(column.checked_sub(1)?).map_or(rest.len(), |(i, _)| i);
        let mut path = Vec::new();
        innermost(&self.root, at, &mut path).then(|| path.join("."))
    }
}

/// Pushes onto `path` the keys down to the innermost value under `node`
/// whose text (or key) holds byte `at`; whether there is one. (A TOML
/// table's span is its header, not its body, so every child is searched.)
fn innermost(node: &Node, at: usize, path: &mut Vec<String>) -> bool {
    let children: Vec<(String, &Node, bool)> = match &node.value {
        Value::Table(entries) => entries.iter().map(|e| (e.key.clone(), &e.node, e.key_span.contains(&at))).collect(),
        Value::Array(items) => items.iter().enumerate().map(|(i, n)| (i.to_string(), n, false)).collect(),
        _ => return false,
    };
    for (seg, child, on_key) in children {
        path.push(seg);
        if innermost(child, at, path) || on_key || child.span.contains(&at) {
            return true;
        }
        path.pop();
    }
    false
}

/// A tree value as JSON (a date-time, which no key takes, as null).
fn to_json(v: &Value) -> serde_json::Value {
    use serde_json::Value as J;
    match v {
        Value::Bool(b) => J::Bool(*b),
        Value::Int(i) => J::from(*i),
        Value::Float(f) => serde_json::Number::from_f64(*f).map_or(J::Null, J::Number),
        Value::Str(s) => J::String(s.clone()),
        Value::Array(items) => J::Array(items.iter().map(|n| to_json(&n.value)).collect()),
        Value::Table(entries) => J::Object(entries.iter().map(|e| (e.key.clone(), to_json(&e.node.value))).collect()),
        Value::Datetime | Value::Null => J::Null,
    }
}

/// A command-line value as a tree value.
fn parse_value(text: &str) -> Value {
    match parse_toml(&format!("v = {text}")) {
        Ok(Node { value: Value::Table(mut entries), .. }) if entries.len() == 1 => {
            let mut v = entries.remove(0).node.value;
            strip_spans(&mut v);
            v
        }
        _ => Value::Str(text.to_string()),
    }
}

/// Spans of a value parsed from the command line mean nothing in the file.
fn strip_spans(v: &mut Value) {
    match v {
        Value::Array(items) => items.iter_mut().for_each(|n| {
            n.span = 0..0;
            strip_spans(&mut n.value);
        }),
        Value::Table(entries) => entries.iter_mut().for_each(|e| {
            e.key_span = 0..0;
            e.node.span = 0..0;
            strip_spans(&mut e.node.value);
        }),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "[materials.teal]\nshininess = 2\n[[lights]]\ntype = \"ambient\"\n[[lights]]\ntype = \"spot\"\nouter_angle = 30\n";

    #[test]
    fn set_changes_existing_and_adds_missing_values() {
        let mut doc = Document::parse(SRC, "s.toml", SourceFormat::Toml).unwrap();
        doc.set("materials.teal.shininess", "64").unwrap();
        doc.set("materials.teal.specular_model", "blinn-phong").unwrap();
        doc.set("lights.1.outer_angle", "45").unwrap();
        doc.set("render.width", "32").unwrap();
        doc.set("camera.position", "[0, 1, 9]").unwrap();
        let scene = doc.scene().unwrap();
        assert_eq!(scene.materials[0].shininess, 64.0);
        assert_eq!(scene.materials[0].specular_model, crate::materials::SpecularModel::BlinnPhong);
        assert_eq!(scene.render.width, 32);
        assert_eq!(scene.camera.position, crate::math::Vec3::new(0.0, 1.0, 9.0));
        match &scene.lights[1].kind {
            crate::lights::LightKind::Spot(s) => assert!((s.outer_angle.to_degrees() - 45.0).abs() < 1e-12),
            _ => panic!(),
        }
    }

    #[test]
    fn values_are_read_by_key_and_places_named_by_key() {
        let mut doc = Document::parse(SRC, "s.toml", SourceFormat::Toml).unwrap();
        assert_eq!(doc.get("materials.teal.shininess").unwrap(), serde_json::json!(2));
        assert_eq!(doc.get("lights.1").unwrap(), serde_json::json!({"type": "spot", "outer_angle": 30}));
        assert!(doc.get("lights.7").unwrap_err().contains("out of range"));
        assert!(doc.get("materials.wood").unwrap_err().contains("no key `wood`"));
        doc.set("materials.teal.shininess", "16").unwrap();
        assert_eq!(doc.get("materials.teal.shininess").unwrap(), serde_json::json!(16));
        // Line 2 is `shininess = 2`; line 7 `outer_angle = 30`.
        assert_eq!(doc.key_at(2, 13).as_deref(), Some("materials.teal.shininess"));
        assert_eq!(doc.key_at(7, 1).as_deref(), Some("lights.1.outer_angle"));
        assert_eq!(doc.key_at(99, 1), None);
    }

    #[test]
    fn bad_paths_and_values_are_reported() {
        let mut doc = Document::parse(SRC, "s.toml", SourceFormat::Toml).unwrap();
        assert!(doc.set("lights.5.intensity", "1").unwrap_err().contains("out of range"));
        assert!(doc.set("lights.x", "1").unwrap_err().contains("by index"));
        assert!(doc.set("materials.teal.shininess.x", "1").unwrap_err().contains("not a table"));
        assert!(doc.set("a..b", "1").is_err());
        doc.set("materials.teal.shininess", "-3").unwrap();
        assert!(doc.scene().unwrap_err().to_string().contains("`shininess` of [materials.teal] must be ≥ 0"));
    }
}
