//! `luxel plot brdf` and `luxel plot light`.

use crate::render::check_folder;
use crate::{load_scene, Failure};
use clap::{Args, Subcommand};
use luxel::inspect::canvas::CanvasFormat;
use luxel::inspect::{plot_brdf, plot_light};
use std::path::PathBuf;

#[derive(Args)]
pub struct PlotArgs {
    #[command(subcommand)]
    what: PlotCommand,
}

#[derive(Subcommand)]
enum PlotCommand {
    /// A material's reflected lobe in the plane of incidence: Phong,
    /// Blinn-Phong and energy-normalised Phong side by side.
    Brdf {
        /// The material's name in the scene.
        #[arg(long)]
        material: String,
        /// Scene file (TOML or .json); the built-in scene when omitted.
        scene: Option<PathBuf>,
        /// Output: .svg or .png.
        #[arg(short, long, default_value = "lobe.svg")]
        output: PathBuf,
    },
    /// A point or spot light's distance falloff and cone factor, with the
    /// other systems' conventions beside them.
    Light {
        /// The light's index in the scene's [[lights]] (from 0).
        #[arg(long)]
        light: usize,
        /// Scene file (TOML or .json); the built-in scene when omitted.
        scene: Option<PathBuf>,
        /// Output: .svg or .png.
        #[arg(short, long, default_value = "light.svg")]
        output: PathBuf,
    },
}

fn check_plot_output(path: &std::path::Path) -> Result<(), Failure> {
    if CanvasFormat::from_path(path).is_none() {
        return Err(Failure::Input(format!("error: {}: a plot is written as .svg or .png", path.display())));
    }
    check_folder(path)
}

pub fn run(args: &PlotArgs) -> Result<(), Failure> {
    let (canvas, output) = match &args.what {
        PlotCommand::Brdf { material, scene, output } => {
            check_plot_output(output)?;
            let scene = load_scene(scene.as_deref())?;
            let Some(m) = scene.materials.iter().find(|m| &m.name == material) else {
                let names: Vec<&str> = scene.materials.iter().map(|m| m.name.as_str()).collect();
                return Err(Failure::Input(format!("error: {}: no material \"{material}\"; the materials are: {}", scene.source, names.join(", "))));
            };
            (plot_brdf::plot(m), output)
        }
        PlotCommand::Light { light, scene, output } => {
            check_plot_output(output)?;
            let scene = load_scene(scene.as_deref())?;
            let n = scene.lights.len();
            let Some(l) = scene.lights.get(*light) else {
                return Err(Failure::Input(format!("error: {}: there is no light {light}; the scene has {n} light(s), numbered from 0", scene.source)));
            };
            let Some(canvas) = plot_light::plot(l) else {
                return Err(Failure::Input(format!("error: light {light} \"{}\" is {}: it has no distance falloff or cone to plot; choose a point or spot light", l.name, l.kind_name())));
            };
            (canvas, output)
        }
    };
    canvas.save(output).map_err(|e| Failure::Run(e.to_string()))?;
    errln!("{}×{} plot → {}", canvas.width(), canvas.height(), output.display());
    Ok(())
}
