//! The infinite plane through `point` with normal `normal`.
//!
//! | key      | type        | unit   | default     |
//! |----------|-------------|--------|-------------|
//! | `point`  | `[x, y, z]` | metres | `[0, 0, 0]` |
//! | `normal` | `[x, y, z]`, non-zero (normalised on load) | — | `[0, 1, 0]` |
//!
//! ```toml
//! [[objects]]
//! type = "plane"
//! point = [0, 0, 0]
//! normal = [0, 1, 0]
//! material = "grey"
//! ```

use super::ShapeHit;
use crate::math::{Ray, Vec3};

/// An infinite plane `{x : (x − point)·normal = 0}`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point on the plane, metres.
    pub point: Vec3,
    /// Unit normal.
    pub normal: Vec3,
}

impl Plane {
    /// Nearest hit in `(t_min, t_max)`; rays parallel to the plane miss.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let denom = self.normal.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denom;
        if !(t > t_min && t < t_max) {
            return None;
        }
        // Metres along two fixed directions in the plane.
        let (a, b) = self.normal.any_orthonormal_pair();
        let rel = ray.at(t) - self.point;
        Some(ShapeHit { t, normal: self.normal, uv: [rel.dot(a), rel.dot(b)] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_hits_from_both_sides() {
        let p = Plane { point: Vec3::ZERO, normal: Vec3::Y };
        let down = Ray::new(Vec3::new(3.0, 2.0, 1.0), Vec3::NEG_Y);
        assert!((p.intersect(&down, 0.0, 1e9).unwrap().t - 2.0).abs() < 1e-15);
        let up = Ray::new(Vec3::new(0.0, -1.0, 0.0), Vec3::Y);
        assert!((p.intersect(&up, 0.0, 1e9).unwrap().t - 1.0).abs() < 1e-15);
        assert!(p.intersect(&Ray::new(Vec3::Y, Vec3::X), 0.0, 1e9).is_none());
        assert!(p.intersect(&Ray::new(Vec3::Y, Vec3::Y), 0.0, 1e9).is_none());
    }
}
