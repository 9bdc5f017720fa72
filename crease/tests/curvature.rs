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

/// Runs star_hull, checks that its hull faces lie in supporting planes with every neighbour on
/// their inner side (exactly), and returns the vertex decision and Φ.
fn phi_of(v: DVec3, ring: &[DVec3]) -> (bool, f64) {
    let mut hull = Vec::new();
    let mut s = HullScratch::default();
    let pointed = star_hull(v, ring, &mut hull, &mut s);
    let c3 = |p: DVec3| robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    };
    if pointed && hull.len() >= 3 {
        for j in 0..hull.len() {
            let a = ring[hull[j] as usize];
            let b = ring[hull[(j + 1) % hull.len()] as usize];
            for &c in ring {
                // orient3d(a, b, c, v) has the sign of ((a − v) × (b − v)) · (c − v).
                let side = robust::orient3d(c3(a), c3(b), c3(c), c3(v));
                assert!(
                    side >= 0.0,
                    "hull face {j} of {hull:?} is not supporting: ring {ring:?}"
                );
            }
        }
    }
    if !pointed {
        assert!(hull.is_empty());
    }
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
        assert!((0.0..=TAU).contains(&phi));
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

/// Stars of 9–24 rays, whose hulls are large enough that `star_hull` finds the edges a new ray
/// sees by walking from the ray inserted last, and certifies rays inside the cone by a bisection
/// over a fan of its rays: cones over rings in angular order (every ray extreme, or some inside:
/// radii vary), the same rings shuffled, near-flat ones, saddles, and lattice stars (rays exactly
/// in the planes of hull faces). Checked against the brute-force hull, each also reversed and
/// rotated.
#[test]
fn star_hull_matches_brute_force_on_stars_of_many_rays() {
    let mut rng = StableRng::new(41);
    let (mut big_hulls, mut kinds) = (0usize, [0usize; 2]);
    let mut hull = Vec::new();
    let mut scratch = HullScratch::default();
    for i in 0..360 {
        let k = 9 + (rng.below(16) as usize);
        let v = DVec3::new(
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
        );
        let frame = random_frame(&mut rng);
        let rel = [0.5, 0.05, 1e-6, 1e-10][i % 4];
        let mut ring = match (i / 4) % 5 {
            // a cone over a near-circular ring: most rays extreme
            0 => {
                let mut ang: Vec<f64> = (0..k).map(|_| rng.range(0.0, TAU)).collect();
                ang.sort_by(f64::total_cmp);
                ang.iter()
                    .map(|&a| {
                        let r = rng.range(0.97, 1.03);
                        let h = -rel * rng.range(0.97, 1.03);
                        v + frame[0] * (r * a.cos()) + frame[1] * (r * a.sin()) + frame[2] * h
                    })
                    .collect()
            }
            // a cone: every ray on one side of the plane, some inside the cone of the others
            1 => {
                let heights: Vec<f64> = (0..k).map(|_| -rel * rng.range(0.5, 1.5)).collect();
                planar_star(&mut rng, v, frame, 1.0, &heights)
            }
            // a saddle or a fold
            2 => {
                let heights: Vec<f64> = (0..k).map(|_| rel * rng.range(-1.0, 1.0)).collect();
                planar_star(&mut rng, v, frame, 1.0, &heights)
            }
            // a cone with one ray through the plane
            3 => {
                let heights: Vec<f64> = (0..k)
                    .map(|j| {
                        if j == k / 2 {
                            0.3 * rel
                        } else {
                            -rel * rng.range(0.5, 1.5)
                        }
                    })
                    .collect();
                planar_star(&mut rng, v, frame, 1.0, &heights)
            }
            // lattice points in a half-space
            _ => {
                let mut ring: Vec<DVec3> = Vec::new();
                while ring.len() < k {
                    let p = DVec3::new(
                        rng.below(7) as f64 - 3.0,
                        rng.below(7) as f64 - 3.0,
                        rng.below(3) as f64,
                    );
                    if p != DVec3::ZERO && !ring.contains(&p) {
                        ring.push(p);
                    }
                }
                let mut ang: Vec<(f64, DVec3)> =
                    ring.iter().map(|p| (p.y.atan2(p.x), v + *p)).collect();
                ang.sort_by(|a, b| a.0.total_cmp(&b.0));
                ang.into_iter().map(|(_, p)| p).collect()
            }
        };
        if (i / 20) % 2 == 1 {
            // the same kinds of star in a random order
            for j in (1..ring.len()).rev() {
                ring.swap(j, rng.below(j as u64 + 1) as usize);
            }
        }
        let vert = check_star(v, &ring, &format!("star of {k} rays {i}"));
        kinds[vert as usize] += 1;
        star_hull(v, &ring, &mut hull, &mut scratch);
        big_hulls += (hull.len() > 8) as usize;
    }
    assert!(kinds[0] > 50 && kinds[1] > 100, "{kinds:?}");
    assert!(big_hulls > 50, "{big_hulls} hulls of more than 8 rays");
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

// ---------------------------------------------------------------------------------------------
// Whole meshes.

/// Every closed shape of `crease::shapes`, at a few resolutions.
fn clean_closed_shapes() -> Vec<(String, Mesh)> {
    vec![
        ("cube(1)".into(), shapes::cube(1)),
        ("cube(4)".into(), shapes::cube(4)),
        (
            "box_mesh".into(),
            shapes::box_mesh(DVec3::new(2.0, 1.0, 0.5), [4, 3, 2]),
        ),
        ("icosphere(0)".into(), shapes::icosphere(0)),
        ("icosphere(3)".into(), shapes::icosphere(3)),
        ("torus(2,0.7,24,12)".into(), shapes::torus(2.0, 0.7, 24, 12)),
        ("torus(3,1,40,18)".into(), shapes::torus(3.0, 1.0, 40, 18)),
        ("tetrahedron".into(), shapes::tetrahedron()),
        ("octahedron".into(), shapes::octahedron()),
        ("icosahedron".into(), shapes::icosahedron()),
        ("dodecahedron".into(), shapes::dodecahedron()),
        ("folded_cube(0.3)".into(), shapes::folded_cube(0.3)),
        ("cad_part(0.1)".into(), shapes::cad_part(0.1)),
    ]
}

/// The clean shapes and noisy versions of them: strong noise (folds and saddles everywhere) and
/// tiny noise (near-flat stars in flat regions).
fn closed_shapes() -> Vec<(String, Mesh)> {
    let mut out = Vec::new();
    for (i, (name, m)) in clean_closed_shapes().into_iter().enumerate() {
        for (sigma, tag) in [(0.3, "noisy"), (1e-7, "barely noisy")] {
            out.push((
                format!("{tag} {name}"),
                shapes::add_normal_noise(&m, sigma, 100 + i as u64),
            ));
        }
        out.push((name, m));
    }
    out
}

/// Convex hulls of noisy but convex point sets, built by the exact hull.
fn convex_hull_shapes() -> Vec<(String, Mesh)> {
    let mut rng = StableRng::new(42);
    let mut out = Vec::new();
    let sphere: Vec<DVec3> = (0..400).map(|_| rng.unit_vector()).collect();
    out.push(("hull of sphere points".to_string(), sphere.clone()));
    let near: Vec<DVec3> = (0..400)
        .map(|_| rng.unit_vector() * (1.0 + 1e-3 * rng.normal()))
        .collect();
    out.push(("hull of points near a sphere".to_string(), near));
    // Points on a cube's faces, moved by 1e-12 in random directions: near-coplanar hull faces.
    let grid: Vec<DVec3> = shapes::cube(6)
        .positions()
        .iter()
        .map(|&p| p + rng.unit_vector() * 1e-12)
        .collect();
    out.push(("hull of a cube grid with 1e-12 noise".to_string(), grid));
    // Points on a sphere of radius 1e3 far from the origin, 1e-9 relative noise.
    let far: Vec<DVec3> = (0..300)
        .map(|_| DVec3::new(5e3, -2e3, 7e3) + rng.unit_vector() * 1e3 * (1.0 + 1e-9 * rng.normal()))
        .collect();
    out.push(("hull of far-away sphere points".to_string(), far));
    out.into_iter()
        .map(|(name, pts)| (name, shapes::convex_hull(&pts).expect("3D point set")))
        .collect()
}

#[test]
fn gauss_bonnet_on_every_closed_shape() {
    for (name, m) in closed_shapes().into_iter().chain(convex_hull_shapes()) {
        let t = m.topology();
        assert!(t.is_closed_manifold(), "{name}");
        let c = vertex_curvatures(&m);
        assert!(c.interior.iter().all(|&i| i), "{name}");
        assert_eq!(c.totals.interior_vertices, m.num_vertices());
        let chi = t.euler_characteristic as f64;
        let sum: f64 = c.k_gauss.iter().sum();
        assert!(
            (sum - TAU * chi).abs() < 1e-9,
            "{name}: Σ k_G = {sum}, 2πχ = {}",
            TAU * chi
        );
        assert!((c.totals.e18 - TAU * chi).abs() < 1e-9, "{name}");
    }
}

#[test]
fn banchoff_kuehnel_bound_and_sign_conditions_on_every_closed_shape() {
    for (name, m) in closed_shapes().into_iter().chain(convex_hull_shapes()) {
        let c = vertex_curvatures(&m);
        let chi = m.topology().euler_characteristic as f64;
        let bound = TAU * (4.0 - chi);
        assert!(
            c.totals.e20 >= bound - 1e-9,
            "{name}: E20 = {} < {bound}",
            c.totals.e20
        );
        for v in 0..m.num_vertices() {
            assert!(c.k_plus[v] >= 0.0, "{name} v{v}: k⁺ = {}", c.k_plus[v]);
            assert!(c.k_minus[v] >= -1e-12, "{name} v{v}: k⁻ = {}", c.k_minus[v]);
            assert!(c.phi[v] <= TAU && c.phi[v] >= 0.0);
            // |κ| = k⁺ + k⁻ ≥ |k⁺ − k⁻| = |k_G|.
            assert!(c.k_abs[v] >= c.k_gauss[v].abs() - 1e-12, "{name} v{v}");
            assert_eq!(c.k_abs[v], c.k_plus[v] + c.k_minus[v]);
        }
        assert!(c.totals.e20 >= c.totals.e19 - 1e-9, "{name}");
        // Σ Θ = mπ, hence E20 = 2πn + mπ − 2ΣΦ (the paper's eq. 21 form).
        let sum_theta: f64 = c.theta.iter().sum();
        let sum_phi: f64 = c.phi.iter().sum();
        let (n, f) = (m.num_vertices() as f64, m.num_faces() as f64);
        assert!((sum_theta - f * PI).abs() < 1e-8, "{name}");
        assert!(
            (c.totals.e20 - (TAU * n + f * PI - 2.0 * sum_phi)).abs() < 1e-8,
            "{name}"
        );
    }
}

#[test]
fn convex_shapes_have_e20_four_pi() {
    let mut convex = vec![
        ("cube(1)".to_string(), shapes::cube(1)),
        ("cube(5)".to_string(), shapes::cube(5)),
        (
            "box_mesh".to_string(),
            shapes::box_mesh(DVec3::new(3.0, 1.0, 0.2), [7, 3, 1]),
        ),
        ("icosphere(4)".to_string(), shapes::icosphere(4)),
        ("tetrahedron".to_string(), shapes::tetrahedron()),
        ("octahedron".to_string(), shapes::octahedron()),
        ("icosahedron".to_string(), shapes::icosahedron()),
        ("dodecahedron".to_string(), shapes::dodecahedron()),
    ];
    convex.extend(convex_hull_shapes());
    for (name, m) in convex {
        let c = vertex_curvatures(&m);
        assert!(
            (c.totals.e20 - 4.0 * PI).abs() < 1e-9,
            "{name}: E20 = {} (4π = {})",
            c.totals.e20,
            4.0 * PI
        );
        assert!(
            c.totals.k_minus.abs() < 1e-9,
            "{name}: a convex surface has no k⁻"
        );
    }
}

#[test]
fn torus_of_revolution_is_tight() {
    for (big_r, r, nu, nv) in [
        (2.0, 0.7, 48, 24),
        (2.0, 0.7, 12, 8),
        (3.0, 1.0, 40, 18),
        (3.0, 1.0, 64, 7),
        (1.5, 1.0, 100, 50),
    ] {
        let m = shapes::torus(big_r, r, nu, nv);
        let c = vertex_curvatures(&m);
        assert!(c.totals.e18.abs() < 1e-9);
        assert!(
            (c.totals.e20 - 8.0 * PI).abs() < 1e-9,
            "torus({big_r}, {r}, {nu}, {nv}): E20 = {}, 8π = {}",
            c.totals.e20,
            8.0 * PI
        );
    }
    // A noisy torus is not tight.
    let noisy = shapes::add_normal_noise(&shapes::torus(2.0, 0.7, 48, 24), 0.2, 9);
    assert!(vertex_curvatures(&noisy).totals.e20 > 8.0 * PI + 1.0);
}

#[test]
fn folded_cube_fools_the_naive_energy() {
    // (Beyond a depth of about 0.707 the lowered corners get Θ > 2π and E19 > 4π.)
    for depth in [0.05, 0.3, 0.5, 0.7] {
        let c = vertex_curvatures(&shapes::folded_cube(depth));
        assert!(
            (c.totals.e19 - 4.0 * PI).abs() < 1e-12,
            "depth {depth}: E19 = {}",
            c.totals.e19
        );
        assert!(
            c.totals.e20 > 4.0 * PI + 1e-3,
            "depth {depth}: E20 = {}",
            c.totals.e20
        );
        assert!(c.k_gauss.iter().all(|&k| k >= 0.0), "every Θ_i ≤ 2π");
    }
}

/// A doubly covered convex polygon (two copies of a fan glued along the rim): a closed surface
/// whose rim stars are exactly flat wedges. The hull of each rim star is flat, both its sides meet
/// at the vertex, so Φ is twice the polygon's angle and the surface is tight: E20 = 4π.
#[test]
fn doubly_covered_polygon_is_convex() {
    for n in [3usize, 4, 7] {
        let mut p: Vec<DVec3> = (0..n)
            .map(|j| {
                let a = TAU * j as f64 / n as f64;
                DVec3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        p.push(DVec3::ZERO); // top centre, index n
        p.push(DVec3::ZERO); // bottom centre, index n + 1
        let mut faces = Vec::new();
        for j in 0..n as u32 {
            let k = (j + 1) % n as u32;
            faces.push([n as u32, j, k]);
            faces.push([n as u32 + 1, k, j]);
        }
        let m = Mesh::new(p, faces).unwrap();
        assert!(m.topology().is_closed_manifold());
        let c = vertex_curvatures(&m);
        assert!(
            (c.totals.e20 - 4.0 * PI).abs() < 1e-12,
            "n={n}: {}",
            c.totals.e20
        );
        for v in 0..n {
            let interior_angle = PI * (n as f64 - 2.0) / n as f64;
            assert!((c.phi[v] - 2.0 * interior_angle).abs() < 1e-12);
            assert!(c.k_minus[v].abs() < 1e-12);
        }
    }
}

#[test]
fn boundary_vertices_are_left_out_of_the_sums() {
    let m = shapes::cone_patch(12, 0.4);
    let c = vertex_curvatures(&m);
    assert_eq!(c.totals.interior_vertices, 1);
    assert!(c.interior[0] && c.interior[1..].iter().all(|&i| !i));
    assert_eq!(c.totals.e18, c.k_gauss[0]);
    assert_eq!(c.totals.e20, c.k_abs[0]);
    for v in 1..m.num_vertices() {
        assert!(c.phi[v].is_nan() && c.k_plus[v].is_nan() && c.k_abs[v].is_nan());
        // Θ is still given: each rim vertex has two face angles.
        assert!(c.theta[v] > 0.0 && c.theta[v] < PI);
    }
}

/// The per-vertex fast path (fan-order angles, reused hull angles) agrees bit for bit with the
/// public building blocks: Θ from the faces, Φ from `star_hull` + `hull_angle`.
#[test]
fn fast_path_matches_public_building_blocks() {
    for (name, m) in closed_shapes() {
        let c = vertex_curvatures(&m);
        let topo = m.topology();
        let p = m.positions();
        let mut hull = Vec::new();
        let mut s = HullScratch::default();
        let mut ring_buf = Vec::new();
        for v in 0..m.num_vertices() {
            let theta: f64 = topo
                .faces_of(v)
                .iter()
                .map(|&f| {
                    let face = m.faces()[f as usize];
                    let k = face.iter().position(|&x| x as usize == v).unwrap();
                    let a = p[face[(k + 1) % 3] as usize] - p[v];
                    let b = p[face[(k + 2) % 3] as usize] - p[v];
                    crease::curvature::angle_between(a, b)
                })
                .sum();
            assert_eq!(theta.to_bits(), c.theta[v].to_bits(), "{name} v{v}");
            let ring: Vec<DVec3> = topo.ring(v).iter().map(|&u| p[u as usize]).collect();
            let pointed = star_hull(p[v], &ring, &mut hull, &mut s);
            let phi = hull_angle(p[v], &ring, &hull, pointed);
            assert_eq!(phi.to_bits(), c.phi[v].to_bits(), "{name} v{v}");
            let one = crease::curvature::vertex_curvature(&m, v, &mut ring_buf, &mut hull, &mut s);
            assert_eq!(one.k_abs.to_bits(), c.k_abs[v].to_bits(), "{name} v{v}");
            assert_eq!(one.theta.to_bits(), c.theta[v].to_bits(), "{name} v{v}");
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let meshes = [
        shapes::add_normal_noise(&shapes::icosphere(5), 0.3, 1),
        shapes::add_normal_noise(&shapes::torus(2.0, 0.7, 200, 90), 0.2, 2),
    ];
    for m in &meshes {
        m.topology();
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| vertex_curvatures(m))
        };
        let (a, b) = (run(1), run(2));
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(a.interior, b.interior);
        for (x, y) in [
            (&a.theta, &b.theta),
            (&a.phi, &b.phi),
            (&a.k_gauss, &b.k_gauss),
            (&a.k_plus, &b.k_plus),
            (&a.k_minus, &b.k_minus),
            (&a.k_abs, &b.k_abs),
        ] {
            assert_eq!(bits(x), bits(y));
        }
        assert_eq!(a.totals.e18.to_bits(), b.totals.e18.to_bits());
        assert_eq!(a.totals.e19.to_bits(), b.totals.e19.to_bits());
        assert_eq!(a.totals.e20.to_bits(), b.totals.e20.to_bits());
    }
}

// ---------------------------------------------------------------------------------------------
// The paper's Fig. 7 and Fig. 8.

#[test]
fn fig7_cone_tip_converges_to_the_circular_cone() {
    use crease::curvature::figures::{cone_tip_exact, cone_tip_series};
    let heights = [0.01, 0.05, 0.2, 0.5, 1.0, 2.0, 5.0];
    let mut prev: Option<Vec<f64>> = None;
    for n in [8usize, 16, 32, 64, 128, 256] {
        let series = cone_tip_series(n, &heights);
        let errs: Vec<f64> = series
            .iter()
            .map(|&(h, computed, exact)| {
                assert_eq!(exact, cone_tip_exact(h));
                // The discrete value in closed form: 2π − 2n·asin(sin(π/n)/√(1+h²)).
                let closed =
                    TAU - 2.0 * n as f64 * ((PI / n as f64).sin() / (1.0 + h * h).sqrt()).asin();
                assert!(
                    (computed - closed).abs() < 1e-12 + 1e-9 * closed,
                    "n={n} h={h}"
                );
                (computed - exact).abs() / exact
            })
            .collect();
        if let Some(p) = &prev {
            for (e, q) in errs.iter().zip(p) {
                assert!(
                    e < q,
                    "n={n}: error must decrease as the ring gets finer ({e} vs {q})"
                );
            }
        }
        if n == 256 {
            assert!(errs.iter().all(|&e| e < 0.01), "{errs:?}");
        }
        prev = Some(errs);
    }
}

#[test]
fn fig7_cone_tip_is_continuous_and_even_in_h_through_zero() {
    use crease::curvature::figures::cone_tip_series;
    let hs: Vec<f64> = (-40..=40).map(|i| i as f64 * 0.025).collect();
    let s = cone_tip_series(64, &hs);
    // Flat at h = 0; k(h) ≈ π h² c_n near 0; even in h; no jumps between samples.
    let zero = s.iter().find(|x| x.0 == 0.0).unwrap();
    assert!(zero.1.abs() < 1e-15);
    for w in s.windows(2) {
        // Lipschitz with the circular cone's largest slope, 2π·h/(1 + h²)^1.5 ≤ 2.42.
        let bound = 2.5 * (w[1].0 - w[0].0);
        assert!(
            (w[1].1 - w[0].1).abs() < bound,
            "jump between h={} and h={}",
            w[0].0,
            w[1].0
        );
    }
    for (a, b) in s.iter().zip(s.iter().rev()) {
        assert!((a.1 - b.1).abs() < 1e-12, "not even at h = {}", a.0);
    }
    for &h in &[1e-2, 1e-3, 1e-4, 1e-5, -1e-5] {
        let k = cone_tip_series(64, &[h])[0].1;
        assert!(
            k > 0.0 && (k / (PI * h * h) - 1.0).abs() < 0.01,
            "h={h}: {k}"
        );
    }
}

#[test]
fn fig8_star_type_switch_is_continuous() {
    use crease::curvature::figures::{star_type_patch, star_type_series, STAR_TYPE_DEPTH};
    let c = STAR_TYPE_DEPTH;
    let a1 = c * (1.0 - 1.0 / 2f64.sqrt());
    let amps: Vec<f64> = (0..=200).map(|i| i as f64 * 0.01).collect();
    let s = star_type_series(&amps);
    for &(a, kp, km, ka) in &s {
        assert!(kp >= 0.0 && km >= -1e-12);
        assert!((ka - (kp + km)).abs() < 1e-15);
        let m = star_type_patch(a);
        let mut hull = Vec::new();
        let ring: Vec<DVec3> = m.positions()[1..].to_vec();
        let vertex = star_hull(DVec3::ZERO, &ring, &mut hull, &mut HullScratch::default());
        assert_eq!(
            vertex,
            a < c,
            "a={a}: the centre is a hull vertex exactly below a = c"
        );
        if a < a1 - 1e-9 {
            assert_eq!(hull.len(), 8, "a={a}");
            assert!(km.abs() < 1e-12, "a={a}: the star is its own hull");
        } else if a > a1 + 1e-9 && a < c {
            assert_eq!(hull.len(), 4, "a={a}: only the raised rays are extreme");
            assert!(kp > 0.0 && km > 0.0);
        } else if a >= c {
            assert_eq!(kp, 0.0);
        }
    }
    for w in s.windows(2) {
        assert!((w[1].3 - w[0].3).abs() < 0.1, "|κ| jumps at a = {}", w[0].0);
        assert!((w[1].1 - w[0].1).abs() < 0.1, "k⁺ jumps at a = {}", w[0].0);
    }
    // k⁺ → 0 as a → c from below (quadratically), and |κ| is continuous through the switch.
    let mut prev = f64::INFINITY;
    for &d in &[1e-1, 1e-2, 1e-3, 1e-4, 1e-6] {
        let below = star_type_series(&[c - d])[0];
        let above = star_type_series(&[c + d])[0];
        assert!(
            below.1 > 0.0 && below.1 < prev && below.1 < 10.0 * d * d,
            "d={d}: {below:?}"
        );
        prev = below.1;
        assert_eq!(above.1, 0.0);
        assert!(
            (below.3 - above.3).abs() < 20.0 * d,
            "d={d}: {below:?} vs {above:?}"
        );
    }
}
