//! Closed-form checks: every pixel of a sphere under a directional light (and
//! of a plane under a point light) equals the lecture's formula computed
//! independently from the analytic hit point, to 1e-5 in linear floats.

mod common;

use glam::DVec3 as V;

struct Setup {
    eye: V,
    fov_deg: f64,
    width: u32,
    height: u32,
}

impl Setup {
    /// The pixel-centre ray, computed here from first principles (camera at
    /// `eye` looking down −z, +y up).
    fn ray(&self, i: u32, j: u32) -> V {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        let t = (self.fov_deg.to_radians() / 2.0).tan();
        let x = ((f64::from(i) + 0.5) / w * 2.0 - 1.0) * (w / h) * t;
        let y = (1.0 - (f64::from(j) + 0.5) / h * 2.0) * t;
        V::new(x, y, -1.0).normalize()
    }
}

fn specular_cos(model: &str, n: V, l: V, v: V) -> f64 {
    if model == "phong" {
        let r = 2.0 * n.dot(l) * n - l; // reflect(-l, n)
        v.dot(r)
    } else {
        n.dot((l + v).normalize())
    }
}

fn sphere_case(model: &str, shininess: f64) {
    let setup = Setup { eye: V::new(0.0, 0.0, 4.0), fov_deg: 40.0, width: 48, height: 36 };
    let (center, radius) = (V::new(0.15, -0.1, 0.0), 1.05);
    let (ka, kd, ks) = (V::new(0.1, 0.2, 0.3), V::new(0.5, 0.7, 0.9), V::new(0.6, 0.5, 0.4));
    let ambient = V::new(0.5, 0.4, 0.3);
    let (light_color, light_dir) = (V::new(1.0, 0.9, 0.8) * 0.8, V::new(-1.0, -1.0, -2.0).normalize());
    let scene = common::scene(&format!(
        r#"
        [render]
        width = {w}
        height = {h}
        spp = 1
        [camera]
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov = 40
        [materials.m]
        ambient = [0.1, 0.2, 0.3]
        diffuse = [0.5, 0.7, 0.9]
        specular = [0.6, 0.5, 0.4]
        shininess = {shininess}
        specular_model = "{model}"
        [[objects]]
        type = "sphere"
        center = [0.15, -0.1, 0]
        radius = 1.05
        material = "m"
        [[lights]]
        type = "ambient"
        color = [1, 0.8, 0.6]
        intensity = 0.5
        [[lights]]
        type = "directional"
        direction = [-1, -1, -2]
        color = [1, 0.9, 0.8]
        intensity = 0.8
        "#,
        w = setup.width,
        h = setup.height
    ));
    let film = common::render_with(&scene, None);
    let mut lit = 0;
    for j in 0..setup.height {
        for i in 0..setup.width {
            let d = setup.ray(i, j);
            // |eye + t d − c|² = r²
            let oc = setup.eye - center;
            let b = oc.dot(d);
            let disc = b * b - (oc.length_squared() - radius * radius);
            let expected = if disc < 0.0 {
                V::ZERO
            } else {
                let t = -b - disc.sqrt();
                let p = setup.eye + t * d;
                let n = (p - center) / radius;
                let (l, v) = (-light_dir, -d);
                let mut c = ka * ambient;
                let n_dot_l = n.dot(l);
                if n_dot_l > 0.0 {
                    lit += 1;
                    let s = specular_cos(model, n, l, v).max(0.0).powf(shininess);
                    c += kd * light_color * n_dot_l + ks * light_color * s;
                }
                c
            };
            let got = film.pixel(i, j);
            assert!(
                (got - expected).abs().max_element() < 1e-5,
                "{model} α={shininess} pixel ({i}, {j}): got {got}, formula {expected}"
            );
        }
    }
    assert!(lit > 200, "the test must see lit pixels, saw {lit}");
}

#[test]
fn sphere_under_directional_light_phong() {
    for alpha in [1.0, 16.0, 64.0] {
        sphere_case("phong", alpha);
    }
}

#[test]
fn sphere_under_directional_light_blinn_phong() {
    for alpha in [4.0, 64.0, 256.0] {
        sphere_case("blinn-phong", alpha);
    }
}

#[test]
fn plane_under_point_light_inverse_square() {
    // Orthographic view straight down on the plane y = 0: pixel (i, j) sees
    // the point (x, 0, z) with x, z from the pixel centre.
    let (w, h, height) = (40u32, 30u32, 6.0);
    let light = V::new(0.7, 2.0, -0.3);
    let intensity = 5.0;
    let kd = 0.8;
    let scene = common::scene(&format!(
        r#"
        [render]
        width = {w}
        height = {h}
        [camera]
        type = "orthographic"
        position = [0, 10, 0]
        look_at = [0, 0, 0]
        up = [0, 0, -1]
        height = {height}
        [materials.m]
        ambient = 0
        diffuse = {kd}
        [[objects]]
        type = "plane"
        material = "m"
        [[lights]]
        type = "point"
        position = [0.7, 2.0, -0.3]
        intensity = {intensity}
        "#
    ));
    let film = common::render_with(&scene, None);
    for j in 0..h {
        for i in 0..w {
            let half = height / 2.0;
            let x = ((f64::from(i) + 0.5) / f64::from(w) * 2.0 - 1.0) * half * f64::from(w) / f64::from(h);
            let z = -(1.0 - (f64::from(j) + 0.5) / f64::from(h) * 2.0) * half;
            let to_light = light - V::new(x, 0.0, z);
            let d2 = to_light.length_squared();
            // E = I cosθ / d², cosθ = y / d.
            let expected = kd * intensity * (to_light.y / d2.sqrt()) / d2;
            let got = film.pixel(i, j);
            assert!((got.x - expected).abs() < 1e-5, "({i}, {j}): {got} vs {expected}");
        }
    }
}
