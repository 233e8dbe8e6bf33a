//! `--integrator raster`: the rasteriser's image against the `phong`
//! integrator's ray-cast one, shadow maps without acne, MSAA, the three
//! shading modes, clipping and determinism.

mod common;

use luxel::film::Film;
use luxel::raster::pipeline::Shading;
use luxel::render::{render, RenderOptions};
use luxel::scene::{IntegratorKind, Scene};

fn builtin() -> Scene {
    luxel::scene::default_scene()
}

fn draw(scene: &Scene, integrator: IntegratorKind, edit: impl FnOnce(&mut Scene)) -> Film {
    let mut s = scene.clone();
    s.render.integrator = integrator;
    s.render.spp = 1;
    edit(&mut s);
    render(&s, &RenderOptions::default()).unwrap().0
}

/// Per-pixel largest channel difference.
fn differences(a: &Film, b: &Film) -> Vec<f32> {
    a.pixels().iter().zip(b.pixels()).map(|(p, q)| (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f32::max)).collect()
}

/// The share of pixels whose channels all agree to `tolerance`.
fn share_within(a: &Film, b: &Film, tolerance: f32) -> f64 {
    let d = differences(a, b);
    d.iter().filter(|&&x| x <= tolerance).count() as f64 / d.len() as f64
}

fn small(scene: &mut Scene) {
    scene.render.width = 320;
    scene.render.height = 180;
}

#[test]
fn raster_equals_the_ray_cast_phong_image_without_shadows() {
    // The built-in scene (spheres, a plane, every kind of light), shadows off.
    let mut scene = builtin();
    for light in &mut scene.lights {
        light.shadows = false;
    }
    small(&mut scene);
    let ray_cast = draw(&scene, IntegratorKind::Phong, |_| {});
    let raster = draw(&scene, IntegratorKind::Raster, |s| s.render.raster.sphere_stacks = 256);
    let share = share_within(&ray_cast, &raster, 1e-3);
    let worst = differences(&ray_cast, &raster).into_iter().fold(0f32, f32::max);
    assert!(share >= 0.995, "only {:.3} % of pixels within 1e-3 (worst {worst})", 100.0 * share);
}

#[test]
fn shadow_maps_agree_with_shadow_rays_but_at_shadow_edges_and_show_no_acne() {
    // The built-in scene keeps only its directional and spot lights' shadows
    // (the rasteriser has no point-light shadows).
    let mut scene = builtin();
    for light in &mut scene.lights {
        if matches!(light.kind, luxel::lights::LightKind::Point(_)) {
            light.shadows = false;
        }
    }
    small(&mut scene);
    let ray_cast = draw(&scene, IntegratorKind::Phong, |_| {});
    let raster = draw(&scene, IntegratorKind::Raster, |s| {
        s.render.raster.sphere_stacks = 256;
        s.render.raster.shadow_maps = true;
    });
    let unshadowed = draw(&scene, IntegratorKind::Raster, |s| s.render.raster.sphere_stacks = 256);
    let d = differences(&ray_cast, &raster);
    let off = d.iter().filter(|&&x| x > 1e-2).count();
    assert!((off as f64) < 0.01 * d.len() as f64, "{off} pixels differ by more than 1e-2");
    // The shadows are really there: without the maps, many pixels differ.
    let d0 = differences(&ray_cast, &unshadowed);
    let shadowed = d0.iter().filter(|&&x| x > 1e-2).count();
    assert!(shadowed > 10 * off.max(1), "shadowed {shadowed}, mismatched {off}");
}

#[test]
fn msaa_softens_edges_only() {
    let mut scene = builtin();
    small(&mut scene);
    let one = draw(&scene, IntegratorKind::Raster, |_| {});
    let four = draw(&scene, IntegratorKind::Raster, |s| s.render.raster.msaa = 4);
    let d = differences(&one, &four);
    // Silhouettes change; inside a surface a pixel on an edge between two
    // triangles is shaded on both at its centre, which changes it by far
    // less than 1e-3.
    let changed = d.iter().filter(|&&x| x > 1e-3).count();
    assert!(changed > 100, "{changed}");
    assert!((changed as f64) < 0.05 * d.len() as f64, "{changed} pixels changed");
}

#[test]
fn flat_gouraud_and_phong_agree_where_lighting_is_uniform_and_differ_on_spheres() {
    let toml = r#"
        [render]
        width = 64
        height = 64
        integrator = "raster"
        [camera]
        position = [0, 0, 4]
        fov = 50
        [materials.m]
        ambient = 0.1
        diffuse = 0.7
        specular = 0.3
        shininess = 8
        [[objects]]
        type = "quad"
        origin = [-1, -1, 0]
        edge_u = [2, 0, 0]
        edge_v = [0, 2, 0]
        material = "m"
        [[lights]]
        type = "directional"
        direction = [0.3, -0.2, -1]
        [[lights]]
        type = "ambient"
        intensity = 1
    "#;
    // A directional light on a flat face lights it uniformly, so per face,
    // per vertex and per fragment agree — without the specular term, which
    // varies with the view direction.
    let mut no_spec = common::scene(toml);
    no_spec.materials[0].specular = luxel::color::Color::ZERO;
    let modes = [Shading::Flat, Shading::Gouraud, Shading::Phong].map(|m| draw(&no_spec, IntegratorKind::Raster, |s| s.render.raster.shading = m));
    for other in &modes[1..] {
        let d = differences(&modes[0], other);
        assert!(d.iter().all(|&x| x < 1e-5), "worst {}", d.iter().fold(0f32, |a, &b| a.max(b)));
    }
    // A coarse sphere: flat shading has one colour per face, Phong many more.
    let sphere = toml.replace("type = \"quad\"\n        origin = [-1, -1, 0]\n        edge_u = [2, 0, 0]\n        edge_v = [0, 2, 0]", "type = \"sphere\"\n        center = [0, 0, 0]\n        radius = 1");
    let mut s = common::scene(&sphere);
    s.render.raster.sphere_stacks = 6;
    let count = |f: &Film| {
        let mut v: Vec<[u32; 3]> = f.pixels().iter().map(|p| p.map(f32::to_bits)).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    };
    let flat = draw(&s, IntegratorKind::Raster, |s| s.render.raster.shading = Shading::Flat);
    let phong = draw(&s, IntegratorKind::Raster, |s| s.render.raster.shading = Shading::Phong);
    let gouraud = draw(&s, IntegratorKind::Raster, |s| s.render.raster.shading = Shading::Gouraud);
    // 6 stacks × 12 slices: 120 faces, plus the background.
    assert!(count(&flat) <= 121, "{}", count(&flat));
    assert!(count(&phong) > 3 * count(&flat) && count(&gouraud) > 3 * count(&flat), "{} {} {}", count(&flat), count(&gouraud), count(&phong));
    assert!(differences(&phong, &gouraud).iter().any(|&x| x > 1e-2));
}

#[test]
fn clipping_at_the_near_plane_keeps_what_is_in_front() {
    // The camera stands inside a box: every face crosses the near plane or
    // lies beside the camera; the raster image still equals the ray cast.
    let toml = r#"
        [render]
        width = 96
        height = 64
        [camera]
        position = [0, 0, 0]
        look_at = [0.3, 0.1, -1]
        fov = 100
        near = 0.01
        [materials.two]
        ambient = 0.2
        diffuse = 0.6
        two_sided = true
        [[objects]]
        type = "box"
        min = [-2, -1, -3]
        max = [2, 1.5, 2]
        material = "two"
        [[lights]]
        type = "point"
        position = [0.5, 0.8, -1]
        shadows = false
        [[lights]]
        type = "ambient"
    "#;
    let scene = common::scene(toml);
    let ray_cast = draw(&scene, IntegratorKind::Phong, |_| {});
    let raster = draw(&scene, IntegratorKind::Raster, |_| {});
    let share = share_within(&ray_cast, &raster, 1e-3);
    assert!(share >= 0.99, "only {:.3} % of pixels within 1e-3", 100.0 * share);
}

#[test]
fn raster_images_do_not_depend_on_threads() {
    let mut scene = builtin();
    small(&mut scene);
    scene.render.integrator = IntegratorKind::Raster;
    scene.render.raster.shadow_maps = true;
    scene.render.raster.msaa = 4;
    let one = common::render_with(&scene, Some(1));
    let two = common::render_with(&scene, Some(2));
    let three = common::render_with(&scene, Some(3));
    assert!(one.pixels() == two.pixels() && two.pixels() == three.pixels());
}

#[test]
fn gouraud_and_flat_shading_show_a_spot_light_s_pool_on_the_ground_plane() {
    // A spot light's pool on an infinite plane: two 10 km triangles would
    // light it only at their far corners, so Gouraud showed no pool at all.
    let toml = r#"
        [render]
        width = 64
        height = 48
        integrator = "raster"
        [camera]
        position = [0, 3, 6]
        look_at = [0, 0, 0]
        fov = 45
        [materials.m]
        ambient = 0
        diffuse = 0.8
        specular = 0
        [[objects]]
        type = "plane"
        material = "m"
        [[lights]]
        type = "spot"
        position = [0, 2, 0]
        direction = [0, -1, 0]
        intensity = 10
        inner_angle = 20
        outer_angle = 28
    "#;
    let scene = common::scene(toml);
    let centre = |f: &Film| {
        // The brightest pixel and the mean of the image.
        let px = f.pixels();
        (px.iter().map(|p| p[1]).fold(0f32, f32::max), px.iter().map(|p| p[1]).sum::<f32>() / px.len() as f32)
    };
    let (phong_max, phong_mean) = centre(&draw(&scene, IntegratorKind::Raster, |s| s.render.raster.shading = Shading::Phong));
    assert!(phong_max > 0.5, "{phong_max}");
    for mode in [Shading::Gouraud, Shading::Flat] {
        let (max, mean) = centre(&draw(&scene, IntegratorKind::Raster, |s| s.render.raster.shading = mode));
        assert!(max > 0.7 * phong_max, "{mode:?}: brightest {max} against Phong's {phong_max}");
        assert!((mean - phong_mean).abs() < 0.25 * phong_mean, "{mode:?}: mean {mean} against Phong's {phong_mean}");
    }
}

#[test]
fn a_timed_render_of_the_raster_integrator_is_the_rasterised_frame() {
    // Not a ray-traced image under the rasteriser's name.
    let mut scene = builtin();
    small(&mut scene);
    scene.render.integrator = IntegratorKind::Raster;
    scene.render.raster.shading = Shading::Gouraud;
    let frame = luxel::render::render(&scene, &luxel::render::RenderOptions::default()).unwrap().0;
    let timed = luxel::render::render_for(&scene, &luxel::render::RenderOptions::default(), std::time::Duration::from_millis(50)).unwrap();
    assert_eq!(timed.film, frame);
    assert_eq!(timed.spp, 1);
}
