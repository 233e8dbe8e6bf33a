//! Planck's law: the spectral radiance of a black body at temperature T.

/// Planck's constant, J·s.
const H: f64 = 6.626_070_15e-34;
/// The speed of light, m/s.
const C: f64 = 299_792_458.0;
/// Boltzmann's constant, J/K.
const K_B: f64 = 1.380_649e-23;

/// The spectral radiance of a black body at `kelvin` K, at `lambda` nm, in
/// W·sr⁻¹·m⁻²·m⁻¹ (0 for temperatures ≤ 0).
#[must_use]
pub fn planck(lambda: f64, kelvin: f64) -> f64 {
    if kelvin <= 0.0 {
        return 0.0;
    }
    let l = lambda * 1e-9;
    2.0 * H * C * C / (l.powi(5) * ((H * C / (l * K_B * kelvin)).exp_m1()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wiens_displacement_law() {
        // The peak is at b / T, b = 2.897 771 955 × 10⁻³ m·K.
        for t in [3000.0, 5000.0, 6500.0] {
            let peak = (200..8000).map(|i| f64::from(i) * 0.5).max_by(|&a, &b| planck(a, t).total_cmp(&planck(b, t))).unwrap();
            let wien = 2.897_771_955e-3 / t * 1e9;
            assert!((peak - wien).abs() <= 0.5, "{t} K: {peak} nm vs {wien} nm");
        }
    }

    #[test]
    fn the_stefan_boltzmann_law() {
        // π ∫ B dλ = σ T⁴ (the integral over 10 nm–1 mm at 0.1 % accuracy).
        let t = 5000.0;
        let (mut sum, mut l) = (0.0, 10.0);
        while l < 1e6 {
            let dl = l * 1e-3;
            sum += planck(l + dl / 2.0, t) * dl * 1e-9;
            l += dl;
        }
        let sigma = 5.670_374_419e-8;
        assert!((std::f64::consts::PI * sum / (sigma * t.powi(4)) - 1.0).abs() < 1e-3);
    }
}
