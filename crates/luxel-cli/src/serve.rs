//! `luxel serve`: the lighting playground (web/, built by web/build.sh)
//! over HTTP on 127.0.0.1, opening a scene. The scene and every file it
//! reads go to the page as one bundle (`/bundle.json`, the files under
//! `/bundle/`), so its meshes and textures come along; the page itself is
//! static and works from any host without this server.

use crate::Failure;
use clap::Args;
use luxel::scene::files::{Disk, Recording};
use serde_json::json;
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::net::{IpAddr, Ipv4Addr, SocketAddr, TcpListener, TcpStream};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

#[derive(Args)]
pub struct ServeArgs {
    /// Scene file (TOML, .json or a model) the page opens; the built-in scene when omitted.
    scene: Option<PathBuf>,
    /// Port to listen on (0: any free one, printed).
    #[arg(long, default_value_t = 8000)]
    port: u16,
    /// Address to listen on. The default is loopback only; give another
    /// (0.0.0.0 for every interface) to let other machines in.
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    host: IpAddr,
    /// The built page (default: $LUXEL_WEB, else web/ of the source tree).
    #[arg(long)]
    root: Option<PathBuf>,
}

/// A scene for the page: its manifest (`/bundle.json`: name, text, the
/// files' names) and the files, by their names relative to the scene.
struct Bundle {
    manifest: Vec<u8>,
    files: HashMap<String, Vec<u8>>,
}

/// What the server hands out: the page, and the scene's bundle.
struct Site {
    root: PathBuf,
    bundle: Option<Bundle>,
}

pub fn run(args: &ServeArgs) -> Result<(), Failure> {
    let root = args.root.clone().or_else(|| std::env::var_os("LUXEL_WEB").map(PathBuf::from)).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web"));
    if !root.join("index.html").is_file() || !root.join("pkg/luxel_web.js").is_file() {
        return Err(Failure::Input(format!(
            "error: {} is not the built page (it needs index.html and pkg/luxel_web.js): build it with web/build.sh, or name it with --root",
            root.display()
        )));
    }
    let bundle = args.scene.as_deref().map(bundle).transpose()?;
    let listener = TcpListener::bind(SocketAddr::new(args.host, args.port)).map_err(|e| Failure::Run(format!("cannot listen on {}:{}: {e}", args.host, args.port)))?;
    let addr = listener.local_addr().map_err(|e| Failure::Run(e.to_string()))?;
    let query = if bundle.is_some() { "?bundle=bundle.json" } else { "" };
    let host = if addr.ip().is_unspecified() { IpAddr::V4(Ipv4Addr::LOCALHOST) } else { addr.ip() };
    outln!("serving the playground at http://{}/{query} (Ctrl-C stops)", SocketAddr::new(host, addr.port()));
    if !addr.ip().is_loopback() {
        errln!("warning: listening on {}: other machines can reach the page", addr.ip());
    }
    let site = Arc::new(Site { root, bundle });
    for stream in listener.incoming().flatten() {
        let site = Arc::clone(&site);
        std::thread::spawn(move || {
            let _ = answer(&site, stream);
        });
    }
    Ok(())
}

/// The scene's bundle: its text and every file it reads.
fn bundle(path: &Path) -> Result<Bundle, Failure> {
    let recording = Recording::new(&Disk);
    let scene = luxel::scene::load_with(path, &recording).map_err(|e| Failure::Input(e.to_string()))?;
    for w in &scene.warnings {
        errln!("warning: {w}");
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut files = HashMap::new();
    for (p, bytes) in recording.into_files().files() {
        let rel = p.strip_prefix(dir).unwrap_or(p);
        if rel != Path::new(&name) {
            files.insert(rel.to_string_lossy().replace('\\', "/"), bytes.clone());
        }
    }
    let model = luxel::scene::import::is_model_file(path);
    let text = if model { String::new() } else { std::fs::read_to_string(path).map_err(|e| Failure::Input(format!("error: {}: {e}", path.display())))? };
    if model {
        files.insert(name.clone(), std::fs::read(path).map_err(|e| Failure::Input(format!("error: {}: {e}", path.display())))?);
    }
    let mut names: Vec<&String> = files.keys().collect();
    names.sort();
    let manifest = json!({ "name": name, "model": model, "text": text, "files": names });
    Ok(Bundle { manifest: manifest.to_string().into_bytes(), files })
}

/// Answers one request: GET or HEAD of a file under the root, the bundle, or 404.
fn answer(site: &Site, mut stream: TcpStream) -> std::io::Result<()> {
    let mut line = String::new();
    let mut reader = BufReader::new(stream.try_clone()?);
    reader.read_line(&mut line)?;
    // The headers are not needed; read them off.
    let mut header = String::new();
    while reader.read_line(&mut header)? > 2 {
        header.clear();
    }
    let mut parts = line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    if method != "GET" && method != "HEAD" {
        return reply(&mut stream, "405 Method Not Allowed", "text/plain", b"only GET and HEAD", method == "HEAD");
    }
    let path = percent_decode(target.split(['?', '#']).next().unwrap_or("/"));
    let found = match (path.as_str(), &site.bundle) {
        ("/bundle.json", Some(b)) => Some((b.manifest.clone(), "application/json")),
        (p, Some(b)) if p.starts_with("/bundle/") => b.files.get(&p["/bundle/".len()..]).map(|f| (f.clone(), "application/octet-stream")),
        (p, _) => file_under(&site.root, p).and_then(|f| std::fs::read(&f).ok().map(|b| (b, content_type(&f)))),
    };
    match found {
        Some((body, kind)) => reply(&mut stream, "200 OK", kind, &body, method == "HEAD"),
        None => reply(&mut stream, "404 Not Found", "text/plain", format!("{path}: not found").as_bytes(), method == "HEAD"),
    }
}

fn reply(stream: &mut TcpStream, status: &str, kind: &str, body: &[u8], head: bool) -> std::io::Result<()> {
    write!(stream, "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n", body.len())?;
    if !head {
        stream.write_all(body)?;
    }
    stream.flush()
}

/// The file a URL path names under `root` (`/` is index.html), never outside it.
fn file_under(root: &Path, path: &str) -> Option<PathBuf> {
    let rel = Path::new(path.trim_start_matches('/'));
    if rel.components().any(|c| !matches!(c, Component::Normal(_))) {
        return None;
    }
    let f = root.join(rel);
    let f = if f.is_dir() { f.join("index.html") } else { f };
    f.is_file().then_some(f)
}

fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "wasm" => "application/wasm",
        "json" => "application/json",
        "png" => "image/png",
        "svg" => "image/svg+xml",
        "toml" | "txt" | "md" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_stay_under_the_root_and_are_decoded() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert_eq!(file_under(root, "/Cargo.toml"), Some(root.join("Cargo.toml")));
        assert_eq!(file_under(root, "/../Cargo.toml"), None);
        assert_eq!(file_under(root, "/src/../../x"), None);
        assert_eq!(percent_decode("/a%20b%2"), "/a b%2");
        assert_eq!(content_type(Path::new("x.wasm")), "application/wasm");
    }
}
