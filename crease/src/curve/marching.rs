//! Marching squares: the `level` contour of a grid field as closed polygons.
//!
//! Each grid cell (four neighbouring nodes) with corners on both sides of the level gets one
//! segment, or two at a saddle, with end points linearly interpolated on the cell's edges.
//! Segments are directed so that `{value > level}` lies on their left, so the traced loops are
//! counter-clockwise around regions above the level and clockwise around holes (the [`Shape`]
//! convention, in the grid's coordinates). Saddles are resolved by the mean of the four corners:
//! above the level joins the two high corners. The grid is surrounded by a ring of virtual nodes
//! below the level, so every contour closes (half a cell outside the grid where the region
//! touches its border). Nodes exactly at the level count as below. Links between segments use
//! edge indices in vectors (no hashing), so the output order is deterministic.

use super::grid::Grid;
use super::shape::Shape;
use glam::DVec2;

const NONE: u32 = u32::MAX;

/// The `level` contour of `grid` (see the module doc). Loops with fewer than 3 distinct points
/// are dropped.
pub fn marching_squares(grid: &Grid, level: f64) -> Shape {
    let (nx, ny) = (grid.nx, grid.ny);
    // Padded node (I, J) = real (I − 1, J − 1).
    let w = nx + 2;
    let h = ny + 2;
    let val = |pi: usize, pj: usize| -> Option<f64> {
        if pi == 0 || pj == 0 || pi > nx || pj > ny {
            None
        } else {
            Some(grid.at(pi - 1, pj - 1))
        }
    };
    let above = |pi: usize, pj: usize| val(pi, pj).is_some_and(|v| v > level);
    let pos = |pi: usize, pj: usize| -> DVec2 {
        grid.origin + grid.dx * DVec2::new(pi as f64 - 1.0, pj as f64 - 1.0)
    };
    // Edge ids: horizontal (I,J)-(I+1,J) = 2(J w + I); vertical (I,J)-(I,J+1) = 2(J w + I) + 1.
    let hid = |pi: usize, pj: usize| (2 * (pj * w + pi)) as u32;
    let vid = |pi: usize, pj: usize| (2 * (pj * w + pi) + 1) as u32;
    let crossing = |id: u32| -> DVec2 {
        let k = (id / 2) as usize;
        let (pi, pj) = (k % w, k / w);
        let (qi, qj) = if id % 2 == 0 {
            (pi + 1, pj)
        } else {
            (pi, pj + 1)
        };
        let (a, b) = (pos(pi, pj), pos(qi, qj));
        match (val(pi, pj), val(qi, qj)) {
            (Some(va), Some(vb)) => {
                let t = ((level - va) / (vb - va)).clamp(0.0, 1.0);
                a.lerp(b, t)
            }
            _ => a.lerp(b, 0.5),
        }
    };
    let mut next = vec![NONE; 2 * w * h];
    for pj in 0..h - 1 {
        for pi in 0..w - 1 {
            let b = [
                above(pi, pj),
                above(pi + 1, pj),
                above(pi + 1, pj + 1),
                above(pi, pj + 1),
            ];
            if b.iter().all(|&x| x) || b.iter().all(|&x| !x) {
                continue;
            }
            // Cell edges counter-clockwise: bottom, right, top, left; edge k joins corners k, k+1.
            let edges = [hid(pi, pj), vid(pi + 1, pj), hid(pi, pj + 1), vid(pi, pj)];
            let outs: Vec<usize> = (0..4).filter(|&k| b[k] && !b[(k + 1) % 4]).collect();
            let ins: Vec<usize> = (0..4).filter(|&k| !b[k] && b[(k + 1) % 4]).collect();
            let join_high = if outs.len() == 2 {
                let vals = [
                    val(pi, pj),
                    val(pi + 1, pj),
                    val(pi + 1, pj + 1),
                    val(pi, pj + 1),
                ];
                if vals.iter().all(Option::is_some) {
                    vals.iter().map(|v| v.unwrap()).sum::<f64>() / 4.0 > level
                } else {
                    false
                }
            } else {
                false
            };
            for &o in &outs {
                // The matching "in" edge: the next one counter-clockwise when the high corners
                // are joined through the cell, else the previous one (clockwise).
                let step = if join_high { 1 } else { 3 };
                let mut k = (o + step) % 4;
                while !ins.contains(&k) {
                    k = (k + step) % 4;
                }
                next[edges[o] as usize] = edges[k];
            }
        }
    }
    let mut polygons = Vec::new();
    let mut visited = vec![false; next.len()];
    for start in 0..next.len() {
        if next[start] == NONE || visited[start] {
            continue;
        }
        let mut loop_pts: Vec<DVec2> = Vec::new();
        let mut cur = start;
        while !visited[cur] && next[cur] != NONE {
            visited[cur] = true;
            let p = crossing(cur as u32);
            if loop_pts.last() != Some(&p) {
                loop_pts.push(p);
            }
            cur = next[cur] as usize;
        }
        while loop_pts.len() > 1 && loop_pts.first() == loop_pts.last() {
            loop_pts.pop();
        }
        if loop_pts.len() >= 3 {
            polygons.push(loop_pts);
        }
    }
    Shape::from_oriented(polygons)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_contour_is_ccw_and_close_to_the_circle() {
        let n = 41;
        let mut g = Grid::new(n, n, DVec2::splat(-2.0), 0.1, 0.0);
        for j in 0..n {
            for i in 0..n {
                g.values[j * n + i] = 1.0 - g.point(i, j).length();
            }
        }
        let s = marching_squares(&g, 0.0);
        assert_eq!(s.polygons.len(), 1);
        assert!((s.area() - std::f64::consts::PI).abs() < 0.02);
        for v in &s.polygons[0] {
            assert!((v.length() - 1.0).abs() < 0.01);
        }
        // Negated field: the region outside the circle, whose contour inside the grid is a hole.
        for v in &mut g.values {
            *v = -*v;
        }
        let s = marching_squares(&g, 0.0);
        assert_eq!(s.polygons.len(), 2);
        assert!((s.area() - (4.1 * 4.1 - std::f64::consts::PI)).abs() < 0.05);
    }
}
