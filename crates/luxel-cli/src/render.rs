//! `luxel render`.

use crate::overrides::Overrides;
use crate::{load_scene, progress_bar, Failure};
use clap::{Args, ValueEnum};
use luxel::film::{write_image, ExrPrecision, Film, ImageFormat, OutputOptions};
use luxel::inspect::components::render_components;
use luxel::render::{render, RenderOptions, RenderStats};
use luxel::scene::Scene;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// Output image: .png (8-bit sRGB), .exr (linear) or .pfm (linear float).
    #[arg(short, long, default_value = "luxel.png")]
    output: PathBuf,
    #[command(flatten)]
    overrides: Overrides,
    /// Channel precision of EXR output.
    #[arg(long, value_enum, default_value = "float")]
    exr_precision: ExrPrecisionArg,
    /// Also write the ambient, diffuse, specular and background terms, one
    /// image per light, and the normal, depth and albedo into this folder.
    #[arg(long, value_name = "DIR")]
    components: Option<PathBuf>,
    /// Format of the component images: exr keeps linear values, png is a preview.
    #[arg(long, value_enum, default_value = "exr")]
    components_format: ComponentsFormat,
    /// Render progressively until this much time is spent (e.g. 30s, 2m,
    /// 500ms) instead of a fixed sample count.
    #[arg(long, value_parser = parse_duration)]
    time: Option<std::time::Duration>,
    /// Render an animation: frames A to B − 1 (e.g. 0..48), each at its
    /// instant f / fps with the camera's shutter from there; -o is then a
    /// pattern with %04d for the frame's number.
    #[arg(long, value_parser = crate::frames::parse_frames, value_name = "A..B")]
    frames: Option<std::ops::Range<u32>>,
    /// EXR output holds CIE 1931 XYZ (channels X, Y, Z) instead of linear sRGB.
    #[arg(long)]
    xyz: bool,
    /// Frames per second of --frames.
    #[arg(long, default_value_t = 24.0)]
    fps: f64,
}

/// `30s`, `2m`, `1.5s`, `500ms` as a duration.
pub(crate) fn parse_duration(s: &str) -> Result<std::time::Duration, String> {
    let bad = || format!("`{s}` is not a duration; write e.g. 30s, 2m or 500ms");
    let (num, unit) = s.find(|c: char| c.is_ascii_alphabetic()).map_or((s, "s"), |i| (&s[..i], &s[i..]));
    let v: f64 = num.trim().parse().map_err(|_| bad())?;
    let secs = match unit {
        "ms" => v / 1000.0,
        "s" => v,
        "m" | "min" => v * 60.0,
        "h" => v * 3600.0,
        _ => return Err(bad()),
    };
    luxel::render::time_budget(secs).map_err(|m| format!("`{s}` is no time to render for: {m}, e.g. 30s, 2m or 500ms"))
}

#[derive(Clone, Copy, ValueEnum)]
enum ExrPrecisionArg {
    /// 16-bit half floats.
    Half,
    /// 32-bit floats.
    Float,
}

#[derive(Clone, Copy, ValueEnum)]
enum ComponentsFormat {
    /// Linear OpenEXR.
    Exr,
    /// 8-bit sRGB PNG (exposure and tone map applied).
    Png,
}

pub fn run(args: &RenderArgs) -> Result<(), Failure> {
    if args.xyz && ImageFormat::from_path(&args.output) != Some(ImageFormat::Exr) {
        return Err(Failure::Input(format!("error: --xyz writes EXR channels X, Y, Z: give an .exr output (got {})", args.output.display())));
    }
    if let Some(frames) = &args.frames {
        return animation(args, frames.clone());
    }
    // Every output is checked before any work, so a render never ends in
    // an output that cannot be written.
    check_output_path(&args.output)?;
    if let Some(dir) = &args.components {
        if args.time.is_some() {
            return Err(Failure::Input("error: --components takes the scene's sample count (--spp); it cannot be combined with --time".into()));
        }
        check_components_folder(dir)?;
    }
    let (mut scene, output) = prepare(args)?;

    let bar = progress_bar(u64::from(scene.render.height), "rendering");
    let progress = |done: u32, _total: u32| {
        bar.set_position(u64::from(done));
        std::ops::ControlFlow::Continue(())
    };
    let options = RenderOptions { threads: args.overrides.threads, progress: Some(&progress), ..RenderOptions::default() };
    if let Some(budget) = args.time {
        let p = luxel::render::render_for(&scene, &options, budget).map_err(|e| Failure::Run(e.to_string()))?;
        bar.finish_and_clear();
        scene.render.spp = p.spp;
        write_picture(&scene, &p.film, &p.stats, &args.output, &output)?;
        errln!("reached {} spp in {:.2} s; estimated remaining noise {:.2} % (mean per-pixel standard error / mean luminance)", p.spp, p.stats.seconds, 100.0 * p.noise);
        return Ok(());
    }
    let Some(dir) = &args.components else {
        let (film, stats) = render(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?;
        bar.finish_and_clear();
        return write_picture(&scene, &film, &stats, &args.output, &output);
    };
    // One pass gives the picture and its parts.
    let (components, stats) = render_components(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?;
    bar.finish_and_clear();
    if scene.render.integrator == luxel::scene::IntegratorKind::Raster {
        errln!("note: --components with the raster integrator: the parts are the phong integrator's, ray traced at the same samples; they add up to {}/picture, not to the rasterised {}", dir.display(), args.output.display());
        let rasterised = render(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?.0;
        write_picture(&scene, &rasterised, &stats, &args.output, &output)?;
    } else {
        write_picture(&scene, &components.picture, &stats, &args.output, &output)?;
    }
    let ext = match args.components_format {
        ComponentsFormat::Exr => "exr",
        ComponentsFormat::Png => "png",
    };
    let paths = components.write(dir, ext, &output).map_err(|e| Failure::Run(e.to_string()))?;
    errln!("{} component images in {} (the {} integrator's parts; each set — by term, by source — adds up to picture.{ext})", paths.len(), dir.display(), scene.render.integrator.name());
    Ok(())
}

/// The scene with the options applied (its warnings printed), and how its
/// pictures are written: what a render and an animation both start from.
fn prepare(args: &RenderArgs) -> Result<(Scene, OutputOptions), Failure> {
    args.overrides.check()?;
    let mut scene = load_scene(args.scene.as_deref())?;
    args.overrides.apply(&mut scene)?;
    if args.time.is_some() && scene.render.integrator == luxel::scene::IntegratorKind::Raster {
        return Err(Failure::Input("error: --time renders the ray-traced integrators progressively; the raster integrator draws one frame (leave --time out)".into()));
    }
    crate::advice::warn(&scene, &args.overrides);
    let output = output_options(args, &scene);
    Ok((scene, output))
}

/// How the picture is written: the scene's settings with the options'.
fn output_options(args: &RenderArgs, scene: &Scene) -> OutputOptions {
    OutputOptions {
        exr_precision: match args.exr_precision {
            ExrPrecisionArg::Half => ExrPrecision::Half,
            ExrPrecisionArg::Float => ExrPrecision::Float,
        },
        exr_xyz: args.xyz,
        ..scene.render.output_options()
    }
}

/// `--frames`: every frame rendered and written in turn, with its progress.
fn animation(args: &RenderArgs, frames: std::ops::Range<u32>) -> Result<(), Failure> {
    if args.time.is_some() || args.components.is_some() {
        return Err(Failure::Input("error: --frames renders each frame at the scene's sample count; it cannot be combined with --time or --components".into()));
    }
    if !(args.fps.is_finite() && args.fps > 0.0) {
        return Err(Failure::Input(format!("error: --fps must be a number of frames per second above 0, got {}", args.fps)));
    }
    for f in [frames.start, frames.end - 1] {
        check_output_path(&crate::frames::frame_path(&args.output, f)?)?;
    }
    let (mut scene, output) = prepare(args)?;
    let base = scene.camera.shutter;
    let count = frames.end - frames.start;
    let pool = luxel::render::thread_pool(args.overrides.threads).map_err(|e| Failure::Run(e.to_string()))?;
    for (k, f) in frames.enumerate() {
        scene.camera.shutter = crate::frames::shutter(base, f, args.fps);
        let bar = progress_bar(u64::from(scene.render.height), &format!("frame {}/{count}", k + 1));
        let progress = |done: u32, _total: u32| {
            bar.set_position(u64::from(done));
            std::ops::ControlFlow::Continue(())
        };
        let options = RenderOptions { pool: Some(&pool), progress: Some(&progress), ..RenderOptions::default() };
        let (film, stats) = render(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?;
        bar.finish_and_clear();
        let path = crate::frames::frame_path(&args.output, f)?;
        errln!("frame {}/{count} (t = {:.4} s)", k + 1, scene.camera.shutter[0]);
        write_picture(&scene, &film, &stats, &path, &output)?;
    }
    Ok(())
}

/// Warns of an almost black or white PNG, writes the picture and reports the render.
fn write_picture(scene: &Scene, film: &Film, stats: &RenderStats, path: &Path, output: &OutputOptions) -> Result<(), Failure> {
    crate::advice::exposure(film, path, scene.render.exposure);
    write_image(film, path, output).map_err(|e| Failure::Run(e.to_string()))?;
    report(scene, stats, &path.display().to_string());
    Ok(())
}

/// The components' folder must be a folder that exists or can be made, and be writable.
fn check_components_folder(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Input(format!("error: --components {}: not a folder", dir.display())));
    }
    let existed = dir.exists();
    let fail = |e: std::io::Error| Failure::Input(format!("error: --components {}: cannot write there ({e})", dir.display()));
    std::fs::create_dir_all(dir).map_err(fail)?;
    let written = writable(dir).map_err(fail);
    if written.is_err() && !existed {
        let _ = std::fs::remove_dir(dir);
    }
    written
}

/// Whether files can be made in `dir`: a probe file made and removed at
/// once (outputs themselves are written only once the render succeeded).
fn writable(dir: &Path) -> std::io::Result<()> {
    let probe = dir.join(format!(".luxel-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"")?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// The last line: resolution, samples, seconds, rays per second.
fn report(scene: &Scene, stats: &RenderStats, target: &str) {
    if stats.rays.discarded > 0 {
        errln!("warning: {} samples were NaN or infinite and were left out", stats.rays.discarded);
    }
    let threads = threads(stats.threads);
    if scene.render.integrator == luxel::scene::IntegratorKind::Raster {
        // Rasterised: no rays, and one fragment pass whatever the spp.
        errln!("{}×{}, rasterised, {:.3} s ({threads}) → {target}", scene.render.width, scene.render.height, stats.seconds);
        return;
    }
    errln!(
        "{}×{}, {} spp, {:.3} s, {:.2} Mrays/s ({} camera and bounce + {} shadow rays, {threads}) → {target}",
        scene.render.width,
        scene.render.height,
        scene.render.spp,
        stats.seconds,
        stats.mrays_per_second(),
        stats.rays.camera_and_bounce,
        stats.rays.shadow,
    );
}

/// Refuses, before any work, an output the render could never write.
pub fn check_output_path(path: &Path) -> Result<(), Failure> {
    if ImageFormat::from_path(path).is_none() {
        return Err(Failure::Input(format!(
            "error: {}: unknown image format; the output name must end in .png, .exr or .pfm",
            path.display()
        )));
    }
    check_folder(path)
}

/// The output's folder must exist and the output must not be a folder.
pub fn check_folder(path: &Path) -> Result<(), Failure> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(Failure::Input(format!("error: {}: the folder {} does not exist", path.display(), dir.display())));
    }
    if path.is_dir() {
        return Err(Failure::Input(format!("error: {}: is a folder; give a file name", path.display())));
    }
    writable(dir).map_err(|e| Failure::Input(format!("error: {}: cannot write in {} ({e})", path.display(), dir.display())))
}

/// "1 thread" or "N threads", as every report words it.
pub fn threads(n: usize) -> String {
    if n == 1 { "1 thread".to_string() } else { format!("{n} threads") }
}
