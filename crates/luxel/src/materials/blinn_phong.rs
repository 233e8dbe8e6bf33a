//! The Blinn-Phong specular lobe: `max(0, n·h)^α` with the half vector
//! `h = normalize(l + v)`. What OpenGL 1.x, MTL `illum 2` and three.js's
//! `MeshPhongMaterial` actually compute; its highlight is wider than
//! Phong's at the same α (α' ≈ 4α matches Phong's width).

use crate::math::Vec3;

/// Blinn-Phong's specular lobe: `(h, n·h)`. When `l = −v` exactly, `h` is
/// undefined; `n` is used, so the highlight is `(n·n)^α = 1` there only if
/// the light is behind, where the `n·l > 0` gate removes it anyway.
#[inline]
#[must_use]
pub fn lobe(n: Vec3, l: Vec3, v: Vec3) -> (Vec3, f64) {
    let h = (l + v).try_normalize().unwrap_or(n);
    (h, n.dot(h))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::phong::specular_power;

    #[test]
    fn blinn_fixture_from_lighting_anchors() {
        // LIGHTING-ANCHORS §2.3: coplanar, ∠(r, v) = δ.
        let deltas = [0.05, 0.1, 0.2, 0.3];
        let with_4n = [0.9394, 0.7787, 0.3673, 0.1045];
        let with_n = [0.9845, 0.9394, 0.7785, 0.5686];
        let n = Vec3::Y;
        let l = Vec3::new(-0.3f64.sin(), 0.3f64.cos(), 0.0);
        for i in 0..4 {
            let angle: f64 = 0.3 + deltas[i];
            let v = Vec3::new(angle.sin(), angle.cos(), 0.0);
            let (_, c) = lobe(n, l, v);
            assert!((specular_power(c, 200.0) - with_4n[i]).abs() < 5e-5);
            assert!((specular_power(c, 50.0) - with_n[i]).abs() < 5e-5);
        }
    }
}
