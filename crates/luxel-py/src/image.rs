//! `luxel.Image`: a rendered linear-RGB image that numpy reads without a
//! copy, saves as the command line writes, and shows itself in Jupyter;
//! `luxel.Picture`: an 8-bit sRGB image (a contact sheet).

use luxel::film::{encode, encode_png, to_srgb8, Film, ImageFormat, OutputOptions, Tonemap};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use std::path::PathBuf;

/// A rendered image: linear RGB, `float32`, `height` rows of `width`
/// pixels, top row first.
///
/// `numpy.asarray(image)` is an (H, W, 3) `float32` array over the image's
/// own memory (read-only; no copy). `save` writes PNG (8-bit sRGB, with the
/// scene's exposure and tone map), EXR or PFM (linear) exactly as
/// `luxel render -o` does.
#[pyclass(module = "luxel", frozen)]
pub struct Image {
    film: Film,
    output: OutputOptions,
    spp: u32,
}

impl Image {
    /// An image of `film`, written with `output`, taken at `spp` samples per pixel.
    pub fn new(film: Film, output: OutputOptions, spp: u32) -> Self {
        Self { film, output, spp }
    }

    /// The pixels.
    pub fn film(&self) -> &Film {
        &self.film
    }

    /// How its 8-bit and file forms are made.
    pub fn output(&self) -> &OutputOptions {
        &self.output
    }
}

/// How the images of `scene` are written: its exposure and tone map for
/// PNG, and linear values for the lecture shader's frames (as `luxel
/// render` writes them).
pub fn output_for(scene: &luxel::scene::Scene) -> OutputOptions {
    scene.render.output_options()
}

/// numpy's array interface (version 3) for read-only pixels of `shape`
/// and element type `typestr` at `data`, which the object holding them
/// keeps alive (numpy keeps the object as the array's base).
fn array_interface<'py>(py: Python<'py>, shape: (usize, usize, usize), typestr: &str, data: *const u8) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("shape", shape)?;
    d.set_item("typestr", typestr)?;
    d.set_item("data", (data as usize, true))?;
    d.set_item("version", 3)?;
    Ok(d)
}

/// The format a file name's extension names.
fn format_of(path: &std::path::Path) -> PyResult<ImageFormat> {
    ImageFormat::from_path(path).ok_or_else(|| PyValueError::new_err(format!("{}: unknown image format; the name must end in .png, .exr or .pfm", path.display())))
}

#[pymethods]
impl Image {
    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.film.width()
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.film.height()
    }

    /// (height, width, 3), as numpy gives it.
    #[getter]
    fn shape(&self) -> (usize, usize, usize) {
        (self.film.height() as usize, self.film.width() as usize, 3)
    }

    /// Samples per pixel the image was rendered with (for a timed render,
    /// those it reached).
    #[getter]
    fn spp(&self) -> u32 {
        self.spp
    }

    /// The numpy array interface: the pixels in place, read-only.
    #[getter]
    fn __array_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        array_interface(py, self.shape(), "<f4", self.film.pixels().as_ptr().cast())
    }

    /// Writes the image: `.png` (8-bit sRGB), `.exr` (linear, 32-bit
    /// float) or `.pfm` (linear float), as `luxel render -o` writes them;
    /// the file appears whole or not at all.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        format_of(&path)?;
        luxel::film::write_image(&self.film, &path, &self.output).map_err(|e| PyOSError::new_err(e.to_string()))
    }

    /// The bytes of the image as a file: `format` is "png", "exr" or "pfm".
    fn encode<'py>(&self, py: Python<'py>, format: &str) -> PyResult<Bound<'py, PyBytes>> {
        let f = format_of(std::path::Path::new(&format!("x.{format}")))?;
        let bytes = encode(&self.film, f, &self.output).map_err(PyValueError::new_err)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The 8-bit sRGB pixels a PNG of the image holds (exposure and tone
    /// map applied), as an (H, W, 3) `uint8` array.
    fn to_srgb8<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let bytes = PyBytes::new(py, &to_srgb8(&self.film, &self.output));
        py.import("numpy")?.getattr("frombuffer")?.call1((bytes, "uint8"))?.call_method1("reshape", self.shape())
    }

    /// PNG bytes, for Jupyter.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        self.encode(py, "png")
    }

    fn __repr__(&self) -> String {
        format!("<luxel.Image {}×{}, {} spp>", self.film.width(), self.film.height(), self.spp)
    }

    /// Pickling (to send an image between processes).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        let py = slf.py();
        let me = slf.get();
        let pixels: Vec<u8> = me.film.pixels().iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        let o = &me.output;
        let args = (me.film.width(), me.film.height(), me.spp, PyBytes::new(py, &pixels), o.exposure, o.tonemap.name(), o.linear_png).into_pyobject(py)?;
        Ok((slf.get_type().getattr("_from_parts")?, args))
    }

    /// An image of an (H, W, 3) array of linear RGB (copied, as float32);
    /// `exposure` (stops) and `tonemap` ("clamp", "reinhard", "aces") say
    /// how its PNG form is made, as a scene's `[render]` does.
    #[staticmethod]
    #[pyo3(signature = (array, *, exposure = 0.0, tonemap = "clamp"))]
    fn from_array(py: Python<'_>, array: &Bound<'_, PyAny>, exposure: f64, tonemap: &str) -> PyResult<Self> {
        let a = py.import("numpy")?.getattr("ascontiguousarray")?.call1((array, "<f4"))?;
        let shape: Vec<usize> = a.getattr("shape")?.extract()?;
        let [h, w, 3] = shape[..] else {
            return Err(PyValueError::new_err(format!("an image array is (height, width, 3), got shape {shape:?}")));
        };
        let (Ok(w), Ok(h)) = (u32::try_from(w), u32::try_from(h)) else { return Err(PyValueError::new_err("the array is too large for an image")) };
        let bytes: Vec<u8> = a.call_method0("tobytes")?.extract()?;
        Self::_from_parts(w, h, 1, &bytes, exposure, tonemap, false)
    }

    /// An image from its parts ([`Image::__reduce__`]'s).
    #[staticmethod]
    fn _from_parts(width: u32, height: u32, spp: u32, pixels: &[u8], exposure: f64, tonemap: &str, linear_png: bool) -> PyResult<Self> {
        let mut film = Film::new(width, height).map_err(|e| PyValueError::new_err(e.to_string()))?;
        if pixels.len() != film.pixels().len() * 12 {
            return Err(PyValueError::new_err("the pixel data does not match the image size"));
        }
        for (px, b) in film.pixels_mut().iter_mut().zip(pixels.chunks_exact(12)) {
            *px = [0, 4, 8].map(|i| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]));
        }
        let tonemap = Tonemap::from_name(tonemap).ok_or_else(|| PyValueError::new_err(format!("unknown tone map {tonemap:?}")))?;
        let output = OutputOptions { exposure, tonemap, linear_png, ..OutputOptions::default() };
        Ok(Self { film, output, spp })
    }
}

/// An 8-bit sRGB image (a sweep's contact sheet): `numpy.asarray` gives
/// its (H, W, 3) `uint8` pixels without a copy; Jupyter shows it.
#[pyclass(module = "luxel", frozen)]
pub struct Picture {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Picture {
    /// `rgb`: `height` rows of `width` RGB pixels.
    pub fn new(width: u32, height: u32, rgb: Vec<u8>) -> Self {
        Self { width, height, rgb }
    }
}

#[pymethods]
impl Picture {
    /// Width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.height
    }

    /// The numpy array interface: the pixels in place, read-only.
    #[getter]
    fn __array_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        array_interface(py, (self.height as usize, self.width as usize, 3), "|u1", self.rgb.as_ptr())
    }

    /// Writes the picture as a PNG file.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
            return Err(PyValueError::new_err(format!("{}: a picture is written as PNG; the name must end in .png", path.display())));
        }
        luxel::film::write_png_rgb8(&path, self.width, self.height, &self.rgb).map_err(|e| PyOSError::new_err(e.to_string()))
    }

    /// PNG bytes, for Jupyter.
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let png = encode_png(self.width, self.height, &self.rgb).map_err(PyValueError::new_err)?;
        Ok(PyBytes::new(py, &png))
    }

    fn __repr__(&self) -> String {
        format!("<luxel.Picture {}×{}>", self.width, self.height)
    }
}
