//! Area lights: every object whose material has an `emission` radiates that
//! radiance (W/(m²·sr)) from its surface — on the side its normal faces (a
//! quad's normal is `edge_u × edge_v`), or on both sides with
//! `two_sided_emission = true`. The `path` integrator samples them: quads,
//! triangles and meshes by area, spheres by the solid angle they subtend.
//! Boxes, planes and transformed spheres that emit are found by the paths
//! that hit them (not sampled). An emitter may move (keyframes): quads,
//! triangles and spheres scaled alike on every axis are sampled where they
//! are at the shading point's instant; moving meshes, like boxes, are found
//! by the paths that hit them.
//!
//! ```toml
//! [materials.lamp]
//! diffuse = 0
//! emission = [17, 12, 4]
//!
//! [[objects]]
//! type = "quad"
//! origin = [-0.25, 1.98, -0.25]
//! edge_u = [0.5, 0, 0]
//! edge_v = [0, 0, 0.5]      # normal = edge_u × edge_v = −y: shines down
//! material = "lamp"
//! ```

use crate::geometry::{Keyframe, Meshes, Motion, Object, Shape, Sphere};
use crate::math::{Ray, Vec3};
use crate::sampling::{uniform_cone, Frame};

/// How an emitter is sampled.
#[derive(Clone, Debug, PartialEq)]
pub enum EmitterShape {
    /// A parallelogram (quads, in world space).
    Parallelogram {
        /// Corner.
        origin: Vec3,
        /// First edge.
        u: Vec3,
        /// Second edge.
        v: Vec3,
        /// The unit normal `u × v / |u × v|`.
        normal: Vec3,
    },
    /// A triangle, world space.
    Triangle([Vec3; 3]),
    /// A sphere, world space.
    Sphere(Sphere),
    /// Mesh triangles with their cumulative areas.
    Mesh {
        /// Triangle indices in the scene's [`Meshes`].
        triangles: Vec<u32>,
        /// Running sum of their areas.
        cdf: Vec<f64>,
    },
}

/// An emitting object that can be sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct AreaLight {
    /// The object.
    pub object: usize,
    /// Its sampling shape.
    pub shape: EmitterShape,
    /// Its area, m² (for a moving emitter, its area in object space).
    pub area: f64,
    /// Its keyframes, where it moves: `shape` is then in object space.
    pub motion: Option<Motion>,
}

/// A point sampled on an emitter, seen from a shading point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterSample {
    /// The point.
    pub point: Vec3,
    /// The emitter's outward unit normal there.
    pub normal: Vec3,
    /// Density in solid angle at the shading point.
    pub pdf: f64,
}

impl AreaLight {
    /// The emitter for `object`, if its shape can be sampled.
    #[must_use]
    pub fn new(index: usize, object: &Object, meshes: &Meshes) -> Option<Self> {
        let world = |p: Vec3| object.transform.as_ref().map_or(p, |t| t.point_to_world(p));
        let moves = object.motion.is_some();
        let (shape, area) = match &object.shape {
            Shape::Quad(q) => {
                let (o, a, b) = (world(q.origin), world(q.origin + q.edge_u), world(q.origin + q.edge_v));
                let (u, v) = (a - o, b - o);
                (EmitterShape::Parallelogram { origin: o, u, v, normal: u.cross(v).normalize() }, u.cross(v).length())
            }
            Shape::Triangle(t) => {
                let c = [world(t.a), world(t.b), world(t.c)];
                (EmitterShape::Triangle(c), 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length())
            }
            Shape::Sphere(s) if object.transform.is_none() && object.motion.as_ref().is_none_or(|m| m.keys().iter().all(|k| k.scale.x == k.scale.y && k.scale.y == k.scale.z)) => {
                (EmitterShape::Sphere(*s), 4.0 * std::f64::consts::PI * s.radius * s.radius)
            }
            Shape::Mesh(_) if !moves => {
                let mut triangles = Vec::new();
                let mut cdf = Vec::new();
                let mut total = 0.0;
                for t in 0..meshes.triangles.len() as u32 {
                    if meshes.owner(t) as usize == index {
                        let [a, b, c] = meshes.corners(t);
                        total += 0.5 * (b - a).cross(c - a).length();
                        triangles.push(t);
                        cdf.push(total);
                    }
                }
                (EmitterShape::Mesh { triangles, cdf }, total)
            }
            _ => return None,
        };
        (area > 0.0).then(|| Self { object: index, shape, area, motion: object.motion.clone() })
    }

    /// A moving emitter's shape and area where `key` places it.
    fn placed(&self, key: &Keyframe) -> (EmitterShape, f64) {
        match &self.shape {
            EmitterShape::Parallelogram { origin, u, v, .. } => {
                let o = key.point_to_world(*origin);
                let (u, v) = (key.point_to_world(*origin + *u) - o, key.point_to_world(*origin + *v) - o);
                (EmitterShape::Parallelogram { origin: o, u, v, normal: u.cross(v).normalize() }, u.cross(v).length())
            }
            EmitterShape::Triangle(c) => {
                let c = c.map(|p| key.point_to_world(p));
                (EmitterShape::Triangle(c), 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).length())
            }
            // (Scaled alike on every axis: `new` takes no other moving sphere.)
            EmitterShape::Sphere(s) => {
                let radius = s.radius * key.scale.x.abs();
                (EmitterShape::Sphere(Sphere { center: key.point_to_world(s.center), radius }), 4.0 * std::f64::consts::PI * radius * radius)
            }
            EmitterShape::Mesh { .. } => unreachable!("moving meshes are not sampled"),
        }
    }

    /// A point on the emitter for the shading point `from`, from three
    /// uniform numbers; a moving emitter where it is at instant `time`.
    #[must_use]
    pub fn sample(&self, meshes: &Meshes, from: Vec3, u: [f64; 3], time: f64) -> Option<EmitterSample> {
        let moved = self.motion.as_ref().map(|m| self.placed(&m.at(time)));
        let (shape, area) = moved.as_ref().map_or((&self.shape, self.area), |(s, a)| (s, *a));
        let by_area = |point: Vec3, normal: Vec3| {
            let d = point - from;
            let dist2 = d.length_squared();
            let cos = normal.dot(-d.normalize()).abs();
            (cos > 0.0 && dist2 > 0.0).then(|| EmitterSample { point, normal, pdf: dist2 / (cos * area) })
        };
        match shape {
            EmitterShape::Parallelogram { origin, u: eu, v: ev, normal } => by_area(*origin + *eu * u[0] + *ev * u[1], *normal),
            EmitterShape::Triangle(c) => {
                let (p, n) = triangle_point(c, u[0], u[1]);
                by_area(p, n)
            }
            EmitterShape::Mesh { triangles, cdf } => {
                let target = u[2] * self.area;
                let k = cdf.partition_point(|&c| c < target).min(triangles.len() - 1);
                let (p, n) = triangle_point(&meshes.corners(triangles[k]), u[0], u[1]);
                by_area(p, n)
            }
            EmitterShape::Sphere(s) => {
                let to = s.center - from;
                let d2 = to.length_squared();
                let r2 = s.radius * s.radius;
                if d2 <= r2 {
                    // Inside: uniform on the surface.
                    let z = 1.0 - 2.0 * u[0];
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let phi = 2.0 * std::f64::consts::PI * u[1];
                    let n = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                    return by_area(s.center + n * s.radius, n);
                }
                let cos_max = (1.0 - r2 / d2).max(0.0).sqrt();
                let dir = Frame::new(to / d2.sqrt()).to_world(uniform_cone(u[0], u[1], cos_max));
                let hit = s.intersect(&Ray::new(from, dir), 0.0, f64::INFINITY)?;
                let point = from + dir * hit.t;
                Some(EmitterSample { point, normal: (point - s.center) / s.radius, pdf: 1.0 / (2.0 * std::f64::consts::PI * (1.0 - cos_max)) })
            }
        }
    }

    /// The solid-angle density with which [`AreaLight::sample`] picks
    /// `point` (normal `normal`) from `from` at instant `time`.
    #[must_use]
    pub fn pdf(&self, from: Vec3, point: Vec3, normal: Vec3, time: f64) -> f64 {
        let moved = self.motion.as_ref().map(|m| self.placed(&m.at(time)));
        let (shape, area) = moved.as_ref().map_or((&self.shape, self.area), |(s, a)| (s, *a));
        if let EmitterShape::Sphere(s) = shape {
            let d2 = (s.center - from).length_squared();
            let r2 = s.radius * s.radius;
            if d2 > r2 {
                let cos_max = (1.0 - r2 / d2).max(0.0).sqrt();
                return 1.0 / (2.0 * std::f64::consts::PI * (1.0 - cos_max));
            }
        }
        let d = point - from;
        let cos = normal.dot(-d.normalize()).abs();
        if cos == 0.0 { 0.0 } else { d.length_squared() / (cos * area) }
    }
}

/// A uniform point on a triangle and its unit normal.
fn triangle_point(c: &[Vec3; 3], u1: f64, u2: f64) -> (Vec3, Vec3) {
    let s = u1.sqrt();
    let (b0, b1) = (1.0 - s, u2 * s);
    let p = c[0] * b0 + c[1] * b1 + c[2] * (1.0 - b0 - b1);
    (p, (c[1] - c[0]).cross(c[2] - c[0]).normalize())
}
