//! Texture and environment-map images through the `image` crate (PNG,
//! JPEG, Radiance HDR): a texture or an error, within the texel limit.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = luxel::textures::ImageTexture::decode(data, true, luxel::textures::Wrap::Repeat);
});
