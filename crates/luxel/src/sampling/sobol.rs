//! The Owen-scrambled Sobol sequence in pairs of dimensions (Laine–Karras
//! nested uniform scrambling, Burley 2020).

use super::ONE_MINUS_EPSILON;

/// Point `index` of the Owen-scrambled Sobol (0, 2)-sequence of `seed`
/// (Burley 2020): every prefix of a power-of-two length is stratified in
/// every elementary interval of that area, so it suits sample counts not
/// known in advance. The pairs of [`super::Sampler`] are this sequence.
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
pub(super) fn sobol_pair_bits(index_reversed: u32, seed: u32) -> (u32, u32) {
    let i = laine_karras_permutation(index_reversed, seed).reverse_bits();
    let x = laine_karras_permutation(i, seed.wrapping_mul(0x9e37_79b9).wrapping_add(1)).reverse_bits();
    let y = laine_karras_permutation(sobol_dim1_reversed(i), seed.wrapping_mul(0x9e37_79b9).wrapping_add(2)).reverse_bits();
    (x, y)
}

/// A 32-bit fraction as an `f64` in [0, 1).
#[inline]
pub(super) fn unit(x: u32) -> f64 {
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
pub(super) fn sobol_dim1_reversed(mut x: u32) -> u32 {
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
pub(super) fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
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
