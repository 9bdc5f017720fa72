//! Welding a mesh split along seams: coincident boundary vertices merged for the computation.
//!
//! Many exporters duplicate a vertex wherever a per-vertex attribute changes across an edge: at
//! texture seams, at creases where each side has its own normal (a CAD part exported with
//! flat-shaded normals is split along every sharp edge), or everywhere (a *triangle soup*, each
//! face with its own three corners). The copies lie at exactly the same position, and each is on
//! a boundary edge of the split mesh. Read as it is, such a mesh is open along every seam: its
//! seam vertices are boundary vertices, which the denoisers hold fixed, and a soup has no vertex
//! left to move (`crease denoise` returned it unchanged).
//!
//! [`weld_seams`] merges every set of vertices that are on a boundary edge (an edge with one
//! face) and have bit-identical coordinates (`−0.0` and `0.0` taken as equal) into its first
//! vertex in index order, and renumbers the vertices that remain in their original order. Faces
//! are renumbered, then coherently oriented again ([`Mesh::orient_coherently`]), since the two
//! sides of a seam may list their faces in opposite orders. Vertices that are not on a boundary
//! edge are never merged: two closed parts that touch at a point stay two parts. The denoisers
//! run on the welded mesh ([`crate::eval::denoiser::run_method`]) and every copy then takes the
//! position of the vertex it was merged into, so the output has the input's vertices, in its
//! order, and the seams stay closed. What welding makes non-manifold (three sheets on one edge)
//! is held fixed, as in any mesh.

use super::Mesh;
use rayon::prelude::*;
use std::collections::HashMap;

/// A mesh with the coincident boundary vertices of its source merged ([`weld_seams`]).
#[derive(Debug, Clone)]
pub struct Welded {
    /// The welded mesh: the source's vertices but the merged copies, in their order, and its
    /// faces renumbered (coherently oriented again).
    pub mesh: Mesh,
    /// For every vertex of the source, its vertex in [`Welded::mesh`].
    pub map: Vec<u32>,
    /// Number of source vertices merged into an earlier one.
    pub merged: usize,
}

impl Welded {
    /// Positions of the welded mesh spread back to the source's vertices: each vertex takes the
    /// position of the vertex it was merged into.
    pub fn spread<T: Copy>(&self, welded: &[T]) -> Vec<T> {
        self.map.iter().map(|&w| welded[w as usize]).collect()
    }
}

/// The bits of a coordinate, `−0.0` as `0.0`.
#[inline]
fn key(x: f64) -> u64 {
    if x == 0.0 {
        0
    } else {
        x.to_bits()
    }
}

/// For every vertex of `mesh`, the vertex it is merged into (itself when kept), and the number
/// merged; `None` when no two boundary vertices coincide.
fn targets(mesh: &Mesh) -> Option<(Vec<u32>, usize)> {
    let on_boundary = boundary_vertices(mesh)?;
    let n = mesh.num_vertices();
    let p = mesh.positions();
    let mut first: HashMap<[u64; 3], u32> = HashMap::new();
    let mut target: Vec<u32> = (0..n as u32).collect();
    let mut merged = 0;
    for v in 0..n {
        if !on_boundary[v] {
            continue;
        }
        match first.entry(p[v].to_array().map(key)) {
            std::collections::hash_map::Entry::Occupied(e) => {
                target[v] = *e.get();
                merged += 1;
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(v as u32);
            }
        }
    }
    (merged > 0).then_some((target, merged))
}

/// Which vertices are on a boundary edge (an edge of one face); `None` when no edge is. From
/// the topology when the mesh has built it, else from a sorted list of the edges, which is
/// dropped again: a closed mesh, the common case, does not keep a topology of the input only
/// to find that it has no seam (95 MB at 932k vertices).
fn boundary_vertices(mesh: &Mesh) -> Option<Vec<bool>> {
    let n = mesh.num_vertices();
    let mut on_boundary = vec![false; n];
    let mut any = false;
    if let Some(topo) = mesh.topology_if_built() {
        for &e in &topo.boundary_edges {
            for v in topo.edges[e as usize] {
                on_boundary[v as usize] = true;
            }
            any = true;
        }
        return any.then_some(on_boundary);
    }
    let mut edges: Vec<u64> = mesh
        .faces()
        .par_iter()
        .flat_map_iter(|f| {
            (0..3).filter_map(move |k| {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                (a != b).then_some((u64::from(a.min(b)) << 32) | u64::from(a.max(b)))
            })
        })
        .collect();
    edges.par_sort_unstable();
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j] == edges[i] {
            j += 1;
        }
        if j == i + 1 {
            on_boundary[(edges[i] >> 32) as usize] = true;
            on_boundary[(edges[i] & 0xffff_ffff) as usize] = true;
            any = true;
        }
        i = j;
    }
    any.then_some(on_boundary)
}

/// Number of vertices [`weld_seams`] merges into an earlier one (0 when it has none to weld).
pub fn seam_vertices(mesh: &Mesh) -> usize {
    targets(mesh).map_or(0, |(_, merged)| merged)
}

/// `mesh` with its coincident boundary vertices merged (see the module docs); `None` when no
/// two boundary vertices coincide.
pub fn weld_seams(mesh: &Mesh) -> Option<Welded> {
    let (target, merged) = targets(mesh)?;
    let n = mesh.num_vertices();
    let p = mesh.positions();
    // renumber the kept vertices in order; a merged vertex maps to its target's new number
    let mut map = vec![0u32; n];
    let mut positions = Vec::with_capacity(n - merged);
    for v in 0..n {
        if target[v] as usize == v {
            map[v] = positions.len() as u32;
            positions.push(p[v]);
        }
    }
    for v in 0..n {
        map[v] = map[target[v] as usize];
    }
    let faces: Vec<[u32; 3]> = mesh
        .faces()
        .iter()
        .map(|f| f.map(|v| map[v as usize]))
        .collect();
    let mut welded = Mesh::new(positions, faces).ok()?;
    welded.orient_coherently();
    Some(Welded {
        mesh: welded,
        map,
        merged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::VertexKind;
    use crate::shapes;
    use glam::DVec3;

    /// `mesh` as a triangle soup: every face with its own three corners.
    fn soup(mesh: &Mesh) -> Mesh {
        let mut positions = Vec::new();
        let mut faces = Vec::new();
        for f in mesh.faces() {
            let base = positions.len() as u32;
            for &v in f {
                positions.push(mesh.positions()[v as usize]);
            }
            faces.push([base, base + 1, base + 2]);
        }
        Mesh::new(positions, faces).unwrap()
    }

    #[test]
    fn a_soup_welds_back_to_the_closed_mesh() {
        let m = shapes::icosphere(2);
        let s = soup(&m);
        assert!(s.topology().kind.iter().all(|k| *k == VertexKind::Boundary));
        let w = weld_seams(&s).unwrap();
        assert_eq!(w.merged, s.num_vertices() - m.num_vertices());
        assert_eq!(w.mesh.num_vertices(), m.num_vertices());
        let t = w.mesh.topology();
        assert!(t.boundary_edges.is_empty() && t.non_manifold_edges.is_empty());
        assert!(t.kind.iter().all(|k| *k == VertexKind::Interior));
        assert_eq!(t.euler_characteristic, 2);
        // every corner maps to a vertex at its own position
        for (v, &w_v) in w.map.iter().enumerate() {
            assert_eq!(w.mesh.positions()[w_v as usize], s.positions()[v]);
        }
        assert_eq!(w.spread(w.mesh.positions()), s.positions());
    }

    #[test]
    fn boundary_vertices_from_the_edge_list_are_the_topology_s() {
        let cube = shapes::cube(4);
        // open: the cube without some faces, with a fin (an edge of three faces) and a face
        // that repeats a vertex
        let mut faces: Vec<[u32; 3]> = cube.faces()[5..].to_vec();
        faces.push([faces[0][0], faces[0][1], faces[3][2]]);
        faces.push([faces[1][0], faces[1][0], faces[7][1]]);
        for m in [
            Mesh::new(cube.positions().to_vec(), faces).unwrap(),
            soup(&shapes::icosphere(1)),
            shapes::icosphere(1),
        ] {
            let fresh = Mesh::new(m.positions().to_vec(), m.faces().to_vec()).unwrap();
            assert!(fresh.topology_if_built().is_none());
            let from_edges = boundary_vertices(&fresh);
            assert!(fresh.topology_if_built().is_none(), "no topology was built");
            let t = m.topology();
            let mut want = vec![false; m.num_vertices()];
            for &e in &t.boundary_edges {
                for v in t.edges[e as usize] {
                    want[v as usize] = true;
                }
            }
            let want = want.iter().any(|&b| b).then_some(want);
            assert_eq!(from_edges, want);
            assert_eq!(boundary_vertices(&m), want);
        }
    }

    #[test]
    fn only_boundary_vertices_merge_and_the_order_is_kept() {
        // two tetrahedra that touch at one vertex (closed, coincident interior vertices) are
        // left alone
        let t = shapes::tetrahedron();
        let mut positions = t.positions().to_vec();
        let shift = positions[0] * 2.0;
        positions.extend(t.positions().iter().map(|&p| shift - p));
        let n = t.num_vertices() as u32;
        let mut faces = t.faces().to_vec();
        faces.extend(t.faces().iter().map(|f| [f[0] + n, f[2] + n, f[1] + n]));
        let two = Mesh::new(positions, faces).unwrap();
        assert_eq!(two.positions()[0], two.positions()[n as usize]);
        assert!(weld_seams(&two).is_none());
        // a square of two triangles split along its diagonal, one side listed the other way
        // round, and -0.0 on one copy: the copies merge, the first of each kept, in order
        let p = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ];
        let split = Mesh::new(p, vec![[0, 1, 2], [3, 4, 5]]).unwrap();
        let w = weld_seams(&split).unwrap();
        assert_eq!(w.merged, 2);
        assert_eq!(w.map, vec![0, 1, 2, 0, 3, 2]);
        assert_eq!(w.mesh.num_vertices(), 4);
        let t = w.mesh.topology();
        assert!(t.non_manifold_edges.is_empty(), "re-oriented coherently");
        assert_eq!(t.boundary_edges.len(), 4);
        // nothing coincides: nothing to weld
        let m = shapes::icosphere(1);
        assert!(weld_seams(&m).is_none());
    }
}
