//! Per-vertex curvatures Θ, k_G, Φ, k⁺, k⁻, |κ| (eqs. 18–20) and their totals.

use super::star_hull::{angle_between, hull_angle, star_hull, HullScratch};
use crate::mesh::{Mesh, VertexKind};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::TAU;

/// Curvatures of one vertex (radians, integrated). See the module docs of [`crate::curvature`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VertexCurvature {
    /// Total angle Θ.
    pub theta: f64,
    /// Hull angle Φ (NaN unless interior).
    pub phi: f64,
    /// Angle defect 2π − Θ.
    pub k_gauss: f64,
    /// Positive curvature 2π − Φ (NaN unless interior).
    pub k_plus: f64,
    /// Negative curvature Θ − Φ (NaN unless interior).
    pub k_minus: f64,
    /// Absolute curvature k⁺ + k⁻ (NaN unless interior).
    pub k_abs: f64,
}

/// Per-vertex curvatures of a whole mesh, in vertex order.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct VertexCurvatures {
    /// Whether each vertex is interior (closed manifold star) and so counted in the totals.
    pub interior: Vec<bool>,
    /// Θ per vertex.
    pub theta: Vec<f64>,
    /// Φ per vertex (NaN unless interior).
    pub phi: Vec<f64>,
    /// k_G per vertex.
    pub k_gauss: Vec<f64>,
    /// k⁺ per vertex (NaN unless interior).
    pub k_plus: Vec<f64>,
    /// k⁻ per vertex (NaN unless interior).
    pub k_minus: Vec<f64>,
    /// |κ| per vertex (NaN unless interior).
    pub k_abs: Vec<f64>,
    /// Totals over interior vertices.
    pub totals: CurvatureTotals,
}

/// Totals over the interior vertices (radians).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct CurvatureTotals {
    /// Number of vertices summed over.
    pub interior_vertices: usize,
    /// E18 = Σ k_G.
    pub e18: f64,
    /// E19 = Σ |k_G| (naive energy).
    pub e19: f64,
    /// E20 = Σ |κ| (Banchoff–Kühnel energy).
    pub e20: f64,
    /// Σ k⁺.
    pub k_plus: f64,
    /// Σ k⁻.
    pub k_minus: f64,
}

/// Θ of vertex `v` from its faces.
fn total_angle(mesh: &Mesh, v: usize) -> f64 {
    let p = mesh.positions();
    let c = p[v];
    mesh.topology()
        .faces_of(v)
        .iter()
        .map(|&f| {
            let face = mesh.faces()[f as usize];
            let k = face.iter().position(|&x| x as usize == v).unwrap_or(0);
            let a = p[face[(k + 1) % 3] as usize];
            let b = p[face[(k + 2) % 3] as usize];
            angle_between(a - c, b - c)
        })
        .sum()
}

/// Curvatures of vertex `v`, with caller-provided buffers.
pub fn vertex_curvature(
    mesh: &Mesh,
    v: usize,
    ring_pos: &mut Vec<DVec3>,
    hull: &mut Vec<u32>,
    scratch: &mut HullScratch,
) -> VertexCurvature {
    let theta = total_angle(mesh, v);
    let k_gauss = TAU - theta;
    let topo = mesh.topology();
    if topo.kind[v] != VertexKind::Interior {
        return VertexCurvature {
            theta,
            phi: f64::NAN,
            k_gauss,
            k_plus: f64::NAN,
            k_minus: f64::NAN,
            k_abs: f64::NAN,
        };
    }
    let c = mesh.positions()[v];
    ring_pos.clear();
    ring_pos.extend(topo.ring(v).iter().map(|&u| mesh.positions()[u as usize]));
    let pointed = star_hull(c, ring_pos, hull, scratch);
    let phi = hull_angle(c, ring_pos, hull, pointed);
    let k_plus = TAU - phi;
    let k_minus = theta - phi;
    VertexCurvature {
        theta,
        phi,
        k_gauss,
        k_plus,
        k_minus,
        k_abs: k_plus + k_minus,
    }
}

/// Curvatures of every vertex, computed in parallel (the result does not depend on the number of
/// threads), and their totals over interior vertices.
pub fn vertex_curvatures(mesh: &Mesh) -> VertexCurvatures {
    let topo = mesh.topology();
    let per: Vec<VertexCurvature> = (0..mesh.num_vertices())
        .into_par_iter()
        .map_init(
            || (Vec::new(), Vec::new(), HullScratch::default()),
            |(r, h, s), v| vertex_curvature(mesh, v, r, h, s),
        )
        .collect();
    let mut out = VertexCurvatures {
        interior: (0..mesh.num_vertices())
            .map(|v| topo.is_interior(v))
            .collect(),
        ..Default::default()
    };
    let mut t = CurvatureTotals::default();
    for (v, c) in per.iter().enumerate() {
        out.theta.push(c.theta);
        out.phi.push(c.phi);
        out.k_gauss.push(c.k_gauss);
        out.k_plus.push(c.k_plus);
        out.k_minus.push(c.k_minus);
        out.k_abs.push(c.k_abs);
        if out.interior[v] {
            t.interior_vertices += 1;
            t.e18 += c.k_gauss;
            t.e19 += c.k_gauss.abs();
            t.e20 += c.k_abs;
            t.k_plus += c.k_plus;
            t.k_minus += c.k_minus;
        }
    }
    out.totals = t;
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use std::f64::consts::PI;

    #[test]
    fn convex_shapes_have_e20_four_pi() {
        for m in [
            shapes::cube(4),
            shapes::icosphere(3),
            shapes::tetrahedron(),
            shapes::dodecahedron(),
        ] {
            let c = vertex_curvatures(&m);
            assert!((c.totals.e18 - 4.0 * PI).abs() < 1e-9);
            assert!((c.totals.e20 - 4.0 * PI).abs() < 1e-9, "{}", c.totals.e20);
        }
    }

    #[test]
    fn folded_cube_fools_the_naive_energy() {
        let c = vertex_curvatures(&shapes::folded_cube(0.3));
        assert!((c.totals.e19 - 4.0 * PI).abs() < 1e-12, "{}", c.totals.e19);
        assert!(c.totals.e20 > 4.0 * PI + 0.1, "{}", c.totals.e20);
    }

    #[test]
    fn torus_of_revolution_is_tight() {
        let c = vertex_curvatures(&shapes::torus(2.0, 0.7, 48, 24));
        assert!(c.totals.e18.abs() < 1e-9);
        assert!((c.totals.e20 - 8.0 * PI).abs() < 1e-6, "{}", c.totals.e20);
    }
}
