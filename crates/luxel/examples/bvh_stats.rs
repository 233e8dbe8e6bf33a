//! Prints the SAH cost of the BVH over the benchmark mesh (a development aid).
use luxel::geometry::Aabb;
fn main() {
    let mesh = luxel::geometry::geodesic::displaced_sphere(1_000_000);
    let model = luxel::scene::import::Model { parts: vec![luxel::scene::import::ModelPart { mesh, material: None }], ..Default::default() };
    let scene = luxel::scene::scene_from_model(model, "m");
    let bvh = scene.bvh();
    let r = bvh.root.unwrap();
    let root = Aabb { min: r.min, max: r.max }.half_area();
    let (mut inner, mut leaf, mut prims, mut leaves) = (0.0f64, 0.0f64, 0usize, 0usize);
    for n in bvh.nodes() {
        let a = f64::from(Aabb { min: n.min, max: n.max }.half_area() / root);
        let c = n.meta & 0xffff;
        if c > 0 {
            leaf += a * f64::from(c);
            prims += c as usize;
            leaves += 1;
        } else {
            inner += a;
        }
    }
    println!("nodes {} leaves {leaves} prims {prims} SAH: expected inner-node visits {inner:.1}, primitive tests {leaf:.1}", bvh.node_count());
}
