//! Leaf blocks of four triangles, stored leaf-local in `f32` for a
//! Möller–Trumbore test of all four at once (Embree's triangle4), and the
//! conservative classification that keeps the `f64` engine's answers.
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
use crate::math::{Ray, Vec3};

/// Lanes of a block.
pub const LANES: usize = 4;
/// Marks an unused lane's triangle id.
pub const NONE: u32 = u32::MAX;

/// Four triangles: their corners exactly as the mesh has them, rows x, y,
/// z of four lanes (so the exact test needs nothing outside the leaf), and
/// the triangles' ids in the scene's [`Meshes`]. 160 bytes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(16))]
pub struct Tri4 {
    v: [[[f32; LANES]; 3]; 3],
    /// Triangle ids, [`NONE`] for an unused lane.
    pub ids: [u32; LANES],
}

impl Tri4 {
    /// The block of triangles `ids` (at most four) of `meshes`.
    #[must_use]
    pub fn new(meshes: &Meshes, ids: &[u32]) -> Self {
        assert!(!ids.is_empty() && ids.len() <= LANES, "a leaf of {} triangles", ids.len());
        let mut b = Tri4 { v: [[[0.0; LANES]; 3]; 3], ids: [NONE; LANES] };
        for (l, &id) in ids.iter().enumerate() {
            let corners = meshes.triangles[id as usize].map(|v| meshes.positions[v as usize]);
            for (c, p) in corners.iter().enumerate() {
                for k in 0..3 {
                    b.v[c][k][l] = p[k];
                }
            }
            b.ids[l] = id;
        }
        b
    }

    /// Corner `c` of lane `l`, in `f64`.
    #[inline(always)]
    fn corner(&self, c: usize, l: usize) -> Vec3 {
        Vec3::new(self.v[c][0][l].into(), self.v[c][1][l].into(), self.v[c][2][l].into())
    }

    /// The exact, watertight test of lane `l` against `r` in `(t_min, t_max)`.
    #[inline]
    #[must_use]
    pub fn exact(&self, l: usize, r: &TriRay, t_min: f64, t_max: f64) -> Option<TriangleHit> {
        RayFrame::new(r.ray).intersect(self.corner(0, l), self.corner(1, l), self.corner(2, l), t_min, t_max)
    }
}

/// A ray prepared for the `f32` test: origin and direction rounded to
/// `f32`, their sizes (L1 norms, for the error bounds), and the ray itself
/// for the exact test (whose frame is made only when a lane needs it).
#[derive(Clone, Copy, Debug)]
pub struct TriRay<'a> {
    o: [f32; 3],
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
        let d = [ray.dir.x as f32, ray.dir.y as f32, ray.dir.z as f32];
        let size_o = o[0].abs() + o[1].abs() + o[2].abs();
        let size_d = d[0].abs() + d[1].abs() + d[2].abs();
        Self { o, d, size_o, size_d, ray }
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

/// Classifies the four triangles of `b` against `r` within `(t_min, t_max)`.
#[inline(always)]
#[must_use]
pub fn test(b: &Tri4, r: &TriRay, t_min: f32, t_max: f32) -> Verdict {
    let [dx, dy, dz] = r.d;
    let mut sure = 0u32;
    let mut doubt = 0u32;
    let mut t = [0f32; LANES];
    let mut t_hi = [0f32; LANES];
    let [v0, v1, v2] = &b.v;
    for l in 0..LANES {
        let (e1x, e1y, e1z) = (v1[0][l] - v0[0][l], v1[1][l] - v0[1][l], v1[2][l] - v0[2][l]);
        let (e2x, e2y, e2z) = (v2[0][l] - v0[0][l], v2[1][l] - v0[1][l], v2[2][l] - v0[2][l]);
        let px = dy * e2z - dz * e2y;
        let py = dz * e2x - dx * e2z;
        let pz = dx * e2y - dy * e2x;
        let det = e1x * px + e1y * py + e1z * pz;
        let tx = r.o[0] - v0[0][l];
        let ty = r.o[1] - v0[1][l];
        let tz = r.o[2] - v0[2][l];
        let u = tx * px + ty * py + tz * pz;
        let qx = ty * e1z - tz * e1y;
        let qy = tz * e1x - tx * e1z;
        let qz = tx * e1y - ty * e1x;
        let v = dx * qx + dy * qy + dz * qz;
        let w = e2x * qx + e2y * qy + e2z * qz;
        // Error bounds from the sizes of the operands (L1 norms).
        let s1 = e1x.abs() + e1y.abs() + e1z.abs();
        let s2 = e2x.abs() + e2y.abs() + e2z.abs();
        let st = tx.abs() + ty.abs() + tz.abs() + r.size_o;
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
        let used = b.ids[l] != NONE;
        sure |= u32::from(used && is_sure) << l;
        doubt |= u32::from(used && !is_sure && (maybe || det_lo <= 0.0)) << l;
        t[l] = w / det;
        t_hi[l] = (w + m_t) / det_lo * (1.0 + 2.0 * f32::EPSILON);
    }
    Verdict { sure, doubt, t, t_hi }
}
