//! The packet tracer's two hottest loops — the nearest surface along eight
//! rays and the shadow test of eight segments — in AVX-512 intrinsics.
//!
//! Written as loops over lanes ([`super::packet`]), the compiler keeps the
//! running nearest distance in memory and updates it by masked stores,
//! which the next primitive's loads cannot take from the store buffer; each
//! primitive then waits for the last. Here it stays in registers. The
//! operations are those of `Planar::hit`, in its order and with its fused
//! multiply-adds, so both give the same bits (a test checks that).

#![allow(unsafe_code)]

use super::packet::{Ids, Lanes, Mask, Planar, Vec3s, LANES, NONE};
use core::arch::x86_64::*;

/// Eight lanes of `f64`.
type V = __m512d;

#[inline(always)]
fn load(a: &Lanes) -> V {
    // SAFETY: `a` is eight `f64`s; an unaligned load.
    unsafe { _mm512_loadu_pd(a.as_ptr()) }
}

#[inline(always)]
fn mask_of(m: &Mask) -> __mmask8 {
    m.iter().enumerate().fold(0u8, |k, (l, &b)| k | (u8::from(b) << l))
}

/// A ray (origin, direction) per lane.
struct Rays {
    o: [V; 3],
    d: [V; 3],
}

impl Rays {
    #[inline(always)]
    fn new(o: &Vec3s, d: &Vec3s) -> Self {
        Self { o: [load(&o[0]), load(&o[1]), load(&o[2])], d: [load(&d[0]), load(&d[1]), load(&d[2])] }
    }

    /// `Planar::hit` in lanes: `(t_num, t_den, inside)`.
    #[inline]
    #[target_feature(enable = "avx512f,avx512dq,fma")]
    fn hit(&self, p: &Planar) -> (V, V, __mmask8) {
        let s = _mm512_set1_pd;
        // `packet::dot`: (x x' fused with y y') fused with z z'.
        let dot = |a: [f64; 3], b: &[V; 3]| _mm512_fmadd_pd(s(a[2]), b[2], _mm512_fmadd_pd(s(a[1]), b[1], _mm512_mul_pd(s(a[0]), b[0])));
        let (n, du, dv) = (p.normal.to_array(), p.dual_u.to_array(), p.dual_v.to_array());
        let sign_bit = s(-0.0);
        let den = dot(n, &self.d);
        // × copysign(1, den) is a flip of the sign bit: the same bits.
        let t_num = _mm512_xor_pd(_mm512_sub_pd(s(p.offsets[0]), dot(n, &self.o)), _mm512_and_pd(den, sign_bit));
        let t_den = _mm512_andnot_pd(sign_bit, den);
        let a = _mm512_fmadd_pd(_mm512_sub_pd(dot(du, &self.o), s(p.offsets[1])), t_den, _mm512_mul_pd(t_num, dot(du, &self.d)));
        let b = _mm512_fmadd_pd(_mm512_sub_pd(dot(dv, &self.o), s(p.offsets[2])), t_den, _mm512_mul_pd(t_num, dot(dv, &self.d)));
        let zero = _mm512_setzero_pd();
        let mut inside = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(t_num, zero);
        inside = _mm512_mask_cmp_pd_mask::<_CMP_GE_OQ>(inside, a, zero);
        inside = _mm512_mask_cmp_pd_mask::<_CMP_GE_OQ>(inside, b, zero);
        inside = _mm512_mask_cmp_pd_mask::<_CMP_LE_OQ>(inside, a, t_den);
        inside = _mm512_mask_cmp_pd_mask::<_CMP_LE_OQ>(inside, b, t_den);
        inside = _mm512_mask_cmp_pd_mask::<_CMP_LE_OQ>(inside, _mm512_add_pd(a, b), _mm512_mul_pd(s(p.limit), t_den));
        (t_num, t_den, inside)
    }
}

/// `PacketScene::nearest`: the nearest primitive (not `exclude`) along each
/// alive lane's ray, and its distance.
#[inline]
#[target_feature(enable = "avx512f,avx512dq,fma")]
pub(super) fn nearest(planar: &[Planar], o: &Vec3s, d: &Vec3s, exclude: &Ids, alive: &Mask) -> (Lanes, Ids) {
    let rays = Rays::new(o, d);
    // SAFETY: `exclude` is eight `u64`s; an unaligned load.
    let exclude = unsafe { _mm512_loadu_epi64(exclude.as_ptr().cast()) };
    let mut num = _mm512_mask_blend_pd(mask_of(alive), _mm512_set1_pd(-1.0), _mm512_set1_pd(f64::INFINITY));
    let mut den = _mm512_set1_pd(1.0);
    let mut id = _mm512_set1_epi64(NONE as i64);
    for (k, p) in planar.iter().enumerate() {
        let (t_num, t_den, inside) = rays.hit(p);
        let k = _mm512_set1_epi64(k as i64);
        let mut hit = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(inside, _mm512_mul_pd(t_num, den), _mm512_mul_pd(num, t_den));
        hit = _mm512_mask_cmpneq_epi64_mask(hit, exclude, k);
        num = _mm512_mask_blend_pd(hit, num, t_num);
        den = _mm512_mask_blend_pd(hit, den, t_den);
        id = _mm512_mask_blend_epi64(hit, id, k);
    }
    let (mut t, mut ids) = ([0.0; LANES], [0u64; LANES]);
    // SAFETY: eight `f64`s and eight `u64`s; unaligned stores.
    unsafe {
        _mm512_storeu_pd(t.as_mut_ptr(), _mm512_div_pd(num, den));
        _mm512_storeu_epi64(ids.as_mut_ptr().cast(), id);
    }
    (t, ids)
}

/// The shadow test of `PacketScene::next_event`: each lane's distance
/// `dist` becomes −1 where a primitive of `occluders` other than `skip` and
/// the lane's own `id` lies on its segment (a ray parameter in (0, dist)).
#[inline]
#[target_feature(enable = "avx512f,avx512dq,fma")]
pub(super) fn occlude(occluders: &[(u64, Planar)], skip: u64, o: &Vec3s, d: &Vec3s, id: &Ids, dist: &mut Lanes) {
    let rays = Rays::new(o, d);
    // SAFETY: `id` is eight `u64`s; an unaligned load.
    let id = unsafe { _mm512_loadu_epi64(id.as_ptr().cast()) };
    let mut far = load(dist);
    for &(k, ref p) in occluders {
        if k == skip {
            continue;
        }
        let (t_num, t_den, inside) = rays.hit(p);
        let mut blocked = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(inside, t_num, _mm512_mul_pd(far, t_den));
        blocked = _mm512_mask_cmpneq_epi64_mask(blocked, id, _mm512_set1_epi64(k as i64));
        far = _mm512_mask_blend_pd(blocked, far, _mm512_set1_pd(-1.0));
    }
    // SAFETY: eight `f64`s; an unaligned store.
    unsafe { _mm512_storeu_pd(dist.as_mut_ptr(), far) };
}
