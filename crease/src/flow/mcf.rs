//! Mean curvature motion by implicit cotangent-Laplacian steps (Desbrun et al. 1999): the
//! baseline the paper compares its flow with (Fig. 9).
//!
//! # Formula
//! The flow `∂X/∂t = ΔX = −H n` (`H = κ₁ + κ₂`, so a sphere obeys `R(t)² = R₀² − 4t`) is
//! integrated by backward-Euler steps with the Laplacian and mass matrix of the current surface
//! (semi-implicit, as in Desbrun et al.):
//!
//! ```text
//! (M_k − dt L_k) X_{k+1} = M_k X_k
//! ```
//!
//! `L_k` is the cotangent Laplacian and `M_k` the lumped mass matrix (mixed Voronoi by default, or
//! barycentric), both re-assembled from `X_k` at every step (see [`super::laplacian`]). The
//! matrix is symmetric positive definite; it is factorised by a sparse Cholesky (`faer`) whose
//! symbolic analysis (fill-reducing ordering and elimination structure) is done once and reused
//! by every step, since the pattern depends only on the connectivity.
//!
//! # Conventions
//! - Time: [`McfOptions::time`] is relative to the squared mean edge length `h̄²` of the input,
//!   so `t = time · h̄²` and `dt = t / steps`; results do not depend on the mesh's units.
//! - Boundary, non-manifold and isolated vertices are held fixed (Dirichlet rows eliminated: the
//!   fixed positions move to the right-hand side). Only interior vertices move.
//! - Collapsed (zero-area) faces are opened first ([`super::untangle::open_collapsed`], the
//!   fixed vertices held): their cotangents are undefined, and with them the system was not
//!   positive definite (on coordinates rounded to half an edge length the factorisation failed).
//! - Degenerate triangles: vertex masses are floored at `1e-12 h̄²` so the system stays definite.
//! - Area restoration (optional, for meshes without fixed vertices): after each step the surface
//!   is scaled about its area-weighted centroid by `√(A₀/A)` and translated back to the input's
//!   centroid, so the area stays `A₀` up to rounding. Plain mean curvature motion shrinks every
//!   closed surface (its known defect, the reason for the paper's comparison).
//! - Any finite coordinates: the flow runs on the mesh scaled to a unit box by an exact power of
//!   two `2^−k` ([`Mesh::pow2_normalised`]) and the result is scaled back by `2^k`, so squared
//!   lengths and cotangent weights neither overflow nor underflow; the report's lengths, times,
//!   areas and volumes are in the input's units (`2^k`, `2^2k`, `2^2k`, `2^3k`). Every step is
//!   homogeneous in the coordinates, so for ordinary inputs the result is what an unscaled run
//!   gives.
//! - Deterministic: assembly is a parallel map with ordered reduction and the factorisation runs
//!   sequentially, so results are bit-identical for any thread count.

use super::laplacian::{face_edges, lumped_mass, CotanLaplacian, MassKind};
use super::untangle::{collapse_length, with_collapsed_opened, OpenReport};
use crate::mesh::{Mesh, VertexKind};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Mat, Side};
use glam::DVec3;
use std::time::Instant;

/// Options of [`mean_curvature_flow`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct McfOptions {
    /// Total flow time, relative to the squared mean edge length of the input (`t = time · h̄²`).
    /// Default `0.5`: on the shared benchmark pairs, averaged per noise level (0.1, 0.2, 0.3),
    /// its mean normal angle is within 0.4° of the best single time of the sweep grid (shorter
    /// times leave noise, longer ones round the creases away).
    pub time: f64,
    /// Number of implicit steps the time is divided into (`dt = t / steps`). Default `4`.
    pub steps: usize,
    /// Rescale to the input's area (and move back to its centroid) after each step. Needs a mesh
    /// without fixed (boundary or non-manifold) vertices. Default `false`.
    pub restore_area: bool,
    /// The lumped mass matrix. Default [`MassKind::Voronoi`].
    pub mass: MassKind,
}

impl Default for McfOptions {
    fn default() -> Self {
        McfOptions {
            time: 0.5,
            steps: 4,
            restore_area: false,
            mass: MassKind::Voronoi,
        }
    }
}

/// State after one step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct McfStep {
    /// Flow time reached (absolute units, length²).
    pub time: f64,
    /// Total area after the step (after restoration when enabled).
    pub area: f64,
    /// Signed enclosed volume after the step.
    pub volume: f64,
}

/// What [`mean_curvature_flow`] did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct McfReport {
    /// Mean edge length `h̄` of the input.
    pub mean_edge_length: f64,
    /// Total flow time in absolute units (`time · h̄²`).
    pub time: f64,
    /// Step size in absolute units.
    pub dt: f64,
    /// Area of the input.
    pub initial_area: f64,
    /// Signed volume of the input.
    pub initial_volume: f64,
    /// Number of vertices that moved (interior vertices).
    pub free_vertices: usize,
    /// Number of vertices held fixed (boundary, non-manifold, isolated).
    pub fixed_vertices: usize,
    /// The opening of the input's collapsed faces before the flow
    /// ([`super::untangle::open_collapsed`]; `None` when it had none).
    #[serde(default)]
    pub collapsed: Option<OpenReport>,
    /// One entry per step.
    pub steps: Vec<McfStep>,
    /// Seconds spent in the symbolic analysis (done once).
    pub symbolic_seconds: f64,
    /// Seconds spent assembling and numerically factorising, over all steps.
    pub factor_seconds: f64,
    /// Seconds spent in the triangular solves, over all steps.
    pub solve_seconds: f64,
}

/// Errors of [`mean_curvature_flow`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum McfError {
    /// An option is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The mesh has no edges, so there is no length scale.
    #[error("the mesh has no edge of positive length (no length scale)")]
    NoEdges,
    /// Area restoration was asked for a mesh with fixed vertices, which scaling would move.
    #[error(
        "area restoration needs a mesh without boundary or non-manifold vertices ({0} are held fixed)"
    )]
    RestoreAreaWithFixedVertices(usize),
    /// The sparse Cholesky factorisation failed (the matrix was not numerically definite).
    #[error(
        "sparse Cholesky factorisation failed at step {step}: {message}; the system is not \
         numerically positive definite, as when a few faces are far longer than the rest (a \
         stray point far out) and their cotangent weights dwarf the others (the default \
         method, tagc, runs on such meshes)"
    )]
    Factorization {
        /// 0-based step.
        step: usize,
        /// The solver's message.
        message: String,
    },
}

/// Area-weighted centroid of the surface.
fn surface_centroid(mesh: &Mesh) -> DVec3 {
    let mut c = DVec3::ZERO;
    let mut a = 0.0;
    for f in 0..mesh.num_faces() {
        let [p, q, r] = mesh.triangle(f);
        let w = 0.5 * (q - p).cross(r - p).length();
        c += w * (p + q + r) / 3.0;
        a += w;
    }
    if a > 0.0 {
        c / a
    } else {
        DVec3::ZERO
    }
}

/// Runs mean curvature motion (see the module docs) and returns the smoothed mesh with a report.
///
/// # Errors
/// [`McfError`] for invalid options, a mesh without edges, area restoration with fixed
/// vertices, or a failed factorisation.
///
/// # Example
/// ```
/// use crease::flow::mcf::{mean_curvature_flow, McfOptions};
/// let sphere = crease::shapes::icosphere(3);
/// let (smooth, report) = mean_curvature_flow(&sphere, &McfOptions::default()).unwrap();
/// assert!(smooth.signed_volume() < sphere.signed_volume()); // MCF shrinks
/// assert_eq!(report.steps.len(), 4);
/// ```
pub fn mean_curvature_flow(mesh: &Mesh, opts: &McfOptions) -> Result<(Mesh, McfReport), McfError> {
    use crate::mesh::scale_pow2;
    let (unit, k) = mesh.pow2_normalised();
    let (mut out, mut r) = flow_unit(&unit, opts)?;
    out.scale_by_pow2(k);
    r.mean_edge_length = scale_pow2(r.mean_edge_length, k);
    r.time = scale_pow2(r.time, 2 * k);
    r.dt = scale_pow2(r.dt, 2 * k);
    r.initial_area = scale_pow2(r.initial_area, 2 * k);
    r.initial_volume = scale_pow2(r.initial_volume, 3 * k);
    for s in &mut r.steps {
        s.time = scale_pow2(s.time, 2 * k);
        s.area = scale_pow2(s.area, 2 * k);
        s.volume = scale_pow2(s.volume, 3 * k);
    }
    Ok((out, r))
}

/// [`mean_curvature_flow`] on a mesh already scaled to a unit box.
fn flow_unit(mesh: &Mesh, opts: &McfOptions) -> Result<(Mesh, McfReport), McfError> {
    if !opts.time.is_finite() || opts.time < 0.0 {
        return Err(McfError::InvalidOption(format!(
            "time must be finite and ≥ 0, got {}",
            opts.time
        )));
    }
    let topo = mesh.topology();
    if topo.edges.is_empty() {
        return Err(McfError::NoEdges);
    }
    let h = mesh.mean_edge_length();
    if !(h > 0.0 && h.is_finite()) {
        return Err(McfError::NoEdges);
    }
    let n = mesh.num_vertices();
    // collapsed faces are opened first (their cotangents are undefined and the system is then
    // not positive definite), holding the vertices the flow holds
    let held: Vec<bool> = topo
        .kind
        .iter()
        .map(|k| *k != VertexKind::Interior)
        .collect();
    let opened = with_collapsed_opened(
        mesh,
        &held,
        collapse_length(mesh),
        crate::flow::curvature_flow::OPEN_COLLAPSED_PASSES,
    );
    let collapsed = opened.as_ref().map(|(_, r)| *r);
    let mesh = opened.as_ref().map_or(mesh, |(m, _)| m);
    let t_abs = opts.time * h * h;
    let dt = if opts.steps == 0 {
        0.0
    } else {
        t_abs / opts.steps as f64
    };

    // free vertices and their indices in the system
    let mut free_index = vec![usize::MAX; n];
    let mut free: Vec<usize> = Vec::new();
    for (v, slot) in free_index.iter_mut().enumerate() {
        if topo.kind[v] == VertexKind::Interior {
            *slot = free.len();
            free.push(v);
        }
    }
    let fixed = n - free.len();
    if opts.restore_area && fixed > 0 {
        return Err(McfError::RestoreAreaWithFixedVertices(fixed));
    }
    let initial_area = mesh.area();
    let initial_volume = mesh.signed_volume();
    let centroid0 = surface_centroid(mesh);
    let mut report = McfReport {
        mean_edge_length: h,
        time: t_abs,
        dt,
        initial_area,
        initial_volume,
        free_vertices: free.len(),
        fixed_vertices: fixed,
        collapsed,
        steps: Vec::new(),
        symbolic_seconds: 0.0,
        factor_seconds: 0.0,
        solve_seconds: 0.0,
    };
    let mut out = mesh.clone();
    if opts.steps == 0 || free.is_empty() {
        return Ok((out, report));
    }

    let fe = face_edges(mesh);
    let mut lap = CotanLaplacian::new(mesh);

    // Lower-triangular CSC pattern over the free vertices: column j holds the diagonal, then the
    // free neighbours with a larger index (sorted). `entry_edge[k]` is the edge id of entry k, or
    // u32::MAX for a diagonal entry.
    let t0 = Instant::now();
    let nf = free.len();
    let mut col_ptr = Vec::with_capacity(nf + 1);
    let mut row_idx = Vec::new();
    let mut entry_edge: Vec<u32> = Vec::new();
    col_ptr.push(0usize);
    for (j, &v) in free.iter().enumerate() {
        row_idx.push(j);
        entry_edge.push(u32::MAX);
        for &(w, e) in lap.neighbours(v) {
            let i = free_index[w as usize];
            if i != usize::MAX && i > j {
                row_idx.push(i);
                entry_edge.push(e);
            }
        }
        col_ptr.push(row_idx.len());
    }
    let pattern = SymbolicSparseColMat::<usize>::new_checked(nf, nf, col_ptr, None, row_idx);
    let symbolic = SymbolicLlt::try_new(pattern.as_ref(), Side::Lower).map_err(|e| {
        McfError::Factorization {
            step: 0,
            message: format!("{e:?}"),
        }
    })?;
    report.symbolic_seconds = t0.elapsed().as_secs_f64();

    let mass_floor = 1e-12 * h * h;
    let mut values = vec![0.0f64; entry_edge.len()];
    for step in 0..opts.steps {
        let t1 = Instant::now();
        if step > 0 {
            lap.update_with(&out, &fe);
        }
        let mass = lumped_mass(&out, opts.mass);
        let pos = out.positions().to_vec();
        for (j, &v) in free.iter().enumerate() {
            let m = mass[v].max(mass_floor);
            let lo = pattern.col_ptr()[j];
            let hi = pattern.col_ptr()[j + 1];
            values[lo] = m - dt * lap.diagonal[v];
            for k in lo + 1..hi {
                values[k] = -dt * lap.weights[entry_edge[k] as usize];
            }
        }
        let matrix = SparseColMat::new(pattern.clone(), values.clone());
        let llt = Llt::try_new_with_symbolic(symbolic.clone(), matrix.as_ref(), Side::Lower)
            .map_err(|e| McfError::Factorization {
                step,
                message: format!("{e:?}"),
            })?;
        let t2 = Instant::now();
        report.factor_seconds += (t2 - t1).as_secs_f64();

        let mut rhs = Mat::<f64>::zeros(nf, 3);
        for (j, &v) in free.iter().enumerate() {
            let mut b = mass[v].max(mass_floor) * pos[v];
            for &(w, e) in lap.neighbours(v) {
                if free_index[w as usize] == usize::MAX {
                    b += dt * lap.weights[e as usize] * pos[w as usize];
                }
            }
            rhs[(j, 0)] = b.x;
            rhs[(j, 1)] = b.y;
            rhs[(j, 2)] = b.z;
        }
        llt.solve_in_place(rhs.as_mut());
        let p = out.positions_mut();
        for (j, &v) in free.iter().enumerate() {
            p[v] = DVec3::new(rhs[(j, 0)], rhs[(j, 1)], rhs[(j, 2)]);
        }
        report.solve_seconds += t2.elapsed().as_secs_f64();

        if opts.restore_area {
            let area = out.area();
            if area > 0.0 {
                let s = (initial_area / area).sqrt();
                let c = surface_centroid(&out);
                for q in out.positions_mut() {
                    *q = centroid0 + (*q - c) * s;
                }
            }
        }
        report.steps.push(McfStep {
            time: dt * (step + 1) as f64,
            area: out.area(),
            volume: out.signed_volume(),
        });
    }
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn boundary_vertices_stay_fixed_and_interior_moves() {
        // an open box: the cube without its top face's triangles
        let cube = shapes::cube(4);
        let faces: Vec<[u32; 3]> = cube
            .faces()
            .iter()
            .copied()
            .filter(|f| !f.iter().all(|&v| cube.positions()[v as usize].z > 0.999))
            .collect();
        let open = Mesh::new(cube.positions().to_vec(), faces).unwrap();
        let (out, report) = mean_curvature_flow(&open, &McfOptions::default()).unwrap();
        assert!(report.fixed_vertices > 0);
        let topo = open.topology();
        let mut moved = 0;
        for v in 0..open.num_vertices() {
            let d = (out.positions()[v] - open.positions()[v]).length();
            if topo.kind[v] == VertexKind::Interior {
                moved += (d > 1e-6) as usize;
            } else {
                assert_eq!(d, 0.0, "fixed vertex {v} moved");
            }
        }
        assert!(moved > 0);
        assert!(matches!(
            mean_curvature_flow(
                &open,
                &McfOptions {
                    restore_area: true,
                    ..Default::default()
                }
            ),
            Err(McfError::RestoreAreaWithFixedVertices(_))
        ));
    }

    #[test]
    fn bad_options_and_degenerate_input_are_errors() {
        let m = shapes::cube(2);
        let bad = McfOptions {
            time: f64::NAN,
            ..Default::default()
        };
        assert!(matches!(
            mean_curvature_flow(&m, &bad),
            Err(McfError::InvalidOption(_))
        ));
        let empty = Mesh::new(vec![DVec3::ZERO], vec![]).unwrap();
        assert_eq!(
            mean_curvature_flow(&empty, &McfOptions::default()).unwrap_err(),
            McfError::NoEdges
        );
    }

    #[test]
    fn a_stray_point_far_out_is_an_error_that_names_the_cause() {
        // one vertex of a noisy sphere moved 10⁹ radii out: its faces are slivers whose
        // cotangent weights make the system indefinite in floating point
        let m = shapes::add_normal_noise(&shapes::icosphere(3), 0.02, 1);
        let mut p = m.positions().to_vec();
        p[0] *= 1e9;
        let mut far = m.clone();
        far.set_positions(p);
        match mean_curvature_flow(&far, &McfOptions::default()) {
            Err(e @ McfError::Factorization { .. }) => {
                let text = e.to_string();
                assert!(text.contains("not numerically positive definite"), "{text}");
                assert!(text.contains("stray point"), "{text}");
            }
            other => panic!("expected a factorisation error, got {other:?}"),
        }
        // and the same sphere without it flows
        assert!(mean_curvature_flow(&m, &McfOptions::default()).is_ok());
    }

    #[test]
    fn units_do_not_matter() {
        let a = shapes::add_normal_noise(&shapes::icosphere(2), 0.2, 5);
        let mut b = a.clone();
        b.transform(1000.0, DVec3::ZERO);
        let (ra, _) = mean_curvature_flow(&a, &McfOptions::default()).unwrap();
        let (rb, _) = mean_curvature_flow(&b, &McfOptions::default()).unwrap();
        for (p, q) in ra.positions().iter().zip(rb.positions()) {
            assert!((*p * 1000.0 - *q).length() < 1e-8 * 1000.0);
        }
    }
}
