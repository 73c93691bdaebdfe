//! Hidden-line removal: back faces culled, then every remaining edge depth-tested dot by dot.
//!
//! The method is the classic z-buffer applied to lines (a "hidden-line z-buffer"): every
//! front-facing face's depth is rasterised into a buffer the size of the canvas, sampling at dot
//! centres; then each edge of a front face is walked one dot at a time and kept where it is not
//! farther than the buffer by more than [`DEPTH_BIAS_MM`].
//!
//! Two refinements keep the bias small without losing edges:
//! - The buffer remembers which triangle won each dot, and the depth a line is compared with is
//!   that triangle's plane evaluated at the line's own sample point, not the depth at the dot
//!   centre up to 0.7 dot away. Otherwise a steep face would differ from a line lying on it by
//!   its slope times that offset, which no constant bias absorbs for faces seen nearly edge-on.
//! - An edge is never hidden by a face of its own solid that shares one of its vertices: near a
//!   corner, the dot centre falls on such a face, whose plane leaves the edge's line. The price is
//!   that a solid cannot hide its own edge behind a face touching that edge, which needs a
//!   strongly non-convex solid and does not happen with the prisms of a robot link.
//!
//! Features thinner than a dot cannot be resolved by any dot buffer: the far silhouette edge of a
//! face seen almost edge-on may then be dropped in pieces, less than a dot from the near edge that
//! is drawn.
//!
//! A mesh may list the edges to draw ([`Mesh::with_edges`], a triangle mesh's feature edges):
//! all its triangles hide lines, its own listed edges included, and an edge is walked when a
//! face beside it is a front face. Meshes and solids share one buffer, so each hides the others.
//!
//! Faces are rasterised as a fan when their projected polygon is convex and by ear clipping
//! otherwise. If ear clipping finds no ear (a self-intersecting or degenerate outline), the rest of
//! the outline is fanned, which can misfill that one face but never panics.

use nalgebra::{Point2, Point3, Vector3};

use super::camera::{Camera, ViewTransform, Viewport};
use super::strokes::{Mesh, ScreenSegment, Stroke, screen_segment};

/// How much farther than the nearest face (mm along the view) a dot of a line may be and still show.
///
/// It absorbs rounding and lets lines lying on a surface (a floor grid under a pedestal's bottom
/// face, a contact between two links) show through it.
pub const DEPTH_BIAS_MM: f64 = 1.0;

/// Largest canvas, in dots, that gets a depth buffer; larger viewports draw nothing hidden-line.
///
/// 16 Mi dots is 128 MiB of buffer, far beyond any terminal (a 500 × 200-cell braille canvas is
/// 0.8 Mi dots), and keeps an absurd viewport from exhausting memory.
pub const MAX_DEPTH_BUFFER_DOTS: usize = 1 << 24;

const NO_FACE: u32 = u32::MAX;

/// Nearest-face depth and identity per canvas dot, row 0 at the bottom (y up).
///
/// Dot `(col, row)` covers `col..col + 1` × `row..row + 1` in canvas dots and is sampled at its
/// centre.
#[derive(Debug, Clone, Default)]
pub struct DepthBuffer {
    width: usize,
    height: usize,
    depth: Vec<f32>,
    owner: Vec<u32>,
    /// The triangle behind each owner id.
    triangles: Vec<Triangle>,
    perspective: bool,
}

/// A rasterised triangle of a front face: where it came from and its depth plane on the canvas.
#[derive(Debug, Clone, Copy)]
struct Triangle {
    mesh: usize,
    face: usize,
    /// `key = plane[0]·x + plane[1]·y + plane[2]`, with the key of `ViewTransform::depth_key`.
    plane: [f64; 3],
}

impl DepthBuffer {
    /// An empty 0 × 0 buffer, in which everything is visible.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Width in dots.
    #[must_use]
    pub const fn width(&self) -> usize {
        self.width
    }

    /// Height in dots.
    #[must_use]
    pub const fn height(&self) -> usize {
        self.height
    }

    /// Depth (mm along the view) of the nearest face at a dot, or `None` if no face covers it.
    #[must_use]
    pub fn depth_at(&self, col: usize, row: usize) -> Option<f64> {
        let i = self.index(col, row)?;
        let d = *self.depth.get(i)?;
        d.is_finite().then_some(f64::from(d))
    }

    /// `(mesh index, face index)` of the nearest face at a dot, or `None` if no face covers it.
    #[must_use]
    pub fn face_at(&self, col: usize, row: usize) -> Option<(usize, usize)> {
        let i = self.index(col, row)?;
        let id = *self.owner.get(i)?;
        self.triangle(id).map(|t| (t.mesh, t.face))
    }

    /// Whether a point at canvas position `(x, y)` and `depth` mm is in front of every solid.
    ///
    /// Points off the buffer are visible (nothing was drawn there); non-finite ones are not.
    #[must_use]
    pub fn is_visible(&self, x: f64, y: f64, depth: f64) -> bool {
        self.visible_at(Point2::new(x, y), depth, |_| false)
    }

    fn triangle(&self, id: u32) -> Option<&Triangle> {
        self.triangles.get(usize::try_from(id).ok()?)
    }

    fn index(&self, col: usize, row: usize) -> Option<usize> {
        (col < self.width && row < self.height).then(|| row * self.width + col)
    }

    fn reset(&mut self, width: usize, height: usize, perspective: bool) {
        let n = width * height;
        self.width = width;
        self.height = height;
        self.perspective = perspective;
        self.depth.clear();
        self.depth.resize(n, f32::INFINITY);
        self.owner.clear();
        self.owner.resize(n, NO_FACE);
        self.triangles.clear();
    }

    /// The dot under a canvas point; the far edges `x = width`, `y = height` belong to the last dot.
    fn cell_of(&self, p: Point2<f64>) -> Option<usize> {
        let (w, h) = (self.width as f64, self.height as f64);
        if !(p.x >= 0.0 && p.x <= w && p.y >= 0.0 && p.y <= h) {
            return None;
        }
        let col = (p.x.floor() as usize).min(self.width.saturating_sub(1));
        let row = (p.y.floor() as usize).min(self.height.saturating_sub(1));
        self.index(col, row)
    }

    /// The depth test for one sample; `own` says whether a face id touches the line being tested.
    fn visible_at(&self, p: Point2<f64>, depth: f64, own: impl Fn(u32) -> bool) -> bool {
        if !(p.x.is_finite() && p.y.is_finite() && depth.is_finite()) {
            return false;
        }
        let Some(i) = self.cell_of(p) else {
            return true;
        };
        let (Some(&d), Some(&id)) = (self.depth.get(i), self.owner.get(i)) else {
            return true;
        };
        if id == NO_FACE || own(id) {
            return true;
        }
        let nearest = self
            .triangle(id)
            .map(|t| {
                let key = t.plane[0] * p.x + t.plane[1] * p.y + t.plane[2];
                if self.perspective {
                    // A plane extrapolated past the horizon is behind the eye: it hides nothing.
                    if key > 0.0 { 1.0 / key } else { f64::INFINITY }
                } else {
                    key
                }
            })
            .filter(|z| !z.is_nan())
            .unwrap_or(f64::from(d));
        depth <= nearest + DEPTH_BIAS_MM
    }

    /// Keeps the nearer of the stored face and `depth` at dot `i`.
    fn write(&mut self, i: usize, depth: f64, id: u32) {
        let d = depth as f32;
        if let (Some(slot), Some(owner)) = (self.depth.get_mut(i), self.owner.get_mut(i))
            && d < *slot
        {
            *slot = d;
            *owner = id;
        }
    }
}

/// A visible piece of one solid edge: which edge it is, and the stroke to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeSpan {
    /// Index of the mesh in the slice passed in.
    pub mesh: usize,
    /// The edge's vertex indices in that mesh, lower first.
    pub edge: (usize, usize),
    /// The visible piece, styled with the mesh's style.
    pub stroke: Stroke,
}

/// Hidden-line strokes of the meshes: front faces' edges, cut where other faces hide them.
///
/// Allocates its buffers afresh; a frame loop should keep a [`HiddenLineRenderer`] instead.
#[must_use]
pub fn hidden_line_strokes(meshes: &[Mesh], camera: &Camera, vp: &Viewport) -> Vec<Stroke> {
    let mut out = Vec::new();
    HiddenLineRenderer::new().render_strokes(meshes, camera, vp, &mut out);
    out
}

/// Like [`hidden_line_strokes`], but says which mesh edge each stroke belongs to.
#[must_use]
pub fn hidden_line_spans(meshes: &[Mesh], camera: &Camera, vp: &Viewport) -> Vec<EdgeSpan> {
    let mut out = Vec::new();
    HiddenLineRenderer::new().render_spans(meshes, camera, vp, &mut out);
    out
}

/// The depth buffer of the meshes' front faces, for [`depth_tested_polyline_strokes`].
///
/// An undrawable or oversized viewport gives an empty buffer, in which everything is visible.
#[must_use]
pub fn depth_buffer(meshes: &[Mesh], camera: &Camera, vp: &Viewport) -> DepthBuffer {
    let mut r = HiddenLineRenderer::new();
    r.rasterize(meshes, camera, vp);
    r.buffer
}

/// A world polyline as strokes, keeping only the dots not hidden by the solids in `depth`.
///
/// `depth` should come from the same camera and viewport; dots outside it count as visible.
/// Like the hidden-line functions, it draws nothing on a viewport of more than
/// [`MAX_DEPTH_BUFFER_DOTS`] dots.
#[must_use]
pub fn depth_tested_polyline_strokes(
    points: &[Point3<f64>],
    style: usize,
    camera: &Camera,
    vp: &Viewport,
    depth: &DepthBuffer,
) -> Vec<Stroke> {
    let mut out = Vec::new();
    let Some((t, _, _)) = frame_setup(camera, vp) else {
        return out;
    };
    let mut visible = Vec::new();
    for w in points.windows(2) {
        if let [a, b] = w
            && let Some(seg) = screen_segment(&t, vp, &t.view_coords(a), &t.view_coords(b))
        {
            walk(
                &t,
                depth,
                &seg,
                |_| false,
                &mut visible,
                |from, to| {
                    out.push(Stroke { from, to, style });
                },
            );
        }
    }
    out
}

/// Hidden-line removal that keeps its buffers between frames.
///
/// After a render, [`depth_buffer`](Self::depth_buffer) holds that frame's depths, ready for
/// [`depth_tested_polyline_strokes`].
#[derive(Debug, Clone, Default)]
pub struct HiddenLineRenderer {
    buffer: DepthBuffer,
    scratch: Scratch,
}

/// Per-frame working storage, kept so a steady frame loop allocates nothing.
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// Camera-space vertices of all meshes, back to back.
    view: Vec<Vector3<f64>>,
    /// Where each mesh's vertices start in `view`.
    vertex_start: Vec<usize>,
    /// Front-facing flag of every face of all meshes, back to back.
    front: Vec<bool>,
    /// Where each mesh's faces start in `front`.
    face_start: Vec<usize>,
    polygon: Vec<Vector3<f64>>,
    clipped: Vec<Vector3<f64>>,
    screen: Vec<(Point2<f64>, f64)>,
    ears: Vec<usize>,
    edges: Vec<(usize, usize)>,
    visible: Vec<bool>,
}

impl HiddenLineRenderer {
    /// A renderer with empty buffers.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The depth buffer of the last render.
    #[must_use]
    pub const fn depth_buffer(&self) -> &DepthBuffer {
        &self.buffer
    }

    /// Replaces `out` with this frame's visible strokes.
    pub fn render_strokes(
        &mut self,
        meshes: &[Mesh],
        camera: &Camera,
        vp: &Viewport,
        out: &mut Vec<Stroke>,
    ) {
        out.clear();
        self.render(meshes, camera, vp, |span| out.push(span.stroke));
    }

    /// Replaces `out` with this frame's visible edge pieces.
    pub fn render_spans(
        &mut self,
        meshes: &[Mesh],
        camera: &Camera,
        vp: &Viewport,
        out: &mut Vec<EdgeSpan>,
    ) {
        out.clear();
        self.render(meshes, camera, vp, |span| out.push(span));
    }

    fn render(
        &mut self,
        meshes: &[Mesh],
        camera: &Camera,
        vp: &Viewport,
        mut emit: impl FnMut(EdgeSpan),
    ) {
        let Some(t) = self.rasterize(meshes, camera, vp) else {
            return;
        };
        let s = &mut self.scratch;
        let buffer = &self.buffer;
        for (mi, mesh) in meshes.iter().enumerate() {
            let (Some(&v0), Some(&f0)) = (s.vertex_start.get(mi), s.face_start.get(mi)) else {
                continue;
            };
            let front = &s.front;
            // A mesh's listed edges (a triangle mesh's feature edges) are walked when a face
            // beside them is a front face, as a solid's edges are when their face is.
            mesh.drawn_edges(
                |f| front.get(f0 + f).copied().unwrap_or(false),
                &mut s.edges,
            );
            for &(a, b) in &s.edges {
                let (Some(va), Some(vb)) = (s.view.get(v0 + a), s.view.get(v0 + b)) else {
                    continue;
                };
                let Some(seg) = screen_segment(&t, vp, va, vb) else {
                    continue;
                };
                let own = |id: u32| touches_edge(buffer, meshes, id, mi, a, b);
                walk(&t, buffer, &seg, own, &mut s.visible, |from, to| {
                    emit(EdgeSpan {
                        mesh: mi,
                        edge: (a, b),
                        stroke: Stroke {
                            from,
                            to,
                            style: mesh.style,
                        },
                    });
                });
            }
        }
    }

    /// Classifies every face and rasterises the front ones; `None` if nothing can be drawn.
    fn rasterize(
        &mut self,
        meshes: &[Mesh],
        camera: &Camera,
        vp: &Viewport,
    ) -> Option<ViewTransform> {
        let s = &mut self.scratch;
        s.view.clear();
        s.vertex_start.clear();
        s.front.clear();
        s.face_start.clear();
        let Some((t, w, h)) = frame_setup(camera, vp) else {
            self.buffer.reset(0, 0, false);
            return None;
        };
        self.buffer.reset(w, h, t.is_perspective());
        for (mi, mesh) in meshes.iter().enumerate() {
            let v0 = s.view.len();
            s.vertex_start.push(v0);
            s.face_start.push(s.front.len());
            s.view
                .extend(mesh.vertices.iter().map(|p| t.view_coords(p)));
            for fi in 0..mesh.faces.len() {
                let front = rasterize_face(&t, &mut self.buffer, s, mesh, v0, mi, fi);
                s.front.push(front);
            }
        }
        Some(t)
    }
}

/// The view transform and buffer size for a viewport, or `None` if it gets no depth buffer.
fn frame_setup(camera: &Camera, vp: &Viewport) -> Option<(ViewTransform, usize, usize)> {
    let t = ViewTransform::new(camera, vp)?;
    // `as` saturates, and the product check below rejects anything huge.
    let w = vp.width_dots.ceil() as usize;
    let h = vp.height_dots.ceil() as usize;
    let n = w.checked_mul(h)?;
    (n > 0 && n <= MAX_DEPTH_BUFFER_DOTS).then_some((t, w, h))
}

/// Whether face `id` of the buffer belongs to mesh `mesh` and has vertex `a` or `b`.
fn touches_edge(
    buffer: &DepthBuffer,
    meshes: &[Mesh],
    id: u32,
    mesh: usize,
    a: usize,
    b: usize,
) -> bool {
    let Some(t) = buffer.triangle(id) else {
        return false;
    };
    t.mesh == mesh
        && meshes
            .get(t.mesh)
            .and_then(|mesh| mesh.faces.get(t.face))
            .is_some_and(|face| face.contains(&a) || face.contains(&b))
}

/// Rasterises face `fi` of `mesh` if it faces the camera; returns whether it does.
fn rasterize_face(
    t: &ViewTransform,
    buffer: &mut DepthBuffer,
    s: &mut Scratch,
    mesh: &Mesh,
    v0: usize,
    mi: usize,
    fi: usize,
) -> bool {
    let Some(face) = mesh.valid_face(fi) else {
        return false;
    };
    if face.len() < 3 {
        return false;
    }
    s.polygon.clear();
    for &i in face {
        match s.view.get(v0 + i) {
            Some(v) if v.iter().all(|c| c.is_finite()) => s.polygon.push(*v),
            _ => return false,
        }
    }
    if t.is_perspective() {
        clip_polygon_near(&s.polygon, &mut s.clipped);
        std::mem::swap(&mut s.polygon, &mut s.clipped);
    }
    s.screen.clear();
    for v in &s.polygon {
        let Some(p) = t.screen_point(v) else {
            return false;
        };
        s.screen.push((p, t.depth_key(v.z)));
    }
    if !is_front_facing(&s.screen) {
        return false;
    }
    let pts = &s.screen;
    let mut fill = |a: usize, b: usize, c: usize| {
        if let (Some(&a), Some(&b), Some(&c)) = (pts.get(a), pts.get(b), pts.get(c)) {
            fill_triangle(t, buffer, (mi, fi), a, b, c);
        }
    };
    if is_convex(pts) {
        for k in 1..pts.len().saturating_sub(1) {
            fill(0, k, k + 1);
        }
    } else {
        ear_clip(pts, &mut s.ears, fill);
    }
    true
}

/// Sutherland–Hodgman against the near plane, for faces that reach behind the eye.
fn clip_polygon_near(input: &[Vector3<f64>], out: &mut Vec<Vector3<f64>>) {
    out.clear();
    let near = Camera::NEAR_MM;
    let Some(&last) = input.last() else {
        return;
    };
    let mut prev = last;
    for &cur in input {
        match (prev.z >= near, cur.z >= near) {
            (true, true) => out.push(cur),
            (true, false) => out.push(super::camera::lerp_to_near(prev, cur)),
            (false, true) => {
                out.push(super::camera::lerp_to_near(cur, prev));
                out.push(cur);
            }
            (false, false) => {}
        }
        prev = cur;
    }
}

fn cross(o: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Squared size of the polygon's bounding box, the yardstick for "zero" areas and turns.
fn extent_sq(pts: &[(Point2<f64>, f64)]) -> f64 {
    let (mut lo, mut hi) = (
        Point2::new(f64::INFINITY, f64::INFINITY),
        Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for (p, _) in pts {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (hi - lo).norm_squared()
}

/// Counter-clockwise on the y-up canvas, with more than rounding-level area.
///
/// Faces seen exactly edge-on have no inside to show, and culling them keeps their far edges
/// (which project onto the near ones) from being walked.
fn is_front_facing(pts: &[(Point2<f64>, f64)]) -> bool {
    let Some(&(o, _)) = pts.first() else {
        return false;
    };
    let twice_area: f64 = pts
        .iter()
        .zip(pts.iter().skip(1))
        .map(|(a, b)| cross(o, a.0, b.0))
        .sum();
    twice_area > 1e-9 * extent_sq(pts)
}

/// No clockwise turn anywhere (collinear vertices allowed).
fn is_convex(pts: &[(Point2<f64>, f64)]) -> bool {
    let n = pts.len();
    let tolerance = -1e-9 * extent_sq(pts);
    (0..n).all(
        |i| match (pts.get(i), pts.get((i + 1) % n), pts.get((i + 2) % n)) {
            (Some(a), Some(b), Some(c)) => cross(a.0, b.0, c.0) >= tolerance,
            _ => false,
        },
    )
}

/// Triangulates a counter-clockwise simple polygon by ear clipping (O(n³), n is small).
fn ear_clip(
    pts: &[(Point2<f64>, f64)],
    ears: &mut Vec<usize>,
    mut fill: impl FnMut(usize, usize, usize),
) {
    ears.clear();
    ears.extend(0..pts.len());
    let at = |i: usize| pts.get(i).map(|p| p.0);
    while ears.len() > 3 {
        let m = ears.len();
        let ear = (0..m).find_map(|k| {
            let (ia, ib, ic) = (
                *ears.get((k + m - 1) % m)?,
                *ears.get(k)?,
                *ears.get((k + 1) % m)?,
            );
            let (a, b, c) = (at(ia)?, at(ib)?, at(ic)?);
            if cross(a, b, c) <= 0.0 {
                return None;
            }
            let blocked = ears.iter().any(|&j| {
                j != ia
                    && j != ib
                    && j != ic
                    && at(j).is_some_and(|p| {
                        cross(a, b, p) > 0.0 && cross(b, c, p) > 0.0 && cross(c, a, p) > 0.0
                    })
            });
            (!blocked).then_some((k, ia, ib, ic))
        });
        let Some((k, ia, ib, ic)) = ear else {
            break;
        };
        fill(ia, ib, ic);
        ears.remove(k);
    }
    // Three left means done; more means no ear was found, and a fan is the documented fallback.
    if let Some((&first, rest)) = ears.split_first() {
        for w in rest.windows(2) {
            if let [b, c] = *w {
                fill(first, b, c);
            }
        }
    }
}

/// Writes a counter-clockwise triangle's depth at every dot centre inside or on it.
fn fill_triangle(
    t: &ViewTransform,
    buffer: &mut DepthBuffer,
    (mesh, face): (usize, usize),
    (a, ka): (Point2<f64>, f64),
    (b, kb): (Point2<f64>, f64),
    (c, kc): (Point2<f64>, f64),
) {
    let area = cross(a, b, c);
    if area.is_nan() || area <= 0.0 {
        return;
    }
    let (w, h) = (buffer.width, buffer.height);
    let Some((c0, c1)) = dot_range(a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x), w) else {
        return;
    };
    let Some((r0, r1)) = dot_range(a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y), h) else {
        return;
    };
    let Ok(id) = u32::try_from(buffer.triangles.len()) else {
        return;
    };
    if id == NO_FACE {
        return;
    }
    let inv_area = 1.0 / area;
    // Edge functions are affine in x, so step them along each row instead of recomputing.
    let (dx0, dx1, dx2) = (b.y - c.y, c.y - a.y, a.y - b.y);
    let gx = (dx0 * ka + dx1 * kb + dx2 * kc) * inv_area;
    let gy = ((c.x - b.x) * ka + (a.x - c.x) * kb + (b.x - a.x) * kc) * inv_area;
    buffer.triangles.push(Triangle {
        mesh,
        face,
        plane: [gx, gy, ka - gx * a.x - gy * a.y],
    });
    for row in r0..=r1 {
        let p = Point2::new(c0 as f64 + 0.5, row as f64 + 0.5);
        let (mut e0, mut e1, mut e2) = (cross(b, c, p), cross(c, a, p), cross(a, b, p));
        let base = row * w;
        for col in c0..=c1 {
            if e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0 {
                let key = (e0 * ka + e1 * kb + e2 * kc) * inv_area;
                buffer.write(base + col, t.depth_from_key(key), id);
            }
            e0 += dx0;
            e1 += dx1;
            e2 += dx2;
        }
    }
}

/// Dots whose centres `i + 0.5` lie in `lo..=hi`, clamped to `0..n`.
fn dot_range(lo: f64, hi: f64, n: usize) -> Option<(usize, usize)> {
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let first = (lo - 0.5).ceil().max(0.0);
    let last = (hi - 0.5).floor().min(n as f64 - 1.0);
    (first <= last).then_some((first as usize, last as usize))
}

/// Walks a segment one dot at a time and hands each run of visible dots to `emit`.
///
/// A run is widened by half a step on each side where it meets a hidden dot, so that what
/// remains of a partly hidden line reaches the occluder instead of stopping a dot short.
fn walk(
    t: &ViewTransform,
    buffer: &DepthBuffer,
    seg: &ScreenSegment,
    own: impl Fn(u32) -> bool,
    visible: &mut Vec<bool>,
    mut emit: impl FnMut(Point2<f64>, Point2<f64>),
) {
    let d = seg.to - seg.from;
    let steps = d.x.abs().max(d.y.abs()).ceil().max(1.0);
    // Callers clip to a viewport of at most MAX_DEPTH_BUFFER_DOTS dots, so a clipped segment
    // spans at most that many plus one; anything longer is a broken caller, not a line.
    if !(steps.is_finite() && steps <= MAX_DEPTH_BUFFER_DOTS as f64 + 1.0) {
        return;
    }
    let n = steps as usize;
    visible.clear();
    visible.extend((0..=n).map(|k| {
        let (p, key) = seg.at(k as f64 / steps);
        buffer.visible_at(p, t.depth_from_key(key), &own)
    }));
    let point = |s: f64| {
        if s <= 0.0 {
            seg.from
        } else if s >= 1.0 {
            seg.to
        } else {
            seg.at(s).0
        }
    };
    let mut k = 0;
    while k <= n {
        if !visible.get(k).copied().unwrap_or(false) {
            k += 1;
            continue;
        }
        let start = k;
        while visible.get(k + 1).copied().unwrap_or(false) {
            k += 1;
        }
        let s0 = if start == 0 {
            0.0
        } else {
            (start as f64 - 0.5) / steps
        };
        let s1 = if k == n {
            1.0
        } else {
            (k as f64 + 0.5) / steps
        };
        emit(point(s0), point(s1));
        k += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<(Point2<f64>, f64)> {
        v.iter().map(|&(x, y)| (Point2::new(x, y), 0.0)).collect()
    }

    #[test]
    fn ear_clipping_an_l_shape_covers_its_area() {
        let l = pts(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 1.0),
            (1.0, 1.0),
            (1.0, 4.0),
            (0.0, 4.0),
        ]);
        assert!(!is_convex(&l));
        let mut ears = Vec::new();
        let mut area = 0.0;
        let mut count = 0;
        ear_clip(&l, &mut ears, |a, b, c| {
            area += cross(l[a].0, l[b].0, l[c].0) / 2.0;
            count += 1;
        });
        assert_eq!(count, 4);
        assert!((area - 7.0).abs() < 1e-12);
    }

    #[test]
    fn clockwise_and_edge_on_faces_are_back() {
        assert!(is_front_facing(&pts(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)])));
        assert!(!is_front_facing(&pts(&[
            (0.0, 0.0),
            (0.0, 1.0),
            (1.0, 0.0)
        ])));
        assert!(!is_front_facing(&pts(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (2.0, 0.0)
        ])));
        assert!(!is_front_facing(&[]));
    }

    #[test]
    fn dot_range_samples_centres() {
        assert_eq!(dot_range(0.0, 3.0, 10), Some((0, 2)));
        assert_eq!(dot_range(0.6, 1.4, 10), None);
        assert_eq!(dot_range(-5.0, 50.0, 10), Some((0, 9)));
        assert_eq!(dot_range(f64::NAN, 1.0, 10), None);
    }

    #[test]
    fn near_clipping_a_face_through_the_eye_plane() {
        let near = Camera::NEAR_MM;
        let quad = [
            Vector3::new(0.0, 0.0, 100.0),
            Vector3::new(1.0, 0.0, 100.0),
            Vector3::new(1.0, 0.0, -100.0),
            Vector3::new(0.0, 0.0, -100.0),
        ];
        let mut out = Vec::new();
        clip_polygon_near(&quad, &mut out);
        assert_eq!(out.len(), 4);
        assert!(out.iter().all(|v| v.z >= near));
    }
}
