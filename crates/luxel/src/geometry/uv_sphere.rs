//! The unit UV sphere of ../shared/reference/gl, built exactly by its
//! recipe (so `luxel bench mesh --uv-sphere S` reproduces those buffers bit
//! for bit): S stacks, L = 2S slices, rings from the north pole, the seam
//! column duplicated, `position = normal = (sin φ cos θ, cos φ, −sin φ sin θ)`
//! with every product in `f64` rounded to `f32`, counter-clockwise seen
//! from outside.

use super::TriangleMesh;
use std::f64::consts::PI;

/// The UV sphere with `stacks` stacks and `2 × stacks` slices.
#[must_use]
pub fn uv_sphere(stacks: u32) -> TriangleMesh {
    let (s, l) = (stacks.max(2), 2 * stacks.max(2));
    let mut positions = Vec::with_capacity(((s + 1) * (l + 1)) as usize);
    for i in 0..=s {
        let phi = PI * f64::from(i) / f64::from(s);
        let (sin_phi, cos_phi) = match i {
            0 => (0.0, 1.0),
            _ if i == s => (0.0, -1.0),
            _ => (phi.sin(), phi.cos()),
        };
        for j in 0..=l {
            let theta = 2.0 * PI * f64::from(j) / f64::from(l);
            positions.push([(sin_phi * theta.cos()) as f32, cos_phi as f32, (-sin_phi * theta.sin()) as f32]);
        }
    }
    let at = |i: u32, j: u32| i * (l + 1) + j;
    let mut triangles = Vec::new();
    for i in 0..s {
        for j in 0..l {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i == 0 {
                triangles.push([a, b, c]);
            } else if i == s - 1 {
                triangles.push([a, b, d]);
            } else {
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
    }
    TriangleMesh { name: format!("UV sphere, {s} stacks × {l} slices"), normals: positions.clone(), positions, uvs: Vec::new(), triangles }
}
