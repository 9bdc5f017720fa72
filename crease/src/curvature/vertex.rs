//! Per-vertex curvatures Θ, k_G, Φ, k⁺, k⁻, |κ| (eqs. 18–20) and their totals.
//!
//! All values are integrated over the vertex neighbourhood, in radians:
//! `Θ_i = Σ_{f ∋ v_i} θ(v_i, f)`, `k_G,i = 2π − Θ_i` (eq. 18), `Φ_i` from [`star_hull`] and
//! [`hull_angle`], `k⁺_i = 2π − Φ_i`, `k⁻_i = Θ_i − Φ_i`, `|κ|_i = k⁺_i + k⁻_i = 2π − 2Φ_i + Θ_i`
//! (eq. 20). Totals: `E18 = Σ k_G,i`, `E19 = Σ |k_G,i|` (eq. 19), `E20 = Σ |κ|_i` (eq. 20), over
//! **interior vertices only** (closed manifold fans); boundary, non-manifold and isolated vertices
//! are flagged in [`VertexCurvatures::interior`] and left out of every sum.
//!
//! [`vertex_curvatures`] runs on the mesh scaled by an exact power of two to a unit box
//! ([`crate::mesh::pow2_exponent`]): the curvatures are angles, which scaling does not change, and
//! the products of the angle and hull computations then neither overflow nor underflow for any
//! finite coordinates (a tetrahedron at `1e300` or `1e-300` has `E20 = 4π`).
//!
//! The work per vertex uses the one-ring in fan order (no face lookups) and thread-local buffers;
//! vertices are processed in parallel and the totals summed sequentially in vertex order, so the
//! output is bit-identical for any number of threads.

use super::star_hull::{angle_between, hull_angle, star_hull, HullScratch};
use crate::mesh::{Mesh, Topology, VertexKind};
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
    /// Vertices merged into a coincident one for the measurement (a mesh split along seams,
    /// [`crate::mesh::weld_seams`]); 0 when the mesh was measured as it is.
    #[serde(skip_serializing_if = "is_zero")]
    pub welded_vertices: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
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

/// Θ of vertex `v` from its incident faces, in the topology's face order (used for non-manifold
/// vertices, whose faces do not form one fan).
fn total_angle_from_faces(mesh: &Mesh, p: &[DVec3], topo: &Topology, v: usize) -> f64 {
    let c = p[v];
    topo.faces_of(v)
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

/// Per-thread buffers, so that the per-vertex work does not allocate.
#[derive(Debug, Default)]
struct Buffers {
    ring: Vec<DVec3>,
    hull: Vec<u32>,
    scratch: HullScratch,
}

/// The curvatures of vertex `v`.
///
/// The face angles are taken from the fan: face `j` of a manifold vertex is `(v, r_j, r_{j+1})`
/// (see [`Topology`]), so `θ_j = ∠(r_j − v, r_{j+1} − v)` and `Θ = Σ_j θ_j` in fan order, with no
/// face lookups. `Φ` reuses `θ_j` for every hull face that is a face of the star (bit-identical
/// to [`hull_angle`], since [`angle_between`] is symmetric bit for bit).
fn curvature_of(
    mesh: &Mesh,
    p: &[DVec3],
    topo: &Topology,
    v: usize,
    buf: &mut Buffers,
) -> VertexCurvature {
    let c = p[v];
    let kind = topo.kind[v];
    let theta = match kind {
        VertexKind::Interior | VertexKind::Boundary => {
            let ring = topo.ring(v);
            buf.ring.clear();
            buf.ring.extend(ring.iter().map(|&u| p[u as usize]));
            let k = buf.ring.len();
            buf.scratch.alpha.clear();
            let mut theta = -0.0f64;
            let fans = if kind == VertexKind::Interior {
                k
            } else {
                k.saturating_sub(1)
            };
            for j in 0..fans {
                let a = angle_between(buf.ring[j] - c, buf.ring[(j + 1) % k] - c);
                buf.scratch.alpha.push(a);
                theta += a;
            }
            theta
        }
        VertexKind::NonManifold => total_angle_from_faces(mesh, p, topo, v),
        VertexKind::Isolated => 0.0,
    };
    let k_gauss = TAU - theta;
    if kind != VertexKind::Interior {
        return VertexCurvature {
            theta,
            phi: f64::NAN,
            k_gauss,
            k_plus: f64::NAN,
            k_minus: f64::NAN,
            k_abs: f64::NAN,
        };
    }
    let pointed = star_hull(c, &buf.ring, &mut buf.hull, &mut buf.scratch);
    let phi = if pointed && buf.hull.len() != 2 {
        hull_angle_reusing(c, &buf.ring, &buf.scratch.alpha, &buf.hull)
    } else {
        hull_angle(c, &buf.ring, &buf.hull, pointed)
    };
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

/// [`hull_angle`] of a pointed 3D hull, taking the angle of a hull face that is also a face of the
/// star (`alpha[j] = ∠(r_j, r_{j+1})`) from `alpha`.
fn hull_angle_reusing(c: DVec3, ring: &[DVec3], alpha: &[f64], hull: &[u32]) -> f64 {
    let k = ring.len();
    let h = hull.len();
    let mut sum = -0.0f64;
    for j in 0..h {
        let a = hull[j] as usize;
        let b = hull[(j + 1) % h] as usize;
        sum += if b == (a + 1) % k {
            alpha[a]
        } else if a == (b + 1) % k {
            alpha[b]
        } else {
            angle_between(ring[a] - c, ring[b] - c)
        };
    }
    sum.min(TAU)
}

/// Curvatures of vertex `v`, with caller-provided buffers (`ring_pos` receives the positions of
/// the one-ring, `hull` the extreme rays as returned by [`star_hull`]). This works on the mesh's
/// own coordinates; for coordinates far from 1 (beyond about `2^±200`) call it on
/// [`Mesh::pow2_normalised`], as [`vertex_curvatures`] does.
pub fn vertex_curvature(
    mesh: &Mesh,
    v: usize,
    ring_pos: &mut Vec<DVec3>,
    hull: &mut Vec<u32>,
    scratch: &mut HullScratch,
) -> VertexCurvature {
    let mut buf = Buffers {
        ring: std::mem::take(ring_pos),
        hull: std::mem::take(hull),
        scratch: std::mem::take(scratch),
    };
    let out = curvature_of(mesh, mesh.positions(), mesh.topology(), v, &mut buf);
    *ring_pos = buf.ring;
    *hull = buf.hull;
    *scratch = buf.scratch;
    out
}

/// Curvatures of every vertex, computed in parallel, and their totals over interior vertices
/// (summed sequentially in vertex order, so that the result is bit-identical for any number of
/// threads). Boundary, non-manifold and isolated vertices get `Θ` and `k_G` but NaN `Φ`, `k⁺`,
/// `k⁻`, `|κ|`, and are left out of the totals. Computed on the mesh scaled to a unit box by an
/// exact power of two (see the module docs), so every value is finite for finite input.
///
/// A mesh split along seams (coincident boundary vertices, [`crate::mesh::weld_seams`]) is
/// measured welded, as the denoisers run on it: every copy gets its weld's values, and the
/// totals count each weld once. Measured as it is, every seam would be a boundary, left out.
pub fn vertex_curvatures(mesh: &Mesh) -> VertexCurvatures {
    if let Some(w) = crate::mesh::weld_seams(mesh) {
        let c = vertex_curvatures(&w.mesh);
        return VertexCurvatures {
            interior: w.spread(&c.interior),
            theta: w.spread(&c.theta),
            phi: w.spread(&c.phi),
            k_gauss: w.spread(&c.k_gauss),
            k_plus: w.spread(&c.k_plus),
            k_minus: w.spread(&c.k_minus),
            k_abs: w.spread(&c.k_abs),
            totals: c.totals,
            welded_vertices: w.merged,
        };
    }
    let k = crate::mesh::pow2_exponent(mesh);
    if k == 0 {
        return curvatures_at(mesh, mesh.positions());
    }
    let scaled: Vec<DVec3> = mesh
        .positions()
        .iter()
        .map(|&p| crate::mesh::scale::scale_point_pow2(p, -k))
        .collect();
    curvatures_at(mesh, &scaled)
}

/// [`vertex_curvatures`] of `mesh`'s connectivity at positions `p` (as many as its vertices).
pub(crate) fn curvatures_at(mesh: &Mesh, p: &[DVec3]) -> VertexCurvatures {
    /// Vertices per parallel task (a fixed split: it does not change any value).
    const CHUNK: usize = 2048;
    let topo = mesh.topology();
    let n = mesh.num_vertices();
    let mut out = VertexCurvatures {
        interior: topo
            .kind
            .iter()
            .map(|&k| k == VertexKind::Interior)
            .collect(),
        theta: vec![0.0; n],
        phi: vec![0.0; n],
        k_gauss: vec![0.0; n],
        k_plus: vec![0.0; n],
        k_minus: vec![0.0; n],
        k_abs: vec![0.0; n],
        totals: CurvatureTotals::default(),
        welded_vertices: 0,
    };
    out.theta
        .par_chunks_mut(CHUNK)
        .zip(out.phi.par_chunks_mut(CHUNK))
        .zip(out.k_gauss.par_chunks_mut(CHUNK))
        .zip(out.k_plus.par_chunks_mut(CHUNK))
        .zip(out.k_minus.par_chunks_mut(CHUNK))
        .zip(out.k_abs.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each_init(
            Buffers::default,
            |buf, (chunk, (((((theta, phi), k_gauss), k_plus), k_minus), k_abs))| {
                for i in 0..theta.len() {
                    let c = curvature_of(mesh, p, topo, chunk * CHUNK + i, buf);
                    theta[i] = c.theta;
                    phi[i] = c.phi;
                    k_gauss[i] = c.k_gauss;
                    k_plus[i] = c.k_plus;
                    k_minus[i] = c.k_minus;
                    k_abs[i] = c.k_abs;
                }
            },
        );
    let mut t = CurvatureTotals::default();
    for v in 0..n {
        if out.interior[v] {
            t.interior_vertices += 1;
            t.e18 += out.k_gauss[v];
            t.e19 += out.k_gauss[v].abs();
            t.e20 += out.k_abs[v];
            t.k_plus += out.k_plus[v];
            t.k_minus += out.k_minus[v];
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

    /// Scaling by a power of two in the normal range changes no bit of any curvature, so running
    /// on the normalised copy gives what an unscaled run gives.
    #[test]
    fn power_of_two_scaling_changes_no_bit() {
        for m in [
            shapes::cube(3),
            shapes::icosphere(2),
            shapes::add_normal_noise(&shapes::cube(4), 0.2, 7),
            shapes::folded_cube(0.3),
            shapes::cone_patch(9, 0.4),
        ] {
            let base = curvatures_at(&m, m.positions());
            for k in [-100, -3, 1, 7, 100] {
                let p: Vec<DVec3> = m
                    .positions()
                    .iter()
                    .map(|p| *p * crate::mesh::scale_pow2(1.0, k))
                    .collect();
                let c = curvatures_at(&m, &p);
                for (a, b) in base.k_abs.iter().zip(&c.k_abs) {
                    assert_eq!(a.to_bits(), b.to_bits(), "k = {k}");
                }
                for (a, b) in base.theta.iter().zip(&c.theta) {
                    assert_eq!(a.to_bits(), b.to_bits(), "k = {k}");
                }
                assert_eq!(base.totals.e20.to_bits(), c.totals.e20.to_bits());
            }
        }
    }

    #[test]
    fn torus_of_revolution_is_tight() {
        let c = vertex_curvatures(&shapes::torus(2.0, 0.7, 48, 24));
        assert!(c.totals.e18.abs() < 1e-9);
        assert!((c.totals.e20 - 8.0 * PI).abs() < 1e-6, "{}", c.totals.e20);
    }
}
