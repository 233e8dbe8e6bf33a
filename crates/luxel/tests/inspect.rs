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

#[test]
fn components_add_up_to_the_picture() {
    for spp in [1, 4] {
        let scene = small_default(spp);
        let film = common::render_with(&scene, None);
        let (c, _) = render_components(&scene, &RenderOptions::default()).unwrap();
        assert_eq!(c.lights.len(), scene.lights.len());
        let mut lit = [0usize; 4];
        for (i, px) in film.pixels().iter().enumerate() {
            let by_term = [&c.emission, &c.ambient, &c.diffuse, &c.specular, &c.background].iter().map(|f| f.pixels()[i]).fold([0.0f32; 3], |a, b| [a[0] + b[0], a[1] + b[1], a[2] + b[2]]);
            let by_light = c.lights.iter().map(|f| f.pixels()[i]).chain([c.emission.pixels()[i], c.ambient.pixels()[i], c.background.pixels()[i]]).fold([0.0f32; 3], |a, b| [a[0] + b[0], a[1] + b[1], a[2] + b[2]]);
            for ch in 0..3 {
                assert!((by_term[ch] - px[ch]).abs() < 2e-6, "spp {spp} pixel {i}: terms {by_term:?} vs {px:?}");
                assert!((by_light[ch] - px[ch]).abs() < 2e-6, "spp {spp} pixel {i}: lights {by_light:?} vs {px:?}");
            }
            for (k, f) in c.lights.iter().enumerate() {
                lit[k] += usize::from(f.pixels()[i][1] > 0.0);
            }
        }
        // The ambient light's own image is black; every other light lights something.
        assert_eq!(lit[0], 0);
        assert!(lit[1..].iter().all(|&n| n > 100), "{lit:?}");
    }
}

#[test]
fn normal_depth_and_albedo_are_the_surface_s() {
    let scene = small_default(1);
    let (c, _) = render_components(&scene, &RenderOptions::default()).unwrap();
    for (x, y) in [(48, 20), (10, 45), (80, 25), (5, 2)] {
        let e = explain(&scene, x, y);
        let (n, d, a) = (c.normal.pixel(x, y), c.depth.pixel(x, y), c.albedo.pixel(x, y));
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
