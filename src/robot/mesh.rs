//! Triangle meshes of a URDF's `<mesh>` elements: STL (binary or ASCII) read in f64, placed in
//! the link frame, and their enclosed volume. The simulator's loader reads the same files for
//! rapier; this is the project's own reader, for the convex hulls of the collision geometry.
use super::model::{Geometry, Shape};
use crate::error::{Error, Result};
use nalgebra::Point3;
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// |Σ signed tetrahedron volumes|: the enclosed volume of a closed, consistently oriented
    /// mesh (overlapping closed pieces count once per piece).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum::<f64>()
            .abs()
    }
}

/// Reads a binary or ASCII STL; errors name the file.
pub fn read_stl(path: &Path) -> Result<TriMesh> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::Invalid(format!("{}: {m}", path.display()));
    let binary_len = |n: usize| 84 + 50 * n;
    let count = bytes
        .get(80..84)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize);
    let mesh = match count {
        // Binary files may begin with "solid" too; the length decides.
        Some(n) if bytes.len() == binary_len(n) => read_binary(&bytes, n),
        _ if bytes.starts_with(b"solid") => read_ascii(&bytes).map_err(bad)?,
        _ => {
            return Err(bad(
                "neither a binary STL (length ≠ 84 + 50·n) nor an ASCII one".into(),
            ))
        }
    };
    if mesh
        .vertices
        .iter()
        .any(|v| !v.coords.iter().all(|x| x.is_finite()))
    {
        return Err(bad("a vertex is not finite".into()));
    }
    if mesh.triangles.is_empty() {
        return Err(bad("no triangles".into()));
    }
    Ok(mesh)
}

fn read_binary(bytes: &[u8], n: usize) -> TriMesh {
    let f =
        |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64;
    let mut mesh = TriMesh::default();
    for i in 0..n {
        let o = 84 + 50 * i + 12;
        let base = mesh.vertices.len() as u32;
        for k in 0..3 {
            let p = o + 12 * k;
            mesh.vertices.push(Point3::new(f(p), f(p + 4), f(p + 8)));
        }
        mesh.triangles.push([base, base + 1, base + 2]);
    }
    mesh
}

fn read_ascii(bytes: &[u8]) -> std::result::Result<TriMesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "ASCII STL is not UTF-8".to_string())?;
    let mut mesh = TriMesh::default();
    for (line_no, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some("vertex") {
            continue;
        }
        let xyz: Vec<f64> = words
            .map(|w| w.parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| format!("line {}: a vertex coordinate is not a number", line_no + 1))?;
        let [x, y, z] = xyz[..] else {
            return Err(format!(
                "line {}: a vertex needs three coordinates",
                line_no + 1
            ));
        };
        mesh.vertices.push(Point3::new(x, y, z));
    }
    if mesh.vertices.len() % 3 != 0 {
        return Err("the vertex count is not a multiple of three".into());
    }
    mesh.triangles = (0..mesh.vertices.len() as u32 / 3)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    Ok(mesh)
}

/// A `<mesh>` shape's triangles in its link's frame (scaled, then placed by the shape's origin);
/// `None` for primitives.
pub fn mesh_in_link_frame(shape: &Shape) -> Option<Result<TriMesh>> {
    let Geometry::Mesh { path, scale } = &shape.geometry else {
        return None;
    };
    Some(read_stl(path).map(|mut m| {
        for v in &mut m.vertices {
            *v = shape.origin * Point3::new(v.x * scale.x, v.y * scale.y, v.z * scale.z);
        }
        m
    }))
}
