//! Ray-tracing benchmarks (what `luxel bench rays` reports): closest-hit
//! and any-hit throughput of a scene's BVH on coherent primary rays and on
//! incoherent rays.

use crate::math::{Ray, Vec3};
use crate::sampling::mix64;
use crate::scene::Scene;
use rayon::prelude::*;
use web_time::Instant;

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

/// How a benchmark hands its rays to the engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Width {
    /// One ray a query ([`crate::accel::Accel::closest`]).
    Single,
    /// Packets of eight consecutive rays ([`crate::accel::Accel::closest8`]).
    Packet,
    /// Streams of 1,024 ([`crate::accel::Accel::closest_stream`]).
    Stream,
}

/// Rays a chunk: the unit of parallel work, and a stream's length.
const CHUNK: usize = 1024;

/// Times `rays` traced on the current rayon pool, `CHUNK` rays a task;
/// `hits(chunk)` traces a chunk and counts its hits.
fn timed(rays: &[Ray], hits: impl Fn(&[Ray]) -> usize + Sync) -> Throughput {
    let start = Instant::now();
    let hits = rays.par_chunks(CHUNK).map(&hits).sum();
    Throughput { rays: rays.len(), hits, seconds: start.elapsed().as_secs_f64() }
}

/// [`timed`], `width` rays a query: `one` answers a ray, `eight` a packet,
/// `stream` a run.
fn count(
    rays: &[Ray],
    width: Width,
    one: impl Fn(&Ray) -> bool + Sync,
    eight: impl Fn(&[Ray; 8]) -> usize + Sync,
    stream: impl Fn(&[Ray]) -> usize + Sync,
) -> Throughput {
    timed(rays, |c| match width {
        Width::Single => c.iter().filter(|r| one(r)).count(),
        Width::Packet => c.chunks(8).map(|p| <&[Ray; 8]>::try_from(p).map_or_else(|_| p.iter().filter(|r| one(r)).count(), &eight)).sum(),
        Width::Stream => stream(c),
    })
}

/// Closest-hit queries of the ray engine (distance, primitive,
/// barycentrics: what Embree's `rtcIntersect1` gives) over `rays` on the
/// current rayon pool, `width` rays a query.
#[must_use]
pub fn closest(scene: &Scene, rays: &[Ray], width: Width) -> Throughput {
    let accel = scene.accel();
    let object = |r: &Ray, i: u32, t: f64| scene.objects[i as usize].shape_hit(r, 0.0, t).map(|h| h.t);
    let inf = f64::INFINITY;
    count(
        rays,
        width,
        |r| accel.closest(r, 0.0, inf, |i, t| object(r, i, t)).is_some(),
        |p| accel.closest8(p, 0xff, 0.0, &[inf; 8], |j, i, t| object(&p[j], i, t)).iter().filter(|f| f.is_some()).count(),
        |c| {
            let mut out = vec![None; c.len()];
            accel.closest_stream(c, 0.0, &[inf; CHUNK][..c.len()], crate::accel::Traversal::Interleaved, |k, i, t| object(&c[k], i, t), &mut out);
            out.iter().filter(|f| f.is_some()).count()
        },
    )
}

/// Any-hit queries of the ray engine (as shadow rays need) over `rays` on
/// the current rayon pool, `width` rays a query.
#[must_use]
pub fn any(scene: &Scene, rays: &[Ray], width: Width) -> Throughput {
    let accel = scene.accel();
    let object = |r: &Ray, i: u32, t: f64| scene.objects[i as usize].shape_hit(r, 0.0, t).is_some();
    let inf = f64::INFINITY;
    count(
        rays,
        width,
        |r| accel.any(r, 0.0, inf, |i, t| object(r, i, t)).is_some(),
        |p| accel.any8(p, 0xff, 0.0, &[inf; 8], |j, i, t| object(&p[j], i, t)).iter().filter(|f| f.is_some()).count(),
        |c| {
            let mut out = vec![None; c.len()];
            accel.any_stream(c, 0.0, &[inf; CHUNK][..c.len()], crate::accel::Traversal::Interleaved, |k, i, t| object(&c[k], i, t), &mut out);
            out.iter().filter(|f| f.is_some()).count()
        },
    )
}

/// Closest-hit queries with the full hit records camera rays need
/// ([`Scene::intersect`]: point, normals, texture coordinates) over `rays`
/// on the current rayon pool.
#[must_use]
pub fn hit_records(scene: &Scene, rays: &[Ray]) -> Throughput {
    timed(rays, |c| c.iter().filter(|r| scene.intersect(r, 0.0, f64::INFINITY).is_some()).count())
}

/// The layout the ray engine replaced, kept as the benchmarks' reference:
/// 4-wide nodes ([`crate::geometry::Bvh`]) over a scene's triangles, each
/// tested alone in `f64` by the watertight test.
pub struct Reference {
    bvh: crate::geometry::Bvh,
}

impl Reference {
    /// Builds it over `scene`'s triangles (its analytic shapes are left out).
    #[must_use]
    pub fn new(scene: &Scene) -> Self {
        let m = scene.meshes();
        Self { bvh: crate::geometry::Bvh::build(&(0..m.triangles.len() as u32).map(|t| (t, m.triangle_bounds(t))).collect::<Vec<_>>()) }
    }

    /// Bytes of nodes and primitive ids.
    #[must_use]
    pub fn bytes(&self) -> usize {
        self.bvh.bytes()
    }

    /// Closest-hit throughput on `rays`, as [`closest`] measures it.
    #[must_use]
    pub fn closest(&self, scene: &Scene, rays: &[Ray]) -> Throughput {
        let m = scene.meshes();
        let one = |r: &Ray| {
            let frame = crate::geometry::RayFrame::new(r);
            self.bvh
                .closest(r, 0.0, f64::INFINITY, |id, t_max| {
                    let [a, b, c] = m.corners(id);
                    frame.intersect(a, b, c, 0.0, t_max).map(|h| h.t)
                })
                .is_some()
        };
        timed(rays, |c| c.iter().filter(|r| one(r)).count())
    }

    /// Any-hit throughput on `rays`, as [`any`] measures it.
    #[must_use]
    pub fn any(&self, scene: &Scene, rays: &[Ray]) -> Throughput {
        let m = scene.meshes();
        let one = |r: &Ray| {
            let frame = crate::geometry::RayFrame::new(r);
            self.bvh
                .any(r, 0.0, f64::INFINITY, |id| {
                    let [a, b, c] = m.corners(id);
                    frame.intersect(a, b, c, 0.0, f64::INFINITY).is_some()
                })
                .is_some()
        };
        timed(rays, |c| c.iter().filter(|r| one(r)).count())
    }
}
