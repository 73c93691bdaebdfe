//! Hand-made volumes that put the vector kernels' hard cases right at the collision threshold:
//! axes near parallel (on both sides of the kernels' near-parallel rule, `sin²θ ≤ 1e-12`),
//! exactly parallel and anti-parallel, zero-length axes, and the same scene scaled and moved
//! out to coordinates near the fast path's limit (1e50 mm). `tests/collision_map.rs` and the
//! map's unit tests (`src/collision/map/tests.rs`) build tracks from them, with their own
//! paths to the crate's types.
//!
//! Robot A's capsule (radius 10 mm) starts at `(−400, 0, 0)` and is 800 mm long, turned from
//! the x axis by one angle per sample, in the x–y plane (towards B, so that the true closest
//! point is at its far end) or out of it. Robot B's capsule (radius 10 mm) lies along the x
//! axis (or against it) at `y = 20 + δ`, one `δ` per sample. With no margin the threshold is
//! 20 mm, so the cell (angle α, offset δ) in the plane has clearance `δ − 800·sin α`, and the
//! near-parallel lanes, which may report up to `800·α` more, need their slack exactly where
//! `δ` lies between the band (about 4.2e-4 mm here) and `800·α`. A sphere on each robot, far
//! from the other, makes every robot one capsule and one sphere (the dense kernel's fused
//! pass).

/// One volume as plain numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A capsule: axis start, axis end, radius.
    Capsule([f64; 3], [f64; 3], f64),
    /// A sphere: centre, radius.
    Sphere([f64; 3], f64),
}

/// Angles of A's axis, rad: exactly parallel, far inside the rule, 1 % and 0.1 % below and
/// above `θ = 1e-6` (`sin²θ = 1e-12`, where rounding may classify a lane either way), on it,
/// and well outside it.
pub const ANGLES: [f64; 14] = [
    0.0, 1e-9, 5e-7, 9.9e-7, 9.99e-7, -9.99e-7, 1e-6, 1.001e-6, -1.001e-6, 1.01e-6, 2e-6, 1e-5,
    1e-3, 0.3,
];

/// Offsets of B's axis from the threshold, mm: inside and outside the band, and where only the
/// slack keeps a near-parallel lane from being called free.
pub const OFFSETS: [f64; 13] = [
    -3e-3, -5e-4, -1e-4, -1e-9, 0.0, 1e-9, 1e-4, 4.5e-4, 6e-4, 7e-4, 7.9e-4, 1e-3, 3e-3,
];

/// The nominal threshold: both radii, no margin.
pub const THRESHOLD_MM: f64 = 20.0;

/// A's volumes at every sample: each angle in the plane and out of it, then two zero-length
/// axes (at each end of the usual one).
pub fn robot_a() -> Vec<Vec<Shape>> {
    let sphere = Shape::Sphere([0.0, -300.0, 0.0], 5.0);
    let start = [-400.0, 0.0, 0.0];
    let mut out = Vec::new();
    for &a in &ANGLES {
        let (s, c) = (a.sin(), a.cos());
        out.push(vec![
            Shape::Capsule(start, [-400.0 + 800.0 * c, 800.0 * s, 0.0], 10.0),
            sphere,
        ]);
        out.push(vec![
            Shape::Capsule(start, [-400.0 + 800.0 * c, 480.0 * s, 640.0 * s], 10.0),
            sphere,
        ]);
    }
    out.push(vec![Shape::Capsule(start, start, 10.0), sphere]);
    let far = [400.0, 800.0 * 1e-6, 0.0];
    out.push(vec![Shape::Capsule(far, far, 10.0), sphere]);
    out
}

/// B's volumes at every sample: each offset along the x axis and against it, then a
/// zero-length axis.
pub fn robot_b() -> Vec<Vec<Shape>> {
    let sphere = Shape::Sphere([0.0, 320.0, 0.0], 5.0);
    let mut out = Vec::new();
    for &d in &OFFSETS {
        let y = THRESHOLD_MM + d;
        out.push(vec![
            Shape::Capsule([-400.0, y, 0.0], [400.0, y, 0.0], 10.0),
            sphere,
        ]);
        out.push(vec![
            Shape::Capsule([400.0, y, 0.0], [-400.0, y, 0.0], 10.0),
            sphere,
        ]);
    }
    let p = [0.0, THRESHOLD_MM + 1e-4, 0.0];
    out.push(vec![Shape::Capsule(p, p, 10.0), sphere]);
    out
}

/// `shapes` scaled by `factor` about the origin, then moved by `offset` along x (radii
/// scaled too).
pub fn scaled(shapes: &[Vec<Shape>], factor: f64, offset: f64) -> Vec<Vec<Shape>> {
    let p = |q: [f64; 3]| [q[0] * factor + offset, q[1] * factor, q[2] * factor];
    shapes
        .iter()
        .map(|sample| {
            sample
                .iter()
                .map(|&s| match s {
                    Shape::Capsule(a, b, r) => Shape::Capsule(p(a), p(b), r * factor),
                    Shape::Sphere(c, r) => Shape::Sphere(p(c), r * factor),
                })
                .collect()
        })
        .collect()
}

/// The margin that puts a pair at `distance` exactly on its threshold `radii + margin` (as the
/// reference sums it), starting from `distance − radii` and stepping by units in the last
/// place; `None` if rounding never lands on it.
pub fn touching_margin(distance: f64, radii: f64) -> Option<f64> {
    let mut margin = distance - radii;
    for _ in 0..64 {
        let threshold = radii + margin;
        if threshold == distance {
            return Some(margin);
        }
        margin = if threshold < distance {
            margin.next_up()
        } else {
            margin.next_down()
        };
    }
    None
}
