//! A link's collision geometry as the URDF gives it: what every fitted volume must contain,
//! what the tight fit splits into pieces, and what the fit reports measure against.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Vector3};

/// Sides of the prism that stands in for a cylinder when it is split into pieces: the prism
/// circumscribes the cylinder (its faces touch it), so it contains it; its corners stick out by
/// `r·(1/cos(π/n) − 1)`, 0.2 % of the radius.
const PRISM_SIDES: usize = 48;

/// Points on each rim of a cylinder (and around a sphere's or capsule's equator) that the
/// containment check tests.
const RIM_POINTS: usize = 64;

/// What the shape is, in its own coordinates (mm), as URDF defines them.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeKind {
    /// A ball about the origin.
    Sphere {
        /// Radius, mm.
        radius_mm: f64,
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius, mm.
        radius_mm: f64,
        /// Length along z, mm.
        length_mm: f64,
    },
    /// A capsule along z, centred: `length_mm` is its cylinder's length.
    Capsule {
        /// Radius, mm.
        radius_mm: f64,
        /// Length of the cylindrical part along z, mm.
        length_mm: f64,
    },
    /// A box, centred.
    Box {
        /// Full extents along x, y, z, mm.
        size_mm: [f64; 3],
    },
    /// A triangle mesh (welded), vertices in mm.
    Mesh {
        /// Vertices.
        vertices: Vec<Point3<f64>>,
        /// Triangles over `vertices`.
        triangles: Vec<[usize; 3]>,
    },
}

/// One `<collision>` shape of one link, placed in the link's chain frame.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionShape {
    /// The link it belongs to.
    pub link: String,
    /// The chain frame it moves with.
    pub frame: usize,
    /// What it is, for reports (`box`, `mesh link3.stl`).
    pub source: String,
    /// `frame_from_shape`, translation in mm.
    pub frame_from_shape: Isometry3<f64>,
    /// The shape in its own coordinates.
    pub kind: ShapeKind,
}

impl CollisionShape {
    /// The points a containing volume must hold, in the chain frame: a box's corners and the
    /// centres of its faces; points around a cylinder's two rims; a sphere's six extreme points
    /// and points around its equator; a capsule's the same about both ends; a mesh's vertices.
    #[must_use]
    pub fn check_points(&self) -> Vec<Point3<f64>> {
        let local: Vec<Point3<f64>> = match &self.kind {
            ShapeKind::Sphere { radius_mm } => round_points(*radius_mm, &[0.0]),
            ShapeKind::Capsule {
                radius_mm,
                length_mm,
            } => round_points(*radius_mm, &[-length_mm / 2.0, length_mm / 2.0]),
            ShapeKind::Cylinder {
                radius_mm,
                length_mm,
            } => {
                let h = length_mm / 2.0;
                let mut out = Vec::with_capacity(2 * RIM_POINTS + 2);
                for z in [-h, h] {
                    out.push(Point3::new(0.0, 0.0, z));
                    out.extend(circle(*radius_mm, z, RIM_POINTS));
                }
                out
            }
            ShapeKind::Box { size_mm } => {
                let [hx, hy, hz] = size_mm.map(|s| s / 2.0);
                let mut out = Vec::with_capacity(14);
                for sx in [-hx, hx] {
                    for sy in [-hy, hy] {
                        for sz in [-hz, hz] {
                            out.push(Point3::new(sx, sy, sz));
                        }
                    }
                }
                for k in 0..3 {
                    for s in [-1.0, 1.0] {
                        let mut c = Vector3::zeros();
                        c[k] = s * size_mm[k] / 2.0;
                        out.push(Point3::from(c));
                    }
                }
                out
            }
            ShapeKind::Mesh { vertices, .. } => vertices.clone(),
        };
        local.iter().map(|p| self.frame_from_shape * p).collect()
    }

    /// Triangles, in the chain frame, whose closed surface contains the shape: a box's faces, the
    /// prism circumscribing a cylinder, a mesh's triangles; `None` for a sphere or a capsule,
    /// which are volumes of their own.
    #[must_use]
    pub fn hull_triangles(&self) -> Option<Vec<[Point3<f64>; 3]>> {
        let (vertices, triangles): (Vec<Point3<f64>>, Vec<[usize; 3]>) = match &self.kind {
            ShapeKind::Sphere { .. } | ShapeKind::Capsule { .. } => return None,
            ShapeKind::Mesh {
                vertices,
                triangles,
            } => (vertices.clone(), triangles.clone()),
            ShapeKind::Box { size_mm } => box_mesh(*size_mm),
            ShapeKind::Cylinder {
                radius_mm,
                length_mm,
            } => prism_mesh(*radius_mm, *length_mm, PRISM_SIDES),
        };
        Some(
            triangles
                .iter()
                .filter_map(|t| {
                    Some([
                        self.frame_from_shape * vertices.get(t[0])?,
                        self.frame_from_shape * vertices.get(t[1])?,
                        self.frame_from_shape * vertices.get(t[2])?,
                    ])
                })
                .collect(),
        )
    }

    /// The volume the shape encloses, mm³ (a mesh's signed volume, absolute: 0 when open).
    #[must_use]
    pub fn volume_mm3(&self) -> f64 {
        match &self.kind {
            ShapeKind::Sphere { radius_mm } => 4.0 / 3.0 * PI * radius_mm.powi(3),
            ShapeKind::Cylinder {
                radius_mm,
                length_mm,
            } => PI * radius_mm * radius_mm * length_mm,
            ShapeKind::Capsule {
                radius_mm,
                length_mm,
            } => PI * radius_mm * radius_mm * length_mm + 4.0 / 3.0 * PI * radius_mm.powi(3),
            ShapeKind::Box { size_mm } => size_mm[0] * size_mm[1] * size_mm[2],
            ShapeKind::Mesh {
                vertices,
                triangles,
            } => triangles
                .iter()
                .filter_map(|t| {
                    let a = vertices.get(t[0])?.coords;
                    let b = vertices.get(t[1])?.coords;
                    let c = vertices.get(t[2])?.coords;
                    Some(a.dot(&b.cross(&c)) / 6.0)
                })
                .sum::<f64>()
                .abs(),
        }
    }

    /// The distance from `p` (chain frame) to the shape, mm: 0 inside a sphere, capsule,
    /// cylinder or box; for a mesh, the distance to its triangles (the caller tests points
    /// outside it).
    #[must_use]
    pub fn distance_to(&self, p: &Point3<f64>) -> f64 {
        let q = self.frame_from_shape.inverse_transform_point(p);
        match &self.kind {
            ShapeKind::Sphere { radius_mm } => (q.coords.norm() - radius_mm).max(0.0),
            ShapeKind::Capsule {
                radius_mm,
                length_mm,
            } => {
                let h = length_mm / 2.0;
                let z = q.z.clamp(-h, h);
                ((q - Point3::new(0.0, 0.0, z)).norm() - radius_mm).max(0.0)
            }
            ShapeKind::Cylinder {
                radius_mm,
                length_mm,
            } => {
                let radial = (q.x.hypot(q.y) - radius_mm).max(0.0);
                let axial = (q.z.abs() - length_mm / 2.0).max(0.0);
                radial.hypot(axial)
            }
            ShapeKind::Box { size_mm } => {
                let d = Vector3::new(
                    (q.x.abs() - size_mm[0] / 2.0).max(0.0),
                    (q.y.abs() - size_mm[1] / 2.0).max(0.0),
                    (q.z.abs() - size_mm[2] / 2.0).max(0.0),
                );
                d.norm()
            }
            ShapeKind::Mesh {
                vertices,
                triangles,
            } => triangles
                .iter()
                .filter_map(|t| {
                    let tri = [
                        *vertices.get(t[0])?,
                        *vertices.get(t[1])?,
                        *vertices.get(t[2])?,
                    ];
                    Some(crate::kernel::geometry::distance_point_triangle(&q, &tri))
                })
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// `n` points on the circle of radius `r` about the z axis at height `z`.
fn circle(r: f64, z: f64, n: usize) -> impl Iterator<Item = Point3<f64>> {
    (0..n).map(move |i| {
        #[allow(clippy::cast_precision_loss)]
        let a = 2.0 * PI * i as f64 / n as f64;
        Point3::new(r * a.cos(), r * a.sin(), z)
    })
}

/// Six extreme points and an equator about each centre `(0, 0, z)`, plus the caps' poles.
fn round_points(r: f64, centres: &[f64]) -> Vec<Point3<f64>> {
    let mut out = Vec::new();
    for &z in centres {
        out.extend(circle(r, z, RIM_POINTS));
        out.push(Point3::new(0.0, 0.0, z - r));
        out.push(Point3::new(0.0, 0.0, z + r));
        // Points at 45° of latitude.
        let s = r * std::f64::consts::FRAC_1_SQRT_2;
        out.extend(circle(s, z + s, RIM_POINTS / 4));
        out.extend(circle(s, z - s, RIM_POINTS / 4));
    }
    out
}

/// A centred box's corners and triangles (outward, counter-clockwise).
fn box_mesh(size: [f64; 3]) -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    let [hx, hy, hz] = size.map(|s| s / 2.0);
    let v = vec![
        Point3::new(-hx, -hy, -hz),
        Point3::new(hx, -hy, -hz),
        Point3::new(hx, hy, -hz),
        Point3::new(-hx, hy, -hz),
        Point3::new(-hx, -hy, hz),
        Point3::new(hx, -hy, hz),
        Point3::new(hx, hy, hz),
        Point3::new(-hx, hy, hz),
    ];
    let quads = [
        [0, 3, 2, 1],
        [4, 5, 6, 7],
        [0, 1, 5, 4],
        [1, 2, 6, 5],
        [2, 3, 7, 6],
        [3, 0, 4, 7],
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (v, t)
}

/// The `n`-sided prism along z that circumscribes the cylinder of radius `r` and length `l`.
fn prism_mesh(r: f64, l: f64, n: usize) -> (Vec<Point3<f64>>, Vec<[usize; 3]>) {
    #[allow(clippy::cast_precision_loss)]
    let corner = r / (PI / n as f64).cos() * (1.0 + 1e-12);
    let h = l / 2.0;
    let mut v: Vec<Point3<f64>> = circle(corner, -h, n).collect();
    v.extend(circle(corner, h, n));
    v.push(Point3::new(0.0, 0.0, -h));
    v.push(Point3::new(0.0, 0.0, h));
    let (bottom, top) = (2 * n, 2 * n + 1);
    let mut t = Vec::with_capacity(4 * n);
    for i in 0..n {
        let j = (i + 1) % n;
        t.push([i, j, n + j]);
        t.push([i, n + j, n + i]);
        t.push([bottom, j, i]);
        t.push([top, n + i, n + j]);
    }
    (v, t)
}
