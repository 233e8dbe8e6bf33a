//! The lecture's fragment shader for a row group of a few whole triangles,
//! written in AVX2 intrinsics: the same operations in the same order as the
//! lane loops of [`super::gl_exact`] (no fused multiply-adds), so the two
//! builds draw the same frames bit for bit, but with control over what the
//! compiler's vectoriser left to chance (broadcasts, blends by lane mask,
//! values kept in registers).
//!
//! Per group: the eight pixel centres; each lane's barycentric set-up and
//! corner varyings taken from its triangle by mask (up to three triangles,
//! no gathers); the perspective-correct weights; the interpolated normal
//! and eye direction; then lecture.frag.

#![allow(unsafe_code)]

use super::tiles::{Lanes, Part, Parts, LANES};
use std::arch::x86_64::{
    __m256, _mm256_add_ps, _mm256_and_si256, _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_cmpeq_epi32, _mm256_div_ps, _mm256_loadu_ps, _mm256_max_ps, _mm256_min_ps,
    _mm256_mul_ps, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32, _mm256_setzero_ps, _mm256_sqrt_ps, _mm256_storeu_ps, _mm256_sub_ps, _mm256_xor_ps,
};

/// lecture.frag for the row group `f`, its lanes'
/// varyings from `corners` (a triangle's vertices → their six varyings:
/// normal and eye direction), lit by the lecture's point light at `light`.
///
/// # Safety
/// The processor must have AVX2 (as [`super::simd::simd_in_use`] checks).
#[target_feature(enable = "avx2,fma")]
#[inline]
#[must_use]
pub unsafe fn lecture_parts(f: &Parts<'_>, corners: impl Fn([u32; 3]) -> [[f32; 6]; 3], light: [f32; 3]) -> [Lanes; 4] {
    let splat = |x: f32| _mm256_set1_ps(x);
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    // The first part's set-up and corners, then the others' by mask.
    let first: Part = f.part(0);
    let mut plane: [__m256; 9] = first.plane.map(splat);
    let mut vary: [[__m256; 6]; 3] = corners(first.vertices).map(|c| c.map(splat));
    for p in 1..f.len() {
        let part = f.part(p);
        let take = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(part.lanes as i32), bits), bits));
        for (v, x) in plane.iter_mut().zip(part.plane) {
            *v = _mm256_blendv_ps(*v, splat(x), take);
        }
        for (vc, c) in vary.iter_mut().zip(corners(part.vertices)) {
            for (v, x) in vc.iter_mut().zip(c) {
                *v = _mm256_blendv_ps(*v, splat(x), take);
            }
        }
    }
    // SAFETY: the window arrays hold LANES = 8 floats each.
    let (wx, wy) = unsafe { (_mm256_loadu_ps(f.window[0].as_ptr()), _mm256_loadu_ps(f.window[1].as_ptr())) };
    let (add, sub, mul, div) = (_mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps, _mm256_div_ps);
    let one = splat(1.0);
    // Perspective-correct weights (tiles::weights).
    let (dx, dy) = (sub(wx, plane[0]), sub(wy, plane[1]));
    let l1 = add(mul(plane[2], dx), mul(plane[3], dy));
    let l2 = add(mul(plane[4], dx), mul(plane[5], dy));
    let (a, b, c) = (mul(sub(sub(one, l1), l2), plane[6]), mul(l1, plane[7]), mul(l2, plane[8]));
    let s = div(one, add(add(a, b), c));
    let (wa, wb, wc) = (mul(a, s), mul(b, s), mul(c, s));
    // The varyings (LectureShader::interpolate).
    let v: [__m256; 6] = std::array::from_fn(|k| add(add(mul(wa, vary[0][k]), mul(wb, vary[1][k])), mul(wc, vary[2][k])));
    // lecture.frag (gl_exact::lecture_frag_lanes).
    let norm = |x: __m256, y: __m256, z: __m256| {
        let s = div(one, _mm256_sqrt_ps(add(add(mul(x, x), mul(y, y)), mul(z, z))));
        (mul(x, s), mul(y, s), mul(z, s))
    };
    let (ex, ey, ez) = (v[3], v[4], v[5]);
    let (nx, ny, nz) = norm(v[0], v[1], v[2]);
    let (lx, ly, lz) = norm(add(splat(light[0]), ex), add(splat(light[1]), ey), add(splat(light[2]), ez));
    let (ex, ey, ez) = norm(ex, ey, ez);
    let zero = _mm256_setzero_ps();
    // Rust's clamp: NaN stays NaN (MAXPS and MINPS return their second operand when unordered).
    let clamp = |x: __m256| _mm256_min_ps(one, _mm256_max_ps(zero, x));
    let d = add(add(mul(nx, lx), mul(ny, ly)), mul(nz, lz));
    let cos_theta = clamp(d);
    let sign = splat(-0.0);
    let neg = |x: __m256| _mm256_xor_ps(x, sign);
    let twice_nl = mul(splat(2.0), neg(d));
    let (rx, ry, rz) = (sub(neg(lx), mul(twice_nl, nx)), sub(neg(ly), mul(twice_nl, ny)), sub(neg(lz), mul(twice_nl, nz)));
    let mut s = clamp(add(add(mul(ex, rx), mul(ey, ry)), mul(ez, rz)));
    for _ in 0..6 {
        s = mul(s, s);
    }
    let spec = mul(splat(0.7), s);
    let red = add(splat(0.2), spec);
    let green = add(add(splat(0.2), cos_theta), spec);
    let alpha = add(add(one, cos_theta), s);
    let mut out = [[0f32; LANES]; 4];
    for (o, x) in out.iter_mut().zip([red, green, green, alpha]) {
        // SAFETY: each output row holds LANES = 8 floats.
        unsafe { _mm256_storeu_ps(o.as_mut_ptr(), x) };
    }
    out
}
