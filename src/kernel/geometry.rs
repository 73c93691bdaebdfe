//! Geometry for collision checks between arm links. This module holds:
//!
//! - [`Segment`]: a straight line segment, used as the axis of a link volume.
//! - [`Capsule`], [`Sphere`] and [`Volume`]: the bounding volumes that stand in for links.
//! - [`ClosestPoints`] and the `distance_*` queries: exact closest points between segments and
//!   points, with squared variants for quick yes/no tests.
//! - [`distance_point_triangle`]: from a point to a triangle (fits and their reports).
//! - [`axis_distance`]: the distance between the core shapes (axes and centres) of two volumes,
//!   which the caller compares against `r_a + r_b + margin`.
//!
//! Queries are named `<operation>_<shape1>_<shape2>`, and every shape is a plain value that
//! [`Segment::transformed`] or [`Volume::transformed`] moves from its link frame into the world.

mod batch;
mod distance;
pub(crate) mod lanes;
mod segment;
mod shape;
mod triangle;

pub use batch::{distances_segment_segment, distances_segment_segment_into};
pub use distance::{
    ClosestPoints, distance_point_point, distance_point_segment, distance_segment_segment,
    distance_squared_point_segment, distance_squared_segment_segment,
};
pub use segment::Segment;
pub use shape::{Capsule, Sphere, Volume, axis_distance};
pub use triangle::{closest_point_triangle, distance_point_triangle};
