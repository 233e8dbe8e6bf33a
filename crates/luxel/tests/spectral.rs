//! Wavelength: spectral renders against Mitsuba 3's spectral variant, the
//! RGB render, the white furnace, and the prism's dispersion against
//! Snell's law per wavelength.

mod common;

use luxel::math::Vec3;
use luxel::spectrum::{Dispersion, SampledWavelengths};

fn means(film: &luxel::film::Film) -> [f64; 3] {
    let px = film.pixels();
    std::array::from_fn(|c| px.iter().map(|p| f64::from(p[c])).sum::<f64>() / px.len() as f64)
}

fn cornell(spectral: bool) -> luxel::scene::Scene {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    // The mean over the image does not depend on its resolution.
    scene.render.width = 128;
    scene.render.height = 128;
    scene.render.spp = 32;
    scene.render.spectral = spectral;
    scene
}

/// The means of Mitsuba 3.9's `llvm_ad_spectral` render of the Cornell box
/// (scripts/mitsuba-spectral-cornell.py, 1024 spp).
fn mitsuba_spectral_means() -> [f64; 3] {
    let text = std::fs::read_to_string(std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mitsuba-spectral-cornell.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    std::array::from_fn(|c| v["mean_rgb"][c].as_f64().unwrap())
}

#[test]
fn the_spectral_cornell_box_agrees_with_mitsubas_spectral_render_within_one_percent() {
    let want = mitsuba_spectral_means();
    let got = means(&common::render_with(&cornell(true), None));
    for c in 0..3 {
        assert!((got[c] - want[c]).abs() / want[c] < 0.01, "channel {c}: Luxel {}, Mitsuba {}", got[c], want[c]);
    }
}

#[test]
fn a_spectral_render_of_an_rgb_scene_stays_close_to_the_rgb_render() {
    // Luxel's spectral Cornell box differs from its RGB render as Mitsuba's
    // does from Mitsuba's (-2.5 %, -0.5 %, -3.4 %): within 4 % in red and
    // blue, 1 % in green, and darker in red and blue.
    let rgb = means(&common::render_with(&cornell(false), None));
    let spectral = means(&common::render_with(&cornell(true), None));
    let rel: [f64; 3] = std::array::from_fn(|c| spectral[c] / rgb[c] - 1.0);
    assert!(rel[0].abs() < 0.04 && rel[1].abs() < 0.01 && rel[2].abs() < 0.04, "{rel:?}");
    assert!(rel[0] < -0.01 && rel[2] < -0.01, "{rel:?}");
}

#[test]
fn the_spectral_white_furnace_is_white() {
    let mut scene = common::scene(
        r#"
        [render]
        width = 16
        height = 16
        spp = 64
        integrator = "path"
        spectral = true
        max_depth = 32
        [camera]
        position = [0, 0, 3]
        fov = 40
        [materials.white]
        diffuse = 1
        specular = 0
        [[objects]]
        type = "sphere"
        radius = 1
        material = "white"
        [[lights]]
        type = "ambient"
        intensity = 1
        "#,
    );
    let m = means(&common::render_with(&scene, None));
    for c in m {
        assert!((c - 1.0).abs() < 0.01, "{m:?}");
    }
    // A coloured furnace: the sphere vanishes into it just the same (its
    // albedo is 1 at every wavelength, so it returns the light's spectrum).
    scene.lights[0].color = luxel::color::Color::new(0.9, 0.4, 0.1);
    let m = means(&common::render_with(&scene, None));
    let want = [0.9, 0.4, 0.1];
    for c in 0..3 {
        assert!((m[c] - want[c]).abs() < 0.01 * 0.9 + 0.002, "{m:?}");
    }
}

#[test]
fn a_black_body_light_has_its_colour_in_both_bases() {
    // A 2700 K lamp on a white wall: the RGB render uses the spectrum's
    // colour, the spectral render the spectrum itself; both agree.
    let text = |spectral: bool| {
        format!(
            r#"
            [render]
            width = 8
            height = 8
            spp = 64
            integrator = "path"
            spectral = {spectral}
            [camera]
            position = [0, 0, 3]
            fov = 20
            [materials.white]
            diffuse = 1
            [[objects]]
            type = "plane"
            point = [0, 0, 0]
            normal = [0, 0, 1]
            material = "white"
            [[lights]]
            type = "directional"
            direction = [0, 0, -1]
            temperature = 2700
            intensity = 3.14159265
            "#
        )
    };
    let rgb = means(&common::render_with(&common::scene(&text(false)), None));
    let spectral = means(&common::render_with(&common::scene(&text(true)), None));
    assert!(rgb[0] > rgb[1] && rgb[1] > rgb[2], "a warm white: {rgb:?}");
    // Luminance 1 (the plane's radiance is kd/π · π · 1).
    let y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    assert!((y - 1.0).abs() < 1e-3, "{y}");
    for c in 0..3 {
        assert!((spectral[c] - rgb[c]).abs() < 0.01 * rgb[c].max(0.2), "{spectral:?} vs {rgb:?}");
    }
}

/// The prism of scenes/prism.toml seen by a camera in its cross-section's
/// plane: a 60° BK7 prism, a slit of white light far behind it.
fn prism_scene(width: u32) -> luxel::scene::Scene {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/prism.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    scene.render.width = width;
    // An odd number of rows: the middle row's rays lie in the plane z = 0.
    scene.render.height = 9;
    scene.render.spp = 1;
    // Only the slit's light: a pixel is lit exactly where its ray reaches it.
    scene.render.background = luxel::color::Color::ZERO;
    // A thin fan of rays: 0.6° tall, about 24° wide.
    scene.camera = luxel::camera::Camera::new(scene.camera.position, Vec3::new(0.25, 0.144, 0.0), Vec3::Z, luxel::camera::Projection::Perspective { fov: 0.6f64.to_radians() }).unwrap();
    scene
}

/// Refraction of unit `d` at a surface with unit normal `n` facing `d`'s
/// origin side, from index `n1` into `n2`, by the angles (Snell's law
/// sin θt = n1/n2 sin θi), in the plane of `d` and `n`.
fn snell(d: Vec3, n: Vec3, n1: f64, n2: f64) -> Option<Vec3> {
    let cos_i = -d.dot(n);
    let tangent = (d + n * cos_i).normalize_or_zero();
    let sin_t = n1 / n2 * (1.0 - cos_i * cos_i).max(0.0).sqrt();
    if sin_t > 1.0 {
        return None;
    }
    Some(tangent * sin_t - n * (1.0 - sin_t * sin_t).sqrt())
}

/// Where a ray meets the plane through `p` with normal `n`.
fn meet(o: Vec3, d: Vec3, p: Vec3, n: Vec3) -> Vec3 {
    o + d * ((p - o).dot(n) / d.dot(n))
}

#[test]
fn the_prism_bends_each_wavelength_by_snells_law_with_its_own_index_to_the_pixel() {
    let width = 400;
    let scene = prism_scene(width);
    // The prism and the slit as scenes/prism.toml places them.
    let (a, b, c) = (Vec3::new(-0.5, -0.288_675, 0.0), Vec3::new(0.5, -0.288_675, 0.0), Vec3::new(0.0, 0.577_35, 0.0));
    let outward = |p: Vec3, q: Vec3| {
        let e = q - p;
        let n = Vec3::new(e.y, -e.x, 0.0).normalize();
        if n.dot(p - (a + b + c) / 3.0) > 0.0 { n } else { -n }
    };
    let (n_right, n_left) = (outward(b, c), outward(c, a));
    let slit_x = -20.0;
    let (slit_lo, slit_hi) = (-7.0, -6.6);
    let mut centres = Vec::new();
    for lambda in [440.0, 500.0, 560.0, 620.0, 680.0] {
        let n = Dispersion::BK7.ior(lambda);
        let wl = SampledWavelengths::at([lambda; 4]);
        let (mut seen, mut predicted) = (Vec::new(), Vec::new());
        for x in 0..width {
            let ray = scene.camera.ray(f64::from(x) + 0.5, 4.5, width, 9);
            let mut rays = luxel::job::RayCount::default();
            let mut sampler = luxel::sampling::Sampler::new(scene.render.sampler, 0, x, 4, 0);
            let l = luxel::integrators::path::spectral_radiance(&scene, &ray, &mut rays, &mut sampler, &wl);
            if l.x > 0.0 {
                seen.push(x);
            }
            // The same ray by Snell's law: into the right face, out of the left one.
            let d = ray.dir.normalize();
            let p1 = meet(ray.origin, d, b, n_right);
            let Some(d1) = snell(d, n_right, 1.0, n) else { continue };
            let p2 = meet(p1, d1, c, n_left);
            let Some(d2) = snell(d1, -n_left, n, 1.0) else { continue };
            let on_face = (p2 - c).length() + (p2 - a).length() <= (a - c).length() + 1e-9;
            let hit = meet(p2, d2, Vec3::new(slit_x, 0.0, 0.0), Vec3::X);
            if on_face && d2.x < 0.0 && (slit_lo..=slit_hi).contains(&hit.y) {
                predicted.push(x);
            }
        }
        assert!(!predicted.is_empty(), "{lambda} nm: the slit is seen through the prism");
        let (s0, s1) = (seen.first().copied(), seen.last().copied());
        let (p0, p1) = (predicted[0], *predicted.last().unwrap());
        assert!(s0.is_some_and(|s| s.abs_diff(p0) <= 1) && s1.is_some_and(|s| s.abs_diff(p1) <= 1), "{lambda} nm: seen {seen:?}, Snell {predicted:?}");
        assert_eq!(seen.len() as u32, s1.unwrap() - s0.unwrap() + 1, "{lambda} nm: one band");
        centres.push(f64::from(p0 + p1) / 2.0);
    }
    // Shorter wavelengths are bent more: the bands move monotonically and apart.
    assert!(centres.windows(2).all(|w| (w[1] - w[0]).abs() >= 2.0), "{centres:?}");
    assert!(centres.windows(3).all(|w| (w[1] - w[0]).signum() == (w[2] - w[1]).signum()), "{centres:?}");
}

#[test]
fn rgb_renders_of_dispersive_glass_use_the_d_line_index() {
    let scene = prism_scene(64);
    let glass = scene.materials.iter().find(|m| m.dispersion.is_some()).unwrap();
    assert!((glass.ior - 1.5168).abs() < 1e-4, "{}", glass.ior);
}

#[test]
fn explain_reports_a_spectral_pixels_xyz_and_wavelengths_and_they_make_the_rendered_pixel() {
    let mut scene = cornell(true);
    scene.render.width = 16;
    scene.render.height = 16;
    scene.render.spp = 8;
    let film = common::render_with(&scene, None);
    for (x, y) in [(8, 8), (2, 12), (15, 0)] {
        let e = luxel::inspect::explain::explain(&scene, x, y);
        let sp = e.spectral.as_ref().expect("a spectral render's explanation has its samples");
        assert_eq!(sp.samples.len(), 8);
        for (lambda, _) in &sp.samples {
            assert!(lambda.iter().all(|l| (360.0..=830.0).contains(l)));
        }
        let px = film.pixels()[(y * 16 + x) as usize];
        for c in 0..3 {
            assert!((f64::from(px[c]) - sp.rgb[c]).abs() <= 1e-5 * (1.0 + sp.rgb[c].abs()), "({x}, {y}): {px:?} vs {}", sp.rgb);
        }
        let json = e.to_json(&scene);
        assert_eq!(json["spectral"]["samples"].as_array().unwrap().len(), 8);
        assert!(e.notes(&scene).iter().any(|n| n.contains("hero wavelengths")));
    }
    // RGB renders have no spectral part.
    assert!(luxel::inspect::explain::explain(&cornell(false), 1, 1).spectral.is_none());
}
