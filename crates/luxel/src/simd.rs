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

/// Which build of the lane loops runs: the AVX2 one (where the processor
/// has AVX2 and FMA) or the portable one. Chosen per render
/// ([`crate::job::RenderOptions::portable`]) and handed down, so no global
/// state decides it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Build {
    avx2: bool,
}

impl Build {
    /// The portable (SSE2) build.
    pub const PORTABLE: Build = Build { avx2: false };

    /// The fastest build this processor runs.
    #[must_use]
    pub fn best() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            return Build { avx2: true };
        }
        Build::PORTABLE
    }

    /// The portable build when `portable` is asked for, else the best.
    #[must_use]
    pub fn chosen(portable: bool) -> Self {
        if portable { Build::PORTABLE } else { Build::best() }
    }

    /// Whether this is the AVX2 build (the processor then has AVX2 and FMA).
    #[inline]
    #[must_use]
    pub fn avx2(self) -> bool {
        self.avx2
    }

    /// Runs `work`, compiled for AVX2 and FMA in the AVX2 build.
    /// The compiler must inline `work` into the AVX2 function for this to
    /// help: fine for small loops whose callees are `#[inline]`; a large body
    /// needs its own `#[target_feature]` twin (as the tile loop has).
    #[inline(always)]
    #[allow(unsafe_code)]
    pub fn run<R>(self, work: impl FnOnce() -> R) -> R {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            #[target_feature(enable = "avx2,fma")]
            fn avx2<R>(work: impl FnOnce() -> R) -> R {
                work()
            }
            // SAFETY: `avx2` is set only by `best`, where the processor has the features.
            return unsafe { avx2(work) };
        }
        work()
    }
}

impl Default for Build {
    fn default() -> Self {
        Build::best()
    }
}

