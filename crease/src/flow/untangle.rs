//! Unfolding triangles that point against their neighbourhood, and opening collapsed ones, by
//! tangential smoothing of their vertices.
//!
//! Noise with a tangential component (offsets in random directions, or a scanner's
//! registration jitter) slides vertices past their neighbours and folds triangles over. Filters
//! that move vertices only along normals (the vertex update of bilateral normal filtering) and
//! flows that refuse steps turning a triangle by more than 90° keep such folds for good, and
//! each costs up to 180° in the mean normal angle.
//!
//! # Formula
//! With area vectors `a_g` (`½ (x_b − x_a) × (x_c − x_a)`), a face `f` is *folded* when it
//! points against more than two thirds of the faces that share a vertex with it:
//!
//! ```text
//! |{g ∈ N(f) : a_f · a_g < 0}| > ⅔ |{g ∈ N(f) : a_f · a_g ≠ 0}|,   N(f) = {g ≠ f : g ∩ f ≠ ∅}
//! ```
//!
//! A face on one side of a crease, even one sharper than 90°, has most of its neighbours on its
//! own side and is not folded; a triangle turned over by a vertex that slid past its neighbour
//! points against nearly all of them. (Comparing with the sum of the neighbours' area vectors
//! instead flags faces at sharp creases: on the sharp-sphere benchmark at σ = 0.1 it marks 137
//! faces and costs 0.8° of mean normal angle; this rule marks 18 and costs 0.03°.) What the rule
//! cannot tell from a fold is a face that meets mostly faces pointing away from it on a clean
//! surface: the four faces of a regular tetrahedron, the tip of a spike made of very few
//! triangles. The flow uses the result only if it lowers E20, which a convex corner never allows.
//!
//! Each free vertex `v` of a folded face then moves to the centroid `c_v` of its one-ring within
//! the tangent plane of its unfolded faces:
//!
//! ```text
//! N_v = normalize( Σ_{g ∋ v, g not folded} a_g ),   x_v ← x_v + P_v (c_v − x_v),   P_v = I − N_v N_vᵀ
//! ```
//!
//! (a vertex all of whose faces are folded moves to `c_v`). All moves of a pass are computed from
//! the previous pass's positions (Jacobi), so the result does not depend on the order or the
//! thread count; passes repeat until no face is folded or the pass limit is reached. Vertices
//! that touch no folded face do not move, so a mesh without folds is returned unchanged.
//!
//! **Collapsed faces** ([`open_collapsed`]) get the same move. A face is collapsed when
//!
//! ```text
//! |(x_b − x_a) × (x_c − x_a)| ≤ COLLAPSED h²       (h the median edge length, [`collapse_length`])
//! ```
//!
//! — two corners coincident or three collinear, as coordinates quantised to a grid leave them
//! (a scanner's or a file format's resolution, voxel-based reconstructions). Its angles, normal
//! and the stars through it are undefined: the flow would hold its vertices fixed, and the
//! stars around them, whose hulls see a zero-length edge, gave E20 and its gradient wrong
//! values that the descent then lowered (on fandisk with coordinates rounded to 0.6 of an edge
//! in a rotated frame, 207 collapsed faces: E20 fell below zero, under the bound 4π, and the
//! result was 10.4° from the clean part; opened first, 2.3°). Each free vertex of a collapsed
//! face moves to its ring centroid within the tangent plane of its other faces, in Jacobi
//! passes until no face is collapsed; coincident corners have different rings and part, a
//! collinear one leaves the line.
//!
//! # Conventions
//! Scale invariant (only directions and centroids enter). Fixed vertices (boundary, pins) never
//! move. Zero-area faces are neither folded nor counted in `N_v`.

use crate::mesh::{Mesh, Topology};
use glam::DVec3;
use rayon::prelude::*;

/// What [`untangle`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct UntangleReport {
    /// Folded faces before the first pass.
    pub folded_before: usize,
    /// Folded faces after the last pass.
    pub folded_after: usize,
    /// Passes made.
    pub passes: usize,
}

/// The folded faces of `positions` (see the module docs).
pub fn folded_faces(positions: &[DVec3], faces: &[[u32; 3]], topo: &Topology) -> Vec<bool> {
    let a: Vec<DVec3> = faces
        .par_iter()
        .map(|f| area_vector(positions, f))
        .collect();
    (0..faces.len())
        .into_par_iter()
        .map(|f| {
            let mut against = 0usize;
            let mut counted = 0usize;
            for &v in &faces[f] {
                for &g in topo.faces_of(v as usize) {
                    if g as usize != f {
                        let d = a[f].dot(a[g as usize]);
                        if d != 0.0 {
                            counted += 1;
                            against += usize::from(d < 0.0);
                        }
                    }
                }
            }
            3 * against > 2 * counted
        })
        .collect()
}

/// Unfolds the folded faces of `positions` in place (at most `max_passes` passes), holding the
/// vertices with `fixed[v]`.
pub fn untangle(
    positions: &mut [DVec3],
    faces: &[[u32; 3]],
    topo: &Topology,
    fixed: &[bool],
    max_passes: usize,
) -> UntangleReport {
    let (folded_before, folded_after, passes) =
        smooth_tangentially(positions, faces, topo, fixed, max_passes, |p| {
            folded_faces(p, faces, topo)
        });
    UntangleReport {
        folded_before,
        folded_after,
        passes,
    }
}

/// Collapsed-face threshold: a face is collapsed when `|(x_b − x_a) × (x_c − x_a)|` is at most
/// `COLLAPSED h²` (see the module docs).
pub const COLLAPSED: f64 = 1e-14;

/// The length `h` of the collapsed-face test: the median edge length of `mesh` (the mean when
/// more than half of the edges have zero length). A typical edge, not the mean: one vertex far
/// out (10⁹ times the part's size) made the mean so long that every face read as collapsed.
pub fn collapse_length(mesh: &Mesh) -> f64 {
    let m = mesh.median_edge_length();
    if m > 0.0 {
        m
    } else {
        mesh.mean_edge_length()
    }
}

/// The collapsed faces of `positions`, `h` from [`collapse_length`] (see the module docs).
pub fn collapsed_faces(positions: &[DVec3], faces: &[[u32; 3]], h: f64) -> Vec<bool> {
    let limit = COLLAPSED * h * h;
    faces
        .par_iter()
        .map(|f| 2.0 * area_vector(positions, f).length() <= limit)
        .collect()
}

/// What [`open_collapsed`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct OpenReport {
    /// Collapsed faces before the first pass.
    pub collapsed_before: usize,
    /// Collapsed faces after the last pass (their vertices are then held by the flow).
    pub collapsed_after: usize,
    /// Passes made.
    pub passes: usize,
}

/// Opens the collapsed faces of `positions` in place (at most `max_passes` passes), holding the
/// vertices with `fixed[v]`; `h` is from [`collapse_length`] (see the module docs).
pub fn open_collapsed(
    positions: &mut [DVec3],
    faces: &[[u32; 3]],
    topo: &Topology,
    fixed: &[bool],
    h: f64,
    max_passes: usize,
) -> OpenReport {
    let (collapsed_before, collapsed_after, passes) =
        smooth_tangentially(positions, faces, topo, fixed, max_passes, |p| {
            collapsed_faces(p, faces, h)
        });
    OpenReport {
        collapsed_before,
        collapsed_after,
        passes,
    }
}

/// `mesh` with its collapsed faces opened ([`open_collapsed`], the vertices with `held[v]`
/// fixed), and what that did; `None` when no face is collapsed. `h` is from [`collapse_length`].
pub fn with_collapsed_opened(
    mesh: &Mesh,
    held: &[bool],
    h: f64,
    max_passes: usize,
) -> Option<(Mesh, OpenReport)> {
    if !collapsed_faces(mesh.positions(), mesh.faces(), h).contains(&true) {
        return None;
    }
    let mut p = mesh.positions().to_vec();
    let r = open_collapsed(&mut p, mesh.faces(), mesh.topology(), held, h, max_passes);
    let mut opened = mesh.clone();
    opened.set_positions(p);
    Some((opened, r))
}

/// The passes of the module docs over the faces `bad` marks: (marked before, marked after,
/// passes).
fn smooth_tangentially(
    positions: &mut [DVec3],
    faces: &[[u32; 3]],
    topo: &Topology,
    fixed: &[bool],
    max_passes: usize,
    bad: impl Fn(&[DVec3]) -> Vec<bool>,
) -> (usize, usize, usize) {
    let n = positions.len();
    let mut marked = bad(positions);
    let before = marked.iter().filter(|&&f| f).count();
    let (mut after, mut passes) = (before, 0);
    while after > 0 && passes < max_passes {
        let mut moving = vec![false; n];
        for (f, face) in faces.iter().enumerate() {
            if marked[f] {
                for &v in face {
                    moving[v as usize] = !fixed[v as usize];
                }
            }
        }
        let old = positions.to_vec();
        let moves: Vec<(usize, DVec3)> = (0..n)
            .into_par_iter()
            .filter(|&v| moving[v])
            .filter_map(|v| {
                let ring = topo.ring(v);
                if ring.is_empty() {
                    return None;
                }
                let c =
                    ring.iter().fold(DVec3::ZERO, |s, &u| s + old[u as usize]) / ring.len() as f64;
                let normal = topo
                    .faces_of(v)
                    .iter()
                    .filter(|&&g| !marked[g as usize])
                    .fold(DVec3::ZERO, |s, &g| {
                        s + area_vector(&old, &faces[g as usize])
                    });
                let d = c - old[v];
                let l = normal.length();
                let step = if l > 0.0 && l.is_finite() {
                    let nv = normal / l;
                    d - nv * d.dot(nv)
                } else {
                    d
                };
                Some((v, old[v] + step))
            })
            .collect();
        for (v, x) in moves {
            positions[v] = x;
        }
        passes += 1;
        marked = bad(positions);
        after = marked.iter().filter(|&&f| f).count();
    }
    (before, after, passes)
}

fn area_vector(p: &[DVec3], f: &[u32; 3]) -> DVec3 {
    let [a, b, c] = [p[f[0] as usize], p[f[1] as usize], p[f[2] as usize]];
    0.5 * (b - a).cross(c - a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::noise::{add_noise, NoiseDirection, NoiseOptions};
    use crate::shapes;

    fn count(folded: &[bool]) -> usize {
        folded.iter().filter(|&&f| f).count()
    }

    #[test]
    fn clean_shapes_with_creases_have_no_folded_face_and_stay_put() {
        for mesh in [
            shapes::cube(10),
            shapes::cad_part(0.1),
            shapes::icosphere(3),
            shapes::torus(1.0, 0.3, 40, 16),
            shapes::octahedron(),
        ] {
            let p = mesh.positions().to_vec();
            let mut q = p.clone();
            let fixed = vec![false; p.len()];
            let r = untangle(&mut q, mesh.faces(), mesh.topology(), &fixed, 10);
            assert_eq!(r.folded_before, 0);
            assert_eq!(r.passes, 0);
            assert_eq!(p, q);
        }
    }

    #[test]
    fn a_vertex_slid_past_its_neighbour_is_unfolded_and_nothing_else_moves() {
        let mesh = shapes::cube(10);
        let topo = mesh.topology();
        let mut p = mesh.positions().to_vec();
        // slide one vertex of a flat face well past its ring (1.6 edge lengths) within the face
        let h = mesh.mean_edge_length();
        let v = (0..p.len())
            .find(|&v| {
                let q = p[v];
                (q.z - 1.0).abs() < 1e-12 && q.x.abs() < 1e-9 && q.y.abs() < 1e-9
            })
            .unwrap();
        p[v].x += 1.6 * h;
        let before = count(&folded_faces(&p, mesh.faces(), topo));
        assert!(before >= 2, "{before} folded");
        let fixed = vec![false; p.len()];
        let mut q = p.clone();
        let r = untangle(&mut q, mesh.faces(), topo, &fixed, 10);
        assert_eq!(r.folded_before, before);
        assert_eq!(r.folded_after, 0, "{r:?}");
        assert_eq!(count(&folded_faces(&q, mesh.faces(), topo)), 0);
        // the vertex went back into its ring, in the plane of the face
        assert!((q[v].z - 1.0).abs() < 1e-12);
        assert!(q[v].x.abs() < 0.6 * h, "{:?}", q[v]);
        // vertices away from the fold never moved
        let near: Vec<usize> = std::iter::once(v)
            .chain(topo.ring(v).iter().map(|&u| u as usize))
            .collect();
        for u in (0..p.len()).filter(|u| !near.contains(u)) {
            assert_eq!(p[u], q[u], "vertex {u} moved");
        }
        // held vertices do not move
        let mut held = vec![false; p.len()];
        held[v] = true;
        let mut q2 = p.clone();
        untangle(&mut q2, mesh.faces(), topo, &held, 10);
        assert_eq!(q2[v], p[v]);
    }

    #[test]
    fn one_far_outlier_does_not_make_every_face_collapsed() {
        // A noisy cube with one vertex moved 10⁹ times the cube's size away: the mean edge
        // length grows by some 10⁵ (every face then read as collapsed against it), the median
        // stays a typical edge and only the faces that really are degenerate are marked.
        let mut mesh = shapes::add_normal_noise(&shapes::cube(8), 0.1, 4);
        let typical = mesh.median_edge_length();
        let mut p = mesh.positions().to_vec();
        p[17] = DVec3::new(2e9, -1e9, 3e9);
        mesh.set_positions(p);
        let mean = mesh.mean_edge_length();
        assert!(mean > 1e4 * typical, "{mean} against {typical}");
        // against the mean, every face but the outlier's own reads as collapsed
        let marked = collapsed_faces(mesh.positions(), mesh.faces(), mean);
        for (f, face) in mesh.faces().iter().enumerate() {
            assert_eq!(marked[f], !face.contains(&17), "face {f}");
        }
        let h = collapse_length(&mesh);
        assert_eq!(h, mesh.median_edge_length());
        assert!((h / typical - 1.0).abs() < 0.05, "{h} against {typical}");
        assert!(!collapsed_faces(mesh.positions(), mesh.faces(), h).contains(&true));
        // the flow opens nothing
        let (_, report) =
            crate::flow::curvature_flow(&mesh, &crate::flow::FlowOptions::default(), &mut |_| true)
                .unwrap();
        assert!(report.collapsed.is_none(), "{:?}", report.collapsed);
        // a mesh whose edges are mostly of length zero falls back to the mean
        let tri = Mesh::new(
            vec![DVec3::ZERO, DVec3::ZERO, DVec3::X, DVec3::ZERO],
            vec![[0, 1, 2], [0, 1, 3]],
        )
        .unwrap();
        assert_eq!(tri.median_edge_length(), 0.0);
        assert_eq!(collapse_length(&tri), tri.mean_edge_length());
        assert!(collapse_length(&tri) > 0.0);
    }

    #[test]
    fn collapsed_faces_are_opened_in_their_plane_and_nothing_else_moves() {
        let mesh = shapes::cube(10);
        let topo = mesh.topology();
        let h = mesh.mean_edge_length();
        let mut p = mesh.positions().to_vec();
        // on the top face: one vertex put onto its neighbour (two faces collapse), and, apart
        // from it, one put onto the midpoint of two of its neighbours (collinear corners)
        let top = |q: DVec3| (q.z - 1.0).abs() < 1e-12 && q.x.abs() < 0.7 && q.y.abs() < 0.7;
        let a = (0..p.len()).find(|&v| top(p[v])).unwrap();
        let b = *topo.ring(a).iter().find(|&&u| top(p[u as usize])).unwrap() as usize;
        p[a] = p[b];
        let far = |v: usize| (p[v] - p[a]).length() > 4.0 * h;
        let c = (0..p.len()).find(|&v| top(p[v]) && far(v)).unwrap();
        let f = *topo.faces_of(c).first().unwrap() as usize;
        let [u, w] = {
            let o: Vec<u32> = mesh.faces()[f]
                .iter()
                .copied()
                .filter(|&x| x as usize != c)
                .collect();
            [o[0] as usize, o[1] as usize]
        };
        p[c] = 0.5 * (p[u] + p[w]);
        let before = collapsed_faces(&p, mesh.faces(), h);
        assert!(count(&before) >= 3, "{}", count(&before));
        let fixed = vec![false; p.len()];
        let mut q = p.clone();
        let r = open_collapsed(&mut q, mesh.faces(), topo, &fixed, h, 10);
        assert_eq!(r.collapsed_before, count(&before));
        assert_eq!(r.collapsed_after, 0, "{r:?}");
        assert_eq!(count(&collapsed_faces(&q, mesh.faces(), h)), 0);
        // only the corners of collapsed faces move, within the top face's plane
        let corners: Vec<usize> = (0..mesh.num_faces())
            .filter(|&f| before[f])
            .flat_map(|f| mesh.faces()[f].map(|v| v as usize))
            .collect();
        for v in 0..p.len() {
            if corners.contains(&v) {
                assert!((q[v].z - 1.0).abs() < 1e-12, "{v}: {:?}", q[v]);
            } else {
                assert_eq!(p[v], q[v], "vertex {v} moved");
            }
        }
        // no face turned over, and every face has an area of the cube's order again
        let min_area = mesh
            .faces()
            .iter()
            .map(|f| area_vector(&q, f).length())
            .fold(f64::INFINITY, f64::min);
        assert!(min_area > 0.01 * h * h, "{min_area}");
        assert_eq!(count(&folded_faces(&q, mesh.faces(), topo)), 0);
        // held corners stay, and their faces stay collapsed
        let mut q2 = p.clone();
        let r2 = open_collapsed(&mut q2, mesh.faces(), topo, &vec![true; p.len()], h, 10);
        assert_eq!((r2.collapsed_after, q2), (r.collapsed_before, p));
    }

    #[test]
    fn random_direction_noise_folds_are_undone_identically_for_any_scale_and_thread_count() {
        let cube = shapes::cube(16);
        let (noisy, _) = add_noise(
            &cube,
            &NoiseOptions {
                sigma: 0.5,
                seed: 5,
                direction: NoiseDirection::Random,
                ..NoiseOptions::default()
            },
        )
        .unwrap();
        let fixed = vec![false; noisy.num_vertices()];
        let mut q = noisy.positions().to_vec();
        let r = untangle(&mut q, noisy.faces(), noisy.topology(), &fixed, 10);
        assert!(r.folded_before > 20, "{r:?}");
        assert!(r.folded_after * 10 < r.folded_before, "{r:?}");
        // ×2⁵: the same moves, scaled exactly
        let big: Vec<DVec3> = noisy.positions().iter().map(|p| *p * 32.0).collect();
        let mut qb = big.clone();
        let rb = untangle(&mut qb, noisy.faces(), noisy.topology(), &fixed, 10);
        assert_eq!(r, rb);
        assert!(q.iter().zip(&qb).all(|(a, b)| *a * 32.0 == *b));
        // one thread
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let mut q1 = noisy.positions().to_vec();
        pool.install(|| untangle(&mut q1, noisy.faces(), noisy.topology(), &fixed, 10));
        assert_eq!(q, q1);
    }
}
