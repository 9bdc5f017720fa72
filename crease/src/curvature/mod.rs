//! Discrete curvatures (TEMPORARY minimal version, to be replaced by the full module).
//!
//! Only what picture colouring needs: the angle defect `k_G,i = 2π − Θ_i` (paper eq. 18,
//! integrated Gaussian curvature in radians) per interior vertex, and, as a TEMPORARY stand-in for
//! the Banchoff–Kühnel `|κ|_i` of eq. 20, its absolute value `|k_G,i|` (a lower bound of `|κ|_i`,
//! equal to it at convex and saddle-free vertices). Vertices that are not interior get NaN.

use crate::mesh::{Mesh, VertexKind};

/// Per-vertex curvatures (radians, integrated over the vertex's star); NaN where not interior.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VertexCurvatures {
    /// TEMPORARY: `|k_G|` standing in for the Banchoff–Kühnel `|κ|`.
    pub k_abs: Vec<f64>,
    /// Angle defect `2π − Θ` (eq. 18).
    pub k_gauss: Vec<f64>,
}

/// TEMPORARY: angle defects and their absolute values, see the module documentation.
pub fn vertex_curvatures(mesh: &Mesh) -> VertexCurvatures {
    let n = mesh.num_vertices();
    let mut theta = vec![0.0; n];
    for f in 0..mesh.num_faces() {
        let p = mesh.triangle(f);
        let ids = mesh.faces()[f];
        for k in 0..3 {
            let (a, b, c) = (p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            theta[ids[k] as usize] += (b - a).angle_between(c - a);
        }
    }
    let kind = &mesh.topology().kind;
    let k_gauss: Vec<f64> = (0..n)
        .map(|v| match kind[v] {
            VertexKind::Interior => std::f64::consts::TAU - theta[v],
            _ => f64::NAN,
        })
        .collect();
    VertexCurvatures {
        k_abs: k_gauss.iter().map(|k| k.abs()).collect(),
        k_gauss,
    }
}
