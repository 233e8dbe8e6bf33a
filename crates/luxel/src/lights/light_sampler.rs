//! How next-event estimation chooses which lights to sample at a vertex
//! (pbrt-v4's `LightSampler`, `[render] light_sampler`):
//!
//! - `"uniform"` (the default): one light, each of the scene's `n` with
//!   probability `1/n`, its sample's share divided by that probability
//!   (Mitsuba 3 and pbrt-v4's `"uniform"` do the same). A vertex costs one
//!   shadow ray however many lights the scene has.
//! - `"all"`: one sample of every light, `n` shadow rays a vertex: less
//!   noise a sample, more time.
//!
//! Either way multiple importance sampling weighs a light's sample against
//! the BSDF's by the density of the whole choice: the light's probability
//! times its own density ([`LightChoice::probability`]).

/// `[render] light_sampler`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LightSampler {
    /// One light a vertex, chosen uniformly.
    #[default]
    Uniform,
    /// Every light at every vertex.
    All,
}

impl LightSampler {
    /// The scene-file names, in the order of the variants.
    pub const NAMES: [&'static str; 2] = ["uniform", "all"];

    /// The sampler named `name` (one of [`LightSampler::NAMES`]).
    #[must_use]
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "uniform" => Some(Self::Uniform),
            "all" => Some(Self::All),
            _ => None,
        }
    }

    /// Its scene-file name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::All => "all",
        }
    }
}

/// The choice a vertex makes among a scene's `lights` lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LightChoice {
    sampler: LightSampler,
    lights: usize,
}

impl LightChoice {
    /// The uniform numbers of a sample of the one chosen light, whichever
    /// it is (the most any light draws), so that a vertex's numbers do not
    /// depend on the choice.
    pub const DIMENSIONS: usize = super::light_source::MAX_DIMENSIONS;

    /// `sampler`'s choice among `lights` lights.
    #[must_use]
    pub fn new(sampler: LightSampler, lights: usize) -> Self {
        Self { sampler, lights }
    }

    /// Whether the vertex samples one light it picks (`true`), rather
    /// than every light in order. A scene of one light samples it either way.
    #[must_use]
    pub fn picks_one(self) -> bool {
        self.sampler == LightSampler::Uniform && self.lights > 1
    }

    /// The light that the uniform number `u` in [0, 1) picks, where
    /// [`LightChoice::picks_one`].
    #[must_use]
    pub fn pick(self, u: f64) -> usize {
        ((u * self.lights as f64) as usize).min(self.lights - 1)
    }

    /// The probability with which a vertex samples any one light: 1 where
    /// it samples them all.
    #[must_use]
    pub fn probability(self) -> f64 {
        if self.picks_one() {
            1.0 / self.lights as f64
        } else {
            1.0
        }
    }

    /// The numbers of a vertex's light samples, given each light's: every
    /// light's, or one light's [`LightChoice::DIMENSIONS`] (the number
    /// that picks it is apart).
    #[must_use]
    pub fn numbers(self, each: impl Iterator<Item = usize>) -> usize {
        if self.picks_one() {
            Self::DIMENSIONS
        } else {
            each.sum()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uniform_choice_picks_each_light_equally_often_and_says_how_often() {
        let c = LightChoice::new(LightSampler::Uniform, 3);
        assert!(c.picks_one());
        assert_eq!(c.probability(), 1.0 / 3.0);
        let mut seen = [0; 3];
        for i in 0..300 {
            seen[c.pick((f64::from(i) + 0.5) / 300.0)] += 1;
        }
        assert_eq!(seen, [100; 3]);
        assert_eq!(c.pick(1.0 - f64::EPSILON / 2.0), 2);
        assert_eq!(c.numbers([0, 3, 4].into_iter()), LightChoice::DIMENSIONS);
    }

    #[test]
    fn one_light_or_all_lights_are_sampled_without_a_choice() {
        for c in [LightChoice::new(LightSampler::Uniform, 1), LightChoice::new(LightSampler::All, 3), LightChoice::new(LightSampler::All, 1)] {
            assert!(!c.picks_one());
            assert_eq!(c.probability(), 1.0);
        }
        assert_eq!(LightChoice::new(LightSampler::All, 3).numbers([0, 3, 4].into_iter()), 7);
        for (i, name) in LightSampler::NAMES.iter().enumerate() {
            let s = LightSampler::named(name).unwrap();
            assert_eq!(s.name(), *name);
            assert_eq!(LightSampler::NAMES[i], s.name());
        }
        assert_eq!(LightSampler::named("power"), None);
    }
}
