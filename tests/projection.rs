//! Projection, wireframe and hidden-line tests against geometry whose answer is known.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeSet;

use approx::assert_abs_diff_eq;
use nalgebra::{Point2, Point3, Vector2, Vector3};
use proptest::prelude::*;
use workcell::draw::projection::*;

/// The paper's Fig. 2.1 faces, 1-based as printed.
const PAPER_CUBE_FACES: [[usize; 4]; 6] = [
    [1, 2, 3, 4],
    [5, 8, 7, 6],
    [1, 4, 8, 5],
    [3, 7, 8, 4],
    [2, 6, 7, 3],
    [1, 5, 6, 2],
];

/// The paper's 100 mm cube: its vertex table and its faces made 0-based.
fn paper_cube() -> (Vec<Point3<f64>>, Vec<Vec<usize>>) {
    let v = [
        (100.0, 0.0, 0.0),
        (0.0, 0.0, 0.0),
        (0.0, 100.0, 0.0),
        (100.0, 100.0, 0.0),
        (100.0, 0.0, 100.0),
        (0.0, 0.0, 100.0),
        (0.0, 100.0, 100.0),
        (100.0, 100.0, 100.0),
    ]
    .map(|(x, y, z)| Point3::new(x, y, z))
    .to_vec();
    let faces = PAPER_CUBE_FACES
        .iter()
        .map(|f| f.iter().map(|i| i - 1).collect())
        .collect();
    (v, faces)
}

/// An axis-aligned cube of edge `size` centred on `centre`, with the paper's face table.
fn cube(centre: Point3<f64>, size: f64) -> (Vec<Point3<f64>>, Vec<Vec<usize>>) {
    let (v, f) = paper_cube();
    let k = size / 100.0;
    let shift = centre - Point3::new(50.0, 50.0, 50.0) * k;
    (v.iter().map(|p| p * k + shift).collect(), f)
}

/// An L-shaped prism (non-convex end faces) in the y = 0..depth slab, seen from the front.
///
/// Its outline in xz is the square 0..400 with the top-right 300 × 300 corner removed.
fn l_prism(depth: f64) -> (Vec<Point3<f64>>, Vec<Vec<usize>>) {
    let outline = [
        (0.0, 0.0),
        (400.0, 0.0),
        (400.0, 100.0),
        (100.0, 100.0),
        (100.0, 400.0),
        (0.0, 400.0),
    ];
    let n = outline.len();
    let mut v: Vec<Point3<f64>> = outline
        .iter()
        .map(|&(x, z)| Point3::new(x, 0.0, z))
        .collect();
    v.extend(outline.iter().map(|&(x, z)| Point3::new(x, depth, z)));
    // The outline is counter-clockwise in (x, z); seen from −y (outside the front cap) that is
    // counter-clockwise too, because x is right and z is up from there.
    let front: Vec<usize> = (0..n).collect();
    let back: Vec<usize> = (0..n).rev().map(|i| i + n).collect();
    let mut faces = vec![front, back];
    for i in 0..n {
        let j = (i + 1) % n;
        faces.push(vec![i, i + n, j + n, j]);
    }
    (v, faces)
}

fn braille() -> Viewport {
    Viewport::new(320.0, 200.0, 1.0)
}

fn tall_dots() -> Viewport {
    Viewport::new(320.0, 200.0, 2.0)
}

fn point_segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * s)).norm()
}

fn lies_on(inner: &Stroke, outer: &Stroke, tol: f64) -> bool {
    point_segment_distance(inner.from, outer.from, outer.to) <= tol
        && point_segment_distance(inner.to, outer.from, outer.to) <= tol
}

fn length(s: &Stroke) -> f64 {
    (s.to - s.from).norm()
}

fn edge_set(spans: &[EdgeSpan], mesh: usize) -> BTreeSet<(usize, usize)> {
    spans
        .iter()
        .filter(|s| s.mesh == mesh)
        .map(|s| s.edge)
        .collect()
}

/// The projected, clipped stroke of one edge of a single-mesh scene.
fn wire_edge(
    v: &[Point3<f64>],
    camera: &Camera,
    vp: &Viewport,
    (a, b): (usize, usize),
) -> Option<Stroke> {
    polyline_strokes(&[v[a], v[b]], 0, camera, vp)
        .first()
        .copied()
}

/// Asserts that every listed edge is drawn whole: one span that equals the plain wireframe edge.
fn assert_edges_whole(
    spans: &[EdgeSpan],
    mesh: usize,
    v: &[Point3<f64>],
    camera: &Camera,
    vp: &Viewport,
) {
    for span in spans.iter().filter(|s| s.mesh == mesh) {
        let same_edge = spans
            .iter()
            .filter(|s| s.mesh == mesh && s.edge == span.edge)
            .count();
        assert_eq!(same_edge, 1, "edge {:?} is broken into pieces", span.edge);
        let wire = wire_edge(v, camera, vp, span.edge).unwrap();
        assert_abs_diff_eq!(length(&span.stroke), length(&wire), epsilon = 1e-9);
        assert!(lies_on(&span.stroke, &wire, 1e-9));
    }
}

#[test]
fn camera_axis_points_land_at_viewport_centre_for_every_preset_and_kind() {
    for vp in [braille(), tall_dots(), Viewport::new(41.0, 17.0, 2.0)] {
        let centre = vp.center();
        for preset in ViewPreset::ALL {
            for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
                let camera = Camera {
                    kind,
                    ..Camera::preset(preset)
                };
                let dir = camera.view_direction();
                assert_abs_diff_eq!(dir.norm(), 1.0, epsilon = 1e-12);
                for k in [0.0, 1.0, 250.0, 2000.0, 1e5, -100.0, -5000.0] {
                    let p = camera.target + dir * k;
                    let q = camera
                        .project(&p, &vp)
                        .unwrap_or_else(|| panic!("{preset:?} {kind:?} k = {k} did not project"));
                    assert_abs_diff_eq!(q.x, centre.x, epsilon = 1e-9);
                    assert_abs_diff_eq!(q.y, centre.y, epsilon = 1e-9);
                    assert_abs_diff_eq!(q.depth, camera.eye_distance_mm + k, epsilon = 1e-6);
                }
            }
        }
    }
}

#[test]
fn vertical_segment_projects_to_a_vertical_column_with_top_above_bottom() {
    let vp = tall_dots();
    for preset in [
        ViewPreset::Front,
        ViewPreset::Side,
        ViewPreset::Phi30,
        ViewPreset::Phi60,
    ] {
        let camera = Camera::preset(preset);
        let column: Vec<ProjectedPoint> = (-7..=15)
            .map(|k| {
                let p = Point3::new(321.0, -456.0, f64::from(k) * 100.0);
                camera.project(&p, &vp).unwrap()
            })
            .collect();
        for pair in column.windows(2) {
            assert_abs_diff_eq!(pair[0].x, pair[1].x, epsilon = 1e-9);
            assert!(
                pair[1].y > pair[0].y,
                "{preset:?}: higher z must be higher on screen"
            );
        }
    }
}

#[test]
fn circle_facing_the_camera_is_round_in_physical_units() {
    let cameras = [
        Camera::default(),
        Camera::preset(ViewPreset::Front),
        Camera::preset(ViewPreset::Top),
        Camera::preset(ViewPreset::Phi60),
        Camera {
            azimuth_deg: 137.0,
            elevation_deg: -41.0,
            zoom: 2.5,
            ..Camera::default()
        },
    ];
    for aspect in [0.5, 1.0, 2.0] {
        let vp = Viewport::new(320.0, 200.0, aspect);
        for base in cameras {
            for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
                let camera = Camera { kind, ..base };
                let (right, up) = (camera.right(), camera.up());
                let pts: Vec<ProjectedPoint> = (0..360)
                    .map(|d| {
                        let a = f64::from(d).to_radians();
                        let p = camera.target + (right * a.cos() + up * a.sin()) * 500.0;
                        camera.project(&p, &vp).unwrap()
                    })
                    .collect();
                let extent = |f: fn(&ProjectedPoint) -> f64| {
                    let lo = pts.iter().map(f).fold(f64::INFINITY, f64::min);
                    let hi = pts.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
                    hi - lo
                };
                let (w, h) = (extent(|p| p.x), extent(|p| p.y));
                assert!(w > 1.0);
                assert_abs_diff_eq!(w, h * aspect, epsilon = 1e-6 * w);
            }
        }
    }
}

#[test]
fn top_view_maps_world_x_to_screen_right_and_world_y_to_screen_up() {
    let vp = braille();
    let camera = Camera::preset(ViewPreset::Top);
    let o = camera.project(&camera.target, &vp).unwrap();
    let x = camera
        .project(&(camera.target + Vector3::x() * 100.0), &vp)
        .unwrap();
    let y = camera
        .project(&(camera.target + Vector3::y() * 100.0), &vp)
        .unwrap();
    let z = camera
        .project(&(camera.target + Vector3::z() * 100.0), &vp)
        .unwrap();
    assert!(x.x > o.x);
    assert_abs_diff_eq!(x.y, o.y, epsilon = 1e-12);
    assert!(y.y > o.y);
    assert_abs_diff_eq!(y.x, o.x, epsilon = 1e-12);
    // Up in the world is towards the eye: no screen motion, smaller depth.
    assert_abs_diff_eq!(z.x, o.x, epsilon = 1e-12);
    assert_abs_diff_eq!(z.y, o.y, epsilon = 1e-12);
    assert!(z.depth < o.depth);
}

#[test]
fn front_view_maps_world_z_to_screen_up_and_x_to_screen_right() {
    let vp = braille();
    let camera = Camera::preset(ViewPreset::Front);
    let o = camera.project(&camera.target, &vp).unwrap();
    let x = camera
        .project(&(camera.target + Vector3::x() * 100.0), &vp)
        .unwrap();
    let y = camera
        .project(&(camera.target + Vector3::y() * 100.0), &vp)
        .unwrap();
    let z = camera
        .project(&(camera.target + Vector3::z() * 100.0), &vp)
        .unwrap();
    assert!(x.x > o.x);
    assert_abs_diff_eq!(x.y, o.y, epsilon = 1e-12);
    assert!(z.y > o.y);
    assert_abs_diff_eq!(z.x, o.x, epsilon = 1e-12);
    // The front view looks along +y, so +y is straight away from the eye.
    assert_abs_diff_eq!(camera.view_direction(), Vector3::y(), epsilon = 1e-15);
    assert!(y.depth > o.depth);
}

#[test]
fn side_view_looks_along_minus_x_with_world_y_to_screen_right() {
    let vp = braille();
    let camera = Camera::preset(ViewPreset::Side);
    assert_abs_diff_eq!(camera.view_direction(), -Vector3::x(), epsilon = 1e-15);
    let o = camera.project(&camera.target, &vp).unwrap();
    let y = camera
        .project(&(camera.target + Vector3::y() * 100.0), &vp)
        .unwrap();
    assert!(y.x > o.x);
}

#[test]
fn zoom_one_fits_4000_mm_across_the_smaller_physical_side() {
    for (vp, expected_dots) in [
        (Viewport::new(320.0, 200.0, 2.0), 320.0),
        (Viewport::new(320.0, 200.0, 1.0), 200.0),
        (Viewport::new(60.0, 500.0, 2.0), 60.0),
    ] {
        let camera = Camera {
            zoom: 1.0,
            ..Camera::preset(ViewPreset::Front)
        };
        let half = Vector3::x() * (Camera::FIT_WIDTH_MM / 2.0);
        let a = camera.project(&(camera.target - half), &vp).unwrap();
        let b = camera.project(&(camera.target + half), &vp).unwrap();
        assert_abs_diff_eq!(b.x - a.x, expected_dots, epsilon = 1e-9);
    }
}

#[test]
fn default_camera_shows_the_whole_paper_cell() {
    // Bases at (0, ±750, 0), reach about 1500 mm, pedestals down to z = -700.
    let mut corners = Vec::new();
    for x in [-1000.0, 1500.0] {
        for y in [-2250.0, 2250.0] {
            for z in [-700.0, 1500.0] {
                corners.push(Point3::new(x, y, z));
            }
        }
    }
    for vp in [
        Viewport::from_cells(160, 50, 2, 4),
        Viewport::from_cells(80, 24, 2, 4),
        Viewport::new(320.0, 200.0, 2.0),
    ] {
        let camera = Camera::default();
        for c in &corners {
            let p = camera.project(c, &vp).unwrap();
            assert!(
                (0.0..=vp.width_dots).contains(&p.x) && (0.0..=vp.height_dots).contains(&p.y),
                "{c} lands at ({}, {}) outside {vp:?}",
                p.x,
                p.y
            );
        }
    }
}

#[test]
fn pan_moves_the_target_by_exact_dots_and_reset_restores_the_default() {
    let vp = braille();
    let mut camera = Camera::default();
    camera.pan_by(12.0, -7.0);
    camera.pan_by(f64::NAN, 1.0);
    let p = camera.project(&camera.target, &vp).unwrap();
    assert_abs_diff_eq!(p.x, 172.0, epsilon = 1e-12);
    assert_abs_diff_eq!(p.y, 93.0, epsilon = 1e-12);
    assert_eq!(camera.pan, Vector2::new(12.0, -7.0));
    camera.toggle_kind();
    assert_eq!(camera.kind, ProjectionKind::Perspective);
    camera.orbit(10.0, 100.0);
    assert_eq!(camera.elevation_deg, 90.0);
    camera.zoom_by(2.0);
    camera.reset();
    assert_eq!(camera, Camera::default());
}

#[test]
fn preset_names_round_trip() {
    let names: Vec<&str> = ViewPreset::ALL.iter().map(|p| p.name()).collect();
    assert_eq!(names, ["front", "side", "top", "phi30", "phi60"]);
    for p in ViewPreset::ALL {
        assert_eq!(ViewPreset::from_name(p.name()), Some(p));
    }
    assert_eq!(ViewPreset::from_name(" PHI30 "), Some(ViewPreset::Phi30));
    assert_eq!(ViewPreset::from_name("iso"), None);
    let (az, el) = ViewPreset::Phi60.angles_deg();
    assert_eq!((az, el), (-30.0, 60.0));
}

#[test]
fn perspective_points_behind_the_eye_do_not_project() {
    let vp = braille();
    let camera = Camera {
        kind: ProjectionKind::Perspective,
        ..Camera::default()
    };
    let dir = camera.view_direction();
    assert!(camera.project(&camera.eye(), &vp).is_none());
    assert!(camera.project(&(camera.eye() - dir * 10.0), &vp).is_none());
    assert!(camera.project(&(camera.eye() + dir * 50.0), &vp).is_some());
    // Orthographic has no eye to be behind.
    let ortho = Camera::default();
    assert!(ortho.project(&(ortho.eye() - dir * 1e4), &vp).is_some());
}

#[test]
fn perspective_shrinks_far_things_and_keeps_target_plane_scale() {
    let vp = braille();
    let ortho = Camera::preset(ViewPreset::Front);
    let persp = Camera {
        kind: ProjectionKind::Perspective,
        ..ortho
    };
    let side = Vector3::x() * 500.0;
    let far = Vector3::y() * 2000.0;
    let width = |c: &Camera, shift: Vector3<f64>| {
        let a = c.project(&(c.target + shift - side), &vp).unwrap();
        let b = c.project(&(c.target + shift + side), &vp).unwrap();
        b.x - a.x
    };
    assert_abs_diff_eq!(
        width(&ortho, Vector3::zeros()),
        width(&persp, Vector3::zeros())
    );
    assert_abs_diff_eq!(width(&ortho, far), width(&ortho, Vector3::zeros()));
    assert!(width(&persp, far) < width(&persp, Vector3::zeros()));
}

#[test]
fn wireframe_draws_every_edge_of_the_paper_cube_once() {
    let (v, f) = paper_cube();
    let camera = Camera {
        target: Point3::new(50.0, 50.0, 50.0),
        zoom: 10.0,
        ..Camera::default()
    };
    let strokes = wireframe_strokes(&[Mesh::new(&v, &f, 7)], &camera, &braille());
    assert_eq!(strokes.len(), 12);
    assert!(strokes.iter().all(|s| s.style == 7));
}

#[test]
fn strokes_are_clipped_to_the_viewport() {
    let vp = braille();
    let camera = Camera::preset(ViewPreset::Front);
    let line = [Point3::new(-1e5, 0.0, 0.0), Point3::new(1e5, 0.0, 0.0)];
    let strokes = polyline_strokes(&line, 3, &camera, &vp);
    assert_eq!(strokes.len(), 1);
    let s = strokes[0];
    assert_abs_diff_eq!(s.from.x, 0.0, epsilon = 1e-9);
    assert_abs_diff_eq!(s.to.x, vp.width_dots, epsilon = 1e-9);
    let outside = [Point3::new(0.0, 0.0, 1e5), Point3::new(10.0, 0.0, 1e5)];
    assert!(polyline_strokes(&outside, 3, &camera, &vp).is_empty());
}

#[test]
fn paper_cube_from_the_front_shows_exactly_its_front_face_edges() {
    let (v, f) = paper_cube();
    for vp in [braille(), tall_dots()] {
        let camera = Camera {
            target: Point3::new(50.0, 50.0, 50.0),
            zoom: 10.0,
            ..Camera::preset(ViewPreset::Front)
        };
        let spans = hidden_line_spans(&[Mesh::new(&v, &f, 0)], &camera, &vp);
        // Face (1 5 6 2) at y = 0, 0-based (0 4 5 1).
        let expected: BTreeSet<(usize, usize)> = [(0, 1), (0, 4), (1, 5), (4, 5)].into();
        assert_eq!(edge_set(&spans, 0), expected);
        assert_edges_whole(&spans, 0, &v, &camera, &vp);
    }
}

#[test]
fn paper_cube_in_a_three_quarter_view_shows_nine_edges_and_hides_the_back_corner() {
    let (v, f) = paper_cube();
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        let camera = Camera {
            target: Point3::new(50.0, 50.0, 50.0),
            zoom: 10.0,
            kind,
            eye_distance_mm: 1000.0,
            ..Camera::preset(ViewPreset::Phi30)
        };
        let vp = braille();
        let spans = hidden_line_spans(&[Mesh::new(&v, &f, 0)], &camera, &vp);
        let visible = edge_set(&spans, 0);
        assert_eq!(visible.len(), 9, "{kind:?}: {visible:?}");
        // The eye is at +x, -y, +z, so the hidden corner is vertex 3, (0, 100, 0): its three
        // edges lie between back faces, and the silhouette edges (front face beside back face)
        // are drawn.
        for hidden in [(1, 2), (2, 3), (2, 6)] {
            assert!(!visible.contains(&hidden), "{kind:?}: {hidden:?} drawn");
        }
        assert_edges_whole(&spans, 0, &v, &camera, &vp);
        let strokes = hidden_line_strokes(&[Mesh::new(&v, &f, 0)], &camera, &vp);
        assert_eq!(strokes.len(), 9);
    }
}

#[test]
fn small_cube_directly_behind_a_big_cube_is_hidden() {
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        for preset in ViewPreset::ALL {
            let camera = Camera {
                target: Point3::new(200.0, -300.0, 400.0),
                zoom: 4.0,
                kind,
                ..Camera::preset(preset)
            };
            let behind = camera.target + camera.view_direction() * 1000.0;
            let (bv, bf) = cube(camera.target, 400.0);
            let (sv, sf) = cube(behind, 100.0);
            let meshes = [Mesh::new(&bv, &bf, 0), Mesh::new(&sv, &sf, 1)];
            let spans = hidden_line_spans(&meshes, &camera, &braille());
            assert!(
                edge_set(&spans, 1).is_empty(),
                "{preset:?} {kind:?}: {:?}",
                edge_set(&spans, 1)
            );
            assert!(!edge_set(&spans, 0).is_empty());
        }
    }
}

#[test]
fn small_cube_beside_a_big_cube_shows_all_its_front_edges() {
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        let camera = Camera {
            target: Point3::new(200.0, -300.0, 400.0),
            zoom: 4.0,
            kind,
            ..Camera::preset(ViewPreset::Phi30)
        };
        let beside = camera.target + camera.view_direction() * 1000.0 + camera.right() * 500.0;
        let (bv, bf) = cube(camera.target, 400.0);
        let (sv, sf) = cube(beside, 100.0);
        let meshes = [Mesh::new(&bv, &bf, 0), Mesh::new(&sv, &sf, 1)];
        let vp = braille();
        let spans = hidden_line_spans(&meshes, &camera, &vp);
        let alone = hidden_line_spans(&[Mesh::new(&sv, &sf, 1)], &camera, &vp);
        assert_eq!(edge_set(&spans, 1).len(), 9);
        assert_eq!(edge_set(&spans, 1), edge_set(&alone, 0));
        assert_edges_whole(&spans, 1, &sv, &camera, &vp);
    }
}

#[test]
fn partly_hidden_edge_is_cut_where_the_occluder_begins() {
    // A long bar behind a cube, seen from the front: its front face's horizontal edges are cut
    // into two pieces each, with a gap as wide as the cube.
    let camera = Camera {
        target: Point3::new(0.0, 0.0, 0.0),
        zoom: 4.0,
        ..Camera::preset(ViewPreset::Front)
    };
    let vp = braille();
    let (cv, cf) = cube(Point3::new(0.0, -500.0, 0.0), 200.0);
    let mut bar = paper_cube();
    for p in &mut bar.0 {
        *p = Point3::new(p.x * 8.0 - 400.0, p.y + 500.0, p.z * 0.5 - 25.0);
    }
    let meshes = [Mesh::new(&cv, &cf, 0), Mesh::new(&bar.0, &bar.1, 1)];
    let strokes: Vec<Stroke> = hidden_line_strokes(&meshes, &camera, &vp)
        .into_iter()
        .filter(|s| s.style == 1)
        .collect();
    let scale = camera.dots_per_mm(&vp).unwrap();
    let horizontal: Vec<&Stroke> = strokes
        .iter()
        .filter(|s| (s.to.y - s.from.y).abs() < 1e-9)
        .collect();
    assert_eq!(horizontal.len(), 4, "{horizontal:?}");
    let covered: f64 = horizontal.iter().map(|s| length(s)).sum::<f64>() / 2.0;
    // 800 mm bar minus the 200 mm cube, within a dot at each cut.
    assert!((covered - 600.0 * scale).abs() <= 2.0, "{covered}");
}

#[test]
fn non_convex_face_hides_only_what_is_behind_its_arms() {
    // The L's notch (x, z in 100..400) is open: a cube behind it shows, one behind an arm does not.
    let camera = Camera {
        target: Point3::new(200.0, 0.0, 200.0),
        zoom: 6.0,
        ..Camera::preset(ViewPreset::Front)
    };
    let vp = braille();
    let (lv, lf) = l_prism(100.0);
    let (notch_v, notch_f) = cube(Point3::new(270.0, 600.0, 270.0), 100.0);
    let (arm_v, arm_f) = cube(Point3::new(50.0, 600.0, 250.0), 60.0);
    let meshes = [
        Mesh::new(&lv, &lf, 0),
        Mesh::new(&notch_v, &notch_f, 1),
        Mesh::new(&arm_v, &arm_f, 2),
    ];
    let spans = hidden_line_spans(&meshes, &camera, &vp);
    assert_eq!(edge_set(&spans, 1).len(), 4);
    assert_edges_whole(&spans, 1, &notch_v, &camera, &vp);
    assert!(edge_set(&spans, 2).is_empty());
    // The L itself: its front cap's six edges, nothing of the back.
    assert_eq!(edge_set(&spans, 0).len(), 6);
}

#[test]
fn depth_tested_polyline_is_cut_by_solids_and_kept_in_front_of_them() {
    let camera = Camera {
        target: Point3::origin(),
        zoom: 4.0,
        ..Camera::preset(ViewPreset::Front)
    };
    let vp = braille();
    let (cv, cf) = cube(Point3::origin(), 200.0);
    let meshes = [Mesh::new(&cv, &cf, 0)];
    let depth = depth_buffer(&meshes, &camera, &vp);
    assert_eq!((depth.width(), depth.height()), (320, 200));
    let behind = [
        Point3::new(-400.0, 300.0, 0.0),
        Point3::new(400.0, 300.0, 0.0),
    ];
    let cut = depth_tested_polyline_strokes(&behind, 5, &camera, &vp, &depth);
    assert_eq!(cut.len(), 2);
    assert!(cut.iter().all(|s| s.style == 5));
    let in_front = [
        Point3::new(-400.0, -300.0, 0.0),
        Point3::new(400.0, -300.0, 0.0),
    ];
    let whole = depth_tested_polyline_strokes(&in_front, 5, &camera, &vp, &depth);
    assert_eq!(whole, polyline_strokes(&in_front, 5, &camera, &vp));
    // The renderer's buffer is the same one.
    let mut renderer = HiddenLineRenderer::new();
    let mut out = Vec::new();
    renderer.render_strokes(&meshes, &camera, &vp, &mut out);
    let again = depth_tested_polyline_strokes(&behind, 5, &camera, &vp, renderer.depth_buffer());
    assert_eq!(again, cut);
    let centre = depth.depth_at(160, 100).unwrap();
    assert_abs_diff_eq!(centre, camera.eye_distance_mm - 100.0, epsilon = 1e-3);
    assert_eq!(depth.face_at(160, 100), Some((0, 5)));
    assert_eq!(depth.depth_at(0, 0), None);
    assert!(!depth.is_visible(160.5, 100.5, camera.eye_distance_mm + 100.0));
    assert!(depth.is_visible(160.5, 100.5, camera.eye_distance_mm - 200.0));
}

#[test]
fn bad_input_is_skipped_without_panicking() {
    let (mut v, mut f) = paper_cube();
    v.push(Point3::new(f64::NAN, 0.0, 0.0));
    f.push(vec![0, 1, 8]);
    f.push(vec![0, 1, 99]);
    f.push(vec![]);
    f.push(vec![3]);
    let no_vertices: Vec<Point3<f64>> = Vec::new();
    let no_faces: Vec<Vec<usize>> = Vec::new();
    let bad_faces = vec![vec![0, 1, 2], vec![usize::MAX, 0, 1]];
    let meshes = [
        Mesh::new(&v, &f, 0),
        Mesh::new(&no_vertices, &no_faces, 1),
        Mesh::new(&no_vertices, &bad_faces, 2),
    ];
    let nan_camera = Camera {
        zoom: f64::NAN,
        ..Camera::default()
    };
    let cameras = [
        Camera::default(),
        Camera {
            kind: ProjectionKind::Perspective,
            eye_distance_mm: 60.0,
            ..Camera::default()
        },
        nan_camera,
    ];
    let viewports = [
        braille(),
        Viewport::new(0.0, 200.0, 1.0),
        Viewport::new(320.0, 0.0, 1.0),
        Viewport::new(f64::NAN, 200.0, 1.0),
        Viewport::new(320.0, 200.0, 0.0),
        Viewport::new(1e300, 1e300, 1.0),
        Viewport::new(0.3, 0.3, 1.0),
    ];
    for camera in &cameras {
        for vp in &viewports {
            let wire = wireframe_strokes(&meshes, camera, vp);
            let hidden = hidden_line_strokes(&meshes, camera, vp);
            let depth = depth_buffer(&meshes, camera, vp);
            let line = depth_tested_polyline_strokes(&v, 0, camera, vp, &depth);
            for s in wire.iter().chain(&hidden).chain(&line) {
                assert!(s.from.x.is_finite() && s.to.y.is_finite());
            }
            if !vp.is_drawable() || camera.zoom.is_nan() {
                assert!(wire.is_empty() && hidden.is_empty() && line.is_empty());
            }
        }
    }
    // The valid part of the cube still draws: its 12 edges, none through the NaN vertex.
    let wire = wireframe_strokes(&meshes, &Camera::default(), &braille());
    assert_eq!(wire.iter().filter(|s| s.style == 0).count(), 12);
}

#[test]
fn hidden_line_output_is_deterministic_and_renderer_reuse_changes_nothing() {
    let (a, af) = cube(Point3::new(0.0, -750.0, 300.0), 500.0);
    let (b, bf) = cube(Point3::new(100.0, 750.0, 200.0), 700.0);
    let (l, lf) = l_prism(300.0);
    let meshes = [
        Mesh::new(&a, &af, 0),
        Mesh::new(&b, &bf, 1),
        Mesh::new(&l, &lf, 2),
    ];
    let vp = Viewport::from_cells(160, 50, 2, 4);
    let mut renderer = HiddenLineRenderer::new();
    let mut reused = Vec::new();
    for preset in ViewPreset::ALL {
        for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
            let camera = Camera {
                kind,
                ..Camera::preset(preset)
            };
            let first = hidden_line_strokes(&meshes, &camera, &vp);
            let second = hidden_line_strokes(&meshes, &camera, &vp);
            assert_eq!(first, second);
            renderer.render_strokes(&meshes, &camera, &vp, &mut reused);
            assert_eq!(first, reused);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Triangle meshes drawn by their listed (feature) edges
// ---------------------------------------------------------------------------------------------

/// A solid of quads as a triangle mesh: quad `q` (a, b, c, d) becomes triangles `2q` (a, b, c)
/// and `2q + 1` (a, c, d), and the listed edges are the quads' sides, each with the two
/// triangles beside it (the diagonals are not listed: they lie inside flat faces, as a mesh's
/// feature edges leave them out).
type TriangleMesh = (Vec<Vec<usize>>, Vec<[usize; 2]>, Vec<[usize; 2]>);

fn triangulated(quads: &[Vec<usize>]) -> TriangleMesh {
    let mut faces = Vec::new();
    let mut sides: Vec<([usize; 2], Vec<usize>)> = Vec::new();
    for (q, quad) in quads.iter().enumerate() {
        let [a, b, c, d] = [quad[0], quad[1], quad[2], quad[3]];
        faces.push(vec![a, b, c]);
        faces.push(vec![a, c, d]);
        for (x, y, t) in [
            (a, b, 2 * q),
            (b, c, 2 * q),
            (c, d, 2 * q + 1),
            (d, a, 2 * q + 1),
        ] {
            let key = [x.min(y), x.max(y)];
            match sides.iter_mut().find(|(k, _)| *k == key) {
                Some((_, ts)) => ts.push(t),
                None => sides.push((key, vec![t])),
            }
        }
    }
    sides.sort();
    let edges = sides.iter().map(|(k, _)| *k).collect();
    let beside = sides
        .iter()
        .map(|(_, ts)| {
            assert_eq!(ts.len(), 2, "a closed solid's side has two faces");
            [ts[0], ts[1]]
        })
        .collect();
    (faces, edges, beside)
}

/// The twelve edges of the paper's cube, 0-based, lower vertex first.
fn cube_edges() -> BTreeSet<(usize, usize)> {
    [
        (0, 1),
        (1, 2),
        (2, 3),
        (0, 3),
        (4, 5),
        (5, 6),
        (6, 7),
        (4, 7),
        (0, 4),
        (1, 5),
        (2, 6),
        (3, 7),
    ]
    .into()
}

#[test]
fn a_triangulated_cube_lists_its_twelve_edges_and_the_plain_wireframe_draws_only_those() {
    let (v, quads) = paper_cube();
    let (faces, edges, beside) = triangulated(&quads);
    assert_eq!(faces.len(), 12);
    let listed: BTreeSet<(usize, usize)> = edges.iter().map(|&[a, b]| (a, b)).collect();
    assert_eq!(listed, cube_edges());
    let camera = Camera {
        target: Point3::new(50.0, 50.0, 50.0),
        zoom: 10.0,
        ..Camera::preset(ViewPreset::Phi30)
    };
    let vp = braille();
    let mesh = Mesh::new(&v, &faces, 0).with_edges(&edges, &beside);
    // Without hidden lines every listed edge is drawn, and no diagonal.
    let strokes = wireframe_strokes(&[mesh], &camera, &vp);
    assert_eq!(strokes.len(), 12);
    for s in &strokes {
        assert!(
            cube_edges().iter().any(|&e| lies_on(
                s,
                &wire_edge(&v, &camera, &vp, e).unwrap(),
                1e-9
            )),
            "{s:?} is not a cube edge"
        );
    }
}

#[test]
fn a_triangulated_cube_hides_its_back_corner_like_the_paper_cube() {
    // The three-quarter view of the paper cube above: nine edges drawn whole, and the three
    // edges at the back corner (vertex 2, between back triangles) hidden, although front
    // triangles touch their far ends.
    let (v, quads) = paper_cube();
    let (faces, edges, beside) = triangulated(&quads);
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        let camera = Camera {
            target: Point3::new(50.0, 50.0, 50.0),
            zoom: 10.0,
            kind,
            eye_distance_mm: 1000.0,
            ..Camera::preset(ViewPreset::Phi30)
        };
        let vp = braille();
        let mesh = Mesh::new(&v, &faces, 0).with_edges(&edges, &beside);
        let spans = hidden_line_spans(&[mesh], &camera, &vp);
        let mut want = cube_edges();
        for hidden in [(1, 2), (2, 3), (2, 6)] {
            want.remove(&hidden);
        }
        assert_eq!(edge_set(&spans, 0), want, "{kind:?}");
        assert_edges_whole(&spans, 0, &v, &camera, &vp);
        // The same nine strokes as the paper cube drawn as a solid of quads.
        let solid = hidden_line_strokes(&[Mesh::new(&v, &quads, 0)], &camera, &vp);
        let mesh_strokes = hidden_line_strokes(&[mesh], &camera, &vp);
        assert_eq!(mesh_strokes.len(), solid.len(), "{kind:?}");
        for s in &mesh_strokes {
            assert!(solid.iter().any(|t| lies_on(s, t, 1e-9)), "{kind:?}: {s:?}");
        }
    }
}

#[test]
fn triangle_meshes_hide_each_other_and_solids_and_solids_hide_them() {
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        for preset in ViewPreset::ALL {
            let camera = Camera {
                target: Point3::new(200.0, -300.0, 400.0),
                zoom: 4.0,
                kind,
                ..Camera::preset(preset)
            };
            let behind = camera.target + camera.view_direction() * 1000.0;
            let (bv, bq) = cube(camera.target, 400.0);
            let (sv, sq) = cube(behind, 100.0);
            let (bf, be, bs) = triangulated(&bq);
            let (sf, se, ss) = triangulated(&sq);
            let big_mesh = Mesh::new(&bv, &bf, 0).with_edges(&be, &bs);
            let small_mesh = Mesh::new(&sv, &sf, 1).with_edges(&se, &ss);
            let big_solid = Mesh::new(&bv, &bq, 0);
            let small_solid = Mesh::new(&sv, &sq, 1);
            for (front, back, what) in [
                (big_mesh, small_mesh, "mesh behind a mesh"),
                (big_mesh, small_solid, "solid behind a mesh"),
                (big_solid, small_mesh, "mesh behind a solid"),
            ] {
                let spans = hidden_line_spans(&[front, back], &camera, &braille());
                assert!(
                    edge_set(&spans, 1).is_empty(),
                    "{preset:?} {kind:?} {what}: {:?}",
                    edge_set(&spans, 1)
                );
                assert!(
                    !edge_set(&spans, 0).is_empty(),
                    "{preset:?} {kind:?} {what}"
                );
            }
        }
    }
}

#[test]
fn a_triangle_mesh_beside_another_shows_all_its_front_edges() {
    for kind in [ProjectionKind::Orthographic, ProjectionKind::Perspective] {
        let camera = Camera {
            target: Point3::new(200.0, -300.0, 400.0),
            zoom: 4.0,
            kind,
            ..Camera::preset(ViewPreset::Phi30)
        };
        let beside = camera.target + camera.view_direction() * 1000.0 + camera.right() * 500.0;
        let (bv, bq) = cube(camera.target, 400.0);
        let (sv, sq) = cube(beside, 100.0);
        let (bf, be, bs) = triangulated(&bq);
        let (sf, se, ss) = triangulated(&sq);
        let meshes = [
            Mesh::new(&bv, &bf, 0).with_edges(&be, &bs),
            Mesh::new(&sv, &sf, 1).with_edges(&se, &ss),
        ];
        let vp = braille();
        let spans = hidden_line_spans(&meshes, &camera, &vp);
        let alone = hidden_line_spans(&[Mesh::new(&sv, &sq, 1)], &camera, &vp);
        assert_eq!(edge_set(&spans, 1).len(), 9, "{kind:?}");
        assert_eq!(edge_set(&spans, 1), edge_set(&alone, 0), "{kind:?}");
        assert_edges_whole(&spans, 1, &sv, &camera, &vp);
    }
}

#[test]
fn a_partly_hidden_mesh_edge_is_cut_where_the_occluding_mesh_begins() {
    // A 400 mm cube (a triangle mesh) in front of the middle of a 2,000 × 100 × 100 mm bar
    // (a triangle mesh too), seen from the front: each of the bar's two long front edges is
    // cut into two pieces with a gap where the cube is.
    let camera = Camera {
        target: Point3::new(0.0, 0.0, 0.0),
        zoom: 2.0,
        ..Camera::preset(ViewPreset::Front)
    };
    let (cv, cq) = cube(Point3::new(0.0, -500.0, 0.0), 400.0);
    let (paper, bq) = paper_cube();
    // The paper cube stretched into a bar along x: 2,000 × 100 × 100 mm, centred on the origin.
    let bv: Vec<Point3<f64>> = paper
        .iter()
        .map(|p| Point3::new(p.x * 20.0 - 1000.0, p.y - 50.0, p.z - 50.0))
        .collect();
    let (cf, ce, cs) = triangulated(&cq);
    let (bf, be, bs) = triangulated(&bq);
    let meshes = [
        Mesh::new(&cv, &cf, 0).with_edges(&ce, &cs),
        Mesh::new(&bv, &bf, 1).with_edges(&be, &bs),
    ];
    let vp = braille();
    let spans = hidden_line_spans(&meshes, &camera, &vp);
    // The bar's front face is y = -50: vertices 0, 1, 4, 5; its long edges are (0, 1), (4, 5).
    for edge in [(0, 1), (4, 5)] {
        let pieces: Vec<&EdgeSpan> = spans
            .iter()
            .filter(|s| s.mesh == 1 && s.edge == edge)
            .collect();
        assert_eq!(pieces.len(), 2, "{edge:?}: {pieces:?}");
        let whole = wire_edge(&bv, &camera, &vp, edge).unwrap();
        let drawn: f64 = pieces.iter().map(|s| length(&s.stroke)).sum();
        // The cube covers 400 mm of the bar's 2,000: a fifth of the edge, within a dot.
        let dots_per_mm = length(&whole) / 2000.0;
        assert!(
            (length(&whole) - drawn - 400.0 * dots_per_mm).abs() <= 1.5,
            "{edge:?}: {drawn} of {}",
            length(&whole)
        );
    }
}

fn arb_box() -> impl Strategy<Value = (Vec<Point3<f64>>, Vec<Vec<usize>>)> {
    (
        (-800.0..800.0_f64, -800.0..800.0_f64, -600.0..900.0_f64),
        (20.0..600.0_f64, 20.0..600.0_f64, 20.0..600.0_f64),
    )
        .prop_map(|((x, y, z), (sx, sy, sz))| {
            let (v, f) = paper_cube();
            let v = v
                .iter()
                .map(|p| {
                    Point3::new(
                        x + p.x * sx / 100.0,
                        y + p.y * sy / 100.0,
                        z + p.z * sz / 100.0,
                    )
                })
                .collect();
            (v, f)
        })
}

fn arb_camera() -> impl Strategy<Value = Camera> {
    (
        -180.0..180.0_f64,
        -90.0..=90.0_f64,
        0.3..4.0_f64,
        any::<bool>(),
        (-60.0..60.0_f64, -40.0..40.0_f64),
    )
        .prop_map(|(az, el, zoom, persp, (px, py))| Camera {
            azimuth_deg: az,
            elevation_deg: el,
            zoom,
            pan: Vector2::new(px, py),
            kind: if persp {
                ProjectionKind::Perspective
            } else {
                ProjectionKind::Orthographic
            },
            ..Camera::default()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn hidden_line_strokes_lie_on_wireframe_edges(
        boxes in prop::collection::vec(arb_box(), 1..4),
        camera in arb_camera(),
    ) {
        let meshes: Vec<Mesh> = boxes
            .iter()
            .enumerate()
            .map(|(i, (v, f))| Mesh::new(v, f, i))
            .collect();
        let vp = Viewport::from_cells(120, 40, 2, 4);
        let wire = wireframe_strokes(&meshes, &camera, &vp);
        let hidden = hidden_line_strokes(&meshes, &camera, &vp);
        prop_assert!(hidden.len() <= 2 * wire.len() * 12);
        for s in &hidden {
            prop_assert!(
                wire.iter().any(|w| w.style == s.style && lies_on(s, w, 1e-6)),
                "stroke {:?} is on no wireframe edge", s
            );
        }
        // Per edge too: each visible piece lies on its own edge, and never more than the edge.
        let spans = hidden_line_spans(&meshes, &camera, &vp);
        for span in &spans {
            let (v, _) = &boxes[span.mesh];
            let edge = [v[span.edge.0], v[span.edge.1]];
            let w = polyline_strokes(&edge, span.mesh, &camera, &vp);
            prop_assert_eq!(w.len(), 1);
            prop_assert!(lies_on(&span.stroke, &w[0], 1e-6));
            prop_assert!(length(&span.stroke) <= length(&w[0]) + 1e-9);
        }
    }

    #[test]
    fn edges_between_two_front_faces_of_a_lone_box_are_drawn_whole(
        bx in arb_box(),
        camera in arb_camera(),
    ) {
        // Nothing can hide an edge between two visible faces of a lone convex solid, so it
        // must come out as one piece, equal to its wireframe edge.
        let (v, f) = &bx;
        let vp = Viewport::from_cells(120, 40, 2, 4);
        let spans = hidden_line_spans(&[Mesh::new(v, f, 0)], &camera, &vp);
        // Cosine between the outward normal and the line of sight: negative faces the eye.
        let facing = |face: &Vec<usize>| {
            let mut n = Vector3::zeros();
            for (k, &i) in face.iter().enumerate() {
                n += v[i].coords.cross(&v[face[(k + 1) % face.len()]].coords);
            }
            let sight = match camera.kind {
                ProjectionKind::Orthographic => camera.view_direction(),
                ProjectionKind::Perspective => (v[face[0]] - camera.eye()).normalize(),
            };
            n.normalize().dot(&sight)
        };
        let mut interior = 0;
        for (a, b) in [(0, 1), (1, 2), (2, 3), (0, 3), (4, 5), (5, 6), (6, 7), (4, 7),
                       (0, 4), (1, 5), (2, 6), (3, 7)] {
            let cosines: Vec<f64> = f
                .iter()
                .filter(|face| face.contains(&a) && face.contains(&b))
                .map(facing)
                .collect();
            let front = cosines.iter().filter(|&&c| c < -1e-3).count();
            let back = cosines.iter().filter(|&&c| c > 1e-3).count();
            let Some(wire) = wire_edge(v, &camera, &vp, (a, b)) else { continue };
            let pieces: Vec<&EdgeSpan> = spans.iter().filter(|s| s.edge == (a, b)).collect();
            if front == 2 {
                interior += 1;
                prop_assert_eq!(pieces.len(), 1, "edge {:?}", (a, b));
                prop_assert!((length(&pieces[0].stroke) - length(&wire)).abs() < 1e-9);
            } else if back == 2 {
                prop_assert!(pieces.is_empty(), "edge {:?} between back faces drawn", (a, b));
            }
        }
        prop_assert!(interior <= 3);
    }

    #[test]
    fn a_lone_triangulated_box_draws_its_front_edges_whole_and_no_back_edge(
        bx in arb_box(),
        camera in arb_camera(),
    ) {
        // The property above for the box as a triangle mesh drawn by its listed edges: the
        // triangles beside an edge decide whether it faces the eye.
        let (v, quads) = &bx;
        let (faces, edges, beside) = triangulated(quads);
        let vp = Viewport::from_cells(120, 40, 2, 4);
        let mesh = Mesh::new(v, &faces, 0).with_edges(&edges, &beside);
        let spans = hidden_line_spans(&[mesh], &camera, &vp);
        let facing = |face: &Vec<usize>| {
            let n = (v[face[1]] - v[face[0]]).cross(&(v[face[2]] - v[face[0]]));
            let sight = match camera.kind {
                ProjectionKind::Orthographic => camera.view_direction(),
                ProjectionKind::Perspective => (v[face[0]] - camera.eye()).normalize(),
            };
            n.normalize().dot(&sight)
        };
        for (k, &[a, b]) in edges.iter().enumerate() {
            let cosines: Vec<f64> = beside[k].iter().map(|&t| facing(&faces[t])).collect();
            let front = cosines.iter().filter(|&&c| c < -1e-3).count();
            let back = cosines.iter().filter(|&&c| c > 1e-3).count();
            let Some(wire) = wire_edge(v, &camera, &vp, (a, b)) else { continue };
            let pieces: Vec<&EdgeSpan> = spans.iter().filter(|s| s.edge == (a, b)).collect();
            if front == 2 {
                prop_assert_eq!(pieces.len(), 1, "edge {:?}", (a, b));
                prop_assert!((length(&pieces[0].stroke) - length(&wire)).abs() < 1e-9);
            } else if back == 2 {
                prop_assert!(pieces.is_empty(), "edge {:?} between back faces drawn", (a, b));
            }
        }
        // No diagonal is ever drawn.
        prop_assert!(spans.iter().all(|s| edges.contains(&[s.edge.0, s.edge.1])));
    }
}
