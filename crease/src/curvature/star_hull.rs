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
//! Every combinatorial decision here is exact, made with Shewchuk's predicates (crate `robust`) on
//! the input coordinates, with the apex `v` as first point: `O(a, b, c) = orient3d(v, u_a, u_b,
//! u_c)`, whose sign is that of `−(d_a × d_b)·d_c`; collinearity of `v, u_a, u_b` is decided by
//! `orient2d` on the three coordinate projections, and orientations inside a plane through `v` by
//! `orient2d` on a coordinate projection that does not degenerate that plane. Only the angle sum
//! itself is rounded, so flat and near-flat stars (relative height down to the last bit) are
//! classified correctly.
//!
//! The rays are inserted one by one into the cone they span, which is kept in one of three states:
//! a single ray; a planar wedge (two extreme rays, angle `< π`); or a three-dimensional pointed cone,
//! given by its extreme rays `h_0 … h_{m−1}` in the cyclic order for which
//! `(d_{h_j} × d_{h_{j+1}})·d_{h_{j+2}} > 0`. The cone of a pointed `H` is
//! `{x : (d_{h_j} × d_{h_{j+1}})·x ≥ 0 ∀j}`, so adding a ray `c` keeps it pointed exactly when some
//! `(d_{h_j} × d_{h_{j+1}})·d_c > 0` (otherwise `−d_c` lies in the cone and the cone contains a
//! line: `v` is inside its hull, or in a face or on an edge of it). Inside a pointed cone these signs
//! are the 2D orientations of the rays' central projection onto a plane that cuts the cone, so the
//! insertion is a planar incremental hull run on exact signs: the edges that see `c` strictly form
//! one cyclic run, replaced by `c`. In the planar state the same happens in the plane of the wedge;
//! a ray opposite to the wedge, or one that would open it to `π` or more, makes the cone contain a
//! line. Rays of length zero (`u_j = v`) have no direction and are skipped. The rays are inserted
//! in ring order, so a new ray usually sees an edge at the ray inserted last: on hulls of more
//! than a few rays the visible run is found by walking from there, and a ray inside the cone is
//! shown to be inside by a bisection over a fan of the hull's rays (`O(log m)` signs); only the
//! rest is decided by a scan of all `m` edges. A star of `k` neighbours whose ring goes round
//! it (any manifold vertex, however many triangles fan around it) then costs `O(k log k)`
//! predicate calls, `O(k · m)` at worst, and a copy of the hull's indices where an insertion
//! rotates the list (`O(m)`, a memory copy), with no allocation once the buffers have grown.
//! Every path makes the scan's decisions, so the hull does not depend on which one was taken.
//!
//! A vertex whose rays span a planar wedge (the star is exactly flat with `v` on the rim of its
//! polygon, as on the rim of a doubly covered polygon) is a vertex of a flat hull: both sides of the
//! hull meet at `v`, so `Φ` is twice the wedge angle. Extreme rays that lie on a great-circle arc
//! between two others (coplanar hull facets) may be kept; they do not change `Φ`.

use glam::DVec3;
use robust::{orient2d, orient3d, Coord, Coord3D};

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
    /// Face angles of the star, kept here for the per-vertex curvature code.
    pub(crate) alpha: Vec<f64>,
    d: Vec<DVec3>,
    tmp: Vec<u32>,
}

/// `2^−53`, the unit roundoff of `f64`.
const EPS: f64 = f64::EPSILON / 2.0;
/// Shewchuk's error bound for the floating-point evaluation of `orient3d`.
const O3D_ERRBOUND_A: f64 = (7.0 + 56.0 * EPS) * EPS;

/// A value with the exact sign of `(d_a × d_b) · d_c` for `d = u − v` (positive: `c` to the left of
/// `a → b`), i.e. of `orient3d(u_a, u_b, u_c, v) = −O(a, b, c)`. `d` holds the rounded differences,
/// which are exactly the ones Shewchuk's predicate forms first, so this is its floating-point
/// filter evaluated inline; when the filter cannot decide, the exact adaptive `orient3d` is called.
#[inline(always)]
fn left(ring: &[DVec3], d: &[DVec3], v: DVec3, a: usize, b: usize, c: usize) -> f64 {
    left_of(d[a], d[b], d[c], || {
        orient3d(c3(ring[a]), c3(ring[b]), c3(ring[c]), c3(v))
    })
}

/// [`left`] on the differences `da, db, dc` themselves, with `exact` the adaptive predicate
/// on the points they came from (called only when the filter cannot decide).
#[inline(always)]
fn left_of(da: DVec3, db: DVec3, dc: DVec3, exact: impl FnOnce() -> f64) -> f64 {
    let bdxcdy = db.x * dc.y;
    let cdxbdy = dc.x * db.y;
    let cdxady = dc.x * da.y;
    let adxcdy = da.x * dc.y;
    let adxbdy = da.x * db.y;
    let bdxady = db.x * da.y;
    let det = da.z * (bdxcdy - cdxbdy) + db.z * (cdxady - adxcdy) + dc.z * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * da.z.abs()
        + (cdxady.abs() + adxcdy.abs()) * db.z.abs()
        + (adxbdy.abs() + bdxady.abs()) * dc.z.abs();
    let errbound = O3D_ERRBOUND_A * permanent;
    if det > errbound || -det > errbound {
        return det;
    }
    exact()
}

/// Exact collinearity of `v`, `a`, `b` (all three coordinate projections collinear).
#[inline]
fn collinear(v: DVec3, a: DVec3, b: DVec3) -> bool {
    (0..3).all(|drop| orient2d(c2(v, drop), c2(a, drop), c2(b, drop)) == 0.0)
}

/// Given `a`, `b` collinear with `v` and different from it: whether `a − v` and `b − v` point the
/// same way (the sign of a float difference is exact).
#[inline]
fn same_direction(v: DVec3, a: DVec3, b: DVec3) -> bool {
    for i in 0..3 {
        let da = a[i] - v[i];
        if da != 0.0 {
            return (da > 0.0) == (b[i] - v[i] > 0.0);
        }
    }
    true
}

/// The point `p` projected along coordinate axis `drop`.
#[inline]
fn c2(p: DVec3, drop: usize) -> Coord<f64> {
    match drop {
        0 => Coord { x: p.y, y: p.z },
        1 => Coord { x: p.z, y: p.x },
        _ => Coord { x: p.x, y: p.y },
    }
}

/// Orientation inside a plane through `v`: `orient2d` of the projection along `drop`, times `sign`.
#[derive(Clone, Copy)]
struct PlaneOrient {
    v: Coord<f64>,
    drop: usize,
    sign: f64,
}

impl PlaneOrient {
    /// For the plane of `v`, `a`, `b` (not collinear), oriented so that `o(a, b) > 0`.
    fn new(v: DVec3, a: DVec3, b: DVec3) -> PlaneOrient {
        for drop in [2, 0, 1] {
            let s = orient2d(c2(v, drop), c2(a, drop), c2(b, drop));
            if s != 0.0 {
                return PlaneOrient {
                    v: c2(v, drop),
                    drop,
                    sign: s.signum(),
                };
            }
        }
        unreachable!("the points are not collinear")
    }
    /// Positive when `b` is counter-clockwise of `a` by less than `π` (exact sign).
    #[inline]
    fn o(&self, a: DVec3, b: DVec3) -> f64 {
        self.sign * orient2d(self.v, c2(a, self.drop), c2(b, self.drop))
    }
}

/// Computes the extreme rays of the star of `v` with neighbour positions `ring` (in any order;
/// see the module docs for the method).
///
/// Returns `true` when `v` is a vertex of the convex hull of its star; then `hull` holds the
/// indices (into `ring`) of the extreme rays in cyclic order, consecutive entries (and last →
/// first) being the hull faces at `v`: with `d = u − v`, every neighbour `c` satisfies
/// `(d_{h_j} × d_{h_{j+1}})·d_c ≥ 0` for every `j` (exactly), so the triangle
/// `(v, u_{h_j}, u_{h_{j+1}})` lies in a supporting plane of the hull and has its normal pointing
/// into the hull (for a convex star of an outward-oriented mesh the hull runs against the ring
/// order). Consecutive hull faces may be coplanar. Returns `false` (and clears `hull`) when `v` is inside its hull, or
/// in a face or on an edge of it, so that `Φ = 2π`. In the exactly planar pointed case (all
/// neighbours coplanar with `v`, `v` on the rim of their polygon) `hull` holds the two extreme rays
/// and the hull is flat, so its total angle at `v` is twice the angle between them, which
/// [`hull_angle`] returns. If all neighbours lie on one ray from `v`, `hull` holds one of them
/// (`Φ = 0`). Neighbours equal to `v` are skipped; if there are none other, or no neighbours at
/// all, the result is `false`.
pub fn star_hull(v: DVec3, ring: &[DVec3], hull: &mut Vec<u32>, scratch: &mut HullScratch) -> bool {
    let pointed = cone_hull(v, ring, hull, scratch);
    if !pointed {
        hull.clear();
    }
    pointed
}

/// [`star_hull`] without the final clearing of `hull` when the cone is not pointed.
fn cone_hull(v: DVec3, ring: &[DVec3], hull: &mut Vec<u32>, scratch: &mut HullScratch) -> bool {
    hull.clear();
    let k = ring.len();
    // State 1: a single ray.
    scratch.d.clear();
    scratch.d.extend(ring.iter().map(|&u| u - v));
    // Usual case: the first three rays already span a 3D cone (a nonzero determinant also means
    // that none of them is zero or collinear with another).
    let fast = if k >= 3 {
        let s = left(ring, &scratch.d, v, 0, 1, 2);
        (s != 0.0).then_some((0, 1, 2, s, 3))
    } else {
        None
    };
    let (lo, hi, c, s, mut next) = match fast {
        Some(x) => x,
        None => match planar_start(v, ring, &scratch.d, hull) {
            Some(x) => x,
            None => return !hull.is_empty(),
        },
    };
    // State 3: a pointed 3D cone.
    if s > 0.0 {
        hull.extend_from_slice(&[lo as u32, hi as u32, c as u32]);
    } else {
        hull.extend_from_slice(&[hi as u32, lo as u32, c as u32]);
    }
    while next < k {
        let c = next;
        next += 1;
        if ring[c] == v {
            continue;
        }
        let h = hull.len();
        let dc = scratch.d[c];
        let d = &scratch.d;
        // The visible edges form one cyclic run `first ..= last`; on a large hull it is looked
        // for from the ray inserted last ([`large_hull_step`]), otherwise by the scan below.
        let large = if h > WALK_FROM {
            large_hull_step(v, ring, d, hull, c)
        } else {
            LargeStep::Scan
        };
        let (first, last) = match large {
            LargeStep::Run(first, last) => (first, last),
            LargeStep::Line => return false, // −d_c lies in the cone: the cone contains a line
            LargeStep::Inside => continue,   // strictly inside the cone: not extreme
            LargeStep::Scan => {
                let mut any_visible = false;
                let mut any_inner = false;
                let (mut first, mut last) = (usize::MAX, usize::MAX);
                let mut prev = hull[h - 1] as usize;
                let mut d_prev = d[prev];
                let mut vis_prev = false;
                let mut vis_first = false;
                for (j, &cur) in hull.iter().enumerate() {
                    let cur = cur as usize;
                    let d_cur = d[cur];
                    let sj = left_of(d_prev, d_cur, dc, || {
                        orient3d(c3(ring[prev]), c3(ring[cur]), c3(ring[c]), c3(v))
                    });
                    let vis = sj < 0.0;
                    any_visible |= vis;
                    any_inner |= sj > 0.0;
                    if j == 0 {
                        vis_first = vis;
                    } else if vis && !vis_prev {
                        first = j;
                    } else if !vis && vis_prev {
                        last = j - 1;
                    }
                    vis_prev = vis;
                    prev = cur;
                    d_prev = d_cur;
                }
                if !any_inner {
                    return false; // −d_c lies in the cone: the cone contains a line
                }
                if !any_visible {
                    continue; // inside the cone or on its boundary: not extreme
                }
                // the turn from the last edge to the first
                if vis_first && !vis_prev {
                    first = 0;
                } else if !vis_first && vis_prev {
                    last = h - 1;
                }
                (first, last)
            }
        };
        debug_assert!(
            first < h && last < h,
            "a proper subset of the edges is visible"
        );
        // The hull vertices strictly inside the run are removed and `c` takes their place:
        // keep hull[last], hull[last + 1], …, hull[first − 1] (cyclically), then c. A run that
        // starts at edge 0 or wraps past it keeps one piece of `hull`, in place.
        if first == 0 || first > last {
            if first > last {
                hull.truncate(first);
            }
            if last > 0 {
                for i in last..hull.len() {
                    hull[i - last] = hull[i];
                }
                hull.truncate(hull.len() - last);
            }
            hull.push(c as u32);
        } else {
            scratch.tmp.clear();
            // hull[last], …, hull[h − 1], hull[0], …, hull[first − 1] (first ≥ 1 here): by
            // element on small hulls (cheaper there than two copies of slices)
            if h > WALK_FROM {
                scratch.tmp.extend_from_slice(&hull[last..]);
                scratch.tmp.extend_from_slice(&hull[..first]);
            } else {
                let mut t = last;
                loop {
                    scratch.tmp.push(hull[t]);
                    t = if t + 1 == h { 0 } else { t + 1 };
                    if t == first {
                        break;
                    }
                }
            }
            scratch.tmp.push(c as u32);
            std::mem::swap(hull, &mut scratch.tmp);
        }
    }
    true
}

/// Hulls of more extreme rays than this are searched for the edges a new ray sees by walking
/// from the ray inserted last ([`cone_hull`]); smaller ones by a scan of every edge, which costs
/// less there.
const WALK_FROM: usize = 8;

/// What [`large_hull_step`] found for a new ray `c`.
enum LargeStep {
    /// The edges `first ..= last` (cyclically) see `c` strictly, and some edge has `c` strictly
    /// inside: `c` replaces the hull vertices inside the run.
    Run(usize, usize),
    /// Every edge sees `c`: the cone would contain a line.
    Line,
    /// `c` is strictly inside the cone.
    Inside,
    /// Not decided: the scan of every edge decides.
    Scan,
}

/// The step of [`cone_hull`] for a new ray `c` on a hull of more than [`WALK_FROM`] rays, with
/// the scan's outcome wherever it decides. The ring usually goes round the cone, so `c` usually
/// sees an edge at the ray inserted last (hull[h − 1]): the visible run is then found by walking
/// from edges h − 1 and 0, each edge's sign computed once, and it is the run the scan finds (the
/// edges that see a ray outside a convex cone form one cyclic run). Otherwise a ray inside the
/// cone is shown to be inside by [`inside_by_fan`].
#[inline]
fn large_hull_step(v: DVec3, ring: &[DVec3], d: &[DVec3], hull: &[u32], c: usize) -> LargeStep {
    let h = hull.len();
    let s = |j: usize| edge_sign(v, ring, d, hull, c, j);
    let probe = [s(h - 1), s(0)];
    if probe[0] >= 0.0 && probe[1] >= 0.0 {
        return if inside_by_fan(v, ring, d, hull, c, probe[1]) {
            LargeStep::Inside
        } else {
            LargeStep::Scan
        };
    }
    // `back` and `fwd` are the signs of the edges that end the run
    let (mut first, mut back) = if probe[0] < 0.0 {
        (h - 1, 0.0)
    } else {
        (0, probe[0])
    };
    let (mut last, mut fwd) = if probe[1] < 0.0 {
        (0, 0.0)
    } else {
        (h - 1, probe[1])
    };
    let mut seen = usize::from(probe[0] < 0.0) + usize::from(probe[1] < 0.0);
    if probe[0] < 0.0 {
        while seen < h {
            let sj = s(first - 1);
            if sj >= 0.0 {
                back = sj;
                break;
            }
            first -= 1;
            seen += 1;
        }
    }
    if probe[1] < 0.0 && seen < h {
        loop {
            let sj = s(last + 1);
            if sj >= 0.0 {
                fwd = sj;
                break;
            }
            last += 1;
            seen += 1;
        }
    }
    if seen == h {
        LargeStep::Line
    } else if back > 0.0 || fwd > 0.0 {
        LargeStep::Run(first, last)
    } else {
        LargeStep::Scan // no edge with `c` strictly inside seen yet
    }
}

/// Whether `d_c` lies strictly inside the cone of `hull` by a certificate of `O(log m)` exact
/// signs for its `m` extreme rays (`false`: not shown, the caller scans every edge). `s0` is
/// [`edge_sign`] of edge 0. With `h_0` the first extreme ray, the sign of
/// `(d_{h_0} × d_{h_i})·d_c` goes from positive at `i = 1` to negative at `i = m − 1` for a ray
/// inside, and a bisection finds `i` where it changes; `d_c` is then shown to lie strictly inside
/// the simplicial cone of `h_0, h_i, h_{i+1}` (three strict signs, and that cone's orientation),
/// which the cone of the hull contains. For a ray strictly inside, a scan of every edge finds
/// none that sees it: the same outcome.
#[inline(always)]
fn inside_by_fan(v: DVec3, ring: &[DVec3], d: &[DVec3], hull: &[u32], c: usize, s0: f64) -> bool {
    let m = hull.len();
    if s0 <= 0.0 {
        return false;
    }
    let h0 = hull[0] as usize;
    let sign = |i: usize| left(ring, d, v, h0, hull[i] as usize, c);
    if sign(1) <= 0.0 {
        return false;
    }
    // sign(lo) > 0 and sign(hi) < 0 (at m − 1 it is −s0), or sign(hi) = 0 (no certificate)
    let (mut lo, mut hi, mut s_hi) = (1, m - 1, -s0);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        let sm = sign(mid);
        if sm > 0.0 {
            lo = mid;
        } else {
            (hi, s_hi) = (mid, sm);
        }
    }
    let (a, b) = (hull[lo] as usize, hull[hi] as usize);
    s_hi < 0.0 && left(ring, d, v, a, b, c) > 0.0 && left(ring, d, v, h0, a, b) > 0.0
}

/// For edge `j` of `hull` (from hull[j − 1] to hull[j], cyclically): a value with the sign of
/// `(d_{hull[j−1]} × d_{hull[j]})·d_c` ([`left`]); the edge sees `c` strictly when it is negative.
#[inline(always)]
fn edge_sign(v: DVec3, ring: &[DVec3], d: &[DVec3], hull: &[u32], c: usize, j: usize) -> f64 {
    let prev = hull[if j == 0 { hull.len() - 1 } else { j - 1 }];
    left(ring, d, v, prev as usize, hull[j] as usize, c)
}

/// States 1 and 2 of [`star_hull`] (a single ray, then a planar wedge), for stars whose first
/// three rays do not span a 3D cone. Returns the wedge `(lo, hi)`, the first ray `c` off its plane
/// with the sign `s` of `(d_lo × d_hi)·d_c`, and the index of the next ray to insert; or `None`,
/// with `hull` holding the final answer (empty: not pointed; one ray or a flat wedge: pointed).
fn planar_start(
    v: DVec3,
    ring: &[DVec3],
    d: &[DVec3],
    hull: &mut Vec<u32>,
) -> Option<(usize, usize, usize, f64, usize)> {
    let k = ring.len();
    let a = ring.iter().position(|&u| u != v)?;
    let mut next = a + 1;
    let mut wedge = None;
    while next < k {
        let c = next;
        next += 1;
        let pc = ring[c];
        if pc == v {
            continue;
        }
        if collinear(v, ring[a], pc) {
            if same_direction(v, ring[a], pc) {
                continue;
            }
            return None; // opposite rays: v lies on an edge of the hull
        }
        wedge = Some((a, c));
        break;
    }
    let Some((a, b)) = wedge else {
        hull.push(a as u32);
        return None;
    };
    // State 2: a planar wedge [lo, hi], o(lo, hi) > 0.
    let plane = PlaneOrient::new(v, ring[a], ring[b]);
    let (mut lo, mut hi) = (a, b);
    let mut apex = None;
    while next < k {
        let c = next;
        next += 1;
        let pc = ring[c];
        if pc == v {
            continue;
        }
        let s = left(ring, d, v, lo, hi, c);
        if s != 0.0 {
            apex = Some((c, s));
            break;
        }
        let olc = plane.o(ring[lo], pc);
        let och = plane.o(pc, ring[hi]);
        match (olc < 0.0, och < 0.0) {
            (false, false) => {
                // Inside the closed wedge; a ray opposite to `lo` would have `och < 0`.
            }
            (true, false) => {
                if och <= 0.0 {
                    return None; // the wedge would open to π or more
                }
                lo = c;
            }
            (false, true) => {
                if olc <= 0.0 {
                    return None;
                }
                hi = c;
            }
            (true, true) => return None, // −d_c inside the wedge
        }
    }
    let Some((c, s)) = apex else {
        hull.push(lo as u32);
        hull.push(hi as u32);
        return None;
    };
    Some((lo, hi, c, s, next))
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

/// `κ⁺ = 2π − Φ` at `v`, given the output of [`star_hull`]: 0 when `pointed` is false, never
/// negative. The value of `2π − hull_angle(v, ring, hull, pointed)` with one `atan2` instead of
/// one per arc.
///
/// Each arc `(a, b)` of the hull is the complex number `z_ab = (d_a · d_b) + i |d_a × d_b|`
/// (`d = u − v`), whose argument is the arc's angle `θ_ab ∈ [0, π]`; the product of the
/// arcs' numbers has argument `Φ = Σ θ_ab` modulo 2π. The product is formed arc by arc: its
/// partial arguments increase from 0 by at most π at a time, so the first time the imaginary
/// part turns negative the partial sum has passed π, and it reaches 2π (the clamp of
/// [`hull_angle`]) when the product is back in the upper right quadrant. Then
///
/// ```text
/// κ⁺ = 2π − arg z   (partial sum never past π)      κ⁺ = −arg z   (past π; arg z ∈ (−π, 0])
/// ```
///
/// The second form holds for near-flat convex stars, the common case: `κ⁺` there is the small
/// angle itself, not the difference of two numbers near 2π, so it carries the rounding of the
/// arcs' numbers (a few ε each) and not that of 2π. The product is rescaled by a power of two
/// (exact) whenever it leaves `[2^−500, 2^500]`, so that long hulls of long or short edges
/// neither overflow nor underflow; scaling every coordinate by a power of two (within the range
/// where `|d_a × d_b|` does not underflow, as for [`hull_angle`]) leaves the result unchanged
/// bit for bit.
pub fn hull_deficit(v: DVec3, ring: &[DVec3], hull: &[u32], pointed: bool) -> f64 {
    deficit(hull, pointed, |j| ring[j as usize] - v)
}

impl HullScratch {
    /// [`hull_deficit`] of the star [`star_hull`] last hulled with this scratch (`hull` and
    /// `pointed` its output), from the ray differences `u − v` it formed: the same bits, without
    /// forming them again.
    pub fn hull_deficit(&self, hull: &[u32], pointed: bool) -> f64 {
        deficit(hull, pointed, |j| self.d[j as usize])
    }
}

/// [`hull_deficit`] with `ray(j)` the difference `u_j − v`.
#[inline(always)]
fn deficit(hull: &[u32], pointed: bool, ray: impl Fn(u32) -> DVec3) -> f64 {
    use std::f64::consts::TAU;
    if !pointed {
        return 0.0;
    }
    let h = hull.len();
    match h {
        0 | 1 => return TAU,
        2 => return TAU - 2.0 * angle_between(ray(hull[0]), ray(hull[1])),
        _ => {}
    }
    let (mut re, mut im) = (1.0f64, 0.0f64);
    let mut past_pi = false;
    let mut a = ray(hull[h - 1]);
    for &j in hull {
        let b = ray(j);
        let c = a.dot(b);
        let s = a.cross(b).length();
        (re, im) = (re * c - im * s, re * s + im * c);
        if !past_pi {
            past_pi = im < 0.0 || (im == 0.0 && re < 0.0);
        } else if im >= 0.0 && re > 0.0 {
            return 0.0; // Φ reached 2π within rounding
        }
        let m = re.abs().max(im.abs());
        if !(RESCALE_LO..=RESCALE_HI).contains(&m) {
            if m == 0.0 {
                return 0.0; // both parts of an arc underflowed: degenerate, taken as flat
            }
            if !m.is_finite() {
                return f64::NAN;
            }
            let e = ((m.to_bits() >> 52) & 0x7ff) as i64 - 1023;
            let f = f64::from_bits(((1023 - e) as u64) << 52);
            re *= f;
            im *= f;
        }
        a = b;
    }
    let arg = im.atan2(re);
    if past_pi {
        -(if arg > 0.0 { arg - TAU } else { arg })
    } else {
        TAU - arg
    }
}

/// `2^−500` and `2^500`: the range [`hull_deficit`] keeps its product in.
const RESCALE_LO: f64 = 3.054936363499605e-151;
const RESCALE_HI: f64 = 3.273390607896142e150;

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
    fn hull_of_a_convex_cone_runs_against_the_ring() {
        // Tip above a counter-clockwise ring (an outward-oriented cone): the hull lists the ring
        // in reverse cyclic order, and its faces (v, h_j, h_{j+1}) have normals into the hull.
        let ring = regular_ring(9, -0.4);
        let mut hull = Vec::new();
        assert!(star_hull(
            DVec3::ZERO,
            &ring,
            &mut hull,
            &mut HullScratch::default()
        ));
        assert_eq!(hull.len(), 9);
        for j in 0..9 {
            assert_eq!((hull[j] + 1) % 9, hull[(j + 8) % 9], "{hull:?}");
            let (a, b) = (ring[hull[j] as usize], ring[hull[(j + 1) % 9] as usize]);
            let inward = a.cross(b).dot(DVec3::new(0.0, 0.0, -1.0));
            assert!(inward > 0.0);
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

    /// A star of `k` neighbours around the origin at heights `z·(random in [−1, 1])` (below
    /// the centre, a cone, when `cone`), radii in [0.5, 1.5] and angles jittered: near-flat
    /// for small `z`.
    fn random_star(rng: &mut crate::rng::StableRng, k: usize, z: f64, cone: bool) -> Vec<DVec3> {
        (0..k)
            .map(|j| {
                let a = TAU * (j as f64 + 0.8 * (rng.uniform() - 0.5)) / k as f64;
                let r = 0.5 + rng.uniform();
                let h = if cone {
                    -z * (0.5 + rng.uniform())
                } else {
                    z * (2.0 * rng.uniform() - 1.0)
                };
                DVec3::new(r * a.cos(), r * a.sin(), h)
            })
            .collect()
    }

    /// The hull of the star of the origin with neighbours `ring`, and whether it is pointed.
    fn hull_of(ring: &[DVec3]) -> (Vec<u32>, bool) {
        let mut hull = Vec::new();
        let p = star_hull(DVec3::ZERO, ring, &mut hull, &mut HullScratch::default());
        (hull, p)
    }

    #[test]
    fn the_hull_deficit_is_two_pi_minus_the_sum_of_the_arcs() {
        // cross-check against the per-arc sum of `hull_angle`, over cones from steep to flat
        // within the last bits, saddles, and wide fans
        let mut rng = crate::rng::StableRng::new(7);
        let mut pointed_seen = 0;
        for trial in 0..4000 {
            let k = 3 + trial % 14;
            let z = [0.8, 0.1, 1e-3, 1e-6, 1e-9, 1e-14][trial % 6];
            let ring = random_star(&mut rng, k, z, trial % 3 != 0);
            let (hull, p) = hull_of(&ring);
            let by_arcs = TAU - hull_angle(DVec3::ZERO, &ring, &hull, p);
            let got = hull_deficit(DVec3::ZERO, &ring, &hull, p);
            assert!((0.0..=TAU).contains(&got), "{got}");
            assert!(
                (got - by_arcs).abs() <= 4.0 * (k + 2) as f64 * f64::EPSILON * TAU,
                "trial {trial}: {got} vs {by_arcs}"
            );
            pointed_seen += p as usize;
        }
        assert!(pointed_seen > 2000, "{pointed_seen}");
    }

    #[test]
    fn the_scratch_deficit_is_the_deficit_of_the_star_last_hulled() {
        // off the origin (the ray differences round), small and large hulls, saddles
        let mut rng = crate::rng::StableRng::new(19);
        let (mut hull, mut scratch) = (Vec::new(), HullScratch::default());
        let mut pointed_seen = 0;
        for trial in 0..2000 {
            let v = DVec3::new(
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
            );
            let k = 3 + trial % 30;
            let z = [0.8, 0.1, 1e-6, 1e-12][trial % 4];
            let ring: Vec<DVec3> = random_star(&mut rng, k, z, trial % 3 != 0)
                .into_iter()
                .map(|p| p * 0.37 + v)
                .collect();
            let p = star_hull(v, &ring, &mut hull, &mut scratch);
            let want = hull_deficit(v, &ring, &hull, p);
            let got = scratch.hull_deficit(&hull, p);
            assert_eq!(got.to_bits(), want.to_bits(), "trial {trial}");
            pointed_seen += p as usize;
        }
        assert!(pointed_seen > 1000, "{pointed_seen}");
    }

    #[test]
    fn the_hull_deficit_of_a_regular_cone_is_its_closed_form() {
        // Tip at the origin over a regular k-gon of radius 1 at depth z: each arc is
        // θ = 2 asin(sin(α/2)/√(1 + z²)), α = 2π/k, and κ⁺ = k(α − θ) =
        // 2k asin(sin(α/2) z² / (√(1 + z²) (√(cos²(α/2) + z²) + cos(α/2)))), a form with no
        // cancellation. The product's error is that of its arcs' numbers, a few ε per arc.
        for k in [3usize, 6, 12, 40] {
            for z in [1.0, 0.1, 1e-3, 1e-5] {
                let ring = regular_ring(k, -z);
                let (hull, pointed) = hull_of(&ring);
                assert!(pointed);
                let got = hull_deficit(DVec3::ZERO, &ring, &hull, true);
                let (s0, c0) = (PI / k as f64).sin_cos();
                let exact = 2.0
                    * k as f64
                    * (s0 * z * z / ((1.0 + z * z).sqrt() * ((c0 * c0 + z * z).sqrt() + c0)))
                        .asin();
                let tol = 1e-13 * exact + 8.0 * k as f64 * f64::EPSILON;
                assert!((got - exact).abs() <= tol, "k={k} z={z}: {got} vs {exact}");
            }
        }
    }

    #[test]
    fn the_hull_deficit_scales_exactly_and_survives_long_hulls_of_huge_and_tiny_edges() {
        let mut rng = crate::rng::StableRng::new(3);
        for trial in 0..300 {
            let ring = random_star(&mut rng, 3 + trial % 40, 0.3, true);
            let (hull, p) = hull_of(&ring);
            let base = hull_deficit(DVec3::ZERO, &ring, &hull, p);
            // 2^±150 (the flow works in a unit box) puts each arc's number near 2^±300: the
            // product needs its rescaling after two arcs
            for e in [-150, -40, 1, 40, 150] {
                let f = 2f64.powi(e);
                let scaled: Vec<DVec3> = ring.iter().map(|&u| u * f).collect();
                let got = hull_deficit(DVec3::ZERO, &scaled, &hull, p);
                assert_eq!(got.to_bits(), base.to_bits(), "trial {trial}, 2^{e}");
            }
        }
        // degenerate hulls: one ray (Φ = 0) and a flat wedge (Φ twice its angle)
        let ring = [DVec3::X, DVec3::Y];
        assert_eq!(hull_deficit(DVec3::ZERO, &ring, &[0], true), TAU);
        assert_eq!(hull_deficit(DVec3::ZERO, &ring, &[0, 1], true), PI);
        assert_eq!(hull_deficit(DVec3::ZERO, &ring, &[], false), 0.0);
    }
}
