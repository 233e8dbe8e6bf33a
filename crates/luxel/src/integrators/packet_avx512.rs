//! The packet tracer's two hottest loops — which surface each of eight rays
//! meets first, and whether anything lies on each of eight shadow segments
//! — in AVX-512 intrinsics, in `f32`: one register holds the eight rays
//! twice over, against two primitives at once ([`PlanarPair`]), so each
//! instruction does sixteen ray–primitive tests.
//!
//! Only the choice is made in `f32`: the distance to the chosen surface is
//! then computed in `f64` from its plane (`PacketScene::bounce`), so hit
//! points keep full precision. `f32` can choose otherwise than `f64` only
//! for a ray within about 10⁻⁷ of a primitive's edge (relative to the
//! scene's size), so the image differs from the other builds' in a few
//! samples, by no more than their noise (a test checks that).

#![allow(unsafe_code)]

use super::packet::{Ids, Lanes, Mask, Planar, Vec3s, LANES, NONE};
use core::arch::x86_64::*;

/// Sixteen `f32` lanes: the eight rays, twice.
type V = __m512;

/// Two primitives in `f32` lanes, the first in lanes 0–7 and the second in
/// lanes 8–15 (a lone last primitive is paired with one that nothing meets).
#[derive(Clone, Debug)]
pub(super) struct PlanarPair {
    normal: [[f32; 16]; 3],
    dual_u: [[f32; 16]; 3],
    dual_v: [[f32; 16]; 3],
    offsets: [[f32; 16]; 3],
    limit: [f32; 16],
    id: [u32; 16],
}

impl PlanarPair {
    /// `primitives` (with their indices), two by two.
    pub(super) fn pairs(primitives: &[(u64, Planar)]) -> Vec<PlanarPair> {
        primitives
            .chunks(2)
            .map(|two| {
                let mut p = PlanarPair { normal: [[0.0; 16]; 3], dual_u: [[0.0; 16]; 3], dual_v: [[0.0; 16]; 3], offsets: [[-1.0; 16]; 3], limit: [-1.0; 16], id: [u32::MAX; 16] };
                for (half, (k, q)) in two.iter().enumerate() {
                    for l in half * 8..half * 8 + 8 {
                        for a in 0..3 {
                            p.normal[a][l] = q.normal[a] as f32;
                            p.dual_u[a][l] = q.dual_u[a] as f32;
                            p.dual_v[a][l] = q.dual_v[a] as f32;
                            p.offsets[a][l] = q.offsets[a] as f32;
                        }
                        p.limit[l] = q.limit as f32;
                        p.id[l] = *k as u32;
                    }
                }
                p
            })
            .collect()
    }
}

#[inline(always)]
fn load(a: &[f32; 16]) -> V {
    // SAFETY: `a` is sixteen `f32`s; an unaligned load.
    unsafe { _mm512_loadu_ps(a.as_ptr()) }
}

#[inline(always)]
fn load_ids(a: &[u32; 16]) -> __m512i {
    // SAFETY: `a` is sixteen `u32`s; an unaligned load.
    unsafe { _mm512_loadu_epi32(a.as_ptr().cast()) }
}

#[inline(always)]
fn mask_of(m: &Mask) -> __mmask16 {
    let k = m.iter().enumerate().fold(0u16, |k, (l, &b)| k | (u16::from(b) << l));
    k | (k << 8)
}

/// Eight `f64` lanes as sixteen `f32` lanes, twice over.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn twice(a: &Lanes) -> V {
    // SAFETY: `a` is eight `f64`s; an unaligned load.
    let x = _mm512_cvtpd_ps(unsafe { _mm512_loadu_pd(a.as_ptr()) });
    _mm512_insertf32x8::<1>(_mm512_castps256_ps512(x), x)
}

/// Eight 64-bit ids as sixteen 32-bit lanes, twice over (`NONE` becomes `u32::MAX`).
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn ids_twice(a: &Ids) -> __m512i {
    // SAFETY: `a` is eight `u64`s; an unaligned load.
    let x = _mm512_cvtepi64_epi32(unsafe { _mm512_loadu_epi64(a.as_ptr().cast()) });
    _mm512_inserti32x8::<1>(_mm512_castsi256_si512(x), x)
}

/// A ray (origin, direction) per lane, twice over.
struct Rays {
    o: [V; 3],
    d: [V; 3],
}

impl Rays {
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx512vl")]
    fn new(o: &Vec3s, d: &Vec3s) -> Self {
        Self { o: [twice(&o[0]), twice(&o[1]), twice(&o[2])], d: [twice(&d[0]), twice(&d[1]), twice(&d[2])] }
    }

    /// `Planar::hit` in `f32` lanes against a pair: `(t_num, t_den, inside)`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
    fn hit(&self, p: &PlanarPair) -> (V, V, __mmask16) {
        let dot = |a: &[[f32; 16]; 3], b: &[V; 3]| _mm512_fmadd_ps(load(&a[2]), b[2], _mm512_fmadd_ps(load(&a[1]), b[1], _mm512_mul_ps(load(&a[0]), b[0])));
        let sign_bit = _mm512_set1_ps(-0.0);
        let den = dot(&p.normal, &self.d);
        let t_num = _mm512_xor_ps(_mm512_sub_ps(load(&p.offsets[0]), dot(&p.normal, &self.o)), _mm512_and_ps(den, sign_bit));
        let t_den = _mm512_andnot_ps(sign_bit, den);
        let a = _mm512_fmadd_ps(_mm512_sub_ps(dot(&p.dual_u, &self.o), load(&p.offsets[1])), t_den, _mm512_mul_ps(t_num, dot(&p.dual_u, &self.d)));
        let b = _mm512_fmadd_ps(_mm512_sub_ps(dot(&p.dual_v, &self.o), load(&p.offsets[2])), t_den, _mm512_mul_ps(t_num, dot(&p.dual_v, &self.d)));
        let zero = _mm512_setzero_ps();
        let mut inside = _mm512_cmp_ps_mask::<_CMP_GT_OQ>(t_num, zero);
        inside = _mm512_mask_cmp_ps_mask::<_CMP_GE_OQ>(inside, a, zero);
        inside = _mm512_mask_cmp_ps_mask::<_CMP_GE_OQ>(inside, b, zero);
        inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(inside, a, t_den);
        inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(inside, b, t_den);
        inside = _mm512_mask_cmp_ps_mask::<_CMP_LE_OQ>(inside, _mm512_add_ps(a, b), _mm512_mul_ps(load(&p.limit), t_den));
        (t_num, t_den, inside)
    }
}

/// `PacketScene::nearest`: the primitive (not `exclude`) each alive lane's
/// ray meets first, or `NONE`.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
pub(super) fn nearest(pairs: &[PlanarPair], o: &Vec3s, d: &Vec3s, exclude: &Ids, alive: &Mask) -> Ids {
    let rays = Rays::new(o, d);
    let exclude = ids_twice(exclude);
    let mut num = _mm512_mask_blend_ps(mask_of(alive), _mm512_set1_ps(-1.0), _mm512_set1_ps(f32::INFINITY));
    let mut den = _mm512_set1_ps(1.0);
    let mut id = _mm512_set1_epi32(-1);
    for p in pairs {
        let (t_num, t_den, inside) = rays.hit(p);
        let k = load_ids(&p.id);
        let mut hit = _mm512_mask_cmp_ps_mask::<_CMP_LT_OQ>(inside, _mm512_mul_ps(t_num, den), _mm512_mul_ps(num, t_den));
        hit = _mm512_mask_cmpneq_epi32_mask(hit, exclude, k);
        num = _mm512_mask_blend_ps(hit, num, t_num);
        den = _mm512_mask_blend_ps(hit, den, t_den);
        id = _mm512_mask_blend_epi32(hit, id, k);
    }
    // The two halves' winners: the second where it is nearer, or as near
    // with the lower index (as one pass in index order would choose).
    let (num_a, num_b) = (_mm512_castps512_ps256(num), _mm512_extractf32x8_ps::<1>(num));
    let (den_a, den_b) = (_mm512_castps512_ps256(den), _mm512_extractf32x8_ps::<1>(den));
    let (id_a, id_b) = (_mm512_castsi512_si256(id), _mm512_extracti32x8_epi32::<1>(id));
    let (ka, kb) = (_mm256_mul_ps(num_b, den_a), _mm256_mul_ps(num_a, den_b));
    let nearer = _mm256_cmp_ps_mask::<_CMP_LT_OQ>(ka, kb) | (_mm256_cmp_ps_mask::<_CMP_EQ_OQ>(ka, kb) & _mm256_cmplt_epu32_mask(id_b, id_a));
    let chosen = _mm256_mask_blend_epi32(nearer, id_a, id_b);
    let mut out = [0u32; LANES];
    // SAFETY: eight `u32`s; an unaligned store.
    unsafe { _mm256_storeu_epi32(out.as_mut_ptr().cast(), chosen) };
    out.map(|k| if k == u32::MAX { NONE } else { u64::from(k) })
}

/// The shadow test of `PacketScene::next_event`: each lane's `dist`
/// becomes −1 where a primitive of `pairs` other than `skip` and the lane's
/// own `id` lies on its segment (a ray parameter in (0, dist)).
#[inline]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
pub(super) fn occlude(pairs: &[PlanarPair], skip: u64, o: &Vec3s, d: &Vec3s, id: &Ids, dist: &mut Lanes) {
    let rays = Rays::new(o, d);
    let own = ids_twice(id);
    let skip = _mm512_set1_epi32(skip as u32 as i32);
    let mut far = twice(dist);
    for p in pairs {
        let (t_num, t_den, inside) = rays.hit(p);
        let k = load_ids(&p.id);
        let mut blocked = _mm512_mask_cmp_ps_mask::<_CMP_LT_OQ>(inside, t_num, _mm512_mul_ps(far, t_den));
        blocked = _mm512_mask_cmpneq_epi32_mask(blocked, own, k);
        blocked = _mm512_mask_cmpneq_epi32_mask(blocked, skip, k);
        far = _mm512_mask_blend_ps(blocked, far, _mm512_set1_ps(-1.0));
    }
    // Blocked where either half found an occluder.
    let blocked = _mm512_cmp_ps_mask::<_CMP_LT_OQ>(far, _mm512_setzero_ps());
    let either = (blocked | (blocked >> 8)) as u8;
    for (l, dist) in dist.iter_mut().enumerate() {
        if either >> l & 1 == 1 {
            *dist = -1.0;
        }
    }
}
