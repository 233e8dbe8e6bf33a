//! Prints the shape of the BVH over the benchmark mesh (a development aid).
fn main() {
    let mesh = luxel::geometry::geodesic::displaced_sphere(1_000_000);
    let model = luxel::scene::import::Model { parts: vec![luxel::scene::import::ModelPart { mesh, material: None }], ..Default::default() };
    let scene = luxel::scene::scene_from_model(model, "m");
    let bvh = scene.bvh();
    let root = bvh.bounds().half_area();
    let (mut inner, mut leaf) = (0.0f64, 0.0f64);
    for n in &bvh.nodes {
        for k in 0..4 {
            if n.count[k] == luxel::geometry::bvh::EMPTY_SLOT {
                continue;
            }
            let a = f64::from(n.slot_bounds(k).half_area() / root);
            if n.count[k] > 0 { leaf += a * f64::from(n.count[k]); } else { inner += a; }
        }
    }
    println!("{} 4-wide nodes; SAH: expected node visits {inner:.1}, primitive tests {leaf:.1}", bvh.nodes.len());
}
