//! A deterministic test mesh: a displaced geodesic sphere (an icosahedron
//! whose faces are split into f² triangles, 20 f² in all, pushed onto the
//! unit sphere and displaced by a smooth bumpy function). `luxel bench mesh`
//! writes it, so anyone can reproduce the benchmark figures. It is closed
//! and welded: every edge is shared by exactly two triangles.

use super::TriangleMesh;
use crate::math::Vec3;
use std::collections::HashMap;

/// The mesh with about `triangles` triangles (exactly 20 f², f ≥ 1).
#[must_use]
pub fn displaced_sphere(triangles: usize) -> TriangleMesh {
    let f = ((triangles as f64 / 20.0).sqrt().round() as usize).max(1);
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let ico: Vec<Vec3> = [
        (-1.0, t, 0.0), (1.0, t, 0.0), (-1.0, -t, 0.0), (1.0, -t, 0.0),
        (0.0, -1.0, t), (0.0, 1.0, t), (0.0, -1.0, -t), (0.0, 1.0, -t),
        (t, 0.0, -1.0), (t, 0.0, 1.0), (-t, 0.0, -1.0), (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let faces: [[usize; 3]; 20] = [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    let mut points: Vec<Vec3> = ico.clone();
    // Edge points are made once per edge, from its lower corner, so both
    // faces that share the edge use the very same vertices.
    let mut edges: HashMap<(usize, usize), Vec<u32>> = HashMap::new();
    let mut edge_point = |points: &mut Vec<Vec3>, a: usize, b: usize, k: usize| -> u32 {
        let (lo, hi, kk) = if a < b { (a, b, k) } else { (b, a, f - k) };
        let list = edges.entry((lo, hi)).or_insert_with(|| {
            (1..f)
                .map(|s| {
                    points.push((ico[lo] * (f - s) as f64 + ico[hi] * s as f64).normalize());
                    (points.len() - 1) as u32
                })
                .collect()
        });
        list[kk - 1]
    };
    let mut tris = Vec::with_capacity(20 * f * f);
    for &[a, b, c] in &faces {
        // Grid (i, j), i + j ≤ f: weight of b is i/f, of c is j/f.
        let mut grid = vec![0u32; (f + 1) * (f + 1)];
        for i in 0..=f {
            for j in 0..=f - i {
                let id = match (i, j) {
                    (0, 0) => a as u32,
                    (i, 0) if i == f => b as u32,
                    (0, j) if j == f => c as u32,
                    (i, 0) => edge_point(&mut points, a, b, i),
                    (0, j) => edge_point(&mut points, a, c, j),
                    (i, j) if i + j == f => edge_point(&mut points, b, c, j),
                    (i, j) => {
                        let w = (f - i - j) as f64;
                        points.push((ico[a] * w + ico[b] * i as f64 + ico[c] * j as f64).normalize());
                        (points.len() - 1) as u32
                    }
                };
                grid[i * (f + 1) + j] = id;
            }
        }
        let g = |i: usize, j: usize| grid[i * (f + 1) + j];
        for i in 0..f {
            for j in 0..f - i {
                tris.push([g(i, j), g(i + 1, j), g(i, j + 1)]);
                if i + j + 1 < f {
                    tris.push([g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)]);
                }
            }
        }
    }
    let positions: Vec<[f32; 3]> = points
        .iter()
        .map(|p| {
            let bump = 0.06 * (7.0 * p.x).sin() * (5.0 * p.y).cos() + 0.04 * (11.0 * p.z + 3.0 * p.x).sin() + 0.02 * (23.0 * p.y).sin();
            let q = *p * (1.0 + bump);
            [q.x as f32, q.y as f32, q.z as f32]
        })
        .collect();
    let mut normals = vec![Vec3::ZERO; positions.len()];
    let v = |i: u32| Vec3::new(positions[i as usize][0].into(), positions[i as usize][1].into(), positions[i as usize][2].into());
    for t in &tris {
        let n = (v(t[1]) - v(t[0])).cross(v(t[2]) - v(t[0]));
        for &i in t {
            normals[i as usize] += n;
        }
    }
    let normals = normals.iter().map(|n| n.normalize_or_zero()).map(|n| [n.x as f32, n.y as f32, n.z as f32]).collect();
    TriangleMesh { name: format!("displaced geodesic sphere, f = {f}"), positions, normals, uvs: Vec::new(), triangles: tris }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_and_welded_with_outward_faces() {
        for n in [20, 500, 20_000] {
            let m = displaced_sphere(n);
            let f = ((n as f64 / 20.0).sqrt().round() as usize).max(1);
            assert_eq!(m.triangles.len(), 20 * f * f);
            // Euler: V − E + F = 2 with E = 3F/2 for a closed mesh.
            assert_eq!(m.positions.len() as i64 - 3 * m.triangles.len() as i64 / 2 + m.triangles.len() as i64, 2);
            let mut edges = HashMap::new();
            for t in &m.triangles {
                for k in 0..3 {
                    *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
                }
            }
            // Every directed edge once, and its twin present: consistently wound.
            assert!(edges.iter().all(|(&(a, b), &c)| c == 1 && edges.contains_key(&(b, a))));
            // Outward: the first triangle's normal points away from the centre.
            let p = |i: u32| Vec3::new(m.positions[i as usize][0].into(), m.positions[i as usize][1].into(), m.positions[i as usize][2].into());
            let t = m.triangles[0];
            assert!((p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])).dot(p(t[0])) > 0.0);
        }
    }
}
