//! One step of the curvature flow ([`super::curvature_flow`]): its size, the explicit step of
//! the whole mesh, the exact-descent sweep, and the hybrid scheme's choice between them.
//!
//! **Velocity.** `V_i = −(1/A_i) P_i ∂/∂v_i [E + λ Σ_j A_j |v_j − f_j|²]` (zero at fixed
//! vertices, and where `|∂E/∂v_i| ℓ_i < 1e-10`, which is round-off of a stationary star).
//!
//! **Step size.** The nominal step `dt₀ = c / r_q`, `c` the cap (`max_displacement`) and `r_q`
//! the `step_quantile` of the rates `|V_i| / ℓ_i` of the free vertices (ℓ_i the local mean edge
//! length): the vertex at the quantile moves `c ℓ_i`. The explicit step starts at
//! `dt = dt₀ · s`, `s ≤ 1` the remembered shrink factor ([`Stepper::dt_scale`]: halved for every
//! rejected trial of the last explicit step, down to 1e-6, and grown by 1.25 after a step that
//! needed none); the sweep proposes the step of `dt₀`. With a stopping time neither goes past it.
//!
//! **Explicit step.** Every free vertex moves `clip(V_i dt)`, the displacement clipped to
//! length `c ℓ_i` (a positive per-vertex rescaling, so still a descent direction), then
//! optionally `μ (dt / dt₀)` of the way to its ring centroid within its tangent plane
//! (relaxation, shortened with the step). The trial is accepted if no triangle flips or
//! collapses and the energy decreases by more than round-off; otherwise `dt` is halved and the
//! trial repeated. Its time is `dt` (a clipped vertex counts as having moved for `dt` at a lower
//! speed).
//!
//! **Sweep.** Vertex `i` proposes `d_i = clip(V_i dt₀)` and tries `f_i d_i`, its factor
//! `f_i = min(s_i, c ℓ_i / |d_i|, (t_end − t) / dt₀)` from its trust factor `s_i`
//! (`flow/local_descent.rs`): trust may lengthen a move up to the cap, never beyond it, nor past
//! the stopping time. Its time is `dt₀ · max f_i` over the vertices that moved: no vertex moves
//! further than its velocity times the reported time, so the flow time bounds the time of every
//! vertex. Vertices in the star of a vertex of more than [`SWEEP_MAX_VALENCE`] neighbours take
//! no part in sweeps (see there); explicit steps move them.
//!
//! **Choice.** [`Descent::Explicit`]: explicit trials, up to 30 halvings. [`Descent::Sweeps`]: a
//! sweep. [`Descent::Hybrid`]: the scheme with the larger recent energy decrease per unit of
//! work (an exponential average over the steps; work in star evaluations, so the same on every
//! machine), the other one every 8th step to keep its rate current; the first step is explicit
//! and the second a sweep (unless a sweep already stood in for the first), so that both rates
//! are known early; an explicit step tries up to 3 halvings and falls back to a sweep. Under both schemes with sweeps, a step that no sweep
//! can take falls back to explicit trials (continuing the halvings up to 30), so a run is only
//! called stationary when neither lowers the energy.

use super::areas::{local_edge_lengths, vertex_areas, vertex_normals, AreaKind};
use super::curvature_flow::{Descent, FlowError, Projection};
use super::gradient::{
    energy_and_gradient, energy_from_stars, energy_of, Energy, GradientWorkspace,
};
use super::local_descent::{sweep, Coloring, Fidelity};
use crate::mesh::{Topology, VertexKind};
use glam::DVec3;
use rayon::prelude::*;

/// Most halvings of an explicit step before it is given up.
const MAX_HALVINGS: u32 = 30;

/// Halvings of the hybrid scheme's explicit step before it falls back to a sweep.
const HYBRID_HALVINGS: u32 = 3;

/// What stays fixed over a run: the mesh, the energy and the step options.
pub(super) struct Problem<'a> {
    pub topo: &'a Topology,
    pub faces: &'a [[u32; 3]],
    /// Vertices held fixed.
    pub fixed: &'a [bool],
    pub energy: Energy,
    pub area: AreaKind,
    pub projection: Projection,
    pub descent: Descent,
    /// The cap `c`: largest move of a vertex in one step, as a fraction of `ℓ_i`.
    pub cap: f64,
    pub step_quantile: f64,
    /// Relaxation `μ` per step of the nominal length.
    pub relaxation: f64,
    /// Fidelity weight `λ` (absolute), the input `f` and its frozen vertex areas.
    pub lambda: f64,
    pub f0: &'a [DVec3],
    pub areas0: &'a [f64],
}

impl Problem<'_> {
    /// The fidelity term `λ Σ_j A_j |v_j − f_j|²`.
    pub fn fidelity(&self, p: &[DVec3]) -> f64 {
        if self.lambda == 0.0 {
            return 0.0;
        }
        self.lambda
            * p.iter()
                .zip(self.f0)
                .zip(self.areas0)
                .map(|((a, b), w)| w * (*a - *b).length_squared())
                .sum::<f64>()
    }
}

/// An accepted step.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step {
    /// Time stepped (absolute).
    pub dt: f64,
    /// Curvature energy after the step.
    pub curvature_energy: f64,
    /// Total energy (curvature plus fidelity) after the step.
    pub energy: f64,
    /// Largest vertex displacement of the step (absolute).
    pub max_displacement: f64,
    /// Rejected explicit trials before the step was accepted.
    pub rejected: u32,
    /// Vertices moved by a sweep (0 for an explicit step).
    pub swept: usize,
}

/// A step's outcome.
pub(super) enum Outcome {
    /// A step was accepted; the iterate has moved.
    Accepted(Step),
    /// No admissible step lowers the energy (or no vertex has a velocity).
    Stationary,
}

/// The state of the stepping across steps: buffers, the explicit steps' shrink factor, the
/// sweeps' trust factors and colouring, the hybrid scheme's rates, and the accumulated
/// tangential relaxation.
pub(super) struct Stepper {
    ws: GradientWorkspace,
    /// Gradient of the curvature energy at the current iterate (when `grad_current`).
    grad: Vec<DVec3>,
    grad_current: bool,
    vel: Vec<DVec3>,
    ell: Vec<f64>,
    areas: Vec<f64>,
    normals: Vec<DVec3>,
    trial: Vec<DVec3>,
    /// The relaxation part of the last explicit trial.
    relax_move: Vec<DVec3>,
    /// Sum of the accepted relaxation moves (`None` without relaxation).
    relaxed: Option<Vec<DVec3>>,
    /// Remembered shrink factor `s` of the explicit step.
    pub dt_scale: f64,
    trust: Vec<f64>,
    /// The star energy terms at the current iterate: those of its gradient evaluation or of the
    /// sweep that reached it (a sweep starts from them and keeps them up to date).
    stars: Vec<f64>,
    /// A sweep's copy of `stars`, updated to its trial (swapped in when the trial is accepted).
    trial_stars: Vec<f64>,
    coloring: Option<Coloring>,
    rate_explicit: Option<f64>,
    rate_sweep: Option<f64>,
    /// Number of the step being taken (1-based), for errors.
    step_no: usize,
}

/// Exponential average of the hybrid scheme's rates.
fn ema(old: Option<f64>, new: f64) -> f64 {
    match old {
        Some(o) => 0.7 * o + 0.3 * new,
        None => new,
    }
}

/// Where a trial stands after its explicit trials.
struct Trials {
    dt: f64,
    rejected: u32,
}

impl Stepper {
    /// A stepper for `p`, whose gradient and energy at the start `x` it computes (returned).
    pub fn new(p: &Problem, x: &[DVec3]) -> (Self, f64) {
        let n = x.len();
        let mut ws = GradientWorkspace::new(p.topo);
        let mut grad = Vec::new();
        let e = energy_and_gradient(x, p.topo, p.faces, p.energy, &mut ws, &mut grad);
        let stars = ws.star_energies().to_vec();
        let s = Stepper {
            ws,
            grad,
            grad_current: true,
            vel: vec![DVec3::ZERO; n],
            ell: Vec::new(),
            areas: Vec::new(),
            normals: Vec::new(),
            trial: x.to_vec(),
            relax_move: Vec::new(),
            relaxed: (p.relaxation > 0.0).then(|| vec![DVec3::ZERO; n]),
            dt_scale: 1.0,
            trust: vec![1.0; n],
            stars,
            trial_stars: Vec::new(),
            coloring: None,
            rate_explicit: None,
            rate_sweep: None,
            step_no: 1,
        };
        (s, e)
    }

    /// The accumulated tangential relaxation per vertex (`None` without relaxation).
    pub fn relaxed(&self) -> Option<&[DVec3]> {
        self.relaxed.as_deref()
    }

    /// The velocities `V_i` at `x` (see the module documentation).
    fn velocities(&mut self, p: &Problem, x: &[DVec3]) {
        if !self.grad_current {
            energy_and_gradient(x, p.topo, p.faces, p.energy, &mut self.ws, &mut self.grad);
            self.stars.clear();
            self.stars.extend_from_slice(self.ws.star_energies());
            self.grad_current = true;
        }
        vertex_areas(x, p.faces, p.area, &mut self.areas);
        vertex_normals(x, p.faces, &mut self.normals);
        self.ell = local_edge_lengths(x, p.topo);
        let (grad, areas, normals, ell) = (&self.grad, &self.areas, &self.normals, &self.ell);
        self.vel.par_iter_mut().enumerate().for_each(|(i, vi)| {
            if p.fixed[i] || areas[i] <= 0.0 {
                *vi = DVec3::ZERO;
                return;
            }
            let mut g = grad[i];
            // |∂E/∂v| ~ 1/ℓ: below 1e-10/ℓ it is round-off of a stationary star, not a force
            if g.length() * ell[i] < 1e-10 {
                g = DVec3::ZERO;
            }
            if p.lambda > 0.0 {
                g += (x[i] - p.f0[i]) * (2.0 * p.lambda * p.areas0[i]);
            }
            *vi = match p.projection {
                Projection::Normal => normals[i] * (-(g.dot(normals[i])) / areas[i]),
                Projection::None => -g / areas[i],
            };
        });
    }

    /// The nominal step `dt₀ = c / r_q` (infinite when no free vertex has a velocity).
    fn nominal_dt(&self, p: &Problem) -> f64 {
        let mut rates: Vec<f64> = (0..self.vel.len())
            .filter(|&i| !p.fixed[i])
            .map(|i| self.vel[i].length() / self.ell[i].max(1e-300))
            .filter(|r| *r > 0.0)
            .collect();
        if rates.is_empty() {
            return f64::INFINITY;
        }
        let q = ((rates.len() - 1) as f64 * p.step_quantile).round() as usize;
        let (_, r, _) = rates.select_nth_unstable_by(q, |a, b| a.total_cmp(b));
        p.cap / *r
    }

    /// `V_i dt` clipped to length `c ℓ_i`.
    #[inline]
    fn clipped(&self, cap: f64, i: usize, dt: f64) -> DVec3 {
        clip(self.vel[i] * dt, cap * self.ell[i])
    }

    /// One step from `x` (updated in place when a step is accepted). `e_total` is the energy at
    /// `x`, `steps` the steps accepted so far and `remaining` the time left before the stopping
    /// time (infinite without one).
    pub fn step(
        &mut self,
        p: &Problem,
        x: &mut Vec<DVec3>,
        e_total: f64,
        steps: usize,
        remaining: f64,
    ) -> Result<Outcome, FlowError> {
        self.step_no = steps + 1;
        self.velocities(p, x);
        let dt_nominal = self.nominal_dt(p);
        if !dt_nominal.is_finite() {
            return Ok(Outcome::Stationary);
        }
        // sweeps scale each vertex by its own trust factor, not by the explicit steps' memory
        let dt_sweep = dt_nominal.min(remaining);
        let mut trials = Trials {
            dt: (dt_nominal * self.dt_scale).min(remaining),
            rejected: 0,
        };
        // a decrease smaller than the round-off of summing the energy is no decrease
        let n = x.len();
        let round_off = 1e-14 * (n as f64).sqrt() * e_total.abs().max(1.0);
        let explicit_first = match p.descent {
            Descent::Explicit => true,
            Descent::Sweeps => false,
            Descent::Hybrid => self.hybrid_prefers_explicit(steps),
        };
        let halvings = match p.descent {
            Descent::Hybrid => HYBRID_HALVINGS,
            _ => MAX_HALVINGS,
        };
        let mut accepted = None;
        if explicit_first {
            accepted =
                self.explicit(p, x, &mut trials, halvings, dt_nominal, e_total, round_off)?;
        }
        if accepted.is_none() && p.descent != Descent::Explicit {
            accepted = self.sweep(p, x, dt_sweep, remaining, e_total, round_off)?;
            if accepted.is_none() && trials.rejected <= MAX_HALVINGS {
                // a failed sweep is not stationarity: explicit trials, continuing the halvings
                accepted = self.explicit(
                    p,
                    x,
                    &mut trials,
                    MAX_HALVINGS,
                    dt_nominal,
                    e_total,
                    round_off,
                )?;
            }
        }
        let Some(mut step) = accepted else {
            return Ok(Outcome::Stationary);
        };
        step.rejected = trials.rejected;
        // remember how much the explicit step had to shrink; grow back slowly
        self.dt_scale = if step.swept > 0 {
            self.dt_scale
        } else if step.rejected > 0 {
            (self.dt_scale * 0.5f64.powi(step.rejected as i32)).max(1e-6)
        } else {
            (self.dt_scale * 1.25).min(1.0)
        };
        step.max_displacement = (0..n)
            .map(|i| (self.trial[i] - x[i]).length())
            .fold(0.0, f64::max);
        if step.swept == 0 {
            if let Some(acc) = self.relaxed.as_mut() {
                for (a, m) in acc.iter_mut().zip(&self.relax_move) {
                    *a += *m;
                }
            }
        }
        std::mem::swap(x, &mut self.trial);
        if x.iter().any(|q| !q.is_finite()) {
            return Err(FlowError::NonFinite(steps + 1));
        }
        Ok(Outcome::Accepted(step))
    }

    /// The hybrid scheme's choice: explicit unless sweeps have lately done better per unit of
    /// work (a sweep at the second step if none was taken yet), and the other scheme every 8th
    /// step.
    fn hybrid_prefers_explicit(&self, steps: usize) -> bool {
        // the first step is explicit, the first step after it a sweep (unless one already
        // stood in for an explicit step): both rates are known from the second step on, so a
        // settle rule cannot end the run on stalled explicit steps before a sweep was tried
        let prefer_explicit = match (self.rate_explicit, self.rate_sweep) {
            (None, _) => true,
            (Some(_), None) => false,
            (Some(a), Some(b)) => a >= b,
        };
        if steps % 8 == 7 {
            !prefer_explicit
        } else {
            prefer_explicit
        }
    }

    /// Explicit trials from `trials.dt`, halving until one is accepted or `trials.rejected`
    /// exceeds `max_rejected`. The accepted trial is left in `self.trial` (with its gradient).
    #[allow(clippy::too_many_arguments)]
    fn explicit(
        &mut self,
        p: &Problem,
        x: &[DVec3],
        trials: &mut Trials,
        max_rejected: u32,
        dt_nominal: f64,
        e_total: f64,
        round_off: f64,
    ) -> Result<Option<Step>, FlowError> {
        let rejected_before = trials.rejected;
        let mut accepted = None;
        loop {
            let dt = trials.dt;
            {
                let mut trial = std::mem::take(&mut self.trial);
                let this = &*self;
                trial.par_iter_mut().enumerate().for_each(|(i, q)| {
                    *q = x[i] + this.clipped(p.cap, i, dt);
                });
                self.trial = trial;
            }
            if p.relaxation > 0.0 {
                relax(
                    &mut self.trial,
                    p.topo,
                    p.fixed,
                    p.relaxation * (dt / dt_nominal),
                    &mut self.relax_move,
                );
            }
            if faces_ok(x, &self.trial, p.faces) {
                // the gradient comes with the trial energy (the same bits as `energy_of`): an
                // accepted trial needs no second pass for the next step's gradient
                let ec = energy_and_gradient(
                    &self.trial,
                    p.topo,
                    p.faces,
                    p.energy,
                    &mut self.ws,
                    &mut self.grad,
                );
                self.grad_current = false;
                let et = ec + p.fidelity(&self.trial);
                if !et.is_finite() {
                    return Err(FlowError::NonFinite(self.step_no));
                }
                if et < e_total - round_off {
                    self.grad_current = true;
                    self.stars.clear();
                    self.stars.extend_from_slice(self.ws.star_energies());
                    accepted = Some(Step {
                        dt,
                        curvature_energy: ec,
                        energy: et,
                        max_displacement: 0.0,
                        rejected: 0,
                        swept: 0,
                    });
                    break;
                }
            }
            trials.rejected += 1;
            trials.dt *= 0.5;
            if trials.rejected > max_rejected {
                break;
            }
        }
        let work = 1.0
            + (trials.rejected - rejected_before) as f64
            + if accepted.is_some() { 1.0 } else { 0.0 };
        let decrease = accepted.map_or(0.0, |s| (e_total - s.energy) / work);
        self.rate_explicit = Some(ema(self.rate_explicit, decrease));
        Ok(accepted)
    }

    /// A sweep proposing the step of `dt_sweep` (see the module documentation); the result is
    /// left in `self.trial`.
    fn sweep(
        &mut self,
        p: &Problem,
        x: &[DVec3],
        dt_sweep: f64,
        remaining: f64,
        e_total: f64,
        round_off: f64,
    ) -> Result<Option<Step>, FlowError> {
        let n = x.len();
        let coloring = self.coloring.get_or_insert_with(|| {
            let movable: Vec<bool> = (0..n)
                .map(|v| !p.fixed[v] && sweeps_reach(p.topo, v))
                .collect();
            Coloring::new(p.topo, &movable)
        });
        let time_factor = remaining / dt_sweep;
        let (disp, max_factor): (Vec<DVec3>, Vec<f64>) = (0..n)
            .map(|i| {
                let d = clip(self.vel[i] * dt_sweep, p.cap * self.ell[i]);
                let len = d.length();
                let to_cap = if len > 0.0 {
                    p.cap * self.ell[i] / len
                } else {
                    f64::INFINITY
                };
                (d, to_cap.min(time_factor))
            })
            .unzip();
        self.trial.copy_from_slice(x);
        let fid = Fidelity {
            lambda: p.lambda,
            f0: p.f0,
            areas0: p.areas0,
        };
        // the star terms at `x` (from its gradient evaluation), updated to the trial's
        self.trial_stars.clear();
        self.trial_stars.extend_from_slice(&self.stars);
        let stats = sweep(
            &mut self.trial,
            &disp,
            &max_factor,
            &mut self.trust,
            &mut self.trial_stars,
            p.topo,
            p.faces,
            p.energy,
            &fid,
            coloring,
        );
        if stats.moved == 0 {
            return Ok(None);
        }
        // the gradient, the star terms at `x`, the trial's energy and ~7 stars per vertex that
        // tried (the star terms now come with the gradient and the trial's energy from the
        // updated terms, but the choice between the schemes was set with this count)
        let work = 3.0 + 7.0 * stats.tried as f64 / n as f64;
        let ec = energy_from_stars(&self.trial_stars, &self.trial, p.topo, p.faces, p.energy);
        debug_assert_eq!(
            ec.to_bits(),
            energy_of(&self.trial, p.topo, p.faces, p.energy).to_bits()
        );
        let et = ec + p.fidelity(&self.trial);
        if !et.is_finite() {
            return Err(FlowError::NonFinite(self.step_no));
        }
        // every local change is a decrease; the re-summed total must show it too
        self.rate_sweep = Some(ema(self.rate_sweep, (e_total - et).max(0.0) / work));
        if et >= e_total - round_off {
            return Ok(None);
        }
        self.grad_current = false;
        std::mem::swap(&mut self.stars, &mut self.trial_stars);
        Ok(Some(Step {
            dt: dt_sweep * stats.largest_factor,
            curvature_energy: ec,
            energy: et,
            max_displacement: 0.0,
            rejected: 0,
            swept: stats.moved,
        }))
    }
}

/// Largest ring a sweep's try re-evaluates: a vertex next to (or at the centre of) a star of
/// more neighbours moves in explicit steps only. A try re-evaluates every star the vertex is in,
/// so on a fan of `k` triangles around one vertex (a hole closed by a fan, a cap of a cylinder
/// in a CAD export) each of the `k` rim vertices' tries would rebuild the hull of the centre's
/// `k` rays, `O(k² log k)` per sweep; meshes of ordinary triangulations have rings of 3–12.
pub(super) const SWEEP_MAX_VALENCE: usize = 256;

/// Whether sweeps try to move `v`: its star and its neighbours' have at most
/// [`SWEEP_MAX_VALENCE`] neighbours each.
fn sweeps_reach(topo: &Topology, v: usize) -> bool {
    let ring = topo.ring(v);
    ring.len() <= SWEEP_MAX_VALENCE
        && ring
            .iter()
            .all(|&u| topo.ring(u as usize).len() <= SWEEP_MAX_VALENCE)
}

/// `d` shortened to length `lim` if longer.
#[inline]
fn clip(d: DVec3, lim: f64) -> DVec3 {
    let len = d.length();
    if len > lim {
        d * (lim / len)
    } else {
        d
    }
}

/// Rejects steps that flip a triangle (normal turning by more than 90°) or shrink its area
/// below a tenth.
fn faces_ok(old: &[DVec3], new: &[DVec3], faces: &[[u32; 3]]) -> bool {
    faces.par_iter().all(|f| {
        let [a, b, c] = [f[0] as usize, f[1] as usize, f[2] as usize];
        let n0 = (old[b] - old[a]).cross(old[c] - old[a]);
        let n1 = (new[b] - new[a]).cross(new[c] - new[a]);
        let l0 = n0.length();
        if l0 == 0.0 {
            return true;
        }
        n0.dot(n1) > 0.0 && n1.length() > 0.1 * l0
    })
}

/// Tangential relaxation: moves each free interior vertex a fraction `mu` of the way to its
/// ring centroid, within the tangent plane of its ring (Jacobi update, deterministic). `moved`
/// receives each vertex's displacement.
fn relax(p: &mut [DVec3], topo: &Topology, fixed: &[bool], mu: f64, moved: &mut Vec<DVec3>) {
    let faces_normals = {
        let mut n = vec![DVec3::ZERO; p.len()];
        for v in 0..p.len() {
            let r = topo.ring(v);
            let k = r.len();
            if k < 3 || topo.kind[v] != VertexKind::Interior {
                continue;
            }
            let mut acc = DVec3::ZERO;
            for j in 0..k {
                acc += (p[r[j] as usize] - p[v]).cross(p[r[(j + 1) % k] as usize] - p[v]);
            }
            n[v] = acc.normalize_or_zero();
        }
        n
    };
    let src = p.to_vec();
    p.par_iter_mut().enumerate().for_each(|(v, pv)| {
        if fixed[v] || topo.kind[v] != VertexKind::Interior {
            return;
        }
        let r = topo.ring(v);
        let c = r.iter().fold(DVec3::ZERO, |a, &u| a + src[u as usize]) / r.len() as f64;
        let d = c - src[v];
        let nrm = faces_normals[v];
        *pv = src[v] + (d - nrm * d.dot(nrm)) * mu;
    });
    moved.clear();
    moved.extend(p.iter().zip(&src).map(|(a, b)| *a - *b));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn problem<'a>(
        m: &'a crate::Mesh,
        fixed: &'a [bool],
        areas0: &'a [f64],
        descent: Descent,
        relaxation: f64,
    ) -> Problem<'a> {
        Problem {
            topo: m.topology(),
            faces: m.faces(),
            fixed,
            energy: Energy::Tagc,
            area: AreaKind::Barycentric,
            projection: Projection::Normal,
            descent,
            cap: 0.02,
            step_quantile: 0.7,
            relaxation,
            lambda: 0.0,
            f0: m.positions(),
            areas0,
        }
    }

    #[test]
    fn the_relaxation_move_shrinks_with_the_step() {
        let m = shapes::add_normal_noise(&shapes::icosphere(2), 0.2, 5);
        let fixed = vec![false; m.num_vertices()];
        let p = problem(&m, &fixed, &[], Descent::Explicit, 0.5);
        let x = m.positions().to_vec();
        let (mut s, e) = Stepper::new(&p, &x);
        s.velocities(&p, &x);
        let dt0 = s.nominal_dt(&p);
        let relax_part = |s: &mut Stepper, dt: f64| {
            let mut t = Trials { dt, rejected: 0 };
            // max_rejected 0: one trial, accepted or not
            let _ = s.explicit(&p, &x, &mut t, 0, dt0, e, 0.0).unwrap();
            s.relax_move.clone()
        };
        let full = relax_part(&mut s, dt0);
        let half = relax_part(&mut s, dt0 / 2.0);
        let len = |v: &[DVec3]| v.iter().map(|d| d.length()).fold(0.0, f64::max);
        assert!(len(&full) > 0.0);
        let ratio = len(&half) / len(&full);
        assert!((ratio - 0.5).abs() < 0.05, "{ratio}");
    }

    /// A cylinder of `seg` segments and `rings` rows of quads (two triangles each), radius 1,
    /// height 2, each end closed by a fan of `seg` triangles around a centre vertex (as CAD
    /// exports close cylinders). The centres are the last two vertices.
    fn fan_capped_cylinder(seg: usize, rings: usize) -> crate::Mesh {
        let mut v = Vec::new();
        let mut f = Vec::new();
        for r in 0..=rings {
            let z = -1.0 + 2.0 * r as f64 / rings as f64;
            for i in 0..seg {
                let a = std::f64::consts::TAU * i as f64 / seg as f64;
                v.push(DVec3::new(a.cos(), a.sin(), z));
            }
        }
        let id = |r: usize, i: usize| (r * seg + i % seg) as u32;
        for r in 0..rings {
            for i in 0..seg {
                f.push([id(r, i), id(r, i + 1), id(r + 1, i + 1)]);
                f.push([id(r, i), id(r + 1, i + 1), id(r + 1, i)]);
            }
        }
        let (bottom, top) = (v.len() as u32, v.len() as u32 + 1);
        v.push(DVec3::new(0.0, 0.0, -1.0));
        v.push(DVec3::new(0.0, 0.0, 1.0));
        for i in 0..seg {
            f.push([bottom, id(0, i + 1), id(0, i)]);
            f.push([top, id(rings, i), id(rings, i + 1)]);
        }
        crate::Mesh::new(v, f).unwrap()
    }

    #[test]
    fn sweeps_leave_the_stars_of_a_large_fan_to_explicit_steps() {
        let seg = SWEEP_MAX_VALENCE + 20;
        let m = shapes::add_normal_noise(&fan_capped_cylinder(seg, 6), 0.2, 3);
        let t = m.topology();
        let n = m.num_vertices();
        let centres = [n - 2, n - 1];
        let excluded: Vec<bool> = (0..n)
            .map(|v| {
                centres.contains(&v) || centres.iter().any(|&c| t.ring(c).contains(&(v as u32)))
            })
            .collect();
        for (v, &out) in excluded.iter().enumerate() {
            assert_eq!(sweeps_reach(t, v), !out, "vertex {v}");
        }
        let fixed = vec![false; n];
        let p = problem(&m, &fixed, &[], Descent::Sweeps, 0.0);
        let mut x = m.positions().to_vec();
        let (mut s, e) = Stepper::new(&p, &x);
        let Outcome::Accepted(step) = s.step(&p, &mut x, e, 0, f64::INFINITY).unwrap() else {
            panic!("no step");
        };
        assert!(step.swept > 0 && step.energy < e, "{step:?}");
        let p0 = m.positions();
        let moved = |v: usize| x[v] != p0[v];
        assert!((0..n).filter(|&v| excluded[v]).all(|v| !moved(v)));
        assert_eq!(step.swept, (0..n).filter(|&v| moved(v)).count());
        assert!(
            step.swept > (n - 2 * seg - 2) / 2,
            "{} of {n} moved",
            step.swept
        );
    }

    #[test]
    fn a_sweep_that_moves_nothing_falls_back_to_an_explicit_step() {
        let m = shapes::add_normal_noise(&shapes::cube(5), 0.3, 2);
        let fixed = vec![false; m.num_vertices()];
        let p = problem(&m, &fixed, &[], Descent::Sweeps, 0.0);
        let mut x = m.positions().to_vec();
        let (mut s, e) = Stepper::new(&p, &x);
        // every vertex rests: the sweep moves nothing
        s.trust.fill(0.0);
        match s.step(&p, &mut x, e, 0, f64::INFINITY).unwrap() {
            Outcome::Accepted(step) => {
                assert_eq!(step.swept, 0);
                assert!(step.energy < e);
            }
            Outcome::Stationary => panic!("a failed sweep ended the run"),
        }
    }
}
