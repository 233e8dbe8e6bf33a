//! `luxel explain`, `sweep`, `plot` and `render --components` end to end,
//! and the script that makes the documentation's pictures.

mod common;

use common::*;
use std::process::Command;

#[test]
fn explain_json_total_equals_the_spp1_render() {
    let dir = temp_dir("inspect-explain");
    let size = ["--width", "64", "--height", "36"];
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--spp", "1", "-o", "r.pfm"]).args(size));
    assert_eq!(code, Some(0), "{err}");
    let (w, _, pixels) = read_pfm(&dir.join("r.pfm"));
    let mut checked = 0;
    for (x, y) in [(32, 14), (10, 30), (50, 16), (3, 2), (40, 33)] {
        let (code, out, err) = output(luxel().args(["explain", "--json", "--pixel", &format!("{x},{y}")]).args(size));
        assert_eq!(code, Some(0), "{err}");
        let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
        let total: Vec<f64> = doc["total"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        let px = pixels[y * w + x];
        for c in 0..3 {
            assert!((total[c] - f64::from(px[c])).abs() < 1e-6, "({x}, {y}): {total:?} vs {px:?}");
        }
        if doc["background"] == false {
            assert!(doc["lights"].as_array().unwrap().len() == 3, "{out}");
            assert!(doc["material"]["name"].as_str().unwrap().starts_with("teal") || doc["object"]["name"] == "ground");
            checked += 1;
        }
    }
    assert!(checked >= 3);
    // Text form, and a background pixel says so.
    let (_, text, _) = output(luxel().args(["explain", "--pixel", "32,14"]).args(size));
    for want in ["n·l =", "r = reflect(−l, n)", "v·r =", "ambient: ka·Ia", "shadow ray:", "sum = ambient + Σ (diffuse + specular)"] {
        assert!(text.contains(want), "explain lacks {want:?}:\n{text}");
    }
    let (_, text, _) = output(luxel().args(["explain", "--pixel", "0,0"]).args(size));
    assert!(text.contains("the ray escapes: it sees the background"), "{text}");
    // A pixel outside the image is bad input.
    let (code, _, err) = output(luxel().args(["explain", "--pixel", "64,0"]).args(size));
    assert_eq!(code, Some(2));
    assert!(err.contains("outside the 64×36 image"), "{err}");
    let (code, _, _) = output(luxel().args(["explain", "--pixel", "x"]));
    assert_eq!(code, Some(2));
}

#[test]
fn components_are_written_as_linear_exr() {
    let dir = temp_dir("inspect-components");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "--width", "40", "--height", "24", "--spp", "2", "--components", "parts", "-o", "p.exr"]));
    assert_eq!(code, Some(0), "{err}");
    let mut names: Vec<String> = std::fs::read_dir(dir.join("parts")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    assert_eq!(names, ["albedo.exr", "ambient.exr", "background.exr", "depth.exr", "diffuse.exr", "emission.exr", "light-1-sun.exr", "light-2-bulb.exr", "light-3-spot.exr", "normal.exr", "picture.exr", "specular.exr"]);
    let picture = read_exr(&dir.join("p.exr"));
    let parts: Vec<Vec<[f32; 3]>> = ["emission", "ambient", "diffuse", "specular", "background"].iter().map(|n| read_exr(&dir.join("parts").join(format!("{n}.exr")))).collect();
    for (i, px) in picture.iter().enumerate() {
        for c in 0..3 {
            let sum: f32 = parts.iter().map(|p| p[i][c]).sum();
            assert!((sum - px[c]).abs() < 2e-6, "pixel {i}: {sum} vs {}", px[c]);
        }
    }
}

#[test]
fn sweep_makes_a_labelled_sheet() {
    let dir = temp_dir("inspect-sweep");
    let scene = repo().join("scenes/shininess.toml");
    let (code, _, err) = output(luxel().current_dir(&dir).arg("sweep").arg(&scene).args(["--set", "materials.teal.shininess=2,16,64", "--width", "60", "--height", "40", "--spp", "1", "-o", "s.png"]));
    assert_eq!(code, Some(0), "{err}");
    let img = image::open(dir.join("s.png")).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (6 + 3 * 66, 6 + 40 + 26 + 6));
    // The three renders differ (the highlight narrows), and each has a label.
    let cell = |k: u32| (0..60).flat_map(|x| (0..40).map(move |y| (x, y))).map(|(x, y)| img.get_pixel(6 + k * 66 + x, 6 + y).0).collect::<Vec<_>>();
    let (a, b, c) = (cell(0), cell(1), cell(2));
    assert!(a != b && b != c);
    for k in 0..3 {
        let ink = (0..60).flat_map(|x| (46..72).map(move |y| (x, y))).filter(|&(x, y)| img.get_pixel(6 + k * 66 + x, y)[0] < 128).count();
        assert!(ink > 20, "label {k} has {ink} dark pixels");
    }
    // Two keys: a grid.
    let (code, _, err) = output(luxel().current_dir(&dir).arg("sweep").arg(&scene).args(["--set", "materials.teal.shininess=2,64", "--set", "lights.1.intensity=0.2,0.5,1", "--width", "30", "--height", "20", "--spp", "1", "-o", "g.png"]));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(image::open(dir.join("g.png")).unwrap().to_rgb8().dimensions(), (6 + 2 * 36, 6 + 3 * (20 + 26 + 6)));
    // A value the scene refuses: exit 2, where and why, no sheet.
    let (code, _, err) = output(luxel().current_dir(&dir).arg("sweep").arg(&scene).args(["--set", "materials.teal.shininess=2,-1", "-o", "bad.png"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("shininess.toml:21:13") && err.contains("must be ≥ 0") && err.contains("with --set materials.teal.shininess=-1"), "{err}");
    let (code, _, err) = output(luxel().current_dir(&dir).arg("sweep").arg(&scene).args(["--set", "lights.7.intensity=1", "-o", "bad.png"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("out of range"), "{err}");
    assert!(!dir.join("bad.png").exists());
}

#[test]
fn plots_in_svg_and_png() {
    let dir = temp_dir("inspect-plots");
    for (args, out) in [
        (vec!["plot", "brdf", "--material", "teal_64"], "lobe.svg"),
        (vec!["plot", "brdf", "--material", "teal_2"], "lobe.png"),
        (vec!["plot", "light", "--light", "3"], "spot.svg"),
        (vec!["plot", "light", "--light", "2"], "point.png"),
    ] {
        let (code, _, err) = output(luxel().current_dir(&dir).args(&args).args(["-o", out]));
        assert_eq!(code, Some(0), "{args:?}: {err}");
    }
    let svg = std::fs::read_to_string(dir.join("lobe.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Phong: kd·cosθi") && svg.contains("Blinn-Phong") && svg.contains("normalised"));
    assert!(svg.matches("<polyline").count() >= 3 * 3 * 2, "three lobes and three incident rays per panel");
    assert!(svg.contains("θi = 15°") && svg.contains("θi = 70°"), "legend");
    let spot = std::fs::read_to_string(dir.join("spot.svg")).unwrap();
    for want in ["this light: glTF", "smoothstep (three.js, pbrt, Blender)", "OpenGL cos^10", "Mitsuba 3", "inverse-square", "angle off the axis"] {
        assert!(spot.contains(want), "light plot lacks {want:?}");
    }
    assert_eq!(image::open(dir.join("lobe.png")).unwrap().to_rgb8().dimensions(), (1260, 340));
    assert_eq!(image::open(dir.join("point.png")).unwrap().to_rgb8().dimensions(), (1100, 470));
    for (args, want) in [
        (vec!["plot", "brdf", "--material", "nope", "-o", "x.svg"], "no material \"nope\""),
        (vec!["plot", "light", "--light", "0", "-o", "x.svg"], "is ambient"),
        (vec!["plot", "light", "--light", "9", "-o", "x.svg"], "there is no light 9"),
        (vec!["plot", "light", "--light", "3", "-o", "x.jpg"], ".svg or .png"),
    ] {
        let (code, _, err) = output(luxel().current_dir(&dir).args(&args));
        assert_eq!(code, Some(2), "{args:?}");
        assert!(err.contains(want), "{err}");
    }
    assert!(!dir.join("x.svg").exists());
}

#[test]
fn documentation_pictures_script_runs() {
    let dir = temp_dir("inspect-docs");
    let status = Command::new("bash")
        .arg(repo().join("docs/make-pictures.sh"))
        .arg(&dir)
        .env("LUXEL", env!("CARGO_BIN_EXE_luxel"))
        .status()
        .unwrap();
    assert!(status.success());
    // Every picture the docs show is made by the script (the page's
    // screenshots by the browser tests), and is a real image.
    let docs = std::fs::read_to_string(repo().join("docs/seeing-the-lighting.md")).unwrap() + &std::fs::read_to_string(repo().join("README.md")).unwrap();
    let mut referenced = 0;
    for part in docs.split("](").skip(1) {
        let target = &part[..part.find(')').unwrap()];
        let Some(name) = target.strip_prefix("images/").or_else(|| target.strip_prefix("docs/images/")) else { continue };
        if name.starts_with("playground-") {
            // Screenshots of the browser page: the browser tests take them.
            let tests = std::fs::read_to_string(repo().join("web/tests/page.test.mjs")).unwrap();
            assert!(tests.contains(&format!("'{name}'")), "the docs show {target}, which web/tests does not take");
            assert!(repo().join("docs/images").join(name).exists(), "{target} is not committed");
            referenced += 1;
            continue;
        }
        let made = dir.join(name);
        assert!(made.exists(), "the docs show {target}, which the script does not make");
        assert!(repo().join("docs/images").join(name).exists(), "{target} is not committed");
        if name.ends_with(".png") {
            image::open(&made).unwrap();
        }
        referenced += 1;
    }
    assert!(referenced >= 6, "{referenced}");
    let text = std::fs::read_to_string(dir.join("explain-480-230.txt")).unwrap();
    assert!(text.contains("sum ="));
    // The excerpt the docs quote is what the command prints.
    let start = docs.find("```text\n").unwrap() + 8;
    let excerpt = &docs[start..start + docs[start..].find("```").unwrap()];
    for line in excerpt.lines() {
        assert!(text.lines().any(|l| l == line), "the docs quote {line:?}, which explain no longer prints");
    }
}

#[test]
fn a_reader_that_goes_away_ends_the_output_quietly() {
    // `luxel info scene.toml | head -0`: standard output closed before the
    // first write. The command stops with status 0 and no panic.
    for args in [vec!["info", "scenes/default.toml"], vec!["explain", "scenes/default.toml", "--pixel", "480,270"]] {
        let mut child = luxel().current_dir(repo()).args(&args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn explain_help_lists_only_what_explain_uses() {
    let (code, help, _) = output(luxel().args(["explain", "--help"]));
    assert_eq!(code, Some(0));
    for used in ["--pixel", "--json", "--width", "--height", "--spp", "--integrator", "--shading", "--shadows"] {
        assert!(help.contains(used), "{used} missing:\n{help}");
    }
    for unused in ["--threads", "--seed", "--exposure", "--tonemap", "--msaa", "--glsl-exact"] {
        assert!(!help.contains(unused), "{unused} listed though explain ignores it:\n{help}");
    }
}
