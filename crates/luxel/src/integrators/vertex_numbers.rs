//! The random-number layout of a path vertex: which of the uniform numbers
//! a vertex takes serve which decision, in order. The drivers of
//! [`super::path`] draw a vertex's numbers before they trace its ray and
//! [`super::packet`] a run of them for eight paths at once; all take the
//! layout from here, so they cannot drift apart.

use crate::scene::Scene;

/// The numbers of a path vertex, in order:
///
/// 1. next-event estimation's: where the scene's
///    [`crate::lights::LightChoice`] picks one light, the number that picks
///    it and [`crate::lights::LightChoice::DIMENSIONS`] for its sample;
///    else each light's [`crate::lights::LightSource::dimensions`], in the
///    order of [`Scene::light_sources`];
/// 2. the BSDF sample's: [`VertexNumbers::BSDF`] (the lobe choice, then
///    the two of the direction);
/// 3. Russian roulette's: one.
///
/// Every vertex takes them all, whatever its ray meets (a vertex without a
/// smooth lobe leaves the lights' unused, one before `rr_depth` the
/// roulette's), so a driver draws them before it traces the ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VertexNumbers {
    lights: usize,
}

impl VertexNumbers {
    /// The BSDF sample's numbers.
    pub const BSDF: usize = 3;

    /// The layout of `scene`'s vertices.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        Self { lights: scene.light_choice().numbers(scene.light_sources().map(|(_, l)| l.dimensions())) }
    }

    /// Next-event estimation's numbers (the first of a vertex's).
    #[must_use]
    pub fn lights(self) -> usize {
        self.lights
    }

    /// Where the BSDF sample's numbers start.
    #[must_use]
    pub fn bsdf(self) -> usize {
        self.lights
    }

    /// Where Russian roulette's number is.
    #[must_use]
    pub fn roulette(self) -> usize {
        self.lights + Self::BSDF
    }

    /// The numbers of a vertex.
    #[must_use]
    pub fn count(self) -> usize {
        self.lights + Self::BSDF + 1
    }
}
