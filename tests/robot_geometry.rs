//! The project's collision primitives enclose the reference meshes: for every shipped robot, every
//! point of each reference STL mesh's surface (its vertices and a grid on each triangle) lies
//! inside the union of its link's boxes (cylinders too, on the UR5), and the volume ratio (mesh
//! volume / primitive volume) says how tight the enclosure is. `scripts/write_robot_urdfs.py` checks every triangle exactly (by
//! clipping) when it writes the boxes; this is the independent check.
mod common;
use iknet_bench::robot::{load_urdf, Geometry, Shape, ShippedRobot, SHIPPED};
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

/// The reference meshes of a link: its collision meshes, else (when its collision geometry is
/// primitives, as the Panda fingers') its visual meshes.
fn reference_meshes(link: &iknet_bench::robot::Link) -> Vec<&Shape> {
    fn meshes(shapes: &[Shape]) -> Vec<&Shape> {
        shapes
            .iter()
            .filter(|s| matches!(s.geometry, Geometry::Mesh { .. }))
            .collect()
    }
    let c = meshes(&link.collisions);
    if c.is_empty() {
        meshes(&link.visuals)
    } else {
        c
    }
}

/// How far `v` lies outside the nearest of `parts` (boxes or cylinders; ≤ 0 when inside one).
fn excess(parts: &[Shape], v: &Point3<f64>) -> f64 {
    parts
        .iter()
        .map(|s| {
            let local = s.origin.inverse_transform_point(v);
            match s.geometry {
                Geometry::Box { size } => (0..3)
                    .map(|k| local[k].abs() - size[k] / 2.0)
                    .fold(f64::NEG_INFINITY, f64::max),
                // URDF cylinders run along their frame's z.
                Geometry::Cylinder { radius, length } => {
                    (local.x.hypot(local.y) - radius).max(local.z.abs() - length / 2.0)
                }
                _ => panic!("expected boxes or cylinders"),
            }
        })
        .fold(f64::INFINITY, f64::min)
}

fn volume(part: &Shape) -> f64 {
    match part.geometry {
        Geometry::Box { size } => size.x * size.y * size.z,
        Geometry::Cylinder { radius, length } => std::f64::consts::PI * radius * radius * length,
        _ => unreachable!(),
    }
}

/// Every vertex of every reference mesh of `robot`, and a grid of points on every triangle, lies
/// inside its link's boxes; returns the number of links checked.
fn check_enclosure(robot: &ShippedRobot) -> Option<usize> {
    let test = format!("boxes_enclose_reference_meshes_{}", robot.name);
    let reference = common::shared_reference(&test, robot.reference_urdf)?;
    let theirs = load_urdf(&reference.join(robot.reference_urdf)).unwrap();
    let ours = load_urdf(&robot.urdf_path()).unwrap();
    let mut checked = 0;
    for link in &theirs.links {
        let shapes = reference_meshes(link);
        if shapes.is_empty() {
            continue;
        }
        let mine = &ours.links[ours.link_index(&link.name).unwrap()];
        assert!(
            !mine.collisions.is_empty(),
            "{}: {} has no collision primitives",
            robot.name,
            link.name
        );
        let (mut triangles, mut mesh_volume, mut outside, mut worst) = (0, 0.0, 0, 0.0f64);
        for shape in shapes {
            let Geometry::Mesh { path, scale } = &shape.geometry else {
                unreachable!()
            };
            let tris = read_binary_stl(path);
            triangles += tris.len();
            let mut volume = 0.0;
            for t in &tris {
                let p = t.map(|v| {
                    shape.origin * Point3::new(v.x * scale.x, v.y * scale.y, v.z * scale.z)
                });
                volume += p[0].coords.dot(&p[1].coords.cross(&p[2].coords)) / 6.0;
                // The surface, not only the vertices: a 10-step barycentric grid on every
                // triangle (a face crossing the cut between two boxes can leave both).
                const STEPS: usize = 10;
                for i in 0..=STEPS {
                    for j in 0..=STEPS - i {
                        let (a, b) = (i as f64 / STEPS as f64, j as f64 / STEPS as f64);
                        let v = Point3::from(
                            p[0].coords * a + p[1].coords * b + p[2].coords * (1.0 - a - b),
                        );
                        let e = excess(&mine.collisions, &v);
                        if e > 1e-9 {
                            outside += 1;
                            worst = worst.max(e);
                        }
                    }
                }
            }
            mesh_volume += f64::abs(volume);
        }
        let primitive_volume: f64 = mine.collisions.iter().map(volume).sum();
        eprintln!(
            "{:<6} {:<26} {:>7} triangles, mesh volume {:.3e} m³, primitives {:.3e} m³, ratio {:.3}",
            robot.name,
            link.name,
            triangles,
            mesh_volume,
            primitive_volume,
            mesh_volume / primitive_volume
        );
        assert_eq!(
            outside, 0,
            "{} {}: {outside} surface points outside the primitives (worst {worst:.2e} m)",
            robot.name, link.name
        );
        assert!(
            mesh_volume / primitive_volume > 0.1,
            "{} {}: enclosure implausibly loose",
            robot.name,
            link.name
        );
        checked += 1;
    }
    Some(checked)
}

#[test]
fn boxes_enclose_reference_meshes() {
    // Links with reference meshes per robot (the OpenManipulator-X's fingers count once each).
    for (name, links) in [("omx", 7), ("so101", 7), ("ur5", 7), ("panda", 11)] {
        let robot = SHIPPED.iter().find(|r| r.name == name).unwrap();
        if let Some(checked) = check_enclosure(robot) {
            assert_eq!(checked, links, "{name}");
        }
    }
}
