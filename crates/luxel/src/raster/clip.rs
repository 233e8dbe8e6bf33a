//! Clipping in homogeneous clip space (Sutherland–Hodgman): against the
//! near and far planes (`−w ≤ z ≤ w`), and against a guard band
//! `|x|, |y| ≤ GUARD·w` that keeps window coordinates small enough for
//! exact fixed-point edge functions. Triangles inside all planes — every
//! triangle of an ordinary frame — pass through untouched, so clipping
//! never changes what OpenGL's rules cover on screen.

use super::setup::ScreenVertex;
use crate::math::{Mat4, Vec3, Vec4};
use rayon::prelude::*;

/// The guard band, in viewport half-widths.
pub const GUARD: f32 = 4.0;

/// Vertex data that can be interpolated along a clipped edge.
pub trait Lerp: Copy {
    /// `self·(1 − t) + other·t`.
    #[must_use]
    fn lerp(&self, other: &Self, t: f32) -> Self;
}

impl Lerp for () {
    fn lerp(&self, _: &Self, _: f32) -> Self {}
}

/// The planes a clip-space position is outside of, one bit each.
#[inline]
#[must_use]
pub fn outcode(c: [f32; 4]) -> u8 {
    let g = GUARD * c[3];
    u8::from(c[2] < -c[3])
        | u8::from(c[2] > c[3]) << 1
        | u8::from(c[0] < -g) << 2
        | u8::from(c[0] > g) << 3
        | u8::from(c[1] < -g) << 4
        | u8::from(c[1] > g) << 5
        // NaN or infinite positions are outside everything.
        | if c.iter().all(|v| v.is_finite()) { 0 } else { 0x3f }
}

/// Signed distance of `c` to plane `k` (inside ≥ 0).
#[inline]
fn distance(c: [f32; 4], k: usize) -> f32 {
    let g = GUARD * c[3];
    match k {
        0 => c[2] + c[3],
        1 => c[3] - c[2],
        2 => c[0] + g,
        3 => g - c[0],
        4 => c[1] + g,
        _ => g - c[1],
    }
}

/// Clips the triangles whose corners are outside some plane: each is
/// replaced by the fan of its clipped polygon, new vertices appended to
/// `clip` and `varyings`. `source[i]` says which input triangle output
/// triangle `i` came from. Triangles fully outside one plane are dropped.
pub fn clip_triangles<V: Lerp>(clip: &mut Vec<[f32; 4]>, varyings: &mut Vec<V>, triangles: &[[u32; 3]], out: &mut Vec<[u32; 3]>, source: &mut Vec<u32>) {
    out.clear();
    source.clear();
    let codes: Vec<u8> = clip.iter().map(|&c| outcode(c)).collect();
    let mut poly: Vec<([f32; 4], V)> = Vec::with_capacity(9);
    let mut next: Vec<([f32; 4], V)> = Vec::with_capacity(9);
    for (t, tri) in triangles.iter().enumerate() {
        let cs = tri.map(|i| codes[i as usize]);
        if cs[0] | cs[1] | cs[2] == 0 {
            out.push(*tri);
            source.push(t as u32);
            continue;
        }
        if cs[0] & cs[1] & cs[2] != 0 || !tri.iter().all(|&i| clip[i as usize].iter().all(|v| v.is_finite())) {
            continue;
        }
        poly.clear();
        poly.extend(tri.iter().map(|&i| (clip[i as usize], varyings[i as usize])));
        for k in 0..6 {
            if (cs[0] | cs[1] | cs[2]) & (1 << k) == 0 {
                continue;
            }
            next.clear();
            for i in 0..poly.len() {
                let (p, q) = (&poly[i], &poly[(i + 1) % poly.len()]);
                let (dp, dq) = (distance(p.0, k), distance(q.0, k));
                if dp >= 0.0 {
                    next.push(*p);
                }
                if (dp >= 0.0) != (dq >= 0.0) {
                    // From the inside corner, so that the two triangles
                    // sharing an edge cut it at bit-identical points (no
                    // cracks).
                    let (a, b, da, db) = if dp >= 0.0 { (p, q, dp, dq) } else { (q, p, dq, dp) };
                    let s = da / (da - db);
                    let c = std::array::from_fn(|j| a.0[j] + (b.0[j] - a.0[j]) * s);
                    next.push((c, a.1.lerp(&b.1, s)));
                }
            }
            std::mem::swap(&mut poly, &mut next);
            if poly.len() < 3 {
                break;
            }
        }
        if poly.len() < 3 {
            continue;
        }
        let base = clip.len() as u32;
        for (c, v) in &poly {
            clip.push(*c);
            varyings.push(*v);
        }
        for i in 1..poly.len() as u32 - 1 {
            out.push([base, base + i, base + i + 1]);
            source.push(t as u32);
        }
    }
}

/// Clip-space positions `m · (p, 1)` of world points, rounded to `f32`.
#[must_use]
pub fn project(m: &Mat4, points: &[Vec3]) -> Vec<[f32; 4]> {
    points
        .par_iter()
        .map(|p| {
            let c = *m * Vec4::new(p.x, p.y, p.z, 1.0);
            [c.x as f32, c.y as f32, c.z as f32, c.w as f32]
        })
        .collect()
}

/// Triangles ready for the rasteriser: clipped, their corners in window space.
#[derive(Clone, Debug, Default)]
pub struct Clipped {
    /// Window-space corners (the inputs', then those clipping made).
    pub screen: Vec<ScreenVertex>,
    /// The triangles to draw.
    pub triangles: Vec<[u32; 3]>,
    /// The input triangle each came from.
    pub source: Vec<u32>,
}

/// Clips `triangles` over clip-space corners `clip` (their `varyings`
/// extended alongside) and maps every corner to a `width × height` window.
#[must_use]
pub fn clip_to_window<V: Lerp>(mut clip: Vec<[f32; 4]>, varyings: &mut Vec<V>, triangles: &[[u32; 3]], width: u32, height: u32) -> Clipped {
    let mut out = Clipped::default();
    clip_triangles(&mut clip, varyings, triangles, &mut out.triangles, &mut out.source);
    out.screen = clip.par_iter().map(|&c| ScreenVertex::new(c, width, height)).collect();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_through_the_near_plane_becomes_a_quad() {
        // w = 1 everywhere; one corner behind the near plane (z < −w).
        let mut clip = vec![[0.0, 0.0, 0.0, 1.0], [0.5, 0.0, 0.0, 1.0], [0.0, 0.5, -3.0, 1.0]];
        let mut vary = vec![(), (), ()];
        let (mut out, mut src) = (Vec::new(), Vec::new());
        clip_triangles(&mut clip, &mut vary, &[[0, 1, 2]], &mut out, &mut src);
        assert_eq!(out.len(), 2);
        assert_eq!(src, [0, 0]);
        for tri in &out {
            for &i in tri {
                assert_eq!(outcode(clip[i as usize]), 0);
            }
        }
        // The cut lies on z = −w at a third of the way to the far corner.
        assert!(clip.iter().any(|c| (c[2] + 1.0).abs() < 1e-6 && (c[1] - 0.5 / 3.0).abs() < 1e-6));
    }

    #[test]
    fn triangles_outside_one_plane_are_dropped_and_inside_ones_kept() {
        let mut clip = vec![[0.0, 0.0, 2.0, 1.0], [0.5, 0.0, 3.0, 1.0], [0.0, 0.5, 2.0, 1.0], [0.0, 0.0, 0.0, 1.0], [0.1, 0.0, 0.0, 1.0], [0.0, 0.1, 0.0, 1.0]];
        let mut vary = vec![(); 6];
        let (mut out, mut src) = (Vec::new(), Vec::new());
        clip_triangles(&mut clip, &mut vary, &[[0, 1, 2], [3, 4, 5]], &mut out, &mut src);
        assert_eq!(out, [[3, 4, 5]]);
        assert_eq!(src, [1]);
    }
}
