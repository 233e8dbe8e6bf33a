//! The importers on the real files in ../shared/testdata: every model file
//! loads or is refused with an error naming the file and the problem —
//! none panics or hangs — and the well-known ones load with the right
//! contents.

mod common;

use luxel::lights::LightKind;
use luxel::scene::import::{self, Model};
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<_> = entries.map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, out);
        } else if import::is_model_file(&p) {
            out.push(p);
        }
    }
}

fn load(rel: &str) -> Result<Model, import::ImportError> {
    import::load(&common::shared(rel).expect("shared testdata"))
}

fn triangles(m: &Model) -> usize {
    m.parts.iter().map(|p| p.mesh.triangles.len()).sum()
}

#[test]
fn every_file_in_the_corpora_loads_or_is_refused_cleanly() {
    let Some(root) = common::shared("testdata") else { return };
    let mut all = Vec::new();
    files(&root.join("obj"), &mut all);
    files(&root.join("gltf"), &mut all);
    assert!(all.len() > 100, "found {} model files", all.len());
    let (mut ok, mut refused) = (0, 0);
    for path in &all {
        let start = std::time::Instant::now();
        match import::load(path) {
            Ok(m) => {
                ok += 1;
                for p in &m.parts {
                    p.mesh.validate().unwrap();
                }
            }
            Err(e) => {
                refused += 1;
                assert_eq!(e.file, path.display().to_string(), "the error names the file");
                assert!(!e.message.is_empty());
            }
        }
        assert!(start.elapsed().as_secs_f64() < 20.0, "{} took {:?}", path.display(), start.elapsed());
    }
    eprintln!("{ok} loaded, {refused} refused of {}", all.len());
    assert!(ok > 30 && refused > 20, "{ok} loaded, {refused} refused");
}

#[test]
fn broken_files_are_refused_with_the_reason() {
    for (rel, want) in [
        ("testdata/obj/tinyobjloader/models/issue-140-zero-face-idx.obj", "index 0 is invalid"),
        ("testdata/obj/tinyobjloader/models/test-nan.obj", "not a finite number"),
        ("testdata/gltf/invalid/assimp/IndexOutOfRange/IndexOutOfRange.gltf", "out of range"),
        ("testdata/gltf/invalid/assimp/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "not a valid glTF file"),
        ("testdata/gltf/invalid/assimp/MissingBin/BoxTextured.gltf", "cannot read"),
        ("testdata/gltf/invalid/assimp/RecursiveNodes/RecursiveNodes.gltf", ""),
    ] {
        let Some(path) = common::shared(rel) else { return };
        let e = import::load(&path).expect_err(rel);
        assert!(e.message.contains(want), "{rel}: {e}");
    }
    let Some(dir) = common::shared("testdata/obj/tinyobjloader/models") else { return };
    let mut relative = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.file_name().unwrap().to_string_lossy().starts_with("invalid-relative") {
            assert!(import::load(&p).unwrap_err().message.contains("out of range"), "{}", p.display());
            relative += 1;
        }
    }
    assert!(relative > 0);
}

#[test]
fn known_models_load_with_their_contents() {
    let Ok(m) = load("testdata/gltf/khronos/Box/glTF/Box.gltf") else { panic!("Box.gltf") };
    assert_eq!(triangles(&m), 12);
    assert_eq!(m.materials.len(), 1);
    assert!((m.materials[0].diffuse.x - 0.8).abs() < 1e-6 && m.materials[0].diffuse.y == 0.0);
    // The same box in all three containers.
    for rel in ["testdata/gltf/khronos/Box/glTF-Binary/Box.glb", "testdata/gltf/khronos/Box/glTF-Embedded/Box.gltf"] {
        let other = load(rel).unwrap();
        assert_eq!(other.parts[0].mesh.positions, m.parts[0].mesh.positions, "{rel}");
    }
    let cornell = load("testdata/obj/cornell-box-mcguire/CornellBox-Original.obj").unwrap();
    assert!(cornell.parts.len() >= 6 && triangles(&cornell) > 30, "{} parts", cornell.parts.len());
    let light = cornell.materials.iter().find(|m| m.name == "light").expect("the light material");
    assert!(light.emission.x > 10.0, "Ke of the light: {}", light.emission);
    let red = cornell.materials.iter().find(|m| m.name == "rightWall" || m.name == "leftWall").unwrap();
    assert!(red.diffuse != red.ambient || red.diffuse.max_element() > 0.0);
    let bunny = load("testdata/obj/meshes/stanford-bunny.obj").unwrap();
    assert!(triangles(&bunny) > 60_000, "{}", triangles(&bunny));
    // UTF-16 and missing line ending.
    for rel in ["testdata/obj/assimp/box_UTF16BE.obj", "testdata/obj/assimp/box_without_lineending.obj"] {
        let m = load(rel).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert!(triangles(&m) >= 12, "{rel}: {}", triangles(&m));
    }
}

#[test]
fn missing_mtl_gives_default_material_and_a_warning() {
    // Its mtllib line is commented out: every usemtl names an undefined material.
    let m = load("testdata/obj/tinyobjloader/models/missing_material_file.obj").unwrap();
    assert!(m.warnings.iter().any(|w| w.contains("material \"white\" is not defined in any MTL file")), "{:?}", m.warnings);
    assert!(m.parts.iter().all(|p| p.material.is_none()));
    // Two of three libraries are missing: warnings name them, the third is read.
    let m = load("testdata/obj/tinyobjloader/models/mtllib-multiple-files-issue-112.obj").unwrap();
    for missing in ["invalid-file-aaa.mtl", "invalid-file-bbb.mtl"] {
        assert!(m.warnings.iter().any(|w| w.contains("cannot read material library") && w.contains(missing)), "{:?}", m.warnings);
    }
    assert!(!m.materials.is_empty());
}

#[test]
fn gltf_lights_map_units_position_and_cone() {
    let m = load("testdata/gltf/lights/atteneder/Spot/LightsSpot.gltf").unwrap();
    assert_eq!(m.lights.len(), 3);
    let text = std::fs::read_to_string(common::shared("testdata/gltf/lights/atteneder/Spot/LightsSpot.gltf").unwrap()).unwrap();
    // Read the file's own numbers to compare against.
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let lights = &json["extensions"]["KHR_lights_punctual"]["lights"];
    for (i, l) in m.lights.iter().enumerate() {
        let src = &lights[i];
        let cd = src["intensity"].as_f64().unwrap();
        assert!((l.intensity - cd / 683.0).abs() < 1e-9, "candela → W/sr at 683 lm/W");
        let LightKind::Spot(s) = &l.kind else { panic!("spot") };
        let outer = src["spot"]["outerConeAngle"].as_f64().unwrap_or(std::f64::consts::FRAC_PI_4);
        let inner = src["spot"]["innerConeAngle"].as_f64().unwrap_or(0.0);
        assert!((s.outer_angle - outer).abs() < 1e-6 && (s.inner_angle - inner).abs() < 1e-6);
        assert_eq!(s.cone, luxel::lights::ConeCurve::Gltf);
        assert_eq!(s.falloff.range, src["range"].as_f64());
        // Spots in that file shine straight down from y = 5.
        assert!((s.direction.y + 1.0).abs() < 1e-6 && (s.position.y - 5.0).abs() < 1e-5, "{:?} {:?}", s.direction, s.position);
    }
    let d = load("testdata/gltf/lights/atteneder/Directional/LightsDirectional.gltf").unwrap();
    assert!(d.lights.iter().all(|l| matches!(l.kind, LightKind::Directional(_))) && !d.lights.is_empty());
}

#[test]
fn emissive_textures_are_not_flattened_into_white() {
    // DamagedHelmet's and the lamp's emissiveFactor multiplies an
    // emissiveTexture that is mostly black: without the texture the whole
    // surface would glow white. Luxel leaves that emission out and says so.
    for rel in ["testdata/gltf/khronos/DamagedHelmet/glTF-Binary/DamagedHelmet.glb", "testdata/gltf/khronos/LightsPunctualLamp/glTF/LightsPunctualLamp.gltf"] {
        let m = load(rel).unwrap();
        assert!(m.warnings.iter().any(|w| w.contains("emissiveTexture")), "{rel}: {:?}", m.warnings);
        for w in m.warnings.iter().filter(|w| w.contains("emissiveTexture")) {
            let name = w.split('"').nth(1).expect("the material's name");
            let mat = m.materials.iter().find(|mat| mat.name == name).expect("the material warned of");
            assert_eq!(mat.emission, luxel::color::Color::ZERO, "{rel}: {name} still glows");
        }
    }
}
