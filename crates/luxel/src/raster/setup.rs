//! From clip space to the screen, and triangle set-up: OpenGL's
//! rasterisation rules as ../shared/reference/gl/README.md gives them for
//! llvmpipe.
//!
//! 1. `rw = 1/clip.w`, `ndc = clip.xy · rw` (float32);
//! 2. viewport with a fused multiply-add: `win = fma(ndc, W/2, W/2)`;
//! 3. snap to 8 sub-pixel bits: `round_half_even((win − ½)·256)`, so that
//!    pixel centres lie at multiples of 256;
//! 4. the signed fixed-point area decides the facing (counter-clockwise,
//!    positive area, is front);
//! 5. a pixel (or sample) is covered when every exact integer edge function
//!    is > 0; on a tie (= 0) the top-left rule applies in GL's y-up window
//!    space: left edges and horizontal edges with the interior above own it.
//!
//! Interpolation uses screen-space barycentrics at the pixel centre from the
//! *unsnapped* window coordinates, corrected by 1/w.

/// Sub-pixel steps per pixel (8 bits).
pub const SUBPIXEL: i64 = 256;

/// A vertex in window space: GL's y-up pixels, (0, 0) the lower-left corner.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    /// Snapped position, 1/256 pixel, relative to pixel centres.
    pub fixed: [i64; 2],
    /// Unsnapped window position.
    pub win: [f32; 2],
    /// Normalised-device depth `clip.z/clip.w`.
    pub z: f32,
    /// `1/clip.w`.
    pub rw: f32,
}

impl ScreenVertex {
    /// Rules 1–3 for a clip-space position in a `width × height` viewport.
    #[inline]
    #[must_use]
    pub fn new(clip: [f32; 4], width: u32, height: u32) -> Self {
        let (hw, hh) = (width as f32 / 2.0, height as f32 / 2.0);
        let rw = 1.0 / clip[3];
        let ndc = [clip[0] * rw, clip[1] * rw];
        let win = [ndc[0].mul_add(hw, hw), ndc[1].mul_add(hh, hh)];
        let snap = |v: f32| ((v - 0.5) * SUBPIXEL as f32).round_ties_even() as i64;
        Self { fixed: [snap(win[0]), snap(win[1])], win, z: clip[2] * rw, rw }
    }
}

/// Which triangles are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cull {
    /// Both faces (back faces are turned round for rasterisation).
    None,
    /// Only counter-clockwise (front) faces, as `glCullFace(GL_BACK)`.
    Back,
}

/// A triangle ready for the tiles: exact edge functions, its pixel bounds,
/// a depth plane and the barycentric plane.
#[derive(Clone, Copy, Debug, Default)]
pub struct Setup {
    /// Index of the triangle in the drawn list.
    pub triangle: u32,
    /// The vertex indices, in the (counter-clockwise) order used below.
    pub vertices: [u32; 3],
    /// Whether the triangle was turned round (it is back-facing).
    pub back: bool,
    /// Edge functions `E = a·x + b·y + c` in sub-pixel units, `c` already
    /// lowered by one on edges that do not own their ties, so that a sample
    /// is inside when `E ≥ 0` on all three.
    pub edges: [[i64; 3]; 3],
    /// Pixel bounds (GL window pixels, inclusive): x0, x1, y0, y1.
    pub bounds: [i32; 4],
    /// First vertex's window position.
    pub origin: [f32; 2],
    /// Depth at `origin` and its slopes per pixel in x and y.
    pub depth: [f32; 3],
    /// `λ1 = bary[0]·dx + bary[1]·dy`, `λ2 = bary[2]·dx + bary[3]·dy` with
    /// `(dx, dy)` from `origin`.
    pub bary: [f32; 4],
    /// `1/w` of the three vertices.
    pub rw: [f32; 3],
}

impl Setup {
    /// Sets up triangle `triangle` over `vertices` (indices `v`) clipped to
    /// the pixel rectangle `[0, width) × [0, height)`; `None` when it is
    /// culled, has no area or covers no sample. `margin` (sub-pixel units)
    /// is how far samples lie from pixel centres (0 without multisampling).
    #[inline]
    #[must_use]
    pub fn new(triangle: u32, v: [u32; 3], vertices: &[ScreenVertex], cull: Cull, width: u32, height: u32, margin: i64) -> Option<Self> {
        let [mut a, mut b, c] = v.map(|i| &vertices[i as usize]);
        let mut order = v;
        let edge = |p: &ScreenVertex, q: &ScreenVertex, x: i64, y: i64| (q.fixed[0] - p.fixed[0]) * (y - p.fixed[1]) - (q.fixed[1] - p.fixed[1]) * (x - p.fixed[0]);
        let area = edge(a, b, c.fixed[0], c.fixed[1]);
        let back = area < 0;
        if area == 0 || (back && cull == Cull::Back) {
            return None;
        }
        if back {
            std::mem::swap(&mut a, &mut b);
            order.swap(0, 1);
        }
        let lo_x = a.fixed[0].min(b.fixed[0]).min(c.fixed[0]);
        let hi_x = a.fixed[0].max(b.fixed[0]).max(c.fixed[0]);
        let lo_y = a.fixed[1].min(b.fixed[1]).min(c.fixed[1]);
        let hi_y = a.fixed[1].max(b.fixed[1]).max(c.fixed[1]);
        let x0 = (lo_x - margin + SUBPIXEL - 1).div_euclid(SUBPIXEL).max(0);
        let x1 = (hi_x + margin).div_euclid(SUBPIXEL).min(i64::from(width) - 1);
        let y0 = (lo_y - margin + SUBPIXEL - 1).div_euclid(SUBPIXEL).max(0);
        let y1 = (hi_y + margin).div_euclid(SUBPIXEL).min(i64::from(height) - 1);
        if x0 > x1 || y0 > y1 {
            return None;
        }
        // E(x, y) for the edge p → q: (qx − px)(y − py) − (qy − py)(x − px).
        let coefficients = |p: &ScreenVertex, q: &ScreenVertex| {
            let (dx, dy) = (q.fixed[0] - p.fixed[0], q.fixed[1] - p.fixed[1]);
            // A left edge (going down) or a horizontal edge with the interior
            // above (going right) owns the samples on it.
            let owns = dy < 0 || (dy == 0 && dx > 0);
            [-dy, dx, dy * p.fixed[0] - dx * p.fixed[1] - i64::from(!owns)]
        };
        let edges = [coefficients(a, b), coefficients(b, c), coefficients(c, a)];
        // Barycentrics and depth from the unsnapped window coordinates.
        let (d1, d2) = ([b.win[0] - a.win[0], b.win[1] - a.win[1]], [c.win[0] - a.win[0], c.win[1] - a.win[1]]);
        let det = d1[0] * d2[1] - d1[1] * d2[0];
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let bary = [d2[1] * inv, -d2[0] * inv, -d1[1] * inv, d1[0] * inv];
        let (dz1, dz2) = (b.z - a.z, c.z - a.z);
        let depth = [a.z, dz1 * bary[0] + dz2 * bary[2], dz1 * bary[1] + dz2 * bary[3]];
        Some(Self {
            triangle,
            vertices: order,
            back,
            edges,
            bounds: [x0 as i32, x1 as i32, y0 as i32, y1 as i32],
            origin: a.win,
            depth,
            bary,
            rw: [a.rw, b.rw, c.rw],
        })
    }

    /// The covered pixels of GL row `y` within `[x_lo, x_hi]` for a sample
    /// offset `(ox, oy)` in sub-pixel units from the pixel centre: the
    /// half-open range of x, empty when `start ≥ end`.
    #[inline]
    #[must_use]
    pub fn span(&self, y: i32, x_lo: i32, x_hi: i32, (ox, oy): (i64, i64)) -> (i32, i32) {
        let (mut lo, mut hi) = (i64::from(x_lo), i64::from(x_hi));
        let sy = i64::from(y) * SUBPIXEL + oy;
        for [a, b, c] in self.edges {
            // a·(x·256 + ox) + b·sy + c ≥ 0, as a bound on the pixel index x.
            let step = a * SUBPIXEL;
            let rest = a * ox + b * sy + c;
            match step.signum() {
                1 => lo = lo.max(-rest.div_euclid(step)),
                -1 => hi = hi.min(rest.div_euclid(-step)),
                _ if rest < 0 => return (0, 0),
                _ => {}
            }
        }
        (lo as i32, (hi + 1).max(lo) as i32)
    }

    /// The spans of [`Self::span`] for the GL rows `y, y + 1, …` in turn,
    /// stepped exactly in integers (no division per row).
    #[inline]
    #[must_use]
    pub fn spans(&self, y: i32, x_lo: i32, x_hi: i32, (ox, oy): (i64, i64)) -> Spans {
        let sy = i64::from(y) * SUBPIXEL + oy;
        // (Not `map`: it is not inlined into the tile loop.)
        let step = |[a, b, c]: [i64; 3]| {
            let rest = a * ox + b * sy + c;
            let (m, inc) = ((a * SUBPIXEL).abs(), b * SUBPIXEL);
            if m == 0 {
                return EdgeStep { side: 0, q: rest, r: 0, m: 1, dq: inc, dr: 0 };
            }
            EdgeStep { side: a.signum() as i8, q: rest.div_euclid(m), r: rest.rem_euclid(m), m, dq: inc.div_euclid(m), dr: inc.rem_euclid(m) }
        };
        let edges = [step(self.edges[0]), step(self.edges[1]), step(self.edges[2])];
        Spans { edges, x_lo: i64::from(x_lo), x_hi: i64::from(x_hi) }
    }
}

/// One edge function along a column of rows: `⌊rest/m⌋` as quotient `q`
/// and remainder `r ∈ [0, m)`, advanced by `inc = dq·m + dr` per row.
/// `side` 1 bounds x from below (`x ≥ −q`), −1 from above (`x ≤ q`); 0 is
/// a horizontal edge, inside while `q` (= rest) is ≥ 0.
#[derive(Clone, Copy, Debug)]
struct EdgeStep {
    side: i8,
    q: i64,
    r: i64,
    m: i64,
    dq: i64,
    dr: i64,
}

/// Row after row, the covered pixels of a triangle ([`Setup::spans`]).
#[derive(Clone, Copy, Debug)]
pub struct Spans {
    edges: [EdgeStep; 3],
    x_lo: i64,
    x_hi: i64,
}

impl Iterator for Spans {
    type Item = (i32, i32);

    /// This row's half-open range of x (empty when `start ≥ end`); moves to the next row.
    #[inline]
    fn next(&mut self) -> Option<(i32, i32)> {
        let (mut lo, mut hi, mut inside) = (self.x_lo, self.x_hi, true);
        for e in &mut self.edges {
            match e.side {
                1 => lo = lo.max(-e.q),
                -1 => hi = hi.min(e.q),
                _ => inside &= e.q >= 0,
            }
            e.q += e.dq;
            e.r += e.dr;
            if e.r >= e.m {
                e.r -= e.m;
                e.q += 1;
            }
        }
        if !inside {
            return Some((0, 0));
        }
        Some((lo as i32, (hi + 1).max(lo) as i32))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32, y: f32) -> ScreenVertex {
        ScreenVertex { fixed: [((x - 0.5) * 256.0) as i64, ((y - 0.5) * 256.0) as i64], win: [x, y], z: 0.0, rw: 1.0 }
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_each_pixel_once() {
        // A square split along its diagonal, corners on pixel centres.
        let v = [vertex(0.5, 0.5), vertex(8.5, 0.5), vertex(8.5, 8.5), vertex(0.5, 8.5)];
        let tris = [[0, 1, 2], [0, 2, 3]];
        let mut count = [[0; 10]; 10];
        for (t, tri) in tris.iter().enumerate() {
            let s = Setup::new(t as u32, *tri, &v, Cull::Back, 10, 10, 0).unwrap();
            for y in 0..10 {
                let (x0, x1) = s.span(y, 0, 9, (0, 0));
                for x in x0..x1 {
                    count[y as usize][x as usize] += 1;
                }
            }
        }
        // Top-left rule: the left and bottom edges (y-up) own their pixels.
        for y in 0..10 {
            for x in 0..10 {
                let want = i32::from((0..8).contains(&x) && (0..8).contains(&y));
                assert_eq!(count[y][x], want, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn stepped_spans_are_the_divided_ones() {
        // Pseudo-random triangles with sub-pixel corners, every sample offset.
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as i64
        };
        for _ in 0..2000 {
            let v: Vec<ScreenVertex> = (0..3)
                .map(|_| {
                    let (fx, fy) = (next() % (40 * 256) - 4 * 256, next() % (40 * 256) - 4 * 256);
                    let (x, y) = (fx as f32 / 256.0 + 0.5, fy as f32 / 256.0 + 0.5);
                    ScreenVertex { fixed: [fx, fy], win: [x, y], z: 0.0, rw: 1.0 }
                })
                .collect();
            let Some(s) = Setup::new(0, [0, 1, 2], &v, Cull::None, 32, 32, 96) else { continue };
            let (lo, hi) = (s.bounds[0] + (next() % 3) as i32, s.bounds[1]);
            for offset in [(0, 0), (-32, 96), (96, 32), (-96, -32), (32, -96)] {
                let walked = s.spans(s.bounds[2], lo, hi, offset);
                for (y, (a, b)) in (s.bounds[2]..=s.bounds[3]).zip(walked) {
                    let (c, d) = s.span(y, lo, hi, offset);
                    assert!((a >= b && c >= d) || (a, b) == (c, d), "row {y}, offset {offset:?}: {a}..{b} against {c}..{d}");
                }
            }
        }
    }

    #[test]
    fn back_faces_are_culled_or_turned_round() {
        let v = [vertex(0.5, 0.5), vertex(4.5, 4.5), vertex(4.5, 0.5)];
        assert!(Setup::new(0, [0, 1, 2], &v, Cull::Back, 8, 8, 0).is_none());
        let s = Setup::new(0, [0, 1, 2], &v, Cull::None, 8, 8, 0).unwrap();
        assert!(s.back);
        // Turned round: counter-clockwise vertex order, covering its inside.
        assert_eq!(s.vertices, [1, 0, 2]);
        let (x0, x1) = s.span(1, 0, 7, (0, 0));
        assert!(x0 < x1 && (x0..x1).contains(&3));
    }
}
