//! Counting the defects that a loaded mesh keeps: degenerate and duplicate faces, unreferenced
//! vertices, boundary and non-manifold edges, non-manifold vertices.
//!
//! The definitions follow [`crate::mesh::Topology`], but the counts are computed with far less
//! memory (one corner list per vertex, about the size of the face array), so that checking a
//! freshly read mesh does not cost more than reading it:
//! - a face is **degenerate** when it repeats a vertex index, or when its three corners are exactly
//!   collinear (all three coordinate-plane projections have an exactly zero `orient2d`, computed
//!   with robust predicates; so a merely thin face is not degenerate);
//! - a face is a **duplicate** when it has the same vertex indices, in any order, as an earlier
//!   face (each repetition counts once);
//! - an edge `{a, b}` (`a ≠ b`) is a **boundary** edge when exactly one face uses it, and
//!   **non-manifold** when more than two faces use it or when two faces traverse it in the same
//!   direction (inconsistent orientation);
//! - a vertex is **non-manifold** when a face repeats it, when one of its edges is non-manifold, or
//!   when its faces do not form a single fan (closed or open), e.g. two cones touching at a tip.

use crate::Mesh;
use glam::DVec3;
use rayon::prelude::*;
use robust::{orient2d, Coord};

/// The defect counts of a mesh (see the module docs for the definitions).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct MeshIssues {
    /// Faces with a repeated index or exactly collinear corners.
    pub degenerate_faces: usize,
    /// Faces with the same vertex indices as an earlier face.
    pub duplicate_faces: usize,
    /// Vertices that no face uses.
    pub unreferenced_vertices: usize,
    /// Edges with exactly one face.
    pub boundary_edges: usize,
    /// Edges with more than two faces, or two faces of inconsistent orientation.
    pub non_manifold_edges: usize,
    /// Vertices whose faces do not form one consistently oriented fan.
    pub non_manifold_vertices: usize,
}

/// Counts the defects of `mesh` without building its full topology.
pub fn find_issues(mesh: &Mesh) -> MeshIssues {
    count_issues(mesh.positions(), mesh.faces())
}

/// As [`find_issues`], on raw arrays (every index must be in range).
pub(crate) fn count_issues(positions: &[DVec3], faces: &[[u32; 3]]) -> MeshIssues {
    // The exact predicates lose their exactness when products underflow or overflow: test
    // collinearity on a copy scaled by a power of two (which changes no sign) when the
    // coordinates are far from 1.
    let k = crate::mesh::scale::positions_exponent(positions);
    let scaled: Vec<DVec3>;
    let positions = if (-250..=250).contains(&k) {
        positions
    } else {
        let s = |x: f64| crate::mesh::scale_pow2(x, -k);
        scaled = positions
            .iter()
            .map(|p| DVec3::new(s(p.x), s(p.y), s(p.z)))
            .collect();
        &scaled
    };
    let mut out = MeshIssues {
        degenerate_faces: faces
            .par_iter()
            .filter(|f| is_degenerate(positions, f))
            .count(),
        duplicate_faces: count_duplicates(faces),
        ..MeshIssues::default()
    };
    let nv = positions.len();

    // Corners by vertex: for face (v, n, p) in cyclic order, vertex v gets corner (n, p).
    let mut offsets = vec![0u32; nv + 1];
    for f in faces {
        for &v in f {
            offsets[v as usize + 1] += 1;
        }
    }
    for i in 0..nv {
        offsets[i + 1] += offsets[i];
    }
    let mut corners = vec![(0u32, 0u32); offsets[nv] as usize];
    {
        let mut fill = offsets.clone();
        for f in faces {
            for k in 0..3 {
                let slot = &mut fill[f[k] as usize];
                corners[*slot as usize] = (f[(k + 1) % 3], f[(k + 2) % 3]);
                *slot += 1;
            }
        }
    }

    // Vertices are independent: count them in parallel chunks and add the integer counts, which
    // gives the same totals for any thread count.
    let per_vertex = (0..nv)
        .into_par_iter()
        .with_min_len(4096)
        .fold(VertexCounts::default, |mut acc, v| {
            let cs = &corners[offsets[v] as usize..offsets[v + 1] as usize];
            acc.add_vertex(v as u32, cs);
            acc
        })
        .reduce(VertexCounts::default, |a, b| VertexCounts {
            unreferenced: a.unreferenced + b.unreferenced,
            boundary_edges: a.boundary_edges + b.boundary_edges,
            non_manifold_edges: a.non_manifold_edges + b.non_manifold_edges,
            non_manifold_vertices: a.non_manifold_vertices + b.non_manifold_vertices,
            scratch: Vec::new(),
        });
    out.unreferenced_vertices = per_vertex.unreferenced;
    out.boundary_edges = per_vertex.boundary_edges;
    out.non_manifold_edges = per_vertex.non_manifold_edges;
    out.non_manifold_vertices = per_vertex.non_manifold_vertices;
    out
}

/// Fans larger than this use sorted look-ups instead of linear scans.
const SMALL_FAN: usize = 32;

#[derive(Default)]
struct VertexCounts {
    unreferenced: usize,
    boundary_edges: usize,
    non_manifold_edges: usize,
    non_manifold_vertices: usize,
    scratch: Vec<u32>,
}

impl VertexCounts {
    /// Counts vertex `v` with corners `cs`, and the edges from `v` to higher-numbered vertices.
    fn add_vertex(&mut self, v: u32, cs: &[(u32, u32)]) {
        if cs.is_empty() {
            self.unreferenced += 1;
            return;
        }
        let mut bad = cs.iter().any(|&(n, p)| n == v || p == v);
        // Edges {v, w}: every use appears in v's corners, as v→w (next == w) or w→v (prev == w).
        let small = cs.len() <= SMALL_FAN;
        let (mut nexts, mut prevs) = (Vec::new(), Vec::new());
        if !small {
            nexts = cs.iter().map(|c| c.0).collect();
            prevs = cs.iter().map(|c| c.1).collect();
            nexts.sort_unstable();
            prevs.sort_unstable();
        }
        let count_in = |sorted: &[u32], w: u32| {
            sorted.partition_point(|&x| x <= w) - sorted.partition_point(|&x| x < w)
        };
        let targets = &mut self.scratch;
        targets.clear();
        targets.extend(cs.iter().flat_map(|&(n, p)| [n, p]).filter(|&w| w != v));
        targets.sort_unstable();
        targets.dedup();
        let mut manifold_edges = true;
        for &w in targets.iter() {
            let (out_uses, in_uses) = if small {
                (
                    cs.iter().filter(|c| c.0 == w).count(),
                    cs.iter().filter(|c| c.1 == w).count(),
                )
            } else {
                (count_in(&nexts, w), count_in(&prevs, w))
            };
            let total = out_uses + in_uses;
            let edge_bad = total > 2 || (total == 2 && out_uses != 1);
            manifold_edges &= !edge_bad;
            if w > v {
                if total == 1 {
                    self.boundary_edges += 1;
                } else if edge_bad {
                    self.non_manifold_edges += 1;
                }
            }
        }
        bad |= !manifold_edges;
        if !bad && !single_fan(cs, !small) {
            bad = true;
        }
        if bad {
            self.non_manifold_vertices += 1;
        }
    }
}

/// Whether corners `(next, prev)` with consistently oriented manifold edges form one fan.
fn single_fan(cs: &[(u32, u32)], large: bool) -> bool {
    // With manifold edges, each neighbour is the `next` of at most one corner and the `prev` of
    // at most one corner, so the successor relation (c → the corner whose next is c's prev)
    // splits the corners into disjoint paths and cycles: one fan iff one piece.
    let mut by_next: Vec<(u32, u32)> = Vec::new();
    if large {
        by_next = cs
            .iter()
            .enumerate()
            .map(|(i, c)| (c.0, i as u32))
            .collect();
        by_next.sort_unstable();
    }
    let find = |x: u32| -> Option<usize> {
        if large {
            by_next
                .binary_search_by_key(&x, |e| e.0)
                .ok()
                .map(|i| by_next[i].1 as usize)
        } else {
            cs.iter().position(|c| c.0 == x)
        }
    };
    // An open fan starts at the corner whose `next` is no corner's `prev`.
    let start = if large {
        let mut prevs: Vec<u32> = cs.iter().map(|c| c.1).collect();
        prevs.sort_unstable();
        cs.iter().position(|c| prevs.binary_search(&c.0).is_err())
    } else {
        cs.iter().position(|c| !cs.iter().any(|d| d.1 == c.0))
    }
    .unwrap_or(0);
    // Visited corners: a bit mask for small fans, a vector for large ones.
    let mut mask: u64 = 0;
    let mut visited: Vec<bool> = if large {
        vec![false; cs.len()]
    } else {
        Vec::new()
    };
    let mut seen = |i: usize| -> bool {
        if large {
            std::mem::replace(&mut visited[i], true)
        } else {
            let was = mask & (1 << i) != 0;
            mask |= 1 << i;
            was
        }
    };
    let mut cur = start;
    let mut count = 0;
    while !seen(cur) {
        count += 1;
        match find(cs[cur].1) {
            Some(next) => cur = next,
            None => break,
        }
    }
    count == cs.len()
}

/// Repeated index, or exactly collinear corners.
fn is_degenerate(positions: &[DVec3], f: &[u32; 3]) -> bool {
    let [a, b, c] = *f;
    if a == b || b == c || a == c {
        return true;
    }
    let (pa, pb, pc) = (
        positions[a as usize],
        positions[b as usize],
        positions[c as usize],
    );
    let proj = |p: DVec3, i: usize, j: usize| Coord { x: p[i], y: p[j] };
    [(0, 1), (1, 2), (2, 0)]
        .iter()
        .all(|&(i, j)| orient2d(proj(pa, i, j), proj(pb, i, j), proj(pc, i, j)) == 0.0)
}

/// Number of faces whose sorted index triple equals that of an earlier face.
pub(crate) fn count_duplicates(faces: &[[u32; 3]]) -> usize {
    // Sorted triples packed into one integer each: integer sorting is much faster than
    // lexicographic array comparison.
    let mut keys: Vec<u128> = faces
        .par_iter()
        .map(|f| {
            let mut k = *f;
            k.sort_unstable();
            (u128::from(k[0]) << 64) | (u128::from(k[1]) << 32) | u128::from(k[2])
        })
        .collect();
    keys.par_sort_unstable();
    keys.windows(2).filter(|w| w[0] == w[1]).count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// The same counts, taken from the full topology (an independent construction).
    fn from_topology(mesh: &Mesh) -> (usize, usize, usize, usize) {
        let t = mesh.topology();
        (
            t.unreferenced_vertices,
            t.boundary_edges.len(),
            t.non_manifold_edges.len(),
            t.num_non_manifold_vertices(),
        )
    }

    fn lean(mesh: &Mesh) -> (usize, usize, usize, usize) {
        let i = find_issues(mesh);
        (
            i.unreferenced_vertices,
            i.boundary_edges,
            i.non_manifold_edges,
            i.non_manifold_vertices,
        )
    }

    fn mesh(p: &[[f64; 3]], f: &[[u32; 3]]) -> Mesh {
        Mesh::from_arrays(p, f).unwrap()
    }

    #[test]
    fn closed_shapes_have_no_issues() {
        for m in [
            shapes::icosphere(2),
            shapes::torus(2.0, 0.5, 12, 8),
            shapes::cube(3),
            shapes::tetrahedron(),
        ] {
            assert_eq!(find_issues(&m), MeshIssues::default());
            assert_eq!(lean(&m), from_topology(&m));
        }
    }

    #[test]
    fn agrees_with_topology_on_defective_meshes() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [5.0, 5.0, 5.0],
            [1.0, 1.0, 1.0],
        ];
        let cases: Vec<Vec<[u32; 3]>> = vec![
            // open strip of two triangles, plus unreferenced vertices
            vec![[0, 1, 2], [1, 3, 2]],
            // three faces on edge 0-1
            vec![[0, 1, 2], [1, 0, 3], [1, 0, 4]],
            // inconsistent orientation across edge 0-1
            vec![[0, 1, 2], [0, 1, 3]],
            // bow-tie: two fans touching at vertex 0
            vec![[0, 1, 2], [0, 4, 6], [0, 6, 3]],
            // a closed tetrahedron with one face flipped
            vec![[0, 2, 1], [0, 1, 4], [0, 4, 2], [1, 4, 2]],
        ];
        for faces in cases {
            let m = mesh(&p, &faces);
            assert_eq!(lean(&m), from_topology(&m), "faces {faces:?}");
        }
        // Spot checks of the definitions themselves.
        let m = mesh(&p, &[[0, 1, 2], [1, 0, 3], [1, 0, 4]]);
        assert_eq!(find_issues(&m).non_manifold_edges, 1);
        let m = mesh(&p, &[[0, 1, 2], [0, 4, 6], [0, 6, 3]]);
        assert_eq!(find_issues(&m).non_manifold_vertices, 1);
        assert_eq!(find_issues(&m).boundary_edges, 7);
    }

    /// A bipyramid over an `n`-gon: two apexes with `n` faces each (closed surface).
    fn bipyramid(n: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let mut p = vec![[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
        let mut f = Vec::new();
        for i in 0..n {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            p.push([a.cos(), a.sin(), 0.0]);
            let (u, w) = (2 + i as u32, 2 + ((i + 1) % n) as u32);
            f.push([0, u, w]);
            f.push([1, w, u]);
        }
        (p, f)
    }

    #[test]
    fn large_fans_agree_with_topology() {
        for n in [5, 31, 32, 33, 100] {
            let (p, f) = bipyramid(n);
            let m = mesh(&p, &f);
            assert_eq!(find_issues(&m), MeshIssues::default(), "n = {n}");
            // Open it (drop one face at each apex), then pinch it (a bow-tie at apex 0).
            let open: Vec<[u32; 3]> = f[2..].to_vec();
            let m = mesh(&p, &open);
            assert_eq!(lean(&m), from_topology(&m), "open, n = {n}");
            assert_eq!(find_issues(&m).boundary_edges, 4);
            let pinched: Vec<[u32; 3]> = f
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != 0 && *i != 2 * (n / 2))
                .map(|(_, f)| *f)
                .collect();
            let m = mesh(&p, &pinched);
            assert_eq!(lean(&m), from_topology(&m), "pinched, n = {n}");
            assert_eq!(find_issues(&m).non_manifold_vertices, 1, "pinched, n = {n}");
        }
        let cone = shapes::cone_patch(64, 0.5);
        assert_eq!(lean(&cone), from_topology(&cone));
    }

    #[test]
    fn degenerate_and_duplicate_faces() {
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 1e-300, 0.0],
        ];
        // collinear (0,1,2); tiny but not collinear (0,1,4); repeated index (0,0,3); duplicates
        let faces = [
            [0, 1, 2],
            [0, 1, 4],
            [0, 0, 3],
            [0, 1, 3],
            [3, 0, 1],
            [1, 0, 3],
        ];
        let i = count_issues(
            &p.iter().map(|a| DVec3::from_array(*a)).collect::<Vec<_>>(),
            &faces,
        );
        assert_eq!(i.degenerate_faces, 2);
        assert_eq!(i.duplicate_faces, 2);
    }

    #[test]
    fn random_meshes_agree_with_topology() {
        // Random small triangle soups over few vertices give every kind of defect.
        let mut rng = crate::rng::StableRng::new(7);
        let p: Vec<[f64; 3]> = (0..8)
            .map(|_| [rng.uniform(), rng.uniform(), rng.uniform()])
            .collect();
        for _ in 0..300 {
            let nf = 1 + (rng.uniform() * 10.0) as usize;
            let mut faces = Vec::new();
            while faces.len() < nf {
                let f = [0, 1, 2].map(|_| (rng.uniform() * 8.0) as u32 % 8);
                if f[0] != f[1] && f[1] != f[2] && f[0] != f[2] {
                    faces.push(f);
                }
            }
            let m = mesh(&p, &faces);
            assert_eq!(lean(&m), from_topology(&m), "faces {faces:?}");
        }
    }
}
