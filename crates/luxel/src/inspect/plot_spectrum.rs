//! `luxel plot spectrum`: the spectra a spectral render gives a material
//! or a light, over 360–830 nm, each with the RGB swatch it comes from (or,
//! for a light's own spectrum, the colour it has), and a dispersive glass's
//! index of refraction against the wavelength.
//!
//! The curves are the renderer's own values: each wavelength is a path's
//! through [`SampledWavelengths::at`], so the plot is what the path
//! integrator multiplies by.

use super::canvas::{Anchor, Canvas, Rgb8};
use crate::color::{linear_to_srgb, Color};
use crate::lights::Light;
use crate::materials::Material;
use crate::spectrum::cie::{xyz_bar, xyz_to_srgb, LAMBDA_MAX, LAMBDA_MIN};
use crate::spectrum::{Basis, SampledWavelengths};

struct Curve {
    label: String,
    /// The colour it stands for (its swatch), linear RGB.
    swatch: Color,
    values: Vec<(f64, f64)>,
}

/// A linear colour as the 8-bit sRGB a swatch is drawn in (clamped).
fn srgb8(c: Color) -> Rgb8 {
    let c = c.max(Color::ZERO);
    let c = if c.max_element() > 1.0 { c / c.max_element() } else { c };
    [c.x, c.y, c.z].map(|v| (linear_to_srgb(v) * 255.0).round() as u8)
}

/// `f` at every 2 nm.
fn sample(f: impl Fn(&SampledWavelengths) -> f64) -> Vec<(f64, f64)> {
    (0..=235).map(|i| LAMBDA_MIN + 2.0 * f64::from(i)).map(|l| (l, f(&SampledWavelengths::at([l; 4])))).collect()
}

/// The spectra of `m`'s colours (those not black) as reflectances, its
/// emission as light, and, for a dispersive glass, its index.
#[must_use]
pub fn material(m: &Material) -> Canvas {
    let mut curves = Vec::new();
    for (name, rgb) in [("diffuse", m.diffuse), ("specular", m.specular), ("reflectivity", m.reflectivity), ("transmission", m.transmission)] {
        if rgb != Color::ZERO {
            curves.push(Curve { label: format!("{name} {}", show(rgb)), swatch: rgb, values: sample(|w| w.reflectance(rgb).x) });
        }
    }
    if m.emission != Color::ZERO {
        curves.push(Curve { label: format!("emission {} (× D65)", show(m.emission)), swatch: m.emission, values: sample(|w| w.illuminant(m.emission).x) });
    }
    let title = format!("material \"{}\": the spectra a spectral render gives its colours", m.name);
    let mut c = draw(&title, &curves, "reflectance (emission: radiance)");
    if let Some(d) = &m.dispersion {
        let values = sample(|w| w.ior(m.ior, Some(d)));
        let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(_, n)| (a.min(n), b.max(n)));
        let n = Curve { label: format!("index of refraction n(λ), n_d = {:.4}", m.ior), swatch: Color::ZERO, values };
        panel(&mut c, 610.0, 50.0, 440.0, 300.0, "dispersion", "index n", (lo, hi + (hi - lo) * 0.05), &[n]);
    }
    c
}

/// The spectrum `light` emits in a spectral render (its own, or its RGB
/// colour as an illuminant), per unit intensity.
#[must_use]
pub fn light(light: &Light) -> Canvas {
    let unit = Light { intensity: 1.0, ..light.clone() };
    let what = match &light.spectrum {
        Some(_) => "its spectrum, luminance 1".to_string(),
        None => format!("colour {} × D65", show(light.color)),
    };
    let curve = Curve { label: format!("\"{}\" ({}): {what}", light.name, light.kind_name()), swatch: light.color, values: sample(|w| unit.emitted(w).x) };
    draw(&format!("light \"{}\": the spectrum a spectral render gives it", light.name), &[curve], "radiance per unit intensity")
}

fn show(c: Color) -> String {
    format!("[{:.3}, {:.3}, {:.3}]", c.x, c.y, c.z)
}

/// The canvas with the spectra's panel and its legend of swatches.
fn draw(title: &str, curves: &[Curve], ylabel: &str) -> Canvas {
    let (w, h) = (1100u32, 470u32);
    let mut c = Canvas::new(w, h, [255, 255, 255]);
    c.text(w as f32 / 2.0, 22.0, title, 14.0, [0, 0, 0], Anchor::Middle);
    let top = curves.iter().flat_map(|k| k.values.iter().map(|v| v.1)).fold(0.0f64, f64::max).max(1e-9) * 1.05;
    panel(&mut c, 60.0, 50.0, 440.0, 300.0, "spectra", ylabel, (0.0, top), curves);
    if curves.is_empty() {
        c.text(280.0, 200.0, "every colour is black", 13.0, [80, 80, 80], Anchor::Middle);
    }
    c
}

#[allow(clippy::too_many_arguments)]
fn panel(c: &mut Canvas, x0: f32, y0: f32, w: f32, h: f32, title: &str, ylabel: &str, (y_lo, y_hi): (f64, f64), curves: &[Curve]) {
    let px = |l: f64| x0 + ((l - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN)) as f32 * w;
    let py = |y: f64| y0 + h - ((y - y_lo) / (y_hi - y_lo)) as f32 * h;
    c.text(x0 + w / 2.0, y0 - 8.0, title, 13.0, [0, 0, 0], Anchor::Middle);
    // The colour of light of each wavelength, along the axis.
    for i in 0..235 {
        let l = LAMBDA_MIN + 2.0 * f64::from(i);
        let rgb = xyz_to_srgb(xyz_bar(l + 1.0));
        c.rect(px(l), y0 + h + 1.0, w / 235.0 + 0.5, 8.0, Some(srgb8(rgb * 2.0)), None);
    }
    c.rect(x0, y0, w, h, None, Some([0, 0, 0]));
    for k in 0..=5 {
        let l = LAMBDA_MIN + (LAMBDA_MAX - LAMBDA_MIN) * f64::from(k) / 5.0;
        c.text(px(l), y0 + h + 22.0, &format!("{l:.0}"), 10.0, [0, 0, 0], Anchor::Middle);
        let y = y_lo + (y_hi - y_lo) * f64::from(k) / 5.0;
        c.line((x0, py(y)), (x0 + w, py(y)), [230, 230, 230], 1.0);
        c.text(x0 - 6.0, py(y) + 4.0, &format!("{y:.3}"), 10.0, [0, 0, 0], Anchor::End);
    }
    c.text(x0 + w / 2.0, y0 + h + 38.0, "wavelength λ (nm)", 11.0, [0, 0, 0], Anchor::Middle);
    c.text(x0 - 40.0, y0 - 8.0, ylabel, 11.0, [0, 0, 0], Anchor::Start);
    for (i, k) in curves.iter().enumerate() {
        let color = if k.swatch == Color::ZERO { [0, 0, 0] } else { srgb8(k.swatch).map(|v| (f32::from(v) * 0.6) as u8) };
        c.polyline(k.values.iter().map(|&(l, y)| (px(l), py(y))).collect(), color, 2.5, false);
        let ly = y0 + h + 58.0 + i as f32 * 16.0;
        if k.swatch != Color::ZERO {
            c.rect(x0, ly - 10.0, 24.0, 12.0, Some(srgb8(k.swatch)), Some([0, 0, 0]));
        }
        c.text(x0 + 30.0, ly, &k.label, 10.0, [0, 0, 0], Anchor::Start);
    }
}
