//! The random-number layout of a path vertex: which of the uniform numbers
//! a vertex takes serve which decision, in order. The drivers of
//! [`super::path`] draw a vertex's numbers once its ray is traced and
//! [`super::packet`] a run of them for eight paths at once; all take the
//! layout from here, so they cannot drift apart.

use crate::lights::LightChoice;
use crate::scene::Scene;

/// The numbers of a path vertex, in order:
///
/// 1. the light samples': where the scene's [`crate::lights::LightChoice`]
///    picks one light, [`crate::lights::LightChoice::DIMENSIONS`] for the
///    chosen light's sample; else each light's
///    [`crate::lights::LightSource::dimensions`], in the order of
///    [`Scene::light_sources`], each padded to a whole pair
///    ([`VertexNumbers::padded`]);
/// 2. the number that picks the light (unused where all are sampled);
/// 3. the BSDF sample's [`VertexNumbers::BSDF`]: the lobe choice, then the
///    two of the direction;
/// 4. Russian roulette's one, and one left unused.
///
/// The sampler deals its numbers in pairs, each pair a 2D low-discrepancy
/// pattern of its own; a vertex takes a whole number of pairs and every
/// two numbers that make one 2D choice (a light's point or texel, the
/// BSDF's direction) are a pair.
///
/// Every vertex takes them all, whatever its ray meets (a vertex without a
/// smooth lobe leaves the lights' unused, one before `rr_depth` the
/// roulette's), so the layout of a path's numbers never depends on what
/// its rays meet; a driver works out only those a vertex uses
/// ([`super::path::Path::numbers_used`]) and passes over the rest.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexNumbers {
    lights: usize,
    choice: LightChoice,
}

impl VertexNumbers {
    /// The BSDF sample's numbers.
    pub const BSDF: usize = 3;

    /// The numbers after the light samples': the pick, the BSDF's,
    /// roulette's and the unused one.
    pub const AFTER_LIGHTS: usize = 1 + Self::BSDF + 2;

    /// The layout of `scene`'s vertices.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let choice = scene.light_choice();
        Self { lights: choice.numbers(scene.light_sources().map(|(_, l)| Self::padded(l.dimensions()))), choice }
    }

    /// The choice among the lights that the layout is for.
    #[must_use]
    pub fn choice(self) -> LightChoice {
        self.choice
    }

    /// The numbers a light that uses `dimensions` of them takes: a whole
    /// number of pairs.
    #[must_use]
    pub const fn padded(dimensions: usize) -> usize {
        dimensions.next_multiple_of(2)
    }

    /// The light samples' numbers (the first of a vertex's).
    #[must_use]
    pub fn lights(self) -> usize {
        self.lights
    }

    /// Where the number that picks the light is.
    #[must_use]
    pub fn pick(self) -> usize {
        self.lights
    }

    /// Where the BSDF sample's numbers start (its direction's two are a pair).
    #[must_use]
    pub fn bsdf(self) -> usize {
        self.pick() + 1
    }

    /// Where Russian roulette's number is.
    #[must_use]
    pub fn roulette(self) -> usize {
        self.bsdf() + Self::BSDF
    }

    /// The numbers of a vertex (an even count).
    #[must_use]
    pub fn count(self) -> usize {
        self.lights + Self::AFTER_LIGHTS
    }
}
