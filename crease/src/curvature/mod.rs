//! The paper's discrete curvatures of a triangle mesh (§3.4, eqs. 18–20).
//!
//! All quantities are *integrated* over a vertex neighbourhood (radians), not pointwise densities:
//! - `Θ_i`: total angle at `v_i`, the sum of the face angles at `v_i`;
//! - `k_G,i = 2π − Θ_i`: the angle defect (eq. 18); `Σ_i k_G,i = 2πχ` on a closed mesh
//!   (Banchoff's discrete Gauss–Bonnet);
//! - `Φ_i`: the total angle at `v_i` on the boundary of the convex hull of its star, `2π` when
//!   `v_i` is not a vertex of that hull (Banchoff–Kühnel; see [`mod@star_hull`]);
//! - `k⁺_i = 2π − Φ_i ≥ 0`, `k⁻_i = k⁺_i − k_G,i = Θ_i − Φ_i ≥ 0`,
//!   `|κ|_i = k⁺_i + k⁻_i = 2π − 2Φ_i + Θ_i` (eq. 20).
//!
//! Totals: `E18 = Σ k_G,i`, `E19 = Σ |k_G,i|` (the naive energy, eq. 19), `E20 = Σ |κ|_i` (eq. 20),
//! with `E20 ≥ 2π(4 − χ)` on a closed mesh, equality exactly for tight surfaces.
//!
//! Boundary, non-manifold and isolated vertices have no closed star: their `Φ`, `k⁺`, `k⁻` and
//! `|κ|` are NaN, `Θ` and `k_G` are still given, and they are **left out of every total**.
//!
//! Every combinatorial decision (is `v_i` a vertex of the hull of its star, which hull faces meet
//! it) is made with exact orientation predicates, so flat and near-flat stars are classified
//! correctly; only the angle sums are rounded. Neighbours at the same position as `v_i` have no
//! direction and are ignored by the hull.
//!
//! Files: [`mod@star_hull`] (the hull of one star and its angle Φ), `vertex` (all vertices of a
//! mesh and the totals, [`vertex_curvatures`]), [`CurvatureReport`] (a printable summary),
//! [`figures`] (the data of the paper's Fig. 7 and Fig. 8).

pub mod figures;
mod report;
pub mod star_hull;
mod vertex;

pub use report::{curvature_report, CurvatureReport};
pub use star_hull::{angle_between, hull_angle, hull_deficit, star_hull, HullScratch};
pub use vertex::{
    vertex_curvature, vertex_curvatures, CurvatureTotals, VertexCurvature, VertexCurvatures,
};
