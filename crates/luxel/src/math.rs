//! Vectors, rays and the two vector operations of the lecture: GLSL's
//! `reflect` and `normalize`.
//!
//! Luxel computes in `f64` (glam's `DVec3`): the closed-form tests hold to
//! 1e-5 even at shininess 64, where `pow` magnifies every rounding error.
//! Film pixels are stored as `f32`.

pub use glam::{DMat3 as Mat3, DMat4 as Mat4, DVec2 as Vec2, DVec3 as Vec3, DVec4 as Vec4};

/// A half-line `origin + t·dir`, `t ≥ 0`. `dir` need not be unit length
/// (instanced shapes see it transformed), but camera and shadow rays are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts, in metres.
    pub origin: Vec3,
    /// The direction it travels.
    pub dir: Vec3,
    /// The instant it travels at, seconds (what moving objects are placed by).
    pub time: f64,
    /// The planar primitive the ray leaves, which the ray engine skips (a
    /// ray leaving a plane cannot meet it again); [`PrimKey::NONE`] for a
    /// ray that leaves no surface or a curved one.
    pub from: PrimKey,
}

impl Ray {
    /// A ray from `origin` along `dir`, at time 0, leaving no surface.
    #[inline]
    #[must_use]
    pub const fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir, time: 0.0, from: PrimKey::NONE }
    }

    /// The same ray leaving primitive `from` (a [`crate::geometry::Hit`]'s `prim`).
    #[inline]
    #[must_use]
    pub const fn leaving(mut self, from: PrimKey) -> Self {
        self.from = from;
        self
    }

    /// The same ray at instant `time`.
    #[inline]
    #[must_use]
    pub const fn at_time(mut self, time: f64) -> Self {
        self.time = time;
        self
    }

    /// The point at parameter `t`.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f64) -> Vec3 {
        self.origin + t * self.dir
    }
}

/// A primitive of the scene's ray engine as a ray names the one it leaves
/// ([`Ray::from`]): a mesh triangle's id, or an object's index with the top
/// bit set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PrimKey(u32);

impl PrimKey {
    /// No primitive.
    pub const NONE: PrimKey = PrimKey(u32::MAX);
    /// The top bit, set for objects.
    const OBJECT: u32 = 1 << 31;

    /// Triangle `t` of the scene's meshes ([`PrimKey::NONE`] past 2³¹ − 1
    /// triangles, where a ray then skips nothing).
    #[inline]
    #[must_use]
    pub const fn triangle(t: u32) -> Self {
        if t < Self::OBJECT { PrimKey(t) } else { Self::NONE }
    }

    /// Object `i` of the scene ([`PrimKey::NONE`] past 2³¹ − 2 objects).
    #[inline]
    #[must_use]
    pub const fn object(i: u32) -> Self {
        if i < Self::OBJECT - 1 { PrimKey(i | Self::OBJECT) } else { Self::NONE }
    }

    /// Bit `l` set where triangle `first + l` (`l` below `lanes`) is this one.
    #[inline(always)]
    #[must_use]
    pub const fn lanes(self, first: u32, lanes: u32) -> u32 {
        let l = self.0.wrapping_sub(first);
        if self.0 < Self::OBJECT && l < lanes { 1 << l } else { 0 }
    }
}

/// `(sin 2πu, cos 2πu)`: the sine and cosine of `u` turns, for the warps
/// that draw an azimuth from a uniform number. Branch-free (the quadrant by
/// rounding, then Taylor polynomials on [−π/4, π/4] to degree 15 and 16,
/// whose truncation errors are below 10⁻¹⁷), so it vectorises inside the
/// lane loops of [`crate::integrators::packet`]; within 10⁻¹⁵ of the
/// exact values (for `|u|` below about 2⁴⁰).
#[inline(always)]
#[must_use]
pub fn sin_cos_turns(u: f64) -> (f64, f64) {
    // Round to the nearest quarter turn by the 1.5·2⁵² trick (exact here,
    // and SSE2 has no rounding instruction).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let q = (u * 4.0 + ROUND) - ROUND;
    let x = (u - q * 0.25) * std::f64::consts::TAU;
    let x2 = x * x;
    let sin = x * (1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0 + x2 * (-1.0 / 39_916_800.0 + x2 * (1.0 / 6_227_020_800.0 + x2 * (-1.0 / 1_307_674_368_000.0))))))));
    let cos = 1.0 + x2 * (-0.5 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0 + x2 * (1.0 / 479_001_600.0 + x2 * (-1.0 / 87_178_291_200.0 + x2 * (1.0 / 20_922_789_888_000.0))))))));
    // Rotate by the quadrant k: (sin, cos) of x + k·π/2.
    let k = q as i64 & 3;
    let (s, c) = if k & 1 == 0 { (sin, cos) } else { (cos, -sin) };
    if k & 2 == 0 { (s, c) } else { (-s, -c) }
}

/// `ln x` in each lane, for positive, finite, normal `x`. Branch-free
/// (x = 2ᵉ·m with m in [√½, √2), then ln m = 2 atanh s with
/// s = (m − 1)/(m + 1), |s| ≤ 0.172, by its series to s²³, whose truncation
/// is below 10⁻¹⁷), so the lanes stay in one SIMD register where libm's
/// `ln` is a call per lane; within 4 ulp of `f64::ln` (test `ln_lanes_is_ln`).
#[inline(always)]
#[must_use]
pub fn ln_lanes<const N: usize>(x: [f64; N]) -> [f64; N] {
    // ln 2 in two parts, the first with zeros in its low bits, so e·LN2_HI is exact.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    const SQRT_HALF: u64 = 0x3fe6_a09e_667f_3bcd;
    // 2⁵² as a double: `from_bits(TWO52 | k) − 2⁵²` is the integer k < 2⁵²
    // (SSE2 and AVX2 have no 64-bit integer to double conversion).
    const TWO52: u64 = 0x4330_0000_0000_0000;
    let mut out = [0.0; N];
    for i in 0..N {
        // Offset the bits so that the exponent field counts from √½, not 1.
        let bits = x[i].to_bits().wrapping_add(0x3ff0_0000_0000_0000 - SQRT_HALF);
        let e = f64::from_bits(TWO52 | (bits >> 52)) - (4_503_599_627_370_496.0 + 1023.0);
        let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) + SQRT_HALF);
        let s = (m - 1.0) / (m + 1.0);
        let z = s * s;
        let series = 1.0 / 3.0
            + z * (1.0 / 5.0 + z * (1.0 / 7.0 + z * (1.0 / 9.0 + z * (1.0 / 11.0 + z * (1.0 / 13.0 + z * (1.0 / 15.0 + z * (1.0 / 17.0 + z * (1.0 / 19.0 + z * (1.0 / 21.0 + z * (1.0 / 23.0))))))))));
        let ln_m = 2.0 * s + 2.0 * s * z * series;
        out[i] = e * LN2_HI + (ln_m + e * LN2_LO);
    }
    out
}

/// GLSL `reflect(i, n) = i − 2·dot(n, i)·n`: the incident vector `i`
/// mirrored about the plane with unit normal `n`.
///
/// The lecture's `r = reflect(−l, n)` is the direction light from `l`
/// leaves in after a perfect mirror bounce.
#[inline]
#[must_use]
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    debug_assert!(n.is_normalized(), "reflect needs a unit normal");
    i - 2.0 * n.dot(i) * n
}

/// GLSL `refract(i, n, eta)`: the direction of unit vector `i` after
/// crossing a surface with unit normal `n` (facing against `i`), where `eta`
/// is the ratio of the indices of refraction (from / to); `None` on total
/// internal reflection (where GLSL returns the zero vector).
#[inline]
#[must_use]
pub fn refract(i: Vec3, n: Vec3, eta: f64) -> Option<Vec3> {
    let cos = n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - cos * cos);
    (k >= 0.0).then(|| eta * i - (eta * cos + k.sqrt()) * n)
}

/// GLSL `clamp(x, 0, 1)`.
#[inline]
#[must_use]
pub fn saturate(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

/// GLSL `smoothstep(e0, e1, x)`: `t²(3 − 2t)` with `t = clamp((x − e0)/(e1 − e0), 0, 1)`;
/// a step at `e0` when the edges coincide.
#[inline]
#[must_use]
pub fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    if e1 == e0 {
        return if x < e0 { 0.0 } else { 1.0 };
    }
    let t = saturate((x - e0) / (e1 - e0));
    t * t * (3.0 - 2.0 * t)
}

/// The offset that moves a ray origin off a surface at `p` so that the new
/// ray does not hit the surface it leaves (shadow acne), scaled to the
/// magnitude of `p` because `f64` rounding error grows with it.
#[inline]
#[must_use]
pub fn surface_epsilon(p: Vec3) -> f64 {
    1e-7 * (1.0 + p.abs().max_element())
}

#[cfg(test)]
mod tests {
    #[test]
    fn prim_keys_name_one_primitive_each_and_none_past_their_range() {
        assert_eq!(PrimKey::triangle(5).lanes(4, 4), 0b10);
        assert_eq!(PrimKey::triangle(3).lanes(4, 4), 0);
        assert_eq!(PrimKey::triangle(8).lanes(4, 4), 0);
        // An object's key names no triangle, whatever its index.
        assert_eq!(PrimKey::object(5).lanes(4, 4), 0);
        assert_eq!(PrimKey::object(5).lanes(PrimKey::OBJECT | 4, 4), 0);
        assert_ne!(PrimKey::object(5), PrimKey::triangle(5));
        assert_eq!(PrimKey::triangle(1 << 31), PrimKey::NONE);
        assert_eq!(PrimKey::object(u32::MAX >> 1), PrimKey::NONE);
        assert_eq!(PrimKey::NONE.lanes(u32::MAX - 3, 4), 0);
    }

    #[test]
    fn ln_lanes_is_ln() {
        let mut worst = 0.0f64;
        let mut x: f64 = 1e-300;
        while x < 1e300 {
            for v in [x, x * 1.000_000_1, x * std::f64::consts::SQRT_2 * (1.0 - 1e-9), x * std::f64::consts::SQRT_2 * (1.0 + 1e-9), x * 1.9999, 1.0 + x.min(1e-3)] {
                let (got, want) = (super::ln_lanes([v])[0], v.ln());
                let ulp = f64::EPSILON * want.abs().max(f64::MIN_POSITIVE);
                worst = worst.max((got - want).abs() / ulp);
            }
            x *= 1.37;
        }
        assert!(worst <= 4.0, "{worst} ulp");
        assert_eq!(super::ln_lanes([1.0, 2.0, 0.5, std::f64::consts::E]), [0.0, std::f64::consts::LN_2, -std::f64::consts::LN_2, 1.0]);
    }


    #[test]
    fn sin_cos_turns_matches_the_library() {
        let mut worst = 0f64;
        for i in -40_000..=40_000 {
            let u = f64::from(i) / 10_000.0 + 1e-5 * f64::from(i % 7);
            let (s, c) = super::sin_cos_turns(u);
            // The library's argument reduced exactly first (u − round(u) is
            // exact here), so that 2π·r is rounded at |r| ≤ 1/2.
            let phi = (u - u.round()) * std::f64::consts::TAU;
            worst = worst.max((s - phi.sin()).abs()).max((c - phi.cos()).abs());
        }
        assert!(worst < 1e-15, "{worst:e}");
        assert_eq!(super::sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(super::sin_cos_turns(0.25), (1.0, 0.0));
        assert_eq!(super::sin_cos_turns(0.5).1, -1.0);
    }

    use super::*;

    #[test]
    fn reflect_matches_glsl_definition() {
        // GLSL: reflect(I, N) = I - 2 dot(N, I) N.
        let n = Vec3::Y;
        let i = Vec3::new(1.0, -1.0, 0.0);
        assert_eq!(reflect(i, n), Vec3::new(1.0, 1.0, 0.0));
        // r = reflect(-l, n) with l at 45° gives the mirror direction.
        let l = Vec3::new(-1.0, 1.0, 0.0).normalize();
        let r = reflect(-l, n);
        assert!((r - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-15);
    }

    #[test]
    fn refract_obeys_snell() {
        let n = Vec3::Y;
        let theta: f64 = 0.6;
        let i = Vec3::new(theta.sin(), -theta.cos(), 0.0);
        let t = refract(i, n, 1.0 / 1.5).unwrap();
        assert!((t.length() - 1.0).abs() < 1e-12);
        // sin θt = sin θi / 1.5
        assert!((t.x - theta.sin() / 1.5).abs() < 1e-12 && t.y < 0.0);
        // Beyond the critical angle from the dense side: none.
        let steep = Vec3::new(0.8f64.sin(), -0.8f64.cos(), 0.0);
        assert!(refract(steep, n, 1.5).is_none());
        assert_eq!(refract(Vec3::NEG_Y, n, 1.3), Some(Vec3::NEG_Y));
    }

    #[test]
    fn smoothstep_edges() {
        assert_eq!(smoothstep(0.0, 1.0, -1.0), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 2.0), 1.0);
        assert_eq!(smoothstep(0.0, 1.0, 0.5), 0.5);
        assert_eq!(smoothstep(0.3, 0.3, 0.2), 0.0);
        assert_eq!(smoothstep(0.3, 0.3, 0.3), 1.0);
    }
}
