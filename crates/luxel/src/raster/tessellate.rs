//! A scene's surfaces as triangles for the rasteriser.
//!
//! | shape | triangles |
//! |---|---|
//! | mesh | its own (world space, as loaded) |
//! | triangle, quad, box | 1, 2 and 12 |
//! | sphere | a UV sphere: `[render] sphere_stacks` stacks (default 64) × twice as many slices, vertex normals radial |
//! | plane | a square of side 4 × the camera's `far`, centred below the camera, clipped to the view like any triangle: two triangles, or for flat and Gouraud shading a grid of cells growing geometrically from an eighth of the camera's height near its foot |
//!
//! Each triangle keeps its object, its plane (so a fragment's position is
//! the exact crossing of its camera ray with that plane, as a ray caster
//! finds it) and whether its geometric normal is the interpolated one
//! (curved analytic shapes) or the face's.

use crate::geometry::{uv_sphere, Shape, Transform};
use crate::math::Vec3;
use crate::scene::Scene;

/// One rasterised triangle's constant data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// Index of the object in [`Scene::objects`].
    pub object: u32,
    /// Unit face normal, the shape's outward side (`None` on curved
    /// analytic shapes, whose geometric normal is the interpolated one).
    pub normal: Option<Vec3>,
    /// A point of the face's plane (its first corner).
    pub point: Vec3,
    /// The plane's unit normal (for the camera ray's crossing).
    pub plane: Vec3,
    /// Texture coordinates follow the plane's own formula, `[(p − o)·a,
    /// (p − o)·b]` for `(o, a, b)` (untransformed infinite planes, whose
    /// triangles are too large to interpolate them precisely).
    pub plane_uv: Option<(Vec3, Vec3, Vec3)>,
}

/// The scene as triangles: shared corners with shading normals and texture
/// coordinates, and per-triangle faces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneTriangles {
    /// Corner positions, world space.
    pub positions: Vec<Vec3>,
    /// Unit shading normals.
    pub normals: Vec<Vec3>,
    /// Texture coordinates.
    pub uvs: Vec<[f64; 2]>,
    /// Corner indices, counter-clockwise seen from the outward side.
    pub triangles: Vec<[u32; 3]>,
    /// One per triangle.
    pub faces: Vec<Face>,
}

impl SceneTriangles {
    fn push_triangle(&mut self, corners: [(Vec3, Vec3, [f64; 2]); 3], object: u32, curved: bool, plane_uv: Option<(Vec3, Vec3, Vec3)>) {
        let base = self.positions.len() as u32;
        for (p, n, uv) in corners {
            self.positions.push(p);
            self.normals.push(n);
            self.uvs.push(uv);
        }
        self.triangles.push([base, base + 1, base + 2]);
        self.finish_face(object, curved, plane_uv);
    }

    /// Records the face of the last triangle pushed.
    fn finish_face(&mut self, object: u32, curved: bool, plane_uv: Option<(Vec3, Vec3, Vec3)>) {
        let [a, b, c] = self.triangles[self.triangles.len() - 1].map(|i| self.positions[i as usize]);
        let mut plane = (b - a).cross(c - a).normalize_or_zero();
        // Faces agree with their corners' normals about which side is out.
        let [na, nb, nc] = self.triangles[self.triangles.len() - 1].map(|i| self.normals[i as usize]);
        if plane.dot(na + nb + nc) < 0.0 {
            plane = -plane;
        }
        self.faces.push(Face { object, normal: (!curved).then_some(plane), point: a, plane, plane_uv });
    }
}

/// Where a fine plane's grid centres, in the plane's object space, and the
/// camera's distance from there: the view axis's crossing with the plane
/// when it meets it within half the square, else the camera's `foot`.
fn grid_centre(scene: &Scene, xf: &Option<Transform>, point: Vec3, normal: Vec3, local_eye: Vec3, foot: Vec3, r: f64) -> (Vec3, f64) {
    let forward = scene.camera.forward();
    let d = xf.as_ref().map_or(forward, |t| t.world_from_object.inverse().transform_vector3(forward));
    let along = d.dot(normal);
    if along.abs() > 1e-9 {
        let t = (point - local_eye).dot(normal) / along;
        let hit = local_eye + t * d;
        if t > 0.0 && (hit - foot).length() < 0.5 * r {
            return (hit, (hit - local_eye).length());
        }
    }
    (foot, (local_eye - foot).length())
}

/// Grid lines of a fine plane, in units of its half side `r`, symmetric
/// about its centre: the innermost cells 1/32 of the camera's `distance`
/// from there, the [`PLANE_CELLS`] of each side growing geometrically to
/// the edge.
fn plane_nodes(distance: f64, r: f64) -> Vec<f64> {
    let m = PLANE_CELLS;
    let first = (distance / 32.0).clamp(1e-3, r / m as f64);
    // The ratio q with first · (q^m − 1)/(q − 1) = r, by bisection.
    let reach = |q: f64| first * (q.powi(m as i32) - 1.0) / (q - 1.0);
    let (mut lo, mut hi) = (1.0 + 1e-9, 2.0);
    while reach(hi) < r {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if reach(mid) < r { lo = mid } else { hi = mid }
    }
    let q = 0.5 * (lo + hi);
    let side: Vec<f64> = (1..=m).map(|k| (first * (q.powi(k as i32) - 1.0) / (q - 1.0)).min(r) / r).collect();
    let mut nodes: Vec<f64> = side.iter().rev().map(|x| -x).collect();
    nodes.push(0.0);
    nodes.extend(&side);
    *nodes.first_mut().expect("nodes") = -1.0;
    *nodes.last_mut().expect("nodes") = 1.0;
    nodes
}

/// Cells from a fine plane's centre to each edge.
const PLANE_CELLS: usize = 64;

/// Triangulates every object of `scene` (spheres with `stacks` stacks).
/// With `fine_planes`, infinite planes become a grid whose cells grow
/// geometrically away from the camera's foot (for flat and Gouraud shading,
/// which light a plane only at its corners or faces: two triangles would
/// lose every point or spot light's pool); without, two triangles.
#[must_use]
pub fn tessellate(scene: &Scene, stacks: u32, fine_planes: bool) -> SceneTriangles {
    let mut out = SceneTriangles::default();
    let place = |xf: &Option<Transform>, p: Vec3| xf.as_ref().map_or(p, |t| t.point_to_world(p));
    let turn = |xf: &Option<Transform>, n: Vec3| xf.as_ref().map_or(n, |t| t.normal_to_world(n)).normalize_or_zero();
    for (index, object) in scene.objects.iter().enumerate() {
        let id = index as u32;
        let xf = &object.transform;
        match &object.shape {
            Shape::Sphere(s) => {
                let base = out.positions.len() as u32;
                let (st, sl) = uv_sphere::size(stacks);
                for (k, n) in uv_sphere::directions(stacks).into_iter().enumerate() {
                    let (i, j) = (k as u32 / (sl + 1), k as u32 % (sl + 1));
                    out.positions.push(place(xf, s.center + s.radius * n));
                    out.normals.push(turn(xf, n));
                    out.uvs.push([f64::from(j) / f64::from(sl), 1.0 - f64::from(i) / f64::from(st)]);
                }
                for t in uv_sphere::triangles(stacks) {
                    out.triangles.push(t.map(|v| v + base));
                    out.finish_face(id, true, None);
                }
            }
            Shape::Plane(p) => {
                // Texture coordinates along the ray caster's two directions.
                let (ua, ub) = p.normal.any_orthonormal_pair();
                let (u, v) = if ua.cross(ub).dot(p.normal) > 0.0 { (ua, ub) } else { (ub, ua) };
                let n = turn(xf, p.normal);
                let eye = scene.camera.position;
                // The square around the camera's foot on the plane.
                let local_eye = xf.as_ref().map_or(eye, |t| t.world_from_object.inverse().transform_point3(eye));
                let foot = local_eye - (local_eye - p.point).dot(p.normal) * p.normal;
                let r = scene.camera.far.max(1.0) * 2.0;
                let plane_uv = xf.is_none().then_some((p.point, ua, ub));
                // A fine grid centres where the view axis meets the plane
                // (what the camera looks at), else at the camera's foot.
                let (centre, distance) = if fine_planes { grid_centre(scene, xf, p.point, p.normal, local_eye, foot, r) } else { (foot, 1.0) };
                let corner = |a: f64, b: f64| {
                    let q = centre + a * r * u + b * r * v;
                    let rel = q - p.point;
                    (place(xf, q), n, [rel.dot(ua), rel.dot(ub)])
                };
                let nodes = if fine_planes { plane_nodes(distance, r) } else { vec![-1.0, 1.0] };
                // One vertex per grid node, shared by the cells around it
                // (Gouraud shading lights each once).
                let base = out.positions.len() as u32;
                for &b in &nodes {
                    for &a in &nodes {
                        let (p, n, uv) = corner(a, b);
                        out.positions.push(p);
                        out.normals.push(n);
                        out.uvs.push(uv);
                    }
                }
                let k = nodes.len() as u32;
                let at = |i: u32, j: u32| base + j * k + i;
                for j in 0..k - 1 {
                    for i in 0..k - 1 {
                        out.triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                        out.finish_face(id, false, plane_uv);
                        out.triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                        out.finish_face(id, false, plane_uv);
                    }
                }
            }
            Shape::Quad(q) => {
                let n = turn(xf, q.edge_u.cross(q.edge_v));
                let c = |a: f64, b: f64| (place(xf, q.origin + a * q.edge_u + b * q.edge_v), n, [a, b]);
                out.push_triangle([c(0.0, 0.0), c(1.0, 0.0), c(1.0, 1.0)], id, false, None);
                out.push_triangle([c(0.0, 0.0), c(1.0, 1.0), c(0.0, 1.0)], id, false, None);
            }
            Shape::Triangle(t) => {
                let n = turn(xf, (t.b - t.a).cross(t.c - t.a));
                out.push_triangle([(place(xf, t.a), n, [0.0, 0.0]), (place(xf, t.b), n, [1.0, 0.0]), (place(xf, t.c), n, [0.0, 1.0])], id, false, None);
            }
            Shape::Cuboid(b) => {
                // Each face as the ray caster parametrises it: uv from the
                // corner-relative position along two axes.
                let size = b.max - b.min;
                for axis in 0..3 {
                    for side in [0.0, 1.0] {
                        let mut normal = Vec3::ZERO;
                        normal[axis] = if side > 0.0 { 1.0 } else { -1.0 };
                        let (ua, va) = match axis {
                            0 => (2, 1),
                            1 => (0, 2),
                            _ => (0, 1),
                        };
                        let point = |a: f64, c: f64| {
                            let mut f = Vec3::ZERO;
                            f[axis] = side;
                            f[ua] = a;
                            f[va] = c;
                            let p = b.min + f * size;
                            (place(xf, p), turn(xf, normal), [f[ua], f[va]])
                        };
                        let (p00, p10, p11, p01) = (point(0.0, 0.0), point(1.0, 0.0), point(1.0, 1.0), point(0.0, 1.0));
                        // Counter-clockwise seen from outside.
                        let outward = (p10.0 - p00.0).cross(p11.0 - p00.0).dot(p00.1) > 0.0;
                        if outward {
                            out.push_triangle([p00, p10, p11], id, false, None);
                            out.push_triangle([p00, p11, p01], id, false, None);
                        } else {
                            out.push_triangle([p00, p11, p10], id, false, None);
                            out.push_triangle([p00, p01, p11], id, false, None);
                        }
                    }
                }
            }
            // Meshes are drawn below; moving ones are not drawn (docs/spectral-and-time.md).
            Shape::Mesh(_) | Shape::Instance(_) => {}
        }
    }
    // Mesh triangles, as the scene stores them (already in world space).
    let m = scene.meshes();
    for (t, tri) in m.triangles.iter().enumerate() {
        let object = m.owner(t as u32);
        let smooth = matches!(scene.objects[object as usize].shape, Shape::Mesh(r) if r.smooth);
        let p = tri.map(|i| {
            let q = m.positions[i as usize];
            Vec3::new(q[0].into(), q[1].into(), q[2].into())
        });
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let corners = std::array::from_fn(|k| {
            let i = tri[k] as usize;
            let n = if smooth {
                let n = m.normals[i];
                Vec3::new(n[0].into(), n[1].into(), n[2].into()).try_normalize().unwrap_or(face)
            } else {
                face
            };
            let uv = m.uvs.get(i).map_or([0.0; 2], |w| [f64::from(w[0]), f64::from(w[1])]);
            (p[k], n, uv)
        });
        out.push_triangle(corners, object, false, None);
    }
    out
}
