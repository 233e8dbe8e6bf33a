//! The sweep behind `luxel.sweep`: one render per combination of values,
//! and the labelled contact sheet of `luxel sweep`.

use crate::errors::{key_error, scene_error};
use crate::image::{output_for, Image, Picture};
use crate::run::cancellable;
use crate::scene::Scene;
use crate::settings::{threads as check_threads, Overrides};
use luxel::inspect::sweep::{scenes, sheet, Sweep, SweepError};
use luxel::render::{render, RenderOptions};
use pyo3::prelude::*;

/// Renders `scene` once per combination of `sets` (key path, values as
/// TOML text), the first key varying fastest; returns each render's label
/// and image, and the contact sheet `columns` to a row. The render
/// arguments are `Scene.render`'s.
#[pyfunction]
#[pyo3(signature = (scene, sets, *, columns = None, spp = None, integrator = None, width = None, height = None, seed = None, threads = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    scene: &Scene,
    sets: Vec<(String, Vec<String>)>,
    columns: Option<usize>,
    spp: Option<u32>,
    integrator: Option<String>,
    width: Option<u32>,
    height: Option<u32>,
    seed: Option<u64>,
    threads: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<(Vec<(String, Image)>, Picture)> {
    let threads = check_threads(threads)?;
    let Some(doc) = scene.document() else {
        return Err(key_error(py, &scene.inner().source, &sets.first().map(|s| s.0.clone()).unwrap_or_default(), "a model file on its own has no scene keys to sweep"));
    };
    if sets.is_empty() || sets.iter().any(|(_, v)| v.is_empty()) {
        return Err(pyo3::exceptions::PyValueError::new_err("a sweep needs at least one key with at least one value"));
    }
    let sweeps: Vec<Sweep> = sets.iter().map(|(key, values)| Sweep { key: key.clone(), values: values.clone() }).collect();
    let overrides = Overrides { spp, integrator, width, height, seed };
    let mut wrong = None;
    let list = scenes(doc, &sweeps, scene.files(), |s| {
        overrides.applied(&s.render).map(|r| s.render = r).map_err(|e| {
            let m = e.to_string();
            wrong = Some(e);
            m
        })
    });
    let list = match (list, wrong) {
        (_, Some(e)) => return Err(e),
        (Ok(list), None) => list,
        (Err(SweepError::Key(m)), None) => return Err(key_error(py, doc.file(), &sweeps[0].key, &m)),
        (Err(SweepError::Scene(_, e)), None) => return Err(scene_error(py, &e, Some(doc), None)),
        (Err(e), None) => return Err(pyo3::exceptions::PyRuntimeError::new_err(e.to_string())),
    };
    let rows: u32 = list.iter().map(|(_, s)| s.render.height).sum();
    let films = cancellable(py, threads, progress.as_ref(), "sweep", rows, |options| {
        let mut films = Vec::with_capacity(list.len());
        let mut before = 0;
        for (_, s) in &list {
            let tell = |done: u32, _: u32| luxel::job::report(options, before + done, rows);
            films.push(render(s, &RenderOptions { progress: Some(&tell), ..*options })?.0);
            before += s.render.height;
        }
        Ok(films)
    })?;
    let cells: Vec<(&str, &luxel::film::Film, luxel::film::OutputOptions)> = list.iter().zip(&films).map(|((label, s), f)| (label.as_str(), f, output_for(s))).collect();
    let (w, h, rgb) = sheet(&cells, columns.unwrap_or(sweeps[0].values.len()).max(1));
    let images = list
        .iter()
        .zip(films)
        .map(|((label, s), film)| {
            (label.clone(), Image::new(film, output_for(s), s.render.spp))
        })
        .collect();
    Ok((images, Picture::new(w, h, rgb)))
}

/// The images laid out `columns` to a row (default: all in one row), each
/// captioned with its label, as a sweep's contact sheet is.
#[pyfunction]
#[pyo3(signature = (images, columns = None))]
pub fn contact_sheet(images: Vec<(String, PyRef<'_, Image>)>, columns: Option<usize>) -> Picture {
    let cells: Vec<(&str, &luxel::film::Film, luxel::film::OutputOptions)> = images.iter().map(|(label, image)| (label.as_str(), image.film(), *image.output())).collect();
    let (w, h, rgb) = sheet(&cells, columns.unwrap_or(images.len()).max(1));
    Picture::new(w, h, rgb)
}
