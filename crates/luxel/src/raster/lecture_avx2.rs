//! The lecture's fragment shader for row groups of a few whole triangles,
//! [`GROUPS`] groups at a time, written in AVX2 intrinsics: the same
//! operations in the same order as the lane loops of [`super::gl_exact`]
//! (no fused multiply-adds), so the two builds draw the same frames bit for
//! bit, but with control over what the compiler's vectoriser left to chance
//! (broadcasts, blends by lane mask, values kept in registers) and with the
//! groups' long chains of dependent arithmetic interleaved, so that the
//! processor overlaps them.
//!
//! Per group: the eight pixel centres; each lane's barycentric set-up and
//! corner varyings taken from its triangle by mask (up to three triangles,
//! no gathers); the perspective-correct weights; the interpolated normal
//! and eye direction; then lecture.frag.

#![allow(unsafe_code)]

use super::gl_exact::NEGLIGIBLE_COS_ALPHA;
use super::tiles::{Lanes, Parts, GROUPS, LANES};
use std::arch::x86_64::{
    __m256, _mm256_add_ps, _mm256_and_si256, _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_cmpeq_epi32, _mm256_div_ps, _mm256_loadu_ps, _mm256_max_ps, _mm256_min_ps,
    _mm256_mul_ps, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32, _mm256_setzero_ps, _mm256_sqrt_ps, _mm256_storeu_ps, _mm256_sub_ps, _mm256_xor_ps, _mm256_and_ps, _mm256_cmp_ps, _CMP_NLT_UQ,
};

/// One value of every group.
type V = [__m256; GROUPS];

/// lecture.frag for the row groups `groups`, their lanes' varyings from
/// `corners` (a triangle's vertices → their six varyings: normal and eye
/// direction), lit by the lecture's point light at `light`.
///
/// # Safety
/// The processor must have AVX2 (as [`crate::simd::Build::best`] checks).
#[target_feature(enable = "avx2,fma")]
#[must_use]
pub unsafe fn lecture_groups(groups: &[Parts<'_>; GROUPS], corners: impl Fn([u32; 3]) -> [[f32; 6]; 3], light: [f32; 3]) -> [[Lanes; 4]; GROUPS] {
    // SAFETY: the caller's processor has AVX2.
    unsafe { groups_inline(groups, corners, light) }
}

/// [`lecture_groups`] where the processor also has AVX-512 (VL): the same
/// 256-bit instructions, with the sixteen more vector registers its
/// encoding reaches (the four interleaved groups need them), so the same
/// results bit for bit.
///
/// # Safety
/// The processor must have AVX2, AVX-512F and AVX-512VL.
#[target_feature(enable = "avx2,fma,avx512f,avx512vl")]
#[must_use]
pub unsafe fn lecture_groups_avx512(groups: &[Parts<'_>; GROUPS], corners: impl Fn([u32; 3]) -> [[f32; 6]; 3], light: [f32; 3]) -> [[Lanes; 4]; GROUPS] {
    // SAFETY: the caller's processor has AVX2 (and more).
    unsafe { groups_inline(groups, corners, light) }
}

/// The body of [`lecture_groups`], inlined into each build.
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn groups_inline(groups: &[Parts<'_>; GROUPS], corners: impl Fn([u32; 3]) -> [[f32; 6]; 3], light: [f32; 3]) -> [[Lanes; 4]; GROUPS] {
    let splat = |x: f32| _mm256_set1_ps(x);
    if groups.iter().all(|g| g.len() == 1) {
        // One triangle per group: its set-up and corners broadcast where used.
        let data: [([f32; 9], [[f32; 6]; 3]); GROUPS] = std::array::from_fn(|g| {
            let p = groups[g].part(0);
            (p.plane, corners(p.vertices))
        });
        // SAFETY: the caller's processor has AVX2.
        return unsafe { shade(groups, |g, k| splat(data[g].0[k]), |g, j, k| splat(data[g].1[j][k]), light) };
    }
    // Each group's set-ups and corners: its first triangle's, then the others' by mask.
    let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let blended = |f: &Parts<'_>| {
        let first = f.part(0);
        let mut plane = first.plane.map(splat);
        let mut vary = corners(first.vertices).map(|c| c.map(splat));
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
        (plane, vary)
    };
    let sets: [([__m256; 9], [[__m256; 6]; 3]); GROUPS] = std::array::from_fn(|g| blended(&groups[g]));
    // SAFETY: the caller's processor has AVX2.
    unsafe { shade(groups, |g, k| sets[g].0[k], |g, j, k| sets[g].1[j][k], light) }
}

/// The weights, the varyings and lecture.frag for all groups at once, from
/// each group's barycentric set-up (`plane(g, k)`, lane by lane) and corner
/// varyings (`corner(g, vertex, k)`).
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn shade(groups: &[Parts<'_>; GROUPS], plane: impl Fn(usize, usize) -> __m256, corner: impl Fn(usize, usize, usize) -> __m256, light: [f32; 3]) -> [[Lanes; 4]; GROUPS] {
    let splat = |x: f32| _mm256_set1_ps(x);
    let windows = groups.map(|f| f.window());
    // SAFETY: the window arrays hold LANES = 8 floats each.
    let (wx, wy): (V, V) = unsafe { (std::array::from_fn(|g| _mm256_loadu_ps(windows[g][0].as_ptr())), std::array::from_fn(|g| _mm256_loadu_ps(windows[g][1].as_ptr()))) };
    // From here on every step is taken for all groups at once.
    #[inline(always)]
    fn map(f: impl Fn(usize) -> __m256) -> V {
        std::array::from_fn(f)
    }
    let add = |a: V, b: V| map(|g| _mm256_add_ps(a[g], b[g]));
    let sub = |a: V, b: V| map(|g| _mm256_sub_ps(a[g], b[g]));
    let mul = |a: V, b: V| map(|g| _mm256_mul_ps(a[g], b[g]));
    let div = |a: V, b: V| map(|g| _mm256_div_ps(a[g], b[g]));
    let all = |x: f32| [splat(x); GROUPS];
    let of = |k: usize| map(|g| plane(g, k));
    let one = all(1.0);
    // Perspective-correct weights (tiles::weights).
    let (dx, dy) = (sub(wx, of(0)), sub(wy, of(1)));
    let l1 = add(mul(of(2), dx), mul(of(3), dy));
    let l2 = add(mul(of(4), dx), mul(of(5), dy));
    let (a, b, c) = (mul(sub(sub(one, l1), l2), of(6)), mul(l1, of(7)), mul(l2, of(8)));
    let s = div(one, add(add(a, b), c));
    let (wa, wb, wc) = (mul(a, s), mul(b, s), mul(c, s));
    // The varyings (LectureShader::shade).
    let corner = |j: usize, k: usize| map(|g| corner(g, j, k));
    let v: [V; 6] = std::array::from_fn(|k| add(add(mul(wa, corner(0, k)), mul(wb, corner(1, k))), mul(wc, corner(2, k))));
    // lecture.frag (gl_exact::lecture_frag_lanes).
    let norm = |x: V, y: V, z: V| {
        let s = div(one, map(|g| _mm256_sqrt_ps(add(add(mul(x, x), mul(y, y)), mul(z, z))[g])));
        (mul(x, s), mul(y, s), mul(z, s))
    };
    let (ex, ey, ez) = (v[3], v[4], v[5]);
    let (nx, ny, nz) = norm(v[0], v[1], v[2]);
    let (lx, ly, lz) = norm(add(all(light[0]), ex), add(all(light[1]), ey), add(all(light[2]), ez));
    let (ex, ey, ez) = norm(ex, ey, ez);
    // Rust's clamp: NaN stays NaN (MAXPS and MINPS return their second operand when unordered).
    let clamp = |x: V| map(|g| _mm256_min_ps(splat(1.0), _mm256_max_ps(_mm256_setzero_ps(), x[g])));
    let d = add(add(mul(nx, lx), mul(ny, ly)), mul(nz, lz));
    let cos_theta = clamp(d);
    let neg = |x: V| map(|g| _mm256_xor_ps(x[g], splat(-0.0)));
    let twice_nl = mul(all(2.0), neg(d));
    let (rx, ry, rz) = (sub(neg(lx), mul(twice_nl, nx)), sub(neg(ly), mul(twice_nl, ny)), sub(neg(lz), mul(twice_nl, nz)));
    let s = clamp(add(add(mul(ex, rx), mul(ey, ry)), mul(ez, rz)));
    // Negligible values as zero (NaN stays: "not less than" holds for it).
    let mut s = map(|g| _mm256_and_ps(s[g], _mm256_cmp_ps::<_CMP_NLT_UQ>(s[g], splat(NEGLIGIBLE_COS_ALPHA))));
    for _ in 0..6 {
        s = mul(s, s);
    }
    let spec = mul(all(0.7), s);
    let red = add(all(0.2), spec);
    let green = add(add(all(0.2), cos_theta), spec);
    let alpha = add(add(one, cos_theta), s);
    std::array::from_fn(|g| {
        [red[g], green[g], green[g], alpha[g]].map(|x| {
            let mut row = [0f32; LANES];
            // SAFETY: the row holds LANES = 8 floats.
            unsafe { _mm256_storeu_ps(row.as_mut_ptr(), x) };
            row
        })
    })
}
