//! One interface over every light that a path samples (pbrt-v4's
//! `Light`): the scene's point, spot and directional lights, its
//! environment maps, the uniform environment (the background plus the
//! ambient lights) and its emitting objects (area lights).
//!
//! - [`LightSource::sample_li`]: a direction toward the light from a
//!   surface point, with the radiance arriving along it, its solid-angle
//!   density and the distance a shadow ray must cross;
//! - [`LightSource::pdf_li`]: the density with which `sample_li` picks a
//!   direction that a BSDF sample found (for multiple importance sampling);
//! - [`LightSource::le`]: what a ray that escapes the scene sees of it.
//!
//! Each light draws [`LightSource::dimensions`] uniform numbers a sample
//! (`integrators::VertexNumbers` lays them out at a vertex).

use super::{AreaLight, EnvironmentMap, Light, LightKind};
use crate::color::Color;
use crate::geometry::Meshes;
use crate::math::Vec3;
use crate::sampling::{cosine_hemisphere, Frame};
use crate::spectrum::{Basis, Channels};
use std::f64::consts::FRAC_1_PI;

/// The most uniform numbers any light's sample uses.
pub const MAX_DIMENSIONS: usize = 4;

/// Which light a share of a path's radiance came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// `Scene::lights[i]` (a point, spot, directional light or environment map).
    Light(usize),
    /// The emitting object `Scene::objects[i]` (an area light).
    Emitter(usize),
    /// The uniform environment: `background` plus the ambient lights.
    Environment,
}

/// The surface point a light is sampled from (pbrt-v4's
/// `LightSampleContext`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightContext {
    /// The point.
    pub p: Vec3,
    /// The shading normal on the side light is gathered from.
    pub n: Vec3,
    /// The instant, seconds (where moving lights are).
    pub time: f64,
}

/// A light's sample toward a [`LightContext`] (pbrt-v4's `LightLiSample`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiSample<C> {
    /// Unit direction from the point toward the light.
    pub wi: Vec3,
    /// Radiance arriving along `wi` (for a delta light, the irradiance it
    /// gives a surface facing it).
    pub li: C,
    /// Solid-angle density of `wi` (1 for a delta light).
    pub pdf: f64,
    /// How far along `wi` the light is (`∞` for lights at infinity).
    pub distance: f64,
    /// Whether only this light can give `wi` (a point, spot or directional
    /// light): BSDF sampling never finds it, so it takes no MIS weight.
    pub delta: bool,
    /// Whether surfaces between the point and the light block it.
    pub shadows: bool,
}

/// A light, as next-event estimation and MIS see it.
#[derive(Clone, Copy, Debug)]
pub enum LightSource<'a> {
    /// A point, spot or directional light.
    Delta(&'a Light),
    /// An environment map, sampled in proportion to luminance.
    Map(&'a Light, &'a EnvironmentMap),
    /// The uniform environment, `background` plus the ambient among
    /// `lights`, cosine-sampled around the normal.
    Uniform {
        /// The scene's `[render] background`.
        background: Color,
        /// The scene's lights (the ambient ones add to the background).
        lights: &'a [Light],
    },
    /// An emitting object, sampled by area or solid angle.
    Area {
        /// Its sampling shape.
        light: &'a AreaLight,
        /// Its material's emitted radiance.
        emission: Color,
        /// Whether it emits from both sides.
        two_sided: bool,
        /// The scene's triangles (an emitting mesh's).
        meshes: &'a Meshes,
    },
}

impl<'a> LightSource<'a> {
    /// The light a path samples for `light`; `None` for an ambient light,
    /// which is part of [`LightSource::Uniform`].
    #[must_use]
    pub fn of(light: &'a Light) -> Option<Self> {
        match &light.kind {
            LightKind::Ambient(_) => None,
            LightKind::Environment(map) => Some(Self::Map(light, map)),
            LightKind::Directional(_) | LightKind::Point(_) | LightKind::Spot(_) => Some(Self::Delta(light)),
        }
    }

    /// How many uniform numbers [`LightSource::sample_li`] uses (at most
    /// four).
    #[must_use]
    pub fn dimensions(&self) -> usize {
        match self {
            Self::Delta(_) => 0,
            Self::Map(..) => 4,
            Self::Uniform { .. } => 2,
            Self::Area { .. } => 3,
        }
    }

    /// Whether the light lies at infinity, seen by rays that escape
    /// ([`LightSource::le`]).
    #[must_use]
    pub fn is_infinite(&self) -> bool {
        matches!(self, Self::Map(..) | Self::Uniform { .. })
    }

    /// A sample of the light toward `ctx` from the uniform numbers `u`
    /// (the first [`LightSource::dimensions`] of them), in `basis`;
    /// `None` where it gives the point nothing.
    #[must_use]
    pub fn sample_li<B: Basis>(&self, ctx: &LightContext, u: &[f64; MAX_DIMENSIONS], basis: &B) -> Option<LiSample<B::Value>> {
        match *self {
            Self::Delta(light) => {
                let inc = light.incident_at(ctx.p, ctx.time)?;
                (inc.intensity != Color::ZERO).then(|| LiSample { wi: inc.l, li: light.emitted(basis) * (inc.falloff * inc.cone), pdf: 1.0, distance: inc.distance, delta: true, shadows: light.shadows })
            }
            Self::Map(light, map) => {
                let (wi, pdf, radiance) = map.sample(u[0], u[1], u[2], u[3]);
                (pdf > 0.0).then(|| LiSample { wi, li: basis.illuminant(light.strength() * radiance), pdf, distance: f64::INFINITY, delta: false, shadows: true })
            }
            Self::Uniform { .. } => {
                let wi = Frame::new(ctx.n).to_world(cosine_hemisphere(u[0], u[1]));
                let pdf = cosine_pdf(ctx.n, wi);
                (pdf > 0.0).then(|| LiSample { wi, li: self.le(wi, basis), pdf, distance: f64::INFINITY, delta: false, shadows: true })
            }
            Self::Area { light, emission, two_sided, meshes } => {
                let s = light.sample(meshes, ctx.p, [u[0], u[1], u[2]], ctx.time)?;
                let to = s.point - ctx.p;
                let distance = to.length();
                let wi = to / distance;
                (two_sided || s.normal.dot(-wi) > 0.0).then(|| LiSample { wi, li: basis.illuminant(emission), pdf: s.pdf, distance, delta: false, shadows: true })
            }
        }
    }

    /// The solid-angle density with which [`LightSource::sample_li`] from
    /// `ctx` picks direction `wi`, which meets the light at `point` (normal
    /// `normal`; lights at infinity need neither). 0 for a delta light.
    #[must_use]
    pub fn pdf_li(&self, ctx: &LightContext, wi: Vec3, point: Vec3, normal: Vec3) -> f64 {
        match self {
            Self::Delta(_) => 0.0,
            Self::Map(_, map) => map.pdf(wi),
            Self::Uniform { .. } => cosine_pdf(ctx.n, wi),
            Self::Area { light, .. } => light.pdf(ctx.p, point, normal, ctx.time),
        }
    }

    /// The radiance a ray escaping along `d` (unit) sees of the light, in
    /// `basis`: 0 but for lights at infinity.
    #[must_use]
    pub fn le<B: Basis>(&self, d: Vec3, basis: &B) -> B::Value {
        match *self {
            Self::Map(light, map) => basis.illuminant(light.strength() * map.radiance(d)),
            Self::Uniform { background, lights } => uniform_environment(background, lights, basis),
            Self::Delta(_) | Self::Area { .. } => B::Value::ZERO,
        }
    }
}

/// The uniform environment in `basis`: `background` plus every ambient
/// light among `lights`.
#[must_use]
pub fn uniform_environment<B: Basis>(background: Color, lights: &[Light], basis: &B) -> B::Value {
    let ambient = lights.iter().filter(|l| matches!(l.kind, LightKind::Ambient(_))).fold(B::Value::ZERO, |sum, l| sum + l.emitted(basis));
    basis.illuminant(background) + ambient
}

/// The density of cosine sampling around `n` in direction `d`.
fn cosine_pdf(n: Vec3, d: Vec3) -> f64 {
    n.dot(d.normalize()).max(0.0) * FRAC_1_PI
}
