//! The Fresnel equations for a dielectric interface: how much unpolarised
//! light is reflected (the rest is transmitted) as a function of the angle.
//!
//! ```text
//! r_s = (η_i cos θ_i − η_t cos θ_t) / (η_i cos θ_i + η_t cos θ_t)
//! r_p = (η_t cos θ_i − η_i cos θ_t) / (η_t cos θ_i + η_i cos θ_t)
//! F   = (r_s² + r_p²) / 2,   η_i sin θ_i = η_t sin θ_t   (Snell)
//! ```
//!
//! Beyond the critical angle (sin θ_t ≥ 1) everything is reflected: F = 1.

/// The reflected fraction for light arriving at `cos_i` (cosine to the
/// normal on the incident side) from index `eta_i` into index `eta_t`.
#[inline]
#[must_use]
pub fn dielectric(cos_i: f64, eta_i: f64, eta_t: f64) -> f64 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin_t = eta_i / eta_t * (1.0 - cos_i * cos_i).max(0.0).sqrt();
    if sin_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
    let rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
    0.5 * (rs * rs + rp * rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        // Normal incidence: ((n1 − n2)/(n1 + n2))² = 0.04 for glass.
        assert!((dielectric(1.0, 1.0, 1.5) - 0.04).abs() < 1e-12);
        assert!((dielectric(1.0, 1.5, 1.0) - 0.04).abs() < 1e-12);
        // Grazing: everything reflects.
        assert!((dielectric(0.0, 1.0, 1.5) - 1.0).abs() < 1e-12);
        // Brewster's angle: r_p = 0, F = r_s²/2 with r_s = (1 − n²)/(1 + n²) = −5/13.
        let brewster = 1.5f64.atan();
        let f = dielectric(brewster.cos(), 1.0, 1.5);
        assert!((f - 0.5 * (5.0f64 / 13.0).powi(2)).abs() < 1e-12, "{f}");
        // Total internal reflection beyond the critical angle from glass.
        let critical = (1.0f64 / 1.5).asin();
        assert_eq!(dielectric((critical + 0.01).cos(), 1.5, 1.0), 1.0);
        assert!(dielectric((critical - 0.01).cos(), 1.5, 1.0) < 1.0);
    }
}
