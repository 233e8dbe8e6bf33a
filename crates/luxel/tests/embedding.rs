//! What a program embedding the engine needs (the Python package uses all
//! of it): cancelling a render from its progress callback, rendering in the
//! caller's thread pool, images encoded to bytes, and scenes whose files
//! come from memory.

mod common;

use luxel::film::{encode, write_image, ImageFormat, OutputOptions};
use luxel::render::{render, render_for, render_rows, thread_pool, ControlFlow, RenderError, RenderOptions};
use luxel::scene::files::{Disk, InMemory, Recording};
use luxel::scene::{load_with, parse_with, SourceFormat};
use std::sync::atomic::{AtomicU32, Ordering};

fn small() -> luxel::scene::Scene {
    let mut scene = luxel::scene::default_scene();
    scene.render.width = 48;
    scene.render.height = 27;
    scene.render.spp = 2;
    scene
}

#[test]
fn the_progress_callback_cancels_a_render() {
    let scene = small();
    let calls = AtomicU32::new(0);
    let stop = |_: u32, _: u32| {
        calls.fetch_add(1, Ordering::Relaxed);
        ControlFlow::Break(())
    };
    let pool = thread_pool(Some(1)).unwrap();
    let options = RenderOptions { progress: Some(&stop), pool: Some(&pool), ..RenderOptions::default() };
    assert!(matches!(render(&scene, &options), Err(RenderError::Cancelled)));
    // On one thread, no row starts after the callback said stop.
    assert_eq!(calls.load(Ordering::Relaxed), 1);
    assert!(matches!(render_for(&scene, &options, std::time::Duration::from_secs(60)), Err(RenderError::Cancelled)));
    let mut raster = small();
    raster.render.integrator = luxel::scene::IntegratorKind::Raster;
    assert!(matches!(render(&raster, &options), Err(RenderError::Cancelled)));
    // Going on renders the whole image.
    let go = |_: u32, _: u32| ControlFlow::Continue(());
    let done = render(&scene, &RenderOptions { progress: Some(&go), ..RenderOptions::default() }).unwrap().0;
    assert_eq!(done.pixels(), common::render_with(&scene, Some(2)).pixels());
}

#[test]
fn a_callers_pool_renders_the_same_image_and_reports_its_size() {
    let scene = small();
    let pool = thread_pool(Some(1)).unwrap();
    let (film, stats) = render(&scene, &RenderOptions { pool: Some(&pool), threads: Some(7), ..RenderOptions::default() }).unwrap();
    assert_eq!(stats.threads, 1, "the caller's pool, not `threads`, runs the render");
    assert_eq!(film.pixels(), common::render_with(&scene, None).pixels());
}

#[test]
fn encoded_bytes_are_the_files_written() {
    let scene = small();
    let film = common::render_with(&scene, None);
    let dir = std::env::temp_dir().join(format!("luxel-encode-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let options = OutputOptions::default();
    for (name, format) in [("a.png", ImageFormat::Png), ("a.exr", ImageFormat::Exr), ("a.pfm", ImageFormat::Pfm)] {
        let path = dir.join(name);
        write_image(&film, &path, &options).unwrap();
        let bytes = encode(&film, format, &options).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name}");
    }
    let exr = common::read_exr(&dir.join("a.exr"));
    assert_eq!(exr, film.pixels(), "the EXR holds the film's floats");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scene_and_the_files_it_names_load_from_memory() {
    // A model with a material library and textures, and a glTF file with
    // an external buffer and image.
    for model in ["testdata/obj/assimp/spider.obj", "testdata/gltf/khronos/BoxTextured/glTF/BoxTextured.gltf"] {
        let path = common::shared(model).expect("shared testdata");
        let toml = format!("[render]\nwidth = 32\nheight = 24\n[[objects]]\ntype = \"mesh\"\nfile = \"{}\"\n[[lights]]\ntype = \"directional\"\n", path.file_name().unwrap().to_str().unwrap());
        let file = path.parent().unwrap().join("scene.toml").display().to_string();
        let recording = Recording::new(&Disk);
        let from_disk = parse_with(&toml, &file, SourceFormat::Toml, &recording).unwrap_or_else(|e| panic!("{e}"));
        let files = recording.into_files();
        assert!(files.files().len() >= 3, "{model}: the model, and its library or buffer, and a texture: {:?}", files.files().keys().collect::<Vec<_>>());
        assert!(!from_disk.textures.is_empty(), "{model}");
        let from_memory = parse_with(&toml, &file, SourceFormat::Toml, &files).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(common::render_with(&from_memory, None).pixels(), common::render_with(&from_disk, None).pixels(), "{model}");
        // A model file on its own, too.
        let alone = load_with(&path, &files).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(alone.meshes().triangles.len(), from_disk.meshes().triangles.len());
        // Nothing is read from the disk: an empty source finds nothing.
        let e = parse_with(&toml, &file, SourceFormat::Toml, &InMemory::new()).unwrap_err().to_string();
        assert!(e.contains("cannot load the mesh file") && e.contains(":6:"), "{e}");
    }
}

#[test]
fn a_band_of_rows_is_those_rows_of_the_image() {
    for integrator in [luxel::scene::IntegratorKind::Phong, luxel::scene::IntegratorKind::Path] {
        let mut scene = small();
        scene.render.integrator = integrator;
        let whole = common::render_with(&scene, None);
        let w = scene.render.width as usize;
        let mut stitched = Vec::new();
        for band in [0..5, 5..6, 6..27] {
            let (film, stats) = render_rows(&scene, &RenderOptions::default(), band.clone()).unwrap();
            assert_eq!((film.width(), film.height()), (scene.render.width, band.end - band.start));
            assert_eq!(stats.samples, (w as u64) * u64::from(band.end - band.start) * 2);
            stitched.extend_from_slice(film.pixels());
        }
        assert_eq!(stitched, whole.pixels(), "{integrator:?}");
    }
    let scene = small();
    for bad in [3..3, 20..28] {
        assert!(matches!(render_rows(&scene, &RenderOptions::default(), bad), Err(RenderError::Rows(_))));
    }
    let mut raster = small();
    raster.render.integrator = luxel::scene::IntegratorKind::Raster;
    let e = render_rows(&raster, &RenderOptions::default(), 0..4).unwrap_err().to_string();
    assert!(e.contains("whole frames"), "{e}");
}
