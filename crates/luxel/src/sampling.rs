//! Sample placement: stratified pixel samples and a small deterministic
//! random number generator.
//!
//! Every random decision is a pure function of (seed, pixel, sample index),
//! so an image does not depend on how pixels are spread over threads.

/// Kensler's hash-based permutation of `0..len` (*Correlated Multi-Jittered
/// Sampling*, Pixar tech memo 13-01): element `i` of permutation `pattern`.
#[inline]
#[must_use]
pub fn permute(i: u32, len: u32, pattern: u32) -> u32 {
    permute_within(i, len, mask_of(len), pattern)
}

/// The smallest `2ᵏ − 1` at least `len − 1`: the bits [`permute`] hashes.
#[inline]
fn mask_of(len: u32) -> u32 {
    let mut w = len - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    w
}

/// [`permute`] with `w = mask_of(len)` given.
#[inline]
fn permute_within(mut i: u32, len: u32, w: u32, pattern: u32) -> u32 {
    debug_assert!(len > 0 && i < len);
    let p = pattern;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < len {
            return modulo(i.wrapping_add(p), len);
        }
    }
}

/// `x % len`, by a mask where `len` is a power of two (sample counts
/// usually are; the same result without a division).
#[inline]
fn modulo(x: u32, len: u32) -> u32 {
    if len.is_power_of_two() { x & (len - 1) } else { x % len }
}

/// `x / d`, by the exact reciprocal where `d` is a power of two (the same
/// result without a division).
#[inline]
fn divide(x: f64, d: u32) -> f64 {
    if d.is_power_of_two() { x * f64::from_bits(u64::from(1023 - d.trailing_zeros()) << 52) } else { x / f64::from(d) }
}

/// Kensler's hashed uniform float in [0, 1) for index `i` and pattern `p`.
#[inline]
#[must_use]
pub fn hash_float(mut i: u32, p: u32) -> f64 {
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i = i.wrapping_mul(0xb365_34e5);
    i ^= i >> 12;
    i ^= i >> 21;
    i = i.wrapping_mul(0x93fc_4795);
    i ^= 0xdf6e_307f;
    i ^= i >> 17;
    i = i.wrapping_mul(1 | p >> 18);
    f64::from(i) * (1.0 / 4_294_967_296.0)
}

/// Sample `s` of `n` correlated multi-jittered points in [0, 1)²: stratified
/// in both a √n × √n grid and in n strips along each axis, for any `n`.
#[inline]
#[must_use]
pub fn cmj(s: u32, n: u32, pattern: u32) -> (f64, f64) {
    Cmj::new(n).sample(s, pattern)
}

/// [`cmj`] for one sample count, its grid worked out once (for the many
/// samples of a pixel).
#[derive(Clone, Copy, Debug)]
pub struct Cmj {
    n: u32,
    /// Columns and rows of the grid.
    m: u32,
    rows: u32,
    /// [`permute`]'s masks for `n`, `m` and `rows`.
    masks: [u32; 3],
}

impl Cmj {
    /// The points for `n` samples.
    #[must_use]
    pub fn new(n: u32) -> Self {
        let m = (f64::from(n).sqrt() as u32).max(1);
        let rows = n.div_ceil(m);
        Self { n, m, rows, masks: [mask_of(n), mask_of(m), mask_of(rows)] }
    }

    /// Point `s` of pattern `pattern`: exactly `cmj(s, n, pattern)`.
    #[inline]
    #[must_use]
    pub fn sample(&self, s: u32, pattern: u32) -> (f64, f64) {
        let Self { n, m, rows, masks } = *self;
        debug_assert!(s < n);
        let s = permute_within(s, n, masks[0], pattern.wrapping_mul(0x5163_3e2d));
        let (column, row) = if m.is_power_of_two() { (s & (m - 1), s >> m.trailing_zeros()) } else { (s % m, s / m) };
        let sx = permute_within(column, m, masks[1], pattern.wrapping_mul(0x68bc_21eb));
        let sy = permute_within(row, rows, masks[2], pattern.wrapping_mul(0x02e5_be93));
        let jx = hash_float(s, pattern.wrapping_mul(0x967a_889b));
        let jy = hash_float(s, pattern.wrapping_mul(0x368c_c8b7));
        let x = divide(f64::from(sx) + divide(f64::from(sy) + jx, rows), m);
        let y = divide(f64::from(s) + jy, n);
        (x.min(ONE_MINUS_EPSILON), y.min(ONE_MINUS_EPSILON))
    }
}

/// The largest `f64` below 1.
pub const ONE_MINUS_EPSILON: f64 = 1.0 - f64::EPSILON / 2.0;

/// A 64-bit mix (SplitMix64's finaliser): decorrelates seeds and indices.
#[inline]
#[must_use]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The 32-bit pattern number of one pixel under one seed.
#[inline]
#[must_use]
pub fn pixel_pattern(seed: u64, x: u32, y: u32) -> u32 {
    let key = mix64(seed ^ mix64((u64::from(y) << 32) | u64::from(x)));
    (key ^ (key >> 32)) as u32
}

/// A small, fast random number generator (SplitMix64) for the decisions a
/// path makes; seeded per pixel sample so images do not depend on threads.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// The generator for sample `s` of pixel (x, y) under `seed`.
    #[must_use]
    pub fn for_sample(seed: u64, x: u32, y: u32, s: u32) -> Self {
        Self(mix64(seed ^ mix64((u64::from(y) << 40) ^ (u64::from(x) << 20) ^ u64::from(s) ^ 0x9e37_79b9)))
    }

    /// The next uniform number in [0, 1).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        (mix64(self.0) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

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
}

/// The scramble of pair `pair` of dimensions (dimensions 2·pair and
/// 2·pair + 1) for the pixel seed `seed`: each pair is its own padded
/// (0, 2)-sequence.
#[inline]
fn pair_seed(seed: u32, pair: u32) -> u32 {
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

/// Point `index` of the Owen-scrambled Sobol (0, 2)-sequence of `seed`
/// (Burley 2020): every prefix of a power-of-two length is stratified in
/// every elementary interval of that area, so it suits sample counts not
/// known in advance. The pairs of [`Sampler`] are this sequence.
#[must_use]
pub fn sobol_pair(index: u32, seed: u32) -> (f64, f64) {
    let (x, y) = sobol_pair_bits(index.reverse_bits(), seed);
    (unit(x), unit(y))
}

/// [`sobol_pair`] as 32-bit fractions, from the index's reversed bits:
/// the shuffled index `i = nested_uniform_scramble(index, seed)`, then
/// `nested_uniform_scramble(reverse(i), ·)` and
/// `nested_uniform_scramble(sobol_dim1(i), ·)`, with the bit reversals that
/// cancel left out.
#[inline]
fn sobol_pair_bits(index_reversed: u32, seed: u32) -> (u32, u32) {
    let i = laine_karras_permutation(index_reversed, seed).reverse_bits();
    let x = laine_karras_permutation(i, seed.wrapping_mul(0x9e37_79b9).wrapping_add(1)).reverse_bits();
    let y = laine_karras_permutation(sobol_dim1_reversed(i), seed.wrapping_mul(0x9e37_79b9).wrapping_add(2)).reverse_bits();
    (x, y)
}

/// A 32-bit fraction as an `f64` in [0, 1).
#[inline]
fn unit(x: u32) -> f64 {
    (f64::from(x) * (1.0 / 4_294_967_296.0)).min(ONE_MINUS_EPSILON)
}

/// The second Sobol dimension of index `i` (as a 32-bit fraction).
#[inline]
#[must_use]
pub fn sobol_dim1(i: u32) -> u32 {
    sobol_dim1_reversed(i).reverse_bits()
}

/// [`sobol_dim1`] with its bits reversed (what Owen scrambling works on).
/// The generator matrix of the second dimension is Pascal's triangle mod 2:
/// index bit k adds output bit j (counted from the binary point) where
/// C(k, j) is odd, that is (Lucas) where the bits of j are a subset of
/// those of k. So output bit j is the parity of the index bits at the
/// supersets of j — the superset (zeta) transform over the five bits of a
/// bit position, one shift-mask-xor step per bit, with no table, so it
/// vectorises in lanes.
#[inline]
fn sobol_dim1_reversed(mut x: u32) -> u32 {
    x ^= (x >> 1) & 0x5555_5555;
    x ^= (x >> 2) & 0x3333_3333;
    x ^= (x >> 4) & 0x0f0f_0f0f;
    x ^= (x >> 8) & 0x00ff_00ff;
    x ^= (x >> 16) & 0x0000_ffff;
    x
}

/// Laine and Karras' hash, as refined by Burley: an Owen scramble of the
/// bits of `x` from the top (applied to the reversed bits).
#[inline]
fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// Nested uniform (Owen) scrambling of a 32-bit fraction.
#[inline]
#[must_use]
pub fn nested_uniform_scramble(x: u32, seed: u32) -> u32 {
    laine_karras_permutation(x.reverse_bits(), seed).reverse_bits()
}

/// A direction on the hemisphere around +z with density cos θ / π (Malley).
#[inline]
#[must_use]
pub fn cosine_hemisphere(u1: f64, u2: f64) -> crate::math::Vec3 {
    let r = u1.sqrt();
    let (sin, cos) = crate::math::sin_cos_turns(u2);
    crate::math::Vec3::new(r * cos, r * sin, (1.0 - u1).max(0.0).sqrt())
}

/// The unit direction at `cos θ` from +z and azimuth `2π·u` (the last step
/// of every warp that draws θ and φ separately).
#[inline]
#[must_use]
pub fn spherical(cos_theta: f64, u: f64) -> crate::math::Vec3 {
    let sin = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let (sin_phi, cos_phi) = crate::math::sin_cos_turns(u);
    crate::math::Vec3::new(sin * cos_phi, sin * sin_phi, cos_theta)
}

/// A direction in the cone of half-angle acos(`cos_max`) around +z, uniform in solid angle.
#[inline]
#[must_use]
pub fn uniform_cone(u1: f64, u2: f64, cos_max: f64) -> crate::math::Vec3 {
    spherical(1.0 - u1 * (1.0 - cos_max), u2)
}

/// Veach's power heuristic (β = 2): the MIS weight of a sample drawn with
/// density `a` when the other strategy has density `b`.
#[inline]
#[must_use]
pub fn power_heuristic(a: f64, b: f64) -> f64 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 == 0.0 { 0.0 } else if a2.is_infinite() { 1.0 } else { a2 / (a2 + b2) }
}

/// An orthonormal frame around a unit normal (Duff et al. 2017).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub t: crate::math::Vec3,
    /// Second tangent.
    pub b: crate::math::Vec3,
    /// The normal.
    pub n: crate::math::Vec3,
}

impl Frame {
    /// The frame with `n` as its z axis.
    #[must_use]
    pub fn new(n: crate::math::Vec3) -> Self {
        let sign = 1f64.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let t = crate::math::Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let bb = crate::math::Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Self { t, b: bb, n }
    }

    /// A local direction (z along the normal) in world space.
    #[inline]
    #[must_use]
    pub fn to_world(&self, v: crate::math::Vec3) -> crate::math::Vec3 {
        self.t * v.x + self.b * v.y + self.n * v.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_is_a_permutation() {
        for len in [1u32, 2, 3, 7, 16, 100] {
            for p in [0u32, 1, 12345, 0xdead_beef] {
                let mut seen = vec![false; len as usize];
                for i in 0..len {
                    let j = permute(i, len, p);
                    assert!(!seen[j as usize]);
                    seen[j as usize] = true;
                }
            }
        }
    }

    #[test]
    fn the_power_of_two_shortcuts_change_no_bit() {
        for d in [1u32, 2, 4, 64, 1 << 20] {
            for x in [0.0, 0.3, 1.0, 7.77, 123_456.789] {
                assert_eq!(divide(x, d).to_bits(), (x / f64::from(d)).to_bits());
            }
            for x in [0u32, 5, 63, 64, 0xdead_beef, u32::MAX] {
                assert_eq!(modulo(x, d), x % d);
            }
        }
        assert_eq!(divide(1.0, 3), 1.0 / 3.0);
    }

    #[test]
    fn cmj_is_stratified_on_both_axes() {
        for n in [1u32, 2, 5, 16, 17, 64] {
            let pts: Vec<_> = (0..n).map(|s| cmj(s, n, 7)).collect();
            // Exactly one sample in each horizontal strip of height 1/n.
            let mut strips = vec![0; n as usize];
            for &(x, y) in &pts {
                assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                strips[(y * f64::from(n)) as usize] += 1;
            }
            assert!(strips.iter().all(|&c| c == 1), "n={n}: {strips:?}");
        }
        // A full square grid: one sample per cell.
        let n = 16;
        let mut cells = [0; 16];
        for s in 0..n {
            let (x, y) = cmj(s, n, 99);
            cells[(y * 4.0) as usize * 4 + (x * 4.0) as usize] += 1;
        }
        assert!(cells.iter().all(|&c| c == 1), "{cells:?}");
    }

    #[test]
    fn lane_samplers_give_each_sample_its_own_numbers() {
        for kind in [SamplerKind::Sobol, SamplerKind::Independent] {
            let lanes = LaneSampler::new(kind, 42, 7, 9);
            let keys: [u64; 4] = std::array::from_fn(|l| lanes.key(3 + 5 * l as u32));
            let mut scalar: Vec<Sampler> = (0..4).map(|l| Sampler::new(kind, 42, 7, 9, 3 + 5 * l)).collect();
            let want: Vec<[f64; 4]> = (0..13).map(|_| std::array::from_fn(|l| scalar[l].next_f64())).collect();
            // Every run of dimensions, from an even or an odd start.
            for first in 0..13u32 {
                for len in 1..=(13 - first) as usize {
                    let mut got = vec![[0.0; 4]; len];
                    lanes.fill(first, &keys, &mut got, 0);
                    assert_eq!(got[..], want[first as usize..first as usize + len], "{kind:?} from {first}, {len}");
                    // Unused dimensions may be skipped; the others are the same.
                    let unused = 0b1011_0110u64;
                    let mut some = vec![[7.0; 4]; len];
                    lanes.fill(first, &keys, &mut some, unused);
                    for (j, (a, b)) in some.iter().zip(&got).enumerate() {
                        assert!(unused >> j & 1 == 1 || a == b, "{kind:?} from {first}, dimension {j}");
                    }
                }
            }
        }
    }

    #[test]
    fn sobol_dim1_equals_the_bit_loop() {
        let slow = |mut i: u32| {
            let (mut r, mut v) = (0u32, 1u32 << 31);
            while i != 0 {
                if i & 1 == 1 {
                    r ^= v;
                }
                i >>= 1;
                v ^= v >> 1;
            }
            r
        };
        for i in [0u32, 1, 2, 3, 255, 256, 12345, 0xdead_beef, u32::MAX] {
            assert_eq!(sobol_dim1(i), slow(i), "{i}");
        }
        let mut rng = Rng::for_sample(1, 2, 3, 4);
        for _ in 0..10_000 {
            let i = (rng.next_f64() * 4_294_967_296.0) as u32;
            assert_eq!(sobol_dim1(i), slow(i), "{i}");
        }
    }

    #[test]
    fn the_sampler_computes_the_documented_scramble() {
        // Burley's formula, spelled out with nested_uniform_scramble.
        let reference = |index: u32, seed: u32, dim: u32| {
            let pair_seed = (mix64(u64::from(seed) << 32 | u64::from(dim / 2)) >> 16) as u32;
            let i = nested_uniform_scramble(index, pair_seed);
            let k = if dim.is_multiple_of(2) { i.reverse_bits() } else { sobol_dim1(i) };
            let x = nested_uniform_scramble(k, pair_seed.wrapping_mul(0x9e37_79b9).wrapping_add(1 + dim % 2));
            (f64::from(x) * (1.0 / 4_294_967_296.0)).min(ONE_MINUS_EPSILON)
        };
        for (x, y, s) in [(0, 0, 0), (3, 5, 1), (511, 7, 63), (1000, 2000, 4095)] {
            let mut sampler = Sampler::new(SamplerKind::Sobol, 11, x, y, s);
            let Sampler::Sobol { seed, .. } = sampler else { unreachable!() };
            for dim in 0..12 {
                assert_eq!(sampler.next_f64(), reference(s, seed, dim), "pixel ({x}, {y}), sample {s}, dimension {dim}");
            }
        }
    }

    #[test]
    fn scrambled_sobol_pairs_are_02_nets() {
        // 16 samples of one pixel: every pair of dimensions puts exactly one
        // point in each cell of the 4 × 4, 2 × 8, 8 × 2, 16 × 1 and 1 × 16 grids.
        for pair in 0..4 {
            let pts: Vec<(f64, f64)> = (0..16)
                .map(|s| {
                    let mut sm = Sampler::new(SamplerKind::Sobol, 7, 3, 5, s);
                    for _ in 0..2 * pair {
                        sm.next_f64();
                    }
                    (sm.next_f64(), sm.next_f64())
                })
                .collect();
            for (nx, ny) in [(4, 4), (2, 8), (8, 2), (16, 1), (1, 16)] {
                let mut cells = vec![0; nx * ny];
                for &(x, y) in &pts {
                    cells[(y * ny as f64) as usize * nx + (x * nx as f64) as usize] += 1;
                }
                assert!(cells.iter().all(|&c| c == 1), "pair {pair}, {nx}×{ny}: {cells:?}");
            }
        }
        // Different pixels get different points.
        let a = Sampler::new(SamplerKind::Sobol, 7, 3, 5, 0).next_f64();
        let b = Sampler::new(SamplerKind::Sobol, 7, 4, 5, 0).next_f64();
        assert_ne!(a, b);
    }

    #[test]
    fn frames_are_orthonormal() {
        for n in [crate::math::Vec3::Z, -crate::math::Vec3::Z, crate::math::Vec3::new(0.3, -0.5, 0.8).normalize(), crate::math::Vec3::X] {
            let f = Frame::new(n);
            assert!(f.t.dot(f.b).abs() < 1e-12 && f.t.dot(n).abs() < 1e-12 && f.b.dot(n).abs() < 1e-12);
            assert!((f.t.length() - 1.0).abs() < 1e-12 && (f.b.length() - 1.0).abs() < 1e-12);
            assert!((f.to_world(crate::math::Vec3::Z) - n).length() < 1e-12);
        }
    }

    #[test]
    fn cosine_samples_have_the_cosine_mean() {
        let mut rng = Rng::for_sample(1, 2, 3, 4);
        let n = 200_000;
        let mean: f64 = (0..n).map(|_| cosine_hemisphere(rng.next_f64(), rng.next_f64()).z).sum::<f64>() / f64::from(n);
        assert!((mean - 2.0 / 3.0).abs() < 3e-3, "{mean}");
    }

    #[test]
    fn hash_float_is_roughly_uniform() {
        let n = 100_000;
        let mean: f64 = (0..n).map(|i| hash_float(i, 42)).sum::<f64>() / f64::from(n);
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
    }
}
