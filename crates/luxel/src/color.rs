//! Colour: linear RGB with sRGB / Rec. 709 primaries, the sRGB transfer
//! function, `"#rrggbb"` parsing and luminance.
//!
//! Every colour inside Luxel is linear. Only PNG output is sRGB-encoded, and
//! only `"#rrggbb"` strings in scene files are sRGB-decoded.

use crate::math::Vec3;

/// A linear RGB triple (`x` = red, `y` = green, `z` = blue). Radiometric
/// quantities (radiance, intensity, reflectance) are all carried as `Color`.
pub type Color = Vec3;

/// The sRGB electro-optical transfer function: an encoded value in [0, 1]
/// to its linear value (IEC 61966-2-1).
#[inline]
#[must_use]
pub fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// The inverse of [`srgb_to_linear`]: a linear value in [0, 1] to its sRGB
/// encoding in [0, 1].
#[inline]
#[must_use]
pub fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Rec. 709 relative luminance `Y` of a linear colour.
#[inline]
#[must_use]
pub fn luminance(c: Color) -> f64 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// Parses `"#rrggbb"` (sRGB-encoded, as colour pickers give it) to a linear
/// colour. Returns `None` for anything else.
#[must_use]
pub fn parse_hex(s: &str) -> Option<Color> {
    let hex = s.strip_prefix('#')?;
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let channel = |i: usize| {
        let byte = u8::from_str_radix(&hex[i..i + 2], 16).ok()?;
        Some(srgb_to_linear(f64::from(byte) / 255.0))
    };
    Some(Color::new(channel(0)?, channel(2)?, channel(4)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trip_and_known_values() {
        for i in 0..=255 {
            let v = f64::from(i) / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(v)) - v).abs() < 1e-12);
        }
        // sRGB 0.5 is linear 0.21404 (the usual "middle grey" confusion).
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-6);
    }

    #[test]
    fn hex_colours() {
        assert_eq!(parse_hex("#ffffff"), Some(Color::ONE));
        assert_eq!(parse_hex("#000000"), Some(Color::ZERO));
        let c = parse_hex("#FF8000").unwrap();
        assert_eq!(c.x, 1.0);
        assert!((c.y - srgb_to_linear(128.0 / 255.0)).abs() < 1e-15);
        for bad in ["fff", "#fff", "#ggggggg", "#12345", "#1234567", "", "#é12345"] {
            assert_eq!(parse_hex(bad), None, "{bad}");
        }
    }

    #[test]
    fn luminance_of_white_is_one() {
        assert!((luminance(Color::ONE) - 1.0).abs() < 1e-12);
    }
}
