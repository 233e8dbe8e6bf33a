//! The wavefront driver of the `path` estimator: many paths advanced
//! together, vertex by vertex, so that the ray engine traces their rays as
//! streams ([`Scene::intersect_stream`], [`Scene::occluded_stream`]), whose
//! interleaved traversals overlap the memory waits of incoherent rays.
//!
//! Each round traces every live path's ray as one stream; takes each
//! path's vertex with [`Path::vertex`] (the estimator itself, its light
//! samples' shadow rays gathered instead of traced); traces the gathered
//! shadow rays as one stream of any-hit queries; adds the shares whose
//! rays got through; and drops the paths that ended. A path draws its own
//! sampler's numbers in the order [`super::path::trace`] draws them and
//! adds its shares in the same order, so every sample is bit for bit the
//! one the scalar driver gives (tests/wavefront.rs).

use super::path::{Path, Share, Shadows, Tally};
use super::RayCount;
use crate::geometry::Hit;
use crate::math::Ray;
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::spectrum::{Basis, Channels};
use web_time::Instant;

/// Paths in flight together: long streams for the ray engine, a few
/// megabytes of path state.
pub const WAVE: usize = 1024;

/// One path in flight and what it has gathered.
struct Lane<B: Basis> {
    path: Option<Path<B::Value>>,
    rng: Sampler,
    basis: B,
    sum: B::Value,
}

/// The shadow rays of a round's vertices, and for each the path and the
/// share it would add. (The share's source and bounce are not kept: a
/// path's tally here is its plain sum.)
struct Gathered<C> {
    lane: usize,
    rays: Vec<Ray>,
    t_max: Vec<f64>,
    shares: Vec<(usize, C)>,
}

impl<C: Channels> Shadows<C> for Gathered<C> {
    #[inline]
    fn unless_occluded<T: Tally<C>>(&mut self, _: &Scene, ray: Ray, t_max: f64, share: Share<C>, _: &mut T) {
        self.rays.push(ray);
        self.t_max.push(t_max);
        self.shares.push((self.lane, share.c));
    }
}

/// Traces `n` paths, [`WAVE`] at a time: path `i` from `start(i)` (its
/// camera ray, sampler and basis), its radiance handed to
/// `finish(i, basis, radiance)` in order of `i` (0 where it is NaN or
/// infinite, counted as discarded, as [`super::path::radiance`] does).
/// `stop(i)` is asked before the wave from path `i`; when it says so, the
/// rest are not traced.
pub fn trace<B: Basis>(scene: &Scene, n: usize, start: impl Fn(usize) -> (Ray, Sampler, B), rays: &mut RayCount, stop: impl Fn(usize) -> bool, mut finish: impl FnMut(usize, &B, B::Value)) {
    let mut lanes: Vec<Lane<B>> = Vec::with_capacity(WAVE.min(n));
    let mut live: Vec<usize> = Vec::new();
    let mut round: Vec<Ray> = Vec::new();
    let mut hits: Vec<Option<Hit>> = Vec::new();
    let mut blocked: Vec<Option<usize>> = Vec::new();
    let mut shadows = Gathered { lane: 0, rays: Vec::new(), t_max: Vec::new(), shares: Vec::new() };
    for first in (0..n).step_by(WAVE) {
        if stop(first) {
            return;
        }
        lanes.clear();
        live.clear();
        for i in first..n.min(first + WAVE) {
            let (ray, rng, basis) = start(i);
            let path = Path::start(scene, &ray);
            if path.is_some() {
                live.push(i - first);
            }
            lanes.push(Lane { path, rng, basis, sum: B::Value::ZERO });
        }
        while !live.is_empty() {
            let t0 = Instant::now();
            round.clear();
            round.extend(live.iter().filter_map(|&i| lanes[i].path.as_ref().map(|p| p.ray)));
            hits.clear();
            hits.resize(round.len(), None);
            scene.intersect_stream(&round, &mut hits);
            let t1 = Instant::now();
            shadows.rays.clear();
            shadows.t_max.clear();
            shadows.shares.clear();
            let mut kept = 0;
            for k in 0..live.len() {
                let i = live[k];
                let Lane { path, rng, basis, sum } = &mut lanes[i];
                let Some(p) = path else { continue };
                shadows.lane = i;
                if p.vertex(scene, basis, hits[k].as_ref(), rays, rng, sum, &mut shadows) {
                    live[kept] = i;
                    kept += 1;
                }
            }
            live.truncate(kept);
            let t2 = Instant::now();
            blocked.clear();
            blocked.resize(shadows.rays.len(), None);
            scene.occluded_stream(&shadows.rays, &shadows.t_max, &mut blocked);
            for (&(i, c), b) in shadows.shares.iter().zip(&blocked) {
                if b.is_none() {
                    lanes[i].sum += c;
                }
            }
            let nanos = |a: Instant, b: Instant| (b - a).as_nanos() as u64;
            let t3 = Instant::now();
            rays.stages.add(crate::job::Stages { extend_ns: nanos(t0, t1), shade_ns: nanos(t1, t2), shadow_ns: nanos(t2, t3) });
        }
        for (k, lane) in lanes.iter().enumerate() {
            let l = if lane.sum.is_finite() {
                lane.sum
            } else {
                rays.discarded += 1;
                B::Value::ZERO
            };
            finish(first + k, &lane.basis, l);
        }
    }
}
