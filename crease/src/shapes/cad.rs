//! A CAD-like part with sharp creases, corners, a concave crease and a curved face.
//!
//! The profile (in the y–z plane) is the rectangle `[-1, 1] × [0, 1]` with a half-disc of radius
//! 0.5 centred at `(0, 1)` on top; it is extruded along x over `[-1.5, 1.5]` and closed by two flat
//! caps. This gives convex creases (the rectangle's edges and the cap rims), concave creases
//! (where the half-cylinder meets the top plane), corners (where creases meet) and a curved face
//! (the half-cylinder). Caps are triangulated ring by ring towards an interior centre.

use super::build;
use crate::mesh::Mesh;
use glam::{DVec2, DVec3};

/// The profile loop, counter-clockwise in (y, z), sampled at spacing close to `h`.
fn profile(h: f64) -> Vec<DVec2> {
    let mut pts = Vec::new();
    let segment = |a: DVec2, b: DVec2, pts: &mut Vec<DVec2>| {
        let n = ((b - a).length() / h).round().max(1.0) as usize;
        for k in 0..n {
            pts.push(a.lerp(b, k as f64 / n as f64));
        }
    };
    segment(DVec2::new(-1.0, 0.0), DVec2::new(1.0, 0.0), &mut pts);
    segment(DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), &mut pts);
    segment(DVec2::new(1.0, 1.0), DVec2::new(0.5, 1.0), &mut pts);
    let n_arc = ((std::f64::consts::PI * 0.5) / h).round().max(2.0) as usize;
    for k in 0..n_arc {
        let t = std::f64::consts::PI * k as f64 / n_arc as f64;
        pts.push(DVec2::new(0.5 * t.cos(), 1.0 + 0.5 * t.sin()));
    }
    segment(DVec2::new(-0.5, 1.0), DVec2::new(-1.0, 1.0), &mut pts);
    segment(DVec2::new(-1.0, 1.0), DVec2::new(-1.0, 0.0), &mut pts);
    pts
}

/// Resamples a closed polyline to `n` points equally spaced in arc length, starting at point 0.
fn resample(loop_pts: &[DVec2], n: usize) -> Vec<DVec2> {
    let m = loop_pts.len();
    let mut cum = vec![0.0; m + 1];
    for i in 0..m {
        cum[i + 1] = cum[i] + (loop_pts[(i + 1) % m] - loop_pts[i]).length();
    }
    let total = cum[m];
    let mut out = Vec::with_capacity(n);
    let mut seg = 0;
    for k in 0..n {
        let s = total * k as f64 / n as f64;
        while cum[seg + 1] < s {
            seg += 1;
        }
        let t = (s - cum[seg]) / (cum[seg + 1] - cum[seg]).max(1e-300);
        out.push(loop_pts[seg].lerp(loop_pts[(seg + 1) % m], t));
    }
    out
}

/// The CAD-like part described in the module docs, with target edge length about `h`
/// (e.g. 0.05 gives some 10k vertices).
pub fn cad_part(h: f64) -> Mesh {
    let prof = profile(h);
    let np = prof.len();
    let half_len = 1.5;
    let nx = ((2.0 * half_len) / h).round().max(1.0) as usize;
    let mut positions: Vec<DVec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    // side: rings i = 0..=nx at x_i
    for i in 0..=nx {
        let x = -half_len + 2.0 * half_len * i as f64 / nx as f64;
        for p in &prof {
            positions.push(DVec3::new(x, p.x, p.y));
        }
    }
    let sid = |i: usize, j: usize| (i * np + (j % np)) as u32;
    for i in 0..nx {
        for j in 0..np {
            let (a, b, c, d) = (sid(i, j), sid(i + 1, j), sid(i + 1, j + 1), sid(i, j + 1));
            faces.push([a, d, c]);
            faces.push([a, c, b]);
        }
    }
    // caps: concentric scaled copies of the profile about an interior centre
    let centre = DVec2::new(0.0, 0.55);
    let rings = (0.55 / h).round().max(1.0) as usize;
    for (cap, x, outer_ring) in [(0usize, -half_len, 0usize), (1, half_len, nx)] {
        let mut outer: Vec<u32> = (0..np).map(|j| sid(outer_ring, j)).collect();
        let mut outer_pts: Vec<DVec2> = prof.clone();
        for k in (1..rings).rev() {
            let s = k as f64 / rings as f64;
            let scaled: Vec<DVec2> = prof.iter().map(|p| centre + (*p - centre) * s).collect();
            let n_in = ((np as f64 * s).round() as usize).max(3);
            let inner_pts = resample(&scaled, n_in);
            let base = positions.len() as u32;
            for p in &inner_pts {
                positions.push(DVec3::new(x, p.x, p.y));
            }
            let inner: Vec<u32> = (0..n_in as u32).map(|j| base + j).collect();
            zipper(&outer, &outer_pts, &inner, &inner_pts, cap == 1, &mut faces);
            outer = inner;
            outer_pts = inner_pts;
        }
        let c = positions.len() as u32;
        positions.push(DVec3::new(x, centre.x, centre.y));
        for j in 0..outer.len() {
            let (a, b) = (outer[j], outer[(j + 1) % outer.len()]);
            faces.push(if cap == 1 { [a, b, c] } else { [a, c, b] });
        }
    }
    build(positions, faces)
}

/// Triangulates the band between two counter-clockwise loops, `outer` around `inner`, advancing
/// on whichever loop gives the shorter diagonal. `ccw` keeps the loops' orientation (cap facing
/// +x); otherwise triangles are reversed.
fn zipper(
    outer: &[u32],
    op: &[DVec2],
    inner: &[u32],
    ip: &[DVec2],
    ccw: bool,
    faces: &mut Vec<[u32; 3]>,
) {
    let (no, ni) = (outer.len(), inner.len());
    let (mut i, mut j) = (0usize, 0usize);
    let mut push = |t: [u32; 3]| faces.push(if ccw { t } else { [t[0], t[2], t[1]] });
    while i < no || j < ni {
        let advance_outer = if i == no {
            false
        } else if j == ni {
            true
        } else {
            (op[(i + 1) % no] - ip[j % ni]).length() <= (op[i % no] - ip[(j + 1) % ni]).length()
        };
        if advance_outer {
            push([outer[i % no], outer[(i + 1) % no], inner[j % ni]]);
            i += 1;
        } else {
            push([outer[i % no], inner[(j + 1) % ni], inner[j % ni]]);
            j += 1;
        }
    }
}
