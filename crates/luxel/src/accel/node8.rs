//! The 8-wide node: eight children's boxes in structure-of-arrays `f32`,
//! so one AVX2 instruction sequence tests a ray against all eight, and the
//! collapse of the binary build tree into such nodes.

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

/// Eight children: their boxes as rows `[min x, max x, min y, max y, min z,
/// max z]` of eight lanes, and their references. An unused slot has an
/// empty box (min = +∞, max = −∞), which no ray enters. 224 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct Node8 {
    /// Rows of bounds, lane `k` for child `k`.
    pub bounds: [[f32; WIDTH]; 6],
    /// Child references, lane `k` for child `k`.
    pub child: [ChildRef; WIDTH],
}

impl Node8 {
    const EMPTY: Node8 = Node8 {
        bounds: [[f32::INFINITY; WIDTH], [f32::NEG_INFINITY; WIDTH], [f32::INFINITY; WIDTH], [f32::NEG_INFINITY; WIDTH], [f32::INFINITY; WIDTH], [f32::NEG_INFINITY; WIDTH]],
        child: [LEAF; WIDTH],
    };

    fn set(&mut self, k: usize, b: &Aabb, child: ChildRef) {
        for a in 0..3 {
            self.bounds[2 * a][k] = b.min[a];
            self.bounds[2 * a + 1][k] = b.max[a];
        }
        self.child[k] = child;
    }

    /// Bit `k` set where child `k` is a leaf (or an unused slot).
    #[inline(always)]
    #[must_use]
    pub fn leaf_mask(&self) -> u32 {
        let mut m = 0;
        for k in 0..WIDTH {
            m |= (self.child[k] >> 31) << k;
        }
        m
    }

    /// Whether slot `k` holds a child.
    #[must_use]
    pub fn used(&self, k: usize) -> bool {
        self.bounds[0][k] <= self.bounds[1][k]
    }

    /// The box of slot `k`.
    #[must_use]
    pub fn slot_bounds(&self, k: usize) -> Aabb {
        Aabb { min: [self.bounds[0][k], self.bounds[2][k], self.bounds[4][k]], max: [self.bounds[1][k], self.bounds[3][k], self.bounds[5][k]] }
    }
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

/// The far side's widening.
pub(crate) const WIDEN: f32 = 1.0 + 3.0 * f32::EPSILON;

/// The box test as lane loops (the portable build).
#[derive(Clone, Copy, Debug)]
pub struct BoxRay {
    origin: [f32; 3],
    inv_dir: [f32; 3],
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
        Self { origin, inv_dir, near: [0, 1, 2].map(|a| 2 * a + usize::from(inv_dir[a] < 0.0)) }
    }

    #[inline(always)]
    fn enter(&self, n: &Node8, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
        let mut lo = [t_min; WIDTH];
        let mut hi = [t_max; WIDTH];
        for a in 0..3 {
            let near = &n.bounds[self.near[a]];
            let far = &n.bounds[self.near[a] ^ 1];
            let (o, inv) = (self.origin[a], self.inv_dir[a]);
            for k in 0..WIDTH {
                let t0 = (near[k] - o) * inv;
                let t1 = (far[k] - o) * inv * WIDEN;
                lo[k] = if t0 > lo[k] { t0 } else { lo[k] };
                hi[k] = if t1 < hi[k] { t1 } else { hi[k] };
            }
        }
        let mut mask = 0u32;
        for k in 0..WIDTH {
            mask |= u32::from(lo[k] <= hi[k]) << k;
        }
        (mask, lo)
    }
}

/// The box test in AVX2 registers: all eight children in one pass.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct BoxRayAvx2 {
    origin: [std::arch::x86_64::__m256; 3],
    inv_dir: [std::arch::x86_64::__m256; 3],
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
        unsafe { Self { origin: origin.map(|o| _mm256_set1_ps(o)), inv_dir: inv_dir.map(|i| _mm256_set1_ps(i)), near: [0, 1, 2].map(|a| 2 * a + usize::from(inv_dir[a] < 0.0)) } }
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
    let widen = _mm256_set1_ps(WIDEN);
    for a in 0..3 {
        // SAFETY: the rows are 32-byte aligned (`Node8` is), eight f32 each.
        let (near, far) = unsafe { (_mm256_load_ps(n.bounds[r.near[a]].as_ptr()), _mm256_load_ps(n.bounds[r.near[a] ^ 1].as_ptr())) };
        let t0 = _mm256_mul_ps(_mm256_sub_ps(near, r.origin[a]), r.inv_dir[a]);
        let t1 = _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(far, r.origin[a]), r.inv_dir[a]), widen);
        // max/min return their second operand when the first is NaN.
        lo = _mm256_max_ps(t0, lo);
        hi = _mm256_min_ps(t1, hi);
    }
    let mask = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(lo, hi)) as u32;
    (mask, lo)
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
        let mut n = Node8::EMPTY;
        n.set(0, &root.bounds(), LEAF);
        return vec![n];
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
        let mut n8 = Node8::EMPTY;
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
            n8.set(k, &df[c].bounds(), child);
        }
        nodes[at] = n8;
    }
    nodes
}
