//! A scene file in JSON, through the whole reader (syntax, keys, values,
//! references, limits): any input gives a scene or a `SceneError`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = luxel::scene::parse(&text, "fuzz.json", luxel::scene::SourceFormat::Json) {
        let _ = e.to_string();
    }
});
