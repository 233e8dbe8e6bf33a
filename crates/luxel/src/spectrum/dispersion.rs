//! Dispersion: an index of refraction that depends on the wavelength, so
//! glass splits white light. Given as `ior = "BK7"` (a named glass),
//! `ior = { cauchy = [A, B] }` (`n = A + B / λ²`, λ in µm) or
//! `ior = { sellmeier = [B₁, B₂, B₃, C₁, C₂, C₃] }`
//! (`n² = 1 + Σ Bᵢ λ² / (λ² − Cᵢ)`, λ in µm, Cᵢ in µm²). RGB renders and
//! the other integrators use the index at the d line, 587.56 nm.

/// How the index of refraction varies with the wavelength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dispersion {
    /// Cauchy's equation `n = A + B / λ²`.
    Cauchy {
        /// A.
        a: f64,
        /// B, µm².
        b: f64,
    },
    /// The Sellmeier equation.
    Sellmeier {
        /// B₁, B₂, B₃.
        b: [f64; 3],
        /// C₁, C₂, C₃, µm².
        c: [f64; 3],
    },
}

/// The wavelength of the helium d line, nm, at which `n_d` is given.
pub const D_LINE: f64 = 587.56;

impl Dispersion {
    /// Schott N-BK7 (the Schott catalogue's Sellmeier coefficients; n_d = 1.5168).
    pub const BK7: Dispersion = Dispersion::Sellmeier { b: [1.039_612_12, 0.231_792_344, 1.010_469_45], c: [0.006_000_698_67, 0.020_017_914_4, 103.560_653] };
    /// Fused silica (Malitson 1965; n_d = 1.4585).
    pub const FUSED_SILICA: Dispersion = Dispersion::Sellmeier { b: [0.696_166_3, 0.407_942_6, 0.897_479_4], c: [0.004_679_148, 0.013_512_063, 97.934_003] };

    /// The named glasses a scene file may give.
    pub const NAMES: [&'static str; 2] = ["BK7", "fused-silica"];

    /// The glass called `name`.
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "BK7" => Some(Self::BK7),
            "fused-silica" => Some(Self::FUSED_SILICA),
            _ => None,
        }
    }

    /// The index of refraction at `lambda` nm.
    #[inline]
    #[must_use]
    pub fn ior(&self, lambda: f64) -> f64 {
        let l2 = (lambda * 1e-3) * (lambda * 1e-3);
        match *self {
            Dispersion::Cauchy { a, b } => a + b / l2,
            Dispersion::Sellmeier { b, c } => (1.0 + (0..3).map(|i| b[i] * l2 / (l2 - c[i])).sum::<f64>()).sqrt(),
        }
    }

    /// The index at the d line.
    #[must_use]
    pub fn n_d(&self) -> f64 {
        self.ior(D_LINE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catalogue_values() {
        // Schott's N-BK7 data sheet: n_d 1.51680, n_F (486.13 nm) 1.52238, n_C (656.27 nm) 1.51432.
        let g = Dispersion::BK7;
        assert!((g.n_d() - 1.516_80).abs() < 2e-5, "{}", g.n_d());
        assert!((g.ior(486.13) - 1.522_38).abs() < 2e-5);
        assert!((g.ior(656.27) - 1.514_32).abs() < 2e-5);
        assert!((Dispersion::FUSED_SILICA.n_d() - 1.4585).abs() < 1e-4);
        let c = Dispersion::Cauchy { a: 1.5, b: 0.01 };
        assert!((c.ior(500.0) - 1.54).abs() < 1e-12);
    }
}
