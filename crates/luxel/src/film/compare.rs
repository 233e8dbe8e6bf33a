//! A render against a reference image of the same scene: the mean squared
//! error (the figure renderers are compared by at equal time) and the means.

use super::Film;

/// How a render differs from a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Mean over all pixels and the three channels of the squared difference.
    pub mse: f64,
    /// The render's mean RGB.
    pub mean: [f64; 3],
    /// The reference's mean RGB.
    pub reference_mean: [f64; 3],
}

impl Comparison {
    /// `(mean − reference mean) / reference mean` per channel (0 where the
    /// reference's mean is 0).
    #[must_use]
    pub fn relative_mean_error(&self) -> [f64; 3] {
        std::array::from_fn(|c| if self.reference_mean[c] == 0.0 { 0.0 } else { (self.mean[c] - self.reference_mean[c]) / self.reference_mean[c] })
    }
}

/// Compares `film` with `reference`, `width × height` linear RGB pixels, top
/// row first.
///
/// # Errors
/// When the sizes differ, as a sentence.
pub fn compare(film: &Film, reference: &[[f32; 3]], width: u32, height: u32) -> Result<Comparison, String> {
    check_size((film.width(), film.height()), (width, height))?;
    if reference.len() != width as usize * height as usize {
        return Err(format!("the reference holds {} pixels, not {width}×{height}", reference.len()));
    }
    let n = reference.len().max(1) as f64;
    let (mut squared, mut mean, mut reference_mean) = (0.0, [0.0; 3], [0.0; 3]);
    for (p, r) in film.pixels().iter().zip(reference) {
        for c in 0..3 {
            let (a, b) = (f64::from(p[c]), f64::from(r[c]));
            squared += (a - b) * (a - b);
            mean[c] += a;
            reference_mean[c] += b;
        }
    }
    Ok(Comparison { mse: squared / (3.0 * n), mean: mean.map(|m| m / n), reference_mean: reference_mean.map(|m| m / n) })
}

/// Whether a render of size `render` can be compared with a reference of
/// size `reference` (to check before rendering).
///
/// # Errors
/// When they differ, as a sentence.
pub fn check_size(render: (u32, u32), reference: (u32, u32)) -> Result<(), String> {
    if render == reference {
        Ok(())
    } else {
        Err(format!("the reference is {}×{} pixels and the render {}×{}; render at the reference's size", reference.0, reference.1, render.0, render.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mse_and_means_of_a_known_difference() {
        let mut film = Film::new(2, 1).unwrap();
        film.pixels_mut().copy_from_slice(&[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]]);
        let c = compare(&film, &[[1.0, 2.0, 3.0], [0.0, 2.0, 3.0]], 2, 1).unwrap();
        assert!((c.mse - 1.0 / 6.0).abs() < 1e-15);
        assert_eq!(c.mean, [1.0, 2.0, 3.0]);
        assert_eq!(c.reference_mean, [0.5, 2.0, 3.0]);
        assert_eq!(c.relative_mean_error(), [1.0, 0.0, 0.0]);
        assert_eq!(compare(&film, &[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]], 2, 1).unwrap().mse, 0.0);
        assert!(compare(&film, &[[0.0; 3]; 4], 2, 2).unwrap_err().contains("2×2"));
    }
}
