//! A straight line segment between two points.

use nalgebra::{Isometry3, Point3};

/// A straight line segment from `start` to `end`.
///
/// A segment whose ends coincide is allowed and behaves as a single point in every query.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::kernel::geometry::Segment;
///
/// let s = Segment::new(Point3::new(0.0, 0.0, 0.0), Point3::new(3.0, 4.0, 0.0));
/// assert_eq!(s.length(), 5.0);
/// assert_eq!(s.point_at(0.5), Point3::new(1.5, 2.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// The point at parameter 0.
    pub start: Point3<f64>,
    /// The point at parameter 1.
    pub end: Point3<f64>,
}

impl Segment {
    /// Creates the segment from `start` to `end`.
    #[must_use]
    pub const fn new(start: Point3<f64>, end: Point3<f64>) -> Self {
        Self { start, end }
    }

    /// Returns the distance from `start` to `end`.
    #[must_use]
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    /// Returns the point at parameter `t`: `start` at 0, `end` at 1.
    ///
    /// `t` is not clamped, so values outside `[0, 1]` extrapolate along the line.
    #[must_use]
    pub fn point_at(&self, t: f64) -> Point3<f64> {
        // The two-weight form returns both ends bit for bit at t = 0 and t = 1, so segments that
        // share an endpoint report a distance of exactly zero there.
        Point3::from(self.start.coords * (1.0 - t) + self.end.coords * t)
    }

    /// Returns this segment moved by the rigid motion `pose`.
    ///
    /// Use it to take an axis stored in its link frame into the world frame.
    #[must_use]
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        Self::new(pose * self.start, pose * self.end)
    }
}
