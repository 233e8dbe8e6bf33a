//! Mirrors and glass (the `whitted` integrator) and textures.

mod common;

use luxel::color::Color;
use luxel::integrators::whitted::split;
use luxel::materials::Material;
use luxel::math::{refract, Vec3};

#[test]
fn mirror_at_45_degrees_shows_the_side_object_mirrored() {
    // Camera looks down −z at a mirror in the plane x + z = 0 (normal (1, 0, 1)/√2),
    // which turns the view rays to +x, toward a sphere. The reference sees the
    // sphere directly, from the camera's mirror image (looking +x).
    let common = r#"
        [materials.mirror]
        ambient = 0
        diffuse = 0
        reflectivity = 1
        [materials.ball]
        ambient = 0.2
        diffuse = [0.2, 0.6, 0.9]
        specular = 0.5
        shininess = 20
        [[objects]]
        type = "sphere"
        center = [3, 0.3, -0.4]
        radius = 0.7
        material = "ball"
        [[lights]]
        type = "ambient"
        [[lights]]
        type = "directional"
        direction = [-0.2, -1, -0.1]
    "#;
    let mirrored = common::scene(&format!(
        r#"{common}
        [render]
        width = 48
        height = 48
        integrator = "whitted"
        [camera]
        type = "orthographic"
        position = [0, 0, 10]
        look_at = [0, 0, 0]
        height = 4
        [[objects]]
        type = "quad"
        origin = [-5, -5, 5]
        edge_u = [10, 0, -10]
        edge_v = [0, 10, 0]
        material = "mirror"
        "#
    ));
    let direct = common::scene(&format!(
        r#"{common}
        [render]
        width = 48
        height = 48
        integrator = "whitted"
        [camera]
        type = "orthographic"
        position = [-10, 0, 0]
        look_at = [0, 0, 0]
        height = 4
        "#
    ));
    let (a, b) = (common::render_with(&mirrored, None), common::render_with(&direct, None));
    let (mut same, mut lit) = (0, 0);
    for j in 0..48 {
        for i in 0..48 {
            let (p, q) = (a.pixel(i, j), b.pixel(47 - i, j));
            if (p - q).abs().max_element() < 1e-6 {
                same += 1;
            }
            lit += usize::from(q.y > 0.05);
        }
    }
    assert!(lit > 200, "the sphere is in view: {lit}");
    assert!(same >= 48 * 48 - 4, "{same} of {} pixels match the mirrored reference", 48 * 48);
}

#[test]
fn lateral_shift_through_a_glass_slab_equals_snell() {
    // An orthographic view through a tilted slab onto a black/white edge at x = 0.
    let (theta_deg, thickness, ior) = (35.0f64, 0.3, 1.5);
    let scene = common::scene(&format!(
        r#"
        [render]
        width = 2000
        height = 2
        integrator = "whitted"
        [camera]
        type = "orthographic"
        position = [0, 0, 10]
        look_at = [0, 0, 0]
        height = 0.002
        [materials.glass]
        ambient = 0
        diffuse = 0
        transmission = 1
        ior = {ior}
        [materials.white]
        ambient = 0
        diffuse = 0
        emission = 1
        [materials.black]
        ambient = 0
        diffuse = 0
        [[objects]]
        type = "box"
        min = [-5, -5, {h}]
        max = [5, 5, {t}]
        transform = {{ rotate = [0, {theta_deg}, 0] }}
        material = "glass"
        [[objects]]
        type = "quad"
        origin = [0, -1, -3]
        edge_u = [5, 0, 0]
        edge_v = [0, 2, 0]
        material = "white"
        [[objects]]
        type = "quad"
        origin = [-5, -1, -3]
        edge_u = [5, 0, 0]
        edge_v = [0, 2, 0]
        material = "black"
        "#,
        h = -thickness / 2.0,
        t = thickness / 2.0
    ));
    let film = common::render_with(&scene, None);
    let first_white = (0..2000).find(|&i| film.pixel(i, 0).x > 0.5).expect("the white half is visible");
    let pixel = 0.002 * 1000.0 / 2000.0; // 1 mm
    let edge_x = -1.0 + f64::from(first_white) * pixel;
    // Snell: the ray leaves parallel, shifted sideways by T sin(θ − θt) / cos θt.
    let theta = theta_deg.to_radians();
    let theta_t = (theta.sin() / ior).asin();
    let shift = thickness * (theta - theta_t).sin() / theta_t.cos();
    // Rotating the slab by +θ about y shifts rays toward +x: the edge appears at −shift.
    assert!((edge_x.abs() - shift).abs() <= 1.5 * pixel, "edge at {edge_x}, Snell's shift {shift}");
    assert!(shift > 0.05);
}

fn glass(fresnel: bool) -> Material {
    Material { transmission: Color::ONE, reflectivity: Color::splat(0.1), ior: 1.5, fresnel, ..Material::default() }
}

#[test]
fn beyond_the_critical_angle_light_reflects_totally() {
    let critical = (1.0f64 / 1.5).asin();
    for fresnel in [true, false] {
        let m = if fresnel { glass(true) } else { Material { reflectivity: Color::splat(0.2), transmission: Color::splat(0.8), ..glass(false) } };
        for angle in [critical + 0.01, critical + 0.3, 1.5] {
            let w = split(&m, angle.cos(), 1.5, 1.0);
            assert_eq!(w.kt, Color::ZERO, "fresnel {fresnel} at {angle}");
            assert!((w.kr - Color::ONE).abs().max_element() < 1e-12, "all light reflects: {:?}", w.kr);
            let d = Vec3::new(angle.sin(), -angle.cos(), 0.0);
            assert!(refract(d, Vec3::Y, 1.5).is_none());
        }
        let below = split(&m, (critical - 0.05).cos(), 1.5, 1.0);
        assert!(below.kt != Color::ZERO);
    }
}

#[test]
fn fresnel_reflectance_matches_published_values() {
    // Unpolarised reflectance, (Rs + Rp)/2, from the Fresnel equations as
    // tabulated for air–glass (n = 1.5) and air–water (n = 1.333) (Hecht,
    // Optics, §4.6; computed independently of Luxel to six places).
    let m = glass(true);
    let cases = [
        (1.0, 1.5, 0.0, 0.040000),
        (1.0, 1.5, 45.0, 0.050240),
        (1.0, 1.5, 60.0, 0.089187),
        (1.0, 1.5, 56.3099, 0.073964), // Brewster's angle: Rp = 0, R = Rs/2
        (1.0, 1.5, 80.0, 0.387704),
        (1.5, 1.0, 30.0, 0.055190),
        (1.5, 1.0, 41.0, 0.379751),
        (1.5, 1.0, 42.0, 1.0), // past the critical angle, 41.81°
        (1.0, 1.333, 0.0, 0.020373),
    ];
    for (a, b, deg, want) in cases {
        let w = split(&m, f64::to_radians(deg).cos(), a, b);
        assert!((w.kr.x - want).abs() < 2e-6, "{a} → {b} at {deg}°: kr {} against {want}", w.kr.x);
        // A clear glass passes what it does not reflect.
        assert!((w.kt.x - (1.0 - want)).abs() < 2e-6, "{a} → {b} at {deg}°: kt {}", w.kt.x);
    }
}

#[test]
fn depth_limit_terminates_between_facing_mirrors() {
    for depth in [1u32, 3, 8] {
        let scene = common::scene(&format!(
            r#"
            [render]
            width = 6
            height = 6
            integrator = "whitted"
            max_depth = {depth}
            [camera]
            type = "orthographic"
            position = [0, 0, 0]
            look_at = [0, 0, -1]
            height = 0.5
            [materials.mirror]
            ambient = 0.1
            diffuse = 0
            reflectivity = 0.9
            [[objects]]
            type = "plane"
            point = [0, 0, -1]
            normal = [0, 0, 1]
            material = "mirror"
            [[objects]]
            type = "plane"
            point = [0, 0, 1]
            normal = [0, 0, -1]
            material = "mirror"
            [[lights]]
            type = "ambient"
            "#
        ));
        let (film, stats) = luxel::render::render(&scene, &luxel::render::RenderOptions::default()).unwrap();
        // Every path bounces until the limit: `depth` rays per pixel.
        assert_eq!(stats.rays.camera_and_bounce, 36 * u64::from(depth));
        // Each bounce adds the mirror's ambient 0.1, weighted 0.9 per reflection.
        let want: f64 = (0..depth).map(|k| 0.1 * 0.9f64.powi(k as i32)).sum();
        assert!((film.pixel(3, 3).x - want).abs() < 1e-6, "depth {depth}: {} vs {want}", film.pixel(3, 3).x);
    }
}

#[test]
fn uv_mapped_quad_reproduces_its_texture_pixel_for_pixel() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("texture-1to1");
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (16u32, 8u32);
    let rgb: Vec<u8> = (0..w * h * 3).map(|i| ((i * 37 + i / 3 * 11) % 256) as u8).collect();
    luxel::film::write_png_rgb8(&dir.join("tex.png"), w, h, &rgb).unwrap();
    let toml = format!(
        r#"
        [render]
        width = {w}
        height = {h}
        [camera]
        type = "orthographic"
        position = [0, 0, 5]
        look_at = [0, 0, 0]
        height = {h}
        [materials.screen]
        ambient = 1
        diffuse = 0
        ambient_texture = "tex.png"
        [[objects]]
        type = "quad"
        origin = [{x0}, {y0}, 0]
        edge_u = [{w}, 0, 0]
        edge_v = [0, {h}, 0]
        material = "screen"
        [[lights]]
        type = "ambient"
        "#,
        x0 = -f64::from(w) / 2.0,
        y0 = -f64::from(h) / 2.0
    );
    let path = dir.join("s.toml");
    std::fs::write(&path, toml).unwrap();
    let scene = luxel::scene::load(&path).unwrap();
    let film = common::render_with(&scene, None);
    let out = luxel::film::to_srgb8(&film, &luxel::film::OutputOptions::default());
    assert_eq!(out, rgb, "the rendered quad is the texture, byte for byte");
}

#[test]
fn exr_and_jpeg_textures_load() {
    use luxel::textures::{ImageTexture, Wrap};
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("texture-formats");
    std::fs::create_dir_all(&dir).unwrap();
    // EXR holds linear values as they are, even above 1.
    let mut film = luxel::film::Film::new(2, 1).unwrap();
    film.pixels_mut().copy_from_slice(&[[0.25, 2.5, 0.0], [1.0, 0.5, 0.125]]);
    luxel::film::write_image(&film, &dir.join("t.exr"), &luxel::film::OutputOptions::default()).unwrap();
    let t = ImageTexture::load(&dir.join("t.exr"), true, Wrap::Clamp).unwrap();
    assert_eq!((t.width, t.height), (2, 1));
    assert_eq!(t.eval([0.25, 0.5]), Color::new(0.25, 2.5, 0.0));
    assert_eq!(t.eval([0.75, 0.5]), Color::new(1.0, 0.5, 0.125));
    // JPEG (lossy) decodes to about its sRGB colour.
    let img = image::RgbImage::from_pixel(8, 8, image::Rgb([200, 100, 50]));
    img.save(dir.join("t.jpg")).unwrap();
    let j = ImageTexture::load(&dir.join("t.jpg"), true, Wrap::Repeat).unwrap();
    let want = Color::new(200.0, 100.0, 50.0).map(|c| luxel::color::srgb_to_linear(c / 255.0));
    assert!((j.eval([0.5, 0.5]) - want).abs().max_element() < 0.02, "{:?}", j.eval([0.5, 0.5]));
    assert!(ImageTexture::load(&dir.join("none.png"), true, Wrap::Repeat).is_err());
}
