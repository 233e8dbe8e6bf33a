//! An object's placement in the world: an invertible affine 4×4 matrix.
//!
//! In a scene file, `transform` is either a 4×4 `matrix` (rows, column
//! vectors: the point is `M · [x, y, z, 1]ᵀ`) or any of
//!
//! | key         | type                  | unit    | default     |
//! |-------------|-----------------------|---------|-------------|
//! | `scale`     | number or `[x, y, z]` | —       | `1`         |
//! | `rotate`    | `[x, y, z]`           | degrees | `[0, 0, 0]` |
//! | `translate` | `[x, y, z]`           | metres  | `[0, 0, 0]` |
//!
//! applied in that order — scale, then rotation about x, then y, then z,
//! then translation: `M = T · Rz · Ry · Rx · S`.
//!
//! ```toml
//! transform = { scale = [1, 2, 1], rotate = [0, 45, 0], translate = [0, 1, 0] }
//! ```

use crate::math::{Mat3, Mat4, Ray, Vec3};

/// An affine transform with its inverse and normal matrix precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// World from object.
    pub world_from_object: Mat4,
    /// Object from world.
    pub object_from_world: Mat4,
    /// Transforms object-space normals to world space: `(M⁻¹)ᵀ`, upper 3×3.
    pub normal_matrix: Mat3,
}

impl Transform {
    /// Wraps a matrix; `None` if it is not invertible (or not finite).
    #[must_use]
    pub fn from_matrix(world_from_object: Mat4) -> Option<Self> {
        let det = world_from_object.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return None;
        }
        let object_from_world = world_from_object.inverse();
        Some(Self {
            world_from_object,
            object_from_world,
            normal_matrix: Mat3::from_mat4(object_from_world).transpose(),
        })
    }

    /// `T · Rz · Ry · Rx · S`, rotation angles in degrees.
    #[must_use]
    pub fn from_srt(scale: Vec3, rotate_deg: Vec3, translate: Vec3) -> Option<Self> {
        let r = rotate_deg * (std::f64::consts::PI / 180.0);
        let m = Mat4::from_translation(translate)
            * Mat4::from_rotation_z(r.z)
            * Mat4::from_rotation_y(r.y)
            * Mat4::from_rotation_x(r.x)
            * Mat4::from_scale(scale);
        Self::from_matrix(m)
    }

    /// A world-space ray in object space (direction not renormalised, so
    /// the ray parameter `t` means the same point in both spaces).
    #[inline]
    #[must_use]
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray::new(
            self.object_from_world.transform_point3(ray.origin),
            self.object_from_world.transform_vector3(ray.dir),
        )
        .at_time(ray.time)
    }

    /// An object-space normal in world space (unit length).
    #[inline]
    #[must_use]
    pub fn normal_to_world(&self, n: Vec3) -> Vec3 {
        (self.normal_matrix * n).normalize()
    }

    /// An object-space point in world space.
    #[inline]
    #[must_use]
    pub fn point_to_world(&self, p: Vec3) -> Vec3 {
        self.world_from_object.transform_point3(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_is_scale_rotate_translate() {
        let t = Transform::from_srt(Vec3::splat(2.0), Vec3::new(0.0, 90.0, 0.0), Vec3::new(1.0, 0.0, 0.0)).unwrap();
        // x axis: scaled to 2, rotated 90° about y to -z, then moved +x.
        let p = t.point_to_world(Vec3::X);
        assert!(p.abs_diff_eq(Vec3::new(1.0, 0.0, -2.0), 1e-12), "{p}");
    }

    #[test]
    fn normals_stay_perpendicular_under_non_uniform_scale() {
        let t = Transform::from_srt(Vec3::new(1.0, 4.0, 1.0), Vec3::ZERO, Vec3::ZERO).unwrap();
        // The plane x + y = 1 in object space, tangent (1, -1, 0), normal (1, 1, 0).
        let tangent = t.world_from_object.transform_vector3(Vec3::new(1.0, -1.0, 0.0));
        let n = t.normal_to_world(Vec3::new(1.0, 1.0, 0.0));
        assert!(tangent.dot(n).abs() < 1e-12);
    }

    #[test]
    fn singular_matrix_is_refused() {
        assert!(Transform::from_srt(Vec3::new(1.0, 0.0, 1.0), Vec3::ZERO, Vec3::ZERO).is_none());
        assert!(Transform::from_matrix(Mat4::from_cols_array(&[f64::NAN; 16])).is_none());
    }
}
