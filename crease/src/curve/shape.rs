//! A planar shape: disjoint simple closed polygons, outer boundaries counter-clockwise, holes
//! clockwise (the shape lies on the left of every edge).
//!
//! [`Shape::new`] checks the input (at least 3 distinct points per polygon, finite coordinates, no
//! two edges touching or crossing, decided with exact orientation predicates from `robust`) and
//! orients each polygon by its nesting depth: a polygon inside an even number of others is an
//! outer boundary (made counter-clockwise), inside an odd number a hole (made clockwise).
//! Consecutive repeated points, and a closing point equal to the first, are dropped.

use super::error::CurveError;
use glam::DVec2;

/// Disjoint simple closed polygons; outer boundaries counter-clockwise, holes clockwise.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shape {
    /// The polygons, each a closed loop of vertices (the last connects back to the first).
    pub polygons: Vec<Vec<DVec2>>,
}

/// Signed area of one closed polygon (shoelace; positive when counter-clockwise).
pub(crate) fn polygon_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    let mut a = 0.0;
    for i in 0..n {
        a += p[i].perp_dot(p[(i + 1) % n]);
    }
    0.5 * a
}

/// Even-odd point-in-polygon test for one closed polygon.
pub(crate) fn point_in_polygon(p: &[DVec2], q: DVec2) -> bool {
    let n = p.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (p[i], p[j]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if q.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

impl Shape {
    /// Checks and orients polygons given in any orientation (see the module doc).
    ///
    /// # Errors
    /// [`CurveError::Empty`], [`CurveError::TooFewPoints`], [`CurveError::NonFinite`] or
    /// [`CurveError::SelfIntersecting`].
    pub fn new(polygons: Vec<Vec<DVec2>>) -> Result<Shape, CurveError> {
        if polygons.is_empty() {
            return Err(CurveError::Empty);
        }
        let mut out = Vec::with_capacity(polygons.len());
        for (pi, poly) in polygons.into_iter().enumerate() {
            for (vi, v) in poly.iter().enumerate() {
                if !v.is_finite() {
                    return Err(CurveError::NonFinite {
                        polygon: pi,
                        vertex: vi,
                    });
                }
            }
            let mut clean: Vec<DVec2> = Vec::with_capacity(poly.len());
            for v in poly {
                if clean.last() != Some(&v) {
                    clean.push(v);
                }
            }
            while clean.len() > 1 && clean.first() == clean.last() {
                clean.pop();
            }
            if clean.len() < 3 {
                return Err(CurveError::TooFewPoints {
                    polygon: pi,
                    count: clean.len(),
                });
            }
            out.push(clean);
        }
        let shape = Shape { polygons: out };
        shape.check_simple()?;
        Ok(shape.oriented())
    }

    /// Wraps polygons that are known to be valid and oriented (no check).
    pub fn from_oriented(polygons: Vec<Vec<DVec2>>) -> Shape {
        Shape { polygons }
    }

    /// Reorients each polygon by nesting depth (outer counter-clockwise, holes clockwise).
    fn oriented(mut self) -> Shape {
        let depths: Vec<usize> = (0..self.polygons.len())
            .map(|i| {
                let q = self.polygons[i][0];
                (0..self.polygons.len())
                    .filter(|&j| j != i && point_in_polygon(&self.polygons[j], q))
                    .count()
            })
            .collect();
        for (poly, depth) in self.polygons.iter_mut().zip(depths) {
            let ccw = polygon_area(poly) > 0.0;
            if ccw != (depth % 2 == 0) {
                poly.reverse();
            }
        }
        self
    }

    /// Enclosed area (outer areas minus hole areas), for an oriented shape.
    pub fn area(&self) -> f64 {
        self.polygons.iter().map(|p| polygon_area(p)).sum()
    }

    /// Total number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.polygons.iter().map(Vec::len).sum()
    }

    /// Total boundary length.
    pub fn perimeter(&self) -> f64 {
        self.edges().map(|(a, b)| a.distance(b)).sum()
    }

    /// Mean edge length over all polygons (0 for an empty shape).
    pub fn mean_edge_length(&self) -> f64 {
        let n = self.vertex_count();
        if n == 0 {
            0.0
        } else {
            self.perimeter() / n as f64
        }
    }

    /// Shortest edge length.
    pub fn min_edge_length(&self) -> f64 {
        self.edges()
            .map(|(a, b)| a.distance(b))
            .fold(f64::INFINITY, f64::min)
    }

    /// All edges `(v_i, v_{i+1})`, polygon by polygon.
    pub fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        self.polygons.iter().flat_map(|p| {
            let n = p.len();
            (0..n).map(move |i| (p[i], p[(i + 1) % n]))
        })
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn bounding_box(&self) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for p in self.polygons.iter().flatten() {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        (lo, hi)
    }

    /// Whether `q` is inside the shape (even-odd over all polygons).
    pub fn contains(&self, q: DVec2) -> bool {
        self.polygons
            .iter()
            .filter(|p| point_in_polygon(p, q))
            .count()
            % 2
            == 1
    }

    /// Distance from `q` to the nearest point of the shape's boundary.
    pub fn boundary_distance(&self, q: DVec2) -> f64 {
        self.edges()
            .map(|(a, b)| segment_distance(q, a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Checks that no two edges touch or cross (adjacent edges may only share their common vertex).
    ///
    /// Edges are bucketed on a uniform grid of about the mean edge length, so the check costs
    /// O(n) for evenly spaced polygons.
    ///
    /// # Errors
    /// [`CurveError::SelfIntersecting`] naming the first pair found (in a deterministic order).
    pub fn check_simple(&self) -> Result<(), CurveError> {
        // (polygon, edge index, a, b, polygon length)
        let mut segs: Vec<(usize, usize, DVec2, DVec2, usize)> = Vec::new();
        for (pi, p) in self.polygons.iter().enumerate() {
            let n = p.len();
            for i in 0..n {
                segs.push((pi, i, p[i], p[(i + 1) % n], n));
            }
        }
        if segs.is_empty() {
            return Ok(());
        }
        let (lo, hi) = self.bounding_box();
        let ext = (hi - lo).max(DVec2::splat(1e-300));
        let target = (segs.len() as f64).sqrt().clamp(1.0, 2048.0);
        let cell = (ext.x.max(ext.y) / target)
            .max(self.mean_edge_length())
            .max(1e-300);
        let nx = ((ext.x / cell).floor() as usize + 1).min(4096);
        let ny = ((ext.y / cell).floor() as usize + 1).min(4096);
        let cell_of = |v: f64, lo: f64, n: usize| -> usize {
            (((v - lo) / cell).floor().max(0.0) as usize).min(n - 1)
        };
        let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
        for (k, s) in segs.iter().enumerate() {
            let (x0, x1) = (
                cell_of(s.2.x.min(s.3.x), lo.x, nx),
                cell_of(s.2.x.max(s.3.x), lo.x, nx),
            );
            let (y0, y1) = (
                cell_of(s.2.y.min(s.3.y), lo.y, ny),
                cell_of(s.2.y.max(s.3.y), lo.y, ny),
            );
            for cy in y0..=y1 {
                for cx in x0..=x1 {
                    buckets[cy * nx + cx].push(k as u32);
                }
            }
        }
        for b in &buckets {
            for (ia, &ka) in b.iter().enumerate() {
                for &kb in &b[ia + 1..] {
                    let (sa, sb) = (&segs[ka as usize], &segs[kb as usize]);
                    if let Some(q) = edges_conflict(sa, sb) {
                        let (sa, sb) = if (sa.0, sa.1) <= (sb.0, sb.1) {
                            (sa, sb)
                        } else {
                            (sb, sa)
                        };
                        return Err(CurveError::SelfIntersecting {
                            polygon_a: sa.0,
                            edge_a: sa.1,
                            polygon_b: sb.0,
                            edge_b: sb.1,
                            x: q.x,
                            y: q.y,
                        });
                    }
                }
            }
        }
        Ok(())
    }
}

/// Distance from `q` to the segment `[a, b]`.
pub(crate) fn segment_distance(q: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let t = if l2 > 0.0 {
        ((q - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    q.distance(a + t * d)
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// `c` (collinear with `[a, b]`) lies within the segment's bounding box.
fn on_segment(a: DVec2, b: DVec2, c: DVec2) -> bool {
    c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
}

/// Whether two closed segments share a point (exact).
fn segments_meet(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return true;
    }
    (o1 == 0.0 && on_segment(a, b, c))
        || (o2 == 0.0 && on_segment(a, b, d))
        || (o3 == 0.0 && on_segment(c, d, a))
        || (o4 == 0.0 && on_segment(c, d, b))
}

/// A point where two edges of the shape meet improperly, if they do.
fn edges_conflict(
    sa: &(usize, usize, DVec2, DVec2, usize),
    sb: &(usize, usize, DVec2, DVec2, usize),
) -> Option<DVec2> {
    let (pa, ia, a0, a1, n) = *sa;
    let (pb, ib, b0, b1, _) = *sb;
    if pa == pb {
        let next = (ia + 1) % n == ib;
        let prev = (ib + 1) % n == ia;
        if next || prev {
            if n == 3 && next && prev {
                return None;
            }
            // Adjacent edges share one vertex; they conflict only if they fold back on each other.
            let (p, shared, q) = if next { (a0, a1, b1) } else { (b0, b1, a1) };
            if orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0 {
                return Some(shared);
            }
            return None;
        }
    }
    if segments_meet(a0, a1, b0, b1) {
        Some(0.5 * (a0 + a1))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn orients_outer_ccw_and_holes_cw() {
        let outer = vec![v(0., 0.), v(0., 4.), v(4., 4.), v(4., 0.)]; // clockwise given
        let hole = vec![v(1., 1.), v(3., 1.), v(3., 3.), v(1., 3.)]; // ccw given
        let s = Shape::new(vec![outer, hole]).unwrap();
        assert!(polygon_area(&s.polygons[0]) > 0.0);
        assert!(polygon_area(&s.polygons[1]) < 0.0);
        assert!((s.area() - 12.0).abs() < 1e-12);
        assert!(s.contains(v(0.5, 0.5)) && !s.contains(v(2.0, 2.0)));
    }

    #[test]
    fn rejects_bow_tie_fold_and_overlap() {
        let bow = vec![v(0., 0.), v(1., 1.), v(1., 0.), v(0., 1.)];
        assert!(matches!(
            Shape::new(vec![bow]),
            Err(CurveError::SelfIntersecting { .. })
        ));
        let fold = vec![v(0., 0.), v(2., 0.), v(1., 0.), v(1., 1.)];
        assert!(Shape::new(vec![fold]).is_err());
        let a = vec![v(0., 0.), v(2., 0.), v(2., 2.), v(0., 2.)];
        let b = vec![v(1., 1.), v(3., 1.), v(3., 3.), v(1., 3.)];
        assert!(Shape::new(vec![a, b]).is_err());
        assert!(matches!(
            Shape::new(vec![vec![v(0., 0.), v(1., 0.), v(0., 0.)]]),
            Err(CurveError::TooFewPoints { count: 2, .. })
        ));
    }
}
