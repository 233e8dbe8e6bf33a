//! The sphere: all points at distance `radius` from `center`.
//!
//! | key      | type          | unit   | default     |
//! |----------|---------------|--------|-------------|
//! | `center` | `[x, y, z]`   | metres | `[0, 0, 0]` |
//! | `radius` | number > 0    | metres | `1`         |
//!
//! ```toml
//! [[objects]]
//! type = "sphere"
//! center = [0, 1, 0]
//! radius = 1
//! material = "teal"
//! ```

use super::ShapeHit;
use crate::math::{Ray, Vec3};

/// A sphere given by its centre and radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre, metres.
    pub center: Vec3,
    /// Radius, metres (> 0).
    pub radius: f64,
}

impl Sphere {
    /// Nearest hit in `(t_min, t_max)`, its normal of unit length (its
    /// texture coordinates [`sphere_uv`] of it).
    ///
    /// Solves `|o + t·d − c|² = r²` in the form of *Ray Tracing Gems* ch. 7,
    /// which keeps full precision when the sphere is small or far away.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        let f = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let b = -f.dot(ray.dir);
        // r² − |f + (b/a)·d|², times a: the discriminant without cancellation.
        let perp = f + (b / a) * ray.dir;
        let disc = a * (self.radius * self.radius - perp.length_squared());
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        let q = b + b.signum() * sq;
        let (t0, t1) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            let (x, y) = (q / a, f.length_squared() - self.radius * self.radius);
            let other = y / q;
            if x < other { (x, other) } else { (other, x) }
        };
        let t = if t0 > t_min && t0 < t_max {
            t0
        } else if t1 > t_min && t1 < t_max {
            t1
        } else {
            return None;
        };
        let n = (ray.at(t) - self.center) / self.radius;
        // The texture coordinates are the shape's to work out (`Shape::uv`).
        Some(ShapeHit { t, normal: n, uv: [0.0; 2] })
    }
}

/// Longitude–latitude coordinates of a unit direction: `u` runs once round
/// the y axis from −x, `v` from 0 at the south pole to 1 at the north.
#[inline]
#[must_use]
pub fn sphere_uv(n: Vec3) -> [f64; 2] {
    let u = (n.z.atan2(-n.x) + std::f64::consts::PI) / (2.0 * std::f64::consts::PI);
    let v = 1.0 - n.y.clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
    [u, v]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_front_and_back() {
        let s = Sphere { center: Vec3::new(0.0, 0.0, -5.0), radius: 1.0 };
        let ray = Ray::new(Vec3::ZERO, Vec3::NEG_Z);
        let hit = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
        assert!((hit.t - 4.0).abs() < 1e-12);
        assert!((hit.normal - Vec3::Z).length() < 1e-12);
        // From inside, the far side.
        let inside = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::X);
        let hit = s.intersect(&inside, 0.0, f64::INFINITY).unwrap();
        assert!((hit.t - 1.0).abs() < 1e-12);
        // Behind the ray and beyond t_max: no hit.
        assert!(s.intersect(&Ray::new(Vec3::ZERO, Vec3::Z), 0.0, f64::INFINITY).is_none());
        assert!(s.intersect(&ray, 0.0, 3.9).is_none());
        // A miss.
        assert!(s.intersect(&Ray::new(Vec3::new(0.0, 1.01, 0.0), Vec3::NEG_Z), 0.0, 1e9).is_none());
    }

    #[test]
    fn small_far_sphere_keeps_precision() {
        let s = Sphere { center: Vec3::new(0.0, 0.0, -1e5), radius: 1e-2 };
        let ray = Ray::new(Vec3::ZERO, Vec3::NEG_Z);
        let hit = s.intersect(&ray, 0.0, f64::INFINITY).unwrap();
        assert!((hit.t - (1e5 - 1e-2)).abs() < 1e-9);
    }

    #[test]
    fn unnormalised_direction_gives_same_point() {
        let s = Sphere { center: Vec3::new(1.0, 2.0, -5.0), radius: 2.0 };
        let d = Vec3::new(0.1, 0.3, -1.0);
        let h1 = s.intersect(&Ray::new(Vec3::ZERO, d), 0.0, 1e9).unwrap();
        let h2 = s.intersect(&Ray::new(Vec3::ZERO, 3.0 * d), 0.0, 1e9).unwrap();
        assert!((d * h1.t - 3.0 * d * h2.t).length() < 1e-12);
    }
}
