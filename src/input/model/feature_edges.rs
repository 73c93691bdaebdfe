//! The feature edges of a triangle mesh: the lines a wireframe drawing keeps.
//!
//! An edge is kept when it bounds one triangle only (a boundary), more than two (a seam), or two
//! whose normals differ by more than [`FEATURE_ANGLE_DEG`]; the edges of smooth curved surfaces
//! (a cylinder's facets) are dropped. Computed once, when a model is loaded.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use crate::input::model::mesh::Mesh;

/// Two faces meeting at more than this angle make a feature edge.
pub const FEATURE_ANGLE_DEG: f64 = 30.0;

/// Most edges drawn per robot: the longest are kept (one frame at 160×50 with two arms stays
/// well under 2 ms).
pub const EDGE_BUDGET: usize = 1500;

/// The feature edges of `mesh`, in its coordinates.
#[must_use]
pub fn feature_edges(mesh: &Mesh) -> Vec<[Point3<f64>; 2]> {
    let (mesh, edges) = feature_edge_indices(mesh);
    edges
        .into_iter()
        .filter_map(|[i, j]| Some([*mesh.vertices.get(i)?, *mesh.vertices.get(j)?]))
        .collect()
}

/// The welded mesh ([`Mesh::welded`]) and its feature edges as vertex index pairs `[low, high]`
/// into it, sorted: the edges drawn and the triangles that hide them share their vertices.
#[must_use]
pub fn feature_edge_indices(mesh: &Mesh) -> (Mesh, Vec<[usize; 2]>) {
    let mesh = mesh.welded();
    let cos_limit = FEATURE_ANGLE_DEG.to_radians().cos();
    let mut faces_of: HashMap<(usize, usize), Vec<Vector3<f64>>> = HashMap::new();
    for t in &mesh.triangles {
        let (Some(a), Some(b), Some(c)) = (
            mesh.vertices.get(t[0]),
            mesh.vertices.get(t[1]),
            mesh.vertices.get(t[2]),
        ) else {
            continue;
        };
        let normal = (b - a).cross(&(c - a));
        let Some(normal) = normal.try_normalize(0.0) else {
            continue;
        };
        for (i, j) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            faces_of
                .entry((i.min(j), i.max(j)))
                .or_default()
                .push(normal);
        }
    }
    let mut keys: Vec<_> = faces_of
        .into_iter()
        .filter(|(_, normals)| match normals.as_slice() {
            [a, b] => a.dot(b) < cos_limit,
            _ => true,
        })
        .map(|(k, _)| k)
        .collect();
    keys.sort_unstable();
    let edges = keys.into_iter().map(|(i, j)| [i, j]).collect();
    (mesh, edges)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_keeps_its_twelve_edges() {
        // A unit cube of 12 triangles: 18 edges, of which the 6 face diagonals are flat.
        let v = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        let vertices = vec![
            v(0., 0., 0.),
            v(1., 0., 0.),
            v(1., 1., 0.),
            v(0., 1., 0.),
            v(0., 0., 1.),
            v(1., 0., 1.),
            v(1., 1., 1.),
            v(0., 1., 1.),
        ];
        let quads = [
            [0, 3, 2, 1],
            [4, 5, 6, 7],
            [0, 1, 5, 4],
            [1, 2, 6, 5],
            [2, 3, 7, 6],
            [3, 0, 4, 7],
        ];
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        let edges = feature_edges(&Mesh {
            vertices,
            triangles,
        });
        assert_eq!(edges.len(), 12);
        assert!(
            edges
                .iter()
                .all(|[a, b]| ((b - a).norm() - 1.0).abs() < 1e-12)
        );
    }
}
