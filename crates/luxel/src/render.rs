//! Rendering: every pixel's samples through the integrator, rows spread over
//! threads, with progress and statistics.
//!
//! Each pixel is a pure function of the scene, its coordinates and the seed
//! (its samples are placed by [`crate::sampling::cmj()`] with a per-pixel
//! pattern), so the image is bit-identical on any number of threads.

use crate::color::Color;
use crate::film::{Film, FilmAllocError};
use crate::integrators::packet::PacketScene;
use crate::integrators::{path, radiance, RayCount};
use crate::sampling::{pixel_pattern, time_and_wavelength, Cmj, Sampler};
use crate::spectrum::SampledWavelengths;
use crate::scene::Scene;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use web_time::Instant;

pub use crate::job::{in_pool, thread_pool, ControlFlow, Progress, RenderError, RenderOptions, RenderStats, Stop};

/// The film coordinates of sample `s` of pixel (x, y): the exact pixel
/// centre when there is one sample, else stratified (correlated
/// multi-jittered) and shaped by the pixel filter.
#[inline]
#[must_use]
pub fn sample_position(scene: &Scene, x: u32, y: u32, s: u32) -> (f64, f64) {
    PixelSamples::new(scene, x, y).position(s)
}

/// Where the samples of one pixel fall ([`sample_position`] with what the
/// pixel's samples share worked out once).
#[derive(Clone, Copy, Debug)]
pub struct PixelSamples {
    centre: (f64, f64),
    /// The pattern and its pixel's number, unless there is one sample.
    grid: Option<(Cmj, u32)>,
    filter: crate::film::PixelFilter,
}

impl PixelSamples {
    /// The samples of pixel (x, y).
    #[must_use]
    pub fn new(scene: &Scene, x: u32, y: u32) -> Self {
        let spp = scene.render.spp;
        let grid = (spp > 1).then(|| (Cmj::new(spp), pixel_pattern(scene.render.seed, x, y)));
        Self { centre: (f64::from(x) + 0.5, f64::from(y) + 0.5), grid, filter: scene.render.filter }
    }

    /// The film coordinates of sample `s`.
    #[inline(always)]
    #[must_use]
    pub fn position(&self, s: u32) -> (f64, f64) {
        let Some((cmj, pattern)) = self.grid else { return self.centre };
        let (u, v) = cmj.sample(s, pattern);
        let (dx, dy) = self.filter.offset(u, v);
        (self.centre.0 + dx, self.centre.1 + dy)
    }
}

/// The radiance of sample `s` of pixel (x, y), taken at film point `at`:
/// its camera ray through the scene's integrator, with that sample's
/// sampler; in a spectral render, at the sample's four wavelengths.
#[inline]
fn sample_radiance(scene: &Scene, x: u32, y: u32, s: u32, at: (f64, f64), rays: &mut RayCount) -> Color {
    if scene.render.spectral {
        let (wl, l) = spectral_sample(scene, x, y, s, at, rays);
        return wl.to_rgb(l);
    }
    let (ray, mut sampler) = rgb_start(scene, x, y, s, at);
    radiance(scene.render.integrator, scene, &ray, rays, &mut sampler)
}

/// What sample `s` of pixel (x, y), taken at film point `at`, starts
/// from in an RGB render: its camera ray and its sampler.
#[inline]
fn rgb_start(scene: &Scene, x: u32, y: u32, s: u32, at: (f64, f64)) -> (crate::math::Ray, Sampler) {
    let (seed, kind) = (scene.render.seed, scene.render.sampler);
    let u_time = if scene.camera.blurs() { time_and_wavelength(kind, seed, x, y, s).0 } else { 0.0 };
    (camera_ray(scene, at, u_time), Sampler::new(kind, seed, x, y, s))
}

/// What sample `s` of pixel (x, y), taken at film point `at`, starts
/// from in a spectral render: its camera ray, its sampler and its four
/// wavelengths.
#[inline]
fn spectral_start(scene: &Scene, x: u32, y: u32, s: u32, at: (f64, f64)) -> (crate::math::Ray, Sampler, SampledWavelengths) {
    let (seed, kind) = (scene.render.seed, scene.render.sampler);
    let (u_time, u_lambda) = time_and_wavelength(kind, seed, x, y, s);
    (camera_ray(scene, at, u_time), Sampler::new(kind, seed, x, y, s), SampledWavelengths::sample(u_lambda))
}

/// The camera ray through film point `at` at the instant `u_time` of the
/// way through the shutter.
#[inline]
fn camera_ray(scene: &Scene, at: (f64, f64), u_time: f64) -> crate::math::Ray {
    let c = &scene.camera;
    let time = c.time(u_time);
    let (w, h) = (scene.render.width, scene.render.height);
    match c.moved_to(time) {
        Some(moved) => moved.ray(at.0, at.1, w, h),
        None => c.ray(at.0, at.1, w, h),
    }
    .at_time(time)
}

/// Sample `s` of pixel (x, y) of a spectral render, taken at film point
/// `at`: its four wavelengths and the spectral radiance there.
#[must_use]
pub fn spectral_sample(scene: &Scene, x: u32, y: u32, s: u32, at: (f64, f64), rays: &mut RayCount) -> (SampledWavelengths, crate::spectrum::SampledSpectrum) {
    let (ray, mut sampler, wl) = spectral_start(scene, x, y, s, at);
    let l = path::spectral_radiance(scene, &ray, rays, &mut sampler, &wl);
    (wl, l)
}

/// The packet form of `scene` when its integrator is `path` (in RGB or spectral), the packets
/// cover it ([`PacketScene::new`]) and the processor has AVX2 (the portable
/// build of the packets is slower than tracing one sample at a time) and
/// `build` is its AVX2 one, else `None`.
#[must_use]
pub fn packets_for(scene: &Scene, build: crate::simd::Build) -> Option<PacketScene> {
    (scene.render.integrator == crate::scene::IntegratorKind::Path && !scene.camera.blurs() && scene.camera.moves.is_none() && build.avx2()).then(|| PacketScene::new(scene).map(|p| p.with_build(build))).flatten()
}

/// Calls `sink` with the radiance of each of samples `samples` of pixel
/// (x, y), in order, sample `s` taken at film point `place(s)`: in packets
/// where `packets` is given (from [`packets_for`]), else one by one.
pub fn pixel_samples(
    scene: &Scene,
    packets: Option<&PacketScene>,
    (x, y): (u32, u32),
    samples: std::ops::Range<u32>,
    place: impl Fn(u32) -> (f64, f64),
    rays: &mut RayCount,
    mut sink: impl FnMut(Color),
) {
    match packets {
        Some(p) => p.pixel(scene, (x, y), samples, place, rays, sink),
        None => {
            for s in samples {
                sink(sample_radiance(scene, x, y, s, place(s), rays));
            }
        }
    }
}

/// Calls `sink(x, radiance)` with each of samples `samples` of every pixel
/// of row `y`, pixel by pixel from the left and each pixel's in order,
/// sample `s` of pixel `x` taken at film point `place(x, s)`: the values
/// [`pixel_samples`] gives, traced in packets where `packets` is given,
/// else by the wavefront driver where `wavefront` asks for it and the
/// integrator is `path` (the same values, bit for bit), else one by one.
/// `stop(x)` is asked as the row goes; where it says so, the rest of the
/// row is left.
#[allow(clippy::too_many_arguments)]
pub fn row_samples(
    scene: &Scene,
    packets: Option<&PacketScene>,
    wavefront: bool,
    y: u32,
    samples: std::ops::Range<u32>,
    place: impl Fn(u32, u32) -> (f64, f64),
    rays: &mut RayCount,
    stop: impl Fn(u32) -> bool,
    mut sink: impl FnMut(u32, Color),
) {
    let w = scene.render.width;
    if packets.is_some() || !wavefront || scene.render.integrator != crate::scene::IntegratorKind::Path {
        for x in 0..w {
            if stop(x) {
                return;
            }
            pixel_samples(scene, packets, (x, y), samples.clone(), |s| place(x, s), rays, |c| sink(x, c));
        }
        return;
    }
    let k = samples.len();
    let n = w as usize * k;
    let of = |i: usize| ((i / k) as u32, samples.start + (i % k) as u32);
    let at_wave = |i: usize| stop(of(i).0);
    if scene.render.spectral {
        let start = |i: usize| {
            let (x, s) = of(i);
            spectral_start(scene, x, y, s, place(x, s))
        };
        crate::integrators::wavefront::trace(scene, n, start, rays, at_wave, |i, wl, l| sink(of(i).0, wl.to_rgb(l)));
    } else {
        let start = |i: usize| {
            let (x, s) = of(i);
            let (ray, sampler) = rgb_start(scene, x, y, s, place(x, s));
            (ray, sampler, crate::spectrum::Rgb)
        };
        crate::integrators::wavefront::trace(scene, n, start, rays, at_wave, |i, _, l| sink(of(i).0, l));
    }
}

/// The value of pixel (x, y): the mean of its samples' radiance.
#[must_use]
pub fn render_pixel(scene: &Scene, packets: Option<&PacketScene>, x: u32, y: u32, rays: &mut RayCount) -> Color {
    let spp = scene.render.spp.max(1);
    let mut sum = Color::ZERO;
    let at = PixelSamples::new(scene, x, y);
    pixel_samples(scene, packets, (x, y), 0..spp, |s| at.position(s), rays, |c| sum += c);
    sum / f64::from(spp)
}

/// Renders the scene at its `[render]` settings.
///
/// # Errors
/// [`RenderError`] when the film or the threads cannot be had.
pub fn render(scene: &Scene, options: &RenderOptions<'_>) -> Result<(Film, RenderStats), RenderError> {
    if scene.render.integrator == crate::scene::IntegratorKind::Raster {
        return crate::raster::pipeline::render(scene, options);
    }
    render_rows(scene, options, 0..scene.render.height)
}

/// Renders rows `rows` of the scene's image (a band of it, for a render
/// split between machines): exactly those rows of [`render`]'s image.
/// The rasteriser draws whole frames and is refused.
///
/// # Errors
/// [`RenderError`] when the film or the threads cannot be had;
/// [`RenderError::Rows`] for rows outside the image or the rasteriser.
pub fn render_rows(scene: &Scene, options: &RenderOptions<'_>, rows: std::ops::Range<u32>) -> Result<(Film, RenderStats), RenderError> {
    let (w, h) = (scene.render.width, scene.render.height);
    if !is_band(scene, &rows) {
        return Err(RenderError::Rows(format!(
            "rows {}..{} of a {w}×{h} image by the {} integrator: give a non-empty range within 0..{h} (the raster integrator renders whole frames)",
            rows.start,
            rows.end,
            scene.render.integrator.name()
        )));
    }
    let mut film = Film::new(w, rows.end - rows.start).map_err(RenderError::Film)?;
    let packets = packets_for(scene, options.build());
    let first = rows.start;
    let spp = scene.render.spp.max(1);
    let stats = for_each_row(scene, film.pixels_mut(), w as usize, options, |i, row, rays, stop| {
        let y = first + i;
        let at: Vec<PixelSamples> = (0..w).map(|x| PixelSamples::new(scene, x, y)).collect();
        let mut sums = vec![Color::ZERO; w as usize];
        row_samples(scene, packets.as_ref(), options.wavefront, y, 0..spp, |x, s| at[x as usize].position(s), rays, |x| stop.now(x), |x, c| sums[x as usize] += c);
        for (px, sum) in row.iter_mut().zip(sums) {
            let c = sum / f64::from(spp);
            *px = [c.x as f32, c.y as f32, c.z as f32];
        }
    })?;
    Ok((film, stats))
}

/// Whether `rows` is a non-empty band of the image that a ray-traced
/// render gives row by row (the rasteriser draws whole frames).
fn is_band(scene: &Scene, rows: &std::ops::Range<u32>) -> bool {
    rows.start < rows.end && rows.end <= scene.render.height && scene.render.integrator != crate::scene::IntegratorKind::Raster
}

/// Adds samples `samples` of every pixel of rows `rows` to `sums` (one
/// per pixel of the band, top row first), each sample where and as
/// [`render_pixel`] takes it: so after passes over `0..spp` in order,
/// `sums / spp` is exactly [`render_rows`]' image of those rows (the same
/// additions in the same order), and after fewer, the image so far. What a
/// progressive view renders pass by pass.
///
/// # Errors
/// [`RenderError::Rows`] as [`render_rows`], and for samples beyond the
/// scene's `spp` or a `sums` of the wrong size; [`RenderError`] when the
/// threads cannot be had.
pub fn add_samples(scene: &Scene, options: &RenderOptions<'_>, rows: std::ops::Range<u32>, samples: std::ops::Range<u32>, sums: &mut [[f64; 3]]) -> Result<RenderStats, RenderError> {
    let (w, h) = (scene.render.width, scene.render.height);
    let spp = scene.render.spp.max(1);
    let pixels = u64::from(w) * u64::from(rows.end.saturating_sub(rows.start));
    if !is_band(scene, &rows) || samples.end > spp || sums.len() as u64 != pixels {
        return Err(RenderError::Rows(format!(
            "samples {}..{} of rows {}..{} into {} sums: give rows within 0..{h}, samples within 0..{spp} and {pixels} sums, one a pixel (not for the raster integrator)",
            samples.start,
            samples.end,
            rows.start,
            rows.end,
            sums.len()
        )));
    }
    let packets = packets_for(scene, options.build());
    let first = rows.start;
    let mut stats = for_each_row(scene, sums, w as usize, options, |i, row, rays, stop| {
        let y = first + i;
        let at: Vec<PixelSamples> = (0..w).map(|x| PixelSamples::new(scene, x, y)).collect();
        let mut s: Vec<Color> = row.iter().map(|&sum| Color::from_array(sum)).collect();
        row_samples(scene, packets.as_ref(), options.wavefront, y, samples.clone(), |x, k| at[x as usize].position(k), rays, |x| stop.now(x), |x, c| s[x as usize] += c);
        for (sum, s) in row.iter_mut().zip(s) {
            *sum = s.to_array();
        }
    })?;
    stats.samples = pixels * u64::from(samples.end.saturating_sub(samples.start));
    Ok(stats)
}

/// Runs `work(y, row, rays)` for every row of `buffer` (rows of `row_len`
/// elements, one per image row, `y` counted from the buffer's first) in
/// the render's thread pool,
/// reporting progress, and returns the statistics.
///
/// # Errors
/// [`RenderError::Threads`] when the pool cannot start;
/// [`RenderError::Cancelled`] when the progress callback stopped the work
/// (rows not yet started are then left as they were).
pub fn for_each_row<T: Send>(
    scene: &Scene,
    buffer: &mut [T],
    row_len: usize,
    options: &RenderOptions<'_>,
    work: impl Fn(u32, &mut [T], &mut RayCount, &Stop<'_>) + Sync,
) -> Result<RenderStats, RenderError> {
    let h = (buffer.len() / row_len.max(1)) as u32;
    let start = Instant::now();
    let primary = AtomicU64::new(0);
    let shadow = AtomicU64::new(0);
    let discarded = AtomicU64::new(0);
    let stages = [AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)];
    let rows_done = AtomicU32::new(0);
    let cancelled = Stop::new(options, &rows_done, h);
    let threads = in_pool(options, |pool| {
        pool.install(|| {
            buffer.par_chunks_mut(row_len).enumerate().for_each(|(y, row)| {
                if cancelled.stopped() {
                    return;
                }
                let mut rays = RayCount::default();
                work(y as u32, row, &mut rays, &cancelled);
                primary.fetch_add(rays.camera_and_bounce, Ordering::Relaxed);
                shadow.fetch_add(rays.shadow, Ordering::Relaxed);
                discarded.fetch_add(rays.discarded, Ordering::Relaxed);
                for (total, ns) in stages.iter().zip([rays.stages.extend_ns, rays.stages.shade_ns, rays.stages.shadow_ns]) {
                    total.fetch_add(ns, Ordering::Relaxed);
                }
                let done = rows_done.fetch_add(1, Ordering::Relaxed) + 1;
                if !cancelled.stopped() {
                    cancelled.tell(done);
                }
            });
        });
        pool.current_num_threads()
    })?;
    if cancelled.stopped() {
        return Err(RenderError::Cancelled);
    }
    Ok(RenderStats {
        seconds: start.elapsed().as_secs_f64(),
        samples: u64::from(scene.render.width) * u64::from(h) * u64::from(scene.render.spp.max(1)),
        rays: RayCount {
            camera_and_bounce: primary.into_inner(),
            shadow: shadow.into_inner(),
            discarded: discarded.into_inner(),
            stages: {
                let [extend_ns, shade_ns, shadow_ns] = stages.map(AtomicU64::into_inner);
                crate::job::Stages { extend_ns, shade_ns, shadow_ns }
            },
        },
        threads,
    })
}

/// A time-budgeted render and what it reached.
#[derive(Clone, Debug)]
pub struct Progressive {
    /// The image: the mean of every sample taken.
    pub film: Film,
    /// Samples per pixel reached.
    pub spp: u32,
    /// The statistics of all passes together.
    pub stats: RenderStats,
    /// The estimated remaining noise: the mean over pixels of the standard
    /// error of each pixel's luminance, relative to the image's mean luminance.
    pub noise: f64,
}

/// `seconds` as a time budget for [`render_for`].
///
/// # Errors
/// What a budget must be, for anything but more than 0 and less than 10⁷ seconds.
pub fn time_budget(seconds: f64) -> Result<std::time::Duration, String> {
    if seconds.is_finite() && seconds > 0.0 && seconds < 1e7 {
        Ok(std::time::Duration::from_secs_f64(seconds))
    } else {
        Err("give more than 0 and less than 10⁷ seconds".to_string())
    }
}

/// Renders in passes until `budget` is spent (at least one sample per
/// pixel): one sample per pixel first (eight where the path integrator
/// traces the scene in packets: they cost what one does), then as many as
/// the time left allows (at most doubling the count; in packets, the
/// nearest multiple of eight, and none when that is zero), so the image is
/// that of `spp` samples taken in order. The sample count is not known in
/// advance, so samples are placed in the pixel by the Owen-scrambled Sobol sequence
/// ([`crate::sampling::sobol_pair`]), stratified at every power of two.
///
/// # Errors
/// [`RenderError`] when memory or threads cannot be had.
pub fn render_for(scene: &Scene, options: &RenderOptions<'_>, budget: std::time::Duration) -> Result<Progressive, RenderError> {
    if scene.render.integrator == crate::scene::IntegratorKind::Raster {
        // The rasteriser draws one frame; there are no samples to add.
        let (film, stats) = render(scene, options)?;
        return Ok(Progressive { film, spp: 1, stats, noise: 0.0 });
    }
    let (w, h) = (scene.render.width, scene.render.height);
    let n = w as usize * h as usize;
    let mut acc: Vec<[f64; 5]> = Vec::new();
    acc.try_reserve_exact(n).map_err(|_| RenderError::Film(FilmAllocError { bytes: n as u64 * 40 }))?;
    acc.resize(n, [0.0; 5]);
    let start = Instant::now();
    // Progress is the share of the budget spent, told as rows finish.
    let spent = || ((start.elapsed().as_secs_f64() / budget.as_secs_f64().max(1e-9)) * f64::from(h)).min(f64::from(h)) as u32;
    let timed = |_: u32, _: u32| crate::job::report(options, spent(), h);
    let (mut total, spp) = in_pool(options, |pool| {
        // Every pass runs in the one pool.
        let passes = RenderOptions { progress: Some(&timed), pool: Some(pool), ..*options };
        sample_passes(scene, &passes, &mut acc, start, budget)
    })??;
    let mut film = Film::new(w, h).map_err(RenderError::Film)?;
    let k = f64::from(spp);
    let (mut err_sum, mut mean_sum) = (0.0, 0.0);
    for (px, a) in film.pixels_mut().iter_mut().zip(&acc) {
        *px = [(a[0] / k) as f32, (a[1] / k) as f32, (a[2] / k) as f32];
        let mean = a[3] / k;
        let var = (a[4] / k - mean * mean).max(0.0) * k / (k - 1.0).max(1.0);
        err_sum += (var / k).sqrt();
        mean_sum += mean;
    }
    total.seconds = start.elapsed().as_secs_f64();
    total.samples = n as u64 * u64::from(spp);
    let noise = if mean_sum > 0.0 { err_sum / mean_sum } else { 0.0 };
    Ok(Progressive { film, spp, stats: total, noise })
}

/// [`render_for`]'s passes, adding each sample's (r, g, b, luminance,
/// luminance²) to `acc`: the statistics and the samples per pixel reached.
fn sample_passes(scene: &Scene, options: &RenderOptions<'_>, acc: &mut [[f64; 5]], start: Instant, budget: std::time::Duration) -> Result<(RenderStats, u32), RenderError> {
    use crate::color::luminance;
    use crate::sampling::sobol_pair;
    let w = scene.render.width;
    let mut total = RenderStats { seconds: 0.0, samples: 0, rays: RayCount::default(), threads: 0 };
    let mut spp = 0u32;
    let packets = packets_for(scene, options.build());
    // Eight samples of a pixel in packets cost what one does, so passes
    // take them eight at a time.
    let batch = if packets.is_some() { crate::integrators::packet::LANES as u32 } else { 1 };
    while spp == 0 || start.elapsed() < budget {
        // As many samples per pass as the time left allows (one batch at
        // first, then at most doubling): fewer passes, the same samples.
        let left = budget.saturating_sub(start.elapsed()).as_secs_f64();
        let per_sample = start.elapsed().as_secs_f64() / f64::from(spp.max(1));
        let k = if spp == 0 {
            batch
        } else {
            // In packets, the nearest multiple of eight (none: stop).
            let fit = ((left / per_sample.max(1e-9)).floor() as u32).min(spp);
            if batch > 1 { (fit + batch / 2) / batch * batch } else { fit.max(1) }
        };
        if k == 0 {
            break;
        }
        let first = spp;
        let stats = for_each_row(scene, acc, w as usize, options, |y, row, rays, stop| {
            let patterns: Vec<u32> = (0..w).map(|x| pixel_pattern(scene.render.seed, x, y)).collect();
            let place = |x: u32, s| {
                let (u, v) = sobol_pair(s, patterns[x as usize]);
                let (dx, dy) = scene.render.filter.offset(u, v);
                (f64::from(x) + 0.5 + dx, f64::from(y) + 0.5 + dy)
            };
            row_samples(scene, packets.as_ref(), options.wavefront, y, first..first + k, place, rays, |x| stop.now(x), |x, c| {
                let a = &mut row[x as usize];
                let l = luminance(c);
                *a = [a[0] + c.x, a[1] + c.y, a[2] + c.z, a[3] + l, a[4] + l * l];
            });
        })?;
        total.rays.add(stats.rays);
        total.threads = stats.threads;
        spp += k;
    }
    Ok((total, spp))
}
