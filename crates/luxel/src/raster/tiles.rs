//! The tiled rasteriser: triangle set-up and binning into screen tiles in
//! parallel, then each tile rasterised into its own small visibility buffer
//! (depth and triangle per sample, in cache) and shaded once per visible
//! fragment, in groups of [`LANES`], before it is resolved into the image.
//!
//! Tiles are processed in parallel; within a tile, triangles arrive in
//! their drawing order, so the depth test (`LESS`) keeps the first of equal
//! depths exactly as OpenGL does, and the image does not depend on the
//! number of threads. Buffers live in the [`Rasterizer`] and are reused
//! from frame to frame: nothing is allocated per triangle or per fragment.

use super::setup::{Cull, ScreenVertex, Setup};
use rayon::prelude::*;

/// Tile width in pixels.
pub const TILE_W: usize = 64;
/// Tile height in pixels.
pub const TILE_H: usize = 32;
/// Fragments handed to a shader at a time.
pub const LANES: usize = 8;
/// Contiguous triangle ranges set up in parallel.
const CHUNKS: usize = 16;
/// No triangle.
const NONE: u32 = u32::MAX;
/// Bits of a visibility entry that index a chunk's set-ups (the chunk is above).
const INDEX_BITS: u32 = 27;

/// The visibility-buffer entry of set-up `index` of chunk `chunk`.
#[inline]
fn entry(chunk: usize, index: u32) -> u32 {
    (chunk as u32) << INDEX_BITS | index
}

/// The set-up a visibility-buffer entry names.
#[inline]
fn setup_of(setups: &[Vec<Setup>], code: u32) -> &Setup {
    &setups[(code >> INDEX_BITS) as usize][(code & ((1 << INDEX_BITS) - 1)) as usize]
}

/// 4× multisampling's sample offsets from the pixel centre, in 1/256 pixel
/// (the standard rotated grid: ±1/8 and ±3/8 pixel).
pub const MSAA4: [(i64, i64); 4] = [(-32, 96), (96, 32), (-96, -32), (32, -96)];

/// Lanes of `f32`, one per fragment of a group.
pub type Lanes = [f32; LANES];

/// A group of up to [`LANES`] visible fragments, structure of arrays: which
/// triangles, where, and their vertices' weights.
#[derive(Clone, Copy, Debug, Default)]
pub struct Fragments {
    /// How many lanes are in use.
    pub len: usize,
    /// Index of each fragment's triangle in the drawn list.
    pub triangle: [u32; LANES],
    /// Its vertices, in the order of `weights`.
    pub vertices: [[u32; 3]; LANES],
    /// Perspective-correct vertex weights at the pixel centre (sum one).
    pub weights: [Lanes; 3],
    /// Window position of the pixel centre (GL: y up).
    pub window: [Lanes; 2],
    /// Normalised-device depth.
    pub depth: Lanes,
    /// Whether the triangle is seen from its back.
    pub back: [bool; LANES],
    /// Barycentric set-up per lane (origin, plane, 1/w), for `weights`.
    plane: [[f32; 9]; LANES],
}

impl Fragments {
    /// Adds the fragment of `s` at window point `window`.
    #[inline]
    fn push(&mut self, s: &Setup, window: [f32; 2], depth: f32) {
        let i = self.len;
        self.triangle[i] = s.triangle;
        self.vertices[i] = s.vertices;
        self.window[0][i] = window[0];
        self.window[1][i] = window[1];
        self.depth[i] = depth;
        self.back[i] = s.back;
        let [b0, b1, b2, b3] = s.bary;
        self.plane[i] = [s.origin[0], s.origin[1], b0, b1, b2, b3, s.rw[0], s.rw[1], s.rw[2]];
        self.len += 1;
    }

    /// Computes `weights` for all lanes at once.
    #[inline]
    fn resolve_weights(&mut self) {
        let mut p = [[0f32; LANES]; 9];
        for (i, plane) in self.plane.iter().enumerate() {
            for k in 0..9 {
                p[k][i] = plane[k];
            }
        }
        for i in 0..LANES {
            let (dx, dy) = (self.window[0][i] - p[0][i], self.window[1][i] - p[1][i]);
            let l1 = p[2][i] * dx + p[3][i] * dy;
            let l2 = p[4][i] * dx + p[5][i] * dy;
            let (a, b, c) = ((1.0 - l1 - l2) * p[6][i], l1 * p[7][i], l2 * p[8][i]);
            let s = 1.0 / (a + b + c);
            self.weights[0][i] = a * s;
            self.weights[1][i] = b * s;
            self.weights[2][i] = c * s;
        }
    }
}

/// The fragment stage.
pub trait FragmentShader: Sync {
    /// Colours (RGBA, one lane per fragment) of `fragments`; lanes past
    /// `fragments.len` are ignored.
    fn shade(&self, fragments: &Fragments, colors: &mut [Lanes; 4]);
}

/// What a framebuffer holds per pixel.
pub trait Pixel: Copy + Send + Sync {
    /// The stored form of a resolved colour.
    fn from_rgba(c: [f32; 4]) -> Self;

    /// The stored forms of a group of colours.
    #[inline]
    fn from_lanes(c: &[Lanes; 4], out: &mut [Self; LANES]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = Self::from_rgba([c[0][i], c[1][i], c[2][i], c[3][i]]);
        }
    }
}

impl Pixel for [f32; 4] {
    #[inline]
    fn from_rgba(c: [f32; 4]) -> Self {
        c
    }
}

impl Pixel for [u8; 4] {
    /// `round_half_even(clamp(x, 0, 1)·255)`, as OpenGL's UNORM8 conversion.
    #[inline]
    fn from_rgba(c: [f32; 4]) -> Self {
        c.map(|x| unorm8(x) as u8)
    }

    #[inline]
    fn from_lanes(c: &[Lanes; 4], out: &mut [Self; LANES]) {
        let mut packed = [0u32; LANES];
        for (k, channel) in c.iter().enumerate() {
            for i in 0..LANES {
                packed[i] |= unorm8(channel[i]) << (8 * k);
            }
        }
        for (o, p) in out.iter_mut().zip(packed) {
            *o = p.to_le_bytes();
        }
    }
}

/// `round_half_even(clamp(x, 0, 1)·255)` (NaN → 0): adding 2²³ rounds half
/// to even in the default rounding mode and leaves the integer in the low
/// mantissa bits, without a library call or a float-to-integer conversion.
#[inline(always)]
fn unorm8(x: f32) -> u32 {
    ((x.max(0.0).min(1.0) * 255.0) + 8_388_608.0).to_bits() & 0xff
}

impl Pixel for f32 {
    /// The first channel (depth maps).
    #[inline]
    fn from_rgba(c: [f32; 4]) -> Self {
        c[0]
    }
}

/// How a frame is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Which faces are drawn.
    pub cull: Cull,
    /// Samples per pixel: 1, or 4 for 4× MSAA.
    pub samples: u32,
    /// The clear colour.
    pub background: [f32; 4],
}

/// Reusable buffers of the tiled rasteriser.
#[derive(Default)]
pub struct Rasterizer {
    setups: Vec<Vec<Setup>>,
    bins: Vec<Vec<Vec<u32>>>,
}

/// One worker's tile buffers.
struct Scratch {
    depth: Vec<f32>,
    id: Vec<u32>,
    color: Vec<[f32; 4]>,
    fragments: Fragments,
    targets: [(u16, f32); LANES],
}

impl Rasterizer {
    /// An empty rasteriser; buffers grow on first use.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Draws `triangles` over window-space `vertices` into `image` (top row
    /// first, `width × height`), shading every visible fragment with `shader`.
    ///
    /// # Panics
    /// When `image` does not have `width × height` pixels.
    pub fn draw<P: Pixel, S: FragmentShader>(&mut self, vertices: &[ScreenVertex], triangles: &[[u32; 3]], target: &Target, shader: &S, image: &mut [P]) {
        let (w, h) = (target.width as usize, target.height as usize);
        assert_eq!(image.len(), w * h, "the image has {} pixels, not {w}×{h}", image.len());
        let (tiles_x, bands) = (w.div_ceil(TILE_W), h.div_ceil(TILE_H));
        let tiles = tiles_x * bands;
        self.setups.resize_with(CHUNKS, Vec::new);
        self.bins.resize_with(CHUNKS, Vec::new);
        let per_chunk = triangles.len().div_ceil(CHUNKS).max(1);
        let offsets: &[(i64, i64)] = if target.samples == 4 { &MSAA4 } else { &[(0, 0)] };
        // How far samples reach from pixel centres.
        let margin = offsets.iter().map(|&(x, y)| x.abs().max(y.abs())).max().unwrap_or(0);
        // Set-up and binning, a contiguous range of triangles per chunk.
        self.setups.par_iter_mut().zip(self.bins.par_iter_mut()).enumerate().for_each(|(chunk, (setups, bins))| {
            setups.clear();
            bins.resize_with(tiles, Vec::new);
            bins.truncate(tiles);
            bins.iter_mut().for_each(Vec::clear);
            let start = (chunk * per_chunk).min(triangles.len());
            let end = (start + per_chunk).min(triangles.len());
            for (t, tri) in triangles[start..end].iter().enumerate() {
                let Some(s) = Setup::new((start + t) as u32, *tri, vertices, target.cull, target.width, target.height, margin) else { continue };
                let index = setups.len() as u32;
                let [x0, x1, y0, y1] = s.bounds;
                // GL rows y0..=y1 are output rows h−1−y1..=h−1−y0.
                let (b0, b1) = ((h - 1 - y1 as usize) / TILE_H, (h - 1 - y0 as usize) / TILE_H);
                for band in b0..=b1 {
                    for tx in x0 as usize / TILE_W..=x1 as usize / TILE_W {
                        bins[band * tiles_x + tx].push(index);
                    }
                }
                setups.push(s);
            }
        });
        let (setups, bins) = (&self.setups, &self.bins);
        image.par_chunks_mut(w * TILE_H).enumerate().for_each_init(
            || Scratch {
                depth: vec![0.0; TILE_W * TILE_H * offsets.len()],
                id: vec![NONE; TILE_W * TILE_H * offsets.len()],
                color: vec![[0.0; 4]; TILE_W * TILE_H],
                fragments: Fragments::default(),
                targets: [(0, 0.0); LANES],
            },
            |scratch, (band, rows)| {
                let rows_here = rows.len() / w;
                // The band's first output row is GL row `top`.
                let top = (h - 1 - band * TILE_H) as i32;
                for tx in 0..tiles_x {
                    let (x0, x1) = (tx * TILE_W, ((tx + 1) * TILE_W).min(w));
                    let tile = band * tiles_x + tx;
                    if bins.iter().all(|b| b[tile].is_empty()) {
                        let clear = P::from_rgba(target.background);
                        for r in 0..rows_here {
                            rows[r * w + x0..r * w + x1].fill(clear);
                        }
                        continue;
                    }
                    scratch.depth.iter_mut().for_each(|d| *d = f32::INFINITY);
                    scratch.id.iter_mut().for_each(|i| *i = NONE);
                    let plane = TILE_W * TILE_H;
                    for (chunk, chunk_bins) in bins.iter().enumerate() {
                        for &index in &chunk_bins[tile] {
                            let s = &setups[chunk][index as usize];
                            let id = entry(chunk, index);
                            let y_lo = s.bounds[2].max(top - rows_here as i32 + 1);
                            let y_hi = s.bounds[3].min(top);
                            let (bx0, bx1) = (s.bounds[0].max(x0 as i32), s.bounds[1].min(x1 as i32 - 1));
                            for y in y_lo..=y_hi {
                                let row = (top - y) as usize * TILE_W;
                                for (k, &(ox, oy)) in offsets.iter().enumerate() {
                                    let (a, b) = s.span(y, bx0, bx1, (ox, oy));
                                    let dy = y as f32 + 0.5 + oy as f32 / 256.0 - s.origin[1];
                                    let z_row = s.depth[0] + s.depth[2] * dy;
                                    let fx = 0.5 + ox as f32 / 256.0 - s.origin[0];
                                    let base = k * plane + row;
                                    for x in a..b {
                                        let z = z_row + s.depth[1] * (x as f32 + fx);
                                        let i = base + (x as usize - x0);
                                        if z < scratch.depth[i] {
                                            scratch.depth[i] = z;
                                            scratch.id[i] = id;
                                        }
                                    }
                                }
                            }
                        }
                    }
                    if offsets.len() == 1 {
                        shade_tile_single(scratch, setups, shader, target, (x0, x1), top, rows_here, rows, w);
                    } else {
                        shade_tile(scratch, setups, shader, target, offsets.len(), (x0, x1), top, rows_here);
                        for r in 0..rows_here {
                            let out = &mut rows[r * w + x0..r * w + x1];
                            for (o, c) in out.iter_mut().zip(&scratch.color[r * TILE_W..]) {
                                *o = P::from_rgba(*c);
                            }
                        }
                    }
                }
            },
        );
    }
}

/// Shades the fragments gathered so far and empties the group.
#[inline]
fn flush<S: FragmentShader>(shader: &S, fragments: &mut Fragments) -> [Lanes; 4] {
    fragments.resolve_weights();
    let mut colors = [[0f32; LANES]; 4];
    shader.shade(fragments, &mut colors);
    fragments.len = 0;
    colors
}

/// Shades a rasterised single-sample tile straight into the image rows.
#[allow(clippy::too_many_arguments)]
fn shade_tile_single<P: Pixel, S: FragmentShader>(scratch: &mut Scratch, setups: &[Vec<Setup>], shader: &S, target: &Target, (x0, x1): (usize, usize), top: i32, rows: usize, image: &mut [P], w: usize) {
    let clear = P::from_rgba(target.background);
    let Scratch { depth, id, fragments, targets, .. } = scratch;
    let store = |fragments: &mut Fragments, targets: &[(u16, f32); LANES], image: &mut [P]| {
        let n = fragments.len;
        let colors = flush(shader, fragments);
        let mut out = [clear; LANES];
        P::from_lanes(&colors, &mut out);
        for (&(pixel, _), o) in targets[..n].iter().zip(out) {
            let (r, x) = (pixel as usize / TILE_W, pixel as usize % TILE_W);
            image[r * w + x0 + x] = o;
        }
    };
    for r in 0..rows {
        let y = top - r as i32;
        let window_y = y as f32 + 0.5;
        for x in x0..x1 {
            let pixel = r * TILE_W + x - x0;
            let code = id[pixel];
            if code == NONE {
                image[r * w + x] = clear;
                continue;
            }
            let s = setup_of(setups, code);
            targets[fragments.len] = (pixel as u16, 1.0);
            fragments.push(s, [x as f32 + 0.5, window_y], depth[pixel]);
            if fragments.len == LANES {
                store(fragments, targets, image);
            }
        }
    }
    if fragments.len > 0 {
        store(fragments, targets, image);
    }
}

/// Shades a rasterised multisampled tile into `scratch.color`: each distinct
/// triangle of a pixel once, at the pixel centre, weighted by the samples it
/// covers.
#[allow(clippy::too_many_arguments)]
fn shade_tile<S: FragmentShader>(scratch: &mut Scratch, setups: &[Vec<Setup>], shader: &S, target: &Target, samples: usize, (x0, x1): (usize, usize), top: i32, rows: usize) {
    let plane = TILE_W * TILE_H;
    let share = 1.0 / samples as f32;
    let Scratch { depth, id, color, fragments, targets } = scratch;
    let accumulate = |fragments: &mut Fragments, targets: &[(u16, f32); LANES], color: &mut [[f32; 4]]| {
        let n = fragments.len;
        let c = flush(shader, fragments);
        for (i, &(pixel, weight)) in targets[..n].iter().enumerate() {
            let o = &mut color[pixel as usize];
            for k in 0..4 {
                o[k] += weight * c[k][i];
            }
        }
    };
    for r in 0..rows {
        let y = top - r as i32;
        for x in x0..x1 {
            let pixel = r * TILE_W + x - x0;
            let mut uncovered = 0;
            color[pixel] = [0.0; 4];
            for k in 0..samples {
                let code = id[k * plane + pixel];
                if code == NONE {
                    uncovered += 1;
                    continue;
                }
                // Each triangle once per pixel.
                if (0..k).any(|j| id[j * plane + pixel] == code) {
                    continue;
                }
                let weight = share * (k..samples).filter(|&j| id[j * plane + pixel] == code).count() as f32;
                let s = setup_of(setups, code);
                targets[fragments.len] = (pixel as u16, weight);
                fragments.push(s, [x as f32 + 0.5, y as f32 + 0.5], depth[k * plane + pixel]);
                if fragments.len == LANES {
                    accumulate(fragments, targets, color);
                }
            }
            if uncovered > 0 {
                let weight = share * uncovered as f32;
                for k in 0..4 {
                    color[pixel][k] += weight * target.background[k];
                }
            }
        }
    }
    if fragments.len > 0 {
        accumulate(fragments, targets, color);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_the_perspective_corrected_barycentrics() {
        // Corners at 1/w = 1, 2, 4: the weights at a point are λ_i·(1/w_i),
        // normalised.
        let v = [(0.5, 0.5, 1.0), (8.5, 0.5, 2.0), (0.5, 8.5, 4.0)].map(|(x, y, rw)| ScreenVertex { fixed: [((x - 0.5) * 256.0) as i64, ((y - 0.5) * 256.0) as i64], win: [x, y], z: 0.0, rw });
        let s = Setup::new(0, [0, 1, 2], &v, Cull::Back, 10, 10, 0).unwrap();
        let mut f = Fragments::default();
        f.push(&s, [2.5, 4.5], 0.0);
        f.resolve_weights();
        let (l1, l2) = (2.0 / 8.0, 4.0 / 8.0);
        let p = [(1.0 - l1 - l2) * 1.0, l1 * 2.0, l2 * 4.0];
        let sum: f32 = p.iter().sum();
        for k in 0..3 {
            assert!((f.weights[k][0] - p[k] / sum).abs() < 1e-6, "{k}: {} vs {}", f.weights[k][0], p[k] / sum);
        }
    }
}
