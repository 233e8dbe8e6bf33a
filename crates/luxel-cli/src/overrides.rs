//! The command-line options that override a scene's `[render]` table,
//! shared by every command that renders.

use crate::Failure;
use clap::{Args, ValueEnum};
use luxel::film::Tonemap;
use luxel::raster::pipeline::Shading;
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
    /// Rasteriser: where lighting is evaluated (overrides [render] shading).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// Rasteriser: shadow maps for directional and spot lights ([render] shadow_maps = true).
    #[arg(long)]
    pub shadows: bool,
    /// Rasteriser: coverage samples per pixel, 1 or 4 (overrides [render] msaa).
    #[arg(long)]
    pub msaa: Option<u32>,
    /// Rasteriser: run the lecture's GLSL shaders as OpenGL does ([render]
    /// glsl_exact = true); PNG output then holds the linear values, as an
    /// OpenGL framebuffer does.
    #[arg(long)]
    pub glsl_exact: bool,
    /// Path tracing at four wavelengths a path (360–830 nm) instead of RGB
    /// ([render] spectral = true).
    #[arg(long)]
    pub spectral: bool,
    /// Path tracing: which lights each vertex samples (overrides [render]
    /// light_sampler).
    #[arg(long, value_enum)]
    pub light_sampler: Option<LightSamplerArg>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum LightSamplerArg {
    /// One light a vertex, each equally likely: one shadow ray a vertex.
    Uniform,
    /// Every light at every vertex: less noise a sample, more time.
    All,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ShadingArg {
    /// Lighting once per face.
    Flat,
    /// Lighting per vertex, colours interpolated.
    Gouraud,
    /// Lighting per fragment, normals interpolated.
    Phong,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum IntegratorArg {
    /// The lecture's Phong model with shadow rays.
    Phong,
    /// Phong plus recursive mirror reflection and refraction.
    Whitted,
    /// Monte Carlo path tracing of the rendering equation.
    Path,
    /// The rasteriser (vertex and fragment stages, as OpenGL draws).
    Raster,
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
        if let Some(m) = self.msaa {
            if m != 1 && m != 4 {
                return Err(Failure::Input(format!("error: --msaa must be 1 or 4 samples per pixel, got {m}")));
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
            Some(IntegratorArg::Raster) => r.integrator = IntegratorKind::Raster,
            None => {}
        }
        if r.integrator != IntegratorKind::Path {
            if self.spectral {
                return Err(Failure::Input(format!("error: --spectral renders with the path integrator, not {}; add --integrator path", r.integrator.name())));
            }
            // A spectral scene rendered by another integrator is rendered in RGB.
            r.spectral = false;
        }
        r.spectral |= self.spectral;
        match self.light_sampler {
            Some(LightSamplerArg::Uniform) => r.light_sampler = luxel::lights::LightSampler::Uniform,
            Some(LightSamplerArg::All) => r.light_sampler = luxel::lights::LightSampler::All,
            None => {}
        }
        if let Some(s) = self.shading {
            r.raster.shading = match s {
                ShadingArg::Flat => Shading::Flat,
                ShadingArg::Gouraud => Shading::Gouraud,
                ShadingArg::Phong => Shading::Phong,
            };
        }
        r.raster.shadow_maps |= self.shadows;
        r.raster.msaa = self.msaa.unwrap_or(r.raster.msaa);
        r.raster.glsl_exact |= self.glsl_exact;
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
