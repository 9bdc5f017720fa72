//! Planar shapes: the curve models of the paper's §3.3 (total absolute curvature of the boundary
//! of a planar set), in the two representations the paper uses.
//!
//! - **Polygon model** ([`polygon_flow`]): closed polygons evolved vertex by vertex by gradient
//!   descent of the discrete total absolute curvature `E = Σ|θ_i|` (eq. 11) or its regularised
//!   form `Σ √(θ_i² + ε)` (eq. 12), optionally with the fidelity `λ |Σ Δ Ω|` (area of the
//!   symmetric difference with the input shape Ω).
//! - **Level-set model** ([`level_set_flow`]): `Σ = {φ > 0}` on a uniform grid, the descent PDE
//!   printed in the paper for `∫ Ψ_ε(κ)|∇H(φ)| + λ(H(φ) − 1_Ω)²`, with periodic reinitialisation
//!   and the zero contour extracted by marching squares.
//!
//! Conventions shared by every file here:
//! - A [`Shape`] is a set of disjoint simple closed polygons; outer boundaries run
//!   counter-clockwise and holes clockwise, so the shape is always on the left of the direction of
//!   travel and the "outer normal" of a vertex points to the right.
//! - Every user-facing time, step and weight is relative to a length unit `h` (the mean edge
//!   length of the input polygon, or the grid spacing of the level set), so results do not depend
//!   on the shape's units: see [`polygon_flow`] and [`level_set_flow`].
//! - Library functions never print; they return a [`CurveReport`].

mod error;
mod fidelity;
mod gradient;
mod grid;
#[cfg(feature = "curve-io")]
pub mod io;
mod levelset;
mod marching;
mod noise;
mod polygon_flow;
mod redistribute;
mod reinit;
mod report;
mod shape;
pub mod shapes;
mod turning;

pub use error::CurveError;
pub use fidelity::{fidelity_sign, symmetric_difference_area};
pub use gradient::{energy_gradient, energy_gradient_eq13, length_gradient};
pub use grid::{Grid, Mask};
pub use levelset::{
    level_set_flow, level_set_flow_with_progress, level_set_from_mask, level_set_from_shape,
    level_set_from_shape_with_progress, smoothed_delta, smoothed_heaviside, LevelSetOptions,
    LevelSetResult, DEFAULT_LEVEL_SET_TIME, DISCREPANCY_CHECK_EVERY, DISCREPANCY_MAX_TIME,
    PLATEAU_FRACTION, PLATEAU_MIN_TIME,
};
pub use marching::marching_squares;
pub use noise::{
    estimate_contour_noise, estimate_mask_noise, rms_displacement, rms_over_contour, NoiseEstimate,
    MIN_NOISE_SAMPLES, NOISE_CALIBRATION, NOISE_WINDOW,
};
pub use polygon_flow::{
    polygon_flow, polygon_flow_with_progress, PolygonFlowOptions, Regulariser, DEFAULT_TIME,
};
pub use redistribute::{redistribute_tangentially, subdivide, subdivide_checked};
pub use reinit::{reinitialise, signed_distance_to_shape};
pub use report::{CurveReport, StepRecord, StopReason};
pub use shape::Shape;
pub use turning::{energy_eq11, energy_eq12, turning_angle, turning_angles};
