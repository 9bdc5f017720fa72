//! The z-buffer triangle rasteriser: projected triangles → one fragment (nearest face and its
//! barycentric coordinates) per sample.
//!
//! Sample `(i, j)` sits at the pixel centre `(i + ½, j + ½)`. A sample is covered by a triangle
//! when its three edge functions `e(a, b, p) = (b − a) × (p − a)` have the triangle's sign or are
//! zero. Each edge is evaluated with its endpoints in a canonical order (lexicographic in
//! `(x, y)`) and negated as needed, so that the two triangles sharing an edge get exactly opposite
//! values: a closed mesh leaves no pinholes. Depth is interpolated linearly in screen space
//! (exact for an orthographic camera); a fragment replaces the stored one only when it is strictly
//! nearer, so among equal depths the lowest face index wins.
//!
//! Work is split into bands of [`BAND_ROWS`] rows; each band draws the faces overlapping it in
//! face order, so the result is the same for any number of threads.

use rayon::prelude::*;

/// Rows per band of parallel work.
pub const BAND_ROWS: usize = 16;

/// Face index of samples covered by no face.
pub const NO_FACE: u32 = u32::MAX;

/// What the z-buffer keeps per sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fragment {
    /// Depth of the nearest face (larger = nearer); `−∞` where empty.
    pub depth: f32,
    /// Index of the nearest face, [`NO_FACE`] where empty.
    pub face: u32,
    /// Barycentric weights of the face's second and third corners (the first is
    /// `1 − bary[0] − bary[1]`).
    pub bary: [f32; 2],
}

impl Fragment {
    /// The empty fragment.
    pub const EMPTY: Fragment = Fragment {
        depth: f32::NEG_INFINITY,
        face: NO_FACE,
        bary: [0.0; 2],
    };
}

/// The z-buffer: `width × height` fragments, row by row from the top.
#[derive(Debug, Clone)]
pub struct FragmentBuffer {
    /// Width in samples.
    pub width: usize,
    /// Height in samples.
    pub height: usize,
    /// Fragments, row-major.
    pub fragments: Vec<Fragment>,
}

#[inline]
fn edge(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// The directed edge `a → b` with its endpoints in canonical order: `(first, second, factor)` such
/// that `factor · e(first, second, p)` is the edge function of `a → b`.
#[inline]
fn canonical(a: [f64; 2], b: [f64; 2]) -> ([f64; 2], [f64; 2], f64) {
    if (a[0], a[1]) <= (b[0], b[1]) {
        (a, b, 1.0)
    } else {
        (b, a, -1.0)
    }
}

/// Screen-space set-up of one face.
struct Setup {
    rows: [usize; 2],
    cols: [usize; 2],
}

fn setup(s: [[f64; 3]; 3], width: usize, height: usize) -> Option<Setup> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in &s {
        if !(p[0].is_finite() && p[1].is_finite() && p[2].is_finite()) {
            return None;
        }
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let area = edge([s[0][0], s[0][1]], [s[1][0], s[1][1]], [s[2][0], s[2][1]]);
    if area == 0.0 {
        return None;
    }
    // Samples at k + ½ inside [lo, hi]: k from ceil(lo − ½) to floor(hi − ½).
    let range = |lo: f64, hi: f64, n: usize| -> Option<[usize; 2]> {
        let a = (lo - 0.5).ceil().max(0.0);
        let b = (hi - 0.5).floor().min(n as f64 - 1.0);
        (a <= b).then_some([a as usize, b as usize])
    };
    Some(Setup {
        rows: range(lo[1], hi[1], height)?,
        cols: range(lo[0], hi[0], width)?,
    })
}

/// Rasterises `faces` with corner positions `screen[v] = [x, y, depth]` into a `width × height`
/// z-buffer.
pub fn rasterise(
    screen: &[[f64; 3]],
    faces: &[[u32; 3]],
    width: usize,
    height: usize,
) -> FragmentBuffer {
    let mut fragments = vec![Fragment::EMPTY; width * height];
    if width == 0 || height == 0 {
        return FragmentBuffer {
            width,
            height,
            fragments,
        };
    }
    let corners = |f: &[u32; 3]| f.map(|v| screen[v as usize]);
    let setups: Vec<Option<Setup>> = faces
        .par_iter()
        .map(|f| setup(corners(f), width, height))
        .collect();
    let nbands = height.div_ceil(BAND_ROWS);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); nbands];
    for (f, s) in setups.iter().enumerate() {
        if let Some(s) = s {
            for bin in &mut bins[s.rows[0] / BAND_ROWS..=s.rows[1] / BAND_ROWS] {
                bin.push(f as u32);
            }
        }
    }
    fragments
        .par_chunks_mut(BAND_ROWS * width)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(band, (out, bin))| {
            let row0 = band * BAND_ROWS;
            let row1 = row0 + out.len() / width; // exclusive
            for &f in bin {
                let fi = f as usize;
                let s = setups[fi].as_ref().expect("binned faces have a set-up");
                let c = corners(&faces[fi]);
                draw(out, width, row0, row1, s, c, f);
            }
        });
    FragmentBuffer {
        width,
        height,
        fragments,
    }
}

fn draw(
    out: &mut [Fragment],
    width: usize,
    row0: usize,
    row1: usize,
    s: &Setup,
    c: [[f64; 3]; 3],
    face: u32,
) {
    let p = c.map(|q| [q[0], q[1]]);
    let area = edge(p[0], p[1], p[2]);
    let sign = area.signum();
    let inv = 1.0 / area;
    // Edge k is opposite corner k; its factor includes the face's orientation so that inside
    // means "non-negative".
    let edges = [(1, 2), (2, 0), (0, 1)].map(|(a, b)| {
        let (u, v, f) = canonical(p[a], p[b]);
        (u, v, f * sign)
    });
    for j in s.rows[0].max(row0)..=s.rows[1].min(row1 - 1) {
        let y = j as f64 + 0.5;
        // The row's span from the edges' crossings, widened by one sample on each side against
        // rounding; inside it every sample is tested exactly.
        let (mut x0, mut x1) = (s.cols[0] as f64, s.cols[1] as f64);
        for &(u, v, f) in &edges {
            // f · e(u, v, (x, y)) = k − d · x.
            let d = f * (v[1] - u[1]);
            let k = f * ((v[0] - u[0]) * (y - u[1]) + (v[1] - u[1]) * u[0]);
            if d > 0.0 {
                x1 = x1.min((k / d - 0.5).floor() + 1.0);
            } else if d < 0.0 {
                x0 = x0.max((k / d - 0.5).ceil() - 1.0);
            } else if k < 0.0 {
                x1 = -1.0;
            }
        }
        if x1 < x0 {
            continue;
        }
        let (i0, i1) = (
            x0.max(s.cols[0] as f64) as usize,
            x1.min(s.cols[1] as f64) as usize,
        );
        let row = &mut out[(j - row0) * width..(j - row0 + 1) * width];
        for (i, frag) in row.iter_mut().enumerate().take(i1 + 1).skip(i0) {
            let q = [i as f64 + 0.5, y];
            let w = edges.map(|(u, v, f)| f * edge(u, v, q));
            if w[0] < 0.0 || w[1] < 0.0 || w[2] < 0.0 {
                continue;
            }
            // w carries the orientation's sign; |area| · sign = area.
            let (b1, b2) = (w[1] * sign * inv, w[2] * sign * inv);
            let b0 = 1.0 - b1 - b2;
            let z = (b0 * c[0][2] + b1 * c[1][2] + b2 * c[2][2]) as f32;
            if z > frag.depth {
                *frag = Fragment {
                    depth: z,
                    face,
                    bary: [b1 as f32, b2 as f32],
                };
            }
        }
    }
}
