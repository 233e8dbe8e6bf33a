//! Moving meshes: a mesh whose `transform` is keyframed keeps its triangles
//! in its own space with a ray engine of its own, and each ray is carried
//! into that space at its instant. In the scene's ray engine the mesh is
//! one object, bounded over all its keys ([`crate::geometry::Motion::bounds`]).

use crate::accel::{Accel, Found};
use crate::geometry::{Aabb, Meshes, TriangleHit, TriangleMesh};
use crate::math::{Ray, Vec3};

/// One moving mesh part: its triangles, in object space, and their engine.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    meshes: Meshes,
    accel: Accel,
}

impl Instance {
    /// The same instance, its ray engine queried with `build`.
    #[must_use]
    pub fn with_simd(mut self, build: crate::simd::Build) -> Self {
        self.accel = self.accel.with_simd(build);
        self
    }

    /// The instance of `mesh` (object space).
    ///
    /// # Errors
    /// When the mesh is too large for the engine's indices.
    pub fn new(mesh: &TriangleMesh) -> Result<Self, String> {
        let mut meshes = Meshes::default();
        meshes.add(mesh, 0)?;
        let accel = Accel::new(&mut meshes, &[], crate::simd::Build::best());
        Ok(Self { meshes, accel })
    }

    /// Its triangles.
    #[must_use]
    pub fn meshes(&self) -> &Meshes {
        &self.meshes
    }

    /// Its object-space bounds.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.accel.bounds()
    }

    /// The nearest triangle an object-space ray meets in `(t_min, t_max)`,
    /// and its corners.
    #[inline]
    #[must_use]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(u32, TriangleHit, [Vec3; 3])> {
        match self.accel.closest(ray, t_min, t_max, |_, _| None)? {
            Found::Triangle(t, h, at) => Some((t, h, self.accel.corners(at))),
            Found::Object(..) => None,
        }
    }

    /// Whether an object-space ray meets any triangle in `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.accel.any(ray, t_min, t_max, |_, _| false).is_some()
    }
}
