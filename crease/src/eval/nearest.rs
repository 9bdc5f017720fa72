//! Nearest-point queries against a mesh's vertices or its surface, through bounding-volume
//! hierarchies ([`super::bvh`]).
//!
//! # Method
//! [`VertexIndex`] holds the vertices; [`SurfaceIndex`] the triangles, each query answered by
//! the closest point on a triangle ([`super::closest_point`]). Searches are exact. Batch
//! queries run in parallel with rayon and return the distances in query order, so sums over
//! them are deterministic for any thread count. A batch may carry a *hint* per query, an upper
//! bound on its distance (such as the distance to a triangle known to be close); hints only
//! prune the search, they never change the answer.
//!
//! # Conventions
//! A vertex that no face uses counts as part of the surface (a point), so the surface of a mesh
//! without faces is its point set. Distances are Euclidean, in the mesh's units.

use super::bvh::Bvh;
use super::closest_point::closest_point_on_triangle;
use crate::mesh::{Mesh, VertexKind};
use glam::DVec3;
use rayon::prelude::*;

/// Nearest vertex queries.
#[derive(Debug)]
pub struct VertexIndex {
    bvh: Bvh,
    /// Vertex positions in the hierarchy's slot order.
    points: Vec<DVec3>,
}

impl VertexIndex {
    /// Indexes the mesh's vertices.
    pub fn new(mesh: &Mesh) -> Self {
        let boxes: Vec<(DVec3, DVec3)> = mesh.positions().iter().map(|&p| (p, p)).collect();
        let bvh = Bvh::new(&boxes);
        let points = bvh
            .order()
            .iter()
            .map(|&i| mesh.positions()[i as usize])
            .collect();
        VertexIndex { bvh, points }
    }

    /// Distance from `p` to the nearest vertex, given a squared upper bound (`f64::INFINITY`
    /// for none); `None` when there are no vertices.
    pub fn distance_below(&self, p: DVec3, bound2: f64) -> Option<f64> {
        if self.points.is_empty() {
            return None;
        }
        Some(
            self.bvh
                .nearest(p, bound2, |s, q| (self.points[s] - q).length_squared())
                .sqrt(),
        )
    }
}

/// Nearest point on the surface (triangles plus unused vertices).
#[derive(Debug)]
pub struct SurfaceIndex {
    bvh: Bvh,
    /// Triangles (a point is a triangle with three equal corners) in slot order.
    tris: Vec<[DVec3; 3]>,
}

/// Squared distance from `p` to a triangle (see [`closest_point_on_triangle`]).
#[inline]
pub fn triangle_distance2(p: DVec3, t: &[DVec3; 3]) -> f64 {
    (closest_point_on_triangle(p, t[0], t[1], t[2]) - p).length_squared()
}

impl SurfaceIndex {
    /// Indexes the mesh's triangles (and its unused vertices as points).
    pub fn new(mesh: &Mesh) -> Self {
        let p = mesh.positions();
        let mut tris: Vec<[DVec3; 3]> = mesh
            .faces()
            .par_iter()
            .map(|&[a, b, c]| [p[a as usize], p[b as usize], p[c as usize]])
            .collect();
        let kind = &mesh.topology().kind;
        tris.extend(
            (0..p.len())
                .filter(|&v| kind[v] == VertexKind::Isolated)
                .map(|v| [p[v]; 3]),
        );
        let boxes: Vec<(DVec3, DVec3)> = tris
            .par_iter()
            .map(|t| (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2])))
            .collect();
        let bvh = Bvh::new(&boxes);
        let tris = bvh.order().iter().map(|&i| tris[i as usize]).collect();
        SurfaceIndex { bvh, tris }
    }

    /// Distance from `p` to the surface, given a squared upper bound (`f64::INFINITY` for
    /// none); `None` when the mesh has no vertices.
    pub fn distance_below(&self, p: DVec3, bound2: f64) -> Option<f64> {
        if self.tris.is_empty() {
            return None;
        }
        Some(
            self.bvh
                .nearest(p, bound2, |s, q| triangle_distance2(q, &self.tris[s]))
                .sqrt(),
        )
    }
}

/// Distance queries shared by the vertex and the surface index: each provides
/// `nearest_below` (its own `distance_below`), the rest follows.
pub trait NearestDistance: Sync {
    /// Distance from `p` to the nearest element, given a squared upper bound (`f64::INFINITY`
    /// for none); `None` when the index is empty.
    fn nearest_below(&self, p: DVec3, bound2: f64) -> Option<f64>;

    /// Distance from `p` to the nearest element (`None` when the index is empty).
    fn distance(&self, p: DVec3) -> Option<f64> {
        self.nearest_below(p, f64::INFINITY)
    }

    /// Distances from every point to its nearest element, in order (parallel).
    fn distances(&self, points: &[DVec3]) -> Option<Vec<f64>> {
        self.distances_with_hint(points, |_| f64::INFINITY)
    }

    /// As [`NearestDistance::distances`], with `hint(i)` a squared upper bound for point `i`.
    fn distances_with_hint(
        &self,
        points: &[DVec3],
        hint: impl Fn(usize) -> f64 + Sync,
    ) -> Option<Vec<f64>> {
        points
            .par_iter()
            .enumerate()
            .map(|(i, &p)| self.nearest_below(p, hint(i)))
            .collect()
    }
}

impl NearestDistance for VertexIndex {
    fn nearest_below(&self, p: DVec3, bound2: f64) -> Option<f64> {
        self.distance_below(p, bound2)
    }
}

impl NearestDistance for SurfaceIndex {
    fn nearest_below(&self, p: DVec3, bound2: f64) -> Option<f64> {
        self.distance_below(p, bound2)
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
        // hints that are true upper bounds (distance to vertex 0, or to face 0) change nothing
        let hv = verts
            .distances_with_hint(&queries, |i| {
                (queries[i] - mesh.positions()[0]).length_squared()
            })
            .unwrap();
        let hs = surf
            .distances_with_hint(&queries, |i| {
                triangle_distance2(queries[i], &mesh.triangle(0))
            })
            .unwrap();
        assert_eq!(hv, dv);
        assert_eq!(hs, ds);
        for (k, &q) in queries.iter().enumerate() {
            let bf_surf = (0..mesh.num_faces())
                .map(|f| triangle_distance2(q, &mesh.triangle(f)))
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            let bf_vert = mesh
                .positions()
                .iter()
                .map(|p| (*p - q).length_squared())
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert_eq!(ds[k], bf_surf, "surface query {k}");
            assert_eq!(dv[k], bf_vert, "vertex query {k}");
            assert!(ds[k] <= dv[k]);
        }
    }

    #[test]
    fn empty_and_point_only_meshes() {
        let empty = Mesh::new(vec![], vec![]).unwrap();
        assert_eq!(SurfaceIndex::new(&empty).distance(DVec3::ZERO), None);
        assert_eq!(VertexIndex::new(&empty).distance(DVec3::ZERO), None);
        let pts = Mesh::new(vec![DVec3::X, DVec3::Y * 3.0], vec![]).unwrap();
        assert_eq!(SurfaceIndex::new(&pts).distance(DVec3::ZERO), Some(1.0));
    }
}
