//! Tight collision volumes: a link's collision shape split into pieces, each held by the least
//! capsule (or sphere) that contains it.
//!
//! One capsule cannot hug an L-shaped link: it adds 120–240 % to the volume of the UR5's and
//! the Panda's links. The tight fit splits the shape instead, greedily:
//!
//! 1. The whole shape is one piece: its closed surface as triangles (a box's faces, the prism
//!    circumscribing a cylinder, a mesh's triangles). The surface is sampled every
//!    [`SAMPLE_SPACING_MM`] or closer, each sample with its outward normal and the area it
//!    stands for. A set of volumes *overhangs* a sample by how far they reach beyond it along
//!    its normal; a piece's overhang is the area-weighted sum over its samples.
//! 2. For every piece, the best *split* is sought: planes across each of the piece's three
//!    principal axes, at 1/4, 1/2 and 3/4 of its extent along it. Every polygon of the piece
//!    is clipped by the plane (Sutherland–Hodgman), so each side keeps exactly its part of the
//!    surface, the points where the surface crosses the plane included; each side gets the
//!    least-volume capsule found along its principal axes. The split's *saving* is the
//!    piece's overhang less the two sides' together.
//! 3. The piece whose best split saves the most is split, until the shape has
//!    [`PIECES_PER_SHAPE`] pieces or no split saves [`MIN_SAVING`] of the whole shape's
//!    overhang.
//! 4. Each piece kept gets, among capsules along its principal axes and the chain frame's
//!    x, y, z, each on the line through the centre of the least circle around its points seen
//!    along that axis, for radii from the tightest up, the one that overhangs its own surface
//!    least. A capsule with no length becomes a sphere.
//!
//! **Why it is conservative.** A capsule is convex, so the capsule through a piece's points
//! holds their convex hull. That hull holds the piece's part of the surface, and also the part
//! of the solid between it and the cutting planes: that part's boundary is its surface
//! polygons plus flat cross-sections, and each cross-section lies in the hull of its rim, whose
//! points the clipping put among the piece's points. So the pieces' capsules together contain
//! the whole closed shape, and every distance measured to them is at most the distance to the
//! shape. `tests/tight_volumes.rs` checks it against an exact mesh distance.

use nalgebra::{Matrix3, Point3, Vector3};

use crate::input::model::fit::{SLACK_MM, ends_for_radius, placed_along, volume_of};
use crate::kernel::geometry::{Sphere, Volume};

/// The most pieces one collision shape is split into.
pub const PIECES_PER_SHAPE: usize = 5;

/// A split must take at least this fraction off the whole shape's overhang.
pub const MIN_SAVING: f64 = 0.01;

/// Largest spacing of the surface samples that measure a piece's overhang, mm.
const SAMPLE_SPACING_MM: f64 = 16.0;

/// Radii tried per axis while splits are compared; the pieces kept are fitted with more.
const TRIAL_STEPS: u32 = 8;
/// Radii tried per axis for the pieces kept.
const FINAL_STEPS: u32 = 16;

/// A point of the shape's surface with its outward normal and the area it stands for.
#[derive(Debug, Clone, Copy)]
struct Sample {
    at: Point3<f64>,
    normal: Vector3<f64>,
    weight: f64,
}

/// A polygon of a piece: its corners and the outward normal of the triangle it was cut from.
#[derive(Debug, Clone)]
struct Polygon {
    corners: Vec<Point3<f64>>,
    normal: Vector3<f64>,
}

/// A piece: its part of the surface as convex polygons, and its capsule.
#[derive(Debug, Clone)]
struct Piece {
    polygons: Vec<Polygon>,
    volume: Volume,
}

/// The best split found for a piece.
#[derive(Debug, Clone)]
struct Split {
    saving: f64,
    sides: [Piece; 2],
}

/// Every polygon's corners, each once (bit-equal corners merged).
fn points_of(polygons: &[Polygon]) -> Vec<Point3<f64>> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for p in polygons.iter().flat_map(|p| &p.corners) {
        if seen.insert((p.x.to_bits(), p.y.to_bits(), p.z.to_bits())) {
            out.push(*p);
        }
    }
    out
}

/// The centre and radius of the least circle holding 2-D points (Welzl's algorithm, iterative,
/// in the points' order: expected linear time for points in no adversarial order).
fn enclosing_circle(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    let dist2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    let dist = |a: [f64; 2], b: [f64; 2]| dist2(a, b).sqrt();
    let inside = |c: [f64; 2], r: f64, p: [f64; 2]| {
        let limit = r * (1.0 + 1e-12) + 1e-12;
        dist2(c, p) <= limit * limit
    };
    let two = |a: [f64; 2], b: [f64; 2]| {
        let c = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        (c, dist(a, c))
    };
    let three = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        let (bx, by) = (b[0] - a[0], b[1] - a[1]);
        let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
        let d = 2.0 * (bx * cy - by * cx);
        if d.abs() <= 1e-18 {
            // Collinear: the circle on the farthest pair.
            let pairs = [two(a, b), two(b, c), two(a, c)];
            return pairs
                .into_iter()
                .fold(([0.0, 0.0], f64::NEG_INFINITY), |best, x| {
                    if x.1 > best.1 { x } else { best }
                });
        }
        let b2 = bx * bx + by * by;
        let c2 = cx * cx + cy * cy;
        let ux = (cy * b2 - by * c2) / d;
        let uy = (bx * c2 - cx * b2) / d;
        let centre = [a[0] + ux, a[1] + uy];
        (centre, ux.hypot(uy))
    };
    let Some(&first) = points.first() else {
        return ([0.0, 0.0], 0.0);
    };
    let (mut c, mut r) = (first, 0.0);
    for (i, &p) in points.iter().enumerate() {
        if inside(c, r, p) {
            continue;
        }
        (c, r) = (p, 0.0);
        for (j, &q) in points.iter().take(i).enumerate() {
            if inside(c, r, q) {
                continue;
            }
            (c, r) = two(p, q);
            for &t in points.iter().take(j) {
                if !inside(c, r, t) {
                    (c, r) = three(p, q, t);
                }
            }
        }
    }
    (c, r)
}

/// Capsules holding `points` on the line through `on_line` along the unit vector `axis`: for
/// each radius tried (from the tightest, the farthest point's distance from the line, up by
/// steps that grow quadratically), the shortest segment along the line that holds every point.
fn capsules_along(
    points: &[Point3<f64>],
    on_line: &Vector3<f64>,
    axis: &Vector3<f64>,
    steps: u32,
) -> Vec<Volume> {
    let placed = placed_along(points, on_line, axis);
    let tightest = placed.iter().map(|&(_, d)| d).fold(0.0_f64, f64::max);
    let span = placed.iter().map(|&(t, _)| t.abs()).fold(0.0_f64, f64::max);
    (0..=steps)
        .map(|k| {
            let f = f64::from(k) / f64::from(steps.max(1));
            let r = tightest + (span + tightest) * f * f;
            let (lo, hi) = ends_for_radius(&placed, r);
            Volume::Capsule(crate::kernel::geometry::Capsule {
                axis: crate::kernel::geometry::Segment {
                    start: Point3::from(on_line + axis * lo),
                    end: Point3::from(on_line + axis * hi),
                },
                radius: r + SLACK_MM + 1e-9 * (span + r),
            })
        })
        .collect()
}

/// Every candidate capsule for `points`: along each of `axes` (unit vectors), on the line
/// through the centre of the least circle around the points seen along that axis
/// ([`capsules_along`]).
fn candidates(points: &[Point3<f64>], axes: &[Vector3<f64>], steps: u32) -> Vec<Volume> {
    let mut out = Vec::new();
    for axis in axes {
        let helper = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u = axis.cross(&helper).normalize();
        let v = axis.cross(&u);
        let flat: Vec<[f64; 2]> = points
            .iter()
            .map(|p| [p.coords.dot(&u), p.coords.dot(&v)])
            .collect();
        let (c, _) = enclosing_circle(&flat);
        let on_line = u * c[0] + v * c[1];
        out.extend(capsules_along(points, &on_line, axis, steps));
    }
    out
}

/// The candidate capsule of least volume.
fn capsule_around(points: &[Point3<f64>], axes: &[Vector3<f64>], steps: u32) -> Option<Volume> {
    candidates(points, axes, steps)
        .into_iter()
        .filter(|v| volume_of(v).is_finite())
        .min_by(|a, b| volume_of(a).total_cmp(&volume_of(b)))
}

/// The candidate capsule that overhangs the piece's own surface least.
fn hugging_capsule(polygons: &[Polygon]) -> Option<Volume> {
    let points = points_of(polygons);
    let samples = samples_of(polygons);
    candidates(&points, &axes_of(&points), FINAL_STEPS)
        .into_iter()
        .map(|v| (overhang(&samples, &[v]), v))
        .filter(|(o, v)| o.is_finite() && volume_of(v).is_finite())
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, v)| v)
}

/// The axes tried for a piece's capsule and its splits: its principal axes and the chain
/// frame's own (links are mostly built along them).
fn axes_of(points: &[Point3<f64>]) -> Vec<Vector3<f64>> {
    let mut out = principal_axes(points).to_vec();
    for e in [Vector3::x(), Vector3::y(), Vector3::z()] {
        if out.iter().all(|a| a.dot(&e).abs() < 1.0 - 1e-9) {
            out.push(e);
        }
    }
    out
}

/// A piece of `polygons` with the least-volume capsule found along its principal axes (the
/// quick fit that compares splits; the pieces kept are refitted by [`hugging_capsule`]).
fn piece(polygons: Vec<Polygon>, steps: u32) -> Option<Piece> {
    let points = points_of(&polygons);
    let volume = capsule_around(&points, &principal_axes(&points), steps)?;
    volume_of(&volume)
        .is_finite()
        .then_some(Piece { polygons, volume })
}

/// Samples over the polygons: each fan triangle on a barycentric grid no coarser than
/// [`SAMPLE_SPACING_MM`], each sample weighted by the area it stands for.
fn samples_of(polygons: &[Polygon]) -> Vec<Sample> {
    let mut out = Vec::new();
    for poly in polygons {
        let Some(&first) = poly.corners.first() else {
            continue;
        };
        for w in poly.corners.windows(2).skip(1) {
            let (b, c) = (w[0], w[1]);
            let area = (b - first).cross(&(c - first)).norm() / 2.0;
            if area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let longest = (b - first)
                .norm()
                .max((c - b).norm())
                .max((first - c).norm());
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let n = ((longest / SAMPLE_SPACING_MM).ceil() as u32).clamp(1, 64);
            let mut grid = Vec::new();
            for i in 0..n {
                for j in 0..(n - i) {
                    // Centres of the grid's cells.
                    let u = (f64::from(i) + 1.0 / 3.0) / f64::from(n);
                    let v = (f64::from(j) + 1.0 / 3.0) / f64::from(n);
                    grid.push(first + (b - first) * u + (c - first) * v);
                }
            }
            #[allow(clippy::cast_precision_loss)]
            let weight = area / grid.len() as f64;
            out.extend(grid.into_iter().map(|at| Sample {
                at,
                normal: poly.normal,
                weight,
            }));
        }
    }
    out
}

/// How far the ray `p + s·n` (s ≥ 0) runs inside `v` from `p`, if `p` is inside it.
fn exit_along(v: &Volume, p: &Point3<f64>, n: &Vector3<f64>) -> Option<f64> {
    let sphere_exit = |c: &Point3<f64>, r: f64| {
        let d = p - c;
        let b = n.dot(&d);
        let disc = b * b - (d.norm_squared() - r * r);
        (disc >= 0.0)
            .then(|| -b + disc.sqrt())
            .filter(|&s| s >= 0.0)
    };
    match v {
        Volume::Sphere(s) => ((p - s.centre).norm_squared() <= (s.radius + 1e-6).powi(2))
            .then(|| sphere_exit(&s.centre, s.radius))?,
        Volume::Capsule(c) => {
            let r = c.radius;
            let axis = c.axis.end - c.axis.start;
            let len = axis.norm();
            let inside = {
                let len2 = axis.norm_squared();
                let ap = p - c.axis.start;
                let t = if len2 > 0.0 {
                    (ap.dot(&axis) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (ap - axis * t).norm_squared() <= (r + 1e-6) * (r + 1e-6)
            };
            if !inside {
                return None;
            }
            let mut best = sphere_exit(&c.axis.start, r)
                .into_iter()
                .chain(sphere_exit(&c.axis.end, r))
                .fold(0.0_f64, f64::max);
            if len > 0.0 {
                let w = axis / len;
                let d0 = p - c.axis.start;
                let along = d0.dot(&w);
                let nw = n.dot(&w);
                let d = d0 - w * along;
                let nd = n - w * nw;
                // Inside the infinite cylinder: |d + s·nd|² ≤ r².
                let qa = nd.norm_squared();
                let qb = 2.0 * d.dot(&nd);
                let qc = d.norm_squared() - r * r;
                let (lo, hi) = if qa <= 1e-18 {
                    if qc <= 0.0 {
                        (f64::NEG_INFINITY, f64::INFINITY)
                    } else {
                        (1.0, 0.0)
                    }
                } else {
                    let disc = qb * qb - 4.0 * qa * qc;
                    if disc < 0.0 {
                        (1.0, 0.0)
                    } else {
                        let sq = disc.sqrt();
                        ((-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa))
                    }
                };
                // Within the slab 0 ≤ along + s·nw ≤ len.
                let (slo, shi) = if nw.abs() <= 1e-18 {
                    if (0.0..=len).contains(&along) {
                        (f64::NEG_INFINITY, f64::INFINITY)
                    } else {
                        (1.0, 0.0)
                    }
                } else {
                    let (a, b) = (-along / nw, (len - along) / nw);
                    (a.min(b), a.max(b))
                };
                let (from, to) = (lo.max(slo).max(0.0), hi.min(shi));
                if from <= to {
                    best = best.max(to);
                }
            }
            Some(best)
        }
    }
}

/// The overhang of `volumes` over the samples: Σ weight · reach, the reach being how far the
/// volumes reach beyond the sample along its normal.
fn overhang(samples: &[Sample], volumes: &[Volume]) -> f64 {
    samples
        .iter()
        .map(|s| {
            let reach = volumes
                .iter()
                .filter_map(|v| exit_along(v, &s.at, &s.normal))
                .fold(0.0_f64, f64::max);
            s.weight * reach
        })
        .sum()
}

/// The polygon's parts on the side `n·x − c ≤ 0` and on the side `≥ 0`.
fn clip(polygon: &[Point3<f64>], n: &Vector3<f64>, c: f64) -> [Vec<Point3<f64>>; 2] {
    let mut below = Vec::with_capacity(polygon.len() + 2);
    let mut above = Vec::with_capacity(polygon.len() + 2);
    let Some(&last) = polygon.last() else {
        return [below, above];
    };
    let mut prev = last;
    let mut dp = n.dot(&prev.coords) - c;
    for &cur in polygon {
        let dc = n.dot(&cur.coords) - c;
        if (dp < 0.0 && dc > 0.0) || (dp > 0.0 && dc < 0.0) {
            let t = dp / (dp - dc);
            let x = prev + (cur - prev) * t;
            below.push(x);
            above.push(x);
        }
        if dc <= 0.0 {
            below.push(cur);
        }
        if dc >= 0.0 {
            above.push(cur);
        }
        prev = cur;
        dp = dc;
    }
    [below, above]
}

/// The principal axes of the points (unit vectors), largest spread first.
fn principal_axes(points: &[Point3<f64>]) -> [Vector3<f64>; 3] {
    #[allow(clippy::cast_precision_loss)]
    let count = points.len().max(1) as f64;
    let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / count;
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p.coords - centroid;
        cov += d * d.transpose();
    }
    let eig = cov.symmetric_eigen();
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let unit = [Vector3::x(), Vector3::y(), Vector3::z()];
    order.map(|k| {
        let v = eig.eigenvectors.column(k).into_owned();
        if v.norm() > 0.0 && v.iter().all(|c| c.is_finite()) {
            v.normalize()
        } else {
            unit[k]
        }
    })
}

/// The split of `p` that takes the most off its overhang, if any plane splits it at all.
fn best_split(p: &Piece) -> Option<Split> {
    let points = points_of(&p.polygons);
    if points.len() < 4 {
        return None;
    }
    let samples = samples_of(&p.polygons);
    let before = overhang(&samples, &[p.volume]);
    let mut best: Option<Split> = None;
    for n in principal_axes(&points) {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                let t = n.dot(&q.coords);
                (lo.min(t), hi.max(t))
            });
        if (hi - lo).partial_cmp(&1e-6) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        for f in [0.25, 0.5, 0.75] {
            let c = lo + (hi - lo) * f;
            let (mut below, mut above) = (Vec::new(), Vec::new());
            for poly in &p.polygons {
                let [b, a] = clip(&poly.corners, &n, c);
                if b.len() >= 3 {
                    below.push(Polygon {
                        corners: b,
                        normal: poly.normal,
                    });
                }
                if a.len() >= 3 {
                    above.push(Polygon {
                        corners: a,
                        normal: poly.normal,
                    });
                }
            }
            if below.is_empty() || above.is_empty() {
                continue;
            }
            let (Some(b), Some(a)) = (piece(below, TRIAL_STEPS), piece(above, TRIAL_STEPS)) else {
                continue;
            };
            let after = overhang(&samples, &[b.volume, a.volume]);
            let saving = before - after;
            if best.as_ref().is_none_or(|s| saving > s.saving) {
                best = Some(Split {
                    saving,
                    sides: [b, a],
                });
            }
        }
    }
    best
}

/// The tight volumes of one closed surface given as triangles (chain-frame coordinates, counter-
/// clockwise seen from outside), at most `max_pieces` of them: see the module doc. Empty when
/// there are no triangles.
#[must_use]
pub fn fit_pieces(triangles: &[[Point3<f64>; 3]], max_pieces: usize) -> Vec<Volume> {
    let polygons: Vec<Polygon> = triangles
        .iter()
        .filter_map(|t| {
            let normal = (t[1] - t[0]).cross(&(t[2] - t[0]));
            let len = normal.norm();
            (len > 0.0 && len.is_finite()).then(|| Polygon {
                corners: t.to_vec(),
                normal: normal / len,
            })
        })
        .collect();
    let Some(root) = piece(polygons, FINAL_STEPS) else {
        return Vec::new();
    };
    let floor = MIN_SAVING * overhang(&samples_of(&root.polygons), &[root.volume]);
    let mut leaves: Vec<(Piece, Option<Split>)> = Vec::new();
    let split = best_split(&root);
    leaves.push((root, split));
    while leaves.len() < max_pieces.max(1) {
        let Some((i, _)) = leaves
            .iter()
            .enumerate()
            .filter_map(|(i, (_, s))| s.as_ref().map(|s| (i, s.saving)))
            .filter(|&(_, saving)| saving >= floor && saving > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        let (_, split) = leaves.swap_remove(i);
        let Some(split) = split else { break };
        for side in split.sides {
            let s = best_split(&side);
            leaves.push((side, s));
        }
    }
    leaves
        .into_iter()
        .filter_map(|(p, _)| hugging_capsule(&p.polygons).map(as_sphere_if_round))
        .collect()
}

/// A capsule whose axis has no length is a sphere (cheaper to check).
fn as_sphere_if_round(v: Volume) -> Volume {
    match v {
        Volume::Capsule(c) if c.axis.length() <= 1e-9 * (1.0 + c.radius) => {
            Volume::Sphere(Sphere::new(c.axis.start, c.radius))
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::model::collision_shape::{CollisionShape, ShapeKind};
    use nalgebra::Isometry3;

    fn inside(v: &Volume, p: &Point3<f64>) -> f64 {
        match v {
            Volume::Capsule(c) => {
                crate::kernel::geometry::distance_point_segment(p, &c.axis).distance - c.radius
            }
            Volume::Sphere(s) => (p - s.centre).norm() - s.radius,
        }
    }

    fn shape(kind: ShapeKind) -> CollisionShape {
        CollisionShape {
            link: "l".into(),
            frame: 0,
            source: "test".into(),
            frame_from_shape: Isometry3::identity(),
            kind,
        }
    }

    #[test]
    fn an_l_shape_splits_and_every_surface_point_stays_inside() {
        // Two boxes in an L: 300 × 60 × 60 along x, and 60 × 60 × 300 up from its end.
        let mut tris = Vec::new();
        for (size, at) in [
            ([300.0, 60.0, 60.0], Vector3::new(150.0, 0.0, 0.0)),
            ([60.0, 60.0, 300.0], Vector3::new(270.0, 0.0, 150.0)),
        ] {
            let mut s = shape(ShapeKind::Box { size_mm: size });
            s.frame_from_shape = Isometry3::translation(at.x, at.y, at.z);
            tris.extend(s.hull_triangles().unwrap_or_default());
        }
        let corners: Vec<Point3<f64>> = tris.iter().flatten().copied().collect();
        let single =
            capsule_around(&corners, &axes_of(&corners), 64).map_or(f64::NAN, |v| volume_of(&v));
        let pieces = fit_pieces(&tris, PIECES_PER_SHAPE);
        assert!(pieces.len() >= 2, "{pieces:?}");
        let total: f64 = pieces.iter().map(volume_of).sum();
        assert!(total < 0.5 * single, "{total} vs {single}");
        // Points spread over every triangle (corners, edge midpoints, centroids) lie in a piece.
        for t in &tris {
            let c = Point3::from((t[0].coords + t[1].coords + t[2].coords) / 3.0);
            let mids = [
                Point3::from((t[0].coords + t[1].coords) / 2.0),
                Point3::from((t[1].coords + t[2].coords) / 2.0),
                Point3::from((t[2].coords + t[0].coords) / 2.0),
            ];
            for p in t.iter().chain(mids.iter()).chain(std::iter::once(&c)) {
                let worst = pieces
                    .iter()
                    .map(|v| inside(v, p))
                    .fold(f64::INFINITY, f64::min);
                assert!(worst <= 1e-6, "{p:?} is {worst} mm outside");
            }
        }
    }

    #[test]
    fn clipping_keeps_the_crossing_points_on_both_sides() {
        let tri = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(10.0, 0.0, 0.0),
            Point3::new(0.0, 10.0, 0.0),
        ];
        let [below, above] = clip(&tri, &Vector3::x(), 5.0);
        assert_eq!(below.len(), 4);
        assert_eq!(above.len(), 3);
        assert!(
            above
                .iter()
                .any(|p| (p - Point3::new(5.0, 0.0, 0.0)).norm() < 1e-12)
        );
        assert!(
            above
                .iter()
                .any(|p| (p - Point3::new(5.0, 5.0, 0.0)).norm() < 1e-12)
        );
        assert!(
            below
                .iter()
                .any(|p| (p - Point3::new(5.0, 5.0, 0.0)).norm() < 1e-12)
        );
    }
}
