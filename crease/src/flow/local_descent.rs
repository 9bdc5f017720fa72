//! Exact-descent sweeps by independent vertex sets, for where explicit steps of the whole mesh
//! stall at the kinks of the energy.
//!
//! E20 is only piecewise smooth: a star changes type (its centre enters or leaves the convex hull
//! of its ring) or its hull changes combinatorially, and on the far side of such a kink the
//! gradient of the near side no longer points downhill. A flow that converges onto kinks at many
//! stars at once then finds no global step, however small, that lowers the energy.
//!
//! A sweep moves vertices one independent set at a time. Moving `v` changes only the stars
//! `S_v = {v} ∪ ring(v)`; two vertices at graph distance ≥ 3 have disjoint `S` and share no
//! face, so their moves are independent and the energy change of moving a whole set is the sum of
//! the local changes. Vertices are coloured greedily (in index order) so that vertices at distance
//! 1 or 2 get different colours; for each colour in turn, every vertex of that colour tries its
//! proposed displacement `d_v` scaled by `f_v = min(s_v, m_v)`, `s_v ∈ (0, MAX_TRUST]` its own
//! trust factor and `m_v ≥ 1` the caller's bound on the factor (the flow's: the step cap and the
//! stopping time), and keeps it if it lowers its local energy
//! `Σ_{s ∈ S_v} E_s + λ A_v |v − f_v|²` (by more than round-off) without flipping or collapsing
//! one of its faces. The total energy therefore never increases, and vertices away from kinks
//! keep moving. A success doubles `s_v` (up to [`MAX_TRUST`]), a failure quarters it; a vertex
//! whose factor fell below 1e-4 rests until one of its neighbours moves, which wakes it with
//! factor 1/16. Vertices stuck at a kink thus stop costing evaluations.
//! Vertices in the star of a vertex of more than `SWEEP_MAX_VALENCE` (256) neighbours are not
//! coloured and move in explicit steps only (`flow/step.rs`): each of their tries would rebuild
//! that large star.
//! Within a colour the vertices are processed in parallel, reading only positions that no vertex
//! of the colour writes: the result does not depend on the thread count.

use super::gradient::{star_term, Energy, Moved, StarBuffers};
use crate::mesh::Topology;
use glam::DVec3;
use rayon::prelude::*;

/// A distance-2 colouring: vertices of one class are pairwise at graph distance ≥ 3.
#[derive(Debug, Clone)]
pub(crate) struct Coloring {
    pub classes: Vec<Vec<u32>>,
}

impl Coloring {
    /// Greedy colouring in vertex order, considering only `movable` vertices.
    pub fn new(topo: &Topology, movable: &[bool]) -> Self {
        let n = topo.num_vertices;
        let mut color = vec![u32::MAX; n];
        let mut used: Vec<u32> = Vec::new(); // stamp per colour
        let mut classes: Vec<Vec<u32>> = Vec::new();
        for v in 0..n {
            if !movable[v] {
                continue;
            }
            let stamp = v as u32;
            let mark = |c: u32, used: &mut Vec<u32>| {
                if c != u32::MAX {
                    if used.len() <= c as usize {
                        used.resize(c as usize + 1, u32::MAX);
                    }
                    used[c as usize] = stamp;
                }
            };
            for &u in topo.ring(v) {
                mark(color[u as usize], &mut used);
                for &w in topo.ring(u as usize) {
                    mark(color[w as usize], &mut used);
                }
            }
            let c = (0..)
                .find(|&c| used.get(c as usize) != Some(&stamp))
                .unwrap_or(0);
            color[v] = c;
            if classes.len() <= c as usize {
                classes.resize(c as usize + 1, Vec::new());
            }
            classes[c as usize].push(v as u32);
        }
        Coloring { classes }
    }
}

/// Fidelity data: `λ A_v |v − f_v|²` per vertex.
pub(crate) struct Fidelity<'a> {
    pub lambda: f64,
    pub f0: &'a [DVec3],
    pub areas0: &'a [f64],
}

impl Fidelity<'_> {
    #[inline]
    fn at(&self, v: usize, p: DVec3) -> f64 {
        if self.lambda == 0.0 {
            0.0
        } else {
            self.lambda * self.areas0[v] * (p - self.f0[v]).length_squared()
        }
    }
}

/// Whether moving `v` to `to` keeps its faces from flipping or losing 90% of their area.
fn faces_ok_local(x: &[DVec3], topo: &Topology, faces: &[[u32; 3]], v: usize, to: DVec3) -> bool {
    let moved = Moved {
        base: x,
        moved: v,
        to,
    };
    use super::gradient::Positions;
    topo.faces_of(v).iter().all(|&f| {
        let [a, b, c] = faces[f as usize].map(|i| i as usize);
        let n0 = (x[b] - x[a]).cross(x[c] - x[a]);
        let n1 = (moved.at(b) - moved.at(a)).cross(moved.at(c) - moved.at(a));
        let l0 = n0.length();
        l0 == 0.0 || (n0.dot(n1) > 0.0 && n1.length() > 0.1 * l0)
    })
}

/// An accepted move: new position, local energy change, new energies of the stars it touches.
type Accepted = (DVec3, f64, Vec<f64>);

/// Smallest trust factor before a vertex rests.
const REST: f64 = 1e-4;

/// Largest trust factor: a vertex that keeps succeeding may move up to this multiple of its
/// proposal, within the caller's bound on the factor.
pub(crate) const MAX_TRUST: f64 = 4.0;

/// What a sweep did.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SweepStats {
    /// Vertices moved.
    pub moved: usize,
    /// Vertices that tried a move.
    pub tried: usize,
    /// Largest factor `f_v` of a moved vertex (0 if none moved).
    pub largest_factor: f64,
}

/// One sweep over all colours. `disp[v]` is the proposed displacement of `v` (zero for fixed
/// vertices); `max_factor[v] ≥ 1` bounds the factor of its move; `trust[v]` is its trust factor,
/// updated in place. `star_e[s]` is the energy term of star `s` at `x` ([`star_term`]); it is
/// kept up to date as vertices move, so that on return it holds the terms at the new `x`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep(
    x: &mut [DVec3],
    disp: &[DVec3],
    max_factor: &[f64],
    trust: &mut [f64],
    star_e: &mut [f64],
    topo: &Topology,
    faces: &[[u32; 3]],
    energy: Energy,
    fidelity: &Fidelity<'_>,
    coloring: &Coloring,
) -> SweepStats {
    let n = topo.num_vertices;
    debug_assert_eq!(star_e.len(), n);
    let mut moved_flag = vec![false; n];
    let mut moved = 0usize;
    let mut tried = 0usize;
    let mut largest_factor = 0.0f64;
    for class in &coloring.classes {
        let xs: &[DVec3] = x;
        let se: &[f64] = star_e;
        let tr: &[f64] = trust;
        let factor = |v: usize| tr[v].min(max_factor[v]);
        let results: Vec<(u32, Option<Accepted>)> = class
            .par_iter()
            .filter(|&&v| disp[v as usize] != DVec3::ZERO && tr[v as usize] >= REST)
            .map_init(StarBuffers::default, |buf, &v| {
                let vi = v as usize;
                let ring = topo.ring(vi);
                let e_old = se[vi]
                    + ring.iter().map(|&s| se[s as usize]).sum::<f64>()
                    + fidelity.at(vi, xs[vi]);
                let to = xs[vi] + disp[vi] * factor(vi);
                if !faces_ok_local(xs, topo, faces, vi, to) {
                    return (v, None);
                }
                let m = Moved {
                    base: xs,
                    moved: vi,
                    to,
                };
                let mut new_e = Vec::with_capacity(ring.len() + 1);
                new_e.push(star_term(&m, topo, faces, vi, energy, buf, None));
                for &s in ring {
                    new_e.push(star_term(&m, topo, faces, s as usize, energy, buf, None));
                }
                let e_new = new_e.iter().sum::<f64>() + fidelity.at(vi, to);
                // a decrease within round-off is no decrease
                if e_new < e_old - 1e-13 * e_old.abs().max(1.0) {
                    (v, Some((to, e_new - e_old, new_e)))
                } else {
                    (v, None)
                }
            })
            .collect();
        tried += results.len();
        for (v, result) in results {
            let vi = v as usize;
            match result {
                Some((to, _, es)) => {
                    largest_factor = largest_factor.max(trust[vi].min(max_factor[vi]));
                    x[vi] = to;
                    star_e[vi] = es[0];
                    for (k, &s) in topo.ring(vi).iter().enumerate() {
                        star_e[s as usize] = es[1 + k];
                    }
                    trust[vi] = (trust[vi] * 2.0).min(MAX_TRUST);
                    moved_flag[vi] = true;
                    moved += 1;
                }
                None => trust[vi] *= 0.25,
            }
        }
    }
    // wake resting vertices next to a moved one
    for (v, t) in trust.iter_mut().enumerate() {
        if *t < REST && topo.ring(v).iter().any(|&u| moved_flag[u as usize]) {
            *t = 1.0 / 16.0;
        }
    }
    SweepStats {
        moved,
        tried,
        largest_factor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn coloring_separates_vertices_by_three_edges() {
        let m = shapes::icosphere(2);
        let t = m.topology();
        let c = Coloring::new(t, &vec![true; m.num_vertices()]);
        let total: usize = c.classes.iter().map(|k| k.len()).sum();
        assert_eq!(total, m.num_vertices());
        for class in &c.classes {
            let mut near = std::collections::BTreeSet::new();
            for &v in class {
                let mut ball = vec![v];
                for &u in t.ring(v as usize) {
                    ball.push(u);
                    ball.extend_from_slice(t.ring(u as usize));
                }
                ball.sort_unstable();
                ball.dedup();
                for &w in class {
                    if w != v {
                        assert!(ball.binary_search(&w).is_err(), "{v} and {w} too close");
                    }
                }
                near.insert(v);
            }
        }
    }
}
