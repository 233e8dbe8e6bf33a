//! The wavefront driver of the `path` estimator: many paths advanced
//! together, vertex by vertex, so that the ray engine traces their rays as
//! streams ([`Scene::intersect_stream`], [`Scene::occluded_stream`]), whose
//! interleaved traversals overlap the memory waits of incoherent rays.
//! Where the scene's tree stays in cache, or the rays are coherent,
//! interleaving only costs; each stage times both ways of tracing its
//! streams at each depth ([`Choice`]) and keeps the faster. Both give the
//! same hits, so the choice changes the speed and never the image.
//!
//! Each round traces the live paths' rays as one stream; draws each
//! path's vertex numbers (those the vertex uses,
//! [`Path::numbers_used`]); takes each path's vertex with [`Path::vertex`] (the
//! estimator itself, its light samples' shadow rays gathered instead of
//! traced); traces the gathered shadow rays as one stream of any-hit
//! queries; adds the shares whose rays got through; and drops the paths
//! that ended. A path draws its own sampler's numbers as
//! [`super::path::trace`] draws them and
//! adds its shares in the same order, so every sample is bit for bit the
//! one the scalar driver gives (tests/wavefront.rs).

use super::path::{Path, Share, Shadows, Tally};
use super::{RayCount, VertexNumbers};
use crate::accel::Traversal;
use crate::geometry::Hit;
use crate::math::Ray;
use crate::sampling::Sampler;
use crate::scene::Scene;
use crate::spectrum::{Basis, Channels};
use web_time::Instant;

/// Paths in flight together: long streams for the ray engine, a few
/// megabytes of path state.
pub const WAVE: usize = 1024;

/// Which way a stage traces its streams at one depth, chosen by timing:
/// each way is tried once, then the faster (by a running mean of
/// nanoseconds a ray) is kept, and the other tried again every
/// [`Choice::RETRY`] streams, in case the rays have changed.
#[derive(Clone, Copy, Debug)]
struct Choice {
    /// Nanoseconds a ray, interleaved and one by one (0: not yet timed).
    ns: [f64; 2],
    rounds: u32,
}

impl Choice {
    /// Neither way timed yet.
    const UNTIMED: Choice = Choice { ns: [0.0; 2], rounds: 0 };
    const RETRY: u32 = 16;
    const WAYS: [Traversal; 2] = [Traversal::Interleaved, Traversal::OneByOne];

    /// The way the next stream is traced.
    fn pick(&self) -> Traversal {
        if let Some(k) = self.ns.iter().position(|&ns| ns == 0.0) {
            return Self::WAYS[k];
        }
        let faster = usize::from(self.ns[1] < self.ns[0]);
        Self::WAYS[if self.rounds.is_multiple_of(Self::RETRY) { 1 - faster } else { faster }]
    }

    /// Records that `rays` rays traced `how` took `ns` nanoseconds.
    fn record(&mut self, how: Traversal, rays: usize, ns: u64) {
        if rays == 0 {
            return;
        }
        let k = usize::from(how == Traversal::OneByOne);
        let per = (ns as f64 / rays as f64).max(f64::MIN_POSITIVE);
        self.ns[k] = if self.ns[k] == 0.0 { per } else { 0.75 * self.ns[k] + 0.25 * per };
        self.rounds += 1;
    }
}

/// The depths timed apart (the camera's rays, the first bounce's, the
/// second's, and all deeper ones together): their rays differ most.
const DEPTHS: usize = 4;

/// The choices of the extension and the shadow stage, by depth.
type Choices = [[Choice; DEPTHS]; 2];

thread_local! {
    /// Each thread's choices, kept from one call of [`trace`] to the next
    /// (a render calls it row by row), so the timing is paid once a
    /// render rather than once a row.
    static CHOICES: std::cell::Cell<Choices> = const { std::cell::Cell::new([[Choice::UNTIMED; DEPTHS]; 2]) };
}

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
    let mut buffers = crate::scene::StreamBuffers::default();
    let per = VertexNumbers::of(scene).count();
    let mut numbers: Vec<f64> = Vec::new();
    let mut shadows = Gathered { lane: 0, rays: Vec::new(), t_max: Vec::new(), shares: Vec::new() };
    let [mut extend, mut occlude] = CHOICES.get();
    for first in (0..n).step_by(WAVE) {
        if stop(first) {
            break;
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
        for depth in 0.. {
            if live.is_empty() {
                break;
            }
            let d = depth.min(DEPTHS - 1);
            let t0 = Instant::now();
            round.clear();
            round.extend(live.iter().filter_map(|&i| lanes[i].path.as_ref().map(|p| p.ray)));
            hits.clear();
            hits.resize(round.len(), None);
            let how = extend[d].pick();
            scene.intersect_stream(&round, how, &mut hits, &mut buffers);
            let t1 = Instant::now();
            extend[d].record(how, round.len(), (t1 - t0).as_nanos() as u64);
            // Each vertex's numbers, those it uses worked out.
            numbers.resize(live.len() * per, 0.0);
            for ((&i, u), hit) in live.iter().zip(numbers.chunks_exact_mut(per)).zip(&hits) {
                let Lane { path: Some(p), rng, .. } = &mut lanes[i] else { continue };
                p.draw_numbers(scene, hit.is_some(), rng, u);
            }
            shadows.rays.clear();
            shadows.t_max.clear();
            shadows.shares.clear();
            let mut kept = 0;
            for k in 0..live.len() {
                let i = live[k];
                let Lane { path, basis, sum, .. } = &mut lanes[i];
                let Some(p) = path else { continue };
                shadows.lane = i;
                if p.vertex(scene, basis, hits[k].as_ref(), rays, &numbers[k * per..(k + 1) * per], sum, &mut shadows) {
                    live[kept] = i;
                    kept += 1;
                }
            }
            live.truncate(kept);
            let t2 = Instant::now();
            blocked.clear();
            blocked.resize(shadows.rays.len(), None);
            let how = occlude[d].pick();
            scene.occluded_stream(&shadows.rays, &shadows.t_max, how, &mut blocked, &mut buffers);
            occlude[d].record(how, shadows.rays.len(), (Instant::now() - t2).as_nanos() as u64);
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
    CHOICES.set([extend, occlude]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stage_tries_both_ways_then_keeps_the_faster_and_retries_the_other() {
        let mut c = Choice::UNTIMED;
        assert_eq!(c.pick(), Traversal::Interleaved);
        c.record(Traversal::Interleaved, 100, 30_000);
        assert_eq!(c.pick(), Traversal::OneByOne);
        c.record(Traversal::OneByOne, 100, 10_000);
        let mut slower = 0;
        for _ in 0..64 {
            let how = c.pick();
            slower += usize::from(how == Traversal::Interleaved);
            c.record(how, 100, if how == Traversal::OneByOne { 10_000 } else { 30_000 });
        }
        assert_eq!(slower, 64 / Choice::RETRY as usize, "the slower way is retried once every RETRY streams");
        // When the rays change and the other way becomes the faster, the
        // retries find it.
        for _ in 0..4 * Choice::RETRY {
            let how = c.pick();
            c.record(how, 100, if how == Traversal::OneByOne { 50_000 } else { 20_000 });
        }
        assert_eq!(c.pick(), Traversal::Interleaved);
        // An empty stream teaches nothing.
        let before = c;
        c.record(Traversal::OneByOne, 0, 5);
        assert_eq!((c.ns, c.rounds), (before.ns, before.rounds));
    }
}
