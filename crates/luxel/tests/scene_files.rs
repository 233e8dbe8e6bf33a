//! Every example scene and every scene snippet in the documentation parses:
//! the docs cannot drift from the reader.

mod common;

use luxel::scene::{load, parse, SourceFormat};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn example_scenes_load() {
    let mut n = 0;
    for entry in std::fs::read_dir(repo().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml" || e == "json") {
            load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 1);
}

#[test]
fn builtin_scene_is_the_lecture_picture() {
    let scene = luxel::scene::default_scene();
    let shininess: Vec<f64> = scene.objects.iter().filter(|o| o.shape.kind() == "sphere").map(|o| scene.materials[o.material].shininess).collect();
    assert_eq!(shininess, vec![2.0, 16.0, 64.0]);
    let kinds: Vec<&str> = scene.lights.iter().map(|l| l.kind_name()).collect();
    assert_eq!(kinds, vec!["ambient", "directional", "point", "spot"]);
    assert!(scene.lights.iter().all(|l| l.shadows));
    for o in scene.objects.iter().filter(|o| o.shape.kind() == "sphere") {
        let m = &scene.materials[o.material];
        assert_eq!((m.ambient.x, m.diffuse.to_array(), m.specular.x), (0.2, [0.0, 1.0, 1.0], 0.7));
    }
}

/// The fenced blocks of one language in a Markdown file.
fn blocks(markdown: &str, lang: &str) -> Vec<String> {
    let fence = format!("```{lang}\n");
    let mut out = Vec::new();
    let mut rest = markdown;
    while let Some(start) = rest.find(&fence) {
        let body = &rest[start + fence.len()..];
        let end = body.find("```").unwrap();
        out.push(body[..end].to_string());
        rest = &body[end..];
    }
    out
}

#[test]
fn documented_snippets_parse() {
    for doc in ["docs/scene-format.md", "README.md"] {
        let text = std::fs::read_to_string(repo().join(doc)).unwrap();
        let (toml, json) = (blocks(&text, "toml"), blocks(&text, "json"));
        assert!(!toml.is_empty(), "{doc} has TOML examples");
        for b in toml {
            if b.contains("type = \"mesh\"") {
                // Mesh snippets name files the reader would load: check syntax and keys only.
                luxel::scene::Document::parse(&b, doc, SourceFormat::Toml).unwrap_or_else(|e| panic!("{doc}: {e}\n{b}"));
                continue;
            }
            parse(&b, doc, SourceFormat::Toml).unwrap_or_else(|e| panic!("{doc}: {e}\n{b}"));
        }
        for b in json {
            parse(&b, doc, SourceFormat::Json).unwrap_or_else(|e| panic!("{doc}: {e}\n{b}"));
        }
    }
}
