//! Energies E20 (Banchoff–Kühnel total absolute curvature) and E19 (naive) and their analytic
//! gradients with respect to the vertex positions.
//!
//! Conventions. Sums run over *interior* vertices `I` (closed manifold stars); other vertices
//! contribute nothing (see [`crate::curvature`]). With `Θ_i` the total angle and `Φ_i` the hull
//! angle at `v_i`:
//!
//! ```text
//! E20 = Σ_{i∈I} (2π + Θ_i − 2Φ_i)                                  (eqs. 20–21)
//! E19 = Σ_{i∈I} |2π − Θ_i|                                          (eq. 19)
//! ```
//!
//! Every term is a sum of angles `θ = ∠(a − v, b − v)`, whose gradient is closed-form: with unit
//! edges `ê_a, ê_b` and `c = cos θ`,
//! `∂θ/∂a = −(ê_b − c ê_a)/(|a − v| sin θ)`, likewise for `b`, and `∂θ/∂v = −(∂θ/∂a + ∂θ/∂b)`.
//!
//! For E20 the Θ part needs no angle of an interior vertex: the angles of every triangle sum to
//! π, so `Σ_{i∈I} Θ_i = mπ − Σ_{j∉I} Θ_j − Σ_f D_f` (`m` faces, `D_f = π − (angle sum of f)`,
//! zero except for a face with two coincident corners, whose angles are taken as 0) and
//! `∇ Σ_{i∈I} Θ_i = −Σ_{j∉I} ∇Θ_j` (on a closed mesh the gradient of E20 comes only from the
//! hull angles). The energy is evaluated the same way, without the `Θ_i` of interior stars:
//!
//! ```text
//! E20 = Σ_{i∈I} 2(2π − Φ_i)  −  Σ_{j∉I} Θ_j  +  π (m − 2|I|)  −  Σ_f D_f
//! ```
//!
//! Each star's term `2(2π − Φ_i) = 2κ⁺_i` is 0 for a saddle or flat star (no hull angle to
//! compute) and small elsewhere, and `π (m − 2|I|)` is exact (on a closed mesh it is `−2πχ`),
//! so the sum has far less cancellation than `Σ (2π + Θ_i − 2Φ_i)`. Each `κ⁺_i` takes one
//! `atan2` ([`crate::curvature::hull_deficit`]: the argument of the product of its hull arcs'
//! complex numbers), not one per arc, and the gradient needs no angle.
//! A non-interior vertex's term is `−Θ_j`, so the energy of the stars around a moved vertex
//! still gives the whole change of E20 (`flow/local_descent.rs`). The hull faces of each star are decided
//! exactly ([`crate::curvature::star_hull()`]); the energy is not differentiable where a star
//! changes type, and there the gradient of the current type is used, as in the paper.
//!
//! The gradient is assembled deterministically: each star writes its contributions into its own
//! slots (centre, then one per ring position), computed in parallel over fixed blocks of
//! vertices; each vertex then gathers its slots in a fixed order. Results are bit-identical for
//! any number of threads.

use crate::curvature::{angle_between, star_hull, HullScratch};
use crate::mesh::{Mesh, Topology, VertexKind};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};

/// Which curvature energy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Energy {
    /// E20, total absolute Gaussian curvature after Banchoff–Kühnel (the model of the paper).
    Tagc,
    /// E19, the naive Σ|2π − Θ_i| the paper shows to fail.
    Naive,
}

/// Gradient of the angle `∠(a − v, b − v)` with respect to `(v, a, b)`; zero when the angle is
/// degenerate (an edge of zero length, or `sin θ` below 1e-12), where it is not defined.
#[inline]
pub fn angle_gradient(v: DVec3, a: DVec3, b: DVec3) -> (f64, DVec3, DVec3, DVec3) {
    let theta = angle_between(a - v, b - v);
    let (gv, ga, gb) = angle_gradient_only(v, a, b);
    (theta, gv, ga, gb)
}

/// [`angle_gradient`] without the angle itself (no `atan2`).
#[inline]
pub fn angle_gradient_only(v: DVec3, a: DVec3, b: DVec3) -> (DVec3, DVec3, DVec3) {
    let ea = a - v;
    let eb = b - v;
    let la = ea.length();
    let lb = eb.length();
    if la == 0.0 || lb == 0.0 {
        return (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    }
    let ua = ea / la;
    let ub = eb / lb;
    let c = ua.dot(ub);
    let pa = ub - ua * c; // length sin θ, perpendicular to ê_a towards ê_b
    let pb = ua - ub * c;
    let s = ua.cross(ub).length();
    if s < 1e-12 {
        return (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
    }
    let ga = -pa / (la * s);
    let gb = -pb / (lb * s);
    (-(ga + gb), ga, gb)
}

/// Precomputed connectivity and buffers for repeated energy/gradient evaluations. Built on the
/// first evaluation, not by [`GradientWorkspace::new`], so that a workspace made before other
/// work (the flow's initialisation) holds no memory in the meantime.
#[derive(Debug, Clone, Default)]
pub struct GradientWorkspace {
    /// First slot of vertex v's star: `ring_offsets[v] + v`.
    base: Vec<usize>,
    /// For ring entry `p` of vertex `j` (neighbour `s`), the position of `j` in `ring(s)`.
    twin: Vec<u32>,
    contrib: Vec<DVec3>,
    blocks: Vec<(usize, usize)>,
    /// Each star's energy term at the last evaluation (the terms the energy sums).
    stars: Vec<f64>,
}

const BLOCK: usize = 256;

impl GradientWorkspace {
    /// A workspace for a topology (its buffers are built on first use).
    pub fn new(_topo: &Topology) -> Self {
        GradientWorkspace::default()
    }

    /// Each star's term of the energy at the last [`energy_and_gradient`] evaluation (empty
    /// before the first): the values [`energy_of`] sums, bit for bit.
    pub(crate) fn star_energies(&self) -> &[f64] {
        &self.stars
    }

    /// Builds the buffers for `topo` unless they are built.
    fn prepare(&mut self, topo: &Topology) {
        let n = topo.num_vertices;
        if self.base.len() == n + 1 && self.twin.len() == topo.ring.len() {
            return;
        }
        let base: Vec<usize> = (0..=n).map(|v| topo.ring_offsets[v] as usize + v).collect();
        let twin: Vec<u32> = (0..n)
            .into_par_iter()
            .flat_map_iter(|j| {
                topo.ring(j).iter().map(move |&s| {
                    topo.ring(s as usize)
                        .iter()
                        .position(|&x| x as usize == j)
                        .map_or(u32::MAX, |q| q as u32)
                })
            })
            .collect();
        self.blocks = (0..n.div_ceil(BLOCK))
            .map(|b| (b * BLOCK, ((b + 1) * BLOCK).min(n)))
            .collect();
        self.contrib = vec![DVec3::ZERO; base[n]];
        self.stars = vec![0.0; n];
        self.base = base;
        self.twin = twin;
    }
}

/// Scratch buffers for evaluating one star.
#[derive(Debug, Default)]
pub(crate) struct StarBuffers {
    ring: Vec<DVec3>,
    hull: Vec<u32>,
    scratch: HullScratch,
}

/// Read access to vertex positions: a slice, or a slice with one vertex moved.
pub(crate) trait Positions: Sync {
    /// Position of vertex `i`.
    fn at(&self, i: usize) -> DVec3;
}

impl Positions for [DVec3] {
    #[inline]
    fn at(&self, i: usize) -> DVec3 {
        self[i]
    }
}

/// Positions `base` with vertex `moved` placed at `to`.
pub(crate) struct Moved<'a> {
    pub base: &'a [DVec3],
    pub moved: usize,
    pub to: DVec3,
}

impl Positions for Moved<'_> {
    #[inline]
    fn at(&self, i: usize) -> DVec3 {
        if i == self.moved {
            self.to
        } else {
            self.base[i]
        }
    }
}

/// Energy of one star, and (if `slots` is given) its gradient contributions written into
/// `slots[0]` (centre) and `slots[1 + p]` (ring position p).
pub(crate) fn star_term<P: Positions + ?Sized>(
    p: &P,
    topo: &Topology,
    faces: &[[u32; 3]],
    v: usize,
    energy: Energy,
    buf: &mut StarBuffers,
    slots: Option<&mut [DVec3]>,
) -> f64 {
    let ring = topo.ring(v);
    let c = p.at(v);
    let kind = topo.kind[v];
    let mut slots = slots;
    if let Some(s) = slots.as_deref_mut() {
        s.fill(DVec3::ZERO);
    }
    match (energy, kind) {
        (_, VertexKind::Isolated) => 0.0,
        (Energy::Tagc, VertexKind::Interior) => {
            buf.ring.clear();
            buf.ring.extend(ring.iter().map(|&u| p.at(u as usize)));
            let pointed = star_hull(c, &buf.ring, &mut buf.hull, &mut buf.scratch);
            if !pointed {
                // saddle or flat star: Φ = 2π, no term and no gradient
                return 0.0;
            }
            let kplus = buf.scratch.hull_deficit(&buf.hull, pointed);
            let Some(s) = slots else {
                return 2.0 * kplus;
            };
            let h = buf.hull.len();
            let arcs = if h == 2 { 1 } else { h };
            let w = if h == 2 { -4.0 } else { -2.0 };
            for j in 0..arcs {
                let a = buf.hull[j] as usize;
                let b = buf.hull[(j + 1) % h] as usize;
                let (gv, ga, gb) = angle_gradient_only(c, buf.ring[a], buf.ring[b]);
                s[0] += gv * w;
                s[1 + a] += ga * w;
                s[1 + b] += gb * w;
            }
            2.0 * kplus
        }
        (Energy::Tagc, _) => {
            // Boundary / non-manifold vertex: contributes −Θ_v and −∇Θ_v (see module docs).
            let mut theta = 0.0;
            for &f in topo.faces_of(v) {
                let face = faces[f as usize];
                let kpos = face.iter().position(|&x| x as usize == v).unwrap_or(0);
                let a = face[(kpos + 1) % 3];
                let b = face[(kpos + 2) % 3];
                if a as usize == v || b as usize == v {
                    continue;
                }
                let (pa, pb) = (p.at(a as usize), p.at(b as usize));
                if let Some(s) = slots.as_deref_mut() {
                    let (th, gv, ga, gb) = angle_gradient(c, pa, pb);
                    theta += th;
                    let ia = ring.iter().position(|&x| x == a).unwrap_or(0);
                    let ib = ring.iter().position(|&x| x == b).unwrap_or(0);
                    s[0] -= gv;
                    s[1 + ia] -= ga;
                    s[1 + ib] -= gb;
                } else {
                    theta += angle_between(pa - c, pb - c);
                }
            }
            -theta
        }
        (Energy::Naive, VertexKind::Interior) => {
            let k = ring.len();
            let mut theta = 0.0;
            for j in 0..k {
                theta += angle_between(
                    p.at(ring[j] as usize) - c,
                    p.at(ring[(j + 1) % k] as usize) - c,
                );
            }
            let kg = TAU - theta;
            if let Some(s) = slots {
                // ∂|2π − Θ|/∂x = −sign(k_G) ∂Θ/∂x
                let sign = if kg > 0.0 {
                    1.0
                } else if kg < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                for j in 0..k {
                    let jn = (j + 1) % k;
                    let (_, gv, ga, gb) =
                        angle_gradient(c, p.at(ring[j] as usize), p.at(ring[jn] as usize));
                    s[0] -= gv * sign;
                    s[1 + j] -= ga * sign;
                    s[1 + jn] -= gb * sign;
                }
            }
            kg.abs()
        }
        (Energy::Naive, _) => 0.0,
    }
}

/// Energy of the mesh with positions `p` (topology `topo`), computed in parallel, deterministic.
pub fn energy_of(p: &[DVec3], topo: &Topology, faces: &[[u32; 3]], energy: Energy) -> f64 {
    let n = topo.num_vertices;
    let sums: Vec<f64> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map_init(StarBuffers::default, |buf, b| {
            (b * BLOCK..((b + 1) * BLOCK).min(n))
                .map(|v| star_term(p, topo, faces, v, energy, buf, None))
                .sum::<f64>()
        })
        .collect();
    sums.iter().sum::<f64>() + global_term(p, topo, faces, energy)
}

/// The energy from its star terms `stars` (each [`star_term`] at `p`, in vertex order): the
/// same sum as [`energy_of`] in the same order, so the same bits, without evaluating a star.
pub(crate) fn energy_from_stars(
    stars: &[f64],
    p: &[DVec3],
    topo: &Topology,
    faces: &[[u32; 3]],
    energy: Energy,
) -> f64 {
    let sums: Vec<f64> = stars
        .chunks(BLOCK)
        .map(|block| block.iter().copied().sum::<f64>())
        .collect();
    sums.iter().sum::<f64>() + global_term(p, topo, faces, energy)
}

/// The part of the energy that no star carries: for E20, `π (m − 2|I|) − Σ_f D_f` (module
/// docs); 0 for E19.
fn global_term(p: &[DVec3], topo: &Topology, faces: &[[u32; 3]], energy: Energy) -> f64 {
    if energy != Energy::Tagc {
        return 0.0;
    }
    let interior = topo
        .kind
        .iter()
        .filter(|k| **k == VertexKind::Interior)
        .count() as i64;
    let exact = PI * (faces.len() as i64 - 2 * interior) as f64;
    // faces with two coincident corners: their angles (0 by `angle_between`) do not sum to π
    // (collected in face order and summed sequentially: the same bits for any thread count)
    let deficits: Vec<f64> = faces
        .par_iter()
        .filter_map(|f| {
            let [a, b, c] = [p[f[0] as usize], p[f[1] as usize], p[f[2] as usize]];
            (a == b || b == c || c == a).then(|| {
                PI - angle_between(b - a, c - a)
                    - angle_between(c - b, a - b)
                    - angle_between(a - c, b - c)
            })
        })
        .collect();
    exact - deficits.iter().sum::<f64>()
}

/// Energy and gradient (`grad` is resized to the vertex count), deterministic for any thread
/// count.
pub fn energy_and_gradient(
    p: &[DVec3],
    topo: &Topology,
    faces: &[[u32; 3]],
    energy: Energy,
    ws: &mut GradientWorkspace,
    grad: &mut Vec<DVec3>,
) -> f64 {
    let n = topo.num_vertices;
    ws.prepare(topo);
    let base = &ws.base;
    // Split the slot buffer into per-block slices.
    type Block<'a> = (usize, usize, &'a mut [DVec3], &'a mut [f64]);
    let mut slices: Vec<Block> = Vec::with_capacity(ws.blocks.len());
    let mut rest: &mut [DVec3] = &mut ws.contrib;
    let mut rest_stars: &mut [f64] = &mut ws.stars;
    for &(v0, v1) in &ws.blocks {
        let (head, tail) = rest.split_at_mut(base[v1] - base[v0]);
        let (star_head, star_tail) = rest_stars.split_at_mut(v1 - v0);
        slices.push((v0, v1, head, star_head));
        rest = tail;
        rest_stars = star_tail;
    }
    let sums: Vec<f64> = slices
        .into_par_iter()
        .map_init(StarBuffers::default, |buf, (v0, v1, slice, stars)| {
            let mut e = 0.0;
            for v in v0..v1 {
                let lo = base[v] - base[v0];
                let hi = base[v + 1] - base[v0];
                let t = star_term(p, topo, faces, v, energy, buf, Some(&mut slice[lo..hi]));
                stars[v - v0] = t;
                e += t;
            }
            e
        })
        .collect();
    let contrib = &ws.contrib;
    let twin = &ws.twin;
    grad.resize(n, DVec3::ZERO);
    grad.par_iter_mut().enumerate().for_each(|(j, g)| {
        let mut acc = contrib[base[j]];
        let off = topo.ring_offsets[j] as usize;
        for (pidx, &s) in topo.ring(j).iter().enumerate() {
            let q = twin[off + pidx];
            if q != u32::MAX {
                acc += contrib[base[s as usize] + 1 + q as usize];
            }
        }
        *g = acc;
    });
    sums.iter().sum::<f64>() + global_term(p, topo, faces, energy)
}

/// E20 or E19 of a mesh and its gradient (one evaluation; the flows reuse a workspace instead).
pub fn mesh_energy_gradient(mesh: &Mesh, energy: Energy) -> (f64, Vec<DVec3>) {
    let topo = mesh.topology();
    let mut ws = GradientWorkspace::new(topo);
    let mut g = Vec::new();
    let e = energy_and_gradient(
        mesh.positions(),
        topo,
        mesh.faces(),
        energy,
        &mut ws,
        &mut g,
    );
    (e, g)
}

/// E20 or E19 of a mesh.
pub fn mesh_energy(mesh: &Mesh, energy: Energy) -> f64 {
    energy_of(mesh.positions(), mesh.topology(), mesh.faces(), energy)
}

/// The smallest value E20 can take on a connected closed mesh of Euler characteristic χ:
/// `2π(4 − χ)` (on several components, the sum of theirs).
pub fn tight_bound(euler_characteristic: i64) -> f64 {
    2.0 * PI * (4 - euler_characteristic) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curvature::vertex_curvatures;
    use crate::shapes;

    /// Energy of the stars that contain `v` (all that changes when `v` moves): keeps the finite
    /// differences free of the round-off of a mesh-wide sum.
    fn local_energy(p: &[DVec3], topo: &Topology, faces: &[[u32; 3]], e: Energy, v: usize) -> f64 {
        let mut buf = StarBuffers::default();
        std::iter::once(v as u32)
            .chain(topo.ring(v).iter().copied())
            .map(|s| star_term(p, topo, faces, s as usize, e, &mut buf, None))
            .sum()
    }

    fn fd_check(mesh: &Mesh, energy: Energy, tol: f64) {
        let (_, g) = mesh_energy_gradient(mesh, energy);
        let topo = mesh.topology();
        let mut checked = 0;
        let mut rng = crate::rng::StableRng::new(3);
        for _ in 0..40 {
            let v = rng.below(mesh.num_vertices() as u64) as usize;
            for axis in 0..3 {
                let h = 1e-6 * mesh.mean_edge_length();
                let mut p = mesh.positions().to_vec();
                let e = local_energy(&p, topo, mesh.faces(), energy, v);
                p[v][axis] += h;
                let ep = local_energy(&p, topo, mesh.faces(), energy, v);
                p[v][axis] -= 2.0 * h;
                let em = local_energy(&p, topo, mesh.faces(), energy, v);
                // skip where a star changes type inside the stencil (energy not smooth there)
                let e_plus = ep - e;
                let e_minus = e - em;
                if (e_plus - e_minus).abs() > 1e-3 * (e_plus.abs() + e_minus.abs()) + 1e-12 {
                    continue;
                }
                let fd = (ep - em) / (2.0 * h);
                let an = g[v][axis];
                let scale = fd.abs().max(an.abs()).max(1e-6);
                assert!(
                    (fd - an).abs() / scale < tol,
                    "vertex {v} axis {axis}: fd {fd} analytic {an}"
                );
                checked += 1;
            }
        }
        assert!(checked > 60, "only {checked} smooth samples");
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let m = shapes::add_normal_noise(&shapes::cube(5), 0.3, 11);
        fd_check(&m, Energy::Tagc, 1e-6);
        fd_check(&m, Energy::Naive, 1e-6);
        let open = shapes::add_normal_noise(&shapes::cone_patch(9, 0.4), 0.1, 2);
        let (_, g) = mesh_energy_gradient(&open, Energy::Tagc);
        assert!(g.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn star_terms_of_the_gradient_pass_sum_to_the_energy_bit_for_bit() {
        // a mesh with interior, boundary and coincident-corner faces, more than one block
        let mut m = shapes::add_normal_noise(&shapes::torus(1.0, 0.4, 40, 24), 0.3, 9);
        let n = m.num_vertices();
        let mut p = m.positions().to_vec();
        p[7] = p[8];
        m.set_positions(p);
        let open = shapes::add_normal_noise(&shapes::cone_patch(12, 0.3), 0.2, 3);
        for mesh in [&m, &open] {
            for e in [Energy::Tagc, Energy::Naive] {
                let (t, f) = (mesh.topology(), mesh.faces());
                let mut ws = GradientWorkspace::new(t);
                let mut g = Vec::new();
                let eg = energy_and_gradient(mesh.positions(), t, f, e, &mut ws, &mut g);
                let stars = ws.star_energies().to_vec();
                assert_eq!(stars.len(), mesh.num_vertices());
                let mut buf = StarBuffers::default();
                for (v, &sv) in stars.iter().enumerate() {
                    let direct = star_term(mesh.positions(), t, f, v, e, &mut buf, None);
                    assert_eq!(sv.to_bits(), direct.to_bits(), "star {v}");
                }
                let from_stars = energy_from_stars(&stars, mesh.positions(), t, f, e);
                let direct = energy_of(mesh.positions(), t, f, e);
                assert_eq!(from_stars.to_bits(), direct.to_bits());
                assert_eq!(eg.to_bits(), direct.to_bits());
            }
        }
        assert!(n > 2 * BLOCK);
    }

    #[test]
    fn energy_matches_curvature_totals() {
        let m = shapes::add_normal_noise(&shapes::icosphere(3), 0.4, 5);
        let c = vertex_curvatures(&m);
        assert!((mesh_energy(&m, Energy::Tagc) - c.totals.e20).abs() < 1e-9);
        assert!((mesh_energy(&m, Energy::Naive) - c.totals.e19).abs() < 1e-9);
    }
}
