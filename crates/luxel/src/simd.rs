//! Run-time dispatch to code compiled for AVX2 with FMA: the rasteriser's
//! hot loops (vertex stage, set-up and binning, tiles) and the path
//! tracer's packets ([`crate::integrators::packet`]) are written once, as
//! lane-wise loops over arrays, and compiled twice — for the portable
//! x86-64 baseline (SSE2) and for AVX2 — and the AVX2 build runs where the
//! processor has it. Fused multiply-adds appear only where the code asks
//! for them (`mul_add`, which the portable build computes in software with
//! the same correctly rounded result), so both builds give the same images
//! bit for bit. The path tracer's packets differ: their AVX2 and AVX-512
//! builds fuse multiply-adds and the portable one does not, and the
//! AVX-512 build chooses the surface a ray meets in `f32`
//! (`integrators::packet_avx512`), so their images agree to rounding but
//! for the few samples whose rays pass within about 10⁻⁷ of an edge.

use std::sync::atomic::{AtomicBool, Ordering};

/// Whether [`use_portable_code`] asked for the portable build.
static PORTABLE: AtomicBool = AtomicBool::new(false);

/// Makes every later frame use the portable build even where the processor
/// has AVX2 (`false` undoes it). Both give the same images bit for bit;
/// tests check that.
pub fn use_portable_code(portable: bool) {
    PORTABLE.store(portable, Ordering::Relaxed);
}

/// Whether frames are drawn by the AVX2 build.
#[must_use]
pub fn simd_in_use() -> bool {
    #[cfg(target_arch = "x86_64")]
    if !PORTABLE.load(Ordering::Relaxed)
        && std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
    {
        return true;
    }
    false
}

/// Runs `work`, compiled for AVX2 and FMA where the processor has them.
/// The compiler must inline `work` into the AVX2 function for this to
/// help: fine for small loops whose callees are `#[inline]`; a large body
/// needs its own `#[target_feature]` twin (as the tile loop has).
#[inline(always)]
#[allow(unsafe_code)]
pub fn with_simd<R>(work: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if simd_in_use() {
        #[target_feature(enable = "avx2,fma")]
        fn avx2<R>(work: impl FnOnce() -> R) -> R {
            work()
        }
        // SAFETY: the processor has the features `avx2` is compiled for.
        return unsafe { avx2(work) };
    }
    work()
}
