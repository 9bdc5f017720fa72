//! The level-set model of the paper's §3.3 (Fig. 1): `Σ = {φ > 0}` on a uniform grid, descending
//!
//! ```text
//! ∫ Ψ_ε(κ) |∇H(φ)| + λ (H(φ) − 1_Ω)² dx,   κ = ∇·(∇φ/|∇φ|),   Ψ_ε(ξ) = √(ξ² + ε),
//! ```
//!
//! by the PDE printed in the paper, plus the fidelity's normal speed:
//!
//! ```text
//! ∂_t φ = |∇φ| ∇·( n Ψ_ε(κ) − (1/|∇φ|)(I − n nᵀ) ∇(Ψ_ε'(κ)|∇φ|) ) + 2λ(1_Ω − H(φ))|∇φ|,
//! n = ∇φ/|∇φ|.
//! ```
//!
//! The fidelity's L² gradient is `2λ(H(φ) − 1_Ω)δ(φ)`; as usual for level sets its `δ(φ)` is
//! replaced by `|∇φ|` (every level set moves, not only the zero one), which gives the zero
//! contour the normal speed `λ(2·1_Ω − 1) = ±λ`, the same as the polygon model's fidelity.
//! Checks of the signs: for a circle of radius R and `φ = R − r` the PDE gives
//! `∂_t φ = −ε/(R Ψ)`, so the circle shrinks at a rate that vanishes with ε, as its energy
//! `2π√(1 + εR²)` requires; for a wavy interface `φ = y + a cos kx` it gives
//! `ȧ = −a (k⁴/√ε + k²√ε)` to first order in a: a fourth-order descent.
//!
//! **Discretisation.** Normals on cell faces (`n = ∇φ/√(|∇φ|² + δ²)`, δ = 10⁻³, one-sided
//! differences across the face, averaged central differences along it), κ at nodes as the
//! divergence of the face normals, `W = Ψ'(κ)|∇φ|` at nodes and its gradient on faces, the
//! flux `n Ψ − (I − n nᵀ)∇W/|∇φ|` on faces, and its divergence at nodes: a compact conservative
//! stencil. Boundary faces carry no flux (Neumann). The update is multiplied by a narrow-band
//! cut-off (1 within `band` cells of the zero contour, falling smoothly to 0 at twice that), and
//! φ is reinitialised to a signed distance every `reinit_every` steps ([`super::reinitialise`]).
//!
//! **Time stepping.** Explicit steps would need `Δt ∝ dx⁴`. Here a linear biharmonic stabiliser
//! is treated implicitly (the scheme of Smereka 2003 for fourth-order level-set flows):
//! `(I + Δt C Δ²)(φⁿ⁺¹ − φⁿ) = Δt F(φⁿ)`, `C = stabiliser/√ε` (the fourth-order coefficient of
//! the linearised flow), solved exactly with a 2-D discrete cosine transform (`rustdct`), which
//! diagonalises the Neumann Laplacian: eigenvalues `(2 − 2cos(πk/N))/dx²`. Steady states are those
//! of the PDE; the stabiliser only slows high frequencies.
//!
//! **Strength.** As in ROF, a stopping time (`time`, λ = 0), or a fidelity weight λ and descent
//! to a stationary state. With neither (the default) the discrepancy principle sets the
//! stopping time, as for surfaces: the noise level σ̂ is estimated from the input's zero contour
//! ([`super::estimate_contour_noise`], residuals of local parabolas over ±16 cells), and the flow
//! stops ([`StopReason::Discrepancy`]) at the first check (every [`DISCREPANCY_CHECK_EVERY`]
//! steps) where the RMS normal displacement from the input,
//!
//! ```text
//! D(t) = ( ∫_{φ(t)=0} d₀² ds / ∫_{φ(t)=0} ds )^{1/2},   d₀ = φ₀ (the input's signed distance),
//! ```
//!
//! reaches `discrepancy × σ̂` (factor 1 by default). Two caps: a plateau test
//! ([`StopReason::Stationary`]: after time [`PLATEAU_MIN_TIME`], D grew by less than
//! [`PLATEAU_FRACTION`] of the target since half the current time, i.e. the flow has stopped
//! removing anything, which happens on convex shapes whose remaining error is a slow undulation
//! that costs no curvature), and the time cap `max_time` ([`StopReason::TimeReached`]). A
//! contour whose σ̂ is 0 (axis-aligned clean edges) is returned at step 0. `noise` replaces σ̂ by
//! a given level.
//!
//! **Units.** Every option is relative to the grid spacing `dx`: ε is in units of 1/dx²
//! (`ε_physical = ε/dx²`), λ in 1/dx², times and steps in dx³ (κ ~ 1/length so φ's speed is
//! 1/length², and a dilation by s rescales time by s³, as for the polygon). The smoothed
//! Heaviside is `H(φ) = ½(1 + φ/w + sin(πφ/w)/π)` on `|φ| < w` (0 below, 1 above), `w` in cells,
//! and `δ = H'`.

use super::error::CurveError;
use super::grid::{Grid, Mask};
use super::marching::marching_squares;
use super::noise::{
    bilinear, estimate_contour_noise, rms_displacement, rms_over_contour, NOISE_WINDOW,
};
use super::reinit::{reinitialise, signed_distance_to_shape};
use super::report::{CurveReport, StepRecord, StopReason};
use super::shape::Shape;
use rustdct::DctPlanner;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::time::Instant;

/// Options of [`level_set_flow`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelSetOptions {
    /// ε of `Ψ_ε`, in units of 1/dx². Default `1e-4` (larger values round corners, as for the
    /// polygon model).
    pub epsilon: f64,
    /// Fidelity weight λ, in units of 1/dx². Default 0 (strength set by `time`, or by the
    /// discrepancy rule when no time is given).
    pub lambda: f64,
    /// Stopping time in units of dx³. Default `None`: with λ = 0 the discrepancy rule (stop when
    /// the RMS displacement from the input reaches `discrepancy × σ̂`, see the module doc);
    /// with λ > 0 run until stationary.
    pub time: Option<f64>,
    /// Factor on σ̂ of the discrepancy rule (dimensionless). Default 1.
    pub discrepancy: f64,
    /// Noise level σ of the discrepancy rule in cells (dx), instead of the estimate σ̂ from the
    /// input contour. Default `None` (estimated, [`super::estimate_contour_noise`]).
    pub noise: Option<f64>,
    /// Time cap of the discrepancy rule, in dx³: the flow stops there
    /// ([`StopReason::TimeReached`]) if the displacement has not reached its target.
    /// Default [`DISCREPANCY_MAX_TIME`].
    pub max_time: f64,
    /// Time step in units of dx³. Default 0.1.
    pub dt: f64,
    /// Stabiliser factor (C = stabiliser/√ε_physical). Default 1.
    pub stabiliser: f64,
    /// Reinitialise every this many steps. Default 5.
    pub reinit_every: usize,
    /// Half-width `w` of the smoothed Heaviside, in cells. Default 1.5.
    pub heaviside_width: f64,
    /// Narrow band half-width in cells. Default 6.
    pub band: f64,
    /// Step limit. Default 100 000.
    pub max_steps: usize,
    /// Stationarity tolerance on the relative change of the total energy between checks
    /// `check_every` steps apart (λ > 0, no time). Default `1e-5`.
    pub tolerance: f64,
    /// Steps between stationarity checks. Default 50.
    pub check_every: usize,
    /// Record the energy every this many steps (plus the first and last). Default 1.
    pub record_every: usize,
}

impl Default for LevelSetOptions {
    fn default() -> Self {
        LevelSetOptions {
            epsilon: 1e-4,
            lambda: 0.0,
            time: None,
            discrepancy: 1.0,
            noise: None,
            max_time: DISCREPANCY_MAX_TIME,
            dt: 0.1,
            stabiliser: 1.0,
            reinit_every: 5,
            heaviside_width: 1.5,
            band: 6.0,
            max_steps: 100_000,
            tolerance: 1e-5,
            check_every: 50,
            record_every: 1,
        }
    }
}

/// The fixed stopping time (dx³) that was the default before the discrepancy rule; kept as a
/// reference point for comparisons (`--time 10`).
pub const DEFAULT_LEVEL_SET_TIME: f64 = 10.0;

/// Default time cap (dx³) of the discrepancy rule.
pub const DISCREPANCY_MAX_TIME: f64 = 300.0;

/// Steps between two evaluations of the discrepancy rule's displacement.
pub const DISCREPANCY_CHECK_EVERY: usize = 5;

/// The discrepancy rule's plateau test: from this time on (dx³), the flow also stops
/// ([`StopReason::Stationary`]) when the displacement grew by less than
/// [`PLATEAU_FRACTION`] of its target since half the current time.
pub const PLATEAU_MIN_TIME: f64 = 20.0;

/// See [`PLATEAU_MIN_TIME`].
pub const PLATEAU_FRACTION: f64 = 0.05;

/// The outcome of a level-set flow: the final φ and its zero contour.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelSetResult {
    /// The final level-set function (a signed distance, positive inside).
    pub phi: Grid,
    /// Its zero contour by marching squares (outer loops counter-clockwise).
    pub contour: Shape,
}

/// Smoothed Heaviside of half-width `w` (see the module doc).
pub fn smoothed_heaviside(phi: f64, w: f64) -> f64 {
    if phi <= -w {
        0.0
    } else if phi >= w {
        1.0
    } else {
        0.5 * (1.0 + phi / w + (PI * phi / w).sin() / PI)
    }
}

/// Smoothed delta, the derivative of [`smoothed_heaviside`].
pub fn smoothed_delta(phi: f64, w: f64) -> f64 {
    if phi.abs() >= w {
        0.0
    } else {
        0.5 / w * (1.0 + (PI * phi / w).cos())
    }
}

/// Work arrays and the discrete operators of the PDE.
struct Solver {
    nx: usize,
    ny: usize,
    dx: f64,
    eps: f64,
    lam: f64,
    w: f64,
    band: f64,
    omega: Vec<f64>,
    gy: Vec<f64>,
    gx: Vec<f64>,
    gnorm: Vec<f64>,
    kappa: Vec<f64>,
    psi: Vec<f64>,
    wv: Vec<f64>,
    wgx: Vec<f64>,
    wgy: Vec<f64>,
    // Face quantities: x-faces (i+½, j) for i < nx−1; y-faces (i, j+½) for j < ny−1.
    fxn: Vec<[f64; 3]>,
    fyn: Vec<[f64; 3]>,
    flux_x: Vec<f64>,
    flux_y: Vec<f64>,
}

const DELTA: f64 = 1e-3;

impl Solver {
    fn new(nx: usize, ny: usize, dx: f64, opts: &LevelSetOptions, omega: &Mask) -> Solver {
        let n = nx * ny;
        Solver {
            nx,
            ny,
            dx,
            eps: opts.epsilon / (dx * dx),
            lam: opts.lambda / (dx * dx),
            w: opts.heaviside_width * dx,
            band: opts.band * dx,
            omega: omega
                .inside
                .iter()
                .map(|&b| if b { 1.0 } else { 0.0 })
                .collect(),
            gx: vec![0.0; n],
            gy: vec![0.0; n],
            gnorm: vec![0.0; n],
            kappa: vec![0.0; n],
            psi: vec![0.0; n],
            wv: vec![0.0; n],
            wgx: vec![0.0; n],
            wgy: vec![0.0; n],
            fxn: vec![[0.0; 3]; n],
            fyn: vec![[0.0; 3]; n],
            flux_x: vec![0.0; n],
            flux_y: vec![0.0; n],
        }
    }

    /// Central differences (one-sided at the border, i.e. mirrored ghost nodes) of `f`.
    fn central(nx: usize, ny: usize, dx: f64, f: &[f64], gx: &mut [f64], gy: &mut [f64]) {
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let (il, ir) = (
                    if i > 0 { k - 1 } else { k },
                    if i + 1 < nx { k + 1 } else { k },
                );
                let (jd, ju) = (
                    if j > 0 { k - nx } else { k },
                    if j + 1 < ny { k + nx } else { k },
                );
                gx[k] = (f[ir] - f[il]) / (2.0 * dx);
                gy[k] = (f[ju] - f[jd]) / (2.0 * dx);
            }
        }
    }

    /// Curvature and the energy density terms at nodes; returns the regularisation energy.
    fn curvature(&mut self, phi: &[f64]) -> f64 {
        let (nx, ny, dx) = (self.nx, self.ny, self.dx);
        Self::central(nx, ny, dx, phi, &mut self.gx, &mut self.gy);
        for k in 0..nx * ny {
            self.gnorm[k] = (self.gx[k] * self.gx[k] + self.gy[k] * self.gy[k]).sqrt();
        }
        // Face normals.
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                if i + 1 < nx {
                    let px = (phi[k + 1] - phi[k]) / dx;
                    let py = 0.5 * (self.gy[k] + self.gy[k + 1]);
                    let g = (px * px + py * py + DELTA * DELTA).sqrt();
                    self.fxn[k] = [px / g, py / g, g];
                }
                if j + 1 < ny {
                    let px = 0.5 * (self.gx[k] + self.gx[k + nx]);
                    let py = (phi[k + nx] - phi[k]) / dx;
                    let g = (px * px + py * py + DELTA * DELTA).sqrt();
                    self.fyn[k] = [px / g, py / g, g];
                }
            }
        }
        let mut energy = 0.0;
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let e = if i + 1 < nx { self.fxn[k][0] } else { 0.0 };
                let wst = if i > 0 { self.fxn[k - 1][0] } else { 0.0 };
                let nn = if j + 1 < ny { self.fyn[k][1] } else { 0.0 };
                let s = if j > 0 { self.fyn[k - nx][1] } else { 0.0 };
                let kap = (e - wst + nn - s) / dx;
                self.kappa[k] = kap;
                let psi = (kap * kap + self.eps).sqrt();
                self.psi[k] = psi;
                self.wv[k] = kap / psi * self.gnorm[k];
                energy += psi * smoothed_delta(phi[k], self.w) * self.gnorm[k];
            }
        }
        energy * dx * dx
    }

    /// Fidelity integral `∫(H(φ) − 1_Ω)²`.
    fn fidelity(&self, phi: &[f64]) -> f64 {
        phi.iter()
            .zip(&self.omega)
            .map(|(&p, &o)| (smoothed_heaviside(p, self.w) - o).powi(2))
            .sum::<f64>()
            * self.dx
            * self.dx
    }

    /// The right-hand side F(φ) into `out` (after [`Solver::curvature`]).
    fn rhs(&mut self, phi: &[f64], out: &mut [f64]) {
        let (nx, ny, dx) = (self.nx, self.ny, self.dx);
        let wv = std::mem::take(&mut self.wv);
        Self::central(nx, ny, dx, &wv, &mut self.wgx, &mut self.wgy);
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                if i + 1 < nx {
                    let [n0, n1, g] = self.fxn[k];
                    let psi = 0.5 * (self.psi[k] + self.psi[k + 1]);
                    let wx = (wv[k + 1] - wv[k]) / dx;
                    let wy = 0.5 * (self.wgy[k] + self.wgy[k + 1]);
                    let dn = n0 * wx + n1 * wy;
                    self.flux_x[k] = n0 * psi - (wx - dn * n0) / g;
                }
                if j + 1 < ny {
                    let [n0, n1, g] = self.fyn[k];
                    let psi = 0.5 * (self.psi[k] + self.psi[k + nx]);
                    let wx = 0.5 * (self.wgx[k] + self.wgx[k + nx]);
                    let wy = (wv[k + nx] - wv[k]) / dx;
                    let dn = n0 * wx + n1 * wy;
                    self.flux_y[k] = n1 * psi - (wy - dn * n1) / g;
                }
            }
        }
        self.wv = wv;
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let e = if i + 1 < nx { self.flux_x[k] } else { 0.0 };
                let wst = if i > 0 { self.flux_x[k - 1] } else { 0.0 };
                let nn = if j + 1 < ny { self.flux_y[k] } else { 0.0 };
                let s = if j > 0 { self.flux_y[k - nx] } else { 0.0 };
                let div = (e - wst + nn - s) / dx;
                let g = self.gnorm[k];
                let mut f = g * div;
                if self.lam > 0.0 {
                    f += 2.0 * self.lam * (self.omega[k] - smoothed_heaviside(phi[k], self.w)) * g;
                }
                // Narrow band cut-off.
                let a = phi[k].abs();
                let c = if a <= self.band {
                    1.0
                } else if a >= 2.0 * self.band {
                    0.0
                } else {
                    let t = (a - self.band) / self.band;
                    (1.0 - t) * (1.0 - t) * (1.0 + 2.0 * t)
                };
                out[k] = c * f;
            }
        }
    }
}

/// Exact solver of `(I + β Δ²) u = r` with Neumann boundaries, by a 2-D DCT.
struct Stabiliser {
    nx: usize,
    ny: usize,
    factor: Vec<f64>,
    dct2x: std::sync::Arc<dyn rustdct::TransformType2And3<f64>>,
    dct2y: std::sync::Arc<dyn rustdct::TransformType2And3<f64>>,
    col: Vec<f64>,
}

impl Stabiliser {
    fn new(nx: usize, ny: usize, dx: f64, beta: f64) -> Stabiliser {
        let mut planner = DctPlanner::new();
        let dct2x = planner.plan_dct2(nx);
        let dct2y = planner.plan_dct2(ny);
        let mx: Vec<f64> = (0..nx)
            .map(|k| (2.0 - 2.0 * (PI * k as f64 / nx as f64).cos()) / (dx * dx))
            .collect();
        let my: Vec<f64> = (0..ny)
            .map(|k| (2.0 - 2.0 * (PI * k as f64 / ny as f64).cos()) / (dx * dx))
            .collect();
        // DCT-III(DCT-II(x)) = (N/2) x in rustdct's unnormalised convention.
        let scale = 4.0 / (nx as f64 * ny as f64);
        let mut factor = Vec::with_capacity(nx * ny);
        for m in &my {
            for l in &mx {
                let lap = l + m;
                factor.push(scale / (1.0 + beta * lap * lap));
            }
        }
        Stabiliser {
            nx,
            ny,
            factor,
            dct2x,
            dct2y,
            col: vec![0.0; ny],
        }
    }

    fn solve(&mut self, r: &mut [f64]) {
        let (nx, ny) = (self.nx, self.ny);
        for row in r.chunks_mut(nx) {
            self.dct2x.process_dct2(row);
        }
        for i in 0..nx {
            for j in 0..ny {
                self.col[j] = r[j * nx + i];
            }
            self.dct2y.process_dct2(&mut self.col);
            for j in 0..ny {
                self.col[j] *= self.factor[j * nx + i];
            }
            self.dct2y.process_dct3(&mut self.col);
            for j in 0..ny {
                r[j * nx + i] = self.col[j];
            }
        }
        for row in r.chunks_mut(nx) {
            self.dct2x.process_dct3(row);
        }
    }
}

/// Runs the level-set flow from `phi0` (positive inside) with the fidelity target `omega`
/// (same grid). Returns the final φ and contour, and a report.
///
/// # Errors
/// [`CurveError::InvalidOption`] for options out of range or mismatched grids,
/// [`CurveError::EmptyMask`] if `phi0` has no positive node, [`CurveError::Diverged`] if φ
/// becomes non-finite.
pub fn level_set_flow(
    phi0: &Grid,
    omega: &Mask,
    opts: &LevelSetOptions,
) -> Result<(LevelSetResult, CurveReport), CurveError> {
    level_set_flow_with_progress(phi0, omega, opts, &mut |_| true)
}

/// [`level_set_flow`] with `progress(step)` called before every step from step 0 (the input) on;
/// returning `false` stops the flow there, with [`StopReason::Cancelled`] and that state as the
/// result.
///
/// # Errors
/// As [`level_set_flow`].
pub fn level_set_flow_with_progress(
    phi0: &Grid,
    omega: &Mask,
    opts: &LevelSetOptions,
    progress: &mut dyn FnMut(usize) -> bool,
) -> Result<(LevelSetResult, CurveReport), CurveError> {
    let t_start = Instant::now();
    let bad = |m: &str| Err(CurveError::InvalidOption(m.to_string()));
    if phi0.nx < 3 || phi0.ny < 3 || phi0.values.len() != phi0.nx * phi0.ny {
        return bad("the grid must be at least 3 × 3");
    }
    if omega.nx != phi0.nx || omega.ny != phi0.ny || omega.inside.len() != phi0.values.len() {
        return bad("the mask and the level-set grid differ in size");
    }
    if !(opts.epsilon > 0.0 && opts.epsilon.is_finite()) {
        return bad("epsilon must be > 0 for the level set");
    }
    if !(opts.lambda >= 0.0 && opts.lambda.is_finite()) {
        return bad("lambda must be ≥ 0");
    }
    if !(opts.dt > 0.0 && opts.dt.is_finite()) {
        return bad("dt must be > 0");
    }
    if let Some(t) = opts.time {
        if !(t >= 0.0 && t.is_finite()) {
            return bad("time must be ≥ 0");
        }
    }
    if !(opts.discrepancy > 0.0 && opts.discrepancy.is_finite()) {
        return bad("the discrepancy factor must be > 0");
    }
    if let Some(n) = opts.noise {
        if !(n >= 0.0 && n.is_finite()) {
            return bad("the noise level must be ≥ 0");
        }
    }
    if !(opts.max_time > 0.0 && opts.max_time.is_finite()) {
        return bad("the discrepancy rule's time cap must be > 0");
    }
    if !phi0.values.iter().any(|&v| v > 0.0) {
        return Err(CurveError::EmptyMask);
    }
    let (nx, ny, dx) = (phi0.nx, phi0.ny, phi0.dx);
    let mut phi = phi0.clone();
    let mut solver = Solver::new(nx, ny, dx, opts, omega);
    let c = opts.stabiliser / solver.eps.sqrt();
    let dtp = opts.dt * dx * dx * dx;
    let mut stab = Stabiliser::new(nx, ny, dx, dtp * c);
    // The discrepancy rule: no time and no fidelity.
    let rule = opts.time.is_none() && opts.lambda == 0.0;
    let (noise_estimate, target) = if rule {
        let sigma = match opts.noise {
            Some(n) => n,
            None => {
                let input = marching_squares(phi0, 0.0);
                estimate_contour_noise(&input, dx, NOISE_WINDOW * dx)?.sigma / dx
            }
        };
        (Some(sigma), Some(opts.discrepancy * sigma))
    } else {
        (None, None)
    };
    let end_time = match opts.time {
        Some(t) => Some(t),
        None if rule => Some(opts.max_time),
        None => None,
    };
    let mut displacement = if rule { Some(0.0) } else { None };
    let mut checks: Vec<(f64, f64)> = Vec::new();
    let mut rhs = vec![0.0; nx * ny];
    let mut history = Vec::new();
    let mut time = 0.0;
    let mut step = 0usize;
    let mut seconds_reinit = 0.0;
    let mut last_check: Option<f64> = None;
    let t_steps = Instant::now();
    let stop_reason = loop {
        let energy = solver.curvature(&phi.values);
        if !energy.is_finite() {
            return Err(CurveError::Diverged { step });
        }
        let (fid, total) = if solver.lam > 0.0 {
            let f = solver.fidelity(&phi.values);
            (Some(f), Some(energy + solver.lam * f))
        } else {
            (None, Some(energy))
        };
        let mut stop = None;
        if let Some(goal) = target {
            if step % DISCREPANCY_CHECK_EVERY == 0 || step >= opts.max_steps {
                let d = if step == 0 {
                    0.0
                } else {
                    rms_displacement(&phi, phi0) / dx
                };
                displacement = Some(d);
                if d >= goal {
                    stop = Some(StopReason::Discrepancy);
                } else if time >= PLATEAU_MIN_TIME {
                    // Plateau: D grew by less than PLATEAU_FRACTION·target since time t/2.
                    let half = checks
                        .iter()
                        .rev()
                        .find(|&&(tc, _)| tc <= 0.5 * time)
                        .map(|&(_, dc)| dc);
                    if half.is_some_and(|h| d - h < PLATEAU_FRACTION * goal) {
                        stop = Some(StopReason::Stationary);
                    }
                }
                checks.push((time, d));
            }
        }
        if let (None, Some(te)) = (stop, end_time) {
            if time >= te * (1.0 - 1e-12) {
                stop = Some(StopReason::TimeReached);
            }
        }
        if stop.is_none() && step >= opts.max_steps {
            stop = Some(StopReason::MaxSteps);
        }
        if stop.is_none() && (end_time.is_none() || rule) && step % opts.check_every.max(1) == 0 {
            let t = total.unwrap_or(energy);
            if let Some(prev) = last_check {
                if (t - prev).abs() <= opts.tolerance * t.abs() {
                    stop = Some(StopReason::Stationary);
                }
            }
            last_check = Some(t);
        }
        if stop.is_none() && !progress(step) {
            stop = Some(StopReason::Cancelled);
        }
        if step % opts.record_every.max(1) == 0 || stop.is_some() {
            history.push(StepRecord {
                step,
                time,
                energy,
                fidelity: fid,
                total,
            });
        }
        if let Some(r) = stop {
            break r;
        }
        let dt = match end_time {
            Some(te) => opts.dt.min(te - time),
            None => opts.dt,
        };
        solver.rhs(&phi.values, &mut rhs);
        let scale = dt * dx * dx * dx;
        for v in rhs.iter_mut() {
            *v *= scale;
        }
        if dt < opts.dt {
            // A shortened last step: use the matching stabiliser.
            let mut s = Stabiliser::new(nx, ny, dx, scale * c);
            s.solve(&mut rhs);
        } else {
            stab.solve(&mut rhs);
        }
        for (p, d) in phi.values.iter_mut().zip(&rhs) {
            *p += d;
        }
        step += 1;
        time += dt;
        if opts.reinit_every > 0 && step % opts.reinit_every == 0 {
            let tr = Instant::now();
            reinitialise(&mut phi);
            seconds_reinit += tr.elapsed().as_secs_f64();
        }
    };
    let seconds_steps = t_steps.elapsed().as_secs_f64();
    let contour = marching_squares(&phi, 0.0);
    let report = CurveReport {
        model: "levelset".to_string(),
        length_unit: dx,
        steps: step,
        time,
        stop_reason,
        history,
        vertices_in: 0,
        vertices_out: contour.vertex_count(),
        seconds_total: t_start.elapsed().as_secs_f64(),
        seconds_steps,
        seconds_reinit,
        noise_estimate,
        target_displacement: target,
        displacement: if rule {
            Some(rms_over_contour(&contour, |p| bilinear(phi0, p)) / dx)
        } else {
            displacement
        },
    };
    Ok((LevelSetResult { phi, contour }, report))
}

/// The level-set flow of a mask: φ₀ is the signed distance to the mask's boundary (the ½-contour
/// of its indicator, midway between inside and outside nodes), and Ω is the mask.
///
/// # Errors
/// [`CurveError::EmptyMask`] for a mask with no inside node, and those of [`level_set_flow`].
pub fn level_set_from_mask(
    mask: &Mask,
    opts: &LevelSetOptions,
) -> Result<(LevelSetResult, CurveReport), CurveError> {
    if mask.count() == 0 {
        return Err(CurveError::EmptyMask);
    }
    let mut phi = mask.to_grid();
    reinitialise(&mut phi);
    let (r, mut rep) = level_set_flow(&phi, mask, opts)?;
    rep.vertices_in = marching_squares(&mask.to_grid(), 0.0).vertex_count();
    Ok((r, rep))
}

/// Most grid cells [`level_set_from_shape`] lays over a shape (8192², some 4 GB of grids).
pub const MAX_GRID_CELLS: usize = 1 << 26;

/// The level-set flow of a polygon shape on a grid of spacing `dx` covering it with `margin`
/// cells on every side: φ₀ is the exact signed distance to the shape and Ω the nodes inside it.
///
/// # Errors
/// Those of [`level_set_flow`].
pub fn level_set_from_shape(
    shape: &Shape,
    dx: f64,
    margin: usize,
    opts: &LevelSetOptions,
) -> Result<(LevelSetResult, CurveReport), CurveError> {
    level_set_from_shape_with_progress(shape, dx, margin, opts, &mut |_| true)
}

/// [`level_set_from_shape`] with the progress callback of [`level_set_flow_with_progress`].
///
/// # Errors
/// As [`level_set_from_shape`].
pub fn level_set_from_shape_with_progress(
    shape: &Shape,
    dx: f64,
    margin: usize,
    opts: &LevelSetOptions,
    progress: &mut dyn FnMut(usize) -> bool,
) -> Result<(LevelSetResult, CurveReport), CurveError> {
    if !(dx > 0.0 && dx.is_finite()) {
        return Err(CurveError::InvalidOption("dx must be > 0".to_string()));
    }
    // the grid's size before it is allocated: a cell far smaller than the shape asked for
    // terabytes and aborted the process
    let (nx, ny) = Mask::covering_size(shape, dx, margin);
    let cells = nx * ny;
    if cells.is_nan() || cells > MAX_GRID_CELLS as f64 {
        let (lo, hi) = shape.bounding_box();
        return Err(CurveError::InvalidOption(format!(
            "a grid cell of {dx} makes a grid of {cells:.3e} cells over the shape's {} × {} \
             bounding box, more than {MAX_GRID_CELLS}; give a larger cell",
            hi.x - lo.x,
            hi.y - lo.y
        )));
    }
    let mask = Mask::covering(shape, dx, margin);
    let phi = signed_distance_to_shape(shape, mask.nx, mask.ny, mask.origin, dx);
    let (r, mut rep) = level_set_flow_with_progress(&phi, &mask, opts, progress)?;
    rep.vertices_in = shape.vertex_count();
    Ok((r, rep))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn stabiliser_inverts_identity_plus_biharmonic() {
        let (nx, ny, dx, beta) = (7, 5, 0.5, 0.3);
        let mut s = Stabiliser::new(nx, ny, dx, beta);
        let u: Vec<f64> = (0..nx * ny).map(|k| ((k * 37) % 11) as f64 - 5.0).collect();
        // r = (I + β Δ²) u with the mirrored-ghost Laplacian.
        let lap = |f: &[f64]| -> Vec<f64> {
            let mut o = vec![0.0; nx * ny];
            for j in 0..ny {
                for i in 0..nx {
                    let k = j * nx + i;
                    let l = if i > 0 { f[k - 1] } else { f[k] };
                    let r = if i + 1 < nx { f[k + 1] } else { f[k] };
                    let d = if j > 0 { f[k - nx] } else { f[k] };
                    let up = if j + 1 < ny { f[k + nx] } else { f[k] };
                    o[k] = (l + r + d + up - 4.0 * f[k]) / (dx * dx);
                }
            }
            o
        };
        let l2 = lap(&lap(&u));
        let mut r: Vec<f64> = u.iter().zip(&l2).map(|(a, b)| a + beta * b).collect();
        s.solve(&mut r);
        for (a, b) in r.iter().zip(&u) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        let _ = DVec2::ZERO;
    }

    #[test]
    fn heaviside_and_delta_agree() {
        let w = 1.5;
        for k in -20..=20 {
            let x = k as f64 * 0.1;
            let fd = (smoothed_heaviside(x + 1e-6, w) - smoothed_heaviside(x - 1e-6, w)) / 2e-6;
            assert!((fd - smoothed_delta(x, w)).abs() < 1e-6);
        }
        assert_eq!(smoothed_heaviside(0.0, w), 0.5);
    }
}
