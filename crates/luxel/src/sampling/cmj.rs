//! Correlated multi-jittered sampling (Kensler 2013): stratified pixel
//! positions from hash-based permutations, and the division-free helpers
//! they use.

use super::ONE_MINUS_EPSILON;

/// Kensler's hash-based permutation of `0..len` (*Correlated Multi-Jittered
/// Sampling*, Pixar tech memo 13-01): element `i` of permutation `pattern`.
#[inline]
#[must_use]
pub fn permute(i: u32, len: u32, pattern: u32) -> u32 {
    permute_within(i, len, mask_of(len), pattern)
}

/// The smallest `2ᵏ − 1` at least `len − 1`: the bits [`permute`] hashes.
#[inline]
pub(super) fn mask_of(len: u32) -> u32 {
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
pub(super) fn permute_within(mut i: u32, len: u32, w: u32, pattern: u32) -> u32 {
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
pub(super) fn modulo(x: u32, len: u32) -> u32 {
    if len.is_power_of_two() { x & (len - 1) } else { x % len }
}

/// `x / d`, by the exact reciprocal where `d` is a power of two (the same
/// result without a division).
#[inline]
pub(super) fn divide(x: f64, d: u32) -> f64 {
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
