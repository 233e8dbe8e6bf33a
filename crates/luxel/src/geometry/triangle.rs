//! The triangle with corners `a`, `b`, `c`; its normal is `(b − a) × (c − a)`
//! (counter-clockwise corners face the viewer, as in OpenGL).
//!
//! | key | type        | unit   | default  |
//! |-----|-------------|--------|----------|
//! | `a`, `b`, `c` | `[x, y, z]`, not collinear | metres | required |
//!
//! ```toml
//! [[objects]]
//! type = "triangle"
//! a = [0, 0, 0]
//! b = [1, 0, 0]
//! c = [0, 1, 0]
//! material = "red"
//! ```

use super::ShapeHit;
use crate::math::{Ray, Vec3};

/// A triangle given by its three corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// First corner, metres.
    pub a: Vec3,
    /// Second corner, metres.
    pub b: Vec3,
    /// Third corner, metres.
    pub c: Vec3,
}

impl Triangle {
    /// Nearest hit in `(t_min, t_max)` (Möller–Trumbore; edges inclusive).
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let e1 = self.b - self.a;
        let e2 = self.c - self.a;
        let p = ray.dir.cross(e2);
        let det = e1.dot(p);
        if det == 0.0 {
            return None;
        }
        let inv = 1.0 / det;
        let s = ray.origin - self.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = ray.dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        (t > t_min && t < t_max).then(|| ShapeHit { t, normal: e1.cross(e2) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_inside_outside() {
        let tri = Triangle { a: Vec3::ZERO, b: Vec3::X, c: Vec3::Y };
        let hit = tri.intersect(&Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::NEG_Z), 0.0, 1e9).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-15);
        assert!(hit.normal.normalize().abs_diff_eq(Vec3::Z, 1e-15));
        assert!(tri.intersect(&Ray::new(Vec3::new(0.6, 0.6, 1.0), Vec3::NEG_Z), 0.0, 1e9).is_none());
        assert!(tri.intersect(&Ray::new(Vec3::new(-0.1, 0.2, 1.0), Vec3::NEG_Z), 0.0, 1e9).is_none());
        // Back side hits too (culling is a shading decision, not geometry's).
        assert!(tri.intersect(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), 0.0, 1e9).is_some());
    }
}
