//! The procedural checkerboard, in texture coordinates (2D) or in world
//! space (3D, a solid texture that needs no coordinates).

use crate::color::Color;
use crate::math::Vec3;

/// Where the squares are laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckerSpace {
    /// Squares of `1/scale` in texture coordinates.
    Uv,
    /// Cubes of `1/scale` metres in world space.
    World,
}

/// Alternating colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    /// The two colours (the first at the origin's square).
    pub colors: [Color; 2],
    /// Squares per unit.
    pub scale: f64,
    /// 2D or 3D.
    pub space: CheckerSpace,
}

impl Checker {
    /// The colour at `uv` / `p`.
    #[inline]
    #[must_use]
    pub fn eval(&self, uv: [f64; 2], p: Vec3) -> Color {
        let cells = match self.space {
            CheckerSpace::Uv => (uv[0] * self.scale).floor() + (uv[1] * self.scale).floor(),
            CheckerSpace::World => {
                // A hair of offset keeps faces on integer planes (a floor at y = 0) off the seam.
                let q = p * self.scale + Vec3::splat(1e-9);
                q.x.floor() + q.y.floor() + q.z.floor()
            }
        };
        self.colors[usize::from(cells.rem_euclid(2.0) >= 1.0)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alternates() {
        let c = Checker { colors: [Color::ONE, Color::ZERO], scale: 2.0, space: CheckerSpace::Uv };
        assert_eq!(c.eval([0.1, 0.1], Vec3::ZERO), Color::ONE);
        assert_eq!(c.eval([0.6, 0.1], Vec3::ZERO), Color::ZERO);
        assert_eq!(c.eval([0.6, 0.6], Vec3::ZERO), Color::ONE);
        assert_eq!(c.eval([-0.1, 0.1], Vec3::ZERO), Color::ZERO);
        let w = Checker { space: CheckerSpace::World, ..c };
        assert_eq!(w.eval([0.0; 2], Vec3::new(0.1, 0.0, 0.1)), Color::ONE);
        assert_eq!(w.eval([0.0; 2], Vec3::new(0.6, 0.0, 0.1)), Color::ZERO);
    }
}
