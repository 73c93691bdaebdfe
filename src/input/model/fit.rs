//! Conservative collision volumes for URDF collision shapes.
//!
//! - sphere → the same sphere;
//! - cylinder → the capsule coaxial with it, of least volume, that contains it;
//! - box → the capsule of least volume along one of its axes that contains it (all three tried);
//! - mesh → a capsule that contains every vertex: its axis is the vertices' principal axis (the
//!   covariance's largest eigenvector, through the centroid); for a radius `R` the tightest end
//!   points along that axis follow exactly (each vertex at axial position `t` and distance `d`
//!   from the axis needs the segment to reach `t ∓ √(R² − d²)`); `R` starts at the largest `d`
//!   (the tightest radius) and grows in small steps while that makes the capsule smaller.
//!
//! A capsule that contains every vertex of a mesh contains its convex hull (a capsule is
//! convex), so it contains the mesh. Every fit reports the volume it adds, relative to the shape.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Point3, Vector3};

use crate::kernel::geometry::{Capsule, Segment, Sphere, Volume};

/// Slack added to fitted radii, mm: rounding never leaves a vertex outside.
pub(crate) const SLACK_MM: f64 = 1e-6;

/// A fitted volume and how much it adds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fitted {
    /// The volume, in the shape's coordinates.
    pub shape: Volume,
    /// (volume − shape volume) / shape volume, or `None` when the shape encloses no volume.
    pub added_volume_fraction: Option<f64>,
}

/// Volume of a capsule of radius `r` and axis length `l`.
#[must_use]
pub fn capsule_volume(r: f64, l: f64) -> f64 {
    PI * r * r * l + 4.0 / 3.0 * PI * r * r * r
}

/// Volume of a volume.
#[must_use]
pub fn volume_of(v: &Volume) -> f64 {
    match v {
        Volume::Capsule(c) => capsule_volume(c.radius, c.axis.length()),
        Volume::Sphere(s) => 4.0 / 3.0 * PI * s.radius.powi(3),
    }
}

fn fraction(fitted: f64, shape: f64) -> Option<f64> {
    (shape > 0.0 && shape.is_finite()).then(|| (fitted - shape) / shape)
}

/// A sphere of radius `r_mm` at the origin.
#[must_use]
pub fn fit_sphere(r_mm: f64) -> Fitted {
    Fitted {
        shape: Volume::Sphere(Sphere {
            centre: Point3::origin(),
            radius: r_mm,
        }),
        added_volume_fraction: Some(0.0),
    }
}

/// The least-volume capsule along z, symmetric about the origin, containing the cylinder of
/// radius `r` and length `l` (z from −l/2 to l/2): half-length `h ∈ [0, l/2]` and radius
/// `√(r² + (l/2 − h)²)` (the rim circles on the caps), `h` by golden-section search (the
/// volume is unimodal in `h`), the better of that and the two ends kept.
fn coaxial_capsule(r: f64, l: f64) -> (f64, f64) {
    let half = l / 2.0;
    let radius = |h: f64| (r * r + (half - h) * (half - h)).sqrt();
    let cost = |h: f64| capsule_volume(radius(h), 2.0 * h);
    let (mut lo, mut hi) = (0.0, half);
    let g = (5.0_f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let a = hi - g * (hi - lo);
        let b = lo + g * (hi - lo);
        if cost(a) < cost(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    let best = [0.0, half, (lo + hi) / 2.0]
        .into_iter()
        .fold(half, |best, h| if cost(h) < cost(best) { h } else { best });
    (best, radius(best))
}

fn z_capsule(h: f64, r: f64) -> Volume {
    Volume::Capsule(Capsule {
        axis: Segment {
            start: Point3::new(0.0, 0.0, -h),
            end: Point3::new(0.0, 0.0, h),
        },
        radius: r + SLACK_MM,
    })
}

/// A cylinder of radius `r_mm` and length `l_mm` along z, centred at the origin (URDF).
#[must_use]
pub fn fit_cylinder(r_mm: f64, l_mm: f64) -> Fitted {
    let (h, r) = coaxial_capsule(r_mm, l_mm);
    let shape = z_capsule(h, r);
    Fitted {
        shape,
        added_volume_fraction: fraction(volume_of(&shape), PI * r_mm * r_mm * l_mm),
    }
}

/// A box of these side lengths, centred at the origin (URDF).
#[must_use]
pub fn fit_box(size_mm: [f64; 3]) -> Fitted {
    let [x, y, z] = size_mm;
    let mut best: Option<Volume> = None;
    for axis in 0..3 {
        // Along `axis`: the cross-section's corners are the farthest points from the axis.
        let (l, a, b) = match axis {
            0 => (x, y, z),
            1 => (y, z, x),
            _ => (z, x, y),
        };
        let (h, r) = coaxial_capsule((a / 2.0).hypot(b / 2.0), l);
        let mut end = Vector3::zeros();
        end[axis] = h;
        let shape = Volume::Capsule(Capsule {
            axis: Segment {
                start: Point3::from(-end),
                end: Point3::from(end),
            },
            radius: r + SLACK_MM,
        });
        if best.is_none_or(|b| volume_of(&shape) < volume_of(&b)) {
            best = Some(shape);
        }
    }
    let shape = best.unwrap_or_else(|| z_capsule(0.0, 0.0));
    Fitted {
        shape,
        added_volume_fraction: fraction(volume_of(&shape), x * y * z),
    }
}

/// A capsule containing every point (a mesh's vertices), `enclosed_mm3` the volume of the
/// shape they bound (for the report). `None` when there are no points.
#[must_use]
pub fn fit_points(points: &[Point3<f64>], enclosed_mm3: f64) -> Option<Fitted> {
    let shape = fit_points_in_steps(points, RADIUS_STEPS)?;
    Some(Fitted {
        shape,
        added_volume_fraction: fraction(volume_of(&shape), enclosed_mm3.abs()),
    })
}

/// Radii tried past the tightest, along each axis.
const RADIUS_STEPS: u32 = 64;

/// [`fit_points`]'s capsule with `steps` radii tried along each axis (fewer: faster, a little
/// larger).
#[must_use]
pub fn fit_points_in_steps(points: &[Point3<f64>], steps: u32) -> Option<Volume> {
    let n = points.len();
    if n == 0 {
        return None;
    }
    #[allow(clippy::cast_precision_loss)]
    let count = n as f64;
    let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / count;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - centroid;
        cov += d * d.transpose();
    }
    let eig = cov.symmetric_eigen();
    // The principal axis first; the other two eigenvectors are tried as well (a flat part's
    // best capsule may lie along a short axis), and the smallest capsule is kept.
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut best: Option<Volume> = None;
    for k in order {
        let axis = eig.eigenvectors.column(k).into_owned();
        let axis = if axis.norm() > 0.0 && axis.iter().all(|c| c.is_finite()) {
            axis.normalize()
        } else {
            Vector3::z()
        };
        let shape = fit_along(points, &centroid, &axis, steps);
        if best.is_none_or(|b| volume_of(&shape) < volume_of(&b)) {
            best = Some(shape);
        }
    }
    best
}

/// Each point's position `t` along the line through `on_line` along the unit vector `axis`, and
/// its distance from that line.
pub(crate) fn placed_along(
    points: &[Point3<f64>],
    on_line: &Vector3<f64>,
    axis: &Vector3<f64>,
) -> Vec<(f64, f64)> {
    points
        .iter()
        .map(|p| {
            let d = p.coords - on_line;
            let t = d.dot(axis);
            (t, (d - axis * t).norm())
        })
        .collect()
}

/// The shortest segment `[lo, hi]` along the line whose capsule of radius `r` holds every
/// placed point (each at `t` and distance `d` needs the segment to reach `t ∓ √(r² − d²)`);
/// where none is long enough, the midpoint.
pub(crate) fn ends_for_radius(placed: &[(f64, f64)], r: f64) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &(t, d) in placed {
        let w = (r * r - d * d).max(0.0).sqrt();
        lo = lo.min(t + w);
        hi = hi.max(t - w);
    }
    if hi < lo {
        let m = (lo + hi) / 2.0;
        (m, m)
    } else {
        (lo, hi)
    }
}

/// The smallest capsule on the line `centroid + t·axis` containing every point (`axis` a unit
/// vector; `centroid` any point of the line), `steps` radii tried past the tightest.
fn fit_along(
    points: &[Point3<f64>],
    centroid: &Vector3<f64>,
    axis: &Vector3<f64>,
    steps: u32,
) -> Volume {
    let placed = placed_along(points, centroid, axis);
    let tightest = placed.iter().map(|&(_, d)| d).fold(0.0_f64, f64::max);
    let span = placed.iter().map(|&(t, _)| t.abs()).fold(0.0_f64, f64::max);
    let ends = |r: f64| ends_for_radius(&placed, r);
    let mut best = (tightest, ends(tightest));
    let cost = |r: f64, (lo, hi): (f64, f64)| capsule_volume(r, hi - lo);
    for step in 1..=steps {
        let r = tightest + (span + tightest) * f64::from(step) / f64::from(steps.max(1));
        let e = ends(r);
        if cost(r, e) < cost(best.0, best.1) {
            best = (r, e);
        }
    }
    let (r, (lo, hi)) = best;
    Volume::Capsule(Capsule {
        axis: Segment {
            start: Point3::from(centroid + axis * lo),
            end: Point3::from(centroid + axis * hi),
        },
        radius: r + SLACK_MM + 1e-9 * (span + r),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contains(v: &Volume, p: &Point3<f64>) -> bool {
        match v {
            Volume::Capsule(c) => {
                let ab = c.axis.end - c.axis.start;
                let len2 = ab.norm_squared();
                let t = if len2 > 0.0 {
                    ((p - c.axis.start).dot(&ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - (c.axis.start + ab * t)).norm() <= c.radius
            }
            Volume::Sphere(s) => (p - s.centre).norm() <= s.radius,
        }
    }

    #[test]
    fn long_cylinder_fits_nearly_its_own_axis_and_radius() {
        // A cylinder much longer than wide. With x = l/2 − h, the capsule's volume is
        // π(r² + x²)(l − 2x) + 4/3 π (r² + x²)^{3/2}; its derivative at x = 0 is −2πr² < 0, so
        // the optimum pulls the ends in slightly, at x ≈ r²/l (hand-derived: 2xl ≈ 2r²).
        let (r, l) = (10.0, 1000.0);
        let f = fit_cylinder(r, l);
        let Volume::Capsule(c) = f.shape else {
            unreachable!()
        };
        let x = r * r / l;
        assert!(
            (c.axis.length() - (l - 2.0 * x)).abs() < 0.01,
            "{}",
            c.axis.length()
        );
        assert!(
            (c.radius - (r * r + x * x).sqrt()).abs() < 1e-4,
            "{}",
            c.radius
        );
        // Never worse than the capsule on the cylinder's own axis and radius, whose added
        // volume is the two caps: 4/3 π r³ over π r² l.
        let naive = (4.0 / 3.0 * r) / l;
        let added = f.added_volume_fraction.unwrap_or(f64::NAN);
        assert!(added <= naive && added > 0.0, "{added} vs {naive}");
        // And it contains the rims.
        for z in [-l / 2.0, l / 2.0] {
            assert!(contains(&f.shape, &Point3::new(r, 0.0, z)));
            assert!(contains(&f.shape, &Point3::new(0.0, -r, z)));
        }
    }

    #[test]
    fn flat_disc_fits_a_sphere() {
        // A coin: the least capsule is the sphere through its rim, r' = √(r² + (l/2)²).
        let f = fit_cylinder(100.0, 2.0);
        let Volume::Capsule(c) = f.shape else {
            unreachable!()
        };
        assert!(c.axis.length() < 1e-6);
        assert!((c.radius - (100.0_f64.powi(2) + 1.0).sqrt()).abs() < 1e-5);
    }

    #[test]
    fn box_capsule_contains_every_corner() {
        let f = fit_box([100.0, 40.0, 20.0]);
        for sx in [-50.0, 50.0] {
            for sy in [-20.0, 20.0] {
                for sz in [-10.0, 10.0] {
                    assert!(contains(&f.shape, &Point3::new(sx, sy, sz)));
                }
            }
        }
        let Volume::Capsule(c) = f.shape else {
            unreachable!()
        };
        // Along x, the longest side.
        assert!(c.axis.start.y.abs() < 1e-12 && c.axis.start.z.abs() < 1e-12);
    }

    #[test]
    fn point_fit_contains_every_point() {
        let points: Vec<Point3<f64>> = (0..200)
            .map(|i| {
                let t = f64::from(i) * 0.37;
                Point3::new(
                    300.0 * t.sin(),
                    40.0 * (1.7 * t).cos(),
                    25.0 * (2.3 * t).sin() + 5.0,
                )
            })
            .collect();
        let f = fit_points(&points, 1.0).unwrap_or_else(|| unreachable!());
        assert!(points.iter().all(|p| contains(&f.shape, p)));
    }
}
