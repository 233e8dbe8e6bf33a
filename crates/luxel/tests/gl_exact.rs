//! The lecture's shader through Luxel's OpenGL-exact rasteriser against the
//! frames llvmpipe rendered (../shared/reference/gl): zero coverage
//! mismatches, float output within 1e-4, 8-bit output identical but for at
//! most 0.01 % of values off by one.

mod common;

use luxel::raster::gl_exact::{render, Frame, LectureLight, LectureMaterial, Mat4f};

fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}

fn matrix(v: &serde_json::Value) -> Mat4f {
    std::array::from_fn(|r| std::array::from_fn(|c| v[r][c].as_f64().unwrap() as f32))
}

fn check(frame: &str, mesh: &str) {
    let Some(dir) = common::shared("reference/gl") else { return };
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{frame}.json"))).unwrap()).unwrap();
    let read = |suffix: &str| std::fs::read(dir.join(format!("{mesh}.{suffix}"))).unwrap();
    let pos: Vec<[f32; 3]> = f32s(&read("pos.f32le.bin")).chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let nrm: Vec<[f32; 3]> = f32s(&read("nrm.f32le.bin")).chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let idx: Vec<[u32; 3]> = read("idx.u32le.bin").chunks_exact(12).map(|c| std::array::from_fn(|k| u32::from_le_bytes([c[4 * k], c[4 * k + 1], c[4 * k + 2], c[4 * k + 3]]))).collect();
    let m = &json["matrices_float32"];
    let light = &json["light_position_world_float32"];
    let (w, h) = (json["width"].as_u64().unwrap() as u32, json["height"].as_u64().unwrap() as u32);
    let got = render(&Frame {
        positions: &pos,
        normals: &nrm,
        indices: &idx,
        m: matrix(&m["M"]),
        v: matrix(&m["V"]),
        mvp: matrix(&m["MVP"]),
        lights: &[LectureLight::Point { position: std::array::from_fn(|k| light[k].as_f64().unwrap() as f32), color: [1.0; 3] }],
        materials: &[LectureMaterial::LECTURE],
        triangle_material: &[],
        width: w,
        height: h,
        build: luxel::simd::Build::best(),
    });
    let want: Vec<f32> = f32s(&std::fs::read(dir.join(format!("{frame}.rgba.f32le.bin"))).unwrap());
    let (mut coverage_mismatch, mut worst, mut off_by_one, mut off_more, mut covered) = (0, 0f32, 0, 0, 0);
    let q = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round_ties_even() as i32;
    for (i, g) in got.iter().enumerate() {
        let r = &want[4 * i..4 * i + 4];
        if (g[3] > 0.0) != (r[3] > 0.0) {
            coverage_mismatch += 1;
            continue;
        }
        if r[3] == 0.0 {
            continue;
        }
        covered += 1;
        for c in 0..3 {
            worst = worst.max((g[c] - r[c]).abs());
            match (q(g[c]) - q(r[c])).abs() {
                0 => {}
                1 => off_by_one += 1,
                _ => off_more += 1,
            }
        }
    }
    assert!(covered > 10_000, "{covered}");
    assert_eq!(coverage_mismatch, 0, "{frame}: coverage differs from llvmpipe's on {coverage_mismatch} pixels");
    assert!(worst < 1e-4, "{frame}: float output differs by up to {worst}");
    assert_eq!(off_more, 0, "{frame}: 8-bit values off by more than one");
    assert!(off_by_one as f64 <= 1e-4 * (w * h * 3) as f64, "{frame}: {off_by_one} 8-bit values off by one");
}

#[test]
fn matches_llvmpipe_on_960_triangles() {
    check("phong_uv960_512x512", "mesh_uv_S16_L32");
}

#[test]
fn matches_llvmpipe_on_9800_triangles() {
    check("phong_uv9800_512x512", "mesh_uv_S50_L100");
}

#[test]
fn uv_sphere_recipe_reproduces_the_shared_buffers_bit_for_bit() {
    let Some(dir) = common::shared("reference/gl") else { return };
    for (stacks, name) in [(16, "mesh_uv_S16_L32"), (50, "mesh_uv_S50_L100")] {
        let mesh = luxel::geometry::uv_sphere::uv_sphere(stacks);
        let pos: Vec<u8> = mesh.positions.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        let idx: Vec<u8> = mesh.triangles.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
        assert!(pos == std::fs::read(dir.join(format!("{name}.pos.f32le.bin"))).unwrap(), "{name}: positions differ");
        assert!(pos == std::fs::read(dir.join(format!("{name}.nrm.f32le.bin"))).unwrap(), "{name}: normals differ");
        assert!(idx == std::fs::read(dir.join(format!("{name}.idx.u32le.bin"))).unwrap(), "{name}: indices differ");
    }
}

#[test]
fn frames_do_not_depend_on_threads_and_helpers_match_the_shared_matrices() {
    let Some(dir) = common::shared("reference/gl") else { return };
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("phong_uv960_512x512.json")).unwrap()).unwrap();
    // look_at and perspective give the matrices the reference used.
    let v = luxel::raster::gl_exact::look_at([2.0, 1.5, 1.5], [0.0; 3], [0.0, 1.0, 0.0]);
    let p = luxel::raster::gl_exact::perspective(45.0, 1.0, 0.1, 100.0);
    let (vr, pr) = (matrix(&json["matrices_float32"]["V"]), matrix(&json["matrices_float32"]["P"]));
    for r in 0..4 {
        for c in 0..4 {
            assert!((v[r][c] - vr[r][c]).abs() < 1e-6 && (p[r][c] - pr[r][c]).abs() < 1e-6, "V or P differs at [{r}][{c}]");
        }
    }
    let mesh = luxel::geometry::uv_sphere::uv_sphere(16);
    let frame = Frame {
        positions: &mesh.positions,
        normals: &mesh.normals,
        indices: &mesh.triangles,
        m: matrix(&json["matrices_float32"]["M"]),
        v: vr,
        mvp: matrix(&json["matrices_float32"]["MVP"]),
        lights: &[LectureLight::Point { position: [-1.0, 4.0, 4.0], color: [1.0; 3] }],
        materials: &[LectureMaterial::LECTURE],
        triangle_material: &[],
        width: 200,
        height: 120,
        build: luxel::simd::Build::best(),
    };
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| render(&frame));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| render(&frame));
    assert!(one == two);
}

#[test]
fn the_portable_build_draws_what_the_simd_build_does() {
    // 960 triangles (groups shaded triangle by triangle, or, where the
    // processor has AVX2, groups of two or three triangles by the AVX2
    // shader) and 9,800 at a small size (groups of many triangles, gathered
    // lane by lane).
    let v = luxel::raster::gl_exact::look_at([2.0, 1.5, 1.5], [0.0; 3], [0.0, 1.0, 0.0]);
    let p = luxel::raster::gl_exact::perspective(45.0, 1.6, 0.1, 100.0);
    for stacks in [16, 50] {
        let mesh = luxel::geometry::uv_sphere::uv_sphere(stacks);
        let frame = Frame {
            positions: &mesh.positions,
            normals: &mesh.normals,
            indices: &mesh.triangles,
            m: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]],
            v,
            mvp: luxel::raster::gl_exact::mul(&p, &v),
            lights: &[LectureLight::Point { position: [-1.0, 4.0, 4.0], color: [1.0; 3] }],
            materials: &[LectureMaterial::LECTURE],
            triangle_material: &[],
            width: 160,
            height: 100,
            build: luxel::simd::Build::best(),
        };
        let simd = render(&frame);
        let portable = render(&Frame { build: luxel::simd::Build::PORTABLE, ..frame });
        assert!(simd.iter().filter(|c| c[3] > 0.0).count() > 3000);
        let differ = simd.iter().zip(&portable).filter(|(a, b)| a.map(f32::to_bits) != b.map(f32::to_bits)).count();
        assert_eq!(differ, 0, "{stacks} stacks: {differ} pixels differ between the builds");
    }
}
