//! Triangle meshes: what importers produce, and how a scene stores all of
//! its triangles for the BVH.
//!
//! | key        | type   | meaning | default |
//! |------------|--------|---------|---------|
//! | `file`     | path, relative to the scene file | `.obj`, `.ply`, `.gltf` or `.glb` | required |
//! | `material` | name   | overrides the file's own materials | the file's |
//! | `transform`| table  | object-to-world placement (baked into the vertices) | none |
//!
//! ```toml
//! [[objects]]
//! type = "mesh"
//! file = "models/bunny.ply"
//! transform = { scale = 10, translate = [0, -0.3, 0] }
//! ```
//!
//! Vertex normals, where the file has them, are interpolated across each
//! triangle (the shading normal); without them shading is flat. The
//! geometric normal offsets secondary rays, so there is no shadow acne and
//! no light leaks through thin walls.

use super::{Aabb, Transform};
use crate::math::Vec3;

/// One mesh in object space, as a file gives it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// A name (the file's object, group or mesh name).
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals: empty, or one per position.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates: empty, or one per position.
    pub uvs: Vec<[f32; 2]>,
    /// Corner indices into the vertex arrays.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Checks indices, array lengths and that every number is finite.
    ///
    /// # Errors
    /// What is wrong, as a sentence.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if !self.normals.is_empty() && self.normals.len() != n {
            return Err(format!("{} normals for {n} positions", self.normals.len()));
        }
        if !self.uvs.is_empty() && self.uvs.len() != n {
            return Err(format!("{} texture coordinates for {n} positions", self.uvs.len()));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(format!("vertex {i} has a non-finite coordinate {:?}", self.positions[i]));
        }
        if let Some(i) = self.normals.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(format!("normal {i} is not finite: {:?}", self.normals[i]));
        }
        if let Some((t, tri)) = self.triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&i| i as usize >= n)) {
            return Err(format!("triangle {t} uses vertex {} but there are only {n} vertices", tri.iter().max().unwrap_or(&0)));
        }
        Ok(())
    }

    /// The mesh with `transform` applied to positions and normals.
    #[must_use]
    pub fn transformed(mut self, transform: &Transform) -> Self {
        for p in &mut self.positions {
            let w = transform.point_to_world(Vec3::new(p[0].into(), p[1].into(), p[2].into()));
            *p = [w.x as f32, w.y as f32, w.z as f32];
        }
        for n in &mut self.normals {
            let w = transform.normal_to_world(Vec3::new(n[0].into(), n[1].into(), n[2].into()));
            *n = if w.is_finite() { [w.x as f32, w.y as f32, w.z as f32] } else { [0.0; 3] };
        }
        // A mirroring transform turns the winding around; keep normals outward.
        if transform.world_from_object.determinant() < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
        }
        self
    }

    /// The bounds of the vertices used by triangles.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.positions.iter().fold(Aabb::EMPTY, |b, p| b.with_point(*p))
    }
}

/// A mesh object in the scene's [`Meshes`]: its size and whether it has vertex normals (its triangles are those [`Meshes::owner`] gives it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshRange {
    /// Number of triangles.
    pub count: u32,
    /// Whether the mesh has vertex normals.
    pub smooth: bool,
    /// Number of vertices.
    pub vertices: u32,
}

/// All the scene's triangles, in world space, in shared arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Meshes {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals: empty until a mesh has them, then one per vertex
    /// (zero for meshes without them).
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, stored like `normals`.
    pub uvs: Vec<[f32; 2]>,
    /// Triangles as global vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// `(first triangle, object index)` of each mesh object as added.
    pub owners: Vec<(u32, u32)>,
    /// The owning object of each triangle, once [`Meshes::reorder`] has
    /// mixed objects' triangles (empty while `owners` ranges still apply).
    pub triangle_owner: Vec<u32>,
}

impl Meshes {
    /// Appends a (validated, world-space) mesh owned by object `object`.
    ///
    /// # Errors
    /// When the scene would exceed 2³² − 1 vertices or triangles.
    pub fn add(&mut self, mesh: &TriangleMesh, object: u32) -> Result<MeshRange, String> {
        let base = u32::try_from(self.positions.len()).map_err(|_| "too many vertices".to_string())?;
        let first = u32::try_from(self.triangles.len()).map_err(|_| "too many triangles".to_string())?;
        if u64::from(base) + mesh.positions.len() as u64 >= u64::from(u32::MAX) || u64::from(first) + mesh.triangles.len() as u64 >= u64::from(u32::MAX) {
            return Err("the scene has more than 4 billion vertices or triangles".into());
        }
        // Normals and UVs are stored only once some mesh has them; earlier
        // meshes' entries are then zero-filled.
        if !mesh.normals.is_empty() {
            self.normals.resize(base as usize, [0.0; 3]);
            self.normals.extend_from_slice(&mesh.normals);
        } else if !self.normals.is_empty() {
            self.normals.resize(base as usize + mesh.positions.len(), [0.0; 3]);
        }
        if !mesh.uvs.is_empty() {
            self.uvs.resize(base as usize, [0.0; 2]);
            self.uvs.extend_from_slice(&mesh.uvs);
        } else if !self.uvs.is_empty() {
            self.uvs.resize(base as usize + mesh.positions.len(), [0.0; 2]);
        }
        self.positions.extend_from_slice(&mesh.positions);
        self.triangles.extend(mesh.triangles.iter().map(|t| [t[0] + base, t[1] + base, t[2] + base]));
        self.owners.push((first, object));
        Ok(MeshRange { count: mesh.triangles.len() as u32, smooth: !mesh.normals.is_empty(), vertices: mesh.positions.len() as u32 })
    }

    /// The object that owns triangle `t`.
    #[inline]
    #[must_use]
    pub fn owner(&self, t: u32) -> u32 {
        if let Some(&o) = self.triangle_owner.get(t as usize) {
            return o;
        }
        let i = self.owners.partition_point(|&(first, _)| first <= t);
        self.owners[i.saturating_sub(1)].1
    }

    /// Puts the triangles in `order` (a permutation of their indices, the
    /// BVH's leaf order) and renumbers vertices in order of first use, so
    /// that what a leaf needs lies together in memory.
    pub fn reorder(&mut self, order: &[u32]) {
        debug_assert_eq!(order.len(), self.triangles.len());
        if self.owners.len() > 1 {
            self.triangle_owner = order.iter().map(|&t| self.owner(t)).collect();
        }
        let mut new_index = vec![u32::MAX; self.positions.len()];
        let mut next = 0u32;
        let mut triangles = Vec::with_capacity(self.triangles.len());
        crate::huge_pages::advise(&mut triangles);
        for &t in order {
            let tri = self.triangles[t as usize].map(|v| {
                let slot = &mut new_index[v as usize];
                if *slot == u32::MAX {
                    *slot = next;
                    next += 1;
                }
                *slot
            });
            triangles.push(tri);
        }
        self.triangles = triangles;
        // Vertices no triangle uses keep their data, after the used ones.
        for slot in new_index.iter_mut().filter(|s| **s == u32::MAX) {
            *slot = next;
            next += 1;
        }
        fn permute<T: Copy + Default>(v: &mut Vec<T>, new_index: &[u32]) {
            if v.is_empty() {
                return;
            }
            let mut out = vec![T::default(); v.len()];
            crate::huge_pages::advise(&mut out);
            for (old, &new) in new_index.iter().enumerate() {
                out[new as usize] = v[old];
            }
            *v = out;
        }
        permute(&mut self.positions, &new_index);
        permute(&mut self.normals, &new_index);
        permute(&mut self.uvs, &new_index);
    }

    /// The corners of triangle `t` in `f64`.
    #[inline]
    #[must_use]
    pub fn corners(&self, t: u32) -> [Vec3; 3] {
        self.triangles[t as usize].map(|i| {
            let p = self.positions[i as usize];
            Vec3::new(p[0].into(), p[1].into(), p[2].into())
        })
    }

    /// The bounds of triangle `t`.
    #[inline]
    #[must_use]
    pub fn triangle_bounds(&self, t: u32) -> Aabb {
        self.triangles[t as usize].iter().fold(Aabb::EMPTY, |b, &i| b.with_point(self.positions[i as usize]))
    }

    /// The interpolated vertex normal at barycentrics `bary` (not normalised).
    #[inline]
    #[must_use]
    pub fn normal_at(&self, t: u32, bary: [f64; 3]) -> Vec3 {
        let tri = self.triangles[t as usize];
        (0..3).fold(Vec3::ZERO, |acc, k| {
            let n = self.normals[tri[k] as usize];
            acc + Vec3::new(n[0].into(), n[1].into(), n[2].into()) * bary[k]
        })
    }

    /// Bytes held.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.positions.len() * 12 + self.normals.len() * 12 + self.uvs.len() * 8 + self.triangles.len() * 12 + self.owners.len() * 8 + self.triangle_owner.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reorder_numbers_vertices_by_first_use_and_keeps_every_triangle() {
        // Two meshes sharing nothing, a vertex no triangle uses, and
        // triangles that share corners, put in a scrambled order.
        let mut a = TriangleMesh::default();
        for i in 0..40u32 {
            let f = i as f32;
            a.positions.push([f, f * f, -f]);
            a.normals.push([0.0, 0.0, 1.0]);
        }
        for t in 0..30u32 {
            a.triangles.push([t, (t * 7 + 3) % 39, (t * 13 + 5) % 39]);
        }
        let mut b = a.clone();
        b.triangles.truncate(9);
        let mut m = Meshes::default();
        m.add(&a, 0).unwrap();
        m.add(&b, 1).unwrap();
        let before = m.clone();
        let n = m.triangles.len() as u32;
        let order: Vec<u32> = (0..n).map(|s| (s * 17 + 11) % n).collect();
        m.reorder(&order);
        // The numbering a walk through the new order gives.
        let mut walk = vec![u32::MAX; before.positions.len()];
        let mut next = 0;
        for &t in &order {
            for v in before.triangles[t as usize] {
                if walk[v as usize] == u32::MAX {
                    walk[v as usize] = next;
                    next += 1;
                }
            }
        }
        for (s, &t) in order.iter().enumerate() {
            assert_eq!(m.triangles[s], before.triangles[t as usize].map(|v| walk[v as usize]));
            assert_eq!(m.triangles[s].map(|v| m.positions[v as usize]), before.triangles[t as usize].map(|v| before.positions[v as usize]));
            assert_eq!(m.owner(s as u32), before.owner(t));
        }
        // Unused vertices (the last of the first mesh, most of the second)
        // follow, in their old order, normals with them.
        let unused: Vec<usize> = (0..walk.len()).filter(|&v| walk[v] == u32::MAX).collect();
        assert!(unused.contains(&39) && unused.len() > 2);
        assert_eq!(m.positions.len(), before.positions.len());
        assert_eq!(m.positions[next as usize..], unused.iter().map(|&v| before.positions[v]).collect::<Vec<_>>()[..]);
        assert_eq!(m.normals.len(), m.positions.len());
    }
}
