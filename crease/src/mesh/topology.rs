//! Connectivity derived once from a triangle list.
//!
//! Conventions:
//! - Edges are unordered pairs `[a, b]` with `a < b`, sorted lexicographically; edge ids index
//!   [`Topology::edges`].
//! - The one-ring of a manifold vertex `v` is listed in the cyclic order of its faces: for an
//!   interior vertex with ring `r_0 … r_{k−1}`, face `j` of its fan is `(v, r_j, r_{j+1 mod k})` in
//!   the mesh's own (positive) orientation. A boundary vertex has an open fan: `k` faces and `k + 1`
//!   ring vertices, `r_0` and `r_k` on the boundary. A non-manifold vertex lists its distinct
//!   neighbours in increasing index order and its faces in file order.
//! - The Euler characteristic is `V − E + F` over referenced vertices only.

use std::collections::BTreeMap;

/// What kind of vertex this is, for the sums and for which vertices may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum VertexKind {
    /// A closed, consistently oriented fan of faces: the curvature sums run over these.
    Interior,
    /// One open fan: the vertex lies on a boundary loop.
    Boundary,
    /// Several fans, a non-manifold incident edge, or inconsistent orientation around it.
    NonManifold,
    /// No face uses this vertex.
    Isolated,
}

/// Connectivity of a triangle mesh. See the module docs for the conventions.
#[derive(Debug, Clone)]
pub struct Topology {
    /// Number of vertices (including unreferenced ones).
    pub num_vertices: usize,
    /// Number of faces.
    pub num_faces: usize,
    /// Kind of each vertex.
    pub kind: Vec<VertexKind>,
    /// CSR offsets into [`Topology::ring`], length `num_vertices + 1`.
    pub ring_offsets: Vec<u32>,
    /// Concatenated one-rings (see module docs for the order).
    pub ring: Vec<u32>,
    /// CSR offsets into [`Topology::vertex_faces`], length `num_vertices + 1`.
    pub vf_offsets: Vec<u32>,
    /// Concatenated incident faces of every vertex; for manifold vertices in fan order, so that
    /// face `j` of vertex `v` is `(v, ring[j], ring[j + 1])` (cyclically for interior vertices).
    pub vertex_faces: Vec<u32>,
    /// Distinct edges `[a, b]`, `a < b`, sorted.
    pub edges: Vec<[u32; 2]>,
    /// CSR offsets into [`Topology::edge_faces`], length `edges.len() + 1`.
    pub ef_offsets: Vec<u32>,
    /// Faces of every edge, in file order.
    pub edge_faces: Vec<u32>,
    /// Ids of edges with exactly one face.
    pub boundary_edges: Vec<u32>,
    /// Ids of edges with more than two faces, or two faces that traverse them in the same direction.
    pub non_manifold_edges: Vec<u32>,
    /// Connected component of each face (components numbered in order of their first face).
    pub face_component: Vec<u32>,
    /// Number of connected components (of faces).
    pub num_components: usize,
    /// Number of vertices no face refers to.
    pub unreferenced_vertices: usize,
    /// `V − E + F`, counting referenced vertices only.
    pub euler_characteristic: i64,
}

impl Topology {
    /// Derives the topology of `faces` over `num_vertices` vertices (indices must be in range).
    pub fn build(num_vertices: usize, faces: &[[u32; 3]]) -> Topology {
        let nv = num_vertices;
        let nf = faces.len();
        // vertex -> faces, CSR in file order
        let mut vf_offsets = vec![0u32; nv + 1];
        for f in faces {
            for &v in f {
                vf_offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..nv {
            vf_offsets[i + 1] += vf_offsets[i];
        }
        let mut fill = vf_offsets.clone();
        let mut vertex_faces = vec![0u32; vf_offsets[nv] as usize];
        for (fi, f) in faces.iter().enumerate() {
            for &v in f {
                let slot = &mut fill[v as usize];
                vertex_faces[*slot as usize] = fi as u32;
                *slot += 1;
            }
        }

        // edges: for each vertex a, its neighbours b > a, sorted
        let mut edges: Vec<[u32; 2]> = Vec::with_capacity(nf * 3 / 2 + 8);
        let mut edge_start = vec![0u32; nv + 1];
        let mut scratch: Vec<u32> = Vec::new();
        for a in 0..nv {
            scratch.clear();
            for &fi in &vertex_faces[vf_offsets[a] as usize..vf_offsets[a + 1] as usize] {
                for &b in &faces[fi as usize] {
                    if b as usize > a {
                        scratch.push(b);
                    }
                }
            }
            scratch.sort_unstable();
            scratch.dedup();
            edge_start[a] = edges.len() as u32;
            edges.extend(scratch.iter().map(|&b| [a as u32, b]));
        }
        edge_start[nv] = edges.len() as u32;
        let edge_id = |a: u32, b: u32| -> usize {
            let (a, b) = if a < b { (a, b) } else { (b, a) };
            let lo = edge_start[a as usize] as usize;
            let hi = edge_start[a as usize + 1] as usize;
            lo + edges[lo..hi]
                .binary_search_by_key(&b, |e| e[1])
                .expect("edge exists")
        };

        // edge -> faces; also count directed uses to detect inconsistent orientation
        let ne = edges.len();
        let mut ef_offsets = vec![0u32; ne + 1];
        let mut forward = vec![0u32; ne]; // uses as a -> b with a < b
        for f in faces {
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                if a == b {
                    continue; // a repeated index is no edge
                }
                let e = edge_id(a, b);
                ef_offsets[e + 1] += 1;
                if a < b {
                    forward[e] += 1;
                }
            }
        }
        for e in 0..ne {
            ef_offsets[e + 1] += ef_offsets[e];
        }
        let mut fill = ef_offsets.clone();
        let mut edge_faces = vec![0u32; ef_offsets[ne] as usize];
        for (fi, f) in faces.iter().enumerate() {
            for k in 0..3 {
                if f[k] == f[(k + 1) % 3] {
                    continue;
                }
                let e = edge_id(f[k], f[(k + 1) % 3]);
                edge_faces[fill[e] as usize] = fi as u32;
                fill[e] += 1;
            }
        }
        let mut boundary_edges = Vec::new();
        let mut non_manifold_edges = Vec::new();
        for e in 0..ne {
            let count = ef_offsets[e + 1] - ef_offsets[e];
            if count == 1 {
                boundary_edges.push(e as u32);
            } else if count > 2 || forward[e] != 1 {
                non_manifold_edges.push(e as u32);
            }
        }
        let mut edge_bad = vec![false; ne];
        for &e in &non_manifold_edges {
            edge_bad[e as usize] = true;
        }

        // fans: order each vertex's faces and ring
        let mut kind = vec![VertexKind::Isolated; nv];
        let mut ring_offsets = vec![0u32; nv + 1];
        let mut ring: Vec<u32> = Vec::with_capacity(vertex_faces.len() + nv);
        let mut ordered_faces = vec![0u32; vertex_faces.len()];
        let mut corners: Vec<(u32, u32, u32)> = Vec::new(); // (next, prev, face)
        let mut used: Vec<bool> = Vec::new();
        for v in 0..nv {
            let lo = vf_offsets[v] as usize;
            let hi = vf_offsets[v + 1] as usize;
            ring_offsets[v] = ring.len() as u32;
            if lo == hi {
                continue;
            }
            corners.clear();
            let mut bad = false;
            for &fi in &vertex_faces[lo..hi] {
                let f = faces[fi as usize];
                let k = f.iter().position(|&x| x as usize == v).expect("face has v");
                corners.push((f[(k + 1) % 3], f[(k + 2) % 3], fi));
                if f[(k + 1) % 3] as usize == v
                    || f[(k + 2) % 3] as usize == v
                    || f[(k + 1) % 3] == f[(k + 2) % 3]
                {
                    bad = true; // degenerate index triple
                } else if edge_bad[edge_id(v as u32, f[(k + 1) % 3])]
                    || edge_bad[edge_id(v as u32, f[(k + 2) % 3])]
                {
                    bad = true;
                }
            }
            let fan = if bad {
                None
            } else {
                order_fan(&corners, &mut used)
            };
            match fan {
                Some((order, closed)) => {
                    kind[v] = if closed {
                        VertexKind::Interior
                    } else {
                        VertexKind::Boundary
                    };
                    for (j, &c) in order.iter().enumerate() {
                        ordered_faces[lo + j] = corners[c].2;
                        ring.push(corners[c].0);
                    }
                    if !closed {
                        ring.push(corners[*order.last().expect("non-empty")].1);
                    }
                }
                None => {
                    kind[v] = VertexKind::NonManifold;
                    ordered_faces[lo..hi].copy_from_slice(&vertex_faces[lo..hi]);
                    let start = ring.len();
                    for &(a, b, _) in &corners {
                        ring.push(a);
                        ring.push(b);
                    }
                    ring[start..].sort_unstable();
                    let mut w = start;
                    for r in start..ring.len() {
                        if r == start || ring[r] != ring[w - 1] {
                            ring[w] = ring[r];
                            w += 1;
                        }
                    }
                    ring.truncate(w);
                }
            }
        }
        ring_offsets[nv] = ring.len() as u32;

        // components by union-find over face vertices
        let mut parent: Vec<u32> = (0..nv as u32).collect();
        fn find(p: &mut [u32], mut x: u32) -> u32 {
            while p[x as usize] != x {
                p[x as usize] = p[p[x as usize] as usize];
                x = p[x as usize];
            }
            x
        }
        for f in faces {
            let r0 = find(&mut parent, f[0]);
            for &v in &f[1..] {
                let r = find(&mut parent, v);
                if r != r0 {
                    let (lo, hi) = if r < r0 { (r, r0) } else { (r0, r) };
                    parent[hi as usize] = lo;
                }
            }
        }
        let mut label: BTreeMap<u32, u32> = BTreeMap::new();
        let mut face_component = Vec::with_capacity(nf);
        for f in faces {
            let r = find(&mut parent, f[0]);
            let next = label.len() as u32;
            face_component.push(*label.entry(r).or_insert(next));
        }
        let unreferenced = kind.iter().filter(|k| **k == VertexKind::Isolated).count();
        let euler = (nv - unreferenced) as i64 - ne as i64 + nf as i64;
        Topology {
            num_vertices: nv,
            num_faces: nf,
            kind,
            ring_offsets,
            ring,
            vf_offsets,
            vertex_faces: ordered_faces,
            edges,
            ef_offsets,
            edge_faces,
            boundary_edges,
            non_manifold_edges,
            face_component,
            num_components: label.len(),
            unreferenced_vertices: unreferenced,
            euler_characteristic: euler,
        }
    }

    /// The one-ring of vertex `v` (see the module docs for its order).
    pub fn ring(&self, v: usize) -> &[u32] {
        &self.ring[self.ring_offsets[v] as usize..self.ring_offsets[v + 1] as usize]
    }

    /// The faces around vertex `v` (in fan order for manifold vertices).
    pub fn faces_of(&self, v: usize) -> &[u32] {
        &self.vertex_faces[self.vf_offsets[v] as usize..self.vf_offsets[v + 1] as usize]
    }

    /// The faces of edge `e`.
    pub fn faces_of_edge(&self, e: usize) -> &[u32] {
        &self.edge_faces[self.ef_offsets[e] as usize..self.ef_offsets[e + 1] as usize]
    }

    /// Whether vertex `v` is interior (closed manifold fan).
    pub fn is_interior(&self, v: usize) -> bool {
        self.kind[v] == VertexKind::Interior
    }

    /// The vertices a surface flow holds in place: isolated ones always, boundary and
    /// non-manifold ones when `fix_boundary`, and the `pins`. `Err(pin)` names the first pin
    /// that is not a vertex index.
    pub fn held_vertices(&self, fix_boundary: bool, pins: &[u32]) -> Result<Vec<bool>, u32> {
        let mut held: Vec<bool> = self
            .kind
            .iter()
            .map(|k| match k {
                VertexKind::Interior => false,
                VertexKind::Isolated => true,
                _ => fix_boundary,
            })
            .collect();
        for &v in pins {
            *held.get_mut(v as usize).ok_or(v)? = true;
        }
        Ok(held)
    }

    /// Number of boundary vertices.
    pub fn num_boundary_vertices(&self) -> usize {
        self.kind
            .iter()
            .filter(|k| **k == VertexKind::Boundary)
            .count()
    }

    /// Number of non-manifold vertices.
    pub fn num_non_manifold_vertices(&self) -> usize {
        self.kind
            .iter()
            .filter(|k| **k == VertexKind::NonManifold)
            .count()
    }

    /// Whether every edge has exactly two consistently oriented faces (no boundary, no
    /// non-manifold element).
    pub fn is_closed_manifold(&self) -> bool {
        self.boundary_edges.is_empty()
            && self.non_manifold_edges.is_empty()
            && self
                .kind
                .iter()
                .all(|k| matches!(k, VertexKind::Interior | VertexKind::Isolated))
    }
}

/// Orders the corners `(next, prev, face)` of one vertex into a single fan. Returns the order and
/// whether the fan is closed, or `None` when the corners form several fans (non-manifold vertex).
fn order_fan(corners: &[(u32, u32, u32)], used: &mut Vec<bool>) -> Option<(Vec<usize>, bool)> {
    let k = corners.len();
    used.clear();
    used.resize(k, false);
    // Successor of corner c is the corner whose `next` equals c's `prev`.
    let find_by_next = |x: u32| -> Option<usize> {
        let mut hit = None;
        for (i, c) in corners.iter().enumerate() {
            if c.0 == x {
                if hit.is_some() {
                    return Some(usize::MAX); // ambiguous
                }
                hit = Some(i);
            }
        }
        hit
    };
    // Start: a corner whose `next` is no corner's `prev` (open fan), else corner 0.
    let mut start = 0;
    let mut closed = true;
    for (i, c) in corners.iter().enumerate() {
        if !corners.iter().any(|d| d.1 == c.0) {
            start = i;
            closed = false;
            break;
        }
    }
    let mut order = Vec::with_capacity(k);
    let mut cur = start;
    loop {
        if used[cur] {
            return None;
        }
        used[cur] = true;
        order.push(cur);
        match find_by_next(corners[cur].1) {
            Some(usize::MAX) => return None,
            Some(nxt) => {
                if nxt == start {
                    break;
                }
                cur = nxt;
            }
            None => break,
        }
    }
    if order.len() != k {
        return None;
    }
    // A closed fan must return to its start; an open fan must not.
    let ends_at_start = find_by_next(corners[*order.last()?].1) == Some(start);
    if closed != ends_at_start {
        return None;
    }
    Some((order, closed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> Vec<[u32; 3]> {
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]
    }

    #[test]
    fn tetrahedron_is_closed_sphere() {
        let t = Topology::build(4, &tetra());
        assert_eq!(t.edges.len(), 6);
        assert_eq!(t.euler_characteristic, 2);
        assert!(t.is_closed_manifold());
        assert_eq!(t.num_components, 1);
        for v in 0..4 {
            assert_eq!(t.ring(v).len(), 3);
            // fan order: face j is (v, r_j, r_{j+1})
            let r = t.ring(v);
            let fs = t.faces_of(v);
            for j in 0..3 {
                let f = tetra()[fs[j] as usize];
                let k = f.iter().position(|&x| x as usize == v).unwrap();
                assert_eq!(f[(k + 1) % 3], r[j]);
                assert_eq!(f[(k + 2) % 3], r[(j + 1) % 3]);
            }
        }
    }

    #[test]
    fn open_fan_and_isolated_vertex() {
        // two triangles sharing an edge, plus an unused vertex 4
        let faces = vec![[0, 1, 2], [0, 2, 3]];
        let t = Topology::build(5, &faces);
        assert_eq!(t.kind[0], VertexKind::Boundary);
        assert_eq!(t.ring(0), &[1, 2, 3]);
        assert_eq!(t.kind[4], VertexKind::Isolated);
        assert_eq!(t.boundary_edges.len(), 4);
        assert_eq!(t.unreferenced_vertices, 1);
        assert_eq!(t.euler_characteristic, 4 - 5 + 2);
    }

    #[test]
    fn held_vertices_follow_the_kinds_and_the_pins() {
        // open fan 0..3 plus isolated 4; the closed tetrahedron holds nothing unpinned
        let t = Topology::build(5, &[[0, 1, 2], [0, 2, 3]]);
        assert_eq!(
            t.held_vertices(false, &[]),
            Ok(vec![false, false, false, false, true])
        );
        assert_eq!(t.held_vertices(true, &[]), Ok(vec![true; 5]));
        let closed = Topology::build(4, &tetra());
        assert_eq!(
            closed.held_vertices(true, &[2]),
            Ok(vec![false, false, true, false])
        );
        assert_eq!(closed.held_vertices(false, &[1, 4, 9]), Err(4));
    }

    #[test]
    fn bowtie_vertex_is_non_manifold() {
        let faces = vec![[0, 1, 2], [0, 3, 4]];
        let t = Topology::build(5, &faces);
        assert_eq!(t.kind[0], VertexKind::NonManifold);
        assert_eq!(t.ring(0), &[1, 2, 3, 4]);
        assert_eq!(t.num_components, 1);
    }

    #[test]
    fn edge_with_three_faces_is_non_manifold() {
        let faces = vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]];
        let t = Topology::build(5, &faces);
        assert_eq!(t.non_manifold_edges.len(), 1);
        assert_eq!(t.kind[0], VertexKind::NonManifold);
        assert_eq!(t.kind[1], VertexKind::NonManifold);
    }

    #[test]
    fn repeated_indices_do_not_panic() {
        // regression: a face [0, 0, 1] made the edge lookup fail
        let faces = vec![[0, 0, 1], [0, 1, 2], [1, 1, 1]];
        let t = Topology::build(3, &faces);
        assert_eq!(t.kind[0], VertexKind::NonManifold);
        assert_eq!(t.kind[1], VertexKind::NonManifold);
        assert!(t.edges.iter().all(|e| e[0] < e[1]));
    }

    #[test]
    fn two_components() {
        let mut faces = tetra();
        faces.extend(tetra().iter().map(|f| [f[0] + 4, f[1] + 4, f[2] + 4]));
        let t = Topology::build(8, &faces);
        assert_eq!(t.num_components, 2);
        assert_eq!(t.euler_characteristic, 4);
    }
}
