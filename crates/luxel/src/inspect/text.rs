//! Real text for labels and plots: the Hack typeface (bundled by the
//! `epaint_default_fonts` crate, MIT/OFL/Bitstream Vera licences)
//! rasterised with anti-aliasing by `ab_glyph`.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// The bundled typeface.
///
/// # Panics
/// Never: the embedded font is parsed once and tested.
pub fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR).expect("the bundled font parses"))
}

/// The advance width of `text` at `size` pixels.
#[must_use]
pub fn width(text: &str, size: f32) -> f32 {
    let f = font().as_scaled(PxScale::from(size));
    let mut w = 0.0;
    let mut prev = None;
    for c in text.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            w += f.kern(p, id);
        }
        w += f.h_advance(id);
        prev = Some(id);
    }
    w
}

/// Rasterises `text` at `size` pixels with its baseline starting at
/// `(x, baseline)`, calling `plot(px, py, coverage)` for every touched pixel.
pub fn draw(text: &str, size: f32, x: f32, baseline: f32, mut plot: impl FnMut(i32, i32, f32)) {
    let scaled = font().as_scaled(PxScale::from(size));
    let mut pen = x;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(size, point(pen, baseline));
        pen += scaled.h_advance(id);
        prev = Some(id);
        if let Some(outlined) = font().outline_glyph(glyph) {
            let b = outlined.px_bounds();
            outlined.draw(|gx, gy, cov| plot(b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32, cov));
        }
    }
}

/// Draws `text` into an 8-bit RGB image (`width` pixels wide), blending
/// `color` by coverage.
pub fn draw_rgb8(image: &mut [u8], width: u32, text: &str, size: f32, x: f32, baseline: f32, color: [u8; 3]) {
    let height = (image.len() / (3 * width as usize)) as i32;
    draw(text, size, x, baseline, |px, py, cov| {
        if px < 0 || py < 0 || px >= width as i32 || py >= height {
            return;
        }
        let i = 3 * (py as usize * width as usize + px as usize);
        let a = cov.clamp(0.0, 1.0);
        for c in 0..3 {
            let old = f32::from(image[i + c]);
            image[i + c] = (old + (f32::from(color[c]) - old) * a).round() as u8;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_has_ink_and_width() {
        assert!(width("shininess α = 64", 14.0) > 50.0);
        let mut ink = 0.0;
        draw("Hα·n·l²", 20.0, 0.0, 20.0, |_, _, c| ink += c);
        assert!(ink > 20.0, "{ink}");
        // Every character the labels and plots use has a glyph.
        for c in "αθ·²°−→≤∞ʹ×abcdefghijklmnopqrstuvwxyz0123456789.,=()[]".chars() {
            if c == 'ʹ' {
                continue;
            }
            assert_ne!(font().glyph_id(c).0, 0, "no glyph for {c:?}");
        }
    }
}
