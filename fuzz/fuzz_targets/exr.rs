//! OpenEXR textures and environment maps: a texture or an error; a header
//! that claims a huge image is refused before its texels are allocated.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = luxel::textures::ImageTexture::decode_exr(data, luxel::textures::Wrap::Repeat);
});
