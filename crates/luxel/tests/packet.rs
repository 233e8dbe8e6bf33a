//! The packet tracer (`integrators::packet`) against the path integrator it
//! stands in for: which scenes it takes, and that it computes the same
//! estimator — lane `l` of a packet takes the numbers sample `first + l`
//! takes in `integrators::path`, so the two images agree sample for sample
//! up to rounding.

mod common;

use luxel::integrators::RayCount;
use luxel::integrators::packet::PacketScene;
use luxel::render::{packets_for, render_pixel};
use luxel::scene::Scene;
use luxel::simd::Build;

fn cornell_toml() -> String {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-box.toml");
    std::fs::read_to_string(path).unwrap()
}

fn cornell(width: u32, spp: u32) -> Scene {
    let mut scene = common::scene(&cornell_toml());
    scene.render.width = width;
    scene.render.height = width;
    scene.render.spp = spp;
    scene
}

/// Every pixel by the packets (`packets`, in the best build) or one sample at a time.
fn image(scene: &Scene, packets: bool) -> (Vec<[f64; 3]>, RayCount) {
    image_by(scene, packets, Build::best())
}

/// [`image`] with the packets traced by `build`.
fn image_by(scene: &Scene, packets: bool, build: Build) -> (Vec<[f64; 3]>, RayCount) {
    let p = if packets { PacketScene::new(scene).map(|p| p.with_build(build)) } else { None };
    assert_eq!(p.is_some(), packets, "the packets must take this scene");
    let mut rays = RayCount::default();
    let mut px = Vec::new();
    for y in 0..scene.render.height {
        for x in 0..scene.render.width {
            px.push(render_pixel(scene, p.as_ref(), x, y, &mut rays).to_array());
        }
    }
    (px, rays)
}

/// The packets and the scalar integrator on one scene: the channel means
/// agree to 0.2 %, and all but a few pixels (paths that part ways where
/// rounding decides, at an edge or a roulette threshold) to [`TOLERANCE`].
/// Relative: `integrators::path` starts each ray 1e-7·(1 + |p|) off the
/// surface it leaves, which moves its values by about that much.
const TOLERANCE: f64 = 1e-6;

fn assert_agree(scene: &Scene) {
    let ((a, ra), (b, rb)) = (image(scene, true), image(scene, false));
    for c in 0..3 {
        let (ma, mb) = (a.iter().map(|p| p[c]).sum::<f64>(), b.iter().map(|p| p[c]).sum::<f64>());
        assert!((ma - mb).abs() <= 2e-3 * mb.abs().max(1e-9), "channel {c}: packets {ma}, scalar {mb}");
    }
    let differ = a.iter().zip(&b).filter(|(p, q)| (0..3).any(|c| (p[c] - q[c]).abs() > TOLERANCE * (1.0 + q[c].abs()))).count();
    assert!(differ * 50 <= a.len(), "{differ} of {} pixels differ", a.len());
    // The same rays, give or take the parted paths.
    let (ta, tb) = (ra.total() as f64, rb.total() as f64);
    assert!((ta - tb).abs() <= 2e-3 * tb, "rays: packets {ra:?}, scalar {rb:?}");
    assert_eq!((ra.discarded, rb.discarded), (0, 0));
}

#[test]
fn packets_trace_the_cornell_box_as_the_path_integrator_does() {
    // 11 samples per pixel: one full packet and one of three lanes; 70:
    // a full wavefront of 64 paths and one of 6.
    assert_agree(&cornell(40, 11));
    assert_agree(&cornell(12, 70));
    // And with independent numbers instead of Sobol's.
    let mut independent = cornell(24, 8);
    independent.render.sampler = luxel::sampling::SamplerKind::Independent;
    assert_agree(&independent);
}

#[test]
fn packets_trace_the_spectral_cornell_box_as_the_path_integrator_does() {
    // Four wavelengths a path: each lane draws its sample's wavelengths and
    // evaluates every colour's spectrum there, as the scalar integrator does.
    for (width, spp) in [(24, 11), (8, 70)] {
        let mut scene = cornell(width, spp);
        scene.render.spectral = true;
        assert!(packets_for(&scene, Build::best()).is_some() || !Build::best().avx2());
        assert_agree(&scene);
    }
}

#[test]
fn packets_trace_triangles_and_triangle_lights_as_the_path_integrator_does() {
    // The ceiling light as two triangles, and a triangle in the room
    // (meshes: `packets_give_each_mesh_its_own_material`).
    let toml = cornell_toml().replacen(
        "[[objects]]\nname = \"light\"\ntype = \"quad\"\norigin = [-0.23, 0.99, -0.18]\nedge_u = [0.46, 0.0, 0.0]\nedge_v = [0.0, 0.0, 0.38]\nmaterial = \"light\"",
        "[[objects]]\ntype = \"triangle\"\na = [-0.23, 0.99, -0.18]\nb = [0.23, 0.99, -0.18]\nc = [0.23, 0.99, 0.2]\nmaterial = \"light\"\n\
         [[objects]]\ntype = \"triangle\"\na = [-0.23, 0.99, -0.18]\nb = [0.23, 0.99, 0.2]\nc = [-0.23, 0.99, 0.2]\nmaterial = \"light\"\n\
         [[objects]]\ntype = \"triangle\"\na = [-0.9, -0.2, -0.9]\nb = [-0.3, -0.2, -0.9]\nc = [-0.6, 0.4, -0.7]\nmaterial = \"red\"",
        1,
    );
    assert!(toml.contains("type = \"triangle\""), "the light's block in scenes/cornell-box.toml changed");
    let mut scene = common::scene(&toml);
    scene.render.width = 32;
    scene.render.height = 32;
    scene.render.spp = 8;
    assert_eq!(scene.emitters.len(), 2);
    // The packets sample every emitter at every vertex; they decline the
    // default choice of one light a vertex.
    assert!(PacketScene::new(&scene).is_none());
    scene.render.light_sampler = luxel::lights::LightSampler::All;
    assert_agree(&scene);
}

/// An OBJ of `n` vertical strips on the back wall, the `k`-th at
/// x = −0.8 + 0.1·(2k + `phase`): two meshes with phases 0 and 1 interleave.
fn strips_obj(n: usize, phase: usize) -> String {
    let mut obj = String::new();
    for k in 0..n {
        let x0 = -0.8 + 0.1 * (2 * k + phase) as f64;
        let x1 = x0 + 0.1;
        for (x, y) in [(x0, -0.2), (x1, -0.2), (x1, 0.8), (x0, 0.8)] {
            obj += &format!("v {x} {y} -0.99\n");
        }
        let b = 4 * k + 1;
        obj += &format!("f {} {} {}\nf {} {} {}\n", b, b + 1, b + 2, b, b + 2, b + 3);
    }
    obj
}

#[test]
fn packets_give_each_mesh_its_own_material() {
    // Two flat meshes of interleaved strips, one red and one green: the
    // scene keeps triangles in BVH leaf order, where the two meshes' mix,
    // so each mesh's triangles must be found by owner.
    let dir = std::env::temp_dir().join(format!("luxel-packet-meshes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("red.obj"), strips_obj(8, 0)).unwrap();
    std::fs::write(dir.join("green.obj"), strips_obj(8, 1)).unwrap();
    let toml = cornell_toml()
        + "[[objects]]\ntype = \"mesh\"\nfile = \"red.obj\"\nmaterial = \"red\"\n\
           [[objects]]\ntype = \"mesh\"\nfile = \"green.obj\"\nmaterial = \"green\"\n";
    let path = dir.join("scene.toml");
    std::fs::write(&path, toml).unwrap();
    let mut scene = luxel::scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    scene.render.width = 40;
    scene.render.height = 40;
    scene.render.spp = 8;
    assert_eq!(scene.meshes().triangles.len(), 32);
    // Strips of both meshes do share BVH leaves (else the test proves nothing).
    let owners: Vec<u32> = (0..32).map(|t| scene.meshes().owner(t)).collect();
    assert!(owners.windows(2).any(|w| w[0] != w[1]) && owners[..16].iter().any(|&o| o != owners[0]), "{owners:?}");
    assert_agree(&scene);
}

#[test]
fn packets_take_only_the_scenes_they_cover() {
    // (`PacketScene::new`: `packets_for` also asks for the AVX2 build.)
    assert!(PacketScene::new(&cornell(8, 1)).is_some());
    let with = |extra: &str| {
        let mut s = common::scene(&(cornell_toml() + extra));
        s.render.width = 8;
        s.render.height = 8;
        s
    };
    let not_covered = [
        ("a sphere", "[[objects]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 0.1\nmaterial = \"white\"\n"),
        ("a point light", "[[lights]]\ntype = \"point\"\nposition = [0, 0.5, 0]\nintensity = 1\n"),
        ("a glossy material", "[materials.shiny]\ndiffuse = 0.5\nspecular = 0.3\n[[objects]]\ntype = \"quad\"\norigin = [0, 0, 0]\nedge_u = [0.1, 0, 0]\nedge_v = [0, 0.1, 0]\nmaterial = \"shiny\"\n"),
        ("a mirror", "[materials.glass]\ndiffuse = 0\nspecular = 0\nreflectivity = 0.9\n[[objects]]\ntype = \"quad\"\norigin = [0, 0, 0]\nedge_u = [0.1, 0, 0]\nedge_v = [0, 0.1, 0]\nmaterial = \"glass\"\n"),
    ];
    for (what, extra) in not_covered {
        assert!(PacketScene::new(&with(extra)).is_none(), "with {what}");
    }
    let mut lit = cornell(8, 1);
    lit.render.background = luxel::color::Color::splat(0.1);
    assert!(PacketScene::new(&lit).is_none(), "with an environment");
    let mut whitted = cornell(8, 1);
    whitted.render.integrator = luxel::scene::IntegratorKind::Whitted;
    assert!(packets_for(&whitted, Build::best()).is_none(), "under another integrator");
}

#[test]
fn the_portable_build_traces_what_the_simd_build_does() {
    // The builds differ in rounding: the portable one has no fused
    // multiply-adds, and the AVX-512 one chooses surfaces in `f32` (the
    // distance is then taken in `f64`), so it may choose otherwise for a
    // ray within about 1e-7 of an edge. Elsewhere they agree to rounding.
    let scene = cornell(32, 8);
    let simd = image(&scene, true).0;
    let portable = image_by(&scene, true, Build::PORTABLE).0;
    // Where the processor lacks AVX2, render traces one sample at a time.
    assert!(packets_for(&scene, Build::PORTABLE).is_none());
    let close = |a: &[f64; 3], b: &[f64; 3]| (0..3).all(|c| (a[c] - b[c]).abs() <= 1e-9 * (1.0 + b[c].abs()));
    let same = simd.iter().zip(&portable).filter(|(a, b)| close(a, b)).count();
    assert!(same * 100 >= simd.len() * 98, "{same} of {} pixels the same", simd.len());
    for c in 0..3 {
        let (a, b) = (simd.iter().map(|p| p[c]).sum::<f64>(), portable.iter().map(|p| p[c]).sum::<f64>());
        assert!((a - b).abs() <= 1e-3 * b, "channel {c}: {a} against {b}");
    }
}
