//! What a user would otherwise not see: warnings for scenes the integrator
//! cannot light, empty scenes, options that do nothing, black or white
//! images; outputs checked before any work; messages that cannot be
//! written never crash the program.

mod common;

use common::*;

fn cornell() -> String {
    repo().join("scenes/cornell-box.toml").display().to_string()
}

#[test]
fn a_scene_the_integrator_cannot_light_is_named_with_the_one_that_can() {
    let dir = temp_dir("warn-unlit");
    for integrator in ["phong", "whitted", "raster"] {
        let (code, _, err) = output(luxel().current_dir(&dir).args(["render", &cornell(), "--width", "16", "--height", "16", "--spp", "1", "--integrator", integrator, "-o", "c.png"]));
        assert_eq!(code, Some(0), "{err}");
        assert!(err.contains("only light comes from emitting objects") && err.contains("--integrator path"), "{integrator}: {err}");
    }
    let (_, _, err) = output(luxel().current_dir(&dir).args(["render", &cornell(), "--width", "16", "--height", "16", "--spp", "1", "--integrator", "path", "-o", "c.png"]));
    assert!(!err.contains("warning: "), "{err}");
}

#[test]
fn empty_scenes_and_models_without_faces_say_so() {
    let dir = temp_dir("warn-empty");
    std::fs::write(dir.join("empty.toml"), "").unwrap();
    std::fs::write(dir.join("points.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n").unwrap();
    std::fs::write(dir.join("zero.obj"), "").unwrap();
    for file in ["empty.toml", "points.obj", "zero.obj"] {
        let (code, _, err) = output(luxel().current_dir(&dir).args(["render", file, "--width", "8", "--height", "8", "-o", "e.png"]));
        assert_eq!(code, Some(0), "{file}: {err}");
        assert!(err.contains("the scene has no objects"), "{file}: {err}");
        if file.ends_with(".obj") {
            assert!(err.contains("the model has no faces") && !err.contains("default light rig"), "{file}: {err}");
        }
    }
}

#[test]
fn options_the_integrator_ignores_are_named() {
    let dir = temp_dir("warn-options");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "16", "--height", "9", "--shading", "gouraud", "--msaa", "4", "-o", "o.png"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("--shading applies to the raster integrator only") && err.contains("--msaa applies"), "{err}");
    // The built-in scene's bulb is a point light: shadow maps do not cover it.
    let (_, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "16", "--height", "9", "--integrator", "raster", "--shadows", "-o", "o.png"]));
    assert!(err.contains("cover directional and spot lights only"), "{err}");
    let (_, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "16", "--height", "9", "-o", "o.png"]));
    assert!(!err.contains("warning"), "{err}");
}

#[test]
fn an_almost_black_or_white_png_says_which_exposure_would_do() {
    let dir = temp_dir("warn-exposure");
    let (_, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "16", "--height", "9", "--exposure", "-14", "-o", "d.png"]));
    assert!(err.contains("almost black") && err.contains("try --exposure"), "{err}");
    let (_, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "16", "--height", "9", "--exposure", "9", "-o", "w.png"]));
    assert!(err.contains("mostly white") && err.contains("try --exposure"), "{err}");
}

#[test]
fn every_output_is_checked_before_the_render() {
    let dir = temp_dir("warn-outputs");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "8", "--height", "8", "--components", "/proc/parts", "-o", "c.png"]));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("/proc/parts"), "{err}");
    assert!(!dir.join("c.png").exists(), "the picture was written before the components failed");
    // Refused options make no folder either.
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--components", "timed", "--time", "1s", "-o", "t.png"]));
    assert_eq!(code, Some(2), "{err}");
    assert!(!dir.join("timed").exists(), "--components made its folder before --time was refused");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "8", "--height", "8", "-o", "/proc/c.png"]));
    assert_eq!(code, Some(2), "{err}");
    // With components, one pass: the picture written is the components' picture.
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "12", "--height", "8", "--spp", "2", "--components", "parts", "-o", "c.exr"]));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(read_exr(&dir.join("c.exr")), read_exr(&dir.join("parts/picture.exr")));
    assert_eq!(err.matches(" spp, ").count(), 1, "rendered once: {err}");
}

#[test]
fn a_full_standard_error_never_panics() {
    let dir = temp_dir("warn-dev-full");
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    let out = luxel().current_dir(&dir).args(["render", "--width", "8", "--height", "8", "--shading", "flat", "-o", "f.png"]).stderr(full).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(dir.join("f.png").exists());
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let out = luxel().current_dir(&dir).args(["render", "missing.toml"]).stderr(full).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn time_with_the_rasteriser_is_refused() {
    let dir = temp_dir("warn-raster-time");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--integrator", "raster", "--time", "1s", "-o", "r.png"]));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("draws one frame"), "{err}");
    assert!(!dir.join("r.png").exists());
}
