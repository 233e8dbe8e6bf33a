//! Luxel's `path` integrator against Mitsuba 3's reference images
//! (../shared/testdata/reference/mitsuba/ad_integrators, scenes described in
//! ../shared/testdata/REFERENCE_TESTS.md §2b): per-pixel relative error
//! |a − r| / max(|r|, 0.02), as Mitsuba's own test computes it.

mod common;

const SETUP: &str = r#"
[render]
width = 128
height = 128
spp = 256
integrator = "path"
max_depth = 2
filter = "box"
[camera]
position = [0, 0, 4]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 34.0213
"#;

const PLANE_AND_SPHERE: &str = r#"
[materials.sphere]
diffuse = 0.5
specular = 0
[[objects]]
name = "rectangle"
type = "quad"
origin = [-1, -1, 0]
edge_u = [2, 0, 0]
edge_v = [0, 2, 0]
material = "plane"
[[objects]]
name = "sphere"
type = "sphere"
radius = 0.25
material = "sphere"
"#;

/// The reference image, top row first.
fn reference(name: &str) -> Option<Vec<[f32; 3]>> {
    let path = common::shared(&format!("testdata/reference/mitsuba/ad_integrators/{name}"))?;
    Some(common::read_exr(&path))
}

/// Mean relative error and the fraction of values off by more than 20 %.
fn compare(name: &str, toml: &str) -> Option<(f64, f64)> {
    let want = reference(name)?;
    let scene = common::scene(toml);
    let film = common::render_by_both_drivers(&scene, None);
    assert_eq!(film.pixels().len(), want.len(), "{name}: size");
    let (mut sum, mut over, mut n) = (0.0, 0usize, 0usize);
    for (a, r) in film.pixels().iter().zip(&want) {
        for c in 0..3 {
            let e = f64::from((a[c] - r[c]).abs()) / f64::from(r[c].abs().max(0.02));
            sum += e;
            over += usize::from(e > 0.2);
            n += 1;
        }
    }
    Some((sum / n as f64, over as f64 / n as f64))
}

fn check(name: &str, toml: &str, mean_max: f64) {
    let Some((mean, over)) = compare(name, toml) else { return };
    eprintln!("{name}: mean relative error {mean:.4}, {:.3} % of values off by > 20 %", 100.0 * over);
    assert!(mean < mean_max, "{name}: mean relative error {mean}");
    // Silhouette pixels (box-filtered edges of the sphere and its shadow) may differ more.
    assert!(over < 0.01, "{name}: {:.2} % of values off by more than 20 %", 100.0 * over);
}

#[test]
fn point_light_intensity() {
    let toml = format!("{SETUP}{PLANE_AND_SPHERE}[materials.plane]\ndiffuse = 1\nspecular = 0\n[[lights]]\ntype = \"point\"\nposition = [1.25, 0, 1]\nintensity = 5\n");
    check("test_point_light_intensity_image_primal_ref.exr", &toml, 0.002);
}

#[test]
fn area_light_radiance() {
    let toml = format!(
        "{SETUP}{PLANE_AND_SPHERE}[materials.plane]\ndiffuse = 1\nspecular = 0\n[materials.emitter]\ndiffuse = 0.5\nspecular = 0\nemission = 3\n[[objects]]\ntype = \"quad\"\norigin = [1.25, -1, 0]\nedge_u = [0, 0, 2]\nedge_v = [0, 2, 0]\nmaterial = \"emitter\"\n"
    );
    check("test_area_light_radiance_image_primal_ref.exr", &toml, 0.01);
}

#[test]
fn directly_visible_area_light() {
    let toml = format!("{SETUP}[materials.emitter]\ndiffuse = 0.5\nspecular = 0\nemission = 1\n[[objects]]\ntype = \"quad\"\norigin = [-1, -1, 0]\nedge_u = [2, 0, 0]\nedge_v = [0, 2, 0]\nmaterial = \"emitter\"\n");
    check("test_directly_visible_area_light_radiance_image_primal_ref.exr", &toml, 0.002);
}

#[test]
fn diffuse_albedo_under_a_constant_environment() {
    let toml = format!("{SETUP}{PLANE_AND_SPHERE}[materials.plane]\ndiffuse = 0.5\nspecular = 0\n[[lights]]\ntype = \"ambient\"\nintensity = 1\n");
    check("test_diffuse_albedo_image_primal_ref.exr", &toml, 0.01);
}

/// The complementary error function (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7).
fn erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = t * (0.254_829_592 + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429)))) * (-x * x).exp();
    if x >= 0.0 { y } else { 2.0 - y }
}

#[test]
fn floating_sphere_passes_mitsubas_z_test() {
    // REFERENCE_TESTS.md §2a: directional light (0, 0, −1) of irradiance 1 over a
    // white Lambertian plane and a small floating sphere; Mitsuba's test: a
    // per-pixel z-test against the reference mean and variance, Šidák-corrected
    // at α = 0.01, passing when ≥ 99.75 % of the values are accepted.
    let (Some(mean_path), Some(var_path), Some(meshes)) = (
        common::shared("testdata/reference/mitsuba/floating_sphere/refs/test_directional_ref_rgb.exr"),
        common::shared("testdata/reference/mitsuba/floating_sphere/refs/test_directional_ref_rgb_var.exr"),
        common::shared("testdata/reference/mitsuba/common/meshes"),
    ) else {
        return;
    };
    let spp = 868;
    let toml = format!(
        r#"
        [render]
        width = 48
        height = 48
        spp = {spp}
        integrator = "path"
        max_depth = 2
        filter = "box"
        [camera]
        position = [0, -5, 1]
        look_at = [0, 0, 0.5]
        up = [0, 0, 1]
        fov = 34.0213
        [materials.white]
        diffuse = 1
        specular = 0
        [[objects]]
        type = "mesh"
        file = "{rect}"
        material = "white"
        [[objects]]
        type = "mesh"
        file = "{sphere}"
        material = "white"
        transform = {{ scale = 0.1, translate = [0, 0, 1] }}
        [[lights]]
        type = "directional"
        direction = [0, 0, -1]
        intensity = 1
        "#,
        rect = meshes.join("rectangle.obj").display(),
        sphere = meshes.join("sphere.obj").display()
    );
    let scene = common::scene(&toml);
    let film = common::render_by_both_drivers(&scene, None);
    let (reference, variance) = (common::read_exr(&mean_path), common::read_exr(&var_path));
    let n = reference.len() * 3;
    let alpha = 1.0 - (1.0f64 - 0.01).powf(1.0 / n as f64);
    let mut accepted = 0;
    for ((a, r), v) in film.pixels().iter().zip(&reference).zip(&variance) {
        for c in 0..3 {
            let z = f64::from((a[c] - r[c]).abs()) * (f64::from(spp) / f64::from(v[c].max(1e-4))).sqrt();
            let p = erfc(z / std::f64::consts::SQRT_2);
            accepted += usize::from(p > alpha);
        }
    }
    let fraction = accepted as f64 / n as f64;
    assert!(fraction >= 0.9975, "{:.3} % of values accepted", 100.0 * fraction);
    // The unshadowed plane is exactly 1/π.
    let brightest = film.pixels().iter().map(|p| f64::from(p[0])).fold(0.0, f64::max);
    assert!((brightest - std::f64::consts::FRAC_1_PI).abs() < 1e-4, "{brightest}");
}
