//! Time: motion blur against its closed form, a shutter on a still scene,
//! a spinning sphere's symmetry, and keyframes at their key times.

mod common;

fn row(film: &luxel::film::Film, y: u32) -> Vec<f64> {
    (0..film.width()).map(|x| f64::from(film.pixels()[(y * film.width() + x) as usize][0])).collect()
}

/// A unit-wide square (ambient 1, nothing else) seen by an orthographic
/// camera 8 m wide over 256 pixels, moving 4 m along x while the shutter
/// is open (`shutter`), lit by an ambient light of 1.
fn moving_square(shutter: &str, spp: u32) -> luxel::scene::Scene {
    common::scene(&moving_square_text(shutter, spp, QUAD))
}

/// The square as a quad.
const QUAD: &str = "type = \"quad\"\norigin = [-3, -1, 0]\nedge_u = [1, 0, 0]\nedge_v = [0, 2, 0]";

/// [`moving_square`]'s file with the square given by `shape`'s keys.
fn moving_square_text(shutter: &str, spp: u32, shape: &str) -> String {
    format!(
        r#"
        [render]
        width = 256
        height = 4
        spp = {spp}
        integrator = "phong"
        [camera]
        type = "orthographic"
        position = [0, 0, 5]
        look_at = [0, 0, 0]
        height = 0.125
        shutter = {shutter}
        [materials.m]
        ambient = 1
        diffuse = 0
        [[objects]]
        {shape}
        material = "m"
        transform = [{{ time = 0, translate = [0, 0, 0] }}, {{ time = 1, translate = [4, 0, 0] }}]
        [[lights]]
        type = "ambient"
        intensity = 1
        "#
    )
}

#[test]
fn a_square_moving_at_constant_speed_smears_into_the_closed_form_ramp() {
    let film = common::render_with(&moving_square("[0, 1]", 256), None);
    // At x the square (from −3 + 4t to −2 + 4t) is seen for the fraction of
    // t ∈ [0, 1] with −3 + 4t ≤ x ≤ −2 + 4t: a ramp up over [−3, −2], a
    // plateau of ¼ over [−2, 1], a ramp down over [1, 2]. Each pixel is its
    // mean over the pixel's width (8 m / 256).
    let coverage = |x: f64| (((x + 3.0) / 4.0).min(1.0) - ((x + 2.0) / 4.0).max(0.0)).max(0.0);
    let px = 8.0 / 256.0;
    let mut worst = 0.0f64;
    for (i, got) in row(&film, 1).into_iter().enumerate() {
        let x0 = -4.0 + i as f64 * px;
        let want = (0..1000).map(|k| coverage(x0 + (f64::from(k) + 0.5) / 1000.0 * px)).sum::<f64>() / 1000.0;
        worst = worst.max((got - want).abs());
    }
    // Within 1 % of the full value (1) at every pixel.
    assert!(worst < 0.01, "worst pixel off by {worst}");
}

#[test]
fn a_closed_shutter_sees_the_object_where_its_keys_put_it() {
    // shutter = [t, t]: the square at 4t, sharp.
    for (t, left) in [(0.0, -3.0), (0.5, -1.0), (1.0, 1.0)] {
        let film = common::render_with(&moving_square(&format!("[{t}, {t}]"), 1), None);
        let lit: Vec<usize> = row(&film, 1).iter().enumerate().filter(|(_, v)| **v > 0.5).map(|(i, _)| i).collect();
        let first = ((left + 4.0) / (8.0 / 256.0)) as usize;
        assert_eq!((lit[0], *lit.last().unwrap()), (first, first + 31), "t = {t}");
    }
}

fn sphere_scene(extra_camera: &str, transform: &str, spectral: bool) -> luxel::scene::Scene {
    common::scene(&sphere_text(extra_camera, transform, spectral))
}

/// [`sphere_scene`]'s file: a checkered sphere on a checkered floor.
fn sphere_text(extra_camera: &str, transform: &str, spectral: bool) -> String {
    format!(
        r##"
        [render]
        width = 48
        height = 48
        spp = 16
        integrator = "path"
        spectral = {spectral}
        [camera]
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov = 35
        {extra_camera}
        [materials.checker]
        diffuse = 0.8
        diffuse_texture = {{ checker = ["#ffffff", "#102040"], scale = 8 }}
        [[objects]]
        type = "sphere"
        radius = 1
        material = "checker"
        {transform}
        [[objects]]
        type = "plane"
        point = [0, -1, 0]
        normal = [0, 1, 0]
        material = "checker"
        [[lights]]
        type = "point"
        position = [0, 0, 6]
        intensity = 30
        "##
    )
}

#[test]
fn a_still_scene_with_an_open_shutter_is_the_unblurred_render() {
    for spectral in [false, true] {
        let still = common::render_with(&sphere_scene("", "", spectral), None);
        let open = common::render_with(&sphere_scene("shutter = [0, 0.04]", "", spectral), None);
        assert_eq!(still.pixels(), open.pixels(), "spectral {spectral}");
    }
}

#[test]
fn keyframes_at_a_key_time_render_as_that_keys_transform() {
    let key = "{ time = 0.5, translate = [0.3, 0.1, 0], rotate = [20, 40, 10], scale = 0.8 }";
    let moving = sphere_scene("shutter = [0.5, 0.5]", &format!("transform = [{{ time = 0, rotate = [0, 0, 0] }}, {key}, {{ time = 1, rotate = [0, 90, 0] }}]"), false);
    let fixed = sphere_scene("", "transform = { translate = [0.3, 0.1, 0], rotate = [20, 40, 10], scale = 0.8 }", false);
    let (a, b) = (common::render_with(&moving, None), common::render_with(&fixed, None));
    let diff = a.pixels().iter().zip(b.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0f32, f32::max)).fold(0.0, f32::max);
    assert!(diff < 1e-5, "{diff}");
}

#[test]
fn a_sphere_spinning_about_the_view_axis_blurs_into_a_rotationally_symmetric_image() {
    let spin = "transform = [{ time = 0, rotate = [0, 0, 0] }, { time = 0.25, rotate = [0, 0, 90] }, { time = 0.5, rotate = [0, 0, 180] }, { time = 0.75, rotate = [0, 0, 270] }, { time = 1, rotate = [0, 0, 360] }]";
    let scene = |shutter: &str| {
        // Only the sphere, lit along the view axis.
        let text = sphere_text(shutter, spin, false);
        let floor = text.find("[[objects]]\n        type = \"plane\"").unwrap();
        let lights = text.find("[[lights]]").unwrap();
        let mut s = common::scene(&format!("{}{}", &text[..floor], &text[lights..]));
        s.render.spp = 256;
        s
    };
    let asymmetry = |film: &luxel::film::Film| {
        // The image against itself turned by 90° about its centre.
        let n = film.width();
        let px = film.pixels();
        let mut sum = 0.0;
        for y in 0..n {
            for x in 0..n {
                let (p, q) = (px[(y * n + x) as usize][0], px[(x * n + (n - 1 - y)) as usize][0]);
                sum += f64::from((p - q).abs());
            }
        }
        sum / f64::from(n * n)
    };
    let still = asymmetry(&common::render_with(&scene(""), None));
    let spun = asymmetry(&common::render_with(&scene("shutter = [0, 1]"), None));
    assert!(still > 0.02, "the checker is not symmetric when still: {still}");
    assert!(spun < 0.1 * still, "spun {spun} vs still {still}");
}

#[test]
fn keyframes_that_cannot_be_interpolated_are_refused_where_they_are() {
    let bad = |transform: &str| {
        let text = format!("[[objects]]\ntype = \"sphere\"\nradius = 1\ntransform = {transform}\n");
        luxel::scene::parse(&text, "t.toml", luxel::scene::SourceFormat::Toml).unwrap_err().to_string()
    };
    assert!(bad("[{ time = 1 }, { time = 0 }]").contains("increasing `time`"), "{}", bad("[{ time = 1 }, { time = 0 }]"));
    assert!(bad("[{ translate = [0, 0, 0] }, { time = 1 }]").contains("time"));
    assert!(bad("[{ time = 0, matrix = 1 }, { time = 1 }]").contains("matrix"));
}

/// The checkered sphere with the camera's `position` and the point light's
/// `position` given as `camera_position` and `light_position` (a value or
/// keyframes), the shutter as `shutter`.
fn moving_view(camera_position: &str, light_position: &str, shutter: &str) -> luxel::scene::Scene {
    let text = sphere_text(&format!("shutter = {shutter}"), "", false)
        .replace("position = [0, 0, 4]", &format!("position = {camera_position}"))
        .replace("position = [0, 0, 6]", &format!("position = {light_position}"));
    common::scene(&text)
}

#[test]
fn camera_and_light_keyframes_at_a_key_time_are_the_still_scene_there() {
    let camera = "[{ time = 0, value = [0, 0, 4] }, { time = 1, value = [1.5, 0.5, 3.5] }, { time = 2, value = [0, 2, 3] }]";
    let light = "[{ time = 0, value = [0, 0, 6] }, { time = 1, value = [3, 2, 4] }, { time = 2, value = [-3, 3, 4] }]";
    for (t, cam, lamp) in [(0.0, "[0, 0, 4]", "[0, 0, 6]"), (1.0, "[1.5, 0.5, 3.5]", "[3, 2, 4]"), (1.5, "[0.75, 1.25, 3.25]", "[0, 2.5, 4]")] {
        let moving = common::render_with(&moving_view(camera, light, &format!("[{t}, {t}]")), None);
        let still = common::render_with(&moving_view(cam, lamp, "[0, 0]"), None);
        let diff = moving.pixels().iter().zip(still.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0f32, f32::max)).fold(0.0, f32::max);
        assert!(diff < 1e-5, "t = {t}: {diff}");
    }
}

#[test]
fn a_moving_light_blurs_into_the_mean_of_its_instants() {
    // Light is linear in time: the blurred image's mean is the mean over
    // instants of the still images' means.
    let light = "[{ time = 0, value = [-4, 1, 5] }, { time = 1, value = [4, 1, 5] }]";
    let mut blurred = moving_view("[0, 0, 4]", light, "[0, 1]");
    blurred.render.spp = 256;
    let mean = |f: &luxel::film::Film| f.pixels().iter().map(|p| f64::from(p[0] + p[1] + p[2])).sum::<f64>() / f.pixels().len() as f64;
    let got = mean(&common::render_with(&blurred, None));
    let n = 16;
    let want = (0..n)
        .map(|i| {
            let t = (f64::from(i) + 0.5) / f64::from(n);
            let mut s = moving_view("[0, 0, 4]", light, &format!("[{t}, {t}]"));
            s.render.spp = 16;
            mean(&common::render_with(&s, None))
        })
        .sum::<f64>()
        / f64::from(n);
    assert!((got - want).abs() < 0.01 * want, "blurred {got}, mean of instants {want}");
}

/// A scene file in a fresh folder with `files` beside it.
fn scene_with_files(name: &str, text: &str, files: &[(&str, &str)]) -> luxel::scene::Scene {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, contents) in files {
        std::fs::write(dir.join(file), contents).unwrap();
    }
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    luxel::scene::load(&dir.join("scene.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_moving_mesh_smears_into_the_same_closed_form_ramp() {
    // The moving square of the first test as a two-triangle OBJ mesh.
    let square = "v -3 -1 0\nv -2 -1 0\nv -2 1 0\nv -3 1 0\nf 1 2 3\nf 1 3 4\n";
    let toml = moving_square_text("[0, 1]", 256, "type = \"mesh\"\nfile = \"square.obj\"");
    let scene = scene_with_files("moving-mesh-ramp", &toml, &[("square.obj", square)]);
    assert!(matches!(scene.objects[0].shape, luxel::geometry::Shape::Instance(_)));
    let mesh = common::render_with(&scene, None);
    let quad = common::render_with(&moving_square("[0, 1]", 256), None);
    // The same smear as the analytic quad's, sample for sample.
    let worst = row(&mesh, 1).iter().zip(row(&quad, 1)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn a_moving_mesh_at_a_key_time_renders_as_that_keys_transform() {
    // A tetrahedron, smooth-shaded, turned and moved.
    let tet = "v 0 1 0\nv -1 -0.6 0.6\nv 1 -0.6 0.6\nv 0 -0.6 -1\nvn 0 1 0\nvn -0.816497 -0.408248 0.408248\nvn 0.816497 -0.408248 0.408248\nvn 0 -0.406138 -0.913812\nf 1//1 2//2 3//3\nf 1//1 3//3 4//4\nf 1//1 4//4 2//2\nf 2//2 4//4 3//3\n";
    let scene = |transform: &str, shutter: &str| {
        let toml = format!(
            r#"
            [render]
            width = 64
            height = 64
            spp = 1
            integrator = "phong"
            [camera]
            position = [0, 0.5, 4]
            fov = 40
            shutter = {shutter}
            [materials.m]
            diffuse = [0.7, 0.5, 0.3]
            specular = 0.3
            shininess = 20
            [[objects]]
            type = "mesh"
            file = "tet.obj"
            material = "m"
            transform = {transform}
            [[objects]]
            type = "plane"
            point = [0, -1, 0]
            normal = [0, 1, 0]
            [[lights]]
            type = "point"
            position = [2, 3, 3]
            intensity = 20
            "#
        );
        scene_with_files("moving-mesh-key", &toml, &[("tet.obj", tet)])
    };
    let moving = scene("[{ time = 0, rotate = [0, 0, 0] }, { time = 1, translate = [0.3, 0.2, 0], rotate = [10, 50, 0], scale = 0.9 }, { time = 2 }]", "[1, 1]");
    let fixed = scene("{ translate = [0.3, 0.2, 0], rotate = [10, 50, 0], scale = 0.9 }", "[0, 0]");
    let (a, b) = (common::render_with(&moving, None), common::render_with(&fixed, None));
    // The still mesh is stored placed, in f32; the moving one in its own
    // space: they agree but for rounding, at most at a few edge pixels.
    let diffs: Vec<f32> = a.pixels().iter().zip(b.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0f32, f32::max)).collect();
    let off = diffs.iter().filter(|d| **d > 1e-3).count();
    let mean = diffs.iter().sum::<f32>() / diffs.len() as f32;
    let worst = diffs.iter().fold(0.0f32, |a, &b| a.max(b));
    assert!(off <= 8 && mean < 1e-4, "{off} pixels off, mean difference {mean}, worst {worst}");
    // And it moves: at time 0 it is elsewhere.
    let early = common::render_with(&scene("[{ time = 0, rotate = [0, 0, 0] }, { time = 1, translate = [0.3, 0.2, 0], rotate = [10, 50, 0], scale = 0.9 }, { time = 2 }]", "[0, 0]"), None);
    let moved = early.pixels().iter().zip(a.pixels()).filter(|(p, q)| (p[0] - q[0]).abs() > 1e-2).count();
    assert!(moved > 100, "{moved}");
}

/// A floor and a wall under a lamp (a quad) and a glowing ball, path
/// traced; the lamp's placement is `lamp` (a `transform = …` line), the
/// ball is `ball` (its centre, radius and placement) and the shutter `shutter`.
fn moving_lamps(lamp: &str, ball: &str, shutter: &str, spp: u32) -> luxel::scene::Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 24
        height = 24
        spp = {spp}
        integrator = "path"
        max_depth = 3
        [camera]
        position = [0, 1.5, 5]
        look_at = [0, 0.5, 0]
        fov = 50
        shutter = {shutter}
        [materials.white]
        diffuse = 0.8
        [materials.lamp]
        diffuse = 0
        emission = [6, 5, 4]
        [materials.glow]
        diffuse = 0
        emission = [1, 2, 3]
        [[objects]]
        type = "quad"
        origin = [-3, 0, -3]
        edge_u = [0, 0, 6]
        edge_v = [6, 0, 0]
        material = "white"
        [[objects]]
        type = "quad"
        origin = [-3, 0, -1]
        edge_u = [6, 0, 0]
        edge_v = [0, 3, 0]
        material = "white"
        [[objects]]
        type = "quad"
        origin = [-0.25, 0, -0.25]
        edge_u = [0.5, 0, 0]
        edge_v = [0, 0, 0.5]
        material = "lamp"
        {lamp}
        [[objects]]
        type = "sphere"
        material = "glow"
        {ball}
        "#
    ))
}

/// The lamp slides, turns and grows (its area doubles); the ball rolls
/// and grows too.
const LAMP_KEYS: &str = "transform = [{ time = 0, translate = [-1, 2, 0] }, { time = 1, translate = [1, 2.2, 0.5], rotate = [0, 40, 0], scale = 1.4142135623730951 }]";
const BALL_KEYS: &str = "center = [0, 0, 0]\nradius = 0.2\ntransform = [{ time = 0, translate = [1, 0.3, 0.5] }, { time = 1, translate = [-1, 0.5, 0.5], rotate = [0, 0, 90], scale = 1.5 }]";

#[test]
fn moving_area_lights_are_sampled_where_they_are_at_each_instant() {
    let scene = moving_lamps(LAMP_KEYS, BALL_KEYS, "[0, 1]", 4);
    // Both are sampled (the lamp by area, the ball by its cone), in object space.
    assert_eq!(scene.emitters.len(), 2);
    assert!(scene.emitters.iter().all(|e| e.motion.is_some()));
    // At a key's instant the moving lamps light the room as still ones placed there do.
    for (t, lamp, ball) in [
        (0.0, "transform = { translate = [-1, 2, 0] }", "center = [1, 0.3, 0.5]\nradius = 0.2"),
        (1.0, "transform = { translate = [1, 2.2, 0.5], rotate = [0, 40, 0], scale = 1.4142135623730951 }", "center = [-1, 0.5, 0.5]\nradius = 0.3"),
    ] {
        let moving = common::render_with(&moving_lamps(LAMP_KEYS, BALL_KEYS, &format!("[{t}, {t}]"), 16), None);
        // (A still sphere is sampled only untransformed: its centre and radius moved instead.)
        let still = common::render_with(&moving_lamps(lamp, ball, "[0, 0]", 16), None);
        let diff = moving.pixels().iter().zip(still.pixels()).map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs() / (1.0 + q[c].abs())).fold(0.0f32, f32::max)).fold(0.0, f32::max);
        assert!(diff < 1e-4, "t = {t}: {diff}");
    }
}

#[test]
fn moving_area_lights_blur_into_the_mean_of_their_instants() {
    // Light is linear in time: the blurred image's mean, per channel, is
    // the mean over instants of the still scenes' there (the keys turn
    // about one axis, so each instant's placement is the keys' values
    // interpolated). The light-sampling densities must use each instant's
    // placement and area (the lamp's area doubles) for this to hold.
    let mean = |f: &luxel::film::Film| {
        let n = f.pixels().len() as f64;
        [0, 1, 2].map(|c| f.pixels().iter().map(|p| f64::from(p[c])).sum::<f64>() / n)
    };
    let got = mean(&common::render_with(&moving_lamps(LAMP_KEYS, BALL_KEYS, "[0, 1]", 1024), None));
    let n = 16;
    let mut want = [0.0; 3];
    for i in 0..n {
        let t = (f64::from(i) + 0.5) / f64::from(n);
        let lerp = |a: f64, b: f64| a + (b - a) * t;
        let lamp = format!("transform = {{ translate = [{}, {}, {}], rotate = [0, {}, 0], scale = {} }}", lerp(-1.0, 1.0), lerp(2.0, 2.2), lerp(0.0, 0.5), lerp(0.0, 40.0), lerp(1.0, std::f64::consts::SQRT_2));
        let ball = format!("center = [{}, {}, 0.5]\nradius = {}", lerp(1.0, -1.0), lerp(0.3, 0.5), 0.2 * lerp(1.0, 1.5));
        let m = mean(&common::render_with(&moving_lamps(&lamp, &ball, "[0, 0]", 64), None));
        for c in 0..3 {
            want[c] += m[c] / f64::from(n);
        }
    }
    for c in 0..3 {
        assert!((got[c] - want[c]).abs() < 0.015 * want[c], "channel {c}: blurred {got:?}, mean of instants {want:?}");
    }
}

#[test]
fn a_moving_models_own_lights_move_with_it() {
    // A glTF file of three spot lights (KHR_lights_punctual), turned a
    // quarter about y and moved over the shutter, against the file placed
    // still where its keys put it: half way, slerp turns it 45°.
    let Some(file) = common::shared("testdata/gltf/lights/atteneder/Spot/LightsSpot.gltf") else { return };
    let scene = |transform: &str| {
        let toml = format!(
            "[camera]\nposition = [0, 2, 9]\nshutter = [0, 1]\n[[objects]]\ntype = \"mesh\"\nfile = {:?}\ntransform = {transform}\n",
            file.display().to_string()
        );
        scene_with_files("moving-model-lights", &toml, &[])
    };
    let moving = scene("[{ time = 0 }, { time = 1, translate = [1, 2, 0], rotate = [0, 90, 0] }]");
    assert!(moving.warnings.iter().all(|w| !w.contains("lights")), "{:?}", moving.warnings);
    for (time, still) in [(0.0, "{ translate = [0, 0, 0] }"), (0.5, "{ translate = [0.5, 1, 0], rotate = [0, 45, 0] }"), (1.0, "{ translate = [1, 2, 0], rotate = [0, 90, 0] }")] {
        let still = scene(still);
        assert_eq!(moving.lights.len(), still.lights.len());
        assert!(!still.lights.is_empty());
        for (m, s) in moving.lights.iter().zip(&still.lights) {
            let (luxel::lights::LightKind::Spot(a), luxel::lights::LightKind::Spot(b)) = (m.kind_at(time), &s.kind) else { panic!("spot lights") };
            assert!((a.position - b.position).length() < 1e-9 && (a.direction - b.direction).length() < 1e-9, "t = {time}: {:?} {:?} against {:?} {:?}", a.position, a.direction, b.position, b.direction);
            // What the integrators see: the light arriving at a point.
            let p = luxel::math::Vec3::new(0.3, -0.5, 0.2);
            let (x, y) = (m.incident_at(p, time).unwrap(), s.incident(p).unwrap());
            assert!((x.l - y.l).length() < 1e-9 && (x.intensity.as_vec3() - y.intensity.as_vec3()).length() < 1e-9 * y.intensity.as_vec3().length().max(1.0));
        }
    }
    // And the rasteriser's shader lights are the opening's.
    assert_eq!(moving.lights[0].kind_at(0.0), scene("{ translate = [0, 0, 0] }").lights[0].kind);
}
