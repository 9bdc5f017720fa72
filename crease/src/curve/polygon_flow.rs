//! The polygon model of the paper's §3.3: gradient descent of the regularised total absolute
//! curvature (eq. 12) of closed polygons, with an optional fidelity `λ |Σ Δ Ω|`.
//!
//! **Flow.** Every vertex moves along its outer normal `n_i` (from the two neighbours: the unit
//! vector `(t_y, −t_x)` with `t = v_{i+1} − v_{i−1}`, which points out of the shape for outer
//! boundaries and holes alike since the shape is on the left):
//!
//! ```text
//! dv_i/dt = −(1/L_i) (∇_i E · n_i) n_i − λ s_i n_i,    L_i = (|e_{i−1}| + |e_i|)/2,
//! ```
//!
//! with `∇_i E` from eq. 13 ([`super::energy_gradient`]) and `s_i` the fidelity sign (+1 outside
//! Ω, −1 inside: [`super::fidelity`]). The paper prints the flow without the minus sign; descent
//! needs it. Steps are forward Euler, each followed by one pass of tangential redistribution
//! ([`super::redistribute_tangentially`]) that keeps vertices evenly spaced without moving corners.
//!
//! **Units (scale invariance).** θ is dimensionless, `∇E` scales like 1/length and the velocity
//! like 1/length²; a dilation by `s` maps a solution `v(t)` to `s v(t/s³)`. So every time here is
//! in units of `h³`, with `h` the mean edge length of the input: a user time `T` runs the flow to
//! physical time `T h³`, and a vertex next to a corner moves by about `T h`. The fidelity weight is
//! `λ_physical = λ / h²` (λ dimensionless), so its normal speed is `λ/h²` and a user time `T`
//! moves a vertex by `λ T h`. With [`Regulariser::Length`] (curve shortening, the comparison
//! model) the velocity is the curvature, 1/length, and times are in units of `h²`.
//!
//! **Step.** Forward Euler with the default step `Δt = 5·10⁻⁴ (h_min/h)³` (`0.2 (h_min/h)²` for
//! the length), recomputed every step from the current shortest edge. Linearised about a straight
//! run, eq. 12 is a fourth-order operator with coefficient `1/√ε` in scaled time, so this step is
//! linearly stable for `ε ≳ 1.6·10⁻⁵`; for smaller ε (and eq. 11) the weights `w = θ/√(θ² + ε)`
//! saturate at ±1, so nearly flat vertices can only chatter, by at most about `4 Δt h` per step
//! (`0.002 h`), as in explicit total-variation flows. Larger ε is no cure: eq. 12 is convex in θ,
//! so it rewards spreading a corner's turning over many vertices (by up to `√ε` per vertex) and,
//! at `ε = 10⁻⁴`, visibly rounds corners by time 3; the default `ε = 10⁻⁶` keeps them.

use super::error::CurveError;
use super::fidelity::{polygon_fidelity_sign, symmetric_difference_area, InsideTest};
use super::gradient::{energy_gradient, length_gradient};
use super::redistribute::redistribute_polygon;
use super::report::{CurveReport, StepRecord, StopReason};
use super::shape::Shape;
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The regularisation energy the polygon flow descends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Regulariser {
    /// Total absolute curvature, eq. 12 (eq. 11 when ε = 0): the paper's model, keeps corners.
    #[default]
    TotalAbsoluteCurvature,
    /// Length `∫ds` (curve-shortening flow): the comparison model, rounds corners and shrinks.
    Length,
}

/// Options of [`polygon_flow`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolygonFlowOptions {
    /// Regularisation ε of eq. 12, in radians². Default `1e-6`; 0 gives eq. 11.
    pub epsilon: f64,
    /// Fidelity weight λ (dimensionless; `λ/h²` physically). Default 0 (strength set by `time`).
    pub lambda: f64,
    /// Stopping time in units of `h³` (`h²` for the length). Default `None`: 2 when λ = 0,
    /// otherwise run until stationary.
    pub time: Option<f64>,
    /// Time step in the same units. Default `None`: automatic (see the module doc).
    pub dt: Option<f64>,
    /// Step limit. Default 1 000 000.
    pub max_steps: usize,
    /// Tangential redistribution rate μ per step, in `[0, 1]`. Default 0.25.
    pub redistribution: f64,
    /// Energy descended. Default [`Regulariser::TotalAbsoluteCurvature`].
    pub regulariser: Regulariser,
    /// Stationarity: stop when the total energy changes by less than this fraction between two
    /// checks `check_every` steps apart (only when λ > 0 and no time is given). Default `1e-6`.
    pub tolerance: f64,
    /// Steps between stationarity checks (and fidelity evaluations). Default 200.
    pub check_every: usize,
    /// Record the energy every this many steps (plus the first and last). Default 1.
    pub record_every: usize,
}

impl Default for PolygonFlowOptions {
    fn default() -> Self {
        PolygonFlowOptions {
            epsilon: 1e-6,
            lambda: 0.0,
            time: None,
            dt: None,
            max_steps: 1_000_000,
            redistribution: 0.25,
            regulariser: Regulariser::TotalAbsoluteCurvature,
            tolerance: 1e-6,
            check_every: 200,
            record_every: 1,
        }
    }
}

/// Default stopping time (units of `h³`) when λ = 0 and no time is given.
pub const DEFAULT_TIME: f64 = 2.0;

impl PolygonFlowOptions {
    fn validate(&self) -> Result<(), CurveError> {
        let bad = |m: &str| Err(CurveError::InvalidOption(m.to_string()));
        if !(self.epsilon >= 0.0 && self.epsilon.is_finite()) {
            return bad("epsilon must be a finite number ≥ 0");
        }
        if !(self.lambda >= 0.0 && self.lambda.is_finite()) {
            return bad("lambda must be a finite number ≥ 0");
        }
        if let Some(t) = self.time {
            if !(t >= 0.0 && t.is_finite()) {
                return bad("time must be a finite number ≥ 0");
            }
        }
        if let Some(dt) = self.dt {
            if !(dt > 0.0 && dt.is_finite()) {
                return bad("dt must be a finite number > 0");
            }
        }
        if !(0.0..=1.0).contains(&self.redistribution) {
            return bad("redistribution must be in [0, 1]");
        }
        Ok(())
    }
}

struct Energies {
    energy: f64,
    fidelity: Option<f64>,
    total: Option<f64>,
}

/// Runs the polygon flow on `shape` (the input Ω for the fidelity) and returns the result and a
/// report. Vertex count and polygon structure are kept.
///
/// # Errors
/// [`CurveError::InvalidOption`] for options out of range, [`CurveError::Diverged`] if the
/// coordinates become non-finite (a user step far too large).
///
/// # Example
/// ```
/// use crease::curve::{polygon_flow, shapes, PolygonFlowOptions};
/// let noisy = shapes::noisy_l_shape(0.1, 0.3, 1);
/// let (out, report) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
/// assert_eq!(out.vertex_count(), noisy.vertex_count());
/// assert!(report.final_energy() < report.initial_energy());
/// ```
pub fn polygon_flow(
    shape: &Shape,
    opts: &PolygonFlowOptions,
) -> Result<(Shape, CurveReport), CurveError> {
    polygon_flow_with_progress(shape, opts, &mut |_| true)
}

/// [`polygon_flow`] with `progress(step)` called before every step from step 0 (the input) on;
/// returning `false` stops the flow there, with [`StopReason::Cancelled`] and that state as the
/// result.
///
/// # Errors
/// As [`polygon_flow`].
pub fn polygon_flow_with_progress(
    shape: &Shape,
    opts: &PolygonFlowOptions,
    progress: &mut dyn FnMut(usize) -> bool,
) -> Result<(Shape, CurveReport), CurveError> {
    let t_start = Instant::now();
    opts.validate()?;
    let h = shape.mean_edge_length();
    if h.is_nan() || h <= 0.0 {
        return Err(CurveError::Empty);
    }
    let tac = opts.regulariser == Regulariser::TotalAbsoluteCurvature;
    let tscale = if tac { h * h * h } else { h * h };
    let lam = opts.lambda / (h * h);
    let end_time = match opts.time {
        Some(t) => Some(t),
        None if opts.lambda == 0.0 => Some(DEFAULT_TIME),
        None => None,
    };
    let omega = if lam > 0.0 {
        Some(InsideTest::new(shape))
    } else {
        None
    };
    let mut cur = shape.clone();
    let mut grad: Vec<DVec2> = Vec::new();
    let mut sign: Vec<f64> = Vec::new();
    let mut scratch: Vec<DVec2> = Vec::new();

    let evaluate = |s: &Shape, energy: f64, with_fid: bool| -> Energies {
        if lam > 0.0 && with_fid {
            let f = symmetric_difference_area(s, shape);
            Energies {
                energy,
                fidelity: Some(f),
                total: Some(energy + lam * f),
            }
        } else if lam > 0.0 {
            Energies {
                energy,
                fidelity: None,
                total: None,
            }
        } else {
            Energies {
                energy,
                fidelity: None,
                total: Some(energy),
            }
        }
    };
    let record = |step: usize, time: f64, e: &Energies| StepRecord {
        step,
        time,
        energy: e.energy,
        fidelity: e.fidelity,
        total: e.total,
    };

    let mut history: Vec<StepRecord> = Vec::new();
    let mut last_check_total: Option<f64> = None;
    let mut time = 0.0;
    let mut step = 0usize;
    let mut stepped = cur.clone();
    let stop_reason;
    let t_steps = Instant::now();
    loop {
        // One pass: the energy of the current state and the moved positions (into `stepped`).
        let hmin = cur.min_edge_length();
        let mut dt = opts.dt.unwrap_or_else(|| {
            let r = hmin / h;
            if tac {
                5e-4 * r * r * r
            } else {
                0.2 * r * r
            }
        });
        if let Some(te) = end_time {
            dt = dt.min(te - time);
        }
        let dtp = dt * tscale;
        let mut energy = 0.0;
        for (poly, out) in cur.polygons.iter().zip(stepped.polygons.iter_mut()) {
            let n = poly.len();
            energy += if tac {
                energy_gradient(poly, opts.epsilon, &mut grad)
            } else {
                length_gradient(poly, &mut grad)
            };
            if let Some(om) = &omega {
                polygon_fidelity_sign(om, poly, &mut sign);
            }
            for i in 0..n {
                let ip = if i == 0 { n - 1 } else { i - 1 };
                let inx = if i + 1 == n { 0 } else { i + 1 };
                let chord = poly[inx] - poly[ip];
                let lc = chord.length();
                let li = 0.5 * (poly[i].distance(poly[ip]) + poly[i].distance(poly[inx]));
                let nrm = DVec2::new(chord.y, -chord.x) / lc;
                let mut speed = -grad[i].dot(nrm) / li;
                if omega.is_some() {
                    speed -= lam * sign[i];
                }
                out[i] = poly[i] + (dtp * speed) * nrm;
            }
            redistribute_polygon(out, opts.redistribution, &mut scratch);
        }
        if !energy.is_finite() {
            return Err(CurveError::Diverged { step });
        }
        // Record and test the current state.
        let check = lam > 0.0 && step % opts.check_every.max(1) == 0;
        let mut stop = None;
        if let Some(te) = end_time {
            if time >= te * (1.0 - 1e-12) {
                stop = Some(StopReason::TimeReached);
            }
        }
        if stop.is_none() && step >= opts.max_steps {
            stop = Some(StopReason::MaxSteps);
        }
        if stop.is_none() && !progress(step) {
            stop = Some(StopReason::Cancelled);
        }
        let ev = evaluate(&cur, energy, check || (stop.is_some() && lam > 0.0));
        if check && end_time.is_none() && stop.is_none() {
            let total = ev.total.unwrap_or(energy);
            if let Some(prev) = last_check_total {
                if (total - prev).abs() <= opts.tolerance * total.abs() {
                    stop = Some(StopReason::Stationary);
                }
            }
            last_check_total = Some(total);
        }
        if step % opts.record_every.max(1) == 0 || check || stop.is_some() {
            history.push(record(step, time, &ev));
        }
        if let Some(r) = stop {
            stop_reason = r;
            break;
        }
        std::mem::swap(&mut cur, &mut stepped);
        step += 1;
        time += dt;
        if !cur.polygons.iter().flatten().all(|v| v.is_finite()) {
            return Err(CurveError::Diverged { step });
        }
    }
    let seconds_steps = t_steps.elapsed().as_secs_f64();
    let report = CurveReport {
        model: "polygon".to_string(),
        length_unit: h,
        steps: step,
        time,
        stop_reason,
        history,
        vertices_in: shape.vertex_count(),
        vertices_out: cur.vertex_count(),
        seconds_total: t_start.elapsed().as_secs_f64(),
        seconds_steps,
        seconds_reinit: 0.0,
        noise_estimate: None,
        target_displacement: None,
        displacement: None,
    };
    Ok((cur, report))
}
