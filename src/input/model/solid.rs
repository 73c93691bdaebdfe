//! A link's wireframe solid: the paper's vertex table and face table (Fig. 2.1).

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

/// A closed polyhedron given as vertices plus faces, each face counter-clockwise from outside.
///
/// Face indices are 0-based here; files use the paper's 1-based vertex numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// Vertex coordinates in the owning frame, mm.
    pub vertices: Vec<Point3<f64>>,
    /// Faces as 0-based vertex indices, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
}

/// Why a solid's face table is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SolidDefect {
    /// A face with fewer than three vertices.
    #[error("face {face} has {count} vertices; a face needs at least 3")]
    TooFewVertices { face: usize, count: usize },
    /// A face index beyond the vertex table (1-based in messages).
    #[error("face {face} names vertex {vertex}, but there are only {count} vertices")]
    IndexOutOfRange {
        face: usize,
        vertex: usize,
        count: usize,
    },
    /// A face naming the same vertex twice.
    #[error("face {face} names vertex {vertex} twice")]
    RepeatedVertex { face: usize, vertex: usize },
    /// A face whose vertices do not lie in one plane.
    #[error("face {face} is not planar: a vertex lies {} mm off its plane", significant(*off_mm))]
    NotPlanar { face: usize, off_mm: f64 },
    /// A face with no area.
    #[error("face {face} has zero area")]
    Degenerate { face: usize },
    /// An edge not shared by exactly one other face in reverse, so the solid is not closed.
    #[error(
        "edge {from}-{to} of face {face} is not matched by a reversed edge in another face \
         (the solid is not closed, or faces disagree in orientation)"
    )]
    OpenOrInconsistentEdge { face: usize, from: usize, to: usize },
    /// A closed solid whose faces are clockwise from outside (negative volume).
    #[error(
        "faces are listed clockwise from outside (inside-out solid); list them counter-clockwise"
    )]
    InsideOut,
}

/// A small distance with its significant digits: `0.25`, `0.0004` or `3.7e-7`, never `0.000`.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if x.abs() >= 0.001 {
        let s = format!("{x:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.2e}")
    }
}

impl Solid {
    /// Checks the face table: at least 3 valid, distinct indices per face, planar, closed, outward.
    ///
    /// # Errors
    /// The first defect found; face and vertex numbers in the message are 1-based, as in files.
    pub fn validate(&self) -> Result<(), SolidDefect> {
        let count = self.vertices.len();
        for (f, face) in self.faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(SolidDefect::TooFewVertices {
                    face: f + 1,
                    count: face.len(),
                });
            }
            for (k, &v) in face.iter().enumerate() {
                if v >= count {
                    return Err(SolidDefect::IndexOutOfRange {
                        face: f + 1,
                        vertex: v + 1,
                        count,
                    });
                }
                if face[..k].contains(&v) {
                    return Err(SolidDefect::RepeatedVertex {
                        face: f + 1,
                        vertex: v + 1,
                    });
                }
            }
            self.check_planar(f, face)?;
        }
        self.check_closed()?;
        if self.signed_volume() <= 0.0 {
            return Err(SolidDefect::InsideOut);
        }
        Ok(())
    }

    /// The face's area-weighted normal (Newell's method): its length is twice the area.
    #[must_use]
    pub fn face_normal(&self, face: &[usize]) -> Vector3<f64> {
        let mut n = Vector3::zeros();
        for (k, &i) in face.iter().enumerate() {
            let j = face[(k + 1) % face.len()];
            let (Some(a), Some(b)) = (self.vertices.get(i), self.vertices.get(j)) else {
                continue;
            };
            n += a.coords.cross(&b.coords);
        }
        n
    }

    fn check_planar(&self, f: usize, face: &[usize]) -> Result<(), SolidDefect> {
        let normal = self.face_normal(face);
        let norm = normal.norm();
        let scale = face
            .iter()
            .map(|&i| self.vertices[i].coords.norm())
            .fold(1.0_f64, f64::max);
        if norm <= 1e-12 * scale * scale {
            return Err(SolidDefect::Degenerate { face: f + 1 });
        }
        let unit = normal / norm;
        let origin = self.vertices[face[0]];
        let off = face
            .iter()
            .map(|&i| (self.vertices[i] - origin).dot(&unit).abs())
            .fold(0.0_f64, f64::max);
        if off > 1e-6 * scale {
            return Err(SolidDefect::NotPlanar {
                face: f + 1,
                off_mm: off,
            });
        }
        Ok(())
    }

    fn check_closed(&self) -> Result<(), SolidDefect> {
        let mut edges: HashMap<(usize, usize), (usize, u32)> = HashMap::new();
        for (f, face) in self.faces.iter().enumerate() {
            for (k, &a) in face.iter().enumerate() {
                let b = face[(k + 1) % face.len()];
                edges.entry((a, b)).or_insert((f, 0)).1 += 1;
            }
        }
        let mut defects: Vec<(usize, usize, usize)> = edges
            .iter()
            .filter(|&(&(a, b), &(_, n))| n != 1 || edges.get(&(b, a)).map(|e| e.1) != Some(1))
            .map(|(&(a, b), &(f, _))| (f, a, b))
            .collect();
        defects.sort_unstable();
        match defects.first() {
            Some(&(face, from, to)) => Err(SolidDefect::OpenOrInconsistentEdge {
                face: face + 1,
                from: from + 1,
                to: to + 1,
            }),
            None => Ok(()),
        }
    }

    /// Signed volume by the divergence theorem; positive when faces point outward.
    #[must_use]
    pub fn signed_volume(&self) -> f64 {
        let mut six_v = 0.0;
        for face in &self.faces {
            let Some(&first) = face.first() else { continue };
            let Some(a) = self.vertices.get(first) else {
                continue;
            };
            for w in face.windows(2).skip(1) {
                let (Some(b), Some(c)) = (self.vertices.get(w[0]), self.vertices.get(w[1])) else {
                    continue;
                };
                six_v += a.coords.dot(&b.coords.cross(&c.coords));
            }
        }
        six_v / 6.0
    }

    /// Every undirected edge once, as 0-based vertex index pairs, in face order.
    #[must_use]
    pub fn edges(&self) -> Vec<(usize, usize)> {
        let mut seen = std::collections::HashSet::new();
        let mut out = Vec::new();
        for face in &self.faces {
            for (k, &a) in face.iter().enumerate() {
                let b = face[(k + 1) % face.len()];
                if seen.insert((a.min(b), a.max(b))) {
                    out.push((a, b));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's Fig. 2.1 cube, converted to 0-based indices.
    fn paper_cube() -> Solid {
        let v = [
            [100.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [0.0, 100.0, 0.0],
            [100.0, 100.0, 0.0],
            [100.0, 0.0, 100.0],
            [0.0, 0.0, 100.0],
            [0.0, 100.0, 100.0],
            [100.0, 100.0, 100.0],
        ];
        let faces = [
            [1, 2, 3, 4],
            [5, 8, 7, 6],
            [1, 4, 8, 5],
            [3, 7, 8, 4],
            [2, 6, 7, 3],
            [1, 5, 6, 2],
        ];
        Solid {
            vertices: v.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect(),
            faces: faces
                .iter()
                .map(|f| f.iter().map(|i| i - 1).collect())
                .collect(),
        }
    }

    #[test]
    fn paper_cube_is_valid_with_volume_one_million() {
        let cube = paper_cube();
        assert_eq!(cube.validate(), Ok(()));
        assert!((cube.signed_volume() - 1.0e6).abs() < 1e-6);
        assert_eq!(cube.edges().len(), 12);
    }

    #[test]
    fn reversed_cube_is_inside_out() {
        let mut cube = paper_cube();
        for f in &mut cube.faces {
            f.reverse();
        }
        assert_eq!(cube.validate(), Err(SolidDefect::InsideOut));
    }

    #[test]
    fn one_reversed_face_is_inconsistent() {
        let mut cube = paper_cube();
        cube.faces[2].reverse();
        assert!(matches!(
            cube.validate(),
            Err(SolidDefect::OpenOrInconsistentEdge { .. })
        ));
    }

    #[test]
    fn bent_face_is_not_planar() {
        let mut cube = paper_cube();
        cube.vertices[0].z = 5.0;
        assert!(matches!(
            cube.validate(),
            Err(SolidDefect::NotPlanar { face: 1, .. })
        ));
    }

    #[test]
    fn a_tiny_offset_from_the_plane_is_printed_with_its_digits() {
        let message = SolidDefect::NotPlanar {
            face: 1,
            off_mm: 0.000_42,
        }
        .to_string();
        assert!(message.contains("4.20e-4 mm off its plane"), "{message}");
        let message = SolidDefect::NotPlanar {
            face: 1,
            off_mm: 5.0,
        }
        .to_string();
        assert!(message.contains("lies 5 mm off"), "{message}");
    }

    #[test]
    fn missing_face_is_open() {
        let mut cube = paper_cube();
        cube.faces.pop();
        assert!(matches!(
            cube.validate(),
            Err(SolidDefect::OpenOrInconsistentEdge { .. })
        ));
    }

    #[test]
    fn out_of_range_index_is_named_one_based() {
        let mut cube = paper_cube();
        cube.faces[1][2] = 8;
        assert_eq!(
            cube.validate(),
            Err(SolidDefect::IndexOutOfRange {
                face: 2,
                vertex: 9,
                count: 8
            })
        );
    }
}
