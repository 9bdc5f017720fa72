//! Gradient of the regularised total absolute curvature (paper eq. 12–13), and of the length
//! (the curve-shortening comparison model).
//!
//! [`energy_gradient`] differentiates `E_ε = Σ_j √(θ_j² + ε)` through the signed turning angles
//! `θ_j = arg(e_j) − arg(e_{j−1})` (see [`super::turning`]): the angle of an edge `e = b − a` has
//! `∂arg/∂b = e⊥/|e|²`, `∂arg/∂a = −e⊥/|e|²` with `e⊥ = (−e_y, e_x)`, so
//!
//! ```text
//! ∂θ_j/∂v_{j+1} = e_j⊥/|e_j|²,   ∂θ_j/∂v_{j−1} = e_{j−1}⊥/|e_{j−1}|²,
//! ∂θ_j/∂v_j = −(∂θ_j/∂v_{j+1} + ∂θ_j/∂v_{j−1}),
//! ∂E_ε/∂v_i = Σ_{j=i−1}^{i+1} w_j ∂θ_j/∂v_i,   w_j = θ_j/√(θ_j² + ε).
//! ```
//!
//! With `ε = 0` (eq. 11) `w_j = sign(θ_j)` (0 at `θ_j = 0`, a subgradient). On a convex polygon
//! all `w_j = 1` and the sum telescopes to 0: convex polygons are stationary.
//!
//! [`energy_gradient_eq13`] is the paper's eq. 13 written out literally, through
//! `ξ_j = cos θ_j` and `∂ξ_j/∂x_i`; it agrees with [`energy_gradient`] (a test checks both
//! against finite differences) and is kept as the reference.
//!
//! Units: `∂E/∂v` is in 1/length (E is dimensionless).

use glam::DVec2;

#[inline]
fn perp_over_len2(e: DVec2) -> DVec2 {
    DVec2::new(-e.y, e.x) / e.length_squared()
}

/// Weight `w = dΨ/dθ` of a turning angle: `θ/√(θ² + ε)`, or `sign(θ)` when `ε = 0`.
#[inline]
pub(crate) fn turning_weight(theta: f64, epsilon: f64) -> f64 {
    if epsilon > 0.0 {
        theta / (theta * theta + epsilon).sqrt()
    } else if theta > 0.0 {
        1.0
    } else if theta < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `∂E_ε/∂v_i` of one closed polygon into `out` (resized to the polygon's length), from the
/// signed turning angles. Returns the polygon's energy `Σ √(θ_i² + ε)`.
pub fn energy_gradient(poly: &[DVec2], epsilon: f64, out: &mut Vec<DVec2>) -> f64 {
    let n = poly.len();
    out.clear();
    out.resize(n, DVec2::ZERO);
    let mut energy = 0.0;
    // Edge j runs from v_j to v_{j+1}.
    let mut e_prev = poly[0] - poly[n - 1];
    let mut g_prev = perp_over_len2(e_prev);
    for j in 0..n {
        let jn = if j + 1 == n { 0 } else { j + 1 };
        let e = poly[jn] - poly[j];
        let g = perp_over_len2(e);
        let theta = e_prev.perp_dot(e).atan2(e_prev.dot(e));
        energy += (theta * theta + epsilon).sqrt();
        let w = turning_weight(theta, epsilon);
        if w != 0.0 {
            let jp = if j == 0 { n - 1 } else { j - 1 };
            out[jn] += w * g;
            out[jp] += w * g_prev;
            out[j] -= w * (g + g_prev);
        }
        e_prev = e;
        g_prev = g;
    }
    energy
}

/// `∂E_ε/∂v_i` of one closed polygon by the paper's eq. 13 (through `ξ = cos θ`), as a reference
/// for [`energy_gradient`]. Singular where `θ_j = 0` and `ε = 0` (the term is then taken as 0).
pub fn energy_gradient_eq13(poly: &[DVec2], epsilon: f64) -> Vec<DVec2> {
    let n = poly.len();
    let v = |k: isize| poly[k.rem_euclid(n as isize) as usize];
    let e = |k: isize| v(k + 1) - v(k);
    let xi = |k: isize| (e(k - 1).dot(e(k)) / (e(k - 1).length() * e(k).length())).clamp(-1.0, 1.0);
    // d/dξ of √(acos(ξ)² + ε) = acos/√(acos² + ε) · (−1/√(1 − ξ²)).
    let coef = |k: isize| {
        let x = xi(k);
        let th = x.acos();
        let s = (1.0 - x * x).sqrt();
        let th_over_s = if s > 1e-12 { th / s } else { 1.0 };
        let root = (th * th + epsilon).sqrt();
        if root > 0.0 {
            -th_over_s / root
        } else {
            0.0
        }
    };
    (0..n as isize)
        .map(|i| {
            let (l2, l1, l0, l_1) = (
                e(i - 2).length(),
                e(i - 1).length(),
                e(i).length(),
                e(i + 1).length(),
            );
            let (xm, x0, xp) = (xi(i - 1), xi(i), xi(i + 1));
            let d_prev = (v(i - 1) - v(i - 2) - xm * (l2 / l1) * (v(i) - v(i - 1))) / (l2 * l1);
            let d_cur = (v(i + 1) - 2.0 * v(i) + v(i - 1)
                - x0 * ((l0 / l1) * (v(i) - v(i - 1)) + (l1 / l0) * (v(i) - v(i + 1))))
                / (l1 * l0);
            let d_next = (v(i + 1) - v(i + 2) - xp * (l_1 / l0) * (v(i) - v(i + 1))) / (l0 * l_1);
            coef(i - 1) * d_prev + coef(i) * d_cur + coef(i + 1) * d_next
        })
        .collect()
}

/// `∂(perimeter)/∂v_i = ê_{i−1} − ê_i` of one closed polygon into `out`; returns the perimeter.
pub fn length_gradient(poly: &[DVec2], out: &mut Vec<DVec2>) -> f64 {
    let n = poly.len();
    out.clear();
    out.resize(n, DVec2::ZERO);
    let mut total = 0.0;
    for j in 0..n {
        let jn = (j + 1) % n;
        let e = poly[jn] - poly[j];
        let l = e.length();
        total += l;
        let u = e / l;
        out[jn] += u;
        out[j] -= u;
    }
    total
}
