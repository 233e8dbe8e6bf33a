//! The smooth dielectric (glass, water): reflection with probability F
//! (the Fresnel equations) and refraction by Snell's law with 1 − F; total
//! internal reflection where refraction is impossible. A delta BSDF.
//! Refracted radiance is divided by η² (η the ratio of indices, far over
//! near side), as radiance is compressed into the denser medium's smaller
//! solid angle, and tinted by `transmission`.

use super::fresnel;
use crate::spectrum::Channels;
use crate::math::{reflect, refract, Vec3};

/// A sampled direction, its weight (`f cos / pdf`) and the probability of
/// the branch taken, for unit `wo` on the side of `n`, with `eta` = far
/// index / near index and `u` choosing the branch.
#[inline]
#[must_use]
pub fn sample<C: Channels>(tint: C, eta: f64, n: Vec3, wo: Vec3, u: f64) -> (Vec3, C, f64) {
    let f = fresnel::dielectric(n.dot(wo).clamp(0.0, 1.0), 1.0, eta);
    match refract(-wo, n, 1.0 / eta) {
        Some(t) if u >= f => (t, tint / (eta * eta), 1.0 - f),
        _ => (reflect(-wo, n), C::ONE, f.max(1e-12)),
    }
}

/// The Fresnel reflectance a `transmission = 0` dielectric (a coat) reflects.
#[inline]
#[must_use]
pub fn coat(eta: f64, n: Vec3, wo: Vec3) -> (Vec3, f64) {
    (reflect(-wo, n), fresnel::dielectric(n.dot(wo).clamp(0.0, 1.0), 1.0, eta))
}

/// Straight refraction (a `transmission` without `fresnel`, as the whitted
/// integrator's `kt`): the refracted direction with weight `tint / η²`, or
/// on total internal reflection the mirror direction with weight `tint`.
#[inline]
#[must_use]
pub fn straight<C: Channels>(tint: C, eta: f64, n: Vec3, wo: Vec3) -> (Vec3, C) {
    match refract(-wo, n, 1.0 / eta) {
        Some(t) => (t, tint / (eta * eta)),
        None => (reflect(-wo, n), tint),
    }
}
