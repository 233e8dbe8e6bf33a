//! The CIE 1931 2° standard observer and the illuminants Luxel tabulates,
//! interpolated linearly, and the matrices between XYZ and linear sRGB.

pub use super::cie_tables::{LAMBDA_MAX, LAMBDA_MIN};

use super::cie_tables::{D65, F2, SRGB_TO_XYZ, X_BAR, Y_BAR, Z_BAR};
use crate::color::Color;
use crate::math::Vec3;

/// `∫ ȳ(λ) dλ` over 360–830 nm (the tables' sum at 1 nm): what a spectrum's
/// integral against ȳ is divided by, so that a flat spectrum of 1 has Y = 1.
pub const Y_INTEGRAL: f64 = 106.856_915;

/// Linear interpolation in a table of samples at `LAMBDA_MIN + i·step`
/// (0 outside it).
#[inline]
fn lerp(table: &[f32], step: f64, lambda: f64) -> f64 {
    let x = (lambda - LAMBDA_MIN) / step;
    if !(x >= 0.0) || x > (table.len() - 1) as f64 {
        return 0.0;
    }
    let i = (x as usize).min(table.len() - 2);
    let f = x - i as f64;
    f64::from(table[i]) * (1.0 - f) + f64::from(table[i + 1]) * f
}

/// `(x̄, ȳ, z̄, D65)` at every nanometre from 360 to 830 nm, D65 interpolated
/// from its 5 nm table and scaled to luminance 1: what a spectral path looks
/// up at each of its wavelengths, one row lerped for all four.
static OBSERVER: [[f64; 4]; 471] = observer_table();

const fn observer_table() -> [[f64; 4]; 471] {
    let mut t = [[0.0; 4]; 471];
    let mut i = 0;
    while i < 471 {
        let k = if i / 5 < 93 { i / 5 } else { 93 };
        let f = (i - 5 * k) as f64 / 5.0;
        let d65 = (D65[k] as f64 * (1.0 - f) + D65[k + 1] as f64 * f) * D65_SCALE;
        t[i] = [X_BAR[i] as f64, Y_BAR[i] as f64, Z_BAR[i] as f64, d65];
        i += 1;
    }
    t
}

/// `(x̄, ȳ, z̄, D65)` at `lambda` nm (0 outside 360–830), linearly
/// interpolated. Branch-free, so that a path's four wavelengths run in lanes.
#[inline(always)]
#[must_use]
pub fn observer(lambda: f64) -> [f64; 4] {
    let x = lambda - LAMBDA_MIN;
    let inside = (0.0..=470.0).contains(&x);
    let x = if inside { x } else { 0.0 };
    // (Through `i32`: SIMD units convert doubles to 32-bit integers only.)
    let k = (x as i32).min(469);
    let (a, b, f) = (&OBSERVER[k as usize], &OBSERVER[k as usize + 1], x - f64::from(k));
    let mut v = [0.0; 4];
    for c in 0..4 {
        v[c] = if inside { a[c] * (1.0 - f) + b[c] * f } else { 0.0 };
    }
    v
}

/// The colour-matching functions `(x̄, ȳ, z̄)` at `lambda` nm (0 outside 360–830).
#[inline(always)]
#[must_use]
pub fn xyz_bar(lambda: f64) -> Vec3 {
    let v = observer(lambda);
    Vec3::new(v[0], v[1], v[2])
}

/// The D65 illuminant at `lambda` nm, scaled so that its luminance is 1
/// (`∫ D65 ȳ dλ = Y_INTEGRAL`).
#[inline(always)]
#[must_use]
pub fn d65(lambda: f64) -> f64 {
    observer(lambda)[3]
}

/// The F2 (cool white fluorescent) illuminant at `lambda` nm, relative
/// (as the CIE tabulates it; [`super::Spectrum`] normalises it).
#[inline]
#[must_use]
pub fn f2(lambda: f64) -> f64 {
    lerp(&F2, 5.0, lambda)
}

/// `Y_INTEGRAL / ∫ D65 ȳ dλ` for the tabulated D65 (100 at 560 nm):
/// `∫ D65 ȳ dλ` is 10 567.08 at 1 nm steps (test `d65_has_luminance_one`).
const D65_SCALE: f64 = Y_INTEGRAL / 10_567.077;

/// CIE XYZ to linear sRGB (IEC 61966-2-1, D65 white).
#[inline(always)]
#[must_use]
pub fn xyz_to_srgb(xyz: Vec3) -> Color {
    Color::new(
        3.240_454_2 * xyz.x - 1.537_138_5 * xyz.y - 0.498_531_4 * xyz.z,
        -0.969_266_0 * xyz.x + 1.876_010_8 * xyz.y + 0.041_556_0 * xyz.z,
        0.055_643_4 * xyz.x - 0.204_025_9 * xyz.y + 1.057_225_2 * xyz.z,
    )
}

/// Linear sRGB to CIE XYZ: the inverse of [`xyz_to_srgb`].
#[inline]
#[must_use]
pub fn srgb_to_xyz(c: Color) -> Vec3 {
    let row = |r: [f64; 3]| r[0] * c.x + r[1] * c.y + r[2] * c.z;
    Vec3::new(row(SRGB_TO_XYZ[0]), row(SRGB_TO_XYZ[1]), row(SRGB_TO_XYZ[2]))
}

/// The XYZ of a spectral distribution `s(λ)`, by the trapezoid rule at every
/// nanometre, divided by [`Y_INTEGRAL`].
#[must_use]
pub fn spectrum_to_xyz(s: impl Fn(f64) -> f64) -> Vec3 {
    let mut xyz = Vec3::ZERO;
    for i in 0..=470 {
        let lambda = LAMBDA_MIN + f64::from(i);
        let w = if i == 0 || i == 470 { 0.5 } else { 1.0 };
        xyz += xyz_bar(lambda) * (s(lambda) * w);
    }
    xyz / Y_INTEGRAL
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_y_integral_is_the_tables() {
        let y = spectrum_to_xyz(|_| 1.0).y * Y_INTEGRAL;
        assert!((y - Y_INTEGRAL).abs() < 1e-3, "{y}");
    }

    #[test]
    fn d65_has_luminance_one_and_is_srgb_white() {
        let xyz = spectrum_to_xyz(d65);
        assert!((xyz.y - 1.0).abs() < 1e-6, "{xyz}");
        // Its chromaticity is D65's (0.3127, 0.3290), so sRGB white.
        let s = xyz.x + xyz.y + xyz.z;
        assert!((xyz.x / s - 0.3127).abs() < 2e-4 && (xyz.y / s - 0.3290).abs() < 2e-4, "{}", xyz / s);
        let rgb = xyz_to_srgb(xyz);
        assert!((rgb - Color::ONE).abs().max_element() < 2e-3, "{rgb}");
    }

    #[test]
    fn the_matrices_are_inverse() {
        for c in [Color::new(1.0, 0.0, 0.0), Color::new(0.2, 0.5, 0.9), Color::ONE] {
            assert!((xyz_to_srgb(srgb_to_xyz(c)) - c).abs().max_element() < 1e-6);
        }
        // sRGB's luminance row is Rec. 709's, as `color::luminance` uses.
        assert!((srgb_to_xyz(Color::new(1.0, 0.0, 0.0)).y - 0.2126).abs() < 1e-4);
    }

    #[test]
    fn the_observer_peaks_where_it_should() {
        assert!((xyz_bar(555.0).y - 1.0).abs() < 1e-6);
        assert_eq!(xyz_bar(300.0), Vec3::ZERO);
        assert_eq!(xyz_bar(900.0), Vec3::ZERO);
        assert!((xyz_bar(555.5).y - 0.5 * (xyz_bar(555.0).y + xyz_bar(556.0).y)).abs() < 1e-9);
    }
}
