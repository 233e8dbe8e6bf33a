//! PLY, ASCII and binary: a model or an `ImportError`; a header's counts
//! never allocate more than the file holds.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = luxel::scene::import::ply::parse(data, std::path::Path::new("fuzz.ply"));
});
