//! Helpers shared by the integration tests.
#![allow(dead_code)]

use luxel::film::Film;
use luxel::render::{render, RenderOptions};
use luxel::scene::{parse, Scene, SourceFormat};

/// A scene from TOML text; panics with the scene errors if it is invalid.
pub fn scene(toml: &str) -> Scene {
    parse(toml, "test.toml", SourceFormat::Toml).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders on `threads` threads (all cores when `None`).
pub fn render_with(scene: &Scene, threads: Option<usize>) -> Film {
    render(scene, &RenderOptions { threads, ..RenderOptions::default() }).expect("render").0
}

/// Renders on `threads` threads by both drivers of the path estimator,
/// one sample at a time and by the wavefront, asserts that they give the
/// same image bit for bit, and returns it (scenes of other integrators,
/// and those the packets take, render the same way twice).
#[allow(dead_code)]
pub fn render_by_both_drivers(scene: &Scene, threads: Option<usize>) -> Film {
    let one = render(scene, &RenderOptions { threads, ..RenderOptions::default() }).expect("render").0;
    let wavefront = render(scene, &RenderOptions { threads, wavefront: true, ..RenderOptions::default() }).expect("render").0;
    assert!(one.pixels() == wavefront.pixels(), "{}: the wavefront driver's image differs from the scalar driver's", scene.source);
    one
}

// `../shared` and the EXR reader, also used by the command-line tests.
mod files;
#[allow(unused_imports)]
pub use files::{read_exr, shared};

/// A scene with every light kind (point, spot, directional, an emitting
/// quad and sphere, ambient, an environment map), every BSDF model
/// (Lambert, Phong, Blinn-Phong, GGX, glTF, mirror, glass) and every shape
/// (plane, sphere, quad, box, triangle, a mesh with smooth normals, the same
/// mesh moving), textured and transformed, at depth 5 with Russian roulette
/// from the second vertex; its files are written under a folder of the
/// test's own (`test`), as tests run at once. Objects 7 and 8 are the lamps.
pub fn every_light_and_bsdf(test: &str) -> Scene {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("every-light").join(test);
    std::fs::create_dir_all(&dir).unwrap();
    let mut sky = Film::new(16, 8).unwrap();
    for (i, p) in sky.pixels_mut().iter_mut().enumerate() {
        *p = [(i % 16) as f32 / 16.0, 0.4, (i / 16) as f32 / 8.0];
    }
    luxel::film::write_image(&sky, &dir.join("sky.exr"), &luxel::film::OutputOptions::default()).unwrap();
    // A small tetrahedron with vertex normals (so shading normals differ
    // from the faces') and texture coordinates.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nvn -1 -1 -1\nvn 1 0 0\nvn 0 1 0\nvn 0 0 1\nf 1/1/1 3/3/3 2/2/2\nf 1/1/1 2/2/2 4/3/4\nf 1/1/1 4/2/4 3/3/3\nf 2/1/2 3/2/3 4/3/4\n";
    std::fs::write(dir.join("tetra.obj"), obj).unwrap();
    let toml = r##"
        [render]
        width = 48
        height = 36
        spp = 4
        integrator = "path"
        max_depth = 5
        rr_depth = 2
        background = [0.05, 0.05, 0.1]
        [camera]
        position = [0, 1.5, 6]
        look_at = [0, 0.5, 0]
        fov = 50
        shutter = [0, 1]
        [materials.lambert]
        diffuse = 0.7
        specular = 0
        [materials.phong]
        diffuse = 0.5
        specular = 0.4
        shininess = 30
        [materials.blinn]
        diffuse = 0.4
        specular = 0.5
        shininess = 60
        specular_model = "blinn-phong"
        [materials.ggx]
        model = "ggx"
        diffuse = 0.5
        specular = 0.8
        roughness = 0.3
        [materials.gltf]
        model = "gltf"
        diffuse = [0.9, 0.6, 0.3]
        metallic = 1
        roughness = 0.25
        [materials.mirror]
        diffuse = 0
        specular = 0
        reflectivity = 0.9
        [materials.glass]
        diffuse = 0
        specular = 0
        transmission = 1
        ior = 1.5
        [materials.lamp]
        diffuse = 0
        emission = 4
        [[objects]]
        type = "plane"
        material = "lambert"
        [[objects]]
        type = "sphere"
        center = [-1.8, 0.5, 0]
        radius = 0.5
        material = "phong"
        [[objects]]
        type = "sphere"
        center = [-0.6, 0.5, 0]
        radius = 0.5
        material = "blinn"
        [[objects]]
        type = "sphere"
        center = [0.6, 0.5, 0]
        radius = 0.5
        material = "ggx"
        [[objects]]
        type = "sphere"
        center = [1.8, 0.5, 0]
        radius = 0.5
        material = "gltf"
        [[objects]]
        type = "sphere"
        center = [-0.6, 0.4, 1.4]
        radius = 0.4
        material = "glass"
        [[objects]]
        type = "sphere"
        center = [0.8, 0.4, 1.4]
        radius = 0.4
        material = "mirror"
        [[objects]]
        type = "sphere"
        center = [2.5, 2, -1]
        radius = 0.2
        material = "lamp"
        [[objects]]
        type = "quad"
        origin = [-0.5, 3, -0.5]
        edge_u = [1, 0, 0]
        edge_v = [0, 0, 1]
        material = "lamp"
        [materials.checker]
        diffuse = 0.6
        specular = 0.2
        shininess = 20
        diffuse_texture = { checker = ["#e0e0e0", "#204080"], scale = 4 }
        [[objects]]
        type = "box"
        min = [-0.25, 0, -0.25]
        max = [0.25, 0.5, 0.25]
        material = "checker"
        transform = { rotate = [0, 35, 0], translate = [-2.7, 0, -0.6] }
        [[objects]]
        type = "triangle"
        a = [2.3, 0, -0.8]
        b = [3.1, 0, -0.8]
        c = [2.7, 0.9, -1.0]
        material = "ggx"
        [[objects]]
        type = "mesh"
        file = "tetra.obj"
        material = "checker"
        transform = { scale = 0.7, rotate = [0, 20, 0], translate = [-1.0, 1.1, -1.0] }
        [[objects]]
        type = "mesh"
        file = "tetra.obj"
        material = "gltf"
        transform = [
          { time = 0, translate = [0.3, 1.2, -0.6], scale = 0.4 },
          { time = 1, translate = [0.6, 1.3, -0.6], scale = 0.4, rotate = [0, 90, 0] },
        ]
        [[lights]]
        type = "point"
        position = [2, 3, 3]
        intensity = 15
        [[lights]]
        type = "spot"
        position = [-2, 3, 1]
        direction = [0.5, -1, -0.2]
        intensity = 20
        inner_angle = 15
        outer_angle = 25
        [[lights]]
        type = "directional"
        direction = [-1, -1, -2]
        intensity = 0.5
        [[lights]]
        type = "ambient"
        intensity = 0.2
        [[lights]]
        type = "environment"
        file = "sky.exr"
    "##;
    let path = dir.join("scene.toml");
    std::fs::write(&path, toml).unwrap();
    luxel::scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}
