//! Plain strokes: every edge of every solid, and free polylines, clipped to the viewport.

use nalgebra::{Point2, Point3, Vector3};

use super::camera::{Camera, ViewTransform, Viewport};

/// A wireframe solid in world coordinates, borrowed for one frame.
///
/// Faces list 0-based indices into `vertices`, counter-clockwise seen from outside. A face that
/// names a vertex beyond the table is ignored whole.
#[derive(Debug, Clone, Copy)]
pub struct Mesh<'a> {
    /// Vertex positions in world millimetres.
    pub vertices: &'a [Point3<f64>],
    /// Faces as vertex index lists, counter-clockwise from outside.
    pub faces: &'a [Vec<usize>],
    /// Opaque id handed back on every stroke, for the caller's colour (e.g. robot index).
    pub style: usize,
    /// The edges to draw, as vertex index pairs, when not every edge of the faces (a
    /// triangle mesh's feature edges); the faces still hide what lies behind them.
    pub edges: Option<&'a [[usize; 2]]>,
    /// For each of `edges`, the faces on either side of it (an index past the face table, such
    /// as [`NO_EDGE_FACE`], for none): with hidden lines, a listed edge is drawn when one of its
    /// faces is a front face, or when it has none.
    pub edge_faces: &'a [[usize; 2]],
}

/// No face, in [`Mesh::edge_faces`].
pub const NO_EDGE_FACE: usize = usize::MAX;

impl<'a> Mesh<'a> {
    /// A mesh over borrowed vertex and face tables.
    #[must_use]
    pub const fn new(vertices: &'a [Point3<f64>], faces: &'a [Vec<usize>], style: usize) -> Self {
        Self {
            vertices,
            faces,
            style,
            edges: None,
            edge_faces: &[],
        }
    }

    /// The same mesh drawing only `edges` (vertex index pairs) of its faces, e.g. the feature
    /// edges of a triangle mesh, each with the faces on either side of it (`faces`, see
    /// [`Self::edge_faces`]): the faces hide lines but the other edges of the faces are not
    /// drawn. With hidden lines, an edge between two back faces is not drawn (as a face's
    /// edges are not, when the face is a back face).
    #[must_use]
    pub const fn with_edges(self, edges: &'a [[usize; 2]], faces: &'a [[usize; 2]]) -> Self {
        Self {
            edges: Some(edges),
            edge_faces: faces,
            ..self
        }
    }

    /// The edges to draw, sorted and each once: the listed ones if any (those naming no
    /// vertex, or one vertex twice, left out) beside a face that `keep` accepts or beside no
    /// face, otherwise every distinct edge of the valid faces that `keep` accepts.
    pub(crate) fn drawn_edges(
        &self,
        mut keep: impl FnMut(usize) -> bool,
        out: &mut Vec<(usize, usize)>,
    ) {
        let Some(edges) = self.edges else {
            unique_edges(self, keep, out);
            return;
        };
        out.clear();
        let n = self.vertices.len();
        for (k, &[a, b]) in edges.iter().enumerate() {
            if a == b || a >= n || b >= n {
                continue;
            }
            let beside: &[usize] = match self.edge_faces.get(k) {
                Some(faces) => faces,
                None => &[],
            };
            let mut faces = beside.iter().filter(|&&f| f < self.faces.len()).peekable();
            let drawn = faces.peek().is_none() || faces.any(|&f| keep(f));
            if drawn {
                out.push((a.min(b), a.max(b)));
            }
        }
        out.sort_unstable();
        out.dedup();
    }

    /// The face's indices, if every one of them names a vertex.
    pub(crate) fn valid_face(&self, face: usize) -> Option<&'a [usize]> {
        let f = self.faces.get(face)?;
        f.iter()
            .all(|&i| i < self.vertices.len())
            .then_some(f.as_slice())
    }
}

/// A straight line on the canvas, in dots with y up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Start, in dots.
    pub from: Point2<f64>,
    /// End, in dots.
    pub to: Point2<f64>,
    /// The style of the mesh or polyline it came from.
    pub style: usize,
}

/// Every distinct edge of every valid face once, projected and clipped, without hidden-line removal.
///
/// Edges come mesh by mesh, each mesh's in increasing vertex-index order, so output is stable.
#[must_use]
pub fn wireframe_strokes(meshes: &[Mesh], camera: &Camera, vp: &Viewport) -> Vec<Stroke> {
    let mut out = Vec::new();
    let Some(t) = ViewTransform::new(camera, vp) else {
        return out;
    };
    let mut edges = Vec::new();
    for mesh in meshes {
        mesh.drawn_edges(|_| true, &mut edges);
        for &(a, b) in &edges {
            let (Some(pa), Some(pb)) = (mesh.vertices.get(a), mesh.vertices.get(b)) else {
                continue;
            };
            if let Some(seg) = screen_segment(&t, vp, &t.view_coords(pa), &t.view_coords(pb)) {
                out.push(seg.stroke(mesh.style));
            }
        }
    }
    out
}

/// A world polyline (grid line, axis, capsule outline, closest-point segment) as clipped strokes.
///
/// No depth test; see `depth_tested_polyline_strokes` for one. Non-finite points break the line.
#[must_use]
pub fn polyline_strokes(
    points: &[Point3<f64>],
    style: usize,
    camera: &Camera,
    vp: &Viewport,
) -> Vec<Stroke> {
    let mut out = Vec::new();
    let Some(t) = ViewTransform::new(camera, vp) else {
        return out;
    };
    for w in points.windows(2) {
        if let [a, b] = w
            && let Some(seg) = screen_segment(&t, vp, &t.view_coords(a), &t.view_coords(b))
        {
            out.push(seg.stroke(style));
        }
    }
    out
}

/// Distinct undirected edges `(low, high)` of the valid faces that `keep` accepts, sorted.
///
/// Sorting and deduplicating a small vector beats hashing for the few dozen edges of a link.
pub(crate) fn unique_edges(
    mesh: &Mesh,
    mut keep: impl FnMut(usize) -> bool,
    out: &mut Vec<(usize, usize)>,
) {
    out.clear();
    for f in 0..mesh.faces.len() {
        if !keep(f) {
            continue;
        }
        let Some(face) = mesh.valid_face(f) else {
            continue;
        };
        // A two-vertex face is a lone edge; closing it would list that edge twice.
        let closing = face.len() > 2;
        for (k, &a) in face.iter().enumerate() {
            let b = match face.get(k + 1) {
                Some(&b) => b,
                None if closing => match face.first() {
                    Some(&b) => b,
                    None => continue,
                },
                None => continue,
            };
            if a != b {
                out.push((a.min(b), a.max(b)));
            }
        }
    }
    out.sort_unstable();
    out.dedup();
}

/// A segment on the canvas with the depth key at both ends, after near and viewport clipping.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ScreenSegment {
    pub(crate) from: Point2<f64>,
    pub(crate) to: Point2<f64>,
    /// `ViewTransform::depth_key` at `from` and `to`; affine along the screen segment.
    pub(crate) key_from: f64,
    pub(crate) key_to: f64,
}

impl ScreenSegment {
    pub(crate) fn stroke(&self, style: usize) -> Stroke {
        Stroke {
            from: self.from,
            to: self.to,
            style,
        }
    }

    /// Position and depth key at screen parameter `s` in 0..=1.
    pub(crate) fn at(&self, s: f64) -> (Point2<f64>, f64) {
        (
            self.from + (self.to - self.from) * s,
            self.key_from + (self.key_to - self.key_from) * s,
        )
    }
}

/// Projects a camera-space segment and clips it to the near plane and the viewport.
pub(crate) fn screen_segment(
    t: &ViewTransform,
    vp: &Viewport,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
) -> Option<ScreenSegment> {
    if !(a.iter().all(|v| v.is_finite()) && b.iter().all(|v| v.is_finite())) {
        return None;
    }
    let (a, b) = t.clip_near(*a, *b)?;
    let (pa, pb) = (t.screen_point(&a)?, t.screen_point(&b)?);
    let (ka, kb) = (t.depth_key(a.z), t.depth_key(b.z));
    let (s0, s1) = clip_to_rect(pa, pb, vp.width_dots, vp.height_dots)?;
    let d = pb - pa;
    let key = |s: f64| ka + (kb - ka) * s;
    Some(ScreenSegment {
        // Keep untouched ends bit-exact, so strokes of shared vertices meet exactly.
        from: if s0 == 0.0 { pa } else { pa + d * s0 },
        to: if s1 == 1.0 { pb } else { pa + d * s1 },
        key_from: key(s0),
        key_to: key(s1),
    })
}

/// Liang–Barsky: the parameter range of `a + s (b − a)` inside `[0, w] × [0, h]`.
fn clip_to_rect(a: Point2<f64>, b: Point2<f64>, w: f64, h: f64) -> Option<(f64, f64)> {
    let d = b - a;
    let mut s0 = 0.0_f64;
    let mut s1 = 1.0_f64;
    for (p, q) in [(-d.x, a.x), (d.x, w - a.x), (-d.y, a.y), (d.y, h - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                s0 = s0.max(r);
            } else {
                s1 = s1.min(r);
            }
        }
    }
    (s0 <= s1).then_some((s0, s1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn liang_barsky_clips_both_ends() {
        let (s0, s1) =
            clip_to_rect(Point2::new(-10.0, 5.0), Point2::new(30.0, 5.0), 20.0, 10.0).unwrap();
        assert!((s0 - 0.25).abs() < 1e-12 && (s1 - 0.75).abs() < 1e-12);
        assert!(
            clip_to_rect(Point2::new(-5.0, -5.0), Point2::new(-1.0, 30.0), 20.0, 10.0).is_none()
        );
    }

    #[test]
    fn edges_skip_bad_faces_and_repeat_nothing() {
        let v = [Point3::origin(); 4];
        let faces = vec![
            vec![0, 1, 2],
            vec![2, 1, 0],
            vec![0, 9, 1],
            vec![3, 3],
            vec![],
        ];
        let mesh = Mesh::new(&v, &faces, 0);
        let mut edges = Vec::new();
        unique_edges(&mesh, |_| true, &mut edges);
        assert_eq!(edges, vec![(0, 1), (0, 2), (1, 2)]);
    }
}
