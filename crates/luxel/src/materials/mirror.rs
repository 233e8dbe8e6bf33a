//! The perfect mirror: all light leaves along `reflect(−wo, n)`, weighted by
//! the reflectance. A delta BSDF: its value and density are zero for every
//! other direction, so it is only ever sampled, never evaluated.

use crate::spectrum::Channels;
use crate::math::{reflect, Vec3};

/// The one direction a mirror sends `wo` to, and its weight (`f cos / pdf`).
#[inline]
#[must_use]
pub fn sample<C: Channels>(reflectance: C, n: Vec3, wo: Vec3) -> (Vec3, C) {
    (reflect(-wo, n), reflectance)
}
