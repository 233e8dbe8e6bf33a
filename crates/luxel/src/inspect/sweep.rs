//! `luxel sweep`: render a scene once per value (or combination of values)
//! of some scene keys, and lay the images out as a labelled contact sheet.
//!
//! `--set KEY=V1,V2,V3` names a value by its dot path in the scene file
//! (`materials.teal.shininess`, `lights.1.outer_angle`, `camera.fov`) and
//! the values to try, each written as a TOML value; commas inside brackets
//! or quotes do not split (`objects.0.center=[0,1,0],[1,1,0]`). With one
//! key the sheet is one row; with two, the first varies along the rows and
//! the second down the columns; with more, the combinations follow in rows
//! of the first key's values.

use super::contact_sheet::{layout, Cell};
use crate::film::{to_srgb8, Film, OutputOptions};
use crate::render::{render, RenderError, RenderOptions};
use crate::scene::files::FileSource;
use crate::scene::{Document, Scene, SceneError};

/// One `--set KEY=V1,V2,...`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sweep {
    /// The key path.
    pub key: String,
    /// The values, as written.
    pub values: Vec<String>,
}

impl std::str::FromStr for Sweep {
    type Err = String;

    /// Parses `KEY=V1,V2,...`.
    fn from_str(s: &str) -> Result<Self, String> {
        let (key, values) = s.split_once('=').ok_or_else(|| format!("`{s}` is not KEY=V1,V2,...; e.g. materials.teal.shininess=2,16,64"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(format!("`{s}` has no key before `=`"));
        }
        let values = split_top_level(values);
        if values.iter().any(String::is_empty) {
            return Err(format!("`{s}` has an empty value; separate values with single commas"));
        }
        Ok(Self { key: key.to_string(), values })
    }
}

/// Splits at commas outside brackets, braces and quotes.
fn split_top_level(s: &str) -> Vec<String> {
    let (mut out, mut cur, mut depth, mut quote) = (Vec::new(), String::new(), 0i32, None);
    for c in s.chars() {
        match (c, quote) {
            ('"' | '\'', None) => quote = Some(c),
            (q, Some(open)) if q == open => quote = None,
            ('[' | '{', None) => depth += 1,
            (']' | '}', None) => depth -= 1,
            (',', None) if depth == 0 => {
                out.push(cur.trim().to_string());
                cur.clear();
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    out.push(cur.trim().to_string());
    out
}

/// Why a sweep failed.
#[derive(Debug)]
pub enum SweepError {
    /// A key path could not be set.
    Key(String),
    /// A combination made an invalid scene (with the settings that did it).
    Scene(String, SceneError),
    /// The caller's adjustment of a scene refused it.
    Options(String),
    /// A render failed.
    Render(RenderError),
}

impl std::fmt::Display for SweepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SweepError::Key(m) => write!(f, "error: --set: {m}"),
            SweepError::Scene(label, e) => write!(f, "{e}\n  note: with --set {label}"),
            SweepError::Options(m) => f.write_str(m),
            SweepError::Render(e) => write!(f, "error: {e}"),
        }
    }
}

/// Every combination of the sweeps' values, the first key varying fastest.
#[must_use]
pub fn combinations(sweeps: &[Sweep]) -> Vec<Vec<(String, String)>> {
    let total: usize = sweeps.iter().map(|s| s.values.len()).product();
    (0..total)
        .map(|mut i| {
            sweeps
                .iter()
                .map(|s| {
                    let v = s.values[i % s.values.len()].clone();
                    i /= s.values.len();
                    (s.key.clone(), v)
                })
                .collect()
        })
        .collect()
}

/// Builds every combination's scene (checking them all before any render),
/// reading the files they name from `files`; `adjust` applies further
/// settings (command-line overrides) to each.
///
/// # Errors
/// [`SweepError`] for the first bad key or invalid combination.
pub fn scenes(
    doc: &Document,
    sweeps: &[Sweep],
    files: &dyn FileSource,
    mut adjust: impl FnMut(&mut Scene) -> Result<(), String>,
) -> Result<Vec<(String, Scene)>, SweepError> {
    combinations(sweeps)
        .into_iter()
        .map(|combo| {
            let mut d = doc.clone();
            for (k, v) in &combo {
                d.set(k, v).map_err(SweepError::Key)?;
            }
            let label = label(&combo);
            let setting = combo.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" --set ");
            let mut scene = d.scene_with(files).map_err(|e| SweepError::Scene(setting, e))?;
            adjust(&mut scene).map_err(SweepError::Options)?;
            Ok((label, scene))
        })
        .collect()
}

/// A cell's caption: each key by its last segment (the whole path where
/// two keys end alike) and its value.
fn label(combo: &[(String, String)]) -> String {
    let last = |k: &str| k.rsplit('.').next().unwrap_or(k).to_string();
    combo
        .iter()
        .map(|(k, v)| {
            let short = last(k);
            let clash = combo.iter().filter(|(o, _)| last(o) == short).count() > 1;
            format!("{} = {v}", if clash { k.clone() } else { short })
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Renders the scenes and lays them out, `columns` to a row; returns
/// `(width, height, rgb)` of the sheet. `done(n)` is called after each render.
///
/// # Errors
/// [`SweepError::Render`] when a render fails.
pub fn contact_sheet(
    scenes: &[(String, Scene)],
    columns: usize,
    options: &RenderOptions<'_>,
    mut done: impl FnMut(usize),
) -> Result<(u32, u32, Vec<u8>), SweepError> {
    let mut films = Vec::with_capacity(scenes.len());
    for (_, scene) in scenes {
        films.push(render(scene, options).map_err(SweepError::Render)?.0);
        done(films.len());
    }
    let cells: Vec<(&str, &Film, OutputOptions)> = scenes
        .iter()
        .zip(&films)
        .map(|((label, scene), film)| (label.as_str(), film, OutputOptions { exposure: scene.render.exposure, tonemap: scene.render.tonemap, ..OutputOptions::default() }))
        .collect();
    Ok(sheet(&cells, columns))
}

/// Lays out images (label, image, how its 8 bits are made), `columns` to
/// a row: `(width, height, rgb)` of the sheet.
#[must_use]
pub fn sheet(images: &[(&str, &Film, OutputOptions)], columns: usize) -> (u32, u32, Vec<u8>) {
    let cells: Vec<Cell> = images
        .iter()
        .map(|(label, film, out)| Cell { width: film.width(), height: film.height(), rgb: to_srgb8(film, out), label: (*label).to_string() })
        .collect();
    layout(&cells, columns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sets() {
        let s: Sweep = "materials.teal.shininess=2,16,64".parse().unwrap();
        assert_eq!(s.values, vec!["2", "16", "64"]);
        let s: Sweep = "objects.0.center=[0, 1, 0],[1,1,0]".parse().unwrap();
        assert_eq!(s.values, vec!["[0, 1, 0]", "[1,1,0]"]);
        let s: Sweep = "materials.m.specular_model=\"phong\",blinn-phong".parse().unwrap();
        assert_eq!(s.values, vec!["\"phong\"", "blinn-phong"]);
        assert!("nokey".parse::<Sweep>().is_err());
        assert!("=1,2".parse::<Sweep>().is_err());
        assert!("a=1,,2".parse::<Sweep>().is_err());
    }

    #[test]
    fn first_key_varies_fastest() {
        let a = Sweep { key: "a".into(), values: vec!["1".into(), "2".into(), "3".into()] };
        let b = Sweep { key: "b".into(), values: vec!["x".into(), "y".into()] };
        let combos = combinations(&[a, b]);
        let flat: Vec<String> = combos.iter().map(|c| format!("{}{}", c[0].1, c[1].1)).collect();
        assert_eq!(flat, vec!["1x", "2x", "3x", "1y", "2y", "3y"]);
    }

    #[test]
    fn labels_are_short_unless_ambiguous() {
        let pair = |k: &str, v: &str| (k.to_string(), v.to_string());
        assert_eq!(label(&[pair("materials.teal.shininess", "2")]), "shininess = 2");
        assert_eq!(
            label(&[pair("materials.a.shininess", "2"), pair("materials.b.shininess", "3"), pair("camera.fov", "30")]),
            "materials.a.shininess = 2, materials.b.shininess = 3, fov = 30"
        );
    }
}
