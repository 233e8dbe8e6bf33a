//! The engine's errors as the package's exceptions (defined in Python, in
//! `luxel/_errors.py`): a scene error keeps the command line's message and
//! carries its file, line, column and key.

use luxel::render::RenderError;
use luxel::scene::{Document, SceneError};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError};
use pyo3::prelude::*;

/// `luxel.SceneError` for `e`; its key is `key` where the caller knows it
/// (a value set by key), else the key written at the error's place in `doc`.
///
/// A value set by key has no place in the file, so its error names the key
/// instead of a line and column.
pub fn scene_error(py: Python<'_>, e: &SceneError, doc: Option<&Document>, key: Option<&str>) -> PyErr {
    if let Some(key) = key {
        let message = e
            .diagnostics
            .iter()
            .map(|d| match &d.help {
                Some(help) => format!("error: {}: {key}: {}\n  help: {help}", e.file, d.message),
                None => format!("error: {}: {key}: {}", e.file, d.message),
            })
            .collect::<Vec<_>>()
            .join("\n\n");
        return raise(py, "SceneError", (message, e.file.clone(), None::<usize>, None::<usize>, Some(key.to_string())));
    }
    let place = e.diagnostics.iter().find_map(|d| d.position);
    let key = place.and_then(|(l, c)| doc.and_then(|d| d.key_at(l, c)));
    raise(py, "SceneError", (e.to_string(), e.file.clone(), place.map(|p| p.0), place.map(|p| p.1), key))
}

/// `luxel.SceneError` for a problem with a key path itself (`file` is the
/// scene's).
pub fn key_error(py: Python<'_>, file: &str, key: &str, message: &str) -> PyErr {
    raise(py, "SceneError", (format!("error: {file}: {message}"), file.to_string(), None::<usize>, None::<usize>, Some(key.to_string())))
}

/// The Python exception for a render that failed.
pub fn render_error(py: Python<'_>, e: RenderError) -> PyErr {
    match e {
        RenderError::Cancelled => raise(py, "RenderCancelled", ("the render was cancelled",)),
        RenderError::Film(f) => PyMemoryError::new_err(f.to_string()),
        RenderError::Rows(m) => pyo3::exceptions::PyValueError::new_err(m),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// An instance of `luxel._errors.NAME(*args)` as an error to raise.
fn raise<'py, A: pyo3::call::PyCallArgs<'py>>(py: Python<'py>, name: &str, args: A) -> PyErr {
    let made = py.import("luxel._errors").and_then(|m| m.getattr(name)).and_then(|class| class.call1(args));
    match made {
        Ok(err) => PyErr::from_value(err),
        Err(e) => e,
    }
}
