//! The directional light: parallel light from infinitely far away (the sun).
//! No distance falloff; `intensity` is the irradiance on a surface facing it.
//!
//! | key         | type                       | unit        | default      |
//! |-------------|----------------------------|-------------|--------------|
//! | `direction` | `[x, y, z]`, non-zero       | —           | `[0, -1, 0]` |
//! | `color`     | `[r, g, b]` or `"#rrggbb"` | linear RGB  | `[1, 1, 1]`  |
//! | `intensity` | number ≥ 0                 | W/m² at normal incidence | `1` |
//! | `shadows`   | bool                       | —           | `true`       |
//!
//! `direction` is the way the light *travels* (glTF's −Z of the light node);
//! the lecture's `l` is its opposite.
//!
//! ```toml
//! [[lights]]
//! type = "directional"
//! direction = [-1, -2, -1]
//! intensity = 0.6
//! ```

use crate::math::Vec3;

/// Parallel light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Unit direction of travel.
    pub direction: Vec3,
}
