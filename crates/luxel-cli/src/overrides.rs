//! The command-line options that override a scene's `[render]` table,
//! shared by every command that renders.

use crate::Failure;
use clap::{Args, ValueEnum};
use luxel::film::Tonemap;
use luxel::scene::{check_image_size, IntegratorKind, Scene, MAX_SPP};

#[derive(Args, Clone, Default)]
pub struct Overrides {
    /// Image width in pixels (overrides [render] width).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (overrides [render] height).
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (overrides [render] spp).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Seed of all random choices (overrides [render] seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Integrator (overrides [render] integrator).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// Exposure in stops for PNG output (overrides [render] exposure).
    #[arg(long, allow_hyphen_values = true)]
    pub exposure: Option<f64>,
    /// Tone map for PNG output (overrides [render] tonemap).
    #[arg(long, value_enum)]
    pub tonemap: Option<TonemapArg>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum IntegratorArg {
    /// The lecture's Phong model with shadow rays.
    Phong,
    /// Phong plus recursive mirror reflection and refraction.
    Whitted,
    /// Monte Carlo path tracing of the rendering equation.
    Path,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TonemapArg {
    /// clamp(x, 0, 1), as a GLSL shader writing 8 bits.
    Clamp,
    /// x / (1 + x).
    Reinhard,
    /// Narkowicz's ACES filmic fit.
    Aces,
}

impl Overrides {
    /// Checks the options (before any work is done).
    pub fn check(&self) -> Result<(), Failure> {
        if let Some(spp) = self.spp {
            if spp == 0 || spp > MAX_SPP {
                return Err(Failure::Input(format!("error: --spp must be between 1 and {MAX_SPP}, got {spp}")));
            }
        }
        if let Some(e) = self.exposure {
            if !e.is_finite() {
                return Err(Failure::Input(format!("error: --exposure must be a finite number of stops, got {e}")));
            }
        }
        if self.threads == Some(0) {
            return Err(Failure::Input("error: --threads must be at least 1".into()));
        }
        Ok(())
    }

    /// Applies the options to a scene.
    pub fn apply(&self, scene: &mut Scene) -> Result<(), Failure> {
        self.check()?;
        let r = &mut scene.render;
        r.width = self.width.unwrap_or(r.width);
        r.height = self.height.unwrap_or(r.height);
        check_image_size(r.width, r.height).map_err(|m| Failure::Input(format!("error: --width/--height: {m}")))?;
        r.spp = self.spp.unwrap_or(r.spp);
        r.seed = self.seed.unwrap_or(r.seed);
        match self.integrator {
            Some(IntegratorArg::Phong) => r.integrator = IntegratorKind::Phong,
            Some(IntegratorArg::Whitted) => r.integrator = IntegratorKind::Whitted,
            Some(IntegratorArg::Path) => r.integrator = IntegratorKind::Path,
            None => {}
        }
        r.exposure = self.exposure.unwrap_or(r.exposure);
        if let Some(t) = self.tonemap {
            r.tonemap = match t {
                TonemapArg::Clamp => Tonemap::Clamp,
                TonemapArg::Reinhard => Tonemap::Reinhard,
                TonemapArg::Aces => Tonemap::Aces,
            };
        }
        Ok(())
    }
}
