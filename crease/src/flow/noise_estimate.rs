//! Estimating the noise level of a mesh from the mesh alone (no ground truth).
//!
//! For each interior vertex, `d_i = (v_i − c_i)·n_i` is its height above the centroid `c_i` of
//! its one-ring along the vertex normal. On a smooth or curved region `d` varies slowly (it is
//! about `H ℓ²/2`), while independent noise makes it jump from vertex to vertex; the second
//! difference `r_i = d_i − mean_{j ∈ ring(i)} d_j` removes the smooth part. With independent
//! Gaussian offsets of standard deviation `σ` along the normals, on a regular valence-6
//! triangulation `r = (I − W)² ε` has standard deviation `σ·√(1.8472) ≈ 1.359 σ` (sum of the
//! squared stencil weights 49/36 + 6·25/324 + 6/1296 + 6/324). Creases and corners are a minority
//! of the vertices, so a robust scale (1.4826 × the median of |r_i|) ignores them:
//!
//! ```text
//! σ̂ = 1.4826 · median_i |r_i| / 1.359        (a length, in the mesh's units)
//! ```

use crate::mesh::{Mesh, VertexKind};

/// Standard deviation factor of the second-difference stencil on a valence-6 grid.
const STENCIL_STD: f64 = 1.359_117;

/// Robust estimate of the standard deviation of the normal noise, in the mesh's length unit
/// (divide by [`Mesh::mean_edge_length`] for the relative level). 0 for meshes with fewer than
/// 8 interior vertices.
pub fn estimate_noise(mesh: &Mesh) -> f64 {
    let topo = mesh.topology();
    let p = mesh.positions();
    let normals = mesh.vertex_normals();
    let n = mesh.num_vertices();
    let d: Vec<f64> = (0..n)
        .map(|v| {
            let r = topo.ring(v);
            if topo.kind[v] != VertexKind::Interior || r.is_empty() {
                return f64::NAN;
            }
            let c = r
                .iter()
                .fold(glam::DVec3::ZERO, |acc, &u| acc + p[u as usize])
                / r.len() as f64;
            (p[v] - c).dot(normals[v])
        })
        .collect();
    let mut res: Vec<f64> = (0..n)
        .filter_map(|v| {
            if d[v].is_nan() {
                return None;
            }
            let r = topo.ring(v);
            let mut s = 0.0;
            for &u in r {
                let du = d[u as usize];
                if du.is_nan() {
                    return None;
                }
                s += du;
            }
            Some((d[v] - s / r.len() as f64).abs())
        })
        .collect();
    if res.len() < 8 {
        return 0.0;
    }
    let mid = res.len() / 2;
    let (_, median, _) = res.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    1.4826 * *median / STENCIL_STD
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn recovers_the_noise_level_of_noisy_shapes() {
        for (mesh, sigma) in [
            (shapes::icosphere(5), 0.2),
            (shapes::cube(40), 0.3),
            (shapes::cube(40), 0.1),
        ] {
            let h = mesh.mean_edge_length();
            let noisy = shapes::add_normal_noise(&mesh, sigma, 4);
            let est = estimate_noise(&noisy) / h;
            assert!(
                (est - sigma).abs() < 0.2 * sigma,
                "sigma {sigma}: estimated {est}"
            );
        }
        // a clean smooth sphere is estimated as (nearly) noise-free
        let clean = shapes::icosphere(5);
        assert!(estimate_noise(&clean) / clean.mean_edge_length() < 0.02);
    }
}
