//! The spectra a light can be given instead of an RGB colour: a black
//! body's (`temperature = 6500`), a CIE illuminant's (`spectrum = "D65"`,
//! `"A"`, `"F2"`), or a table (`spectrum = [[λ, value], …]`). Each is
//! normalised to luminance 1, so `intensity` means what it means for a
//! white RGB light, and has the linear sRGB colour an RGB render uses.

use super::cie::{self, d65, f2, spectrum_to_xyz, xyz_to_srgb};
use super::SampledSpectrum;
use crate::color::Color;

/// Which distribution a [`Spectrum`] is.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Planck's law at this many kelvin.
    Blackbody(f64),
    /// CIE D65 (daylight, 6504 K).
    D65,
    /// CIE illuminant A (incandescent, 2856 K), by its defining formula.
    A,
    /// CIE F2 (cool white fluorescent).
    F2,
    /// Samples `(λ nm, value)` in increasing λ, linear between them, 0 outside.
    Tabulated(Vec<(f64, f64)>),
}

/// A spectral distribution normalised to luminance 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    distribution: Distribution,
    /// What the distribution is multiplied by for luminance 1.
    scale: f64,
    /// Its colour in linear sRGB (luminance 1).
    rgb: Color,
}

impl Distribution {
    /// The scene file's name of a named spectrum.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "D65" => Distribution::D65,
            "A" => Distribution::A,
            "F2" => Distribution::F2,
            _ => return None,
        })
    }

    /// The names [`Distribution::named`] knows.
    pub const NAMES: [&'static str; 3] = ["D65", "A", "F2"];

    /// The unnormalised value at `lambda` nm.
    #[inline]
    fn eval(&self, lambda: f64) -> f64 {
        match self {
            Distribution::Blackbody(t) => super::blackbody::planck(lambda, *t),
            Distribution::D65 => d65(lambda),
            Distribution::A => {
                // CIE 015: S_A(λ) = 100 (560/λ)⁵ (e^(c₂/(2848·560)) − 1) / (e^(c₂/(2848 λ)) − 1), c₂ = 1.435 × 10⁷ nm·K.
                let c: f64 = 1.435e7 / 2848.0;
                100.0 * (560.0 / lambda).powi(5) * (c / 560.0).exp_m1() / (c / lambda).exp_m1()
            }
            Distribution::F2 => f2(lambda),
            Distribution::Tabulated(t) => tabulated(t, lambda),
        }
    }
}

/// Linear interpolation in `(λ, value)` samples, 0 outside them.
fn tabulated(t: &[(f64, f64)], lambda: f64) -> f64 {
    let i = t.partition_point(|&(l, _)| l <= lambda);
    if i == 0 || i == t.len() && t[i - 1].0 < lambda {
        return 0.0;
    }
    if i == t.len() {
        return t[i - 1].1;
    }
    let ((l0, v0), (l1, v1)) = (t[i - 1], t[i]);
    v0 + (v1 - v0) * (lambda - l0) / (l1 - l0)
}

impl Spectrum {
    /// `distribution` normalised to luminance 1, or `None` where it gives no
    /// visible light (a black body at 0 K, a table outside 360–830 nm).
    #[must_use]
    pub fn new(distribution: Distribution) -> Option<Self> {
        let xyz = spectrum_to_xyz(|l| distribution.eval(l));
        if !(xyz.y > 0.0) || !xyz.is_finite() {
            return None;
        }
        let scale = 1.0 / xyz.y;
        Some(Self { rgb: xyz_to_srgb(xyz * scale), distribution, scale })
    }

    /// The distribution it normalises.
    #[must_use]
    pub fn distribution(&self) -> &Distribution {
        &self.distribution
    }

    /// The value at `lambda` nm.
    #[inline]
    #[must_use]
    pub fn eval(&self, lambda: f64) -> f64 {
        self.distribution.eval(lambda) * self.scale
    }

    /// The values at four wavelengths.
    #[inline]
    #[must_use]
    pub fn sample(&self, lambda: [f64; 4]) -> SampledSpectrum {
        SampledSpectrum::from_array(lambda.map(|l| self.eval(l)))
    }

    /// Its colour in linear sRGB (luminance 1; channels may be negative
    /// for colours outside sRGB's gamut).
    #[must_use]
    pub fn rgb(&self) -> Color {
        self.rgb
    }

    /// Its CIE XYZ (Y = 1).
    #[must_use]
    pub fn xyz(&self) -> crate::math::Vec3 {
        cie::srgb_to_xyz(self.rgb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_is_white_and_a_is_warm() {
        let d = Spectrum::new(Distribution::D65).unwrap();
        assert!((d.rgb() - Color::ONE).abs().max_element() < 3e-3, "{}", d.rgb());
        let a = Spectrum::new(Distribution::A).unwrap();
        // Illuminant A's chromaticity is (0.44757, 0.40745).
        let xyz = a.xyz();
        let s = xyz.x + xyz.y + xyz.z;
        assert!((xyz.x / s - 0.44757).abs() < 5e-4 && (xyz.y / s - 0.40745).abs() < 5e-4, "{}", xyz / s);
        assert!(a.rgb().x > a.rgb().y && a.rgb().y > a.rgb().z);
    }

    #[test]
    fn a_black_body_at_6504_k_is_near_d65() {
        let b = Spectrum::new(Distribution::Blackbody(6504.0)).unwrap();
        let xyz = b.xyz();
        let s = xyz.x + xyz.y + xyz.z;
        // Planckian 6504 K: (0.3135, 0.3237), off D65 below the locus.
        assert!((xyz.x / s - 0.3135).abs() < 1e-3 && (xyz.y / s - 0.3237).abs() < 1e-3, "{}", xyz / s);
        assert!((cie::spectrum_to_xyz(|l| b.eval(l)).y - 1.0).abs() < 1e-9);
    }

    #[test]
    fn tables_interpolate_and_vanish_outside() {
        let t = vec![(400.0, 1.0), (500.0, 3.0)];
        assert_eq!(tabulated(&t, 450.0), 2.0);
        assert_eq!(tabulated(&t, 400.0), 1.0);
        assert_eq!(tabulated(&t, 500.0), 3.0);
        assert_eq!(tabulated(&t, 399.0), 0.0);
        assert_eq!(tabulated(&t, 501.0), 0.0);
        assert!(Spectrum::new(Distribution::Tabulated(vec![(900.0, 1.0), (1000.0, 1.0)])).is_none());
        assert!(Spectrum::new(Distribution::Blackbody(0.0)).is_none());
    }
}
