//! Wavefront OBJ: positions, normals, texture coordinates, polygons (fan
//! triangulated, so convex polygons are exact), negative (relative)
//! indices, CRLF or LF line ends, UTF-8 or UTF-16 text, line continuation
//! with `\`, `o`/`g` groups, `usemtl` and `mtllib` (see [`super::mtl`]).
//! The model gets one mesh per (group, material) pair. `l`, `p`, `s` and
//! other statements that carry no surface are skipped.

use super::mtl;
use super::{ImportError, Model, ModelPart};
use crate::scene::files::FileSource;
use crate::geometry::TriangleMesh;
use std::collections::HashMap;
use std::path::Path;

/// The file's text: UTF-16 when it starts with a byte-order mark, else
/// UTF-8 (invalid bytes replaced).
pub(super) fn decode(bytes: &[u8]) -> String {
    let utf16 = |be: bool| {
        let units: Vec<u16> = bytes[2..].chunks_exact(2).map(|c| if be { u16::from_be_bytes([c[0], c[1]]) } else { u16::from_le_bytes([c[0], c[1]]) }).collect();
        String::from_utf16_lossy(&units)
    };
    match bytes {
        [0xfe, 0xff, ..] => utf16(true),
        [0xff, 0xfe, ..] => utf16(false),
        [0xef, 0xbb, 0xbf, rest @ ..] => String::from_utf8_lossy(rest).into_owned(),
        _ => String::from_utf8_lossy(bytes).into_owned(),
    }
}

#[derive(Default)]
struct Part {
    name: String,
    material: Option<String>,
    mesh: TriangleMesh,
    /// (position, uv, normal) index triple → vertex of this mesh.
    remap: HashMap<(u32, u32, u32), u32>,
    has_uv: bool,
    has_normal: bool,
    mixed: bool,
}

struct Parser<'a> {
    path: &'a Path,
    /// Where the MTL files and textures are read.
    files: &'a dyn FileSource,
    positions: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    parts: Vec<Part>,
    current: usize,
    group: String,
    material: Option<String>,
    libraries: Vec<(String, usize)>,
    /// The first line whose face refers to normals or UVs when none exist.
    undefined: Option<usize>,
}

/// Parses OBJ text; `path` names the file and locates its MTL files,
/// which are read from `files`.
///
/// # Errors
/// [`ImportError`] at the line and column of the first problem.
pub fn parse(text: &str, path: &Path, files: &dyn FileSource) -> Result<Model, ImportError> {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let mut p = Parser {
        path,
        files,
        positions: Vec::new(),
        uvs: Vec::new(),
        normals: Vec::new(),
        parts: vec![Part { name: stem.clone(), ..Part::default() }],
        current: 0,
        group: stem,
        material: None,
        libraries: Vec::new(),
        undefined: None,
    };
    let mut logical = String::new();
    let mut first_line = 0;
    for (i, raw) in text.split('\n').enumerate() {
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        if logical.is_empty() {
            first_line = i + 1;
        }
        if let Some(head) = line.strip_suffix('\\') {
            logical.push_str(head);
            logical.push(' ');
            continue;
        }
        logical.push_str(line);
        p.statement(&logical, first_line)?;
        logical.clear();
    }
    if !logical.is_empty() {
        p.statement(&logical, first_line)?;
    }
    p.finish()
}

impl Parser<'_> {
    fn err(&self, line: usize, col: usize, msg: impl Into<String>) -> ImportError {
        ImportError::at(self.path, line, col, msg)
    }

    fn statement(&mut self, line: &str, no: usize) -> Result<(), ImportError> {
        let body = line.split('#').next().unwrap_or("");
        let mut words = Words::new(body);
        let Some((keyword, _)) = words.next() else { return Ok(()) };
        match keyword {
            "v" => {
                let v = self.floats(&mut words, no, 3, "v x y z")?;
                self.positions.push([v[0], v[1], v[2]]);
            }
            "vn" => {
                let v = self.floats(&mut words, no, 3, "vn x y z")?;
                self.normals.push([v[0], v[1], v[2]]);
            }
            "vt" => {
                let v = self.floats(&mut words, no, 1, "vt u [v [w]]")?;
                self.uvs.push([v[0], v.get(1).copied().unwrap_or(0.0)]);
            }
            "f" => self.face(&mut words, no)?,
            "o" | "g" => {
                let name = words.rest().trim();
                self.group = if name.is_empty() { "default".into() } else { name.to_string() };
                self.select();
            }
            "usemtl" => {
                let name = words.rest().trim();
                self.material = (!name.is_empty()).then(|| name.to_string());
                self.select();
            }
            "mtllib" => {
                let rest = words.rest().trim().to_string();
                if !rest.is_empty() {
                    self.libraries.push((rest, no));
                }
            }
            _ => {} // l, p, s, cstype, …: no surface
        }
        Ok(())
    }

    /// Makes the part for the current (group, material) current.
    fn select(&mut self) {
        let found = self.parts.iter().position(|p| p.name == self.group && p.material == self.material);
        self.current = found.unwrap_or_else(|| {
            self.parts.push(Part { name: self.group.clone(), material: self.material.clone(), ..Part::default() });
            self.parts.len() - 1
        });
    }

    fn floats(&self, words: &mut Words<'_>, no: usize, min: usize, form: &str) -> Result<Vec<f32>, ImportError> {
        let mut out = Vec::with_capacity(3);
        for (w, col) in words.by_ref().take(3) {
            let v: f32 = w.parse().map_err(|_| self.err(no, col, format!("`{w}` is not a number; expected `{form}`")))?;
            if !v.is_finite() {
                return Err(self.err(no, col, format!("`{w}` is not a finite number")));
            }
            out.push(v);
        }
        if out.len() < min {
            return Err(self.err(no, 1, format!("too few numbers; expected `{form}`")));
        }
        Ok(out)
    }

    fn face(&mut self, words: &mut Words<'_>, no: usize) -> Result<(), ImportError> {
        let mut corners: Vec<u32> = Vec::with_capacity(4);
        for (w, col) in words.by_ref() {
            let mut idx = w.split('/');
            let p = self.index(idx.next().unwrap_or(""), self.positions.len(), no, col, "position")?.ok_or_else(|| self.err(no, col, format!("`{w}` has no position index")))?;
            let (t_text, n_text) = (idx.next().unwrap_or(""), idx.next().unwrap_or(""));
            // Files that reference normals or texture coordinates but define
            // none at all load without them (with a warning); an index past
            // the ones defined is an error.
            let t = if self.uvs.is_empty() && !t_text.is_empty() { self.undefined.get_or_insert(no); None } else { self.index(t_text, self.uvs.len(), no, col, "texture coordinate")? };
            let n = if self.normals.is_empty() && !n_text.is_empty() { self.undefined.get_or_insert(no); None } else { self.index(n_text, self.normals.len(), no, col, "normal")? };
            corners.push(self.vertex(p, t, n));
        }
        if corners.len() < 3 {
            return Err(self.err(no, 1, format!("a face needs at least 3 corners, found {}", corners.len())));
        }
        let part = &mut self.parts[self.current];
        for k in 1..corners.len() - 1 {
            part.mesh.triangles.push([corners[0], corners[k], corners[k + 1]]);
        }
        Ok(())
    }

    /// One index of `p/t/n`: 1-based, or negative counting back from the
    /// last element defined so far. Empty means absent.
    fn index(&self, s: &str, len: usize, no: usize, col: usize, what: &str) -> Result<Option<u32>, ImportError> {
        if s.is_empty() {
            return Ok(None);
        }
        let i: i64 = s.parse().map_err(|_| self.err(no, col, format!("`{s}` is not a {what} index")))?;
        let resolved = if i > 0 { i - 1 } else { len as i64 + i };
        if i == 0 {
            return Err(self.err(no, col, format!("{what} index 0 is invalid: OBJ indices start at 1 (or count back from -1)")));
        }
        if resolved < 0 || resolved >= len as i64 {
            return Err(self.err(no, col, format!("{what} index {i} is out of range: {len} {what}s are defined so far")));
        }
        Ok(Some(resolved as u32))
    }

    fn vertex(&mut self, p: u32, t: Option<u32>, n: Option<u32>) -> u32 {
        let part = &mut self.parts[self.current];
        let key = (p, t.map_or(u32::MAX, |x| x), n.map_or(u32::MAX, |x| x));
        if let Some(&v) = part.remap.get(&key) {
            return v;
        }
        let v = part.mesh.positions.len() as u32;
        part.mesh.positions.push(self.positions[p as usize]);
        let first = v == 0;
        if first {
            part.has_uv = t.is_some();
            part.has_normal = n.is_some();
        } else if part.has_uv != t.is_some() || part.has_normal != n.is_some() {
            part.mixed = true;
        }
        part.mesh.uvs.push(t.map_or([0.0; 2], |i| self.uvs[i as usize]));
        part.mesh.normals.push(n.map_or([0.0; 3], |i| self.normals[i as usize]));
        part.remap.insert(key, v);
        v
    }

    fn finish(self) -> Result<Model, ImportError> {
        let dir = self.path.parent().unwrap_or(Path::new(""));
        let mut model = Model::default();
        if let Some(line) = self.undefined {
            model.warnings.push(format!("{}:{line}: faces refer to normals or texture coordinates, but the file defines none; they are ignored", self.path.display()));
        }
        let mut library = mtl::Library::default();
        for (name, line) in &self.libraries {
            library.load(self.files, dir, name, self.path, *line, &mut model.warnings);
        }
        let mut index_of: HashMap<String, usize> = HashMap::new();
        for part in self.parts {
            if part.mesh.triangles.is_empty() {
                continue;
            }
            let mut mesh = part.mesh;
            mesh.name = match &part.material {
                Some(m) => format!("{}/{m}", part.name),
                None => part.name.clone(),
            };
            if !part.has_normal || part.mixed {
                mesh.normals.clear();
            }
            if !part.has_uv || part.mixed {
                mesh.uvs.clear();
            }
            let material = match &part.material {
                None => None,
                Some(name) => match index_of.get(name) {
                    Some(&i) => Some(i),
                    None => match library.get(name) {
                        Some(m) => {
                            model.warnings.extend(m.1.iter().cloned());
                            model.materials.push(m.0.clone());
                            index_of.insert(name.clone(), model.materials.len() - 1);
                            Some(model.materials.len() - 1)
                        }
                        None => {
                            model.warnings.push(format!("{}: material \"{name}\" is not defined in any MTL file; using the default material", self.path.display()));
                            index_of.insert(name.clone(), usize::MAX);
                            None
                        }
                    },
                },
            };
            model.parts.push(ModelPart { mesh, material: material.filter(|&i| i != usize::MAX) });
        }
        model.textures = library.textures;
        Ok(model)
    }
}

/// Whitespace-separated words with their 1-based columns.
struct Words<'a> {
    text: &'a str,
    pos: usize,
}

impl<'a> Words<'a> {
    fn new(text: &'a str) -> Self {
        Self { text, pos: 0 }
    }

    /// Everything after the current position.
    fn rest(&mut self) -> &'a str {
        let r = &self.text[self.pos..];
        self.pos = self.text.len();
        r
    }
}

impl<'a> Iterator for Words<'a> {
    type Item = (&'a str, usize);

    fn next(&mut self) -> Option<Self::Item> {
        let rest = &self.text[self.pos..];
        let start = rest.find(|c: char| !c.is_whitespace())? + self.pos;
        let end = self.text[start..].find(char::is_whitespace).map_or(self.text.len(), |e| start + e);
        self.pos = end;
        let col = self.text[..start].chars().count() + 1;
        Some((&self.text[start..end], col))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obj(text: &str) -> Result<Model, ImportError> {
        parse(text, Path::new("t.obj"), &crate::scene::files::Disk)
    }

    #[test]
    fn quads_negative_indices_and_groups() {
        let m = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\ng a\nf -4 -3 -2 -1\ng b\nf 1 2 3\n").unwrap();
        assert_eq!(m.parts.len(), 2);
        assert_eq!(m.parts[0].mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.parts[0].mesh.name, "a");
        assert_eq!(m.parts[1].mesh.triangles.len(), 1);
    }

    #[test]
    fn normals_and_uvs_are_unified_per_corner() {
        let m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1\r\n").unwrap();
        let mesh = &m.parts[0].mesh;
        assert_eq!(mesh.positions.len(), 3);
        assert_eq!(mesh.normals, vec![[0.0, 0.0, 1.0]; 3]);
        assert_eq!(mesh.uvs[1], [1.0, 0.0]);
        let m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n").unwrap();
        assert!(m.parts[0].mesh.uvs.is_empty() && m.parts[0].mesh.normals.len() == 3);
    }

    #[test]
    fn errors_point_at_the_place() {
        let e = obj("v 0 0 0\nv 1 0 0\nf 1 2 0\n").unwrap_err();
        assert_eq!(e.position, Some((3, 7)));
        assert!(e.message.contains("index 0 is invalid"), "{e}");
        let e = obj("v 0 0 0\nf 1 2 3\n").unwrap_err();
        assert!(e.message.contains("out of range"), "{e}");
        assert_eq!(e.position, Some((2, 5)));
        let e = obj("v 0 nan 0\n").unwrap_err();
        assert_eq!(e.position, Some((1, 5)));
        let e = obj("v 0 x 0\n").unwrap_err();
        assert!(e.message.contains("not a number"));
        let e = obj("v 0 0 0\nf 1 1\n").unwrap_err();
        assert!(e.message.contains("at least 3"));
        assert!(obj("v 0 0 0\nf -2 1 1\n").is_err());
    }

    #[test]
    fn utf16_and_continuations() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 \\\n 2 3\n";
        let mut bytes = vec![0xfe, 0xff];
        for u in text.encode_utf16() {
            bytes.extend_from_slice(&u.to_be_bytes());
        }
        let m = parse(&decode(&bytes), Path::new("t.obj"), &crate::scene::files::Disk).unwrap();
        assert_eq!(m.parts[0].mesh.triangles.len(), 1);
    }
}
