//! Wavefront MTL materials, mapped onto Luxel's Phong material.
//!
//! | MTL | Luxel |
//! |---|---|
//! | `Ka r g b` | `ambient` |
//! | `Kd r g b` | `diffuse` |
//! | `Ks r g b` | `specular` |
//! | `Ns α` | `shininess` |
//! | `Ke r g b` | `emission` |
//! | `illum 0` | colour only: `emission = Kd`, no lighting |
//! | `illum 1` | ambient + Lambert: `Ks` ignored, as the MTL spec says |
//! | `illum 2` | + Blinn's highlight: `specular_model = "blinn-phong"` |
//! | `illum 3`–`10` | reflection and refraction keys are not yet used: shaded as `illum 2`, with a warning |
//! | `d`, `Tr`, `Ni`, `Tf`, `map_*` | read, not yet used (transparency and textures come later) |
//!
//! A colour given as one number is a grey; `spectral` and `xyz` colours
//! are not supported and leave the default with a warning. A missing MTL
//! file, or a material no file defines, gives the default material and a
//! warning that names it.

use crate::color::Color;
use crate::materials::{Material, SpecularModel};
use std::collections::HashMap;
use std::path::Path;

/// Materials read from MTL files, by name, each with its warnings.
#[derive(Default)]
pub struct Library {
    materials: HashMap<String, (Material, Vec<String>)>,
}

impl Library {
    /// Reads `name` (relative to `dir`) as named by `mtllib` at `line` of
    /// `obj`; problems become warnings (the OBJ still loads).
    pub fn load(&mut self, dir: &Path, name: &str, obj: &Path, line: usize, warnings: &mut Vec<String>) {
        // A name with spaces is one file if it exists; else several files.
        let whole = dir.join(name);
        let files: Vec<String> = if whole.is_file() { vec![name.to_string()] } else { name.split_whitespace().map(str::to_string).collect() };
        for f in files {
            let path = dir.join(&f);
            match std::fs::read(&path) {
                Ok(bytes) => self.parse(&String::from_utf8_lossy(&bytes), &path, warnings),
                Err(e) => warnings.push(format!("{}:{line}: cannot read material library \"{f}\" ({e}); its materials get the default material", obj.display())),
            }
        }
    }

    /// The material called `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&(Material, Vec<String>)> {
        self.materials.get(name)
    }

    /// Parses MTL text.
    pub fn parse(&mut self, text: &str, path: &Path, warnings: &mut Vec<String>) {
        let mut current: Option<(String, Material, Option<i64>, Vec<String>)> = None;
        let finish = |m: Option<(String, Material, Option<i64>, Vec<String>)>, lib: &mut HashMap<_, _>| {
            if let Some((name, mat, illum, mut notes)) = m {
                if let Some(w) = illum.and_then(|i| illum_warning(&name, i)) {
                    notes.push(format!("{}: {w}", path.display()));
                }
                lib.insert(name, (apply_illum(mat, illum), notes));
            }
        };
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            let mut words = line.split_whitespace();
            let Some(key) = words.next() else { continue };
            let args: Vec<&str> = words.collect();
            let at = format!("{}:{}", path.display(), i + 1);
            if key == "newmtl" {
                finish(current.take(), &mut self.materials);
                let name = args.join(" ");
                current = Some((name.clone(), Material { name, ambient: Color::ZERO, diffuse: Color::splat(0.8), specular: Color::ZERO, ..Material::default() }, None, Vec::new()));
                continue;
            }
            let Some((_, mat, illum, notes)) = current.as_mut() else {
                warnings.push(format!("{at}: `{key}` before any `newmtl` is ignored"));
                continue;
            };
            match key {
                "Ka" | "Kd" | "Ks" | "Ke" => match color(&args) {
                    Ok(c) => match key {
                        "Ka" => mat.ambient = c,
                        "Kd" => mat.diffuse = c,
                        "Ks" => mat.specular = c,
                        _ => mat.emission = c,
                    },
                    Err(e) => notes.push(format!("{at}: {key}: {e}")),
                },
                "Ns" => match args.first().and_then(|s| s.parse::<f64>().ok()).filter(|v| v.is_finite() && *v >= 0.0) {
                    Some(v) => mat.shininess = v,
                    None => notes.push(format!("{at}: Ns needs a number ≥ 0")),
                },
                "illum" => match args.first().and_then(|s| s.parse::<i64>().ok()) {
                    Some(v) => *illum = Some(v),
                    None => notes.push(format!("{at}: illum needs an integer 0–10")),
                },
                _ => {} // d, Tr, Ni, Tf, map_*, …: not used yet
            }
        }
        finish(current.take(), &mut self.materials);
    }
}

fn color(args: &[&str]) -> Result<Color, String> {
    if matches!(args.first(), Some(&"spectral" | &"xyz")) {
        return Err(format!("`{}` colours are not supported; using the default", args[0]));
    }
    let v: Vec<f64> = args.iter().take(3).map(|s| s.parse::<f64>()).collect::<Result<_, _>>().map_err(|_| "expected numbers r g b".to_string())?;
    let c = match v.as_slice() {
        [g] => Color::splat(*g),
        [r, g, b] => Color::new(*r, *g, *b),
        _ => return Err("expected r g b (or one grey value)".into()),
    };
    if c.is_finite() && c.min_element() >= 0.0 { Ok(c) } else { Err("colour components must be finite and ≥ 0".into()) }
}

fn apply_illum(mut m: Material, illum: Option<i64>) -> Material {
    match illum {
        Some(0) => {
            m.emission = m.diffuse;
            m.ambient = Color::ZERO;
            m.diffuse = Color::ZERO;
            m.specular = Color::ZERO;
        }
        Some(1) => m.specular = Color::ZERO,
        // Blinn's highlight for illum 2 and, until reflection lands, above.
        _ => m.specular_model = SpecularModel::BlinnPhong,
    }
    m
}

/// The warning for `illum` values whose reflection/refraction is not used yet.
#[must_use]
pub fn illum_warning(name: &str, illum: i64) -> Option<String> {
    (3..=10).contains(&illum).then(|| format!("material \"{name}\": illum {illum} asks for reflection/refraction, which Luxel does not render yet; shaded as illum 2"))
}
