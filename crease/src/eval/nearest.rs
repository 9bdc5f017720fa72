//! Nearest-point queries against a mesh's vertices or its surface, through R*-trees (`rstar`).
//!
//! # Method
//! [`VertexIndex`] bulk-loads the vertices; [`SurfaceIndex`] bulk-loads the triangles (with
//! their tight axis-aligned boxes), each answering a query by the closest point on the triangle
//! ([`super::closest_point`]). The tree search is exact: a branch is pruned only when its box is
//! farther than the best distance found. Batch queries run in parallel with rayon and return the
//! distances in query order, so sums over them are deterministic for any thread count.
//!
//! # Conventions
//! A vertex that no face uses counts as part of the surface (a point), so the surface of a mesh
//! without faces is its point set. Distances are Euclidean, in the mesh's units.

use super::closest_point::closest_point_on_triangle;
use crate::mesh::{Mesh, VertexKind};
use glam::DVec3;
use rayon::prelude::*;
use rstar::{PointDistance, RTree, RTreeObject, AABB};

/// A triangle (or a point, when all corners coincide) stored in the tree.
#[derive(Debug, Clone)]
struct Tri {
    a: DVec3,
    b: DVec3,
    c: DVec3,
    envelope: AABB<[f64; 3]>,
}

impl Tri {
    fn new(a: DVec3, b: DVec3, c: DVec3) -> Self {
        let lo = a.min(b).min(c);
        let hi = a.max(b).max(c);
        Tri {
            a,
            b,
            c,
            envelope: AABB::from_corners(lo.to_array(), hi.to_array()),
        }
    }
}

impl RTreeObject for Tri {
    type Envelope = AABB<[f64; 3]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}

impl PointDistance for Tri {
    fn distance_2(&self, point: &[f64; 3]) -> f64 {
        let p = DVec3::from_array(*point);
        (closest_point_on_triangle(p, self.a, self.b, self.c) - p).length_squared()
    }
}

/// Nearest vertex queries.
#[derive(Debug)]
pub struct VertexIndex {
    tree: RTree<[f64; 3]>,
}

impl VertexIndex {
    /// Indexes the mesh's vertices.
    pub fn new(mesh: &Mesh) -> Self {
        VertexIndex {
            tree: RTree::bulk_load(mesh.positions().iter().map(|p| p.to_array()).collect()),
        }
    }

    /// Distance from `p` to the nearest vertex (`None` when there are no vertices).
    pub fn distance(&self, p: DVec3) -> Option<f64> {
        self.tree
            .nearest_neighbor_with_distance_2(p.to_array())
            .map(|(_, d2)| d2.sqrt())
    }

    /// Distances from every point to its nearest vertex, in order (parallel).
    pub fn distances(&self, points: &[DVec3]) -> Option<Vec<f64>> {
        points.par_iter().map(|&p| self.distance(p)).collect()
    }
}

/// Nearest point on the surface (triangles plus unused vertices).
#[derive(Debug)]
pub struct SurfaceIndex {
    tree: RTree<Tri>,
}

impl SurfaceIndex {
    /// Indexes the mesh's triangles (and its unused vertices as points).
    pub fn new(mesh: &Mesh) -> Self {
        let p = mesh.positions();
        let mut items: Vec<Tri> = mesh
            .faces()
            .par_iter()
            .map(|&[a, b, c]| Tri::new(p[a as usize], p[b as usize], p[c as usize]))
            .collect();
        let kind = &mesh.topology().kind;
        items.extend(
            (0..p.len())
                .filter(|&v| kind[v] == VertexKind::Isolated)
                .map(|v| Tri::new(p[v], p[v], p[v])),
        );
        SurfaceIndex {
            tree: RTree::bulk_load(items),
        }
    }

    /// Distance from `p` to the surface (`None` when the mesh has no vertices).
    pub fn distance(&self, p: DVec3) -> Option<f64> {
        self.tree
            .nearest_neighbor_with_distance_2(p.to_array())
            .map(|(_, d2)| d2.sqrt())
    }

    /// Distances from every point to the surface, in order (parallel).
    pub fn distances(&self, points: &[DVec3]) -> Option<Vec<f64>> {
        points.par_iter().map(|&p| self.distance(p)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::StableRng;
    use crate::shapes;

    #[test]
    fn tree_answers_equal_brute_force() {
        let mesh = shapes::add_normal_noise(&shapes::torus(2.0, 0.7, 20, 10), 0.3, 2);
        let surf = SurfaceIndex::new(&mesh);
        let verts = VertexIndex::new(&mesh);
        let mut rng = StableRng::new(11);
        let queries: Vec<DVec3> = (0..200)
            .map(|_| {
                DVec3::new(
                    rng.range(-3.5, 3.5),
                    rng.range(-3.5, 3.5),
                    rng.range(-1.5, 1.5),
                )
            })
            .collect();
        let ds = surf.distances(&queries).unwrap();
        let dv = verts.distances(&queries).unwrap();
        for (k, &q) in queries.iter().enumerate() {
            let bf_surf = (0..mesh.num_faces())
                .map(|f| {
                    let [a, b, c] = mesh.triangle(f);
                    (closest_point_on_triangle(q, a, b, c) - q).length()
                })
                .fold(f64::INFINITY, f64::min);
            let bf_vert = mesh
                .positions()
                .iter()
                .map(|p| (*p - q).length())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(ds[k], bf_surf, "surface query {k}");
            assert_eq!(dv[k], bf_vert, "vertex query {k}");
            assert!(ds[k] <= dv[k]);
        }
    }

    #[test]
    fn empty_and_point_only_meshes() {
        let empty = Mesh::new(vec![], vec![]).unwrap();
        assert_eq!(SurfaceIndex::new(&empty).distance(DVec3::ZERO), None);
        let pts = Mesh::new(vec![DVec3::X, DVec3::Y * 3.0], vec![]).unwrap();
        assert_eq!(SurfaceIndex::new(&pts).distance(DVec3::ZERO), Some(1.0));
    }
}
