//! Hashing and a small random number generator: SplitMix64's mix, the
//! per-pixel pattern number, and [`Rng`].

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
pub struct Rng(pub(super) u64);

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
