//! What one frame shows, as plain 2-D strokes: the robots' wireframes, the floor grid, base
//! markers, world axes, collision volumes and the closest pair.
//!
//! This is the bridge from the simulation to any drawing surface. It knows cameras and
//! viewports but nothing of terminals: the TUI turns [`FrameStrokes`] into canvas lines and maps
//! each [`StrokeKind`] to a colour.

use nalgebra::{Isometry3, Point2, Point3, Vector3};

use crate::collision::{PairDistance, Tracks};
use crate::draw::projection::{
    Camera, HiddenLineRenderer, Mesh, Stroke, Viewport, depth_tested_polyline_strokes,
    polyline_strokes, wireframe_strokes,
};
use crate::input::scenario::Scenario;
use crate::kernel::geometry::Volume;

/// What a stroke depicts; the TUI picks a colour per kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StrokeKind {
    /// A link edge of robot `i`.
    Robot(usize),
    /// The floor grid.
    Grid,
    /// World x axis.
    AxisX,
    /// World y axis.
    AxisY,
    /// World z axis.
    AxisZ,
    /// The marker around robot `i`'s base.
    BaseMarker(usize),
    /// Outline of a collision volume of robot `i`, clear of collision.
    Volume(usize),
    /// Outline of a volume that collides now.
    CollidingVolume,
    /// The shortest segment between the closest pair's core shapes.
    ClosestPair {
        /// Whether that pair collides.
        colliding: bool,
    },
}

/// A text label at a canvas position (dots, y up).
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Where the text starts.
    pub at: Point2<f64>,
    /// The text.
    pub text: String,
    /// What it labels.
    pub kind: StrokeKind,
}

/// Everything one frame draws.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameStrokes {
    /// Strokes; each `style` indexes [`FrameStrokes::kinds`].
    pub strokes: Vec<Stroke>,
    /// The kind of each style id.
    pub kinds: Vec<StrokeKind>,
    /// Text labels.
    pub labels: Vec<Label>,
}

impl FrameStrokes {
    /// The kind of a stroke.
    #[must_use]
    pub fn kind_of(&self, stroke: &Stroke) -> Option<StrokeKind> {
        self.kinds.get(stroke.style).copied()
    }

    fn style(&mut self, kind: StrokeKind) -> usize {
        if let Some(i) = self.kinds.iter().position(|k| *k == kind) {
            return i;
        }
        self.kinds.push(kind);
        self.kinds.len() - 1
    }
}

/// Drawing options for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneOptions {
    /// Remove hidden lines (back faces culled, per-dot depth test) instead of a plain wireframe.
    pub hidden_lines: bool,
    /// Outline every collision volume, not only the colliding ones.
    pub show_volumes: bool,
    /// The cell's extent; the floor grid covers its footprint.
    pub bounds: CellBounds,
}

/// One link solid moved into the world.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldSolid {
    /// The robot it belongs to.
    pub robot: usize,
    /// Vertices in world coordinates, mm.
    pub vertices: Vec<Point3<f64>>,
    /// Faces, as in the model.
    pub faces: Vec<Vec<usize>>,
}

/// Every robot's solids in world coordinates at one global sample.
#[derive(Debug, Clone, Default)]
pub struct WorldSolids {
    /// Every solid of every robot.
    pub solids: Vec<WorldSolid>,
}

impl WorldSolids {
    /// Poses every link solid of every robot at global sample `k` under `delays`.
    #[must_use]
    pub fn at(scenario: &Scenario, delays: &[usize], k: usize) -> Self {
        Self::posed(scenario, &world_frames(scenario, delays, k))
    }

    /// Every link solid posed by `frames` ([`world_frames`]).
    fn posed(scenario: &Scenario, frames: &[Vec<Isometry3<f64>>]) -> Self {
        let mut solids = Vec::new();
        for ((r, robot), frames) in scenario.robots.iter().enumerate().zip(frames) {
            for link in &robot.model.links {
                let Some(world_from_frame) = frames.get(link.frame) else {
                    continue;
                };
                let vertices = link
                    .solid
                    .vertices
                    .iter()
                    .map(|v| world_from_frame * v)
                    .collect();
                solids.push(WorldSolid {
                    robot: r,
                    vertices,
                    faces: link.solid.faces.clone(),
                });
            }
        }
        Self { solids }
    }

    /// The lowest world z of any robot's base-frame solid (the floor), or 0 without any.
    #[must_use]
    pub fn floor_z(scenario: &Scenario) -> f64 {
        let mut floor = f64::INFINITY;
        for robot in &scenario.robots {
            let world_from_base = robot.world_from_base();
            for link in robot.model.links.iter().filter(|l| l.frame == 0) {
                for v in &link.solid.vertices {
                    floor = floor.min((world_from_base * v).z);
                }
            }
        }
        if floor.is_finite() { floor } else { 0.0 }
    }
}

/// One link mesh of a URDF model posed in the world: the triangles that hide lines and the
/// feature edges drawn over them ([`crate::input::model::LinkMesh`]).
#[derive(Debug, Clone)]
struct WorldOccluder<'s> {
    robot: usize,
    vertices: Vec<Point3<f64>>,
    faces: &'s [Vec<usize>],
    edges: &'s [[usize; 2]],
    edge_faces: &'s [[usize; 2]],
}

/// Every robot's link meshes at one global sample.
#[derive(Debug, Clone, Default)]
struct WorldOccluders<'s> {
    links: Vec<WorldOccluder<'s>>,
}

impl<'s> WorldOccluders<'s> {
    /// Every link mesh of every robot posed by `frames` ([`world_frames`]).
    fn posed(scenario: &'s Scenario, frames: &[Vec<Isometry3<f64>>]) -> Self {
        let mut links = Vec::new();
        for ((r, robot), frames) in scenario.robots.iter().enumerate().zip(frames) {
            for mesh in &robot.model.meshes {
                let Some(world_from_frame) = frames.get(mesh.frame) else {
                    continue;
                };
                links.push(WorldOccluder {
                    robot: r,
                    vertices: mesh.vertices.iter().map(|v| world_from_frame * v).collect(),
                    faces: &mesh.faces,
                    edges: &mesh.edge_vertices,
                    edge_faces: &mesh.edge_faces,
                });
            }
        }
        Self { links }
    }
}

/// Every robot's link frames in the world (`world_from_frame`, by frame index) at global
/// sample `k` under `delays`: one forward-kinematics pass per robot, shared by its solids and
/// its meshes.
fn world_frames(scenario: &Scenario, delays: &[usize], k: usize) -> Vec<Vec<Isometry3<f64>>> {
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let pose = scenario.pose_at(r, delays.get(r).copied().unwrap_or(0), k);
            let world_from_base = robot.world_from_base();
            robot
                .model
                .frames_deg(&pose)
                .iter()
                .map(|base_from_frame| world_from_base * base_from_frame)
                .collect()
        })
        .collect()
}

/// Points around a circle of `radius` about `centre` in the plane spanned by `u` and `v`.
fn circle(
    centre: &Point3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    radius: f64,
    steps: usize,
) -> Vec<Point3<f64>> {
    (0..=steps)
        .map(|i| {
            let t = std::f64::consts::TAU * crate::input::motion::to_f64(i)
                / crate::input::motion::to_f64(steps.max(1));
            centre + (u * t.cos() + v * t.sin()) * radius
        })
        .collect()
}

/// The on-screen outline of a volume: circles facing the camera, joined by tangent lines.
fn volume_outline(volume: &Volume, camera: &Camera) -> Vec<Vec<Point3<f64>>> {
    let right = camera.right();
    let up = camera.up();
    match volume {
        Volume::Sphere(s) => vec![circle(&s.centre, &right, &up, s.radius, 32)],
        Volume::Capsule(c) => {
            let (a, b) = (c.axis.start, c.axis.end);
            let mut out = vec![
                circle(&a, &right, &up, c.radius, 32),
                circle(&b, &right, &up, c.radius, 32),
            ];
            let along = b - a;
            let view = camera.view_direction();
            let in_plane = along - view * along.dot(&view);
            if in_plane.norm() > 1e-9 {
                let side = view.cross(&in_plane).normalize() * c.radius;
                out.push(vec![a + side, b + side]);
                out.push(vec![a - side, b - side]);
            }
            out
        }
    }
}

/// Builds one frame's strokes.
///
/// `renderer` keeps its buffers between frames; the output depends only on the arguments.
#[allow(clippy::too_many_arguments)]
#[must_use]
pub fn frame_strokes(
    scenario: &Scenario,
    tracks: &Tracks,
    delays: &[usize],
    k: usize,
    camera: &Camera,
    vp: &Viewport,
    options: SceneOptions,
    renderer: &mut HiddenLineRenderer,
) -> FrameStrokes {
    let mut frame = FrameStrokes::default();
    if !vp.is_drawable() {
        return frame;
    }
    let frames = world_frames(scenario, delays, k);
    let world = WorldSolids::posed(scenario, &frames);
    let mut styles = Vec::with_capacity(world.solids.len());
    for solid in &world.solids {
        styles.push(frame.style(StrokeKind::Robot(solid.robot)));
    }
    // With hidden lines, the meshes of URDF models hide lines too: their triangles go into the
    // same depth buffer as the solids', and only their feature edges are drawn.
    let occluders = if options.hidden_lines {
        WorldOccluders::posed(scenario, &frames)
    } else {
        WorldOccluders::default()
    };
    let mut meshes: Vec<Mesh<'_>> = world
        .solids
        .iter()
        .zip(&styles)
        .map(|(solid, &style)| Mesh::new(&solid.vertices, &solid.faces, style))
        .collect();
    for link in &occluders.links {
        let style = frame.style(StrokeKind::Robot(link.robot));
        meshes.push(
            Mesh::new(&link.vertices, link.faces, style).with_edges(link.edges, link.edge_faces),
        );
    }
    let mut robot_strokes = Vec::new();
    if options.hidden_lines {
        renderer.render_strokes(&meshes, camera, vp, &mut robot_strokes);
    } else {
        robot_strokes = wireframe_strokes(&meshes, camera, vp);
    }

    // Floor, bases and axes first, so the robots draw over them.
    let floor = WorldSolids::floor_z(scenario);
    let grid_style = frame.style(StrokeKind::Grid);
    let (lo, hi) = grid_extent(&options.bounds);
    let line = |frame: &mut FrameStrokes, points: &[Point3<f64>], style: usize| {
        let strokes = if options.hidden_lines {
            depth_tested_polyline_strokes(points, style, camera, vp, renderer.depth_buffer())
        } else {
            polyline_strokes(points, style, camera, vp)
        };
        frame.strokes.extend(strokes);
    };
    // Counted lines, never a float loop: a cell kilometres wide (or with infinite bounds)
    // gets a coarser grid, not a hang.
    for x in grid_lines(lo.x, hi.x) {
        line(
            &mut frame,
            &[Point3::new(x, lo.y, floor), Point3::new(x, hi.y, floor)],
            grid_style,
        );
    }
    for y in grid_lines(lo.y, hi.y) {
        line(
            &mut frame,
            &[Point3::new(lo.x, y, floor), Point3::new(hi.x, y, floor)],
            grid_style,
        );
    }
    for (r, robot) in scenario.robots.iter().enumerate() {
        let style = frame.style(StrokeKind::BaseMarker(r));
        let c = Point3::new(robot.base_mm.x, robot.base_mm.y, floor);
        let ring = circle(&c, &Vector3::x(), &Vector3::y(), 220.0, 24);
        line(&mut frame, &ring, style);
        if let Some(p) = camera.project(&(c + Vector3::new(240.0, 0.0, 0.0)), vp) {
            frame.labels.push(Label {
                at: Point2::new(p.x, p.y),
                text: robot.name.clone(),
                kind: StrokeKind::BaseMarker(r),
            });
        }
    }
    let origin = Point3::new(0.0, 0.0, floor);
    for (kind, dir) in [
        (StrokeKind::AxisX, Vector3::x()),
        (StrokeKind::AxisY, Vector3::y()),
        (StrokeKind::AxisZ, Vector3::z()),
    ] {
        let style = frame.style(kind);
        line(&mut frame, &[origin, origin + dir * AXIS_LENGTH_MM], style);
    }
    frame.strokes.extend(robot_strokes);
    // Mesh wireframes (URDF models) without hidden lines: feature edges, precomputed at load,
    // posed here (with hidden lines, the renderer drew them above).
    for (r, robot) in scenario.robots.iter().enumerate() {
        if options.hidden_lines || robot.model.meshes.is_empty() {
            continue;
        }
        let style = frame.style(StrokeKind::Robot(r));
        let pose = scenario.pose_at(r, delays.get(r).copied().unwrap_or(0), k);
        let frames = robot.model.frames_deg(&pose);
        let world_from_base = robot.world_from_base();
        for mesh in &robot.model.meshes {
            let Some(base_from_frame) = frames.get(mesh.frame) else {
                continue;
            };
            let world_from_frame = world_from_base * base_from_frame;
            for [a, b] in &mesh.edges {
                line(
                    &mut frame,
                    &[world_from_frame * a, world_from_frame * b],
                    style,
                );
            }
        }
    }

    // Volumes and the closest pair go on top: they are what the user is checking. Of a link's
    // tight pieces, the nearest colliding pair of each link pair is drawn, not every piece.
    let pairs = tracks.group_pairs_at(delays, k);
    let colliding: Vec<(usize, usize)> = pairs
        .iter()
        .filter(|p| p.collided())
        .flat_map(|p| [(p.a.robot, p.a.volume), (p.b.robot, p.b.volume)])
        .collect();
    for r in 0..tracks.robots() {
        let s = tracks.local_sample(r, delays.get(r).copied().unwrap_or(0), k);
        for (i, volume) in tracks.volumes_at(r, s).iter().enumerate() {
            let hit = colliding.contains(&(r, i));
            // A robot with nothing else to draw is drawn by its volumes.
            let bare = scenario
                .robots
                .get(r)
                .is_some_and(|robot| robot.model.links.is_empty() && robot.model.meshes.is_empty());
            if !hit && !options.show_volumes && !bare {
                continue;
            }
            let style = frame.style(if hit {
                StrokeKind::CollidingVolume
            } else {
                StrokeKind::Volume(r)
            });
            for outline in volume_outline(volume, camera) {
                frame
                    .strokes
                    .extend(polyline_strokes(&outline, style, camera, vp));
            }
        }
    }
    if let Some(worst) = pairs
        .iter()
        .min_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()))
    {
        let style = frame.style(StrokeKind::ClosestPair {
            colliding: worst.collided(),
        });
        frame.strokes.extend(polyline_strokes(
            &[worst.closest.on_first, worst.closest.on_second],
            style,
            camera,
            vp,
        ));
    }
    frame
}

/// Spacing of the floor grid, mm.
pub const GRID_STEP_MM: f64 = 500.0;
/// Length of the drawn world axes, mm.
pub const AXIS_LENGTH_MM: f64 = 400.0;

/// The most floor-grid lines drawn in each direction.
pub const MAX_GRID_LINES: usize = 100;

/// The grid lines from `lo` to `hi` (both on the grid): every [`GRID_STEP_MM`], or every few
/// steps when that would be more than [`MAX_GRID_LINES`]; none when the range is not finite.
fn grid_lines(lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    let span = hi - lo;
    let steps = if span.is_finite() && span >= 0.0 {
        (span / GRID_STEP_MM).round()
    } else {
        -1.0
    };
    let max = crate::input::motion::to_f64(MAX_GRID_LINES - 1);
    let every = if steps > max {
        (steps / max).ceil()
    } else {
        1.0
    };
    let count = if steps < 0.0 {
        0
    } else {
        // Both are small whole numbers here: at most MAX_GRID_LINES lines.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = (steps / every).floor() as usize + 1;
        n.min(MAX_GRID_LINES)
    };
    let step = GRID_STEP_MM * every;
    (0..count).map(move |i| lo + step * crate::input::motion::to_f64(i))
}

/// The grid covers the cell's footprint, snapped outwards to the grid step.
fn grid_extent(bounds: &CellBounds) -> (Point2<f64>, Point2<f64>) {
    let down = |v: f64| (v / GRID_STEP_MM).floor() * GRID_STEP_MM;
    let up = |v: f64| (v / GRID_STEP_MM).ceil() * GRID_STEP_MM;
    (
        Point2::new(down(bounds.min.x), down(bounds.min.y)),
        Point2::new(up(bounds.max.x), up(bounds.max.y)),
    )
}

/// An axis-aligned box around everything a scenario ever shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellBounds {
    /// Lower corner, mm.
    pub min: Point3<f64>,
    /// Upper corner, mm.
    pub max: Point3<f64>,
}

impl CellBounds {
    /// The box's centre.
    #[must_use]
    pub fn centre(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }

    /// Its eight corners.
    #[must_use]
    pub fn corners(&self) -> [Point3<f64>; 8] {
        let (a, b) = (self.min, self.max);
        std::array::from_fn(|i| {
            Point3::new(
                if i & 1 == 0 { a.x } else { b.x },
                if i & 2 == 0 { a.y } else { b.y },
                if i & 4 == 0 { a.z } else { b.z },
            )
        })
    }
}

/// The box around the robots over their whole motion: every collision volume at every sample,
/// every base-frame solid, and the link solids and meshes at evenly spaced samples.
#[must_use]
pub fn cell_bounds(scenario: &Scenario, tracks: &Tracks) -> CellBounds {
    let mut min = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let mut max = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut grow = |p: &Point3<f64>, r: f64| {
        for i in 0..3 {
            min[i] = min[i].min(p[i] - r);
            max[i] = max[i].max(p[i] + r);
        }
    };
    for r in 0..tracks.robots() {
        for s in 0..=tracks.duration(r) {
            for v in tracks.volumes_at(r, s) {
                match v {
                    Volume::Capsule(c) => {
                        grow(&c.axis.start, c.radius);
                        grow(&c.axis.end, c.radius);
                    }
                    Volume::Sphere(sp) => grow(&sp.centre, sp.radius),
                }
            }
        }
    }
    for robot in &scenario.robots {
        let world_from_base = robot.world_from_base();
        for link in robot.model.links.iter().filter(|l| l.frame == 0) {
            for v in &link.solid.vertices {
                grow(&(world_from_base * v), 0.0);
            }
        }
    }
    // The drawn link solids and meshes too, where they reach past the volumes (a volume need
    // not cover every link): at evenly spaced samples over the longest motion.
    let longest = scenario.longest_motion();
    let zero = vec![0; scenario.robots.len()];
    let count = longest.min(BOUNDS_SAMPLES);
    for i in 0..=count {
        let k = (i * longest).checked_div(count).unwrap_or(0);
        let frames = world_frames(scenario, &zero, k);
        for (robot, frames) in scenario.robots.iter().zip(&frames) {
            for link in &robot.model.links {
                if let Some(f) = frames.get(link.frame) {
                    for v in &link.solid.vertices {
                        grow(&(f * v), 0.0);
                    }
                }
            }
            for mesh in &robot.model.meshes {
                if let Some(f) = frames.get(mesh.frame) {
                    for v in &mesh.vertices {
                        grow(&(f * v), 0.0);
                    }
                }
            }
        }
    }
    if !(min.x.is_finite() && max.x.is_finite()) {
        return CellBounds {
            min: Point3::new(-1000.0, -1000.0, -700.0),
            max: Point3::new(1000.0, 1000.0, 1000.0),
        };
    }
    // The robots' own box, over their whole motion: the view fits it (the floor grid spans
    // its footprint snapped outwards to whole grid steps, and may run past the view's edges).
    CellBounds { min, max }
}

/// How many evenly spaced samples [`cell_bounds`] poses the link solids at (every sample of a
/// motion this short or shorter; the volumes it takes at every sample).
const BOUNDS_SAMPLES: usize = 64;

/// The camera as drawn: centred on the cell and scaled so the cell fills the viewport at zoom 1.
///
/// `camera.zoom` and `camera.pan` act on top of that fit, so zoom 1 always shows the whole cell
/// whatever the terminal size; the target is the cell's centre.
#[must_use]
pub fn fitted_camera(camera: &Camera, vp: &Viewport, bounds: &CellBounds) -> Camera {
    let mut probe = *camera;
    probe.target = bounds.centre();
    probe.zoom = 1.0;
    probe.pan = nalgebra::Vector2::zeros();
    probe.kind = crate::draw::projection::ProjectionKind::Orthographic;
    let centre = vp.center();
    let (mut ex, mut ey) = (0.0_f64, 0.0_f64);
    for corner in bounds.corners() {
        if let Some(p) = probe.project(&corner, vp) {
            ex = ex.max((p.x - centre.x).abs());
            ey = ey.max((p.y - centre.y).abs());
        }
    }
    let fit_x = if ex > 0.0 { 0.95 * centre.x / ex } else { 1.0 };
    let fit_y = if ey > 0.0 { 0.95 * centre.y / ey } else { 1.0 };
    let fit = fit_x.min(fit_y);
    let mut out = *camera;
    out.target = bounds.centre();
    out.zoom = camera.zoom
        * if fit.is_finite() && fit > 0.0 {
            fit
        } else {
            1.0
        };
    out
}

/// Points around the robots over their whole motion, to fit the view to ([`fitted_camera_to`]):
/// each collision volume's ends or centre with points at its radius around them (along the
/// axes and the diagonals), every link solid's vertices, and each link mesh's box corners, at
/// evenly spaced samples (every sample of a short motion).
#[must_use]
pub fn fit_points(scenario: &Scenario, tracks: &Tracks) -> Vec<Point3<f64>> {
    const VOLUME_SAMPLES: usize = 256;
    let d = 1.0 / 3.0_f64.sqrt();
    let around: [Vector3<f64>; 14] = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
        Vector3::new(d, d, d),
        Vector3::new(d, d, -d),
        Vector3::new(d, -d, d),
        Vector3::new(d, -d, -d),
        Vector3::new(-d, d, d),
        Vector3::new(-d, d, -d),
        Vector3::new(-d, -d, d),
        Vector3::new(-d, -d, -d),
    ];
    let mut out = Vec::new();
    let ball = |out: &mut Vec<Point3<f64>>, c: &Point3<f64>, r: f64| {
        out.extend(around.iter().map(|u| c + u * r));
    };
    let spaced = |n: usize, most: usize| {
        let count = n.min(most);
        (0..=count).map(move |i| (i * n).checked_div(count).unwrap_or(0))
    };
    for r in 0..tracks.robots() {
        for s in spaced(tracks.duration(r), VOLUME_SAMPLES) {
            for v in tracks.volumes_at(r, s) {
                match v {
                    Volume::Capsule(c) => {
                        ball(&mut out, &c.axis.start, c.radius);
                        ball(&mut out, &c.axis.end, c.radius);
                    }
                    Volume::Sphere(sp) => ball(&mut out, &sp.centre, sp.radius),
                }
            }
        }
    }
    let zero = vec![0; scenario.robots.len()];
    for k in spaced(scenario.longest_motion(), BOUNDS_SAMPLES) {
        let frames = world_frames(scenario, &zero, k);
        for (robot, frames) in scenario.robots.iter().zip(&frames) {
            for link in &robot.model.links {
                if let Some(f) = frames.get(link.frame) {
                    out.extend(link.solid.vertices.iter().map(|v| f * v));
                }
            }
            for mesh in &robot.model.meshes {
                let Some(f) = frames.get(mesh.frame) else {
                    continue;
                };
                let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
                let mut hi = Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
                for v in &mesh.vertices {
                    for i in 0..3 {
                        lo[i] = lo[i].min(v[i]);
                        hi[i] = hi[i].max(v[i]);
                    }
                }
                if lo.x.is_finite() && hi.x.is_finite() {
                    let corners = CellBounds { min: lo, max: hi }.corners();
                    out.extend(corners.iter().map(|c| f * c));
                }
            }
        }
    }
    out.retain(|p| p.coords.iter().all(|v| v.is_finite()));
    out
}

/// How the view fits the robots at zoom 1, for one viewing direction and viewport: the zoom
/// factor that makes their projection fill the viewport (to 95 %), and their projection's
/// middle, offset from the viewport's centre at zoom 1 (dots, y up). Independent of the
/// camera's zoom, pan and projection kind, so it can be kept while only those change.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFit {
    /// The zoom factor at camera zoom 1.
    pub fit: f64,
    /// The projected middle's offset from the viewport's centre at zoom 1, dots.
    pub mid: nalgebra::Vector2<f64>,
}

/// The [`ViewFit`] of `points` (the robots over their motion, [`fit_points`]) seen in
/// `camera`'s direction, its target the box's centre; None without points that project.
#[must_use]
pub fn view_fit(
    camera: &Camera,
    vp: &Viewport,
    bounds: &CellBounds,
    points: &[Point3<f64>],
) -> Option<ViewFit> {
    let mut probe = *camera;
    probe.target = bounds.centre();
    probe.zoom = 1.0;
    probe.pan = nalgebra::Vector2::zeros();
    probe.kind = crate::draw::projection::ProjectionKind::Orthographic;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        if let Some(q) = probe.project(p, vp) {
            (x0, x1, y0, y1) = (x0.min(q.x), x1.max(q.x), y0.min(q.y), y1.max(q.y));
        }
    }
    let (w, h) = (x1 - x0, y1 - y0);
    if !(w.is_finite() && h.is_finite()) || (w <= 0.0 && h <= 0.0) {
        return None;
    }
    let fit_x = if w > 0.0 {
        0.95 * vp.width_dots / w
    } else {
        f64::INFINITY
    };
    let fit_y = if h > 0.0 {
        0.95 * vp.height_dots / h
    } else {
        f64::INFINITY
    };
    let fit = fit_x.min(fit_y);
    if !(fit.is_finite() && fit > 0.0) {
        return None;
    }
    let centre = vp.center();
    Some(ViewFit {
        fit,
        mid: nalgebra::Vector2::new((x0 + x1) / 2.0 - centre.x, (y0 + y1) / 2.0 - centre.y),
    })
}

/// The camera as drawn with a [`ViewFit`]: the robots fill the viewport at zoom 1 and are
/// centred in it; the target is the box's centre, and `camera.zoom` and `camera.pan` act on
/// top. Without a fit, as [`fitted_camera`] (the box's corners).
#[must_use]
pub fn apply_fit(
    camera: &Camera,
    vp: &Viewport,
    bounds: &CellBounds,
    fit: Option<ViewFit>,
) -> Camera {
    let Some(fit) = fit else {
        return fitted_camera(camera, vp, bounds);
    };
    let mut out = *camera;
    out.target = bounds.centre();
    out.zoom = camera.zoom * fit.fit;
    // Offsets from the centre grow with the zoom (parallel rays): move the robots' middle to
    // the viewport's, at the zoom drawn.
    out.pan = camera.pan - fit.mid * out.zoom;
    out
}

/// [`apply_fit`] of [`view_fit`]: the camera as drawn, fitted to `points`.
#[must_use]
pub fn fitted_camera_to(
    camera: &Camera,
    vp: &Viewport,
    bounds: &CellBounds,
    points: &[Point3<f64>],
) -> Camera {
    apply_fit(camera, vp, bounds, view_fit(camera, vp, bounds, points))
}

/// The worst (smallest-clearance) pair at global sample `k`, if any.
#[must_use]
pub fn worst_pair(tracks: &Tracks, delays: &[usize], k: usize) -> Option<PairDistance> {
    tracks
        .pairs_at(delays, k)
        .into_iter()
        .min_by(|a, b| a.clearance_mm().total_cmp(&b.clearance_mm()))
}
