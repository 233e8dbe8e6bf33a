//! glTF (JSON) and GLB (binary) bytes: a model or an `ImportError`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = luxel::scene::import::gltf::parse(data, std::path::Path::new("fuzz.glb"), &luxel::scene::files::InMemory::new());
});
