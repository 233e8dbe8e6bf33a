//! Wavelength λ: spectral rendering as the rendering equation writes it.
//!
//! The `path` integrator carries its values in one of two [`Basis`]es:
//! three linear-sRGB channels ([`Rgb`], the default), or four wavelengths
//! per path ([`SampledWavelengths`], `[render] spectral = true`): the hero
//! wavelength and three more spaced evenly from it (Wilkie et al. 2014),
//! each with its own density, over 360–830 nm. A spectral sample becomes
//! CIE 1931 XYZ (`cie`) and then linear sRGB.
//!
//! | concept | module |
//! |---|---|
//! | the CIE 1931 2° observer, D65, F2, XYZ ↔ linear sRGB | [`cie`] |
//! | Planck's law | [`blackbody`] |
//! | RGB → smooth spectra: the sigmoid polynomial of Jakob & Hanika (2019), fitted by Luxel's own Gauss–Newton solver in the build | [`sigmoid`], [`rgb_table`] |
//! | sampling wavelengths, the spectral sample to XYZ and RGB | [`wavelengths`] |
//! | the spectra a light can name: `temperature`, `"D65"`, `"A"`, `"F2"`, tables | [`named`] |
//! | dispersion: the index of refraction as a function of λ (Cauchy, Sellmeier, BK7) | [`dispersion`] |
//!
//! RGB inputs are upsampled as Mitsuba 3 and pbrt-v4 do: reflectances
//! (material colours, textures) to the smooth spectrum whose colour under
//! D65 is theirs, and light colours to such a spectrum scaled and
//! multiplied by D65, so white light is D65 and a spectral render of an
//! RGB scene stays close to its RGB render.

pub mod blackbody;
pub mod cie;
mod cie_tables;
pub mod dispersion;
pub mod named;
pub mod rgb_table;
pub mod sigmoid;
pub mod wavelengths;

pub use dispersion::Dispersion;
pub use named::Spectrum;
pub use wavelengths::{Albedo, Illuminant, SampledWavelengths};

use crate::color::{luminance, Color};
use glam::DVec4;
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Sub};

/// Four values of a spectral distribution, at a path's four wavelengths.
pub type SampledSpectrum = DVec4;

/// The values a path carries per channel: linear RGB ([`Color`]) or a
/// [`SampledSpectrum`]. Everything the BSDFs and the path integrator do
/// to a colour, channel by channel.
pub trait Channels:
    Copy
    + PartialEq
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + MulAssign
    + MulAssign<f64>
    + DivAssign<f64>
{
    /// 0 in every channel.
    const ZERO: Self;
    /// 1 in every channel.
    const ONE: Self;
    /// `v` in every channel.
    fn splat(v: f64) -> Self;
    /// The largest channel.
    fn max_element(self) -> f64;
    /// Whether no channel is NaN or infinite.
    fn is_finite(self) -> bool;
    /// How much the value weighs when lobes are chosen by it: luminance
    /// for RGB (so RGB renders are what they were), the mean for spectra.
    fn weight(self) -> f64;
    /// Each channel clamped to [0, 1].
    fn clamp01(self) -> Self;
    /// `f` applied channel by channel to `self` and `other`.
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self;
}

impl Channels for Color {
    const ZERO: Self = Color::ZERO;
    const ONE: Self = Color::ONE;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Color::splat(v)
    }
    #[inline(always)]
    fn max_element(self) -> f64 {
        Color::max_element(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        Color::is_finite(self)
    }
    #[inline(always)]
    fn weight(self) -> f64 {
        luminance(self)
    }
    #[inline(always)]
    fn clamp01(self) -> Self {
        self.clamp(Color::ZERO, Color::ONE)
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Color::new(f(self.x, o.x), f(self.y, o.y), f(self.z, o.z))
    }
}

impl Channels for SampledSpectrum {
    const ZERO: Self = DVec4::ZERO;
    const ONE: Self = DVec4::ONE;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        DVec4::splat(v)
    }
    #[inline(always)]
    fn max_element(self) -> f64 {
        DVec4::max_element(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        DVec4::is_finite(self)
    }
    #[inline(always)]
    fn weight(self) -> f64 {
        self.element_sum() * 0.25
    }
    #[inline(always)]
    fn clamp01(self) -> Self {
        self.clamp(DVec4::ZERO, DVec4::ONE)
    }
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        DVec4::new(f(self.x, o.x), f(self.y, o.y), f(self.z, o.z), f(self.w, o.w))
    }
}

/// What a path's values are samples of, and how the scene's RGB inputs
/// become them: the three sRGB primaries ([`Rgb`]) or four wavelengths
/// ([`SampledWavelengths`]).
pub trait Basis {
    /// The values the path carries.
    type Value: Channels;
    /// A reflectance (a material colour or texel, each channel in [0, 1]).
    fn reflectance(&self, rgb: Color) -> Self::Value;
    /// Emitted light given in RGB (emission, an environment, a light's colour).
    fn illuminant(&self, rgb: Color) -> Self::Value;
    /// A named or tabulated spectrum (normalised to luminance 1) times `scale`.
    fn spectrum(&self, s: &Spectrum, scale: f64) -> Self::Value;
    /// The index of refraction `ior` (`dispersion` where it varies with λ:
    /// at the hero wavelength).
    fn ior(&self, ior: f64, dispersion: Option<&Dispersion>) -> f64;
    /// The value once only the hero wavelength goes on (after a
    /// dispersive refraction): the others dropped, the hero's share
    /// counted for all of them. RGB: unchanged.
    fn hero_only(&self, v: Self::Value) -> Self::Value;
}

/// The RGB basis: values are linear sRGB, inputs are taken as they are.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rgb;

impl Basis for Rgb {
    type Value = Color;
    #[inline(always)]
    fn reflectance(&self, rgb: Color) -> Color {
        rgb
    }
    #[inline(always)]
    fn illuminant(&self, rgb: Color) -> Color {
        rgb
    }
    #[inline]
    fn spectrum(&self, s: &Spectrum, scale: f64) -> Color {
        s.rgb() * scale
    }
    #[inline(always)]
    fn ior(&self, ior: f64, _: Option<&Dispersion>) -> f64 {
        ior
    }
    #[inline(always)]
    fn hero_only(&self, v: Color) -> Color {
        v
    }
}
