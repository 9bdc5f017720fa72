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
//! [`weld_seams`] finds the seams from the boundary edges (edges with one face): boundary
//! edges whose ends lie at the same two positions (bit-identical coordinates, `−0.0` and `0.0`
//! taken as equal) form a seam when the third corners of their faces lie at two or more
//! positions, i.e. when the edge joins faces on different sides of it. The two sides of a
//! double-sided sheet (a sheet and a reversed copy with its own vertices) also have coinciding
//! rims, but there each rim edge's faces lie on each other: welding them would make a pillow
//! of zero thickness whose rim is a fold, which the flows pull in, so they are left as they
//! are. Every set of vertices that are ends of seam edges and lie at one position is merged
//! into its first vertex in index order, and the vertices that remain are renumbered in their
//! original order. Faces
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
/// merged; `None` when there is nothing to weld (see the module docs for the rule).
fn targets(mesh: &Mesh) -> Option<(Vec<u32>, usize)> {
    let edges = boundary_edges(mesh)?;
    let n = mesh.num_vertices();
    let p = mesh.positions();
    // position ids: the first vertex (in index order) at each position the edges touch
    let mut touched = vec![false; n];
    for e in &edges {
        for v in e {
            touched[*v as usize] = true;
        }
    }
    let mut first: HashMap<[u64; 3], u32> = HashMap::new();
    let mut pid = vec![u32::MAX; n];
    for v in 0..n {
        if touched[v] {
            pid[v] = *first.entry(p[v].to_array().map(key)).or_insert(v as u32);
        }
    }
    drop(first);
    // boundary edges grouped by the positions of their ends; a group whose faces' third
    // corners lie at two or more positions joins faces on different sides: a seam
    let mut groups: Vec<(u64, u32, u32)> = edges
        .iter()
        .enumerate()
        .map(|(i, &[a, b, c])| {
            let (x, y) = (pid[a as usize], pid[b as usize]);
            let g = (u64::from(x.min(y)) << 32) | u64::from(x.max(y));
            (g, pid[c as usize], i as u32)
        })
        .collect();
    groups.par_sort_unstable();
    let mut seam = vec![false; n];
    let mut i = 0;
    while i < groups.len() {
        let mut j = i + 1;
        while j < groups.len() && groups[j].0 == groups[i].0 {
            j += 1;
        }
        if groups[i..j].iter().any(|g| g.1 != groups[i].1) {
            for g in &groups[i..j] {
                let [a, b, _] = edges[g.2 as usize];
                seam[a as usize] = true;
                seam[b as usize] = true;
            }
        }
        i = j;
    }
    let mut target: Vec<u32> = (0..n as u32).collect();
    let mut rep: HashMap<u32, u32> = HashMap::new();
    let mut merged = 0;
    for v in 0..n {
        if !seam[v] {
            continue;
        }
        let r = *rep.entry(pid[v]).or_insert(v as u32);
        if r != v as u32 {
            target[v] = r;
            merged += 1;
        }
    }
    (merged > 0).then_some((target, merged))
}

/// The boundary edges of `mesh` (edges of one face), each as `[a, b, c]` with `c` the third
/// corner of its face; `None` when it has none. From the topology when the mesh has built it,
/// else from a sorted list of the edges, which is dropped again: a closed mesh, the common
/// case, does not keep a topology of the input only to find that it has no seam (95 MB at
/// 932k vertices).
fn boundary_edges(mesh: &Mesh) -> Option<Vec<[u32; 3]>> {
    let faces = mesh.faces();
    let third = |f: usize, a: u32, b: u32| -> u32 {
        let face = faces[f];
        face.into_iter()
            .find(|&v| v != a && v != b)
            .unwrap_or(face[0])
    };
    if let Some(topo) = mesh.topology_if_built() {
        let out: Vec<[u32; 3]> = topo
            .boundary_edges
            .iter()
            .map(|&e| {
                let [a, b] = topo.edges[e as usize];
                let f = topo.edge_faces[topo.ef_offsets[e as usize] as usize] as usize;
                [a, b, third(f, a, b)]
            })
            .collect();
        return (!out.is_empty()).then_some(out);
    }
    let key_of = |a: u32, b: u32| (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
    let mut keys: Vec<u64> = faces
        .par_iter()
        .flat_map_iter(|f| {
            (0..3).filter_map(move |k| {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                (a != b).then_some(key_of(a, b))
            })
        })
        .collect();
    keys.par_sort_unstable();
    let mut single = Vec::new();
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j] == keys[i] {
            j += 1;
        }
        if j == i + 1 {
            single.push(keys[i]);
        }
        i = j;
    }
    drop(keys);
    if single.is_empty() {
        return None;
    }
    let out: Vec<[u32; 3]> = faces
        .par_iter()
        .enumerate()
        .flat_map_iter(|(fi, f)| {
            let single = &single;
            (0..3).filter_map(move |k| {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                (a != b && single.binary_search(&key_of(a, b)).is_ok())
                    .then(|| [a.min(b), a.max(b), third(fi, a, b)])
            })
        })
        .collect();
    Some(out)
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
    fn boundary_edges_from_the_edge_list_are_the_topology_s() {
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
            let sorted = |e: Option<Vec<[u32; 3]>>| {
                e.map(|mut e| {
                    e.sort_unstable();
                    e
                })
            };
            let from_edges = sorted(boundary_edges(&fresh));
            assert!(fresh.topology_if_built().is_none(), "no topology was built");
            let t = m.topology();
            let want = sorted(boundary_edges(&m));
            assert_eq!(from_edges, want);
            assert_eq!(
                want.as_ref().map_or(0, Vec::len),
                t.boundary_edges.len(),
                "one entry per boundary edge"
            );
        }
    }

    #[test]
    fn the_two_sides_of_a_double_sided_sheet_are_not_a_seam() {
        // an open sheet and a reversed copy with its own vertices at the same positions: the
        // rims coincide, but each rim edge's two faces lie on each other (their third corners
        // coincide), which no seam does; welding them would make a pillow of zero thickness
        // whose rim is a fold, pulled by the flows
        let sheet = crate::shapes::cone_patch(6, 0.3);
        let n = sheet.num_vertices() as u32;
        let mut positions = sheet.positions().to_vec();
        positions.extend_from_slice(sheet.positions());
        let mut faces = sheet.faces().to_vec();
        faces.extend(sheet.faces().iter().map(|f| [f[0] + n, f[2] + n, f[1] + n]));
        let double = Mesh::new(positions, faces).unwrap();
        assert!(weld_seams(&double).is_none());
        // written as a soup, every corner is at a seam of its own side: all merge, and the two
        // sides become one sheet listed twice
        let s = soup(&double);
        let w = weld_seams(&s).unwrap();
        assert_eq!(w.mesh.num_vertices(), sheet.num_vertices());
        let unique = w.mesh.without_duplicate_faces().unwrap();
        assert_eq!(unique.num_faces(), sheet.num_faces());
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
