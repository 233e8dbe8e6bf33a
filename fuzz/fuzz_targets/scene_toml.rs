//! A scene file in TOML, through the whole reader (syntax, keys, values,
//! references, limits): any input gives a scene or a `SceneError`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = luxel::scene::parse(&text, "fuzz.toml", luxel::scene::SourceFormat::Toml) {
        let _ = e.to_string();
    }
});
