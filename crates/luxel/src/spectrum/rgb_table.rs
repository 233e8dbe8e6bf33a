//! The fitted RGB-to-spectrum table ([`super::sigmoid::table`], made by
//! the build script) and its trilinear lookup: the sigmoid coefficients of
//! any linear sRGB colour in [0, 1]³.

use super::sigmoid::{index, layer_scale, RES};
use crate::color::Color;
use std::sync::OnceLock;

static BYTES: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/rgb_to_spectrum.bin"));

/// Bins of brightness for finding a colour's layer at once.
const GUIDE: usize = 64;

/// The table, decoded on first use, with the brightness of every layer.
struct Table {
    coefficients: Vec<[f32; 3]>,
    layers: [f64; RES],
    /// For each of `GUIDE` equal bins of brightness, the last layer at or
    /// below its start.
    guide: [u8; GUIDE],
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let layers: [f64; RES] = std::array::from_fn(layer_scale);
        let guide = std::array::from_fn(|g| (layers.partition_point(|&s| s <= g as f64 / GUIDE as f64).clamp(1, RES - 1) - 1) as u8);
        let coefficients = BYTES.chunks_exact(12).map(|c| [0, 4, 8].map(|o| f32::from_le_bytes([c[o], c[o + 1], c[o + 2], c[o + 3]]))).collect();
        Table { coefficients, layers, guide }
    })
}

impl Table {
    /// The layer `k` with `layers[k] ≤ z < layers[k + 1]` (`k ≤ RES − 2`).
    #[inline]
    fn layer(&self, z: f64) -> usize {
        let mut k = usize::from(self.guide[((z * GUIDE as f64) as usize).min(GUIDE - 1)]);
        while k + 2 < RES && self.layers[k + 1] <= z {
            k += 1;
        }
        k
    }
}

/// Entries of each thread's cache of recent lookups.
const CACHED: usize = 64;

thread_local! {
    /// The last colours looked up, by a hash of their bits: a render meets
    /// the same few material and light colours again and again.
    static RECENT: std::cell::RefCell<[(Color, [f64; 3]); CACHED]> = const { std::cell::RefCell::new([(Color::NAN, [0.0; 3]); CACHED]) };
}

/// The sigmoid coefficients of `rgb` (each channel clamped to [0, 1]):
/// exact for greys, interpolated in the table otherwise; remembered per
/// thread, so a colour met again costs a comparison.
#[must_use]
pub fn coefficients(rgb: Color) -> [f64; 3] {
    let [x, y, z] = rgb.to_array().map(f64::to_bits);
    let slot = ((x ^ y.rotate_left(21) ^ z.rotate_left(42)).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 58) as usize % CACHED;
    RECENT.with(|r| {
        let mut r = r.borrow_mut();
        if r[slot].0 == rgb {
            return r[slot].1;
        }
        let c = lookup(rgb);
        r[slot] = (rgb, c);
        c
    })
}

/// [`coefficients`] from the table.
fn lookup(rgb: Color) -> [f64; 3] {
    let c = rgb.clamp(Color::ZERO, Color::ONE).to_array();
    if c[0] == c[1] && c[1] == c[2] {
        // S((v − ½)/√(v(1 − v))) = v exactly.
        let v = c[0];
        let c2 = if v <= 0.0 {
            f64::NEG_INFINITY
        } else if v >= 1.0 {
            f64::INFINITY
        } else {
            (v - 0.5) / (v * (1.0 - v)).sqrt()
        };
        return [0.0, 0.0, c2];
    }
    let l = if c[0] >= c[1] && c[0] >= c[2] {
        0
    } else if c[1] >= c[2] {
        1
    } else {
        2
    };
    let z = c[l];
    let n = (RES - 1) as f64;
    let x = c[(l + 1) % 3] / z * n;
    let y = c[(l + 2) % 3] / z * n;
    let t = table();
    let k = t.layer(z);
    let layers = &t.layers;
    let fz = ((z - layers[k]) / (layers[k + 1] - layers[k])).clamp(0.0, 1.0);
    let (i, j) = ((x as usize).min(RES - 2), (y as usize).min(RES - 2));
    let (fx, fy) = (x - i as f64, y - j as f64);
    let mut out = [0.0; 3];
    for (dk, wk) in [(0, 1.0 - fz), (1, fz)] {
        for (dj, wj) in [(0, 1.0 - fy), (1, fy)] {
            for (di, wi) in [(0, 1.0 - fx), (1, fx)] {
                let w = wk * wj * wi;
                if w != 0.0 {
                    let e = t.coefficients[index(l, k + dk, j + dj, i + di)];
                    for ch in 0..3 {
                        out[ch] += w * f64::from(e[ch]);
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::cie::{d65, spectrum_to_xyz, xyz_to_srgb};
    use super::super::sigmoid::{eval, Fit};
    use super::*;

    /// The colour, under D65, of the reflectance the table gives `rgb`.
    fn round_trip(rgb: Color) -> Color {
        let c = coefficients(rgb);
        xyz_to_srgb(spectrum_to_xyz(|l| eval(c, l) * d65(l)))
    }

    #[test]
    fn the_build_fitted_the_table() {
        assert_eq!(table().coefficients.len(), 3 * RES * RES * RES);
        // The guide finds every brightness's layer.
        let t = table();
        for i in 0..=1000 {
            let z = f64::from(i) / 1000.0;
            let k = t.layer(z);
            assert!(t.layers[k] <= z && (z < t.layers[k + 1] || k == RES - 2), "{z}: layer {k}");
        }
        // A grid point is the solver's own answer.
        let fit = Fit::new();
        let z = layer_scale(20);
        let rgb = [z, z * 10.0 / 31.0, z * 4.0 / 31.0];
        let (c, _) = fit.solve(rgb, [0.0; 3]);
        let e = table().coefficients[index(0, 20, 4, 10)];
        for ch in 0..3 {
            assert!((f64::from(e[ch]) - c[ch]).abs() <= 1e-3 * (1.0 + c[ch].abs()), "{e:?} vs {c:?}");
        }
    }

    #[test]
    fn colours_come_back_from_their_spectra() {
        // Every colour on a grid of the sRGB cube (and in between its
        // points) comes back within 0.6 % of 1 in each channel, greys exactly.
        let mut worst = 0.0f64;
        for r in 0..=10 {
            for g in 0..=10 {
                for b in 0..=10 {
                    let rgb = Color::new(f64::from(r) * 0.097 + 0.01, f64::from(g) * 0.097 + 0.01, f64::from(b) * 0.097 + 0.01) * 0.98;
                    let back = round_trip(rgb);
                    worst = worst.max((back - rgb).abs().max_element());
                }
            }
        }
        assert!(worst < 6e-3, "worst channel error {worst}");
        for v in [0.0, 0.18, 0.5, 1.0] {
            let back = round_trip(Color::splat(v));
            assert!((back - Color::splat(v)).abs().max_element() < 3e-3, "{v}: {back}");
        }
    }
}
