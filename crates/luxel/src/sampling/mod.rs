//! Sample placement: stratified pixel samples and a small deterministic
//! random number generator.
//!
//! Every random decision is a pure function of (seed, pixel, sample index),
//! so an image does not depend on how pixels are spread over threads.
//!
//! | concept | module |
//! |---|---|
//! | correlated multi-jittered pixel samples | [`cmj`](mod@cmj) |
//! | the Owen-scrambled Sobol sequence | [`sobol`] |
//! | the samplers (one sample, or a packet's lanes) | [`sampler`] |
//! | hashing, the per-pixel pattern, [`Rng`] | [`rng`] |
//! | warps to directions, the power heuristic, [`Frame`] | [`warps`] |

pub mod cmj;
pub mod rng;
pub mod sampler;
pub mod sobol;
pub mod warps;

pub use cmj::{cmj, hash_float, permute, Cmj};
pub use rng::{mix64, pixel_pattern, Rng};
pub use sampler::{time_and_wavelength, LaneSampler, Sampler, SamplerKind};
pub use sobol::{nested_uniform_scramble, sobol_dim1, sobol_pair};
pub use warps::{cosine_hemisphere, power_heuristic, spherical, uniform_cone, Frame};

/// The largest `f64` below 1.
pub const ONE_MINUS_EPSILON: f64 = 1.0 - f64::EPSILON / 2.0;

#[cfg(test)]
mod tests {
    use super::cmj::*;
    use super::sampler::*;
    use super::sobol::*;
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
