//! The ambient light: constant light from no particular direction. It adds
//! `ka · color · intensity` to every visible point and casts no shadow
//! (`shadows` is ignored).
//!
//! | key         | type                       | unit        | default     |
//! |-------------|----------------------------|-------------|-------------|
//! | `color`     | `[r, g, b]` or `"#rrggbb"` | linear RGB  | `[1, 1, 1]` |
//! | `intensity` | number ≥ 0                 | unitless (the lecture's `Ia`) | `1` |
//!
//! ```toml
//! [[lights]]
//! type = "ambient"
//! intensity = 1.0
//! ```

/// The ambient light has no parameters beyond colour and intensity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AmbientLight;
