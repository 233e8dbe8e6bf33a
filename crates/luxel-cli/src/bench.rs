//! `luxel bench`: rays per second of the BVH, a reproducible test mesh, and
//! samples per second of whole renders.

use crate::overrides::Overrides;
use crate::render::{check_folder, threads};
use crate::{load_scene, Failure};
use clap::{Args, Subcommand};
use luxel::bench;
use luxel::film::write_atomically;
use luxel::geometry::geodesic;
use luxel::render::{render, RenderOptions};
use luxel::scene::import;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    what: BenchCommand,
}

#[derive(Subcommand)]
enum BenchCommand {
    /// BVH build time, memory per triangle, and closest/any-hit Mrays/s on
    /// 1920×1080 primary rays and 2,000,000 incoherent rays.
    Rays {
        /// A model file (.obj, .ply, .gltf, .glb).
        mesh: PathBuf,
        /// Threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Number of incoherent rays.
        #[arg(long, default_value_t = 2_000_000)]
        incoherent: usize,
        /// How rays reach the engine: `single` (one a query), `8` (packets
        /// of eight consecutive rays) or `stream` (1,024 a call).
        #[arg(long, default_value = "single", value_parser = ["single", "8", "stream"])]
        width: String,
        /// The layout traced: `bvh8` (the ray engine) or `bvh4-f64` (the
        /// 4-wide, one-triangle-at-a-time `f64` BVH it replaced, the reference).
        #[arg(long, default_value = "bvh8", value_parser = ["bvh8", "bvh4-f64"])]
        layout: String,
        /// Also write both ray sets to this file (for tools/embree-bench:
        /// "LUXRAYS1", the two counts as u64, then each ray's origin and
        /// direction as six little-endian f32).
        #[arg(long)]
        save_rays: Option<PathBuf>,
    },
    /// Write a benchmark mesh: a displaced geodesic sphere of about N
    /// triangles, or with --uv-sphere the UV sphere of ../shared/reference/gl.
    Mesh {
        /// About how many triangles (exactly 20·f² for the nearest f).
        #[arg(long, required_unless_present = "uv_sphere")]
        triangles: Option<usize>,
        /// The unit UV sphere with this many stacks (and twice as many slices).
        #[arg(long, conflicts_with = "triangles")]
        uv_sphere: Option<u32>,
        /// Output PLY file.
        #[arg(short, long, default_value = "mesh.ply")]
        output: PathBuf,
    },
    /// Frames per second of the lecture's GLSL shader through the
    /// OpenGL-exact rasteriser (vertex stage, rasterisation, shading and the
    /// resolve into RGBA8; no file writing), the camera of ../shared/reference/gl
    /// scaled to the mesh.
    Raster {
        /// A model file (.obj, .ply, .gltf, .glb).
        mesh: PathBuf,
        /// Resolution, WIDTHxHEIGHT.
        #[arg(long, default_value = "1920x1080", value_parser = parse_res)]
        res: (u32, u32),
        /// Frames to time.
        #[arg(long, default_value_t = 20)]
        frames: u32,
        /// Timed runs of `--frames` each: the best is reported, with the
        /// median (on a shared machine, the best of a few is the steadiest
        /// figure).
        #[arg(long, default_value_t = 1)]
        runs: u32,
        /// Threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Use the portable build of the tile loop even where the processor
        /// has AVX2 (same frames, to compare speeds).
        #[arg(long)]
        portable: bool,
    },
    /// Samples per second of a whole render.
    Render {
        /// Scene or model file; the built-in scene when omitted.
        scene: Option<PathBuf>,
        #[command(flatten)]
        overrides: Overrides,
        /// A reference image of the same scene (linear EXR, same size): report
        /// the render's mean squared error and means against it.
        #[arg(long, value_name = "EXR")]
        reference: Option<PathBuf>,
        /// Render progressively for this long (e.g. 5s) instead of a fixed
        /// sample count: with --reference, the error at equal time.
        #[arg(long, value_parser = crate::render::parse_duration)]
        time: Option<std::time::Duration>,
        /// Run the portable build of the ray engine and the lane loops even
        /// where the processor has AVX2 or AVX-512 (to compare speeds; the
        /// image is the same): paths are then traced one sample at a time,
        /// as on processors without AVX2. (The sampler's lanes keep the
        /// processor's best build.)
        #[arg(long)]
        portable: bool,
        /// Trace the path integrator with the wavefront driver (each row's
        /// paths together, their rays as streams) where the packets do not
        /// take the scene: the same image, to compare speeds.
        #[arg(long)]
        wavefront: bool,
    },
}

pub fn run(args: &BenchArgs) -> Result<(), Failure> {
    match &args.what {
        BenchCommand::Mesh { triangles, uv_sphere, output } => {
            if !output.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply")) {
                return Err(Failure::Input(format!("error: {}: the benchmark mesh is written as .ply", output.display())));
            }
            let mesh = match (triangles, uv_sphere) {
                (_, Some(s)) if !(2..=10_000).contains(s) => return Err(Failure::Input(format!("error: --uv-sphere must be between 2 and 10000 stacks, got {s}"))),
                (_, Some(s)) => luxel::geometry::uv_sphere::uv_sphere(*s),
                (Some(t), None) if *t == 0 || *t > 200_000_000 => return Err(Failure::Input(format!("error: --triangles must be between 1 and 200000000, got {t}"))),
                (Some(t), None) => geodesic::displaced_sphere(*t),
                (None, None) => return Err(Failure::Input("error: give --triangles N or --uv-sphere STACKS".into())),
            };
            check_folder(output)?;
            let bytes = import::ply::to_binary(&mesh);
            write_atomically(output, |tmp| std::fs::write(tmp, &bytes).map_err(|e| e.to_string())).map_err(|e| Failure::Run(e.to_string()))?;
            errln!("{}: {} triangles, {} vertices → {}", mesh.name, mesh.triangles.len(), mesh.positions.len(), output.display());
            Ok(())
        }
        BenchCommand::Rays { mesh, threads, incoherent, width, layout, save_rays } => rays(mesh, *threads, *incoherent, width, layout, save_rays.as_deref()),
        BenchCommand::Raster { mesh, res, frames, runs, threads, portable } => raster(mesh, *res, (*frames, *runs), *threads, luxel::simd::Build::chosen(*portable)),
        BenchCommand::Render { scene, overrides, reference, time, portable, wavefront } => {
            let mut scene = load_scene(scene.as_deref())?;
            overrides.apply(&mut scene)?;
            if *portable {
                scene.set_ray_engine_build(luxel::simd::Build::PORTABLE);
            }
            let reference = match reference {
                Some(path) => {
                    let image = luxel::textures::ImageTexture::load(path, false, luxel::textures::Wrap::Clamp).map_err(|e| Failure::Input(format!("error: {}: {e}", path.display())))?;
                    luxel::film::check_size((scene.render.width, scene.render.height), (image.width, image.height)).map_err(|e| Failure::Input(format!("error: {}: {e} (--width/--height)", path.display())))?;
                    Some((path, image))
                }
                None => None,
            };
            let options = RenderOptions { threads: overrides.threads, portable: *portable, wavefront: *wavefront, ..RenderOptions::default() };
            let (film, stats) = match time {
                Some(budget) => {
                    let p = luxel::render::render_for(&scene, &options, *budget).map_err(|e| Failure::Run(e.to_string()))?;
                    scene.render.spp = p.spp;
                    (p.film, p.stats)
                }
                None => render(&scene, &options).map_err(|e| Failure::Run(e.to_string()))?,
            };
            if scene.render.integrator == luxel::scene::IntegratorKind::Raster {
                outln!("{}: {}×{} rasterised in {:.4} s ({:.1} frames/s) on {}", scene.source, scene.render.width, scene.render.height, stats.seconds, 1.0 / stats.seconds, threads(stats.threads));
            } else {
                // How the path integrator traced: in packets (and which build) or one sample at a time.
                let engine = if scene.accel().simd().avx2() { "ray engine: AVX2" } else { "ray engine: portable" };
                let how = match scene.render.integrator {
                    luxel::scene::IntegratorKind::Path => match luxel::render::packets_for(&scene, options.build()) {
                        Some(p) => format!(", in packets ({})", p.build_name()),
                        None if options.wavefront => format!(", by the wavefront driver ({} paths a wave; {engine})", luxel::integrators::wavefront::WAVE),
                        None => format!(", one sample at a time ({engine})"),
                    },
                    _ => String::new(),
                };
                outln!(
                    "{}: {}×{} at {} spp in {:.3} s: {:.3} M samples/s, {:.2} Mrays/s on {}{how}",
                    scene.source,
                    scene.render.width,
                    scene.render.height,
                    scene.render.spp,
                    stats.seconds,
                    stats.samples as f64 / stats.seconds / 1e6,
                    stats.mrays_per_second(),
                    threads(stats.threads)
                );
            }
            let st = stats.rays.stages;
            if st.extend_ns + st.shade_ns + st.shadow_ns > 0 {
                // The wavefront's stages, as shares of all threads' time.
                let all = stats.seconds * stats.threads as f64 * 1e9;
                let share = |ns: u64| 100.0 * ns as f64 / all;
                let other = 100.0 - share(st.extend_ns) - share(st.shade_ns) - share(st.shadow_ns);
                outln!("stages: extend {:.0} %, shade {:.0} %, shadow {:.0} %, other {:.0} % of {:.3} thread-seconds", share(st.extend_ns), share(st.shade_ns), share(st.shadow_ns), other.max(0.0), all / 1e9);
            }
            if let Some((path, image)) = reference {
                let c = luxel::film::compare(&film, image.texels(), image.width, image.height).map_err(|e| Failure::Input(format!("error: {}: {e}", path.display())))?;
                let rel = c.relative_mean_error();
                outln!(
                    "against {}: MSE {:.3e}; mean RGB ({:.5}, {:.5}, {:.5}) vs ({:.5}, {:.5}, {:.5}), {:+.2} %, {:+.2} %, {:+.2} %",
                    path.display(),
                    c.mse,
                    c.mean[0],
                    c.mean[1],
                    c.mean[2],
                    c.reference_mean[0],
                    c.reference_mean[1],
                    c.reference_mean[2],
                    100.0 * rel[0],
                    100.0 * rel[1],
                    100.0 * rel[2]
                );
            }
            Ok(())
        }
    }
}

fn rays(path: &std::path::Path, threads: Option<usize>, incoherent: usize, width: &str, layout: &str, save_rays: Option<&std::path::Path>) -> Result<(), Failure> {
    if threads == Some(0) {
        return Err(Failure::Input("error: --threads must be at least 1".into()));
    }
    if layout == "bvh4-f64" && width != "single" {
        return Err(Failure::Input(format!("error: --width {width} needs --layout bvh8: the reference layout traces single rays only")));
    }
    let load_start = Instant::now();
    let model = import::load(path).map_err(|e| Failure::Input(e.to_string()))?;
    let load_seconds = load_start.elapsed().as_secs_f64();
    let pool = luxel::render::thread_pool(threads).map_err(|e| Failure::Run(e.to_string()))?;
    let n = pool.current_num_threads();
    pool.install(|| -> Result<(), Failure> {
        let build_start = Instant::now();
        let scene = luxel::scene::scene_from_model(model, &path.display().to_string());
        let build = build_start.elapsed().as_secs_f64();
        let tris = scene.meshes().triangles.len().max(1);
        let accel = scene.accel();
        let mesh_bytes = scene.meshes().bytes() as f64 / tris as f64;
        let primary = bench::primary_rays(&scene, 1920, 1080);
        let random = bench::incoherent_rays(&scene, incoherent, 1);
        if let Some(file) = save_rays {
            let mut bytes = b"LUXRAYS1".to_vec();
            for set in [&primary, &random] {
                bytes.extend((set.len() as u64).to_le_bytes());
            }
            for r in primary.iter().chain(&random) {
                for v in [r.origin.x, r.origin.y, r.origin.z, r.dir.x, r.dir.y, r.dir.z] {
                    bytes.extend((v as f32).to_le_bytes());
                }
            }
            write_atomically(file, |tmp| std::fs::write(tmp, &bytes).map_err(|e| e.to_string())).map_err(|e| Failure::Run(format!("error: {e}")))?;
        }
        let per = |t: &bench::Throughput| format!("{:6.2} Mrays/s ({:.2}/thread)", t.mrays(), t.mrays() / n as f64);
        if layout == "bvh4-f64" {
            let start = Instant::now();
            let reference = bench::Reference::new(&scene);
            let build = start.elapsed().as_secs_f64();
            outln!("mesh: {} ({tris} triangles), loaded in {load_seconds:.3} s", path.display());
            outln!("BVH build: {build:.3} s on {} (the reference layout alone)", crate::render::threads(n));
            outln!("layout: bvh4-f64 (4-wide f32 boxes, each triangle tested alone in f64; the reference), single rays");
            outln!("memory: {:.1} bytes/triangle (mesh {mesh_bytes:.1} + BVH {:.1})", mesh_bytes + reference.bytes() as f64 / tris as f64, reference.bytes() as f64 / tris as f64);
            for (name, set) in [("primary 1920×1080", &primary), ("incoherent", &random)] {
                let (c, a) = (reference.closest(&scene, set), reference.any(&scene, set));
                outln!("{name:>18}: closest-hit {}, any-hit {}; {} rays, {:.1}% hit", per(&c), per(&a), c.rays, 100.0 * c.hits as f64 / c.rays.max(1) as f64);
            }
            return Ok(());
        }
        let w = match width {
            "8" => bench::Width::Packet,
            "stream" => bench::Width::Stream,
            _ => bench::Width::Single,
        };
        outln!("mesh: {} ({} triangles, {} 8-wide nodes, {} four-triangle leaf blocks), loaded in {load_seconds:.3} s", path.display(), tris, accel.node_count(), accel.block_count());
        outln!("BVH build: {build:.3} s on {}", crate::render::threads(n));
        // A refit to the mesh with every corner moved (by up to 1 % of the
        // mesh's size, smoothly): the same tree, its boxes and blocks made again.
        let mut moved = scene.meshes().clone();
        let size = accel.bounds().max.iter().zip(accel.bounds().min).map(|(hi, lo)| hi - lo).fold(0.0f32, f32::max);
        for p in &mut moved.positions {
            *p = [p[0] + 0.01 * size * (p[1] / size * 6.0).sin(), p[1], p[2] + 0.01 * size * (p[0] / size * 6.0).cos()];
        }
        let mut refitted = accel.clone();
        let refit_start = Instant::now();
        let refit = refitted.refit(&moved, &[]);
        outln!("BVH refit: {:.3} s on {} (every corner moved; boxes and leaf blocks made again{})", refit_start.elapsed().as_secs_f64(), crate::render::threads(n), if refit { "" } else { "; refused: a new build is needed" });
        drop((moved, refitted));
        let (visits, tests, fill) = accel.expected_work();
        outln!("layout: bvh8 (8-wide nodes of byte-quantised boxes, {fill:.2} children a node; leaves of four f32 triangles sharing their corners; SAH: {visits:.1} node visits and {tests:.1} leaf tests a ray), {} rays a query", match w { bench::Width::Single => "single", bench::Width::Packet => "packets of 8", bench::Width::Stream => "streams of 1,024" });
        outln!("memory: {:.1} bytes/triangle (mesh {mesh_bytes:.1} + BVH {:.1})", mesh_bytes + accel.bytes() as f64 / tris as f64, accel.bytes() as f64 / tris as f64);
        for (name, set) in [("primary 1920×1080", &primary), ("incoherent", &random)] {
            let (c, a) = (bench::closest(&scene, set, w), bench::any(&scene, set, w));
            let h = bench::hit_records(&scene, set);
            outln!("{name:>18}: closest-hit {}, any-hit {}, with hit records {}; {} rays, {:.1}% hit", per(&c), per(&a), per(&h), c.rays, 100.0 * c.hits as f64 / c.rays.max(1) as f64);
        }
        Ok(())
    })
}

fn parse_res(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("`{s}` is not WIDTHxHEIGHT, e.g. 1920x1080"))?;
    let n = |v: &str| v.parse::<u32>().ok().filter(|&x| (1..=16384).contains(&x)).ok_or_else(|| format!("`{v}` is not a size from 1 to 16384"));
    Ok((n(w)?, n(h)?))
}

fn raster(path: &std::path::Path, (w, h): (u32, u32), (frames, runs): (u32, u32), threads: Option<usize>, build: luxel::simd::Build) -> Result<(), Failure> {
    use luxel::raster::gl_exact::{look_at, mul, perspective, Frame, GlExact, LectureLight, LectureMaterial};
    if threads == Some(0) || frames == 0 || runs == 0 {
        return Err(Failure::Input("error: --threads, --frames and --runs must be at least 1".into()));
    }
    let model = import::load(path).map_err(|e| Failure::Input(e.to_string()))?;
    let (mut positions, mut normals, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    for part in &model.parts {
        let base = positions.len() as u32;
        positions.extend_from_slice(&part.mesh.positions);
        if part.mesh.normals.len() == part.mesh.positions.len() {
            normals.extend_from_slice(&part.mesh.normals);
        } else {
            // No vertex normals: area-weighted ones.
            let mut acc = vec![[0f32; 3]; part.mesh.positions.len()];
            for t in &part.mesh.triangles {
                let p = t.map(|i| part.mesh.positions[i as usize]);
                let (u, v) = ([p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]], [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]]);
                let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
                for &i in t {
                    for k in 0..3 {
                        acc[i as usize][k] += n[k];
                    }
                }
            }
            normals.extend(acc);
        }
        indices.extend(part.mesh.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let b = positions.iter().fold(luxel::geometry::Aabb::EMPTY, |b, p| b.with_point(*p));
    let c = b.centroid();
    let r = positions.iter().map(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt()).fold(1e-6f32, f32::max);
    // The reference frame's set-up (unit sphere, eye (2, 1.5, 1.5), light (−1, 4, 4)), scaled.
    let eye = [c[0] + 2.0 * r, c[1] + 1.5 * r, c[2] + 1.5 * r];
    let light = [c[0] - r, c[1] + 4.0 * r, c[2] + 4.0 * r];
    let v = look_at(eye, c, [0.0, 1.0, 0.0]);
    let p = perspective(45.0, w as f32 / h as f32, 0.1 * r, 100.0 * r);
    let m = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
    let lights = [LectureLight::Point { position: light, color: [1.0; 3] }];
    let frame = Frame { positions: &positions, normals: &normals, indices: &indices, m, v, mvp: mul(&p, &v), lights: &lights, materials: &[LectureMaterial::LECTURE], triangle_material: &[], width: w, height: h, build };
    let pool = luxel::render::thread_pool(threads).map_err(|e| Failure::Run(e.to_string()))?;
    let (mut rates, covered) = pool.install(|| {
        let mut pipeline = GlExact::new();
        let mut image = vec![[0u8; 4]; w as usize * h as usize];
        pipeline.draw(&frame, &mut image);
        let covered = image.iter().filter(|p| p[3] > 0).count();
        let rates: Vec<f64> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..frames {
                    pipeline.draw(&frame, &mut image);
                    std::hint::black_box(&image);
                }
                f64::from(frames) / start.elapsed().as_secs_f64()
            })
            .collect();
        (rates, covered)
    });
    rates.sort_by(f64::total_cmp);
    let fps = rates[rates.len() - 1];
    let median = if rates.len() % 2 == 1 { rates[rates.len() / 2] } else { 0.5 * (rates[rates.len() / 2 - 1] + rates[rates.len() / 2]) };
    outln!(
        "{}: {} triangles at {w}×{h}: {fps:.1} frames/s ({:.2} ms/frame, {:.1} M triangles/s) on {}{}; {covered} pixels covered{}",
        path.display(),
        indices.len(),
        1000.0 / fps,
        fps * indices.len() as f64 / 1e6,
        crate::render::threads(pool.current_num_threads()),
        if build.avx2() { ", AVX2" } else { ", portable build" },
        if runs > 1 { format!("; the best of {runs} runs of {frames} frames (median {median:.1} frames/s)") } else { String::new() }
    );
    Ok(())
}
