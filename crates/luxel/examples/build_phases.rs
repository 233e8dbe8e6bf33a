//! Times the phases of a scene build on 1 and 2 threads (a development aid).
use luxel::geometry::{Bvh, Meshes};
use std::time::Instant;
fn main() {
    let mesh = luxel::geometry::geodesic::displaced_sphere(1_000_000);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let t = Instant::now();
            let mut m = Meshes::default();
            m.add(&mesh, 0).unwrap();
            let add = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let prims: Vec<_> = (0..m.triangles.len() as u32).map(|i| (i, m.triangle_bounds(i))).collect();
            let bounds = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let bvh = Bvh::build(&prims);
            let build = t.elapsed().as_secs_f64();
            let order: Vec<u32> = bvh.primitives.clone();
            let t = Instant::now();
            m.reorder(&order);
            let reorder = t.elapsed().as_secs_f64();
            println!("{threads} thread(s): add {add:.3} s, bounds {bounds:.3} s, BVH {build:.3} s, reorder {reorder:.3} s");
        });
    }
}
