//! The bounding volume hierarchy: a binary tree of boxes over a scene's
//! primitives (triangles and analytic shapes), so a ray tests only the few
//! primitives near its path.
//!
//! - Build: binned surface-area heuristic (16 bins on the axis of largest
//!   centroid extent), leaves of at most [`MAX_LEAF`] primitives; the two
//!   halves of large nodes are built in parallel (rayon).
//! - Layout: 32-byte nodes; the two children of a node sit side by side in
//!   one 64-byte, cache-line-aligned [`NodePair`], so one memory access
//!   brings both boxes a traversal step tests. Boxes are `f32`, rounded
//!   outward.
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
/// Nodes larger than this build their children in parallel.
const PARALLEL_THRESHOLD: usize = 16 * 1024;

/// One node: 32 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Node {
    /// Bounds, lower corner.
    pub min: [f32; 3],
    /// Leaf: first primitive in [`Bvh::primitives`]; interior: the index of
    /// the [`NodePair`] holding its children.
    pub offset: u32,
    /// Bounds, upper corner.
    pub max: [f32; 3],
    /// Leaf: the primitive count (≥ 1); interior: 0.
    pub meta: u32,
}

impl Node {
    #[inline]
    fn count(&self) -> u32 {
        self.meta
    }

}

/// The two children of an interior node, in one cache line.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct NodePair(pub [Node; 2]);

/// A built hierarchy.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bvh {
    /// The root node (`None` when there is nothing to hold).
    pub root: Option<Node>,
    /// Children pairs; interior nodes point into it.
    pub pairs: Vec<NodePair>,
    /// Primitive ids in leaf order.
    pub primitives: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    centroid: [f32; 3],
    id: u32,
}

/// A ray prepared for box tests in `f32`.
#[derive(Clone, Copy, Debug)]
pub struct BoxRay {
    origin: [f32; 3],
    inv_dir: [f32; 3],
    negative: [bool; 3],
}

impl BoxRay {
    /// Prepares `ray`.
    #[inline]
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        let o = [ray.origin.x as f32, ray.origin.y as f32, ray.origin.z as f32];
        let inv = [(1.0 / ray.dir.x) as f32, (1.0 / ray.dir.y) as f32, (1.0 / ray.dir.z) as f32];
        Self { origin: o, inv_dir: inv, negative: [inv[0] < 0.0, inv[1] < 0.0, inv[2] < 0.0] }
    }

    /// Entry distance into the node's box within `[t_min, t_max]`, if the ray meets it.
    #[inline]
    fn enter(&self, n: &Node, t_min: f32, t_max: f32) -> Option<f32> {
        let mut lo = t_min;
        let mut hi = t_max;
        for k in 0..3 {
            let (near, far) = if self.negative[k] { (n.max[k], n.min[k]) } else { (n.min[k], n.max[k]) };
            let t0 = (near - self.origin[k]) * self.inv_dir[k];
            // Widen the far side by 2γ₃ (pbrt) so rounding never drops a hit.
            let t1 = (far - self.origin[k]) * self.inv_dir[k] * (1.0 + 3.0 * f32::EPSILON);
            // NaN (0 · ∞ on a face plane) leaves the interval as it was.
            if t0 > lo {
                lo = t0;
            }
            if t1 < hi {
                hi = t1;
            }
        }
        (lo <= hi).then_some(lo)
    }
}

impl Bvh {
    /// Builds the hierarchy over `(id, bounds)` pairs. Empty boxes are left out.
    #[must_use]
    pub fn build(prims: impl IntoIterator<Item = (u32, Aabb)>) -> Self {
        let mut items: Vec<Item> = prims
            .into_iter()
            .filter(|(_, b)| !b.is_empty())
            .map(|(id, b)| {
                let bounds = b.padded();
                Item { bounds, centroid: bounds.centroid(), id }
            })
            .collect();
        if items.is_empty() {
            return Self::default();
        }
        let nodes = build_node(&mut items);
        let primitives = items.iter().map(|i| i.id).collect();
        let (root, pairs) = pair_up(&nodes);
        Self { root: Some(root), pairs, primitives }
    }

    /// Bytes used by nodes and primitive ids.
    #[must_use]
    pub fn bytes(&self) -> usize {
        (1 + self.pairs.len()) * std::mem::size_of::<NodePair>() + self.primitives.len() * 4
    }

    /// The number of nodes.
    #[must_use]
    pub fn node_count(&self) -> usize {
        usize::from(self.root.is_some()) + 2 * self.pairs.len()
    }

    /// Every node, root first (for statistics and checks).
    pub fn nodes(&self) -> impl Iterator<Item = &Node> {
        self.root.iter().chain(self.pairs.iter().flat_map(|p| p.0.iter()))
    }

    /// The children of an interior node.
    #[must_use]
    pub fn children(&self, n: &Node) -> Option<&[Node; 2]> {
        (n.count() == 0).then(|| &self.pairs[n.offset as usize].0)
    }

    /// The closest hit: `test(id, t_max)` returns a primitive's hit
    /// distance below `t_max` (recording whatever else the caller needs).
    /// Returns the nearest distance found.
    #[inline]
    pub fn closest(&self, ray: &Ray, t_min: f64, mut t_max: f64, mut test: impl FnMut(u32, f64) -> Option<f64>) -> Option<f64> {
        let root = self.root.as_ref()?;
        let br = BoxRay::new(ray);
        let lo = t_min as f32;
        br.enter(root, lo, t_max as f32)?;
        let mut found = None;
        let mut leaf = |n: &Node, t_max: &mut f64, found: &mut Option<f64>| {
            let first = n.offset as usize;
            for &id in &self.primitives[first..first + n.count() as usize] {
                if let Some(t) = test(id, *t_max) {
                    *t_max = t;
                    *found = Some(t);
                }
            }
        };
        if root.count() > 0 {
            leaf(root, &mut t_max, &mut found);
            return found;
        }
        let mut stack = [(0u32, 0f32); 64];
        let mut sp = 0usize;
        let mut pair = root.offset as usize;
        loop {
            let [a, b] = &self.pairs[pair].0;
            let hi = t_max as f32;
            let (ea, eb) = (br.enter(a, lo, hi), br.enter(b, lo, hi));
            // Leaves are tested at once; interior children are visited nearer first.
            let mut next: [(u32, f32); 2] = [(u32::MAX, 0.0); 2];
            let mut k = 0;
            for (n, e) in [(a, ea), (b, eb)] {
                if let Some(t) = e {
                    if n.count() > 0 {
                        leaf(n, &mut t_max, &mut found);
                    } else {
                        next[k] = (n.offset, t);
                        k += 1;
                    }
                }
            }
            match k {
                2 => {
                    let (near, far) = if next[0].1 <= next[1].1 { (next[0], next[1]) } else { (next[1], next[0]) };
                    if sp < stack.len() {
                        stack[sp] = far;
                        sp += 1;
                    }
                    pair = near.0 as usize;
                    continue;
                }
                1 if next[0].1 <= t_max as f32 => {
                    pair = next[0].0 as usize;
                    continue;
                }
                _ => {}
            }
            // Pop the next pair still in reach.
            loop {
                if sp == 0 {
                    return found;
                }
                sp -= 1;
                let (p, t) = stack[sp];
                if t <= t_max as f32 {
                    pair = p as usize;
                    break;
                }
            }
        }
    }

    /// Any hit: the first primitive for which `test(id)` says yes.
    #[inline]
    pub fn any(&self, ray: &Ray, t_min: f64, t_max: f64, mut test: impl FnMut(u32) -> bool) -> Option<u32> {
        let root = self.root.as_ref()?;
        let br = BoxRay::new(ray);
        let (lo, hi) = (t_min as f32, t_max as f32);
        br.enter(root, lo, hi)?;
        let leaf = |n: &Node, test: &mut dyn FnMut(u32) -> bool| {
            let first = n.offset as usize;
            self.primitives[first..first + n.count() as usize].iter().copied().find(|&id| test(id))
        };
        if root.count() > 0 {
            return leaf(root, &mut test);
        }
        let mut stack = [0u32; 64];
        let mut sp = 0usize;
        let mut pair = root.offset as usize;
        loop {
            let [a, b] = &self.pairs[pair].0;
            let mut next = [u32::MAX; 2];
            let mut k = 0;
            for n in [a, b] {
                if br.enter(n, lo, hi).is_some() {
                    if n.count() > 0 {
                        let first = n.offset as usize;
                        for &id in &self.primitives[first..first + n.count() as usize] {
                            if test(id) {
                                return Some(id);
                            }
                        }
                    } else {
                        next[k] = n.offset;
                        k += 1;
                    }
                }
            }
            if k == 2 && sp < stack.len() {
                stack[sp] = next[1];
                sp += 1;
            }
            if k >= 1 {
                pair = next[0] as usize;
                continue;
            }
            if sp == 0 {
                return None;
            }
            sp -= 1;
            pair = stack[sp] as usize;
        }
    }

    /// The bounds of everything in the hierarchy.
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        self.root.map_or(Aabb::EMPTY, |n| Aabb { min: n.min, max: n.max })
    }
}

/// Re-lays a depth-first node list (second child at `offset`) into the
/// root and children pairs, depth-first so subtrees stay together in memory.
fn pair_up(df: &[Node]) -> (Node, Vec<NodePair>) {
    let mut root = df[0];
    let mut pairs: Vec<NodePair> = Vec::with_capacity(df.len() / 2);
    if root.count() > 0 {
        return (root, pairs);
    }
    root.offset = 0;
    pairs.push(NodePair([df[1]; 2]));
    let mut work = vec![(0usize, 0usize)]; // (depth-first index of an interior node, its pair)
    while let Some((i, p)) = work.pop() {
        let children = [i + 1, df[i].offset as usize];
        let mut placed = [df[children[0]], df[children[1]]];
        for (slot, &c) in children.iter().enumerate() {
            if df[c].count() == 0 {
                placed[slot].offset = pairs.len() as u32;
                pairs.push(NodePair([df[c]; 2]));
                work.push((c, placed[slot].offset as usize));
            }
        }
        pairs[p] = NodePair(placed);
    }
    (root, pairs)
}

/// Builds the subtree over `items` (reordered in place), nodes in
/// depth-first order with offsets relative to the subtree's first node and
/// primitive offsets relative to `items`' start.
fn build_node(items: &mut [Item]) -> Vec<Node> {
    let bounds = items.iter().fold(Aabb::EMPTY, |b, i| b.union(&i.bounds));
    let leaf = |items: &[Item]| Node { min: bounds.min, max: bounds.max, offset: 0, meta: items.len() as u32 };
    if items.len() <= MAX_LEAF {
        return vec![leaf(items)];
    }
    let Some(mid) = split(items) else {
        if items.len() <= 64 {
            return vec![leaf(items)];
        }
        // All centroids coincide: split in the middle of the list.
        let mid = items.len() / 2;
        return join(items, mid, &bounds);
    };
    join(items, mid, &bounds)
}

/// Builds the two halves (in parallel when large) and joins them under a node.
fn join(items: &mut [Item], mid: usize, bounds: &Aabb) -> Vec<Node> {
    let len = items.len();
    let (left, right) = items.split_at_mut(mid);
    let (mut l, r) = if len > PARALLEL_THRESHOLD {
        rayon::join(|| build_node(left), || build_node(right))
    } else {
        (build_node(left), build_node(right))
    };
    let right_base = 1 + l.len() as u32;
    let mut nodes = Vec::with_capacity(1 + l.len() + r.len());
    nodes.push(Node { min: bounds.min, max: bounds.max, offset: right_base, meta: 0 });
    // Shift the children's offsets: interior offsets by their node base,
    // leaf offsets by their primitive base.
    for n in &mut l {
        if n.count() == 0 {
            n.offset += 1;
        }
    }
    nodes.append(&mut l);
    for mut n in r {
        if n.count() == 0 {
            n.offset += right_base;
        } else {
            n.offset += mid as u32;
        }
        nodes.push(n);
    }
    nodes
}

/// The best binned-SAH split: the count on the left after
/// partitioning `items`, or `None` when the centroids do not spread.
fn split(items: &mut [Item]) -> Option<usize> {
    let cb = items.iter().fold(Aabb::EMPTY, |b, i| b.with_point(i.centroid));
    let extent = [cb.max[0] - cb.min[0], cb.max[1] - cb.min[1], cb.max[2] - cb.min[2]];
    let axis = (0..3).max_by(|&a, &b| extent[a].total_cmp(&extent[b])).unwrap_or(0);
    if !(extent[axis] > 0.0) {
        return None;
    }
    let scale = BINS as f32 / extent[axis];
    let bin_of = |c: &[f32; 3]| (((c[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
    let mut counts = [0usize; BINS];
    let mut boxes = [Aabb::EMPTY; BINS];
    for it in items.iter() {
        let b = bin_of(&it.centroid);
        counts[b] += 1;
        boxes[b] = boxes[b].union(&it.bounds);
    }
    // Sweep from the right, then from the left, for the cost of each split.
    let mut right_area = [0f32; BINS];
    let mut acc = Aabb::EMPTY;
    for b in (1..BINS).rev() {
        acc = acc.union(&boxes[b]);
        right_area[b] = acc.half_area();
    }
    let (mut best, mut best_cost) = (0, f32::INFINITY);
    let (mut left_box, mut left_count) = (Aabb::EMPTY, 0usize);
    let mut right_count = items.len();
    for b in 1..BINS {
        left_box = left_box.union(&boxes[b - 1]);
        left_count += counts[b - 1];
        right_count -= counts[b - 1];
        if left_count == 0 || right_count == 0 {
            continue;
        }
        let cost = left_box.half_area() * left_count as f32 + right_area[b] * right_count as f32;
        if cost < best_cost {
            best_cost = cost;
            best = b;
        }
    }
    if best == 0 {
        return None;
    }
    let mid = partition(items, |it| bin_of(&it.centroid) < best);
    (mid > 0 && mid < items.len()).then_some(mid)
}

fn partition(items: &mut [Item], left: impl Fn(&Item) -> bool) -> usize {
    let mut i = 0;
    for j in 0..items.len() {
        if left(&items[j]) {
            items.swap(i, j);
            i += 1;
        }
    }
    i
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
        let bvh = Bvh::build(boxes(50_000));
        let mut ids = bvh.primitives.clone();
        ids.sort_unstable();
        assert_eq!(ids, (0..50_000).collect::<Vec<_>>());
        fn check(bvh: &Bvh, n: &Node) -> usize {
            let Some(children) = bvh.children(n) else {
                assert!(n.count() as usize <= 64);
                return n.count() as usize;
            };
            for m in children {
                for k in 0..3 {
                    assert!(n.min[k] <= m.min[k] && m.max[k] <= n.max[k]);
                }
            }
            check(bvh, &children[0]) + check(bvh, &children[1])
        }
        assert_eq!(check(&bvh, bvh.root.as_ref().unwrap()), 50_000);
        assert_eq!(bvh.nodes().count(), bvh.node_count());
        assert_eq!(std::mem::size_of::<Node>(), 32);
        assert_eq!(std::mem::size_of::<NodePair>(), 64);
        assert_eq!(std::mem::align_of::<NodePair>(), 64);
    }

    #[test]
    fn queries_match_brute_force_on_boxes() {
        let prims = boxes(2000);
        let bvh = Bvh::build(prims.clone());
        let hit = |id: u32, ray: &Ray, t_max: f64| {
            let (lo, hi) = prims[id as usize].1.corners();
            let inv = ray.dir.recip();
            let (t0, t1) = ((lo - ray.origin) * inv, (hi - ray.origin) * inv);
            let (a, b) = (t0.min(t1).max_element().max(0.0), t0.max(t1).min_element().min(t_max));
            (a <= b).then_some(a)
        };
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
}
