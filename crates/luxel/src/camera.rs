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
//! | `near`     | number > 0    | metres  | `0.01`       |
//! | `far`      | number > `near` | metres | `10000`     |
//!
//! `near` and `far` are the rasteriser's clip planes (what the ray tracers
//! see is not clipped).
//!
//! A camera may instead be given as OpenGL matrices, to reproduce any
//! OpenGL program's frame: `view` and `projection`, each 4 rows of 4
//! numbers (row-major, column vectors, clip z in [−w, w]); camera rays are
//! then the unprojected pixel centres, from the near plane toward the far
//! plane.
//!
//! ```toml
//! [camera]
//! view = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]]
//! projection = [[2.414, 0, 0, 0], [0, 2.414, 0, 0], [0, 0, -1.002, -0.2002], [0, 0, -1, 0]]
//! ```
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

use crate::math::{Mat4, Ray, Vec3, Vec4};

/// The projection of a camera.
#[derive(Clone, Copy, Debug, PartialEq)]
// One per camera: being `Copy` is worth more than the 256 bytes the
// matrices variant takes.
#[allow(clippy::large_enum_variant)]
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
    /// Explicit OpenGL view and projection matrices.
    Matrices {
        /// World to camera.
        view: Mat4,
        /// Camera to clip space.
        projection: Mat4,
    },
}

/// A moving camera's keyframed eye and target (either may stay put).
#[derive(Clone, Debug, PartialEq)]
pub struct CameraMoves {
    /// Where the eye is over time.
    pub position: Option<crate::geometry::Track>,
    /// What it looks at over time.
    pub look_at: Option<crate::geometry::Track>,
}

/// A camera with its orthonormal frame and the film it exposes.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Eye position, metres.
    pub position: Vec3,
    /// The point looked at.
    pub look_at: Vec3,
    /// The up hint.
    pub up: Vec3,
    /// Perspective, orthographic or explicit matrices.
    pub projection: Projection,
    /// Near clip distance, metres.
    pub near: f64,
    /// Far clip distance, metres.
    pub far: f64,
    /// When the shutter opens and closes, seconds (`[camera] shutter`):
    /// each camera ray travels at an instant drawn uniformly between them.
    /// Equal: no motion blur, every ray at that instant.
    pub shutter: [f64; 2],
    /// Keyframed `position` and `look_at` (perspective and orthographic
    /// cameras); `None` for a camera that stays put.
    pub moves: Option<Box<CameraMoves>>,
    /// Clip space to world (matrix cameras).
    unproject: Mat4,
    /// Camera right (+x), world space.
    right: Vec3,
    /// Camera up (+y), world space.
    true_up: Vec3,
    /// Viewing direction (−z), world space.
    forward: Vec3,
    /// A perspective camera's field of view and the tangent of half of it
    /// (used while `projection` still has that field of view).
    tan_half_fov: (f64, f64),
}

impl Camera {
    /// A camera at `position` looking at `look_at`. `None` if the view
    /// direction is zero or parallel to `up`.
    #[must_use]
    pub fn new(position: Vec3, look_at: Vec3, up: Vec3, projection: Projection) -> Option<Self> {
        let forward = (look_at - position).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let true_up = right.cross(forward);
        let tan_half_fov = match projection {
            Projection::Perspective { fov } => (fov, (0.5 * fov).tan()),
            _ => (f64::NAN, f64::NAN),
        };
        Some(Self { position, look_at, up, projection, near: 0.01, far: 1e4, shutter: [0.0; 2], moves: None, unproject: Mat4::IDENTITY, right, true_up, forward, tan_half_fov })
    }

    /// A camera given by OpenGL `view` and `projection` matrices; `None`
    /// when `projection · view` is singular or the view is degenerate.
    #[must_use]
    pub fn from_matrices(view: Mat4, projection: Mat4) -> Option<Self> {
        let vp = projection * view;
        if !vp.is_finite() || vp.determinant().abs() < 1e-300 || view.determinant().abs() < 1e-300 {
            return None;
        }
        let inv_view = view.inverse();
        let position = inv_view.transform_point3(Vec3::ZERO);
        let forward = inv_view.transform_vector3(Vec3::NEG_Z).try_normalize()?;
        let true_up = inv_view.transform_vector3(Vec3::Y).try_normalize()?;
        let right = forward.cross(true_up).try_normalize()?;
        // Near and far from where the clip planes cross the view axis.
        let depth = |z_ndc: f64| {
            let p = projection.inverse() * Vec4::new(0.0, 0.0, z_ndc, 1.0);
            -p.z / p.w
        };
        Some(Self {
            position,
            look_at: position + forward,
            up: true_up,
            projection: Projection::Matrices { view, projection },
            near: depth(-1.0),
            far: depth(1.0),
            shutter: [0.0; 2],
            moves: None,
            unproject: vp.inverse(),
            right,
            true_up,
            forward,
            tan_half_fov: (f64::NAN, f64::NAN),
        })
    }

    /// The instant at `u` in [0, 1) of the shutter's interval.
    #[inline]
    #[must_use]
    pub fn time(&self, u: f64) -> f64 {
        self.shutter[0] + u * (self.shutter[1] - self.shutter[0])
    }

    /// The camera where its keyframes put it at `time` (`None` when it does
    /// not move, or where the keys would leave it no viewing direction).
    #[must_use]
    pub fn moved_to(&self, time: f64) -> Option<Camera> {
        let m = self.moves.as_ref()?;
        let position = m.position.as_ref().map_or(self.position, |t| t.at(time));
        let look_at = m.look_at.as_ref().map_or(self.look_at, |t| t.at(time));
        let mut c = Camera::new(position, look_at, self.up, self.projection)?.with_clip(self.near, self.far);
        c.shutter = self.shutter;
        Some(c)
    }

    /// Whether the shutter is open for a while (so the image can blur).
    #[inline]
    #[must_use]
    pub fn blurs(&self) -> bool {
        self.shutter[1] > self.shutter[0]
    }

    /// The camera ray that reaches world point `p` (for shading a point the
    /// rasteriser found): from the eye, or along the view direction for
    /// parallel projections.
    #[must_use]
    pub fn ray_to(&self, p: Vec3) -> Ray {
        let parallel = match self.projection {
            Projection::Orthographic { .. } => true,
            Projection::Matrices { projection, .. } => projection.row(3) == Vec4::new(0.0, 0.0, 0.0, 1.0),
            Projection::Perspective { .. } => false,
        };
        if parallel {
            let back = (p - self.position).dot(self.forward);
            Ray::new(p - back * self.forward, self.forward)
        } else {
            Ray::new(self.position, (p - self.position).normalize())
        }
    }

    /// The same camera with clip distances `near < far`.
    #[must_use]
    pub fn with_clip(mut self, near: f64, far: f64) -> Self {
        self.near = near;
        self.far = far;
        self
    }

    /// OpenGL's view matrix (world to camera, looking down −z).
    #[must_use]
    pub fn view_matrix(&self) -> Mat4 {
        match self.projection {
            Projection::Matrices { view, .. } => view,
            _ => Mat4::look_at_rh(self.position, self.position + self.forward, self.true_up),
        }
    }

    /// OpenGL's projection matrix for a `width × height` film (clip z in
    /// [−w, w], `near` and `far` the clip planes).
    #[must_use]
    pub fn projection_matrix(&self, width: u32, height: u32) -> Mat4 {
        let aspect = f64::from(width) / f64::from(height);
        match self.projection {
            Projection::Perspective { fov } => Mat4::perspective_rh_gl(fov, aspect, self.near, self.far),
            Projection::Orthographic { height } => {
                let (h, w) = (0.5 * height, 0.5 * height * aspect);
                Mat4::orthographic_rh_gl(-w, w, -h, h, self.near, self.far)
            }
            Projection::Matrices { projection, .. } => projection,
        }
    }

    /// The unit viewing direction.
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// The primary ray through film point `(x, y)` (pixels from the
    /// top-left) of a `width × height` image. The direction is unit length.
    #[inline(always)]
    #[must_use]
    pub fn ray(&self, x: f64, y: f64, width: u32, height: u32) -> Ray {
        let (w, h) = (f64::from(width), f64::from(height));
        // Screen coordinates: [-aspect, aspect] × [-1, 1], y up.
        let sx = (2.0 * x / w - 1.0) * (w / h);
        let sy = 1.0 - 2.0 * y / h;
        match self.projection {
            Projection::Perspective { fov } => {
                let t = if fov == self.tan_half_fov.0 { self.tan_half_fov.1 } else { (0.5 * fov).tan() };
                let dir = self.forward + (sx * t) * self.right + (sy * t) * self.true_up;
                Ray::new(self.position, dir.normalize())
            }
            Projection::Orthographic { height } => {
                let half = 0.5 * height;
                let origin = self.position + (sx * half) * self.right + (sy * half) * self.true_up;
                Ray::new(origin, self.forward)
            }
            Projection::Matrices { .. } => self.matrices_ray(2.0 * x / w - 1.0, sy),
        }
    }

    /// A matrix camera's ray through normalised device coordinates (nx, ny).
    #[inline(never)]
    fn matrices_ray(&self, nx: f64, ny: f64) -> Ray {
        // The pixel centre on the near and far planes.
        let near = self.unproject * Vec4::new(nx, ny, -1.0, 1.0);
        let far = self.unproject * Vec4::new(nx, ny, 1.0, 1.0);
        let (a, b) = (near.truncate() / near.w, far.truncate() / far.w);
        Ray::new(a, (b - a).normalize())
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
    fn matrix_cameras_cast_the_rays_of_the_camera_they_describe() {
        let cam = Camera::new(Vec3::new(1.0, 2.0, 5.0), Vec3::new(0.0, 0.5, 0.0), Vec3::Y, Projection::Perspective { fov: 0.8 }).unwrap().with_clip(0.1, 100.0);
        let m = Camera::from_matrices(cam.view_matrix(), cam.projection_matrix(64, 48)).unwrap();
        assert!((m.near - 0.1).abs() < 1e-9 && (m.far - 100.0).abs() < 1e-6);
        assert!(m.position.abs_diff_eq(cam.position, 1e-9));
        for (x, y) in [(0.0, 0.0), (32.0, 24.0), (63.5, 10.25)] {
            let (a, b) = (cam.ray(x, y, 64, 48), m.ray(x, y, 64, 48));
            assert!(a.dir.abs_diff_eq(b.dir, 1e-9), "{:?} vs {:?}", a.dir, b.dir);
            // b starts on the near plane, on a's line.
            let t = (b.origin - a.origin).dot(a.dir);
            assert!((a.at(t) - b.origin).length() < 1e-9 && t > 0.0);
        }
    }

    #[test]
    fn degenerate_frames_are_refused() {
        let p = Projection::Perspective { fov: 1.0 };
        assert!(Camera::new(Vec3::ZERO, Vec3::ZERO, Vec3::Y, p).is_none());
        assert!(Camera::new(Vec3::ZERO, Vec3::new(0.0, -3.0, 0.0), Vec3::Y, p).is_none());
    }
}
