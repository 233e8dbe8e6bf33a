//! The wavefront driver computes the `path` estimator exactly as the
//! scalar driver does: the same image, bit for bit, on every scene of
//! `scenes/`, in RGB and spectrally, on a scene with every light kind and
//! BSDF model, on any number of threads, in sample passes as in one go.

mod common;

use luxel::film::Film;
use luxel::render::{add_samples, render, RenderOptions};
use luxel::scene::Scene;

fn render_by(scene: &Scene, wavefront: bool, portable: bool, threads: usize) -> Film {
    render(scene, &RenderOptions { threads: Some(threads), wavefront, portable, ..RenderOptions::default() }).expect("render").0
}

/// The two drivers' images of `scene`, compared pixel for pixel, exactly;
/// and the image is not black.
fn assert_same(scene: &Scene, what: &str, portable: bool) {
    let scalar = render_by(scene, false, portable, 2);
    let wave = render_by(scene, true, portable, 2);
    for y in 0..scene.render.height {
        for x in 0..scene.render.width {
            assert_eq!(scalar.pixel(x, y), wave.pixel(x, y), "{what}: pixel ({x}, {y})");
        }
    }
    let sum: f64 = scalar.pixels().iter().map(|p| f64::from(p[0] + p[1] + p[2])).sum();
    assert!(sum > 0.0, "{what}: a black image");
}

fn small(mut scene: Scene, spectral: bool) -> Scene {
    scene.render.integrator = luxel::scene::IntegratorKind::Path;
    scene.render.width = 40;
    scene.render.height = 30;
    scene.render.spp = 3;
    scene.render.spectral = spectral;
    scene
}

#[test]
fn every_example_scene_renders_the_same_by_both_drivers() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let scene = luxel::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        for spectral in [false, true] {
            // The portable build, so that the packets never take the scene
            // (the Cornell box included) and both drivers trace it.
            assert_same(&small(scene.clone(), spectral), &format!("{} (spectral {spectral})", path.display()), true);
        }
        seen += 1;
    }
    assert!(seen >= 8, "{seen} scenes");
}

#[test]
fn every_light_and_bsdf_renders_the_same_by_both_drivers() {
    let mut scene = common::every_light_and_bsdf("drivers");
    for sampler in [luxel::lights::LightSampler::Uniform, luxel::lights::LightSampler::All] {
        scene.render.light_sampler = sampler;
        for portable in [true, false] {
            assert_same(&scene, &format!("every light and BSDF ({sampler:?}, portable {portable})"), portable);
            let mut spectral = scene.clone();
            spectral.render.spectral = true;
            assert_same(&spectral, &format!("every light and BSDF, spectral ({sampler:?}, portable {portable})"), portable);
        }
    }
}

#[test]
fn the_wavefront_image_is_the_same_on_any_number_of_threads() {
    let scene = common::every_light_and_bsdf("threads");
    let one = render_by(&scene, true, false, 1);
    let two = render_by(&scene, true, false, 2);
    assert_eq!(one.pixels(), two.pixels());
}

#[test]
fn sample_passes_add_up_as_the_scalar_driver_adds_them() {
    let scene = common::every_light_and_bsdf("passes");
    let n = (scene.render.width * scene.render.height) as usize;
    let (rows, h) = (0..scene.render.height, scene.render.height);
    let mut sums = [vec![[0.0; 3]; n], vec![[0.0; 3]; n]];
    for (k, wavefront) in [false, true].into_iter().enumerate() {
        let options = RenderOptions { wavefront, ..RenderOptions::default() };
        for passes in [0..1, 1..3, 3..4] {
            add_samples(&scene, &options, rows.clone(), passes, &mut sums[k]).expect("samples");
        }
    }
    assert_eq!(sums[0], sums[1], "{h} rows");
}

#[test]
fn the_wavefront_driver_reports_where_its_time_went() {
    let scene = common::every_light_and_bsdf("stages");
    let by = |wavefront| render(&scene, &RenderOptions { threads: Some(1), wavefront, ..RenderOptions::default() }).expect("render").1;
    let (scalar, wave) = (by(false), by(true));
    assert_eq!(scalar.rays.stages, luxel::job::Stages::default(), "the scalar driver has no stages");
    let st = wave.rays.stages;
    assert!(st.extend_ns > 0 && st.shade_ns > 0 && st.shadow_ns > 0, "{st:?}");
    assert!(st.extend_ns + st.shade_ns + st.shadow_ns <= (wave.seconds * 1e9) as u64, "{st:?} within {} s", wave.seconds);
    assert_eq!((scalar.rays.camera_and_bounce, scalar.rays.shadow), (wave.rays.camera_and_bounce, wave.rays.shadow), "the same rays");
}
