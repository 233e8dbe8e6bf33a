//! The Phong reflection model: ambient + Lambertian diffuse + specular.
//!
//! For one light of strength `I` (after falloff and cone):
//!
//! ```text
//! colour = ka·Ia + Σ_lights [ kd·I·max(0, n·l) + ks·I·max(0, v·r)^α ],   r = reflect(−l, n)
//! ```
//!
//! `n` is the unit surface normal, `l` the unit vector toward the light, `v`
//! the unit vector toward the viewer: the lecture's names, with GLSL's
//! `reflect`. A light contributes only where `n·l > 0` (the lecture's GLSL
//! shader does not gate its specular term; see the `phong` integrator).

use crate::math::{reflect, Vec3};

/// Phong's specular lobe: `(r, v·r)` with `r = reflect(−l, n)`.
#[inline]
#[must_use]
pub fn lobe(n: Vec3, l: Vec3, v: Vec3) -> (Vec3, f64) {
    let r = reflect(-l, n);
    (r, v.dot(r))
}

/// `max(0, c)^α`, defined for every `α ≥ 0`: shininess 0 gives a constant
/// 1, never `pow(0, 0)`'s NaN in some GLSL implementations.
#[inline]
#[must_use]
pub fn specular_power(c: f64, shininess: f64) -> f64 {
    if shininess == 0.0 {
        1.0
    } else {
        c.max(0.0).powf(shininess)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shininess_zero_is_finite() {
        assert_eq!(specular_power(0.0, 0.0), 1.0);
        assert_eq!(specular_power(-0.5, 0.0), 1.0);
        assert_eq!(specular_power(-0.5, 8.0), 0.0);
        assert_eq!(specular_power(1.0, 1000.0), 1.0);
    }

    #[test]
    fn phong_fixture_from_lighting_anchors() {
        // LIGHTING-ANCHORS §2.3: coplanar, ∠(r, v) = δ, n = 50.
        let expected = [(0.05, 0.9394), (0.1, 0.7785), (0.2, 0.3654), (0.3, 0.1018)];
        let n = Vec3::Y;
        let l = Vec3::new(-0.3f64.sin(), 0.3f64.cos(), 0.0);
        for (delta, want) in expected {
            // r is l mirrored: angle +0.3 from n; rotate v by δ away from r.
            let angle: f64 = 0.3 + delta;
            let v = Vec3::new(angle.sin(), angle.cos(), 0.0);
            let (_, c) = lobe(n, l, v);
            let got = specular_power(c, 50.0);
            assert!((got - want).abs() < 5e-5, "δ={delta}: {got} vs {want}");
        }
    }
}
