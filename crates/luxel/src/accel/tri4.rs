//! Leaf blocks of four triangles in `f32` for a Möller–Trumbore test of
//! all four at once (Embree's triangle4), stored as the distinct corners
//! they share (a mesh's neighbouring triangles share most of theirs), and
//! the conservative classification that keeps the `f64` engine's answers.
//!
//! The `f32` test cannot be watertight by itself, so it sorts each lane
//! into one of three kinds with error bounds on every quantity it
//! computes (barycentrics, determinant, distance): a **sure hit** (inside
//! by more than the bound, so the exact test hits too), a **sure miss**,
//! or **in doubt** (within the bound of an edge, a vertex, the ray's
//! range, or parallel). Lanes in doubt go to the exact, watertight `f64`
//! test ([`RayFrame`]), as does the final hit of a closest-hit query, so
//! every hit the engine returns is the one the `f64` test gives, and a ray
//! aimed exactly at a shared edge still hits.

use crate::geometry::{Meshes, RayFrame, TriangleHit};
use crate::math::{PrimKey, Ray, Vec3};

/// Lanes of a block.
pub const LANES: usize = 4;
/// The distinct corners a block holds.
pub const CORNERS: usize = 8;
/// The most blocks one leaf of [`LANES`] triangles takes.
pub const MAX_BLOCKS: usize = 2;
/// In lane `l`'s first corner slot: the lane holds no triangle.
const UNUSED: u8 = 0x80;
/// In lane 0's second corner slot: the leaf goes on in the next block.
const MORE: u8 = 0x80;

/// Up to four triangles with consecutive ids: their distinct corners
/// exactly as the mesh has them (rows x, y, z of up to eight, so the exact
/// test needs nothing outside the leaf), and which corner each lane takes.
/// 112 bytes, where copies of each triangle's corners took 160.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct Tri4 {
    corners: [[f32; CORNERS]; 3],
    /// `slot[c][l] & 7`: corner `c` of lane `l` is column `slot & 7` of
    /// `corners`; the high bits are the flags [`UNUSED`] and [`MORE`].
    slot: [[u8; LANES]; 3],
    /// Lane `l` holds triangle `first + l`.
    first: u32,
}

impl Tri4 {
    /// The blocks of leaf `ids` (consecutive triangle ids of `meshes`, at
    /// most four): one, or two where the triangles have more than
    /// [`CORNERS`] distinct corners, and how many.
    #[must_use]
    pub fn leaf(meshes: &Meshes, ids: &[u32]) -> ([Tri4; MAX_BLOCKS], usize) {
        assert!(!ids.is_empty() && ids.len() <= LANES, "a leaf of {} triangles", ids.len());
        assert!(ids.windows(2).all(|w| w[1] == w[0] + 1), "a leaf of triangles out of order: {ids:?}");
        let empty = Tri4 { corners: [[0.0; CORNERS]; 3], slot: [[0; LANES]; 3], first: ids[0] };
        let mut blocks = [empty; MAX_BLOCKS];
        // The current block's distinct corners, as bits (compared exactly,
        // a corner's three as one number).
        let mut known = [0u128; CORNERS];
        let (mut n, mut lanes, mut distinct) = (0, 0, 0);
        for &id in ids {
            let tri = meshes.triangles[id as usize].map(|v| {
                let [x, y, z] = meshes.positions[v as usize].map(f32::to_bits);
                u128::from(x) | u128::from(y) << 32 | u128::from(z) << 64
            });
            let mut taken = columns(&known[..distinct], &tri);
            if taken.iter().any(|&j| j >= CORNERS) {
                blocks[n].finish(lanes);
                blocks[n].slot[1][0] |= MORE;
                n += 1;
                blocks[n].first = id;
                (lanes, distinct) = (0, 0);
                taken = columns(&[], &tri);
            }
            let b = &mut blocks[n];
            for (c, &j) in taken.iter().enumerate() {
                if j == distinct {
                    known[j] = tri[c];
                    for k in 0..3 {
                        b.corners[k][j] = f32::from_bits((tri[c] >> (32 * k)) as u32);
                    }
                    distinct += 1;
                }
                b.slot[c][lanes] = j as u8;
            }
            lanes += 1;
        }
        blocks[n].finish(lanes);
        (blocks, n + 1)
    }

    /// Marks the lanes from `used` on as unused.
    fn finish(&mut self, used: usize) {
        for l in used..LANES {
            self.slot[0][l] = UNUSED;
        }
    }

    /// Bit `l` set where lane `l` holds a triangle.
    #[inline(always)]
    #[must_use]
    pub fn used(&self) -> u32 {
        let mut m = 0;
        for l in 0..LANES {
            m |= u32::from(self.slot[0][l] & UNUSED == 0) << l;
        }
        m
    }

    /// Whether the leaf goes on in the next block.
    #[inline(always)]
    #[must_use]
    pub fn more(&self) -> bool {
        self.slot[1][0] & MORE != 0
    }

    /// Lane `l`'s triangle id.
    #[inline(always)]
    #[must_use]
    pub fn id(&self, l: usize) -> u32 {
        self.first + l as u32
    }

    /// Bit `l` set where lane `l` holds primitive `key`.
    #[inline(always)]
    #[must_use]
    pub fn lanes_of(&self, key: PrimKey) -> u32 {
        key.lanes(self.first, LANES as u32)
    }

    /// The column of `corners` that corner `c` of lane `l` takes.
    #[inline(always)]
    fn column(&self, c: usize, l: usize) -> usize {
        usize::from(self.slot[c][l] & 7)
    }

    /// Corner `c` of lane `l`, in `f64`.
    #[inline(always)]
    fn corner(&self, c: usize, l: usize) -> Vec3 {
        let j = self.column(c, l);
        Vec3::new(self.corners[0][j].into(), self.corners[1][j].into(), self.corners[2][j].into())
    }

    /// Lane `l`'s corners, in `f64` (the mesh's, exactly).
    #[inline]
    #[must_use]
    pub fn corners(&self, l: usize) -> [Vec3; 3] {
        [self.corner(0, l), self.corner(1, l), self.corner(2, l)]
    }

    /// The exact, watertight test of lane `l` against `r` in `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn exact(&self, l: usize, r: &TriRay, t_min: f64, t_max: f64) -> Option<TriangleHit> {
        let [a, b, c] = self.corners(l);
        RayFrame::new(r.ray).intersect(a, b, c, t_min, t_max)
    }
}

/// The columns a triangle's corners `tri` (as bits, x y z from the low
/// end) take in a block that
/// holds the distinct corners `known`: a known corner's own, and the next
/// free ones, in order, for the others (a corner repeated within the
/// triangle takes one). A column of [`CORNERS`] or more does not fit.
fn columns(known: &[u128], tri: &[u128; 3]) -> [usize; 3] {
    let mut columns = [0; 3];
    let mut next = known.len();
    for c in 0..3 {
        columns[c] = match known.iter().position(|q| *q == tri[c]) {
            Some(j) => j,
            None => match (0..c).find(|&d| tri[d] == tri[c]) {
                Some(d) => columns[d],
                None => {
                    next += 1;
                    next - 1
                }
            },
        };
    }
    columns
}

/// The corners of a block's four lanes, `[corner][axis][lane]`.
pub type Lanes = [[[f32; LANES]; 3]; 3];

/// How a SIMD build spreads a block's shared corners into lanes.
pub trait Gather {
    /// Each lane's three corners.
    fn lanes(b: &Tri4) -> Lanes;
}

/// Corner by corner (the portable build).
#[derive(Clone, Copy, Debug)]
pub struct Portable;

impl Gather for Portable {
    #[inline(always)]
    fn lanes(b: &Tri4) -> Lanes {
        let mut v = [[[0.0; LANES]; 3]; 3];
        for c in 0..3 {
            for l in 0..LANES {
                let j = b.column(c, l);
                for k in 0..3 {
                    v[c][k][l] = b.corners[k][j];
                }
            }
        }
        v
    }
}

/// One AVX2 permute per corner and axis.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy, Debug)]
pub struct Avx2;

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
impl Gather for Avx2 {
    #[inline(always)]
    fn lanes(b: &Tri4) -> Lanes {
        // SAFETY: this type is used only in the AVX2 build, where the processor has AVX2.
        unsafe { lanes_avx2(b) }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
#[allow(unsafe_code)]
fn lanes_avx2(b: &Tri4) -> Lanes {
    use std::arch::x86_64::*;
    // SAFETY: each row is eight f32 of the block; the 16 bytes from the
    // slots are the slots and `first`, inside the block too.
    let (rows, slots) = unsafe {
        ([_mm256_loadu_ps(b.corners[0].as_ptr()), _mm256_loadu_ps(b.corners[1].as_ptr()), _mm256_loadu_ps(b.corners[2].as_ptr())], _mm_loadu_si128(b.slot.as_ptr().cast()))
    };
    // A permute reads the low three bits of each index, so the flags drop out.
    let index = [_mm256_cvtepu8_epi32(slots), _mm256_cvtepu8_epi32(_mm_srli_si128::<4>(slots)), _mm256_cvtepu8_epi32(_mm_srli_si128::<8>(slots))];
    let mut v = [[[0.0; LANES]; 3]; 3];
    for c in 0..3 {
        for k in 0..3 {
            // SAFETY: `v[c][k]` is four f32.
            unsafe { _mm_storeu_ps(v[c][k].as_mut_ptr(), _mm256_castps256_ps128(_mm256_permutevar8x32_ps(rows[k], index[c]))) };
        }
    }
    v
}

/// A ray prepared for the `f32` test: origin and direction rounded to
/// `f32`, what the origin's rounding left out (`o + o_lo` is the origin
/// to within `u·|o_lo|`), their sizes (L1 norms, for the error bounds),
/// and the ray itself for the exact test (whose frame is made only when a
/// lane needs it).
///
/// The origin's remainder matters for a ray that leaves a surface: it
/// starts [`crate::math::surface_epsilon`] off it, less than the origin's
/// own rounding to `f32`, so without it the test could never tell on
/// which side of its own triangle's plane the ray starts, and sent that
/// triangle (and its neighbours in the leaf) to the exact test. With it,
/// the origin's error is relative to its distance from the corners, not
/// to its distance from the world's origin.
#[derive(Clone, Copy, Debug)]
pub struct TriRay<'a> {
    o: [f32; 3],
    o_lo: [f32; 3],
    d: [f32; 3],
    size_o: f32,
    size_d: f32,
    ray: &'a Ray,
}

/// The bound on each quantity's rounding error, per unit of the product of
/// its operands' sizes: the unit roundoff `u = f32::EPSILON / 2` times 16.
/// Each of `u`, `v`, `det` and `t·det` carries about eight roundings of
/// size `u` relative to that product (the ray's conversion to `f32`, the
/// edges, the cross product, the dot product), so 16 is twice the bound.
const K: f32 = 16.0 * (f32::EPSILON / 2.0);

impl<'a> TriRay<'a> {
    /// Prepares `ray`.
    #[inline(always)]
    #[must_use]
    pub fn new(ray: &'a Ray) -> Self {
        let o = [ray.origin.x as f32, ray.origin.y as f32, ray.origin.z as f32];
        // Exact in `f64` (the rounding's error is a few bits of the origin).
        let o_lo = [(ray.origin.x - f64::from(o[0])) as f32, (ray.origin.y - f64::from(o[1])) as f32, (ray.origin.z - f64::from(o[2])) as f32];
        let d = [ray.dir.x as f32, ray.dir.y as f32, ray.dir.z as f32];
        let size_o = o[0].abs() + o[1].abs() + o[2].abs();
        let size_d = d[0].abs() + d[1].abs() + d[2].abs();
        Self { o, o_lo, d, size_o, size_d, ray }
    }

    /// The primitive the ray leaves, which the leaf tests skip.
    #[inline(always)]
    #[must_use]
    pub fn from(&self) -> PrimKey {
        self.ray.from
    }
}

/// What the `f32` test says of a block's lanes: bit `l` of `sure` for a
/// sure hit (with its distance in `t[l]` and an upper bound on it in
/// `t_hi[l]`), of `doubt` for a lane the exact test must decide.
#[derive(Clone, Copy, Debug)]
pub struct Verdict {
    /// Sure hits.
    pub sure: u32,
    /// Lanes in doubt.
    pub doubt: u32,
    /// The sure hits' distances.
    pub t: [f32; LANES],
    /// Upper bounds on the sure hits' exact distances.
    pub t_hi: [f32; LANES],
}

/// Classifies the four triangles of `b` against `r` within `(t_min, t_max)`,
/// but for the one `r` leaves ([`TriRay::from`]), which is neither a sure
/// hit nor in doubt.
#[inline(always)]
#[must_use]
pub fn test<G: Gather>(b: &Tri4, r: &TriRay, t_min: f32, t_max: f32) -> Verdict {
    let [dx, dy, dz] = r.d;
    let lanes = b.used();
    let mut sure = 0u32;
    let mut doubt = 0u32;
    let mut t = [0f32; LANES];
    let mut t_hi = [0f32; LANES];
    let [v0, v1, v2] = G::lanes(b);
    for l in 0..LANES {
        let (e1x, e1y, e1z) = (v1[0][l] - v0[0][l], v1[1][l] - v0[1][l], v1[2][l] - v0[2][l]);
        let (e2x, e2y, e2z) = (v2[0][l] - v0[0][l], v2[1][l] - v0[1][l], v2[2][l] - v0[2][l]);
        let px = dy * e2z - dz * e2y;
        let py = dz * e2x - dx * e2z;
        let pz = dx * e2y - dy * e2x;
        let det = e1x * px + e1y * py + e1z * pz;
        let tx = (r.o[0] - v0[0][l]) + r.o_lo[0];
        let ty = (r.o[1] - v0[1][l]) + r.o_lo[1];
        let tz = (r.o[2] - v0[2][l]) + r.o_lo[2];
        let u = tx * px + ty * py + tz * pz;
        let qx = ty * e1z - tz * e1y;
        let qy = tz * e1x - tx * e1z;
        let qz = tx * e1y - ty * e1x;
        let v = dx * qx + dy * qy + dz * qz;
        let w = e2x * qx + e2y * qy + e2z * qz;
        // Error bounds from the sizes of the operands (L1 norms).
        let s1 = e1x.abs() + e1y.abs() + e1z.abs();
        let s2 = e2x.abs() + e2y.abs() + e2z.abs();
        // `t`'s error is that of two roundings of about its own size (the
        // difference, the remainder added) and of the remainder's rounding:
        // the sizes are counted as the bound counts them, twice over.
        let st = 2.0 * (tx.abs() + ty.abs() + tz.abs()) + f32::EPSILON * r.size_o;
        let m_uv = K * st * r.size_d * (s1 + s2);
        let m_det = K * r.size_d * s1 * s2;
        let m_t = K * st * s1 * s2;
        // Face the determinant forward.
        let neg = det < 0.0;
        let (det, u, v, w) = if neg { (-det, -u, -v, -w) } else { (det, u, v, w) };
        let (det_lo, det_hi) = (det - m_det, det + m_det);
        let is_sure = det_lo > 0.0
            && u > m_uv
            && v > m_uv
            && u + v + 2.0 * m_uv < det_lo
            && w - m_t > t_min * det_hi
            && w + m_t < t_max * det_lo;
        let maybe = u >= -m_uv && v >= -m_uv && u + v - 2.0 * m_uv <= det_hi && w + m_t >= t_min * det_lo && w - m_t <= t_max * det_hi;
        let used = lanes >> l & 1 != 0;
        sure |= u32::from(used && is_sure) << l;
        doubt |= u32::from(used && !is_sure && (maybe || det_lo <= 0.0)) << l;
        t[l] = w / det;
        t_hi[l] = (w + m_t) / det_lo * (1.0 + 2.0 * f32::EPSILON);
    }
    // The primitive the ray leaves is neither (a ray leaving a plane
    // cannot meet it again).
    if sure | doubt != 0 {
        let own = b.lanes_of(r.from());
        (sure, doubt) = (sure & !own, doubt & !own);
    }
    Verdict { sure, doubt, t, t_hi }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::TriangleMesh;

    /// One mesh of `corners` and `triangles`.
    fn meshes(corners: &[[f32; 3]], triangles: &[[u32; 3]]) -> Meshes {
        let mut m = Meshes::default();
        m.add(&TriangleMesh { positions: corners.to_vec(), triangles: triangles.to_vec(), ..Default::default() }, 0).unwrap();
        m
    }

    /// Every lane gives back its triangle's corners exactly, in both builds.
    fn check(m: &Meshes, ids: &[u32]) -> ([Tri4; MAX_BLOCKS], usize) {
        let (blocks, n) = Tri4::leaf(m, ids);
        let mut lane = 0;
        for (i, b) in blocks[..n].iter().enumerate() {
            assert_eq!(b.more(), i + 1 < n, "block {i} of {n}");
            let lanes = Portable::lanes(b);
            #[cfg(target_arch = "x86_64")]
            if crate::simd::Build::best().avx2() {
                assert_eq!(Avx2::lanes(b), lanes, "the AVX2 gather");
            }
            for l in 0..LANES {
                if b.used() & (1 << l) == 0 {
                    continue;
                }
                let id = ids[lane];
                assert_eq!(b.id(l), id);
                for (c, &v) in m.triangles[id as usize].iter().enumerate() {
                    let p = m.positions[v as usize];
                    assert_eq!([lanes[c][0][l], lanes[c][1][l], lanes[c][2][l]], p, "triangle {id}, corner {c}");
                    assert_eq!(b.corner(c, l), Vec3::new(p[0].into(), p[1].into(), p[2].into()));
                }
                lane += 1;
            }
        }
        assert_eq!(lane, ids.len(), "every triangle in one lane");
        (blocks, n)
    }

    #[test]
    fn a_strip_of_four_shares_its_corners_in_one_block() {
        // Six corners, four triangles (a strip): one block, all lanes used.
        let c: Vec<[f32; 3]> = (0..6).map(|i| [i as f32, (i % 2) as f32, 0.5]).collect();
        let m = meshes(&c, &[[0, 1, 2], [1, 3, 2], [2, 3, 4], [3, 5, 4]]);
        let (b, n) = check(&m, &[0, 1, 2, 3]);
        assert_eq!((n, b[0].used()), (1, 0b1111));
        // Three triangles of a leaf: the fourth lane unused.
        let (b, n) = check(&m, &[1, 2, 3]);
        assert_eq!((n, b[0].used(), b[0].id(0)), (1, 0b111, 1));
    }

    #[test]
    fn corners_are_shared_by_value_and_more_than_eight_take_two_blocks() {
        // Four triangles apart: twelve distinct corners, so two blocks of two.
        let c: Vec<[f32; 3]> = (0..12).map(|i| [i as f32 * 0.25, -(i as f32), 1e-30 * i as f32]).collect();
        let m = meshes(&c, &[[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]]);
        let (b, n) = check(&m, &[0, 1, 2, 3]);
        assert_eq!((n, b[0].used(), b[1].used(), b[1].id(0)), (2, 0b11, 0b11, 2));
        // Copies of one position under different vertex ids (a seam) and a
        // triangle collapsed to a point share one column each.
        let c = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [-0.0, 2.0, 0.0]];
        let m = meshes(&c, &[[0, 1, 2], [3, 4, 5], [2, 2, 2], [5, 0, 4]]);
        let (b, n) = check(&m, &[0, 1, 2, 3]);
        assert_eq!((n, b[0].used()), (1, 0b1111));
    }
}
