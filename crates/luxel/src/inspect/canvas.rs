//! A small vector canvas for plots: lines, rectangles, circles and text,
//! written out as SVG (text stays text) or rasterised to PNG (anti-aliased
//! by tiny-skia, text by [`super::text`]). One drawing, two formats.

use crate::film::{write_atomically, OutputError};
use std::fmt::Write;
use std::path::Path;

/// An sRGB colour, 8 bits per channel.
pub type Rgb8 = [u8; 3];

/// How text is placed relative to its point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// The point is at the text's left end.
    Start,
    /// The point is at the text's middle.
    Middle,
    /// The point is at the text's right end.
    End,
}

#[derive(Clone, Debug, PartialEq)]
enum Item {
    Polyline { points: Vec<(f32, f32)>, color: Rgb8, width: f32, dashed: bool },
    Rect { x: f32, y: f32, w: f32, h: f32, fill: Option<Rgb8>, stroke: Option<Rgb8> },
    Circle { cx: f32, cy: f32, r: f32, color: Rgb8, width: f32, dashed: bool },
    Text { x: f32, y: f32, text: String, size: f32, color: Rgb8, anchor: Anchor },
}

/// A drawing in pixel coordinates, (0, 0) top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    width: u32,
    height: u32,
    background: Rgb8,
    items: Vec<Item>,
}

/// The output format of a canvas, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CanvasFormat {
    /// Scalable vector graphics.
    Svg,
    /// A raster PNG.
    Png,
}

impl CanvasFormat {
    /// The format a path's extension names, if `.svg` or `.png`.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "svg" => Some(Self::Svg),
            "png" => Some(Self::Png),
            _ => None,
        }
    }
}

fn hex(c: Rgb8) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Canvas {
    /// An empty canvas.
    #[must_use]
    pub fn new(width: u32, height: u32, background: Rgb8) -> Self {
        Self { width, height, background, items: Vec::new() }
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// A connected line through `points`.
    pub fn polyline(&mut self, points: Vec<(f32, f32)>, color: Rgb8, width: f32, dashed: bool) {
        if points.len() >= 2 {
            self.items.push(Item::Polyline { points, color, width, dashed });
        }
    }

    /// A straight segment.
    pub fn line(&mut self, a: (f32, f32), b: (f32, f32), color: Rgb8, width: f32) {
        self.polyline(vec![a, b], color, width, false);
    }

    /// A rectangle, filled and/or outlined.
    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, fill: Option<Rgb8>, stroke: Option<Rgb8>) {
        self.items.push(Item::Rect { x, y, w, h, fill, stroke });
    }

    /// A circle outline.
    pub fn circle(&mut self, cx: f32, cy: f32, r: f32, color: Rgb8, width: f32, dashed: bool) {
        self.items.push(Item::Circle { cx, cy, r, color, width, dashed });
    }

    /// Text with its baseline at `y`.
    pub fn text(&mut self, x: f32, y: f32, text: &str, size: f32, color: Rgb8, anchor: Anchor) {
        self.items.push(Item::Text { x, y, text: text.to_string(), size, color, anchor });
    }

    /// The drawing as an SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Hack, DejaVu Sans Mono, monospace">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="{}"/>"#, hex(self.background));
        for item in &self.items {
            match item {
                Item::Polyline { points, color, width, dashed } => {
                    let pts: Vec<String> = points.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                    let dash = if *dashed { r#" stroke-dasharray="6 4""# } else { "" };
                    let _ = writeln!(s, r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width}"{dash} stroke-linejoin="round"/>"#, pts.join(" "), hex(*color));
                }
                Item::Rect { x, y, w, h, fill, stroke } => {
                    let fill = fill.map_or("none".to_string(), hex);
                    let stroke = stroke.map_or(String::new(), |c| format!(r#" stroke="{}""#, hex(c)));
                    let _ = writeln!(s, r#"<rect x="{x}" y="{y}" width="{w}" height="{h}" fill="{fill}"{stroke}/>"#);
                }
                Item::Circle { cx, cy, r, color, width, dashed } => {
                    let dash = if *dashed { r#" stroke-dasharray="3 4""# } else { "" };
                    let _ = writeln!(s, r#"<circle cx="{cx}" cy="{cy}" r="{r}" fill="none" stroke="{}" stroke-width="{width}"{dash}/>"#, hex(*color));
                }
                Item::Text { x, y, text, size, color, anchor } => {
                    let anchor = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let _ = writeln!(s, r#"<text x="{x}" y="{y}" font-size="{size}" fill="{}" text-anchor="{anchor}">{}</text>"#, hex(*color), escape(text));
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    /// The drawing rasterised to 8-bit RGB, top row first.
    #[must_use]
    pub fn to_rgb8(&self) -> Vec<u8> {
        use tiny_skia::{Color, Paint, PathBuilder, Pixmap, Rect, Stroke, StrokeDash, Transform};
        let Some(mut pixmap) = Pixmap::new(self.width.max(1), self.height.max(1)) else { return vec![0; 3] };
        let [r, g, b] = self.background;
        pixmap.fill(Color::from_rgba8(r, g, b, 255));
        let paint = |c: Rgb8| {
            let mut p = Paint::default();
            p.set_color_rgba8(c[0], c[1], c[2], 255);
            p.anti_alias = true;
            p
        };
        let stroke = |width: f32, dashed: bool, on: f32| Stroke {
            width,
            dash: if dashed { StrokeDash::new(vec![on, 4.0], 0.0) } else { None },
            ..Stroke::default()
        };
        let mut texts = Vec::new();
        for item in &self.items {
            match item {
                Item::Polyline { points, color, width, dashed } => {
                    let mut pb = PathBuilder::new();
                    pb.move_to(points[0].0, points[0].1);
                    for p in &points[1..] {
                        pb.line_to(p.0, p.1);
                    }
                    if let Some(path) = pb.finish() {
                        pixmap.stroke_path(&path, &paint(*color), &stroke(*width, *dashed, 6.0), Transform::identity(), None);
                    }
                }
                Item::Rect { x, y, w, h, fill, stroke: outline } => {
                    if let Some(rect) = Rect::from_xywh(*x, *y, *w, *h) {
                        if let Some(c) = fill {
                            pixmap.fill_rect(rect, &paint(*c), Transform::identity(), None);
                        }
                        if let Some(c) = outline {
                            let path = PathBuilder::from_rect(rect);
                            pixmap.stroke_path(&path, &paint(*c), &stroke(1.0, false, 0.0), Transform::identity(), None);
                        }
                    }
                }
                Item::Circle { cx, cy, r, color, width, dashed } => {
                    if let Some(path) = PathBuilder::from_circle(*cx, *cy, *r) {
                        pixmap.stroke_path(&path, &paint(*color), &stroke(*width, *dashed, 3.0), Transform::identity(), None);
                    }
                }
                Item::Text { .. } => texts.push(item),
            }
        }
        let mut rgb: Vec<u8> = pixmap.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
        for item in texts {
            if let Item::Text { x, y, text, size, color, anchor } = item {
                let w = super::text::width(text, *size);
                let x0 = match anchor {
                    Anchor::Start => *x,
                    Anchor::Middle => x - w / 2.0,
                    Anchor::End => x - w,
                };
                super::text::draw_rgb8(&mut rgb, self.width, text, *size, x0, *y, *color);
            }
        }
        rgb
    }

    /// Writes the drawing as `.svg` or `.png` (by extension), atomically.
    ///
    /// # Errors
    /// [`OutputError`] for another extension or an I/O failure.
    pub fn save(&self, path: &Path) -> Result<(), OutputError> {
        match CanvasFormat::from_path(path) {
            Some(CanvasFormat::Svg) => write_atomically(path, |tmp| std::fs::write(tmp, self.to_svg()).map_err(|e| e.to_string())),
            Some(CanvasFormat::Png) => crate::film::write_png_rgb8(path, self.width, self.height, &self.to_rgb8()),
            None => Err(OutputError::UnknownFormat(path.into())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_and_raster_agree_on_content() {
        let mut c = Canvas::new(60, 40, [255, 255, 255]);
        c.line((0.0, 20.0), (60.0, 20.0), [255, 0, 0], 2.0);
        c.text(30.0, 12.0, "a<b", 10.0, [0, 0, 0], Anchor::Middle);
        let svg = c.to_svg();
        assert!(svg.contains("<polyline") && svg.contains("a&lt;b") && svg.contains("#ff0000"));
        let px = c.to_rgb8();
        assert_eq!(px.len(), 60 * 40 * 3);
        // The red line crosses the middle row.
        let i = 3 * (20 * 60 + 30);
        assert!(px[i] > 200 && px[i + 1] < 80, "{:?}", &px[i..i + 3]);
        // The text left ink above the line.
        assert!(px[..3 * 60 * 14].chunks(3).any(|p| p[0] < 128));
    }
}
