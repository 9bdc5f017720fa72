//! The fidelity term `ψ(Σ, Ω) = |Σ Δ Ω|`, the area of the symmetric difference between the
//! evolving shape Σ and the input shape Ω (paper §3.3, first choice), and its first variation.
//!
//! **Value.** [`symmetric_difference_area`] computes `Σ Δ Ω` with the `i_overlay` boolean engine
//! (exclusive-or, even-odd fill) and sums the areas of the resulting polygons (outer contour minus
//! holes).
//!
//! **First variation.** Move the boundary of Σ by a normal displacement `δ(s)` (positive along
//! the outer normal). Where the boundary point lies outside Ω, Σ gains the strip `δ ds`, which is
//! outside Ω, so `|Σ \ Ω|` grows by `δ ds`; where it lies inside Ω, Σ gains area inside Ω and
//! `|Ω \ Σ|` shrinks by `δ ds`. Hence
//!
//! ```text
//! dψ = ∫_{∂Σ} s(x) δ(x) ds,   s(x) = +1 outside Ω, −1 inside Ω,
//! ```
//!
//! so the L²(ds) gradient of `λψ` is the normal velocity `λ s(x)`, and descent moves every point
//! with normal velocity `−λ s(x)`: inward outside Ω, outward inside, so Σ is drawn back to ∂Ω.
//! For a polygon vertex with length element `L_i` this is `∂(λψ)/∂v_i ≈ λ s_i L_i n_i`, and the
//! flow's `−(1/L_i)(∂/∂v_i · n_i) n_i` gives `−λ s_i n_i`. [`fidelity_sign`] gives `s_i` averaged
//! over the vertex's dual cell (the vertex with weight ½ and the two adjacent edge midpoints with
//! ¼ each), which smooths the switch where an edge crosses ∂Ω.
//!
//! Units: ψ is an area; `λ` has units of 1/length² so that `λψ` is dimensionless like E.

use super::shape::Shape;
use glam::DVec2;
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;

fn contour_area(c: &[[f64; 2]]) -> f64 {
    let n = c.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (c[i], c[(i + 1) % n]);
        a += p[0] * q[1] - p[1] * q[0];
    }
    0.5 * a
}

fn to_contours(s: &Shape) -> Vec<Vec<[f64; 2]>> {
    s.polygons
        .iter()
        .map(|p| p.iter().map(|v| [v.x, v.y]).collect())
        .collect()
}

/// Area of the symmetric difference `a Δ b` (computed with `i_overlay`).
pub fn symmetric_difference_area(a: &Shape, b: &Shape) -> f64 {
    let (ca, cb) = (to_contours(a), to_contours(b));
    let result = ca.overlay(&cb, OverlayRule::Xor, FillRule::EvenOdd);
    result
        .iter()
        .map(|shape| {
            shape
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let ar = contour_area(c).abs();
                    if k == 0 {
                        ar
                    } else {
                        -ar
                    }
                })
                .sum::<f64>()
        })
        .sum()
}

/// Fast even-odd point location in a fixed shape: edges bucketed into horizontal bands.
pub(crate) struct InsideTest {
    y0: f64,
    band: f64,
    bands: Vec<Vec<(DVec2, DVec2)>>,
}

impl InsideTest {
    pub(crate) fn new(shape: &Shape) -> InsideTest {
        let (lo, hi) = shape.bounding_box();
        let n = shape.vertex_count().max(1);
        let nb = ((n as f64).sqrt().ceil() as usize).clamp(1, 4096);
        let band = ((hi.y - lo.y) / nb as f64).max(1e-300);
        let mut bands = vec![Vec::new(); nb];
        for (a, b) in shape.edges() {
            if a.y == b.y {
                continue;
            }
            let k0 = (((a.y.min(b.y) - lo.y) / band).floor().max(0.0) as usize).min(nb - 1);
            let k1 = (((a.y.max(b.y) - lo.y) / band).floor().max(0.0) as usize).min(nb - 1);
            for bk in &mut bands[k0..=k1] {
                bk.push((a, b));
            }
        }
        InsideTest {
            y0: lo.y,
            band,
            bands,
        }
    }

    pub(crate) fn contains(&self, q: DVec2) -> bool {
        let k = (q.y - self.y0) / self.band;
        if k.is_nan() || k < 0.0 || k >= self.bands.len() as f64 + 1e-9 {
            return false;
        }
        let k = (k.floor() as usize).min(self.bands.len() - 1);
        let mut inside = false;
        for &(a, b) in &self.bands[k] {
            if (a.y > q.y) != (b.y > q.y) {
                let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if q.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// +1 outside, −1 inside.
    pub(crate) fn sign(&self, q: DVec2) -> f64 {
        if self.contains(q) {
            -1.0
        } else {
            1.0
        }
    }
}

/// Per-vertex sign `s_i` of the fidelity's first variation (see the module doc) for every vertex
/// of `sigma` against the reference shape `omega`: in `[−1, 1]`, +1 outside Ω, −1 inside.
pub fn fidelity_sign(sigma: &Shape, omega: &Shape) -> Vec<Vec<f64>> {
    let t = InsideTest::new(omega);
    sigma
        .polygons
        .iter()
        .map(|p| {
            let mut out = Vec::new();
            polygon_fidelity_sign(&t, p, &mut out);
            out
        })
        .collect()
}

pub(crate) fn polygon_fidelity_sign(t: &InsideTest, p: &[DVec2], out: &mut Vec<f64>) {
    let n = p.len();
    out.clear();
    let mid: Vec<f64> = (0..n)
        .map(|i| t.sign(0.5 * (p[i] + p[(i + 1) % n])))
        .collect();
    for i in 0..n {
        let ip = if i == 0 { n - 1 } else { i - 1 };
        out.push(0.5 * t.sign(p[i]) + 0.25 * (mid[i] + mid[ip]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x0, y0),
            DVec2::new(x0 + s, y0),
            DVec2::new(x0 + s, y0 + s),
            DVec2::new(x0, y0 + s),
        ]
    }

    #[test]
    fn xor_area_of_shifted_squares() {
        let a = Shape::new(vec![square(0.0, 0.0, 2.0)]).unwrap();
        let b = Shape::new(vec![square(1.0, 1.0, 2.0)]).unwrap();
        // Each has area 4, overlap 1: symmetric difference 6.
        assert!((symmetric_difference_area(&a, &b) - 6.0).abs() < 1e-6);
        assert!(symmetric_difference_area(&a, &a).abs() < 1e-9);
        let t = InsideTest::new(&a);
        assert!(t.contains(DVec2::new(1.0, 1.0)) && !t.contains(DVec2::new(3.0, 1.0)));
    }
}
