//! `luxel render --frames A..B --fps N`: an animation, one image a frame,
//! keyframes placed at each frame's instant and motion blurred within its
//! shutter.

use crate::Failure;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// `A..B` (frames A to B − 1) as a range.
pub fn parse_frames(s: &str) -> Result<Range<u32>, String> {
    let bad = || format!("`{s}` is not a range of frames; write e.g. 0..48 (frames 0 to 47)");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if b <= a {
        return Err(format!("`{s}` holds no frame: the end must be after the start, e.g. 0..48"));
    }
    Ok(a..b)
}

/// The output name of frame `f`: the pattern's `%d` or `%0Nd` replaced by
/// the frame's number (zero-padded to N digits).
pub fn frame_path(pattern: &Path, f: u32) -> Result<PathBuf, Failure> {
    let text = pattern.to_string_lossy();
    let start = text.find('%').filter(|&i| text[i + 1..].find('d').is_some_and(|j| text[i + 1..i + 1 + j].chars().all(|c| c.is_ascii_digit())));
    let Some(i) = start else {
        return Err(Failure::Input(format!("error: --frames writes one image a frame: give -o a pattern with %d or %04d, e.g. out/frame_%04d.png (got {})", pattern.display())));
    };
    let j = i + 1 + text[i + 1..].find('d').expect("checked");
    let width: usize = match &text[i + 1..j] {
        "" => 0,
        digits => digits.parse().ok().filter(|w| *w <= 12).ok_or_else(|| Failure::Input(format!("error: -o {}: a frame number is padded to at most 12 digits, e.g. %04d", pattern.display())))?,
    };
    Ok(PathBuf::from(format!("{}{f:0width$}{}", &text[..i], &text[j + 1..])))
}

/// The shutter of frame `f` at `fps`: the scene's, moved to the frame's instant.
pub fn shutter(base: [f64; 2], f: u32, fps: f64) -> [f64; 2] {
    let t = f64::from(f) / fps;
    [t + base[0], t + base[1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_and_ranges() {
        assert_eq!(frame_path(Path::new("out/frame_%04d.png"), 7).ok(), Some(PathBuf::from("out/frame_0007.png")));
        assert_eq!(frame_path(Path::new("f%d.exr"), 12).ok(), Some(PathBuf::from("f12.exr")));
        assert!(frame_path(Path::new("frame.png"), 1).is_err());
        assert!(frame_path(Path::new("f%999999999d.png"), 1).is_err());
        assert_eq!(parse_frames("0..48").unwrap(), 0..48);
        assert!(parse_frames("5..5").is_err() && parse_frames("x").is_err());
        assert_eq!(shutter([0.0, 0.02], 24, 24.0), [1.0, 1.02]);
    }
}
