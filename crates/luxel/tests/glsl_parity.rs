//! GLSL parity: a Rust transcription of the lecture's fragment shader
//! (../shared/reference/gl/lecture.frag), fed the same n, l, v, gives the
//! same colour as the `phong` integrator wherever n·l > 0 — and, where
//! n·l ≤ 0, shows the highlight leak the shader has and Luxel gates off.

mod common;

use luxel::geometry::Hit;
use luxel::integrators::phong::{shade, ShadingPoint, Shadows};
use luxel::integrators::RayCount;
use luxel::math::Vec3;

/// The lecture's `main()`, line by line, in GLSL's `float` (f32).
fn lecture_frag(normal: [f32; 3], light_direction: [f32; 3], eye_direction: [f32; 3]) -> [f32; 3] {
    type F3 = glam::Vec3;
    let diffuse = F3::new(0.0, 1.0, 1.0);
    let ambient = F3::new(0.2, 0.2, 0.2);
    let specular = F3::new(0.7, 0.7, 0.7);
    let n = F3::from(normal).normalize();
    let l = F3::from(light_direction).normalize();
    let cos_theta = n.dot(l).clamp(0.0, 1.0);
    let e = F3::from(eye_direction).normalize();
    let r = (-l) - 2.0 * n.dot(-l) * n; // reflect(-l, n)
    let cos_alpha = e.dot(r).clamp(0.0, 1.0);
    let alpha = 64.0f32;
    (ambient + diffuse * cos_theta + specular * cos_alpha.powf(alpha)).to_array()
}

/// The lecture's scene: one point light of intensity 1 with no falloff, an
/// ambient light of intensity 1, the lecture's material.
fn lecture_scene(light: Vec3) -> luxel::scene::Scene {
    common::scene(&format!(
        r#"
        [materials.lecture]
        ambient = 0.2
        diffuse = [0, 1, 1]
        specular = 0.7
        shininess = 64
        [[objects]]
        type = "sphere"
        radius = 1
        material = "lecture"
        [[lights]]
        type = "ambient"
        intensity = 1
        [[lights]]
        type = "point"
        position = [{}, {}, {}]
        falloff = "none"
        intensity = 1
        shadows = false
        "#,
        light.x, light.y, light.z
    ))
}

#[test]
fn transcription_matches_the_shared_shader_source() {
    // Guard the transcription: the constants above are the shader's.
    let Some(path) = common::shared("reference/gl/lecture.frag") else { return };
    let src = std::fs::read_to_string(path).unwrap();
    for line in [
        "vec4 diffuse = vec4(0.0, 1.0, 1.0, 1.0);",
        "vec4 ambient = vec4(0.2,0.2,0.2,1.0);",
        "vec4 specular = vec4(0.7, 0.7, 0.7, 1.0);",
        "float cosTheta = clamp( dot( n,l ), 0,1 );",
        "vec3 R = reflect(-l,n);",
        "float cosAlpha = clamp( dot( E,R ), 0,1 );",
        "float alpha = 64;",
        "color = ambient + diffuse*cosTheta + specular*pow(cosAlpha,alpha);",
    ] {
        assert!(src.contains(line), "lecture.frag no longer contains `{line}`");
    }
}

#[test]
fn integrator_equals_the_lecture_shader_for_the_same_vectors() {
    // A deterministic spread of (n, l, v) triples.
    let mut rng = 0x1234_5678_u64;
    let mut next = move || {
        rng = luxel::sampling::mix64(rng);
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut unit = || loop {
        let v = Vec3::new(next(), next(), next());
        if v.length_squared() > 1e-3 && v.length_squared() <= 1.0 {
            break v.normalize();
        }
    };
    let (mut checked, mut leaks) = (0, 0);
    for _ in 0..20_000 {
        let (n, l, v) = (unit(), unit(), unit());
        if n.dot(v) <= 0.0 {
            continue; // the viewer must see the front side
        }
        // The surface point on the unit sphere with normal n, the light 3 m
        // along l, the eye along v.
        let p = n;
        let scene = lecture_scene(p + 3.0 * l);
        let hit = Hit { t: 1.0, point: p, normal: n, shading_normal: n, uv: [0.0; 2], front_face: true, object: 0, prim: luxel::math::PrimKey::NONE };
        let material = &scene.materials[0];
        let colors = material.colors_at(&scene.textures, hit.uv, hit.point);
        let point = ShadingPoint { hit, n, v, colors, time: 0.0 };
        let got = shade(&scene, &point, material, Shadows::Opaque, &mut RayCount::default(), |_| {});
        let glsl = lecture_frag(n.as_vec3().to_array(), l.as_vec3().to_array(), v.as_vec3().to_array());
        let glsl = Vec3::new(f64::from(glsl[0]), f64::from(glsl[1]), f64::from(glsl[2]));
        if n.dot(l) > 1e-6 {
            assert!((got - glsl).abs().max_element() < 2e-5, "n={n} l={l} v={v}: luxel {got} vs GLSL {glsl}");
            checked += 1;
        } else if n.dot(l) < -1e-6 {
            // Behind the terminator both give ambient + diffuse 0; the shader
            // alone may add its ungated highlight.
            assert!((got - Vec3::new(0.2, 0.2, 0.2)).abs().max_element() < 1e-12);
            assert!(glsl.x >= 0.2 - 1e-6);
            if glsl.x > 0.2 + 1e-6 {
                leaks += 1;
            }
        }
    }
    assert!(checked > 3000, "checked {checked}");
    assert!(leaks > 0, "expected the shader's ungated highlight to show somewhere");
}

#[test]
fn rendered_image_equals_the_shader_per_pixel() {
    // The lecture's frame set-up: eye (2, 1.5, 1.5), light (−1, 4, 4).
    let light = Vec3::new(-1.0, 4.0, 4.0);
    let eye = Vec3::new(2.0, 1.5, 1.5);
    let mut scene = lecture_scene(light);
    scene.camera = luxel::camera::Camera::new(eye, Vec3::ZERO, Vec3::Y, luxel::camera::Projection::Perspective { fov: 45f64.to_radians() }).unwrap();
    scene.render.width = 64;
    scene.render.height = 64;
    let film = common::render_with(&scene, None);
    let mut compared = 0;
    for j in 0..64 {
        for i in 0..64 {
            let ray = scene.camera.ray(f64::from(i) + 0.5, f64::from(j) + 0.5, 64, 64);
            let Some(hit) = scene.intersect(&ray, 0.0, f64::INFINITY) else {
                assert_eq!(film.pixel(i, j), Vec3::ZERO);
                continue;
            };
            let (n, l, v) = (hit.point.normalize(), (light - hit.point).normalize(), (eye - hit.point).normalize());
            if n.dot(l) <= 0.0 {
                continue;
            }
            let glsl = lecture_frag(n.as_vec3().to_array(), l.as_vec3().to_array(), v.as_vec3().to_array());
            let got = film.pixel(i, j);
            for c in 0..3 {
                assert!((got[c] - f64::from(glsl[c])).abs() < 2e-5, "({i}, {j}) channel {c}: {} vs {}", got[c], glsl[c]);
            }
            compared += 1;
        }
    }
    assert!(compared > 500, "{compared}");
}
