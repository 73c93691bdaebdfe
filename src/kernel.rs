//! The ground floor: what every layer above computes with.
//!
//! - [`geometry`]: segments, capsules, spheres, triangles and exact distances.
//! - [`simd`]: eight-lane f64 vectors for the hot kernels, one build per instruction set,
//!   chosen at run time.
//! - [`pose`]: a joint pose, up to twelve joints, copied like a number.
//! - [`format`]: numbers and raw text made printable.

pub mod format;
pub mod geometry;
pub mod pose;
pub mod simd;
