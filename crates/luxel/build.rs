//! Fits the RGB-to-spectrum table (`spectrum::sigmoid::table`) once, in the
//! build, and writes it to `$OUT_DIR/rgb_to_spectrum.bin` (little-endian
//! `f32` triples), which `spectrum::rgb_table` includes.

// The library's own allowances (crates/luxel/src/lib.rs), for the modules it shares.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

#[allow(dead_code)]
#[path = "src/spectrum/cie_tables.rs"]
mod cie_tables;
#[allow(dead_code)]
#[path = "src/spectrum/sigmoid.rs"]
mod sigmoid;

fn main() {
    for f in ["build.rs", "src/spectrum/cie_tables.rs", "src/spectrum/sigmoid.rs"] {
        println!("cargo:rerun-if-changed={f}");
    }
    let table = sigmoid::table();
    let bytes: Vec<u8> = table.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR")).join("rgb_to_spectrum.bin");
    std::fs::write(&out, bytes).expect("OUT_DIR is writable");
}
