//! The glTF 2.0 metallic-roughness BRDF (glTF specification, Appendix B),
//! as the Khronos sample viewer evaluates it:
//!
//! ```text
//! F0 = mix(0.04, baseColor, metallic)      F = Schlick(F0, v·h)
//! f  = (1 − F) · baseColor (1 − metallic) / π  +  F · D G / (4 cos θo cos θi)
//! ```
//!
//! with the GGX `D` and Smith `G` of [`super::ggx`], α = roughness².

use super::ggx;
use crate::spectrum::Channels;
use crate::math::Vec3;
use std::f64::consts::FRAC_1_PI;

/// `F0` of the model.
#[inline]
#[must_use]
pub fn f0<C: Channels>(base: C, metallic: f64) -> C {
    C::splat(0.04) * (1.0 - metallic) + base * metallic
}

/// The BRDF value for unit `wo`, `wi` around normal `n`.
#[inline]
#[must_use]
pub fn eval<C: Channels>(base: C, metallic: f64, alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> C {
    if n.dot(wo) <= 0.0 || n.dot(wi) <= 0.0 {
        return C::ZERO;
    }
    let Some(h) = (wo + wi).try_normalize() else { return C::ZERO };
    let f = ggx::schlick(f0(base, metallic), wo.dot(h));
    let diffuse = (C::ONE - f) * base * (1.0 - metallic) * FRAC_1_PI;
    let spec = ggx::specular(alpha, n, wo, wi).map_or(C::ZERO, |(s, _)| f * s);
    diffuse + spec
}
