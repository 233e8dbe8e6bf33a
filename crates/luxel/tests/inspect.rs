//! Seeing the lighting: explanations equal the rendered pixel, component
//! images add up to the picture, sweeps change what they say.

mod common;

use luxel::inspect::components::render_components;
use luxel::inspect::explain::explain;
use luxel::render::RenderOptions;

fn small_default(spp: u32) -> luxel::scene::Scene {
    let mut scene = luxel::scene::default_scene();
    scene.render.width = 96;
    scene.render.height = 54;
    scene.render.spp = spp;
    scene
}

#[test]
fn explanation_sum_equals_the_spp1_render() {
    let scene = small_default(1);
    let film = common::render_with(&scene, None);
    let (mut surfaces, mut shadowed, mut background) = (0, 0, 0);
    for y in 0..scene.render.height {
        for x in 0..scene.render.width {
            let e = explain(&scene, x, y);
            let px = film.pixel(x, y);
            assert!((e.total - px).abs().max_element() < 1e-6, "({x}, {y}): explain {} vs render {px}", e.total);
            match &e.surface {
                None => background += 1,
                Some(s) => {
                    surfaces += 1;
                    // The explanation's parts add up to its total.
                    let parts = s.emission + s.ambient + s.lights.iter().map(|t| t.diffuse + t.specular).sum::<luxel::color::Color>();
                    assert!((parts - e.total).abs().max_element() < 1e-12);
                    shadowed += usize::from(s.lights.iter().any(|t| t.occluder.is_some()));
                }
            }
        }
    }
    assert!(surfaces > 1000 && background > 100 && shadowed > 50, "{surfaces} {background} {shadowed}");
}

/// Both sets of parts (by term, by source) add up to the components' own
/// picture at every pixel, to `tol` relative; and that picture is the render.
fn assert_components_add_up(scene: &luxel::scene::Scene, tol: f64) -> luxel::inspect::components::Components {
    let film = common::render_with(scene, None);
    let (c, _) = render_components(scene, &RenderOptions::default()).unwrap();
    for (i, px) in film.pixels().iter().enumerate() {
        let picture = c.picture.pixels()[i];
        for ch in 0..3 {
            let p = f64::from(picture[ch]);
            assert!((p - f64::from(px[ch])).abs() <= tol * (1.0 + p.abs()), "{:?} pixel {i}: components' picture {picture:?} vs render {px:?}", scene.render.integrator);
            for by_term in [true, false] {
                let sum = c.sum_at(i, by_term).to_array()[ch];
                assert!((sum - p).abs() <= 4e-6 * (1.0 + p.abs()), "{:?} pixel {i} (by term: {by_term}): parts {sum} vs picture {p}", scene.render.integrator);
            }
        }
    }
    c
}

#[test]
fn components_add_up_to_the_picture() {
    for spp in [1, 4] {
        let scene = small_default(spp);
        let c = assert_components_add_up(&scene, 2e-6);
        let lights: Vec<_> = c.images.iter().filter(|i| i.name.starts_with("light-")).collect();
        // One image per light but the ambient one (its share is `ambient`).
        assert_eq!(lights.len(), scene.lights.len() - 1);
        for l in lights {
            assert!(l.film.pixels().iter().filter(|p| p[1] > 0.0).count() > 100, "{} lights nothing", l.name);
        }
    }
}

#[test]
fn whitted_components_add_the_reflected_and_refracted_light() {
    let mut scene = common::scene(&std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/whitted.toml")).unwrap());
    scene.render.width = 64;
    scene.render.height = 48;
    scene.render.spp = 2;
    let c = assert_components_add_up(&scene, 2e-6);
    let transported = c.get("reflection-refraction").expect("reflection-refraction");
    assert!(transported.pixels().iter().filter(|p| p[0] > 0.01).count() > 200, "the spheres reflect and refract");
}

#[test]
fn path_components_are_the_path_tracer_s_own_parts() {
    // The Cornell box with a point light and a glossy box: light by term
    // (direct, indirect, diffuse, specular) and by source (the ceiling
    // emitter, the point light) add up to the path-traced picture.
    let toml = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml")).unwrap()
        + "[[lights]]\nname = \"bulb\"\ntype = \"point\"\nposition = [0.5, 0.6, 0.3]\nintensity = 0.3\n\
           [materials.shiny]\ndiffuse = 0.3\nspecular = 0.5\nshininess = 40\n\
           [[objects]]\ntype = \"sphere\"\ncenter = [-0.4, -0.7, 0.4]\nradius = 0.3\nmaterial = \"shiny\"\n";
    let mut scene = common::scene(&toml);
    scene.render.width = 24;
    scene.render.height = 24;
    scene.render.spp = 8;
    let c = assert_components_add_up(&scene, 1e-9);
    let names: Vec<&str> = c.images.iter().map(|i| i.name.as_str()).collect();
    for want in ["emission", "background", "direct-diffuse", "direct-specular", "indirect-diffuse", "indirect-specular", "light-0-bulb", "emitter-0-light", "environment", "normal", "depth", "albedo"] {
        assert!(names.contains(&want), "{want} missing from {names:?}");
    }
    let mean = |name: &str| c.get(name).unwrap().pixels().iter().map(|p| f64::from(p[1])).sum::<f64>() / 576.0;
    for name in ["emission", "direct-diffuse", "direct-specular", "indirect-diffuse", "indirect-specular", "light-0-bulb", "emitter-0-light"] {
        assert!(mean(name) > 0.0, "{name} is black");
    }
    // A closed room: nothing escapes.
    assert_eq!(mean("background") + mean("environment"), 0.0);
}

#[test]
fn explain_and_components_see_the_environment_map_the_render_sees() {
    // Rays that escape see the background plus the environment maps, in
    // the render, in explain and in the components alike.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("inspect-env-map");
    std::fs::create_dir_all(&dir).unwrap();
    let mut sky = luxel::film::Film::new(32, 16).unwrap();
    for (i, p) in sky.pixels_mut().iter_mut().enumerate() {
        *p = [(i % 32) as f32 / 32.0, 0.5, (i / 32) as f32 / 16.0];
    }
    luxel::film::write_image(&sky, &dir.join("sky.exr"), &luxel::film::OutputOptions::default()).unwrap();
    let toml = "[render]\nwidth = 32\nheight = 24\nbackground = [0.1, 0.2, 0.3]\n[camera]\nposition = [0, 0, 4]\nfov = 60\n\
                [materials.m]\ndiffuse = 0.7\n[[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"m\"\n\
                [[lights]]\ntype = \"point\"\nposition = [2, 3, 4]\nintensity = 20\n[[lights]]\ntype = \"environment\"\nfile = \"sky.exr\"\n";
    let path = dir.join("scene.toml");
    std::fs::write(&path, toml).unwrap();
    let scene = luxel::scene::load(&path).unwrap();
    let film = common::render_with(&scene, None);
    let c = assert_components_add_up(&scene, 2e-6);
    let background = c.get("background").unwrap();
    let mut escaped = 0;
    for y in 0..scene.render.height {
        for x in 0..scene.render.width {
            let e = explain(&scene, x, y);
            assert!((e.total - film.pixel(x, y)).abs().max_element() < 1e-6, "({x}, {y}): explain {} vs render {}", e.total, film.pixel(x, y));
            if e.surface.is_none() {
                escaped += 1;
                assert!((background.pixel(x, y) - film.pixel(x, y)).abs().max_element() < 1e-6);
                // Not the flat background colour alone.
                assert!((e.total - scene.render.background).abs().max_element() > 0.01);
            }
        }
    }
    assert!(escaped > 100, "{escaped}");
}

#[test]
fn normal_depth_and_albedo_are_the_surface_s() {
    let scene = small_default(1);
    let (c, _) = render_components(&scene, &RenderOptions::default()).unwrap();
    for (x, y) in [(48, 20), (10, 45), (80, 25), (5, 2)] {
        let e = explain(&scene, x, y);
        let (n, d, a) = (c.get("normal").unwrap().pixel(x, y), c.get("depth").unwrap().pixel(x, y), c.get("albedo").unwrap().pixel(x, y));
        match e.surface {
            None => assert!(n == luxel::math::Vec3::ZERO && d.x == 0.0 && a == luxel::math::Vec3::ZERO),
            Some(s) => {
                assert!((n - s.point.n).abs().max_element() < 1e-6);
                let depth = (s.point.hit.point - scene.camera.position).dot(scene.camera.forward());
                assert!((d.x - depth).abs() < 1e-4 && d.x > 0.0);
                let kd = scene.materials[scene.objects[s.object].material].diffuse;
                assert!((a - kd).abs().max_element() < 1e-6);
            }
        }
    }
}

#[test]
fn explain_notes_on_an_escaping_ray_speak_of_no_surface() {
    // Pixel (0, 0) of the built-in scene sees only the background.
    let mut scene = small_default(1);
    assert!(explain(&scene, 0, 0).surface.is_none());
    for kind in [luxel::scene::IntegratorKind::Phong, luxel::scene::IntegratorKind::Whitted, luxel::scene::IntegratorKind::Raster] {
        scene.render.integrator = kind;
        let notes = explain(&scene, 0, 0).notes(&scene);
        assert!(notes.is_empty(), "{kind:?}: {notes:?}");
    }
    // The path integrator counts the ambient light as environment light there.
    scene.render.integrator = luxel::scene::IntegratorKind::Path;
    let notes = explain(&scene, 0, 0).notes(&scene);
    assert!(notes.iter().any(|n| n.contains("ambient lights")), "{notes:?}");
    assert!(notes.iter().all(|n| !n.contains("surface")), "{notes:?}");
}
