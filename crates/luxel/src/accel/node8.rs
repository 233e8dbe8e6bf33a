//! The 8-wide node: eight children's boxes quantised to a byte a plane on
//! a grid of the node's own (Embree's compressed nodes, CWBVH), so that a
//! node takes two cache lines, decoded in `f32` lanes so one AVX2
//! instruction sequence tests a ray against all eight, and the collapse of
//! the binary build tree into such nodes.

use crate::geometry::bvh::{leaf_counts, wide_slots, Node};
use crate::geometry::Aabb;

/// Children per node.
pub const WIDTH: usize = 8;

/// A child reference: an interior node's index, or a leaf (bit 31) holding
/// a block of triangles ([`super::tri4::Tri4`], bit 30 clear) or one object
/// (bit 30 set), its index in the low 30 bits.
pub type ChildRef = u32;
/// Marks a leaf reference.
pub const LEAF: u32 = 1 << 31;
/// Marks a leaf that holds an object rather than triangles.
pub const OBJECT: u32 = 1 << 30;
/// The index bits of a leaf reference.
pub const INDEX: u32 = OBJECT - 1;

/// The grid steps of a node's planes.
const STEPS: f32 = 255.0;

/// Eight children: their references, and their boxes as rows `[min x,
/// max x, min y, max y, min z, max z]` of eight bytes `q`, each plane being
/// `origin + q · step` on its axis, rounded outward so that every child's
/// decoded box holds its own. 128 bytes, aligned to cache lines.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct Node8 {
    /// Child references, lane `k` for child `k`.
    pub child: [ChildRef; WIDTH],
    /// Quantised planes, lane `k` for child `k`.
    q: [[u8; WIDTH]; 6],
    /// The grid's origin: the minimum corner of the children's joint box.
    origin: [f32; 3],
    /// The grid's step on each axis, of eight significant bits (so
    /// `q · step` is exact).
    step: [f32; 3],
    /// Bit `k` set where slot `k` holds a child.
    used: u32,
    /// Bit `k` set where child `k` is a leaf (or the slot unused): the
    /// references' top bits, gathered once (references are renumbered
    /// later, but never change kind).
    leaves: u32,
}

/// Plane `q` of a grid: the one rounding the traversal makes too.
#[inline(always)]
fn decode(q: u8, origin: f32, step: f32) -> f32 {
    f32::from(q) * step + origin
}

impl Node8 {
    /// A placeholder, with no children.
    const EMPTY: Node8 = Node8 { child: [LEAF; WIDTH], q: [[0; WIDTH]; 6], origin: [0.0; 3], step: [1.0; 3], used: 0, leaves: 0xff };

    /// The node of `children` (at most eight boxes and references).
    #[must_use]
    pub(crate) fn new(children: &[(Aabb, ChildRef)]) -> Self {
        assert!(!children.is_empty() && children.len() <= WIDTH, "a node of {} children", children.len());
        let joint = children.iter().fold(Aabb::EMPTY, |b, (c, _)| b.union(c));
        let mut n = Node8 { origin: joint.min, ..Node8::EMPTY };
        for a in 0..3 {
            n.step[a] = grid_step(joint.min[a], joint.max[a]);
        }
        for (k, (b, c)) in children.iter().enumerate() {
            n.child[k] = *c;
            n.used |= 1 << k;
            if c & LEAF == 0 {
                n.leaves &= !(1 << k);
            }
            for a in 0..3 {
                let (o, s) = (n.origin[a], n.step[a]);
                // The nearest grid planes outside the box, as decoded (from
                // an estimate in `f32` a step off at most).
                let index = |x: f32| ((x - o) / s).clamp(0.0, STEPS) as u8;
                let mut lo = index(b.min[a]);
                while lo > 0 && decode(lo, o, s) > b.min[a] {
                    lo -= 1;
                }
                while lo < 255 && decode(lo + 1, o, s) <= b.min[a] {
                    lo += 1;
                }
                let mut hi = index(b.max[a]);
                while hi < 255 && decode(hi, o, s) < b.max[a] {
                    hi += 1;
                }
                while hi > 0 && decode(hi - 1, o, s) >= b.max[a] {
                    hi -= 1;
                }
                // (A box with an infinite bound decodes to NaN planes,
                // which the box tests take as no bound at all.)
                (n.q[2 * a][k], n.q[2 * a + 1][k]) = (lo, hi);
            }
        }
        // Unused slots keep no bit in `used`, which the box tests mask by.
        n
    }

    /// Bit `k` set where child `k` is a leaf (or an unused slot).
    #[inline(always)]
    #[must_use]
    pub fn leaf_mask(&self) -> u32 {
        self.leaves
    }

    /// Bit `k` set where slot `k` holds a child.
    #[inline(always)]
    #[must_use]
    pub fn used_mask(&self) -> u32 {
        self.used
    }

    /// Whether slot `k` holds a child.
    #[must_use]
    pub fn used(&self, k: usize) -> bool {
        self.used & (1 << k) != 0
    }

    /// Bounds row `r` (see [`Node8`]), decoded.
    #[inline(always)]
    #[must_use]
    pub fn row(&self, r: usize) -> [f32; WIDTH] {
        let (o, s) = (self.origin[r / 2], self.step[r / 2]);
        self.q[r].map(|q| decode(q, o, s))
    }

    /// The (decoded) box of slot `k`, which holds its child's.
    #[must_use]
    pub fn slot_bounds(&self, k: usize) -> Aabb {
        let d = |r: usize| decode(self.q[r][k], self.origin[r / 2], self.step[r / 2]);
        Aabb { min: [d(0), d(2), d(4)], max: [d(1), d(3), d(5)] }
    }
}

/// The least step `s` of eight significant bits (at least the least
/// normal `f32`) whose grid from `min` reaches `max` in [`STEPS`] steps, as
/// decoded. A plane's byte times such a step has at most sixteen
/// significant bits, so the product is exact.
fn grid_step(min: f32, max: f32) -> f32 {
    const TOP: f32 = f32::from_bits(254 << 23); // 2¹²⁷
    // The last of the eight significant bits (the implicit one and seven).
    const LAST: u32 = 1 << 16;
    let span = f64::from(max) - f64::from(min);
    let want = (span / f64::from(STEPS)) as f32;
    let mut s = if want > f32::MIN_POSITIVE { f32::from_bits(want.to_bits().next_multiple_of(LAST)) } else { f32::MIN_POSITIVE };
    while (f64::from(s) * f64::from(STEPS) < span || decode(255, min, s) < max) && s < TOP {
        s = f32::from_bits(s.to_bits() + LAST);
    }
    s
}

/// A ray prepared for box tests in `f32` against a node's eight children,
/// one implementation per SIMD build.
pub trait BoxTest: Copy {
    /// How the same SIMD build spreads a leaf block's corners into lanes.
    type Leaf: super::tri4::Gather;

    /// Prepares a ray with `f32` origin and reciprocal direction.
    fn new(origin: [f32; 3], inv_dir: [f32; 3]) -> Self;

    /// The eight entry distances, as the build holds them (in a register
    /// for AVX2: reading a lane back from memory just after the vector was
    /// stored stalls the load on processors that cannot forward part of a
    /// wide store).
    type Dist: Copy;

    /// Which children the ray enters within `[t_min, t_max]` (bit `k` for
    /// child `k`) and their entry distances. Conservative: the far side is
    /// widened by 2γ₃ (pbrt), so rounding never drops a box the ray meets;
    /// a NaN (0 · ∞ on a face plane) leaves the interval as it was.
    fn enter(&self, n: &Node8, t_min: f32, t_max: f32) -> (u32, Self::Dist);

    /// Child `k`'s entry distance.
    fn dist(d: &Self::Dist, k: usize) -> f32;

    /// Bit `k` set where child `k`'s entry distance is at most `t`.
    fn within(d: &Self::Dist, t: f32) -> u32;
}

/// The far side's widening, folded into the reciprocal direction: the
/// same three roundings as widening the product, so the same bound.
pub(crate) const WIDEN: f32 = 1.0 + 3.0 * f32::EPSILON;

/// The box test as lane loops (the portable build).
#[derive(Clone, Copy, Debug)]
pub struct BoxRay {
    origin: [f32; 3],
    inv_dir: [f32; 3],
    /// `inv_dir` times [`WIDEN`], for the far side.
    inv_far: [f32; 3],
    /// Per axis, the bounds row of the near side.
    near: [usize; 3],
}

impl BoxTest for BoxRay {
    type Leaf = super::tri4::Portable;
    type Dist = [f32; WIDTH];

    #[inline(always)]
    fn dist(d: &Self::Dist, k: usize) -> f32 {
        d[k]
    }

    #[inline(always)]
    fn within(d: &Self::Dist, t: f32) -> u32 {
        let mut m = 0;
        for (k, &e) in d.iter().enumerate() {
            m |= u32::from(e <= t) << k;
        }
        m
    }

    #[inline(always)]
    fn new(origin: [f32; 3], inv_dir: [f32; 3]) -> Self {
        Self { origin, inv_dir, inv_far: inv_dir.map(|i| i * WIDEN), near: [0, 1, 2].map(|a| 2 * a + usize::from(inv_dir[a] < 0.0)) }
    }

    #[inline(always)]
    fn enter(&self, n: &Node8, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
        let mut lo = [t_min; WIDTH];
        let mut hi = [t_max; WIDTH];
        for a in 0..3 {
            let near = n.row(self.near[a]);
            let far = n.row(self.near[a] ^ 1);
            let (o, inv, inv_far) = (self.origin[a], self.inv_dir[a], self.inv_far[a]);
            for k in 0..WIDTH {
                let t0 = (near[k] - o) * inv;
                let t1 = (far[k] - o) * inv_far;
                lo[k] = if t0 > lo[k] { t0 } else { lo[k] };
                hi[k] = if t1 < hi[k] { t1 } else { hi[k] };
            }
        }
        let mut mask = 0u32;
        for k in 0..WIDTH {
            mask |= u32::from(lo[k] <= hi[k]) << k;
        }
        (mask & n.used, lo)
    }
}

/// The box test in AVX2 registers: all eight children in one pass.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct BoxRayAvx2 {
    origin: [std::arch::x86_64::__m256; 3],
    inv_dir: [std::arch::x86_64::__m256; 3],
    inv_far: [std::arch::x86_64::__m256; 3],
    near: [usize; 3],
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
impl BoxTest for BoxRayAvx2 {
    type Leaf = super::tri4::Avx2;
    type Dist = std::arch::x86_64::__m256;

    #[inline(always)]
    fn dist(d: &Self::Dist, k: usize) -> f32 {
        use std::arch::x86_64::{_mm256_castps256_ps128, _mm256_permutevar8x32_ps, _mm256_set1_epi32, _mm_cvtss_f32};
        // SAFETY: as in `new`.
        unsafe { _mm_cvtss_f32(_mm256_castps256_ps128(_mm256_permutevar8x32_ps(*d, _mm256_set1_epi32(k as i32)))) }
    }

    #[inline(always)]
    fn within(d: &Self::Dist, t: f32) -> u32 {
        use std::arch::x86_64::{_mm256_cmp_ps, _mm256_movemask_ps, _mm256_set1_ps, _CMP_LE_OQ};
        // SAFETY: as in `new`.
        unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(*d, _mm256_set1_ps(t))) as u32 }
    }

    #[inline(always)]
    fn new(origin: [f32; 3], inv_dir: [f32; 3]) -> Self {
        use std::arch::x86_64::_mm256_set1_ps;
        // SAFETY: this type is made only in the AVX2 build, where the processor has AVX2.
        unsafe {
            Self {
                origin: origin.map(|o| _mm256_set1_ps(o)),
                inv_dir: inv_dir.map(|i| _mm256_set1_ps(i)),
                inv_far: inv_dir.map(|i| _mm256_set1_ps(i * WIDEN)),
                near: [0, 1, 2].map(|a| 2 * a + usize::from(inv_dir[a] < 0.0)),
            }
        }
    }

    #[inline(always)]
    fn enter(&self, n: &Node8, t_min: f32, t_max: f32) -> (u32, Self::Dist) {
        // SAFETY: as in `new`.
        unsafe { enter_avx2(self, n, t_min, t_max) }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(unsafe_code)]
fn enter_avx2(r: &BoxRayAvx2, n: &Node8, t_min: f32, t_max: f32) -> (u32, std::arch::x86_64::__m256) {
    use std::arch::x86_64::*;
    let mut lo = _mm256_set1_ps(t_min);
    let mut hi = _mm256_set1_ps(t_max);
    for a in 0..3 {
        let (origin, step) = (_mm256_set1_ps(n.origin[a]), _mm256_set1_ps(n.step[a]));
        let (near, far) = (row_avx2(&n.q[r.near[a]], origin, step), row_avx2(&n.q[r.near[a] ^ 1], origin, step));
        let t0 = _mm256_mul_ps(_mm256_sub_ps(near, r.origin[a]), r.inv_dir[a]);
        let t1 = _mm256_mul_ps(_mm256_sub_ps(far, r.origin[a]), r.inv_far[a]);
        // max/min return their second operand when the first is NaN.
        lo = _mm256_max_ps(t0, lo);
        hi = _mm256_min_ps(t1, hi);
    }
    let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(lo, hi)) as u32;
    (mask & n.used, lo)
}

/// Bounds row `q` on the grid `origin + q · step` in AVX2 lanes, as
/// [`Node8::row`] decodes it (`q · step` is exact, so the fused decode
/// rounds as `decode` does).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(unsafe_code)]
fn row_avx2(q: &[u8; WIDTH], origin: std::arch::x86_64::__m256, step: std::arch::x86_64::__m256) -> std::arch::x86_64::__m256 {
    use std::arch::x86_64::*;
    // SAFETY: a row is eight bytes.
    let q = unsafe { _mm_loadl_epi64(q.as_ptr().cast()) };
    _mm256_fmadd_ps(_mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(q)), step, origin)
}

/// The six bounds rows of `n` ([`Node8`]'s order) decoded in AVX2 lanes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn rows_avx2(n: &Node8) -> [std::arch::x86_64::__m256; 6] {
    use std::arch::x86_64::*;
    let mut rows = [_mm256_setzero_ps(); 6];
    for (r, row) in rows.iter_mut().enumerate() {
        *row = row_avx2(&n.q[r], _mm256_set1_ps(n.origin[r / 2]), _mm256_set1_ps(n.step[r / 2]));
    }
    rows
}

/// Collapses the depth-first binary tree `df` into 8-wide nodes, root
/// first: each node takes its binary node's two children and keeps
/// opening an interior child until it has eight — first a subtree whose
/// leaves all fit in the free slots (it would otherwise become a node of
/// its own with few children), else the one of largest surface area. A
/// leaf child is `LEAF |` its binary node's index (the caller numbers the
/// leaves). Subtrees of at most [`TASK_LEAVES`] leaves are collapsed in
/// parallel, each into nodes of its own laid out together, then joined in
/// order: the nodes are the same on any number of threads. (Packing from
/// the bottom up instead, each node taking its children's children while
/// they fit, leaves two-child nodes near the root, which every ray visits:
/// the SAH's expected node visits rose from 13.9 to 19.9 a ray on the
/// 1M-triangle mesh, so it was not kept.)
pub(crate) fn collapse(df: &[Node]) -> Vec<Node8> {
    use rayon::prelude::*;
    let root = df[0];
    if root.count > 0 {
        return vec![Node8::new(&[(root.bounds(), LEAF)])];
    }
    let leaves = leaf_counts(df);
    // The top of the tree, down to subtrees small enough to be tasks.
    let mut tasks = Vec::new();
    let mut nodes = collapse_from(df, &leaves, 0, &mut |c, slot| {
        let task = leaves[c] as usize <= TASK_LEAVES;
        if task {
            tasks.push((slot, c));
        }
        task
    });
    let parts: Vec<Vec<Node8>> = tasks.par_iter().map(|&(_, c)| collapse_from(df, &leaves, c, &mut |_, _| false)).collect();
    nodes.reserve_exact(parts.iter().map(Vec::len).sum());
    for (&((at, k), _), part) in tasks.iter().zip(parts) {
        let base = nodes.len() as u32;
        nodes[at].child[k] = base;
        nodes.extend(part.into_iter().map(|mut n| {
            for c in &mut n.child {
                if *c & LEAF == 0 {
                    *c += base;
                }
            }
            n
        }));
    }
    nodes
}

/// Subtrees of at most this many leaves are collapsed as tasks of their own.
const TASK_LEAVES: usize = 4096;

/// The collapse of the subtree under binary interior node `top`, its root
/// first and its interior references local; `defer(c, (node, slot))`
/// says whether interior child `c` is left to the caller (its slot is
/// then filled in later).
fn collapse_from(df: &[Node], leaves: &[u32], top: usize, defer: &mut impl FnMut(usize, (usize, usize)) -> bool) -> Vec<Node8> {
    let mut nodes = vec![Node8::EMPTY];
    let mut work = vec![(top, 0usize)]; // (binary interior node, its Node8)
    let mut slots: Vec<usize> = Vec::with_capacity(WIDTH);
    let priority = |c: usize, free: usize| if leaves[c] as usize <= free + 1 { f32::INFINITY } else { df[c].bounds().half_area() };
    while let Some((i, at)) = work.pop() {
        wide_slots(df, i, WIDTH, &mut slots, priority);
        let mut children = [(Aabb::EMPTY, LEAF); WIDTH];
        for (k, &c) in slots.iter().enumerate() {
            let child = if df[c].count > 0 {
                LEAF | c as u32
            } else if defer(c, (at, k)) {
                0
            } else {
                nodes.push(Node8::EMPTY);
                work.push((c, nodes.len() - 1));
                nodes.len() as u32 - 1
            };
            children[k] = (df[c].bounds(), child);
        }
        nodes[at] = Node8::new(&children[..slots.len()]);
    }
    nodes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic number in [0, 1).
    fn rnd(i: u64) -> f32 {
        (crate::sampling::mix64(i) >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Random children around `centre` at `scale`, some flat on an axis.
    fn children(seed: u64, n: usize, centre: f32, scale: f32) -> Vec<(Aabb, ChildRef)> {
        (0..n as u64)
            .map(|k| {
                let mut b = Aabb::EMPTY;
                for a in 0..3u64 {
                    let x = centre + scale * (rnd(seed * 64 + k * 8 + a) - 0.5);
                    let w = if (seed + k + a).is_multiple_of(5) { 0.0 } else { scale * 0.3 * rnd(seed * 64 + k * 8 + a + 3) };
                    b.min[a as usize] = x;
                    b.max[a as usize] = x + w;
                }
                (b, LEAF | k as u32)
            })
            .collect()
    }

    #[test]
    fn decoded_boxes_hold_their_children_at_every_scale() {
        for (seed, (centre, scale)) in [(0.0, 1.0), (1.0e6, 1.0), (0.0, 1e-30), (-2.5e38, 1e38), (5.0, 0.0), (1.0, 3.0e38)].into_iter().enumerate() {
            for n in 1..=WIDTH {
                let kids = children(seed as u64 * 10 + n as u64, n, centre, scale);
                let node = Node8::new(&kids);
                assert_eq!(node.used_mask(), (1 << n) - 1);
                for (k, (b, c)) in kids.iter().enumerate() {
                    let d = node.slot_bounds(k);
                    assert_eq!(node.child[k], *c);
                    for a in 0..3 {
                        assert!(d.min[a] <= b.min[a] && d.max[a] >= b.max[a], "scale {scale}, child {k} of {n}, axis {a}: {d:?} does not hold {b:?}");
                        // No looser than a step of the grid on each side.
                        let step = f64::from(node.step[a]);
                        assert!(f64::from(b.min[a]) - f64::from(d.min[a]) <= step * 1.000_001 + f64::from(b.min[a].abs()) * 1e-6, "scale {scale}: loose");
                    }
                    // The rows decode to the same planes.
                    assert_eq!([node.row(0)[k], node.row(2)[k], node.row(4)[k]], d.min);
                    assert_eq!([node.row(1)[k], node.row(3)[k], node.row(5)[k]], d.max);
                }
            }
        }
    }

    /// A child with an infinite bound decodes to planes the box test takes
    /// as no bound: rays still enter it.
    #[test]
    fn an_infinite_bound_is_entered() {
        let b = Aabb { min: [f32::NEG_INFINITY, 0.0, 0.0], max: [1.0, 1.0, 1.0] };
        let node = Node8::new(&[(b, LEAF), (Aabb { min: [0.0; 3], max: [0.5; 3] }, LEAF | 1)]);
        let r = BoxRay::new([0.5, 0.5, -1.0], [f32::INFINITY, f32::INFINITY, 1.0]);
        assert_eq!(r.enter(&node, 0.0, f32::INFINITY).0 & 1, 1);
    }

    /// Both builds' box tests agree, enter every box a ray crosses (tested
    /// in `f64` against the child's own box), and never an unused slot.
    #[test]
    fn box_tests_enter_what_rays_cross_and_never_an_unused_slot() {
        for i in 0..2000u64 {
            let kids = children(i, 1 + (i as usize % WIDTH), 0.0, 2.0);
            let node = Node8::new(&kids);
            let o = [0, 1, 2].map(|a| 3.0 * (rnd(i * 16 + 9 + a) - 0.5));
            // Aim at a point inside one child's box.
            let (b, _) = kids[i as usize % kids.len()];
            let target = [0, 1, 2].map(|a| b.min[a] + (b.max[a] - b.min[a]) * rnd(i * 16 + 12 + a as u64));
            let dir = [0, 1, 2].map(|a| f64::from(target[a]) - f64::from(o[a]));
            let inv = dir.map(|d| (1.0 / d) as f32);
            let portable = BoxRay::new(o, inv).enter(&node, 0.0, f32::INFINITY).0;
            assert_eq!(portable & !node.used_mask(), 0, "ray {i} entered an unused slot");
            assert_ne!(portable & (1 << (i as usize % kids.len())), 0, "ray {i} missed the box it aims into");
            #[cfg(target_arch = "x86_64")]
            if crate::simd::Build::best().avx2() {
                let (m, d) = BoxRayAvx2::new(o, inv).enter(&node, 0.0, f32::INFINITY);
                let (_, dp) = BoxRay::new(o, inv).enter(&node, 0.0, f32::INFINITY);
                assert_eq!(m, portable, "ray {i}: the AVX2 box test");
                for k in (0..WIDTH).filter(|&k| m & (1 << k) != 0) {
                    assert_eq!(BoxRayAvx2::dist(&d, k), dp[k], "ray {i}: entry distance {k}");
                }
            }
        }
    }
}
