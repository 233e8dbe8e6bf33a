//! The Lambertian BRDF `f = kd/π`: light scattered equally in every
//! direction; its albedo (the reflected fraction) is `kd`.

use crate::spectrum::Channels;
use std::f64::consts::FRAC_1_PI;

/// `kd/π` for directions on the same side (cosines `cos_o`, `cos_i` > 0), else 0.
#[inline]
#[must_use]
pub fn eval<C: Channels>(kd: C, cos_o: f64, cos_i: f64) -> C {
    if cos_o > 0.0 && cos_i > 0.0 { kd * FRAC_1_PI } else { C::ZERO }
}

/// The density of cosine-weighted sampling: `cos θi / π`.
#[inline]
#[must_use]
pub fn pdf(cos_i: f64) -> f64 {
    cos_i.max(0.0) * FRAC_1_PI
}
