//! `luxel view` under a plain X server: Xvfb is started, the viewer opens
//! its window, `xwd` takes a screenshot of the screen and the window's
//! pixels must be the rasterised scene (the same frame `luxel render
//! --integrator raster` writes).
//!
//! Needs Xvfb, xwd and xdotool (`.ci/run` installs them); without them the
//! test says so and is skipped, or fails when CI=true.

mod common;

use common::{luxel, output, temp_dir};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn have(tool: &str) -> bool {
    Command::new("sh").arg("-c").arg(format!("command -v {tool}")).stdout(Stdio::null()).status().is_ok_and(|s| s.success())
}

/// Kills the child when dropped.
struct Guard(std::process::Child);

impl Drop for Guard {
    fn drop(&mut self) {
        // SIGTERM first, so that Xvfb removes its lock file; then SIGKILL.
        let _ = Command::new("kill").arg(self.0.id().to_string()).status();
        let start = Instant::now();
        while self.0.try_wait().is_ok_and(|s| s.is_none()) && start.elapsed() < Duration::from_secs(2) {
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// An XWD screenshot (ZPixmap, 32 bits per pixel) as RGB rows.
fn read_xwd(bytes: &[u8]) -> (usize, usize, Vec<[u8; 3]>) {
    let field = |i: usize| u32::from_be_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap()) as usize;
    let (header, format, width, height, order, bpp, stride, ncolors) = (field(0), field(2), field(4), field(5), field(7), field(11), field(12), field(19));
    let (rmask, gmask, bmask) = (field(14), field(15), field(16));
    assert_eq!((format, bpp), (2, 32), "expected a 32-bit ZPixmap");
    let data = &bytes[header + 12 * ncolors..];
    let shift = |m: usize| m.trailing_zeros();
    let mut out = Vec::with_capacity(width * height);
    for y in 0..height {
        for x in 0..width {
            let p: [u8; 4] = data[y * stride + 4 * x..y * stride + 4 * x + 4].try_into().unwrap();
            let v = if order == 0 { u32::from_le_bytes(p) } else { u32::from_be_bytes(p) } as usize;
            out.push([((v & rmask) >> shift(rmask)) as u8, ((v & gmask) >> shift(gmask)) as u8, ((v & bmask) >> shift(bmask)) as u8]);
        }
    }
    (width, height, out)
}

#[test]
fn the_viewer_shows_the_rasterised_scene_under_xvfb() {
    let missing: Vec<&str> = ["Xvfb", "xwd", "xdotool"].into_iter().filter(|t| !have(t)).collect();
    if !missing.is_empty() {
        let msg = format!("{} not installed: this test needs a plain X server (apt-get install xvfb x11-apps xdotool)", missing.join(", "));
        assert!(std::env::var("CI").map_or(true, |v| v != "true"), "{msg}");
        eprintln!("SKIPPED: {msg}");
        return;
    }
    // Xvfb picks a free display itself (stale lock files of killed servers
    // make fixed numbers unreliable) and writes its number on stdout once it
    // accepts connections; `-noreset` keeps it from resetting (and refusing
    // connections for a moment) each time its last client leaves.
    let mut server = Command::new("Xvfb").args(["-displayfd", "1", "-noreset", "-screen", "0", "640x480x24", "-nolisten", "tcp"]).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().unwrap();
    let mut number = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(server.stdout.take().unwrap()), &mut number).unwrap();
    let _xvfb = Guard(server);
    assert!(number.trim().parse::<u32>().is_ok(), "Xvfb did not start (it printed {number:?})");
    let display = format!(":{}", number.trim());
    let scene = common::repo().join("scenes/default.toml");
    let start = Instant::now();
    let mut viewer = Guard(luxel().args(["view", "--width", "320", "--height", "180", "--frames", "100000"]).arg(&scene).env("DISPLAY", &display).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap());
    let geometry = loop {
        if let Ok(Some(status)) = viewer.0.try_wait() {
            let mut err = String::new();
            let _ = std::io::Read::read_to_string(&mut viewer.0.stderr.take().unwrap(), &mut err);
            panic!("`luxel view` ended ({status}) before its window appeared: {err}");
        }
        let out = Command::new("xdotool").args(["search", "--name", "luxel view", "getwindowgeometry", "--shell"]).env("DISPLAY", &display).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        if text.contains("WIDTH") {
            break text;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no `luxel view` window appeared");
        std::thread::sleep(Duration::from_millis(100));
    };
    let get = |key: &str| geometry.lines().find_map(|l| l.strip_prefix(&format!("{key}="))).unwrap().trim().parse::<usize>().unwrap();
    let (x0, y0, ww, wh) = (get("X"), get("Y"), get("WIDTH"), get("HEIGHT"));
    assert_eq!((ww, wh), (320, 180));
    // Let a few frames be drawn, and check the title reports the frame rate.
    std::thread::sleep(Duration::from_millis(1500));
    let name = Command::new("xdotool").args(["search", "--name", "luxel view", "getwindowname"]).env("DISPLAY", &display).output().unwrap();
    let title = String::from_utf8_lossy(&name.stdout).into_owned();
    assert!(title.contains("fps") && title.contains("phong shading"), "{title}");
    let shot = Command::new("xwd").args(["-root", "-silent"]).env("DISPLAY", &display).output().unwrap();
    assert!(shot.status.success());
    let (sw, _, screen) = read_xwd(&shot.stdout);
    // The frame `luxel render` draws with the rasteriser from the same camera.
    let dir = temp_dir("view");
    let png = dir.join("frame.png");
    let (code, _, err) = output(luxel().arg("render").arg(&scene).args(["--integrator", "raster", "--width", "320", "--height", "180", "-o"]).arg(&png));
    assert_eq!(code, Some(0), "{err}");
    let want = image::open(&png).unwrap().to_rgb8();
    let (mut close, mut total) = (0, 0);
    for y in 0..wh {
        for x in 0..ww {
            let got = screen[(y0 + y) * sw + x0 + x];
            let w = want.get_pixel(x as u32, y as u32).0;
            total += 1;
            if (0..3).all(|k| (i32::from(got[k]) - i32::from(w[k])).abs() <= 1) {
                close += 1;
            }
        }
    }
    assert!(close as f64 >= 0.999 * total as f64, "only {close} of {total} window pixels show the scene");
    // Idle, the viewer draws nothing and sleeps: well under a tenth of a core.
    let cpu = |pid: u32| {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
        let fields: Vec<&str> = stat.rsplit_once(')').unwrap().1.split_whitespace().collect();
        fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap()
    };
    let ticks = 100.0; // USER_HZ
    let (before, at) = (cpu(viewer.0.id()), Instant::now());
    std::thread::sleep(Duration::from_secs(2));
    let share = (cpu(viewer.0.id()) - before) as f64 / ticks / at.elapsed().as_secs_f64();
    assert!(share < 0.1, "the idle viewer used {:.0} % of a core", 100.0 * share);
    // A short key tap is not lost: S switches to flat shading.
    let tap = Command::new("xdotool").args(["search", "--name", "luxel view", "windowfocus", "--sync", "key", "--delay", "1", "s"]).env("DISPLAY", &display).status().unwrap();
    assert!(tap.success());
    let at = Instant::now();
    loop {
        let name = Command::new("xdotool").args(["search", "--name", "luxel view", "getwindowname"]).env("DISPLAY", &display).output().unwrap();
        if String::from_utf8_lossy(&name.stdout).contains("flat shading") {
            break;
        }
        assert!(at.elapsed() < Duration::from_secs(5), "the tap on S was lost: {}", String::from_utf8_lossy(&name.stdout));
        std::thread::sleep(Duration::from_millis(50));
    }
    // And Q quits.
    let _ = Command::new("xdotool").args(["search", "--name", "luxel view", "windowfocus", "--sync", "key", "q"]).env("DISPLAY", &display).status();
    let at = Instant::now();
    while viewer.0.try_wait().unwrap().is_none() {
        assert!(at.elapsed() < Duration::from_secs(5), "Q did not quit the viewer");
        std::thread::sleep(Duration::from_millis(50));
    }
}
