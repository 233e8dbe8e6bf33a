//! Image textures: PNG, JPEG (8 or 16 bits, sRGB-decoded for colour maps)
//! and OpenEXR (linear), sampled bilinearly with repeat or clamp wrapping.

use crate::color::{srgb_to_linear, Color};
use std::path::Path;

/// What happens outside [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    /// The image tiles.
    #[default]
    Repeat,
    /// The edge texels extend.
    Clamp,
}

/// A linear RGB image, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    texels: Vec<[f32; 3]>,
    /// Wrapping.
    pub wrap: Wrap,
}

impl ImageTexture {
    /// An image from linear texels (top row first).
    ///
    /// # Panics
    /// If `texels` does not hold `width × height` entries.
    #[must_use]
    pub fn new(width: u32, height: u32, texels: Vec<[f32; 3]>, wrap: Wrap) -> Self {
        assert_eq!(texels.len(), width as usize * height as usize);
        Self { width, height, texels, wrap }
    }

    /// Reads an image file; `srgb` decodes 8/16-bit colour from sRGB.
    ///
    /// # Errors
    /// What went wrong, as a sentence.
    pub fn load(path: &Path, srgb: bool, wrap: Wrap) -> Result<Self, String> {
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read the image: {e}"))?;
        Self::from_file(path, &bytes, srgb, wrap)
    }

    /// Decodes the bytes of the image file at `path` (EXR by its
    /// extension, else PNG, JPEG or HDR by their content).
    ///
    /// # Errors
    /// What went wrong, as a sentence.
    pub fn from_file(path: &Path, bytes: &[u8], srgb: bool, wrap: Wrap) -> Result<Self, String> {
        let is_exr = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
        if is_exr { Self::decode_exr(bytes, wrap) } else { Self::decode(bytes, srgb, wrap) }
    }

    /// Decodes OpenEXR bytes (the first RGBA layer, linear). An image
    /// larger than [`MAX_TEXELS`](crate::textures::MAX_TEXELS) is refused before its pixels are allocated.
    ///
    /// # Errors
    /// What went wrong, as a sentence.
    pub fn decode_exr(bytes: &[u8], wrap: Wrap) -> Result<Self, String> {
        use exr::prelude::*;
        let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false).map_err(|e| format!("cannot read the EXR image: {e}"))?;
        for h in &meta.headers {
            check_size(h.layer_size.width() as u64, h.layer_size.height() as u64)?;
        }
        let img = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgba_channels(
                |res, _: &RgbaChannels| (res.width(), vec![[0f32; 3]; res.width() * res.height()]),
                |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| px[pos.y() * *w + pos.x()] = [r, g, b],
            )
            .first_valid_layer()
            .all_attributes()
            // On the caller's thread: no decoder jobs left running on a pool
            // of the exr crate's own (LeakSanitizer saw one at a fuzz run's end).
            .non_parallel()
            .from_buffered(std::io::Cursor::new(bytes))
            .map_err(|e| format!("cannot read the EXR image: {e}"))?;
        let size = img.layer_data.size;
        Ok(Self::new(size.width() as u32, size.height() as u32, img.layer_data.channel_data.pixels.1, wrap))
    }

    /// The texels, top row first.
    #[must_use]
    pub fn texels(&self) -> &[[f32; 3]] {
        &self.texels
    }

    /// Decodes PNG, JPEG or Radiance HDR bytes (the `image` crate's own
    /// limits bound the decoding; [`MAX_TEXELS`](crate::textures::MAX_TEXELS) the texels).
    ///
    /// # Errors
    /// What went wrong, as a sentence.
    pub fn decode(bytes: &[u8], srgb: bool, wrap: Wrap) -> Result<Self, String> {
        let fail = |e: image::ImageError| format!("cannot decode the image: {e}");
        let reader = || image::ImageReader::new(std::io::Cursor::new(bytes)).with_guessed_format().map_err(|e| format!("cannot decode the image: {e}"));
        // The size from the header first: nothing is decoded for an image too large.
        let (w, h) = reader()?.into_dimensions().map_err(fail)?;
        check_size(u64::from(w), u64::from(h))?;
        let mut reader = reader()?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(w);
        limits.max_image_height = Some(h);
        // At most 16 bytes a texel (four 32-bit channels) while decoding.
        limits.max_alloc = Some(MAX_TEXELS * 16);
        reader.limits(limits);
        let img = reader.decode().map_err(fail)?;
        let rgb = img.to_rgb32f();
        let (w, h) = rgb.dimensions();
        let texels = rgb
            .pixels()
            .map(|p| p.0.map(|c| if srgb { srgb_to_linear(f64::from(c)) as f32 } else { c }))
            .collect();
        Ok(Self::new(w, h, texels, wrap))
    }

    /// Texel (`x`, `y`), row 0 at the top, wrapped or clamped as the
    /// texture says.
    pub(crate) fn texel(&self, x: i64, y: i64) -> Color {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let (x, y) = match self.wrap {
            Wrap::Repeat => (x.rem_euclid(w), y.rem_euclid(h)),
            Wrap::Clamp => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
        };
        let [r, g, b] = self.texels[(y * w + x) as usize];
        Color::new(r.into(), g.into(), b.into())
    }

    /// The texel containing `uv` (no filtering).
    #[must_use]
    pub fn nearest(&self, uv: [f64; 2]) -> Color {
        let x = (uv[0] * f64::from(self.width)).floor();
        let y = ((1.0 - uv[1]) * f64::from(self.height)).floor();
        if !(x.is_finite() && y.is_finite()) {
            return Color::ZERO;
        }
        self.texel(x as i64, y as i64)
    }

    /// Bilinear lookup at `uv`, `(0, 0)` the bottom-left corner; texel
    /// centres sit at `((i + ½)/w, 1 − (j + ½)/h)` and return their texel exactly.
    #[must_use]
    pub fn eval(&self, uv: [f64; 2]) -> Color {
        let x = uv[0] * f64::from(self.width) - 0.5;
        let y = (1.0 - uv[1]) * f64::from(self.height) - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return Color::ZERO;
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0) * (1.0 - fx) + self.texel(x0 + 1, y0) * fx;
        let bottom = self.texel(x0, y0 + 1) * (1.0 - fx) + self.texel(x0 + 1, y0 + 1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// The most texels an image may have (8192 × 8192): a file that claims
/// more is refused before its texels are allocated.
pub const MAX_TEXELS: u64 = 1 << 26;

fn check_size(w: u64, h: u64) -> Result<(), String> {
    if w * h > MAX_TEXELS {
        return Err(format!("the image is {w}×{h} texels; Luxel reads images of at most {MAX_TEXELS} texels (8192×8192)"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exr_that_claims_a_huge_image_is_refused_before_allocation() {
        // A real 1×1 EXR whose data window is then made 100000 × 100000.
        let dir = std::env::temp_dir().join(format!("luxel-exr-claim-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("one.exr");
        let film = crate::film::Film::new(1, 1).unwrap();
        crate::film::write_image(&film, &path, &crate::film::OutputOptions::default()).unwrap();
        let mut bytes = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        assert!(ImageTexture::decode_exr(&bytes, Wrap::Clamp).is_ok());
        for name in [&b"dataWindow\0box2i\0"[..], &b"displayWindow\0box2i\0"[..]] {
            let at = bytes.windows(name.len()).position(|w| w == name).expect("a box2i attribute") + name.len() + 4;
            bytes[at + 8..at + 12].copy_from_slice(&99_999i32.to_le_bytes());
            bytes[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
        }
        let e = ImageTexture::decode_exr(&bytes, Wrap::Clamp).expect_err("refused");
        assert!(e.contains("100000×100000 texels"), "{e}");
    }

    #[test]
    fn texel_centres_are_exact_and_wrapping_works() {
        let t = ImageTexture::new(2, 2, vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0]], Wrap::Repeat);
        // Top-left texel is at u = 0.25, v = 0.75.
        assert_eq!(t.eval([0.25, 0.75]), Color::new(1.0, 0.0, 0.0));
        assert_eq!(t.eval([0.75, 0.25]), Color::ONE);
        assert_eq!(t.eval([1.25, 0.75]), Color::new(1.0, 0.0, 0.0));
        // Halfway between the two top texels.
        assert!((t.eval([0.5, 0.75]) - Color::new(0.5, 0.5, 0.0)).length() < 1e-12);
        let c = ImageTexture { wrap: Wrap::Clamp, ..t };
        assert_eq!(c.eval([-3.0, 0.75]), Color::new(1.0, 0.0, 0.0));
    }
}
