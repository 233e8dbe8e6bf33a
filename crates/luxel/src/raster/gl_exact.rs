//! The lecture's GLSL Phong shader as OpenGL runs it: the classic
//! camera-space vertex shader and the fragment shader (clamp, not a gate, on
//! n·l; `reflect(−l, n)`; `pow(E·R, 64)`), rasterised by OpenGL's rules as
//! ../shared/reference/gl/README.md gives them for llvmpipe:
//!
//! 1. vertex transform in `f32`, every operation rounded, no fused
//!    multiply-add: `clip = ((c0·x + c1·y) + c2·z) + c3`;
//! 2. `rw = 1/clip.w`, `ndc = clip.xy · rw`;
//! 3. viewport with a fused multiply-add: `win = fma(ndc, W/2, W/2)`;
//! 4. snap to 8 sub-pixel bits: `round_half_even((win − ½)·256)`, pixel
//!    centres at multiples of 256;
//! 5. back faces (signed fixed-point area ≤ 0) culled;
//! 6. coverage by exact integer edge functions, inside when every edge
//!    function is > 0; on a tie the top-left rule in GL's y-up window space
//!    (left edges, and horizontal edges with the interior above, own the pixel).
//!
//! Varyings are interpolated with screen-space barycentrics at the pixel
//! centre from the unsnapped window coordinates, corrected by 1/w, and the
//! fragment shader runs in `f64`.

/// Column vectors, row-major storage: `m[row][col]`.
pub type Mat4f = [[f32; 4]; 4];

/// What the frame needs.
pub struct Frame<'a> {
    /// Vertex positions (model space).
    pub positions: &'a [[f32; 3]],
    /// Vertex normals (model space).
    pub normals: &'a [[f32; 3]],
    /// Triangles (counter-clockwise = front).
    pub indices: &'a [[u32; 3]],
    /// Model matrix.
    pub m: Mat4f,
    /// View matrix.
    pub v: Mat4f,
    /// Model-view-projection matrix.
    pub mvp: Mat4f,
    /// The light, world space.
    pub light: [f32; 3],
    /// Framebuffer width.
    pub width: u32,
    /// Framebuffer height.
    pub height: u32,
}

/// One shaded frame: RGBA per pixel, top row first, alpha 0 where nothing
/// was drawn (the lecture's alpha is 1 + cosθ + cosα⁶⁴ elsewhere).
#[must_use]
pub fn render(f: &Frame<'_>) -> Vec<[f32; 4]> {
    let (w, h) = (f.width as usize, f.height as usize);
    let mut color = vec![[0f32; 4]; w * h];
    // Vertex stage.
    let col = |c: usize| [f.mvp[0][c], f.mvp[1][c], f.mvp[2][c], f.mvp[3][c]];
    let (c0, c1, c2, c3) = (col(0), col(1), col(2), col(3));
    let (hw, hh) = (f.width as f32 / 2.0, f.height as f32 / 2.0);
    let mul = |m: &Mat4f, p: [f64; 4]| -> [f64; 4] {
        let mut o = [0.0; 4];
        for (r, out) in o.iter_mut().enumerate() {
            *out = (0..4).map(|c| f64::from(m[r][c]) * p[c]).sum();
        }
        o
    };
    let mv = {
        let mut o = [[0f32; 4]; 4];
        for r in 0..4 {
            for c in 0..4 {
                o[r][c] = ((0..4).map(|k| f64::from(f.v[r][k]) * f64::from(f.m[k][c])).sum::<f64>()) as f32;
            }
        }
        o
    };
    let light_cam = mul(&f.v, [f64::from(f.light[0]), f64::from(f.light[1]), f64::from(f.light[2]), 1.0]);
    let verts: Vec<V> = f
        .positions
        .iter()
        .zip(f.normals)
        .map(|(p, n)| {
            let clip: [f32; 4] = std::array::from_fn(|k| ((c0[k] * p[0] + c1[k] * p[1]) + c2[k] * p[2]) + c3[k]);
            let rw = 1.0 / clip[3];
            let ndc = [clip[0] * rw, clip[1] * rw];
            let win = [ndc[0].mul_add(hw, hw), ndc[1].mul_add(hh, hh)];
            let fixed = [((win[0] - 0.5) * 256.0).round_ties_even() as i64, ((win[1] - 0.5) * 256.0).round_ties_even() as i64];
            let pc = mul(&mv, [f64::from(p[0]), f64::from(p[1]), f64::from(p[2]), 1.0]);
            let nc = mul(&mv, [f64::from(n[0]), f64::from(n[1]), f64::from(n[2]), 0.0]);
            let eye = [-pc[0], -pc[1], -pc[2]];
            V {
                fixed,
                win: [f64::from(win[0]), f64::from(win[1])],
                rw: f64::from(rw),
                z: f64::from(clip[2] * rw),
                normal: [nc[0], nc[1], nc[2]],
                eye,
                light: [light_cam[0] + eye[0], light_cam[1] + eye[1], light_cam[2] + eye[2]],
            }
        })
        .collect();
    // Bin triangles into bands of rows, then rasterise the bands in parallel:
    // each pixel is written by the one band that owns its row, in triangle
    // order, so the image does not depend on the thread count.
    const BAND: i64 = 16;
    let bands = (h as i64 + BAND - 1) / BAND;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands as usize];
    for (t, tri) in f.indices.iter().enumerate() {
        let ys = tri.map(|i| verts[i as usize].fixed[1]);
        let (lo, hi) = (ys.iter().min().copied().unwrap_or(0), ys.iter().max().copied().unwrap_or(0));
        let (b0, b1) = (((lo + 255).div_euclid(256)).div_euclid(BAND).max(0), (hi.div_euclid(256)).div_euclid(BAND).min(bands - 1));
        for b in b0..=b1 {
            bins[b as usize].push(t as u32);
        }
    }
    use rayon::prelude::*;
    // Output rows are top first; band k covers GL rows [k·BAND, (k+1)·BAND).
    let mut band_bufs: Vec<(Vec<[f32; 4]>, Vec<f64>)> = (0..bands).map(|k| {
        let rows = (BAND.min(h as i64 - k * BAND)) as usize;
        (vec![[0f32; 4]; rows * w], vec![f64::INFINITY; rows * w])
    }).collect();
    band_bufs.par_iter_mut().enumerate().for_each(|(k, (color, depth))| {
        let (row0, rows) = (k as i64 * BAND, (color.len() / w) as i64);
        for &t in &bins[k] {
            let [a, b, c] = f.indices[t as usize].map(|i| &verts[i as usize]);
            raster_triangle(a, b, c, w, row0, rows, color, depth);
        }
    });
    for (k, (band, _)) in band_bufs.iter().enumerate() {
        for (r, row) in band.chunks_exact(w).enumerate() {
            let gl_row = k * BAND as usize + r;
            let out = (h - 1 - gl_row) * w;
            color[out..out + w].copy_from_slice(row);
        }
    }
    color
}

/// A vertex after the vertex stage.
struct V {
    fixed: [i64; 2],
    win: [f64; 2],
    rw: f64,
    z: f64,
    normal: [f64; 3],
    eye: [f64; 3],
    light: [f64; 3],
}

/// Rasterises one triangle into a band of GL rows `[row0, row0 + rows)`
/// (buffers row-major, band row 0 = GL row `row0`).
#[allow(clippy::too_many_arguments)]
fn raster_triangle(a: &V, b: &V, c: &V, w: usize, row0: i64, rows: i64, color: &mut [[f32; 4]], depth: &mut [f64]) {
    let e = |p: &V, q: &V, x: i64, y: i64| (q.fixed[0] - p.fixed[0]) * (y - p.fixed[1]) - (q.fixed[1] - p.fixed[1]) * (x - p.fixed[0]);
    let area = e(a, b, c.fixed[0], c.fixed[1]);
    if area <= 0 {
        return;
    }
    // An edge owns the pixels on it when it is a left edge (going down)
    // or a horizontal edge with the interior above (going right).
    let owns = |p: &V, q: &V| {
        let (dx, dy) = (q.fixed[0] - p.fixed[0], q.fixed[1] - p.fixed[1]);
        dy < 0 || (dy == 0 && dx > 0)
    };
    let edges = [(a, b, owns(a, b)), (b, c, owns(b, c)), (c, a, owns(c, a))];
    let lo_x = a.fixed[0].min(b.fixed[0]).min(c.fixed[0]);
    let hi_x = a.fixed[0].max(b.fixed[0]).max(c.fixed[0]);
    let lo_y = a.fixed[1].min(b.fixed[1]).min(c.fixed[1]);
    let hi_y = a.fixed[1].max(b.fixed[1]).max(c.fixed[1]);
    let (px0, px1) = ((lo_x + 255).div_euclid(256).max(0), hi_x.div_euclid(256).min(w as i64 - 1));
    let (py0, py1) = ((lo_y + 255).div_euclid(256).max(row0), hi_y.div_euclid(256).min(row0 + rows - 1));
    for py in py0..=py1 {
        for px in px0..=px1 {
            let (x, y) = (px * 256, py * 256);
            if !edges.iter().all(|(p, q, own)| {
                let v = e(p, q, x, y);
                v > 0 || (v == 0 && *own)
            }) {
                continue;
            }
            // Screen-space barycentrics from the unsnapped window coordinates.
            let (cx, cy) = (px as f64 + 0.5, py as f64 + 0.5);
            let ew = |p: &V, q: &V| (q.win[0] - p.win[0]) * (cy - p.win[1]) - (q.win[1] - p.win[1]) * (cx - p.win[0]);
            let total = ew(a, b) + ew(b, c) + ew(c, a);
            let (la, lb, lc) = (ew(b, c) / total, ew(c, a) / total, ew(a, b) / total);
            let z = la * a.z + lb * b.z + lc * c.z;
            let idx = (py - row0) as usize * w + px as usize;
            if !(z < depth[idx]) {
                continue;
            }
            depth[idx] = z;
            let (pa, pb, pc) = (la * a.rw, lb * b.rw, lc * c.rw);
            let s = pa + pb + pc;
            let lerp = |fa: &[f64; 3], fb: &[f64; 3], fc: &[f64; 3]| -> [f64; 3] { std::array::from_fn(|k| (pa * fa[k] + pb * fb[k] + pc * fc[k]) / s) };
            color[idx] = lecture_frag(lerp(&a.normal, &b.normal, &c.normal), lerp(&a.eye, &b.eye, &c.eye), lerp(&a.light, &b.light, &c.light));
        }
    }
}

/// lecture.frag, in `f64`: RGBA.
#[must_use]
pub fn lecture_frag(normal: [f64; 3], eye: [f64; 3], light: [f64; 3]) -> [f32; 4] {
    let norm = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / l, v[1] / l, v[2] / l]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (n, l, e) = (norm(normal), norm(light), norm(eye));
    let cos_theta = dot(n, l).clamp(0.0, 1.0);
    let nl = dot(n, [-l[0], -l[1], -l[2]]);
    let r = [-l[0] - 2.0 * nl * n[0], -l[1] - 2.0 * nl * n[1], -l[2] - 2.0 * nl * n[2]];
    let cos_alpha = dot(e, r).clamp(0.0, 1.0);
    // pow(cosα, 64) by six squarings (exact to f64 rounding, unlike llvmpipe's approximation).
    let mut s = cos_alpha;
    for _ in 0..6 {
        s *= s;
    }
    [(0.2 + 0.7 * s) as f32, (0.2 + cos_theta + 0.7 * s) as f32, (0.2 + cos_theta + 0.7 * s) as f32, (1.0 + cos_theta + s) as f32]
}

/// OpenGL's `lookAt` view matrix (`gluLookAt`), in `f32`.
#[must_use]
pub fn look_at(eye: [f32; 3], target: [f32; 3], up: [f32; 3]) -> Mat4f {
    let sub = |a: [f32; 3], b: [f32; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f32; 3], b: [f32; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let norm = |a: [f32; 3]| {
        let l = dot(a, a).sqrt();
        [a[0] / l, a[1] / l, a[2] / l]
    };
    let f = norm(sub(target, eye));
    let s = norm(cross(f, up));
    let u = cross(s, f);
    [
        [s[0], s[1], s[2], -dot(s, eye)],
        [u[0], u[1], u[2], -dot(u, eye)],
        [-f[0], -f[1], -f[2], dot(f, eye)],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// OpenGL's perspective projection (`gluPerspective`, clip z in [−w, w]).
#[must_use]
pub fn perspective(fovy_deg: f32, aspect: f32, near: f32, far: f32) -> Mat4f {
    let f = 1.0 / (fovy_deg.to_radians() / 2.0).tan();
    [
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [0.0, 0.0, (far + near) / (near - far), 2.0 * far * near / (near - far)],
        [0.0, 0.0, -1.0, 0.0],
    ]
}

/// The product `a · b` in `f32`.
#[must_use]
pub fn mul(a: &Mat4f, b: &Mat4f) -> Mat4f {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..4).map(|k| a[r][k] * b[k][c]).sum()))
}

/// Resolves a frame into an RGBA8 buffer, `round_half_even(clamp(x)·255)`.
#[must_use]
pub fn to_rgba8(frame: &[[f32; 4]]) -> Vec<u8> {
    frame.iter().flat_map(|p| p.map(|c| (c.clamp(0.0, 1.0) * 255.0).round_ties_even() as u8)).collect()
}
