fn main() {
    let m = codegen::urdf::load_urdf_file(std::path::Path::new("robots/humanoid.urdf")).unwrap();
    let frames = codegen::catalogue::default_contact_frames(&m);
    println!("{frames:?}");
    let t = std::time::Instant::now();
    for f in codegen::catalogue::functions(&m, &frames).unwrap() {
        let c = f.op_counts();
        println!(
            "{:40} total {:6}  {:?}  graph {}",
            f.name,
            c.total(),
            c,
            f.graph.nodes().len()
        );
    }
    println!("{:?}", t.elapsed());
}
