//! The spread of a mesh's face normals between neighbours.
//!
//! For every edge with exactly two faces `f, g` of positive area, `d = ‖n_f − n_g‖` is the
//! distance between their unit normals (a chord of the unit sphere: `2 sin(θ/2)` for the
//! dihedral deviation `θ`). The spread is the median of `d` over those edges:
//!
//! ```text
//! s = median_{edges e = (f, g)} ‖n_f − n_g‖        (dimensionless, 0 ≤ s ≤ 2)
//! ```
//!
//! On a noisy mesh `s` grows with the noise (about `1.5 σ/h` for Gaussian offsets of `σ` along
//! the normals on a regular triangulation), and on a clean one it measures how far the surface
//! turns from face to face; creases are a minority of the edges and do not move the median.
//! It is the scale of the normal differences that a bilateral range kernel sees.

use crate::mesh::{Mesh, Topology};
use glam::DVec3;

/// The median normal distance [`s`](self) over the interior manifold edges of `mesh` whose two
/// faces have positive area; 0 when there is no such edge.
pub fn median_adjacent_normal_distance(mesh: &Mesh) -> f64 {
    normal_spread(mesh.positions(), mesh.faces(), mesh.topology())
}

/// [`median_adjacent_normal_distance`] of the surface with vertices at `positions` over the
/// connectivity `faces` / `topo` (those of the mesh they belong to).
pub fn normal_spread(positions: &[DVec3], faces: &[[u32; 3]], topo: &Topology) -> f64 {
    let normals: Vec<Option<DVec3>> = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| positions[v as usize]);
            let n = (b - a).cross(c - a);
            let l = n.length();
            (l > 0.0 && l.is_finite()).then(|| n / l)
        })
        .collect();
    let mut d: Vec<f64> = (0..topo.edges.len())
        .filter_map(|e| match topo.faces_of_edge(e) {
            [a, b] => match (normals[*a as usize], normals[*b as usize]) {
                (Some(na), Some(nb)) => Some((na - nb).length()),
                _ => None,
            },
            _ => None,
        })
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    let (_, median, _) = d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    *median
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn flat_faces_have_no_spread_and_creases_do_not_move_the_median() {
        // a subdivided cube: every edge but the 12·n crease edges joins coplanar faces
        let s = median_adjacent_normal_distance(&shapes::cube(12));
        assert!(s < 1e-12, "{s}");
    }

    #[test]
    fn the_spread_of_a_regular_prism_is_its_chord() {
        // an n-sided prism of unit height has only its side faces' edges with a
        // turning normal: ‖n_f − n_g‖ = 2 sin(π/n) across the vertical edges, 0 within a side
        // (two triangles per side), and the caps are flat; with most edges vertical the
        // median is the chord
        let n = 24usize;
        let mut p = Vec::new();
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            p.push(glam::DVec3::new(a.cos(), a.sin(), 0.0));
            p.push(glam::DVec3::new(a.cos(), a.sin(), 0.05));
        }
        let mut f = Vec::new();
        for k in 0..n {
            let (a, b) = (2 * k as u32, 2 * ((k + 1) % n) as u32);
            f.push([a, b, b + 1]);
            f.push([a, b + 1, a + 1]);
        }
        let m = Mesh::new(p, f).unwrap();
        let s = median_adjacent_normal_distance(&m);
        let chord = 2.0 * (std::f64::consts::PI / n as f64).sin();
        assert!((s - chord).abs() < 1e-12, "{s} vs {chord}");
    }

    #[test]
    fn the_spread_grows_with_the_noise_and_does_not_depend_on_units() {
        let cube = shapes::cube(20);
        let mut last = 0.0;
        for sigma in [0.05, 0.1, 0.2, 0.4] {
            let noisy = shapes::add_normal_noise(&cube, sigma, 3);
            let s = median_adjacent_normal_distance(&noisy);
            assert!(s > last, "σ {sigma}: {s} ≤ {last}");
            last = s;
            let mut big = noisy.clone();
            big.transform(1000.0, glam::DVec3::new(3.0, -2.0, 7.0));
            let t = median_adjacent_normal_distance(&big);
            assert!((s - t).abs() < 1e-9, "{s} vs {t} in other units");
        }
    }
}
