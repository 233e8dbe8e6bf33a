//! Geometry: the shapes of a scene and ray intersection with them.
//!
//! Each shape lives in its own file and answers one question: where does a
//! ray first meet it, and what is the surface normal there? [`Shape`] is a
//! closed enum, so the hot loop dispatches with a `match`, not a vtable.
//! An [`Object`] is a shape placed in the world (an optional [`Transform`])
//! with a material.

mod aabb;
pub mod bvh;
mod cuboid;
pub mod geodesic;
pub mod uv_sphere;
mod mesh;
mod motion;
mod object;
mod plane;
mod quad;
mod sphere;
mod transform;
mod triangle;

pub use aabb::Aabb;
pub use bvh::Bvh;
pub use cuboid::Cuboid;
pub use mesh::{MeshRange, Meshes, TriangleMesh};
pub use motion::{Keyframe, Motion, Track};
pub use object::Object;
pub use plane::Plane;
pub use quad::Quad;
pub use sphere::Sphere;
pub use transform::Transform;
pub use triangle::{RayFrame, Triangle, TriangleHit};

use crate::math::{PrimKey, Ray, Vec3};

/// Where a ray meets a shape, in the shape's own coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// The shape's outward normal at the hit (not necessarily unit length).
    pub normal: Vec3,
    /// Texture coordinates of the hit (see each shape), but for a sphere,
    /// whose come from [`Shape::uv`] (an arctangent and an arccosine, worked
    /// out only for the hit that is shaded, never for a shadow ray's).
    pub uv: [f64; 2],
}

/// Everything shading needs to know about the first surface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// The hit point, world space.
    pub point: Vec3,
    /// The unit outward geometric normal (as the shape defines "outward":
    /// a quad's normal is `edge_u × edge_v`; a mesh triangle's agrees with
    /// its vertex normals).
    pub normal: Vec3,
    /// The unit shading normal: interpolated vertex normals on smooth
    /// meshes, else the geometric normal.
    pub shading_normal: Vec3,
    /// Texture coordinates (zero where the surface has none).
    pub uv: [f64; 2],
    /// Whether the ray arrived from the side the normal points to.
    pub front_face: bool,
    /// Index of the object in [`crate::scene::Scene::objects`].
    pub object: usize,
    /// The planar primitive hit, which a ray leaving the point names in
    /// [`Ray::from`] so that the ray engine skips it; [`PrimKey::NONE`] on
    /// a curved shape (which a ray leaving it may meet again) or a moving
    /// mesh.
    pub prim: PrimKey,
}

/// A closed set of analytic shapes.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A ball's surface.
    Sphere(Sphere),
    /// An infinite plane.
    Plane(Plane),
    /// A parallelogram.
    Quad(Quad),
    /// A single triangle.
    Triangle(Triangle),
    /// An axis-aligned box (oriented by its object's transform).
    Cuboid(Cuboid),
    /// A triangle mesh, stored in the scene's [`Meshes`] and intersected
    /// through its BVH.
    Mesh(MeshRange),
    /// A moving mesh: `Scene::instances[index]`, in its own space.
    Instance(InstanceRef),
}

/// Which of the scene's moving meshes an object is, and what a scene
/// needs to know of it without the mesh at hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InstanceRef {
    /// Index into `Scene::instances`.
    pub index: u32,
    /// Its object-space bounds.
    pub bounds: Aabb,
    /// Whether it is shaded with interpolated vertex normals.
    pub smooth: bool,
    /// Its triangle count.
    pub triangles: u32,
}

impl Shape {
    /// The nearest hit with `t_min < t < t_max`, if any.
    #[inline(always)]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        match self {
            Shape::Sphere(s) => s.intersect(ray, t_min, t_max),
            Shape::Plane(s) => s.intersect(ray, t_min, t_max),
            Shape::Quad(s) => s.intersect(ray, t_min, t_max),
            Shape::Triangle(s) => s.intersect(ray, t_min, t_max),
            Shape::Cuboid(s) => s.intersect(ray, t_min, t_max),
            Shape::Mesh(_) | Shape::Instance(_) => None,
        }
    }

    /// The texture coordinates of `hit`, one of this shape's.
    #[inline]
    #[must_use]
    pub fn uv(&self, hit: &ShapeHit) -> [f64; 2] {
        match self {
            Shape::Sphere(_) => sphere::sphere_uv(hit.normal),
            _ => hit.uv,
        }
    }

    /// Whether the shape lies in one plane, so that a ray leaving it never
    /// meets it again.
    #[must_use]
    pub fn is_planar(&self) -> bool {
        matches!(self, Shape::Plane(_) | Shape::Quad(_) | Shape::Triangle(_))
    }

    /// The scene-file name of the shape's kind.
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Plane(_) => "plane",
            Shape::Quad(_) => "quad",
            Shape::Triangle(_) => "triangle",
            Shape::Cuboid(_) => "box",
            Shape::Mesh(_) | Shape::Instance(_) => "mesh",
        }
    }

    /// World-space bounds, or `None` for unbounded shapes (planes) and
    /// meshes (whose triangles are bounded one by one).
    #[must_use]
    pub fn bounds(&self, transform: Option<&Transform>) -> Option<Aabb> {
        let (lo, hi) = match self {
            Shape::Sphere(s) => (s.center - s.radius, s.center + s.radius),
            Shape::Plane(_) | Shape::Mesh(_) => return None,
            Shape::Instance(r) => (Vec3::from(r.bounds.min.map(f64::from)), Vec3::from(r.bounds.max.map(f64::from))),
            Shape::Quad(q) => {
                let pts = [q.origin, q.origin + q.edge_u, q.origin + q.edge_v, q.origin + q.edge_u + q.edge_v];
                (pts.iter().fold(pts[0], |a, p| a.min(*p)), pts.iter().fold(pts[0], |a, p| a.max(*p)))
            }
            Shape::Triangle(t) => (t.a.min(t.b).min(t.c), t.a.max(t.b).max(t.c)),
            Shape::Cuboid(c) => (c.min, c.max),
        };
        let corners: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }))
            .map(|p| transform.map_or(p, |t| t.point_to_world(p)))
            .collect();
        Some(Aabb::from_points(&corners))
    }
}
