//! PLY (Stanford polygon files): ASCII, binary little-endian and binary
//! big-endian; vertex positions with optional normals (`nx ny nz`) and
//! texture coordinates (`u v`, `s t`, `texture_u texture_v`,
//! `texture_s texture_t`); faces as a list property `vertex_indices` (or
//! `vertex_index`) of any polygon size, fan-triangulated. Other elements
//! and properties are read past. Every count is checked against the bytes
//! the file has before anything is allocated.

use super::{ImportError, Model, ModelPart};
use crate::geometry::TriangleMesh;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "char" | "int8" => Self::I8,
            "uchar" | "uint8" => Self::U8,
            "short" | "int16" => Self::I16,
            "ushort" | "uint16" => Self::U16,
            "int" | "int32" => Self::I32,
            "uint" | "uint32" => Self::U32,
            "float" | "float32" => Self::F32,
            "double" | "float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar(String, Scalar),
    List(String, Scalar, Scalar),
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// Parses PLY bytes; `path` names the file in messages.
///
/// # Errors
/// [`ImportError`] for the first problem.
pub fn parse(bytes: &[u8], path: &Path) -> Result<Model, ImportError> {
    let (encoding, elements, body_start, header_lines) = header(bytes, path)?;
    let mut source = match encoding {
        Encoding::Ascii => Source::Ascii(AsciiReader::new(&bytes[body_start..], header_lines)),
        e => Source::Binary { bytes, pos: body_start, big: e == Encoding::Big },
    };
    let mut mesh = TriangleMesh { name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(), ..TriangleMesh::default() };
    for el in &elements {
        // Each record takes at least one byte (binary) or one character: a
        // count beyond the remaining input is a lie, refused before allocating.
        let min_record: usize = el.properties.iter().map(|p| match p {
            Property::Scalar(_, s) => s.size(),
            Property::List(_, c, _) => c.size(),
        }).sum::<usize>().max(1);
        let remaining = source.remaining();
        let needed = el.count.checked_mul(if encoding == Encoding::Ascii { 2 * el.properties.len().max(1) } else { min_record });
        if needed.is_none_or(|n| n > remaining) {
            return Err(ImportError::new(path, format!("the header promises {} `{}` records, more than the {remaining} bytes left in the file hold", el.count, el.name)));
        }
        match el.name.as_str() {
            "vertex" => read_vertices(el, &mut source, &mut mesh, path)?,
            "face" => read_faces(el, &mut source, &mut mesh, path)?,
            _ => {
                for _ in 0..el.count {
                    for p in &el.properties {
                        source.skip(p, path)?;
                    }
                }
            }
        }
    }
    let n = mesh.positions.len();
    if let Some((i, t)) = mesh.triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&v| v as usize >= n)) {
        return Err(ImportError::new(path, format!("face {i} uses vertex {} but the file has {n} vertices", t.iter().max().unwrap_or(&0))));
    }
    Ok(Model { parts: vec![ModelPart { mesh, material: None }], ..Model::default() })
}

fn header(bytes: &[u8], path: &Path) -> Result<(Encoding, Vec<Element>, usize, usize), ImportError> {
    let mut pos = 0;
    let mut line_no = 0;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(end) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(ImportError::new(path, "the header has no `end_header` line"));
        };
        let line = String::from_utf8_lossy(&bytes[pos..pos + end]).trim_end_matches('\r').to_string();
        pos += end + 1;
        line_no += 1;
        let err = |col: usize, m: String| ImportError::at(path, line_no, col, m);
        let words: Vec<&str> = line.split_whitespace().collect();
        if line_no == 1 {
            if line.trim() != "ply" {
                return Err(err(1, "not a PLY file: the first line must be `ply`".into()));
            }
            continue;
        }
        match words.first().copied() {
            None | Some("comment" | "obj_info") => {}
            Some("format") => {
                encoding = Some(match words.get(1).copied() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Little,
                    Some("binary_big_endian") => Encoding::Big,
                    other => return Err(err(8, format!("unknown format {other:?}; expected ascii, binary_little_endian or binary_big_endian"))),
                });
            }
            Some("element") => {
                let (Some(name), Some(count)) = (words.get(1), words.get(2).and_then(|c| c.parse::<usize>().ok())) else {
                    return Err(err(1, "expected `element NAME COUNT`".into()));
                };
                elements.push(Element { name: (*name).to_string(), count, properties: Vec::new() });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else { return Err(err(1, "`property` before any `element`".into())) };
                let prop = if words.get(1) == Some(&"list") {
                    match (words.get(2).and_then(|s| Scalar::parse(s)), words.get(3).and_then(|s| Scalar::parse(s)), words.get(4)) {
                        (Some(c), Some(i), Some(name)) if !matches!(c, Scalar::F32 | Scalar::F64) => Property::List((*name).to_string(), c, i),
                        _ => return Err(err(10, "expected `property list COUNT_TYPE ITEM_TYPE NAME` with an integer count type".into())),
                    }
                } else {
                    match (words.get(1).and_then(|s| Scalar::parse(s)), words.get(2)) {
                        (Some(t), Some(name)) => Property::Scalar((*name).to_string(), t),
                        _ => return Err(err(10, format!("expected `property TYPE NAME`; types are char uchar short ushort int uint float double (got {:?})", words.get(1)))),
                    }
                };
                el.properties.push(prop);
            }
            Some("end_header") => break,
            Some(other) => return Err(err(1, format!("unknown header line `{other}`"))),
        }
    }
    let encoding = encoding.ok_or_else(|| ImportError::new(path, "the header has no `format` line"))?;
    Ok((encoding, elements, pos, line_no))
}

enum Source<'a> {
    Ascii(AsciiReader<'a>),
    Binary { bytes: &'a [u8], pos: usize, big: bool },
}

struct AsciiReader<'a> {
    text: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> AsciiReader<'a> {
    fn new(text: &'a [u8], header_lines: usize) -> Self {
        Self { text, pos: 0, line: header_lines + 1 }
    }

    fn word(&mut self, path: &Path) -> Result<&'a str, ImportError> {
        while self.pos < self.text.len() && self.text[self.pos].is_ascii_whitespace() {
            if self.text[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        let start = self.pos;
        while self.pos < self.text.len() && !self.text[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        if start == self.pos {
            return Err(ImportError::new(path, format!("the data ends early at line {}: more values were promised by the header", self.line)));
        }
        std::str::from_utf8(&self.text[start..self.pos]).map_err(|_| ImportError::at(path, self.line, 1, "not ASCII text"))
    }
}

impl Source<'_> {
    fn remaining(&self) -> usize {
        match self {
            Source::Ascii(a) => a.text.len() - a.pos,
            Source::Binary { bytes, pos, .. } => bytes.len() - pos,
        }
    }

    fn value(&mut self, t: Scalar, path: &Path) -> Result<f64, ImportError> {
        match self {
            Source::Ascii(a) => {
                let line = a.line;
                let w = a.word(path)?;
                let v: f64 = w.parse().map_err(|_| ImportError::at(path, line, 1, format!("`{w}` is not a number")))?;
                Ok(v)
            }
            Source::Binary { bytes, pos, big } => {
                let n = t.size();
                let Some(b) = bytes.get(*pos..*pos + n) else {
                    return Err(ImportError::new(path, format!("the file ends at byte {} in the middle of the data the header promises", bytes.len())));
                };
                *pos += n;
                let mut a = [0u8; 8];
                a[..n].copy_from_slice(b);
                if *big {
                    a[..n].reverse();
                }
                Ok(match t {
                    Scalar::I8 => f64::from(a[0] as i8),
                    Scalar::U8 => f64::from(a[0]),
                    Scalar::I16 => f64::from(i16::from_le_bytes([a[0], a[1]])),
                    Scalar::U16 => f64::from(u16::from_le_bytes([a[0], a[1]])),
                    Scalar::I32 => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::U32 => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F32 => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
                    Scalar::F64 => f64::from_le_bytes(a),
                })
            }
        }
    }

    fn where_(&self) -> String {
        match self {
            Source::Ascii(a) => format!("line {}", a.line),
            Source::Binary { pos, .. } => format!("byte {pos}"),
        }
    }

    fn list_len(&mut self, t: Scalar, path: &Path) -> Result<usize, ImportError> {
        let n = self.value(t, path)?;
        // (Whole numbers tested by a round trip through an integer: `fract`
        // is a call of libm's `trunc` on x86-64's baseline.)
        if !(n >= 0.0 && n <= self.remaining() as f64) || (n as u64) as f64 != n {
            return Err(ImportError::new(path, format!("invalid list length {n} at {}", self.where_())));
        }
        Ok(n as usize)
    }

    fn skip(&mut self, p: &Property, path: &Path) -> Result<(), ImportError> {
        match p {
            Property::Scalar(_, t) => {
                self.value(*t, path)?;
            }
            Property::List(_, c, i) => {
                for _ in 0..self.list_len(*c, path)? {
                    self.value(*i, path)?;
                }
            }
        }
        Ok(())
    }
}

/// The most elements reserved up front from a header's count.
const PREALLOCATE: usize = 1 << 20;

fn read_vertices(el: &Element, src: &mut Source<'_>, mesh: &mut TriangleMesh, path: &Path) -> Result<(), ImportError> {
    let index = |names: &[&str]| el.properties.iter().position(|p| matches!(p, Property::Scalar(n, _) if names.contains(&n.as_str())));
    let (Some(x), Some(y), Some(z)) = (index(&["x"]), index(&["y"]), index(&["z"])) else {
        return Err(ImportError::new(path, "the `vertex` element needs x, y and z properties"));
    };
    let normal = (index(&["nx"]), index(&["ny"]), index(&["nz"]));
    let uv = (index(&["u", "s", "texture_u", "texture_s"]), index(&["v", "t", "texture_v", "texture_t"]));
    let mut values = vec![0.0f64; el.properties.len()];
    // The header's count is a claim, not a promise: reserve no more than
    // the file could hold, and grow as the data really comes.
    mesh.positions.reserve(el.count.min(PREALLOCATE));
    for _ in 0..el.count {
        for (k, p) in el.properties.iter().enumerate() {
            match p {
                Property::Scalar(_, t) => values[k] = src.value(*t, path)?,
                Property::List(..) => src.skip(p, path)?,
            }
        }
        let p = [values[x] as f32, values[y] as f32, values[z] as f32];
        if !p.iter().all(|c| c.is_finite()) {
            return Err(ImportError::new(path, format!("vertex {} has a non-finite coordinate {p:?} (at {})", mesh.positions.len(), src.where_())));
        }
        mesh.positions.push(p);
        if let (Some(a), Some(b), Some(c)) = normal {
            mesh.normals.push([values[a] as f32, values[b] as f32, values[c] as f32]);
        }
        if let (Some(u), Some(v)) = uv {
            mesh.uvs.push([values[u] as f32, values[v] as f32]);
        }
    }
    Ok(())
}

fn read_faces(el: &Element, src: &mut Source<'_>, mesh: &mut TriangleMesh, path: &Path) -> Result<(), ImportError> {
    let Some(list) = el.properties.iter().position(|p| matches!(p, Property::List(n, _, _) if n == "vertex_indices" || n == "vertex_index")) else {
        return Err(ImportError::new(path, "the `face` element needs a list property `vertex_indices`"));
    };
    mesh.triangles.reserve(el.count.min(PREALLOCATE));
    let mut corners: Vec<u32> = Vec::new();
    for f in 0..el.count {
        for (k, p) in el.properties.iter().enumerate() {
            if k != list {
                src.skip(p, path)?;
                continue;
            }
            let Property::List(_, c, i) = p else { unreachable!() };
            let n = src.list_len(*c, path)?;
            corners.clear();
            for _ in 0..n {
                let v = src.value(*i, path)?;
                if !(v >= 0.0 && v < f64::from(u32::MAX)) || f64::from(v as u32) != v {
                    return Err(ImportError::new(path, format!("face {f} has an invalid vertex index {v} (at {})", src.where_())));
                }
                corners.push(v as u32);
            }
            if n < 3 {
                return Err(ImportError::new(path, format!("face {f} has {n} corners; a face needs at least 3 (at {})", src.where_())));
            }
            for k in 1..n - 1 {
                mesh.triangles.push([corners[0], corners[k], corners[k + 1]]);
            }
        }
    }
    Ok(())
}

/// Writes a mesh as binary little-endian PLY (positions, and normals where
/// the mesh has them).
#[must_use]
pub fn to_binary(mesh: &TriangleMesh) -> Vec<u8> {
    let normals = mesh.normals.len() == mesh.positions.len() && !mesh.normals.is_empty();
    let mut out = format!(
        "ply\nformat binary_little_endian 1.0\ncomment written by Luxel\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n{}element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.positions.len(),
        if normals { "property float nx\nproperty float ny\nproperty float nz\n" } else { "" },
        mesh.triangles.len()
    )
    .into_bytes();
    out.reserve(mesh.positions.len() * 24 + mesh.triangles.len() * 13);
    for (i, p) in mesh.positions.iter().enumerate() {
        for c in p {
            out.extend_from_slice(&c.to_le_bytes());
        }
        if normals {
            for c in mesh.normals[i] {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for i in t {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const ASCII: &str = "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n1 1 0 0 0 1 1 1\n0 1 0 0 0 1 0 1\n4 0 1 2 3\n";

    #[test]
    fn a_header_that_claims_billions_of_elements_allocates_nothing_of_that_size() {
        // 2³² − 1 vertices and faces declared over a few bytes of data: the
        // loader must fail on the missing data, not abort on the allocation.
        for format in ["ascii", "binary_little_endian"] {
            let src = format!("ply\nformat {format} 1.0\nelement vertex 4294967295\nproperty float x\nproperty float y\nproperty float z\nelement face 4294967295\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
            let e = parse(src.as_bytes(), Path::new("huge.ply")).unwrap_err();
            assert!(e.to_string().contains("huge.ply"), "{e}");
        }
    }

    #[test]
    fn ascii_quad_with_normals_and_uvs() {
        let m = parse(ASCII.as_bytes(), Path::new("q.ply")).unwrap();
        let mesh = &m.parts[0].mesh;
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(mesh.normals[2], [0.0, 0.0, 1.0]);
        assert_eq!(mesh.uvs[2], [1.0, 1.0]);
    }

    #[test]
    fn binary_both_endians_round_trip() {
        let m = parse(ASCII.as_bytes(), Path::new("q.ply")).unwrap();
        let bin = to_binary(&m.parts[0].mesh);
        let back = parse(&bin, Path::new("b.ply")).unwrap();
        assert_eq!(back.parts[0].mesh.positions, m.parts[0].mesh.positions);
        assert_eq!(back.parts[0].mesh.triangles, m.parts[0].mesh.triangles);
        // Big-endian: the same data with every scalar byte-swapped.
        let header = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar ushort vertex_indices\nend_header\n";
        let mut big = header.as_bytes().to_vec();
        for v in [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
            big.extend_from_slice(&v.to_be_bytes());
        }
        big.push(3);
        for i in [0u16, 1, 2] {
            big.extend_from_slice(&i.to_be_bytes());
        }
        let m = parse(&big, Path::new("big.ply")).unwrap();
        assert_eq!(m.parts[0].mesh.positions[1], [1.0, 0.0, 0.0]);
        assert_eq!(m.parts[0].mesh.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn broken_files_are_refused() {
        let p = Path::new("x.ply");
        assert!(parse(b"plx\n", p).unwrap_err().message.contains("first line"));
        assert!(parse(b"ply\nformat ascii 1.0\nelement vertex 1\n", p).unwrap_err().message.contains("end_header"));
        let lying = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
        assert!(parse(lying.as_bytes(), p).unwrap_err().message.contains("promises"));
        let bad_index = ASCII.replace("4 0 1 2 3", "4 0 1 2 9");
        assert!(parse(bad_index.as_bytes(), p).unwrap_err().message.contains("uses vertex 9"));
        let short = ASCII.replace("4 0 1 2 3\n", "4 0 1\n");
        assert!(parse(short.as_bytes(), p).is_err());
        let nan = ASCII.replace("1 1 0 0 0 1 1 1", "1 nan 0 0 0 1 1 1");
        assert!(parse(nan.as_bytes(), p).unwrap_err().message.contains("non-finite"));
        assert!(parse(b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", p).unwrap_err().message.contains("x, y and z"));
        assert!(parse(b"ply\nformat ascii 1.0\nproperty float x\nend_header\n", p).unwrap_err().message.contains("before any"));
    }
}
