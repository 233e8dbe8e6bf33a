//! Running the engine from Python: the work runs on a thread of its own,
//! in a thread pool kept between calls, with the GIL released; the calling
//! thread wakes every few milliseconds to update the progress bar and to
//! let Python handle signals, so Ctrl-C (or a progress callback that
//! returns `False`) cancels the render within a few pixels' time (the
//! engine asks again between pixels: `luxel::job::Stop`).

use crate::errors::render_error;
use luxel::render::{thread_pool, ControlFlow, RenderError, RenderOptions};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

/// The pool of `threads` workers (every core for `None`), made once.
fn pool(threads: Option<usize>) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: OnceLock<Mutex<HashMap<Option<usize>, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let mut pools = POOLS.get_or_init(Mutex::default).lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(p) = pools.get(&threads) {
        return Ok(p.clone());
    }
    let made = Arc::new(thread_pool(threads).map_err(|e| PyRuntimeError::new_err(e.to_string()))?);
    pools.insert(threads, made.clone());
    Ok(made)
}

/// What the caller asked to see of the progress.
enum Report<'py> {
    Nothing,
    /// A tqdm bar.
    Bar(Bound<'py, PyAny>),
    /// `callback(done, total)`; returning `False` cancels.
    Callback(Bound<'py, PyAny>),
}

impl<'py> Report<'py> {
    /// `progress=True` or not given (a tqdm bar where tqdm is installed),
    /// `False` (nothing), or a callable.
    fn new(py: Python<'py>, progress: Option<&Bound<'py, PyAny>>, what: &str, total: u32) -> PyResult<Self> {
        let on = progress.map_or(Ok(true), |p| p.extract::<bool>());
        if let Ok(on) = on {
            if !on {
                return Ok(Report::Nothing);
            }
            let Ok(tqdm) = py.import("tqdm.auto").and_then(|m| m.getattr("tqdm")) else { return Ok(Report::Nothing) };
            let kwargs = pyo3::types::PyDict::new(py);
            kwargs.set_item("total", total)?;
            kwargs.set_item("desc", what)?;
            kwargs.set_item("leave", false)?;
            return Ok(Report::Bar(tqdm.call((), Some(&kwargs))?));
        }
        if let Some(f) = progress.filter(|p| p.is_callable()) {
            return Ok(Report::Callback(f.clone()));
        }
        Err(PyValueError::new_err("progress must be True, False or a callable taking (done, total)"))
    }

    /// Shows `done` of `total`; whether to go on.
    fn show(&self, done: u32, total: u32) -> PyResult<bool> {
        match self {
            Report::Nothing => Ok(true),
            Report::Bar(bar) => {
                bar.setattr("total", total)?;
                bar.setattr("n", done)?;
                bar.call_method0("refresh")?;
                Ok(true)
            }
            Report::Callback(f) => {
                let answer = f.call1((done, total))?;
                Ok(answer.is_none() || answer.is_truthy()?)
            }
        }
    }

    fn close(&self) {
        if let Report::Bar(bar) = self {
            let _ = bar.call_method0("close");
        }
    }
}

/// Runs `work` (a render given its options) on `threads` workers with the
/// GIL released, reporting progress (`total` steps expected) as `progress`
/// asks, and cancelling on a signal that raises or a callback's `False`.
pub fn cancellable<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    progress: Option<&Bound<'_, PyAny>>,
    what: &str,
    total: u32,
    work: impl FnOnce(&RenderOptions<'_>) -> Result<T, RenderError> + Send,
) -> PyResult<T> {
    let pool = pool(threads)?;
    let report = Report::new(py, progress, what, total)?;
    let done = AtomicU32::new(0);
    let steps = AtomicU32::new(total);
    let stop = AtomicBool::new(false);
    let tell = |d: u32, t: u32| {
        done.store(d, Ordering::Relaxed);
        steps.store(t, Ordering::Relaxed);
        if stop.load(Ordering::Relaxed) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    };
    let outcome = std::thread::scope(|s| {
        let worker = s.spawn(|| work(&RenderOptions { progress: Some(&tell), pool: Some(&pool), ..RenderOptions::default() }));
        let mut interrupted = None;
        while !worker.is_finished() {
            py.detach(|| {
                for _ in 0..10 {
                    if worker.is_finished() {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
            if interrupted.is_some() {
                continue;
            }
            let go_on = py.check_signals().and_then(|()| report.show(done.load(Ordering::Relaxed), steps.load(Ordering::Relaxed)));
            match go_on {
                Ok(true) => {}
                Ok(false) => stop.store(true, Ordering::Relaxed),
                Err(e) => {
                    stop.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
        }
        (worker.join(), interrupted)
    });
    report.close();
    match outcome {
        (_, Some(e)) => Err(e),
        (Ok(Ok(value)), None) => Ok(value),
        (Ok(Err(e)), None) => Err(render_error(py, e)),
        (Err(_), None) => Err(PyRuntimeError::new_err("the render failed (an internal error); please report it")),
    }
}
