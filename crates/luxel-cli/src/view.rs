//! `luxel view`: the rasterised scene in a window, in real time.
//!
//! | input | does |
//! |---|---|
//! | left drag | orbit round the look-at point |
//! | right drag | pan |
//! | wheel | zoom (dolly) |
//! | `S` | shading: flat → Gouraud → Phong |
//! | `B` | Phong ↔ Blinn-Phong specular, every material |
//! | `1`…`9` | light 1…9 on or off; `L` all lights |
//! | `+` / `−` | shininess of the material under the cursor × or ÷ 1.25 |
//! | `Esc`, `Q` | quit |
//!
//! The frame rate is in the title. A frame is drawn only when something
//! changed (the window idles at no cost), and keys are read as typed
//! characters, so a tap shorter than a frame is not lost. A plain X server
//! is enough (minifb's X11 back end, loaded at run time).

use crate::{load_scene, Failure};
use clap::Args;
use luxel::camera::Camera;
use luxel::film::{to_srgb8, OutputOptions};
use luxel::materials::SpecularModel;
use luxel::math::Vec3;
use luxel::raster::pipeline::Shading;
use luxel::render::{render, RenderOptions};
use luxel::scene::IntegratorKind;
use minifb::{InputCallback, Key, MouseButton, MouseMode, Window, WindowOptions};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The keys, for `luxel view --help`.
pub const KEYS: &str = "Keys and mouse:
  left drag    orbit round the look-at point
  right drag   pan
  wheel        zoom (dolly)
  S            shading: flat → Gouraud → Phong
  B            Phong ↔ Blinn-Phong specular, every material
  1 … 9        light 1 … 9 on or off
  L            all lights on or off
  + / −        shininess of the material under the cursor × or ÷ 1.25
  Esc, Q       quit";

#[derive(Args)]
#[command(after_help = KEYS)]
pub struct ViewArgs {
    /// Scene file (TOML or .json); the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// Window width in pixels (default: the scene's).
    #[arg(long)]
    width: Option<u32>,
    /// Window height in pixels (default: the scene's).
    #[arg(long)]
    height: Option<u32>,
    /// Close after this many frames (for scripts and tests).
    #[arg(long)]
    frames: Option<u64>,
    /// Shadow maps for directional and spot lights.
    #[arg(long)]
    shadows: bool,
}

/// The orbit camera: angles and distance round a target.
struct Orbit {
    target: Vec3,
    distance: f64,
    yaw: f64,
    pitch: f64,
}

impl Orbit {
    fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }
}

/// Every key typed, in order, however short the tap: characters as typed,
/// and Escape (which types none) as `'\u{1b}'`.
struct Typed(Arc<Mutex<Vec<char>>>);

impl InputCallback for Typed {
    fn add_char(&mut self, c: u32) {
        if let (Some(c), Ok(mut q)) = (char::from_u32(c), self.0.lock()) {
            q.push(c);
        }
    }

    fn set_key_state(&mut self, key: Key, down: bool) {
        if down && key == Key::Escape {
            if let Ok(mut q) = self.0.lock() {
                q.push('\u{1b}');
            }
        }
    }
}

pub fn run(args: &ViewArgs) -> Result<(), Failure> {
    let mut scene = load_scene(args.scene.as_deref())?;
    let r = &mut scene.render;
    r.width = args.width.unwrap_or(r.width);
    r.height = args.height.unwrap_or(r.height);
    luxel::scene::check_image_size(r.width, r.height).map_err(|m| Failure::Input(format!("error: --width/--height: {m}")))?;
    r.integrator = IntegratorKind::Raster;
    r.raster.shadow_maps |= args.shadows;
    let (w, h) = (r.width as usize, r.height as usize);
    let base = scene.camera.clone();
    let offset = base.position - base.look_at;
    let mut orbit = Orbit { target: base.look_at, distance: offset.length(), yaw: offset.x.atan2(offset.z), pitch: (offset.y / offset.length()).asin() };
    let intensities: Vec<f64> = scene.lights.iter().map(|l| l.intensity).collect();
    let mut on = vec![true; scene.lights.len()];
    let mut window = Window::new("luxel view", w, h, WindowOptions::default()).map_err(|e| Failure::Run(format!("cannot open a window (is DISPLAY set to a running X server?): {e}")))?;
    let mut buffer = vec![0u32; w * h];
    let typed = Arc::new(Mutex::new(Vec::new()));
    window.set_input_callback(Box::new(Typed(Arc::clone(&typed))));
    // `update` waits out the rest of each 1/60 s, so an idle window sleeps.
    window.set_target_fps(60);
    let mut last_mouse: Option<(f32, f32)> = None;
    let (mut frames, mut total, mut clock, mut fps, mut busy) = (0u64, 0u64, Instant::now(), 0.0, 0.0);
    let output = OutputOptions { exposure: scene.render.exposure, tonemap: scene.render.tonemap, ..OutputOptions::default() };
    let mut dirty = true;
    'frames: while window.is_open() {
        // Mouse: orbit, pan, zoom.
        let mouse = window.get_mouse_pos(MouseMode::Clamp);
        if let (Some((x, y)), Some((px, py))) = (mouse, last_mouse) {
            let (dx, dy) = (f64::from(x - px), f64::from(y - py));
            if window.get_mouse_down(MouseButton::Left) && (dx, dy) != (0.0, 0.0) {
                orbit.yaw -= dx * 0.01;
                orbit.pitch = (orbit.pitch + dy * 0.01).clamp(-1.5, 1.5);
                dirty = true;
            } else if window.get_mouse_down(MouseButton::Right) && (dx, dy) != (0.0, 0.0) {
                let forward = (orbit.target - orbit.eye()).normalize();
                let right = forward.cross(Vec3::Y).normalize_or_zero();
                let up = right.cross(forward);
                let scale = orbit.distance * 0.002;
                orbit.target += (-dx * right + dy * up) * scale;
                dirty = true;
            }
        }
        last_mouse = mouse;
        if let Some((_, wheel)) = window.get_scroll_wheel() {
            if wheel != 0.0 {
                orbit.distance = (orbit.distance * (1.0 - f64::from(wheel) * 0.05)).clamp(1e-3, 1e6);
                dirty = true;
            }
        }
        // Keys, as typed since the last frame.
        let keys: Vec<char> = typed.lock().map(|mut q| q.drain(..).collect()).unwrap_or_default();
        for key in keys {
            match key.to_ascii_lowercase() {
                '\u{1b}' | 'q' => break 'frames,
                's' => {
                    scene.render.raster.shading = match scene.render.raster.shading {
                        Shading::Flat => Shading::Gouraud,
                        Shading::Gouraud => Shading::Phong,
                        Shading::Phong => Shading::Flat,
                    }
                }
                'b' => {
                    for m in &mut scene.materials {
                        m.specular_model = match m.specular_model {
                            SpecularModel::Phong => SpecularModel::BlinnPhong,
                            SpecularModel::BlinnPhong => SpecularModel::Phong,
                        };
                    }
                }
                'l' => {
                    let all = !on.iter().all(|&o| o);
                    on.iter_mut().for_each(|o| *o = all);
                }
                '+' | '=' | '-' | '−' => {
                    let factor = if matches!(key, '+' | '=') { 1.25 } else { 0.8 };
                    if let Some((x, y)) = mouse {
                        let ray = scene.camera.ray(f64::from(x) + 0.5, f64::from(y) + 0.5, w as u32, h as u32);
                        if let Some(hit) = scene.intersect(&ray, 0.0, f64::INFINITY) {
                            let m = &mut scene.materials[scene.objects[hit.object].material];
                            m.shininess = (m.shininess * factor).clamp(0.5, 10_000.0);
                        }
                    }
                }
                d @ '1'..='9' => {
                    let i = d as usize - '1' as usize;
                    if i < on.len() {
                        on[i] = !on[i];
                    }
                }
                _ => continue,
            }
            dirty = true;
        }
        total += 1;
        if !dirty {
            // Nothing changed: handle events and wait for the next 1/60 s.
            window.update();
            if args.frames.is_some_and(|n| total >= n) {
                break;
            }
            continue;
        }
        dirty = false;
        for ((light, &i), &o) in scene.lights.iter_mut().zip(&intensities).zip(&on) {
            light.intensity = if o { i } else { 0.0 };
        }
        if let Some(camera) = Camera::new(orbit.eye(), orbit.target, Vec3::Y, base.projection) {
            scene.camera = camera.with_clip(base.near, base.far);
        }
        let started = Instant::now();
        let (film, _) = render(&scene, &RenderOptions::default()).map_err(|e| Failure::Run(e.to_string()))?;
        for (px, rgb) in buffer.iter_mut().zip(to_srgb8(&film, &output).chunks_exact(3)) {
            *px = u32::from(rgb[0]) << 16 | u32::from(rgb[1]) << 8 | u32::from(rgb[2]);
        }
        // The rate frames are drawn at, not counting the wait for the next 1/60 s or idle time.
        busy += started.elapsed().as_secs_f64();
        frames += 1;
        if clock.elapsed().as_secs_f64() > 0.5 || fps == 0.0 {
            fps = frames as f64 / busy.max(1e-9);
            clock = Instant::now();
            (frames, busy) = (0, 0.0);
        }
        window.update_with_buffer(&buffer, w, h).map_err(|e| Failure::Run(e.to_string()))?;
        let shading = scene.render.raster.shading.name();
        let specular = if scene.materials.first().is_some_and(|m| m.specular_model == SpecularModel::BlinnPhong) { "Blinn-Phong" } else { "Phong" };
        window.set_title(&format!("luxel view — {shading} shading, {specular} — {fps:.1} fps"));
        if args.frames.is_some_and(|n| total >= n) {
            break;
        }
    }
    Ok(())
}
