//! `luxel render --integrator raster --glsl-exact` reproduces the frames
//! llvmpipe rendered with the lecture's shaders (../shared/reference/gl)
//! through an ordinary scene file: the UV sphere written by `luxel bench
//! mesh --uv-sphere`, the frame's `view` and `projection` matrices, a point
//! light with `falloff = "none"` and the lecture's material.

mod common;

use common::{luxel, output, read_pfm, temp_dir};

fn matrix_toml(v: &serde_json::Value) -> String {
    let rows: Vec<String> = (0..4).map(|r| format!("[{}]", (0..4).map(|c| format!("{:?}", v[r][c].as_f64().unwrap())).collect::<Vec<_>>().join(", "))).collect();
    format!("[{}]", rows.join(", "))
}

fn check(frame: &str, stacks: u32) {
    let Some(dir) = common::shared("reference/gl") else { return };
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{frame}.json"))).unwrap()).unwrap();
    let tmp = temp_dir(&format!("glsl-exact-{frame}"));
    let mesh = tmp.join("sphere.ply");
    let (code, _, err) = output(luxel().args(["bench", "mesh", "--uv-sphere", &stacks.to_string(), "-o"]).arg(&mesh));
    assert_eq!(code, Some(0), "{err}");
    let m = &json["matrices_float32"];
    let scene = format!(
        r#"
[render]
width = 512
height = 512
integrator = "raster"
glsl_exact = true
background = 0

[camera]
view = {}
projection = {}

[materials.lecture]
ambient = 0.2
diffuse = [0, 1, 1]
specular = 0.7
shininess = 64

[[objects]]
type = "mesh"
file = "sphere.ply"
material = "lecture"

[[lights]]
type = "ambient"
intensity = 1

[[lights]]
type = "point"
position = [-1, 4, 4]
intensity = 1
falloff = "none"
"#,
        matrix_toml(&m["V"]),
        matrix_toml(&m["P"])
    );
    let file = tmp.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    for out in ["frame.pfm", "frame.png"] {
        let (code, _, err) = output(luxel().arg("render").arg(&file).arg("-o").arg(tmp.join(out)));
        assert_eq!(code, Some(0), "{err}");
        // The report says what was done: rasterised, no rays counted.
        assert!(err.contains("512×512, rasterised,") && !err.contains("Mrays/s"), "{err}");
    }
    let (w, h, got) = read_pfm(&tmp.join("frame.pfm"));
    assert_eq!((w, h), (512, 512));
    let want: Vec<f32> = std::fs::read(dir.join(format!("{frame}.rgba.f32le.bin"))).unwrap().chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
    let (mut coverage, mut worst, mut covered) = (0, 0f32, 0);
    for (i, g) in got.iter().enumerate() {
        let r = &want[4 * i..4 * i + 4];
        // Covered pixels have at least the ambient 0.2 in red.
        if (g[0] > 0.0) != (r[3] > 0.0) {
            coverage += 1;
            continue;
        }
        if r[3] > 0.0 {
            covered += 1;
            for c in 0..3 {
                worst = worst.max((g[c] - r[c]).abs());
            }
        }
    }
    assert!(covered > 100_000, "{covered}");
    assert_eq!(coverage, 0, "{frame}: {coverage} coverage mismatches");
    assert!(worst < 1e-4, "{frame}: float output off by {worst}");
    // 8 bits: identical but for at most 0.01 % of values off by one.
    let png = |p: &std::path::Path| image::open(p).unwrap().to_rgb8().into_raw();
    let (ours, theirs) = (png(&tmp.join("frame.png")), png(&dir.join(format!("{frame}.png"))));
    assert_eq!(ours.len(), theirs.len());
    let diff: Vec<i32> = ours.iter().zip(&theirs).map(|(&a, &b)| (i32::from(a) - i32::from(b)).abs()).collect();
    let by_one = diff.iter().filter(|&&d| d == 1).count();
    assert!(diff.iter().all(|&d| d <= 1), "{frame}: 8-bit values off by more than one");
    assert!(by_one as f64 <= 1e-4 * diff.len() as f64, "{frame}: {by_one} values off by one");
}

#[test]
fn glsl_exact_scene_matches_llvmpipe_on_960_triangles() {
    check("phong_uv960_512x512", 16);
}

#[test]
fn glsl_exact_scene_matches_llvmpipe_on_9800_triangles() {
    check("phong_uv9800_512x512", 50);
}

#[test]
fn raster_options_are_checked() {
    let (code, _, err) = output(luxel().args(["render", "--integrator", "raster", "--msaa", "3", "-o", "/tmp/never.png"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("--msaa must be 1 or 4"), "{err}");
    let tmp = temp_dir("raster-keys");
    let file = tmp.join("bad.toml");
    std::fs::write(&file, "[render]\nintegrator = \"raster\"\nshading = \"smooth\"\nmsaa = 2\n").unwrap();
    let (code, _, err) = output(luxel().arg("render").arg(&file).arg("-o").arg(tmp.join("x.png")));
    assert_eq!(code, Some(2));
    assert!(err.contains("shading") && err.contains("gouraud") && err.contains("msaa"), "{err}");
    assert!(!tmp.join("x.png").exists());
}
