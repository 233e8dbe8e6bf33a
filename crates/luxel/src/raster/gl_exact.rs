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
//! fragment shader runs in `f32` lanes, as a GPU runs it.

use super::clip::{clip_triangles, outcode, Lerp};
use super::setup::{Cull, ScreenVertex};
use super::tiles::{by_triangle, FragmentShader, Fragments, Lanes, Parts, Pixel, Rasterizer, Target, GROUPS, LANES};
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
    /// The lights (the lecture has one point light of colour 1).
    pub lights: &'a [LectureLight],
    /// The materials (the lecture's is [`LectureMaterial::LECTURE`]).
    pub materials: &'a [LectureMaterial],
    /// Each triangle's material; empty when all use material 0.
    pub triangle_material: &'a [u32],
    /// Framebuffer width.
    pub width: u32,
    /// Framebuffer height.
    pub height: u32,
    /// Which build of the lane loops draws.
    pub build: crate::simd::Build,
}

/// A light as the shader sees it, world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LectureLight {
    /// `LightDirection = LightPosition_cameraspace + EyeDirection`.
    Point {
        /// Position, world space.
        position: [f32; 3],
        /// Colour × intensity.
        color: [f32; 3],
    },
    /// `LightDirection = −direction` (camera space).
    Directional {
        /// The way the light travels, world space.
        direction: [f32; 3],
        /// Colour × intensity.
        color: [f32; 3],
    },
}

/// The shader's material constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LectureMaterial {
    /// `ambient` (already times the ambient light).
    pub ambient: [f32; 3],
    /// `diffuse`.
    pub diffuse: [f32; 3],
    /// `specular`.
    pub specular: [f32; 3],
    /// `alpha`, the shininess.
    pub shininess: f32,
}

impl LectureMaterial {
    /// lecture.frag's constants.
    pub const LECTURE: Self = Self { ambient: [0.2; 3], diffuse: [0.0, 1.0, 1.0], specular: [0.7; 3], shininess: 64.0 };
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
    clip: Vec<[f32; 4]>,
    clipped: Vec<[u32; 3]>,
    source: Vec<u32>,
}

impl Varyings {
    /// Normal, then eye direction.
    #[inline(always)]
    fn components(&self) -> [f32; 6] {
        [self.normal[0], self.normal[1], self.normal[2], self.eye[0], self.eye[1], self.eye[2]]
    }
}

impl Lerp for Varyings {
    fn lerp(&self, o: &Self, t: f32) -> Self {
        let l = |a: [f32; 3], b: [f32; 3]| std::array::from_fn(|k| a[k] + (b[k] - a[k]) * t);
        Self { normal: l(self.normal, o.normal), eye: l(self.eye, o.eye) }
    }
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
        let lights: Vec<ShaderLight> = f
            .lights
            .iter()
            .map(|l| match *l {
                LectureLight::Point { position, color } => ShaderLight { vector: transform(&f.v, position, 1.0), point: true, color },
                LectureLight::Directional { direction, color } => {
                    let d = transform(&f.v, direction, 0.0);
                    ShaderLight { vector: [-d[0], -d[1], -d[2]], point: false, color }
                }
            })
            .collect();
        let n = f.positions.len();
        self.screen.resize(n, ScreenVertex::default());
        self.varyings.resize(n, Varyings::default());
        self.clip.resize(n, [0.0; 4]);
        // Vertex stage.
        let (width, height) = (f.width, f.height);
        let outside = self
            .screen
            .par_chunks_mut(4096)
            .zip(self.varyings.par_chunks_mut(4096))
            .zip(self.clip.par_chunks_mut(4096))
            .enumerate()
            .map(|(chunk, ((screen, varyings), clips))| {
                f.build.run(|| {
                    let mut outside = false;
                    for (k, ((s, v), cl)) in screen.iter_mut().zip(varyings.iter_mut()).zip(clips.iter_mut()).enumerate() {
                        let i = chunk * 4096 + k;
                        let (p, nm) = (f.positions[i], f.normals[i]);
                        let clip: [f32; 4] = std::array::from_fn(|k| ((c0[k] * p[0] + c1[k] * p[1]) + c2[k] * p[2]) + c3[k]);
                        *s = ScreenVertex::new(clip, width, height);
                        *cl = clip;
                        outside |= outcode(clip) != 0;
                        let pc = transform(&mv, p, 1.0);
                        *v = Varyings { normal: transform(&mv, nm, 0.0), eye: [-pc[0], -pc[1], -pc[2]] };
                    }
                    outside
                })
            })
            .reduce(|| false, |a, b| a | b);
        let target = Target { width: f.width, height: f.height, cull: Cull::Back, samples: 1, background: [0.0; 4], build: f.build };
        let (triangles, source): (&[[u32; 3]], &[u32]) = if outside {
            // Some triangle crosses a clip plane: clip, then set up the new corners.
            clip_triangles(&mut self.clip, &mut self.varyings, f.indices, &mut self.clipped, &mut self.source);
            self.screen.extend(self.clip[n..].iter().map(|&c| ScreenVertex::new(c, width, height)));
            (&self.clipped, &self.source)
        } else {
            (f.indices, &[])
        };
        // The lecture's own light, if it is the only one: the fast lanes.
        let lecture_light = match lights.as_slice() {
            [l] if l.point && l.color == [1.0; 3] => Some(l.vector),
            _ => None,
        };
        // Whether every fragment has the lecture's material (so none need be looked up).
        let lecture_material = !f.materials.is_empty() && f.materials.iter().all(|m| *m == LectureMaterial::LECTURE);
        // Only the lecture's light and material: the AVX2 shader where it runs.
        let avx2 = f.build.avx2() && lecture_light.is_some() && lecture_material;
        #[cfg(target_arch = "x86_64")]
        let avx512 = avx2 && std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("avx512vl");
        #[cfg(not(target_arch = "x86_64"))]
        let avx512 = false;
        let shader = LectureShader { varyings: &self.varyings, lights: &lights, lecture_light, lecture_material, avx2, avx512, materials: f.materials, triangle_material: f.triangle_material, source };
        self.raster.draw(&self.screen, triangles, &target, &shader, image);
    }
}

/// A light in camera space: a position (point) or the direction to it.
#[derive(Clone, Copy, Debug)]
struct ShaderLight {
    vector: [f32; 3],
    point: bool,
    color: [f32; 3],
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
    lights: &'a [ShaderLight],
    /// `Some(position)` when the only light is the lecture's (a point light of colour 1).
    lecture_light: Option<[f32; 3]>,
    /// Whether every material is the lecture's.
    lecture_material: bool,
    /// Whether groups of whole triangles go to the AVX2 shader (the
    /// processor has AVX2; the only light and material are the lecture's).
    avx2: bool,
    /// Whether the processor has AVX-512 (VL) as well: the AVX2 shader's
    /// build that uses its extra registers.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    avx512: bool,
    materials: &'a [LectureMaterial],
    triangle_material: &'a [u32],
    /// The input triangle of each drawn one (empty when none was clipped).
    source: &'a [u32],
}

impl FragmentShader for LectureShader<'_> {
    #[inline(always)]
    fn shade(&self, f: &Fragments<'_>) -> [Lanes; 4] {
        // The interpolated varyings in lanes (structure of arrays).
        let mut v = [[0f32; LANES]; 6];
        let [wa, wb, wc] = &f.weights;
        if f.uniform {
            let [a, b, c] = self.corners(f.vertices(0));
            for k in 0..6 {
                for lane in 0..LANES {
                    v[k][lane] = wa[lane] * a[k] + wb[lane] * b[k] + wc[lane] * c[k];
                }
            }
        } else {
            for lane in 0..LANES {
                let [a, b, c] = self.corners(f.vertices(lane));
                for k in 0..6 {
                    v[k][lane] = wa[lane] * a[k] + wb[lane] * b[k] + wc[lane] * c[k];
                }
            }
        }
        let [nx, ny, nz, ex, ey, ez] = v;
        if let Some(light) = self.lecture_light.filter(|_| self.lecture_material) {
            return lecture_frag_lanes([nx, ny, nz], [ex, ey, ez], light);
        }
        let material = |lane: usize| {
            let t = f.triangle(lane) as usize;
            let t = self.source.get(t).map_or(t, |&s| s as usize);
            self.triangle_material.get(t).map_or(0, |&m| m as usize)
        };
        // Usually every fragment of a group has the same material.
        let m0 = material(0);
        let uniform = f.uniform || (1..LANES).all(|lane| material(lane) == m0);
        if let Some(light) = self.lecture_light.filter(|_| uniform && self.materials[m0] == LectureMaterial::LECTURE) {
            return lecture_frag_lanes([nx, ny, nz], [ex, ey, ez], light);
        }
        self.shade_general(f, [nx, ny, nz], [ex, ey, ez], material)
    }

    #[inline(always)]
    fn shades_groups(&self) -> bool {
        self.avx2
    }

    #[inline(always)]
    #[allow(unsafe_code)]
    fn shade_groups(&self, groups: &[Parts<'_>; GROUPS]) -> [[Lanes; 4]; GROUPS] {
        #[cfg(target_arch = "x86_64")]
        if let Some(light) = self.lecture_light.filter(|_| self.avx2) {
            // SAFETY: `avx2` is set only where the frame's build is AVX2 (chosen only where the processor has it) and
            // FMA, `avx512` only where AVX-512F and VL were found too.
            return unsafe {
                if self.avx512 {
                    super::lecture_avx2::lecture_groups_avx512(groups, |v| self.corners(v), light)
                } else {
                    super::lecture_avx2::lecture_groups(groups, |v| self.corners(v), light)
                }
            };
        }
        by_triangle(self, groups)
    }
}

impl LectureShader<'_> {
    /// The varyings of a triangle's corners.
    #[inline(always)]
    fn corners(&self, [a, b, c]: [u32; 3]) -> [[f32; 6]; 3] {
        [self.varyings[a as usize].components(), self.varyings[b as usize].components(), self.varyings[c as usize].components()]
    }

    /// Any materials and lights, lane by lane.
    #[inline(never)]
    fn shade_general(&self, f: &Fragments<'_>, [nx, ny, nz]: [Lanes; 3], [ex, ey, ez]: [Lanes; 3], material: impl Fn(usize) -> usize) -> [Lanes; 4] {
        let mut colors = [[0f32; LANES]; 4];
        for lane in f.lanes() {
            let m = &self.materials[material(lane)];
            let (n, e) = ([nx[lane], ny[lane], nz[lane]], [ex[lane], ey[lane], ez[lane]]);
            let mut rgb = m.ambient;
            let mut alpha = 1.0;
            for l in self.lights {
                let dir = if l.point { [l.vector[0] + e[0], l.vector[1] + e[1], l.vector[2] + e[2]] } else { l.vector };
                let (cos_theta, spec) = lecture_terms(n, e, dir, m.shininess);
                for k in 0..3 {
                    rgb[k] += m.diffuse[k] * l.color[k] * cos_theta + m.specular[k] * l.color[k] * spec;
                }
                alpha += cos_theta + spec;
            }
            colors[0][lane] = rgb[0];
            colors[1][lane] = rgb[1];
            colors[2][lane] = rgb[2];
            colors[3][lane] = alpha;
        }
        colors
    }
}

/// Below this `cosAlpha`, lecture.frag's `pow(cosAlpha, 64)` (at most
/// 0.72⁶⁴ ≈ 7.4·10⁻¹⁰) changes none of its outputs: it is added last to
/// values of at least 0.2 (red, green: as `0.7·s`) or 1 (alpha), and is
/// under half their unit in the last place (7.5·10⁻⁹ at 0.2). So the lane
/// shaders may take it as zero, bit for bit the same frame — and must: the
/// squarings of smaller values reach subnormal numbers, which the
/// processor handles in microcode, many times slower.
pub(super) const NEGLIGIBLE_COS_ALPHA: f32 = 0.72;

/// lecture.frag on [`LANES`] fragments at once, every step a loop over the
/// lanes (which the compiler turns into SIMD): the same operations, in the
/// same order, as [`lecture_frag_f32`].
#[inline(always)]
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
        s = if s < NEGLIGIBLE_COS_ALPHA { 0.0 } else { s };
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

/// lecture.frag's `cosTheta` and `pow(cosAlpha, alpha)` for one light.
#[inline]
fn lecture_terms(normal: [f32; 3], eye: [f32; 3], light: [f32; 3], shininess: f32) -> (f32, f32) {
    let norm = |v: [f32; 3]| {
        let s = 1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] * s, v[1] * s, v[2] * s]
    };
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (n, l, e) = (norm(normal), norm(light), norm(eye));
    let d = dot(n, l);
    let nl = -d;
    let r = [-l[0] - 2.0 * nl * n[0], -l[1] - 2.0 * nl * n[1], -l[2] - 2.0 * nl * n[2]];
    let cos_alpha = dot(e, r).clamp(0.0, 1.0);
    (d.clamp(0.0, 1.0), pow(cos_alpha, shininess))
}

/// GLSL `pow(x, a)` for `x` in [0, 1]: by squaring when `a` is a power of
/// two up to 1024 (exact to rounding), else `powf`.
#[inline]
fn pow(x: f32, a: f32) -> f32 {
    let k = a as u32;
    if k as f32 == a && k.is_power_of_two() && k <= 1024 {
        let mut s = x;
        for _ in 0..k.trailing_zeros() {
            s *= s;
        }
        s
    } else {
        x.powf(a)
    }
}

/// lecture.frag in `f32`, as a GPU runs it: RGBA.
#[must_use]
pub fn lecture_frag_f32(normal: [f32; 3], eye: [f32; 3], light: [f32; 3]) -> [f32; 4] {
    let (cos_theta, s) = lecture_terms(normal, eye, light, 64.0);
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


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lanes_compute_what_the_scalar_shader_does() {
        let mut n = [[0f32; LANES]; 3];
        let mut e = [[0f32; LANES]; 3];
        for i in 0..LANES {
            let t = i as f32 * 0.37;
            n[0][i] = t.cos();
            n[1][i] = 0.5 + t.sin();
            n[2][i] = 0.3;
            e[0][i] = 1.0 - t;
            e[1][i] = 2.0;
            e[2][i] = 3.0 * t;
        }
        let light = [-1.0, 4.0, 4.0];
        let lanes = lecture_frag_lanes(n, e, light);
        for i in 0..LANES {
            let l = [light[0] + e[0][i], light[1] + e[1][i], light[2] + e[2][i]];
            let one = lecture_frag_f32([n[0][i], n[1][i], n[2][i]], [e[0][i], e[1][i], e[2][i]], l);
            for k in 0..4 {
                assert_eq!(lanes[k][i], one[k], "lane {i}, channel {k}");
            }
        }
    }

    #[test]
    fn a_negligible_highlight_taken_as_zero_changes_no_output() {
        // Directions all round (a fixed pseudo-random sequence), so that
        // cosAlpha covers [0, 1], including the values whose 64th power is
        // tiny but not zero: the lanes (which take those as zero) must give
        // what the scalar shader gives, bit for bit.
        let mut state = 0x9e37_79b9_u32;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32 * 2.0 - 1.0
        };
        let (mut cut, mut checked) = (0, 0);
        for _ in 0..2000 {
            let mut n = [[0f32; LANES]; 3];
            let mut e = [[0f32; LANES]; 3];
            for i in 0..LANES {
                for k in 0..3 {
                    n[k][i] = next();
                    e[k][i] = 3.0 * next();
                }
            }
            let light = [next(), 4.0 * next(), 4.0];
            let lanes = lecture_frag_lanes(n, e, light);
            for i in 0..LANES {
                let (nv, ev) = ([n[0][i], n[1][i], n[2][i]], [e[0][i], e[1][i], e[2][i]]);
                let l = [light[0] + ev[0], light[1] + ev[1], light[2] + ev[2]];
                let (_, s) = lecture_terms(nv, ev, l, 64.0);
                cut += usize::from(s > 0.0 && s < NEGLIGIBLE_COS_ALPHA.powi(64));
                checked += 1;
                let one = lecture_frag_f32(nv, ev, l);
                assert_eq!(lanes.map(|c| c[i].to_bits()), one.map(f32::to_bits), "lane {i}: {nv:?} {ev:?}");
            }
        }
        assert!(cut > checked / 20, "only {cut} of {checked} fragments had a negligible highlight");
    }

    #[test]
    fn pow_by_squaring_where_it_can() {
        assert_eq!(pow(0.5, 64.0), 0.5f32.powi(64));
        assert!((pow(0.9, 10.0) - 0.9f32.powf(10.0)).abs() < 1e-7);
        assert_eq!(pow(0.0, 1.0), 0.0);
    }
}
