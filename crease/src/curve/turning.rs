//! Turning angles and the discrete total absolute curvature of closed polygons (paper eq. 11–12).
//!
//! The turning angle at vertex `i` is the signed angle from `e_{i−1} = v_i − v_{i−1}` to
//! `e_i = v_{i+1} − v_i`, `θ_i = atan2(e_{i−1} × e_i, e_{i−1} · e_i) ∈ (−π, π]`: positive where a
//! counter-clockwise boundary turns left (convex vertex), negative at a reflex vertex. Its
//! absolute value is the paper's `cos⁻¹(ξ_i)`, `ξ_i = e_{i−1}·e_i / (|e_{i−1}||e_i|)`; `atan2` is used
//! because it stays accurate near `θ = 0` and `θ = π`, where `acos` loses half the digits.
//!
//! - Eq. 11: `E = Σ_i |θ_i|`. Since `Σ_i θ_i = ±2π` for a simple closed polygon, `E ≥ 2π`, with
//!   equality exactly when every turn has the same sign, i.e. the polygon is convex.
//! - Eq. 12: `E_ε = Σ_i √(θ_i² + ε)`, ε in radians², smooth at `θ = 0`.
//!
//! Both are dimensionless and invariant under translation, rotation and scaling. For a shape
//! with several polygons the energies add up.

use super::shape::Shape;
use glam::DVec2;

/// Signed turning angle at `cur` from edge `cur − prev` to edge `next − cur`, in radians.
#[inline]
pub fn turning_angle(prev: DVec2, cur: DVec2, next: DVec2) -> f64 {
    let a = cur - prev;
    let b = next - cur;
    a.perp_dot(b).atan2(a.dot(b))
}

/// Turning angles of one closed polygon, `θ_i` at vertex `i`.
pub fn turning_angles(poly: &[DVec2]) -> Vec<f64> {
    let n = poly.len();
    (0..n)
        .map(|i| turning_angle(poly[(i + n - 1) % n], poly[i], poly[(i + 1) % n]))
        .collect()
}

/// Eq. 11: `Σ |θ_i|` over every vertex of every polygon of the shape.
pub fn energy_eq11(shape: &Shape) -> f64 {
    shape
        .polygons
        .iter()
        .map(|p| turning_angles(p).iter().map(|t| t.abs()).sum::<f64>())
        .sum()
}

/// Eq. 12: `Σ √(θ_i² + ε)` (ε in radians²; `ε = 0` gives eq. 11).
pub fn energy_eq12(shape: &Shape, epsilon: f64) -> f64 {
    shape
        .polygons
        .iter()
        .map(|p| {
            turning_angles(p)
                .iter()
                .map(|t| (t * t + epsilon).sqrt())
                .sum::<f64>()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_turns_quarter_left() {
        let sq = [
            DVec2::new(0., 0.),
            DVec2::new(1., 0.),
            DVec2::new(1., 1.),
            DVec2::new(0., 1.),
        ];
        for t in turning_angles(&sq) {
            assert!((t - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        }
    }
}
