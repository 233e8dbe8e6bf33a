//! Distance falloff of point and spot lights.
//!
//! | `falloff`            | factor at distance `d`        | as in                           |
//! |----------------------|-------------------------------|---------------------------------|
//! | `"inverse-square"`   | `1 / d²`                      | physics, pbrt, Mitsuba, glTF    |
//! | `"none"`             | `1`                           | the lecture's shader            |
//! | `[kc, kl, kq]`       | `1 / (kc + kl·d + kq·d²)`     | OpenGL 1.x `GL_*_ATTENUATION`   |
//!
//! With `range = R` the factor is further multiplied by glTF
//! KHR_lights_punctual's window `clamp(1 − (d/R)⁴, 0, 1)` (the spec's
//! unsquared form, not three.js's squared one), which is zero beyond `R`.

/// The shape of the distance curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FalloffCurve {
    /// `1 / d²`.
    InverseSquare,
    /// No falloff.
    None,
    /// OpenGL's `1 / (constant + linear·d + quadratic·d²)`.
    Polynomial {
        /// `GL_CONSTANT_ATTENUATION`.
        constant: f64,
        /// `GL_LINEAR_ATTENUATION`, per metre.
        linear: f64,
        /// `GL_QUADRATIC_ATTENUATION`, per square metre.
        quadratic: f64,
    },
}

/// A falloff curve with an optional glTF range window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceFalloff {
    /// The curve.
    pub curve: FalloffCurve,
    /// glTF `range`, metres: the light is zero beyond it.
    pub range: Option<f64>,
}

impl Default for DistanceFalloff {
    fn default() -> Self {
        Self { curve: FalloffCurve::InverseSquare, range: None }
    }
}

impl DistanceFalloff {
    /// The factor by which the light is weakened at distance `d` metres.
    #[inline]
    #[must_use]
    pub fn factor(&self, d: f64) -> f64 {
        let curve = match self.curve {
            FalloffCurve::InverseSquare => 1.0 / (d * d),
            FalloffCurve::None => 1.0,
            FalloffCurve::Polynomial { constant, linear, quadratic } => {
                1.0 / (constant + linear * d + quadratic * d * d)
            }
        };
        match self.range {
            None => curve,
            Some(r) => curve * (1.0 - (d / r).powi(4)).clamp(0.0, 1.0),
        }
    }

    /// A short human description (`luxel info`).
    #[must_use]
    pub fn describe(&self) -> String {
        let curve = match self.curve {
            FalloffCurve::InverseSquare => "inverse-square (1/d²)".to_string(),
            FalloffCurve::None => "none".to_string(),
            FalloffCurve::Polynomial { constant, linear, quadratic } => {
                format!("1/({constant} + {linear}·d + {quadratic}·d²)")
            }
        };
        match self.range {
            None => curve,
            Some(r) => format!("{curve}, range {r} m"),
        }
    }
}
