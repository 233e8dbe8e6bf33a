//! Image files: PNG (8-bit sRGB), OpenEXR (linear half or float) and PFM
//! (linear float, rows bottom to top as the format defines).
//!
//! A file appears only when it is complete: the image is written to a
//! temporary file beside the target and renamed over it.

use super::{Film, Tonemap};
use crate::color::linear_to_srgb;
use std::path::{Path, PathBuf};

/// The file formats Luxel writes, chosen by the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// `.png`: exposure, tone map and sRGB encoding, 8 bits per channel.
    Png,
    /// `.exr`: linear values as computed.
    Exr,
    /// `.pfm`: linear 32-bit floats, bottom row first.
    Pfm,
}

impl ImageFormat {
    /// The format for a path's extension (case-insensitive), if supported.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(Self::Png),
            "exr" => Some(Self::Exr),
            "pfm" => Some(Self::Pfm),
            _ => None,
        }
    }
}

/// Precision of EXR channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExrPrecision {
    /// 16-bit half floats.
    Half,
    /// 32-bit floats.
    #[default]
    Float,
}

/// How film values become file values.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct OutputOptions {
    /// Exposure in stops (PNG only): values are scaled by `2^exposure`.
    pub exposure: f64,
    /// Tone map (PNG only).
    pub tonemap: Tonemap,
    /// EXR channel precision.
    pub exr_precision: ExrPrecision,
    /// PNG holds the linear values, `round(clamp(x)·255)`, as an OpenGL
    /// framebuffer without sRGB conversion does (the exact-GLSL mode).
    pub linear_png: bool,
    /// EXR holds CIE 1931 XYZ (channels `X`, `Y`, `Z`) instead of linear sRGB.
    pub exr_xyz: bool,
}

/// Writing an image failed.
#[derive(Debug)]
pub enum OutputError {
    /// The extension names no supported format.
    UnknownFormat(PathBuf),
    /// The file could not be written.
    Io(PathBuf, String),
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutputError::UnknownFormat(p) => write!(
                f,
                "{}: unknown image format; the output name must end in .png, .exr or .pfm",
                p.display()
            ),
            OutputError::Io(p, e) => write!(f, "{}: cannot write: {e}", p.display()),
        }
    }
}

impl std::error::Error for OutputError {}

/// The 8-bit sRGB bytes (RGB, top row first) that PNG output holds.
#[must_use]
pub fn to_srgb8(film: &Film, options: &OutputOptions) -> Vec<u8> {
    let scale = options.exposure.exp2();
    film.pixels()
        .iter()
        .flat_map(|px| {
            px.map(|c| {
                let v = options.tonemap.apply(f64::from(c) * scale);
                if options.linear_png {
                    // In f32, as the GL conversion.
                    ((v as f32).clamp(0.0, 1.0) * 255.0).round_ties_even() as u8
                } else {
                    encode8(v)
                }
            })
        })
        .collect()
}

/// A display value in [0, 1] to its 8-bit sRGB code (ties to even, as GL).
#[inline]
fn encode8(v: f64) -> u8 {
    (linear_to_srgb(v) * 255.0).round_ties_even().clamp(0.0, 255.0) as u8
}

/// Writes `film` to `path` in the format its extension names.
///
/// # Errors
/// [`OutputError`] for an unknown extension or an I/O failure; no file is
/// left at `path` (nor a temporary one beside it) in either case.
pub fn write_image(film: &Film, path: &Path, options: &OutputOptions) -> Result<(), OutputError> {
    let format = ImageFormat::from_path(path).ok_or_else(|| OutputError::UnknownFormat(path.into()))?;
    write_atomically(path, |tmp| std::fs::write(tmp, encode(film, format, options)?).map_err(|e| e.to_string()))
}

/// The bytes of `film` as a file of `format` holds them, exactly what
/// [`write_image`] writes.
///
/// # Errors
/// The encoder's message.
pub fn encode(film: &Film, format: ImageFormat, options: &OutputOptions) -> Result<Vec<u8>, String> {
    match format {
        ImageFormat::Png => encode_png(film.width(), film.height(), &to_srgb8(film, options)),
        ImageFormat::Exr => encode_exr(film, options.exr_precision, options.exr_xyz),
        ImageFormat::Pfm => Ok(encode_pfm(film)),
    }
}

/// Runs `write` on a temporary file beside `path`, then renames it to
/// `path`; on any failure the temporary file is removed and `path` is
/// untouched.
///
/// # Errors
/// [`OutputError::Io`] with the writer's or the rename's message.
pub fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), OutputError> {
    let tmp = temporary_name(path);
    write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string())).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        OutputError::Io(path.into(), e)
    })
}

/// Writes 8-bit RGB pixels (top row first) as a PNG file, atomically.
///
/// # Errors
/// [`OutputError::Io`] when the file cannot be written.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), OutputError> {
    write_atomically(path, |tmp| std::fs::write(tmp, encode_png(width, height, rgb)?).map_err(|e| e.to_string()))
}

/// 8-bit RGB pixels (top row first) as PNG bytes.
///
/// # Errors
/// The encoder's message.
pub fn encode_png(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, String> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out).write_image(rgb, width, height, image::ExtendedColorType::Rgb8).map_err(|e| e.to_string())?;
    Ok(out)
}

/// `dir/.name.luxel-<pid>.tmp`, beside the target so the rename is atomic.
fn temporary_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.luxel-{}.tmp", std::process::id()))
}

fn encode_exr(film: &Film, precision: ExrPrecision, xyz: bool) -> Result<Vec<u8>, String> {
    use exr::prelude::{f16, Image, SpecificChannels, Vec2, WritableImage};
    let (w, h) = (film.width() as usize, film.height() as usize);
    let px = film.pixels();
    let mut out = std::io::Cursor::new(Vec::new());
    // The pixel's three channels: linear sRGB, or the same colour as XYZ.
    let value = |p: Vec2<usize>| {
        let [r, g, b] = px[p.y() * w + p.x()];
        if !xyz {
            return (r, g, b);
        }
        let v = crate::spectrum::cie::srgb_to_xyz(crate::color::Color::new(f64::from(r), f64::from(g), f64::from(b)));
        (v.x as f32, v.y as f32, v.z as f32)
    };
    let names = if xyz { ["X", "Y", "Z"] } else { ["R", "G", "B"] };
    let result = match precision {
        ExrPrecision::Float => Image::from_channels(Vec2(w, h), SpecificChannels::build().with_channel(names[0]).with_channel(names[1]).with_channel(names[2]).with_pixel_fn(value))
            .write()
            .to_buffered(&mut out),
        ExrPrecision::Half => Image::from_channels(
            Vec2(w, h),
            SpecificChannels::build().with_channel(names[0]).with_channel(names[1]).with_channel(names[2]).with_pixel_fn(|p: Vec2<usize>| {
                let (a, b, c) = value(p);
                (f16::from_f32(a), f16::from_f32(b), f16::from_f32(c))
            }),
        )
        .write()
        .to_buffered(&mut out),
    };
    result.map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

fn encode_pfm(film: &Film) -> Vec<u8> {
    let (w, h) = (film.width() as usize, film.height() as usize);
    let mut bytes = format!("PF\n{w} {h}\n-1.0\n").into_bytes();
    bytes.reserve(w * h * 12);
    // PFM stores the bottom row first; "-1.0" declares little-endian floats.
    for row in film.pixels().chunks_exact(w).rev() {
        for px in row {
            for c in px {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    bytes
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb8_encoding() {
        let mut film = Film::new(4, 1).unwrap();
        let mid = crate::color::srgb_to_linear(128.0 / 255.0) as f32;
        film.pixels_mut().copy_from_slice(&[[0.0; 3], [1.0; 3], [mid; 3], [2.0; 3]]);
        let bytes = to_srgb8(&film, &OutputOptions::default());
        assert_eq!(&bytes[0..3], &[0, 0, 0]);
        assert_eq!(&bytes[3..6], &[255, 255, 255]);
        assert_eq!(bytes[6], 128); // linear 0.216 is sRGB code 128
        assert_eq!(bytes[9], 255); // clamped
        // One stop down halves the linear value.
        let dark = to_srgb8(&film, &OutputOptions { exposure: -1.0, ..Default::default() });
        assert_eq!(dark[9], 255);
        assert_eq!(dark[3], encode8(0.5));
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(ImageFormat::from_path(Path::new("a/b.PNG")), Some(ImageFormat::Png));
        assert_eq!(ImageFormat::from_path(Path::new("x.exr")), Some(ImageFormat::Exr));
        assert_eq!(ImageFormat::from_path(Path::new("x.pfm")), Some(ImageFormat::Pfm));
        assert_eq!(ImageFormat::from_path(Path::new("x.jpg")), None);
        assert_eq!(ImageFormat::from_path(Path::new("x")), None);
    }
}
