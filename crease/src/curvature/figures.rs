//! The data of the paper's Fig. 7 and Fig. 8 plots (§3.4): |κ| at a cone tip against the cone
//! height, and k⁺, k⁻, |κ| at the centre of a patch that changes star type.
//!
//! **Fig. 7.** [`crate::shapes::cone_patch`]`(n, h)`: a regular `n`-gon of unit circumradius in
//! `z = 0` and the tip at height `h`. The tip's star is its own hull (for `h ≠ 0`), so
//! `|κ| = k⁺ = 2π − Θ = 2π − 2n·asin(sin(π/n)/√(1 + h²))`, which tends to the value for the circular
//! cone, `2π(1 − 1/√(h² + 1))`, as `n → ∞` (relative error about `(π/n)²(s + 1)/(6s²)`,
//! `s = √(1 + h²)`). Both are smooth and even in `h`, also at `h = 0`, where the star is flat.
//!
//! **Fig. 8.** The paper describes its patch only as "the center vertex starts out on the surface
//! of the convex hull of its star, but as the perturbation amplitude gets larger, ends up in the
//! interior". We use [`star_type_patch`]`(a)`: a centre vertex at the origin and a ring of 8
//! vertices at unit distance around the z axis, at angles `2πj/8`, all at height `−c` with
//! `c = `[`STAR_TYPE_DEPTH`]` = 0.5` (a convex cone pointing up), and the even-numbered ring vertices
//! raised by the amplitude `a`, to height `a − c`. Three regimes, with switches at exact amplitudes:
//! - `0 ≤ a < c(1 − 1/√2)`: all 8 rays are extreme, the star is its own hull: `k⁻ = 0`,
//!   `|κ| = k⁺ = 2π − Θ`;
//! - `c(1 − 1/√2) < a < c`: the odd rays fall inside the hull of the even ones (a spherical
//!   square): `k⁺ = 2π − Φ > 0` and `k⁻ = Θ − Φ > 0`;
//! - `a ≥ c`: the even rays reach or pass the horizontal plane through the centre, two of them
//!   are then opposite or above it, and the centre is inside its hull (a saddle): `k⁺ = 0`,
//!   `|κ| = k⁻ = Θ − 2π`. As `a → c⁻` the square's perimeter tends to `2π`, so `k⁺ → 0`
//!   continuously (like `(c − a)²`) and `|κ|` is continuous through the switch.

use super::vertex_curvatures;
use crate::mesh::Mesh;
use glam::DVec3;
use std::f64::consts::TAU;

/// Depth `c` of the Fig. 8 patch's ring below its centre (and the amplitude at which the centre
/// moves into its hull).
pub const STAR_TYPE_DEPTH: f64 = 0.5;

/// Number of ring vertices of the Fig. 8 patch.
pub const STAR_TYPE_RING: usize = 8;

/// `2π(1 − 1/√(h² + 1))`: the absolute curvature at the tip of a circular cone of height `h` over
/// a unit disc (radians, integrated).
pub fn cone_tip_exact(h: f64) -> f64 {
    TAU * (1.0 - 1.0 / (h * h + 1.0).sqrt())
}

/// Fig. 7: for each height `h`, `(h, computed |κ| at the tip of cone_patch(n, h), exact value for
/// the circular cone)`, in radians.
pub fn cone_tip_series(n: usize, heights: &[f64]) -> Vec<(f64, f64, f64)> {
    heights
        .iter()
        .map(|&h| {
            let c = vertex_curvatures(&crate::shapes::cone_patch(n, h));
            (h, c.k_abs[0], cone_tip_exact(h))
        })
        .collect()
}

/// The Fig. 8 patch for amplitude `a` (see the module docs): centre vertex 0 at the origin, ring
/// vertices `1 ..= 8`, faces `(0, j, j + 1)` counter-clockwise seen from above. The centre is the
/// only interior vertex.
pub fn star_type_patch(amplitude: f64) -> Mesh {
    let n = STAR_TYPE_RING;
    let mut p = vec![DVec3::ZERO];
    for j in 0..n {
        let t = TAU * j as f64 / n as f64;
        let lift = if j % 2 == 0 { amplitude } else { 0.0 };
        p.push(DVec3::new(t.cos(), t.sin(), lift - STAR_TYPE_DEPTH));
    }
    let faces = (0..n)
        .map(|j| [0, 1 + j as u32, 1 + ((j + 1) % n) as u32])
        .collect();
    Mesh::new(p, faces).expect("finite positions, indices in range")
}

/// Fig. 8: for each amplitude `a`, `(a, k⁺, k⁻, |κ|)` at the centre of [`star_type_patch`]`(a)`,
/// in radians.
pub fn star_type_series(amplitudes: &[f64]) -> Vec<(f64, f64, f64, f64)> {
    amplitudes
        .iter()
        .map(|&a| {
            let c = vertex_curvatures(&star_type_patch(a));
            (a, c.k_plus[0], c.k_minus[0], c.k_abs[0])
        })
        .collect()
}
