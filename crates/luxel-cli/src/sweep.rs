//! `luxel sweep`: one render per value of some scene keys, as a labelled
//! contact sheet.

use crate::overrides::Overrides;
use crate::render::check_folder;
use crate::{progress_bar, Failure};
use clap::Args;
use luxel::film::write_png_rgb8;
use luxel::inspect::sweep::{contact_sheet, scenes, Sweep};
use luxel::render::RenderOptions;
use luxel::scene::Document;
use std::path::PathBuf;

#[derive(Args)]
pub struct SweepArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// KEY=V1,V2,...: a scene value by its dot path and the values to try
    /// (e.g. materials.teal.shininess=2,16,64). Repeat for combinations.
    #[arg(long = "set", required = true, value_name = "KEY=V1,V2,...")]
    sets: Vec<Sweep>,
    /// The contact sheet (PNG).
    #[arg(short, long, default_value = "sheet.png")]
    output: PathBuf,
    /// Images per row (default: the number of values of the first --set).
    #[arg(long)]
    columns: Option<usize>,
    #[command(flatten)]
    overrides: Overrides,
}

pub fn run(args: &SweepArgs) -> Result<(), Failure> {
    if !args.output.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(Failure::Input(format!("error: {}: a contact sheet is a PNG; the name must end in .png", args.output.display())));
    }
    check_folder(&args.output)?;
    args.overrides.check()?;
    let doc = match &args.scene {
        Some(p) => Document::load(p),
        None => Document::parse(luxel::scene::DEFAULT_SCENE_TOML, "<built-in scene>", luxel::scene::SourceFormat::Toml),
    }
    .map_err(|e| Failure::Input(e.to_string()))?;
    // Check every combination, then render.
    let list = scenes(&doc, &args.sets, &luxel::scene::files::Disk, |scene| {
        args.overrides.apply(scene).map_err(|e| match e {
            Failure::Input(m) | Failure::Run(m) => m,
        })
    })
    .map_err(|e| Failure::Input(e.to_string()))?;
    let columns = args.columns.unwrap_or(args.sets[0].values.len()).max(1);
    let bar = progress_bar(list.len() as u64, "sweep");
    let start = std::time::Instant::now();
    // One pool for every render of the sweep.
    let pool = luxel::render::thread_pool(args.overrides.threads).map_err(|e| Failure::Run(e.to_string()))?;
    let options = RenderOptions { pool: Some(&pool), ..RenderOptions::default() };
    let (w, h, rgb) = contact_sheet(&list, columns, &options, |n| bar.set_position(n as u64)).map_err(|e| Failure::Run(e.to_string()))?;
    bar.finish_and_clear();
    write_png_rgb8(&args.output, w, h, &rgb).map_err(|e| Failure::Run(e.to_string()))?;
    errln!("{} renders, {:.3} s → {} ({w}×{h})", list.len(), start.elapsed().as_secs_f64(), args.output.display());
    Ok(())
}
