//! `luxel.plot_brdf` and `luxel.plot_light`: the plots of `luxel plot`, as
//! objects Jupyter shows as SVG.

use crate::scene::Scene;
use luxel::inspect::canvas::Canvas;
use luxel::inspect::{plot_brdf as brdf, plot_light as light};
use pyo3::exceptions::{PyKeyError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// A plot: `_repr_svg_` for Jupyter, `svg` as text, `save` as .svg or .png.
#[pyclass(module = "luxel", frozen)]
pub struct Plot {
    canvas: Canvas,
}

#[pymethods]
impl Plot {
    /// The plot as SVG text.
    #[getter]
    fn svg(&self) -> String {
        self.canvas.to_svg()
    }

    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.canvas.width()
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.canvas.height()
    }

    /// Writes the plot as `.svg` or `.png`.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        if luxel::inspect::canvas::CanvasFormat::from_path(&path).is_none() {
            return Err(PyValueError::new_err(format!("{}: a plot is written as .svg or .png", path.display())));
        }
        self.canvas.save(&path).map_err(|e| PyOSError::new_err(e.to_string()))
    }

    /// SVG, for Jupyter.
    fn _repr_svg_(&self) -> String {
        self.canvas.to_svg()
    }

    /// PNG bytes, for front ends that show no SVG.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let png = luxel::film::encode_png(self.canvas.width(), self.canvas.height(), &self.canvas.to_rgb8()).map_err(PyValueError::new_err)?;
        Ok(PyBytes::new(py, &png))
    }

    fn __repr__(&self) -> String {
        format!("<luxel.Plot {}×{}>", self.canvas.width(), self.canvas.height())
    }
}

/// A material's reflected lobe in the plane of incidence — Phong,
/// Blinn-Phong and energy-normalised Phong side by side — as `luxel plot
/// brdf` draws it. `material` is its name in the scene.
#[pyfunction]
pub fn plot_brdf(scene: &Scene, material: &str) -> PyResult<Plot> {
    let s = scene.inner();
    let Some(m) = s.materials.iter().find(|m| m.name == material) else {
        let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
        return Err(PyKeyError::new_err(format!("{}: no material \"{material}\"; the materials are: {}", s.source, names.join(", "))));
    };
    Ok(Plot { canvas: brdf::plot(m) })
}

/// A point or spot light's distance falloff and cone factor, with the
/// other systems' conventions beside them, as `luxel plot light` draws
/// it. `light` is its index in the scene's lights (from 0) or its name.
#[pyfunction]
pub fn plot_light(scene: &Scene, light: &Bound<'_, PyAny>) -> PyResult<Plot> {
    let s = scene.inner();
    let n = s.lights.len();
    let found = match light.extract::<usize>() {
        Ok(i) => s.lights.get(i).ok_or_else(|| PyKeyError::new_err(format!("{}: there is no light {i}; the scene has {n} light(s), numbered from 0", s.source)))?,
        Err(_) => {
            let name: String = light.extract().map_err(|_| PyValueError::new_err("light is an index (from 0) or a name"))?;
            s.lights.iter().find(|l| l.name == name).ok_or_else(|| {
                let names: Vec<&str> = s.lights.iter().map(|l| l.name.as_str()).collect();
                PyKeyError::new_err(format!("{}: no light \"{name}\"; the lights are: {}", s.source, names.join(", ")))
            })?
        }
    };
    let canvas = light::plot(found).ok_or_else(|| PyValueError::new_err(format!("light \"{}\" is {}: it has no distance falloff or cone to plot; choose a point or spot light", found.name, found.kind_name())))?;
    Ok(Plot { canvas })
}
