//! Tone maps: linear radiance (after exposure) to display values in [0, 1].
//!
//! | `tonemap`    | per channel `x ↦`                               |
//! |--------------|-------------------------------------------------|
//! | `"clamp"`    | `clamp(x, 0, 1)` — what a GLSL shader writing an 8-bit framebuffer does |
//! | `"reinhard"` | `x / (1 + x)`                                   |
//! | `"aces"`     | Narkowicz's ACES filmic fit `x(2.51x + 0.03) / (x(2.43x + 0.59) + 0.14)`, clamped |
//!
//! Exposure `E` (stops) multiplies the linear value by `2^E` first.

/// A tone-mapping operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp to [0, 1].
    #[default]
    Clamp,
    /// Reinhard's `x / (1 + x)`.
    Reinhard,
    /// Narkowicz's ACES filmic approximation.
    Aces,
}

impl Tonemap {
    /// Every tone map, in the order the scene format lists them.
    pub const ALL: [Tonemap; 3] = [Tonemap::Clamp, Tonemap::Reinhard, Tonemap::Aces];

    /// The tone map a scene file spells `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Tonemap::Clamp => "clamp",
            Tonemap::Reinhard => "reinhard",
            Tonemap::Aces => "aces",
        }
    }

    /// Maps one linear channel value to [0, 1]. NaN maps to 0.
    #[inline]
    #[must_use]
    pub fn apply(self, x: f64) -> f64 {
        let x = if x.is_nan() { 0.0 } else { x.max(0.0) };
        let y = match self {
            Tonemap::Clamp => x,
            Tonemap::Reinhard => x / (1.0 + x),
            Tonemap::Aces => (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14),
        };
        if y.is_nan() { 1.0 } else { y.clamp(0.0, 1.0) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tonemaps() {
        assert_eq!(Tonemap::Clamp.apply(0.25), 0.25);
        assert_eq!(Tonemap::Clamp.apply(3.0), 1.0);
        assert_eq!(Tonemap::Clamp.apply(-1.0), 0.0);
        assert_eq!(Tonemap::Reinhard.apply(1.0), 0.5);
        assert!(Tonemap::Reinhard.apply(1e6) < 1.0);
        assert!((Tonemap::Aces.apply(1.0) - 2.54 / 3.16).abs() < 1e-12);
        for t in [Tonemap::Clamp, Tonemap::Reinhard, Tonemap::Aces] {
            assert_eq!(t.apply(f64::NAN), 0.0);
            assert_eq!(t.apply(f64::INFINITY), 1.0);
            // Monotone.
            let mut prev = 0.0;
            for i in 0..1000 {
                let y = t.apply(f64::from(i) * 0.01);
                assert!(y >= prev);
                prev = y;
            }
        }
    }
}
