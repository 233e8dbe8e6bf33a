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
//!
//! Every triangle, alone or in a mesh, is intersected by the watertight
//! test of Woop, Benthin and Wald (*JCGT* 2013): a ray aimed exactly at an
//! edge or vertex shared by two triangles hits at least one of them.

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
    /// Nearest hit in `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let hit = RayFrame::new(ray).intersect(self.a, self.b, self.c, t_min, t_max)?;
        Some(ShapeHit { t: hit.t, normal: (self.b - self.a).cross(self.c - self.a), uv: [hit.bary[1], hit.bary[2]] })
    }
}

/// A watertight triangle hit: distance and barycentric weights of `a, b, c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter.
    pub t: f64,
    /// Weights of the corners (sum to 1).
    pub bary: [f64; 3],
}

/// Per-ray constants of the watertight test: the ray's dominant axis and
/// the shear that maps its direction to +z.
#[derive(Clone, Copy, Debug)]
pub struct RayFrame {
    origin: Vec3,
    k: [usize; 3],
    shear: [f64; 3],
}

impl RayFrame {
    /// Prepares `ray` (any non-zero direction).
    #[inline]
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let a = d.abs();
        let kz = if a.x >= a.y && a.x >= a.z { 0 } else if a.y >= a.z { 1 } else { 2 };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        let d = [d.x, d.y, d.z, 0.0];
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Self { origin: ray.origin, k: [kx, ky, kz], shear: [d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]] }
    }

    /// The hit with triangle `(a, b, c)` in `(t_min, t_max)`, both sides.
    #[inline]
    #[must_use]
    pub fn intersect(&self, a: Vec3, b: Vec3, c: Vec3, t_min: f64, t_max: f64) -> Option<TriangleHit> {
        let [sx, sy, sz] = self.shear;
        // The corners relative to the origin with their axes permuted (an
        // array of four, indexed by the axis masked to two bits: indexing
        // glam's vector by a run-time axis is a `match` that can panic).
        let permuted = |p: Vec3| {
            let q = p - self.origin;
            let q = [q.x, q.y, q.z, 0.0];
            self.k.map(|k| q[k & 3])
        };
        let (a, b, c) = (permuted(a), permuted(b), permuted(c));
        let (ax, ay) = (a[0] - sx * a[2], a[1] - sy * a[2]);
        let (bx, by) = (b[0] - sx * b[2], b[1] - sy * b[2]);
        let (cx, cy) = (c[0] - sx * c[2], c[1] - sy * c[2]);
        let u = edge(cx, cy, bx, by);
        let v = edge(ax, ay, cx, cy);
        let w = edge(bx, by, ax, ay);
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            return None;
        }
        let t_scaled = u * (sz * a[2]) + v * (sz * b[2]) + w * (sz * c[2]);
        let t = t_scaled / det;
        if !(t > t_min && t < t_max) {
            return None;
        }
        let inv = 1.0 / det;
        Some(TriangleHit { t, bary: [u * inv, v * inv, w * inv] })
    }
}

/// The edge function `px·qy − py·qx` with its sign exact: the projected
/// corners are computed the same way in every triangle that shares them, so
/// exact signs make neighbours agree on which side of a shared edge (or
/// vertex) a ray passes — the watertightness of Woop et al. When rounding
/// could have decided the sign, the products are redone without error (FMA).
#[inline]
fn edge(px: f64, py: f64, qx: f64, qy: f64) -> f64 {
    let (a, b) = (px * qy, py * qx);
    let d = a - b;
    if d.abs() > 4.0 * f64::EPSILON * (a.abs() + b.abs()) {
        return d;
    }
    d + (px.mul_add(qy, -a) - py.mul_add(qx, -b))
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

    #[test]
    fn barycentrics_reconstruct_the_point() {
        let (a, b, c) = (Vec3::new(0.3, -1.0, 2.0), Vec3::new(2.0, 0.5, 1.0), Vec3::new(-1.0, 1.5, 0.0));
        let ray = Ray::new(Vec3::new(0.2, 0.1, 6.0), Vec3::new(0.05, 0.02, -1.0).normalize());
        let h = RayFrame::new(&ray).intersect(a, b, c, 0.0, 1e9).unwrap();
        let p = a * h.bary[0] + b * h.bary[1] + c * h.bary[2];
        assert!((p - ray.at(h.t)).length() < 1e-12);
        assert!((h.bary.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
}
