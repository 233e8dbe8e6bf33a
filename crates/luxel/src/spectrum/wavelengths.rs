//! A path's four wavelengths: sampled, and its spectral sample turned into
//! CIE XYZ and linear sRGB.
//!
//! The four are spread evenly in the sampling distribution from one number
//! `u` (the hero wavelength at `u`, the others at `u + ¼`, `u + ½`, `u + ¾`,
//! wrapped: Wilkie et al. 2014), so each is distributed alike and they
//! cover the visible range together. The distribution is
//! `p(λ) ∝ sech²(a (λ − μ))` on 360–830 nm with a = 0.0072 nm⁻¹,
//! μ = 538 nm (Radziszewski et al. 2009, as pbrt-v4 uses it), close to
//! the shape of the observer's sensitivity, so little of the budget is spent
//! where the eye sees nothing.

use super::cie::{observer, xyz_to_srgb, LAMBDA_MAX, LAMBDA_MIN, Y_INTEGRAL};
use super::{rgb_table, Basis, Dispersion, SampledSpectrum, Spectrum};
use crate::color::Color;
use crate::math::{ln_lanes, Vec3};

const A: f64 = 0.0072;
const MU: f64 = 538.0;

/// `tanh(a (λ − μ))` at 360 and 830 nm (test `the_ends_are_the_ranges`).
const ENDS: (f64, f64) = (-0.856_910_625_469_828, 0.970_591_346_940_269_8);

/// The wavelength at `u` in [0, 1) of the sampling distribution.
#[inline]
#[must_use]
pub fn sample_visible(u: f64) -> f64 {
    sample_with_pdf([u]).0[0]
}

/// [`sample_visible`] and its density in each lane: with
/// `y = tanh(a (λ − μ))`, the density `a sech² / (hi − lo)` is
/// `a (1 − y²) / (hi − lo)`, so only the inverse (one logarithm) is computed.
#[inline(always)]
fn sample_with_pdf<const N: usize>(u: [f64; N]) -> ([f64; N], [f64; N]) {
    // (Loops, not `map`: LLVM does not always inline an array's `map`.)
    let (lo, hi) = ENDS;
    let (mut lambda, mut pdf) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        let y = lo + u[i] * (hi - lo);
        lambda[i] = (1.0 + y) / (1.0 - y);
        pdf[i] = A * (1.0 - y * y) / (hi - lo);
    }
    let ln = ln_lanes(lambda);
    for i in 0..N {
        lambda[i] = (MU + 0.5 * ln[i] / A).clamp(LAMBDA_MIN, LAMBDA_MAX);
    }
    (lambda, pdf)
}

/// The density of [`sample_visible`] at `lambda` nm.
#[inline]
#[must_use]
pub fn visible_pdf(lambda: f64) -> f64 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let (lo, hi) = ENDS;
    let c = (A * (lambda - MU)).cosh();
    A / (c * c * (hi - lo))
}

/// The four wavelengths of a path, their densities, and D65 at each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths {
    /// nm; `lambda[0]` is the hero.
    pub lambda: [f64; 4],
    /// The density each was drawn with.
    pub pdf: [f64; 4],
    /// D65 (luminance 1) at each: what RGB light is multiplied by.
    d65: SampledSpectrum,
    /// Each as the sigmoid polynomials' variable `t = (λ − 360) / 470`.
    t: SampledSpectrum,
    /// What a value of 1 at each adds to the sample's XYZ: the observer
    /// over the density and the four (`to_xyz`'s weights).
    xyz: [Vec3; 4],
}

impl SampledWavelengths {
    /// Wavelengths not drawn yet (all zero): storage for them.
    pub const UNSET: Self = Self { lambda: [0.0; 4], pdf: [0.0; 4], d65: SampledSpectrum::ZERO, t: SampledSpectrum::ZERO, xyz: [Vec3::ZERO; 4] };

    /// The wavelengths for the number `u` in [0, 1).
    #[inline(always)]
    #[must_use]
    pub fn sample(u: f64) -> Self {
        Self::sample_many([u])[0]
    }

    /// [`Self::sample`] for each of `N` numbers, their logarithms in lanes
    /// together (the tracer in packets draws a wavefront's at once).
    #[inline(always)]
    #[must_use]
    pub fn sample_many<const N: usize>(u: [f64; N]) -> [Self; N] {
        let (mut lambda, mut pdf) = ([[0.0; 4]; N], [[0.0; 4]; N]);
        for k in 0..4 {
            let mut uk = [0.0; N];
            for i in 0..N {
                let v = u[i] + k as f64 * 0.25;
                uk[i] = if v >= 1.0 { v - 1.0 } else { v };
            }
            let (l, p) = sample_with_pdf(uk);
            for i in 0..N {
                (lambda[i][k], pdf[i][k]) = (l[i], p[i]);
            }
        }
        std::array::from_fn(|i| Self::with_pdf(lambda[i], pdf[i]))
    }

    /// Four given wavelengths (nm), each counted with density 1: a path at
    /// exactly these (for tests and tools that look at one wavelength).
    #[must_use]
    pub fn at(lambda: [f64; 4]) -> Self {
        Self::with_pdf(lambda, [1.0; 4])
    }

    /// `lambda` drawn with densities `pdf`, with what the upsampling needs of them.
    #[inline(always)]
    fn with_pdf(lambda: [f64; 4], pdf: [f64; 4]) -> Self {
        let t = (SampledSpectrum::from_array(lambda) - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN);
        let (mut d65, mut xyz) = ([0.0; 4], [Vec3::ZERO; 4]);
        for i in 0..4 {
            let v = observer(lambda[i]);
            d65[i] = v[3];
            let w = if pdf[i] > 0.0 { 1.0 / (pdf[i] * 4.0 * Y_INTEGRAL) } else { 0.0 };
            xyz[i] = Vec3::new(v[0], v[1], v[2]) * w;
        }
        Self { lambda, pdf, d65: SampledSpectrum::from_array(d65), t, xyz }
    }

    /// The CIE XYZ a spectral sample estimates: each wavelength's value
    /// weighed by the observer over its density, averaged.
    #[must_use]
    #[inline(always)]
    pub fn to_xyz(&self, v: SampledSpectrum) -> Vec3 {
        let v = v.to_array();
        let mut xyz = Vec3::ZERO;
        for i in 0..4 {
            // (So that a wavelength the observer does not see adds nothing, even where `v` is infinite.)
            xyz += if v[i] != 0.0 && self.xyz[i] != Vec3::ZERO { self.xyz[i] * v[i] } else { Vec3::ZERO };
        }
        xyz
    }

    /// [`Self::to_xyz`] in linear sRGB.
    #[must_use]
    #[inline(always)]
    pub fn to_rgb(&self, v: SampledSpectrum) -> Color {
        xyz_to_srgb(self.to_xyz(v))
    }

    /// A sigmoid polynomial's values at the four wavelengths (`S` of
    /// [`super::sigmoid::sigmoid`] in lanes; coefficients from the table are finite).
    #[inline(always)]
    fn sigmoid(&self, c: [f64; 3]) -> SampledSpectrum {
        let x = (self.t * c[0] + c[1]) * self.t + c[2];
        let q = 1.0 + x * x;
        0.5 + x / (2.0 * SampledSpectrum::new(q.x.sqrt(), q.y.sqrt(), q.z.sqrt(), q.w.sqrt()))
    }

    /// A reflectance spectrum, made once, at these wavelengths.
    #[inline(always)]
    #[must_use]
    pub fn albedo_of(&self, a: &Albedo) -> SampledSpectrum {
        match *a {
            Albedo::Flat(v) => SampledSpectrum::splat(v),
            Albedo::Sigmoid(c) => self.sigmoid(c),
        }
    }

    /// An RGB illuminant's spectrum, made once, at these wavelengths.
    #[inline(always)]
    #[must_use]
    pub fn illuminant_of(&self, e: &Illuminant) -> SampledSpectrum {
        if e.scale == 0.0 {
            return SampledSpectrum::ZERO;
        }
        self.albedo_of(&e.albedo) * self.d65 * e.scale
    }
}

/// The reflectance spectrum of an RGB colour (each channel clamped to
/// [0, 1]): a grey is flat, exactly; any other colour its sigmoid
/// polynomial from the table. Made once for a colour that many paths use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Albedo {
    /// The same value at every wavelength.
    Flat(f64),
    /// `S(c₀t² + c₁t + c₂)`, t = (λ − 360) / 470.
    Sigmoid([f64; 3]),
}

impl Albedo {
    /// The spectrum of `rgb`.
    #[must_use]
    pub fn of(rgb: Color) -> Self {
        if rgb.x == rgb.y && rgb.y == rgb.z {
            Albedo::Flat(rgb.x.clamp(0.0, 1.0))
        } else {
            Albedo::Sigmoid(rgb_table::coefficients(rgb))
        }
    }
}

/// pbrt-v4's and Mitsuba's RGB illuminant: the reflectance of `rgb / 2m`
/// (m the largest channel) scaled by `2m`, times D65 — so white `[1, 1, 1]`
/// is exactly D65. Made once for a colour that many paths use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illuminant {
    albedo: Albedo,
    /// 2m; 0 for black.
    scale: f64,
}

impl Illuminant {
    /// The illuminant of `rgb`.
    #[must_use]
    pub fn of(rgb: Color) -> Self {
        let m = rgb.max_element();
        if !(m > 0.0) {
            return Self { albedo: Albedo::Flat(0.0), scale: 0.0 };
        }
        let scale = 2.0 * m;
        Self { albedo: Albedo::of(rgb / scale), scale }
    }
}

impl Basis for SampledWavelengths {
    type Value = SampledSpectrum;

    #[inline]
    fn reflectance(&self, rgb: Color) -> SampledSpectrum {
        self.albedo_of(&Albedo::of(rgb))
    }

    /// [`Illuminant`].
    #[inline]
    fn illuminant(&self, rgb: Color) -> SampledSpectrum {
        self.illuminant_of(&Illuminant::of(rgb))
    }

    #[inline]
    fn spectrum(&self, s: &Spectrum, scale: f64) -> SampledSpectrum {
        s.sample(self.lambda) * scale
    }

    #[inline]
    fn ior(&self, ior: f64, dispersion: Option<&Dispersion>) -> f64 {
        dispersion.map_or(ior, |d| d.ior(self.lambda[0]))
    }

    #[inline]
    fn hero_only(&self, v: SampledSpectrum) -> SampledSpectrum {
        SampledSpectrum::new(v.x * 4.0, 0.0, 0.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ends_are_the_ranges() {
        assert!((ENDS.0 - (A * (LAMBDA_MIN - MU)).tanh()).abs() < 1e-15);
        assert!((ENDS.1 - (A * (LAMBDA_MAX - MU)).tanh()).abs() < 1e-15);
    }

    #[test]
    fn the_density_integrates_to_one_and_matches_the_sampler() {
        let n = 47_000;
        let total: f64 = (0..n).map(|i| visible_pdf(LAMBDA_MIN + (f64::from(i) + 0.5) * 470.0 / f64::from(n)) * 470.0 / f64::from(n)).sum();
        assert!((total - 1.0).abs() < 1e-6, "{total}");
        // The CDF at the sampled λ is u.
        for u in [0.0, 0.1, 0.5, 0.77, 0.999] {
            let l = sample_visible(u);
            let steps = 20_000;
            let cdf: f64 = (0..steps).map(|i| visible_pdf(LAMBDA_MIN + (f64::from(i) + 0.5) * (l - LAMBDA_MIN) / f64::from(steps)) * (l - LAMBDA_MIN) / f64::from(steps)).sum();
            assert!((cdf - u).abs() < 1e-6, "u {u}: cdf {cdf}");
        }
    }

    #[test]
    fn white_light_on_white_is_white_in_expectation() {
        // D65 seen directly, averaged over stratified wavelength samples, is sRGB white.
        let n = 4096;
        let mut sum = Color::ZERO;
        for i in 0..n {
            let w = SampledWavelengths::sample((f64::from(i) + 0.5) / f64::from(n));
            sum += w.to_rgb(w.illuminant(Color::ONE) * w.reflectance(Color::ONE));
        }
        let mean = sum / f64::from(n);
        assert!((mean - Color::ONE).abs().max_element() < 3e-3, "{mean}");
    }

    #[test]
    fn rgb_light_and_reflectance_keep_their_colour() {
        let n = 4096;
        for (light, albedo) in [(Color::new(1.0, 0.5, 0.2), Color::ONE), (Color::splat(3.0), Color::new(0.63, 0.065, 0.05)), (Color::ONE, Color::new(0.14, 0.45, 0.091))] {
            let mut sum = Color::ZERO;
            for i in 0..n {
                let w = SampledWavelengths::sample((f64::from(i) + 0.5) / f64::from(n));
                sum += w.to_rgb(w.illuminant(light));
            }
            let l = sum / f64::from(n);
            assert!((l - light).abs().max_element() < 0.01 * light.max_element(), "{light}: {l}");
            // A reflectance under white light: its own colour.
            let mut sum = Color::ZERO;
            for i in 0..n {
                let w = SampledWavelengths::sample((f64::from(i) + 0.5) / f64::from(n));
                sum += w.to_rgb(w.illuminant(Color::ONE) * w.reflectance(albedo));
            }
            let r = sum / f64::from(n);
            assert!((r - albedo).abs().max_element() < 6e-3, "{albedo}: {r}");
        }
    }

    #[test]
    fn the_four_wavelengths_are_spread_and_the_hero_carries_them_alone() {
        let w = SampledWavelengths::sample(0.3);
        let mut sorted = w.lambda;
        sorted.sort_by(f64::total_cmp);
        assert!(sorted.windows(2).all(|p| p[1] > p[0] + 30.0), "{:?}", w.lambda);
        let v = SampledSpectrum::new(1.0, 2.0, 3.0, 4.0);
        assert_eq!(w.hero_only(v), SampledSpectrum::new(4.0, 0.0, 0.0, 0.0));
    }
}
