//! Wavefront OBJ text: a model or an `ImportError`, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = luxel::scene::import::obj::parse(&text, std::path::Path::new("fuzz.obj"), &luxel::scene::files::InMemory::new());
});
