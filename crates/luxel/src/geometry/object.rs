//! An object: a shape, placed in the world, with a material.

use super::{Hit, Motion, Shape, ShapeHit, Transform};
use crate::math::{PrimKey, Ray};

/// One `[[objects]]` entry of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Display name (`name` key, or `"<type> #<index>"`).
    pub name: String,
    /// The shape, in object space.
    pub shape: Shape,
    /// Index into [`crate::scene::Scene::materials`].
    pub material: usize,
    /// Object-to-world placement; `None` means the shape is given in world space.
    pub transform: Option<Transform>,
    /// Keyframed placement (replacing `transform`): where the object is at
    /// each ray's `time`.
    pub motion: Option<Motion>,
}

impl Object {
    /// Nearest hit of a world-space ray in `(t_min, t_max)`; `index` is this
    /// object's position in the scene, recorded in the hit.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, index: usize) -> Option<Hit> {
        let hit = self.shape_hit(ray, t_min, t_max)?;
        Some(self.hit(ray, hit, index))
    }

    /// The nearest hit in `(t_min, t_max)` as the shape reports it (its `t`
    /// is the world ray's: transforms are affine): enough to find the
    /// closest surface or any occluder, before the full record is made.
    #[inline(always)]
    #[must_use]
    pub fn shape_hit(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
        if let Some(m) = &self.motion {
            return self.shape.intersect(&m.at(ray.time).ray_to_object(ray), t_min, t_max);
        }
        match &self.transform {
            None => self.shape.intersect(ray, t_min, t_max),
            Some(xf) => self.shape.intersect(&xf.ray_to_object(ray), t_min, t_max),
        }
    }

    /// The full record of `hit`, a [`Self::shape_hit`] of `ray`.
    #[inline]
    #[must_use]
    pub fn hit(&self, ray: &Ray, hit: ShapeHit, index: usize) -> Hit {
        let normal = match (&self.motion, &self.transform) {
            (Some(m), _) => m.at(ray.time).normal_to_world(hit.normal),
            (None, None) => hit.normal.normalize(),
            (None, Some(xf)) => xf.normal_to_world(hit.normal),
        };
        let front_face = normal.dot(ray.dir) < 0.0;
        let prim = if self.shape.is_planar() { PrimKey::object(index as u32) } else { PrimKey::NONE };
        Hit { t: hit.t, point: ray.at(hit.t), normal, shading_normal: normal, uv: self.shape.uv(&hit), front_face, object: index, prim }
    }
}
