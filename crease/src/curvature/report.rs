//! A serialisable summary of a mesh's discrete curvatures (counts and the totals E18, E19, E20 of
//! eqs. 18–20, in radians), as printed by the command line.
//!
//! The totals run over interior vertices only (closed manifold fans); boundary, non-manifold and
//! isolated vertices are counted here but excluded from every sum.

use super::VertexCurvatures;
use crate::mesh::Mesh;
use std::f64::consts::TAU;

/// Counts and curvature totals of one mesh. Angles in radians (integrated curvature).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurvatureReport {
    /// Number of vertices (including unreferenced ones).
    pub vertices: usize,
    /// Number of triangles.
    pub faces: usize,
    /// Euler characteristic `V − E + F` over referenced vertices.
    pub euler_characteristic: i64,
    /// Number of connected components (of faces).
    pub components: usize,
    /// Vertices on a boundary loop (excluded from the sums).
    pub boundary_vertices: usize,
    /// Non-manifold vertices (excluded from the sums).
    pub non_manifold_vertices: usize,
    /// Vertices no face uses (excluded from the sums).
    pub isolated_vertices: usize,
    /// Interior vertices, the ones summed over.
    pub interior_vertices: usize,
    /// Whether the mesh is a closed, consistently oriented manifold.
    pub closed: bool,
    /// `E18 = Σ k_G` (equals `2πχ` on a closed mesh).
    pub e18: f64,
    /// `E19 = Σ |k_G|`, the naive energy (eq. 19).
    pub e19: f64,
    /// `E20 = Σ |κ|`, the Banchoff–Kühnel energy (eq. 20).
    pub e20: f64,
    /// `Σ k⁺`.
    pub k_plus: f64,
    /// `Σ k⁻`.
    pub k_minus: f64,
    /// `2π(4C − χ)` for `C` components, the sum of `2π(4 − χ_i)` over them: the least E20 of a
    /// closed surface with these components (reached exactly by tight surfaces); meaningful when
    /// `closed`.
    pub e20_lower_bound: f64,
    /// Vertices merged into a coincident boundary vertex (a mesh split along seams,
    /// [`crate::mesh::weld_seams`]); absent when none were.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub welded_vertices: Option<usize>,
}

/// Summarises `curvatures` (from [`super::vertex_curvatures`]`(mesh)`) with the mesh's counts.
///
/// A mesh split along seams is described welded, as [`super::vertex_curvatures`] measures it:
/// every count but `vertices` and `faces` is the welded mesh's, and `welded_vertices` says how
/// many copies were merged.
pub fn curvature_report(mesh: &Mesh, curvatures: &VertexCurvatures) -> CurvatureReport {
    // welded again only when the measurement was (the check is not repeated otherwise)
    let welded = (curvatures.welded_vertices > 0)
        .then(|| crate::mesh::weld_seams(mesh))
        .flatten();
    let t = welded.as_ref().map_or(mesh, |w| &w.mesh).topology();
    let chi = t.euler_characteristic;
    CurvatureReport {
        vertices: mesh.num_vertices(),
        faces: mesh.num_faces(),
        euler_characteristic: chi,
        components: t.num_components,
        boundary_vertices: t.num_boundary_vertices(),
        non_manifold_vertices: t.num_non_manifold_vertices(),
        isolated_vertices: t.unreferenced_vertices,
        interior_vertices: curvatures.totals.interior_vertices,
        // a mesh without faces has no surface, closed or open
        closed: mesh.num_faces() > 0 && t.is_closed_manifold(),
        e18: curvatures.totals.e18,
        e19: curvatures.totals.e19,
        e20: curvatures.totals.e20,
        k_plus: curvatures.totals.k_plus,
        k_minus: curvatures.totals.k_minus,
        e20_lower_bound: TAU * (4 * t.num_components as i64 - chi) as f64,
        welded_vertices: welded.map(|w| w.merged),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curvature::vertex_curvatures;
    use crate::shapes;

    #[test]
    fn report_counts_an_open_patch() {
        let m = shapes::cone_patch(10, 0.3);
        let r = curvature_report(&m, &vertex_curvatures(&m));
        assert_eq!((r.vertices, r.faces), (11, 10));
        assert_eq!((r.boundary_vertices, r.interior_vertices), (10, 1));
        assert_eq!(r.euler_characteristic, 1);
        assert!(!r.closed);
        let torus = shapes::torus(2.0, 0.7, 12, 8);
        let r = curvature_report(&torus, &vertex_curvatures(&torus));
        assert!(r.closed && r.boundary_vertices == 0 && r.components == 1);
        assert_eq!(r.e20_lower_bound, 4.0 * TAU);
    }

    #[test]
    fn the_bound_of_several_components_is_the_sum_of_theirs() {
        // two spheres and a torus: χ = 2 + 2 + 0, bound 2π(4 − 2) · 2 + 2π(4 − 0) = 16π
        let parts = [
            (shapes::icosphere(2), glam::DVec3::ZERO),
            (shapes::icosphere(1), glam::DVec3::new(5.0, 0.0, 0.0)),
            (
                shapes::torus(2.0, 0.7, 12, 8),
                glam::DVec3::new(0.0, 9.0, 0.0),
            ),
        ];
        let (mut p, mut f) = (Vec::new(), Vec::new());
        for (m, shift) in &parts {
            let o = p.len() as u32;
            p.extend(m.positions().iter().map(|&x| x + *shift));
            f.extend(m.faces().iter().map(|t| t.map(|i| i + o)));
        }
        let m = crate::Mesh::new(p, f).unwrap();
        let r = curvature_report(&m, &vertex_curvatures(&m));
        assert_eq!((r.components, r.euler_characteristic), (3, 4));
        assert!(r.closed);
        assert!((r.e20_lower_bound - 16.0 * std::f64::consts::PI).abs() < 1e-12);
        // each component is at or above its own bound, so the sum is too
        assert!(
            r.e20 >= r.e20_lower_bound - 1e-9,
            "{} {}",
            r.e20,
            r.e20_lower_bound
        );
        // a mesh without faces has no closed surface
        let pts = crate::Mesh::new(vec![glam::DVec3::ZERO, glam::DVec3::X], Vec::new()).unwrap();
        let r = curvature_report(&pts, &vertex_curvatures(&pts));
        assert!(!r.closed);
    }
}
