//! Shadows: a point behind an occluder receives only ambient light; the
//! ambient light casts no shadow; `shadows = false` lets light through.

mod common;

use luxel::math::Vec3;

/// A floor seen straight down, a small box hovering over the centre, and
/// one light of the given kind straight above.
fn scene(light: &str) -> luxel::scene::Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 21
        height = 21
        [camera]
        type = "orthographic"
        position = [0, 10, 0]
        look_at = [0, 0, 0]
        up = [0, 0, -1]
        height = 4
        [materials.floor]
        ambient = 0.25
        diffuse = 0.5
        [materials.occluder]
        ambient = 0.25
        diffuse = 0.5
        [[objects]]
        type = "plane"
        material = "floor"
        [[objects]]
        type = "quad"
        origin = [-0.5, 1, -0.5]
        edge_u = [0, 0, 1]
        edge_v = [1, 0, 0]
        material = "occluder"
        [[lights]]
        type = "ambient"
        intensity = 0.8
        {light}
        "#
    ))
}

#[test]
fn point_behind_occluder_gets_only_ambient() {
    // Look at the floor from below the occluder: remove it from camera view
    // by rendering the floor point directly through the integrator's parts.
    for light in [
        "[[lights]]\ntype = \"point\"\nposition = [0, 3, 0]\nintensity = 9",
        "[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]",
        "[[lights]]\ntype = \"spot\"\nposition = [0, 3, 0]\ndirection = [0, -1, 0]\nouter_angle = 60\nintensity = 9",
    ] {
        let s = scene(light);
        let floor_centre = Vec3::ZERO;
        let l = s.lights[1].incident(floor_centre).unwrap().l;
        assert_eq!(s.occluder(floor_centre, Vec3::Y, l, s.lights[1].incident(floor_centre).unwrap().distance), Some(1));
        // Render with the camera below the occluder's height so the floor is
        // visible under it.
        let mut s = s;
        s.camera = luxel::camera::Camera::new(Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), luxel::camera::Projection::Orthographic { height: 0.4 }).unwrap();
        let film = common::render_with(&s, None);
        let ambient_only = 0.25 * 0.8;
        for (i, px) in film.pixels().iter().enumerate() {
            assert!((f64::from(px[0]) - ambient_only).abs() < 1e-6, "{light}: pixel {i} = {px:?}, expected ambient {ambient_only}");
        }
        // Outside the shadow the floor is lit.
        let lit = s.lights[1].incident(Vec3::new(1.8, 0.0, 1.8)).unwrap();
        assert_eq!(s.occluder(Vec3::new(1.8, 0.0, 1.8), Vec3::Y, lit.l, lit.distance), None);
    }
}

#[test]
fn ambient_light_casts_no_shadow() {
    let s = scene("");
    let film = common::render_with(&s, None);
    // Every pixel, floor or occluder, shows ka·Ia and nothing else.
    for px in film.pixels() {
        assert!((f64::from(px[0]) - 0.2).abs() < 1e-7, "{px:?}");
    }
}

#[test]
fn shadows_false_lets_light_through() {
    let with = scene("[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nshadows = true");
    let without = scene("[[lights]]\ntype = \"directional\"\ndirection = [0, -1, 0]\nshadows = false");
    let mut cam = with.clone();
    cam.camera = luxel::camera::Camera::new(Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0), luxel::camera::Projection::Orthographic { height: 0.4 }).unwrap();
    let shadowed = common::render_with(&cam, None);
    let mut open = without.clone();
    open.camera = cam.camera;
    let lit = common::render_with(&open, None);
    assert!((shadowed.pixel(10, 10).x - 0.2).abs() < 1e-7);
    assert!((lit.pixel(10, 10).x - (0.2 + 0.5)).abs() < 1e-7);
}

#[test]
fn no_self_shadowing_acne_on_a_lit_sphere() {
    // Grazing light on a large sphere far from the origin: every pixel with
    // n·l > 0 must be lit (no speckles from the surface shadowing itself).
    let s = common::scene(
        r#"
        [render]
        width = 40
        height = 40
        [camera]
        position = [1000, 1000, 1010]
        look_at = [1000, 1000, 0]
        fov = 0.5
        [materials.m]
        ambient = 0
        diffuse = 1
        [[objects]]
        type = "sphere"
        center = [1000, 1000, 0]
        radius = 3
        material = "m"
        [[lights]]
        type = "directional"
        direction = [-1, 0, -0.05]
        "#,
    );
    let film = common::render_with(&s, None);
    let mut lit = 0;
    for j in 0..40 {
        for i in 0..40 {
            let ray = s.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, 40, 40);
            let Some(hit) = s.intersect(&ray, 0.0, f64::INFINITY) else { continue };
            let l = Vec3::new(1.0, 0.0, 0.05).normalize();
            let n_dot_l = hit.normal.dot(l);
            if n_dot_l > 1e-3 {
                assert!(film.pixel(i, j).x > 0.99 * n_dot_l, "acne at ({i}, {j})");
                lit += 1;
            }
        }
    }
    assert!(lit > 100);
}
