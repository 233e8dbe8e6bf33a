//! `luxel plot light`: a point or spot light's distance falloff against
//! distance, and its cone factor against the angle off the axis, each with
//! the other systems' conventions drawn beside it for comparison.
//!
//! Falloff panel: the light's own curve (thick) with 1/d², none, OpenGL's
//! `1/(1 + 0.09d + 0.032d²)`, glTF's range window on 1/d² (the spec's
//! unsquared window) and three.js's squared window, over 0–R metres (R = the
//! light's `range`, else 10 m).
//!
//! Cone panel (spot lights): glTF's squared linear-in-cos curve, smoothstep
//! in cos (three.js, pbrt-v4, Blender), OpenGL's `cos^E` with its hard
//! cutoff (the light's E, else E = 10) and Mitsuba's linear-in-angle ramp,
//! all with the light's inner and outer angles; the light's own curve thick.

use super::canvas::{Anchor, Canvas, Rgb8};
use crate::lights::{ConeCurve, DistanceFalloff, FalloffCurve, Light, LightKind, SpotLight};

struct Series {
    label: String,
    color: Rgb8,
    points: Vec<(f64, f64)>,
    own: bool,
}

const PALETTE: [Rgb8; 6] = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75]];

/// The plot for `light`, or `None` for lights with neither falloff nor
/// cone (ambient and directional).
#[must_use]
pub fn plot(light: &Light) -> Option<Canvas> {
    let (falloff, spot) = match &light.kind {
        LightKind::Point(p) => (p.falloff, None),
        LightKind::Spot(s) => (s.falloff, Some(s)),
        _ => return None,
    };
    let (w, h) = (1100u32, 470u32);
    let mut c = Canvas::new(w, h, [255, 255, 255]);
    c.text(w as f32 / 2.0, 22.0, &format!("light \"{}\" ({}): falloff {}", light.name, light.kind_name(), falloff.describe()), 14.0, [0, 0, 0], Anchor::Middle);
    let d_max = falloff.range.unwrap_or(10.0);
    panel(&mut c, 60.0, 50.0, 440.0, 300.0, "distance falloff (clipped at 1.2)", "distance d (m)", "factor", d_max, 1.2, &falloff_series(&falloff, d_max));
    match spot {
        Some(s) => {
            let t_max = ((s.outer_angle.to_degrees() * 1.3 / 5.0).ceil() * 5.0).min(90.0);
            panel(&mut c, 610.0, 50.0, 440.0, 300.0, "cone factor", "angle off the axis θ (°)", "factor", t_max, 1.05, &cone_series(s, t_max));
        }
        None => {
            c.text(830.0, 200.0, "a point light has no cone: its factor is 1 in every direction", 13.0, [80, 80, 80], Anchor::Middle);
        }
    }
    Some(c)
}

fn sample(x_max: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=400).map(|i| x_max * f64::from(i) / 400.0).map(|x| (x, f(x))).collect()
}

fn falloff_series(own: &DistanceFalloff, d_max: f64) -> Vec<Series> {
    let r = own.range.unwrap_or(10.0);
    let curve = |curve| DistanceFalloff { curve, range: None };
    let three = move |d: f64| (1.0 - (d / r).powi(4)).clamp(0.0, 1.0).powi(2) / (d * d).max(0.01);
    let mut out = vec![Series { label: format!("this light: {}", own.describe()), color: [0, 0, 0], points: sample(d_max, |d| own.factor(d)), own: true }];
    type Curve = Box<dyn Fn(f64) -> f64>;
    let others: Vec<(String, Curve)> = vec![
        ("inverse-square 1/d²".into(), Box::new(move |d| curve(FalloffCurve::InverseSquare).factor(d))),
        ("none".into(), Box::new(move |d| curve(FalloffCurve::None).factor(d))),
        ("OpenGL 1/(1 + 0.09d + 0.032d²)".into(), Box::new(move |d| curve(FalloffCurve::Polynomial { constant: 1.0, linear: 0.09, quadratic: 0.032 }).factor(d))),
        (format!("glTF 1/d² · window, range {r} m"), Box::new(move |d| DistanceFalloff { curve: FalloffCurve::InverseSquare, range: Some(r) }.factor(d))),
        (format!("three.js squared window, distance {r} m"), Box::new(three)),
    ];
    for (i, (label, f)) in others.into_iter().enumerate() {
        out.push(Series { label, color: PALETTE[i], points: sample(d_max, f), own: false });
    }
    out
}

fn cone_series(own: &SpotLight, t_max: f64) -> Vec<Series> {
    let (inner, outer) = (own.inner_angle, own.outer_angle);
    let exponent = match own.cone {
        ConeCurve::Exponent(e) => e,
        _ => 10.0,
    };
    let with = |cone| SpotLight::new(own.position, own.direction, if matches!(cone, ConeCurve::Exponent(_)) { 0.0 } else { inner }, outer, cone, own.falloff);
    let curves = [
        ("glTF KHR_lights_punctual".to_string(), ConeCurve::Gltf),
        ("smoothstep (three.js, pbrt, Blender)".to_string(), ConeCurve::Smoothstep),
        (format!("OpenGL cos^{exponent} with cutoff"), ConeCurve::Exponent(exponent)),
    ];
    let mut out = Vec::new();
    for (i, (label, cone)) in curves.into_iter().enumerate() {
        let light = with(cone);
        let is_own = cone == own.cone;
        let label = if is_own { format!("this light: {label}") } else { label };
        out.push(Series { label, color: if is_own { [0, 0, 0] } else { PALETTE[i] }, points: sample(t_max, |t| light.cone_factor_cos(t.to_radians().cos())), own: is_own });
    }
    let mitsuba = move |t: f64| {
        let t = t.to_radians();
        if t <= inner { 1.0 } else if t < outer { (outer - t) / (outer - inner) } else { 0.0 }
    };
    out.push(Series { label: "Mitsuba 3 (linear in angle)".into(), color: PALETTE[4], points: sample(t_max, mitsuba), own: false });
    out.sort_by_key(|s| s.own); // the light's own curve on top
    out
}

#[allow(clippy::too_many_arguments)]
fn panel(c: &mut Canvas, x0: f32, y0: f32, w: f32, h: f32, title: &str, xlabel: &str, ylabel: &str, x_max: f64, y_max: f64, series: &[Series]) {
    let px = |x: f64| x0 + (x / x_max) as f32 * w;
    let py = |y: f64| y0 + h - (y.min(y_max) / y_max) as f32 * h;
    c.text(x0 + w / 2.0, y0 - 8.0, title, 13.0, [0, 0, 0], Anchor::Middle);
    c.rect(x0, y0, w, h, None, Some([0, 0, 0]));
    for k in 0..=5 {
        let x = x_max * f64::from(k) / 5.0;
        c.line((px(x), y0 + h), (px(x), y0 + h + 4.0), [0, 0, 0], 1.0);
        c.text(px(x), y0 + h + 16.0, format!("{x:.3}").trim_end_matches('0').trim_end_matches('.'), 10.0, [0, 0, 0], Anchor::Middle);
        let y = y_max * f64::from(k) / 5.0;
        c.line((x0 - 4.0, py(y)), (x0, py(y)), [0, 0, 0], 1.0);
        c.line((x0, py(y)), (x0 + w, py(y)), [230, 230, 230], 1.0);
        c.text(x0 - 6.0, py(y) + 4.0, &format!("{y:.2}"), 10.0, [0, 0, 0], Anchor::End);
    }
    c.text(x0 + w / 2.0, y0 + h + 32.0, xlabel, 11.0, [0, 0, 0], Anchor::Middle);
    c.text(x0 - 40.0, y0 - 8.0, ylabel, 11.0, [0, 0, 0], Anchor::Start);
    for s in series {
        let pts: Vec<(f32, f32)> = s.points.iter().filter(|p| p.1.is_finite()).map(|&(x, y)| (px(x), py(y))).collect();
        c.polyline(pts, s.color, if s.own { 3.0 } else { 1.5 }, !s.own && s.label.starts_with("none"));
    }
    // Legend below the panel.
    for (i, s) in series.iter().enumerate() {
        let (lx, ly) = (x0 + (i % 2) as f32 * (w / 2.0), y0 + h + 50.0 + (i / 2) as f32 * 15.0);
        c.line((lx, ly - 4.0), (lx + 18.0, ly - 4.0), s.color, if s.own { 3.0 } else { 1.5 });
        c.text(lx + 22.0, ly, &s.label, 10.0, [0, 0, 0], Anchor::Start);
    }
}
