//! The native part of the `luxel` Python package (`luxel._luxel`): the
//! engine's scenes, renders and inspection tools as Python objects. The
//! pure-Python package around it (`python/luxel/`) adds the errors, the
//! sweep helper and rendering on a Dask cluster.
//!
//! | Python | module |
//! |---|---|
//! | `luxel.load`, `luxel.loads`, `luxel.Scene` (keys, render, explain, components) | [`scene`] |
//! | the render's keyword arguments (`spp`, `width`, …) | [`settings`] |
//! | `luxel.Image` (numpy without a copy, save, PNG in Jupyter), `luxel.Picture` | [`image`] |
//! | rendering with the GIL released, progress, Ctrl-C, the thread pools | [`run`] |
//! | `luxel.SceneError`, `luxel.RenderCancelled` from the engine's errors | [`errors`] |
//! | `luxel.plot_brdf`, `luxel.plot_light` | [`plot`] |
//! | the sweep behind `luxel.sweep`, `luxel.contact_sheet` | [`sweep`] |
//! | Python values as scene-file values | [`values`] |

use pyo3::prelude::*;

mod errors;
mod image;
mod plot;
mod run;
mod scene;
mod settings;
mod sweep;
mod values;

/// Luxel's engine, for the `luxel` package (import `luxel`, not this).
#[pymodule]
fn _luxel(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<image::Image>()?;
    m.add_class::<image::Picture>()?;
    m.add_class::<plot::Plot>()?;
    m.add_function(wrap_pyfunction!(scene::load, m)?)?;
    m.add_function(wrap_pyfunction!(scene::loads, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::contact_sheet, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot_brdf, m)?)?;
    m.add_function(wrap_pyfunction!(plot::plot_light, m)?)?;
    m.add_function(wrap_pyfunction!(values::toml_value, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
