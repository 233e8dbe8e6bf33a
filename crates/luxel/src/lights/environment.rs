//! The environment map: light from every direction, read from an
//! equirectangular (latitude–longitude) HDR image — EXR or Radiance `.hdr`.
//! The `path` integrator samples it in proportion to its luminance; the
//! classic integrators show it where rays escape.
//!
//! | key         | type                | unit                         | default   |
//! |-------------|---------------------|------------------------------|-----------|
//! | `file`      | path (EXR, `.hdr`)  | linear radiance per texel    | required  |
//! | `intensity` | number ≥ 0          | scale of the radiance        | `1`       |
//! | `color`     | colour              | tint                         | `[1, 1, 1]` |
//! | `rotate`    | number              | degrees about +y             | `0`       |
//!
//! The image's top row is straight up (+y), its centre column looks along
//! −z, and `u` grows toward +x (right-handed, seen from inside). Texels are
//! read unfiltered (each is a patch of constant radiance), which is exactly
//! the distribution the sampler draws from.
//!
//! ```toml
//! [[lights]]
//! type = "environment"
//! file = "sky.exr"
//! intensity = 1.5
//! ```

use crate::color::{luminance, Color};
use crate::math::Vec3;
use crate::textures::ImageTexture;
use std::f64::consts::PI;

/// An equirectangular environment with its sampling distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    image: ImageTexture,
    rotate: f64,
    /// Cumulative row weights (`height` + 1 entries, last = total).
    rows: Vec<f64>,
    /// Per row, cumulative texel weights (`width` + 1 entries each).
    cols: Vec<f64>,
    /// Per row, what turns a texel's weight into the solid-angle density
    /// of directions within it (see [`EnvironmentMap::texel_pdf`]).
    row_scale: Vec<f64>,
    /// Mean radiance over the sphere.
    mean: Color,
}

impl EnvironmentMap {
    /// An environment from a linear image, turned `rotate_deg` about +y.
    #[must_use]
    pub fn new(image: ImageTexture, rotate_deg: f64) -> Self {
        let (w, h) = (image.width as usize, image.height as usize);
        let mut cols = Vec::with_capacity(h * (w + 1));
        let mut rows = vec![0.0];
        for y in 0..h {
            let sin = (PI * (y as f64 + 0.5) / h as f64).sin();
            let mut acc = 0.0;
            cols.push(0.0);
            for x in 0..w {
                let uv = [(x as f64 + 0.5) / w as f64, 1.0 - (y as f64 + 0.5) / h as f64];
                acc += luminance(image.nearest(uv)).max(0.0) * sin + 1e-12;
                cols.push(acc);
            }
            rows.push(rows[y] + acc);
        }
        // A texel's probability is its weight over the total; its solid
        // angle ≈ (2π/w)(π/h) sin θ.
        let row_scale = (0..h).map(|y| (w * h) as f64 / (2.0 * PI * PI * (PI * (y as f64 + 0.5) / h as f64).sin().max(1e-9)) / rows[h]).collect();
        let mut env = Self { image, rotate: rotate_deg.to_radians(), rows, cols, row_scale, mean: Color::ZERO };
        env.mean = env.compute_mean();
        env
    }

    fn to_uv(&self, d: Vec3) -> [f64; 2] {
        let phi = d.x.atan2(-d.z) - self.rotate;
        let u = (phi / (2.0 * PI) + 0.5).rem_euclid(1.0);
        let theta = d.y.clamp(-1.0, 1.0).acos();
        [u, 1.0 - theta / PI]
    }

    fn direction_at(&self, u: f64, v: f64) -> Vec3 {
        let phi = (u - 0.5) * 2.0 * PI + self.rotate;
        let theta = (1.0 - v) * PI;
        Vec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos())
    }

    /// The radiance arriving from direction `d` (unit).
    #[inline]
    #[must_use]
    pub fn radiance(&self, d: Vec3) -> Color {
        self.image.nearest(self.to_uv(d))
    }

    /// The mean radiance over the sphere (the classic integrators' `Ia`).
    #[must_use]
    pub fn mean(&self) -> Color {
        self.mean
    }

    /// The exact solid-angle mean over the texels (each weighted by sin θ).
    fn compute_mean(&self) -> Color {
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let (mut sum, mut weight) = (Color::ZERO, 0.0);
        for y in 0..h {
            let s = (PI * (y as f64 + 0.5) / h as f64).sin();
            for x in 0..w {
                sum += self.image.nearest([(x as f64 + 0.5) / w as f64, 1.0 - (y as f64 + 0.5) / h as f64]) * s;
                weight += s;
            }
        }
        sum / weight
    }

    /// A direction drawn in proportion to luminance × sin θ, with its
    /// solid-angle density and the radiance arriving from it (its texel's,
    /// known without finding the texel again).
    #[must_use]
    pub fn sample(&self, u1: f64, u2: f64, u3: f64, u4: f64) -> (Vec3, f64, Color) {
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let total = self.rows[h];
        let y = self.rows.partition_point(|&c| c <= u1 * total).saturating_sub(1).min(h - 1);
        let row = &self.cols[y * (w + 1)..(y + 1) * (w + 1)];
        let x = row.partition_point(|&c| c <= u2 * row[w]).saturating_sub(1).min(w - 1);
        let u = (x as f64 + u3) / w as f64;
        let v = 1.0 - (y as f64 + u4) / h as f64;
        (self.direction_at(u, v), self.texel_pdf(x, y), self.image.texel(x as i64, y as i64))
    }

    /// The solid-angle density of [`EnvironmentMap::sample`] in direction `d`.
    #[must_use]
    pub fn pdf(&self, d: Vec3) -> f64 {
        let (w, h) = (self.image.width as usize, self.image.height as usize);
        let [u, v] = self.to_uv(d);
        let x = ((u * w as f64) as usize).min(w - 1);
        let y = (((1.0 - v) * h as f64) as usize).min(h - 1);
        self.texel_pdf(x, y)
    }

    /// The solid-angle density of directions within texel (`x`, `y`).
    #[inline]
    fn texel_pdf(&self, x: usize, y: usize) -> f64 {
        let w = self.image.width as usize;
        let at = y * (w + 1) + x;
        (self.cols[at + 1] - self.cols[at]) * self.row_scale[y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::textures::Wrap;

    #[test]
    fn directions_round_trip_and_the_pdf_integrates_to_one() {
        let (w, h) = (32u32, 16u32);
        let texels = (0..w * h).map(|i| { let v = 0.1 + (i % 7) as f32; [v, v * 0.5, 1.0] }).collect();
        let env = EnvironmentMap::new(ImageTexture::new(w, h, texels, Wrap::Repeat), 30.0);
        for d in [Vec3::new(0.3, 0.4, -0.86).normalize(), Vec3::new(-0.7, -0.2, 0.68).normalize()] {
            let [u, v] = env.to_uv(d);
            assert!((env.direction_at(u, v) - d).length() < 1e-9);
        }
        // ∫ pdf dω = 1 by a fine grid over the sphere.
        let n = 400;
        let mut total = 0.0;
        for i in 0..n {
            let theta = (f64::from(i) + 0.5) / f64::from(n) * PI;
            for j in 0..2 * n {
                let phi = (f64::from(j) + 0.5) / f64::from(2 * n) * 2.0 * PI;
                let d = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                total += env.pdf(d) * theta.sin() * (PI / f64::from(n)) * (PI / f64::from(n));
            }
        }
        assert!((total - 1.0).abs() < 0.01, "{total}");
        // Sampling: the estimator of ∫ L dω is unbiased (compare with the grid).
        let mut rng = crate::sampling::Rng::for_sample(1, 1, 1, 1);
        let m = 200_000;
        let est: f64 = (0..m).map(|_| {
            let (d, p, l) = env.sample(rng.next_f64(), rng.next_f64(), rng.next_f64(), rng.next_f64());
            assert!((p - env.pdf(d)).abs() <= 1e-9 * p && l == env.radiance(d), "a sample's density and radiance are its direction's");
            l.x / p
        }).sum::<f64>() / f64::from(m);
        let grid = env.mean().x * 4.0 * PI;
        assert!((est - grid).abs() / grid < 0.02, "{est} vs {grid}");
    }
}
