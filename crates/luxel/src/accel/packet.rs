//! Packets of eight rays ([`Accel::closest8`], [`Accel::any8`]).
//!
//! A packet walks the tree once for all its rays: each step tests a node's
//! eight boxes against the eight rays in lanes (one ray a lane), so the
//! node is fetched and the stack handled once for rays that go the same
//! way, as coherent camera rays do. Where the rays part, a node reached by
//! at most [`SWITCH`] of them is searched by each alone, with the
//! single-ray traversal (as Embree's hybrid packets do): a packet's box
//! test costs several single rays' tests, and pays only while it serves
//! more rays than that. Leaves are tested ray by ray with the single-ray
//! leaf test, so a packet returns exactly the hits of its rays traced
//! alone.

use super::node8::{BoxRay, BoxTest, Node8, WIDEN, WIDTH};
use super::{below, reach, sorted, Accel, Found, Nearest, Prepared, Prim, Stack, LEAF, STACK};
use crate::math::Ray;

/// Rays in a packet.
pub const PACKET: usize = 8;

/// The most rays that reach a node for which each searches it alone.
pub const SWITCH: u32 = 3;

/// A packet's rays prepared for box tests, one a lane, in one SIMD build.
trait PacketBoxes {
    fn new(rays: &[Ray; PACKET]) -> Self;

    /// For each child `k` of `n`: which of the rays in `rays` enter its
    /// box within `[t_min, t_max[j]]`, and the least entry distance among
    /// them (∞ where none does). Conservative as the single-ray test is.
    fn enter(&self, n: &Node8, rays: u32, t_min: f32, t_max: &[f32; PACKET]) -> ([u32; WIDTH], [f32; WIDTH]);
}

/// Eight rays prepared for box tests, one a lane (the portable build's
/// lane loops).
struct Lanes {
    origin: [[f32; PACKET]; 3],
    inv_dir: [[f32; PACKET]; 3],
    negative: [[bool; PACKET]; 3],
}

impl PacketBoxes for Lanes {
    #[inline(always)]
    fn new(rays: &[Ray; PACKET]) -> Self {
        let mut l = Lanes { origin: [[0.0; PACKET]; 3], inv_dir: [[0.0; PACKET]; 3], negative: [[false; PACKET]; 3] };
        for (j, r) in rays.iter().enumerate() {
            for a in 0..3 {
                l.origin[a][j] = r.origin[a] as f32;
                l.inv_dir[a][j] = (1.0 / r.dir[a]) as f32;
                l.negative[a][j] = l.inv_dir[a][j] < 0.0;
            }
        }
        l
    }

    #[inline(always)]
    fn enter(&self, n: &Node8, rays: u32, t_min: f32, t_max: &[f32; PACKET]) -> ([u32; WIDTH], [f32; WIDTH]) {
        let (mut masks, mut nearest) = ([0u32; WIDTH], [f32::INFINITY; WIDTH]);
        for k in (0..WIDTH).filter(|&k| n.used(k)) {
            let mut lo = [t_min; PACKET];
            let mut hi = *t_max;
            let b = n.slot_bounds(k);
            for a in 0..3 {
                let (bmin, bmax) = (b.min[a], b.max[a]);
                for j in 0..PACKET {
                    let t_lo = (bmin - self.origin[a][j]) * self.inv_dir[a][j];
                    let t_hi = (bmax - self.origin[a][j]) * self.inv_dir[a][j];
                    let (t0, t1) = if self.negative[a][j] { (t_hi, t_lo) } else { (t_lo, t_hi) };
                    let t1 = t1 * WIDEN;
                    lo[j] = if t0 > lo[j] { t0 } else { lo[j] };
                    hi[j] = if t1 < hi[j] { t1 } else { hi[j] };
                }
            }
            for j in 0..PACKET {
                let hit = lo[j] <= hi[j] && rays & (1 << j) != 0;
                masks[k] |= u32::from(hit) << j;
                nearest[k] = if hit && lo[j] < nearest[k] { lo[j] } else { nearest[k] };
            }
        }
        (masks, nearest)
    }
}

/// [`Lanes`] in AVX2 registers: the node's planes decoded once, then each
/// child's broadcast and tested against the eight rays in one pass, with
/// the same arithmetic (so the same answers) as the lane loops.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct LanesAvx2 {
    origin: [std::arch::x86_64::__m256; 3],
    inv_dir: [std::arch::x86_64::__m256; 3],
    /// All bits set in the lanes whose ray goes toward −axis.
    negative: [std::arch::x86_64::__m256; 3],
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
impl PacketBoxes for LanesAvx2 {
    #[inline(always)]
    fn new(rays: &[Ray; PACKET]) -> Self {
        use std::arch::x86_64::{_mm256_cmp_ps, _mm256_loadu_ps, _mm256_setzero_ps, _CMP_LT_OQ};
        let l = Lanes::new(rays);
        // SAFETY: this type is made only in the AVX2 build, where the
        // processor has AVX2; each row is eight `f32`.
        unsafe {
            let inv_dir = l.inv_dir.map(|row| _mm256_loadu_ps(row.as_ptr()));
            Self { origin: l.origin.map(|row| _mm256_loadu_ps(row.as_ptr())), inv_dir, negative: inv_dir.map(|i| _mm256_cmp_ps::<_CMP_LT_OQ>(i, _mm256_setzero_ps())) }
        }
    }

    #[inline(always)]
    fn enter(&self, n: &Node8, rays: u32, t_min: f32, t_max: &[f32; PACKET]) -> ([u32; WIDTH], [f32; WIDTH]) {
        // SAFETY: as in `new`.
        unsafe { enter_avx2(self, n, rays, t_min, t_max) }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(unsafe_code)]
fn enter_avx2(l: &LanesAvx2, n: &Node8, rays: u32, t_min: f32, t_max: &[f32; PACKET]) -> ([u32; WIDTH], [f32; WIDTH]) {
    use std::arch::x86_64::*;
    let rows = super::node8::rows_avx2(n);
    // SAFETY: `t_max` is eight `f32`.
    let hi0 = unsafe { _mm256_loadu_ps(t_max.as_ptr()) };
    let (lo0, widen, inf) = (_mm256_set1_ps(t_min), _mm256_set1_ps(WIDEN), _mm256_set1_ps(f32::INFINITY));
    // The lanes of `rays`, as a mask.
    let bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let in_rays = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(rays as i32), bit), bit));
    let (mut masks, mut nearest) = ([0u32; WIDTH], [f32::INFINITY; WIDTH]);
    let mut used = n.used_mask();
    while used != 0 {
        let k = used.trailing_zeros() as usize;
        used &= used - 1;
        let kk = _mm256_set1_epi32(k as i32);
        let (mut lo, mut hi) = (lo0, hi0);
        for a in 0..3 {
            let bmin = _mm256_permutevar8x32_ps(rows[2 * a], kk);
            let bmax = _mm256_permutevar8x32_ps(rows[2 * a + 1], kk);
            let t_lo = _mm256_mul_ps(_mm256_sub_ps(bmin, l.origin[a]), l.inv_dir[a]);
            let t_hi = _mm256_mul_ps(_mm256_sub_ps(bmax, l.origin[a]), l.inv_dir[a]);
            let t0 = _mm256_blendv_ps(t_lo, t_hi, l.negative[a]);
            let t1 = _mm256_mul_ps(_mm256_blendv_ps(t_hi, t_lo, l.negative[a]), widen);
            // max/min return their second operand when the first is NaN,
            // as the lane loops keep the interval.
            lo = _mm256_max_ps(t0, lo);
            hi = _mm256_min_ps(t1, hi);
        }
        let hit = _mm256_and_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(lo, hi), in_rays);
        let m = _mm256_movemask_ps(hit) as u32;
        if m != 0 {
            // The least entry over the lanes hit.
            let x = _mm256_blendv_ps(inf, lo, hit);
            let x = _mm256_min_ps(x, _mm256_permute2f128_ps::<1>(x, x));
            let x = _mm256_min_ps(x, _mm256_shuffle_ps::<0b01_00_11_10>(x, x));
            let x = _mm256_min_ps(x, _mm256_shuffle_ps::<0b10_11_00_01>(x, x));
            (masks[k], nearest[k]) = (m, _mm256_cvtss_f32(x));
        }
    }
    (masks, nearest)
}

impl Accel {
    /// The nearest hits of up to eight rays: those whose bit is set in
    /// `active`, each within `(t_min, t_max[j])`. `object(j, i, t_max)`
    /// tests object `i` against ray `j` (see [`Accel::closest`]). The
    /// same hits as [`Accel::closest`] gives each ray.
    #[allow(unsafe_code)]
    pub fn closest8(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], object: impl FnMut(usize, u32, f64) -> Option<f64>) -> [Option<Found>; PACKET] {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: the AVX2 build is chosen only where the processor has AVX2 and FMA.
            return unsafe { self.closest8_avx2(rays, active, t_min, t_max, object) };
        }
        self.closest8_in::<BoxRay, Lanes>(rays, active, t_min, t_max, object)
    }

    /// [`Self::closest8`] compiled for AVX2 and FMA (see [`Accel::closest`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn closest8_avx2(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], object: impl FnMut(usize, u32, f64) -> Option<f64>) -> [Option<Found>; PACKET] {
        self.closest8_in::<super::node8::BoxRayAvx2, LanesAvx2>(rays, active, t_min, t_max, object)
    }

    #[inline(always)]
    fn closest8_in<B: BoxTest, P: PacketBoxes>(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], mut object: impl FnMut(usize, u32, f64) -> Option<f64>) -> [Option<Found>; PACKET] {
        let one: [Prepared<B>; PACKET] = std::array::from_fn(|j| Prepared::new(&rays[j]));
        let near = self.packet_closest::<B, P>(rays, u32::from(active), t_min, t_max, &one, &mut object, false);
        std::array::from_fn(|j| {
            if active & (1 << j) == 0 {
                return None;
            }
            let found = self.finish(near[j], &one[j].tri, t_max[j], || {
                let retraced = self.packet_closest::<B, P>(rays, 1 << j, t_min, t_max, &one, &mut object, true);
                retraced[j]
            });
            self.unbounded_closest(found, rays[j].from, t_max[j], &mut |i, t| object(j, i, t))
        })
    }

    /// Whether anything lies along each of up to eight rays (those in
    /// `active`) within `(t_min, t_max[j])`, and the first primitive found.
    /// `object(j, i, t_max)` tests object `i` against ray `j`.
    #[allow(unsafe_code)]
    pub fn any8(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], object: impl FnMut(usize, u32, f64) -> bool) -> [Option<Prim>; PACKET] {
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: as in `closest8`.
            return unsafe { self.any8_avx2(rays, active, t_min, t_max, object) };
        }
        self.any8_in::<BoxRay, Lanes>(rays, active, t_min, t_max, object)
    }

    /// [`Self::any8`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn any8_avx2(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], object: impl FnMut(usize, u32, f64) -> bool) -> [Option<Prim>; PACKET] {
        self.any8_in::<super::node8::BoxRayAvx2, LanesAvx2>(rays, active, t_min, t_max, object)
    }

    #[inline(always)]
    fn any8_in<B: BoxTest, P: PacketBoxes>(&self, rays: &[Ray; PACKET], active: u8, t_min: f64, t_max: &[f64; PACKET], mut object: impl FnMut(usize, u32, f64) -> bool) -> [Option<Prim>; PACKET] {
        let one: [Prepared<B>; PACKET] = std::array::from_fn(|j| Prepared::new(&rays[j]));
        let mut out = [None; PACKET];
        let mut open = u32::from(active);
        if !self.nodes.is_empty() {
            let lanes = P::new(rays);
            let hi: [f32; PACKET] = std::array::from_fn(|j| reach(t_max[j]));
            let lo = below(t_min);
            let mut stack = Stack::<(u32, u32), STACK>::new();
            let (mut node, mut rays_in) = (0u32, open);
            'walk: loop {
                if rays_in.count_ones() <= SWITCH {
                    while rays_in != 0 {
                        let j = rays_in.trailing_zeros() as usize;
                        rays_in &= rays_in - 1;
                        if let Some(p) = self.walk_any(node, &one[j], (t_min, t_max[j]), (lo, hi[j]), &mut |i, t| object(j, i, t)) {
                            out[j] = Some(p);
                            open &= !(1 << j);
                        }
                    }
                } else {
                    let n = &self.nodes[node as usize];
                    let (masks, _) = lanes.enter(n, rays_in & open, lo, &hi);
                    self.prefetch_children(n, (0..WIDTH).fold(0u32, |acc, k| acc | u32::from(masks[k] & open != 0) << k));
                    for k in 0..WIDTH {
                        // The rays that enter child `k` and have found nothing yet.
                        let mut m = masks[k] & open;
                        if m == 0 {
                            continue;
                        }
                        let c = n.child[k];
                        if c & LEAF == 0 {
                            stack.push((c, m));
                            continue;
                        }
                        while m != 0 {
                            let j = m.trailing_zeros() as usize;
                            m &= m - 1;
                            if let Some(p) = self.leaf_any::<B::Leaf>(c, &one[j].tri, (t_min, t_max[j]), (lo, hi[j]), &mut |i, t| object(j, i, t)) {
                                out[j] = Some(p);
                                open &= !(1 << j);
                            }
                        }
                    }
                }
                if open == 0 {
                    break 'walk;
                }
                loop {
                    let Some((c, m)) = stack.pop() else { break 'walk };
                    if m & open != 0 {
                        (node, rays_in) = (c, m & open);
                        break;
                    }
                }
            }
        }
        for j in 0..PACKET {
            if open & (1 << j) != 0 {
                out[j] = self.unbounded_any(rays[j].from, t_max[j], &mut |i, t| object(j, i, t));
            }
        }
        out
    }

    /// The tree part of a packet's closest-hit query, for the rays in `active`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn packet_closest<B: BoxTest, P: PacketBoxes>(&self, rays: &[Ray; PACKET], active: u32, t_min: f64, t_max: &[f64; PACKET], one: &[Prepared<'_, B>; PACKET], object: &mut impl FnMut(usize, u32, f64) -> Option<f64>, exact: bool) -> [Nearest; PACKET] {
        let mut near: [Nearest; PACKET] = std::array::from_fn(|j| Nearest::new(t_min, t_max[j]));
        if self.nodes.is_empty() || active == 0 {
            return near;
        }
        let lanes = P::new(rays);
        let lo = near[0].lo;
        let mut stack = Stack::<(u32, u32, f32), STACK>::new();
        let (mut node, mut rays_in) = (0u32, active);
        loop {
            if rays_in.count_ones() <= SWITCH {
                while rays_in != 0 {
                    let j = rays_in.trailing_zeros() as usize;
                    rays_in &= rays_in - 1;
                    self.walk_closest(node, &one[j], &mut near[j], &mut |i, t| object(j, i, t), exact);
                }
            } else {
                let n = &self.nodes[node as usize];
                let prune: [f32; PACKET] = std::array::from_fn(|j| near[j].prune);
                // Each child's rays and nearest entry over the packet.
                let (rays_k, enter) = lanes.enter(n, rays_in, lo, &prune);
                let hit = (0..WIDTH).fold(0u32, |acc, k| acc | u32::from(rays_k[k] != 0) << k);
                self.prefetch_children(n, hit);
                // Leaves now, nearest first; interior children deferred far to near.
                let mut order = [(0u32, 0f32); WIDTH];
                let count = sorted::<BoxRay>(hit, &enter, &mut order);
                let floor = stack.len();
                for &(k, t) in &order[..count] {
                    let (c, mut m) = (n.child[k as usize], rays_k[k as usize]);
                    if c & LEAF == 0 {
                        stack.insert(floor, (c, m, t), |lower, upper| lower.2 >= upper.2);
                        continue;
                    }
                    while m != 0 {
                        let j = m.trailing_zeros() as usize;
                        m &= m - 1;
                        near[j].leaf::<B::Leaf>(self, c, &one[j].tri, &mut |i, t| object(j, i, t), exact);
                    }
                }
            }
            // The next node some ray still reaches.
            loop {
                let Some((c, m, t)) = stack.pop() else { return near };
                // The rays that entered it and have found nothing nearer.
                let reached = (0..PACKET).fold(0u32, |acc, j| acc | (u32::from(m & (1 << j) != 0 && t <= near[j].prune) << j));
                if reached != 0 {
                    (node, rays_in) = (c, reached);
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Aabb;
    use crate::math::Vec3;

    /// A deterministic number in [0, 1).
    fn rnd(i: u64) -> f64 {
        (crate::sampling::mix64(i) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The packet box test's builds agree bit for bit (the rays entering
    /// each child and the least entry distance), on boxes flat and not,
    /// with rays along axes (zero direction components, infinite
    /// reciprocals) and rays starting on a box's face plane; and each ray's
    /// answer is the one it gets in a packet of its own.
    #[test]
    fn both_builds_of_the_packet_box_test_agree_bit_for_bit() {
        for i in 0..3000u64 {
            let kids: Vec<(Aabb, u32)> = (0..1 + i % WIDTH as u64)
                .map(|k| {
                    let mut b = Aabb::EMPTY;
                    for a in 0..3 {
                        let x = 2.0 * rnd(i * 97 + k * 8 + a) - 1.0;
                        let w = if (i + k + a) % 5 == 0 { 0.0 } else { 0.6 * rnd(i * 97 + k * 8 + a + 3) };
                        b.min[a as usize] = x as f32;
                        b.max[a as usize] = (x + w) as f32;
                    }
                    (b, LEAF | k as u32)
                })
                .collect();
            let node = Node8::new(&kids);
            let rays: [Ray; PACKET] = std::array::from_fn(|j| {
                let s = i * 131 + j as u64 * 13;
                let mut o = Vec3::new(rnd(s), rnd(s + 1), rnd(s + 2)) * 4.0 - 2.0;
                let mut d = Vec3::new(rnd(s + 3), rnd(s + 4), rnd(s + 5)) * 2.0 - 1.0;
                if (i + j as u64).is_multiple_of(4) {
                    d[j % 3] = 0.0;
                }
                if (i + j as u64).is_multiple_of(7) {
                    // On the plane of a face of the first child.
                    o[j % 3] = f64::from(kids[0].0.min[j % 3]);
                }
                Ray::new(o, d)
            });
            let t_max: [f32; PACKET] = std::array::from_fn(|j| if j % 3 == 0 { f32::INFINITY } else { 0.5 + 4.0 * rnd(i * 131 + 200 + j as u64) as f32 });
            let active = (i * 37 % 255) as u32 + 1;
            let (masks, nearest) = Lanes::new(&rays).enter(&node, active, 0.0, &t_max);
            for k in 0..WIDTH {
                assert_eq!(masks[k] & !active, 0, "packet {i}: an inactive ray entered child {k}");
                assert!(node.used(k) || masks[k] == 0, "packet {i}: an unused slot {k} entered");
                assert_eq!(masks[k] == 0, nearest[k] == f32::INFINITY, "packet {i}, child {k}: a nearest entry without rays");
            }
            // Each ray alone gets what it gets in the packet.
            for j in (0..PACKET).filter(|&j| active & (1 << j) != 0) {
                let (alone, _) = Lanes::new(&rays).enter(&node, 1 << j, 0.0, &t_max);
                for k in 0..WIDTH {
                    assert_eq!(alone[k], masks[k] & (1 << j), "packet {i}, ray {j}, child {k}: alone and in the packet");
                }
            }
            #[cfg(target_arch = "x86_64")]
            if crate::simd::Build::best().avx2() {
                let (m, d) = LanesAvx2::new(&rays).enter(&node, active, 0.0, &t_max);
                assert_eq!(m, masks, "packet {i}: the AVX2 build's rays");
                assert_eq!(d.map(f32::to_bits), nearest.map(f32::to_bits), "packet {i}: the AVX2 build's entry distances");
            }
        }
    }
}
