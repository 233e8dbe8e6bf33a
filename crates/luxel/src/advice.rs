//! Advice: what a user cannot see from a black or odd image — a scene the
//! chosen integrator cannot light, a scene with nothing in it, materials the
//! `path` integrator has to dim, an exposure that leaves the picture black
//! or white. Each is a sentence for the user; none stops a render.

use crate::color::{luminance, Color};
use crate::film::Film;
use crate::lights::LightKind;
use crate::materials::bsdf::Energy;
use crate::scene::{IntegratorKind, Scene};

/// What is worth telling about rendering `scene` with its integrator.
#[must_use]
pub fn scene_advice(scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    let integrator = scene.render.integrator;
    if scene.objects.is_empty() {
        out.push(format!("{}: the scene has no objects: the image shows only what the camera sees past them (the background and environment maps)", scene.source));
    }
    let used = |i: usize| scene.objects.iter().any(|o| o.material == i);
    let emitters = scene.objects.iter().any(|o| scene.materials[o.material].emission != Color::ZERO);
    let lamps = scene.lights.iter().any(|l| !matches!(l.kind, LightKind::Ambient(_)) && l.strength() != Color::ZERO);
    let ambient = scene.ambient_light() != Color::ZERO;
    if !scene.objects.is_empty() {
        if integrator == IntegratorKind::Path {
            if !lamps && !emitters && scene.environment() == Color::ZERO {
                out.push(format!("{}: nothing gives off light (no lights, no emitting objects, a black background): the path-traced image is black", scene.source));
            }
        } else if !lamps && !ambient {
            if emitters {
                out.push(format!(
                    "{}: the scene's only light comes from emitting objects (area lights), which the {} integrator does not use as lights: only the emitters themselves will show; render it with --integrator path",
                    scene.source,
                    integrator.name()
                ));
            } else {
                out.push(format!("{}: the scene has no lights: the {} integrator's image is black but for the background", scene.source, integrator.name()));
            }
        }
    }
    if integrator == IntegratorKind::Path {
        for (_, m) in scene.materials.iter().enumerate().filter(|&(i, _)| used(i)) {
            let e = Energy::of(m, m.diffuse, m.specular);
            if e.total() > 1.0 + 1e-9 {
                out.push(format!(
                    "material \"{}\": under the path integrator its lobes could return up to {:.3}× the light they receive (diffuse {:.3} + glossy {:.3} + mirror {:.3} + refraction {:.3}, in the brightest channel); every lobe is scaled by {:.3} so that it returns at most what it receives",
                    m.name,
                    e.total(),
                    e.diffuse.max_element(),
                    e.glossy.max_element(),
                    e.mirror.max_element(),
                    e.transmission.max_element(),
                    e.scale()
                ));
            }
        }
    }
    out
}

/// A warning when the picture at `exposure` stops would come out almost
/// black or almost all white in an 8-bit image, with the exposure that would
/// put its mean luminance at middle grey (0.18).
#[must_use]
pub fn exposure_advice(film: &Film, exposure: f64) -> Option<String> {
    let px = film.pixels();
    if px.is_empty() {
        return None;
    }
    let gain = exposure.exp2();
    let lum = |p: &[f32; 3]| luminance(Color::new(p[0].into(), p[1].into(), p[2].into())) * gain;
    let (mut dark, mut white, mut sum) = (0usize, 0usize, 0.0f64);
    for p in px {
        let l = lum(p);
        if l.is_finite() {
            sum += l;
        }
        dark += usize::from(!(l >= 0.5 / 255.0));
        white += usize::from(p.iter().all(|&c| f64::from(c) * gain >= 1.0));
    }
    let n = px.len() as f64;
    let mean = sum / n;
    let suggest = || if mean > 0.0 { format!("; try --exposure {:+.1} (mean luminance {mean:.3} at this exposure)", (0.18 / mean).log2() + exposure) } else { String::new() };
    if dark as f64 >= 0.98 * n {
        Some(format!("the image is almost black: {:.1} % of its pixels are below half an 8-bit step at exposure {exposure:+.1}{}", 100.0 * dark as f64 / n, suggest()))
    } else if white as f64 >= 0.5 * n {
        Some(format!("the image is mostly white: {:.1} % of its pixels are saturated in every channel at exposure {exposure:+.1}{}", 100.0 * white as f64 / n, suggest()))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film(value: f32) -> Film {
        let mut f = Film::new(8, 8).unwrap();
        for p in f.pixels_mut() {
            *p = [value; 3];
        }
        f
    }

    #[test]
    fn exposure_advice_names_black_and_white_images_and_a_fix() {
        let dark = exposure_advice(&film(1e-4), 0.0).expect("dark");
        assert!(dark.contains("almost black") && dark.contains("--exposure +10.8"), "{dark}");
        let white = exposure_advice(&film(20.0), 0.0).expect("white");
        assert!(white.contains("mostly white") && white.contains("--exposure -6.8"), "{white}");
        assert!(exposure_advice(&film(0.3), 0.0).is_none());
        // The exposure given is the one judged.
        assert!(exposure_advice(&film(1e-4), 11.0).is_none());
    }
}
