//! Signed distance on a grid: reinitialisation of a level-set function, and the signed distance
//! to a shape.
//!
//! Both keep the zero contour and replace the field by the signed distance to it (positive
//! inside). Nodes within two cells of the contour get the exact Euclidean distance to its
//! segments (from [`super::marching_squares`] for a level-set field, the polygon edges for a
//! shape); the others are filled by the fast sweeping method (Zhao 2005) for `|∇d| = 1`, with the
//! Godunov upwind update `d = min(a, b) + dx` if `|a − b| ≥ dx`, else
//! `(a + b + √(2dx² − (a − b)²))/2`, over the four sweep orders, twice. Sweeps run in a fixed
//! order, so the result is deterministic. Since the near-contour distances are exact to the
//! piecewise-linear contour, reinitialisation moves the zero contour by `O(dx²)` only.

use super::fidelity::InsideTest;
use super::grid::Grid;
use super::marching::marching_squares;
use super::shape::{segment_distance, Shape};
use glam::DVec2;

/// Unsigned distance to `segs` on the grid (exact within 2 cells, fast sweeping elsewhere).
fn unsigned_distance(grid: &Grid, segs: &[(DVec2, DVec2)]) -> Vec<f64> {
    let (nx, ny, dx) = (grid.nx, grid.ny, grid.dx);
    let mut d = vec![f64::INFINITY; nx * ny];
    let r = 2.0 * dx;
    for &(a, b) in segs {
        let lo = (a.min(b) - DVec2::splat(r) - grid.origin) / dx;
        let hi = (a.max(b) + DVec2::splat(r) - grid.origin) / dx;
        let i0 = lo.x.ceil().max(0.0) as usize;
        let j0 = lo.y.ceil().max(0.0) as usize;
        let i1 = (hi.x.floor().max(-1.0) + 1.0).min(nx as f64) as usize;
        let j1 = (hi.y.floor().max(-1.0) + 1.0).min(ny as f64) as usize;
        for j in j0..j1 {
            for i in i0..i1 {
                let q = grid.point(i, j);
                let k = j * nx + i;
                let dist = segment_distance(q, a, b);
                if dist < d[k] {
                    d[k] = dist;
                }
            }
        }
    }
    let fixed: Vec<bool> = d.iter().map(|&v| v <= r).collect();
    for _ in 0..2 {
        for dir in 0..4 {
            for jj in 0..ny {
                let j = if dir & 2 == 0 { jj } else { ny - 1 - jj };
                for ii in 0..nx {
                    let i = if dir & 1 == 0 { ii } else { nx - 1 - ii };
                    let k = j * nx + i;
                    if fixed[k] {
                        continue;
                    }
                    let a = f64::min(
                        if i > 0 { d[k - 1] } else { f64::INFINITY },
                        if i + 1 < nx { d[k + 1] } else { f64::INFINITY },
                    );
                    let b = f64::min(
                        if j > 0 { d[k - nx] } else { f64::INFINITY },
                        if j + 1 < ny { d[k + nx] } else { f64::INFINITY },
                    );
                    if !a.is_finite() && !b.is_finite() {
                        continue;
                    }
                    let cand = if (a - b).abs() >= dx {
                        a.min(b) + dx
                    } else {
                        0.5 * (a + b + (2.0 * dx * dx - (a - b) * (a - b)).sqrt())
                    };
                    if cand < d[k] {
                        d[k] = cand;
                    }
                }
            }
        }
    }
    d
}

/// Replaces `grid` by the signed distance to its zero contour (positive where it was positive).
/// A field with no zero crossing is left unchanged.
pub fn reinitialise(grid: &mut Grid) {
    let contour = marching_squares(grid, 0.0);
    let segs: Vec<(DVec2, DVec2)> = contour.edges().collect();
    if segs.is_empty() {
        return;
    }
    let d = unsigned_distance(grid, &segs);
    for (v, dist) in grid.values.iter_mut().zip(d) {
        *v = if *v > 0.0 { dist } else { -dist };
    }
}

/// The signed distance to `shape` (positive inside) on an `nx × ny` grid.
pub fn signed_distance_to_shape(
    shape: &Shape,
    nx: usize,
    ny: usize,
    origin: DVec2,
    dx: f64,
) -> Grid {
    let mut g = Grid::new(nx, ny, origin, dx, 0.0);
    let segs: Vec<(DVec2, DVec2)> = shape.edges().collect();
    let d = unsigned_distance(&g, &segs);
    let t = InsideTest::new(shape);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            g.values[k] = if t.contains(g.point(i, j)) {
                d[k]
            } else {
                -d[k]
            };
        }
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reinitialised_circle_is_a_distance() {
        let n = 61;
        let mut g = Grid::new(n, n, DVec2::splat(-3.0), 0.1, 0.0);
        for j in 0..n {
            for i in 0..n {
                let r = g.point(i, j).length();
                g.values[j * n + i] = (1.0 - r) * (1.0 + 2.0 * r * r); // same zero set, not a distance
            }
        }
        reinitialise(&mut g);
        for j in 0..n {
            for i in 0..n {
                let exact = 1.0 - g.point(i, j).length();
                let err = (g.at(i, j) - exact).abs();
                // Fast sweeping is first order away from the contour.
                assert!(err < 0.02 + 0.05 * exact.abs(), "{err} at {i},{j}");
            }
        }
    }
}
