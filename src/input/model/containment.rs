//! Whether a link's volumes contain its collision shapes, and how far they stick out.
//!
//! - [`worst_escape`]: the check points of the shapes ([`CollisionShape::check_points`]: box
//!   corners, cylinder rims, sphere extents, mesh vertices) against the union of the volumes;
//!   the point farthest outside, if any is outside by more than rounding. Every volume a
//!   model file writes by hand goes through it at load.
//! - [`link_fit`]: a link's fit report: its volumes, the volume they add over the shapes', and
//!   the farthest any point of their surface lies from the shapes (the one-sided Hausdorff
//!   distance, volumes → shapes).

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};

use crate::input::model::collision_shape::CollisionShape;
use crate::input::model::robot_model::RobotModel;
use crate::kernel::geometry::{Volume, distance_point_segment};

/// Points farther outside than this are outside, mm (the fits' own slack is 1e-6 mm).
pub const OUTSIDE_TOLERANCE_MM: f64 = 1e-4;

/// How far `p` lies outside `v`, mm (negative inside).
#[must_use]
pub fn outside_of(v: &Volume, p: &Point3<f64>) -> f64 {
    match v {
        Volume::Capsule(c) => distance_point_segment(p, &c.axis).distance - c.radius,
        Volume::Sphere(s) => (p - s.centre).norm() - s.radius,
    }
}

/// How far `p` lies outside the union of `volumes`, mm (+∞ for none).
#[must_use]
pub fn outside_of_all(volumes: &[Volume], p: &Point3<f64>) -> f64 {
    volumes
        .iter()
        .map(|v| outside_of(v, p))
        .fold(f64::INFINITY, f64::min)
}

/// A point of a collision shape outside the volumes meant to hold it.
#[derive(Debug, Clone, PartialEq)]
pub struct Escape {
    /// The shape it belongs to (`box`, `mesh link3.stl`) and its number on the link (1-based).
    pub shape: String,
    /// The point, in the link's chain frame, mm.
    pub point: Point3<f64>,
    /// How far outside every volume it lies, mm.
    pub outside_mm: f64,
}

/// The check point of `shapes` farthest outside the union of `volumes`, if one lies outside
/// by more than [`OUTSIDE_TOLERANCE_MM`].
#[must_use]
pub fn worst_escape(shapes: &[&CollisionShape], volumes: &[Volume]) -> Option<Escape> {
    let mut worst: Option<Escape> = None;
    for (k, s) in shapes.iter().enumerate() {
        for p in s.check_points() {
            let out = outside_of_all(volumes, &p);
            if out > OUTSIDE_TOLERANCE_MM && worst.as_ref().is_none_or(|w| out > w.outside_mm) {
                worst = Some(Escape {
                    shape: format!("{} {}", s.source, k + 1),
                    point: p,
                    outside_mm: out,
                });
            }
        }
    }
    worst
}

/// One link's fit, as `workcell model` reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkFit {
    /// The link.
    pub link: String,
    /// Its volumes in the model's current fit.
    pub volumes: usize,
    /// (volume of the union of its volumes − its shapes' volume) / its shapes' volume; `None`
    /// when the shapes enclose no volume.
    pub added_volume_fraction: Option<f64>,
    /// The farthest any point of the volumes' surface lies from the shapes, mm.
    pub stick_out_mm: f64,
}

/// Points spread over a volume's surface: rings along a capsule's axis and over its caps.
fn surface_points(v: &Volume) -> Vec<Point3<f64>> {
    let (a, b, r) = match v {
        Volume::Capsule(c) => (c.axis.start, c.axis.end, c.radius),
        Volume::Sphere(s) => (s.centre, s.centre, s.radius),
    };
    let axis = b - a;
    let len = axis.norm();
    let w = if len > 0.0 { axis / len } else { Vector3::z() };
    let helper = if w.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = w.cross(&helper).normalize();
    let v2 = w.cross(&u);
    let around = 24;
    let mut out = Vec::new();
    let ring = |centre: Point3<f64>, radius: f64, out: &mut Vec<Point3<f64>>| {
        for i in 0..around {
            let t = 2.0 * PI * f64::from(i) / f64::from(around);
            out.push(centre + (u * t.cos() + v2 * t.sin()) * radius);
        }
    };
    let rings = 8;
    for i in 0..=rings {
        ring(a + axis * (f64::from(i) / f64::from(rings)), r, &mut out);
    }
    for k in 1..=5 {
        let phi = PI / 2.0 * f64::from(k) / 6.0;
        let (h, rr) = (r * phi.sin(), r * phi.cos());
        ring(b + w * h, rr, &mut out);
        ring(a - w * h, rr, &mut out);
    }
    out.push(b + w * r);
    out.push(a - w * r);
    out
}

/// The volume of the union of `volumes`, mm³, counted on a grid of about 10⁵ points over their
/// bounding box (deterministic; good to a few per cent).
fn union_volume(volumes: &[Volume]) -> f64 {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for v in volumes {
        let (a, b, r) = match v {
            Volume::Capsule(c) => (c.axis.start, c.axis.end, c.radius),
            Volume::Sphere(s) => (s.centre, s.centre, s.radius),
        };
        for p in [a, b] {
            lo = lo.inf(&(p.coords - Vector3::repeat(r)));
            hi = hi.sup(&(p.coords + Vector3::repeat(r)));
        }
    }
    let size = hi - lo;
    let box_volume = size.x * size.y * size.z;
    if !(box_volume > 0.0 && box_volume.is_finite()) {
        return 0.0;
    }
    let step = (box_volume / 1e5).cbrt();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = size.map(|s| ((s / step).ceil() as usize).max(1));
    #[allow(clippy::cast_precision_loss)]
    let cell = Vector3::new(
        size.x / n.x as f64,
        size.y / n.y as f64,
        size.z / n.z as f64,
    );
    let mut inside = 0_usize;
    for i in 0..n.x {
        for j in 0..n.y {
            for k in 0..n.z {
                #[allow(clippy::cast_precision_loss)]
                let p = Point3::from(
                    lo + Vector3::new(
                        (i as f64 + 0.5) * cell.x,
                        (j as f64 + 0.5) * cell.y,
                        (k as f64 + 0.5) * cell.z,
                    ),
                );
                if outside_of_all(volumes, &p) <= 0.0 {
                    inside += 1;
                }
            }
        }
    }
    #[allow(clippy::cast_precision_loss)]
    let count = inside as f64;
    count * cell.x * cell.y * cell.z
}

/// The fit report of every link of `model` that has collision shapes, in link order.
#[must_use]
pub fn link_fits(model: &RobotModel) -> Vec<LinkFit> {
    model
        .link_frames
        .iter()
        .filter_map(|l| link_fit(model, &l.name))
        .collect()
}

/// The fit report of one link (`None` when it has no collision shape or no volume).
#[must_use]
pub fn link_fit(model: &RobotModel, link: &str) -> Option<LinkFit> {
    let shapes: Vec<&CollisionShape> = model
        .collision_shapes
        .iter()
        .filter(|s| s.link == link)
        .collect();
    let volumes: Vec<Volume> = model
        .volumes
        .iter()
        .filter(|v| v.link == link)
        .map(|v| v.shape)
        .collect();
    if shapes.is_empty() || volumes.is_empty() {
        return None;
    }
    let enclosed: f64 = shapes.iter().map(|s| s.volume_mm3()).sum();
    let union = union_volume(&volumes);
    let added_volume_fraction =
        (enclosed > 0.0 && enclosed.is_finite()).then(|| (union - enclosed) / enclosed);
    let mut stick_out_mm = 0.0_f64;
    for (i, v) in volumes.iter().enumerate() {
        for p in surface_points(v) {
            // Only the union's surface counts: points inside another volume are not on it.
            let covered = volumes
                .iter()
                .enumerate()
                .any(|(j, w)| j != i && outside_of(w, &p) < -1e-6);
            if covered {
                continue;
            }
            let d = shapes
                .iter()
                .map(|s| s.distance_to(&p))
                .fold(f64::INFINITY, f64::min);
            if d.is_finite() {
                stick_out_mm = stick_out_mm.max(d);
            }
        }
    }
    Some(LinkFit {
        link: link.to_owned(),
        volumes: volumes.len(),
        added_volume_fraction,
        stick_out_mm,
    })
}
