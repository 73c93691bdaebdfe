//! Exact closest points between segments and points.
//!
//! All queries share two habits that keep them accurate, and free of NaN, for finite input of
//! any size:
//!
//! - Coordinates are first scaled by a power of two so the largest is near 1. That is exact, and
//!   it keeps the squared and fourth-power terms below overflow and above underflow, so huge or
//!   tiny scenes never produce infinities that would turn into NaN. Between 2^-100 and 2^100
//!   (every real scene) no term can overflow or underflow and a power-of-two scaling changes no
//!   rounding, so there the scaling is skipped: same result, bit for bit, for less work.
//! - The arithmetic then runs relative to one endpoint, so rounding error follows the size of the
//!   segments and the gap between them, not the size of their coordinates.

use nalgebra::{Point3, Vector3};
use wide::f64x2;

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
/// Two paths share the four edges (computed two to an SSE2 vector, so their four divisions are
/// two `divpd` that wait for nothing):
///
/// - Segments clearly not parallel (`sin²θ > 1e-4`) take the stationary point from Ericson's
///   closed form, `(da·da)(db·db) − (da·db)²` and friends, which cancels to a relative error of
///   ~1e-16/sin²θ ≤ 1e-12 here; it only slides the candidate along the valley of the distance,
///   which moves the distance to second order. No division on this path waits for another,
///   which is what makes it fast: the query is bound by the latency of its longest chain.
/// - Nearly parallel and zero-length segments divide by `|da × db|²` instead, whose error,
///   ~1e-16/θ, is no worse than rounding the endpoints themselves (the difference form is pure
///   noise at θ = 1e-9 rad), and polish the solution by one projection each way.
///
/// Robust for parallel, anti-parallel and collinear segments (the points returned are then one of
/// many valid pairs, but the distance is exact), crossing or touching segments, segments of zero
/// length and coordinates of any finite size. The distance is never NaN for finite input. For
/// nearly parallel segments the points are ill-conditioned along the axes (at 1e-9 rad, rounding
/// the input can slide them by hundreds of mm), but the distance is not.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::kernel::geometry::{Segment, distance_segment_segment};
///
/// let a = Segment::new(Point3::new(-10.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0));
/// let b = Segment::new(Point3::new(0.0, -10.0, 7.0), Point3::new(0.0, 10.0, 7.0));
/// let c = distance_segment_segment(&a, &b);
/// assert_eq!(c.distance, 7.0);
/// assert_eq!(c.on_first, Point3::new(0.0, 0.0, 0.0));
/// assert_eq!(c.on_second, Point3::new(0.0, 0.0, 7.0));
/// ```
#[must_use]
#[inline]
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
#[inline]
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
/// use workcell::kernel::geometry::{Segment, distance_point_segment};
///
/// let s = Segment::new(Point3::new(0.0, 0.0, 0.0), Point3::new(10.0, 0.0, 0.0));
/// let c = distance_point_segment(&Point3::new(13.0, 4.0, 0.0), &s);
/// assert_eq!(c.distance, 5.0);
/// assert_eq!(c.on_second, s.end);
/// ```
#[must_use]
#[inline]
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
#[inline]
pub fn distance_squared_point_segment(p: &Point3<f64>, s: &Segment) -> f64 {
    closest_point_segment(p, s).1.squared()
}

/// Returns the distance between points `p` and `q`, with `p` and `q` as the closest points.
#[must_use]
#[inline]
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

/// Three coordinates; the kernels below work on plain arrays so that every step inlines into
/// straight-line code with no call in the way.
type V3 = [f64; 3];

#[inline(always)]
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn mul(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `(a.x·b.x + a.y·b.y) + a.z·b.z`, the order nalgebra's `dot` uses.
#[inline(always)]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `from·(1 − t) + to·t`, exact at both ends.
#[inline(always)]
fn lerp3(from: V3, to: V3, t: f64) -> V3 {
    let u = 1.0 - t;
    [
        from[0] * u + to[0] * t,
        from[1] * u + to[1] * t,
        from[2] * u + to[2] * t,
    ]
}

/// The largest absolute coordinate of `points`.
#[inline(always)]
fn largest<const N: usize>(points: [V3; N]) -> f64 {
    // `if x > m` compiles to a bare `maxsd`; `f64::max` adds NaN handling that this does not
    // need (a NaN coordinate is skipped here and poisons the result anyway).
    let mut m = 0.0_f64;
    for p in points {
        for x in p {
            let x = x.abs();
            m = if x > m { x } else { m };
        }
    }
    m
}

/// Whether a query whose largest coordinate is `largest` can skip the scaling: between 2^-100
/// and 2^100 no square or fourth power can overflow or lose precision to underflow, and scaling
/// by a power of two changes no rounding, so the result is the same bit for bit.
#[inline(always)]
fn unscaled_is_exact(largest: f64) -> bool {
    (f64::from_bits(0x39B0_0000_0000_0000)..=f64::from_bits(0x4630_0000_0000_0000))
        .contains(&largest)
}

/// Segments at least this far from parallel (`sin²θ` of the angle between them) take the fast
/// path of [`closest_core`]; the rest, and zero-length ones, take [`closest_robust`].
const WELL_CONDITIONED_SIN2: f64 = 1e-4;

/// The closest pair of `a0→a1` and `b0→b1` (coordinates already scaled), as
/// `(s, t, squared distance)`: the five candidates of [`distance_segment_segment`], the line
/// solution from Ericson's closed form where that is well conditioned (see there).
#[inline(always)]
fn closest_core(a0: V3, a1: V3, b0: V3, b1: V3) -> (f64, f64, f64) {
    let da = sub(a1, a0);
    let b_start = sub(b0, a0);
    let b_end = sub(b1, a0);
    let db = sub(b1, b0);
    let da_len2 = dot(da, da);
    let db_len2 = dot(db, db);
    let ab = dot(da, db);
    // |da × db|² by Lagrange's identity. It cancels to a relative error of about ε/sin²θ, at
    // most 1e-12 here, where the cross product would cost a longer chain of operations.
    let n_len2 = da_len2 * db_len2 - ab * ab;
    // Written so that NaN (which only absurd input makes) also takes the robust path.
    let well_conditioned = n_len2 > WELL_CONDITIONED_SIN2 * da_len2 * db_len2;
    if !well_conditioned {
        return closest_robust(a0, a1, b0, b1);
    }
    let c = dot(b_start, da);
    let f = dot(b_start, db);
    let edges = Edges::new::<false>(b_start, b_end, da, db, da_len2, db_len2);
    // The stationary point of the two lines (Ericson §5.1.9), clamped: the minimum whenever it
    // lies inside. Its error, about ε·|b_start|/(|da|·sin²θ), only slides the candidate along
    // the valley of the distance, which changes the distance to second order. Both parameters
    // in one `divpd`, independent of the edges' divisions.
    let line = f64x2::new([c * db_len2 - f * ab, c * ab - f * da_len2]);
    let [s, t] = clamp2(line / f64x2::splat(n_len2)).to_array();
    let [d, _] = edges.gap2(f64x2::splat(s), f64x2::splat(t));
    edges.best_with((s, t, d))
}

/// The four edges of the parameter square (each endpoint against the other segment), two to
/// a vector: s = 0 and s = 1, then t = 0 and t = 1. Each lane runs exactly the scalar
/// operations, in the same order, so a vector does two candidates for the price of one and
/// the four divisions take two `divpd`.
struct Edges {
    b_start: V3,
    b_end: V3,
    da: V3,
    /// `t` of the edges s = 0 and s = 1.
    t01: f64x2,
    /// `s` of the edges t = 0 and t = 1.
    s23: f64x2,
    /// Squared distances of the four edges.
    d: [f64; 4],
}

impl Edges {
    /// `MAYBE_ZERO`: whether a segment can have zero length (the robust path); the fast path
    /// knows it cannot and skips the test.
    #[inline(always)]
    fn new<const MAYBE_ZERO: bool>(
        b_start: V3,
        b_end: V3,
        da: V3,
        db: V3,
        da_len2: f64,
        db_len2: f64,
    ) -> Self {
        let [bx, by, bz] = b_start;
        let [ex, ey, ez] = b_end;
        let [ax, ay, az] = da;
        // s = 0, 1: the point a0 (the origin) or a1 (= da) projected onto b.
        let to_b = [
            f64x2::new([0.0 - bx, ax - bx]),
            f64x2::new([0.0 - by, ay - by]),
            f64x2::new([0.0 - bz, az - bz]),
        ];
        // A zero-length segment projects to its start (the parameter 0).
        let t01 = if !MAYBE_ZERO || db_len2 > 0.0 {
            clamp2(dot2(to_b, db) / f64x2::splat(db_len2))
        } else {
            f64x2::ZERO
        };
        // t = 0, 1: b's endpoints projected onto a.
        let ends = [
            f64x2::new([bx, ex]),
            f64x2::new([by, ey]),
            f64x2::new([bz, ez]),
        ];
        let s23 = if !MAYBE_ZERO || da_len2 > 0.0 {
            clamp2(dot2(ends, da) / f64x2::splat(da_len2))
        } else {
            f64x2::ZERO
        };
        let mut edges = Self {
            b_start,
            b_end,
            da,
            t01,
            s23,
            d: [0.0; 4],
        };
        let [d0, d1] = edges.gap2(f64x2::new([0.0, 1.0]), t01);
        let [d2, d3] = edges.gap2(s23, f64x2::new([0.0, 1.0]));
        edges.d = [d0, d1, d2, d3];
        edges
    }

    /// `|lerp(b_start, b_end, t) − da·s|²` lane by lane.
    #[inline(always)]
    fn gap2(&self, s: f64x2, t: f64x2) -> [f64; 2] {
        let u = f64x2::ONE - t;
        let [bx, by, bz] = self.b_start;
        let [ex, ey, ez] = self.b_end;
        let [ax, ay, az] = self.da;
        let gx = f64x2::splat(bx) * u + f64x2::splat(ex) * t - f64x2::splat(ax) * s;
        let gy = f64x2::splat(by) * u + f64x2::splat(ey) * t - f64x2::splat(ay) * s;
        let gz = f64x2::splat(bz) * u + f64x2::splat(ez) * t - f64x2::splat(az) * s;
        (gx * gx + gy * gy + gz * gz).to_array()
    }

    /// The first smallest of the four edges and `other` (in that order).
    #[inline(always)]
    fn best_with(&self, other: (f64, f64, f64)) -> (f64, f64, f64) {
        let [t0, t1] = self.t01.to_array();
        let [s2, s3] = self.s23.to_array();
        let [d0, d1, d2, d3] = self.d;
        let mut best = (0.0, t0, d0);
        for c in [(1.0, t1, d1), (s2, 0.0, d2), (s3, 1.0, d3), other] {
            if c.2 < best.2 {
                best = c;
            }
        }
        best
    }
}

/// `dot(v, w)` lane by lane, for two vectors `v` held as x, y and z lanes.
#[inline(always)]
fn dot2(v: [f64x2; 3], w: V3) -> f64x2 {
    v[0] * f64x2::splat(w[0]) + v[1] * f64x2::splat(w[1]) + v[2] * f64x2::splat(w[2])
}

/// [`clamp_unit`] lane by lane: `maxpd` then `minpd`, whose NaN rules send NaN to 0 as well.
#[inline(always)]
fn clamp2(x: f64x2) -> f64x2 {
    x.fast_max(f64x2::ZERO).fast_min(f64x2::ONE)
}

/// [`closest_core`] for nearly parallel and zero-length segments: the line solution through
/// the cross product, polished by one projection each way. Out of line, since it is rare.
#[inline(never)]
fn closest_robust(a0: V3, a1: V3, b0: V3, b1: V3) -> (f64, f64, f64) {
    let a_end = sub(a1, a0);
    let b_start = sub(b0, a0);
    let b_end = sub(b1, a0);
    let da = a_end;
    // Taken from b's own endpoints rather than `b_end - b_start`, which would round twice.
    let db = sub(b1, b0);
    let da_len2 = dot(da, da);
    let db_len2 = dot(db, db);

    let onto_a = |p: V3| clamped_projection(dot(p, da), da_len2);
    let onto_b = |p: V3| clamped_projection(dot(sub(p, b_start), db), db_len2);
    let edges = Edges::new::<true>(b_start, b_end, da, db, da_len2, db_len2);
    let n = cross(da, db);
    let n_len2 = dot(n, n);
    // Parallel and zero-length cases have n = 0 and need no line solution: an edge holds a minimum.
    let crossing = n_len2 > 0.0;
    if !crossing {
        return edges.best_with((0.0, 0.0, f64::INFINITY));
    }
    let s_line = clamp_unit(dot(cross(b_start, db), n) / n_len2);
    // One projection each way turns a slightly-off line solution (near-parallel axes make it
    // ill-conditioned along their common direction) into the best pair near it.
    let t = onto_b(mul(da, s_line));
    let s = onto_a(lerp3(b_start, b_end, t));
    let [d, _] = edges.gap2(f64x2::splat(s), f64x2::splat(t));
    edges.best_with((s, t, d))
}

/// Returns the parameters `(s, t)` of a closest pair on `a` and `b`, and its squared distance.
#[inline]
fn closest_segment_segment(a: &Segment, b: &Segment) -> (f64, f64, ScaledSquare) {
    let points = [a.start, a.end, b.start, b.end].map(|p| [p.x, p.y, p.z]);
    let [a0, a1, b0, b1] = points;
    let big = largest(points);
    if unscaled_is_exact(big) {
        let (s, t, value) = closest_core(a0, a1, b0, b1);
        return (
            s,
            t,
            ScaledSquare {
                value,
                scale: UnitScale::ONE,
            },
        );
    }
    let scale = UnitScale::for_largest(big);
    let [a0, a1, b0, b1] = points.map(|p| mul(p, scale.down));
    let (s, t, value) = closest_core(a0, a1, b0, b1);
    (s, t, ScaledSquare { value, scale })
}

/// Returns the parameter `t` of the point on `seg` closest to `p`, and its squared distance.
#[inline]
fn closest_point_segment(p: &Point3<f64>, seg: &Segment) -> (f64, ScaledSquare) {
    let points = [*p, seg.start, seg.end].map(|q| [q.x, q.y, q.z]);
    let big = largest(points);
    let scale = if unscaled_is_exact(big) {
        UnitScale::ONE
    } else {
        UnitScale::for_largest(big)
    };
    let [p, s0, s1] = points.map(|q| mul(q, scale.down));
    let to_p = sub(p, s0);
    let d = sub(s1, s0);
    let t = clamped_projection(dot(to_p, d), dot(d, d));
    let g = sub(to_p, mul(d, t));
    (
        t,
        ScaledSquare {
            value: dot(g, g),
            scale,
        },
    )
}

/// Returns `dot / len2` clamped to `[0, 1]`, or 0 for a zero-length segment.
#[inline(always)]
fn clamped_projection(dot: f64, len2: f64) -> f64 {
    if len2 > 0.0 {
        clamp_unit(dot / len2)
    } else {
        0.0
    }
}

/// Clamps to `[0, 1]`, sending NaN to 0 so that no parameter can ever poison a result.
#[inline(always)]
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
    /// No scaling.
    const ONE: Self = Self { down: 1.0, up: 1.0 };

    fn for_points(points: &[&Point3<f64>]) -> Self {
        let largest = points
            .iter()
            .flat_map(|p| p.iter())
            .fold(0.0_f64, |m, c| m.max(c.abs()));
        Self::for_largest(largest)
    }

    fn for_largest(largest: f64) -> Self {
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
