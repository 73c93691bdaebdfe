//! Bounding volumes for arm links, and the core distance between them.

use nalgebra::{Isometry3, Point3};

use super::{
    ClosestPoints, Segment, distance_point_point, distance_point_segment, distance_segment_segment,
};

/// A segment plus a radius: every point within `radius` of `axis`.
///
/// It models Lee and Lee's "cylinder" for links 3 and 4. The paper collides two cylinders when the
/// distance between their axes is below the radii plus a margin, which is a capsule test: the
/// ends are rounded, not flat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    /// The central axis.
    pub axis: Segment,
    /// The distance from the axis to the surface, in the same unit as the axis (mm).
    pub radius: f64,
}

impl Capsule {
    /// Creates a capsule around `axis` with the given `radius`.
    #[must_use]
    pub const fn new(axis: Segment, radius: f64) -> Self {
        Self { axis, radius }
    }

    /// Returns this capsule moved by the rigid motion `pose`; the radius is unchanged.
    #[must_use]
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        Self::new(self.axis.transformed(pose), self.radius)
    }
}

/// A ball: every point within `radius` of `centre`.
///
/// It models the paper's sphere around links 5 and 6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// The centre.
    pub centre: Point3<f64>,
    /// The distance from the centre to the surface, in the same unit as the centre (mm).
    pub radius: f64,
}

impl Sphere {
    /// Creates a sphere at `centre` with the given `radius`.
    #[must_use]
    pub const fn new(centre: Point3<f64>, radius: f64) -> Self {
        Self { centre, radius }
    }

    /// Returns this sphere moved by the rigid motion `pose`; the radius is unchanged.
    #[must_use]
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        Self::new(pose * self.centre, self.radius)
    }
}

/// A bounding volume that stands in for one or more links.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Volume {
    /// A segment plus a radius.
    Capsule(Capsule),
    /// A centre plus a radius.
    Sphere(Sphere),
}

impl Volume {
    /// Returns the radius of the volume around its core (axis or centre).
    #[must_use]
    pub const fn radius(&self) -> f64 {
        match self {
            Self::Capsule(c) => c.radius,
            Self::Sphere(s) => s.radius,
        }
    }

    /// Returns this volume moved by the rigid motion `pose`.
    ///
    /// Use it to take a volume stored in its link frame into the world frame.
    #[must_use]
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        match self {
            Self::Capsule(c) => Self::Capsule(c.transformed(pose)),
            Self::Sphere(s) => Self::Sphere(s.transformed(pose)),
        }
    }
}

impl From<Capsule> for Volume {
    fn from(capsule: Capsule) -> Self {
        Self::Capsule(capsule)
    }
}

impl From<Sphere> for Volume {
    fn from(sphere: Sphere) -> Self {
        Self::Sphere(sphere)
    }
}

/// Returns the distance between the core shapes of `a` and `b`: their axes and centres.
///
/// This is not the surface distance. The paper's collision test is
/// `axis_distance(a, b).distance < a.radius() + b.radius() + margin`, and keeping the radii out
/// of this function lets the caller apply it (or its squared form) directly. Capsule–capsule
/// takes the segment–segment distance between the axes, capsule–sphere the distance from the
/// axis to the centre, and sphere–sphere the distance between the centres. `on_first` always
/// lies on the core of `a` and `on_second` on the core of `b`, whatever their kinds.
///
/// ```
/// use nalgebra::Point3;
/// use workcell::kernel::geometry::{Capsule, Segment, Sphere, Volume, axis_distance};
///
/// let forearm = Volume::from(Capsule::new(
///     Segment::new(Point3::new(0.0, 0.0, -123.0), Point3::new(0.0, 0.0, 473.0)),
///     134.87,
/// ));
/// let wrist = Volume::from(Sphere::new(Point3::new(200.0, 0.0, 600.0), 58.0));
/// let c = axis_distance(&forearm, &wrist);
/// assert_eq!(c.on_first, Point3::new(0.0, 0.0, 473.0));
/// assert!((c.distance - 200.0_f64.hypot(127.0)).abs() < 1e-9);
/// let margin = 100.0;
/// assert!(c.distance < forearm.radius() + wrist.radius() + margin);
/// ```
#[must_use]
pub fn axis_distance(a: &Volume, b: &Volume) -> ClosestPoints {
    match (a, b) {
        (Volume::Capsule(ca), Volume::Capsule(cb)) => distance_segment_segment(&ca.axis, &cb.axis),
        (Volume::Capsule(ca), Volume::Sphere(sb)) => {
            distance_point_segment(&sb.centre, &ca.axis).swapped()
        }
        (Volume::Sphere(sa), Volume::Capsule(cb)) => distance_point_segment(&sa.centre, &cb.axis),
        (Volume::Sphere(sa), Volume::Sphere(sb)) => distance_point_point(&sa.centre, &sb.centre),
    }
}
