//! Pixel reconstruction filters, applied by filter importance sampling:
//! each pixel's samples are placed with the filter's density around the
//! pixel centre, so no sample is shared between pixels and every pixel is
//! computed independently (and deterministically).
//!
//! | `filter` | support | weight                       |
//! |----------|---------|------------------------------|
//! | `"box"`  | the pixel, 1 × 1 | uniform             |
//! | `"tent"` | 2 × 2 pixels | `(1 − |dx|)(1 − |dy|)`   |
//!
//! With one sample per pixel the sample sits exactly at the pixel centre
//! under either filter.

/// A pixel filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PixelFilter {
    /// Uniform over the pixel.
    #[default]
    Box,
    /// Separable triangle of radius one pixel.
    Tent,
}

impl PixelFilter {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            PixelFilter::Box => "box",
            PixelFilter::Tent => "tent",
        }
    }

    /// The offset from the pixel centre, in pixels, for a uniform sample
    /// `(u, v)` in [0, 1)².
    #[inline]
    #[must_use]
    pub fn offset(self, u: f64, v: f64) -> (f64, f64) {
        match self {
            PixelFilter::Box => (u - 0.5, v - 0.5),
            PixelFilter::Tent => (tent(u), tent(v)),
        }
    }
}

/// Inverse CDF of the triangle density on [−1, 1].
#[inline]
fn tent(u: f64) -> f64 {
    if u < 0.5 {
        (2.0 * u).sqrt() - 1.0
    } else {
        1.0 - (2.0 - 2.0 * u).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tent_warp_has_triangle_density() {
        let n = 200_000;
        let mut hist = [0u32; 4];
        for i in 0..n {
            let u = (f64::from(i) + 0.5) / f64::from(n);
            let x = tent(u);
            assert!((-1.0..=1.0).contains(&x));
            hist[((x + 1.0) * 2.0).min(3.999) as usize] += 1;
        }
        // Mass of [−1, −½] is 1/8, of [−½, 0] 3/8.
        let f: Vec<f64> = hist.iter().map(|&h| f64::from(h) / f64::from(n)).collect();
        assert!((f[0] - 0.125).abs() < 1e-3 && (f[1] - 0.375).abs() < 1e-3, "{f:?}");
        assert_eq!(tent(0.5), 0.0);
    }
}
