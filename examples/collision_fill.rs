//! How well convex shapes fill the reference arms' collision meshes, per link: the convex hull of
//! each mesh element, and a V-HACD convex decomposition (parry's defaults) of each. Prints the
//! table docs/robots.md quotes. Run: `cargo run --release --example collision_fill`.
use iknet_bench::robot::load_urdf;
use iknet_bench::robot::mesh::{mesh_in_link_frame, TriMesh};
use iknet_bench::sim::hulls::{decomposition_volume, link_fills};
use iknet_bench::util::reference::reference_dir;

fn main() -> iknet_bench::Result<()> {
    let reference = reference_dir();
    println!("| robot | link | meshes | triangles | mesh / hulls | mesh / V-HACD parts | parts | V-HACD s |");
    println!("|---|---|---|---|---|---|---|---|");
    for (robot, urdf) in [
        ("so101", "robots/so101/so101.urdf"),
        ("ur5", "robots/ur5/ur5_robot.urdf"),
        ("panda", "robots/panda/panda.urdf"),
    ] {
        let model = load_urdf(&reference.join(urdf))?;
        for fill in link_fills(&model)? {
            let link = &model.links[model.link_index(&fill.link).unwrap()];
            let meshes: Vec<TriMesh> = link
                .collisions
                .iter()
                .filter_map(mesh_in_link_frame)
                .collect::<iknet_bench::Result<_>>()?;
            let t0 = std::time::Instant::now();
            let (volume, parts) = meshes
                .iter()
                .map(decomposition_volume)
                .fold((0.0, 0), |(v, n), (dv, dn)| (v + dv, n + dn));
            println!(
                "| {robot} | {} | {} | {} | {:.3} | {:.3} | {parts} | {:.1} |",
                fill.link,
                fill.meshes,
                fill.triangles,
                fill.ratio(),
                fill.mesh_volume / volume,
                t0.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
