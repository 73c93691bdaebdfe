//! The distance from a point to a triangle (Ericson, *Real-Time Collision Detection*, §5.1.5):
//! the closest point is found by the Voronoi region of the triangle that the point lies in.

use nalgebra::Point3;

/// The point of triangle `[a, b, c]` closest to `p`.
#[must_use]
pub fn closest_point_triangle(p: &Point3<f64>, [a, b, c]: &[Point3<f64>; 3]) -> Point3<f64> {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = va + vb + vc;
    if denom.abs() <= f64::MIN_POSITIVE || !denom.is_finite() {
        // A degenerate (flat) triangle: its closest point is on one of its edges.
        let on = |s: &Point3<f64>, e: &Point3<f64>| {
            let d = e - s;
            let len2 = d.norm_squared();
            let t = if len2 > 0.0 {
                ((p - s).dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            s + d * t
        };
        let candidates = [on(a, b), on(b, c), on(c, a)];
        return candidates
            .into_iter()
            .min_by(|x, y| (x - p).norm_squared().total_cmp(&(y - p).norm_squared()))
            .unwrap_or(*a);
    }
    let v = vb / denom;
    let w = vc / denom;
    a + ab * v + ac * w
}

/// The distance from `p` to triangle `t`.
#[must_use]
pub fn distance_point_triangle(p: &Point3<f64>, t: &[Point3<f64>; 3]) -> f64 {
    (p - closest_point_triangle(p, t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: the minimum over a fine barycentric grid.
    fn brute(p: &Point3<f64>, [a, b, c]: &[Point3<f64>; 3]) -> f64 {
        let n = 400;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            for j in 0..=(n - i) {
                let (u, v) = (f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
                let q = a + (b - a) * u + (c - a) * v;
                best = best.min((q - p).norm());
            }
        }
        best
    }

    #[test]
    fn every_voronoi_region_against_a_grid() {
        let t = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(100.0, 0.0, 0.0),
            Point3::new(20.0, 80.0, 0.0),
        ];
        let points = [
            Point3::new(30.0, 20.0, 15.0),  // face
            Point3::new(-10.0, -10.0, 3.0), // vertex a
            Point3::new(120.0, -5.0, -4.0), // vertex b
            Point3::new(20.0, 100.0, 1.0),  // vertex c
            Point3::new(50.0, -20.0, 2.0),  // edge ab
            Point3::new(70.0, 50.0, -7.0),  // edge bc
            Point3::new(-15.0, 40.0, 9.0),  // edge ca
        ];
        for p in &points {
            let d = distance_point_triangle(p, &t);
            // The grid's spacing is 0.25 mm along the longest edge.
            assert!(
                (d - brute(p, &t)).abs() < 0.2,
                "{p:?}: {d} vs {}",
                brute(p, &t)
            );
        }
        // Above the face, exactly the height.
        assert!((distance_point_triangle(&Point3::new(30.0, 20.0, 15.0), &t) - 15.0).abs() < 1e-12);
    }
}
