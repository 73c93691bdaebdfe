//! The triangles that hide lines behind a mesh robot, kept within a per-robot budget.
//!
//! Hidden-line removal rasterises every front-facing triangle into a depth buffer each frame, so
//! the cost of a frame grows with the triangles drawn. A robot whose meshes have more than
//! [`OCCLUDER_BUDGET`] triangles is simplified by *vertex clustering* (Rossignac and Borrel,
//! 1993): space is cut into cubes of one size, the vertices of a link that fall in one cube merge
//! into their mean, and the triangles that collapse go. The cube size is the smallest of a
//! geometric series that brings the robot within budget. Flat regions stay flat (the mean of
//! coplanar points is on their plane), and a convex corner moves inwards, so the simplified
//! surface hides little that the true one shows; the feature edges drawn with hidden lines
//! then run between the merged vertices, within one cube of where they were.
//!
//! The shipped arms (UR5: about 5,300 triangles, Panda: about 2,300) are within budget and
//! are drawn from their own triangles.

use std::collections::HashMap;

use nalgebra::Point3;

use crate::input::model::robot_model::LinkMesh;

/// Most occluding triangles per robot.
pub const OCCLUDER_BUDGET: usize = 6_000;

/// Cube sizes tried, each this much larger than the one before.
const GROWTH: f64 = 1.25;

/// The first cube size tried, as a fraction of the largest link's extent.
const FIRST_CELL: f64 = 1e-3;

/// How many cube sizes are tried at most (the last one merges each link into a point).
const MAX_TRIES: usize = 64;

/// Simplifies the robot's occluding triangles to at most `budget` (see the module doc);
/// returns the cube size used, mm, or `None` when they were within budget already.
pub fn simplify_to_budget(meshes: &mut [LinkMesh], budget: usize) -> Option<f64> {
    let total: usize = meshes.iter().map(|m| m.faces.len()).sum();
    if total <= budget {
        return None;
    }
    let extent = meshes
        .iter()
        .map(|m| extent_of(&m.vertices))
        .fold(0.0_f64, f64::max);
    if !(extent.is_finite() && extent > 0.0) {
        return None;
    }
    let mut cell = extent * FIRST_CELL;
    for _ in 0..MAX_TRIES {
        let count: usize = meshes.iter().map(|m| cluster(m, cell).faces.len()).sum();
        if count <= budget {
            break;
        }
        cell *= GROWTH;
    }
    for m in meshes.iter_mut() {
        let c = cluster(m, cell);
        m.vertices = c.vertices;
        m.faces = c.faces;
        m.edge_vertices = c.edge_vertices;
    }
    Some(cell)
}

/// For each of `edges` (vertex index pairs), the first two of `faces` that have it as a side
/// (`usize::MAX` where there are fewer), in face order.
#[must_use]
pub fn edge_faces(faces: &[Vec<usize>], edges: &[[usize; 2]]) -> Vec<[usize; 2]> {
    let key = |a: usize, b: usize| (a.min(b), a.max(b));
    let mut beside: HashMap<(usize, usize), [usize; 2]> = edges
        .iter()
        .map(|&[a, b]| (key(a, b), [usize::MAX; 2]))
        .collect();
    for (f, face) in faces.iter().enumerate() {
        for (k, &a) in face.iter().enumerate() {
            let Some(&b) = face.get((k + 1) % face.len()) else {
                continue;
            };
            if let Some(slot) = beside.get_mut(&key(a, b))
                && let Some(free) = slot.iter_mut().find(|x| **x == usize::MAX)
            {
                *free = f;
            }
        }
    }
    edges
        .iter()
        .map(|&[a, b]| beside.get(&key(a, b)).copied().unwrap_or([usize::MAX; 2]))
        .collect()
}

/// The diagonal of the points' bounding box.
fn extent_of(points: &[Point3<f64>]) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let (lo, hi) = points
        .iter()
        .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    (hi - lo).norm()
}

/// One link's occluder after clustering.
struct Clustered {
    vertices: Vec<Point3<f64>>,
    faces: Vec<Vec<usize>>,
    edge_vertices: Vec<[usize; 2]>,
}

/// Merges the link's vertices cube by cube (cubes of `cell` mm) into their means.
fn cluster(mesh: &LinkMesh, cell: f64) -> Clustered {
    let mut index: HashMap<[i64; 3], usize> = HashMap::new();
    let mut sums: Vec<(nalgebra::Vector3<f64>, f64)> = Vec::new();
    let remap: Vec<usize> = mesh
        .vertices
        .iter()
        .map(|p| {
            // `as` saturates: an absurd coordinate lands in an end cube, never panics.
            let key = [
                (p.x / cell).floor() as i64,
                (p.y / cell).floor() as i64,
                (p.z / cell).floor() as i64,
            ];
            let i = *index.entry(key).or_insert_with(|| {
                sums.push((nalgebra::Vector3::zeros(), 0.0));
                sums.len() - 1
            });
            if let Some((sum, n)) = sums.get_mut(i) {
                *sum += p.coords;
                *n += 1.0;
            }
            i
        })
        .collect();
    let vertices = sums.iter().map(|(sum, n)| Point3::from(sum / *n)).collect();
    let at = |i: usize| remap.get(i).copied();
    let mut seen = std::collections::HashSet::new();
    let faces = mesh
        .faces
        .iter()
        .filter_map(|f| {
            let [a, b, c] = [at(*f.first()?)?, at(*f.get(1)?)?, at(*f.get(2)?)?];
            if a == b || b == c || a == c {
                return None;
            }
            // The same triangle twice (same turn) is drawn once.
            let k = [a, b, c];
            let r = (0..3).min_by_key(|&i| k[i]).unwrap_or(0);
            let key = [k[r], k[(r + 1) % 3], k[(r + 2) % 3]];
            seen.insert(key).then(|| vec![a, b, c])
        })
        .collect();
    let edge_vertices = mesh
        .edge_vertices
        .iter()
        .map(|&[a, b]| match (at(a), at(b)) {
            (Some(x), Some(y)) => [x.min(y), x.max(y)],
            _ => [0, 0],
        })
        .collect();
    Clustered {
        vertices,
        faces,
        edge_vertices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 10 × 10 grid of unit squares in the plane z = 0, two triangles each.
    fn sheet() -> LinkMesh {
        let mut vertices = Vec::new();
        for j in 0..=10 {
            for i in 0..=10 {
                vertices.push(Point3::new(f64::from(i), f64::from(j), 0.0));
            }
        }
        let at = |i: usize, j: usize| j * 11 + i;
        let mut faces = Vec::new();
        for j in 0..10 {
            for i in 0..10 {
                faces.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                faces.push(vec![at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        LinkMesh {
            link: "sheet".into(),
            frame: 0,
            edges: vec![[Point3::origin(), Point3::new(10.0, 0.0, 0.0)]],
            vertices,
            faces,
            edge_vertices: vec![[at(0, 0), at(10, 0)]],
            edge_faces: vec![[0, usize::MAX]],
        }
    }

    #[test]
    fn edge_faces_name_the_triangles_beside_each_edge() {
        // Two triangles of a unit square, split along its diagonal (0, 2).
        let faces = vec![vec![0, 1, 2], vec![0, 2, 3]];
        let none = usize::MAX;
        assert_eq!(
            edge_faces(&faces, &[[0, 2], [2, 0], [1, 2], [3, 0], [1, 3], [7, 8]]),
            vec![
                [0, 1],
                [0, 1],
                [0, none],
                [1, none],
                [none, none],
                [none, none]
            ]
        );
    }

    #[test]
    fn within_budget_nothing_changes() {
        let mut meshes = vec![sheet()];
        let before = meshes.clone();
        assert_eq!(simplify_to_budget(&mut meshes, 200), None);
        assert_eq!(meshes, before);
    }

    #[test]
    fn over_budget_a_flat_sheet_stays_flat_and_within_budget() {
        let mut meshes = vec![sheet()];
        let cell = simplify_to_budget(&mut meshes, 50).unwrap();
        let m = &meshes[0];
        assert!(
            m.faces.len() <= 50 && !m.faces.is_empty(),
            "{}",
            m.faces.len()
        );
        assert!(cell > 0.0);
        // Means of points of the plane z = 0 stay on it, inside the sheet.
        assert!(
            m.vertices
                .iter()
                .all(|p| p.z == 0.0 && (0.0..=10.0).contains(&p.x) && (0.0..=10.0).contains(&p.y))
        );
        // Every face names a vertex; the edge still runs along y = 0 within one cube.
        assert!(m.faces.iter().flatten().all(|&i| i < m.vertices.len()));
        let [a, b] = m.edge_vertices[0];
        assert_ne!(a, b);
        for p in [m.vertices[a], m.vertices[b]] {
            assert!(p.y.abs() <= cell, "{p:?} against cube {cell}");
        }
    }
}
