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
    /// The scene text as written, with the value at `key` (as
    /// [`Document::set`] takes it) changed to `value` (a TOML value) and
    /// nothing else changed — comments, order and layout kept: a written
    /// value's text is replaced; a key not written is added as `key =
    /// value` at the end of its table (inside an inline table's braces).
    /// What a slider does to the scene text in the browser.
    ///
    /// # Errors
    /// What is wrong: a value that is not TOML, a path that does not reach
    /// a written table (the table must be in the file), or a JSON document.
    pub fn edited(&self, key: &str, value: &str) -> Result<String, String> {
        if format_of(Path::new(&self.file)) == SourceFormat::Json {
            return Err(format!("{} is JSON: only TOML scene text is edited in place", self.file));
        }
        let value = value.trim();
        if !matches!(parse_toml(&format!("v = {value}")), Ok(Node { value: Value::Table(e), .. }) if e.len() == 1) {
            return Err(format!("`{value}` is not a TOML value; write e.g. 64, [1, 0, 0] or \"blinn-phong\""));
        }
        let segments: Vec<&str> = key.split('.').collect();
        let mut node = &self.root;
        for (depth, seg) in segments.iter().enumerate() {
            let here = segments[..depth].join(".");
            let within = if here.is_empty() { "the scene".to_string() } else { format!("`{here}`") };
            let last = depth + 1 == segments.len();
            node = match &node.value {
                Value::Table(entries) => match entries.iter().find(|e| e.key == *seg) {
                    Some(e) => &e.node,
                    None if last && depth > 0 => return Ok(self.with_key_added(node, seg, value)),
                    None => return Err(format!("{within} has no `{seg}` in the file: write it there first")),
                },
                Value::Array(items) => {
                    let i: usize = seg.parse().map_err(|_| format!("{within} is an array: address its elements by index, e.g. {here}.0"))?;
                    items.get(i).ok_or_else(|| format!("{within} has {} element(s); index {i} is out of range", items.len()))?
                }
                other => return Err(format!("{within} is {}, not a table or array, so it has no `{seg}`", other.type_name())),
            };
        }
        let span = node.span.clone();
        Ok(format!("{}{value}{}", &self.src[..span.start], &self.src[span.end..]))
    }

    /// The source with `key = value` added at the end of `table`.
    fn with_key_added(&self, table: &Node, key: &str, value: &str) -> String {
        let bare = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        let key = if bare { key.to_string() } else { format!("{key:?}") };
        let Value::Table(entries) = &table.value else { unreachable!("a table") };
        let src = &self.src;
        if src[table.span.clone()].starts_with('{') {
            // An inline table: before its closing brace.
            let close = table.span.end - 1;
            let sep = if entries.is_empty() { "" } else { ", " };
            let body = src[..close].trim_end();
            return format!("{body}{sep}{key} = {value}{}{}", &src[body.len()..close], &src[close..]);
        }
        // A table under a header: after the line of its last value.
        let end = entries.iter().map(|e| e.node.span.end.max(e.key_span.end)).max().unwrap_or(table.span.end);
        let line_end = src[end..].find('\n').map_or(src.len(), |i| end + i);
        format!("{}\n{key} = {value}{}", &src[..line_end], &src[line_end..])
    }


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
    fn edited_changes_only_the_value_and_adds_missing_keys_to_their_table() {
        let src = "# the lecture's teal\n[materials.teal]\nshininess = 2 # soft\n\n[[lights]]\ntype = \"ambient\"\n[[lights]]\ntype = \"spot\"\nposition = { x = 1 }\n";
        let doc = Document::parse(src, "s.toml", SourceFormat::Toml).unwrap();
        assert_eq!(doc.edited("materials.teal.shininess", "64").unwrap(), src.replace("shininess = 2 #", "shininess = 64 #"));
        let added = doc.edited("materials.teal.specular", "[0.5, 0.5, 0.5]").unwrap();
        assert_eq!(added, src.replace("# soft\n", "# soft\nspecular = [0.5, 0.5, 0.5]\n"));
        let spot = doc.edited("lights.1.outer_angle", "30").unwrap();
        assert!(spot.ends_with("position = { x = 1 }\nouter_angle = 30\n"), "{spot}");
        let inline = doc.edited("lights.1.position.y", "2").unwrap();
        assert!(inline.contains("position = { x = 1, y = 2 }"), "{inline}");
        // Each edit reads back as the value it set.
        for (key, value, text) in [("materials.teal.shininess", "64", doc.edited("materials.teal.shininess", "64").unwrap()), ("lights.1.outer_angle", "30", spot)] {
            let back = Document::parse(&text, "s.toml", SourceFormat::Toml).unwrap();
            assert_eq!(back.get(key).unwrap(), serde_json::from_str::<serde_json::Value>(value).unwrap());
        }
        assert!(doc.edited("materials.teal.shininess", "6 4").unwrap_err().contains("not a TOML value"));
        assert!(doc.edited("materials.steel.shininess", "4").unwrap_err().contains("no `steel`"));
        assert!(doc.edited("lights.7.intensity", "4").unwrap_err().contains("out of range"));
        let json = Document::parse("{\"render\": {\"spp\": 1}}", "s.json", SourceFormat::Json).unwrap();
        assert!(json.edited("render.spp", "4").is_err());
    }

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
