//! The ray engine: one aggregate over all of a scene's geometry — the
//! triangles of every mesh, the bounded analytic shapes and the unbounded
//! planes — answering closest-hit and any-hit queries for single rays
//! ([`Accel::closest`], [`Accel::any`]), for packets of eight
//! ([`Accel::closest8`], [`Accel::any8`]) and for streams
//! ([`Accel::closest_stream`], [`Accel::any_stream`]); every width returns
//! the same hits.
//!
//! - Build: the binned-SAH binary tree of [`crate::geometry::bvh`],
//!   triangles renumbered into leaf order, collapsed into 8-wide nodes
//!   ([`node8`]) whose leaves are blocks of four triangles in `f32`
//!   sharing their distinct corners ([`tri4`]), or one analytic shape.
//! - Traversal: eight boxes a step (quantised to a byte a plane, decoded
//!   into `f32` lanes), nearest child first;
//!   four triangles a step, classified conservatively (sure hit, sure
//!   miss, in doubt), with the lanes in doubt and the final hit decided by
//!   the exact, watertight `f64` test: hits are those of the `f64` engine.
//! - Compiled for AVX2 and FMA as well as the portable baseline, chosen
//!   per aggregate ([`crate::simd::Build`]).
//!
//! Analytic shapes are tested through a closure the caller passes (the
//! scene's objects hold them), which static dispatch inlines.

pub mod node8;
pub mod packet;
mod stack;
mod stream;
pub use stream::Traversal;
pub mod tri4;

use crate::geometry::bvh::{below, build_binary, item_box, reach, MAX_DEPTH};
use crate::geometry::{Aabb, Meshes, TriangleHit};
use crate::math::{PrimKey, Ray};
use crate::simd::Build;
use stack::Stack;
use node8::{BoxRay, BoxTest, Node8, INDEX, LEAF, OBJECT, WIDTH};
use tri4::{Gather, Tri4, TriRay};

/// Traversal stack entries: a step defers at most eight children, and an
/// 8-wide node is never deeper than its binary node.
const STACK: usize = 8 * MAX_DEPTH;

/// What a ray met: a mesh triangle (its id in the scene's [`Meshes`]) or
/// an object (its index in the scene).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Prim {
    /// A triangle of [`Meshes`].
    Triangle(u32),
    /// An analytic shape: the object's index.
    Object(u32),
}

impl Prim {
    /// How a ray leaving this primitive names it ([`Ray::from`]).
    #[must_use]
    pub const fn key(self) -> PrimKey {
        match self {
            Prim::Triangle(t) => PrimKey::triangle(t),
            Prim::Object(i) => PrimKey::object(i),
        }
    }
}

/// Where a triangle lies in the aggregate's leaf blocks, for
/// [`Accel::corners`]: its block and lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot(u32);

impl Slot {
    #[inline(always)]
    fn new(block: u32, lane: usize) -> Self {
        Slot(block << 2 | lane as u32)
    }
}

const _: () = assert!(tri4::LANES == 4);

/// The nearest hit of a closest-hit query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Found {
    /// A mesh triangle, the exact test's hit, and where its corners lie.
    Triangle(u32, TriangleHit, Slot),
    /// An object and the distance its test gave.
    Object(u32, f64),
}

impl Found {
    /// The hit distance.
    #[must_use]
    pub fn t(&self) -> f64 {
        match self {
            Found::Triangle(_, h, _) => h.t,
            Found::Object(_, t) => *t,
        }
    }
}

/// The aggregate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accel {
    nodes: Vec<Node8>,
    tris: Vec<Tri4>,
    /// Objects without bounds (planes), tested after the tree.
    unbounded: Vec<u32>,
    /// The number of mesh triangles it was built over.
    triangles: u32,
    bounds: Aabb,
    build: Build,
}

/// A single ray prepared for traversal with box test `B`.
#[derive(Clone, Copy)]
struct Prepared<'a, B> {
    boxes: B,
    tri: TriRay<'a>,
}

impl<'a, B: BoxTest> Prepared<'a, B> {
    #[inline(always)]
    fn new(ray: &'a Ray) -> Self {
        let o = [ray.origin.x as f32, ray.origin.y as f32, ray.origin.z as f32];
        let inv = [(1.0 / ray.dir.x) as f32, (1.0 / ray.dir.y) as f32, (1.0 / ray.dir.z) as f32];
        Self { boxes: B::new(o, inv), tri: TriRay::new(ray) }
    }
}

/// The closest hit found so far: the exact hit, or a sure `f32` hit whose
/// exact hit is computed at the end.
#[derive(Clone, Copy)]
enum Best {
    None,
    /// Block and lane.
    Sure(u32, usize),
    Exact(Found),
}

/// The blocks of `parts`, in order, in one vector: each part copied into
/// its place in parallel (a sequential copy of a million triangles'
/// blocks, and the first touch of its pages, took a tenth of the build on
/// two threads).
#[allow(unsafe_code)]
fn concat(parts: &[Vec<Tri4>]) -> Vec<Tri4> {
    use rayon::prelude::*;
    let total = parts.iter().map(Vec::len).sum();
    let mut out: Vec<Tri4> = Vec::with_capacity(total);
    crate::huge_pages::advise(&mut out);
    let mut rest = &mut out.spare_capacity_mut()[..total];
    let mut places = Vec::with_capacity(parts.len());
    for part in parts {
        let (place, after) = rest.split_at_mut(part.len());
        places.push(place);
        rest = after;
    }
    places.into_par_iter().zip(parts).for_each(|(place, part)| {
        for (slot, block) in place.iter_mut().zip(part) {
            slot.write(*block);
        }
    });
    // SAFETY: the loop above wrote each of the first `total` slots (the
    // places split them exactly, each as long as its part), and `Tri4` is
    // `Copy`, so nothing is dropped twice.
    unsafe { out.set_len(total) };
    out
}

/// The first block of each leaf, in order: a leaf starts where the block
/// before it does not go on.
fn leaf_starts(tris: &[Tri4]) -> impl Iterator<Item = u32> + '_ {
    (0..tris.len() as u32).filter(|&b| b == 0 || !tris[b as usize - 1].more())
}

impl Accel {
    /// Builds the aggregate over every triangle of `meshes` (renumbered
    /// into leaf order, so a leaf's data lies together) and the objects
    /// `(index, world bounds)`, where `None` marks an unbounded one.
    /// Objects are put in leaves of their own: their tests cost more than
    /// a leaf's.
    #[must_use]
    pub fn new(meshes: &mut Meshes, objects: &[(u32, Option<Aabb>)], build: Build) -> Self {
        use rayon::prelude::*;
        let n_tri = meshes.triangles.len() as u32;
        let mut bounded = Vec::new();
        let mut unbounded = Vec::new();
        for &(i, b) in objects {
            match b {
                Some(b) => bounded.push((n_tri + i, b)),
                None => unbounded.push(i),
            }
        }
        let m = &*meshes;
        let prim = |i: usize| if i < n_tri as usize { (i as u32, m.triangle_bounds(i as u32)) } else { bounded[i - n_tri as usize] };
        let Some(mut binary) = build_binary(n_tri as usize + bounded.len(), prim, |id| id >= n_tri) else {
            return Self { unbounded, triangles: n_tri, build, ..Self::default() };
        };
        // Triangles (and their vertices) in leaf order; any left out of the
        // tree (empty boxes) after them.
        let mut order = Vec::with_capacity(n_tri as usize);
        let mut seen = vec![false; n_tri as usize];
        for id in &mut binary.order {
            if *id < n_tri {
                seen[*id as usize] = true;
                order.push(*id);
                *id = order.len() as u32 - 1;
            }
        }
        order.extend((0..n_tri).filter(|&t| !seen[t as usize]));
        // The mesh is renumbered (sequentially) while the tree is collapsed:
        // neither needs the other.
        let (mut nodes, ()) = rayon::join(|| node8::collapse(&binary.nodes), || meshes.reorder(&order));
        // The triangle leaves numbered in node order; their blocks are then
        // made in parallel, and each leaf's reference set to its first block.
        let mut leaves = Vec::new();
        for n in &mut nodes {
            for k in 0..WIDTH {
                if !n.used(k) || n.child[k] & LEAF == 0 {
                    continue;
                }
                let leaf = &binary.nodes[(n.child[k] & INDEX) as usize];
                let ids = &binary.order[leaf.offset as usize..(leaf.offset + leaf.count) as usize];
                // The build gives an object a leaf of its own.
                n.child[k] = if ids[0] >= n_tri {
                    assert_eq!(ids.len(), 1, "an object shares a leaf");
                    LEAF | OBJECT | (ids[0] - n_tri)
                } else {
                    leaves.push(ids);
                    LEAF | (leaves.len() as u32 - 1)
                };
            }
        }
        let meshes = &*meshes;
        let parts: Vec<Vec<Tri4>> = leaves
            .par_chunks(4096)
            .map(|chunk| {
                // Most leaves take one block.
                let mut part = Vec::with_capacity(chunk.len() + chunk.len() / 8);
                for ids in chunk {
                    let (b, n) = Tri4::leaf(meshes, ids);
                    part.extend_from_slice(&b[..n]);
                }
                part
            })
            .collect();
        let tris = concat(&parts);
        assert!(tris.len() <= INDEX as usize, "more leaf blocks than a child reference can name");
        let first: Vec<u32> = leaf_starts(&tris).collect();
        for n in &mut nodes {
            for k in 0..WIDTH {
                if n.used(k) && n.child[k] & (LEAF | OBJECT) == LEAF {
                    n.child[k] = LEAF | first[(n.child[k] & INDEX) as usize];
                }
            }
        }
        Self { nodes, tris, unbounded, triangles: n_tri, bounds: binary.nodes[0].bounds(), build }
    }

    /// Refits the aggregate to geometry that has moved but kept its
    /// topology: `meshes` holds the same triangles in the leaf order
    /// [`Accel::new`] gave them (only the corners have moved) and `objects`
    /// the same objects with their new world bounds. Every leaf's blocks
    /// are made again from the new corners, and every node's boxes from
    /// its children's, bottom up; the tree keeps its shape, so the same
    /// geometry gives the same aggregate, and tracing stays exact however
    /// far the geometry moves (only slower, as the boxes grow apart from
    /// what the build chose). Triangles the build left out (empty boxes)
    /// stay out. Returns `false`, leaving the aggregate as it was, where
    /// the tree cannot hold the new geometry: a different number of
    /// triangles, an object in the tree that has lost its bounds (or any
    /// object bounded where the build had nothing to bound),
    /// or a leaf whose triangles now need another number of blocks (its
    /// corners shared by value before and no longer, or the reverse); a new
    /// build is then needed.
    #[must_use]
    pub fn refit(&mut self, meshes: &Meshes, objects: &[(u32, Option<Aabb>)]) -> bool {
        use rayon::prelude::*;
        if meshes.triangles.len() != self.triangles as usize {
            return false;
        }
        if self.nodes.is_empty() {
            // Nothing was bounded, and nothing may be now.
            return objects.iter().all(|(_, b)| b.is_none());
        }
        let mut object_bounds = vec![None; objects.iter().map(|&(i, _)| i as usize + 1).max().unwrap_or(0)];
        for &(i, b) in objects {
            object_bounds[i as usize] = b.map(item_box);
        }
        // Each leaf's blocks made again in a copy (so that a refusal leaves
        // the aggregate as it was), in parallel, and its bounds kept.
        let mut tris = self.tris.clone();
        let leaves: Vec<Option<Aabb>> = tris
            .par_chunk_by_mut(|block, _| block.more())
            .map(|blocks| {
                let (mut ids, mut len) = ([0u32; tri4::LANES], 0);
                for b in &*blocks {
                    for l in 0..b.used().count_ones() as usize {
                        ids[len] = b.id(l);
                        len += 1;
                    }
                }
                let (made, n) = Tri4::leaf(meshes, &ids[..len]);
                (n == blocks.len()).then(|| {
                    blocks.copy_from_slice(&made[..n]);
                    ids[..len].iter().fold(Aabb::EMPTY, |a, &t| a.union(&item_box(meshes.triangle_bounds(t))))
                })
            })
            .collect();
        let Some(leaves) = leaves.into_iter().collect::<Option<Vec<_>>>() else { return false };
        // A leaf's bounds by its first block.
        let mut leaf_bounds = vec![Aabb::EMPTY; tris.len()];
        for (first, b) in leaf_starts(&tris).zip(leaves) {
            leaf_bounds[first as usize] = b;
        }
        // The child boxes of every node, from the last: a node's interior
        // children come after it.
        let child_box = |c: u32, node_bounds: &[Aabb]| -> Option<Aabb> {
            if c & LEAF == 0 {
                Some(node_bounds[c as usize])
            } else if c & OBJECT != 0 {
                object_bounds.get((c & INDEX) as usize).copied().flatten()
            } else {
                Some(leaf_bounds[(c & INDEX) as usize])
            }
        };
        let mut node_bounds = vec![Aabb::EMPTY; self.nodes.len()];
        for i in (0..self.nodes.len()).rev() {
            let n = &self.nodes[i];
            let mut joint = Aabb::EMPTY;
            for k in (0..WIDTH).filter(|&k| n.used(k)) {
                debug_assert!(n.child[k] & LEAF != 0 || n.child[k] as usize > i, "an interior child before its node");
                let Some(b) = child_box(n.child[k], &node_bounds) else { return false };
                joint = joint.union(&b);
            }
            node_bounds[i] = joint;
        }
        // The nodes quantised again, in parallel.
        let nodes: Vec<Node8> = self
            .nodes
            .par_iter()
            .map(|n| {
                let mut children = [(Aabb::EMPTY, LEAF); WIDTH];
                let mut used = 0;
                for k in (0..WIDTH).filter(|&k| n.used(k)) {
                    children[used] = (child_box(n.child[k], &node_bounds).expect("checked above"), n.child[k]);
                    used += 1;
                }
                Node8::new(&children[..used])
            })
            .collect();
        self.tris = tris;
        self.nodes = nodes;
        self.bounds = node_bounds[0];
        true
    }

    /// The bounds of everything bounded.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bytes held by nodes and leaf blocks.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node8>() + self.tris.len() * std::mem::size_of::<Tri4>() + self.unbounded.len() * 4
    }

    /// The number of 8-wide nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The number of four-triangle leaf blocks.
    #[must_use]
    pub fn block_count(&self) -> usize {
        self.tris.len()
    }

    /// The surface-area heuristic's expected work per ray that enters the
    /// root's box: 8-wide node visits and leaf tests (four-triangle blocks
    /// or objects), and the mean children per node.
    #[must_use]
    pub fn expected_work(&self) -> (f64, f64, f64) {
        let root = f64::from(self.bounds.half_area()).max(f64::MIN_POSITIVE);
        let (mut nodes, mut leaves, mut used) = (1.0, 0.0, 0usize);
        for n in &self.nodes {
            for k in (0..WIDTH).filter(|&k| n.used(k)) {
                used += 1;
                let p = f64::from(n.slot_bounds(k).half_area()) / root;
                if n.child[k] & LEAF == 0 { nodes += p } else { leaves += p }
            }
        }
        (nodes, leaves, used as f64 / self.nodes.len().max(1) as f64)
    }

    /// The SIMD build the queries run.
    #[must_use]
    pub fn simd(&self) -> Build {
        self.build
    }

    /// The same aggregate, queried with another SIMD build.
    #[must_use]
    pub fn with_simd(mut self, build: Build) -> Self {
        self.build = build;
        self
    }

    /// The corners of the triangle at `at` (a [`Found::Triangle`]'s), read
    /// from the leaf block its test has just brought into cache: exactly
    /// the mesh's, without its index and vertex arrays.
    #[inline]
    #[must_use]
    pub fn corners(&self, at: Slot) -> [crate::math::Vec3; 3] {
        self.tris[(at.0 >> 2) as usize].corners((at.0 & 3) as usize)
    }

    /// The nearest hit with `t_min < t < t_max`. `object(i, t_max)` tests
    /// object `i` and returns its hit distance below `t_max`; it is called
    /// only with a bound below every hit found so far, so its last answer
    /// is the nearest object hit.
    #[inline]
    #[allow(unsafe_code)]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64, object: impl FnMut(u32, f64) -> Option<f64>) -> Option<Found> {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: the AVX2 build is chosen only where the processor has AVX2 and FMA.
            return unsafe { self.closest_avx2(ray, t_min, t_max, object) };
        }
        self.closest_in::<BoxRay>(ray, t_min, t_max, object)
    }

    /// [`Self::closest`] compiled for AVX2 and FMA: a function of its own
    /// (not a closure in [`Build::run`], which LLVM left out of line), so
    /// that the traversal, its box test and the caller's `object` test
    /// are all inlined into it.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn closest_avx2(&self, ray: &Ray, t_min: f64, t_max: f64, object: impl FnMut(u32, f64) -> Option<f64>) -> Option<Found> {
        self.closest_in::<node8::BoxRayAvx2>(ray, t_min, t_max, object)
    }

    /// Whether anything lies along `ray` with `t_min < t < t_max`, and the
    /// first primitive found. `object(i, t_max)` tests object `i`.
    #[inline]
    #[allow(unsafe_code)]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64, object: impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: as in `closest`.
            return unsafe { self.any_avx2(ray, t_min, t_max, object) };
        }
        self.any_in::<BoxRay>(ray, t_min, t_max, object)
    }

    /// [`Self::any`] compiled for AVX2 and FMA (as [`Self::closest_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn any_avx2(&self, ray: &Ray, t_min: f64, t_max: f64, object: impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        self.any_in::<node8::BoxRayAvx2>(ray, t_min, t_max, object)
    }

    #[inline(always)]
    fn closest_in<B: BoxTest>(&self, ray: &Ray, t_min: f64, t_max: f64, mut object: impl FnMut(u32, f64) -> Option<f64>) -> Option<Found> {
        let r = Prepared::<B>::new(ray);
        let near = self.traverse_closest(&r, t_min, t_max, &mut object, false);
        let found = self.finish(near, &r.tri, t_max, || self.traverse_closest(&r, t_min, t_max, &mut object, true));
        self.unbounded_closest(found, ray.from, t_max, &mut object)
    }

    /// The exact hit of a query's nearest, re-tracing exactly (`retrace`)
    /// in the case the error bounds rule out: a sure hit the exact test
    /// misses.
    #[inline(always)]
    fn finish(&self, near: Nearest, tri: &TriRay<'_>, t_max: f64, retrace: impl FnOnce() -> Nearest) -> Option<Found> {
        match near.best {
            Best::None => None,
            Best::Exact(f) => Some(f),
            Best::Sure(b, l) => match self.tris[b as usize].exact(l, tri, near.t_min, t_max) {
                Some(h) => Some(Found::Triangle(self.tris[b as usize].id(l), h, Slot::new(b, l))),
                None => match retrace().best {
                    Best::Exact(f) => Some(f),
                    _ => None,
                },
            },
        }
    }

    /// `found`, or a nearer hit on an unbounded object other than `from`.
    #[inline(always)]
    fn unbounded_closest(&self, mut found: Option<Found>, from: PrimKey, t_max: f64, object: &mut impl FnMut(u32, f64) -> Option<f64>) -> Option<Found> {
        for &i in &self.unbounded {
            if PrimKey::object(i) == from {
                continue;
            }
            if let Some(t) = object(i, found.map_or(t_max, |f| f.t())) {
                found = Some(Found::Object(i, t));
            }
        }
        found
    }

    /// The tree part of a closest-hit query; `exact` sends every lane the
    /// `f32` test does not rule out to the exact test.
    #[inline(always)]
    fn traverse_closest<B: BoxTest>(&self, r: &Prepared<'_, B>, t_min: f64, t_max: f64, object: &mut impl FnMut(u32, f64) -> Option<f64>, exact: bool) -> Nearest {
        let mut near = Nearest::new(t_min, t_max);
        if !self.nodes.is_empty() {
            self.walk_closest(0, r, &mut near, object, exact);
        }
        near
    }

    /// The subtree of `root` searched for a hit nearer than `near`'s, which
    /// it keeps.
    #[inline(always)]
    fn walk_closest<B: BoxTest>(&self, root: u32, r: &Prepared<'_, B>, near: &mut Nearest, object: &mut impl FnMut(u32, f64) -> Option<f64>, exact: bool) {
        let mut stack = Stack::<(u32, f32), STACK>::new();
        let mut node = root;
        loop {
            let n = &self.nodes[node as usize];
            let (mask, enter) = r.boxes.enter(n, near.lo, near.prune);
            self.prefetch_children(n, mask);
            // Leaves first, nearest first, each only while it is within reach.
            let leaves = mask & n.leaf_mask();
            let mut inner = mask & !leaves;
            if leaves != 0 {
                let prune = near.prune;
                let mut order = [(0u32, 0f32); WIDTH];
                let count = sorted::<B>(leaves, &enter, &mut order);
                for &(k, t) in &order[..count] {
                    if t > near.prune {
                        break;
                    }
                    near.leaf::<B::Leaf>(self, n.child[k as usize], &r.tri, object, exact);
                }
                // A hit may have brought some interior children out of reach.
                if near.prune < prune {
                    inner &= B::within(&enter, near.prune);
                }
            }
            // Then the interior children: the nearest next, the others
            // deferred far to near.
            if inner != 0 && inner & (inner - 1) == 0 {
                node = n.child[inner.trailing_zeros() as usize];
                continue;
            }
            let floor = stack.len();
            while inner != 0 {
                let k = inner.trailing_zeros() as usize;
                inner &= inner - 1;
                stack.insert(floor, (n.child[k], B::dist(&enter, k)), |lower, upper| lower.1 >= upper.1);
            }
            // Pop the nearest deferred node still within reach.
            loop {
                let Some((c, t)) = stack.pop() else { return };
                if t <= near.prune {
                    node = c;
                    break;
                }
            }
        }
    }

    #[inline(always)]
    fn any_in<B: BoxTest>(&self, ray: &Ray, t_min: f64, t_max: f64, mut object: impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        let r = Prepared::<B>::new(ray);
        self.traverse_any(&r, t_min, t_max, &mut object).or_else(|| self.unbounded_any(ray.from, t_max, &mut object))
    }

    /// The first unbounded object other than `from` along a ray, if any.
    #[inline(always)]
    fn unbounded_any(&self, from: PrimKey, t_max: f64, object: &mut impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        self.unbounded.iter().find(|&&i| PrimKey::object(i) != from && object(i, t_max)).map(|&i| Prim::Object(i))
    }

    #[inline(always)]
    fn traverse_any<B: BoxTest>(&self, r: &Prepared<'_, B>, t_min: f64, t_max: f64, object: &mut impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        if self.nodes.is_empty() {
            return None;
        }
        self.walk_any(0, r, (t_min, t_max), (below(t_min), reach(t_max)), object)
    }

    /// The first hit found in the subtree of `root` (ranges as in
    /// [`Self::leaf_any`]).
    #[inline(always)]
    fn walk_any<B: BoxTest>(&self, root: u32, r: &Prepared<'_, B>, (t_min, t_max): (f64, f64), (lo, hi): (f32, f32), object: &mut impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        let mut stack = Stack::<u32, STACK>::new();
        let mut node = root;
        loop {
            let n = &self.nodes[node as usize];
            let (mask, _) = r.boxes.enter(n, lo, hi);
            self.prefetch_children(n, mask);
            let leaves = mask & n.leaf_mask();
            let mut m = leaves;
            while m != 0 {
                let c = n.child[m.trailing_zeros() as usize];
                m &= m - 1;
                if let Some(p) = self.leaf_any::<B::Leaf>(c, &r.tri, (t_min, t_max), (lo, hi), object) {
                    return Some(p);
                }
            }
            let mut inner = mask & !leaves;
            while inner != 0 {
                stack.push(n.child[inner.trailing_zeros() as usize]);
                inner &= inner - 1;
            }
            node = stack.pop()?;
        }
    }

    /// The first hit in leaf `c` of a ray in `(t_min, t_max)`, if any;
    /// `(lo, hi)` is that range in `f32`, rounded outward.
    #[inline(always)]
    fn leaf_any<G: Gather>(&self, c: u32, r: &TriRay<'_>, (t_min, t_max): (f64, f64), (lo, hi): (f32, f32), object: &mut impl FnMut(u32, f64) -> bool) -> Option<Prim> {
        if c & OBJECT != 0 {
            let i = c & INDEX;
            return (PrimKey::object(i) != r.from() && object(i, t_max)).then_some(Prim::Object(i));
        }
        let mut at = (c & INDEX) as usize;
        loop {
            let b = &self.tris[at];
            let v = tri4::test::<G>(b, r, lo, hi);
            if v.sure != 0 {
                return Some(Prim::Triangle(b.id(v.sure.trailing_zeros() as usize)));
            }
            let mut doubt = v.doubt;
            while doubt != 0 {
                let l = doubt.trailing_zeros() as usize;
                doubt &= doubt - 1;
                if b.exact(l, r, t_min, t_max).is_some() {
                    return Some(Prim::Triangle(b.id(l)));
                }
            }
            if !b.more() {
                return None;
            }
            at += 1;
        }
    }
}

/// A closest-hit query's state: the nearest hit so far, its distance (exact,
/// or the `f32` estimate of a sure hit), and an upper bound on its exact
/// distance for pruning boxes.
#[derive(Clone, Copy)]
struct Nearest {
    best: Best,
    best_t: f64,
    prune: f32,
    t_min: f64,
    lo: f32,
}

impl Nearest {
    #[inline(always)]
    fn new(t_min: f64, t_max: f64) -> Self {
        Self { best: Best::None, best_t: t_max, prune: reach(t_max), t_min, lo: below(t_min) }
    }

    /// Tests leaf `c`; `exact` sends every lane the `f32` test does not rule
    /// out to the exact test.
    #[inline(always)]
    fn leaf<G: Gather>(&mut self, accel: &Accel, c: u32, r: &TriRay<'_>, object: &mut impl FnMut(u32, f64) -> Option<f64>, exact: bool) {
        if c & OBJECT != 0 {
            let i = c & INDEX;
            if PrimKey::object(i) == r.from() {
                return;
            }
            if let Some(t) = object(i, self.best_t) {
                self.best_t = t;
                self.prune = self.prune.min(reach(t));
                self.best = Best::Exact(Found::Object(i, t));
            }
            return;
        }
        let mut block = c & INDEX;
        loop {
            let b = &accel.tris[block as usize];
            let v = tri4::test::<G>(b, r, self.lo, self.prune);
            let (mut sure, mut doubt) = if exact { (0, v.sure | v.doubt) } else { (v.sure, v.doubt) };
            while sure != 0 {
                let l = sure.trailing_zeros() as usize;
                sure &= sure - 1;
                if f64::from(v.t[l]) < self.best_t {
                    self.best_t = f64::from(v.t[l]);
                    self.prune = self.prune.min(v.t_hi[l]);
                    self.best = Best::Sure(block, l);
                }
            }
            while doubt != 0 {
                let l = doubt.trailing_zeros() as usize;
                doubt &= doubt - 1;
                if let Some(h) = b.exact(l, r, self.t_min, self.best_t) {
                    self.best_t = h.t;
                    self.prune = self.prune.min(reach(h.t));
                    self.best = Best::Exact(Found::Triangle(b.id(l), h, Slot::new(block, l)));
                }
            }
            if !b.more() {
                return;
            }
            block += 1;
        }
    }
}

/// The children in `mask` by entry distance, nearest first, into `out`;
/// returns how many.
#[inline(always)]
fn sorted<B: BoxTest>(mut mask: u32, enter: &B::Dist, out: &mut [(u32, f32); WIDTH]) -> usize {
    let mut n = 0;
    while mask != 0 {
        let k = mask.trailing_zeros();
        mask &= mask - 1;
        let e = (k, B::dist(enter, k as usize));
        let mut j = n;
        while j > 0 && out[j - 1].1 > e.1 {
            out[j] = out[j - 1];
            j -= 1;
        }
        out[j] = e;
        n += 1;
    }
    n
}

const _: () = assert!(WIDTH == 8);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Sphere, TriangleMesh};
    use crate::math::Vec3;

    /// A deterministic number in [0, 1).
    fn rnd(i: u64) -> f64 {
        (crate::sampling::mix64(i) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Random triangles (some tiny, some large) and spheres in a 10 m cube.
    fn soup(n_tri: usize, n_sph: usize) -> (Meshes, Vec<Sphere>) {
        let mut mesh = TriangleMesh::default();
        for t in 0..n_tri as u64 {
            let c = Vec3::new(rnd(t * 16), rnd(t * 16 + 1), rnd(t * 16 + 2)) * 10.0;
            let size = if t % 7 == 0 { 3.0 } else { 0.3 * rnd(t * 16 + 3) + 1e-4 };
            for k in 0..3 {
                let p = c + (Vec3::new(rnd(t * 16 + 4 + k), rnd(t * 16 + 8 + k), rnd(t * 16 + 12 + k)) - 0.5) * size;
                mesh.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            }
            let b = 3 * t as u32;
            mesh.triangles.push([b, b + 1, b + 2]);
        }
        // Twelve copies of one triangle: centroids that coincide.
        for _ in 0..12 {
            mesh.triangles.push([0, 1, 2]);
        }
        let mut meshes = Meshes::default();
        meshes.add(&mesh, 0).unwrap();
        // The last two spheres share a centre.
        let spheres = (0..n_sph as u64)
            .map(|s| Sphere { center: Vec3::new(rnd(s.min(n_sph as u64 - 2) * 5 + 900), rnd(s.min(n_sph as u64 - 2) * 5 + 901), rnd(s.min(n_sph as u64 - 2) * 5 + 902)) * 10.0, radius: 0.1 + 0.5 * rnd(s * 5 + 903) })
            .collect();
        (meshes, spheres)
    }

    fn ray(i: u64) -> Ray {
        let o = Vec3::new(rnd(i * 7 + 5000), rnd(i * 7 + 5001), rnd(i * 7 + 5002)) * 14.0 - 2.0;
        let target = Vec3::new(rnd(i * 7 + 5003), rnd(i * 7 + 5004), rnd(i * 7 + 5005)) * 10.0;
        Ray::new(o, (target - o).normalize())
    }

    #[test]
    fn the_collapse_keeps_every_leaf_once_and_fills_its_nodes() {
        let (mut meshes, _) = soup(20_000, 0);
        let accel = Accel::new(&mut meshes, &[], Build::PORTABLE);
        // Each leaf's first block is one node's child, once; the blocks it
        // goes on in are no node's.
        let mut seen = vec![0u32; accel.tris.len()];
        for n in &accel.nodes {
            for k in (0..WIDTH).filter(|&k| n.used(k) && n.child[k] & LEAF != 0) {
                seen[(n.child[k] & INDEX) as usize] += 1;
            }
        }
        for (b, &c) in seen.iter().enumerate() {
            let goes_on = b > 0 && accel.tris[b - 1].more();
            assert_eq!(c, u32::from(!goes_on), "block {b}");
        }
        // Each node's leaf mask is its references' kinds.
        for n in &accel.nodes {
            let kinds = (0..WIDTH).fold(0, |m, k| m | (n.child[k] >> 31) << k);
            assert_eq!(n.leaf_mask(), kinds);
        }
        // The soup's triangles share no corners, so some leaves take two blocks.
        assert!(accel.tris.iter().any(Tri4::more));
        // A subtree whose leaves fit in the free slots is opened rather than
        // made a node of its own: most nodes are close to full.
        let (_, _, fill) = accel.expected_work();
        assert!(fill > 5.0, "{fill} children a node");
    }

    /// Every build of the aggregate agrees with testing every primitive.
    #[test]
    fn single_rays_match_brute_force() {
        let (meshes, spheres) = soup(3000, 40);
        // Object 0 owns the mesh; spheres are objects 1.., and object 41 is a plane (unbounded).
        let mut objects: Vec<(u32, Option<Aabb>)> = spheres.iter().enumerate().map(|(i, s)| (i as u32 + 1, crate::geometry::Shape::Sphere(*s).bounds(None))).collect();
        objects.push((41, None));
        let plane = crate::geometry::Plane { point: Vec3::new(0.0, -1.0, 0.0), normal: Vec3::Y };
        let shape = |i: u32, r: &Ray, t0: f64, t1: f64| if i == 41 { plane.intersect(r, t0, t1).map(|h| h.t) } else { spheres[i as usize - 1].intersect(r, t0, t1).map(|h| h.t) };
        let mut left = [0; 2];
        for build in [Build::PORTABLE, Build::best()] {
            // `m`: the triangles renumbered into the aggregate's leaf order.
            let mut m = meshes.clone();
            let accel = Accel::new(&mut m, &objects, build);
            for i in 0..4000 {
                let r = ray(i);
                let t_max = if i % 3 == 0 { 8.0 } else { f64::INFINITY };
                let frame = crate::geometry::RayFrame::new(&r);
                let mut brute = (0..m.triangles.len() as u32).filter_map(|t| { let [a, b, c] = m.corners(t); frame.intersect(a, b, c, 0.0, t_max).map(|h| (h.t, Prim::Triangle(t))) }).fold((t_max, None), |acc, (t, p)| if t < acc.0 { (t, Some(p)) } else { acc });
                for o in 1..=41 {
                    if let Some(t) = shape(o, &r, 0.0, brute.0) {
                        brute = (t, Some(Prim::Object(o)));
                    }
                }
                let got = accel.closest(&r, 0.0, t_max, |o, t| shape(o, &r, 0.0, t));
                // The same distance; the same primitive unless copies tie.
                assert_eq!(got.is_some(), brute.1.is_some(), "ray {i} ({build:?}): {got:?}, brute force {brute:?}");
                if let Some(f) = got {
                    assert_eq!(f.t(), brute.0, "ray {i} ({build:?}): {got:?}, brute force {brute:?}");
                    if let Found::Triangle(t, h, at) = f {
                        assert_eq!(accel.corners(at), m.corners(t), "ray {i}: triangle {t}'s corners");
                        let [a, b, c] = m.corners(t);
                        assert_eq!(frame.intersect(a, b, c, 0.0, t_max), Some(h), "ray {i}: triangle {t}'s own hit");
                    }
                }
                let any = accel.any(&r, 0.0, t_max, |o, t| shape(o, &r, 0.0, t).is_some());
                assert_eq!(any.is_some(), brute.1.is_some(), "ray {i} ({build:?}): any-hit {any:?}, brute force {brute:?}");
                // The same ray leaving the primitive it hit: the next one.
                let Some(p) = brute.1 else { continue };
                let r = r.leaving(p.key());
                let mut next = (0..m.triangles.len() as u32).filter(|&t| Prim::Triangle(t) != p).filter_map(|t| { let [a, b, c] = m.corners(t); frame.intersect(a, b, c, 0.0, t_max).map(|h| (h.t, Some(Prim::Triangle(t)))) }).fold((t_max, None), |acc, h| if h.0 < acc.0 { h } else { acc });
                for o in (1..=41).filter(|&o| Prim::Object(o) != p) {
                    if let Some(t) = shape(o, &r, 0.0, next.0) {
                        next = (t, Some(Prim::Object(o)));
                    }
                }
                let got = accel.closest(&r, 0.0, t_max, |o, t| shape(o, &r, 0.0, t));
                assert_eq!(got.map(|f| f.t()), next.1.map(|_| next.0), "ray {i} ({build:?}) leaving {p:?}: {got:?}, brute force {next:?}");
                // Just past the primitive left, nothing else in between.
                let any = accel.any(&r, 0.0, brute.0 * (1.0 + 1e-9), |o, t| shape(o, &r, 0.0, t).is_some());
                assert_eq!(any.is_some(), next.0 <= brute.0 * (1.0 + 1e-9), "ray {i} ({build:?}) leaving {p:?}: any-hit {any:?}, brute force {next:?}");
                left[usize::from(matches!(p, Prim::Object(_)))] += 1;
            }
        }
        assert!(left[0] > 500 && left[1] > 100, "rays left triangles and objects: {left:?}");
    }

    /// Packets (with partial masks) and streams give each ray exactly the
    /// single-ray answer, on coherent bundles and on scattered rays.
    #[test]
    fn packets_and_streams_match_single_rays() {
        let (mut m, spheres) = soup(3000, 40);
        let mut objects: Vec<(u32, Option<Aabb>)> = spheres.iter().enumerate().map(|(i, s)| (i as u32 + 1, crate::geometry::Shape::Sphere(*s).bounds(None))).collect();
        objects.push((41, None));
        let plane = crate::geometry::Plane { point: Vec3::new(0.0, -1.0, 0.0), normal: Vec3::Y };
        let shape = |i: u32, r: &Ray, t1: f64| if i == 41 { plane.intersect(r, 0.0, t1).map(|h| h.t) } else { spheres[i as usize - 1].intersect(r, 0.0, t1).map(|h| h.t) };
        let accel0 = Accel::new(&mut m, &objects, Build::PORTABLE);
        // Bundles of eight from one origin within a few degrees, then scattered rays.
        let mut rays: Vec<Ray> = Vec::new();
        for b in 0..300u64 {
            let base = ray(b);
            for j in 0..8 {
                let jitter = Vec3::new(rnd(b * 64 + j * 3), rnd(b * 64 + j * 3 + 1), rnd(b * 64 + j * 3 + 2)) - 0.5;
                rays.push(Ray::new(base.origin, (base.dir + jitter * 0.05).normalize()));
            }
        }
        rays.extend((0..1000).map(|i| ray(i + 10_000)));
        // Every third ray leaves the primitive it would hit first.
        for (i, r) in rays.iter_mut().enumerate().filter(|(i, _)| i % 3 == 1) {
            let prim = match accel0.closest(r, 0.0, 9.0, |o, t| shape(o, r, t)) {
                Some(Found::Triangle(t, ..)) => Prim::Triangle(t),
                Some(Found::Object(o, _)) => Prim::Object(o),
                None => Prim::Triangle(i as u32),
            };
            *r = r.leaving(prim.key());
        }
        for build in [Build::PORTABLE, Build::best()] {
            let accel = accel0.clone().with_simd(build);
            let single: Vec<Option<Found>> = rays.iter().map(|r| accel.closest(r, 0.0, 9.0, |o, t| shape(o, r, t))).collect();
            let single_any: Vec<bool> = rays.iter().map(|r| accel.any(r, 0.0, 9.0, |o, t| shape(o, r, t).is_some()).is_some()).collect();
            let same = |a: &Option<Found>, b: &Option<Found>| a.map(|f| f.t()) == b.map(|f| f.t());
            for (g, chunk) in rays.chunks_exact(8).enumerate() {
                let p: &[Ray; 8] = chunk.try_into().unwrap();
                let active = if g % 3 == 0 { 0b1011_0110 } else { 0xff };
                let t_max = [9.0; 8];
                let got = accel.closest8(p, active, 0.0, &t_max, |j, o, t| shape(o, &p[j], t));
                let any = accel.any8(p, active, 0.0, &t_max, |j, o, t| shape(o, &p[j], t).is_some());
                for j in 0..8 {
                    let i = g * 8 + j;
                    if active & (1 << j) == 0 {
                        assert!(got[j].is_none() && any[j].is_none(), "inactive lane {j} of packet {g} answered");
                        continue;
                    }
                    assert!(same(&got[j], &single[i]), "ray {i} ({build:?}): packet {:?}, single {:?}", got[j], single[i]);
                    assert_eq!(any[j].is_some(), single_any[i], "ray {i} ({build:?}): packet any-hit");
                }
            }
            // Streams: exactly the single-ray answers (the same primitive and
            // hit record, the same first primitive for any-hit), each ray
            // with a bound of its own, over lengths below, at and past the
            // traversals a stream keeps in flight.
            let bound = |i: usize| if i.is_multiple_of(5) { 0.5 + 8.0 * rnd(i as u64 + 77) } else { 9.0 };
            let single_to: Vec<Option<Found>> = rays.iter().enumerate().map(|(i, r)| accel.closest(r, 0.0, bound(i), |o, t| shape(o, r, t))).collect();
            let single_first: Vec<Option<Prim>> = rays.iter().enumerate().map(|(i, r)| accel.any(r, 0.0, bound(i), |o, t| shape(o, r, t).is_some())).collect();
            for (len, how) in [1, 5, stream::INTERLEAVE, 3 * stream::INTERLEAVE + 1, rays.len()].into_iter().flat_map(|n| [(n, Traversal::Interleaved), (n, Traversal::OneByOne)]) {
                let part = &rays[..len];
                let t_max: Vec<f64> = (0..len).map(bound).collect();
                let mut got = vec![None; len];
                accel.closest_stream(part, 0.0, &t_max, how, |r, o, t| shape(o, &part[r], t), &mut got);
                for (i, (a, b)) in got.iter().zip(&single_to).enumerate() {
                    assert_eq!(a, b, "{build:?}: stream closest-hit ({how:?}), {len} rays, ray {i}");
                }
                let mut first = vec![None; len];
                accel.any_stream(part, 0.0, &t_max, how, |r, o, t| shape(o, &part[r], t).is_some(), &mut first);
                for (i, (a, b)) in first.iter().zip(&single_first).enumerate() {
                    assert_eq!(a, b, "{build:?}: stream any-hit ({how:?}), {len} rays, ray {i}");
                }
            }
            assert!(single_to.iter().zip(&single).filter(|(a, b)| a.is_none() && b.is_some()).count() > 50, "some bounds cut hits off");
            assert!(single.iter().filter(|f| f.is_some()).count() > 1000, "the rays hit things");
        }
    }

    /// The closest and any hit of `r` against every triangle of `m`, by brute force.
    fn brute(m: &Meshes, r: &Ray) -> Option<f64> {
        let frame = crate::geometry::RayFrame::new(r);
        (0..m.triangles.len() as u32)
            .filter_map(|t| {
                let [a, b, c] = m.corners(t);
                frame.intersect(a, b, c, 0.0, f64::INFINITY).map(|h| h.t)
            })
            .reduce(f64::min)
    }

    /// Checks `rays` against brute force on `mesh`, with both SIMD builds.
    fn agrees(mesh: &TriangleMesh, rays: &[Ray], what: &str) -> usize {
        let mut m = Meshes::default();
        m.add(mesh, 0).unwrap();
        let accel = Accel::new(&mut m, &[], Build::PORTABLE);
        let mut hits = 0;
        for build in [Build::PORTABLE, Build::best()] {
            let accel = accel.clone().with_simd(build);
            for (i, r) in rays.iter().enumerate() {
                let want = brute(&m, r);
                let got = accel.closest(r, 0.0, f64::INFINITY, |_, _| None).map(|f| f.t());
                assert_eq!(got, want, "{what}, ray {i} ({build:?})");
                assert_eq!(accel.any(r, 0.0, f64::INFINITY, |_, _| false).is_some(), want.is_some(), "{what}, ray {i} ({build:?}): any-hit");
                hits += usize::from(want.is_some());
            }
        }
        hits
    }

    /// A refit to the same geometry gives the same aggregate; to moved
    /// geometry, the hits of testing every primitive where it now is; and
    /// where a leaf's blocks no longer fit, it is refused and changes
    /// nothing.
    #[test]
    fn a_refit_follows_moved_geometry_exactly() {
        let (meshes, spheres) = soup(3000, 12);
        let objects: Vec<(u32, Option<Aabb>)> = spheres.iter().enumerate().map(|(i, s)| (i as u32 + 1, crate::geometry::Shape::Sphere(*s).bounds(None))).collect();
        let mut m = meshes.clone();
        let built = Accel::new(&mut m, &objects, Build::best());
        let mut same = built.clone();
        assert!(same.refit(&m, &objects));
        assert_eq!(same, built, "a refit to unmoved geometry");
        // Every corner moved (a smooth warp, up to 0.4 m), every sphere shifted.
        let mut moved = m.clone();
        for p in &mut moved.positions {
            let [x, y, z] = p.map(f64::from);
            *p = [(x + 0.4 * (0.7 * y).sin()) as f32, (y + 0.3 * (0.5 * z).cos()) as f32, (z + 0.2 * x.sin()) as f32];
        }
        let spheres: Vec<_> = spheres.iter().map(|s| crate::geometry::Sphere { center: s.center + Vec3::new(0.5, -0.3, 0.2), radius: s.radius }).collect();
        let objects: Vec<(u32, Option<Aabb>)> = spheres.iter().enumerate().map(|(i, s)| (i as u32 + 1, crate::geometry::Shape::Sphere(*s).bounds(None))).collect();
        let mut accel = built.clone();
        assert!(accel.refit(&moved, &objects));
        assert_ne!(accel, built);
        let shape = |i: u32, r: &Ray, t0: f64, t1: f64| spheres[i as usize - 1].intersect(r, t0, t1).map(|h| h.t);
        let mut hits = 0;
        for build in [Build::PORTABLE, Build::best()] {
            let accel = accel.clone().with_simd(build);
            for i in 0..3000 {
                let r = ray(i);
                let frame = crate::geometry::RayFrame::new(&r);
                let mut want = (0..moved.triangles.len() as u32).filter_map(|t| { let [a, b, c] = moved.corners(t); frame.intersect(a, b, c, 0.0, f64::INFINITY).map(|h| h.t) }).fold(f64::INFINITY, f64::min);
                for o in 1..=spheres.len() as u32 {
                    want = shape(o, &r, 0.0, want).unwrap_or(want);
                }
                let got = accel.closest(&r, 0.0, f64::INFINITY, |o, t| shape(o, &r, 0.0, t)).map(|f| f.t());
                assert_eq!(got, want.is_finite().then_some(want), "ray {i} ({build:?}) after the refit");
                assert_eq!(accel.any(&r, 0.0, f64::INFINITY, |o, t| shape(o, &r, 0.0, t).is_some()).is_some(), want.is_finite(), "ray {i} ({build:?}): any-hit");
                hits += usize::from(want.is_finite());
            }
        }
        assert!(hits > 1000, "{hits} hits: too few to mean anything");
        // Refused, and nothing changed: a sphere without bounds, a
        // triangle fewer, and a leaf whose corners no longer fit one block.
        let mut refused = accel.clone();
        let mut unbounded = objects.clone();
        unbounded[3].1 = None;
        assert!(!refused.refit(&moved, &unbounded));
        let mut fewer = moved.clone();
        fewer.triangles.pop();
        assert!(!refused.refit(&fewer, &objects));
        assert_eq!(refused, accel);
        // Four copies of one triangle, each with vertices of its own: one
        // leaf, whose three distinct corners take one block. Shifted
        // together they still do; pulled apart (twelve corners) they need
        // two blocks, and the refit is refused.
        let copies = TriangleMesh {
            positions: (0..12).map(|v| [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]][v % 3]).collect(),
            triangles: (0..4).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect(),
            ..Default::default()
        };
        let mut cm = Meshes::default();
        cm.add(&copies, 0).unwrap();
        let one = Accel::new(&mut cm, &[], Build::best());
        assert_eq!(one.block_count(), 1);
        let mut shifted = cm.clone();
        shifted.positions.iter_mut().for_each(|p| p[2] += 0.5);
        let mut fit = one.clone();
        assert!(fit.refit(&shifted, &[]));
        assert!((0.4999..=0.5).contains(&fit.bounds().min[2]), "the refit bounds {:?}", fit.bounds());
        let mut apart = cm.clone();
        apart.positions.iter_mut().enumerate().for_each(|(v, p)| p[2] += 0.01 * v as f32);
        let mut refused = one.clone();
        assert!(!refused.refit(&apart, &[]));
        assert_eq!(refused, one);
    }

    /// With no tree at all (only planes), streams still answer every ray
    /// as single rays do.
    #[test]
    fn streams_without_a_tree_test_the_unbounded_objects() {
        let plane = crate::geometry::Plane { point: Vec3::new(0.0, -1.0, 0.0), normal: Vec3::Y };
        let mut m = Meshes::default();
        let rays: Vec<Ray> = (0..100).map(|i| ray(i + 500)).collect();
        let t_max = vec![9.0; rays.len()];
        for build in [Build::PORTABLE, Build::best()] {
            let accel = Accel::new(&mut m, &[(7, None)], build);
            let shape = |r: &Ray, t1: f64| plane.intersect(r, 0.0, t1).map(|h| h.t);
            let single: Vec<Option<Found>> = rays.iter().map(|r| accel.closest(r, 0.0, 9.0, |_, t| shape(r, t))).collect();
            let mut got = vec![None; rays.len()];
            accel.closest_stream(&rays, 0.0, &t_max, Traversal::Interleaved, |i, _, t| shape(&rays[i], t), &mut got);
            assert_eq!(got, single, "{build:?}");
            let mut first = vec![None; rays.len()];
            accel.any_stream(&rays, 0.0, &t_max, Traversal::Interleaved, |i, _, t| shape(&rays[i], t).is_some(), &mut first);
            assert_eq!(first, single.iter().map(|f| f.map(|_| Prim::Object(7))).collect::<Vec<_>>(), "{build:?}");
            assert!(single.iter().filter(|f| f.is_some()).count() > 10, "some rays meet the plane");
        }
    }

    /// Degenerate meshes build and trace without missed hits: thousands of
    /// triangles at one point, a 100k-triangle strip, and the random soup
    /// scaled to huge and to tiny coordinates.
    #[test]
    fn degenerate_meshes_lose_no_hits() {
        // 5,000 triangles collapsed to one point, beside one real triangle.
        let mut point = TriangleMesh { positions: vec![[0.5, 0.5, 0.5]; 3], ..Default::default() };
        point.triangles = vec![[0, 1, 2]; 5000];
        point.positions.extend([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        point.triangles.push([3, 4, 5]);
        let rays: Vec<Ray> = (0..300).map(|i| Ray::new(Vec3::new(rnd(i) * 1.2 - 0.1, rnd(i + 999) * 1.2 - 0.1, 2.0), Vec3::new(0.0, 0.0, -1.0))).collect();
        assert!(agrees(&point, &rays, "triangles at one point") > 100);
        // A strip of 100,000 thin triangles along x, 1 mm wide, 100 m long.
        let mut strip = TriangleMesh::default();
        for k in 0..=50_000u32 {
            let x = k as f32 * 2e-3;
            strip.positions.extend([[x, 0.0, 0.0], [x, 1e-3, 0.0]]);
            if k > 0 {
                let b = 2 * (k - 1);
                strip.triangles.extend([[b, b + 2, b + 1], [b + 1, b + 2, b + 3]]);
            }
        }
        let rays: Vec<Ray> = (0..400).map(|i| Ray::new(Vec3::new(rnd(i + 5) * 100.0, rnd(i + 7) * 1.2e-3 - 1e-4, 1.0), Vec3::new(rnd(i + 11) * 0.2 - 0.1, 0.0, -1.0).normalize())).collect();
        assert!(agrees(&strip, &rays, "a 100k-triangle strip") > 300);
        // The soup far from the origin and at a micrometre scale.
        let (soup_m, _) = soup(2000, 2);
        for (scale, offset, what) in [(1.0f64, 1.0e6f64, "huge coordinates"), (1e-6, 0.0, "tiny coordinates")] {
            let mesh = TriangleMesh {
                positions: soup_m.positions.iter().map(|p| p.map(|c| (f64::from(c) * scale + offset) as f32)).collect(),
                triangles: soup_m.triangles.clone(),
                ..Default::default()
            };
            let rays: Vec<Ray> = (0..500).map(|i| { let r = ray(i); Ray::new(r.origin * scale + Vec3::splat(offset), r.dir) }).collect();
            assert!(agrees(&mesh, &rays, what) > 200, "{what}: too few hits to mean anything");
        }
    }

}
