//! Cotangent Laplacian and lumped mass matrix of a triangle mesh.
//!
//! # Formula
//! For an edge `ij` with opposite angles `α_ij`, `β_ij` (one per incident face; a boundary edge
//! has one), the cotangent weight is `w_ij = ½ (cot α_ij + cot β_ij)` and
//!
//! ```text
//! (L x)_i = Σ_{j ∈ N(i)} w_ij (x_j − x_i)
//! ```
//!
//! so `L_ij = w_ij`, `L_ii = −Σ_j w_ij`. This is the *integrated* (weak, finite-element)
//! Laplace–Beltrami operator: `L` is the negated P1 stiffness matrix `−∫ ∇φ_i · ∇φ_j`, hence
//! symmetric and negative semidefinite on every mesh (also with obtuse triangles, where single
//! weights may be negative), and `L·1 = 0`. The pointwise operator is `M⁻¹ L`, with `M` the mass
//! matrix; on a surface `M⁻¹ L X ≈ ΔX = −H n`, `H = κ₁ + κ₂` (so `−2/R · n` on a sphere of
//! radius R). Applied to the positions, `L X = −∇_X Area` exactly (Pinkall & Polthier 1993).
//! Units: `w` is dimensionless, `L X` is a length, `M` is an area.
//!
//! # Conventions
//! - Edge ids are those of [`crate::mesh::Topology::edges`]; faces with a repeated vertex add
//!   nothing. The cotangent is `cos/sin` of the corner angle computed as `(a·b) / |a × b|`; a
//!   degenerate (zero-area) corner has its denominator floored at `1e-12 |a||b|`, so weights stay
//!   finite (large) instead of infinite.
//! - The mass matrix is lumped (diagonal): [`MassKind::Barycentric`] gives each vertex a third of
//!   the area of each incident face; [`MassKind::Voronoi`] the mixed Voronoi area of Meyer et al.
//!   (2003) (Voronoi region for non-obtuse triangles, half / quarter of the face for obtuse ones).
//!   Both sum to the total area.
//! - Numerics are deterministic: per-face quantities are computed in parallel and accumulated in
//!   face order; `L x` is gathered row by row in a fixed neighbour order.

use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// Cotangent of the angle between `a` and `b` (corner vectors), with the floored denominator.
#[inline]
pub fn cot(a: DVec3, b: DVec3) -> f64 {
    let s = a.cross(b).length();
    let floor = 1e-12 * a.length() * b.length();
    let d = s.max(floor);
    if d == 0.0 {
        0.0
    } else {
        a.dot(b) / d
    }
}

/// Looks up edge ids from vertex pairs in [`crate::mesh::Topology::edges`] (sorted pairs).
pub(crate) struct EdgeIndex<'a> {
    edges: &'a [[u32; 2]],
    start: Vec<u32>,
}

impl<'a> EdgeIndex<'a> {
    pub(crate) fn new(num_vertices: usize, edges: &'a [[u32; 2]]) -> Self {
        let mut start = vec![0u32; num_vertices + 1];
        for e in edges {
            start[e[0] as usize + 1] += 1;
        }
        for i in 0..num_vertices {
            start[i + 1] += start[i];
        }
        EdgeIndex { edges, start }
    }

    /// Id of edge `{a, b}` (must exist).
    pub(crate) fn id(&self, a: u32, b: u32) -> usize {
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        let lo = self.start[a as usize] as usize;
        let hi = self.start[a as usize + 1] as usize;
        lo + self.edges[lo..hi]
            .binary_search_by_key(&b, |e| e[1])
            .expect("edge of a face is in the topology")
    }
}

/// The cotangent Laplacian of a mesh at its current positions (see the module docs).
#[derive(Debug, Clone)]
pub struct CotanLaplacian {
    /// Edges `[a, b]`, `a < b`, as in the mesh's topology.
    pub edges: Vec<[u32; 2]>,
    /// Weight `w_ab = ½ (cot α + cot β)` of each edge (the off-diagonal entry `L_ab = L_ba`).
    pub weights: Vec<f64>,
    /// Diagonal entries `L_ii = −Σ_j w_ij`.
    pub diagonal: Vec<f64>,
    /// CSR offsets into `adjacency`, length `n + 1`.
    adj_offsets: Vec<u32>,
    /// `(neighbour, edge id)` of each vertex, sorted by neighbour.
    adjacency: Vec<(u32, u32)>,
}

/// For every face, the three edge ids opposite its corners (`[e(b,c), e(c,a), e(a,b)]`), or
/// `None` for faces with a repeated vertex.
pub(crate) fn face_edges(mesh: &Mesh) -> Vec<Option<[u32; 3]>> {
    let topo = mesh.topology();
    let index = EdgeIndex::new(mesh.num_vertices(), &topo.edges);
    mesh.faces()
        .iter()
        .map(|&[a, b, c]| {
            if a == b || b == c || a == c {
                None
            } else {
                Some([
                    index.id(b, c) as u32,
                    index.id(c, a) as u32,
                    index.id(a, b) as u32,
                ])
            }
        })
        .collect()
}

/// Builds the vertex adjacency (neighbour, edge id), sorted by neighbour, as CSR.
fn adjacency(n: usize, edges: &[[u32; 2]]) -> (Vec<u32>, Vec<(u32, u32)>) {
    let mut offsets = vec![0u32; n + 1];
    for e in edges {
        offsets[e[0] as usize + 1] += 1;
        offsets[e[1] as usize + 1] += 1;
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    let mut fill = offsets.clone();
    let mut adj = vec![(0u32, 0u32); offsets[n] as usize];
    for (id, e) in edges.iter().enumerate() {
        for (v, w) in [(e[0], e[1]), (e[1], e[0])] {
            adj[fill[v as usize] as usize] = (w, id as u32);
            fill[v as usize] += 1;
        }
    }
    for v in 0..n {
        adj[offsets[v] as usize..offsets[v + 1] as usize].sort_unstable();
    }
    (offsets, adj)
}

impl CotanLaplacian {
    /// Assembles the Laplacian at the mesh's current positions.
    pub fn new(mesh: &Mesh) -> Self {
        let fe = face_edges(mesh);
        let topo = mesh.topology();
        let (adj_offsets, adjacency) = adjacency(mesh.num_vertices(), &topo.edges);
        let mut lap = CotanLaplacian {
            edges: topo.edges.clone(),
            weights: vec![0.0; topo.edges.len()],
            diagonal: vec![0.0; mesh.num_vertices()],
            adj_offsets,
            adjacency,
        };
        lap.update_with(mesh, &fe);
        lap
    }

    /// Re-computes the weights at the mesh's current positions (same connectivity).
    pub fn update(&mut self, mesh: &Mesh) {
        let fe = face_edges(mesh);
        self.update_with(mesh, &fe);
    }

    pub(crate) fn update_with(&mut self, mesh: &Mesh, face_edges: &[Option<[u32; 3]>]) {
        let p = mesh.positions();
        let cots: Vec<[f64; 3]> = mesh
            .faces()
            .par_iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (p[a as usize], p[b as usize], p[c as usize]);
                [cot(b - a, c - a), cot(c - b, a - b), cot(a - c, b - c)]
            })
            .collect();
        self.weights.iter_mut().for_each(|w| *w = 0.0);
        for (ct, fe) in cots.iter().zip(face_edges) {
            if let Some(fe) = fe {
                for k in 0..3 {
                    self.weights[fe[k] as usize] += 0.5 * ct[k];
                }
            }
        }
        let weights = &self.weights;
        let offs = &self.adj_offsets;
        let adj = &self.adjacency;
        self.diagonal.par_iter_mut().enumerate().for_each(|(v, d)| {
            let row = &adj[offs[v] as usize..offs[v + 1] as usize];
            *d = -row.iter().map(|&(_, e)| weights[e as usize]).sum::<f64>();
        });
    }

    /// Number of rows (vertices).
    pub fn len(&self) -> usize {
        self.diagonal.len()
    }

    /// Whether the operator has no rows.
    pub fn is_empty(&self) -> bool {
        self.diagonal.is_empty()
    }

    /// The neighbours of `v` with the edge id of each, sorted by neighbour.
    pub fn neighbours(&self, v: usize) -> &[(u32, u32)] {
        &self.adjacency[self.adj_offsets[v] as usize..self.adj_offsets[v + 1] as usize]
    }

    /// `L x` for a scalar field, as `Σ_j w_ij (x_j − x_i)`.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        assert_eq!(x.len(), self.len(), "field length");
        (0..self.len())
            .into_par_iter()
            .map(|i| {
                self.neighbours(i)
                    .iter()
                    .map(|&(j, e)| self.weights[e as usize] * (x[j as usize] - x[i]))
                    .sum()
            })
            .collect()
    }

    /// `L X` for a vector field (e.g. the positions), as `Σ_j w_ij (X_j − X_i)`.
    pub fn apply_vec3(&self, x: &[DVec3]) -> Vec<DVec3> {
        assert_eq!(x.len(), self.len(), "field length");
        (0..self.len())
            .into_par_iter()
            .map(|i| {
                self.neighbours(i).iter().fold(DVec3::ZERO, |acc, &(j, e)| {
                    acc + self.weights[e as usize] * (x[j as usize] - x[i])
                })
            })
            .collect()
    }

    /// Row sums `Σ_j L_ij` of the assembled matrix (diagonal plus off-diagonal entries):
    /// zero up to rounding, since constants are harmonic.
    pub fn row_sums(&self) -> Vec<f64> {
        (0..self.len())
            .map(|i| {
                self.diagonal[i]
                    + self
                        .neighbours(i)
                        .iter()
                        .map(|&(_, e)| self.weights[e as usize])
                        .sum::<f64>()
            })
            .collect()
    }
}

/// Which lumped mass matrix to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum MassKind {
    /// A third of each incident face's area.
    Barycentric,
    /// The mixed Voronoi area of Meyer et al. (2003) (default): with it `M⁻¹ L X` is the exact
    /// `−(2/R) n` at vertices of non-obtuse triangulations inscribed in a sphere, where
    /// barycentric areas err at irregular vertices.
    #[default]
    Voronoi,
}

/// Per-face vertex areas `[A_a, A_b, A_c]` (summing to the face area).
fn face_masses(a: DVec3, b: DVec3, c: DVec3, kind: MassKind) -> [f64; 3] {
    let area = 0.5 * (b - a).cross(c - a).length();
    match kind {
        MassKind::Barycentric => [area / 3.0; 3],
        MassKind::Voronoi => {
            let (ab, bc, ca) = (b - a, c - b, a - c);
            let da = ab.dot(-ca); // corner a: (b−a)·(c−a)
            let db = bc.dot(-ab); // corner b: (c−b)·(a−b)
            let dc = ca.dot(-bc); // corner c: (a−c)·(b−c)
            if da < 0.0 {
                [area / 2.0, area / 4.0, area / 4.0]
            } else if db < 0.0 {
                [area / 4.0, area / 2.0, area / 4.0]
            } else if dc < 0.0 {
                [area / 4.0, area / 4.0, area / 2.0]
            } else if area == 0.0 {
                [0.0; 3]
            } else {
                let (ca_cot, cb_cot, cc_cot) =
                    (cot(b - a, c - a), cot(c - b, a - b), cot(a - c, b - c));
                let (lab, lbc, lca) = (
                    ab.length_squared(),
                    bc.length_squared(),
                    ca.length_squared(),
                );
                [
                    (lab * cc_cot + lca * cb_cot) / 8.0,
                    (lbc * ca_cot + lab * cc_cot) / 8.0,
                    (lca * cb_cot + lbc * ca_cot) / 8.0,
                ]
            }
        }
    }
}

/// The lumped (diagonal) mass matrix: one area per vertex (see the module docs). Isolated
/// vertices get 0.
pub fn lumped_mass(mesh: &Mesh, kind: MassKind) -> Vec<f64> {
    let p = mesh.positions();
    let per_face: Vec<[f64; 3]> = mesh
        .faces()
        .par_iter()
        .map(|&[a, b, c]| face_masses(p[a as usize], p[b as usize], p[c as usize], kind))
        .collect();
    let mut m = vec![0.0; mesh.num_vertices()];
    for (f, fm) in mesh.faces().iter().zip(&per_face) {
        for k in 0..3 {
            m[f[k] as usize] += fm[k];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn constants_are_harmonic_and_matrix_is_symmetric_nsd() {
        for mesh in [shapes::icosphere(2), shapes::cube(3), shapes::cad_part(0.3)] {
            let l = CotanLaplacian::new(&mesh);
            let scale = l.diagonal.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            for s in l.row_sums() {
                assert!(s.abs() <= 1e-12 * scale, "row sum {s}");
            }
            let ones = vec![1.0; l.len()];
            assert!(l.apply(&ones).iter().all(|&y| y == 0.0));
            // x^T L x = −½ Σ_e w_e (x_a − x_b)² summed per edge equals the gathered form
            let x: Vec<f64> = mesh
                .positions()
                .iter()
                .map(|p| p.x + 0.3 * p.y * p.z)
                .collect();
            let lx = l.apply(&x);
            let q1: f64 = x.iter().zip(&lx).map(|(a, b)| a * b).sum();
            let q2: f64 = -l
                .edges
                .iter()
                .zip(&l.weights)
                .map(|(e, w)| w * (x[e[0] as usize] - x[e[1] as usize]).powi(2))
                .sum::<f64>();
            assert!((q1 - q2).abs() <= 1e-10 * q2.abs().max(1.0), "{q1} vs {q2}");
            assert!(q1 <= 0.0, "L must be negative semidefinite, got {q1}");
        }
    }

    #[test]
    fn laplacian_of_positions_is_minus_area_gradient() {
        // Independent check by finite differences of the total area.
        let mesh = shapes::add_normal_noise(&shapes::icosphere(1), 0.2, 3);
        let l = CotanLaplacian::new(&mesh);
        let lx = l.apply_vec3(mesh.positions());
        let h = 1e-6;
        for v in [0usize, 5, 17, 33] {
            for (axis, lx_axis) in lx[v].to_array().into_iter().enumerate() {
                let mut plus = mesh.clone();
                plus.positions_mut()[v][axis] += h;
                let mut minus = mesh.clone();
                minus.positions_mut()[v][axis] -= h;
                let grad = (plus.area() - minus.area()) / (2.0 * h);
                assert!(
                    (grad + lx_axis).abs() < 1e-6,
                    "v {v} axis {axis}: dA {grad} vs -LX {}",
                    -lx_axis
                );
            }
        }
    }

    #[test]
    fn linear_functions_are_harmonic_on_flat_interior() {
        // A subdivided cube face is flat: interior vertices of a face have L x = 0 for linear x.
        let mesh = shapes::cube(4);
        let l = CotanLaplacian::new(&mesh);
        let x: Vec<f64> = mesh.positions().iter().map(|p| 2.0 * p.y - p.z).collect();
        let lx = l.apply(&x);
        for (v, p) in mesh.positions().iter().enumerate() {
            // strictly inside the face x = 1
            if (p.x - 1.0).abs() < 1e-12 && p.y.abs() < 0.9 && p.z.abs() < 0.9 {
                assert!(lx[v].abs() < 1e-12, "vertex {v}: {}", lx[v]);
            }
        }
    }

    #[test]
    fn masses_sum_to_area_and_sphere_curvature() {
        let mesh = shapes::icosphere(3);
        let area = mesh.area();
        for kind in [MassKind::Barycentric, MassKind::Voronoi] {
            let m = lumped_mass(&mesh, kind);
            let total: f64 = m.iter().sum();
            assert!(
                (total - area).abs() < 1e-12 * area,
                "{kind:?}: {total} vs {area}"
            );
            assert!(m.iter().all(|&a| a > 0.0));
            // M⁻¹ L X ≈ −(2/R) n on the unit sphere
            let l = CotanLaplacian::new(&mesh);
            let lx = l.apply_vec3(mesh.positions());
            let mut worst = 0.0f64;
            for (v, p) in mesh.positions().iter().enumerate() {
                let radial = (lx[v] / m[v]).dot(*p);
                worst = worst.max((radial + 2.0).abs());
            }
            // Voronoi: exact for non-obtuse triangles inscribed in the unit sphere, since there
            // |x_j − p|² = −2 (x_j − p)·p, so (L X)_p · p = −¼ Σ (cot α + cot β)|x_j − p|² = −2 A_p.
            // Barycentric areas are off at the irregular (valence-5) vertices by up to ~15%.
            let tol = match kind {
                MassKind::Voronoi => 1e-9,
                MassKind::Barycentric => 0.3,
            };
            assert!(worst < tol, "{kind:?}: worst radial error {worst}");
            // Σ_i X_i · (L X)_i = −2 · area exactly (Σ over a face's corners of cot θ |e|² = 4A).
            let q: f64 = lx
                .iter()
                .zip(mesh.positions())
                .map(|(a, b)| a.dot(*b))
                .sum();
            assert!(
                (q + 2.0 * area).abs() < 1e-10 * area,
                "{q} vs {}",
                -2.0 * area
            );
        }
    }

    #[test]
    fn cot_matches_angle() {
        let a = DVec3::new(1.0, 0.0, 0.0);
        for deg in [10.0f64, 45.0, 90.0, 120.0, 170.0] {
            let t = deg.to_radians();
            let b = DVec3::new(t.cos(), t.sin(), 0.0) * 2.5;
            assert!((cot(a, b) - 1.0 / t.tan()).abs() < 1e-12, "{deg}");
        }
        assert!(cot(a, a * 2.0).is_finite());
    }
}
