//! `luxel serve`: the page and a scene's bundle over HTTP on loopback.

mod common;
use common::{luxel, output, temp_dir};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};

/// A stand-in for the built page (web/pkg is a build output).
fn fake_page(name: &str) -> std::path::PathBuf {
    let root = temp_dir(name);
    std::fs::create_dir_all(root.join("pkg")).unwrap();
    std::fs::write(root.join("index.html"), "<!doctype html><title>page</title>").unwrap();
    std::fs::write(root.join("pkg/luxel_web.js"), "export default 1;").unwrap();
    root
}

/// `luxel serve ARGS --port 0` and the address it prints.
fn start(args: &[&str]) -> (Child, String) {
    let mut child = luxel().arg("serve").args(args).args(["--port", "0"]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.as_mut().unwrap()).read_line(&mut line).unwrap();
    let addr = line.split("http://").nth(1).and_then(|r| r.split('/').next()).unwrap_or_else(|| panic!("no address in {line:?}")).to_string();
    (child, addr)
}

/// GET `path`: the status line and the body.
fn get(addr: &str, path: &str) -> (String, Vec<u8>) {
    let mut s = TcpStream::connect(addr).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: {addr}\r\n\r\n").unwrap();
    let mut all = Vec::new();
    s.read_to_end(&mut all).unwrap();
    let split = all.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&all[..split]).into_owned();
    (head, all[split + 4..].to_vec())
}

#[test]
fn serves_the_page_and_the_scene_with_its_files_on_loopback_only_under_the_root() {
    let root = fake_page("serve-page");
    let dir = temp_dir("serve-scene");
    std::fs::write(dir.join("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("s.toml"), "[[objects]]\ntype = \"mesh\"\nfile = \"tri.obj\"\n\n[[lights]]\ntype = \"ambient\"\n").unwrap();
    let (mut child, addr) = start(&[dir.join("s.toml").to_str().unwrap(), "--root", root.to_str().unwrap()]);
    assert!(addr.starts_with("127.0.0.1:"), "{addr}");
    let (head, body) = get(&addr, "/");
    assert!(head.starts_with("HTTP/1.1 200") && head.contains("text/html"), "{head}");
    assert!(String::from_utf8_lossy(&body).contains("<title>page</title>"));
    let (head, _) = get(&addr, "/pkg/luxel_web.js");
    assert!(head.contains("text/javascript"), "{head}");
    let (_, manifest) = get(&addr, "/bundle.json");
    let manifest: serde_json::Value = serde_json::from_slice(&manifest).unwrap();
    assert_eq!(manifest["name"], "s.toml");
    assert_eq!(manifest["files"], serde_json::json!(["tri.obj"]));
    assert!(manifest["text"].as_str().unwrap().contains("tri.obj"));
    let (_, obj) = get(&addr, "/bundle/tri.obj");
    assert_eq!(obj, b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    for outside in ["/../Cargo.toml", "/%2e%2e/Cargo.toml", "/missing.js"] {
        assert!(get(&addr, outside).0.starts_with("HTTP/1.1 404"), "{outside}");
    }
    child.kill().unwrap();
    child.wait().unwrap();
}

#[test]
fn refuses_a_page_that_is_not_built_and_a_bad_scene_with_status_2() {
    let empty = temp_dir("serve-empty");
    let (code, _, err) = output(luxel().args(["serve", "--port", "0", "--root", empty.to_str().unwrap()]));
    assert_eq!(code, Some(2));
    assert!(err.contains("web/build.sh"), "{err}");
    let root = fake_page("serve-page-2");
    let bad = temp_dir("serve-bad").join("bad.toml");
    std::fs::write(&bad, "[render]\nwidth = \"wide\"\n").unwrap();
    let (code, _, err) = output(luxel().args(["serve", bad.to_str().unwrap(), "--port", "0", "--root", root.to_str().unwrap()]));
    assert_eq!(code, Some(2));
    assert!(err.contains("bad.toml:2:9"), "{err}");
}
