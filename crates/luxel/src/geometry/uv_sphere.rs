//! The unit UV sphere of ../shared/reference/gl, built exactly by its
//! recipe (so `luxel bench mesh --uv-sphere S` reproduces those buffers bit
//! for bit): S stacks, L = 2S slices, rings from the north pole, the seam
//! column duplicated, `position = normal = (sin φ cos θ, cos φ, −sin φ sin θ)`
//! with every product in `f64` rounded to `f32`, counter-clockwise seen
//! from outside.

use super::TriangleMesh;
use crate::math::Vec3;
use std::f64::consts::PI;

/// Stacks and slices of the sphere with `stacks` stacks (at least 2).
#[must_use]
pub fn size(stacks: u32) -> (u32, u32) {
    (stacks.max(2), 2 * stacks.max(2))
}

/// The unit directions of the vertices, ring by ring from the north pole,
/// `(stacks + 1) × (slices + 1)` of them (the seam column repeated), in
/// `f64`; vertex `(i, j)` is at index `i·(slices + 1) + j`.
#[must_use]
pub fn directions(stacks: u32) -> Vec<Vec3> {
    let (s, l) = size(stacks);
    let mut out = Vec::with_capacity(((s + 1) * (l + 1)) as usize);
    for i in 0..=s {
        let phi = PI * f64::from(i) / f64::from(s);
        let (sin_phi, cos_phi) = match i {
            0 => (0.0, 1.0),
            _ if i == s => (0.0, -1.0),
            _ => (phi.sin(), phi.cos()),
        };
        for j in 0..=l {
            let theta = 2.0 * PI * f64::from(j) / f64::from(l);
            out.push(Vec3::new(sin_phi * theta.cos(), cos_phi, -sin_phi * theta.sin()));
        }
    }
    out
}

/// The triangles over [`directions`], counter-clockwise seen from outside
/// (one per slice at each pole, two elsewhere).
#[must_use]
pub fn triangles(stacks: u32) -> Vec<[u32; 3]> {
    let (s, l) = size(stacks);
    let at = |i: u32, j: u32| i * (l + 1) + j;
    let mut out = Vec::new();
    for i in 0..s {
        for j in 0..l {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i == 0 {
                out.push([a, b, c]);
            } else if i == s - 1 {
                out.push([a, b, d]);
            } else {
                out.push([a, b, c]);
                out.push([a, c, d]);
            }
        }
    }
    out
}

/// The UV sphere with `stacks` stacks and `2 × stacks` slices.
#[must_use]
pub fn uv_sphere(stacks: u32) -> TriangleMesh {
    let (s, l) = size(stacks);
    let positions: Vec<[f32; 3]> = directions(stacks).iter().map(|d| d.as_vec3().to_array()).collect();
    TriangleMesh { name: format!("UV sphere, {s} stacks × {l} slices"), normals: positions.clone(), positions, uvs: Vec::new(), triangles: triangles(stacks) }
}
