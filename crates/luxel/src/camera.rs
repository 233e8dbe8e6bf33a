//! Cameras: where primary rays come from.
//!
//! | key        | type          | unit    | default      |
//! |------------|---------------|---------|--------------|
//! | `type`     | `"perspective"` or `"orthographic"` | — | `"perspective"` |
//! | `position` | `[x, y, z]`   | metres  | `[0, 0, 5]`  |
//! | `look_at`  | `[x, y, z]`, ≠ `position` | metres | `[0, 0, 0]` |
//! | `up`       | `[x, y, z]`, not parallel to the view direction | — | `[0, 1, 0]` |
//! | `fov`      | 0 < fov < 180 (perspective) | degrees, vertical | `45` |
//! | `height`   | number > 0 (orthographic) | metres seen vertically | `2` |
//!
//! Film coordinates run from (0, 0) at the top-left corner of the image to
//! (width, height) at the bottom-right; the centre of pixel (i, j) is
//! (i + ½, j + ½). The camera looks down its local −z (OpenGL, glTF).
//!
//! ```toml
//! [camera]
//! type = "perspective"
//! position = [0, 2, 8]
//! look_at = [0, 1, 0]
//! up = [0, 1, 0]
//! fov = 40
//! ```

use crate::math::{Ray, Vec3};

/// The projection of a camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Pinhole camera with a vertical field of view, radians.
    Perspective {
        /// Vertical field of view, radians.
        fov: f64,
    },
    /// Parallel projection seeing `height` metres vertically.
    Orthographic {
        /// Height of the view, metres.
        height: f64,
    },
}

/// A camera with its orthonormal frame and the film it exposes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, metres.
    pub position: Vec3,
    /// The point looked at.
    pub look_at: Vec3,
    /// The up hint.
    pub up: Vec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// Camera right (+x), world space.
    right: Vec3,
    /// Camera up (+y), world space.
    true_up: Vec3,
    /// Viewing direction (−z), world space.
    forward: Vec3,
}

impl Camera {
    /// A camera at `position` looking at `look_at`. `None` if the view
    /// direction is zero or parallel to `up`.
    #[must_use]
    pub fn new(position: Vec3, look_at: Vec3, up: Vec3, projection: Projection) -> Option<Self> {
        let forward = (look_at - position).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let true_up = right.cross(forward);
        Some(Self { position, look_at, up, projection, right, true_up, forward })
    }

    /// The unit viewing direction.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// The primary ray through film point `(x, y)` (pixels from the
    /// top-left) of a `width × height` image. The direction is unit length.
    #[inline]
    #[must_use]
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> Ray {
        let (w, h) = (f64::from(width), f64::from(height));
        // Screen coordinates: [-aspect, aspect] × [-1, 1], y up.
        let sx = (2.0 * x / w - 1.0) * (w / h);
        let sy = 1.0 - 2.0 * y / h;
        match self.projection {
            Projection::Perspective { fov } => {
                let t = (0.5 * fov).tan();
                let dir = self.forward + (sx * t) * self.right + (sy * t) * self.true_up;
                Ray::new(self.position, dir.normalize())
            }
            Projection::Orthographic { height } => {
                let half = 0.5 * height;
                let origin = self.position + (sx * half) * self.right + (sy * half) * self.true_up;
                Ray::new(origin, self.forward)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_pixel_looks_at_target() {
        let cam = Camera::new(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Perspective { fov: 1.0 }).unwrap();
        let r = cam.ray(50.0, 50.0, 100, 100);
        assert!(r.dir.abs_diff_eq(Vec3::NEG_Z, 1e-15));
        // Top-left corner is up and to the left.
        let r = cam.ray(0.0, 0.0, 100, 100);
        assert!(r.dir.x < 0.0 && r.dir.y > 0.0);
        // The top edge is fov/2 above the axis.
        let r = cam.ray(50.0, 0.0, 100, 100);
        assert!((r.dir.y.atan2(-r.dir.z) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn orthographic_rays_are_parallel() {
        let cam = Camera::new(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y, Projection::Orthographic { height: 4.0 }).unwrap();
        let a = cam.ray(0.0, 0.0, 200, 100);
        let b = cam.ray(200.0, 100.0, 200, 100);
        assert_eq!(a.dir, b.dir);
        assert!(a.origin.abs_diff_eq(Vec3::new(-4.0, 2.0, 5.0), 1e-12));
        assert!(b.origin.abs_diff_eq(Vec3::new(4.0, -2.0, 5.0), 1e-12));
    }

    #[test]
    fn degenerate_frames_are_refused() {
        let p = Projection::Perspective { fov: 1.0 };
        assert!(Camera::new(Vec3::ZERO, Vec3::ZERO, Vec3::Y, p).is_none());
        assert!(Camera::new(Vec3::ZERO, Vec3::new(0.0, -3.0, 0.0), Vec3::Y, p).is_none());
    }
}
