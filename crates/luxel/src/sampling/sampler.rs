//! The samplers an integrator draws its numbers from: one sample at a time
//! ([`Sampler`]) or a packet's lanes at once ([`LaneSampler`]), giving
//! exactly the same numbers.

use super::rng::{mix64, pixel_pattern, Rng};
use super::sobol::{sobol_pair_bits, unit};
#[cfg(target_arch = "x86_64")]
use super::ONE_MINUS_EPSILON;

/// Which sequence feeds a path's random decisions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SamplerKind {
    /// Owen-scrambled Sobol (0,2)-sequence points, padded per pair of dimensions.
    #[default]
    Sobol,
    /// Independent uniform numbers.
    Independent,
}

impl SamplerKind {
    /// The scene-file spelling.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Sobol => "sobol",
            SamplerKind::Independent => "independent",
        }
    }
}

/// The numbers one pixel sample consumes, dimension after dimension.
///
/// `Sobol` is Burley's practical hash-based Owen scrambling (JCGT 2020) of
/// the first two Sobol dimensions — a (0, 2)-sequence — with the sample
/// index shuffled and each pair of dimensions scrambled by its own seed
/// ("padding"), so every pair of successive decisions of a path is
/// stratified across a pixel's samples. Both are a pure function of
/// (seed, pixel, sample index, dimension).
#[derive(Clone, Debug)]
pub enum Sampler {
    /// Padded, Owen-scrambled Sobol.
    Sobol {
        /// The sample's index within its pixel, bits reversed.
        index_reversed: u32,
        /// The pixel's seed.
        seed: u32,
        /// The next dimension.
        dim: u32,
        /// The second number of the current pair, once the first is taken.
        pending: Option<f64>,
    },
    /// Independent numbers.
    Independent(Rng),
}

impl Sampler {
    /// The sampler for sample `s` of pixel (x, y).
    #[must_use]
    pub fn new(kind: SamplerKind, seed: u64, x: u32, y: u32, s: u32) -> Self {
        match kind {
            SamplerKind::Sobol => Sampler::Sobol { index_reversed: s.reverse_bits(), seed: pixel_pattern(seed ^ 0x50b0_15ee, x, y), dim: 0, pending: None },
            SamplerKind::Independent => Sampler::Independent(Rng::for_sample(seed, x, y, s)),
        }
    }

    /// The next number in [0, 1).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        match self {
            Sampler::Independent(r) => r.next_f64(),
            Sampler::Sobol { index_reversed, seed, dim, pending } => {
                *dim += 1;
                if let Some(v) = pending.take() {
                    return v;
                }
                let (x, y) = sobol_pair_bits(*index_reversed, pair_seed(*seed, (*dim - 1) / 2));
                *pending = Some(unit(y));
                unit(x)
            }
        }
    }

    /// The next `out.len()` numbers, as many calls of
    /// [`Sampler::next_f64`] give them; but a Sobol sample's pairs are
    /// worked out eight at a time in lanes (in AVX2 where the processor
    /// has it).
    #[inline]
    pub fn fill(&mut self, out: &mut [f64]) {
        match self {
            Sampler::Independent(r) => out.iter_mut().for_each(|o| *o = r.next_f64()),
            Sampler::Sobol { index_reversed, seed, dim, pending } => {
                let mut k = 0;
                if let (Some(v), Some(first)) = (*pending, out.first_mut()) {
                    *first = v;
                    *pending = None;
                    *dim += 1;
                    k = 1;
                }
                // Whole pairs from here (`dim` is even), the last one's
                // second number kept where `out` ends halfway through it.
                let first_pair = *dim / 2;
                let rest = &mut out[k..];
                *dim += rest.len() as u32;
                let build = crate::simd::Build::best();
                let (mut done, mut pair) = (0, first_pair);
                while done < rest.len() {
                    let n = (rest.len() - done).min(2 * PAIR_LANES);
                    let mut seeds = [0; PAIR_LANES];
                    for (l, s) in seeds.iter_mut().enumerate().take(n.div_ceil(2)) {
                        *s = pair_seed(*seed, pair + l as u32);
                    }
                    let numbers = numbers_in_lanes(build, *index_reversed, &seeds);
                    rest[done..done + n].copy_from_slice(&numbers[..n]);
                    if n % 2 == 1 {
                        *pending = Some(numbers[n]);
                    }
                    done += n;
                    pair += PAIR_LANES as u32;
                }
            }
        }
    }

    /// Passes over the next `n` numbers, as `n` calls of
    /// [`Sampler::next_f64`] would, working out what it can leave out (a
    /// Sobol sample's numbers are a function of their dimension).
    #[inline]
    pub fn skip(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        let halfway = match self {
            Sampler::Independent(r) => {
                (0..n).for_each(|_| _ = r.next_f64());
                false
            }
            Sampler::Sobol { dim, pending, .. } => {
                // On from the start of the pair the skip ends in.
                let end = *dim + n as u32;
                *pending = None;
                *dim = end & !1;
                end % 2 == 1
            }
        };
        // Ending halfway through a pair: its first number is passed over
        // and its second kept.
        if halfway {
            self.next_f64();
        }
    }
}

/// The pairs [`Sampler::fill`] works out at once.
const PAIR_LANES: usize = 8;

/// The Sobol pairs of the sample whose reversed index is `index_reversed`
/// under the pair scrambles `seeds`, one pair a lane, as the numbers in
/// [0, 1) they give, pair after pair (`x₀ y₀ x₁ y₁ …`), in `build`: the
/// AVX2 build where the processor has it (the portable one has no 32-bit
/// lane multiply and emulates it; both give the same bits).
#[inline]
#[allow(unsafe_code)]
fn numbers_in_lanes(build: crate::simd::Build, index_reversed: u32, seeds: &[u32; PAIR_LANES]) -> [f64; 2 * PAIR_LANES] {
    #[cfg(target_arch = "x86_64")]
    if build.avx2() {
        // SAFETY: the AVX2 build is chosen only where the processor has AVX2 and FMA.
        return unsafe { numbers_avx2(index_reversed, seeds) };
    }
    let (xs, ys) = pairs_in_lanes(build, index_reversed, seeds);
    std::array::from_fn(|k| unit(if k % 2 == 0 { xs[k / 2] } else { ys[k / 2] }))
}

/// [`numbers_in_lanes`] in AVX2: the pairs' bits in lanes, then each four
/// turned into `f64` at once (a 32-bit fraction is exact in an `f64`, as
/// in [`unit`]: AVX2 converts only signed integers, so the top bit is
/// flipped and 2³¹ added back) and interleaved.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(unsafe_code)]
fn numbers_avx2(index_reversed: u32, seeds: &[u32; PAIR_LANES]) -> [f64; 2 * PAIR_LANES] {
    use std::arch::x86_64::*;
    let (xs, ys) = pair_bits(index_reversed, seeds);
    let mut out = [0.0; 2 * PAIR_LANES];
    let flip = _mm_set1_epi32(i32::MIN);
    let (half, scale, top) = (_mm256_set1_pd(2_147_483_648.0), _mm256_set1_pd(1.0 / 4_294_967_296.0), _mm256_set1_pd(ONE_MINUS_EPSILON));
    let to_unit = |bits: &[u32]| {
        // SAFETY: `bits` is four u32 (the callers take chunks of four).
        let v = unsafe { _mm_loadu_si128(bits.as_ptr().cast()) };
        let signed = _mm256_cvtepi32_pd(_mm_xor_si128(v, flip));
        _mm256_min_pd(_mm256_mul_pd(_mm256_add_pd(signed, half), scale), top)
    };
    for (q, (x4, y4)) in xs.chunks_exact(4).zip(ys.chunks_exact(4)).enumerate() {
        let (x, y) = (to_unit(x4), to_unit(y4));
        // (x₀ y₀ x₂ y₂) and (x₁ y₁ x₃ y₃), then in order.
        let (even, odd) = (_mm256_unpacklo_pd(x, y), _mm256_unpackhi_pd(x, y));
        // SAFETY: `out[8q .. 8q + 8]` is in bounds (two chunks of four pairs).
        unsafe {
            _mm256_storeu_pd(out.as_mut_ptr().add(8 * q), _mm256_permute2f128_pd::<0x20>(even, odd));
            _mm256_storeu_pd(out.as_mut_ptr().add(8 * q + 4), _mm256_permute2f128_pd::<0x31>(even, odd));
        }
    }
    out
}

/// The Sobol pairs' bits of [`numbers_in_lanes`], one pair a lane, in `build`.
#[inline]
fn pairs_in_lanes(build: crate::simd::Build, index_reversed: u32, seeds: &[u32; PAIR_LANES]) -> ([u32; PAIR_LANES], [u32; PAIR_LANES]) {
    build.run(|| pair_bits(index_reversed, seeds))
}

/// The lane loop of [`pairs_in_lanes`], inlined into each build's caller.
#[inline(always)]
fn pair_bits(index_reversed: u32, seeds: &[u32; PAIR_LANES]) -> ([u32; PAIR_LANES], [u32; PAIR_LANES]) {
    let (mut xs, mut ys) = ([0; PAIR_LANES], [0; PAIR_LANES]);
    for l in 0..PAIR_LANES {
        (xs[l], ys[l]) = sobol_pair_bits(index_reversed, seeds[l]);
    }
    (xs, ys)
}

/// The two numbers of sample `s` of pixel (x, y) that choose its instant
/// in the shutter and its wavelengths: a pair of dimensions of their own,
/// outside the path's (which are the same whether or not a render is
/// spectral or blurred), stratified across the pixel's samples.
#[inline(always)]
#[must_use]
pub fn time_and_wavelength(kind: SamplerKind, seed: u64, x: u32, y: u32, s: u32) -> (f64, f64) {
    match kind {
        SamplerKind::Sobol => {
            let (a, b) = sobol_pair_bits(s.reverse_bits(), pixel_pattern(seed ^ 0x7a3e_11c5, x, y));
            (unit(a), unit(b))
        }
        SamplerKind::Independent => {
            let mut r = Rng::for_sample(seed ^ 0x7a3e_11c5, x, y, s);
            (r.next_f64(), r.next_f64())
        }
    }
}

/// The scramble of pair `pair` of dimensions (dimensions 2·pair and
/// 2·pair + 1) for the pixel seed `seed`: each pair is its own padded
/// (0, 2)-sequence.
#[inline]
pub(super) fn pair_seed(seed: u32, pair: u32) -> u32 {
    (mix64(u64::from(seed) << 32 | u64::from(pair)) >> 16) as u32
}

/// [`Sampler`] for many samples of one pixel at once, in lanes (the
/// wavefronts of [`crate::integrators::packet`]): each sample is named by a
/// [`LaneSampler::key`], and [`LaneSampler::fill`] gives any run of
/// dimensions of eight (or `N`) samples together — exactly the numbers
/// `Sampler::new(kind, seed, x, y, s)` would give them in turn. Random
/// access to the dimensions is what lets paths at the same depth be packed
/// into lanes whatever samples they belong to.
#[derive(Clone, Copy, Debug)]
pub struct LaneSampler {
    kind: SamplerKind,
    /// The render's seed and the pixel (for independent numbers).
    seed: u64,
    pixel: (u32, u32),
    /// The pixel's Sobol seed.
    sobol_seed: u32,
}

impl LaneSampler {
    /// The sampler of pixel (x, y) under `seed`.
    #[must_use]
    pub fn new(kind: SamplerKind, seed: u64, x: u32, y: u32) -> Self {
        Self { kind, seed, pixel: (x, y), sobol_seed: pixel_pattern(seed ^ 0x50b0_15ee, x, y) }
    }

    /// The key of the pixel's sample `s`: its reversed index for Sobol, its
    /// generator's start for independent numbers.
    #[must_use]
    pub fn key(&self, s: u32) -> u64 {
        match self.kind {
            SamplerKind::Sobol => u64::from(s.reverse_bits()),
            SamplerKind::Independent => Rng::for_sample(self.seed, self.pixel.0, self.pixel.1, s).0,
        }
    }

    /// Dimensions `first ..` of the samples with keys `keys`, one array of
    /// lanes per dimension, as many as `out` holds — but for those whose
    /// bit is set in `unused` (bit `j` for dimension `first + j`), which
    /// are left as they are where that saves computing a pair.
    #[inline(always)]
    pub fn fill<const N: usize>(&self, first: u32, keys: &[u64; N], out: &mut [[f64; N]], unused: u64) {
        let len = out.len() as u32;
        let used = |dim: u32| (first..first + len).contains(&dim) && unused >> (dim - first) & 1 == 0;
        match self.kind {
            SamplerKind::Independent => {
                // SplitMix64 advances by a constant γ: number k (from 0) of a
                // generator that starts at z is the next of one at z + k·γ.
                for (j, o) in out.iter_mut().enumerate() {
                    let skip = 0x9e37_79b9_7f4a_7c15u64.wrapping_mul(u64::from(first) + j as u64);
                    for l in 0..N {
                        o[l] = Rng(keys[l].wrapping_add(skip)).next_f64();
                    }
                }
            }
            SamplerKind::Sobol => {
                let end = first + len;
                for pair in first / 2..end.div_ceil(2) {
                    if !used(2 * pair) && !used(2 * pair + 1) {
                        continue;
                    }
                    let s = pair_seed(self.sobol_seed, pair);
                    let (mut a, mut b) = ([0.0; N], [0.0; N]);
                    for l in 0..N {
                        let (x, y) = sobol_pair_bits(keys[l] as u32, s);
                        a[l] = unit(x);
                        b[l] = unit(y);
                    }
                    for (dim, v) in [(2 * pair, a), (2 * pair + 1, b)] {
                        if (first..end).contains(&dim) {
                            out[(dim - first) as usize] = v;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_drawn_in_runs_are_the_numbers_drawn_one_by_one() {
        for kind in [SamplerKind::Sobol, SamplerKind::Independent] {
            for s in [0, 1, 5, 1000] {
                let mut one = Sampler::new(kind, 3, 7, 9, s);
                let expected: Vec<f64> = (0..40).map(|_| one.next_f64()).collect();
                // Runs of every length, starting at odd and even dimensions.
                for runs in [&[1usize, 2, 3, 4, 5, 6, 7, 8, 4][..], &[0, 5, 0, 9, 1, 1, 3, 21], &[40]] {
                    let mut by_runs = Sampler::new(kind, 3, 7, 9, s);
                    let mut got = Vec::new();
                    for &n in runs {
                        let mut u = vec![0.0; n];
                        by_runs.fill(&mut u);
                        got.extend(u);
                    }
                    let n = got.len();
                    assert_eq!(got, expected[..n], "{kind:?}, sample {s}, runs {runs:?}");
                    // And one by one after the runs, from where they left off.
                    if n < 40 {
                        assert_eq!(by_runs.next_f64(), expected[n]);
                    }
                    if let Sampler::Sobol { dim, .. } = by_runs {
                        assert_eq!(dim as usize, n + usize::from(n < 40), "numbers drawn");
                    }
                }
            }
        }
    }

    #[test]
    fn a_skip_passes_over_exactly_the_numbers_it_is_asked_to() {
        for kind in [SamplerKind::Sobol, SamplerKind::Independent] {
            let mut one = Sampler::new(kind, 3, 7, 9, 5);
            let expected: Vec<f64> = (0..60).map(|_| one.next_f64()).collect();
            // (skipped, drawn) in turn, from odd and even dimensions, each
            // draw one by one or as a run.
            for steps in [&[(0usize, 3usize), (1, 2), (3, 1), (2, 5), (0, 0), (4, 4), (5, 3)][..], &[(1, 1), (1, 1), (7, 9), (6, 2)], &[(10, 10), (11, 0), (0, 1)]] {
                for as_run in [false, true] {
                    let mut s = Sampler::new(kind, 3, 7, 9, 5);
                    let mut at = 0;
                    for &(skipped, drawn) in steps {
                        s.skip(skipped);
                        at += skipped;
                        let got: Vec<f64> = if as_run {
                            let mut u = vec![0.0; drawn];
                            s.fill(&mut u);
                            u
                        } else {
                            (0..drawn).map(|_| s.next_f64()).collect()
                        };
                        assert_eq!(got, expected[at..at + drawn], "{kind:?}, steps {steps:?}, as a run: {as_run}");
                        at += drawn;
                    }
                    assert_eq!(s.next_f64(), expected[at], "{kind:?}: on from where the steps left off");
                }
            }
        }
    }

    #[test]
    fn both_builds_work_out_the_pairs_bit_for_bit() {
        let mut rng = Rng::for_sample(1, 2, 3, 4);
        for _ in 0..1000 {
            let index = (rng.next_f64() * 4_294_967_296.0) as u32;
            let seeds: [u32; PAIR_LANES] = std::array::from_fn(|_| (rng.next_f64() * 4_294_967_296.0) as u32);
            let one_by_one: ([u32; PAIR_LANES], [u32; PAIR_LANES]) = (seeds.map(|s| sobol_pair_bits(index, s).0), seeds.map(|s| sobol_pair_bits(index, s).1));
            let numbers: [f64; 2 * PAIR_LANES] = std::array::from_fn(|k| unit(if k % 2 == 0 { one_by_one.0[k / 2] } else { one_by_one.1[k / 2] }));
            for build in [crate::simd::Build::PORTABLE, crate::simd::Build::best()] {
                assert_eq!(pairs_in_lanes(build, index, &seeds), one_by_one, "{build:?}");
                assert_eq!(numbers_in_lanes(build, index, &seeds).map(f64::to_bits), numbers.map(f64::to_bits), "{build:?}");
            }
        }
    }
}
