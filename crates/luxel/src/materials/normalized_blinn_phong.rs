//! The energy-normalised Blinn-Phong lobe: `ks · N(α) · (n·h)^α` with
//! Giesen's exact normalisation `N = (α+2)(α+4) / (8π (2^(−α/2) + α))`,
//! which makes the lobe reflect exactly `ks` at normal incidence.
//! Sampled through the half vector: `pdf(wi) = (α+1)/(2π) (n·h)^α / (4 |wo·h|)`.

use crate::spectrum::Channels;
use crate::math::Vec3;
use std::f64::consts::PI;

/// Giesen's normalisation factor.
#[inline]
#[must_use]
pub fn normalization(alpha: f64) -> f64 {
    (alpha + 2.0) * (alpha + 4.0) / (8.0 * PI * (2f64.powf(-alpha / 2.0) + alpha))
}

/// The lobe's value.
#[inline]
#[must_use]
pub fn eval<C: Channels>(ks: C, alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> C {
    if n.dot(wo) <= 0.0 || n.dot(wi) <= 0.0 {
        return C::ZERO;
    }
    let Some(h) = (wo + wi).try_normalize() else { return C::ZERO };
    ks * (normalization(alpha) * n.dot(h).max(0.0).powf(alpha))
}

/// The density of sampling `wi` via the half vector.
#[inline]
#[must_use]
pub fn pdf(alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> f64 {
    if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
        return 0.0;
    }
    let Some(h) = (wo + wi).try_normalize() else { return 0.0 };
    let ch = n.dot(h).max(0.0);
    (alpha + 1.0) / (2.0 * PI) * ch.powf(alpha) / (4.0 * wo.dot(h).abs())
}

/// A half vector (local, z up) with density `(α+1)/(2π) cos^α θh`.
#[inline]
#[must_use]
pub fn sample_h(alpha: f64, u1: f64, u2: f64) -> Vec3 {
    crate::sampling::spherical(u1.powf(1.0 / (alpha + 1.0)), u2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn giesen_values_from_lighting_anchors() {
        // LIGHTING-ANCHORS §2.4 (b): N_B for n = 1, 10, 100.
        for (n, want) in [(1.0, 0.34962), (10.0, 0.66637), (100.0, 4.22079)] {
            assert!((normalization(n) - want).abs() < 5e-5, "{n}: {}", normalization(n));
        }
    }
}
