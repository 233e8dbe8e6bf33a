//! `luxel render` and `luxel info` end to end: the built-in scene, every
//! output format and what each holds, overrides, determinism of the files.

mod common;

use common::*;
use std::process::Command;

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{cmd:?} failed: {stderr}");
    stderr
}

const SCENE: &str = r#"
[render]
width = 24
height = 16
spp = 4
background = [0.1, 0.2, 0.3]
[camera]
position = [0, 1, 5]
look_at = [0, 0.5, 0]
[materials.teal]
ambient = 0.2
diffuse = [0, 1, 1]
specular = 0.7
shininess = 16
[[objects]]
type = "sphere"
center = [0, 0.8, 0]
radius = 0.8
material = "teal"
[[objects]]
type = "plane"
[[lights]]
type = "ambient"
[[lights]]
type = "point"
position = [2, 4, 3]
intensity = 30
"#;

#[test]
fn default_command_renders_the_built_in_scene_to_luxel_png() {
    let dir = temp_dir("render-default");
    let stderr = run_ok(luxel().current_dir(&dir).arg("render"));
    let img = image::open(dir.join("luxel.png")).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (960, 540));
    // The last line reports resolution, samples, seconds and rays per second.
    let last = stderr.lines().last().unwrap();
    assert!(last.contains("960×540") && last.contains("16 spp") && last.contains(" s,") && last.contains("Mrays/s"), "{last}");
    // Three teal spheres: the centre column of each shows teal (G, B ≫ R).
    for x in [480u32 - 252, 480, 480 + 252] {
        let p = img.get_pixel(x, 300);
        assert!(p[1] > 100 && p[1] == p[2] && i32::from(p[1]) > i32::from(p[0]) + 40, "sphere at x={x}: {p:?}");
    }
    // No temporary file is left.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

#[test]
fn png_exr_and_pfm_hold_the_same_render() {
    let dir = temp_dir("render-formats");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    for out in ["a.png", "a.exr", "a.pfm", "h.exr"] {
        let mut cmd = luxel();
        cmd.current_dir(&dir).args(["render", "s.toml", "-o", out]);
        if out == "h.exr" {
            cmd.args(["--exr-precision", "half"]);
        }
        run_ok(&mut cmd);
    }
    let (w, h, pfm) = read_pfm(&dir.join("a.pfm"));
    assert_eq!((w, h), (24, 16));
    // Row 0 of the PFM (after flipping) is the top: the background.
    assert_eq!(pfm[0], [0.1, 0.2, 0.3]);
    assert_eq!(read_exr(&dir.join("a.exr")), pfm, "EXR and PFM must hold the same linear values");
    let half = read_exr(&dir.join("h.exr"));
    for (a, b) in half.iter().zip(&pfm) {
        for c in 0..3 {
            assert!((a[c] - b[c]).abs() <= b[c].abs() * 1e-3 + 1e-4, "half {a:?} vs float {b:?}");
        }
    }
    // PNG: clamp then sRGB-encode the same values.
    let png = image::open(dir.join("a.png")).unwrap().to_rgb8();
    let mut max_err = 0i32;
    for (i, p) in png.pixels().enumerate() {
        for c in 0..3 {
            let v = f64::from(pfm[i][c]).clamp(0.0, 1.0);
            let encoded = if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
            let want = (encoded * 255.0).round() as i32;
            max_err = max_err.max((i32::from(p[c]) - want).abs());
        }
    }
    assert!(max_err <= 1, "PNG differs from sRGB(PFM) by {max_err}");
    // The lit sphere is brighter than 1 somewhere: PNG clamps, linear keeps it.
    assert!(pfm.iter().any(|p| p[1] > 1.0));
}

#[test]
fn exposure_and_tonemap_change_png_only() {
    let dir = temp_dir("render-tonemap");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    for (name, args) in [
        ("plain", vec![]),
        ("dark", vec!["--exposure", "-2"]),
        ("reinhard", vec!["--tonemap", "reinhard"]),
        ("aces", vec!["--tonemap", "aces"]),
    ] {
        for ext in ["png", "pfm"] {
            run_ok(luxel().current_dir(&dir).args(["render", "s.toml", "-o", &format!("{name}.{ext}")]).args(&args));
        }
    }
    let png = |n: &str| std::fs::read(dir.join(format!("{n}.png"))).unwrap();
    let pfm = |n: &str| std::fs::read(dir.join(format!("{n}.pfm"))).unwrap();
    for n in ["dark", "reinhard", "aces"] {
        assert_ne!(png(n), png("plain"), "{n} must change the PNG");
        assert_eq!(pfm(n), pfm("plain"), "{n} must not change linear output");
    }
    let plain = image::open(dir.join("plain.png")).unwrap().to_rgb8();
    let dark = image::open(dir.join("dark.png")).unwrap().to_rgb8();
    assert!(dark.pixels().zip(plain.pixels()).all(|(d, p)| d[0] <= p[0] && d[1] <= p[1] && d[2] <= p[2]));
}

#[test]
fn overrides_and_threads() {
    let dir = temp_dir("render-overrides");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    run_ok(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "small.pfm", "--width", "10", "--height", "7", "--spp", "2", "--seed", "3"]));
    assert_eq!(read_pfm(&dir.join("small.pfm")).0, 10);
    assert_eq!(read_pfm(&dir.join("small.pfm")).1, 7);
    run_ok(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "t1.pfm", "--threads", "1", "--spp", "9"]));
    run_ok(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "t2.pfm", "--threads", "2", "--spp", "9", "--integrator", "phong"]));
    assert_eq!(std::fs::read(dir.join("t1.pfm")).unwrap(), std::fs::read(dir.join("t2.pfm")).unwrap());
}

#[test]
fn json_scene_equals_toml_scene() {
    let dir = temp_dir("render-json");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    let json = r#"{
      "render": {"width": 24, "height": 16, "spp": 4, "background": [0.1, 0.2, 0.3]},
      "camera": {"position": [0, 1, 5], "look_at": [0, 0.5, 0]},
      "materials": {"teal": {"ambient": 0.2, "diffuse": [0, 1, 1], "specular": 0.7, "shininess": 16}},
      "objects": [
        {"type": "sphere", "center": [0, 0.8, 0], "radius": 0.8, "material": "teal"},
        {"type": "plane"}
      ],
      "lights": [
        {"type": "ambient"},
        {"type": "point", "position": [2, 4, 3], "intensity": 30}
      ]
    }"#;
    std::fs::write(dir.join("s.json"), json).unwrap();
    run_ok(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "t.pfm"]));
    run_ok(luxel().current_dir(&dir).args(["render", "s.json", "-o", "j.pfm"]));
    assert_eq!(std::fs::read(dir.join("t.pfm")).unwrap(), std::fs::read(dir.join("j.pfm")).unwrap());
}

#[test]
fn info_lists_resolved_parameters() {
    let dir = temp_dir("render-info");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    let out = luxel().current_dir(&dir).args(["info", "s.toml"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for want in [
        "render: 24×16 pixels, 4 spp",
        "teal: ambient [0.2, 0.2, 0.2], diffuse [0, 1, 1], specular [0.7, 0.7, 0.7], shininess 16, specular_model phong",
        "sphere #0 (sphere): center [0, 0.8, 0], radius 0.8, material teal",
        "plane #1 (plane): point [0, 0, 0], normal [0, 1, 0], material default",
        "point #1 (point): color [1, 1, 1], intensity 30, position [2, 4, 3], falloff inverse-square",
        "ambient #0 (ambient)",
    ] {
        assert!(text.contains(want), "info lacks {want:?}:\n{text}");
    }
    // A path-traced scene says which lights a vertex samples.
    let path = SCENE.replace("[render]", "[render]\nintegrator = \"path\"");
    std::fs::write(dir.join("p.toml"), &path).unwrap();
    std::fs::write(dir.join("a.toml"), path.replace("[render]", "[render]\nlight_sampler = \"all\"")).unwrap();
    for (file, want) in [("p.toml", "path: light_sampler uniform (one of its 2 lights sampled a vertex, each with probability 1/2), rr_depth 5"), ("a.toml", "path: light_sampler all (all 2 of its lights sampled at every vertex)")] {
        let out = luxel().current_dir(&dir).args(["info", file]).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains(want), "info lacks {want:?}:\n{text}");
    }
    assert!(!text.contains("light_sampler"), "only path-traced scenes name their light sampler:\n{text}");
    // And the built-in scene.
    let out = luxel().arg("info").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("lights (4)") && text.contains("shininess 64"), "{text}");
}
