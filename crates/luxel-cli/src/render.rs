//! `luxel render`.

use crate::{load_scene, Failure};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use luxel::film::{write_image, ExrPrecision, ImageFormat, OutputOptions, Tonemap};
use luxel::render::{render, RenderOptions};
use luxel::scene::{check_image_size, IntegratorKind, MAX_SPP};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// Output image: .png (8-bit sRGB), .exr (linear) or .pfm (linear float).
    #[arg(short, long, default_value = "luxel.png")]
    output: PathBuf,
    /// Image width in pixels (overrides [render] width).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides [render] height).
    #[arg(long)]
    height: Option<u32>,
    /// Samples per pixel (overrides [render] spp).
    #[arg(long)]
    spp: Option<u32>,
    /// Seed of all random choices (overrides [render] seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Integrator (overrides [render] integrator).
    #[arg(long, value_enum)]
    integrator: Option<IntegratorArg>,
    /// Exposure in stops for PNG output (overrides [render] exposure).
    #[arg(long, allow_hyphen_values = true)]
    exposure: Option<f64>,
    /// Tone map for PNG output (overrides [render] tonemap).
    #[arg(long, value_enum)]
    tonemap: Option<TonemapArg>,
    /// Channel precision of EXR output.
    #[arg(long, value_enum, default_value = "float")]
    exr_precision: ExrPrecisionArg,
}

#[derive(Clone, Copy, ValueEnum)]
enum IntegratorArg {
    /// The lecture's Phong model with shadow rays.
    Phong,
}

#[derive(Clone, Copy, ValueEnum)]
enum TonemapArg {
    /// clamp(x, 0, 1), as a GLSL shader writing 8 bits.
    Clamp,
    /// x / (1 + x).
    Reinhard,
    /// Narkowicz's ACES filmic fit.
    Aces,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExrPrecisionArg {
    /// 16-bit half floats.
    Half,
    /// 32-bit floats.
    Float,
}

pub fn run(args: &RenderArgs) -> Result<(), Failure> {
    check_output_path(&args.output)?;
    let mut scene = load_scene(args.scene.as_deref())?;
    let settings = &mut scene.render;
    settings.width = args.width.unwrap_or(settings.width);
    settings.height = args.height.unwrap_or(settings.height);
    check_image_size(settings.width, settings.height).map_err(|m| Failure::Input(format!("error: --width/--height: {m}")))?;
    if let Some(spp) = args.spp {
        if spp == 0 || spp > MAX_SPP {
            return Err(Failure::Input(format!("error: --spp must be between 1 and {MAX_SPP}, got {spp}")));
        }
        settings.spp = spp;
    }
    settings.seed = args.seed.unwrap_or(settings.seed);
    if let Some(IntegratorArg::Phong) = args.integrator {
        settings.integrator = IntegratorKind::Phong;
    }
    if let Some(e) = args.exposure {
        if !e.is_finite() {
            return Err(Failure::Input(format!("error: --exposure must be a finite number of stops, got {e}")));
        }
        settings.exposure = e;
    }
    if let Some(t) = args.tonemap {
        settings.tonemap = match t {
            TonemapArg::Clamp => Tonemap::Clamp,
            TonemapArg::Reinhard => Tonemap::Reinhard,
            TonemapArg::Aces => Tonemap::Aces,
        };
    }
    if args.threads == Some(0) {
        return Err(Failure::Input("error: --threads must be at least 1".into()));
    }

    let bar = progress_bar(u64::from(scene.render.height));
    let progress = |done: u32, _total: u32| bar.set_position(u64::from(done));
    let options = RenderOptions { threads: args.threads, progress: Some(&progress) };
    let (film, stats) = render(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?;
    bar.finish_and_clear();

    let output = OutputOptions {
        exposure: scene.render.exposure,
        tonemap: scene.render.tonemap,
        exr_precision: match args.exr_precision {
            ExrPrecisionArg::Half => ExrPrecision::Half,
            ExrPrecisionArg::Float => ExrPrecision::Float,
        },
    };
    write_image(&film, &args.output, &output).map_err(|e| Failure::Run(e.to_string()))?;
    eprintln!(
        "{}×{}, {} spp, {:.3} s, {:.2} Mrays/s ({} primary + {} shadow rays, {} threads) → {}",
        film.width(),
        film.height(),
        scene.render.spp,
        stats.seconds,
        stats.mrays_per_second(),
        stats.rays.primary,
        stats.rays.shadow,
        stats.threads,
        args.output.display()
    );
    Ok(())
}

/// Refuses, before any work, an output the render could never write.
fn check_output_path(path: &Path) -> Result<(), Failure> {
    if ImageFormat::from_path(path).is_none() {
        return Err(Failure::Input(format!(
            "error: {}: unknown image format; the output name must end in .png, .exr or .pfm",
            path.display()
        )));
    }
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(Failure::Input(format!("error: {}: the folder {} does not exist", path.display(), dir.display())));
    }
    if path.is_dir() {
        return Err(Failure::Input(format!("error: {}: is a folder; give a file name", path.display())));
    }
    Ok(())
}

/// A row counter on stderr; indicatif draws nothing when stderr is not a terminal.
fn progress_bar(rows: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(rows), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{spinner} rendering [{bar:40}] {percent}% rows {pos}/{len} ETA {eta}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}
