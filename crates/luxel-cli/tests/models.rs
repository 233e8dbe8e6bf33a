//! Model files on the command line and in scene files, and `luxel bench`.

mod common;

use common::*;

#[test]
fn bench_mesh_then_render_it_alone_and_in_a_scene() {
    let dir = temp_dir("models-bench-mesh");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["bench", "mesh", "--triangles", "2000", "-o", "sphere.ply"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("2000 triangles"), "{err}");
    // Alone: a framing camera and the default light rig, said on stderr.
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "sphere.ply", "--width", "64", "--height", "48", "-o", "alone.png"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("brings no lights: using the default light rig"), "{err}");
    let img = image::open(dir.join("alone.png")).unwrap().to_rgb8();
    assert!(img.get_pixel(32, 24)[0] > 60, "the mesh fills the centre: {:?}", img.get_pixel(32, 24));
    // In a scene file, placed and with its material overridden.
    std::fs::write(
        dir.join("s.toml"),
        r#"
[render]
width = 40
height = 30
[camera]
position = [0, 0, 6]
[materials.red]
ambient = 0
diffuse = [1, 0, 0]
[[objects]]
type = "mesh"
name = "ball"
file = "sphere.ply"
material = "red"
transform = { translate = [0.5, 0, 0] }
[[lights]]
type = "directional"
direction = [0, 0, -1]
"#,
    )
    .unwrap();
    let (code, info, err) = output(luxel().current_dir(&dir).args(["info", "s.toml"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(info.contains("ball: sphere (mesh): 2000 triangles") && info.contains("smooth shading, material red"), "{info}");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "s.png"]));
    assert_eq!(code, Some(0), "{err}");
    let img = image::open(dir.join("s.png")).unwrap().to_rgb8();
    let (left, right) = (img.get_pixel(8, 15), img.get_pixel(26, 15));
    assert!(right[0] > 150 && right[1] == 0, "translated right, red: {right:?}");
    assert_eq!(left[0], 0, "nothing at the far left: {left:?}");
}

#[test]
fn mesh_entries_with_bad_files_are_scene_errors() {
    let dir = temp_dir("models-bad-mesh");
    std::fs::write(dir.join("broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    for (file, want) in [
        ("missing.obj", "cannot load the mesh file"),
        ("broken.obj", "broken.obj:3:7: position index 3 is out of range"),
        ("model.xyz", "unknown model format `.xyz`"),
    ] {
        std::fs::write(dir.join("s.toml"), format!("[[objects]]\ntype = \"mesh\"\nfile = \"{file}\"\n")).unwrap();
        let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "s.toml", "-o", "x.png"]));
        assert_eq!(code, Some(2), "{file}: {err}");
        assert!(err.contains("s.toml:3:8") && err.contains(want), "{file}: {err}");
        assert!(!dir.join("x.png").exists());
    }
    std::fs::write(dir.join("s.toml"), "[[objects]]\ntype = \"mesh\"\n").unwrap();
    let (code, _, err) = output(luxel().current_dir(&dir).args(["info", "s.toml"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("needs `file`"), "{err}");
    // A broken model file given directly.
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "broken.obj", "-o", "x.png"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("broken.obj:3:7"), "{err}");
}

#[test]
fn bench_rays_and_render_report_their_figures() {
    let dir = temp_dir("models-bench-rays");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["bench", "mesh", "--triangles", "5000", "-o", "m.ply"]));
    assert_eq!(code, Some(0), "{err}");
    let (code, out, err) = output(luxel().current_dir(&dir).args(["bench", "rays", "m.ply", "--threads", "2", "--incoherent", "20000"]));
    assert_eq!(code, Some(0), "{err}");
    for want in ["BVH build:", "bytes/triangle", "primary 1920×1080: closest-hit", "incoherent: closest-hit", "any-hit"] {
        assert!(out.contains(want), "bench rays lacks {want:?}:\n{out}");
    }
    let bytes: f64 = out.split("memory: ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    // Mesh (24) plus 8-wide nodes and leaf-local f32 triangles (about 73 on this mesh).
    assert!(bytes < 110.0, "{bytes} bytes per triangle");
    let (code, out, err) = output(luxel().args(["bench", "render", "--width", "64", "--height", "36", "--spp", "2"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("M samples/s"), "{out}");
    for args in [vec!["bench", "mesh", "--triangles", "0", "-o", "z.ply"], vec!["bench", "mesh", "--triangles", "10", "-o", "z.obj"], vec!["bench", "rays", "nope.ply"], vec!["bench", "rays", "m.ply", "--layout", "bvh4-f64", "--width", "8"]] {
        assert_eq!(output(luxel().current_dir(&dir).args(&args)).0, Some(2), "{args:?}");
    }
}

#[test]
fn bench_render_measures_the_error_against_a_reference() {
    let dir = temp_dir("models-bench-reference");
    let size = ["--width", "48", "--height", "32", "--spp", "4", "--integrator", "path"];
    let (code, _, err) = output(luxel().current_dir(&dir).args(["render", "-o", "ref.exr", "--exr-precision", "float"]).args(size));
    assert_eq!(code, Some(0), "{err}");
    // The same render against itself: no error at all (renders are deterministic).
    let (code, out, err) = output(luxel().current_dir(&dir).args(["bench", "render", "--reference", "ref.exr"]).args(size));
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("MSE 0.000e0;") && out.contains("+0.00 %, +0.00 %, +0.00 %"), "{out}");
    // Fewer samples: some error, and the time-budgeted render reports its samples.
    let (code, out, err) = output(luxel().current_dir(&dir).args(["bench", "render", "--reference", "ref.exr", "--time", "200ms"]).args(size));
    assert_eq!(code, Some(0), "{err}");
    let mse: f64 = out.split("MSE ").nth(1).unwrap().split(';').next().unwrap().parse().unwrap();
    assert!(mse > 0.0 && mse < 1.0, "{out}");
    assert!(out.contains(" spp in "), "{out}");
    // A reference of another size, or none at all: exit status 2 and what to do.
    let (code, _, err) = output(luxel().current_dir(&dir).args(["bench", "render", "--reference", "ref.exr", "--width", "40"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("ref.exr") && err.contains("48×32") && err.contains("--width/--height"), "{err}");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["bench", "render", "--reference", "missing.exr"]));
    assert_eq!(code, Some(2));
    assert!(err.contains("missing.exr"), "{err}");
}

#[test]
fn bench_render_says_how_the_paths_were_traced() {
    // The built-in scene has point lights: one sample at a time. The
    // Cornell box is what the packets cover, where the processor has AVX2.
    let (code, out, err) = output(luxel().args(["bench", "render", "--width", "16", "--height", "16", "--spp", "2", "--integrator", "path"]));
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains(", one sample at a time"), "{out}");
    let cornell = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    let small = ["--width", "16", "--height", "16", "--spp", "2"];
    let (code, out, err) = output(luxel().arg("bench").arg("render").arg(&cornell).args(small).args(["--threads", "1"]));
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(out.contains(", in packets ("), luxel::simd::Build::best().avx2(), "{out}");
    // One thread is "1 thread", as every report says it.
    assert!(out.contains(" on 1 thread,") || out.contains(" on 1 thread\n"), "{out}");
    // The portable build of the packets is slower than one sample at a time,
    // which then traces with the ray engine's portable build.
    let (code, out, err) = output(luxel().arg("bench").arg("render").arg(&cornell).args(small).arg("--portable"));
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains(", one sample at a time (ray engine: portable)"), "{out}");
}

#[test]
fn bench_raster_covers_what_llvmpipe_covers() {
    let dir = temp_dir("models-raster");
    let (code, _, err) = output(luxel().current_dir(&dir).args(["bench", "mesh", "--uv-sphere", "16", "-o", "uv.ply"]));
    assert_eq!(code, Some(0), "{err}");
    let (code, out, err) = output(luxel().current_dir(&dir).args(["bench", "raster", "uv.ply", "--res", "512x512", "--frames", "2"]));
    assert_eq!(code, Some(0), "{err}");
    // The reference frame (../shared/reference/gl/phong_uv960_512x512.json) covers 158,529 pixels.
    assert!(out.contains("960 triangles at 512×512") && out.contains("frames/s") && out.contains("158529 pixels covered"), "{out}");
    // Several runs: the best, with the median, which is no faster.
    let (code, out, err) = output(luxel().current_dir(&dir).args(["bench", "raster", "uv.ply", "--res", "64x64", "--frames", "2", "--runs", "3"]));
    assert_eq!(code, Some(0), "{err}");
    let number_before = |s: &str, key: &str| -> f64 { s[..s.find(key).unwrap_or_else(|| panic!("{key} in {s}"))].rsplit([' ', '(']).next().unwrap().parse().unwrap() };
    let (best, median) = (number_before(&out, " frames/s ("), number_before(&out, " frames/s)"));
    assert!(out.contains("the best of 3 runs of 2 frames") && median <= best && median > 0.0, "{out}");
    for args in [vec!["bench", "raster", "uv.ply", "--res", "0x5"], vec!["bench", "raster", "uv.ply", "--frames", "0"], vec!["bench", "raster", "uv.ply", "--runs", "0"], vec!["bench", "mesh", "--uv-sphere", "1", "-o", "a.ply"]] {
        assert_eq!(output(luxel().current_dir(&dir).args(&args)).0, Some(2), "{args:?}");
    }
}
