//! Closest point on a triangle (or a degenerate one: a segment or a point) to a query point.
//!
//! # Formula
//! Ericson, *Real-Time Collision Detection* (2005), §5.1.5: the query `p` is classified against the
//! Voronoi regions of the triangle's vertices, edges and face, using the dot products
//! `d1 = ab·ap`, `d2 = ac·ap` (and the same at `b`, `c`); the closest point is the vertex, the
//! projection on the edge, or `a + v·ab + w·ac` with barycentric `v = vb/(va+vb+vc)`,
//! `w = vc/(va+vb+vc)` inside the face.
//!
//! # Conventions
//! Triangles whose area is below `1e-14` times the square of their longest edge are treated as
//! their three edges (closest point on segments), so collinear and repeated corners give finite,
//! correct answers. Distances are Euclidean, in the mesh's units.

use glam::DVec3;

/// Closest point to `p` on the segment `[a, b]` (or `a` when `a = b`).
pub fn closest_point_on_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 == 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Closest point to `p` on the triangle `abc` (see the module docs).
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let longest = ab
        .length_squared()
        .max(ac.length_squared())
        .max((c - b).length_squared());
    if ab.cross(ac).length_squared() <= (1e-14 * longest).powi(2) {
        let cands = [
            closest_point_on_segment(p, a, b),
            closest_point_on_segment(p, b, c),
            closest_point_on_segment(p, c, a),
        ];
        return cands
            .into_iter()
            .min_by(|x, y| {
                (*x - p)
                    .length_squared()
                    .total_cmp(&(*y - p).length_squared())
            })
            .unwrap_or(a);
    }
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::StableRng;

    /// Brute force: the minimum over a fine barycentric grid.
    fn brute(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        let n = 300;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            for j in 0..=n - i {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                let q = a + (b - a) * u + (c - a) * v;
                best = best.min((q - p).length());
            }
        }
        best
    }

    #[test]
    fn matches_brute_force_and_is_on_the_triangle() {
        let mut rng = StableRng::new(4);
        let mut r = || {
            DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            )
        };
        for _ in 0..60 {
            let (a, b, c, p) = (r(), r(), r(), r() * 2.0);
            let q = closest_point_on_triangle(p, a, b, c);
            let d = (q - p).length();
            let bf = brute(p, a, b, c);
            // the grid is a subset of the triangle, so it can only be farther
            assert!(d <= bf + 1e-12, "{d} > {bf}");
            assert!(bf - d < 0.02, "{d} vs {bf}");
            // q lies in the plane of the triangle
            let n = (b - a).cross(c - a).normalize();
            assert!((q - a).dot(n).abs() < 1e-12);
        }
    }

    #[test]
    fn face_region_is_the_orthogonal_projection_and_degenerate_cases_are_finite() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let q = closest_point_on_triangle(DVec3::new(0.2, 0.3, 5.0), a, b, c);
        assert!((q - DVec3::new(0.2, 0.3, 0.0)).length() < 1e-15);
        // collinear corners: the closest point is on the segment
        let q = closest_point_on_triangle(DVec3::new(0.5, 1.0, 0.0), a, DVec3::X, DVec3::X * 2.0);
        assert!((q - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-15);
        // a point triangle
        let q = closest_point_on_triangle(DVec3::ONE, b, b, b);
        assert_eq!(q, b);
    }
}
