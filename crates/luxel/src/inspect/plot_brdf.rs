//! `luxel plot brdf`: the reflected lobe of a material in the plane of
//! incidence, for a few incident angles, as the classic Phong, the classic
//! Blinn-Phong and the energy-normalised Phong model compute it.
//!
//! Each panel is a polar plot over the outgoing angle θo (from the normal,
//! positive on the mirror side) of the light reflected toward θo for light
//! of unit strength arriving at θi:
//!
//! | panel | value |
//! |---|---|
//! | Phong | `kd·cos θi + ks·max(0, v·r)^α`, `v·r = cos(θo − θi)` |
//! | Blinn-Phong | `kd·cos θi + ks·max(0, n·h)^α`, `n·h = cos((θo − θi)/2)` |
//! | normalised Phong | `(kd/π + ks·(α+2)/(2π)·max(0, v·r)^α)·cos θi` (BRDF × cos θi) |
//!
//! Colours enter as their luminance. Each panel has its own scale, given on
//! its rings: the normalised lobe's height grows with α while its energy
//! stays put, the classic lobes only narrow.

use super::canvas::{Anchor, Canvas, Rgb8};
use crate::color::luminance;
use crate::materials::Material;
use std::f64::consts::PI;

/// The incident angles drawn, degrees.
pub const INCIDENT_ANGLES: [f64; 3] = [15.0, 45.0, 70.0];
const COLORS: [Rgb8; 3] = [[31, 119, 180], [214, 39, 40], [44, 160, 44]];

/// Which lobe a panel draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lobe {
    /// The lecture's Phong.
    Phong,
    /// Blinn-Phong with the half vector.
    BlinnPhong,
    /// Phong normalised to conserve energy.
    NormalisedPhong,
}

impl Lobe {
    /// The panel title.
    #[must_use]
    pub fn title(self) -> &'static str {
        match self {
            Lobe::Phong => "Phong: kd·cosθi + ks·(v·r)^α",
            Lobe::BlinnPhong => "Blinn-Phong: kd·cosθi + ks·(n·h)^α",
            Lobe::NormalisedPhong => "normalised: (kd/π + ks(α+2)/2π·(v·r)^α)·cosθi",
        }
    }

    /// The reflected value toward `theta_o` for light from `theta_i` (radians).
    #[must_use]
    pub fn value(self, m: &Material, theta_i: f64, theta_o: f64) -> f64 {
        let (kd, ks, a) = (luminance(m.diffuse), luminance(m.specular), m.shininess);
        let pow = |c: f64| if a == 0.0 { 1.0 } else { c.max(0.0).powf(a) };
        let cos_i = theta_i.cos();
        match self {
            Lobe::Phong => kd * cos_i + ks * pow((theta_o - theta_i).cos()),
            Lobe::BlinnPhong => kd * cos_i + ks * pow(((theta_o - theta_i) / 2.0).cos()),
            Lobe::NormalisedPhong => (kd / PI + ks * (a + 2.0) / (2.0 * PI) * pow((theta_o - theta_i).cos())) * cos_i,
        }
    }
}

/// The three panels side by side for material `m`.
#[must_use]
pub fn plot(m: &Material) -> Canvas {
    let (pw, h) = (420.0f32, 340.0f32);
    let mut c = Canvas::new((pw * 3.0) as u32, h as u32, [255, 255, 255]);
    c.text(pw * 1.5, 24.0, &format!("reflected lobes of material \"{}\" in the plane of incidence (kd = {:.3}, ks = {:.3} as luminance, α = {})", m.name, luminance(m.diffuse), luminance(m.specular), m.shininess), 14.0, [0, 0, 0], Anchor::Middle);
    for (k, lobe) in [Lobe::Phong, Lobe::BlinnPhong, Lobe::NormalisedPhong].into_iter().enumerate() {
        panel(&mut c, m, lobe, k as f32 * pw, pw, h);
    }
    // Legend.
    for (i, (angle, color)) in INCIDENT_ANGLES.iter().zip(COLORS).enumerate() {
        let x = pw * 1.5 - 160.0 + i as f32 * 120.0;
        c.line((x, h - 18.0), (x + 24.0, h - 18.0), color, 2.5);
        c.text(x + 30.0, h - 14.0, &format!("θi = {angle}°"), 12.0, [0, 0, 0], Anchor::Start);
    }
    c
}

fn panel(c: &mut Canvas, m: &Material, lobe: Lobe, x0: f32, w: f32, h: f32) {
    let (cx, cy, radius) = (x0 + w / 2.0, h - 58.0, w / 2.0 - 40.0);
    let steps = 721;
    let curves: Vec<Vec<(f64, f64)>> = INCIDENT_ANGLES
        .iter()
        .map(|ti| {
            (0..steps)
                .map(|s| {
                    let to = (-90.0 + 180.0 * s as f64 / (steps - 1) as f64).to_radians();
                    (to, lobe.value(m, ti.to_radians(), to))
                })
                .collect()
        })
        .collect();
    let max = curves.iter().flatten().map(|p| p.1).fold(0.0f64, f64::max).max(1e-12);
    c.text(cx, 50.0, lobe.title(), 13.0, [0, 0, 0], Anchor::Middle);
    // Rings with their values, the surface and the normal.
    for k in 1..=4 {
        let r = radius * k as f32 / 4.0;
        let pts: Vec<(f32, f32)> = (0..=90).map(|s| {
            let a = (-90.0 + 2.0 * s as f32).to_radians();
            (cx + r * a.sin(), cy - r * a.cos())
        }).collect();
        c.polyline(pts, [200, 200, 200], 1.0, true);
        c.text(cx + r + 2.0, cy + 14.0, &format!("{:.3}", max * f64::from(k) / 4.0), 10.0, [110, 110, 110], Anchor::Middle);
    }
    c.line((cx - radius - 10.0, cy), (cx + radius + 10.0, cy), [0, 0, 0], 1.5);
    c.line((cx, cy), (cx, cy - radius - 10.0), [90, 90, 90], 1.0);
    c.text(cx, cy - radius - 14.0, "n", 12.0, [0, 0, 0], Anchor::Middle);
    for ((curve, ti), color) in curves.iter().zip(INCIDENT_ANGLES).zip(COLORS) {
        // The incoming light, from the left at θi.
        let a = (-ti).to_radians() as f32;
        c.polyline(vec![(cx + radius * 1.05 * a.sin(), cy - radius * 1.05 * a.cos()), (cx, cy)], color, 1.0, true);
        let pts: Vec<(f32, f32)> = curve
            .iter()
            .map(|(to, v)| {
                let r = radius * (v / max) as f32;
                (cx + r * (*to as f32).sin(), cy - r * (*to as f32).cos())
            })
            .collect();
        c.polyline(pts, color, 2.0, false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lobes_peak_at_the_mirror_direction() {
        let m = Material { diffuse: crate::color::Color::ZERO, specular: crate::color::Color::ONE, shininess: 50.0, ..Material::default() };
        for lobe in [Lobe::Phong, Lobe::BlinnPhong, Lobe::NormalisedPhong] {
            let ti = 0.6;
            let best = (0..=1800).map(|s| -PI / 2.0 + PI * f64::from(s) / 1800.0).max_by(|a, b| lobe.value(&m, ti, *a).total_cmp(&lobe.value(&m, ti, *b))).unwrap();
            assert!((best - ti).abs() < 2e-3, "{lobe:?}: peak at {best}");
        }
        // Blinn-Phong's lobe is wider than Phong's at the same α.
        assert!(Lobe::BlinnPhong.value(&m, 0.6, 0.8) > Lobe::Phong.value(&m, 0.6, 0.8));
    }

    #[test]
    fn normalised_lobe_conserves_energy_at_normal_incidence() {
        // ∫ ks(α+2)/(2π) cos^α θ cos θ dω over the hemisphere = ks (LIGHTING-ANCHORS §2.4 (a)).
        for a in [1.0, 10.0, 100.0] {
            let m = Material { diffuse: crate::color::Color::ZERO, specular: crate::color::Color::ONE, shininess: a, ..Material::default() };
            let n = 20_000;
            let mut sum = 0.0;
            for i in 0..n {
                let t = (f64::from(i) + 0.5) / f64::from(n) * PI / 2.0;
                // At θi = 0 the value is the BRDF; integrate f cosθo dω.
                sum += Lobe::NormalisedPhong.value(&m, 0.0, t) * t.cos() * t.sin() * 2.0 * PI * (PI / 2.0 / f64::from(n));
            }
            assert!((sum - 1.0).abs() < 1e-4, "α = {a}: {sum}");
        }
    }
}
