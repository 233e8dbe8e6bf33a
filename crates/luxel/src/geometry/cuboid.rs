//! The box: all points between the corners `min` and `max`, axis-aligned in
//! the object's own frame (rotate it with a `transform`).
//!
//! | key   | type        | unit   | default  |
//! |-------|-------------|--------|----------|
//! | `min` | `[x, y, z]` | metres | required |
//! | `max` | `[x, y, z]`, each component > `min`'s | metres | required |
//!
//! ```toml
//! [[objects]]
//! type = "box"
//! min = [-0.5, 0, -0.5]
//! max = [0.5, 1, 0.5]
//! transform = { rotate = [0, 30, 0] }
//! material = "white"
//! ```

use super::ShapeHit;
use crate::math::{Ray, Vec3};

/// An axis-aligned box (file key `box`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cuboid {
    /// The corner with the smallest coordinates, metres.
    pub min: Vec3,
    /// The corner with the largest coordinates, metres.
    pub max: Vec3,
}

impl Cuboid {
    /// Nearest hit in `(t_min, t_max)` by the slab method; the normal is the
    /// outward normal of the face hit.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let inv = ray.dir.recip();
        let t0 = (self.min - ray.origin) * inv;
        let t1 = (self.max - ray.origin) * inv;
        // NaN (a ray in a face's plane, 0·∞) is treated as "no constraint".
        let near = t0.min(t1);
        let far = t0.max(t1);
        let t_enter = near.max_element();
        let t_exit = far.min_element();
        if t_enter > t_exit {
            return None;
        }
        let t = if t_enter > t_min && t_enter < t_max {
            t_enter
        } else if t_exit > t_min && t_exit < t_max {
            t_exit
        } else {
            return None;
        };
        let p = ray.at(t);
        let normal = self.face_normal(p);
        // The face's two other axes, scaled to [0, 1].
        let f = (p - self.min) / (self.max - self.min);
        let uv = if normal.x != 0.0 { [f.z, f.y] } else if normal.y != 0.0 { [f.x, f.z] } else { [f.x, f.y] };
        Some(ShapeHit { t, normal, uv })
    }

    /// The outward normal of the face nearest to `p`.
    fn face_normal(&self, p: Vec3) -> Vec3 {
        let size = self.max - self.min;
        let lo = ((p - self.min) / size).abs();
        let hi = ((self.max - p) / size).abs();
        let mut best = (lo.x, Vec3::NEG_X);
        for (d, n) in [(lo.y, Vec3::NEG_Y), (lo.z, Vec3::NEG_Z), (hi.x, Vec3::X), (hi.y, Vec3::Y), (hi.z, Vec3::Z)] {
            if d < best.0 {
                best = (d, n);
            }
        }
        best.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_faces() {
        let b = Cuboid { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let hit = b.intersect(&Ray::new(Vec3::new(0.2, 0.3, 5.0), Vec3::NEG_Z), 0.0, 1e9).unwrap();
        assert!((hit.t - 4.0).abs() < 1e-15);
        assert_eq!(hit.normal, Vec3::Z);
        let hit = b.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.1), Vec3::X), 0.0, 1e9).unwrap();
        assert_eq!(hit.normal, Vec3::NEG_X);
        // From inside: the exit face.
        let hit = b.intersect(&Ray::new(Vec3::ZERO, Vec3::Y), 0.0, 1e9).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-15);
        assert_eq!(hit.normal, Vec3::Y);
        assert!(b.intersect(&Ray::new(Vec3::new(0.0, 2.0, 5.0), Vec3::NEG_Z), 0.0, 1e9).is_none());
    }
}
