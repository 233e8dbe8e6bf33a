//! A render job's shared vocabulary, below every renderer: how to run it
//! (threads, progress), what it did (statistics, ray counts), how it can
//! fail, and its thread pool. The ray-traced integrators, the rasteriser
//! and the scene's transmittance queries all speak it; it depends on none
//! of them.

use crate::film::FilmAllocError;
pub use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};

/// Called with (rows finished, total rows) as rows complete; returning
/// [`ControlFlow::Break`] cancels the render, which then ends with
/// [`RenderError::Cancelled`] as soon as the rows in flight are done.
pub type Progress<'a> = &'a (dyn Fn(u32, u32) -> ControlFlow<()> + Sync);

/// How to run a render (what the scene does not say).
#[derive(Clone, Copy, Default)]
pub struct RenderOptions<'a> {
    /// Worker threads; `None` uses every core.
    pub threads: Option<usize>,
    /// Progress callback, which can cancel the render.
    pub progress: Option<Progress<'a>>,
    /// The caller's thread pool to render in (`threads` is then ignored);
    /// `None` starts one for the render.
    pub pool: Option<&'a rayon::ThreadPool>,
    /// Run the portable build of the lane loops even where the processor
    /// has AVX2 (both draw the same images; see [`crate::simd`]).
    pub portable: bool,
    /// Trace the `path` integrator's samples with the wavefront driver
    /// ([`crate::integrators::wavefront`]) where the packets do not take
    /// the scene: the same image, bit for bit, each row's paths advanced
    /// together and their rays traced as streams.
    pub wavefront: bool,
}

impl RenderOptions<'_> {
    /// The build of the lane loops this render runs.
    #[must_use]
    pub fn build(&self) -> crate::simd::Build {
        crate::simd::Build::chosen(self.portable)
    }
}

/// What a render did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderStats {
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Samples taken (pixels × spp).
    pub samples: u64,
    /// Rays traced.
    pub rays: RayCount,
    /// Threads used.
    pub threads: usize,
}

impl RenderStats {
    /// Millions of rays per second.
    #[must_use]
    pub fn mrays_per_second(&self) -> f64 {
        self.rays.total() as f64 / self.seconds.max(1e-9) / 1e6
    }
}

/// A render could not run.
#[derive(Debug)]
pub enum RenderError {
    /// Not enough memory for the film.
    Film(FilmAllocError),
    /// The thread pool could not start.
    Threads(String),
    /// The progress callback cancelled the render.
    Cancelled,
    /// Rows were asked for that the render cannot give (what and why).
    Rows(String),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Film(e) => e.fmt(f),
            RenderError::Threads(e) => write!(f, "cannot start the render threads: {e}"),
            RenderError::Cancelled => write!(f, "the render was cancelled"),
            RenderError::Rows(m) => m.fmt(f),
        }
    }
}

impl std::error::Error for RenderError {}

/// Counters an integrator keeps while it works.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCount {
    /// Rays traced from the camera and on from each surface (reflected,
    /// refracted and path-bounce rays).
    pub camera_and_bounce: u64,
    /// Shadow rays traced.
    pub shadow: u64,
    /// Samples dropped because they were NaN or infinite.
    pub discarded: u64,
    /// Where the wavefront driver spent its time (zero for the others).
    pub stages: Stages,
}

/// Nanoseconds the wavefront driver spent in each of its stages, summed
/// over threads; the rest of a render's thread time is "other" (camera
/// rays, adding up, the threads' waits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stages {
    /// Tracing the paths' rays to their next surfaces (closest-hit streams
    /// and hit records).
    pub extend_ns: u64,
    /// The vertices: emission, light sampling, the BSDF's sample.
    pub shade_ns: u64,
    /// Tracing the shadow rays (any-hit streams) and adding what got through.
    pub shadow_ns: u64,
}

impl Stages {
    /// Adds another's times to these.
    pub fn add(&mut self, other: Stages) {
        self.extend_ns += other.extend_ns;
        self.shade_ns += other.shade_ns;
        self.shadow_ns += other.shadow_ns;
    }
}

impl RayCount {
    /// All rays.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.camera_and_bounce + self.shadow
    }

    /// Adds another count to this one.
    pub fn add(&mut self, other: RayCount) {
        self.camera_and_bounce += other.camera_and_bounce;
        self.shadow += other.shadow;
        self.discarded += other.discarded;
        self.stages.add(other.stages);
    }
}

/// A thread pool of `threads` workers, or of every core.
///
/// # Errors
/// [`RenderError::Threads`] when the pool cannot start.
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, RenderError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n.max(1));
    }
    builder.build().map_err(|e| RenderError::Threads(e.to_string()))
}

/// Runs `work` in the render's pool: the caller's (`options.pool`), else a
/// new one of `options.threads` workers.
///
/// # Errors
/// [`RenderError::Threads`] when a new pool cannot start.
pub fn in_pool<R>(options: &RenderOptions<'_>, work: impl FnOnce(&rayon::ThreadPool) -> R) -> Result<R, RenderError> {
    match options.pool {
        Some(pool) => Ok(work(pool)),
        None => Ok(work(&thread_pool(options.threads)?)),
    }
}

/// Whether a render was cancelled. Work asks [`Stop::now`] before each
/// pixel; at every [`Stop::EVERY`]th pixel of a row, once [`Stop::POLL_MS`]
/// have passed since the callback was last asked, it asks the progress
/// callback again (with the rows finished so far). So a cancel stops the
/// render within a few pixels' time however long a row takes, at the cost
/// of one shared read a pixel (nothing a thread writes per pixel).
pub struct Stop<'a> {
    stopped: AtomicBool,
    start: web_time::Instant,
    /// Milliseconds after `start` the callback was last asked.
    asked_ms: AtomicU64,
    options: &'a RenderOptions<'a>,
    rows_done: &'a AtomicU32,
    rows: u32,
}

impl<'a> Stop<'a> {
    /// Pixels of a row between two looks at the clock.
    pub const EVERY: u32 = 16;
    /// The least time between two calls of the callback within rows.
    pub const POLL_MS: u64 = 20;

    /// Not stopped; `rows_done` of `rows` is what the callback is told.
    #[must_use]
    pub fn new(options: &'a RenderOptions<'a>, rows_done: &'a AtomicU32, rows: u32) -> Self {
        Self { stopped: AtomicBool::new(false), start: web_time::Instant::now(), asked_ms: AtomicU64::new(0), options, rows_done, rows }
    }

    /// Whether to stop before pixel `x` of a row.
    #[inline]
    #[must_use]
    pub fn now(&self, x: u32) -> bool {
        if self.stopped.load(Ordering::Relaxed) {
            return true;
        }
        if self.options.progress.is_some() && x % Self::EVERY == Self::EVERY - 1 {
            let ms = self.start.elapsed().as_millis() as u64;
            if ms >= self.asked_ms.load(Ordering::Relaxed) + Self::POLL_MS {
                self.asked_ms.store(ms, Ordering::Relaxed);
                self.tell(self.rows_done.load(Ordering::Relaxed));
            }
        }
        self.stopped.load(Ordering::Relaxed)
    }

    /// Tells the callback `done` rows are finished; stops if it says so.
    pub fn tell(&self, done: u32) {
        if report(self.options, done, self.rows).is_break() {
            self.stopped.store(true, Ordering::Relaxed);
        }
    }

    /// Whether the render was stopped.
    #[must_use]
    pub fn stopped(&self) -> bool {
        self.stopped.load(Ordering::Relaxed)
    }
}

/// Tells `options`' progress callback (if any) that `done` of `total`
/// rows are finished; whether the render goes on.
pub fn report(options: &RenderOptions<'_>, done: u32, total: u32) -> ControlFlow<()> {
    options.progress.map_or(ControlFlow::Continue(()), |p| p(done, total))
}

