//! Ray-tracing benchmarks (what `luxel bench rays` reports): closest-hit
//! and any-hit throughput of a scene's BVH on coherent primary rays and on
//! incoherent rays.

use crate::math::{Ray, Vec3};
use crate::sampling::mix64;
use crate::scene::Scene;
use rayon::prelude::*;
use std::time::Instant;

/// Throughput of one query kind on one ray set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Throughput {
    /// Rays traced.
    pub rays: usize,
    /// Rays that hit something.
    pub hits: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
}

impl Throughput {
    /// Millions of rays per second.
    #[must_use]
    pub fn mrays(&self) -> f64 {
        self.rays as f64 / self.seconds.max(1e-12) / 1e6
    }
}

/// The primary rays of a `width × height` pinhole image (one per pixel centre).
#[must_use]
pub fn primary_rays(scene: &Scene, width: u32, height: u32) -> Vec<Ray> {
    (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| scene.camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, width, height))
        .collect()
}

/// `n` incoherent rays: origins uniform in the scene's bounds, directions
/// uniform on the sphere, from a fixed `seed`.
#[must_use]
pub fn incoherent_rays(scene: &Scene, n: usize, seed: u64) -> Vec<Ray> {
    let (lo, hi) = scene.accel().bounds().corners();
    let u = |i: u64, k: u64| (mix64(seed ^ mix64(i * 8 + k)) >> 11) as f64 / (1u64 << 53) as f64;
    (0..n as u64)
        .into_par_iter()
        .map(|i| {
            let o = lo + (hi - lo) * Vec3::new(u(i, 0), u(i, 1), u(i, 2));
            let z = 2.0 * u(i, 3) - 1.0;
            let phi = 2.0 * std::f64::consts::PI * u(i, 4);
            let r = (1.0 - z * z).max(0.0).sqrt();
            Ray::new(o, Vec3::new(r * phi.cos(), r * phi.sin(), z))
        })
        .collect()
}

/// Closest-hit queries of the ray engine ([`crate::accel::Accel::closest`]:
/// distance, primitive, barycentrics, what Embree's `rtcIntersect1` gives)
/// over `rays` on the current rayon pool.
#[must_use]
pub fn closest(scene: &Scene, rays: &[Ray]) -> Throughput {
    let start = Instant::now();
    let hits = rays
        .par_chunks(1024)
        .map(|c| c.iter().filter(|r| scene.accel().closest(r, 0.0, f64::INFINITY, |i, t| scene.objects[i as usize].shape_hit(r, 0.0, t).map(|h| h.t)).is_some()).count())
        .sum();
    Throughput { rays: rays.len(), hits, seconds: start.elapsed().as_secs_f64() }
}

/// Any-hit queries of the ray engine (as shadow rays need) over `rays` on
/// the current rayon pool.
#[must_use]
pub fn any(scene: &Scene, rays: &[Ray]) -> Throughput {
    let start = Instant::now();
    let hits = rays
        .par_chunks(1024)
        .map(|c| c.iter().filter(|r| scene.accel().any(r, 0.0, f64::INFINITY, |i, t| scene.objects[i as usize].shape_hit(r, 0.0, t).is_some()).is_some()).count())
        .sum();
    Throughput { rays: rays.len(), hits, seconds: start.elapsed().as_secs_f64() }
}

/// Closest-hit queries with the full hit records camera rays need
/// ([`Scene::intersect`]: point, normals, texture coordinates) over `rays`
/// on the current rayon pool.
#[must_use]
pub fn hit_records(scene: &Scene, rays: &[Ray]) -> Throughput {
    let start = Instant::now();
    let hits = rays.par_chunks(1024).map(|c| c.iter().filter(|r| scene.intersect(r, 0.0, f64::INFINITY).is_some()).count()).sum();
    Throughput { rays: rays.len(), hits, seconds: start.elapsed().as_secs_f64() }
}
