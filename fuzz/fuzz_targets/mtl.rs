//! MTL material libraries: materials and warnings, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut library = luxel::scene::import::mtl::Library::default();
    let mut warnings = Vec::new();
    library.parse(&luxel::scene::files::InMemory::new(), &text, std::path::Path::new("fuzz.mtl"), &mut warnings);
});
