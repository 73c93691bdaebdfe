//! Closest-point queries against hand-derived values, brute-force sampling and invariants.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use approx::assert_abs_diff_eq;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use workcell::kernel::geometry::*;

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
    Point3::new(x, y, z)
}

fn seg(start: [f64; 3], end: [f64; 3]) -> Segment {
    Segment::new(Point3::from(start), Point3::from(end))
}

fn reversed(s: &Segment) -> Segment {
    Segment::new(s.end, s.start)
}

/// Tolerance for "exact": a few hundred ulps of the PUMA-scale numbers involved.
const EXACT: f64 = 1e-9;

/// Asserts that `q` lies on `s`, to within `tol` of the segment.
fn assert_on_segment(q: &Point3<f64>, s: &Segment, tol: f64) {
    let d = s.end - s.start;
    let w = q - s.start;
    let len2 = d.norm_squared();
    if len2 == 0.0 {
        assert!(w.norm() <= tol, "{q} is not the point {}", s.start);
        return;
    }
    let len = len2.sqrt();
    let along = w.dot(&d) / len;
    let across = w.cross(&d).norm() / len;
    assert!(across <= tol, "{q} is {across} off the line of {s:?}");
    assert!(
        (-tol..=len + tol).contains(&along),
        "{q} is beyond the ends of {s:?} (at {along} of {len})"
    );
}

/// Checks the invariants every segment-segment result must satisfy.
fn assert_consistent(c: &ClosestPoints, a: &Segment, b: &Segment) {
    assert!(c.distance.is_finite() && c.distance >= 0.0, "{c:?}");
    assert_on_segment(&c.on_first, a, EXACT);
    assert_on_segment(&c.on_second, b, EXACT);
    assert_abs_diff_eq!(
        (c.on_second - c.on_first).norm(),
        c.distance,
        epsilon = EXACT * c.distance.max(1.0)
    );
}

fn check_segments(a: &Segment, b: &Segment, expected: f64) -> ClosestPoints {
    let c = distance_segment_segment(a, b);
    assert_abs_diff_eq!(c.distance, expected, epsilon = EXACT);
    assert_consistent(&c, a, b);
    assert_abs_diff_eq!(
        distance_squared_segment_segment(a, b),
        expected * expected,
        epsilon = EXACT * expected.max(1.0)
    );
    // The swapped query and the reversed segments must agree on the distance.
    for (x, y) in [(b, a), (&reversed(a), b), (a, &reversed(b))] {
        let other = distance_segment_segment(x, y);
        assert_abs_diff_eq!(other.distance, expected, epsilon = EXACT);
        assert_consistent(&other, x, y);
    }
    c
}

/// A unit vector perpendicular to the unit vector `dir`, taken towards `hint` where possible.
fn perpendicular(dir: &Vector3<f64>, hint: &Vector3<f64>) -> Vector3<f64> {
    [*hint, Vector3::x(), Vector3::y()]
        .iter()
        .find_map(|h| dir.cross(h).try_normalize(1e-6))
        .expect("x and y cannot both be parallel to a unit vector")
}

/// The segment of length `length` centred on `centre`, at angle `theta` from +x in the xy plane.
fn centred(centre: Point3<f64>, theta: f64, length: f64) -> Segment {
    let half = Vector3::new(theta.cos(), theta.sin(), 0.0) * (0.5 * length);
    Segment::new(centre - half, centre + half)
}

// ---------------------------------------------------------------------------------------------
// Segment basics
// ---------------------------------------------------------------------------------------------

#[test]
fn segment_length_and_point_at() {
    let s = seg([1.0, 2.0, 3.0], [3.0, 5.0, 9.0]);
    assert_eq!(s.length(), 7.0);
    assert_eq!(s.point_at(0.0), s.start);
    assert_eq!(s.point_at(1.0), s.end);
    assert_eq!(s.point_at(0.5), p(2.0, 3.5, 6.0));
    assert_eq!(s.point_at(2.0), p(5.0, 8.0, 15.0));

    // Both ends come back bit for bit, even where `start + (end - start)` would round.
    let s = seg([-1500.3, 1.3, 0.7], [0.7, 0.05, -0.3]);
    assert_eq!(s.point_at(0.0), s.start);
    assert_eq!(s.point_at(1.0), s.end);
}

#[test]
fn segment_transformed_moves_both_ends() {
    let s = seg([0.0, 0.0, -123.0], [0.0, 0.0, 473.0]);
    let pose = Isometry3::from_parts(
        Translation3::new(10.0, -750.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    let moved = s.transformed(&pose);
    assert_abs_diff_eq!(moved.start, p(10.0, -627.0, 0.0), epsilon = 1e-12);
    assert_abs_diff_eq!(moved.end, p(10.0, -1223.0, 0.0), epsilon = 1e-12);
    assert_abs_diff_eq!(moved.length(), 596.0, epsilon = 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Named degenerate cases, with values derived by hand
// ---------------------------------------------------------------------------------------------

#[test]
fn parallel_segments_offset_by_3_mm() {
    let a = seg([0.0, 0.0, 0.0], [100.0, 0.0, 0.0]);

    // b lies over the middle of a, 3 mm to the side.
    let b = seg([20.0, 3.0, 0.0], [80.0, 3.0, 0.0]);
    let c = check_segments(&a, &b, 3.0);
    assert_abs_diff_eq!(
        c.on_second - c.on_first,
        Vector3::new(0.0, 3.0, 0.0),
        epsilon = EXACT
    );
    assert!((20.0 - EXACT..=80.0 + EXACT).contains(&c.on_first.x));

    // b overlaps a only partly, 3 mm above it.
    let b = seg([50.0, 0.0, 3.0], [150.0, 0.0, 3.0]);
    let c = check_segments(&a, &b, 3.0);
    assert_abs_diff_eq!(
        c.on_second - c.on_first,
        Vector3::new(0.0, 0.0, 3.0),
        epsilon = EXACT
    );

    // Past the overlap the gap is the hypotenuse of 3 and 4: (100,0,0) to (104,3,0).
    let b = seg([104.0, 3.0, 0.0], [180.0, 3.0, 0.0]);
    let c = check_segments(&a, &b, 5.0);
    assert_eq!(c.on_first, a.end);
    assert_eq!(c.on_second, b.start);
}

#[test]
fn antiparallel_segments() {
    let a = seg([0.0, 0.0, 0.0], [100.0, 0.0, 0.0]);

    // Overlapping in x over [30, 100], 4 mm apart.
    let b = seg([150.0, 4.0, 0.0], [30.0, 4.0, 0.0]);
    let c = check_segments(&a, &b, 4.0);
    assert_abs_diff_eq!(
        c.on_second - c.on_first,
        Vector3::new(0.0, 4.0, 0.0),
        epsilon = EXACT
    );
    assert!((30.0 - EXACT..=100.0 + EXACT).contains(&c.on_first.x));

    // No overlap: a's end (100,0,0) and b's end (103,4,0) are 5 mm apart.
    let b = seg([200.0, 4.0, 0.0], [103.0, 4.0, 0.0]);
    let c = check_segments(&a, &b, 5.0);
    assert_eq!(c.on_first, a.end);
    assert_eq!(c.on_second, b.end);
}

#[test]
fn collinear_overlapping_segments_touch() {
    let a = seg([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let b = seg([5.0, 0.0, 0.0], [15.0, 0.0, 0.0]);
    let c = check_segments(&a, &b, 0.0);
    assert!((5.0 - EXACT..=10.0 + EXACT).contains(&c.on_first.x));

    // The same along the skew direction (1,2,2)/3: a covers 0..9 mm and b covers 4.5..18 mm.
    let a = seg([0.0, 0.0, 0.0], [3.0, 6.0, 6.0]);
    let b = seg([1.5, 3.0, 3.0], [6.0, 12.0, 12.0]);
    check_segments(&a, &b, 0.0);

    // One inside the other.
    let b = seg([1.0, 2.0, 2.0], [2.0, 4.0, 4.0]);
    check_segments(&a, &b, 0.0);
}

#[test]
fn collinear_disjoint_segments_gap() {
    let a = seg([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let b = seg([13.0, 0.0, 0.0], [20.0, 0.0, 0.0]);
    let c = check_segments(&a, &b, 3.0);
    assert_eq!(c.on_first, a.end);
    assert_eq!(c.on_second, b.start);

    // Along (1,2,2)/3: a covers 0..9 mm and b covers 12..21 mm, so the gap is 3 mm.
    let a = seg([0.0, 0.0, 0.0], [3.0, 6.0, 6.0]);
    let b = seg([7.0, 14.0, 14.0], [4.0, 8.0, 8.0]);
    let c = check_segments(&a, &b, 3.0);
    assert_eq!(c.on_first, a.end);
    assert_eq!(c.on_second, b.end);
}

#[test]
fn crossing_segments_at_right_angles_with_height() {
    let a = seg([-10.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let b = seg([0.0, -10.0, 7.0], [0.0, 10.0, 7.0]);
    let c = check_segments(&a, &b, 7.0);
    assert_abs_diff_eq!(c.on_first, p(0.0, 0.0, 0.0), epsilon = EXACT);
    assert_abs_diff_eq!(c.on_second, p(0.0, 0.0, 7.0), epsilon = EXACT);

    // Off-centre: b crosses over a at x = 1, a quarter of the way along each.
    let a = seg([0.0, 0.0, 0.0], [4.0, 0.0, 0.0]);
    let b = seg([1.0, -1.0, 2.0], [1.0, 3.0, 2.0]);
    let c = check_segments(&a, &b, 2.0);
    assert_abs_diff_eq!(c.on_first, p(1.0, 0.0, 0.0), epsilon = EXACT);
    assert_abs_diff_eq!(c.on_second, p(1.0, 0.0, 2.0), epsilon = EXACT);

    // With no height they intersect.
    let b = seg([1.0, -1.0, 0.0], [1.0, 3.0, 0.0]);
    let c = check_segments(&a, &b, 0.0);
    assert_abs_diff_eq!(c.on_first, p(1.0, 0.0, 0.0), epsilon = EXACT);
}

#[test]
fn touching_at_endpoints() {
    // Decimal coordinates, so that `start + (end - start) * 1.0` would miss `end` by an ulp.
    let a = seg([0.1, 0.2, 0.3], [0.7, 1.1, 1.3]);
    let b = seg([0.7, 1.1, 1.3], [-0.3, 2.9, 0.05]);
    let c = check_segments(&a, &b, 0.0);
    // A shared endpoint is reproduced bit for bit, so the distance is exactly zero.
    assert_eq!(c.distance, 0.0);
    assert_eq!(c.on_first, a.end);
    assert_eq!(c.on_second, b.start);
    for (x, y) in [
        (b, a),
        (a, reversed(&b)),
        (reversed(&a), b),
        (reversed(&b), reversed(&a)),
    ] {
        let c = distance_segment_segment(&x, &y);
        assert_eq!(c.distance, 0.0, "{x:?} {y:?}");
        assert_eq!(c.on_first, c.on_second);
    }

    // An endpoint of a resting on the middle of b (a T-junction).
    let a = seg([0.0, 0.0, 0.0], [0.0, 0.0, 5.0]);
    let b = seg([-3.0, 0.0, 5.0], [3.0, 0.0, 5.0]);
    let c = check_segments(&a, &b, 0.0);
    assert_eq!(c.on_first, p(0.0, 0.0, 5.0));
    assert_abs_diff_eq!(c.on_second, p(0.0, 0.0, 5.0), epsilon = EXACT);
}

#[test]
fn zero_length_first_segment() {
    let a = seg([5.0, 5.0, 5.0], [5.0, 5.0, 5.0]);
    let b = seg([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let c = check_segments(&a, &b, 50.0_f64.sqrt());
    assert_eq!(c.on_first, p(5.0, 5.0, 5.0));
    assert_abs_diff_eq!(c.on_second, p(5.0, 0.0, 0.0), epsilon = EXACT);
}

#[test]
fn zero_length_second_segment() {
    let a = seg([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let b = seg([13.0, 4.0, 0.0], [13.0, 4.0, 0.0]);
    let c = check_segments(&a, &b, 5.0);
    assert_eq!(c.on_first, p(10.0, 0.0, 0.0));
    assert_eq!(c.on_second, p(13.0, 4.0, 0.0));
}

#[test]
fn both_zero_length() {
    let a = seg([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]);
    let b = seg([4.0, 6.0, 3.0], [4.0, 6.0, 3.0]);
    let c = check_segments(&a, &b, 5.0);
    assert_eq!(c.on_first, a.start);
    assert_eq!(c.on_second, b.start);

    assert_eq!(distance_segment_segment(&a, &a).distance, 0.0);
}

#[test]
fn nearly_parallel_segments() {
    let theta = 1e-9;
    let a = seg([0.0, 0.0, 0.0], [700.0, 0.0, 0.0]);

    // b passes 2 mm over the middle of a, turned 1e-9 rad in the plane z = 2: the common
    // perpendicular is the z axis at x = 350. Ericson's determinant is pure noise here.
    let b = centred(p(350.0, 0.0, 2.0), theta, 700.0);
    check_segments(&a, &b, 2.0);

    // b starts 3 mm beside a and drifts away by 5e-7 mm over its length: b.start is closest.
    let start = p(100.0, 3.0, 0.0);
    let b = Segment::new(
        start,
        start + Vector3::new(theta.cos(), theta.sin(), 0.0) * 500.0,
    );
    let c = check_segments(&a, &b, 3.0);
    assert_abs_diff_eq!(c.on_second, start, epsilon = EXACT);

    // Nearly anti-parallel, crossing 2 mm apart.
    let b = centred(p(350.0, 0.0, 2.0), std::f64::consts::PI + theta, 700.0);
    check_segments(&a, &b, 2.0);

    // Crossing at the middle in the plane of a, turned so that no coordinate is zero. The
    // endpoints are 3.5e-7 mm from a, so only the line solution gives the exact zero.
    let pose = Isometry3::new(
        Vector3::new(-300.0, 120.0, 45.0),
        Vector3::new(0.3, -1.1, 0.7),
    );
    let b = centred(p(350.0, 0.0, 0.0), theta, 700.0);
    let c = check_segments(&a.transformed(&pose), &b.transformed(&pose), 0.0);
    assert_abs_diff_eq!(c.on_first, pose * p(350.0, 0.0, 0.0), epsilon = 1e-2);
    // With the same crossing lifted 2 mm off the plane of a, the points slide along the axes by
    // hundreds of mm for a rounding change of the input; only the distance is well defined.
    let b = centred(p(350.0, 0.0, 2.0), theta, 700.0);
    check_segments(&a.transformed(&pose), &b.transformed(&pose), 2.0);

    // Nearly parallel and far out: all coordinates near 1e4 mm.
    let shift = Vector3::new(1e4, -1e4, 1e4);
    let far_a = Segment::new(a.start + shift, a.end + shift);
    let b = centred(p(350.0, 0.0, 2.0) + shift, theta, 700.0);
    check_segments(&far_a, &b, 2.0);
}

#[test]
fn large_coordinates_keep_millimetre_gaps_exact() {
    let shift = Vector3::new(1e4, 1e4, -1e4);
    let a = seg([0.0, 0.0, 0.0], [100.0, 0.0, 0.0]);
    let b = seg([20.0, 3.0, 0.0], [80.0, 3.0, 0.0]);
    let far = |s: &Segment| Segment::new(s.start + shift, s.end + shift);
    check_segments(&far(&a), &far(&b), 3.0);

    let a = seg([-10.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
    let b = seg([0.0, -10.0, 7.0], [0.0, 10.0, 7.0]);
    check_segments(&far(&a), &far(&b), 7.0);
}

#[test]
fn extreme_coordinates_never_give_nan() {
    let big = f64::MAX / 2.0;
    let cases = [
        (
            seg([-big, 0.0, 0.0], [big, 0.0, 0.0]),
            seg([0.0, -big, 1e300], [0.0, big, 1e300]),
        ),
        (
            seg([-big, -big, -big], [big, big, big]),
            seg([big, -big, big], [-big, big, -big]),
        ),
        (
            seg([1e-300, 0.0, 0.0], [3e-300, 0.0, 0.0]),
            seg([0.0, 1e-300, 0.0], [0.0, 5e-300, 0.0]),
        ),
        (
            seg([5e-324, 0.0, 0.0], [0.0, 5e-324, 0.0]),
            seg([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ),
        (
            seg([0.0, 0.0, 0.0], [1e-170, 0.0, 0.0]),
            seg([big, 0.0, 0.0], [big, 1e-170, 0.0]),
        ),
    ];
    for (a, b) in cases {
        for c in [
            distance_segment_segment(&a, &b),
            distance_segment_segment(&b, &a),
        ] {
            assert!(!c.distance.is_nan(), "{a:?} {b:?} -> {c:?}");
            assert!(c.distance >= 0.0);
            assert!(!c.on_first.coords.iter().any(|x| x.is_nan()));
            assert!(!c.on_second.coords.iter().any(|x| x.is_nan()));
        }
        assert!(!distance_squared_segment_segment(&a, &b).is_nan());
        assert!(!distance_point_segment(&b.start, &a).distance.is_nan());
    }
    // Answers survive the scaling: a crossing 1e300 mm over a 1e308 mm axis.
    let (a, b) = &cases[0];
    assert_abs_diff_eq!(
        distance_segment_segment(a, b).distance,
        1e300,
        epsilon = 1e285
    );
    // And in the tiny scene, the gap between the x and y axes segments is 1e-300.
    let (a, b) = &cases[2];
    assert_abs_diff_eq!(
        distance_segment_segment(a, b).distance,
        2.0_f64.sqrt() * 1e-300,
        epsilon = 1e-310
    );
}

#[test]
fn point_beyond_segment_end_clamps_to_endpoint() {
    let s = seg([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);

    let q = p(13.0, 4.0, 0.0);
    let c = distance_point_segment(&q, &s);
    assert_eq!(c.distance, 5.0);
    assert_eq!(c.on_first, q);
    assert_eq!(c.on_second, s.end);
    assert_eq!(distance_squared_point_segment(&q, &s), 25.0);

    let q = p(-3.0, 0.0, -4.0);
    let c = distance_point_segment(&q, &s);
    assert_eq!(c.distance, 5.0);
    assert_eq!(c.on_second, s.start);

    // Beside the segment the foot of the perpendicular wins.
    let q = p(6.0, 0.0, 2.0);
    let c = distance_point_segment(&q, &s);
    assert_eq!(c.distance, 2.0);
    assert_eq!(c.on_second, p(6.0, 0.0, 0.0));

    // A zero-length segment is its point.
    let dot = seg([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]);
    let c = distance_point_segment(&p(1.0, 1.0, 3.0), &dot);
    assert_eq!(c.distance, 2.0);
    assert_eq!(c.on_second, dot.start);
}

#[test]
fn point_point_distance() {
    let c = distance_point_point(&p(1.0, 2.0, 3.0), &p(4.0, 6.0, 15.0));
    assert_eq!(c.distance, 13.0);
    assert_eq!(c.on_first, p(1.0, 2.0, 3.0));
    assert_eq!(c.on_second, p(4.0, 6.0, 15.0));
    let c = distance_point_point(&p(-f64::MAX, 0.0, 0.0), &p(f64::MAX, 0.0, 0.0));
    assert_eq!(c.distance, f64::INFINITY);
}

// ---------------------------------------------------------------------------------------------
// Capsule and sphere dispatch
// ---------------------------------------------------------------------------------------------

fn forearm() -> Capsule {
    Capsule::new(seg([0.0, 0.0, -123.0], [0.0, 0.0, 473.0]), 134.87)
}

#[test]
fn capsule_capsule_dispatch_uses_axis_distance() {
    let a = Volume::Capsule(forearm());
    // A second forearm lying along x, 200 mm above the first one's top end.
    let b = Volume::Capsule(Capsule::new(
        seg([-300.0, 0.0, 673.0], [300.0, 0.0, 673.0]),
        50.0,
    ));
    let c = axis_distance(&a, &b);
    assert_abs_diff_eq!(c.distance, 200.0, epsilon = EXACT);
    assert_eq!(c.on_first, p(0.0, 0.0, 473.0));
    assert_abs_diff_eq!(c.on_second, p(0.0, 0.0, 673.0), epsilon = EXACT);
    // The radii are the caller's business, not part of the distance.
    assert_abs_diff_eq!(a.radius() + b.radius(), 184.87, epsilon = 1e-12);
}

#[test]
fn capsule_sphere_dispatch_keeps_argument_order() {
    let capsule = Volume::Capsule(forearm());
    let sphere = Volume::Sphere(Sphere::new(p(300.0, 400.0, 100.0), 58.0));

    let c = axis_distance(&capsule, &sphere);
    assert_abs_diff_eq!(c.distance, 500.0, epsilon = EXACT);
    assert_abs_diff_eq!(c.on_first, p(0.0, 0.0, 100.0), epsilon = EXACT);
    assert_eq!(c.on_second, p(300.0, 400.0, 100.0));

    let c = axis_distance(&sphere, &capsule);
    assert_abs_diff_eq!(c.distance, 500.0, epsilon = EXACT);
    assert_eq!(c.on_first, p(300.0, 400.0, 100.0));
    assert_abs_diff_eq!(c.on_second, p(0.0, 0.0, 100.0), epsilon = EXACT);

    // Beyond the axis end the distance is to the end point, as for a capsule's rounded cap.
    let above = Volume::Sphere(Sphere::new(p(0.0, 30.0, 513.0), 58.0));
    let c = axis_distance(&capsule, &above);
    assert_abs_diff_eq!(c.distance, 50.0, epsilon = EXACT);
    assert_eq!(c.on_first, p(0.0, 0.0, 473.0));
}

#[test]
fn sphere_sphere_dispatch_uses_centre_distance() {
    let a = Volume::Sphere(Sphere::new(p(0.0, -750.0, 58.0), 58.0));
    let b = Volume::Sphere(Sphere::new(p(0.0, 750.0, 58.0), 58.0));
    let c = axis_distance(&a, &b);
    assert_eq!(c.distance, 1500.0);
    assert_eq!(c.on_first, p(0.0, -750.0, 58.0));
    assert_eq!(c.on_second, p(0.0, 750.0, 58.0));
}

#[test]
fn volume_radius_and_transformed() {
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 750.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI),
    );
    let capsule = Volume::from(forearm());
    let sphere = Volume::from(Sphere::new(p(0.0, 0.0, 58.0), 58.0));
    assert_eq!(capsule.radius(), 134.87);
    assert_eq!(sphere.radius(), 58.0);

    let Volume::Capsule(moved) = capsule.transformed(&pose) else {
        panic!("a capsule must stay a capsule");
    };
    assert_eq!(moved.radius, 134.87);
    assert_abs_diff_eq!(moved.axis.start, p(0.0, 750.0, -123.0), epsilon = 1e-12);
    assert_abs_diff_eq!(moved.axis.end, p(0.0, 750.0, 473.0), epsilon = 1e-12);

    let Volume::Sphere(moved) = sphere.transformed(&pose) else {
        panic!("a sphere must stay a sphere");
    };
    assert_eq!(moved.radius, 58.0);
    assert_abs_diff_eq!(moved.centre, p(0.0, 750.0, 58.0), epsilon = 1e-12);
}

#[test]
fn swapped_exchanges_the_points() {
    let c = ClosestPoints {
        distance: 1.0,
        on_first: p(0.0, 0.0, 0.0),
        on_second: p(1.0, 0.0, 0.0),
    };
    let s = c.swapped();
    assert_eq!(
        (s.distance, s.on_first, s.on_second),
        (1.0, c.on_second, c.on_first)
    );
}

// ---------------------------------------------------------------------------------------------
// Brute force
// ---------------------------------------------------------------------------------------------

/// A small deterministic generator (`SplitMix64`), so the brute-force cases are the same every run.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    fn point(&mut self) -> Point3<f64> {
        p(
            self.uniform(-1500.0, 1500.0),
            self.uniform(-1500.0, 1500.0),
            self.uniform(-1500.0, 1500.0),
        )
    }

    fn unit_vector(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let n = v.norm();
            if (0.1..=1.0).contains(&n) {
                return v / n;
            }
        }
    }

    fn coin(&mut self) -> bool {
        self.next_u64() & 1 == 0
    }

    /// A segment anywhere in the cell, with a length in `[shortest, longest)` mm.
    fn segment(&mut self, shortest: f64, longest: f64) -> Segment {
        let start = self.point();
        Segment::new(
            start,
            start + self.unit_vector() * self.uniform(shortest, longest),
        )
    }

    fn zero_length_segment(&mut self) -> Segment {
        let q = self.point();
        Segment::new(q, q)
    }

    /// A segment turned by `angle` from the direction of `a` (or its reverse), near `a`.
    fn near_parallel_to(&mut self, a: &Segment, angle: f64) -> Segment {
        let d = (a.end - a.start).normalize();
        let side = perpendicular(&d, &self.unit_vector());
        let sign = if self.coin() { 1.0 } else { -1.0 };
        let dir = (d * angle.cos() + side * angle.sin()) * sign;
        // Starts anywhere from before a's start to past its end, up to 20 mm off its line.
        let offset = if self.coin() {
            0.0
        } else {
            self.uniform(0.0, 20.0)
        };
        let start = a.point_at(self.uniform(-0.5, 1.5)) + self.unit_vector() * offset;
        Segment::new(start, start + dir * self.uniform(1.0, 700.0))
    }

    /// A pair of segments from one of the families the closed form must get right.
    fn pair(&mut self, family: u64) -> (Segment, Segment) {
        match family % 6 {
            0 | 1 => (self.segment(0.0, 700.0), self.segment(0.0, 700.0)),
            2 => {
                let a = self.segment(50.0, 700.0);
                let angle = 10f64.powf(self.uniform(-12.0, -3.0));
                (a, self.near_parallel_to(&a, angle))
            }
            3 => {
                // Exactly parallel or anti-parallel (collinear when the offset is zero), or 1e-9 rad.
                let a = self.segment(50.0, 700.0);
                let angle = if self.coin() { 0.0 } else { 1e-9 };
                (a, self.near_parallel_to(&a, angle))
            }
            4 => match self.next_u64() % 3 {
                0 => (self.zero_length_segment(), self.segment(0.0, 700.0)),
                1 => (self.segment(0.0, 700.0), self.zero_length_segment()),
                _ => (self.zero_length_segment(), self.zero_length_segment()),
            },
            _ => {
                // b crosses a at a random angle, through a point of a.
                let a = self.segment(0.0, 700.0);
                let through = a.point_at(self.uniform(0.0, 1.0));
                let dir = self.unit_vector();
                let b = Segment::new(
                    through - dir * self.uniform(0.0, 350.0),
                    through + dir * self.uniform(0.0, 350.0),
                );
                (a, b)
            }
        }
    }
}

/// Plain-array copy of a segment, so the sampling loops stay fast in debug builds.
#[derive(Clone, Copy)]
struct RawSegment {
    start: [f64; 3],
    end: [f64; 3],
}

impl RawSegment {
    fn of(s: &Segment) -> Self {
        Self {
            start: [s.start.x, s.start.y, s.start.z],
            end: [s.end.x, s.end.y, s.end.z],
        }
    }

    fn at(&self, t: f64) -> [f64; 3] {
        let (u, [x0, y0, z0], [x1, y1, z1]) = (1.0 - t, self.start, self.end);
        [x0 * u + x1 * t, y0 * u + y1 * t, z0 * u + z1 * t]
    }

    fn length(&self) -> f64 {
        (0..3)
            .map(|i| (self.end[i] - self.start[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

fn sampled_distance(a: &RawSegment, b: &RawSegment, s: f64, t: f64) -> f64 {
    let ([x0, y0, z0], [x1, y1, z1]) = (a.at(s), b.at(t));
    let (dx, dy, dz) = (x1 - x0, y1 - y0, z1 - z0);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

/// Minimum of a convex `f` on `[0, 1]` by repeated zooming: for a convex function the true
/// minimum lies within one grid step of the best sample, so zooming there never loses it.
fn zoom_minimum(f: impl Fn(f64) -> f64) -> f64 {
    const SAMPLES: usize = 9;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut best = f64::INFINITY;
    // 0.25^16 of the unit interval is ~2e-10, well under a micrometre on a 700 mm segment.
    for _ in 0..16 {
        let step = (hi - lo) / (SAMPLES - 1) as f64;
        let (mut level_best, mut level_x) = (f64::INFINITY, lo);
        for i in 0..SAMPLES {
            let x = if i + 1 == SAMPLES {
                hi
            } else {
                lo + step * i as f64
            };
            let v = f(x);
            if v < level_best {
                level_best = v;
                level_x = x;
            }
        }
        best = best.min(level_best);
        lo = (level_x - step).max(0.0);
        hi = (level_x + step).min(1.0);
    }
    best
}

/// Brute force over both segments: a dense grid, then a refinement.
///
/// Returns the grid minimum with its guaranteed resolution, and the refined minimum. The
/// refinement relies on `s -> min_t |a(s) - b(t)|` being convex (a partial minimum of a convex
/// function), so nested one-dimensional zooms find the global minimum without any closed form.
fn brute_force(a: &Segment, b: &Segment) -> (f64, f64, f64) {
    const GRID: usize = 64;
    let (ra, rb) = (RawSegment::of(a), RawSegment::of(b));
    let param = |i: usize| i as f64 / (GRID - 1) as f64;
    let mut grid = f64::INFINITY;
    for i in 0..GRID {
        for j in 0..GRID {
            grid = grid.min(sampled_distance(&ra, &rb, param(i), param(j)));
        }
    }
    // Every point of either segment is within half a grid step of a sample.
    let resolution = (ra.length() + rb.length()) / (2.0 * (GRID - 1) as f64);
    let refined = zoom_minimum(|s| zoom_minimum(|t| sampled_distance(&ra, &rb, s, t)));
    (grid, resolution, refined)
}

#[test]
fn brute_force_sampling_agrees_with_closed_form() {
    let mut rng = SplitMix(0x5eed_0fa1_15e9);
    for case in 0..600 {
        let (a, b) = rng.pair(case);
        let closed = distance_segment_segment(&a, &b);
        let (grid, resolution, refined) = brute_force(&a, &b);
        let context =
            format!("case {case}: {a:?} {b:?} closed {closed:?} grid {grid} refined {refined}");
        // No sample can beat the true minimum, and the grid is within its resolution of it.
        assert!(closed.distance <= grid + EXACT, "{context}");
        assert!(closed.distance >= grid - resolution - EXACT, "{context}");
        // The refinement pins the minimum down far below the grid resolution.
        assert!(closed.distance <= refined + EXACT, "{context}");
        assert!(refined - closed.distance <= 1e-6, "{context}");
        assert_consistent(&closed, &a, &b);
    }
}

// ---------------------------------------------------------------------------------------------
// Properties
// ---------------------------------------------------------------------------------------------

fn coordinate() -> impl Strategy<Value = f64> {
    -1500.0..1500.0_f64
}

fn point() -> impl Strategy<Value = Point3<f64>> {
    (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| p(x, y, z))
}

fn offset(max: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-max..max, -max..max, -max..max).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A PUMA-scale segment: anywhere within ±1500 mm, up to about 700 mm long, sometimes a point.
fn segment() -> impl Strategy<Value = Segment> {
    prop_oneof![
        4 => (point(), offset(400.0)).prop_map(|(start, d)| Segment::new(start, start + d)),
        1 => point().prop_map(|q| Segment::new(q, q)),
    ]
}

/// Pairs of segments, including near-parallel, parallel and collinear families.
fn segment_pair() -> impl Strategy<Value = (Segment, Segment)> {
    let near_parallel = (
        point(),
        offset(400.0),
        -12.0..-2.0_f64,
        any::<bool>(),
        -0.5..1.5_f64,
        offset(10.0),
        0.0..700.0_f64,
    )
        .prop_filter_map(
            "a needs a direction",
            |(start, d, log_angle, flip, at, off, len)| {
                let a = Segment::new(start, start + d);
                let dir = d.try_normalize(1e-6)?;
                let side = perpendicular(&dir, &off);
                let angle = 10f64.powf(log_angle);
                let b_dir =
                    (dir * angle.cos() + side * angle.sin()) * if flip { -len } else { len };
                let b_start = a.point_at(at) + off;
                Some((a, Segment::new(b_start, b_start + b_dir)))
            },
        );
    let parallel = (
        point(),
        offset(400.0),
        -0.5..1.5_f64,
        offset(10.0),
        -1.5..1.5_f64,
        any::<bool>(),
    )
        .prop_map(|(start, d, at, off, len, collinear)| {
            let a = Segment::new(start, start + d);
            let b_start = a.point_at(at) + if collinear { Vector3::zeros() } else { off };
            (a, Segment::new(b_start, b_start + d * len))
        });
    prop_oneof![
        3 => (segment(), segment()),
        1 => near_parallel,
        1 => parallel,
    ]
}

fn rigid_motion() -> impl Strategy<Value = Isometry3<f64>> {
    (
        offset(1500.0),
        offset(1.0),
        -std::f64::consts::PI..std::f64::consts::PI,
    )
        .prop_map(|(translation, axis, angle)| {
            let axis = axis.try_normalize(1e-3).unwrap_or_else(Vector3::z);
            Isometry3::new(translation, axis * angle)
        })
}

fn volume() -> impl Strategy<Value = Volume> {
    prop_oneof![
        (segment(), 0.0..200.0_f64).prop_map(|(axis, r)| Volume::from(Capsule::new(axis, r))),
        (point(), 0.0..200.0_f64).prop_map(|(centre, r)| Volume::from(Sphere::new(centre, r))),
    ]
}

/// The core of a volume as a segment: its axis, or its centre as a zero-length segment.
fn core(v: &Volume) -> Segment {
    match v {
        Volume::Capsule(c) => c.axis,
        Volume::Sphere(s) => Segment::new(s.centre, s.centre),
    }
}

/// Absolute tolerance that grows with the distance, for relative comparisons of lengths.
fn tol(d: f64) -> f64 {
    EXACT * d.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn distance_is_symmetric((a, b) in segment_pair()) {
        let d = distance_segment_segment(&a, &b).distance;
        for (x, y) in [(b, a), (reversed(&a), b), (a, reversed(&b)), (reversed(&b), reversed(&a))] {
            let other = distance_segment_segment(&x, &y).distance;
            prop_assert!((other - d).abs() <= tol(d), "{d} vs {other}");
        }
    }

    #[test]
    fn distance_is_non_negative_and_finite((a, b) in segment_pair()) {
        let d = distance_segment_segment(&a, &b).distance;
        prop_assert!(d.is_finite() && d >= 0.0);
        prop_assert!(distance_squared_segment_segment(&a, &b) >= 0.0);
    }

    #[test]
    fn distance_is_invariant_under_rigid_motion((a, b) in segment_pair(), pose in rigid_motion()) {
        let d = distance_segment_segment(&a, &b).distance;
        let moved = distance_segment_segment(&a.transformed(&pose), &b.transformed(&pose));
        prop_assert!((moved.distance - d).abs() <= tol(d), "{d} vs {}", moved.distance);
        assert_consistent(&moved, &a.transformed(&pose), &b.transformed(&pose));
    }

    #[test]
    fn points_lie_on_their_segments_at_the_reported_distance((a, b) in segment_pair()) {
        let c = distance_segment_segment(&a, &b);
        assert_consistent(&c, &a, &b);
    }

    #[test]
    fn squared_variant_is_the_square((a, b) in segment_pair(), q in point()) {
        let d = distance_segment_segment(&a, &b).distance;
        let d2 = distance_squared_segment_segment(&a, &b);
        prop_assert!((d2 - d * d).abs() <= tol(d * d), "{d2} vs {}", d * d);
        let d = distance_point_segment(&q, &a).distance;
        let d2 = distance_squared_point_segment(&q, &a);
        prop_assert!((d2 - d * d).abs() <= tol(d * d), "{d2} vs {}", d * d);
    }

    #[test]
    fn no_sampled_pair_is_closer((a, b) in segment_pair(), s in 0.0..=1.0_f64, t in 0.0..=1.0_f64) {
        let d = distance_segment_segment(&a, &b).distance;
        let ends = [0.0, 0.25, 0.5, 0.75, 1.0, s, t];
        for &u in &ends {
            for &v in &ends {
                let sampled = (a.point_at(u) - b.point_at(v)).norm();
                prop_assert!(d <= sampled + EXACT, "{d} > {sampled} at ({u}, {v})");
            }
        }
    }

    #[test]
    fn point_segment_matches_zero_length_segment(q in point(), s in segment()) {
        let c = distance_point_segment(&q, &s);
        prop_assert_eq!(c.on_first, q);
        assert_on_segment(&c.on_second, &s, EXACT);
        let as_segment = distance_segment_segment(&Segment::new(q, q), &s);
        prop_assert!((as_segment.distance - c.distance).abs() <= tol(c.distance));
        for u in [0.0, 0.1, 0.5, 0.9, 1.0] {
            prop_assert!(c.distance <= (q - s.point_at(u)).norm() + EXACT);
        }
    }

    #[test]
    fn axis_distance_is_the_core_distance_in_either_order(
        a in volume(),
        b in volume(),
        pose in rigid_motion(),
    ) {
        let c = axis_distance(&a, &b);
        // on_first must lie on a's core and on_second on b's, whatever the kinds.
        assert_consistent(&c, &core(&a), &core(&b));
        let as_segments = distance_segment_segment(&core(&a), &core(&b)).distance;
        prop_assert!((as_segments - c.distance).abs() <= tol(c.distance));
        let back = axis_distance(&b, &a);
        assert_consistent(&back, &core(&b), &core(&a));
        prop_assert!((back.distance - c.distance).abs() <= tol(c.distance));
        let moved = axis_distance(&a.transformed(&pose), &b.transformed(&pose));
        prop_assert!((moved.distance - c.distance).abs() <= tol(c.distance));
        prop_assert_eq!(a.transformed(&pose).radius(), a.radius());
    }
}
