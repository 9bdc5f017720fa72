//! Tests of the discrete curvatures (paper §3.4, eqs. 18–20): Gauss–Bonnet, the Banchoff–Kühnel
//! lower bound and its equality cases, the folded cube of Fig. 6, the cone of Fig. 7, the change of
//! star type of Fig. 8, and the star hull checked against an independent brute-force exact hull.

use crease::curvature::{hull_angle, star_hull, vertex_curvatures, HullScratch};
use crease::rng::StableRng;
use crease::{shapes, Mesh};
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// A brute-force exact convex hull of a point star, independent of `star_hull`'s algorithm: the
/// vertex decision by Carathéodory (is `v` in a closed segment, triangle or tetrahedron of the
/// other points?), the hull angle from the supporting planes through `v` and two other points.
mod reference {
    use glam::DVec3;
    use robust::{orient2d, orient3d, Coord, Coord3D};
    use std::collections::BTreeSet;

    fn c3(p: DVec3) -> Coord3D<f64> {
        Coord3D {
            x: p.x,
            y: p.y,
            z: p.z,
        }
    }

    fn proj(p: DVec3, drop: usize) -> Coord<f64> {
        match drop {
            0 => Coord { x: p.y, y: p.z },
            1 => Coord { x: p.x, y: p.z },
            _ => Coord { x: p.x, y: p.y },
        }
    }

    fn o3(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
        orient3d(c3(a), c3(b), c3(c), c3(d))
    }

    fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
        (0..3).all(|d| orient2d(proj(a, d), proj(b, d), proj(c, d)) == 0.0)
    }

    fn same_sign_or_zero(s: f64, r: f64) -> bool {
        s == 0.0 || s.signum() == r.signum()
    }

    fn in_segment(p: DVec3, a: DVec3, b: DVec3) -> bool {
        a != b
            && collinear(a, b, p)
            && (0..3).all(|i| a[i].min(b[i]) <= p[i] && p[i] <= a[i].max(b[i]))
    }

    fn in_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
        if collinear(a, b, c) || o3(a, b, c, p) != 0.0 {
            return false;
        }
        let drop = (0..3)
            .find(|&d| orient2d(proj(a, d), proj(b, d), proj(c, d)) != 0.0)
            .expect("not collinear");
        let o =
            |x: DVec3, y: DVec3, z: DVec3| orient2d(proj(x, drop), proj(y, drop), proj(z, drop));
        let r = o(a, b, c);
        same_sign_or_zero(o(a, b, p), r)
            && same_sign_or_zero(o(b, c, p), r)
            && same_sign_or_zero(o(c, a, p), r)
    }

    fn in_tetrahedron(p: DVec3, a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> bool {
        let r = o3(a, b, c, d);
        r != 0.0
            && same_sign_or_zero(o3(p, b, c, d), r)
            && same_sign_or_zero(o3(a, p, c, d), r)
            && same_sign_or_zero(o3(a, b, p, d), r)
            && same_sign_or_zero(o3(a, b, c, p), r)
    }

    /// Whether `v` is a vertex of `conv({v} ∪ pts)`, i.e. `v ∉ conv(pts)` (points equal to `v` are
    /// ignored, as directions of length zero).
    pub fn is_hull_vertex(v: DVec3, pts: &[DVec3]) -> bool {
        let u: Vec<DVec3> = pts.iter().copied().filter(|&p| p != v).collect();
        let n = u.len();
        if n == 0 {
            return false;
        }
        for a in 0..n {
            for b in a + 1..n {
                if in_segment(v, u[a], u[b]) {
                    return false;
                }
                for c in b + 1..n {
                    if in_triangle(v, u[a], u[b], u[c]) {
                        return false;
                    }
                    for d in c + 1..n {
                        if in_tetrahedron(v, u[a], u[b], u[c], u[d]) {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    fn angle(a: DVec3, b: DVec3) -> f64 {
        a.cross(b).length().atan2(a.dot(b))
    }

    /// The total angle at `v` of the hull's boundary: `2π` when `v` is not a hull vertex; the sum
    /// over the hull facets through `v` of the facet polygon's angle at `v` (the widest angle at `v`
    /// between two of the facet's points); twice the widest angle for a flat hull.
    pub fn phi(v: DVec3, pts: &[DVec3]) -> f64 {
        if !is_hull_vertex(v, pts) {
            return std::f64::consts::TAU;
        }
        let u: Vec<DVec3> = pts.iter().copied().filter(|&p| p != v).collect();
        let n = u.len();
        let widest = |set: &[usize]| -> f64 {
            let mut w = 0.0f64;
            for (i, &a) in set.iter().enumerate() {
                for &b in &set[i + 1..] {
                    w = w.max(angle(u[a] - v, u[b] - v));
                }
            }
            w
        };
        let mut facets: BTreeSet<Vec<usize>> = BTreeSet::new();
        let mut any_plane = false;
        for a in 0..n {
            for b in a + 1..n {
                if collinear(v, u[a], u[b]) {
                    continue;
                }
                any_plane = true;
                let s: Vec<f64> = u.iter().map(|&p| o3(v, u[a], u[b], p)).collect();
                let pos = s.iter().any(|&x| x > 0.0);
                let neg = s.iter().any(|&x| x < 0.0);
                if !pos && !neg {
                    // Every point is coplanar: a flat hull, both of whose sides meet at v.
                    return 2.0 * widest(&(0..n).collect::<Vec<_>>());
                }
                if pos && neg {
                    continue;
                }
                facets.insert((0..n).filter(|&i| s[i] == 0.0).collect());
            }
        }
        if !any_plane {
            return 0.0; // all points on one ray from v
        }
        facets.iter().map(|f| widest(f)).sum()
    }
}

fn rng_unit(rng: &mut StableRng) -> DVec3 {
    rng.unit_vector()
}

/// A random rotation (orthonormal frame from two random directions).
fn random_frame(rng: &mut StableRng) -> [DVec3; 3] {
    let n = rng_unit(rng);
    let t = n.any_orthonormal_vector();
    let a = rng.range(0.0, TAU);
    let t1 = t * a.cos() + n.cross(t) * a.sin();
    [t1, n.cross(t1), n]
}

fn phi_of(v: DVec3, ring: &[DVec3]) -> (bool, f64) {
    let mut hull = Vec::new();
    let mut s = HullScratch::default();
    let pointed = star_hull(v, ring, &mut hull, &mut s);
    (pointed, hull_angle(v, ring, &hull, pointed))
}

/// Checks star_hull against the brute-force reference: the vertex decision exactly, Φ to 1e-12;
/// also for the reversed and rotated ring (the result must not depend on the order).
fn check_star(v: DVec3, ring: &[DVec3], what: &str) -> bool {
    let want_vertex = reference::is_hull_vertex(v, ring);
    let want_phi = reference::phi(v, ring);
    let mut rev = ring.to_vec();
    rev.reverse();
    let mut rot = ring.to_vec();
    rot.rotate_left(ring.len() / 2);
    for (name, r) in [
        ("ring", ring),
        ("reversed", &rev[..]),
        ("rotated", &rot[..]),
    ] {
        let (pointed, phi) = phi_of(v, r);
        assert_eq!(
            pointed, want_vertex,
            "{what} ({name}): hull-vertex decision differs; v = {v:?}, ring = {r:?}"
        );
        assert!(
            (phi - want_phi).abs() <= 1e-12,
            "{what} ({name}): Φ = {phi}, reference {want_phi}; v = {v:?}, ring = {r:?}"
        );
        assert!(phi <= TAU && phi >= 0.0);
    }
    want_vertex
}

/// A star of `k` neighbours around `v` in the plane of `frame[0..2]`, at angles sorted around a
/// full turn, radii in [0.5, 2] × `scale`, and heights `heights[j]` × `scale` along `frame[2]`.
fn planar_star(
    rng: &mut StableRng,
    v: DVec3,
    frame: [DVec3; 3],
    scale: f64,
    heights: &[f64],
) -> Vec<DVec3> {
    let k = heights.len();
    let mut ang: Vec<f64> = (0..k)
        .map(|j| TAU * (j as f64 + rng.range(0.1, 0.9)) / k as f64)
        .collect();
    ang.sort_by(f64::total_cmp);
    ang.iter()
        .zip(heights)
        .map(|(&a, &h)| {
            let r = scale * rng.range(0.5, 2.0);
            v + frame[0] * (r * a.cos()) + frame[1] * (r * a.sin()) + frame[2] * (h * scale)
        })
        .collect()
}

#[test]
fn star_hull_matches_brute_force_on_random_stars() {
    let mut rng = StableRng::new(20090701);
    let (mut vertices, mut total) = (0, 0);
    for i in 0..3000 {
        let v = DVec3::new(
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        );
        let k = 3 + (rng.below(8) as usize);
        let scale = 10f64.powf(rng.range(-3.0, 1.0));
        // Directions biased towards a random pole so that a good share of stars is pointed.
        let pole = rng_unit(&mut rng);
        let bias = rng.range(0.0, 1.0);
        let ring: Vec<DVec3> = (0..k)
            .map(|_| v + (rng_unit(&mut rng) + pole * bias) * scale * rng.range(0.2, 1.0))
            .collect();
        vertices += check_star(v, &ring, &format!("random star {i}")) as usize;
        total += 1;
    }
    // Both outcomes must be well represented, or the test proves little.
    assert!(
        vertices > total / 5 && vertices < total * 4 / 5,
        "{vertices}/{total}"
    );
}

#[test]
fn star_hull_matches_brute_force_on_near_flat_stars() {
    let mut rng = StableRng::new(7);
    let mut kinds = [0usize; 2];
    for &rel in &[1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3] {
        for &sign in &[1.0, -1.0] {
            for i in 0..120 {
                let v = DVec3::new(
                    rng.range(-5.0, 5.0),
                    rng.range(-5.0, 5.0),
                    rng.range(-5.0, 5.0),
                );
                let frame = random_frame(&mut rng);
                let k = 3 + (rng.below(8) as usize);
                let scale = 10f64.powf(rng.range(-2.0, 1.0));
                // Cones (all neighbours on one side), mixed signs (saddles or folds), and cones
                // with one neighbour dipping through the plane.
                let heights: Vec<f64> = match i % 3 {
                    0 => (0..k).map(|_| sign * rel * rng.range(0.5, 1.5)).collect(),
                    1 => (0..k).map(|_| rel * rng.range(-1.0, 1.0)).collect(),
                    _ => (0..k)
                        .map(|j| sign * rel * if j == 0 { -0.3 } else { rng.range(0.5, 1.5) })
                        .collect(),
                };
                let ring = planar_star(&mut rng, v, frame, scale, &heights);
                let vert = check_star(
                    v,
                    &ring,
                    &format!("near-flat star rel={rel} sign={sign} {i}"),
                );
                kinds[vert as usize] += 1;
            }
        }
    }
    assert!(kinds[0] > 100 && kinds[1] > 100, "{kinds:?}");
}

#[test]
fn star_hull_matches_brute_force_on_tiny_cones_and_saddles() {
    let mut rng = StableRng::new(11);
    for &h in &[0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-6, 1e-3, 0.1] {
        for &sign in &[1.0, -1.0] {
            for &n in &[3usize, 4, 5, 6, 7, 8, 12] {
                // Axis-aligned: the ring is exactly in z = 0, so the tip is exactly above it.
                let ring: Vec<DVec3> = (0..n)
                    .map(|j| {
                        let a = TAU * j as f64 / n as f64;
                        DVec3::new(a.cos(), a.sin(), 0.0)
                    })
                    .collect();
                let tip = DVec3::new(0.0, 0.0, sign * h);
                let vert = check_star(tip, &ring, &format!("cone h={} n={n}", sign * h));
                assert_eq!(
                    vert,
                    h != 0.0,
                    "an exact cone tip is a hull vertex iff h ≠ 0"
                );
                // Off-centre tip over a rotated, translated ring.
                let frame = random_frame(&mut rng);
                let c = DVec3::new(
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                    rng.range(-2.0, 2.0),
                );
                let off = DVec3::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3), sign * h);
                let ring2: Vec<DVec3> = ring
                    .iter()
                    .map(|p| c + frame[0] * p.x + frame[1] * p.y)
                    .collect();
                let tip2 = c + frame[0] * off.x + frame[1] * off.y + frame[2] * off.z;
                check_star(tip2, &ring2, &format!("rotated cone h={} n={n}", sign * h));
                // Saddles (two and three valleys) of the same height scale: v is inside.
                for waves in [2.0, 3.0] {
                    let ring3: Vec<DVec3> = (0..n.max(6))
                        .map(|j| {
                            let a = TAU * j as f64 / n.max(6) as f64;
                            c + frame[0] * a.cos()
                                + frame[1] * a.sin()
                                + frame[2] * (sign * h.max(1e-300) * (waves * a).cos())
                        })
                        .collect();
                    let vert = check_star(c, &ring3, &format!("saddle h={h} waves={waves}"));
                    // Above the rounding of the rotated coordinates, a saddle's centre is inside.
                    if h >= 1e-11 {
                        assert!(!vert, "saddle h={h} waves={waves}: centre must be inside");
                    }
                }
            }
        }
    }
}

#[test]
fn star_hull_matches_brute_force_on_degenerate_lattice_stars() {
    // Integer points: many exactly coplanar and collinear rays, flat wedges, half-planes.
    let mut rng = StableRng::new(3);
    let mut kinds = [0usize; 2];
    for i in 0..3000 {
        let flat = i % 3 == 0;
        let k = 2 + (rng.below(8) as usize);
        let mut ring: Vec<DVec3> = Vec::new();
        while ring.len() < k {
            let p = DVec3::new(
                rng.below(5) as f64 - 2.0,
                rng.below(5) as f64 - 2.0,
                if flat { 0.0 } else { rng.below(5) as f64 - 2.0 },
            );
            if p != DVec3::ZERO && !ring.contains(&p) {
                ring.push(p);
            }
        }
        // Half of them pushed into a half-space so that they are often pointed.
        if i % 2 == 1 {
            for p in &mut ring {
                p.z = p.z.abs();
                if flat {
                    p.y = p.y.abs();
                }
            }
            ring.dedup();
            ring.retain(|p| *p != DVec3::ZERO);
        }
        let vert = check_star(DVec3::ZERO, &ring, &format!("lattice star {i}"));
        kinds[vert as usize] += 1;
    }
    assert!(kinds[0] > 300 && kinds[1] > 300, "{kinds:?}");
}

/// Literal inputs that an earlier version of `star_hull` got wrong (it took every star whose rays
/// are coplanar, and some degenerate 3D stars, for interior vertices).
#[test]
fn star_hull_regressions() {
    let cases: Vec<Vec<[f64; 3]>> = vec![
        // Three coplanar rays in a wedge of less than π: a flat hull, Φ = twice the wedge angle.
        vec![[2.0, -1.0, 2.0], [-2.0, 0.0, 0.0], [-1.0, -1.0, 2.0]],
        // All points in z ≥ 0, those in z = 0 in a wedge of 135°: v is a hull vertex, each hull
        // facet holds three coplanar rays.
        vec![
            [-1.0, 1.0, 1.0],
            [2.0, -2.0, 1.0],
            [-1.0, -1.0, 0.0],
            [-2.0, -2.0, 0.0],
            [2.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 1.0],
        ],
        // The rim corner of a doubly covered square (see `doubly_covered_polygon_is_convex`).
        vec![
            [-2.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
            [0.0, -2.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
    ];
    for (i, c) in cases.iter().enumerate() {
        let ring: Vec<DVec3> = c.iter().map(|p| DVec3::from_array(*p)).collect();
        assert!(check_star(DVec3::ZERO, &ring, &format!("regression {i}")));
        let (_, phi) = phi_of(DVec3::ZERO, &ring);
        assert!(phi < TAU - 0.1, "regression {i}: Φ = {phi}");
    }
    let flat: Vec<DVec3> = cases[0].iter().map(|p| DVec3::from_array(*p)).collect();
    let widest = (flat[0].cross(flat[1]).length())
        .atan2(flat[0].dot(flat[1]))
        .max(flat[1].cross(flat[2]).length().atan2(flat[1].dot(flat[2])))
        .max(flat[0].cross(flat[2]).length().atan2(flat[0].dot(flat[2])));
    assert!((phi_of(DVec3::ZERO, &flat).1 - 2.0 * widest).abs() < 1e-14);
}
