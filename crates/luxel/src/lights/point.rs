//! The point light: light from one point, equally in all directions.
//!
//! | key         | type                       | unit        | default     |
//! |-------------|----------------------------|-------------|-------------|
//! | `position`  | `[x, y, z]`                | metres      | `[0, 0, 0]` |
//! | `color`     | `[r, g, b]` or `"#rrggbb"` | linear RGB  | `[1, 1, 1]` |
//! | `intensity` | number ≥ 0                 | W/sr        | `1`         |
//! | `falloff`   | `"inverse-square"`, `"none"` or `[constant, linear, quadratic]` | — | `"inverse-square"` |
//! | `range`     | number > 0                 | metres      | none        |
//! | `shadows`   | bool                       | —           | `true`      |
//!
//! See [`super::DistanceFalloff`] for the exact curves.
//!
//! ```toml
//! [[lights]]
//! type = "point"
//! position = [2, 4, 3]
//! intensity = 10
//! falloff = "inverse-square"
//! ```

use super::DistanceFalloff;
use crate::math::Vec3;

/// An isotropic point light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where the light is, metres.
    pub position: Vec3,
    /// How it weakens with distance.
    pub falloff: DistanceFalloff,
}

impl PointLight {
    /// Unit vector from `p` toward the light, and the distance.
    #[inline]
    #[must_use]
    pub fn toward(&self, p: Vec3) -> (Vec3, f64) {
        super::toward(self.position, p)
    }
}
