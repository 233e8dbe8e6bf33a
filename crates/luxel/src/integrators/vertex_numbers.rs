//! The random-number layout of a path vertex: which of the uniform numbers
//! a vertex draws serve which decision, in order. [`super::path`] draws
//! them one after another and [`super::packet`] a run of them for eight
//! paths at once; both take the layout from here, so the two cannot
//! drift apart.

use crate::scene::Scene;

/// The numbers a surface vertex draws, in order:
///
/// 1. next-event estimation, where the BSDF has a smooth lobe: where the
///    scene's [`crate::lights::LightChoice`] picks one light, the number
///    that picks it and [`crate::lights::LightChoice::DIMENSIONS`] for its
///    sample; else each light's [`crate::lights::LightSource::dimensions`],
///    in the order of [`Scene::light_sources`];
/// 2. the BSDF's sample: [`VertexNumbers::BSDF`] (the lobe choice, then
///    the two of the direction);
/// 3. Russian roulette, once the path is `rr_depth` vertices deep: one.
///
/// A vertex that ends its path (on an emitter at `max_depth`, or on a
/// black BSDF) draws fewer; the path draws nothing after it.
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

    /// Where the BSDF sample's numbers start, at a vertex with a smooth lobe.
    #[must_use]
    pub fn bsdf(self) -> usize {
        self.lights
    }

    /// Where Russian roulette's number is, at a vertex with a smooth lobe.
    #[must_use]
    pub fn roulette(self) -> usize {
        self.lights + Self::BSDF
    }

    /// The numbers of a vertex that goes on: with next-event estimation
    /// (`smooth`) or not, with Russian roulette (`roulette`) or not.
    #[must_use]
    pub fn count(self, smooth: bool, roulette: bool) -> usize {
        let lights = if smooth { self.lights } else { 0 };
        lights + Self::BSDF + usize::from(roulette)
    }
}
