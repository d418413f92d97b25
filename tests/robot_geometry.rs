//! The project's collision primitives enclose the reference meshes: every vertex of each ROBOTIS STL
//! mesh lies inside the union of its link's boxes, and the volume ratio (mesh volume / box volume)
//! says how tight the enclosure is.
mod common;
use iknet_bench::robot::{default_robot, load_urdf, Geometry};
use nalgebra::Point3;
use std::path::Path;

/// Minimal binary STL reader (independent of the mesh loader the simulator uses).
fn read_binary_stl(path: &Path) -> Vec<[Point3<f64>; 3]> {
    let bytes = std::fs::read(path).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(
        bytes.len(),
        84 + 50 * n,
        "{} is not a binary STL",
        path.display()
    );
    (0..n)
        .map(|i| {
            let o = 84 + 50 * i + 12;
            let f = |k: usize| {
                f32::from_le_bytes(bytes[o + 4 * k..o + 4 * k + 4].try_into().unwrap()) as f64
            };
            [
                Point3::new(f(0), f(1), f(2)),
                Point3::new(f(3), f(4), f(5)),
                Point3::new(f(6), f(7), f(8)),
            ]
        })
        .collect()
}

#[test]
fn boxes_enclose_reference_meshes() {
    let Some(reference) = common::shared_reference(
        "boxes_enclose_reference_meshes",
        "open_manipulator_x/open_manipulator_x.urdf",
    ) else {
        return;
    };
    let theirs = load_urdf(&reference.join("open_manipulator_x/open_manipulator_x.urdf")).unwrap();
    let ours = default_robot().unwrap();
    let mut checked = 0;
    for link in &theirs.links {
        let Some(vis) = link.visuals.first() else {
            continue;
        };
        let Geometry::Mesh { path, scale } = &vis.geometry else {
            continue;
        };
        let mine = &ours.links[ours.link_index(&link.name).unwrap()];
        assert!(
            !mine.collisions.is_empty(),
            "{} has no collision primitives",
            link.name
        );
        let tris = read_binary_stl(path);
        let mut mesh_volume = 0.0;
        let mut outside = 0;
        let mut worst: f64 = 0.0;
        for t in &tris {
            let p =
                t.map(|v| vis.origin * Point3::new(v.x * scale.x, v.y * scale.y, v.z * scale.z));
            mesh_volume += p[0].coords.dot(&p[1].coords.cross(&p[2].coords)) / 6.0;
            for v in p {
                // Distance outside the nearest box (0 when inside one).
                let excess = mine
                    .collisions
                    .iter()
                    .map(|s| {
                        let Geometry::Box { size } = s.geometry else {
                            panic!("expected boxes")
                        };
                        let local = s.origin.inverse_transform_point(&v);
                        (0..3)
                            .map(|k| local[k].abs() - size[k] / 2.0)
                            .fold(f64::NEG_INFINITY, f64::max)
                    })
                    .fold(f64::INFINITY, f64::min);
                if excess > 1e-9 {
                    outside += 1;
                    worst = worst.max(excess);
                }
            }
        }
        let box_volume: f64 = mine
            .collisions
            .iter()
            .map(|s| match s.geometry {
                Geometry::Box { size } => size.x * size.y * size.z,
                _ => unreachable!(),
            })
            .sum();
        eprintln!(
            "{:<18} {:>6} triangles, mesh volume {:.3e} m³, boxes {:.3e} m³, ratio {:.3}",
            link.name,
            tris.len(),
            mesh_volume.abs(),
            box_volume,
            mesh_volume.abs() / box_volume
        );
        assert_eq!(
            outside, 0,
            "{}: {outside} vertices outside the boxes (worst {worst:.2e} m)",
            link.name
        );
        assert!(
            mesh_volume.abs() / box_volume > 0.1,
            "{}: enclosure implausibly loose",
            link.name
        );
        checked += 1;
    }
    assert_eq!(checked, 7);
}
