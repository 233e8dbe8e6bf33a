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
//! | `illum 3` | + ray-traced reflection: `reflectivity = Ks` |
//! | `illum 4` | glass: `reflectivity = Ks`, `transmission = Tf·(1 − d)`, `ior = 1` (no bending) |
//! | `illum 5` | Fresnel reflection: `fresnel = true`, `ior = Ni` |
//! | `illum 6` | refraction: `reflectivity = Ks`, `transmission = (1 − Ks)·Tf`, `ior = Ni` |
//! | `illum 7` | refraction with Fresnel: `fresnel = true`, `transmission = Tf`, `ior = Ni` |
//! | `illum 8`, `9` | as 3, 4 (their reflection maps are not read; reflections are traced), with a warning |
//! | `illum 10` | shadow matte: not supported, shaded as 2, with a warning |
//! | `d` (or `Tr` = 1 − d), `Ni` (default 1.5), `Tf` (default 1) | used by `illum` 4, 6 and 7 as above |
//! | `map_Kd`, `map_Ks`, `map_Ka` | textures multiplying `Kd`, `Ks`, `Ka` (sRGB; options such as `-o`, `-s` read past, `-clamp on` clamps) |
//!
//! A colour given as one number is a grey; `spectral` and `xyz` colours
//! are not supported and leave the default with a warning. A missing MTL
//! file, or a material no file defines, gives the default material and a
//! warning that names it.

use crate::color::Color;
use crate::materials::{Material, SpecularModel};
use crate::textures::{ImageTexture, Texture, Wrap};
use std::collections::HashMap;
use crate::scene::files::FileSource;
use std::path::Path;

/// Materials read from MTL files, by name, each with its warnings, and the
/// textures they use.
#[derive(Default)]
pub struct Library {
    materials: HashMap<String, (Material, Vec<String>)>,
    /// Textures the materials refer to by index.
    pub textures: Vec<Texture>,
}

/// A material being read, with the statements that combine at its end.
struct Pending {
    name: String,
    mat: Material,
    illum: Option<i64>,
    ni: Option<f64>,
    d: Option<f64>,
    tr: Option<f64>,
    tf: Option<Color>,
    notes: Vec<String>,
}

impl Library {
    /// Reads `name` (relative to `dir`) as named by `mtllib` at `line` of
    /// `obj`; problems become warnings (the OBJ still loads).
    pub fn load(&mut self, files: &dyn FileSource, dir: &Path, name: &str, obj: &Path, line: usize, warnings: &mut Vec<String>) {
        // A name with spaces is one file if it exists; else several files.
        let whole = dir.join(name);
        let names: Vec<String> = if files.is_file(&whole) { vec![name.to_string()] } else { name.split_whitespace().map(str::to_string).collect() };
        for f in names {
            let path = dir.join(&f);
            match files.read(&path) {
                Ok(bytes) => self.parse(files, &String::from_utf8_lossy(&bytes), &path, warnings),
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
    pub fn parse(&mut self, files: &dyn FileSource, text: &str, path: &Path, warnings: &mut Vec<String>) {
        let dir = path.parent().unwrap_or(Path::new(""));
        let mut current: Option<Pending> = None;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            let mut words = line.split_whitespace();
            let Some(key) = words.next() else { continue };
            let args: Vec<&str> = words.collect();
            let at = format!("{}:{}", path.display(), i + 1);
            if key == "newmtl" {
                if let Some(p) = current.take() {
                    self.finish(p, path);
                }
                let name = args.join(" ");
                let mat = Material { name: name.clone(), ambient: Color::ZERO, diffuse: Color::splat(0.8), specular: Color::ZERO, ..Material::default() };
                current = Some(Pending { name, mat, illum: None, ni: None, d: None, tr: None, tf: None, notes: Vec::new() });
                continue;
            }
            let Some(p) = current.as_mut() else {
                warnings.push(format!("{at}: `{key}` before any `newmtl` is ignored"));
                continue;
            };
            let number = |args: &[&str]| args.first().and_then(|s| s.parse::<f64>().ok()).filter(|v| v.is_finite());
            match key {
                "Ka" | "Kd" | "Ks" | "Ke" | "Tf" => match color(&args) {
                    Ok(c) => match key {
                        "Ka" => p.mat.ambient = c,
                        "Kd" => p.mat.diffuse = c,
                        "Ks" => p.mat.specular = c,
                        "Ke" => p.mat.emission = c,
                        _ => p.tf = Some(c),
                    },
                    Err(e) => p.notes.push(format!("{at}: {key}: {e}")),
                },
                "Ns" => match number(&args).filter(|v| *v >= 0.0) {
                    Some(v) => p.mat.shininess = v,
                    None => p.notes.push(format!("{at}: Ns needs a number ≥ 0")),
                },
                "Ni" => match number(&args).filter(|v| *v > 0.0) {
                    Some(v) => p.ni = Some(v),
                    None => p.notes.push(format!("{at}: Ni needs a number > 0")),
                },
                "d" => p.d = args.iter().rev().find_map(|s| s.parse::<f64>().ok()).filter(|v| v.is_finite()).map(|v| v.clamp(0.0, 1.0)),
                "Tr" => p.tr = number(&args).map(|v| v.clamp(0.0, 1.0)),
                "illum" => match args.first().and_then(|s| s.parse::<i64>().ok()) {
                    Some(v) => p.illum = Some(v),
                    None => p.notes.push(format!("{at}: illum needs an integer 0–10")),
                },
                "map_Kd" | "map_Ks" | "map_Ka" => {
                    let (file, clamp) = map_file(&args);
                    let wrap = if clamp { Wrap::Clamp } else { Wrap::Repeat };
                    // Files written on Windows name textures with `\`.
                    let mut image = dir.join(&file);
                    if file.contains('\\') && !files.is_file(&image) {
                        image = dir.join(file.replace('\\', "/"));
                    }
                    match files.read(&image).map_err(|e| format!("cannot read the image: {e}")).and_then(|bytes| ImageTexture::from_file(&image, &bytes, true, wrap)) {
                        Ok(t) => {
                            self.textures.push(Texture::Image(t));
                            let idx = Some(self.textures.len() as u32 - 1);
                            match key {
                                "map_Kd" => p.mat.diffuse_texture = idx,
                                "map_Ks" => p.mat.specular_texture = idx,
                                _ => p.mat.ambient_texture = idx,
                            }
                        }
                        Err(e) => p.notes.push(format!("{at}: {key} \"{file}\": {e}; the texture is left out")),
                    }
                }
                _ => {} // bump, refl, …: not used
            }
        }
        if let Some(p) = current.take() {
            self.finish(p, path);
        }
    }

    fn finish(&mut self, mut p: Pending, path: &Path) {
        if let Some(w) = p.illum.and_then(|i| illum_warning(&p.name, i)) {
            p.notes.push(format!("{}: {w}", path.display()));
        }
        let dissolve = p.d.or(p.tr.map(|t| 1.0 - t)).unwrap_or(1.0);
        let mat = apply_illum(p.mat, p.illum, p.ni, dissolve, p.tf.unwrap_or(Color::ONE));
        self.materials.insert(p.name, (mat, p.notes));
    }
}

/// The file of a `map_*` statement and whether `-clamp on` was given; the
/// options before the file name are read past.
fn map_file(args: &[&str]) -> (String, bool) {
    let mut clamp = false;
    let mut i = 0;
    while i < args.len() && args[i].starts_with('-') {
        let opt = args[i];
        let takes = match opt {
            "-o" | "-s" | "-t" => args[i + 1..].iter().take(3).take_while(|a| a.parse::<f64>().is_ok()).count(),
            "-mm" => 2,
            _ => 1,
        };
        if opt == "-clamp" {
            clamp = args.get(i + 1) == Some(&"on");
        }
        i += 1 + takes;
    }
    (args.get(i..).map(|r| r.join(" ")).unwrap_or_default(), clamp)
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

/// The MTL illumination models (LIGHTING-ANCHORS §2.6) as Luxel's keys.
fn apply_illum(mut m: Material, illum: Option<i64>, ni: Option<f64>, dissolve: f64, tf: Color) -> Material {
    let ior = ni.unwrap_or(1.5);
    match illum {
        Some(0) => {
            m.emission = m.diffuse;
            m.ambient = Color::ZERO;
            m.diffuse = Color::ZERO;
            m.specular = Color::ZERO;
        }
        Some(1) => m.specular = Color::ZERO,
        Some(i) => {
            m.specular_model = SpecularModel::BlinnPhong;
            match i {
                // Reflection on, ray trace on (8: reflection map only, traced here).
                3 | 8 => m.reflectivity = m.specular,
                // Glass: reflection plus see-through transparency, no bending.
                4 | 9 => {
                    m.reflectivity = m.specular;
                    m.transmission = tf * (1.0 - dissolve);
                    m.ior = 1.0;
                }
                // Fresnel-weighted reflection.
                5 => {
                    m.fresnel = true;
                    m.ior = ior;
                }
                // Refraction by Ni, Fresnel off: Ks reflects, (1 − Ks)·Tf transmits.
                6 => {
                    m.reflectivity = m.specular;
                    m.transmission = (Color::ONE - m.specular).max(Color::ZERO) * tf;
                    m.ior = ior;
                }
                // Refraction and Fresnel.
                7 => {
                    m.fresnel = true;
                    m.transmission = tf;
                    m.ior = ior;
                }
                _ => {}
            }
        }
        None => m.specular_model = SpecularModel::BlinnPhong,
    }
    m
}

/// The warning for `illum` values Luxel renders only approximately.
#[must_use]
pub fn illum_warning(name: &str, illum: i64) -> Option<String> {
    (8..=10).contains(&illum).then(|| match illum {
        10 => format!("material \"{name}\": illum 10 (shadow matte) is not supported; shaded as illum 2"),
        _ => format!("material \"{name}\": illum {illum} asks for reflection maps, which Luxel does not read; reflections are ray traced instead"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(text: &str) -> Material {
        let mut lib = Library::default();
        let mut w = Vec::new();
        lib.parse(&crate::scene::files::Disk, text, Path::new("t.mtl"), &mut w);
        lib.get("m").unwrap().0.clone()
    }

    #[test]
    fn illum_models_map_onto_luxel_keys() {
        let base = "newmtl m\nKd 0.5 0.5 0.5\nKs 0.3 0.3 0.3\nNi 1.33\n";
        let m = one(&format!("{base}illum 1"));
        assert_eq!(m.specular, Color::ZERO);
        let m = one(&format!("{base}illum 2"));
        assert_eq!((m.specular_model, m.reflectivity), (SpecularModel::BlinnPhong, Color::ZERO));
        assert_eq!(one(&format!("{base}illum 3")).reflectivity, Color::splat(0.3));
        let m = one(&format!("{base}d 0.25\nillum 4"));
        assert_eq!((m.transmission, m.ior), (Color::splat(0.75), 1.0));
        let m = one(&format!("{base}illum 5"));
        assert!(m.fresnel && m.transmission == Color::ZERO && m.ior == 1.33);
        let m = one(&format!("{base}Tf 1 0.5 1\nillum 6"));
        assert!(!m.fresnel && m.reflectivity == Color::splat(0.3) && (m.transmission - Color::new(0.7, 0.35, 0.7)).length() < 1e-12);
        let m = one(&format!("{base}illum 7"));
        assert!(m.fresnel && m.transmission == Color::ONE && m.ior == 1.33);
        let m = one("newmtl m\nKd 1 0 0\nillum 0");
        assert_eq!((m.emission, m.diffuse), (Color::new(1.0, 0.0, 0.0), Color::ZERO));
        assert!(illum_warning("m", 7).is_none() && illum_warning("m", 9).is_some());
    }

    #[test]
    fn map_options_are_read_past() {
        assert_eq!(map_file(&["-o", "1", "2", "-s", "0.5", "-clamp", "on", "wood", "grain.png"]), ("wood grain.png".into(), true));
        assert_eq!(map_file(&["-bm", "0.2", "bump.png"]), ("bump.png".into(), false));
    }
}
