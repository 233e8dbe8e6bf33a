//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `luxel` binary under test.
pub fn luxel() -> Command {
    Command::new(env!("CARGO_BIN_EXE_luxel"))
}

/// A fresh, empty folder under the target directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs a command: exit code, stdout, stderr.
pub fn output(cmd: &mut Command) -> (Option<i32>, String, String) {
    let out = cmd.output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Reads a PFM file (3 channels, little-endian) into top-row-first pixels.
pub fn read_pfm(path: &Path) -> (usize, usize, Vec<[f32; 3]>) {
    let bytes = std::fs::read(path).unwrap();
    let mut lines = bytes.splitn(4, |&b| b == b'\n');
    assert_eq!(lines.next().unwrap(), b"PF");
    let dims = String::from_utf8(lines.next().unwrap().to_vec()).unwrap();
    let mut it = dims.split_whitespace().map(|s| s.parse::<usize>().unwrap());
    let (w, h) = (it.next().unwrap(), it.next().unwrap());
    assert_eq!(lines.next().unwrap(), b"-1.0", "little-endian scale");
    let data = lines.next().unwrap();
    assert_eq!(data.len(), w * h * 12);
    let mut rows: Vec<Vec<[f32; 3]>> = data
        .chunks_exact(w * 12)
        .map(|row| row.chunks_exact(12).map(|p| [0, 4, 8].map(|o| f32::from_le_bytes(p[o..o + 4].try_into().unwrap()))).collect())
        .collect();
    rows.reverse(); // PFM runs bottom to top
    (w, h, rows.concat())
}

// `../shared` and the EXR reader: the engine's tests' own helpers.
#[path = "../../../luxel/tests/common/files.rs"]
mod files;
#[allow(unused_imports)]
pub use files::{read_exr, shared};
