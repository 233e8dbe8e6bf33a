//! The tiled rasteriser: triangle set-up and binning into screen tiles in
//! parallel, then each tile rasterised into its own small visibility buffer
//! (depth and triangle per sample, in cache) and shaded once per visible
//! fragment, in groups of [`LANES`], before it is resolved into the image.
//!
//! Single-sampled tiles are shaded in row groups of [`LANES`] neighbouring
//! pixels: a group that shows at most [`BLEND_MAX`] triangles is shaded as
//! whole triangles — by a shader that takes such groups [`GROUPS`] at a
//! time ([`FragmentShader::shade_groups`]), or once per triangle, every
//! lane sharing that triangle's set-up (lane-wise arithmetic, no gathers) —
//! and the results are merged by lane mask; a group of more triangles
//! gathers each lane's own. Multisampled tiles gather each pixel's distinct
//! triangles, weighted by the samples they cover.
//!
//! Bands of tiles are processed in parallel, handed to the workers one at a
//! time in decreasing order of work, so that they finish together. Within a
//! tile, triangles arrive in their drawing order, so the depth test (`LESS`)
//! keeps the first of equal depths exactly as OpenGL does, and the image
//! does not depend on the number of threads. Buffers live in the
//! [`Rasterizer`] and are reused from frame to frame: nothing is allocated
//! per triangle or per fragment.

use super::setup::{Cull, ScreenVertex, Setup};

use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Tile width in pixels.
pub const TILE_W: usize = 64;
/// Tile height in pixels.
pub const TILE_H: usize = 32;
/// Fragments handed to a shader at a time.
pub const LANES: usize = 8;
// Row groups of LANES pixels tile a tile's rows exactly.
const _: () = assert!(TILE_W.is_multiple_of(LANES));
/// Contiguous triangle ranges set up in parallel.
const CHUNKS: usize = 16;
/// Fewer triangles than this are set up by one worker.
const SMALL: usize = 4096;
/// The most triangles a group of pixels may show to be shaded as whole
/// triangles (one [`FragmentShader::shade`] per triangle, or one
/// [`FragmentShader::shade_groups`]) rather than lane by lane.
pub const BLEND_MAX: usize = 3;
/// Row groups handed to [`FragmentShader::shade_groups`] at a time.
pub const GROUPS: usize = 4;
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
///
/// Single-sampled tiles hand over eight neighbouring pixels of a row, lane
/// `i` the pixel `i` to the right of lane 0. Lanes outside `mask` hold no
/// fragment: their values are whatever lane-wise arithmetic gives (the
/// triangle's planes extended past its edges) and are ignored.
#[derive(Clone, Copy, Debug)]
pub struct Fragments<'a> {
    /// Which lanes hold fragments (bit `i`: lane `i`).
    pub mask: u32,
    /// Whether every lane belongs to one triangle (lane 0's).
    pub uniform: bool,
    /// The frame's set-ups.
    setups: &'a [Vec<Setup>],
    /// Each lane's visibility entry (a lane without a fragment: one that has).
    codes: [u32; LANES],
    /// Perspective-correct vertex weights at the pixel centre (sum one).
    pub weights: [Lanes; 3],
    /// Window position of the pixel centre (GL: y up).
    pub window: [Lanes; 2],
    /// Normalised-device depth.
    pub depth: Lanes,
}

/// The barycentric set-up of `s`: origin, plane, 1/w.
#[inline(always)]
fn plane_of(s: &Setup) -> [f32; 9] {
    let [b0, b1, b2, b3] = s.bary;
    [s.origin[0], s.origin[1], b0, b1, b2, b3, s.rw[0], s.rw[1], s.rw[2]]
}

/// Pixel centres of a row group relative to its first pixel.
const CENTRES: Lanes = [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5];

/// The window positions of the pixel centres of the row group at pixels
/// `x .. x + LANES` of GL row `y`.
#[inline(always)]
fn row_window((x, y): (usize, i32)) -> [Lanes; 2] {
    let (x, y) = (x as i32 as f32, y as f32 + 0.5);
    [std::array::from_fn(|i| x + CENTRES[i]), [y; LANES]]
}

impl<'a> Fragments<'a> {
    /// No fragments yet.
    #[inline(always)]
    fn empty(setups: &'a [Vec<Setup>]) -> Self {
        Self { mask: 0, uniform: false, setups, codes: [0; LANES], weights: [[0.0; LANES]; 3], window: [[0.0; LANES]; 2], depth: [0.0; LANES] }
    }

    /// The lanes that hold fragments.
    #[inline]
    pub fn lanes(&self) -> impl Iterator<Item = usize> {
        let mask = self.mask;
        (0..LANES).filter(move |&i| mask >> i & 1 == 1)
    }

    /// How many lanes hold fragments.
    #[inline]
    #[must_use]
    pub fn count(&self) -> usize {
        self.mask.count_ones() as usize
    }

    /// Lane `i`'s triangle set-up.
    #[inline(always)]
    fn setup(&self, i: usize) -> &'a Setup {
        setup_of(self.setups, self.codes[if self.uniform { 0 } else { i }])
    }

    /// Index of lane `i`'s triangle in the drawn list.
    #[inline(always)]
    #[must_use]
    pub fn triangle(&self, i: usize) -> u32 {
        self.setup(i).triangle
    }

    /// Lane `i`'s triangle's vertices, in the order of `weights`.
    #[inline(always)]
    #[must_use]
    pub fn vertices(&self, i: usize) -> [u32; 3] {
        self.setup(i).vertices
    }

    /// Whether lane `i`'s triangle is seen from its back.
    #[inline(always)]
    #[must_use]
    pub fn back(&self, i: usize) -> bool {
        self.setup(i).back
    }

    /// Each lane's barycentric set-up (origin, plane, 1/w), gathered from
    /// its visibility entry.
    #[inline(always)]
    fn planes(&self) -> [Lanes; 9] {
        let mut planes = [[0f32; LANES]; 9];
        for (i, &code) in self.codes.iter().enumerate() {
            for (k, v) in plane_of(setup_of(self.setups, code)).into_iter().enumerate() {
                planes[k][i] = v;
            }
        }
        planes
    }

    /// Adds the fragment of visibility entry `code` at window point `window`
    /// after the last one (its weights are left to [`Self::resolve`]). The
    /// first fragment's entry fills the lanes not yet pushed, so that every
    /// lane names a set-up.
    #[inline(always)]
    fn push(&mut self, code: u32, window: [f32; 2], depth: f32) {
        let i = self.count();
        if i == 0 {
            self.codes = [code; LANES];
        }
        self.codes[i] = code;
        self.window[0][i] = window[0];
        self.window[1][i] = window[1];
        self.depth[i] = depth;
        self.mask |= 1 << i;
    }

    /// The lanes `mask` of the row group at pixels `x .. x + LANES` of GL
    /// row `y` as fragments of the one triangle of visibility entry `code`.
    #[inline(always)]
    fn uniform(setups: &'a [Vec<Setup>], code: u32, mask: u32, at: (usize, i32), depth: &[f32; LANES]) -> Self {
        let window = row_window(at);
        let v = plane_of(setup_of(setups, code));
        let planes = std::array::from_fn(|k| [v[k]; LANES]);
        Self { mask, uniform: true, setups, codes: [code; LANES], weights: weights(&window, &planes), window, depth: *depth }
    }

    /// The row group at pixels `x .. x + LANES` of GL row `y` whose
    /// visibility entries are `codes`; lane `first` holds a fragment, and
    /// lanes without one take its triangle.
    #[inline(always)]
    fn gather(setups: &'a [Vec<Setup>], codes: &[u32; LANES], first: usize, at: (usize, i32), depth: &[f32; LANES]) -> Self {
        let mut f = Self::empty(setups);
        for (i, &c) in codes.iter().enumerate() {
            f.mask |= u32::from(c != NONE) << i;
            f.codes[i] = if c == NONE { codes[first] } else { c };
        }
        f.window = row_window(at);
        f.depth = *depth;
        f.resolve();
        f
    }

    /// Computes `weights` from each lane's set-up.
    #[inline(always)]
    fn resolve(&mut self) {
        self.weights = weights(&self.window, &self.planes());
    }
}

/// A row group as the whole triangles it shows (one to [`BLEND_MAX`]) and
/// the lanes of each, for shaders that take such groups several at a time
/// ([`FragmentShader::shade_groups`]).
#[derive(Clone, Copy, Debug)]
pub struct Parts<'a> {
    setups: &'a [Vec<Setup>],
    /// Visibility entry and lanes of each triangle.
    part: [(u32, u32); BLEND_MAX],
    count: usize,
    /// Its first pixel (x) and GL row.
    at: (usize, i32),
    /// Normalised-device depth.
    depth: &'a Lanes,
}

/// One triangle of [`Parts`].
#[derive(Clone, Copy, Debug)]
pub struct Part {
    /// Its barycentric set-up: the first vertex's window position, the
    /// plane `λ1 = p[2]·dx + p[3]·dy`, `λ2 = p[4]·dx + p[5]·dy` (`dx, dy`
    /// from that position) and the corners' 1/w, as [`Fragments`] use it.
    pub plane: [f32; 9],
    /// Its vertices, in the order of the weights.
    pub vertices: [u32; 3],
    /// The lanes it holds.
    pub lanes: u32,
}

impl Parts<'_> {
    /// Window position of the pixel centres (GL: y up).
    #[inline(always)]
    #[must_use]
    pub fn window(&self) -> [Lanes; 2] {
        row_window(self.at)
    }

    /// How many triangles.
    #[inline(always)]
    #[must_use]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are none (never, in a group handed to a shader).
    #[inline(always)]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Triangle `p`.
    #[inline(always)]
    #[must_use]
    pub fn part(&self, p: usize) -> Part {
        let (code, lanes) = self.part[p];
        let s = setup_of(self.setups, code);
        Part { plane: plane_of(s), vertices: s.vertices, lanes }
    }
}

/// Perspective-correct vertex weights at `window` for barycentric set-ups
/// `p` (origin, plane, 1/w), lane by lane.
#[inline(always)]
fn weights(window: &[Lanes; 2], p: &[Lanes; 9]) -> [Lanes; 3] {
    let mut out = [[0f32; LANES]; 3];
    for i in 0..LANES {
        let (dx, dy) = (window[0][i] - p[0][i], window[1][i] - p[1][i]);
        let l1 = p[2][i] * dx + p[3][i] * dy;
        let l2 = p[4][i] * dx + p[5][i] * dy;
        let (a, b, c) = ((1.0 - l1 - l2) * p[6][i], l1 * p[7][i], l2 * p[8][i]);
        let s = 1.0 / (a + b + c);
        out[0][i] = a * s;
        out[1][i] = b * s;
        out[2][i] = c * s;
    }
    out
}

/// The fragment stage.
pub trait FragmentShader: Sync {
    /// Colours (RGBA, one lane per fragment) of `fragments`; lanes outside
    /// `fragments.mask` are ignored.
    fn shade(&self, fragments: &Fragments<'_>) -> [Lanes; 4];

    /// Whether the shader takes row groups of whole triangles [`GROUPS`] at
    /// a time ([`Self::shade_groups`]) rather than one [`Self::shade`] per
    /// triangle (the default).
    #[inline(always)]
    fn shades_groups(&self) -> bool {
        false
    }

    /// Colours of [`GROUPS`] row groups of whole triangles, for a shader
    /// that [`Self::shades_groups`]. The default shades each triangle of
    /// each group with [`Self::shade`].
    #[inline(always)]
    fn shade_groups(&self, groups: &[Parts<'_>; GROUPS]) -> [[Lanes; 4]; GROUPS] {
        by_triangle(self, groups)
    }
}

/// [`FragmentShader::shade_groups`] by [`FragmentShader::shade`], one call
/// per triangle of each group.
#[inline(always)]
pub fn by_triangle<S: FragmentShader + ?Sized>(shader: &S, groups: &[Parts<'_>; GROUPS]) -> [[Lanes; 4]; GROUPS] {
    groups.map(|g| {
        let mut colors = [[0f32; LANES]; 4];
        for &(code, lanes) in &g.part[..g.count] {
            let c = shader.shade(&Fragments::uniform(g.setups, code, lanes, g.at, g.depth));
            for k in 0..4 {
                for i in 0..LANES {
                    colors[k][i] = if lanes >> i & 1 == 1 { c[k][i] } else { colors[k][i] };
                }
            }
        }
        colors
    })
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

    #[inline(always)]
    fn from_lanes(c: &[Lanes; 4], out: &mut [Self; LANES]) {
        let [r, g, b, a] = *c;
        let packed: [u32; LANES] = std::array::from_fn(|i| unorm8(r[i]) | unorm8(g[i]) << 8 | unorm8(b[i]) << 16 | unorm8(a[i]) << 24);
        *out = packed.map(u32::to_le_bytes);
    }
}

/// `round_half_even(clamp(x, 0, 1)·255)` (NaN → 0): adding 2²³ rounds half
/// to even in the default rounding mode and leaves the integer in the low
/// mantissa bits, without a library call or a float-to-integer conversion.
#[inline(always)]
#[allow(clippy::manual_clamp)] // `clamp` would keep NaN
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

/// The lanes of `codes` equal to `code`, as bits: SSE2 compares and mask
/// extraction (the compiler does not find them in the lane loop).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
#[allow(unsafe_code)]
fn lanes_of(codes: &[u32; LANES], code: u32) -> u32 {
    use std::arch::x86_64::{_mm_castsi128_ps, _mm_cmpeq_epi32, _mm_movemask_ps, _mm_set1_epi32, _mm_setr_epi32};
    const _: () = assert!(LANES == 8);
    let c = codes.map(|x| x as i32);
    // SAFETY: SSE2 is part of every x86-64 processor.
    unsafe {
        let key = _mm_set1_epi32(code as i32);
        let half = |h: usize| _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_setr_epi32(c[4 * h], c[4 * h + 1], c[4 * h + 2], c[4 * h + 3]), key))) as u32;
        half(0) | half(1) << 4
    }
}

/// The lanes of `codes` equal to `code`, as bits.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn lanes_of(codes: &[u32; LANES], code: u32) -> u32 {
    codes.iter().enumerate().fold(0u32, |m, (i, &c)| m | u32::from(c == code) << i)
}

/// The depth test (`LESS`) of triangle `id` over pixels `a .. b` of a tile
/// row whose first pixel is `x0` (`depths`, `ids`: the row, [`TILE_W`]
/// pixels), depth `z_row + dzdx·(x + fx)` at pixel `x`: eight aligned
/// pixels at a time, the span's ends by lane mask — no scalar remainder,
/// whose varying trip count the processor mispredicts. The same arithmetic
/// as the portable loop, so the same depths bit for bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(unsafe_code)]
fn depth_test_avx2(depths: &mut [f32], ids: &mut [u32], x0: i32, (a, b): (i32, i32), (z_row, dzdx, fx): (f32, f32, f32), id: u32) {
    use std::arch::x86_64::{
        _mm256_add_epi32, _mm256_add_ps, _mm256_and_ps, _mm256_and_si256, _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_cmpgt_epi32, _mm256_cvtepi32_ps,
        _mm256_loadu_ps, _mm256_mul_ps, _mm256_set1_epi32, _mm256_set1_ps, _mm256_setr_epi32, _mm256_storeu_ps, _CMP_LT_OQ,
    };
    assert!(depths.len() == TILE_W && ids.len() == TILE_W && x0 <= a && a < b && b <= x0 + TILE_W as i32);
    let lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    let (from, to) = (_mm256_set1_epi32(a - 1), _mm256_set1_epi32(b));
    let (z_row, dzdx, fx, id) = (_mm256_set1_ps(z_row), _mm256_set1_ps(dzdx), _mm256_set1_ps(fx), _mm256_castsi256_ps(_mm256_set1_epi32(id as i32)));
    for g in (a - x0) as usize / LANES..=(b - 1 - x0) as usize / LANES {
        let x = _mm256_add_epi32(_mm256_set1_epi32(x0 + (g * LANES) as i32), lane);
        let inside = _mm256_castsi256_ps(_mm256_and_si256(_mm256_cmpgt_epi32(x, from), _mm256_cmpgt_epi32(to, x)));
        let z = _mm256_add_ps(z_row, _mm256_mul_ps(dzdx, _mm256_add_ps(_mm256_cvtepi32_ps(x), fx)));
        // SAFETY: group g lies within the row (checked above: the span is in the tile).
        unsafe {
            let (dp, ip) = (depths.as_mut_ptr().add(g * LANES), ids.as_mut_ptr().add(g * LANES).cast::<f32>());
            let d = _mm256_loadu_ps(dp);
            let closer = _mm256_and_ps(inside, _mm256_cmp_ps::<_CMP_LT_OQ>(z, d));
            _mm256_storeu_ps(dp, _mm256_blendv_ps(d, z, closer));
            _mm256_storeu_ps(ip, _mm256_blendv_ps(_mm256_loadu_ps(ip), id, closer));
        }
    }
}

/// Converts `colors` and writes them into the lanes `lanes` of `pixels`.
#[inline(always)]
fn merge<P: Pixel>(pixels: &mut [P; LANES], colors: &[Lanes; 4], lanes: u32) {
    let mut part = *pixels;
    P::from_lanes(colors, &mut part);
    for (i, (s, p)) in pixels.iter_mut().zip(part).enumerate() {
        *s = if lanes >> i & 1 == 1 { p } else { *s };
    }
}

/// Writes a group's pixels into `out` (the group's pixels in the image: all
/// [`LANES`], or fewer at a tile's right edge) — a whole group as one
/// fixed-size store, not a `memcpy` call.
#[inline(always)]
fn store<P: Pixel>(out: &mut [P], shaded: &[P; LANES]) {
    if let Ok(out) = <&mut [P; LANES]>::try_from(&mut *out) {
        *out = *shaded;
    } else {
        out.copy_from_slice(&shaded[..out.len()]);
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
    /// Which build of the lane loops draws.
    pub build: crate::simd::Build,
}

/// Reusable buffers of the tiled rasteriser.
#[derive(Default)]
pub struct Rasterizer {
    setups: Vec<Vec<Setup>>,
    bins: Vec<Vec<Vec<u32>>>,
    /// This frame's bands by decreasing work: (triangles binned, band).
    order: Vec<(usize, usize)>,
}

/// One worker's tile buffers.
struct Scratch {
    depth: Vec<f32>,
    id: Vec<u32>,
    color: Vec<[f32; 4]>,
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
        // (Few triangles: one worker sets them all up; splitting costs more.)
        let min_len = if triangles.len() < SMALL { CHUNKS } else { 1 };
        self.setups.par_iter_mut().zip(self.bins.par_iter_mut()).enumerate().with_min_len(min_len).for_each(|(chunk, (setups, bins))| {
            setups.clear();
            bins.resize_with(tiles, Vec::new);
            bins.truncate(tiles);
            bins.iter_mut().for_each(Vec::clear);
            let start = (chunk * per_chunk).min(triangles.len());
            let end = (start + per_chunk).min(triangles.len());
            target.build.run(|| {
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
        });
        // Bands by decreasing work (triangles binned), handed to the workers
        // one at a time: the last bands, whose end is the frame's, are
        // small, so the workers finish together.
        self.order.clear();
        self.order.extend((0..bands).map(|band| (self.bins.iter().map(|b| b[band * tiles_x..][..tiles_x].iter().map(Vec::len).sum::<usize>()).sum::<usize>(), band)));
        self.order.sort_unstable_by(|a, b| b.cmp(a));
        let rows: Vec<Mutex<Option<&mut [P]>>> = image.chunks_mut(w * TILE_H).map(|rows| Mutex::new(Some(rows))).collect();
        let next = AtomicUsize::new(0);
        let pass = Pass { setups: &self.setups, bins: &self.bins, target, shader, offsets, tiles_x };
        rayon::broadcast(|_| {
            let mut scratch = Scratch {
                depth: vec![0.0; TILE_W * TILE_H * offsets.len()],
                id: vec![NONE; TILE_W * TILE_H * offsets.len()],
                // (Resolved colours: only multisampled tiles need them.)
                color: if offsets.len() > 1 { vec![[0.0; 4]; TILE_W * TILE_H] } else { Vec::new() },
            };
            while let Some(&(_, band)) = self.order.get(next.fetch_add(1, Ordering::Relaxed)) {
                let rows = rows[band].lock().map(|mut r| r.take()).ok().flatten().expect("each band is taken once");
                pass.band(&mut scratch, band, rows);
            }
        });
    }
}

/// What every tile of a frame shares.
struct Pass<'a, S> {
    setups: &'a [Vec<Setup>],
    bins: &'a [Vec<Vec<u32>>],
    target: &'a Target,
    shader: &'a S,
    offsets: &'a [(i64, i64)],
    tiles_x: usize,
}

impl<S: FragmentShader> Pass<'_, S> {
    /// Draws band `band` of tiles (output rows `band·TILE_H ..`, `rows`),
    /// with the AVX2 build where the target asks for it. (Not through
    /// [`crate::simd::Build::run`]: a closure this large would not be inlined
    /// into the AVX2 function, and so would not be compiled for AVX2.)
    #[allow(unsafe_code)]
    fn band<P: Pixel>(&self, scratch: &mut Scratch, band: usize, rows: &mut [P]) {
        #[cfg(target_arch = "x86_64")]
        if self.target.build.avx2() {
            // SAFETY: the AVX2 build is chosen only where the processor has the features `band_avx2` is compiled for.
            unsafe { self.band_avx2(scratch, band, rows) };
            return;
        }
        self.band_inline::<P, false>(scratch, band, rows);
    }

    /// [`Self::band_inline`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn band_avx2<P: Pixel>(&self, scratch: &mut Scratch, band: usize, rows: &mut [P]) {
        self.band_inline::<P, true>(scratch, band, rows);
    }

    /// A band of tiles; `AVX2`: inlined into [`Self::band_avx2`], so the
    /// depth test may use AVX2 intrinsics.
    #[inline(always)]
    fn band_inline<P: Pixel, const AVX2: bool>(&self, scratch: &mut Scratch, band: usize, rows: &mut [P]) {
        let (w, h) = (self.target.width as usize, self.target.height as usize);
        let rows_here = rows.len() / w;
        // The band's first output row is GL row `top`.
        let top = (h - 1 - band * TILE_H) as i32;
        let plane = TILE_W * TILE_H;
        for tx in 0..self.tiles_x {
            let (x0, x1) = (tx * TILE_W, ((tx + 1) * TILE_W).min(w));
            let tile = band * self.tiles_x + tx;
            if self.bins.iter().all(|b| b[tile].is_empty()) {
                let clear = P::from_rgba(self.target.background);
                for r in 0..rows_here {
                    rows[r * w + x0..r * w + x1].fill(clear);
                }
                continue;
            }
            scratch.depth.fill(f32::INFINITY);
            scratch.id.fill(NONE);
            for (chunk, chunk_bins) in self.bins.iter().enumerate() {
                for &index in &chunk_bins[tile] {
                    let s = &self.setups[chunk][index as usize];
                    let id = entry(chunk, index);
                    let y_lo = s.bounds[2].max(top - rows_here as i32 + 1);
                    let y_hi = s.bounds[3].min(top);
                    let (bx0, bx1) = (s.bounds[0].max(x0 as i32), s.bounds[1].min(x1 as i32 - 1));
                    for (k, &(ox, oy)) in self.offsets.iter().enumerate() {
                        for (y, (a, b)) in (y_lo..=y_hi).zip(s.spans(y_lo, bx0, bx1, (ox, oy))) {
                            if a >= b {
                                continue;
                            }
                            let row = (top - y) as usize * TILE_W;
                            let dy = y as f32 + 0.5 + oy as f32 / 256.0 - s.origin[1];
                            let z_row = s.depth[0] + s.depth[2] * dy;
                            let fx = 0.5 + ox as f32 / 256.0 - s.origin[0];
                            #[cfg(target_arch = "x86_64")]
                            if AVX2 {
                                let row = k * plane + row;
                                let (depths, ids) = (&mut scratch.depth[row..row + TILE_W], &mut scratch.id[row..row + TILE_W]);
                                // SAFETY: AVX2 is only set in `band_avx2`, which runs where the processor has it.
                                #[allow(unsafe_code)]
                                unsafe { depth_test_avx2(depths, ids, x0 as i32, (a, b), (z_row, s.depth[1], fx), id) };
                                continue;
                            }
                            let span = k * plane + row + (a as usize - x0)..k * plane + row + (b as usize - x0);
                            // The depth test, without branches (it vectorises).
                            let (depths, ids) = (&mut scratch.depth[span.clone()], &mut scratch.id[span]);
                            for (j, (d, i)) in depths.iter_mut().zip(ids.iter_mut()).enumerate() {
                                let z = z_row + s.depth[1] * ((a + j as i32) as f32 + fx);
                                let closer = z < *d;
                                *d = if closer { z } else { *d };
                                *i = if closer { id } else { *i };
                            }
                        }
                    }
                }
            }
            if self.offsets.len() == 1 {
                self.shade_tile_single(scratch, (x0, x1), top, rows_here, rows, w);
            } else {
                self.shade_tile(scratch, (x0, x1), top, rows_here);
                for r in 0..rows_here {
                    let out = &mut rows[r * w + x0..r * w + x1];
                    for (o, c) in out.iter_mut().zip(&scratch.color[r * TILE_W..]) {
                        *o = P::from_rgba(*c);
                    }
                }
            }
        }
    }

    /// Shades a rasterised single-sample tile straight into the image rows,
    /// eight neighbouring pixels at a time: a group that shows at most
    /// [`BLEND_MAX`] triangles is queued for a shader that takes such groups
    /// [`GROUPS`] at a time ([`FragmentShader::shade_groups`]), or else is
    /// shaded once per triangle with its set-up shared by all lanes, and the
    /// results are merged lane by lane; a group of more triangles gathers
    /// each lane's own.
    #[inline(always)]
    fn shade_tile_single<P: Pixel>(&self, scratch: &mut Scratch, (x0, x1): (usize, usize), top: i32, rows: usize, image: &mut [P], w: usize) {
        let clear = P::from_rgba(self.target.background);
        let Scratch { depth, id, .. } = scratch;
        // Groups of whole triangles waiting for a shader that takes them
        // GROUPS at a time: the group, where its pixels go, how many, which.
        let batching = self.shader.shades_groups();
        let empty = Parts { setups: self.setups, part: [(0, 0); BLEND_MAX], count: 0, at: (0, 0), depth: &[0.0; LANES] };
        let (mut batch, mut targets) = ([empty; GROUPS], [(0, 0, 0); GROUPS]);
        let mut queued = 0;
        for r in 0..rows {
            let y = top - r as i32;
            for x in (x0..x1).step_by(LANES) {
                let pixel = r * TILE_W + x - x0;
                let codes: &[u32; LANES] = id[pixel..pixel + LANES].try_into().expect("tiles are whole groups wide");
                let out = &mut image[r * w + x..r * w + (x + LANES).min(x1)];
                let lanes_of = |code: u32| lanes_of(codes, code);
                let covered = !lanes_of(NONE) & ((1 << LANES) - 1);
                if covered == 0 {
                    out.fill(clear);
                    continue;
                }
                let depths: &[f32; LANES] = depth[pixel..pixel + LANES].try_into().expect("tiles are whole groups wide");
                // The group's first BLEND_MAX triangles and their lanes (`left`: the lanes of any more).
                // Without branches: a part with no lanes left takes lane 0's entry and no lanes.
                // (Written where the batch keeps them: a copy made from
                // these word stores would stall on store forwarding.)
                let mut left = covered;
                let slot = &mut batch[queued];
                let mut n = 0;
                for part in &mut slot.part {
                    let code = codes[left.trailing_zeros() as usize % LANES];
                    let lanes = lanes_of(code) & left;
                    *part = (code, lanes);
                    n += usize::from(lanes != 0);
                    left &= !lanes;
                }
                if batching && left == 0 {
                    // Queued; shaded with the next GROUPS − 1.
                    (slot.count, slot.at, slot.depth) = (n, (x, y), depths);
                    targets[queued] = (r * w + x, out.len(), covered);
                    queued += 1;
                    if queued == GROUPS {
                        self.flush(&mut batch, &targets, queued, image, clear);
                        queued = 0;
                    }
                    continue;
                }
                // Shaded, then merged into the group's pixels by lanes.
                let mut shaded = [clear; LANES];
                if left == 0 {
                    for &(code, lanes) in &batch[queued].part[..n] {
                        merge(&mut shaded, &self.shader.shade(&Fragments::uniform(self.setups, code, lanes, (x, y), depths)), lanes);
                    }
                } else {
                    merge(&mut shaded, &self.shader.shade(&Fragments::gather(self.setups, codes, covered.trailing_zeros() as usize, (x, y), depths)), covered);
                }
                store(out, &shaded);
            }
        }
        if queued > 0 {
            self.flush(&mut batch, &targets, queued, image, clear);
        }
    }

    /// Shades the first `queued` groups of `batch` (the rest repeat the
    /// first) and writes them into `image` where `targets` say (first
    /// pixel, pixels, covered lanes).
    #[inline(always)]
    fn flush<P: Pixel>(&self, batch: &mut [Parts<'_>; GROUPS], targets: &[(usize, usize, u32); GROUPS], queued: usize, image: &mut [P], clear: P) {
        for g in queued..GROUPS {
            batch[g] = batch[0];
        }
        let colors = self.shader.shade_groups(batch);
        for (&(start, len, covered), c) in targets[..queued].iter().zip(&colors) {
            let mut shaded = [clear; LANES];
            merge(&mut shaded, c, covered);
            store(&mut image[start..start + len], &shaded);
        }
    }

    /// Shades a rasterised multisampled tile into `scratch.color`: each
    /// distinct triangle of a pixel once, at the pixel centre, weighted by
    /// the samples it covers.
    #[inline(always)]
    fn shade_tile(&self, scratch: &mut Scratch, (x0, x1): (usize, usize), top: i32, rows: usize) {
        let plane = TILE_W * TILE_H;
        let samples = self.offsets.len();
        let share = 1.0 / samples as f32;
        let Scratch { depth, id, color } = scratch;
        let (mut fragments, mut targets) = (Fragments::empty(self.setups), [(0u16, 0f32); LANES]);
        let (fragments, targets) = (&mut fragments, &mut targets);
        let accumulate = |fragments: &mut Fragments<'_>, targets: &[(u16, f32); LANES], color: &mut [[f32; 4]]| {
            let n = fragments.count();
            fragments.resolve();
            let c = self.shader.shade(fragments);
            fragments.mask = 0;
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
                    targets[fragments.count()] = (pixel as u16, weight);
                    fragments.push(code, [x as f32 + 0.5, y as f32 + 0.5], depth[k * plane + pixel]);
                    if fragments.count() == LANES {
                        accumulate(fragments, targets, color);
                    }
                }
                if uncovered > 0 {
                    let weight = share * uncovered as f32;
                    for k in 0..4 {
                        color[pixel][k] += weight * self.target.background[k];
                    }
                }
            }
        }
        if fragments.mask != 0 {
            accumulate(fragments, targets, color);
        }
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
        let setups = vec![vec![s]];
        let mut f = Fragments::empty(&setups);
        f.push(entry(0, 0), [2.5, 4.5], 0.0);
        assert_eq!(f.count(), 1);
        f.resolve();
        let (l1, l2) = (2.0 / 8.0, 4.0 / 8.0);
        let p = [(1.0 - l1 - l2) * 1.0, l1 * 2.0, l2 * 4.0];
        let sum: f32 = p.iter().sum();
        for k in 0..3 {
            assert!((f.weights[k][0] - p[k] / sum).abs() < 1e-6, "{k}: {} vs {}", f.weights[k][0], p[k] / sum);
        }
    }

    /// Colours from the weights and the triangle; queues groups or not.
    struct Probe(bool);

    impl FragmentShader for Probe {
        fn shade(&self, f: &Fragments<'_>) -> [Lanes; 4] {
            let tri = std::array::from_fn(|i| f.triangle(i) as f32);
            [f.weights[0], f.weights[1], f.weights[2], tri]
        }

        fn shades_groups(&self) -> bool {
            self.0
        }
    }

    #[test]
    fn queued_groups_shaded_by_triangle_draw_what_single_calls_draw() {
        // A fan of thin triangles, so that many row groups show two or three.
        let (w, h) = (70, 40);
        let mut v = vec![ScreenVertex { fixed: [35 * 256, 20 * 256], win: [35.5, 20.5], z: 0.0, rw: 1.0 }];
        let n = 24;
        for k in 0..=n {
            let a = std::f32::consts::TAU * k as f32 / n as f32;
            let (x, y) = (35.5 + 40.0 * a.cos(), 20.5 + 40.0 * a.sin());
            v.push(ScreenVertex { fixed: [((x - 0.5) * 256.0).round() as i64, ((y - 0.5) * 256.0).round() as i64], win: [x, y], z: 0.5 * a.sin(), rw: 1.0 / (2.0 + a.cos()) });
        }
        let tris: Vec<[u32; 3]> = (1..=n as u32).map(|k| [0, k, k + 1]).collect();
        let target = Target { width: w, height: h, cull: Cull::Back, samples: 1, background: [0.0; 4], build: crate::simd::Build::best() };
        let draw = |queued: bool| {
            let mut image = vec![[-1f32; 4]; (w * h) as usize];
            Rasterizer::new().draw(&v, &tris, &target, &Probe(queued), &mut image);
            image
        };
        let (single, queued) = (draw(false), draw(true));
        assert!(single.iter().all(|c| c[0] >= 0.0), "every pixel drawn or cleared");
        assert!(single.iter().filter(|c| c[3] > 0.0).count() > 1000);
        assert!(single == queued, "the queued groups differ on {} pixels", single.iter().zip(&queued).filter(|(a, b)| a != b).count());
    }
}
