//! `luxel plot brdf`, `luxel plot light` and `luxel plot spectrum`.

use crate::render::check_folder;
use crate::{load_scene, Failure};
use clap::{Args, Subcommand};
use luxel::inspect::canvas::CanvasFormat;
use luxel::inspect::{plot_brdf, plot_light, plot_spectrum};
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
    /// The spectra a spectral render gives a material's colours (and a
    /// dispersive glass's index) or a light, with their RGB swatches.
    Spectrum {
        /// The material's name in the scene.
        #[arg(long, conflicts_with = "light", required_unless_present = "light")]
        material: Option<String>,
        /// The light's index in the scene's [[lights]] (from 0).
        #[arg(long)]
        light: Option<usize>,
        /// Scene file (TOML or .json); the built-in scene when omitted.
        scene: Option<PathBuf>,
        /// Output: .svg or .png.
        #[arg(short, long, default_value = "spectrum.svg")]
        output: PathBuf,
    },
}

fn check_plot_output(path: &std::path::Path) -> Result<(), Failure> {
    if CanvasFormat::from_path(path).is_none() {
        return Err(Failure::Input(format!("error: {}: a plot is written as .svg or .png", path.display())));
    }
    check_folder(path)
}

fn find_material<'s>(scene: &'s luxel::scene::Scene, name: &str) -> Result<&'s luxel::materials::Material, Failure> {
    scene.materials.iter().find(|m| m.name == name).ok_or_else(|| {
        let names: Vec<&str> = scene.materials.iter().map(|m| m.name.as_str()).collect();
        Failure::Input(format!("error: {}: no material \"{name}\"; the materials are: {}", scene.source, names.join(", ")))
    })
}

fn find_light(scene: &luxel::scene::Scene, i: usize) -> Result<&luxel::lights::Light, Failure> {
    scene.lights.get(i).ok_or_else(|| Failure::Input(format!("error: {}: there is no light {i}; the scene has {} light(s), numbered from 0", scene.source, scene.lights.len())))
}

pub fn run(args: &PlotArgs) -> Result<(), Failure> {
    let (canvas, output) = match &args.what {
        PlotCommand::Brdf { material, scene, output } => {
            check_plot_output(output)?;
            let scene = load_scene(scene.as_deref())?;
            (plot_brdf::plot(find_material(&scene, material)?), output)
        }
        PlotCommand::Spectrum { material, light, scene, output } => {
            check_plot_output(output)?;
            let scene = load_scene(scene.as_deref())?;
            let canvas = match (material, light) {
                (Some(m), _) => plot_spectrum::material(find_material(&scene, m)?),
                (None, Some(i)) => plot_spectrum::light(find_light(&scene, *i)?),
                (None, None) => unreachable!("clap requires one"),
            };
            (canvas, output)
        }
        PlotCommand::Light { light, scene, output } => {
            check_plot_output(output)?;
            let scene = load_scene(scene.as_deref())?;
            let l = find_light(&scene, *light)?;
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
