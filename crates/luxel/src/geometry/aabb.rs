//! Axis-aligned bounding boxes in `f32`, the currency of the BVH.

use crate::math::Vec3;

/// A box `[min, max]`; empty when any `min > max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: [f32; 3],
    /// Largest corner.
    pub max: [f32; 3],
}

impl Default for Aabb {
    /// The empty box.
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    /// The empty box (the identity of [`Aabb::union`]).
    pub const EMPTY: Aabb = Aabb { min: [f32::INFINITY; 3], max: [f32::NEG_INFINITY; 3] };

    /// The smallest `f32` box containing the `f64` points (rounded outward).
    #[must_use]
    pub fn from_points(points: &[Vec3]) -> Self {
        let mut b = Self::EMPTY;
        for p in points {
            for k in 0..3 {
                b.min[k] = b.min[k].min(down(p[k]));
                b.max[k] = b.max[k].max(up(p[k]));
            }
        }
        b
    }

    /// The box grown to contain `p`.
    #[inline]
    #[must_use]
    pub fn with_point(mut self, p: [f32; 3]) -> Self {
        for k in 0..3 {
            self.min[k] = self.min[k].min(p[k]);
            self.max[k] = self.max[k].max(p[k]);
        }
        self
    }

    /// The smallest box containing both.
    #[inline]
    #[must_use]
    pub fn union(mut self, o: &Aabb) -> Self {
        for k in 0..3 {
            self.min[k] = self.min[k].min(o.min[k]);
            self.max[k] = self.max[k].max(o.max[k]);
        }
        self
    }

    /// Half the surface area (what the SAH compares); 0 for an empty box.
    #[inline]
    #[must_use]
    pub fn half_area(&self) -> f32 {
        let d = [self.max[0] - self.min[0], self.max[1] - self.min[1], self.max[2] - self.min[2]];
        if d.iter().any(|&x| !(x >= 0.0)) {
            return 0.0;
        }
        Self::half_area_of(d)
    }

    /// [`Aabb::half_area`] of a box whose extents `d` are known not to be
    /// negative (the SAH sweep's, which skips the test).
    #[inline(always)]
    #[must_use]
    pub(crate) fn half_area_of(d: [f32; 3]) -> f32 {
        d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
    }

    /// The centre.
    #[inline]
    #[must_use]
    pub fn centroid(&self) -> [f32; 3] {
        [0.5 * (self.min[0] + self.max[0]), 0.5 * (self.min[1] + self.max[1]), 0.5 * (self.min[2] + self.max[2])]
    }

    /// Whether the box holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        (0..3).any(|k| !(self.min[k] <= self.max[k]))
    }

    /// The box grown by a relative margin so that rays whose `f64` origin
    /// was rounded to `f32` cannot miss what it contains.
    #[must_use]
    pub fn padded(mut self) -> Self {
        for k in 0..3 {
            let m = self.min[k].abs().max(self.max[k].abs()) * 4.0 * f32::EPSILON + f32::MIN_POSITIVE;
            self.min[k] -= m;
            self.max[k] += m;
        }
        self
    }

    /// The box as `f64` corners.
    #[must_use]
    pub fn corners(&self) -> (Vec3, Vec3) {
        (
            Vec3::new(self.min[0].into(), self.min[1].into(), self.min[2].into()),
            Vec3::new(self.max[0].into(), self.max[1].into(), self.max[2].into()),
        )
    }
}

/// The largest `f32` not above `x`.
#[inline]
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x { f.next_down() } else { f }
}

/// The smallest `f32` not below `x`.
#[inline]
fn up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x { f.next_up() } else { f }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outward_rounding_contains_the_points() {
        let pts = [Vec3::new(0.1, -0.3, 1e-9), Vec3::new(1.0 / 3.0, 7.7, -2.2)];
        let b = Aabb::from_points(&pts);
        for p in pts {
            for k in 0..3 {
                assert!(f64::from(b.min[k]) <= p[k] && p[k] <= f64::from(b.max[k]));
            }
        }
        assert!(Aabb::EMPTY.is_empty() && Aabb::EMPTY.half_area() == 0.0);
        let unit = Aabb { min: [0.0; 3], max: [1.0; 3] };
        assert_eq!(unit.half_area(), 3.0);
    }
}
