//! Exact closest points between segments and points.
//!
//! All queries share two habits that keep them accurate, and free of NaN, for finite input of
//! any size:
//!
//! - Coordinates are first scaled by a power of two so the largest is near 1. That is exact, and
//!   it keeps the squared and fourth-power terms below overflow and above underflow, so huge or
//!   tiny scenes never produce infinities that would turn into NaN.
//! - The arithmetic then runs relative to one endpoint, so rounding error follows the size of the
//!   segments and the gap between them, not the size of their coordinates.

use nalgebra::{Point3, Vector3};

use super::Segment;

/// The shortest distance between two shapes and a pair of points that realise it.
///
/// `distance` is the length of `on_second - on_first`, up to rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoints {
    /// The shortest distance between the two shapes; never negative.
    pub distance: f64,
    /// The point on the first shape closest to the second.
    pub on_first: Point3<f64>,
    /// The point on the second shape closest to the first.
    pub on_second: Point3<f64>,
}

impl ClosestPoints {
    /// Returns the same result with the roles of the two shapes exchanged.
    ///
    /// Lets a query written for one argument order answer for the other.
    #[must_use]
    pub const fn swapped(self) -> Self {
        Self {
            distance: self.distance,
            on_first: self.on_second,
            on_second: self.on_first,
        }
    }
}

/// Returns the closest points between segments `a` and `b`.
///
/// The method follows Ericson, *Real-Time Collision Detection* (2005), §5.1.9: the squared
/// distance between `a(s)` and `b(t)` is a convex quadratic in `(s, t)`, so its minimum over the
/// unit square is either the stationary point of the two infinite lines or lies on an edge of the
/// square. Where Ericson branches on which edge is active, this takes the smallest of all five
/// candidates (the four endpoint-to-segment distances, and the line-line solution clamped and
/// polished by one projection each way). Every candidate is a real pair of points, so beyond
/// rounding the result can never undershoot, and the edges cover the parallel case without any
/// tolerance.
///
/// The line-line solution divides by `|da × db|²` rather than by Ericson's
/// `(da·da)(db·db) − (da·db)²`. Both equal `|da|²|db|² sin²θ`, but the difference cancels to a
/// relative error of ~1e-16/θ², pure noise at θ = 1e-9 rad, while the cross product's error,
/// ~1e-16/θ, is no worse than rounding the endpoints themselves.
///
/// Robust for parallel, anti-parallel and collinear segments (the points returned are then one of
/// many valid pairs, but the distance is exact), crossing or touching segments, segments of zero
/// length and coordinates of any finite size. The distance is never NaN for finite input. For
/// nearly parallel segments the points are ill-conditioned along the axes (at 1e-9 rad, rounding
/// the input can slide them by hundreds of mm), but the distance is not.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::geometry::{Segment, distance_segment_segment};
///
/// let a = Segment::new(Point3::new(-10.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0));
/// let b = Segment::new(Point3::new(0.0, -10.0, 7.0), Point3::new(0.0, 10.0, 7.0));
/// let c = distance_segment_segment(&a, &b);
/// assert_eq!(c.distance, 7.0);
/// assert_eq!(c.on_first, Point3::new(0.0, 0.0, 0.0));
/// assert_eq!(c.on_second, Point3::new(0.0, 0.0, 7.0));
/// ```
#[must_use]
pub fn distance_segment_segment(a: &Segment, b: &Segment) -> ClosestPoints {
    let (s, t, gap) = closest_segment_segment(a, b);
    ClosestPoints {
        distance: gap.distance(),
        on_first: a.point_at(s),
        on_second: b.point_at(t),
    }
}

/// Returns the squared shortest distance between segments `a` and `b`.
///
/// Same maths as [`distance_segment_segment`] without the square root, for yes/no tests against
/// a squared threshold. Overflows to `+∞` only when the squared distance exceeds `f64::MAX`.
#[must_use]
pub fn distance_squared_segment_segment(a: &Segment, b: &Segment) -> f64 {
    closest_segment_segment(a, b).2.squared()
}

/// Returns the closest points between point `p` and segment `s`; `on_first` is `p` itself.
///
/// The projection of `p` onto the line is clamped to the segment, so a point beyond either end
/// is closest to that end. A zero-length segment acts as its single point.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::geometry::{Segment, distance_point_segment};
///
/// let s = Segment::new(Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0));
/// let c = distance_point_segment(&Point3::new(13.0, 4.0, 0.0), &s);
/// assert_eq!(c.distance, 5.0);
/// assert_eq!(c.on_second, s.end);
/// ```
#[must_use]
pub fn distance_point_segment(p: &Point3<f64>, s: &Segment) -> ClosestPoints {
    let (t, gap) = closest_point_segment(p, s);
    ClosestPoints {
        distance: gap.distance(),
        on_first: *p,
        on_second: s.point_at(t),
    }
}

/// Returns the squared shortest distance between point `p` and segment `s`.
///
/// Same maths as [`distance_point_segment`] without the square root.
#[must_use]
pub fn distance_squared_point_segment(p: &Point3<f64>, s: &Segment) -> f64 {
    closest_point_segment(p, s).1.squared()
}

/// Returns the distance between points `p` and `q`, with `p` and `q` as the closest points.
#[must_use]
pub fn distance_point_point(p: &Point3<f64>, q: &Point3<f64>) -> ClosestPoints {
    let scale = UnitScale::for_points(&[p, q]);
    let gap = scale.down(q) - scale.down(p);
    ClosestPoints {
        distance: scale.up_length(gap.norm()),
        on_first: *p,
        on_second: *q,
    }
}

/// A squared distance in the scaled units of one query, with the scale to undo.
#[derive(Clone, Copy)]
struct ScaledSquare {
    value: f64,
    scale: UnitScale,
}

impl ScaledSquare {
    fn distance(self) -> f64 {
        self.scale.up_length(self.value.sqrt())
    }

    fn squared(self) -> f64 {
        self.scale.up_area(self.value)
    }
}

/// Returns the parameters `(s, t)` of a closest pair on `a` and `b`, and its squared distance.
fn closest_segment_segment(a: &Segment, b: &Segment) -> (f64, f64, ScaledSquare) {
    let scale = UnitScale::for_points(&[&a.start, &a.end, &b.start, &b.end]);
    let origin = scale.down(&a.start);
    let a_end = scale.down(&a.end) - origin;
    let b_start = scale.down(&b.start) - origin;
    let b_end = scale.down(&b.end) - origin;
    let da = a_end;
    // Taken from b's own endpoints rather than `b_end - b_start`, which would round twice.
    let db = scale.down(&b.end) - scale.down(&b.start);
    let da_len2 = da.norm_squared();
    let db_len2 = db.norm_squared();

    let on_a = |s: f64| da * s;
    let on_b = |t: f64| lerp(&b_start, &b_end, t);
    let gap2 = |s: f64, t: f64| (on_b(t) - on_a(s)).norm_squared();
    let onto_a = |p: Vector3<f64>| clamped_projection(p.dot(&da), da_len2);
    let onto_b = |p: Vector3<f64>| clamped_projection((p - b_start).dot(&db), db_len2);

    let edges = [
        (0.0, onto_b(Vector3::zeros())),
        (1.0, onto_b(a_end)),
        (onto_a(b_start), 0.0),
        (onto_a(b_end), 1.0),
    ];
    let n = da.cross(&db);
    let n_len2 = n.norm_squared();
    // Parallel and zero-length cases have n = 0 and need no line solution: an edge holds a minimum.
    let line = (n_len2 > 0.0).then(|| {
        let s_line = clamp_unit(b_start.cross(&db).dot(&n) / n_len2);
        // One projection each way turns a slightly-off line solution (near-parallel axes make it
        // ill-conditioned along their common direction) into the best pair near it.
        let t = onto_b(on_a(s_line));
        (onto_a(on_b(t)), t)
    });

    let (mut best_s, mut best_t, mut best_d2) = (0.0, 0.0, f64::INFINITY);
    for (s, t) in edges.into_iter().chain(line) {
        let d2 = gap2(s, t);
        if d2 < best_d2 {
            (best_s, best_t, best_d2) = (s, t, d2);
        }
    }
    (
        best_s,
        best_t,
        ScaledSquare {
            value: best_d2,
            scale,
        },
    )
}

/// Returns the parameter `t` of the point on `seg` closest to `p`, and its squared distance.
fn closest_point_segment(p: &Point3<f64>, seg: &Segment) -> (f64, ScaledSquare) {
    let scale = UnitScale::for_points(&[p, &seg.start, &seg.end]);
    let origin = scale.down(&seg.start);
    let to_p = scale.down(p) - origin;
    let d = scale.down(&seg.end) - origin;
    let t = clamped_projection(to_p.dot(&d), d.norm_squared());
    let value = (to_p - d * t).norm_squared();
    (t, ScaledSquare { value, scale })
}

/// Interpolates between two vectors so that both ends are reproduced exactly.
fn lerp(from: &Vector3<f64>, to: &Vector3<f64>, t: f64) -> Vector3<f64> {
    from * (1.0 - t) + to * t
}

/// Returns `dot / len2` clamped to `[0, 1]`, or 0 for a zero-length segment.
fn clamped_projection(dot: f64, len2: f64) -> f64 {
    if len2 > 0.0 {
        clamp_unit(dot / len2)
    } else {
        0.0
    }
}

/// Clamps to `[0, 1]`, sending NaN to 0 so that no parameter can ever poison a result.
fn clamp_unit(x: f64) -> f64 {
    if x > 0.0 { x.min(1.0) } else { 0.0 }
}

/// A power of two that brings the largest coordinate of a query into `[1, 2)` (`[2, 4)` above 2^1023).
///
/// Multiplying by a power of two is exact, so the scaled query has the same answer in scaled
/// units, while its squares and fourth powers (in `|n|²`) stay far from overflow and underflow.
#[derive(Clone, Copy)]
struct UnitScale {
    down: f64,
    up: f64,
}

impl UnitScale {
    fn for_points(points: &[&Point3<f64>]) -> Self {
        let largest = points
            .iter()
            .flat_map(|p| p.iter())
            .fold(0.0_f64, |m, c| m.max(c.abs()));
        if !largest.is_normal() {
            // Zero, subnormal or non-finite: there is nothing to gain from scaling.
            return Self { down: 1.0, up: 1.0 };
        }
        // Reading the biased exponent field gives floor(log2(largest)) with no rounding risk.
        // Capping it keeps 2^-exponent a normal number, so both factors stay exact.
        let biased = ((largest.to_bits() >> 52) & 0x7ff).min(2045);
        Self {
            down: f64::from_bits((2046 - biased) << 52),
            up: f64::from_bits(biased << 52),
        }
    }

    fn down(self, p: &Point3<f64>) -> Vector3<f64> {
        p.coords * self.down
    }

    fn up_length(self, x: f64) -> f64 {
        x * self.up
    }

    fn up_area(self, x: f64) -> f64 {
        // Two steps, because `up * up` alone can overflow when the area itself would not.
        x * self.up * self.up
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_scale_brings_largest_coordinate_into_one_to_two() {
        for largest in [1e-300, 3e-5, 1.0, 1500.0, 1e4, 1e300, f64::MAX] {
            let p = Point3::new(0.5 * largest, -largest, 0.0);
            let scale = UnitScale::for_points(&[&p]);
            let scaled = scale.down(&p).amax();
            assert!((1.0..4.0).contains(&scaled), "{largest} -> {scaled}");
            assert_eq!(scale.up_length(scaled), largest);
        }
    }

    #[test]
    fn clamp_unit_sends_nan_to_zero() {
        assert_eq!(clamp_unit(f64::NAN), 0.0);
        assert_eq!(clamp_unit(f64::INFINITY), 1.0);
        assert_eq!(clamp_unit(f64::NEG_INFINITY), 0.0);
        assert_eq!(clamp_unit(0.25), 0.25);
    }
}
