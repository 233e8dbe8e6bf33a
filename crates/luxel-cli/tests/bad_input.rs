//! Every kind of bad input: exit status 2, a message naming the file, line
//! and column, what is wrong and what would be right — and no output file.

mod common;

use common::*;

const GOOD: &str = r#"
[render]
width = 8
height = 6
[materials.teal]
diffuse = [0, 1, 1]
[[objects]]
type = "sphere"
radius = 1
material = "teal"
[[lights]]
type = "point"
position = [0, 3, 3]
"#;

/// Renders `scene` (written as `test.toml` or `test.json`) and checks the
/// failure: exit 2, every `expect` fragment in stderr, no files left.
fn refuse(name: &str, file: &str, scene: &str, expect: &[&str]) {
    let dir = temp_dir(name);
    std::fs::write(dir.join(file), scene).unwrap();
    for command in ["render", "info"] {
        let mut cmd = luxel();
        cmd.current_dir(&dir).arg(command).arg(file);
        if command == "render" {
            cmd.args(["-o", "out.png"]);
        }
        let out = cmd.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name} ({command}): status {:?}, stderr:\n{stderr}", out.status);
        for e in expect {
            assert!(stderr.contains(e), "{name} ({command}): stderr lacks {e:?}:\n{stderr}");
        }
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        let files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(files, vec![std::ffi::OsString::from(file)], "{name}: files left behind: {files:?}");
    }
}

#[test]
fn missing_file() {
    let dir = temp_dir("bad-input-missing");
    let out = luxel().current_dir(&dir).args(["render", "nope.toml", "-o", "x.png"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("nope.toml") && stderr.contains("cannot read the scene file"), "{stderr}");
    assert!(!dir.join("x.png").exists());
}

#[test]
fn toml_syntax_error() {
    refuse("syntax", "test.toml", "[render]\nwidth = 8\nheight = = 3\n", &["error: test.toml:3:", "TOML syntax error"]);
}

#[test]
fn json_syntax_error() {
    refuse("json-syntax", "test.json", "{\n  \"render\": {\"width\": 8,,}\n}\n", &["error: test.json:2:", "JSON syntax error"]);
}

#[test]
fn unknown_key_with_suggestion() {
    let scene = GOOD.replace("diffuse = [0, 1, 1]", "diffuse = [0, 1, 1]\nshinyness = 3");
    refuse("unknown-key", "test.toml", &scene, &["test.toml:7:1:", "unknown key `shinyness` in [materials.teal]", "did you mean `shininess`?"]);
    refuse("unknown-top", "test.toml", &format!("{GOOD}\n[lihgts]\n"), &["unknown key `lihgts`", "did you mean `lights`?"]);
    // A key of another shape says whose it is.
    let scene = GOOD.replace("radius = 1", "radius = 1\nnormal = [0, 1, 0]");
    refuse("other-shape-key", "test.toml", &scene, &["key `normal` does not apply to objects[0] (sphere)", "belongs to planes"]);
}

#[test]
fn wrong_type() {
    let scene = GOOD.replace("radius = 1", "radius = \"big\"");
    refuse("wrong-type", "test.toml", &scene, &["test.toml:9:10:", "`radius` of objects[0] (sphere) must be a number, found a string", "for example `radius = 1.0`"]);
    let scene = GOOD.replace("width = 8", "width = 8.5");
    refuse("float-width", "test.toml", &scene, &["`width` of [render] must be a whole number"]);
    let scene = GOOD.replace("position = [0, 3, 3]", "position = [0, 3]");
    refuse("short-vector", "test.toml", &scene, &["`position` of lights[0] (point) must be an array of 3 numbers"]);
}

#[test]
fn unknown_material() {
    let scene = GOOD.replace("material = \"teal\"", "material = \"tael\"");
    refuse("material", "test.toml", &scene, &["test.toml:10:12:", "unknown material \"tael\" in objects[0] (sphere)", "did you mean \"teal\"?"]);
}

#[test]
fn negative_radius() {
    let scene = GOOD.replace("radius = 1", "radius = -1");
    refuse("radius", "test.toml", &scene, &["test.toml:9:10:", "`radius` of objects[0] (sphere) must be > 0 (metres), got -1"]);
}

#[test]
fn zero_length_direction_or_normal() {
    let scene = format!("{GOOD}\n[[lights]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n");
    refuse("direction", "test.toml", &scene, &["`direction` of lights[1] (directional) must not be the zero vector"]);
    let scene = format!("{GOOD}\n[[objects]]\ntype = \"plane\"\nnormal = [0, 0, 0]\n");
    refuse("normal", "test.toml", &scene, &["`normal` of objects[1] (plane) must not be the zero vector"]);
}

#[test]
fn spot_angles() {
    let spot = |inner: &str, outer: &str| format!("{GOOD}\n[[lights]]\ntype = \"spot\"\ninner_angle = {inner}\nouter_angle = {outer}\n");
    refuse("outer-le-inner", "test.toml", &spot("30", "20"), &["`outer_angle` (20°) of lights[1] (spot) must be greater than `inner_angle` (30°)"]);
    refuse("outer-eq-inner", "test.toml", &spot("20", "20"), &["must be greater than `inner_angle`"]);
    refuse("outer-gt-90", "test.toml", &spot("10", "95"), &["`outer_angle` of lights[1] (spot) must be in (0, 90] degrees"]);
}

#[test]
fn nan_and_infinite_numbers() {
    refuse("nan", "test.toml", &GOOD.replace("radius = 1", "radius = nan"), &["test.toml:9:10:", "must be a finite number, found NaN"]);
    refuse("inf", "test.toml", &GOOD.replace("position = [0, 3, 3]", "position = [0, inf, 3]"), &["`position` of lights[0] (point) must be a finite number, found inf"]);
    refuse("json-huge", "test.json", r#"{"objects": [{"type": "sphere", "radius": 1e999}]}"#, &["test.json:1:", "must be a finite number"]);
}

#[test]
fn image_size() {
    refuse("width-0", "test.toml", &GOOD.replace("width = 8", "width = 0"), &["`width` of [render] must be between 1 and 65535, got 0"]);
    refuse("too-big", "test.toml", &GOOD.replace("width = 8", "width = 60000").replace("height = 6", "height = 60000"), &["60000×60000", "at most 268435456 pixels"]);
    let dir = temp_dir("bad-input-cli-size");
    for args in [["--width", "0"], ["--height", "99999"]] {
        let out = luxel().current_dir(&dir).arg("render").args(args).args(["-o", "x.png"]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--width/--height"));
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn bad_options() {
    let dir = temp_dir("bad-input-options");
    for args in [
        vec!["render", "-o", "x.jpg"],
        vec!["render", "-o", "no/such/folder/x.png"],
        vec!["render", "--spp", "0", "-o", "x.png"],
        vec!["render", "--threads", "0", "-o", "x.png"],
        vec!["render", "--tonemap", "filmic", "-o", "x.png"],
        vec!["render", "--integrator", "magic", "-o", "x.png"],
        vec!["render", "--light-sampler", "power", "-o", "x.png"],
        vec!["render", "--time", "soon", "-o", "x.png"],
        vec!["render", "--time", "-3s", "-o", "x.png"],
        vec!["render", "--time", "0s", "-o", "x.png"],
        vec!["frobnicate"],
    ] {
        let out = luxel().current_dir(&dir).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn mirrors_glass_and_textures() {
    let m = |extra: &str| GOOD.replace("diffuse = [0, 1, 1]", &format!("diffuse = [0, 1, 1]\n{extra}"));
    refuse("ior", "test.toml", &m("ior = -1"), &["test.toml:7:7:", "`ior` of [materials.teal] must be > 0"]);
    refuse("absorption", "test.toml", &m("absorption = [-1, 0, 0]"), &["`absorption` of [materials.teal] must not be negative"]);
    refuse("fresnel", "test.toml", &m("fresnel = 1"), &["`fresnel` of [materials.teal] must be true or false"]);
    refuse("texture-missing", "test.toml", &m("diffuse_texture = \"nope.png\""), &["test.toml:7:19:", "nope.png", "cannot read the image"]);
    refuse("texture-key", "test.toml", &m("diffuse_texture = { file = \"a.png\", warp = \"clamp\" }"), &["unknown key `warp`", "did you mean `wrap`?"]);
    refuse("checker", "test.toml", &m("diffuse_texture = { checker = [1] }"), &["`checker` must be two colours"]);
    refuse("depth", "test.toml", &GOOD.replace("width = 8", "width = 8\nmax_depth = 0"), &["`max_depth` of [render] must be between 1 and 64"]);
    refuse("integrator", "test.toml", &GOOD.replace("width = 8", "width = 8\nintegrator = \"bidir\""), &["integrator", "\"raster\"", "\"path\""]);
}

#[test]
fn path_tracing_keys() {
    let m = |extra: &str| GOOD.replace("diffuse = [0, 1, 1]", &format!("diffuse = [0, 1, 1]\n{extra}"));
    refuse("model", "test.toml", &m("model = \"ggxx\""), &["`model` of [materials.teal] cannot be \"ggxx\"", "did you mean \"ggx\"?"]);
    refuse("roughness", "test.toml", &m("model = \"ggx\"\nroughness = 2"), &["`roughness` of [materials.teal] must be in [0, 1], got 2"]);
    refuse("metallic", "test.toml", &m("model = \"gltf\"\nmetallic = -0.5"), &["`metallic` of [materials.teal] must be in [0, 1]"]);
    refuse("sampler", "test.toml", &GOOD.replace("width = 8", "width = 8\nsampler = \"halton\""), &["`sampler` of [render] cannot be \"halton\""]);
    refuse("light-sampler", "test.toml", &GOOD.replace("width = 8", "width = 8\nlight_sampler = \"power\""), &["`light_sampler` of [render] cannot be \"power\"", "\"uniform\", \"all\""]);
    refuse("rr-depth", "test.toml", &GOOD.replace("width = 8", "width = 8\nrr_depth = 0"), &["`rr_depth` of [render] must be between 1 and 1024"]);
    let env = |extra: &str| format!("{GOOD}\n[[lights]]\ntype = \"environment\"\n{extra}");
    refuse("env-missing", "test.toml", &env("file = \"sky.exr\""), &["lights[1] (environment)", "sky.exr", "equirectangular"]);
    refuse("env-no-file", "test.toml", &env(""), &["lights[1] (environment) needs `file`"]);
    refuse("env-key", "test.toml", &env("file = \"sky.exr\"\nrotation = 90"), &["unknown key `rotation`", "the keys of lights[1] (environment) are:", "rotate"]);
}

#[test]
fn several_errors_are_all_reported() {
    let scene = GOOD.replace("radius = 1", "radius = -2").replace("material = \"teal\"", "material = \"nope\"");
    refuse("several", "test.toml", &scene, &["test.toml:9:10:", "test.toml:10:12:"]);
}

#[test]
fn garbage_never_panics() {
    // Byte soup, deep nesting, odd encodings: always a clean exit 2.
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("test.toml", vec![0xff, 0xfe, 0x00, 0x41]),
        ("test.toml", b"[[objects]]\n[[objects]]\ntype = 3\n".to_vec()),
        ("test.toml", b"objects = 5\nlights = \"x\"\nmaterials = []\n".to_vec()),
        ("test.toml", b"[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, 0]\n".to_vec()),
        ("test.toml", b"[camera]\nup = [0, 1, 0]\nposition = [0, 5, 0]\nlook_at = [0, 0, 0]\n".to_vec()),
        ("test.json", "[".repeat(10_000).into_bytes()),
        ("test.json", b"{\"objects\": [{\"type\": \"box\", \"min\": [1,1,1], \"max\": [0,0,0]}]}".to_vec()),
        ("test.json", b"{\"objects\": [{\"type\": \"sphere\", \"transform\": {\"scale\": 0}}]}".to_vec()),
        ("test.json", b"{\"objects\": [{\"type\": \"quad\", \"origin\": [0,0,0], \"edge_u\": [1,0,0], \"edge_v\": [2,0,0]}]}".to_vec()),
        ("test.json", b"{\"objects\": [{\"type\": \"sphere\", \"transform\": {\"matrix\": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]}}]}".to_vec()),
        ("test.json", b"{\"lights\": [{\"type\": \"spot\", \"cone\": {\"exponent\": -1}}]}".to_vec()),
        ("test.json", b"{\"lights\": [{\"type\": \"point\", \"falloff\": [0, 0, 0]}]}".to_vec()),
        ("test.json", b"{\"render\": {\"seed\": -1, \"spp\": 0}}".to_vec()),
        ("test.json", b"null".to_vec()),
    ];
    let dir = temp_dir("bad-input-garbage");
    for (i, (file, bytes)) in cases.iter().enumerate() {
        std::fs::write(dir.join(file), bytes).unwrap();
        let out = luxel().current_dir(&dir).args(["render", file, "-o", "out.png"]).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "case {i}: {stderr}");
        assert!(stderr.starts_with("error: test."), "case {i}: {stderr}");
        assert!(!dir.join("out.png").exists());
    }
}

#[test]
fn camera_matrices_clip_planes_and_raster_keys() {
    let cam = |body: &str| format!("{GOOD}[camera]\n{body}\n");
    let view = "view = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5], [0, 0, 0, 1]]";
    let projection = "projection = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, -0.2], [0, 0, -1, 0]]";
    refuse("view-only", "test.toml", &cam(view), &["test.toml:14:1:", "needs both `view` and `projection`"]);
    refuse("singular", "test.toml", &cam(&format!("{view}\nprojection = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]")), &["`projection · view` is singular"]);
    refuse("rows", "test.toml", &cam(&format!("view = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -5]]\n{projection}")), &["test.toml:15:8:", "`view` of [camera] (matrices) must have 4 rows, found 3"]);
    refuse("mixed", "test.toml", &cam(&format!("position = [0, 0, 5]\n{view}\n{projection}")), &["key `position` does not apply to [camera] (matrices)", "a matrix camera's eye is in `view`"]);
    refuse("near", "test.toml", &cam("near = 0"), &["`near` of [camera] (perspective) must be > 0"]);
    refuse("far", "test.toml", &cam("near = 2\nfar = 1"), &["test.toml:16:7:", "`far` of [camera] (perspective) must be greater than `near`"]);
    let render = |extra: &str| GOOD.replace("height = 6", &format!("height = 6\n{extra}"));
    refuse("shadow-map-size", "test.toml", &render("shadow_map_size = 8"), &["`shadow_map_size` of [render] must be between 16 and 16384, got 8"]);
    refuse("sphere-stacks", "test.toml", &render("sphere_stacks = 1"), &["`sphere_stacks` of [render] must be between 2 and 4096, got 1"]);
    refuse("glsl-exact", "test.toml", &render("glsl_exact = 1"), &["`glsl_exact` of [render] must be true or false"]);
    refuse("shadow-maps", "test.toml", &render("shadow_maps = \"yes\""), &["`shadow_maps` of [render] must be true or false"]);
    // A whole number too large for an integer is said to be too large, not a float.
    refuse("huge-width", "test.toml", &GOOD.replacen("width = 8", "width = 99999999999999999999", 1), &["must be between", "1e20"]);
}

#[test]
fn a_zero_time_is_said_to_be_no_time() {
    let out = luxel().args(["render", "--time", "0s", "-o", "x.png"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("no time to render for") && err.contains("more than 0"), "{err}");
}
