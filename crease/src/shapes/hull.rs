//! The convex hull of a point set as a closed, outward-oriented triangle mesh, computed exactly.
//!
//! Incremental algorithm: start from a non-degenerate tetrahedron of the input points; insert
//! each further point `p` by removing the faces that see it strictly (`orient3d(a, b, c, p) < 0`
//! for a face `(a, b, c)` counter-clockwise seen from outside, Shewchuk's exact predicate from the
//! crate `robust`) and joining `p` to the horizon, the directed edges of removed faces whose
//! reverse is not also removed. Points inside the hull or on its boundary (including points
//! exactly in the plane of a face) are not inserted, so coplanar and near-coplanar points never
//! flatten the result: every decision is exact, and the output is a convex polyhedron in the exact
//! sense (adjacent faces may be coplanar). `O(n · f)` predicate calls for `n` points and `f`
//! faces: meant for test shapes of up to a few thousand points.
//!
//! The mesh keeps the hull's vertices only, in input order; faces are counter-clockwise seen from
//! outside (positive signed volume).

use crate::mesh::Mesh;
use glam::DVec3;
use robust::{orient2d, orient3d, Coord, Coord3D};

fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn o3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let proj = |p: DVec3, drop: usize| match drop {
        0 => Coord { x: p.y, y: p.z },
        1 => Coord { x: p.z, y: p.x },
        _ => Coord { x: p.x, y: p.y },
    };
    (0..3).all(|d| orient2d(proj(a, d), proj(b, d), proj(c, d)) == 0.0)
}

/// The convex hull of `points` as a closed triangle mesh (see the module docs), or `None` when
/// the points do not span a 3D volume (fewer than four points, or all coplanar).
pub fn convex_hull(points: &[DVec3]) -> Option<Mesh> {
    let p = points;
    let n = p.len();
    let i0 = 0;
    let i1 = (1..n).find(|&i| p[i] != p[i0])?;
    let i2 = (1..n).find(|&i| !collinear(p[i0], p[i1], p[i]))?;
    let i3 = (1..n).find(|&i| o3(p[i0], p[i1], p[i2], p[i]) != 0.0)?;
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let tet = [i0 as u32, i1 as u32, i2 as u32, i3 as u32];
    for skip in 0..4 {
        let mut f = [0u32; 3];
        let mut m = 0;
        for (j, &t) in tet.iter().enumerate() {
            if j != skip {
                f[m] = t;
                m += 1;
            }
        }
        // The opposite vertex must lie below (inside): orient3d > 0.
        let [a, b, c] = f.map(|i| p[i as usize]);
        if o3(a, b, c, p[tet[skip] as usize]) < 0.0 {
            f.swap(1, 2);
        }
        faces.push(f);
    }
    let mut visible: Vec<bool> = Vec::new();
    let mut removed_edges: Vec<(u32, u32)> = Vec::new();
    for (q, &pq) in p.iter().enumerate() {
        if tet.contains(&(q as u32)) {
            continue;
        }
        visible.clear();
        visible.extend(
            faces
                .iter()
                .map(|&[a, b, c]| o3(p[a as usize], p[b as usize], p[c as usize], pq) < 0.0),
        );
        if !visible.iter().any(|&v| v) {
            continue;
        }
        removed_edges.clear();
        for (f, &[a, b, c]) in faces.iter().enumerate() {
            if visible[f] {
                removed_edges.extend_from_slice(&[(a, b), (b, c), (c, a)]);
            }
        }
        removed_edges.sort_unstable();
        let mut kept: Vec<[u32; 3]> = faces
            .iter()
            .zip(&visible)
            .filter(|(_, &v)| !v)
            .map(|(f, _)| *f)
            .collect();
        for &(a, b) in &removed_edges {
            if removed_edges.binary_search(&(b, a)).is_err() {
                kept.push([a, b, q as u32]);
            }
        }
        faces = kept;
    }
    // Keep the hull's vertices only, in input order.
    let mut used = vec![false; n];
    for f in &faces {
        for &v in f {
            used[v as usize] = true;
        }
    }
    let mut new_index = vec![u32::MAX; n];
    let mut positions = Vec::new();
    for (i, &u) in used.iter().enumerate() {
        if u {
            new_index[i] = positions.len() as u32;
            positions.push(p[i]);
        }
    }
    let faces = faces
        .iter()
        .map(|f| f.map(|v| new_index[v as usize]))
        .collect();
    Mesh::new(positions, faces).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::StableRng;

    #[test]
    fn hull_of_sphere_points_is_a_closed_convex_polyhedron() {
        let mut rng = StableRng::new(5);
        let pts: Vec<DVec3> = (0..300).map(|_| rng.unit_vector()).collect();
        let m = convex_hull(&pts).expect("3D point set");
        let t = m.topology();
        assert!(t.is_closed_manifold());
        assert_eq!(t.euler_characteristic, 2);
        assert!(m.signed_volume() > 0.0);
        // Exactly convex: no hull vertex strictly outside any face's plane.
        for &[a, b, c] in m.faces() {
            let [a, b, c] = [a, b, c].map(|i| m.positions()[i as usize]);
            assert!(m.positions().iter().all(|&q| o3(a, b, c, q) >= 0.0));
        }
        // Every input point is inside or on the hull.
        for &q in &pts {
            assert!(m.faces().iter().all(|&[a, b, c]| {
                let [a, b, c] = [a, b, c].map(|i| m.positions()[i as usize]);
                o3(a, b, c, q) >= 0.0
            }));
        }
    }

    #[test]
    fn cube_corners_with_coplanar_points() {
        // The 27 points of a 3×3×3 grid: the hull is the cube, with the 8 corners as the only
        // points that must be vertices; face centres and edge midpoints lie on the boundary.
        let mut pts = Vec::new();
        for i in -1..=1 {
            for j in -1..=1 {
                for k in -1..=1 {
                    pts.push(DVec3::new(i as f64, j as f64, k as f64));
                }
            }
        }
        let m = convex_hull(&pts).expect("3D");
        assert!(m.topology().is_closed_manifold());
        assert!((m.signed_volume() - 8.0).abs() < 1e-12);
        assert!((m.area() - 24.0).abs() < 1e-12);
        assert!(
            convex_hull(&pts[..9]).is_none(),
            "a planar set has no 3D hull"
        );
    }
}
