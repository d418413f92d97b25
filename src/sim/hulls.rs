//! A URDF's `<mesh>` collision geometry as convex shapes: each mesh element's convex hull
//! (parry3d-f64), and how well the hulls fill their link — mesh volume / hull volume per link —
//! the number that decides between a hull and a convex decomposition (docs/robots.md).
use crate::error::{Error, Result};
use crate::robot::mesh::{mesh_in_link_frame, TriMesh};
use crate::robot::RobotModel;
use parry3d_f64::math::Vector;
use parry3d_f64::shape::ConvexPolyhedron;
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};

/// The convex hull of a mesh's vertices.
pub fn convex_hull(mesh: &TriMesh) -> Option<ConvexPolyhedron> {
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v.x, v.y, v.z))
        .collect();
    ConvexPolyhedron::from_convex_hull(&points)
}

/// The enclosed volume of a convex polyhedron (its faces triangulated, tetrahedra summed).
pub fn hull_volume(hull: &ConvexPolyhedron) -> f64 {
    let (points, triangles) = hull.to_trimesh();
    let mesh = TriMesh {
        vertices: points
            .iter()
            .map(|p| nalgebra::Point3::new(p.x, p.y, p.z))
            .collect(),
        triangles,
    };
    mesh.volume()
}

/// Total hull volume of a convex decomposition (V-HACD with parry's defaults), and its parts.
pub fn decomposition_volume(mesh: &TriMesh) -> (f64, usize) {
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v.x, v.y, v.z))
        .collect();
    let parts = VHACD::decompose(&VHACDParameters::default(), &points, &mesh.triangles, true)
        .compute_convex_hulls(4);
    let volume = parts
        .iter()
        .filter_map(|(points, _)| ConvexPolyhedron::from_convex_hull(points))
        .map(|h| hull_volume(&h))
        .sum();
    (volume, parts.len())
}

/// How the hulls of one link's mesh elements fill it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFill {
    pub link: String,
    pub meshes: usize,
    pub triangles: usize,
    /// Σ |mesh volume| over the link's mesh elements (m³).
    pub mesh_volume: f64,
    /// Σ hull volume (m³).
    pub hull_volume: f64,
}

impl LinkFill {
    /// mesh / hull: 1 for a convex link, small where a hull fills a concave link badly.
    pub fn ratio(&self) -> f64 {
        self.mesh_volume / self.hull_volume
    }
}

/// Per link with `<mesh>` collision elements: their hulls' fill. Errors name the mesh file.
pub fn link_fills(model: &RobotModel) -> Result<Vec<LinkFill>> {
    let mut fills = Vec::new();
    for link in &model.links {
        let meshes: Vec<TriMesh> = link
            .collisions
            .iter()
            .filter_map(mesh_in_link_frame)
            .collect::<Result<_>>()?;
        if meshes.is_empty() {
            continue;
        }
        let mut fill = LinkFill {
            link: link.name.clone(),
            meshes: meshes.len(),
            triangles: 0,
            mesh_volume: 0.0,
            hull_volume: 0.0,
        };
        for m in &meshes {
            let hull = convex_hull(m).ok_or_else(|| {
                Error::Invalid(format!(
                    "{}: link `{}`: a mesh is degenerate (flat or empty)",
                    model.source.display(),
                    link.name
                ))
            })?;
            fill.triangles += m.triangles.len();
            fill.mesh_volume += m.volume();
            fill.hull_volume += hull_volume(&hull);
        }
        fills.push(fill);
    }
    Ok(fills)
}
