//! Vertex areas, vertex normals and local edge lengths used by the flows.
//!
//! - Barycentric area: `A_i = Σ_{f ∋ i} |f| / 3`.
//! - Mixed Voronoi area (Meyer, Desbrun, Schröder & Barr 2003): for a non-obtuse triangle the
//!   Voronoi part `(|e_ij|² cot γ_k + |e_ik|² cot γ_j) / 8`; for an obtuse one `|f|/2` to the obtuse
//!   corner and `|f|/4` to the others. Both sum to the total area.
//! - Vertex normal: normalised sum of face area vectors (area weighted).
//! - Local edge length `ℓ_i`: mean length of the edges at `v_i`.

use crate::mesh::Topology;
use glam::DVec3;

/// How the vertex area `A_i` of the flow `dv_i/dt = −(1/A_i) ∂E/∂v_i` is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AreaKind {
    /// One third of the incident triangle areas (default).
    #[default]
    Barycentric,
    /// Mixed Voronoi areas of Meyer et al. 2003.
    MixedVoronoi,
}

/// Vertex areas of the given kind (zero for isolated vertices).
pub fn vertex_areas(p: &[DVec3], faces: &[[u32; 3]], kind: AreaKind, out: &mut Vec<f64>) {
    out.clear();
    out.resize(p.len(), 0.0);
    for f in faces {
        let [a, b, c] = [f[0] as usize, f[1] as usize, f[2] as usize];
        let (pa, pb, pc) = (p[a], p[b], p[c]);
        let area = 0.5 * (pb - pa).cross(pc - pa).length();
        match kind {
            AreaKind::Barycentric => {
                for v in [a, b, c] {
                    out[v] += area / 3.0;
                }
            }
            AreaKind::MixedVoronoi => {
                let corners = [(a, pa, pb, pc), (b, pb, pc, pa), (c, pc, pa, pb)];
                let obtuse = corners
                    .iter()
                    .position(|(_, x, y, z)| (y - x).dot(z - x) < 0.0);
                match obtuse {
                    Some(o) => {
                        for (k, (v, ..)) in corners.iter().enumerate() {
                            out[*v] += if k == o { area / 2.0 } else { area / 4.0 };
                        }
                    }
                    None if area > 0.0 => {
                        // cot of the angle at each corner: (u·w)/|u×w|
                        let cot = |x: DVec3, y: DVec3, z: DVec3| {
                            let (u, w) = (y - x, z - x);
                            u.dot(w) / u.cross(w).length()
                        };
                        let (ca, cb, cc) = (cot(pa, pb, pc), cot(pb, pc, pa), cot(pc, pa, pb));
                        out[a] += ((pb - pa).length_squared() * cc
                            + (pc - pa).length_squared() * cb)
                            / 8.0;
                        out[b] += ((pc - pb).length_squared() * ca
                            + (pa - pb).length_squared() * cc)
                            / 8.0;
                        out[c] += ((pa - pc).length_squared() * cb
                            + (pb - pc).length_squared() * ca)
                            / 8.0;
                    }
                    None => {}
                }
            }
        }
    }
}

/// Area-weighted unit vertex normals.
pub fn vertex_normals(p: &[DVec3], faces: &[[u32; 3]], out: &mut Vec<DVec3>) {
    out.clear();
    out.resize(p.len(), DVec3::ZERO);
    for f in faces {
        let [a, b, c] = [f[0] as usize, f[1] as usize, f[2] as usize];
        let n = (p[b] - p[a]).cross(p[c] - p[a]);
        out[a] += n;
        out[b] += n;
        out[c] += n;
    }
    for n in out.iter_mut() {
        *n = n.normalize_or_zero();
    }
}

/// Mean length of the edges at each vertex (0 for isolated vertices).
pub fn local_edge_lengths(p: &[DVec3], topo: &Topology) -> Vec<f64> {
    (0..p.len())
        .map(|v| {
            let r = topo.ring(v);
            if r.is_empty() {
                0.0
            } else {
                r.iter()
                    .map(|&u| (p[u as usize] - p[v]).length())
                    .sum::<f64>()
                    / r.len() as f64
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn areas_sum_to_total_area() {
        let m = shapes::add_normal_noise(&shapes::icosphere(2), 0.3, 1);
        for kind in [AreaKind::Barycentric, AreaKind::MixedVoronoi] {
            let mut a = Vec::new();
            vertex_areas(m.positions(), m.faces(), kind, &mut a);
            let total: f64 = a.iter().sum();
            assert!((total - m.area()).abs() < 1e-12 * m.area(), "{kind:?}");
            assert!(a.iter().all(|&x| x > 0.0));
        }
    }
}
