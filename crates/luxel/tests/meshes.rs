//! Meshes through the BVH: watertightness, agreement with a brute-force
//! loop for every primitive type, and a golden image of a real model.

mod common;

use luxel::geometry::{geodesic, Meshes, Object, RayFrame, Shape, TriangleMesh};
use luxel::math::{Ray, Vec3};
use luxel::scene::Scene;

fn mesh_scene(mesh: &TriangleMesh, extra: &str) -> Scene {
    let base = common::scene(extra);
    let mut meshes = Meshes::default();
    let mut objects = base.objects.clone();
    let range = meshes.add(mesh, objects.len() as u32).unwrap();
    objects.push(Object { name: "mesh".into(), shape: Shape::Mesh(range), material: 0, transform: None, motion: None });
    let mut materials = base.materials.clone();
    materials.push(luxel::materials::Material::default());
    Scene::new("test".into(), base.render.clone(), base.camera, materials, objects, base.lights.clone(), meshes)
}

/// A simple deterministic generator of numbers in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = luxel::sampling::mix64(self.0.wrapping_add(0x9e37_79b9_7f4a_7c15));
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn dir(&mut self) -> Vec3 {
        let z = 2.0 * self.next() - 1.0;
        let phi = 2.0 * std::f64::consts::PI * self.next();
        let r = (1.0 - z * z).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

#[test]
fn rays_at_shared_edges_and_vertices_never_pass_through() {
    // A closed mesh fine enough that, seen along its vertex normals, no
    // edge is on a silhouette: a ray aimed exactly at a shared edge or
    // vertex from outside must hit there, and one from inside must leave.
    let mesh = geodesic::displaced_sphere(20_000);
    let scene = mesh_scene(&mesh, "");
    let p = |i: u32| {
        let v = mesh.positions[i as usize];
        Vec3::new(v[0].into(), v[1].into(), v[2].into())
    };
    let n = |i: u32| {
        let v = mesh.normals[i as usize];
        Vec3::new(v[0].into(), v[1].into(), v[2].into())
    };
    let centre = Vec3::new(0.01, -0.02, 0.015);
    let mut tested = 0;
    for t in &mesh.triangles {
        for k in 0..3 {
            let (i, j) = (t[k], t[(k + 1) % 3]);
            let (a, b) = (p(i), p(j));
            for (target, normal) in [(a, n(i)), (0.5 * (a + b), (n(i) + n(j)).normalize()), (a + (b - a) * (1.0 / 3.0), (n(i) + n(j)).normalize())] {
                let inside = Ray::new(centre, (target - centre).normalize());
                assert!(scene.intersect(&inside, 0.0, f64::INFINITY).is_some(), "escaped from inside through {target}");
                let origin = target + normal.normalize() * 3.0;
                let distance = (target - origin).length();
                let outside = Ray::new(origin, (target - origin) / distance);
                let hit = scene.intersect(&outside, 0.0, f64::INFINITY).expect("a ray aimed at an edge must hit");
                assert!(hit.t <= distance * (1.0 + 1e-12), "passed through {target}: hit at t = {} of {distance}", hit.t);
                assert!(scene.occluder(origin, Vec3::ZERO, outside.dir, distance + 1e-5).is_some(), "shadow ray passed through {target}");
                tested += 1;
            }
        }
    }
    assert!(tested > 100_000, "{tested}");
}

#[test]
fn bvh_answers_equal_brute_force_for_every_primitive_type() {
    let mut objects = String::from("[materials.m]\n");
    let mut rng = Rng(11);
    for i in 0..40 {
        let c = Vec3::new(rng.next() * 8.0 - 4.0, rng.next() * 8.0 - 4.0, rng.next() * 8.0 - 4.0);
        let s = 0.2 + rng.next() * 0.6;
        let (x, y, z) = (c.x, c.y, c.z);
        let xf = if i % 3 == 0 { format!("transform = {{ rotate = [{}, {}, 0], scale = [1, {}, 1] }}", i * 7, i * 13, 1.0 + s) } else { String::new() };
        objects += &match i % 4 {
            0 => format!("[[objects]]\ntype = \"sphere\"\ncenter = [{x}, {y}, {z}]\nradius = {s}\n{xf}\n"),
            1 => format!("[[objects]]\ntype = \"quad\"\norigin = [{x}, {y}, {z}]\nedge_u = [{s}, 0.1, 0]\nedge_v = [0, {s}, 0.2]\n{xf}\n"),
            2 => format!("[[objects]]\ntype = \"triangle\"\na = [{x}, {y}, {z}]\nb = [{}, {y}, {z}]\nc = [{x}, {}, {}]\n{xf}\n", x + s, y + s, z + 0.1),
            _ => format!("[[objects]]\ntype = \"box\"\nmin = [{x}, {y}, {z}]\nmax = [{}, {}, {}]\n{xf}\n", x + s, y + s * 0.5, z + s),
        };
    }
    objects += "[[objects]]\ntype = \"plane\"\npoint = [0, -5, 0]\n";
    let mut mesh = geodesic::displaced_sphere(5000);
    for p in &mut mesh.positions {
        p[0] = p[0] * 1.5 + 1.0;
        p[2] *= 1.5;
    }
    let scene = mesh_scene(&mesh, &objects);
    let meshes = scene.meshes();
    let brute = |ray: &Ray| {
        let mut best: Option<(f64, usize)> = None;
        for (i, o) in scene.objects.iter().enumerate() {
            if let Some(h) = o.intersect(ray, 0.0, best.map_or(f64::INFINITY, |b| b.0), i) {
                best = Some((h.t, i));
            }
        }
        let frame = RayFrame::new(ray);
        for t in 0..meshes.triangles.len() as u32 {
            let [a, b, c] = meshes.corners(t);
            if let Some(h) = frame.intersect(a, b, c, 0.0, best.map_or(f64::INFINITY, |b| b.0)) {
                best = Some((h.t, meshes.owner(t) as usize));
            }
        }
        best
    };
    let (mut hits, mut kinds) = (0, std::collections::HashSet::new());
    for _ in 0..3000 {
        let origin = Vec3::new(rng.next() * 12.0 - 6.0, rng.next() * 12.0 - 6.0, rng.next() * 12.0 - 6.0);
        let ray = Ray::new(origin, rng.dir());
        let want = brute(&ray);
        let got = scene.intersect(&ray, 0.0, f64::INFINITY).map(|h| (h.t, h.object));
        assert_eq!(got, want, "ray from {origin} along {}", ray.dir);
        assert_eq!(scene.occluder(origin, Vec3::ZERO, ray.dir, f64::INFINITY).is_some(), want.is_some());
        if let Some((t, o)) = want {
            hits += 1;
            kinds.insert(scene.objects[o].shape.kind());
            // A shadow ray stopping short of the hit sees nothing nearer.
            let short = scene.occluder(origin, Vec3::ZERO, ray.dir, t * 0.999);
            assert_eq!(short.is_some(), brute(&Ray::new(origin, ray.dir)).is_some_and(|(u, _)| u < t * 0.999 - 1e-9));
        }
    }
    assert!(hits > 1000, "{hits}");
    assert_eq!(kinds.len(), 6, "every primitive type was hit: {kinds:?}");
}

#[test]
fn smooth_normals_interpolate_and_flat_meshes_use_the_face() {
    let mesh = geodesic::displaced_sphere(500);
    let scene = mesh_scene(&mesh, "");
    let ray = Ray::new(Vec3::new(0.05, 0.1, 5.0), Vec3::NEG_Z);
    let hit = scene.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert!(hit.shading_normal != hit.normal && hit.shading_normal.dot(hit.normal) > 0.9);
    let mut flat = mesh.clone();
    flat.normals.clear();
    let scene = mesh_scene(&flat, "");
    let hit = scene.intersect(&ray, 0.0, f64::INFINITY).unwrap();
    assert_eq!(hit.shading_normal, hit.normal);
    assert!(hit.front_face && hit.normal.z > 0.0);
}

#[test]
fn cornell_box_obj_matches_its_golden_image() {
    let Some(path) = common::shared("testdata/obj/cornell-box-mcguire/CornellBox-Original.obj") else { return };
    let mut scene = luxel::scene::load(&path).unwrap();
    scene.render.width = 160;
    scene.render.height = 120;
    scene.render.spp = 4;
    let film = common::render_with(&scene, None);
    let bytes = luxel::film::to_srgb8(&film, &luxel::film::OutputOptions::default());
    let golden_path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/cornell-box-original.png");
    if std::env::var("LUXEL_UPDATE_GOLDEN").is_ok() {
        luxel::film::write_png_rgb8(&golden_path, 160, 120, &bytes).unwrap();
    }
    let golden = image::open(&golden_path).expect("tests/golden/cornell-box-original.png (LUXEL_UPDATE_GOLDEN=1 writes it)").to_rgb8();
    assert_eq!(golden.dimensions(), (160, 120));
    // Tolerance: every channel within 2 of 255 on 99.9 % of pixels, none off by more than 8.
    let diffs: Vec<i32> = golden.as_raw().iter().zip(&bytes).map(|(a, b)| (i32::from(*a) - i32::from(*b)).abs()).collect();
    let over = diffs.chunks(3).filter(|d| d.iter().any(|&x| x > 2)).count();
    assert!(over * 1000 <= 160 * 120, "{over} pixels differ by more than 2");
    assert!(diffs.iter().all(|&d| d <= 8), "max difference {}", diffs.iter().max().unwrap());
}
