//! Wavelength and time on the command line: --spectral, --xyz, --frames,
//! `plot spectrum`, and the errors of their keys.

mod common;

use common::*;

const SCENE: &str = r#"
[render]
width = 24
height = 16
spp = 4
integrator = "path"
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
shutter = [0, 0.02]
[materials.teal]
diffuse = [0.1, 0.6, 0.6]
[materials.glass]
diffuse = 0
transmission = 1
fresnel = true
ior = "BK7"
[[objects]]
type = "sphere"
center = [0, 0.8, 0]
radius = 0.8
material = "teal"
transform = [{ time = 0, translate = [0, 0, 0] }, { time = 1, translate = [2, 0, 0] }]
[[objects]]
type = "sphere"
center = [-1.5, 0.5, 0]
radius = 0.5
material = "glass"
[[objects]]
type = "plane"
[[lights]]
type = "point"
position = [2, 4, 3]
temperature = 3200
intensity = 40
"#;

fn scene_file(dir: &std::path::Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn frames_render_one_image_a_frame_with_progress() {
    let dir = temp_dir("frames");
    let scene = scene_file(&dir, SCENE);
    let (code, _, err) = output(luxel().arg("render").arg(&scene).args(["--frames", "2..5", "--fps", "10", "-o"]).arg(dir.join("f_%03d.png")));
    assert_eq!(code, Some(0), "{err}");
    for f in 2..5 {
        assert!(dir.join(format!("f_{f:03}.png")).is_file(), "frame {f}: {err}");
    }
    assert!(!dir.join("f_005.png").exists() && !dir.join("f_001.png").exists());
    assert!(err.contains("frame 3/3 (t = 0.4000 s)"), "{err}");
    // Frames move: the first and last differ.
    assert_ne!(std::fs::read(dir.join("f_002.png")).unwrap(), std::fs::read(dir.join("f_004.png")).unwrap());
}

#[test]
fn frames_refuse_a_name_without_a_number_and_bad_ranges() {
    let dir = temp_dir("frames-bad");
    let scene = scene_file(&dir, SCENE);
    for (args, says) in [
        (vec!["--frames", "0..3", "-o", "still.png"], "%04d"),
        (vec!["--frames", "3..3", "-o", "f_%d.png"], "no frame"),
        (vec!["--frames", "0..2", "--fps", "0", "-o", "f_%d.png"], "--fps"),
        (vec!["--frames", "0..2", "--time", "1s", "-o", "f_%d.png"], "--time"),
    ] {
        let (code, _, err) = output(luxel().current_dir(&dir).arg("render").arg(&scene).args(&args));
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "nothing but the scene is written");
}

#[test]
fn spectral_renders_and_xyz_exr() {
    let dir = temp_dir("spectral");
    let scene = scene_file(&dir, SCENE);
    let (code, _, err) = output(luxel().arg("render").arg(&scene).args(["--spectral", "-o"]).arg(dir.join("rgb.exr")));
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = output(luxel().arg("render").arg(&scene).args(["--spectral", "--xyz", "-o"]).arg(dir.join("xyz.exr")));
    assert_eq!(code, Some(0), "{err}");
    let rgb = read_exr(&dir.join("rgb.exr"));
    let image = exr::prelude::read_all_flat_layers_from_file(dir.join("xyz.exr")).unwrap();
    let channels = &image.layer_data[0].channel_data.list;
    let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
    assert_eq!(names, ["X", "Y", "Z"]);
    // Y is the luminance of the linear sRGB render, pixel by pixel.
    for (i, p) in rgb.iter().enumerate() {
        let y = channels[1].sample_data.value_by_flat_index(i).to_f32();
        let lum = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        assert!((y - lum).abs() <= 1e-4 * (1.0 + lum), "pixel {i}: Y {y} vs luminance {lum}");
    }
    for (args, says) in [(vec!["--xyz", "-o", "x.png"], ".exr"), (vec!["--spectral", "--integrator", "phong", "-o", "x.png"], "path integrator")] {
        let (code, _, err) = output(luxel().current_dir(&dir).arg("render").arg(&scene).args(&args));
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn plot_spectrum_of_a_material_and_a_light() {
    let dir = temp_dir("plot-spectrum");
    let scene = scene_file(&dir, SCENE);
    for (what, out) in [(["--material", "glass"], "glass.svg"), (["--material", "teal"], "teal.png"), (["--light", "0"], "lamp.svg")] {
        let (code, _, err) = output(luxel().arg("plot").arg("spectrum").args(what).arg(&scene).arg("-o").arg(dir.join(out)));
        assert_eq!(code, Some(0), "{err}");
        assert!(std::fs::metadata(dir.join(out)).unwrap().len() > 1000);
    }
    let svg = std::fs::read_to_string(dir.join("glass.svg")).unwrap();
    assert!(svg.contains("n_d = 1.5168") && svg.contains("dispersion"), "the glass's index is plotted");
    let (code, _, err) = output(luxel().arg("plot").arg("spectrum").args(["--light", "7"]).arg(&scene).arg("-o").arg(dir.join("x.svg")));
    assert_eq!(code, Some(2));
    assert!(err.contains("no light 7"), "{err}");
}

#[test]
fn wrong_wavelength_and_time_keys_are_refused_at_their_place() {
    let dir = temp_dir("spectral-bad");
    for (from, to, says) in [
        ("ior = \"BK7\"", "ior = \"BK8\"", "did you mean \"BK7\""),
        ("ior = \"BK7\"", "ior = { cauchy = [1.5] }", "cauchy"),
        ("ior = \"BK7\"", "ior = { sellmeier = [1, 0, 0, 0.5, 0, 0] }", "no index of refraction"),
        ("temperature = 3200", "temperature = 3200\ncolor = [1, 0, 0]", "colour is given once"),
        ("temperature = 3200", "temperature = 20", "kelvin"),
        ("temperature = 3200", "spectrum = \"D50\"", "no spectrum \"D50\""),
        ("temperature = 3200", "spectrum = [[500, 1], [400, 1]]", "increasing"),
        ("shutter = [0, 0.02]", "shutter = [1, 0]", "closes before it opens"),
        ("{ time = 1, translate = [2, 0, 0] }", "{ time = 0, translate = [2, 0, 0] }", "increasing `time`"),
    ] {
        let text = SCENE.replace(from, to);
        assert_ne!(text, SCENE);
        let scene = scene_file(&dir, &text);
        let (code, _, err) = output(luxel().arg("render").arg(&scene).arg("-o").arg(dir.join("x.png")));
        assert_eq!(code, Some(2), "{to}: {err}");
        assert!(err.contains(says), "{to}: {err}");
        assert!(err.contains("scene.toml:"), "{to}: the file and line: {err}");
        assert!(!dir.join("x.png").exists());
    }
}
