//! The energy-normalised (modified) Phong lobe of Lafortune and Willems:
//! `f = ks·(α + 2)/(2π)·max(0, cos ψ)^α`, ψ the angle between `ωi` and the
//! mirror direction of `ωo`. It never reflects more than it receives: at
//! normal incidence it reflects exactly `ks`, and less toward grazing.
//! Sampled around the mirror direction with density `(α + 1)/(2π) cos^α ψ`.

use crate::spectrum::Channels;
use crate::math::Vec3;
use std::f64::consts::PI;

/// The lobe's value for unit `wi` given the mirror direction `r` of `wo`.
#[inline]
#[must_use]
pub fn eval<C: Channels>(ks: C, alpha: f64, r: Vec3, wi: Vec3) -> C {
    let c = r.dot(wi);
    if c <= 0.0 { C::ZERO } else { ks * ((alpha + 2.0) / (2.0 * PI) * c.powf(alpha)) }
}

/// The density of [`sample`]: `(α + 1)/(2π) cos^α ψ`.
#[inline]
#[must_use]
pub fn pdf(alpha: f64, r: Vec3, wi: Vec3) -> f64 {
    let c = r.dot(wi);
    if c <= 0.0 { 0.0 } else { (alpha + 1.0) / (2.0 * PI) * c.powf(alpha) }
}

/// A direction around `r` (local to the frame of `r`): cos ψ = u1^(1/(α+1)).
#[inline]
#[must_use]
pub fn sample(alpha: f64, u1: f64, u2: f64) -> Vec3 {
    crate::sampling::spherical(u1.powf(1.0 / (alpha + 1.0)), u2)
}
