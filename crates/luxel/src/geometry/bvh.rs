//! The bounding volume hierarchy: a tree of boxes over a scene's
//! primitives (triangles and analytic shapes), so a ray tests only the few
//! primitives near its path.
//!
//! - Build: binned surface-area heuristic (16 bins on the axis of largest
//!   centroid extent; each side's count rounded up to whole leaves, as
//!   Embree's `sahBlockSize`, so leaves come out full), leaves of at most
//!   [`MAX_LEAF`] primitives — or of
//!   one, for primitives whose test costs as much as a leaf's (analytic
//!   shapes, see [`Bvh::build_weighted`]); the two halves of large nodes are
//!   built in parallel (rayon).
//! - Layout: the binary tree is collapsed into 4-wide nodes ([`Node4`]:
//!   four children's boxes in structure-of-arrays form, two cache lines), so
//!   one traversal step tests four boxes with four-lane arithmetic. Boxes
//!   are `f32`, rounded outward.
//! - Queries: closest hit (nearer child first, shrinking `t_max`, leaves
//!   tested as soon as their box is hit) and any hit (stops at the first),
//!   both without allocation.
//!
//! The BVH knows nothing of what a primitive is: callers hand it a test
//! closure, which static dispatch inlines into the traversal loop.

use super::Aabb;
use crate::math::Ray;

/// The most primitives in a leaf.
pub const MAX_LEAF: usize = 4;
const BINS: usize = 16;
/// The deepest the binary tree may grow. Past depth 48 a node is
/// split at its median, which halves it, so no tree is deeper than this
/// whatever its primitives (`u32` ids, so at most 32 halvings), and a
/// traversal stack of 3 × `MAX_DEPTH` entries can never overflow.
pub const MAX_DEPTH: usize = MEDIAN_DEPTH + 32;
/// The depth from which the build stops looking for SAH splits.
const MEDIAN_DEPTH: usize = 48;
/// Traversal stack entries: a 4-wide node defers at most three children,
/// and a 4-wide node is never deeper than its binary node.
const STACK: usize = 3 * MAX_DEPTH;
/// Nodes larger than this build their children in parallel.
const PARALLEL_THRESHOLD: usize = 16 * 1024;

/// A node of the binary tree the build makes (then collapsed to [`Node4`]
/// here, to [`crate::accel`]'s 8-wide nodes there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Node {
    pub(crate) min: [f32; 3],
    /// Leaf: first primitive (a position in the build's order); interior:
    /// the second child (depth-first order; the first is the next node).
    pub(crate) offset: u32,
    pub(crate) max: [f32; 3],
    /// Leaf: primitive count (≥ 1); interior: 0.
    pub(crate) count: u32,
}

impl Node {
    /// The node's box.
    pub(crate) fn bounds(&self) -> Aabb {
        Aabb { min: self.min, max: self.max }
    }
}

/// The binary tree of a build: nodes depth-first, root first (the first
/// child of interior node `i` is `i + 1`, the second `offset`; slots no
/// node is reached through are unused), and the primitive ids in leaf
/// order.
pub(crate) struct Binary {
    pub(crate) nodes: Vec<Node>,
    pub(crate) order: Vec<u32>,
}

/// Builds the binary tree over the `n` primitives `prim(i)` (an id and a
/// box; empty boxes are left out), with the primitives for which
/// `alone(id)` holds in leaves of their own; `None` when nothing is left.
pub(crate) fn build_binary(n: usize, prim: impl Fn(usize) -> (u32, Aabb) + Sync, alone: impl Fn(u32) -> bool + Sync) -> Option<Binary> {
    use rayon::prelude::*;
    // An indexed map writes each item in place (a parallel filter would
    // collect pieces and copy them together); empty boxes, rare, are then
    // taken out in place.
    let mut items: Vec<Item> = Vec::with_capacity(n);
    crate::huge_pages::advise(&mut items);
    items.par_extend((0..n).into_par_iter().map(|i| {
        let (id, b) = prim(i);
        Item::new(id, b, alone(id))
    }));
    if items.par_iter().any(Item::is_empty) {
        items.retain(|i| !i.is_empty());
    }
    if items.is_empty() {
        return None;
    }
    let e = items.par_chunks(4096).map(Extent::of).reduce(|| Extent::EMPTY, |a, b| a.union(&b));
    let mut nodes = zeroed_nodes(2 * items.len() - 1);
    let mut bins = vec![0u8; items.len()];
    build_node(&mut items, &mut bins, e, 0, Place { out: &mut nodes, base: 0, first: 0 });
    Some(Binary { nodes, order: items.par_iter().map(Item::id).collect() })
}

/// `n` nodes of zeros, from the allocator's zeroed memory: the pages are
/// the kernel's zero pages until the build writes them (most slots of the
/// 2n − 1 bound are never written), rather than filled one by one.
#[allow(unsafe_code)]
fn zeroed_nodes(n: usize) -> Vec<Node> {
    let layout = std::alloc::Layout::array::<Node>(n).expect("a node array that fits in memory");
    // SAFETY: `Node` is plain `f32`s and `u32`s, for which all-zero bytes
    // are a valid value; the pointer comes from the global allocator with
    // `Node`'s layout for `n` of them, as `Vec::from_raw_parts` requires.
    unsafe {
        let p = std::alloc::alloc_zeroed(layout).cast::<Node>();
        if p.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        let mut nodes = Vec::from_raw_parts(p, n, n);
        crate::huge_pages::advise(&mut nodes);
        nodes
    }
}

/// Marks an unused child slot.
pub const EMPTY_SLOT: u32 = u32::MAX;

/// A 4-wide node: its children's boxes in structure-of-arrays form, so one
/// node test checks four boxes with four-lane arithmetic. 128 bytes, two
/// cache lines, aligned.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct Node4 {
    /// Children's lower x, y, z bounds.
    pub min: [[f32; 4]; 3],
    /// Children's upper x, y, z bounds.
    pub max: [[f32; 4]; 3],
    /// Interior child: its node index; leaf child: its first primitive.
    pub child: [u32; 4],
    /// 0 for an interior child, the primitive count for a leaf,
    /// [`EMPTY_SLOT`] for an unused slot.
    pub count: [u32; 4],
}

impl Node4 {
    const EMPTY: Node4 = Node4 { min: [[f32::INFINITY; 4]; 3], max: [[f32::NEG_INFINITY; 4]; 3], child: [0; 4], count: [EMPTY_SLOT; 4] };

    fn set(&mut self, k: usize, n: &Node, child: u32) {
        for a in 0..3 {
            self.min[a][k] = n.min[a];
            self.max[a][k] = n.max[a];
        }
        self.child[k] = child;
        self.count[k] = n.count;
    }

    /// The box of slot `k`.
    #[must_use]
    pub fn slot_bounds(&self, k: usize) -> Aabb {
        Aabb { min: [self.min[0][k], self.min[1][k], self.min[2][k]], max: [self.max[0][k], self.max[1][k], self.max[2][k]] }
    }
}

/// A built hierarchy.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// 4-wide nodes, root first (empty when there is nothing to hold).
    pub nodes: Vec<Node4>,
    /// Primitive ids in leaf order.
    pub primitives: Vec<u32>,
    /// Bounds of everything.
    bounds: Aabb,
}

/// Four `f32` lanes, aligned so that each is one SIMD register and the
/// lane loops below compile to single instructions (`minps`, `maxps`,
/// `addps` on x86). Lanes 0–2 are x, y and z; what lane 3 holds is the
/// owner's business.
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct Lanes([f32; 4]);

impl Lanes {
    const INFINITY: Lanes = Lanes([f32::INFINITY; 4]);
    const NEG_INFINITY: Lanes = Lanes([f32::NEG_INFINITY; 4]);

    /// The lane-wise minimum. The build's boxes hold no NaN, so a plain
    /// comparison does what `f32::min` does, in one instruction a register.
    #[inline(always)]
    fn min(self, o: Lanes) -> Lanes {
        Lanes(std::array::from_fn(|k| if o.0[k] < self.0[k] { o.0[k] } else { self.0[k] }))
    }

    /// The lane-wise maximum.
    #[inline(always)]
    fn max(self, o: Lanes) -> Lanes {
        Lanes(std::array::from_fn(|k| if o.0[k] > self.0[k] { o.0[k] } else { self.0[k] }))
    }

    #[inline(always)]
    fn add(self, o: Lanes) -> Lanes {
        Lanes(std::array::from_fn(|k| self.0[k] + o.0[k]))
    }

    #[inline(always)]
    fn sub(self, o: Lanes) -> Lanes {
        Lanes(std::array::from_fn(|k| self.0[k] - o.0[k]))
    }

    #[inline(always)]
    fn xyz(self) -> [f32; 3] {
        [self.0[0], self.0[1], self.0[2]]
    }
}

/// A primitive in the build: its box in two registers' lanes, and in
/// their fourth lanes its id (low and high 16 bits) and whether it fills
/// a leaf alone (2¹⁶ added to the low half). Those are small whole
/// numbers, never subnormal, so the box arithmetic that also runs over
/// the fourth lanes stays fast. 32 bytes. The centroid is the box's, when
/// needed, as `lo + hi`: twice the centroid, which orders and bins the
/// same way.
#[derive(Clone, Copy)]
struct Item {
    lo: Lanes,
    hi: Lanes,
}

/// The box the build gives a primitive of bounds `bounds` (and so a refit
/// must): [`Aabb::padded`] unless it is empty.
#[inline]
#[must_use]
pub(crate) fn item_box(bounds: Aabb) -> Aabb {
    if bounds.is_empty() { Aabb::EMPTY } else { bounds.padded() }
}

/// Marks an item that fills a leaf alone (in the low half of its id).
const ALONE: f32 = 65536.0;

impl Item {
    /// The item of primitive `id` with box `bounds` ([`Aabb::padded`]
    /// unless it is empty).
    #[inline]
    fn new(id: u32, bounds: Aabb, alone: bool) -> Self {
        assert!(id < 1 << 31, "primitive id {id} too large");
        let bounds = item_box(bounds);
        let (low, high) = ((id & 0xffff) as f32 + if alone { ALONE } else { 0.0 }, (id >> 16) as f32);
        let [x0, y0, z0] = bounds.min;
        let [x1, y1, z1] = bounds.max;
        Self { lo: Lanes([x0, y0, z0, low]), hi: Lanes([x1, y1, z1, high]) }
    }

    #[inline]
    fn id(&self) -> u32 {
        (self.lo.0[3] as u32 & 0xffff) | (self.hi.0[3] as u32) << 16
    }

    #[inline]
    fn alone(&self) -> bool {
        self.lo.0[3] >= ALONE
    }

    #[inline]
    fn is_empty(&self) -> bool {
        !(self.lo.0[0] <= self.hi.0[0] && self.lo.0[1] <= self.hi.0[1] && self.lo.0[2] <= self.hi.0[2])
    }

    /// Twice the centroid (lanes 0–2).
    #[inline(always)]
    fn centroid2(&self) -> Lanes {
        self.lo.add(self.hi)
    }

    /// Twice the centroid's coordinate on `axis`, read from the item's own
    /// lanes (taking a lane of a register computed just before would go
    /// through a store and a load the processor cannot forward).
    #[inline(always)]
    fn centroid2_on(&self, axis: usize) -> f32 {
        self.lo.0[axis] + self.hi.0[axis]
    }
}

/// A ray prepared for box tests in `f32`.
#[derive(Clone, Copy, Debug)]
struct BoxRay {
    origin: [f32; 3],
    inv_dir: [f32; 3],
    negative: [bool; 3],
}

/// `t` as an `f32` no smaller than it, widened by the rounding of the slab
/// distances, so a box that `t` reaches is never pruned.
#[inline(always)]
pub(crate) fn reach(t: f64) -> f32 {
    let f = t as f32;
    (if f64::from(f) < t { f.next_up() } else { f }) * (1.0 + 2.0 * f32::EPSILON)
}

/// `t` as an `f32` no larger than it.
#[inline(always)]
pub(crate) fn below(t: f64) -> f32 {
    let f = t as f32;
    if f64::from(f) > t { f.next_down() } else { f }
}

impl BoxRay {
    #[inline]
    fn new(ray: &Ray) -> Self {
        let o = [ray.origin.x as f32, ray.origin.y as f32, ray.origin.z as f32];
        let inv = [(1.0 / ray.dir.x) as f32, (1.0 / ray.dir.y) as f32, (1.0 / ray.dir.z) as f32];
        Self { origin: o, inv_dir: inv, negative: [inv[0] < 0.0, inv[1] < 0.0, inv[2] < 0.0] }
    }

    /// Entry distances of the four children within `[t_min, t_max]`; a
    /// child the ray misses gets `+∞`.
    #[inline]
    fn enter4(&self, n: &Node4, t_min: f32, t_max: f32) -> [f32; 4] {
        let mut lo = [t_min; 4];
        let mut hi = [t_max; 4];
        for a in 0..3 {
            let (near, far) = if self.negative[a] { (&n.max[a], &n.min[a]) } else { (&n.min[a], &n.max[a]) };
            let (o, inv) = (self.origin[a], self.inv_dir[a]);
            for k in 0..4 {
                let t0 = (near[k] - o) * inv;
                // Widen the far side by 2γ₃ (pbrt) so rounding never drops a hit.
                let t1 = (far[k] - o) * inv * (1.0 + 3.0 * f32::EPSILON);
                // Plain comparisons (one maxps/minps each): a NaN (0 · ∞ on a
                // face plane) compares false and leaves the interval as it was.
                lo[k] = if t0 > lo[k] { t0 } else { lo[k] };
                hi[k] = if t1 < hi[k] { t1 } else { hi[k] };
            }
        }
        // Empty slots have min = +∞ > max = −∞, so they never pass.
        let mut out = [f32::INFINITY; 4];
        for k in 0..4 {
            out[k] = if lo[k] <= hi[k] { lo[k] } else { f32::INFINITY };
        }
        out
    }

    fn enter_box(&self, b: &Aabb, t_min: f32, t_max: f32) -> bool {
        let (mut lo, mut hi) = (t_min, t_max);
        for a in 0..3 {
            let (near, far) = if self.negative[a] { (b.max[a], b.min[a]) } else { (b.min[a], b.max[a]) };
            let t0 = (near - self.origin[a]) * self.inv_dir[a];
            let t1 = (far - self.origin[a]) * self.inv_dir[a] * (1.0 + 3.0 * f32::EPSILON);
            lo = if t0 > lo { t0 } else { lo };
            hi = if t1 < hi { t1 } else { hi };
        }
        lo <= hi
    }
}

impl Bvh {
    /// Builds the hierarchy over `(id, bounds)` pairs. Empty boxes are left out.
    #[must_use]
    pub fn build(prims: &[(u32, Aabb)]) -> Self {
        Self::build_weighted(prims, |_| false)
    }

    /// [`Bvh::build`], with the primitives for which `alone(id)` holds put
    /// in leaves of their own: those whose test is costly (an analytic
    /// shape's in `f64`, through its transform) are then tested only when
    /// the ray meets their own box.
    #[must_use]
    pub fn build_weighted(prims: &[(u32, Aabb)], alone: impl Fn(u32) -> bool + Sync) -> Self {
        let Some(binary) = build_binary(prims.len(), |i| prims[i], alone) else { return Self::default() };
        Self { nodes: collapse(&binary.nodes), bounds: binary.nodes[0].bounds(), primitives: binary.order }
    }

    /// Bytes used by nodes and primitive ids.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node4>() + self.primitives.len() * 4
    }

    /// The number of 4-wide nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The depth of the 4-wide tree (1 for a root alone; 0 when empty).
    #[must_use]
    pub fn depth(&self) -> usize {
        fn below(nodes: &[Node4], i: usize) -> usize {
            let n = &nodes[i];
            1 + (0..4).filter(|&k| n.count[k] == 0).map(|k| below(nodes, n.child[k] as usize)).max().unwrap_or(0)
        }
        if self.nodes.is_empty() { 0 } else { below(&self.nodes, 0) }
    }

    /// The bounds of everything in the hierarchy.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The primitives of a leaf slot.
    #[inline]
    fn leaf(&self, n: &Node4, k: usize) -> &[u32] {
        let first = n.child[k] as usize;
        &self.primitives[first..first + n.count[k] as usize]
    }

    /// The closest hit: `test(id, t_max)` returns a primitive's hit
    /// distance below `t_max` (recording whatever else the caller needs).
    /// Returns the nearest distance found.
    #[inline]
    pub fn closest(&self, ray: &Ray, t_min: f64, mut t_max: f64, mut test: impl FnMut(u32, f64) -> Option<f64>) -> Option<f64> {
        if self.nodes.is_empty() {
            return None;
        }
        let br = BoxRay::new(ray);
        let lo = below(t_min);
        if !br.enter_box(&self.bounds, lo, reach(t_max)) {
            return None;
        }
        let mut found = None;
        let mut stack = [(0u32, 0f32); STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            let enter = br.enter4(n, lo, reach(t_max));
            // Leaves are tested at once; interior children are visited nearest first.
            let mut next = [(0u32, f32::INFINITY); 4];
            let mut k_next = 0;
            for k in 0..4 {
                if enter[k] == f32::INFINITY {
                    continue;
                }
                if n.count[k] > 0 {
                    for &id in self.leaf(n, k) {
                        if let Some(t) = test(id, t_max) {
                            t_max = t;
                            found = Some(t);
                        }
                    }
                } else {
                    next[k_next] = (n.child[k], enter[k]);
                    k_next += 1;
                }
            }
            // Sort the few interior children by entry distance, nearest last.
            let next = &mut next[..k_next];
            next.sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
            let mut go = None;
            let limit = reach(t_max);
            for &(c, t) in next.iter() {
                if t <= limit {
                    if let Some(prev) = go.replace(c) {
                        // Cannot overflow: the build bounds the depth (MAX_DEPTH).
                        stack[sp] = (prev, t);
                        sp += 1;
                    }
                }
            }
            if let Some(c) = go {
                node = c as usize;
                continue;
            }
            loop {
                if sp == 0 {
                    return found;
                }
                sp -= 1;
                let (c, t) = stack[sp];
                if t <= reach(t_max) {
                    node = c as usize;
                    break;
                }
            }
        }
    }

    /// Any hit: the first primitive for which `test(id)` says yes.
    #[inline]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64, mut test: impl FnMut(u32) -> bool) -> Option<u32> {
        if self.nodes.is_empty() {
            return None;
        }
        let br = BoxRay::new(ray);
        let (lo, hi) = (below(t_min), reach(t_max));
        if !br.enter_box(&self.bounds, lo, hi) {
            return None;
        }
        let mut stack = [0u32; STACK];
        let mut sp = 0usize;
        let mut node = 0usize;
        loop {
            let n = &self.nodes[node];
            let enter = br.enter4(n, lo, hi);
            let mut go = None;
            for k in 0..4 {
                if enter[k] == f32::INFINITY {
                    continue;
                }
                if n.count[k] > 0 {
                    for &id in self.leaf(n, k) {
                        if test(id) {
                            return Some(id);
                        }
                    }
                } else if let Some(prev) = go.replace(n.child[k]) {
                    stack[sp] = prev;
                    sp += 1;
                }
            }
            if let Some(c) = go {
                node = c as usize;
                continue;
            }
            if sp == 0 {
                return None;
            }
            sp -= 1;
            node = stack[sp] as usize;
        }
    }
}

/// Collapses the depth-first binary tree into 4-wide nodes: each node takes
/// its binary node's children and keeps opening the interior child with the
/// largest surface area until it has four. Nodes are laid out depth-first.
fn collapse(df: &[Node]) -> Vec<Node4> {
    let root = df[0];
    let mut nodes = vec![Node4::EMPTY];
    if root.count > 0 {
        nodes[0].set(0, &root, root.offset);
        return nodes;
    }
    let mut work = vec![(0usize, 0usize)]; // (binary interior node, its Node4)
    let mut slots = Vec::with_capacity(4);
    while let Some((i, at)) = work.pop() {
        wide_slots(df, i, 4, &mut slots, |c, _| df[c].bounds().half_area());
        let mut n4 = Node4::EMPTY;
        for (k, &c) in slots.iter().enumerate() {
            let child = if df[c].count == 0 {
                nodes.push(Node4::EMPTY);
                let idx = nodes.len() - 1;
                work.push((c, idx));
                idx as u32
            } else {
                df[c].offset
            };
            n4.set(k, &df[c], child);
        }
        nodes[at] = n4;
    }
    nodes
}

/// The boxes of a set of items: of their bounds and of their centroids
/// (doubled, as [`Item::centroid2`]), each as lower and upper lanes
/// (lanes 0–2; lane 3 is of no use).
#[derive(Clone, Copy)]
struct Extent {
    lo: Lanes,
    hi: Lanes,
    centroid_lo: Lanes,
    centroid_hi: Lanes,
}

impl Extent {
    const EMPTY: Extent = Extent { lo: Lanes::INFINITY, hi: Lanes::NEG_INFINITY, centroid_lo: Lanes::INFINITY, centroid_hi: Lanes::NEG_INFINITY };

    fn of(items: &[Item]) -> Self {
        items.iter().fold(Extent::EMPTY, |e, i| e.with(i))
    }

    #[inline(always)]
    fn with(self, i: &Item) -> Self {
        let c = i.centroid2();
        Extent { lo: self.lo.min(i.lo), hi: self.hi.max(i.hi), centroid_lo: self.centroid_lo.min(c), centroid_hi: self.centroid_hi.max(c) }
    }

    #[inline(always)]
    fn union(self, o: &Extent) -> Self {
        Extent { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi), centroid_lo: self.centroid_lo.min(o.centroid_lo), centroid_hi: self.centroid_hi.max(o.centroid_hi) }
    }

    /// The box of their (doubled) centroids.
    #[inline]
    fn centroids(&self) -> Aabb {
        Aabb { min: self.centroid_lo.xyz(), max: self.centroid_hi.xyz() }
    }
}

/// Where the subtree over `items` goes: `out[0]` is its root, the whole
/// subtree fits in `out` (a subtree over n items has at most 2n − 1 nodes;
/// the left one takes `out[1..2·mid]`, the right one starts at `2·mid`, so
/// unused slots may follow a subtree), `base` is `out[0]`'s index and
/// `first` the position of `items[0]` in the whole build.
struct Place<'a> {
    out: &'a mut [Node],
    base: u32,
    first: u32,
}

/// The children of a `width`-wide node made from binary interior node `i`
/// of the depth-first tree `df`, into `slots`: its two children, then the
/// interior child of highest `priority(child, free slots)` opened, and
/// again, until there are `width` or only leaves.
pub(crate) fn wide_slots(df: &[Node], i: usize, width: usize, slots: &mut Vec<usize>, priority: impl Fn(usize, usize) -> f32) {
    let children = |i: usize| [i + 1, df[i].offset as usize];
    slots.clear();
    slots.extend(children(i));
    while slots.len() < width {
        let free = width - slots.len();
        let best = slots
            .iter()
            .enumerate()
            .filter(|(_, &c)| df[c].count == 0)
            .map(|(k, &c)| (k, priority(c, free)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k);
        let Some(k) = best else { break };
        let c = slots.swap_remove(k);
        slots.extend(children(c));
    }
}

/// The number of leaves under each node of the depth-first tree `df`
/// (entries the tree does not reach count 0), counted from the root down
/// through the nodes it reaches only, the two sides of the top in
/// parallel: a subtree's entries are a range of their own (the first
/// child's before the second's), so each side writes its own part.
pub(crate) fn leaf_counts(df: &[Node]) -> Vec<u32> {
    fn under(df: &[Node], out: &mut [u32], i: usize, depth: usize) -> u32 {
        let n = &df[i];
        let count = if n.count > 0 {
            1
        } else {
            let right = n.offset as usize;
            let (first, second) = out[1..].split_at_mut(right - i - 1);
            if depth < 8 {
                let (a, b) = rayon::join(|| under(df, first, i + 1, depth + 1), || under(df, second, right, depth + 1));
                a + b
            } else {
                under(df, first, i + 1, depth + 1) + under(df, second, right, depth + 1)
            }
        };
        out[0] = count;
        count
    }
    let mut n = vec![0u32; df.len()];
    if !df.is_empty() {
        under(df, &mut n, 0, 0);
    }
    n
}

/// Builds the subtree over `items` (reordered in place), whose bounds and
/// centroid bounds are `e`, at `at`. `depth` is the node's depth (the
/// root's is 0). Every node's bounds come from its parent's bins, so each
/// level reads the items twice: to bin them and to partition them.
/// `bins` is scratch, one entry an item (where the binning leaves each
/// item's bin for the partition).
fn build_node(items: &mut [Item], bins: &mut [u8], e: Extent, depth: usize, at: Place<'_>) {
    if items.len() == 1 || (items.len() <= MAX_LEAF && !items.iter().any(Item::alone)) {
        at.out[0] = Node { min: e.lo.xyz(), max: e.hi.xyz(), offset: at.first, count: items.len() as u32 };
        return;
    }
    if depth < MEDIAN_DEPTH {
        if let Some((mid, l, r)) = split(items, bins, &e.centroids()) {
            return join(items, bins, mid, (e, l, r), depth, at);
        }
    }
    // Past MEDIAN_DEPTH (a degenerate spread, SAH peeling off a few
    // primitives at a time) halve by the median centroid, so the depth
    // stays below MAX_DEPTH; where all centroids coincide, the list.
    let mid = items.len() / 2;
    if depth >= MEDIAN_DEPTH {
        let (axis, _) = widest(&e.centroids());
        items.select_nth_unstable_by(mid, |a, b| a.centroid2_on(axis).total_cmp(&b.centroid2_on(axis)));
    }
    let (l, r) = (Extent::of(&items[..mid]), Extent::of(&items[mid..]));
    join(items, bins, mid, (e, l, r), depth, at)
}

/// The axis along which box `b` is longest, and its length along it.
fn widest(b: &Aabb) -> (usize, f32) {
    let extent = [b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]];
    let axis = (0..3).max_by(|&a, &c| extent[a].total_cmp(&extent[c])).unwrap_or(0);
    (axis, extent[axis])
}

/// Builds the two halves (in parallel when large) under a node.
fn join(items: &mut [Item], bins: &mut [u8], mid: usize, (e, l, r): (Extent, Extent, Extent), depth: usize, at: Place<'_>) {
    let len = items.len();
    let right = 2 * mid;
    let (head, rest) = at.out.split_at_mut(1);
    let (l_out, r_out) = rest.split_at_mut(right - 1);
    head[0] = Node { min: e.lo.xyz(), max: e.hi.xyz(), offset: at.base + right as u32, count: 0 };
    let (li, ri) = items.split_at_mut(mid);
    let (lb, rb) = bins.split_at_mut(mid);
    let lp = Place { out: l_out, base: at.base + 1, first: at.first };
    let rp = Place { out: r_out, base: at.base + right as u32, first: at.first + mid as u32 };
    if len > PARALLEL_THRESHOLD {
        rayon::join(|| build_node(li, lb, l, depth + 1, lp), || build_node(ri, rb, r, depth + 1, rp));
    } else {
        build_node(li, lb, l, depth + 1, lp);
        build_node(ri, rb, r, depth + 1, rp);
    }
}

/// The best binned-SAH split of `items` (centroid bounds `cb`): the count
/// on the left after partitioning, and the two sides' extents; `None` when
/// the centroids do not spread. `bin` is scratch, one entry an item.
fn split(items: &mut [Item], bin: &mut [u8], cb: &Aabb) -> Option<(usize, Extent, Extent)> {
    let (axis, extent) = widest(cb);
    if !(extent > 0.0) {
        return None;
    }
    let (low, scale) = (cb.min[axis], BINS as f32 / extent);
    // (Clamped as a float and converted as an `i32`: the conversion to
    // `usize` takes a dozen instructions more on x86.)
    let bin_of = |it: &Item| ((it.centroid2_on(axis) - low) * scale).min((BINS - 1) as f32) as i32 as usize;
    // Two sets of bins, for the even and the odd items, so that two items
    // in a row that fall in one bin do not wait on each other's update;
    // one set for a few items, where clearing and merging a second costs
    // more than it saves. (The bins are the same either way: a box union
    // is exact.)
    // Each item's bin is kept for the partition.
    let fill = |(items, bin): (&[Item], &mut [u8])| {
        if items.len() < 64 {
            let mut counts = [0usize; BINS];
            let mut bins = [Extent::EMPTY; BINS];
            for (it, kept) in items.iter().zip(bin) {
                let b = bin_of(it);
                *kept = b as u8;
                counts[b] += 1;
                bins[b] = bins[b].with(it);
            }
            return (counts, bins);
        }
        let mut counts = [[0u32; BINS]; 2];
        let mut bins = [[Extent::EMPTY; BINS]; 2];
        let pairs = items.chunks_exact(2);
        if let [last] = pairs.remainder() {
            let b = bin_of(last);
            bin[items.len() - 1] = b as u8;
            counts[1][b] += 1;
            bins[1][b] = bins[1][b].with(last);
        }
        for (pair, kept) in pairs.zip(bin.chunks_exact_mut(2)) {
            let (a, b) = (bin_of(&pair[0]), bin_of(&pair[1]));
            (kept[0], kept[1]) = (a as u8, b as u8);
            counts[0][a] += 1;
            bins[0][a] = bins[0][a].with(&pair[0]);
            counts[1][b] += 1;
            bins[1][b] = bins[1][b].with(&pair[1]);
        }
        (std::array::from_fn(|k| (counts[0][k] + counts[1][k]) as usize), std::array::from_fn(|k| bins[0][k].union(&bins[1][k])))
    };
    // The top of the tree is binned in parallel (below it the subtrees are
    // built in parallel); the bins are the same either way.
    let (counts, bins) = if items.len() > 4 * PARALLEL_THRESHOLD {
        use rayon::prelude::*;
        items.par_chunks(PARALLEL_THRESHOLD).zip(bin.par_chunks_mut(PARALLEL_THRESHOLD)).map(fill).reduce(
            || ([0; BINS], [Extent::EMPTY; BINS]),
            |(mut c, mut b), (c2, b2)| {
                for k in 0..BINS {
                    c[k] += c2[k];
                    b[k] = b[k].union(&b2[k]);
                }
                (c, b)
            },
        )
    } else {
        fill((items, &mut *bin))
    };
    // Sweep from the right, then from the left, for the cost of each split:
    // boxes only (the centroid bounds are gathered for the chosen split
    // alone). A cost is taken only of boxes that hold items, never empty.
    let area = |lo: Lanes, hi: Lanes| Aabb::half_area_of(hi.sub(lo).xyz());
    let mut right_area = [0f32; BINS];
    let (mut lo, mut hi) = (Lanes::INFINITY, Lanes::NEG_INFINITY);
    for b in (1..BINS).rev() {
        (lo, hi) = (lo.min(bins[b].lo), hi.max(bins[b].hi));
        right_area[b] = area(lo, hi);
    }
    let (mut best, mut best_cost) = (0, f32::INFINITY);
    let (mut lo, mut hi, mut left_count) = (Lanes::INFINITY, Lanes::NEG_INFINITY, 0usize);
    let mut right_count = items.len();
    for b in 1..BINS {
        (lo, hi) = (lo.min(bins[b - 1].lo), hi.max(bins[b - 1].hi));
        left_count += counts[b - 1];
        right_count -= counts[b - 1];
        if left_count == 0 || right_count == 0 {
            continue;
        }
        // Counted in whole leaves: a leaf block costs the same however
        // few of its lanes are used.
        let cost = area(lo, hi) * left_count.div_ceil(MAX_LEAF) as f32 + right_area[b] * right_count.div_ceil(MAX_LEAF) as f32;
        if cost < best_cost {
            (best, best_cost) = (b, cost);
        }
    }
    if best == 0 {
        return None;
    }
    let best_left = bins[..best].iter().fold(Extent::EMPTY, |e, b| e.union(b));
    let best_right = bins[best..].iter().fold(Extent::EMPTY, |e, b| e.union(b));
    let mid = partition(items, bin, best as u8);
    (mid > 0 && mid < items.len()).then_some((mid, best_left, best_right))
}

/// Moves the items whose bin (`bin[i]` for `items[i]`) is below `best`
/// to the front (those in their order, the others in some order); the
/// count of them. Branch-free (Lomuto's scheme with the swap made every
/// step): which side an item goes to is a coin toss the branch predictor
/// cannot learn, so a branch on it would be mispredicted half the time.
/// Step `i` swaps only items already passed, so `bin[i]` is still the
/// bin of the item it reads.
fn partition(items: &mut [Item], bin: &[u8], best: u8) -> usize {
    let mut first = 0;
    for (i, &b) in bin.iter().enumerate().take(items.len()) {
        let goes_left = b < best;
        items.swap(first, i);
        first += usize::from(goes_left);
    }
    first
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn boxes(n: u32) -> Vec<(u32, Aabb)> {
        (0..n)
            .map(|i| {
                let f = i as f32;
                let c = [(f * 0.37).sin() * 10.0, (f * 0.11).cos() * 10.0, (f * 0.07).sin() * 10.0];
                (i, Aabb { min: [c[0] - 0.2, c[1] - 0.2, c[2] - 0.2], max: [c[0] + 0.2, c[1] + 0.2, c[2] + 0.2] })
            })
            .collect()
    }

    #[test]
    fn every_primitive_once_and_nodes_contain_children() {
        let bvh = Bvh::build(&boxes(50_000));
        let mut ids = bvh.primitives.clone();
        ids.sort_unstable();
        assert_eq!(ids, (0..50_000).collect::<Vec<_>>());
        fn check(bvh: &Bvh, node: usize, parent: Option<Aabb>) -> usize {
            let n = &bvh.nodes[node];
            let mut total = 0;
            for k in 0..4 {
                if n.count[k] == EMPTY_SLOT {
                    continue;
                }
                let b = n.slot_bounds(k);
                if let Some(p) = parent {
                    for a in 0..3 {
                        assert!(p.min[a] <= b.min[a] && b.max[a] <= p.max[a]);
                    }
                }
                total += if n.count[k] > 0 { n.count[k] as usize } else { check(bvh, n.child[k] as usize, Some(b)) };
            }
            total
        }
        assert_eq!(check(&bvh, 0, None), 50_000);
        // Collapsed nodes are mostly full.
        let used: usize = bvh.nodes.iter().map(|n| n.count.iter().filter(|&&c| c != EMPTY_SLOT).count()).sum();
        assert!(used as f64 / bvh.nodes.len() as f64 > 3.0, "{used} slots in {} nodes", bvh.nodes.len());
        assert_eq!(std::mem::size_of::<Node4>(), 128);
        assert_eq!(std::mem::align_of::<Node4>(), 64);
    }

    #[test]
    fn items_keep_their_id_flag_and_box() {
        let b = Aabb { min: [-1.0, 2.0, -3.0], max: [4.0, 5.0, 6.0] };
        for id in [0, 1, 0xffff, 0x1_0000, 0x1_2345, 123_456_789, (1 << 31) - 1] {
            for alone in [false, true] {
                let it = Item::new(id, b, alone);
                assert_eq!((it.id(), it.alone(), it.is_empty()), (id, alone, false), "id {id}");
                let p = b.padded();
                assert_eq!((it.lo.xyz(), it.hi.xyz()), (p.min, p.max));
                assert!(it.lo.0[3].fract() == 0.0 && it.hi.0[3].fract() == 0.0 && (it.lo.0[3] == 0.0 || it.lo.0[3].is_normal()), "lane 3 holds whole numbers, never subnormal");
            }
        }
        assert!(Item::new(7, Aabb::EMPTY, false).is_empty());
        // Boxes that are empty are left out of the tree.
        let mut prims = boxes(100);
        prims[10].1 = Aabb::EMPTY;
        prims[20].1 = Aabb { min: [1.0, 0.0, 0.0], max: [0.0, 1.0, 1.0] };
        let binary = build_binary(prims.len(), |i| prims[i], |_| false).unwrap();
        let mut order = binary.order;
        order.sort_unstable();
        assert_eq!(order, (0..100).filter(|&i| i != 10 && i != 20).collect::<Vec<u32>>());
        assert!(build_binary(1, |_| (0, Aabb::EMPTY), |_| false).is_none());
    }

    #[test]
    fn the_partition_moves_the_left_items_first_in_their_order() {
        let items: Vec<Item> = (0..1000u32).map(|i| Item::new(i, Aabb { min: [0.0; 3], max: [1.0; 3] }, false)).collect();
        for (n, left) in [(0, 3), (1, 2), (1000, 3), (1000, 2), (999, 1000), (999, 1), (64, 7)] {
            let mut v = items[..n].to_vec();
            // Each item's bin, 0 or 1, with 1 as the partition's `best`.
            let is_left = |it: &Item| (it.id() * 7919) % left < left / 2 + 1;
            let bins: Vec<u8> = v.iter().map(|it| u8::from(!is_left(it))).collect();
            let mid = partition(&mut v, &bins, 1);
            let ids: Vec<u32> = v.iter().map(Item::id).collect();
            let want: Vec<u32> = items[..n].iter().filter(|i| is_left(i)).map(Item::id).collect();
            assert_eq!(ids[..mid], want[..], "left side, {n} items");
            assert!(v[mid..].iter().all(|i| !is_left(i)), "right side, {n} items");
            let mut all = ids.clone();
            all.sort_unstable();
            assert_eq!(all, (0..n as u32).collect::<Vec<_>>());
        }
    }

    #[test]
    fn primitives_that_stand_alone_get_leaves_of_their_own() {
        // Every third primitive is costly: it never shares a leaf, the others still do.
        let bvh = Bvh::build_weighted(&boxes(3000), |id| id % 3 == 0);
        let (mut shared, mut alone_leaves) = (0, 0);
        for n in &bvh.nodes {
            for k in 0..4 {
                if n.count[k] == EMPTY_SLOT || n.count[k] == 0 {
                    continue;
                }
                let ids = &bvh.primitives[n.child[k] as usize..(n.child[k] + n.count[k]) as usize];
                if ids.iter().any(|id| id % 3 == 0) {
                    assert_eq!(ids.len(), 1, "a costly primitive shares leaf {ids:?}");
                    alone_leaves += 1;
                } else if ids.len() > 1 {
                    shared += 1;
                }
            }
        }
        assert_eq!(alone_leaves, 1000);
        assert!(shared > 100, "{shared} leaves of several cheap primitives");
    }

    /// Where `ray` enters box `b` before `t_max`, in `f64` (the brute-force answer).
    fn slab(b: &Aabb, ray: &Ray, t_max: f64) -> Option<f64> {
        let (lo, hi) = b.corners();
        let inv = ray.dir.recip();
        let (t0, t1) = ((lo - ray.origin) * inv, (hi - ray.origin) * inv);
        let (a, b) = (t0.min(t1).max_element().max(0.0), t0.max(t1).min_element().min(t_max));
        (a <= b).then_some(a)
    }

    #[test]
    fn queries_match_brute_force_on_boxes() {
        let prims = boxes(2000);
        let bvh = Bvh::build(&prims);
        let hit = |id: u32, ray: &Ray, t_max: f64| slab(&prims[id as usize].1, ray, t_max);
        for i in 0..500 {
            let f = f64::from(i);
            let origin = Vec3::new((f * 0.3).sin() * 15.0, (f * 0.7).cos() * 15.0, (f * 0.13).sin() * 15.0);
            let dir = (Vec3::new((f * 1.3).cos(), (f * 2.1).sin(), (f * 0.9).cos()) - origin / 30.0).normalize();
            let ray = Ray::new(origin, dir);
            let brute = (0..2000u32).filter_map(|id| hit(id, &ray, f64::INFINITY)).fold(f64::INFINITY, f64::min);
            let got = bvh.closest(&ray, 0.0, f64::INFINITY, |id, t_max| hit(id, &ray, t_max)).unwrap_or(f64::INFINITY);
            assert_eq!(got, brute, "ray {i}");
            assert_eq!(bvh.any(&ray, 0.0, f64::INFINITY, |id| hit(id, &ray, f64::INFINITY).is_some()).is_some(), brute.is_finite());
        }
    }

    /// Degenerate inputs: boxes on a grid whose coordinates grow 16.5-fold
    /// from one to the next along each axis (each SAH split can only peel
    /// off the farthest layer), thousands of boxes at one point, and a long
    /// thin strip.
    fn degenerate() -> Vec<(u32, Aabb)> {
        let mut out = Vec::new();
        let mut push = |c: [f32; 3], h: f32| out.push((out.len() as u32, Aabb { min: [c[0] - h, c[1] - h, c[2] - h], max: [c[0] + h, c[1] + h, c[2] + h] }));
        let at = |i: u32| 16.5f32.powi(i as i32) * 1e-16;
        for i in 0..28 {
            for j in 0..28 {
                for k in 0..28 {
                    push([at(i), at(j), at(k)], 1e-3 * at(i.max(j).max(k)));
                }
            }
        }
        for _ in 0..5000 {
            push([0.5, 0.25, 0.125], 1e-6);
        }
        for i in 0..20_000 {
            push([2.0 + i as f32 * 1e-3, 3.0, 1.0], 1e-5);
        }
        out
    }

    #[test]
    fn the_depth_is_bounded_and_deep_trees_lose_no_hits() {
        let prims = degenerate();
        let bvh = Bvh::build(&prims);
        let depth = bvh.depth();
        assert!(depth <= MAX_DEPTH, "4-wide depth {depth} > {MAX_DEPTH}");
        // Rays from far out toward each box's centre: the closest hit is that box or one in front.
        let hit = |id: u32, ray: &Ray, t_max: f64| slab(&prims[id as usize].1, ray, t_max);
        for (n, &(id, b)) in prims.iter().enumerate().step_by(37) {
            let c = Vec3::new(f64::from(b.min[0] + b.max[0]) / 2.0, f64::from(b.min[1] + b.max[1]) / 2.0, f64::from(b.min[2] + b.max[2]) / 2.0);
            // From a point as far off as the box is from the origin.
            let away = Vec3::new(1.0, 1.3 + n as f64 * 1e-3, 0.7);
            let origin = c - away * (4.0 * c.abs().max_element() + 1e-12);
            let ray = Ray::new(origin, away.normalize());
            let found = bvh.any(&ray, 0.0, f64::INFINITY, |p| hit(p, &ray, f64::INFINITY).is_some());
            assert!(found.is_some(), "box {id} missed by any-hit");
            let got = bvh.closest(&ray, 0.0, f64::INFINITY, |p, t| hit(p, &ray, t));
            let own = hit(id, &ray, f64::INFINITY);
            assert!(got.is_some() && got <= own.or(got), "box {id}: closest {got:?}, its own hit {own:?}");
        }
    }
}
