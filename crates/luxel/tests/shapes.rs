//! Every shape and transform renders where it should: coverage seen by an
//! orthographic camera looking straight down matches the shape's extent.

mod common;

/// Renders `objects` (TOML) seen from above over a 4 m × 4 m window at
/// 40 × 40 pixels (10 px per metre), white on black, and returns coverage.
fn coverage(objects: &str) -> Vec<bool> {
    let scene = common::scene(&format!(
        r#"
        [render]
        width = 40
        height = 40
        [camera]
        type = "orthographic"
        position = [0, 10, 0]
        look_at = [0, 0, 0]
        up = [0, 0, -1]
        height = 4
        [materials.white]
        ambient = 1
        diffuse = 0
        [[lights]]
        type = "ambient"
        {objects}
        "#
    ));
    common::render_with(&scene, None).pixels().iter().map(|p| p[0] > 0.5).collect()
}

/// The world point (x, z) seen at the centre of pixel index `i`.
fn world(i: usize) -> (f64, f64) {
    let (px, py) = ((i % 40) as f64 + 0.5, (i / 40) as f64 + 0.5);
    (px / 10.0 - 2.0, py / 10.0 - 2.0)
}

fn check(objects: &str, inside: impl Fn(f64, f64) -> bool) {
    let cov = coverage(objects);
    let mut n = 0;
    for (i, &c) in cov.iter().enumerate() {
        let (x, z) = world(i);
        assert_eq!(c, inside(x, z), "pixel {i} at ({x}, {z}) for {objects}");
        n += usize::from(c);
    }
    assert!(n > 10, "{objects}: covered {n}");
}

#[test]
fn sphere_disc() {
    check("[[objects]]\ntype = \"sphere\"\ncenter = [0.3, 0, -0.2]\nradius = 1.23\nmaterial = \"white\"", |x, z| {
        (x - 0.3).powi(2) + (z + 0.2).powi(2) < 1.23f64.powi(2)
    });
}

#[test]
fn quad_parallelogram() {
    check(
        "[[objects]]\ntype = \"quad\"\norigin = [-1.01, 0, -0.51]\nedge_u = [2, 0, 0]\nedge_v = [0.5, 0, 1.5]\nmaterial = \"white\"",
        |x, z| {
            // origin + a·(2, 0) + b·(0.5, 1.5): b = (z + 0.51)/1.5, a = (x + 1.01 − 0.5 b)/2.
            let b = (z + 0.51) / 1.5;
            let a = (x + 1.01 - 0.5 * b) / 2.0;
            (0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)
        },
    );
}

#[test]
fn triangle_half_plane() {
    check("[[objects]]\ntype = \"triangle\"\na = [-1.51, 0, -1.51]\nb = [1.49, 0, -1.51]\nc = [-1.51, 0, 1.49]\nmaterial = \"white\"", |x, z| {
        x > -1.51 && z > -1.51 && x + z < -0.02
    });
}

#[test]
fn box_and_its_transform() {
    check("[[objects]]\ntype = \"box\"\nmin = [-0.51, -1, -1.01]\nmax = [1.19, 0.5, 0.29]\nmaterial = \"white\"", |x, z| {
        (-0.51..=1.19).contains(&x) && (-1.01..=0.29).contains(&z)
    });
    // Rotated 90° about y: x ↦ −z, z ↦ x; then moved by (0.2, 0, 0).
    check(
        "[[objects]]\ntype = \"box\"\nmin = [-0.51, -1, -1.01]\nmax = [1.19, 0.5, 0.29]\nmaterial = \"white\"\ntransform = { rotate = [0, 90, 0], translate = [0.2, 0, 0] }",
        |x, z| {
            // Ry(90°) maps object (x, z) to world (z, −x); then +0.2 in x.
            let (ox, oz) = (-z, x - 0.2);
            (-0.51..=1.19).contains(&ox) && (-1.01..=0.29).contains(&oz)
        },
    );
}

#[test]
fn transformed_sphere_equals_the_sphere_it_describes() {
    let base = r#"
        [render]
        width = 32
        height = 24
        [camera]
        position = [0, 1, 6]
        [materials.m]
        specular = 0.5
        shininess = 20
        [[lights]]
        type = "point"
        position = [3, 4, 5]
        intensity = 20
    "#;
    let direct = common::scene(&format!("{base}\n[[objects]]\ntype = \"sphere\"\ncenter = [0.5, 0.2, -0.4]\nradius = 1.5\nmaterial = \"m\""));
    let placed = common::scene(&format!(
        "{base}\n[[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"m\"\ntransform = {{ scale = 1.5, rotate = [10, 20, 30], translate = [0.5, 0.2, -0.4] }}"
    ));
    let matrix = common::scene(&format!(
        "{base}\n[[objects]]\ntype = \"sphere\"\nradius = 1\nmaterial = \"m\"\ntransform = {{ matrix = [[1.5, 0, 0, 0.5], [0, 1.5, 0, 0.2], [0, 0, 1.5, -0.4], [0, 0, 0, 1]] }}"
    ));
    let a = common::render_with(&direct, None);
    for other in [&placed, &matrix] {
        let b = common::render_with(other, None);
        for (p, q) in a.pixels().iter().zip(b.pixels()) {
            for c in 0..3 {
                assert!((p[c] - q[c]).abs() < 1e-5, "{p:?} vs {q:?}");
            }
        }
    }
}

#[test]
fn one_sided_back_face_gets_only_ambient() {
    let scene = |two_sided: bool| {
        common::scene(&format!(
            r#"
            [render]
            width = 4
            height = 4
            [camera]
            position = [0, -5, 0]
            look_at = [0, 0, 0]
            up = [0, 0, -1]
            [materials.m]
            ambient = 0.3
            diffuse = 0.5
            two_sided = {two_sided}
            [[objects]]
            type = "quad"
            origin = [-5, 0, -5]
            edge_u = [0, 0, 10]
            edge_v = [10, 0, 0]
            material = "m"
            [[lights]]
            type = "ambient"
            [[lights]]
            type = "directional"
            direction = [0, 1, 0]
            "#
        ))
    };
    // Seen from below (the back, since the normal is +y), lit from below.
    let one = common::render_with(&scene(false), None);
    let two = common::render_with(&scene(true), None);
    assert!((one.pixel(2, 2).x - 0.3).abs() < 1e-6, "{}", one.pixel(2, 2));
    assert!((two.pixel(2, 2).x - 0.8).abs() < 1e-6, "{}", two.pixel(2, 2));
}

/// A ray leaving a surface names its primitive, which the ray engine then
/// skips, only where the surface is planar: a ray leaving a sphere or a
/// box into it meets the same object again, on its far side.
#[test]
fn a_ray_leaving_a_surface_skips_it_only_where_it_is_planar() {
    use luxel::math::{PrimKey, Ray, Vec3};
    let scene = common::scene(
        r#"
        [materials.white]
        diffuse = 1
        [[objects]]
        type = "sphere"
        center = [-3, 0, 0]
        radius = 0.5
        material = "white"
        [[objects]]
        type = "box"
        min = [-1.5, -0.5, -0.5]
        max = [-0.5, 0.5, 0.5]
        material = "white"
        transform = { rotate = [0, 10, 0] }
        [[objects]]
        type = "quad"
        origin = [0.5, 0, -0.5]
        edge_u = [0, 0, 1]
        edge_v = [1, 0, 0]
        material = "white"
        [[objects]]
        type = "triangle"
        a = [2, 0, -0.5]
        b = [2, 0, 0.5]
        c = [3, 0, 0]
        material = "white"
        [[objects]]
        type = "plane"
        point = [0, -2, 0]
        normal = [0, 1, 0]
        material = "white"
        "#,
    );
    for (object, x, planar) in [(0, -3.0, false), (1, -1.0, false), (2, 1.0, true), (3, 2.5, true), (4, 5.0, true)] {
        let down = Ray::new(Vec3::new(x, 5.0, 0.01), Vec3::NEG_Y);
        let hit = scene.intersect(&down, 0.0, f64::INFINITY).expect("a hit");
        assert_eq!(hit.object, object);
        assert_eq!(hit.prim != PrimKey::NONE, planar, "object {object}: {:?}", hit.prim);
        // On from the hit point itself, with no offset at all.
        let on = Ray::new(hit.point, Vec3::NEG_Y).leaving(hit.prim);
        let next = scene.intersect(&on, 0.0, f64::INFINITY).map(|h| h.object);
        if planar {
            assert_ne!(next, Some(object), "object {object} met again");
        } else {
            assert_eq!(next, Some(object), "object {object}'s far side");
        }
    }
}
