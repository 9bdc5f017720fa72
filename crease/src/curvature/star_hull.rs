//! The convex hull of a vertex star, seen from its centre: Banchoff–Kühnel's Φ_i.
//!
//! For a vertex `v` with neighbours `u_0 … u_{k−1}` (its one-ring), let `d_j = u_j − v`. The
//! vertex `v` is a vertex of `conv({v} ∪ {u_j})` exactly when `v ∉ conv{u_j}`, i.e. when the cone
//! spanned by the `d_j` is *pointed* (all `d_j` in an open half-space through `v`). Then the hull
//! faces at `v` are the triangles `(v, u_a, u_b)` for consecutive extreme rays `a, b` of that cone,
//! and the total hull angle at `v` is the perimeter of the spherical convex hull of the unit
//! directions:
//!
//! ```text
//! Φ = Σ over consecutive extreme rays (a, b) of ∠(d_a, d_b)        (paper §3.4, before eq. 20)
//! ```
//!
//! Otherwise `v` lies inside the hull (or in a face or on an edge of it: a flat star) and `Φ = 2π`.
//!
//! Every combinatorial decision here uses Shewchuk's exact `orient3d` (crate `robust`) on the
//! input coordinates, with the apex `v` as first point: `O(a, b, c) = orient3d(v, u_a, u_b, u_c)`,
//! whose sign is that of `−(d_a × d_b)·d_c`. Inside a pointed cone these signs are exactly the 2D
//! orientations of the rays' central projection onto a plane that cuts the cone, so a planar
//! incremental hull run on them is exact. Flat and near-flat stars (relative height down to the
//! last bit) are therefore classified correctly; only the angle sum itself is rounded.
//!
//! Deciding pointedness: (1) the star's area vector `n = Σ d_j × d_{j+1}` gives a candidate plane
//! through `v` (built exactly from two float points); if every `u_j` lies strictly on one side, the
//! cone is pointed. (2) Otherwise every plane through `v` and two neighbours is tried; one with all
//! other neighbours strictly on one side proves pointedness. (3) If neither succeeds, `v` is taken
//! to be inside its hull. Step (2) is complete for stars in general position; an exactly degenerate
//! pointed star (every hull facet holding three coplanar rays) that step (1) cannot certify is
//! treated as interior.

use glam::DVec3;
use robust::{orient3d, Coord3D};

#[inline]
fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Angle between two vectors in `[0, π]`, accurate for small and near-π angles
/// (`atan2(|a × b|, a · b)`); 0 when either vector is zero.
#[inline]
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// Reusable buffers for [`star_hull`], so the hot path does not allocate.
#[derive(Debug, Default, Clone)]
pub struct HullScratch {
    vis: Vec<bool>,
    tmp: Vec<u32>,
}

/// Sign of `O(a, b, c) = orient3d(v, a, b, c)`, negated so that positive means `c` is to the left of
/// `a → b` (`(d_a × d_b) · d_c > 0`).
#[inline]
fn left(v: Coord3D<f64>, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    -orient3d(v, c3(a), c3(b), c3(c))
}

/// Computes the extreme rays of the star of `v` with neighbour positions `ring`.
///
/// Returns `true` when `v` is a vertex of the convex hull of its star; then `hull` holds the
/// indices (into `ring`) of the extreme rays in cyclic order, consecutive entries (and last →
/// first) being the hull faces at `v`. Returns `false` (and clears `hull`) when `v` is inside its
/// hull, so that `Φ = 2π`. In the exactly planar pointed case (all neighbours coplanar with `v`,
/// `v` on the rim of their polygon) `hull` holds the two extreme rays and the hull is flat, so its
/// total angle at `v` is twice the angle between them, which [`hull_angle`] returns.
pub fn star_hull(v: DVec3, ring: &[DVec3], hull: &mut Vec<u32>, scratch: &mut HullScratch) -> bool {
    hull.clear();
    let k = ring.len();
    if k < 3 {
        // A vertex with fewer than three neighbours cannot be surrounded.
        if k == 0 {
            return false;
        }
        hull.extend(0..k as u32);
        return true;
    }
    let vc = c3(v);
    if !pointed(v, ring) {
        return false;
    }
    // Initial non-degenerate triangle of rays.
    let mut init = None;
    'outer: for i1 in 1..k {
        for i2 in (i1 + 1)..k {
            let s = left(vc, ring[0], ring[i1], ring[i2]);
            if s != 0.0 {
                init = Some(if s > 0.0 {
                    [0, i1 as u32, i2 as u32]
                } else {
                    [0, i2 as u32, i1 as u32]
                });
                break 'outer;
            }
        }
    }
    let Some(init) = init else {
        flat_extremes(v, ring, hull);
        return true;
    };
    hull.extend_from_slice(&init);
    for c in 1..k as u32 {
        if init.contains(&c) {
            continue;
        }
        let pc = ring[c as usize];
        let h = hull.len();
        scratch.vis.clear();
        let mut any = false;
        for j in 0..h {
            let a = ring[hull[j] as usize];
            let b = ring[hull[(j + 1) % h] as usize];
            let vis = left(vc, a, b, pc) < 0.0;
            any |= vis;
            scratch.vis.push(vis);
        }
        if !any {
            continue; // inside (or on an edge): not extreme
        }
        // Visible edges form one cyclic run [start, end].
        let start = (0..h)
            .find(|&j| scratch.vis[j] && !scratch.vis[(j + h - 1) % h])
            .unwrap_or(0);
        let mut end = start;
        while scratch.vis[(end + 1) % h] && (end + 1) % h != start {
            end = (end + 1) % h;
        }
        scratch.tmp.clear();
        scratch.tmp.push(c);
        let mut t = (end + 1) % h;
        loop {
            scratch.tmp.push(hull[t]);
            if t == start {
                break;
            }
            t = (t + 1) % h;
        }
        std::mem::swap(hull, &mut scratch.tmp);
    }
    true
}

/// Whether the cone of directions `ring − v` is pointed (see the module docs, steps 1–3).
fn pointed(v: DVec3, ring: &[DVec3]) -> bool {
    let k = ring.len();
    let vc = c3(v);
    // (1) candidate plane from the star's area vector.
    let mut n = DVec3::ZERO;
    let mut scale = 0.0f64;
    for j in 0..k {
        let a = ring[j] - v;
        let b = ring[(j + 1) % k] - v;
        n += a.cross(b);
        scale = scale.max(a.length());
    }
    if n.length() > 0.0 && scale > 0.0 {
        let nn = n.normalize();
        let t1 = nn.any_orthonormal_vector();
        let t2 = nn.cross(t1);
        let p = c3(v + t1 * scale);
        let q = c3(v + t2 * scale);
        let s0 = orient3d(vc, p, q, c3(ring[0]));
        if s0 != 0.0
            && ring[1..]
                .iter()
                .all(|&u| orient3d(vc, p, q, c3(u)) * s0 > 0.0)
        {
            return true;
        }
    }
    // (2) planes through v and two neighbours.
    for a in 0..k {
        for b in (a + 1)..k {
            let mut sign = 0.0f64;
            let mut ok = true;
            for (c, &u) in ring.iter().enumerate() {
                if c == a || c == b {
                    continue;
                }
                let s = left(vc, ring[a], ring[b], u);
                if s == 0.0 || (sign != 0.0 && s * sign < 0.0) {
                    ok = false;
                    break;
                }
                sign = s;
            }
            if ok {
                return true;
            }
        }
    }
    false
}

/// All rays coplanar with `v` and pointed: the two extreme rays are the pair with the largest angle.
fn flat_extremes(v: DVec3, ring: &[DVec3], hull: &mut Vec<u32>) {
    let mut best = (0, 1, -1.0);
    for a in 0..ring.len() {
        for b in (a + 1)..ring.len() {
            let ang = angle_between(ring[a] - v, ring[b] - v);
            if ang > best.2 {
                best = (a, b, ang);
            }
        }
    }
    hull.push(best.0 as u32);
    hull.push(best.1 as u32);
}

/// Total angle `Φ` at `v` on the boundary of the hull of its star, given the output of
/// [`star_hull`] (`2π` when `pointed` is false; never more than `2π`).
pub fn hull_angle(v: DVec3, ring: &[DVec3], hull: &[u32], pointed: bool) -> f64 {
    if !pointed {
        return std::f64::consts::TAU;
    }
    let h = hull.len();
    if h == 2 {
        return 2.0 * angle_between(ring[hull[0] as usize] - v, ring[hull[1] as usize] - v);
    }
    let sum: f64 = (0..h)
        .map(|j| {
            angle_between(
                ring[hull[j] as usize] - v,
                ring[hull[(j + 1) % h] as usize] - v,
            )
        })
        .sum();
    // A pointed cone's spherical hull has perimeter < 2π; rounding of near-flat stars must not
    // push it over (that would make k⁺ negative).
    sum.min(std::f64::consts::TAU)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    fn phi(v: DVec3, ring: &[DVec3]) -> f64 {
        let mut hull = Vec::new();
        let mut s = HullScratch::default();
        let p = star_hull(v, ring, &mut hull, &mut s);
        hull_angle(v, ring, &hull, p)
    }

    fn regular_ring(n: usize, z: f64) -> Vec<DVec3> {
        (0..n)
            .map(|k| {
                let a = TAU * k as f64 / n as f64;
                DVec3::new(a.cos(), a.sin(), z)
            })
            .collect()
    }

    #[test]
    fn flat_star_is_interior() {
        let ring = regular_ring(7, 0.0);
        assert_eq!(phi(DVec3::ZERO, &ring), TAU);
    }

    #[test]
    fn cone_tip_is_a_hull_vertex_both_ways() {
        for &z in &[-0.5, 0.5, 1e-9, -1e-12] {
            let ring = regular_ring(12, z);
            let mut hull = Vec::new();
            let pointed = star_hull(DVec3::ZERO, &ring, &mut hull, &mut HullScratch::default());
            assert!(pointed, "z={z}");
            assert_eq!(hull.len(), 12, "z={z}: every ring vertex is extreme");
            let got = phi(DVec3::ZERO, &ring);
            let exact: f64 = 12.0 * angle_between(ring[0], ring[1]);
            assert!((got - exact).abs() < 1e-12, "z={z}: {got} vs {exact}");
            assert!(got <= TAU);
        }
    }

    #[test]
    fn cube_corner_has_three_right_angles() {
        // corner of the unit cube with a triangulated neighbourhood: neighbours on the 3 faces
        let v = DVec3::ZERO;
        let ring = vec![
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::Y,
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::Z,
            DVec3::new(1.0, 0.0, 1.0),
        ];
        assert!((phi(v, &ring) - 1.5 * PI).abs() < 1e-12);
    }

    #[test]
    fn saddle_is_interior() {
        let ring: Vec<DVec3> = (0..8)
            .map(|k| {
                let a = TAU * k as f64 / 8.0;
                DVec3::new(a.cos(), a.sin(), 0.3 * (2.0 * a).cos())
            })
            .collect();
        assert_eq!(phi(DVec3::ZERO, &ring), TAU);
    }
}
