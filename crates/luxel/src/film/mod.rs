//! The film: linear radiance per pixel, and how it becomes an image file.
//!
//! Pixels accumulate in linear floating point. PNG output applies exposure,
//! a tone map and the sRGB encoding; EXR and PFM hold the linear values as
//! computed.

mod compare;
mod filter;
mod output;
mod tonemap;

pub use compare::{check_size, compare, Comparison};
pub use filter::PixelFilter;
pub use output::{encode, encode_png, to_srgb8, write_atomically, write_image, write_png_rgb8, ExrPrecision, ImageFormat, OutputError, OutputOptions};
pub use tonemap::Tonemap;

use crate::color::Color;

/// A width × height grid of linear RGB pixels, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    width: u32,
    height: u32,
    pixels: Vec<[f32; 3]>,
}

/// The film could not be allocated.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FilmAllocError {
    /// Bytes requested.
    pub bytes: u64,
}

impl std::fmt::Display for FilmAllocError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot allocate {} MiB for the image", self.bytes >> 20)
    }
}

impl std::error::Error for FilmAllocError {}

impl Film {
    /// A black film, or an error where the memory cannot be had.
    ///
    /// # Errors
    /// [`FilmAllocError`] when the allocation fails.
    pub fn new(width: u32, height: u32) -> Result<Self, FilmAllocError> {
        let n = u64::from(width) * u64::from(height);
        let bytes = n * 12;
        let n = usize::try_from(n).map_err(|_| FilmAllocError { bytes })?;
        let mut pixels = Vec::new();
        pixels.try_reserve_exact(n).map_err(|_| FilmAllocError { bytes })?;
        pixels.resize(n, [0.0; 3]);
        Ok(Self { width, height, pixels })
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The linear value of pixel (x, y), (0, 0) top-left.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> Color {
        let [r, g, b] = self.pixels[(y as usize) * (self.width as usize) + x as usize];
        Color::new(f64::from(r), f64::from(g), f64::from(b))
    }

    /// All pixels, row-major from the top-left.
    #[must_use]
    pub fn pixels(&self) -> &[[f32; 3]] {
        &self.pixels
    }

    /// All pixels, mutably (one row is `width` consecutive entries).
    pub fn pixels_mut(&mut self) -> &mut [[f32; 3]] {
        &mut self.pixels
    }
}
