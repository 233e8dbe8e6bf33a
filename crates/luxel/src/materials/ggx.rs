//! The GGX (Trowbridge–Reitz) microfacet BRDF of a conductor:
//! `f = D(h) G(wo, wi) F(wo·h) / (4 cos θo cos θi)` with roughness r
//! (α = r², as glTF and Disney define it), Schlick's Fresnel from a
//! coloured F0, and Smith's separable masking-shadowing. Sampled by the
//! distribution of normals: `pdf(wi) = D(h) cos θh / (4 |wo·h|)`.

use crate::spectrum::Channels;
use crate::math::Vec3;
use std::f64::consts::PI;

/// The normal distribution `D(h)` for `cos θh` (local z = normal).
#[inline]
#[must_use]
pub fn d(alpha: f64, cos_h: f64) -> f64 {
    if cos_h <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    let c2 = cos_h * cos_h;
    let t = c2 * (a2 - 1.0) + 1.0;
    a2 / (PI * t * t)
}

/// Smith's masking `G1` for a direction at `cos` to the normal.
#[inline]
#[must_use]
pub fn g1(alpha: f64, cos: f64) -> f64 {
    if cos <= 0.0 {
        return 0.0;
    }
    let a2 = alpha * alpha;
    2.0 * cos / (cos + (a2 + (1.0 - a2) * cos * cos).sqrt())
}

/// Schlick's Fresnel `F0 + (1 − F0)(1 − cos)^5`.
#[inline]
#[must_use]
pub fn schlick<C: Channels>(f0: C, cos: f64) -> C {
    let m = (1.0 - cos.clamp(0.0, 1.0)).powi(5);
    f0 + (C::ONE - f0) * m
}

/// The microfacet specular term (without Fresnel) and the half vector,
/// for unit `wo`, `wi` and normal `n`.
#[inline]
#[must_use]
pub fn specular(alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> Option<(f64, Vec3)> {
    let (co, ci) = (n.dot(wo), n.dot(wi));
    if co <= 0.0 || ci <= 0.0 {
        return None;
    }
    let h = (wo + wi).try_normalize()?;
    Some((d(alpha, n.dot(h)) * g1(alpha, co) * g1(alpha, ci) / (4.0 * co * ci), h))
}

/// The conductor BRDF value.
#[inline]
#[must_use]
pub fn eval<C: Channels>(f0: C, alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> C {
    match specular(alpha, n, wo, wi) {
        Some((s, h)) => schlick(f0, wo.dot(h)) * s,
        None => C::ZERO,
    }
}

/// The density of [`sample_h`]-based sampling of `wi`.
#[inline]
#[must_use]
pub fn pdf(alpha: f64, n: Vec3, wo: Vec3, wi: Vec3) -> f64 {
    if n.dot(wi) <= 0.0 || n.dot(wo) <= 0.0 {
        return 0.0;
    }
    let Some(h) = (wo + wi).try_normalize() else { return 0.0 };
    let ch = n.dot(h);
    d(alpha, ch) * ch / (4.0 * wo.dot(h).abs())
}

/// A microfacet normal (local frame, z up) drawn with density `D(h) cos θh`.
#[inline]
#[must_use]
pub fn sample_h(alpha: f64, u1: f64, u2: f64) -> Vec3 {
    let tan2 = alpha * alpha * u1 / (1.0 - u1).max(1e-300);
    crate::sampling::spherical(1.0 / (1.0 + tan2).sqrt(), u2)
}
