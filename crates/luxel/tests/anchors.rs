//! Each distance falloff and cone curve against the fixture tables of
//! ../shared/research/LIGHTING-ANCHORS.md §2.1–2.2, read from the file.

mod common;

use luxel::lights::{ConeCurve, DistanceFalloff, FalloffCurve, Light, LightKind, PointLight, SpotLight};
use luxel::math::Vec3;

fn anchors() -> Option<String> {
    common::shared("research/LIGHTING-ANCHORS.md").map(|p| std::fs::read_to_string(p).unwrap())
}

/// A number as printed, and the tolerance its printed precision implies.
fn value(cell: &str) -> (f64, f64) {
    let token = cell.split_whitespace().next().unwrap();
    let decimals = token.split('.').nth(1).map_or(0, str::len);
    (token.parse().unwrap_or_else(|_| panic!("not a number: {cell:?}")), 0.5 * 10f64.powi(-(decimals as i32)) + 1e-12)
}

fn spot(cone: ConeCurve, inner: f64, outer: f64) -> Light {
    Light {
        name: "spot".into(),
        color: Vec3::ONE,
        intensity: 1.0,
        shadows: true,
        spectrum: None,
        moves: None,
        kind: LightKind::Spot(SpotLight::new(Vec3::ZERO, Vec3::NEG_Y, inner.to_radians(), outer.to_radians(), cone, DistanceFalloff { curve: FalloffCurve::None, range: None })),
    }
}

/// The cone factor a point `theta` degrees off the axis receives, through
/// the whole incident-light path (direction from the light, not a formula).
fn cone_at(light: &Light, theta: f64) -> f64 {
    let t = theta.to_radians();
    let p = Vec3::new(t.sin(), -t.cos(), 0.0) * 2.0;
    light.incident(p).unwrap().cone
}

#[test]
fn spot_cone_curves_match_the_fixture_table() {
    let Some(text) = anchors() else { return };
    let start = text.find("**Fixture** — outer half-angle 45°, inner 30°").expect("the §2.1 fixture table");
    let rows: Vec<Vec<&str>> = text[start..]
        .lines()
        .skip_while(|l| !l.starts_with("| θ"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').collect())
        .collect();
    assert_eq!(rows.len(), 8, "fixture rows: {rows:?}");
    let gltf = spot(ConeCurve::Gltf, 30.0, 45.0);
    let smooth = spot(ConeCurve::Smoothstep, 30.0, 45.0);
    let gl = spot(ConeCurve::Exponent(10.0), 0.0, 45.0);
    for row in rows {
        let theta = value(row[0]).0;
        let checks = [
            ("glTF", &gltf, 1),
            ("three.js", &smooth, 2),
            ("pbrt-v4", &smooth, 3),
            ("Blender (matched blend)", &smooth, 4),
            ("POV-Ray", &smooth, 7),
            ("OpenGL exponent 10", &gl, 8),
        ];
        for (who, light, col) in checks {
            let (want, tol) = value(row[col]);
            // At exactly the cutoff the OpenGL cone is inclusive; evaluate
            // the curve at cos θ itself there, as the fixture does.
            let got = if theta == 45.0 {
                match &light.kind {
                    LightKind::Spot(s) => s.cone_factor_cos(45f64.to_radians().cos()),
                    _ => unreachable!(),
                }
            } else {
                cone_at(light, theta)
            };
            assert!((got - want).abs() <= tol, "{who} at θ = {theta}°: {got} vs fixture {want}");
        }
    }
}

#[test]
fn range_window_matches_the_fixture() {
    let Some(text) = anchors() else { return };
    let at = text.find("Fixture, `range/distance = 10`").expect("the §2.2 fixture");
    let line = &text[at..text[at..].find("three.js `").map(|i| at + i).unwrap()];
    let ds: Vec<f64> = line[line.find("d = ").unwrap() + 4..line.find(" →").unwrap()].split(',').map(|s| s.trim().parse().unwrap()).collect();
    let spec = &line[line.find("glTF spec `").unwrap() + 11..];
    let spec = &spec[..spec.find('`').unwrap()];
    let wants: Vec<&str> = spec.split(',').collect();
    assert_eq!(ds, vec![1.0, 5.0, 9.0, 10.0]);
    let light = Light {
        name: "p".into(),
        color: Vec3::ONE,
        intensity: 1.0,
        shadows: false,
        spectrum: None,
        moves: None,
        kind: LightKind::Point(PointLight { position: Vec3::ZERO, falloff: DistanceFalloff { curve: FalloffCurve::InverseSquare, range: Some(10.0) } }),
    };
    for (d, want) in ds.iter().zip(wants) {
        let (want, tol) = value(want);
        let got = light.incident(Vec3::new(*d, 0.0, 0.0)).unwrap().falloff;
        // The fixture rounds to 4 significant figures.
        assert!((got - want).abs() <= tol.max(want * 5e-4), "d = {d}: {got} vs {want}");
    }
    // Beyond the range: nothing.
    assert_eq!(light.incident(Vec3::new(12.0, 0.0, 0.0)).unwrap().falloff, 0.0);
}

#[test]
fn falloff_curves_give_the_published_values() {
    // Values worked out by hand: 1/d², and OpenGL's 1/(kc + kl·d + kq·d²)
    // with learnopengl.com's (1, 0.09, 0.032) row for a 50-unit light.
    let f = |curve| DistanceFalloff { curve, range: None };
    let gl = f(FalloffCurve::Polynomial { constant: 1.0, linear: 0.09, quadratic: 0.032 });
    for (d, inverse_square, opengl) in [(0.5, 4.0, 0.949_667_6), (2.0, 0.25, 0.764_526_0), (7.5, 0.017_777_78, 0.287_769_8)] {
        assert!((f(FalloffCurve::InverseSquare).factor(d) - inverse_square).abs() < 1e-7, "1/d² at {d}");
        assert!((gl.factor(d) - opengl).abs() < 1e-7, "OpenGL at {d}: {}", gl.factor(d));
        assert_eq!(f(FalloffCurve::None).factor(d), 1.0);
        // OpenGL's default (1, 0, 0) is no falloff.
        assert_eq!(f(FalloffCurve::Polynomial { constant: 1.0, linear: 0.0, quadratic: 0.0 }).factor(d), 1.0);
    }
}

#[test]
fn spot_intensity_is_on_axis_value_and_zero_outside() {
    for cone in [ConeCurve::Gltf, ConeCurve::Smoothstep, ConeCurve::Exponent(5.0)] {
        let light = spot(cone, 10.0, 30.0);
        assert!((cone_at(&light, 0.0) - 1.0).abs() < 1e-12, "{cone:?}");
        assert_eq!(cone_at(&light, 31.0), 0.0, "{cone:?}");
        assert_eq!(cone_at(&light, 120.0), 0.0, "{cone:?}");
        // Monotone from axis to edge.
        let mut prev = 1.0;
        for k in 0..=30 {
            let c = cone_at(&light, f64::from(k));
            assert!(c <= prev + 1e-12, "{cone:?} at {k}°");
            prev = c;
        }
    }
}
