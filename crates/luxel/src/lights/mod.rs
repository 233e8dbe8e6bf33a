//! Light sources: ambient, directional, point and spot.
//!
//! Every light has a `color` (linear RGB, default white) and an `intensity`
//! (default 1); the light's strength is their product. Lights with a
//! position or direction cast shadows unless `shadows = false`.
//!
//! | key         | type                       | unit           | default     |
//! |-------------|----------------------------|----------------|-------------|
//! | `type`      | `"ambient"`, `"directional"`, `"point"`, `"spot"` | — | required |
//! | `name`      | string                     | —              | `"<type> #<index>"` |
//! | `color`     | `[r, g, b]` or `"#rrggbb"` | linear RGB     | `[1, 1, 1]` |
//! | `intensity` | number ≥ 0                 | see each light | `1`         |
//! | `shadows`   | bool                       | —              | `true`      |
//! | `temperature` | number > 0, kelvin        | a black body's spectrum instead of `color` | none |
//! | `spectrum`  | `"D65"`, `"A"`, `"F2"` or `[[λ nm, value], …]` | a spectrum instead of `color` | none |
//!
//! A `temperature` or `spectrum` is normalised to luminance 1 (so
//! `intensity` means what it does for white light); spectral renders use it
//! as it is, RGB renders its colour ([`crate::spectrum::named`]).
//!
//! [`Light`] is a struct of the common keys around a closed enum,
//! [`LightKind`]. The path integrator sees every light, the emitting
//! objects among them, through one interface, [`LightSource`]
//! (`sample_li`, `pdf_li`, `le`), and chooses which to sample at a vertex
//! by [`LightSampler`]; the lecture's integrators ask a light for its
//! [`Incident`] light.

mod ambient;
pub mod area;
mod directional;
pub mod environment;
mod falloff;
mod light_sampler;
mod light_source;
mod point;
mod spot;

pub use ambient::AmbientLight;
pub use area::{AreaLight, EmitterSample, EmitterShape};
pub use directional::DirectionalLight;
pub use environment::EnvironmentMap;
pub use falloff::{DistanceFalloff, FalloffCurve};
pub use light_sampler::{LightChoice, LightSampler};
pub use light_source::{uniform_environment, LiSample, LightContext, LightSource, Source};
pub use point::PointLight;
pub use spot::{ConeCurve, SpotLight};

use crate::color::Color;
use crate::math::Vec3;
use crate::spectrum::{Basis, Spectrum};

/// One `[[lights]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    /// Display name.
    pub name: String,
    /// Linear RGB colour.
    pub color: Color,
    /// Scalar strength; its unit depends on the kind.
    pub intensity: f64,
    /// Whether surfaces between a point and the light block it.
    pub shadows: bool,
    /// The spectrum it emits instead of `color` (which is then its RGB colour).
    pub spectrum: Option<Spectrum>,
    /// Keyframed `position` and `direction`; `None` for a light that stays put.
    pub moves: Option<Box<LightMoves>>,
    /// What kind of light, with its own parameters.
    pub kind: LightKind,
}

/// A moving light's keyframed position (point and spot lights) and
/// direction (directional and spot lights), and the keyframes of the model
/// file that carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct LightMoves {
    /// Where it is over time.
    pub position: Option<crate::geometry::Track>,
    /// Which way it shines over time (normalised when used).
    pub direction: Option<crate::geometry::Track>,
    /// The moving model the light belongs to (a glTF file's punctual
    /// light): its position and direction are then in the model's frame,
    /// placed where the model's keyframes put it at each instant.
    pub carried: Option<crate::geometry::Motion>,
}

/// The closed set of light kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum LightKind {
    /// Constant light from no particular direction.
    Ambient(AmbientLight),
    /// Parallel light from infinitely far away.
    Directional(DirectionalLight),
    /// Light from a point, equally in all directions.
    Point(PointLight),
    /// Light from a point, within a cone.
    Spot(SpotLight),
    /// Light from every direction, from an HDR image.
    Environment(Box<EnvironmentMap>),
}

/// Light arriving at a surface point from one light (the lecture's `l` and `I`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit vector from the point toward the light.
    pub l: Vec3,
    /// Distance to the light, metres (`∞` for directional light).
    pub distance: f64,
    /// Distance falloff factor (1 where the light has none).
    pub falloff: f64,
    /// Cone factor (1 for all but spot lights).
    pub cone: f64,
    /// `I = color × intensity × falloff × cone`.
    pub intensity: Color,
}

impl Light {
    /// `color × intensity`: the light's strength before falloff and cone.
    #[inline]
    #[must_use]
    pub fn strength(&self) -> Color {
        self.color * self.intensity
    }

    /// [`Light::strength`] in `basis`: at a spectral render's wavelengths,
    /// the light's spectrum (or its colour upsampled) times `intensity`.
    #[inline]
    #[must_use]
    pub fn emitted<B: Basis>(&self, basis: &B) -> B::Value {
        match &self.spectrum {
            Some(s) => basis.spectrum(s, self.intensity),
            None => basis.illuminant(self.strength()),
        }
    }

    /// The light reaching point `p` (ignoring occlusion), or `None` for the
    /// ambient light, which has no direction.
    #[inline]
    #[must_use]
    pub fn incident(&self, p: Vec3) -> Option<Incident> {
        self.incident_of(&self.kind, p)
    }

    /// [`Light::incident`] at instant `time`, where its keyframes put it.
    #[inline]
    #[must_use]
    pub fn incident_at(&self, p: Vec3, time: f64) -> Option<Incident> {
        match &self.moves {
            None => self.incident(p),
            Some(m) => self.incident_of(&self.kind_moved(m, time), p),
        }
    }

    /// The light's kind with its position and direction at `time` (where
    /// its keyframes, or its moving model's, put it).
    #[must_use]
    pub fn kind_at(&self, time: f64) -> LightKind {
        match &self.moves {
            None => self.kind.clone(),
            Some(m) => self.kind_moved(m, time),
        }
    }

    fn kind_moved(&self, m: &LightMoves, time: f64) -> LightKind {
        let key = m.carried.as_ref().map(|c| c.at(time));
        let position = |p: Vec3| {
            let p = m.position.as_ref().map_or(p, |t| t.at(time));
            key.map_or(p, |k| k.point_to_world(p))
        };
        let direction = |d: Vec3| {
            let d = m.direction.as_ref().and_then(|t| t.at(time).try_normalize()).unwrap_or(d);
            key.and_then(|k| k.vector_to_world(d).try_normalize()).unwrap_or(d)
        };
        match &self.kind {
            LightKind::Point(pt) => LightKind::Point(PointLight { position: position(pt.position), ..*pt }),
            LightKind::Directional(d) => LightKind::Directional(DirectionalLight { direction: direction(d.direction) }),
            LightKind::Spot(s) => LightKind::Spot(s.moved(position(s.position), direction(s.direction))),
            other => other.clone(),
        }
    }

    #[inline]
    fn incident_of(&self, kind: &LightKind, p: Vec3) -> Option<Incident> {
        let (l, distance, falloff, cone) = match kind {
            LightKind::Ambient(_) | LightKind::Environment(_) => return None,
            LightKind::Directional(d) => (-d.direction, f64::INFINITY, 1.0, 1.0),
            LightKind::Point(pt) => {
                let (l, d) = pt.toward(p);
                (l, d, pt.falloff.factor(d), 1.0)
            }
            LightKind::Spot(s) => {
                let (l, d) = s.toward(p);
                (l, d, s.falloff.factor(d), s.cone_factor(-l))
            }
        };
        Some(Incident { l, distance, falloff, cone, intensity: self.strength() * (falloff * cone) })
    }

    /// The light placed by `transform` (positions moved, directions turned).
    #[must_use]
    pub fn transformed(mut self, transform: &crate::geometry::Transform) -> Self {
        let turn = |d: Vec3| transform.world_from_object.transform_vector3(d).try_normalize().unwrap_or(d);
        self.kind = match self.kind {
            LightKind::Directional(d) => LightKind::Directional(DirectionalLight { direction: turn(d.direction) }),
            LightKind::Point(p) => LightKind::Point(PointLight { position: transform.point_to_world(p.position), ..p }),
            LightKind::Spot(s) => LightKind::Spot(SpotLight::new(transform.point_to_world(s.position), turn(s.direction), s.inner_angle, s.outer_angle, s.cone, s.falloff)),
            other => other,
        };
        self
    }

    /// The scene-file name of the light's kind.
    #[must_use]
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            LightKind::Ambient(_) => "ambient",
            LightKind::Directional(_) => "directional",
            LightKind::Point(_) => "point",
            LightKind::Spot(_) => "spot",
            LightKind::Environment(_) => "environment",
        }
    }
}

/// The unit vector from `p` toward `position`, and the distance.
#[inline]
fn toward(position: Vec3, p: Vec3) -> (Vec3, f64) {
    let d = position - p;
    let dist = d.length();
    (d / dist, dist)
}
