//! Keeping polygon vertices evenly spaced: tangential redistribution, and subdivision of long
//! edges.
//!
//! **Tangential redistribution.** Each vertex slides along its chord direction
//! `τ_i = (v_{i+1} − v_{i−1})/|v_{i+1} − v_{i−1}|` towards the arc-length midpoint of its two
//! edges, by `Δ_i = μ f(θ_i) (|e_i| − |e_{i−1}|)/2`, with relaxation rate `μ ∈ [0, 1]` and the
//! flatness `f(θ) = max(0, cos 2θ)`. A tangential slide of a vertex with turning `θ` changes the
//! shape by `O(Δ θ)` only, so flat vertices (the bulk) redistribute freely while corners
//! (`|θ| ≥ π/4`) are never moved and stay sharp. All vertices are updated from the same old
//! positions (Jacobi), which keeps the update independent of the vertex order.
//!
//! **Subdivision.** [`subdivide`] splits every edge longer than `max_edge` into equal parts and
//! keeps every input vertex (so corners of the input stay vertices).

use super::error::CurveError;
use super::shape::Shape;
use glam::DVec2;

/// One Jacobi pass of tangential redistribution of one closed polygon, in place.
/// `rate` is μ (0: nothing, 1: full step to the midpoint for flat vertices).
pub(crate) fn redistribute_polygon(poly: &mut [DVec2], rate: f64, scratch: &mut Vec<DVec2>) {
    let n = poly.len();
    if n < 3 || rate <= 0.0 {
        return;
    }
    scratch.clear();
    scratch.extend_from_slice(poly);
    let old = &scratch[..];
    for i in 0..n {
        let ip = if i == 0 { n - 1 } else { i - 1 };
        let inx = if i + 1 == n { 0 } else { i + 1 };
        let a = old[i] - old[ip];
        let b = old[inx] - old[i];
        let la = a.length();
        let lb = b.length();
        let chord = old[inx] - old[ip];
        let lc = chord.length();
        if lc <= 0.0 || la <= 0.0 || lb <= 0.0 {
            continue;
        }
        let cos_t = a.dot(b) / (la * lb);
        // cos 2θ = 2cos²θ − 1
        let flat = (2.0 * cos_t * cos_t - 1.0).max(0.0);
        if cos_t <= 0.0 || flat == 0.0 {
            continue;
        }
        let shift = rate * flat * 0.5 * (lb - la);
        poly[i] = old[i] + (shift / lc) * chord;
    }
}

/// One pass of tangential redistribution over every polygon of a shape (see the module doc).
pub fn redistribute_tangentially(shape: &mut Shape, rate: f64) {
    let mut scratch = Vec::new();
    for p in &mut shape.polygons {
        redistribute_polygon(p, rate, &mut scratch);
    }
}

/// The parts [`subdivide`] splits the edge `a b` into: `⌈|e|/max_edge⌉`, at least 1.
fn pieces(a: DVec2, b: DVec2, max_edge: f64) -> usize {
    ((a.distance(b) / max_edge).ceil() as usize).max(1)
}

/// Most vertices [`subdivide_checked`] makes.
pub const MAX_SUBDIVIDED_VERTICES: usize = 1 << 24;

/// [`subdivide`], refusing a `max_edge` that would make more than `MAX_SUBDIVIDED_VERTICES` (2²⁴)
/// vertices (a spacing far below the shape's size asked for more memory than there is and
/// aborted the process) or that is not a positive finite length.
///
/// # Errors
/// [`CurveError::InvalidOption`] naming the spacing and the count it would make.
pub fn subdivide_checked(shape: &Shape, max_edge: f64) -> Result<Shape, CurveError> {
    if !(max_edge > 0.0 && max_edge.is_finite()) {
        return Err(CurveError::InvalidOption(format!(
            "spacing must be a positive finite length, got {max_edge}"
        )));
    }
    let count: f64 = shape
        .polygons
        .iter()
        .flat_map(|p| (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()])))
        .map(|(a, b)| pieces(a, b, max_edge) as f64)
        .sum();
    if count.is_nan() || count > MAX_SUBDIVIDED_VERTICES as f64 {
        return Err(CurveError::InvalidOption(format!(
            "a spacing of {max_edge} makes {count:.3e} vertices, more than \
             {MAX_SUBDIVIDED_VERTICES}; give a larger spacing"
        )));
    }
    Ok(subdivide(shape, max_edge))
}

/// Splits every edge longer than `max_edge` into `⌈|e|/max_edge⌉` equal parts, keeping every
/// input vertex. Returns the shape unchanged when `max_edge` is not positive.
pub fn subdivide(shape: &Shape, max_edge: f64) -> Shape {
    if max_edge.is_nan() || max_edge <= 0.0 {
        return shape.clone();
    }
    let polygons = shape
        .polygons
        .iter()
        .map(|p| {
            let n = p.len();
            let mut out = Vec::with_capacity(n);
            for i in 0..n {
                let (a, b) = (p[i], p[(i + 1) % n]);
                let k = pieces(a, b, max_edge);
                for s in 0..k {
                    out.push(a.lerp(b, s as f64 / k as f64));
                }
            }
            out
        })
        .collect();
    Shape::from_oriented(polygons)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn redistribution_evens_a_straight_run_and_keeps_corners() {
        // Square with unevenly spaced vertices on its bottom edge.
        let mut p = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.1, 0.0),
            DVec2::new(0.2, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let mut s = Vec::new();
        for _ in 0..200 {
            redistribute_polygon(&mut p, 0.5, &mut s);
        }
        for (k, q) in [
            (0, (0.0, 0.0)),
            (3, (1.0, 0.0)),
            (4, (1.0, 1.0)),
            (5, (0.0, 1.0)),
        ] {
            assert_eq!(p[k], DVec2::new(q.0, q.1));
        }
        assert!((p[1].x - 1.0 / 3.0).abs() < 1e-6 && p[1].y == 0.0);
        assert!((p[2].x - 2.0 / 3.0).abs() < 1e-6);
    }
}
