//! RGB to spectrum: the sigmoid polynomial of Jakob & Hanika (2019),
//! `r(λ) = S(c₀ t² + c₁ t + c₂)` with `t = (λ − 360) / 470` and
//! `S(x) = ½ + x / (2√(1 + x²))`, a smooth reflectance in [0, 1] for any
//! coefficients. For a linear sRGB colour the coefficients are those whose
//! reflectance, lit by D65 and seen by the CIE 1931 observer, has that
//! colour: found by Gauss–Newton iterations on the CIELAB difference
//! ([`Fit::solve`]).
//!
//! [`table`] fits a grid of colours, as the paper does, each from its
//! neighbour's solution: the build script runs it (this file uses only
//! `core` and the CIE tables, so it compiles there too) and
//! [`super::rgb_table`] interpolates the result.

use super::cie_tables::{LAMBDA_MAX, LAMBDA_MIN, D65, SRGB_TO_XYZ, X_BAR, Y_BAR, Z_BAR};

/// The sigmoid `½ + x / (2√(1 + x²))`, 0 and 1 at ∓∞.
#[inline(always)]
#[must_use]
pub fn sigmoid(x: f64) -> f64 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// The reflectance of coefficients `c` at `lambda` nm.
#[inline(always)]
#[must_use]
pub fn eval(c: [f64; 3], lambda: f64) -> f64 {
    let t = (lambda - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN);
    sigmoid((c[0] * t + c[1]) * t + c[2])
}

/// Grid points per axis of the fitted table.
pub const RES: usize = 32;

/// The brightness (the largest channel) of the table's layer `k`:
/// smoothstep of smoothstep, so layers crowd near black and white, where
/// the coefficients change fastest.
#[must_use]
pub fn layer_scale(k: usize) -> f64 {
    let smooth = |x: f64| x * x * (3.0 - 2.0 * x);
    smooth(smooth(k as f64 / (RES - 1) as f64))
}

/// The index in the flat table of the coefficients for largest channel
/// `l`, brightness layer `k`, and grid point (`i`, `j`) of the two other
/// channels (each over the largest, channels `l + 1` and `l + 2` mod 3).
#[must_use]
pub fn index(l: usize, k: usize, j: usize, i: usize) -> usize {
    ((l * RES + k) * RES + j) * RES + i
}

/// The integration weights of the fit: at every 5 nm, the observer times
/// D65 (so a reflectance of 1 has Y = 1), by the trapezoid rule.
pub struct Fit {
    t: [f64; 95],
    xyz: [[f64; 3]; 95],
    white: [f64; 3],
}

impl Default for Fit {
    fn default() -> Self {
        Self::new()
    }
}

impl Fit {
    /// The weights from the CIE tables.
    #[must_use]
    pub fn new() -> Self {
        let mut fit = Fit { t: [0.0; 95], xyz: [[0.0; 3]; 95], white: [0.0; 3] };
        let mut norm = 0.0;
        for k in 0..95 {
            let w = if k == 0 || k == 94 { 0.5 } else { 1.0 } * f64::from(D65[k]);
            let i = 5 * k;
            fit.t[k] = (5 * k) as f64 / (LAMBDA_MAX - LAMBDA_MIN);
            fit.xyz[k] = [f64::from(X_BAR[i]) * w, f64::from(Y_BAR[i]) * w, f64::from(Z_BAR[i]) * w];
            norm += fit.xyz[k][1];
        }
        for w in &mut fit.xyz {
            for v in w.iter_mut() {
                *v /= norm;
            }
        }
        for k in 0..95 {
            for c in 0..3 {
                fit.white[c] += fit.xyz[k][c];
            }
        }
        fit
    }

    /// The XYZ of the reflectance of `c` under D65.
    #[must_use]
    pub fn xyz(&self, c: [f64; 3]) -> [f64; 3] {
        let mut xyz = [0.0; 3];
        for k in 0..95 {
            let s = sigmoid((c[0] * self.t[k] + c[1]) * self.t[k] + c[2]);
            for ch in 0..3 {
                xyz[ch] += self.xyz[k][ch] * s;
            }
        }
        xyz
    }

    /// CIELAB of `xyz` against the white of a reflectance of 1, and its
    /// derivatives by X, Y and Z (rows L, a, b).
    fn lab(&self, xyz: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        const D: f64 = 6.0 / 29.0;
        let f = |t: f64| if t > D * D * D { (t.cbrt(), 1.0 / (3.0 * t.cbrt() * t.cbrt())) } else { (t / (3.0 * D * D) + 4.0 / 29.0, 1.0 / (3.0 * D * D)) };
        let (fx, dx) = f(xyz[0] / self.white[0]);
        let (fy, dy) = f(xyz[1] / self.white[1]);
        let (fz, dz) = f(xyz[2] / self.white[2]);
        let (dx, dy, dz) = (dx / self.white[0], dy / self.white[1], dz / self.white[2]);
        ([116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)], [[0.0, 116.0 * dy, 0.0], [500.0 * dx, -500.0 * dy, 0.0], [0.0, 200.0 * dy, -200.0 * dz]])
    }

    /// The CIELAB difference of `c`'s colour from `target` and its Jacobian
    /// by the coefficients.
    fn residual(&self, c: [f64; 3], target: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let mut xyz = [0.0; 3];
        let mut dxyz = [[0.0; 3]; 3];
        for k in 0..95 {
            let t = self.t[k];
            let x = (c[0] * t + c[1]) * t + c[2];
            let q = 1.0 + x * x;
            let s = 0.5 + x / (2.0 * q.sqrt());
            let ds = 1.0 / (2.0 * q * q.sqrt());
            let basis = [t * t, t, 1.0];
            for ch in 0..3 {
                xyz[ch] += self.xyz[k][ch] * s;
                for m in 0..3 {
                    dxyz[ch][m] += self.xyz[k][ch] * ds * basis[m];
                }
            }
        }
        let (lab, dlab) = self.lab(xyz);
        let mut j = [[0.0; 3]; 3];
        for r in 0..3 {
            for m in 0..3 {
                j[r][m] = (0..3).map(|ch| dlab[r][ch] * dxyz[ch][m]).sum();
            }
        }
        ([lab[0] - target[0], lab[1] - target[1], lab[2] - target[2]], j)
    }

    /// The coefficients whose reflectance has linear sRGB colour `rgb`,
    /// from `start`; and the CIELAB distance left (ΔE; above about 1 the
    /// colour is beyond what a smooth reflectance reaches).
    #[must_use]
    pub fn solve(&self, rgb: [f64; 3], start: [f64; 3]) -> ([f64; 3], f64) {
        let row = |r: [f64; 3]| r[0] * rgb[0] + r[1] * rgb[1] + r[2] * rgb[2];
        let (target, _) = self.lab([row(SRGB_TO_XYZ[0]), row(SRGB_TO_XYZ[1]), row(SRGB_TO_XYZ[2])]);
        let mut c = start;
        let mut err = f64::INFINITY;
        for _ in 0..30 {
            let (r, j) = self.residual(c, target);
            err = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            if err < 1e-6 {
                break;
            }
            let Some(d) = solve3(j, r) else { break };
            let next = [c[0] - d[0], c[1] - d[1], c[2] - d[2]];
            if !next.iter().all(|v| v.is_finite()) {
                break;
            }
            c = next;
        }
        (c, err)
    }
}

/// `x` with `a x = b` (Cramer's rule), or `None` when `a` is singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det3 = |m: [[f64; 3]; 3]| m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let det = det3(a);
    if !(det.abs() > 1e-300) {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xc) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][col] = b[r];
        }
        *xc = det3(m) / det;
    }
    Some(x)
}

/// The coefficients of every grid colour, laid out by [`index`]: for each
/// largest channel `l` and grid point of the other two, the layers from
/// `RES / 5` up to white and then down to black, each started from the
/// solution of the layer before.
#[must_use]
pub fn table() -> Vec<[f32; 3]> {
    let fit = Fit::new();
    let mut out = vec![[0.0f32; 3]; 3 * RES * RES * RES];
    let layers: Vec<Vec<[f32; 3]>> = std::thread::scope(|s| {
        let fit = &fit;
        let handles: Vec<_> = (0..3).map(|l| s.spawn(move || fit_layer(fit, l))).collect();
        handles.into_iter().map(|h| h.join().expect("the fit does not panic")).collect()
    });
    for (l, layer) in layers.into_iter().enumerate() {
        let at = index(l, 0, 0, 0);
        out[at..at + RES * RES * RES].copy_from_slice(&layer);
    }
    out
}

/// [`table`]'s coefficients for largest channel `l`.
fn fit_layer(fit: &Fit, l: usize) -> Vec<[f32; 3]> {
    let mut out = vec![[0.0f32; 3]; RES * RES * RES];
    let start_layer = RES / 5;
    for j in 0..RES {
        let y = j as f64 / (RES - 1) as f64;
        for i in 0..RES {
            let x = i as f64 / (RES - 1) as f64;
            let mut solve_at = |k: usize, start: [f64; 3]| {
                let z = layer_scale(k);
                let mut rgb = [0.0; 3];
                rgb[l] = z;
                rgb[(l + 1) % 3] = x * z;
                rgb[(l + 2) % 3] = y * z;
                let (c, _) = fit.solve(rgb, start);
                out[(k * RES + j) * RES + i] = c.map(|v| v as f32);
                c
            };
            let mut c = [0.0; 3];
            let first = solve_at(start_layer, c);
            c = first;
            for k in start_layer + 1..RES {
                c = solve_at(k, c);
            }
            c = first;
            for k in (0..start_layer).rev() {
                c = solve_at(k, c);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greys_and_colours_are_fitted_exactly() {
        let fit = Fit::new();
        for rgb in [[0.5, 0.5, 0.5], [0.18, 0.18, 0.18], [0.8, 0.1, 0.1], [0.1, 0.6, 0.2], [0.05, 0.1, 0.7], [0.9, 0.8, 0.3]] {
            let (c, err) = fit.solve(rgb, [0.0; 3]);
            assert!(err < 1e-4, "{rgb:?}: ΔE {err}");
            // The reflectance is smooth and in [0, 1].
            for l in (360..=830).step_by(10) {
                let r = eval(c, f64::from(l));
                assert!((0.0..=1.0).contains(&r));
            }
        }
    }

    #[test]
    fn the_sigmoid_is_bounded() {
        assert_eq!(sigmoid(0.0), 0.5);
        assert_eq!(sigmoid(f64::INFINITY), 1.0);
        assert_eq!(sigmoid(f64::NEG_INFINITY), 0.0);
        assert!(sigmoid(1e6) <= 1.0 && sigmoid(-1e6) >= 0.0);
    }
}
