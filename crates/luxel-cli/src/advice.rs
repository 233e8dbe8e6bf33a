//! Warnings on standard error for what the image will not show: the
//! library's advice on the scene, options that do nothing for the chosen
//! integrator, and an exposure that leaves the picture black or white.

use crate::overrides::Overrides;
use luxel::film::Film;
use luxel::lights::LightKind;
use luxel::scene::{IntegratorKind, Scene};

/// Warns about the scene and about options its integrator ignores.
pub fn warn(scene: &Scene, overrides: &Overrides) {
    for w in luxel::advice::scene_advice(scene) {
        errln!("warning: {w}");
    }
    for w in ignored_options(scene, overrides) {
        errln!("warning: {w}");
    }
}

/// The options given that do nothing for the scene's integrator.
pub fn ignored_options(scene: &Scene, overrides: &Overrides) -> Vec<String> {
    let mut out = Vec::new();
    let integrator = scene.render.integrator;
    if integrator != IntegratorKind::Raster {
        for (given, name) in [(overrides.shading.is_some(), "--shading"), (overrides.msaa.is_some(), "--msaa"), (overrides.shadows, "--shadows"), (overrides.glsl_exact, "--glsl-exact")] {
            if given {
                out.push(format!("{name} applies to the raster integrator only; the {} integrator ignores it (add --integrator raster)", integrator.name()));
            }
        }
    } else if scene.render.raster.shadow_maps {
        for (i, light) in scene.lights.iter().enumerate() {
            if light.shadows && matches!(light.kind, LightKind::Point(_) | LightKind::Environment(_)) {
                out.push(format!("light {i} (\"{}\", {}): the rasteriser's shadow maps cover directional and spot lights only; this light casts no shadow there", light.name, light.kind_name()));
            }
        }
    }
    out
}

/// Warns when the picture written as 8-bit sRGB will be almost black or white.
pub fn exposure(film: &Film, output: &std::path::Path, exposure: f64) {
    let png = output.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png {
        if let Some(w) = luxel::advice::exposure_advice(film, exposure) {
            errln!("warning: {w}");
        }
    }
}
