//! The quad: the parallelogram `origin + a·edge_u + b·edge_v`, `a, b ∈ [0, 1]`.
//! Its normal is `edge_u × edge_v` (the side it faces); its texture
//! coordinates are `(u, v) = (a, b)`, so `origin` is the image's bottom-left.
//!
//! | key      | type        | unit   | default     |
//! |----------|-------------|--------|-------------|
//! | `origin` | `[x, y, z]` | metres | required    |
//! | `edge_u` | `[x, y, z]` | metres | required    |
//! | `edge_v` | `[x, y, z]`, not parallel to `edge_u` | metres | required |
//!
//! ```toml
//! [[objects]]
//! type = "quad"
//! origin = [-1, 0, -1]
//! edge_u = [0, 0, 2]
//! edge_v = [2, 0, 0]   # normal = edge_u × edge_v = +y
//! material = "white"
//! ```

use super::ShapeHit;
use crate::math::{Ray, Vec3};

/// A parallelogram spanned by two edges from a corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quad {
    /// The corner, metres.
    pub origin: Vec3,
    /// First edge from the corner, metres.
    pub edge_u: Vec3,
    /// Second edge from the corner, metres.
    pub edge_v: Vec3,
    /// `edge_u × edge_v`, precomputed.
    normal: Vec3,
    /// The dual basis: a point `origin + r` has coordinates
    /// `(r·dual_u, r·dual_v)` in the `(edge_u, edge_v)` basis.
    dual_u: Vec3,
    dual_v: Vec3,
}

impl Quad {
    /// The parallelogram at `origin` spanned by `edge_u` and `edge_v`.
    #[must_use]
    pub fn new(origin: Vec3, edge_u: Vec3, edge_v: Vec3) -> Self {
        let normal = edge_u.cross(edge_v);
        let inv_nn = 1.0 / normal.length_squared();
        // (r × v)·n = r·(v × n) and (u × r)·n = r·(n × u).
        Self { origin, edge_u, edge_v, normal, dual_u: edge_v.cross(normal) * inv_nn, dual_v: normal.cross(edge_u) * inv_nn }
    }

    /// `(edge_u × edge_v, dual_u, dual_v)`: the unnormalised normal and the
    /// dual basis [`Quad::intersect`] tests with (for tests in lanes).
    #[must_use]
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        (self.normal, self.dual_u, self.dual_v)
    }

    /// Nearest hit in `(t_min, t_max)`. Edges are inclusive, so two quads
    /// sharing an edge leave no crack.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let n = self.normal;
        let denom = n.dot(ray.dir);
        if denom == 0.0 {
            return None;
        }
        let t = (self.origin - ray.origin).dot(n) / denom;
        if !(t > t_min && t < t_max) {
            return None;
        }
        // Coordinates of the hit in the (edge_u, edge_v) basis.
        let rel = ray.at(t) - self.origin;
        let (a, b) = (rel.dot(self.dual_u), rel.dot(self.dual_v));
        ((0.0..=1.0).contains(&a) && (0.0..=1.0).contains(&b)).then_some(ShapeHit { t, normal: n, uv: [a, b] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_bounds_and_normal() {
        let q = Quad::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(0.0, 0.0, 2.0), Vec3::new(2.0, 0.0, 0.0));
        let hit = q.intersect(&Ray::new(Vec3::new(0.5, 1.0, 0.5), Vec3::NEG_Y), 0.0, 1e9).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-15);
        assert!(hit.normal.normalize().abs_diff_eq(Vec3::Y, 1e-15));
        assert!(q.intersect(&Ray::new(Vec3::new(1.01, 1.0, 0.5), Vec3::NEG_Y), 0.0, 1e9).is_none());
        assert!(q.intersect(&Ray::new(Vec3::new(0.5, 1.0, -1.01), Vec3::NEG_Y), 0.0, 1e9).is_none());
        // Exactly on the edge counts.
        assert!(q.intersect(&Ray::new(Vec3::new(1.0, 1.0, 1.0), Vec3::NEG_Y), 0.0, 1e9).is_some());
    }
}
