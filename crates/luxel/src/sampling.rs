//! Sample placement: stratified pixel samples and a small deterministic
//! random number generator.
//!
//! Every random decision is a pure function of (seed, pixel, sample index),
//! so an image does not depend on how pixels are spread over threads.

/// Kensler's hash-based permutation of `0..len` (*Correlated Multi-Jittered
/// Sampling*, Pixar tech memo 13-01): element `i` of permutation `pattern`.
#[must_use]
pub fn permute(mut i: u32, len: u32, pattern: u32) -> u32 {
    debug_assert!(len > 0 && i < len);
    let p = pattern;
    let mut w = len - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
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
            return (i.wrapping_add(p)) % len;
        }
    }
}

/// Kensler's hashed uniform float in [0, 1) for index `i` and pattern `p`.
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
#[must_use]
pub fn cmj(s: u32, n: u32, pattern: u32) -> (f64, f64) {
    debug_assert!(s < n);
    let m = (f64::from(n).sqrt() as u32).max(1);
    let rows = n.div_ceil(m);
    let s = permute(s, n, pattern.wrapping_mul(0x5163_3e2d));
    let sx = permute(s % m, m, pattern.wrapping_mul(0x68bc_21eb));
    let sy = permute(s / m, rows, pattern.wrapping_mul(0x02e5_be93));
    let jx = hash_float(s, pattern.wrapping_mul(0x967a_889b));
    let jy = hash_float(s, pattern.wrapping_mul(0x368c_c8b7));
    let x = (f64::from(sx) + (f64::from(sy) + jx) / f64::from(rows)) / f64::from(m);
    let y = (f64::from(s) + jy) / f64::from(n);
    (x.min(ONE_MINUS_EPSILON), y.min(ONE_MINUS_EPSILON))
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
    fn hash_float_is_roughly_uniform() {
        let n = 100_000;
        let mean: f64 = (0..n).map(|i| hash_float(i, 42)).sum::<f64>() / f64::from(n);
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
    }
}
