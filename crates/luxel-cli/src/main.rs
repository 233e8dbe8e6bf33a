//! `luxel`: render scenes with the lecture's lighting models, and inspect them.
//!
//! Exit status: 0 on success, 2 on bad input (a scene error, a bad option),
//! 1 when a render or its output fails.

/// `print!` to standard output that ends the program quietly (status 0)
/// when the reader has gone (`luxel info scene.toml | head`) instead of
/// panicking, and with status 1 on any other write error.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!($($arg)*))
    };
}

/// `eprintln!` that never panics: a message that cannot be written to
/// standard error (`2>/dev/full`) is dropped, and the exit status stays
/// the one the work deserves.
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::write_stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `println!` likewise.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

mod advice;
mod bench;
mod explain;
mod info;
mod frames;
mod overrides;
mod plot;
mod render;
mod serve;
mod sweep;
mod view;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Luxel: the Phong reflection model and its lights, exact and fast.
#[derive(Parser)]
#[command(name = "luxel", version, about = "Luxel: the lighting models of a first graphics course (Phong, Blinn-Phong, Whitted, path tracing), exact and fast", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene (the built-in one when no file is given) to an image.
    Render(render::RenderArgs),
    /// Print what a scene contains, with every parameter resolved, or its errors.
    Info(info::InfoArgs),
    /// Explain one pixel: every term of the lighting equation there.
    Explain(explain::ExplainArgs),
    /// Render once per value of some scene keys, as a labelled contact sheet.
    Sweep(sweep::SweepArgs),
    /// Plot a material's BRDF lobes or a light's falloff and cone.
    Plot(plot::PlotArgs),
    /// Measure: rays per second of the BVH, samples per second of a render.
    Bench(bench::BenchArgs),
    /// Show the rasterised scene in a window: orbit, pan, zoom, switch shading and lights.
    View(view::ViewArgs),
    /// Serve the lighting playground (web/) on 127.0.0.1, opening a scene.
    Serve(serve::ServeArgs),
}

/// A failure with the exit status it deserves.
pub enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// The work itself failed: exit 1.
    Run(String),
}

/// What [`errln!`] does.
fn write_stderr(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut stderr = std::io::stderr().lock();
    let _ = stderr.write_fmt(args).and_then(|()| stderr.flush());
}

/// What [`out!`] and [`outln!`] do.
fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_fmt(args).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        errln!("error: cannot write to standard output: {e}");
        std::process::exit(1);
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Info(args) => info::run(&args),
        Command::Explain(args) => explain::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::View(args) => view::run(&args),
        Command::Serve(args) => serve::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            errln!("{message}");
            ExitCode::from(2)
        }
        Err(Failure::Run(message)) => {
            errln!("error: {message}");
            ExitCode::from(1)
        }
    }
}

/// Loads a scene file, or the built-in scene when `path` is `None`.
fn load_scene(path: Option<&std::path::Path>) -> Result<luxel::scene::Scene, Failure> {
    match path {
        None => Ok(luxel::scene::default_scene()),
        Some(p) => {
            let scene = luxel::scene::load(p).map_err(|e| Failure::Input(e.to_string()))?;
            for w in &scene.warnings {
                errln!("warning: {w}");
            }
            Ok(scene)
        }
    }
}

/// A progress bar on stderr; indicatif draws nothing when stderr is not a terminal.
fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(Some(len), indicatif::ProgressDrawTarget::stderr());
    let template = format!("{{spinner}} {what} [{{bar:40}}] {{percent}}% {{pos}}/{{len}} ETA {{eta}}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}
