//! A contact sheet: images in a grid, each with a text label under it.

use super::text;

/// One image of the sheet: 8-bit sRGB pixels and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// RGB bytes, top row first.
    pub rgb: Vec<u8>,
    /// The caption.
    pub label: String,
}

/// Height of the label strip under each image, pixels.
pub const LABEL_HEIGHT: u32 = 26;
const GAP: u32 = 6;
const FONT_SIZE: f32 = 15.0;

/// Lays `cells` out `columns` to a row on a white sheet and returns
/// `(width, height, rgb)`. Every cell takes the size of the largest.
#[must_use]
pub fn layout(cells: &[Cell], columns: usize) -> (u32, u32, Vec<u8>) {
    let columns = columns.clamp(1, cells.len().max(1));
    let rows = cells.len().div_ceil(columns).max(1);
    let cw = cells.iter().map(|c| c.width).max().unwrap_or(1);
    let ch = cells.iter().map(|c| c.height).max().unwrap_or(1) + LABEL_HEIGHT;
    let (w, h) = (GAP + columns as u32 * (cw + GAP), GAP + rows as u32 * (ch + GAP));
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    for (i, cell) in cells.iter().enumerate() {
        let (x0, y0) = (GAP + (i % columns) as u32 * (cw + GAP), GAP + (i / columns) as u32 * (ch + GAP));
        for y in 0..cell.height {
            let src = &cell.rgb[(y * cell.width * 3) as usize..((y + 1) * cell.width * 3) as usize];
            let at = (((y0 + y) * w + x0) * 3) as usize;
            rgb[at..at + src.len()].copy_from_slice(src);
        }
        // The label, shrunk to fit the cell's width.
        let mut size = FONT_SIZE;
        while size > 7.0 && text::width(&cell.label, size) > cw as f32 - 4.0 {
            size -= 0.5;
        }
        let tx = x0 as f32 + (cw as f32 - text::width(&cell.label, size)) / 2.0;
        let baseline = (y0 + cell.height) as f32 + LABEL_HEIGHT as f32 / 2.0 + size * 0.35;
        text::draw_rgb8(&mut rgb, w, &cell.label, size, tx, baseline, [20, 20, 20]);
    }
    (w, h, rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_places_images_and_labels() {
        let cell = |v: u8, label: &str| Cell { width: 40, height: 30, rgb: vec![v; 40 * 30 * 3], label: label.into() };
        let cells = vec![cell(0, "α = 2"), cell(100, "α = 16"), cell(200, "α = 64")];
        let (w, h, rgb) = layout(&cells, 3);
        assert_eq!((w, h), (6 + 3 * 46, 6 + 30 + 26 + 6));
        let px = |x: u32, y: u32| rgb[((y * w + x) * 3) as usize];
        assert_eq!(px(6 + 5, 6 + 5), 0);
        assert_eq!(px(6 + 46 + 5, 6 + 5), 100);
        assert_eq!(px(6 + 92 + 5, 6 + 5), 200);
        // Some ink in each label strip.
        for k in 0..3 {
            let x0 = 6 + k * 46;
            let ink = (x0..x0 + 40).flat_map(|x| (36..62).map(move |y| (x, y))).filter(|&(x, y)| px(x, y) < 128).count();
            assert!(ink > 5, "label {k}: {ink}");
        }
    }
}
