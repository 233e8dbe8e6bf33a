//! An object: a shape, placed in the world, with a material.

use super::{Hit, Shape, Transform};
use crate::math::Ray;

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
}

impl Object {
    /// Nearest hit of a world-space ray in `(t_min, t_max)`; `index` is this
    /// object's position in the scene, recorded in the hit.
    #[inline]
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64, index: usize) -> Option<Hit> {
        let (hit, normal) = match &self.transform {
            None => {
                let hit = self.shape.intersect(ray, t_min, t_max)?;
                (hit, hit.normal.normalize())
            }
            Some(xf) => {
                let hit = self.shape.intersect(&xf.ray_to_object(ray), t_min, t_max)?;
                (hit, xf.normal_to_world(hit.normal))
            }
        };
        let front_face = normal.dot(ray.dir) < 0.0;
        Some(Hit { t: hit.t, point: ray.at(hit.t), normal, shading_normal: normal, uv: hit.uv, front_face, object: index })
    }
}
