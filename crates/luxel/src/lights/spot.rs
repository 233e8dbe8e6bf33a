//! The spot light: a point light restricted to a cone around `direction`.
//!
//! | key           | type                       | unit        | default     |
//! |---------------|----------------------------|-------------|-------------|
//! | `position`    | `[x, y, z]`                | metres      | `[0, 0, 0]` |
//! | `direction`   | `[x, y, z]`, non-zero       | —           | `[0, -1, 0]`|
//! | `inner_angle` | number, 0 ≤ inner < outer  | degrees (half-angle) | `0` |
//! | `outer_angle` | number, 0 < outer ≤ 90     | degrees (half-angle) | `45` |
//! | `cone`        | `"gltf"`, `"smoothstep"` or `{ exponent = E }` | — | `"gltf"` |
//! | `color`       | `[r, g, b]` or `"#rrggbb"` | linear RGB  | `[1, 1, 1]` |
//! | `intensity`   | number ≥ 0                 | W/sr on the axis | `1`    |
//! | `falloff`, `range` | as for the point light | —          | `"inverse-square"` |
//! | `shadows`     | bool                       | —           | `true`      |
//!
//! With `cosθ` the cosine of the angle between `direction` and the ray from
//! the light to the point, the cone factor is ([`ConeCurve`]):
//!
//! - `"gltf"` (KHR_lights_punctual's recommended curve):
//!   `a = clamp((cosθ − cos outer) / max(0.001, cos inner − cos outer), 0, 1)`, factor `a²`;
//! - `"smoothstep"` (three.js, pbrt-v4, Blender): `smoothstep(cos outer, cos inner, cosθ)`;
//! - `{ exponent = E }` (OpenGL 1.x): `cosθ^E` where `cosθ ≥ cos outer`, else 0
//!   (`inner_angle` is not used).
//!
//! ```toml
//! [[lights]]
//! type = "spot"
//! position = [0, 4, 0]
//! direction = [0, -1, 0]
//! inner_angle = 20
//! outer_angle = 30
//! cone = "smoothstep"
//! intensity = 20
//! ```

use super::DistanceFalloff;
use crate::math::{smoothstep, Vec3};

/// How the light fades from the cone's axis to its edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConeCurve {
    /// glTF KHR_lights_punctual: squared, linear in cos θ.
    Gltf,
    /// Smoothstep in cos θ (three.js, pbrt-v4, Blender).
    Smoothstep,
    /// OpenGL 1.x `GL_SPOT_EXPONENT` with a hard `GL_SPOT_CUTOFF`.
    Exponent(f64),
}

/// A spot light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// Where the light is, metres.
    pub position: Vec3,
    /// Unit axis of the cone (the way the light travels).
    pub direction: Vec3,
    /// Inner half-angle, radians.
    pub inner_angle: f64,
    /// Outer half-angle, radians.
    pub outer_angle: f64,
    /// The cone curve.
    pub cone: ConeCurve,
    /// How it weakens with distance.
    pub falloff: DistanceFalloff,
    cos_inner: f64,
    cos_outer: f64,
}

impl SpotLight {
    /// The same light moved to `position`, its axis turned to the unit `direction`.
    #[must_use]
    pub fn moved(&self, position: Vec3, direction: Vec3) -> Self {
        Self { position, direction, ..*self }
    }

    /// A spot light; angles are half-angles in radians, `direction` unit length.
    #[must_use]
    pub fn new(
        position: Vec3,
        direction: Vec3,
        inner_angle: f64,
        outer_angle: f64,
        cone: ConeCurve,
        falloff: DistanceFalloff,
    ) -> Self {
        debug_assert!(direction.is_normalized());
        Self {
            position,
            direction,
            inner_angle,
            outer_angle,
            cone,
            falloff,
            cos_inner: inner_angle.cos(),
            cos_outer: outer_angle.cos(),
        }
    }

    /// Unit vector from `p` toward the light, and the distance.
    #[inline]
    #[must_use]
    pub fn toward(&self, p: Vec3) -> (Vec3, f64) {
        super::toward(self.position, p)
    }

    /// The cone factor for light leaving along the unit vector `w`.
    #[inline]
    #[must_use]
    pub fn cone_factor(&self, w: Vec3) -> f64 {
        self.cone_factor_cos(self.direction.dot(w))
    }

    /// The cone factor as a function of `cosθ`, the cosine of the angle off
    /// the axis.
    #[must_use]
    pub fn cone_factor_cos(&self, cos_theta: f64) -> f64 {
        let (cos_inner, cos_outer) = (self.cos_inner, self.cos_outer);
        match self.cone {
            ConeCurve::Gltf => {
                let scale = 1.0 / (cos_inner - cos_outer).max(0.001);
                let a = ((cos_theta - cos_outer) * scale).clamp(0.0, 1.0);
                a * a
            }
            ConeCurve::Smoothstep => smoothstep(cos_outer, cos_inner, cos_theta),
            ConeCurve::Exponent(e) => {
                if cos_theta >= cos_outer {
                    cos_theta.max(0.0).powf(e)
                } else {
                    0.0
                }
            }
        }
    }
}
