//! `luxel explain`: every term of the lighting at one pixel.

use crate::overrides::Overrides;
use crate::{load_scene, Failure};
use clap::Args;
use luxel::inspect::explain::explain;
use std::path::PathBuf;

#[derive(Args)]
pub struct ExplainArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// The pixel, as X,Y from the top-left corner.
    #[arg(long, value_parser = parse_pixel)]
    pixel: (u32, u32),
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    overrides: ExplainOverrides,
}

/// The overrides that change what `explain` says: the image size (which
/// ray a pixel is), the sample count and integrator (what its notes say the
/// sum is), and the rasteriser's shading and shadows (the same).
#[derive(Args)]
struct ExplainOverrides {
    /// Image width in pixels (overrides [render] width).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides [render] height).
    #[arg(long)]
    height: Option<u32>,
    /// Samples per pixel the render would take (overrides [render] spp).
    #[arg(long)]
    spp: Option<u32>,
    /// Integrator the render would use (overrides [render] integrator).
    #[arg(long, value_enum)]
    integrator: Option<crate::overrides::IntegratorArg>,
    /// Rasteriser: where lighting is evaluated (overrides [render] shading).
    #[arg(long, value_enum)]
    shading: Option<crate::overrides::ShadingArg>,
    /// Rasteriser: shadow maps ([render] shadow_maps = true).
    #[arg(long)]
    shadows: bool,
}

impl ExplainOverrides {
    fn all(&self) -> Overrides {
        Overrides { width: self.width, height: self.height, spp: self.spp, integrator: self.integrator, shading: self.shading, shadows: self.shadows, ..Overrides::default() }
    }
}

fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let (x, y) = s.split_once(',').ok_or_else(|| format!("`{s}` is not X,Y (e.g. 120,80)"))?;
    let n = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("`{v}` is not a pixel coordinate (a whole number ≥ 0)"));
    Ok((n(x)?, n(y)?))
}

pub fn run(args: &ExplainArgs) -> Result<(), Failure> {
    let mut scene = load_scene(args.scene.as_deref())?;
    let overrides = args.overrides.all();
    overrides.check()?;
    overrides.apply(&mut scene)?;
    let (x, y) = args.pixel;
    let (w, h) = (scene.render.width, scene.render.height);
    if x >= w || y >= h {
        return Err(Failure::Input(format!("error: --pixel {x},{y} is outside the {w}×{h} image; x must be < {w} and y < {h}")));
    }
    let e = explain(&scene, x, y);
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&e.to_json(&scene)).unwrap_or_default());
    } else {
        out!("{}", e.to_text(&scene));
    }
    Ok(())
}
