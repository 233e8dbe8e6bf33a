//! The keyword arguments that override a scene's `[render]` table for one
//! call, checked as the command line checks its options.

use luxel::scene::{check_image_size, IntegratorKind, RenderSettings, MAX_SPP};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `spp`, `integrator`, `width`, `height`, `seed` as given (`None`: the
/// scene's own).
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    pub spp: Option<u32>,
    pub integrator: Option<String>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub seed: Option<u64>,
}

impl Overrides {
    /// `settings` with these overrides.
    ///
    /// # Errors
    /// `ValueError` saying what is wrong and what is allowed.
    pub fn applied(&self, settings: &RenderSettings) -> PyResult<RenderSettings> {
        let mut r = settings.clone();
        if let Some(spp) = self.spp {
            if spp == 0 || spp > MAX_SPP {
                return Err(PyValueError::new_err(format!("spp must be between 1 and {MAX_SPP}, got {spp}")));
            }
            r.spp = spp;
        }
        if let Some(name) = &self.integrator {
            r.integrator = IntegratorKind::from_name(name).ok_or_else(|| {
                let names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
                PyValueError::new_err(format!("integrator must be one of {}, got {name:?}", names.join(", ")))
            })?;
        }
        r.width = self.width.unwrap_or(r.width);
        r.height = self.height.unwrap_or(r.height);
        check_image_size(r.width, r.height).map_err(|m| PyValueError::new_err(format!("width, height: {m}")))?;
        r.seed = self.seed.unwrap_or(r.seed);
        Ok(r)
    }
}

/// `threads` checked: at least 1, or `None` for every core.
///
/// # Errors
/// `ValueError` for 0.
pub fn threads(threads: Option<usize>) -> PyResult<Option<usize>> {
    if threads == Some(0) {
        return Err(PyValueError::new_err("threads must be at least 1 (or None for every core)"));
    }
    Ok(threads)
}
