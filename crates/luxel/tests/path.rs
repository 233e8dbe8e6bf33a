//! The `path` integrator against scenes whose answer is known: pbrt-v4's
//! analytic scenes (../shared/testdata/REFERENCE_TESTS.md §1) and the white
//! furnace.

mod common;

fn mean(film: &luxel::film::Film) -> f64 {
    let px = film.pixels();
    px.iter().map(|p| f64::from(p[0] + p[1] + p[2])).sum::<f64>() / (3.0 * px.len() as f64)
}

/// pbrt's set-up: the camera at the centre of a unit sphere (Kd = 0.5,
/// seen from inside), 10×10 pixels, 256 spp, max depth 8.
fn inside_sphere(extra: &str, camera: &str) -> luxel::scene::Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 10
        height = 10
        spp = 256
        integrator = "path"
        max_depth = 8
        {camera}
        [materials.m]
        diffuse = 0.5
        specular = 0
        {extra}
        [[objects]]
        type = "sphere"
        radius = 1
        material = "m"
        "#
    ))
}

const PERSPECTIVE: &str = "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov = 45";
const ORTHOGRAPHIC: &str = "[camera]\ntype = \"orthographic\"\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nheight = 0.5";

#[test]
fn pbrt_analytic_scenes_have_mean_radiance_one() {
    let one_light = "[[lights]]\ntype = \"point\"\nintensity = 3.141592653589793";
    let four_lights = "[[lights]]\ntype = \"point\"\nintensity = 0.7853981633974483\n".repeat(4);
    for camera in [PERSPECTIVE, ORTHOGRAPHIC] {
        for (name, extra) in [
            ("one point light of intensity π", one_light.to_string()),
            ("four point lights of π/4", four_lights.clone()),
            ("the sphere as an area emitter, Le = 0.5", "emission = 0.5\ntwo_sided_emission = true".to_string()),
        ] {
            let film = common::render_by_both_drivers(&inside_sphere(&extra, camera), None);
            let m = mean(&film);
            assert!((m - 1.0).abs() <= 0.025, "{name}: mean radiance {m}, expected 1 ± 0.025");
        }
    }
}

#[test]
fn direct_lighting_only_gives_the_first_bounce() {
    // max_depth 2 is direct lighting: Kd/π · E = 0.5 exactly.
    let mut scene = inside_sphere("[[lights]]\ntype = \"point\"\nintensity = 3.141592653589793", PERSPECTIVE);
    scene.render.max_depth = 2;
    scene.render.spp = 4;
    let m = mean(&common::render_by_both_drivers(&scene, None));
    assert!((m - 0.5).abs() < 1e-6, "{m}");
    // max_depth 1 sees emitters only: nothing here.
    scene.render.max_depth = 1;
    assert_eq!(mean(&common::render_by_both_drivers(&scene, None)), 0.0);
}

#[test]
fn white_furnace_sphere_is_invisible() {
    let scene = common::scene(
        r#"
        [render]
        width = 16
        height = 16
        spp = 32
        integrator = "path"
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
    let film = common::render_by_both_drivers(&scene, None);
    let m = mean(&film);
    assert!((m - 1.0).abs() < 0.01, "mean {m}");
    for p in film.pixels() {
        for c in p {
            assert!((f64::from(*c) - 1.0).abs() < 0.05, "{p:?}");
        }
    }
}

/// A white furnace (uniform radiance 1 all round) with a sphere of
/// `material` filling the view: what the path integrator sees of it, mean
/// and brightest pixel.
fn furnace(material: &str) -> (f64, f64) {
    let scene = common::scene(&format!(
        r#"
        [render]
        width = 12
        height = 12
        spp = 64
        integrator = "path"
        max_depth = 48
        rr_depth = 48
        background = 1
        [camera]
        position = [0, 0, 3]
        fov = 30
        [materials.m]
        {material}
        [[objects]]
        type = "sphere"
        radius = 1
        material = "m"
        "#
    ));
    let film = common::render_by_both_drivers(&scene, None);
    let brightest = film.pixels().iter().flat_map(|p| p.iter()).fold(0f64, |m, &c| m.max(f64::from(c)));
    (mean(&film), brightest)
}

#[test]
fn every_combination_of_material_keys_reflects_at_most_what_it_receives() {
    // Each material the keys allow, however they are combined: in a white
    // furnace the sphere is invisible or darker, never brighter (to 1 %).
    let combinations = [
        ("Lambert", "diffuse = 1\nspecular = 0"),
        ("Lambert over 1", "diffuse = 1.5\nspecular = 0"),
        ("Phong kd + ks > 1", "diffuse = 0.8\nspecular = 0.7\nshininess = 16"),
        ("Blinn-Phong kd + ks > 1", "diffuse = 0.9\nspecular = 0.9\nshininess = 40\nspecular_model = \"blinn-phong\""),
        ("glass", "diffuse = 0\nspecular = 0\ntransmission = 1\nfresnel = true"),
        ("glass with a Phong highlight (scenes/whitted.toml)", "diffuse = 0\nspecular = 0.9\nshininess = 300\ntransmission = 1\nior = 1.5\nfresnel = true"),
        ("glass with diffuse", "diffuse = 0.6\nspecular = 0\ntransmission = 1\nfresnel = true"),
        ("glass with a tint over 1", "diffuse = 0\nspecular = 0\ntransmission = 3\nfresnel = true"),
        ("Fresnel coat over diffuse", "diffuse = 0.8\nspecular = 0\nfresnel = true"),
        ("mirror", "diffuse = 0\nspecular = 0\nreflectivity = 1"),
        ("mirror with diffuse and specular", "diffuse = 0.7\nspecular = 0.5\nreflectivity = 0.8"),
        ("straight refraction", "diffuse = 0\nspecular = 0\ntransmission = 1"),
        ("straight refraction with mirror and diffuse", "diffuse = 0.5\nspecular = 0\nreflectivity = 0.5\ntransmission = 1"),
        ("mirror and glass at once", "diffuse = 0\nspecular = 0\nreflectivity = 1\ntransmission = 1\nfresnel = true"),
        ("GGX with diffuse", "model = \"ggx\"\ndiffuse = 0.8\nspecular = 0.9\nroughness = 0.3"),
        ("glTF white", "model = \"gltf\"\ndiffuse = 1\nmetallic = 0\nroughness = 0.5"),
        ("glTF metal with mirror", "model = \"gltf\"\ndiffuse = 1\nmetallic = 1\nroughness = 0.2\nreflectivity = 0.6"),
        ("glTF with glass", "model = \"gltf\"\ndiffuse = 0.8\nmetallic = 0\nroughness = 0.4\ntransmission = 1\nfresnel = true"),
    ];
    for (name, keys) in combinations {
        let (m, brightest) = furnace(keys);
        assert!(m <= 1.01, "{name}: the sphere is brighter than the furnace (mean {m})");
        // One pixel of 64 samples is noisy (glTF's lobes at grazing angles most).
        assert!(brightest <= 1.15, "{name}: a pixel at {brightest}");
    }
    // Lossless materials stay invisible, so the check above is not met by darkening everything.
    for (name, keys) in [("Lambert", "diffuse = 1\nspecular = 0"), ("glass", "diffuse = 0\nspecular = 0\ntransmission = 1\nfresnel = true"), ("mirror", "diffuse = 0\nspecular = 0\nreflectivity = 1")] {
        let (m, _) = furnace(keys);
        assert!(m > 0.98, "{name}: mean {m}");
    }
}

#[test]
fn area_light_irradiance_matches_its_closed_form() {
    // A small square lamp of radiance Le straight above a diffuse floor:
    // E ≈ Le · A · cos² / d² at the point below, so L = kd/π · E.
    let scene = common::scene(
        r#"
        [render]
        width = 1
        height = 1
        spp = 4096
        integrator = "path"
        max_depth = 2
        [camera]
        type = "orthographic"
        position = [0, 0.5, 0]
        look_at = [0, 0, 0]
        up = [0, 0, -1]
        height = 0.001
        [materials.floor]
        diffuse = 0.8
        specular = 0
        [materials.lamp]
        diffuse = 0
        emission = 10
        [[objects]]
        type = "plane"
        material = "floor"
        [[objects]]
        type = "quad"
        origin = [-0.05, 1, -0.05]
        edge_u = [0.1, 0, 0]
        edge_v = [0, 0, 0.1]
        material = "lamp"
        "#,
    );
    // The lamp's normal is edge_u × edge_v = −y: it shines down. Its solid
    // angle from the point below is Ω = 4·atan(a² / (h √(2a² + h²))) for a
    // square of half-side a at height h; cos θ ≥ 0.995 over it, so E ≈ Le·Ω
    // to within the 2 % tolerance.
    let (a, h): (f64, f64) = (0.05, 1.0);
    let e = 10.0 * 4.0 * (a * a / (h * (2.0 * a * a + h * h).sqrt())).atan();
    let want = 0.8 / std::f64::consts::PI * e;
    let got = common::render_by_both_drivers(&scene, None).pixel(0, 0).x;
    assert!((got - want).abs() / want < 0.02, "{got} vs {want}");
}

#[test]
fn path_images_do_not_depend_on_threads() {
    let mut scene = inside_sphere("[[lights]]\ntype = \"point\"\nintensity = 3.141592653589793", PERSPECTIVE);
    scene.render.spp = 8;
    assert_eq!(common::render_by_both_drivers(&scene, Some(1)).pixels(), common::render_by_both_drivers(&scene, Some(2)).pixels());
}

#[test]
fn packet_images_do_not_depend_on_threads() {
    // The Cornell box is traced in packets (where the processor has AVX2):
    // each pixel's wavefront is its own, whatever thread takes it.
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    (scene.render.width, scene.render.height, scene.render.spp) = (24, 24, 12);
    let build = luxel::simd::Build::best();
    assert_eq!(luxel::render::packets_for(&scene, build).is_some(), build.avx2());
    assert_eq!(common::render_by_both_drivers(&scene, Some(1)).pixels(), common::render_by_both_drivers(&scene, Some(2)).pixels());
}

#[test]
fn closed_room_of_emitting_walls_converges_to_le_over_one_minus_kd() {
    // Six inward-facing quads, Kd = 0.5, Le = 0.5: L = Le/(1 − Kd) truncated
    // at depth 8, 1 − 0.5⁸. Catches shadow rays that stop at the wrong place
    // (an emitter must not shadow itself) and the MIS between area-light and
    // BSDF sampling.
    let mut toml = String::from("[render]\nwidth = 8\nheight = 8\nspp = 256\nintegrator = \"path\"\nmax_depth = 8\n[camera]\nposition = [0.1, 0.2, 0.05]\nlook_at = [0.5, 0.3, -1]\nfov = 90\n[materials.m]\ndiffuse = 0.5\nspecular = 0\nemission = 0.5\n");
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let mut o = [-1.0; 3];
            o[axis] = sign;
            let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
            let (mut u, mut v) = ([0.0; 3], [0.0; 3]);
            u[a] = 2.0;
            v[b] = 2.0;
            // edge_u × edge_v points along +axis; turn it inward.
            if sign > 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            toml += &format!("[[objects]]\ntype = \"quad\"\norigin = {o:?}\nedge_u = {u:?}\nedge_v = {v:?}\nmaterial = \"m\"\n");
        }
    }
    let scene = common::scene(&toml);
    let m = mean(&common::render_by_both_drivers(&scene, None));
    let want = 1.0 - 0.5f64.powi(8);
    assert!((m - want).abs() / want < 0.01, "{m} vs {want}");
}

#[test]
fn cornell_box_mean_radiance_within_one_percent_of_mitsuba() {
    let Some(reference) = common::shared("reference/cornell/reference-4096spp-box.exr") else { return };
    let pixels = common::read_exr(&reference);
    let want: [f64; 3] = std::array::from_fn(|c| pixels.iter().map(|p| f64::from(p[c])).sum::<f64>() / pixels.len() as f64);
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    // The mean over the image is resolution-independent: 128² at 64 spp.
    scene.render.width = 128;
    scene.render.height = 128;
    let film = common::render_by_both_drivers(&scene, None);
    let px = film.pixels();
    for c in 0..3 {
        let got = px.iter().map(|p| f64::from(p[c])).sum::<f64>() / px.len() as f64;
        assert!((got - want[c]).abs() / want[c] < 0.01, "channel {c}: Luxel {got}, Mitsuba {}", want[c]);
    }
}

#[test]
fn cornell_box_error_per_sample_is_below_mitsubas() {
    // ../shared/reference/cornell/README.md: Mitsuba 3's own 64-spp render
    // has an MSE of 4.5e-4 against the 4096-spp reference; MSE falls as
    // 1/spp, so Mitsuba's error at 16 spp is about 1.8e-3. Luxel at 16 spp
    // (its default Sobol sampler, a deterministic render) must do no worse.
    let Some(reference) = common::shared("reference/cornell/reference-4096spp-box.exr") else { return };
    let pixels = common::read_exr(&reference);
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    scene.render.spp = 16;
    let film = common::render_by_both_drivers(&scene, None);
    let c = luxel::film::compare(&film, &pixels, 512, 512).unwrap();
    let mitsuba_at_16 = 4.5e-4 * 64.0 / 16.0;
    assert!(c.mse < mitsuba_at_16, "MSE {} at 16 spp; Mitsuba's is about {mitsuba_at_16}", c.mse);
    assert!(c.relative_mean_error().iter().all(|e| e.abs() < 0.005), "{:?}", c.relative_mean_error());
}

#[test]
fn environment_map_furnace_and_importance_sampling() {
    // A constant environment map behaves as the uniform environment: a
    // white sphere in it is invisible.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("env-map");
    std::fs::create_dir_all(&dir).unwrap();
    let mut film = luxel::film::Film::new(64, 32).unwrap();
    film.pixels_mut().fill([1.0, 1.0, 1.0]);
    luxel::film::write_image(&film, &dir.join("white.exr"), &luxel::film::OutputOptions::default()).unwrap();
    // A sky that is bright in one small patch: importance sampling finds it.
    let mut sun = luxel::film::Film::new(64, 32).unwrap();
    for (i, p) in sun.pixels_mut().iter_mut().enumerate() {
        *p = if i == 8 * 64 + 40 { [2000.0; 3] } else { [0.05; 3] };
    }
    luxel::film::write_image(&sun, &dir.join("sun.exr"), &luxel::film::OutputOptions::default()).unwrap();
    let scene_for = |file: &str, spp: u32| {
        let toml = format!(
            "[render]\nwidth = 12\nheight = 12\nspp = {spp}\nintegrator = \"path\"\nmax_depth = 16\n[camera]\nposition = [0, 0, 3]\nfov = 40\n[materials.white]\ndiffuse = 1\nspecular = 0\n[[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"white\"\n[[lights]]\ntype = \"environment\"\nfile = \"{file}\"\n"
        );
        let path = dir.join(format!("{file}.toml"));
        std::fs::write(&path, toml).unwrap();
        luxel::scene::load(&path).unwrap()
    };
    let m = mean(&common::render_by_both_drivers(&scene_for("white.exr", 32), None));
    assert!((m - 1.0).abs() < 0.01, "furnace under a constant map: {m}");
    // With a small bright patch, two sample counts agree on the mean (low variance
    // thanks to importance sampling).
    let a = mean(&common::render_by_both_drivers(&scene_for("sun.exr", 16), None));
    let mut s = scene_for("sun.exr", 256);
    s.render.seed = 99;
    let b = mean(&common::render_by_both_drivers(&s, None));
    assert!((a - b).abs() / b < 0.05, "{a} vs {b}");
}

#[test]
fn progressive_rendering_reaches_more_samples_and_less_noise_with_time() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let mut scene = luxel::scene::load(&path).unwrap();
    scene.render.width = 32;
    scene.render.height = 32;
    let opts = luxel::render::RenderOptions::default();
    let short = luxel::render::render_for(&scene, &opts, std::time::Duration::from_millis(30)).unwrap();
    let long = luxel::render::render_for(&scene, &opts, std::time::Duration::from_millis(400)).unwrap();
    assert!(short.spp >= 1 && long.spp > short.spp, "{} then {}", short.spp, long.spp);
    assert!(long.noise < short.noise, "{} then {}", short.noise, long.noise);
    // The progressive image converges to the same mean as a fixed render.
    let m = mean(&long.film);
    let fixed = mean(&common::render_by_both_drivers(&scene, None));
    assert!((m - fixed).abs() / fixed < 0.03, "{m} vs {fixed}");
}

/// A vertex reads its numbers where `VertexNumbers` lays them out: the
/// light it samples is the one the first picks; its next ray follows from
/// the BSDF's numbers alone; Russian roulette's number ends the path or
/// not from `rr_depth` on and is unread before. The packets take their
/// layout from the same type.
#[test]
fn each_vertex_reads_its_numbers_where_its_layout_puts_them() {
    use luxel::integrators::VertexNumbers;
    for sampler in [luxel::lights::LightSampler::Uniform, luxel::lights::LightSampler::All] {
        let mut scene = common::every_light_and_bsdf("vertex-numbers");
        scene.render.light_sampler = sampler;
        let layout = VertexNumbers::of(&scene);
        assert!(layout.lights() > 3, "the scene has several lights");
        let n = layout.lights();
        assert_eq!((layout.pick(), layout.bsdf(), layout.roulette(), layout.count()), (n, n + 1, n + 4, n + 6));
        // Pairs of the sampler: a whole number a vertex, the BSDF's direction one of them.
        assert!(n.is_multiple_of(2) && (layout.bsdf() + 1).is_multiple_of(2), "{layout:?}");
        assert_vertices_read(&scene, layout);
    }
}

/// The shares a vertex hands over, with their sources and bounces.
#[derive(Default)]
struct Shares(Vec<(luxel::lights::Source, u32)>);

impl luxel::integrators::path::Tally for Shares {
    fn add(&mut self, c: luxel::color::Color, source: luxel::lights::Source, bounce: u32, _: luxel::color::Color) {
        if c != luxel::color::Color::ZERO {
            self.0.push((source, bounce));
        }
    }
}

/// [`each_vertex_reads_its_numbers_where_its_layout_puts_them`] on the
/// first vertex of each pixel's camera ray (`rr_depth` set to 1 or 2).
fn assert_vertices_read(scene: &luxel::scene::Scene, layout: luxel::integrators::VertexNumbers) {
    use luxel::color::Color;
    use luxel::integrators::path::{Path, Traced};
    use luxel::integrators::RayCount;
    use luxel::sampling::Rng;
    let (w, h) = (scene.render.width, scene.render.height);
    let lights: Vec<_> = scene.light_sources().map(|(s, _)| s).collect();
    let choice = scene.light_choice();
    let mut rng = Rng::for_sample(5, 0, 0, 0);
    let rays = RayCount::default();
    // The scene with Russian roulette from the first vertex on, and from the second.
    let by_rr_depth = [1, 2].map(|rr_depth| {
        let mut s = scene.clone();
        s.render.rr_depth = rr_depth;
        s
    });
    let mut seen = [0usize; 3];
    for y in (0..h).step_by(2) {
        for x in (0..w).step_by(2) {
            let ray = scene.camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, w, h);
            let Some(start) = Path::<Color>::start(scene, &ray) else { continue };
            let hit = scene.intersect(&ray, 0.0, f64::INFINITY);
            let u: Vec<f64> = (0..layout.count()).map(|_| rng.next_f64()).collect();
            let run = |u: &[f64], rr_depth: u32| {
                let scene_rr = &by_rr_depth[rr_depth as usize - 1];
                let mut path = start;
                let mut shares = Shares::default();
                let mut r = rays;
                let on = path.vertex(scene_rr, &luxel::spectrum::Rgb, hit.as_ref(), &mut r, u, &mut shares, &mut Traced);
                (on, on.then_some((path.ray.origin, path.ray.dir)), shares.0)
            };
            let (on, next, shares) = run(&u, 2);
            // Next-event estimation's shares (bounce 1) come from the picked light.
            let sampled: Vec<_> = shares.iter().filter(|(_, b)| *b == 1).map(|(s, _)| *s).collect();
            if choice.picks_one() {
                let pick = u[layout.pick()];
                assert!(sampled.iter().all(|s| *s == lights[choice.pick(pick)]), "pixel ({x}, {y}): {sampled:?} from pick {pick}");
                seen[0] += usize::from(!sampled.is_empty());
            } else {
                seen[0] += usize::from(sampled.len() > 1);
            }
            // The light numbers, and roulette's before rr_depth, leave the next ray as it is.
            let mut v = u.clone();
            for k in (0..layout.count()).filter(|k| !(layout.bsdf()..layout.bsdf() + 3).contains(k)) {
                v[k] = rng.next_f64();
            }
            let (on_v, next_v, _) = run(&v, 2);
            assert_eq!((on_v, next_v), (on, next), "pixel ({x}, {y}): the next ray follows from the BSDF's numbers");
            let mut b = u.clone();
            for x in &mut b[layout.bsdf()..layout.bsdf() + 3] {
                *x = rng.next_f64();
            }
            if on && run(&b, 2).1 != next {
                seen[1] += 1;
            }
            // From rr_depth on, roulette's number decides: 0 ends a path
            // whose throughput is below 1, just under 1 keeps it.
            if on {
                let mut r = u.clone();
                r[layout.roulette()] = 0.0;
                let ends = !run(&r, 1).0;
                r[layout.roulette()] = 1.0 - f64::EPSILON;
                assert!(run(&r, 1).0, "pixel ({x}, {y}): roulette's number just under 1 keeps the path");
                seen[2] += usize::from(ends);
            }
        }
    }
    assert!(seen.iter().all(|&n| n > 0), "vertices that sampled a light, turned with the BSDF's numbers, ended by roulette: {seen:?}");
}
