//! Warps from the unit square to directions (cosine-weighted hemisphere,
//! sphere, cone), the power heuristic, and the shading [`Frame`].

/// A direction on the hemisphere around +z with density cos θ / π (Malley).
#[inline]
#[must_use]
pub fn cosine_hemisphere(u1: f64, u2: f64) -> crate::math::Vec3 {
    let r = u1.sqrt();
    let (sin, cos) = crate::math::sin_cos_turns(u2);
    crate::math::Vec3::new(r * cos, r * sin, (1.0 - u1).max(0.0).sqrt())
}

/// The unit direction at `cos θ` from +z and azimuth `2π·u` (the last step
/// of every warp that draws θ and φ separately).
#[inline]
#[must_use]
pub fn spherical(cos_theta: f64, u: f64) -> crate::math::Vec3 {
    let sin = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = crate::math::sin_cos_turns(u);
    crate::math::Vec3::new(sin * cos_phi, sin * sin_phi, cos_theta)
}

/// A direction in the cone of half-angle acos(`cos_max`) around +z, uniform in solid angle.
#[inline]
#[must_use]
pub fn uniform_cone(u1: f64, u2: f64, cos_max: f64) -> crate::math::Vec3 {
    spherical(1.0 - u1 * (1.0 - cos_max), u2)
}

/// Veach's power heuristic (β = 2): the MIS weight of a sample drawn with
/// density `a` when the other strategy has density `b`.
#[inline]
#[must_use]
pub fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 == 0.0 { 0.0 } else if a2.is_infinite() { 1.0 } else { a2 / (a2 + b2) }
}

/// An orthonormal frame around a unit normal (Duff et al. 2017).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub t: crate::math::Vec3,
    /// Second tangent.
    pub b: crate::math::Vec3,
    /// The normal.
    pub n: crate::math::Vec3,
}

impl Frame {
    /// The frame with `n` as its z axis.
    #[must_use]
    pub fn new(n: crate::math::Vec3) -> Self {
        let sign = 1f64.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let t = crate::math::Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let bb = crate::math::Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { t, b: bb, n }
    }

    /// A local direction (z along the normal) in world space.
    #[inline]
    #[must_use]
    pub fn to_world(&self, v: crate::math::Vec3) -> crate::math::Vec3 {
        self.t * v.x + self.b * v.y + self.n * v.z
    }
}
