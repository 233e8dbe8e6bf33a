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
    overrides: Overrides,
}

fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let (x, y) = s.split_once(',').ok_or_else(|| format!("`{s}` is not X,Y (e.g. 120,80)"))?;
    let n = |v: &str| v.trim().parse::<u32>().map_err(|_| format!("`{v}` is not a pixel coordinate (a whole number ≥ 0)"));
    Ok((n(x)?, n(y)?))
}

pub fn run(args: &ExplainArgs) -> Result<(), Failure> {
    let mut scene = load_scene(args.scene.as_deref())?;
    args.overrides.apply(&mut scene)?;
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
