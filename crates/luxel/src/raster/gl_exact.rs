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

use super::setup::{Cull, ScreenVertex};
use super::tiles::{FragmentShader, Fragments, Lanes, Pixel, Rasterizer, Target, LANES};
use rayon::prelude::*;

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

/// The vertex shader's outputs: camera-space `Normal` and `EyeDirection`
/// (`LightDirection` is `LightPosition_cameraspace + EyeDirection`, so it
/// interpolates to the light plus the interpolated eye direction).
#[derive(Clone, Copy, Debug, Default)]
struct Varyings {
    normal: [f32; 3],
    eye: [f32; 3],
}

/// The lecture's pipeline with its buffers, reused from frame to frame.
#[derive(Default)]
pub struct GlExact {
    raster: Rasterizer,
    screen: Vec<ScreenVertex>,
    varyings: Vec<Varyings>,
}

impl GlExact {
    /// An empty pipeline.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Draws `f` into `image` (top row first, cleared to transparent black).
    ///
    /// # Panics
    /// When `image` is not `width × height` pixels.
    pub fn draw<P: Pixel>(&mut self, f: &Frame<'_>, image: &mut [P]) {
        let col = |c: usize| [f.mvp[0][c], f.mvp[1][c], f.mvp[2][c], f.mvp[3][c]];
        let (c0, c1, c2, c3) = (col(0), col(1), col(2), col(3));
        let mv = mul(&f.v, &f.m);
        let transform = |m: &Mat4f, p: [f32; 3], w: f32| -> [f32; 3] { std::array::from_fn(|r| ((m[r][0] * p[0] + m[r][1] * p[1]) + m[r][2] * p[2]) + m[r][3] * w) };
        let light = transform(&f.v, f.light, 1.0);
        let n = f.positions.len();
        self.screen.resize(n, ScreenVertex::default());
        self.varyings.resize(n, Varyings::default());
        // Vertex stage.
        self.screen.par_chunks_mut(4096).zip(self.varyings.par_chunks_mut(4096)).enumerate().for_each(|(chunk, (screen, varyings))| {
            for (k, (s, v)) in screen.iter_mut().zip(varyings.iter_mut()).enumerate() {
                let i = chunk * 4096 + k;
                let (p, nm) = (f.positions[i], f.normals[i]);
                let clip: [f32; 4] = std::array::from_fn(|k| ((c0[k] * p[0] + c1[k] * p[1]) + c2[k] * p[2]) + c3[k]);
                *s = ScreenVertex::new(clip, f.width, f.height);
                let pc = transform(&mv, p, 1.0);
                *v = Varyings { normal: transform(&mv, nm, 0.0), eye: [-pc[0], -pc[1], -pc[2]] };
            }
        });
        let target = Target { width: f.width, height: f.height, cull: Cull::Back, samples: 1, background: [0.0; 4] };
        let shader = LectureShader { varyings: &self.varyings, light };
        self.raster.draw(&self.screen, f.indices, &target, &shader, image);
    }
}

/// One shaded frame: RGBA per pixel, top row first, alpha 0 where nothing
/// was drawn (the lecture's alpha is 1 + cosθ + cosα⁶⁴ elsewhere).
#[must_use]
pub fn render(f: &Frame<'_>) -> Vec<[f32; 4]> {
    let mut image = vec![[0f32; 4]; f.width as usize * f.height as usize];
    GlExact::new().draw(f, &mut image);
    image
}

/// lecture.frag over groups of fragments, lane by lane.
struct LectureShader<'a> {
    varyings: &'a [Varyings],
    light: [f32; 3],
}

impl FragmentShader for LectureShader<'_> {
    #[inline]
    fn shade(&self, f: &Fragments, colors: &mut [Lanes; 4]) {
        // Gather the interpolated varyings into lanes (structure of arrays).
        let mut v = [[0f32; LANES]; 6];
        for lane in 0..f.len {
            let [a, b, c] = f.vertices[lane].map(|i| &self.varyings[i as usize]);
            let (wa, wb, wc) = (f.weights[0][lane], f.weights[1][lane], f.weights[2][lane]);
            for k in 0..3 {
                v[k][lane] = wa * a.normal[k] + wb * b.normal[k] + wc * c.normal[k];
                v[3 + k][lane] = wa * a.eye[k] + wb * b.eye[k] + wc * c.eye[k];
            }
        }
        let [nx, ny, nz, ex, ey, ez] = v;
        *colors = lecture_frag_lanes([nx, ny, nz], [ex, ey, ez], self.light);
    }
}


/// lecture.frag on [`LANES`] fragments at once, every step a loop over the
/// lanes (which the compiler turns into SIMD): the same operations, in the
/// same order, as [`lecture_frag_f32`].
#[inline]
fn lecture_frag_lanes(normal: [Lanes; 3], eye: [Lanes; 3], light: [f32; 3]) -> [Lanes; 4] {
    #[inline(always)]
    fn norm(v: [Lanes; 3]) -> [Lanes; 3] {
        let mut o = v;
        for i in 0..LANES {
            let s = 1.0 / (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt();
            o[0][i] = v[0][i] * s;
            o[1][i] = v[1][i] * s;
            o[2][i] = v[2][i] * s;
        }
        o
    }
    let mut l = eye;
    for k in 0..3 {
        for i in 0..LANES {
            l[k][i] = light[k] + eye[k][i];
        }
    }
    let (n, l, e) = (norm(normal), norm(l), norm(eye));
    let mut out = [[0f32; LANES]; 4];
    for i in 0..LANES {
        let d = n[0][i] * l[0][i] + n[1][i] * l[1][i] + n[2][i] * l[2][i];
        let cos_theta = d.clamp(0.0, 1.0);
        let nl = -d;
        let r = [-l[0][i] - 2.0 * nl * n[0][i], -l[1][i] - 2.0 * nl * n[1][i], -l[2][i] - 2.0 * nl * n[2][i]];
        let mut s = (e[0][i] * r[0] + e[1][i] * r[1] + e[2][i] * r[2]).clamp(0.0, 1.0);
        for _ in 0..6 {
            s *= s;
        }
        out[0][i] = 0.2 + 0.7 * s;
        out[1][i] = 0.2 + cos_theta + 0.7 * s;
        out[2][i] = out[1][i];
        out[3][i] = 1.0 + cos_theta + s;
    }
    out
}

/// lecture.frag in `f32`, as a GPU runs it: RGBA.
#[inline]
#[must_use]
pub fn lecture_frag_f32(normal: [f32; 3], eye: [f32; 3], light: [f32; 3]) -> [f32; 4] {
    let norm = |v: [f32; 3]| {
        let s = 1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] * s, v[1] * s, v[2] * s]
    };
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (n, l, e) = (norm(normal), norm(light), norm(eye));
    let d = dot(n, l);
    let cos_theta = d.clamp(0.0, 1.0);
    let nl = -d;
    let r = [-l[0] - 2.0 * nl * n[0], -l[1] - 2.0 * nl * n[1], -l[2] - 2.0 * nl * n[2]];
    let cos_alpha = dot(e, r).clamp(0.0, 1.0);
    // pow(cosα, 64) by six squarings.
    let mut s = cos_alpha;
    for _ in 0..6 {
        s *= s;
    }
    [0.2 + 0.7 * s, 0.2 + cos_theta + 0.7 * s, 0.2 + cos_theta + 0.7 * s, 1.0 + cos_theta + s]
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
