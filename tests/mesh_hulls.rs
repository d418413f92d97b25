//! The STL reader against an independent reader and exact volumes, and the convex hulls of the
//! reference meshes against their defining property: in every direction the hull reaches exactly
//! as far as the mesh's farthest vertex (its support function), computed without parry.
mod common;
use iknet_bench::robot::load_urdf;
use iknet_bench::robot::mesh::{mesh_in_link_frame, read_stl, TriMesh};
use iknet_bench::sim::hulls::{convex_hull, hull_volume, link_fills};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn ascii_and_binary_stl_read_with_exact_volumes() {
    let dir = tempfile::tempdir().unwrap();
    // The unit right tetrahedron, outward normals: volume 1/6.
    let tris = [
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    ];
    let mut ascii = String::from("solid t\n");
    let mut binary = vec![0u8; 80];
    binary.extend(4u32.to_le_bytes());
    for t in &tris {
        ascii += "facet normal 0 0 0\nouter loop\n";
        binary.extend([0u8; 12]);
        for v in t {
            ascii += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
            for c in v {
                binary.extend((*c as f32).to_le_bytes());
            }
        }
        ascii += "endloop\nendfacet\n";
        binary.extend([0u8; 2]);
    }
    ascii += "endsolid t\n";
    let (a, b) = (dir.path().join("a.stl"), dir.path().join("b.stl"));
    std::fs::write(&a, ascii).unwrap();
    std::fs::write(&b, &binary).unwrap();
    for path in [&a, &b] {
        let m = read_stl(path).unwrap();
        assert_eq!(m.triangles.len(), 4);
        assert!((m.volume() - 1.0 / 6.0).abs() < 1e-15, "{}", m.volume());
        let hull = convex_hull(&m).unwrap();
        assert!((hull_volume(&hull) - 1.0 / 6.0).abs() < 1e-12);
    }
    std::fs::write(&b, &binary[..100]).unwrap();
    let e = read_stl(&b).unwrap_err().to_string();
    assert!(e.contains("b.stl") && e.contains("neither"), "{e}");
}

fn support(points: impl Iterator<Item = Vector3<f64>>, d: &Vector3<f64>) -> f64 {
    points.map(|p| p.dot(d)).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn hulls_of_the_reference_meshes_reach_exactly_as_far_as_the_meshes() {
    let Some(reference) =
        common::shared_reference("hulls_of_the_reference_meshes", "robots/so101/so101.urdf")
    else {
        return;
    };
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for urdf in [
        "robots/so101/so101.urdf",
        "robots/ur5/ur5_robot.urdf",
        "robots/panda/panda.urdf",
    ] {
        let model = load_urdf(&reference.join(urdf)).unwrap();
        let mut checked = 0;
        for shape in model.links.iter().flat_map(|l| &l.collisions) {
            let Some(mesh) = mesh_in_link_frame(shape) else {
                continue;
            };
            let mesh: TriMesh = mesh.unwrap();
            let hull = convex_hull(&mesh).unwrap();
            for _ in 0..100 {
                let d = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let of_mesh = support(mesh.vertices.iter().map(|v| v.coords), &d);
                let of_hull = support(
                    hull.points().iter().map(|p| Vector3::new(p.x, p.y, p.z)),
                    &d,
                );
                assert!(
                    (of_mesh - of_hull).abs() < 1e-9,
                    "{urdf}: {of_mesh} vs {of_hull}"
                );
            }
            // Every hull vertex is a mesh vertex (nothing invented).
            for p in hull.points() {
                let p = Point3::new(p.x, p.y, p.z);
                assert!(mesh.vertices.iter().any(|v| (v - p).norm() < 1e-12));
            }
            checked += 1;
        }
        assert!(checked >= 7, "{urdf}: {checked} meshes");
        for fill in link_fills(&model).unwrap() {
            eprintln!(
                "{urdf:<28} {:<26} {} meshes {:>6} triangles: mesh {:.3e} m³, hulls {:.3e} m³, fill {:.3}",
                fill.link, fill.meshes, fill.triangles, fill.mesh_volume, fill.hull_volume, fill.ratio()
            );
            assert!(fill.hull_volume > 0.0);
        }
    }
}
