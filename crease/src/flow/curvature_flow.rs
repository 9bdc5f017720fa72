//! Gradient flow of a curvature energy (E20 by default, or the naive E19) with explicit,
//! energy-monitored steps: the paper's surface fairing model (§3.4, eqs. 20–21).
//!
//! ```text
//! dv_i/dt = −(1/A_i) P_i ∂/∂v_i [ E(v) + λ Σ_j A_j |v_j − f_j|² ]
//! ```
//!
//! `A_i` is the vertex area ([`AreaKind`], barycentric by default), `P_i = n_i n_iᵀ` projects on
//! the area-weighted vertex normal (or is the identity with [`Projection::None`]), `f` is the
//! input mesh and `λ ≥ 0` the fidelity weight (the areas in the fidelity term are frozen at their
//! input values, so the term is a fixed quadratic).
//!
//! **Units.** E is scale invariant (radians), so velocities scale like `1/length³`. Every
//! user-facing number is relative to the input's mean edge length `h`: a stopping time `τ` means
//! `t = τ h⁴`; a fidelity weight `λ_user` means `λ = λ_user / h⁴`; the step bound is a fraction of
//! the local edge length. Scaling the input therefore scales the output, whatever the options.
//!
//! **Numbering.** The flow runs on the mesh renumbered in Morton order
//! (`mesh/spatial_order.rs`: vertices by position, faces by centroid) and maps the result
//! back, so that neighbours are near in memory on large scans and the result does not depend on
//! how the input numbers its vertices and faces.
//!
//! **Steps** (`flow/step.rs`). Each explicit step takes the `dt` for which the vertex at the
//! `step_quantile` of `|velocity| / ℓ_i` moves `max_displacement × ℓ_i` (ℓ_i its local mean edge
//! length); faster vertices are clipped to that displacement (a positive per-vertex rescaling, so
//! still a descent direction), and with a stopping time no step goes past it. A step is rejected
//! and `dt` halved while it would increase the energy (so the monitored energy never increases),
//! flip or collapse a triangle, or produce a non-finite coordinate. Where explicit steps stall at
//! the energy's kinks, [`Descent::Hybrid`] uses exact-descent sweeps by independent vertex sets
//! (`flow/local_descent.rs`), choosing between the two by their recent energy decrease per unit
//! of work. In every scheme no vertex moves more than `max_displacement × ℓ_i` in one step (a
//! sweep's trust factor lengthens a move up to that cap, never beyond), and the flow time is the
//! time stepped: no vertex moves further than its velocity times the step's time. Optional
//! tangential relaxation moves each vertex, within its tangent plane, towards the centroid of its
//! ring, which keeps triangles regular without changing the shape to first order; it is part of
//! the explicit step, shortened with it, and so also subject to the descent check.
//!
//! **Stopping** (`flow/stop.rs`). At the stopping time; after `max_steps`; when the relative
//! energy decrease over the last `window` steps falls below `tolerance`; at the wall-clock limit;
//! when no step can be found, neither a sweep nor an explicit step (the flow is stationary to
//! round-off); or, with the automatic rule, when the root mean square displacement from the
//! input reaches `discrepancy × σ̂`, `σ̂` being the noise level the mesh shows
//! ([`super::noise_estimate`]) — the discrepancy principle of ROF denoising. That displacement
//! leaves out the tangential relaxation, which is not denoising.
//!
//! **Fixed vertices.** Boundary and non-manifold vertices are held fixed by default; so are the
//! vertices listed in `pins`. Collapsed (zero-area) triangles are opened before the flow
//! ([`super::untangle::open_collapsed`]); the vertices of any left collapsed are held fixed.

use super::areas::{vertex_areas, AreaKind};
use super::bnf::{bilateral_normal_filter_to_estimated_noise, BnfOptions, BnfReport, BnfStop};
use super::gradient::{energy_of, Energy};
use super::noise_estimate::estimate_noise;
use super::normal_spread::median_adjacent_normal_distance;
use super::step::{Outcome, Problem, Stepper};
use super::stop::StopRules;
use super::untangle::{
    collapse_length, collapsed_faces, untangle, with_collapsed_opened, OpenReport, UntangleReport,
};
use crate::mesh::spatial_order::SpatialOrder;
use crate::mesh::{Mesh, VertexKind};
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// Direction of the vertex velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// Along the area-weighted vertex normal (default).
    #[default]
    Normal,
    /// The full gradient.
    None,
}

/// How each step is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Descent {
    /// Explicit steps of the whole mesh only (the paper's scheme); the run stops as stationary
    /// when no step decreases the energy.
    Explicit,
    /// Explicit steps and sweeps by independent vertex sets (`flow/local_descent.rs`), each step
    /// taking whichever has lately lowered the energy more per unit of work (a sweep also stands
    /// in for an explicit step that fails to decrease the energy, and an explicit step with up to
    /// 30 halvings for a sweep that fails). Work is counted in star evaluations, not seconds, so
    /// the choice is the same on every machine. The scheme of [`FlowOptions::paper`].
    #[default]
    Hybrid,
    /// Every step is a sweep by independent vertex sets; only when a sweep lowers nothing is an
    /// explicit step (with up to 30 halvings) tried before the run stops as stationary.
    Sweeps,
}

/// Where the descent starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Init {
    /// At the input (the paper's flow).
    None,
    /// At the result of bilateral normal filtering ([`crate::flow::bnf`], `σ_s` from the
    /// input's normal spread by [`init_sigma_s`], 10 vertex iterations, the flow's fixed
    /// vertices held) with as many normal iterations, up to [`INIT_MAX_NORMAL_ITERATIONS`], as
    /// the discrepancy principle allows: it stops once the RMS displacement from the input
    /// reaches the estimated noise level σ̂, or on correlated or sparse noise, which σ̂
    /// underestimates, a multiple of the displacement at its first check (where sparse noise
    /// on a curved surface starts the filter again with a wider `σ_s`,
    /// [`crate::flow::noise_kind::NoiseReading::widened_range`], and so does dense noise where
    /// the filter stops on a curved surface,
    /// [`crate::flow::noise_kind::NoiseReading::widened_range_at_stop`]; and on correlated
    /// noise, where strong white noise widened `σ_s`, or on white noise with a correlated part,
    /// a run with the narrow kernel is kept instead on a part of flat pieces: from the input
    /// for every iteration on correlated and partly correlated noise, continuing from the run
    /// to the target on strong white noise,
    /// [`crate::flow::noise_kind::NoiseReading::narrowed_range`],
    /// [`crate::flow::noise_kind::NoiseReading::narrow_run`])
    /// ([`crate::flow::bnf::bilateral_normal_filter_to_estimated_noise`],
    /// [`crate::flow::noise_kind`]); then the triangles left
    /// turned over are unfolded ([`crate::flow::untangle`]). Used when it lowers E20; otherwise
    /// the descent starts at the input (default).
    #[default]
    Bnf,
}

/// How the strength of the flow is set.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", tag = "rule", content = "value")]
pub enum Strength {
    /// Descend until the energy settles: stop when it fell by less than this fraction over the
    /// last [`SETTLE_WINDOW`] steps. The default with [`Init::Bnf`], where the initialisation
    /// has removed the noise and the descent only has to reach the nearby minimum of E20.
    Settle(f64),
    /// Run until the flow time `τ` (relative, `t / h⁴`), no fidelity. The flow time is the sum
    /// of the steps' times in every scheme: an explicit step's `dt`; a sweep's largest
    /// per-vertex time, its proposal's `dt` times the trust factor the vertex used.
    Time(f64),
    /// Fidelity weight `λ_user` (`λ = λ_user / h⁴`) and descent to a stationary state.
    Lambda(f64),
    /// The automatic rule: stop when the RMS displacement from the input reaches
    /// `factor × σ̂` (the estimated noise level).
    Discrepancy(f64),
}

/// Options of [`curvature_flow`].
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FlowOptions {
    /// Energy to descend. Default: [`Energy::Tagc`] (E20).
    pub energy: Energy,
    /// Where the descent starts. Default [`Init::Bnf`]. Fidelity, RMS displacement and the
    /// discrepancy rule are always measured from the input, not from the starting point.
    pub init: Init,
    /// Strength. Default: `Strength::Settle(DEFAULT_SETTLE)`; the paper's flow from the input
    /// ([`FlowOptions::paper`]) uses `Strength::Discrepancy(DEFAULT_DISCREPANCY)`.
    pub strength: Strength,
    /// The settle fraction used instead of [`Strength::Settle`]'s where the [`Init::Bnf`] start
    /// read a curved surface and widened its range kernel ([`BnfReport::widened_from`]); `None`
    /// keeps the strength's fraction everywhere (as when a fraction is asked for). Only a
    /// settle rule is affected. Default `Some(CURVED_SETTLE)`.
    #[serde(default)]
    pub curved_settle: Option<f64>,
    /// The cap: largest displacement of a vertex in one step, as a fraction of its local mean
    /// edge length `ℓ_i` before the step, in every scheme (a sweep's trust factor lengthens a
    /// move up to the cap, never beyond; tangential relaxation comes on top). Default 0.02.
    pub max_displacement: f64,
    /// How steps are taken. Default [`Descent::Hybrid`] (also the scheme of
    /// [`FlowOptions::paper`]). After the filtering start, explicit steps of the whole mesh
    /// stall at the kinks the filter leaves (their trials are halved down to moves of 0.002
    /// of an edge); the sweeps keep lowering E20 there. On the 31 shared pairs the hybrid
    /// descent to a 5% settle reaches a lower E20 than explicit steps to a 1% settle on every
    /// one, and better normals on average at every noise level (1.80 / 2.60 / 3.59° → 1.80 /
    /// 2.57 / 3.46°); a sweep costs about 4× an explicit step, so runs take about 2× longer on
    /// meshes of 5–25k vertices (where explicit steps settle in a few) and 1.2× at 100k–1M.
    pub descent: Descent,
    /// Which vertex sets the step: `dt` is chosen so that the vertex at this quantile of
    /// `|velocity| / ℓ_i` moves `max_displacement × ℓ_i`, and faster vertices are clipped to
    /// that displacement (a positive per-vertex rescaling of the velocity, so still a descent
    /// direction). 1.0 gives plain explicit steps bounded by the fastest vertex. Default 0.7.
    pub step_quantile: f64,
    /// Maximum number of accepted steps. Default 1000.
    pub max_steps: usize,
    /// Stop when the energy fell by less than this fraction over the last `window` steps.
    /// Default 1e-6.
    pub tolerance: f64,
    /// Window (steps) of the tolerance test. Default 50.
    pub window: usize,
    /// Wall-clock limit in seconds (`None`: no limit). Default `None`.
    pub wall_clock: Option<f64>,
    /// Vertex areas. Default barycentric.
    pub area: AreaKind,
    /// Velocity direction. Default normal.
    pub projection: Projection,
    /// Tangential relaxation per explicit step of the nominal length, as a fraction `μ` of the
    /// way to the ring centroid (0 = off): a step shortened to `dt` relaxes `μ dt / dt₀`. It does
    /// not count towards the discrepancy rule's displacement. Default 0.
    pub relaxation: f64,
    /// Hold boundary and non-manifold vertices fixed. Default true.
    pub fix_boundary: bool,
    /// Further vertices held fixed (0-based indices). Default none.
    pub pins: Vec<u32>,
    /// Record one [`StepRecord`] per accepted step in the report. Default true.
    pub record_steps: bool,
}

/// Default factor of the discrepancy rule.
pub const DEFAULT_DISCREPANCY: f64 = 1.0;

/// Default relative energy decrease of [`Strength::Settle`]: 5% over [`SETTLE_WINDOW`] steps
/// of the default hybrid descent (its sweeps lower the energy in fewer, larger steps; with
/// explicit steps only, 1% was the default: `descent: Explicit, strength: Settle(0.01)`).
/// Measured on the shared and development pairs: 3% gave averages within 1% of 5%, and 13%
/// more time on a 104k-vertex part.
pub const DEFAULT_SETTLE: f64 = 5e-2;

/// Default [`FlowOptions::curved_settle`]: 10% over [`SETTLE_WINDOW`] steps where the start read
/// a curved surface, where lower E20 lies towards developable pieces, which a doubly curved
/// ground truth is not, so that the descent's last steps there gain little. Measured on the
/// 237 tuning pairs (72
/// development, 31 shared, 134 held out): on the 61 whose start widened its kernel (fertility,
/// rocker-arm, sharp_sphere, spot, armadillo, and white noise at σ ≥ 0.45 in random directions)
/// the mean angle went 7.507° → 7.447° (42 pairs better, 17 worse) in 24% less time; on the
/// other 176 the same fraction would be worse (3.961° → 3.997°), so they keep
/// [`DEFAULT_SETTLE`].
pub const CURVED_SETTLE: f64 = 0.1;

/// Most normal iterations of the [`Init::Bnf`] initialisation.
pub const INIT_MAX_NORMAL_ITERATIONS: usize = 40;

/// Smallest range parameter `σ_s` of the [`Init::Bnf`] initialisation (see [`init_sigma_s`]).
pub const INIT_MIN_SIGMA_S: f64 = 0.35;

/// Offset between the input's normal spread and the [`Init::Bnf`] range parameter (see
/// [`init_sigma_s`]).
pub const INIT_SPREAD_OFFSET: f64 = 0.1;

/// Most passes of the opening of collapsed faces before the flow
/// ([`super::untangle::open_collapsed`]).
pub const OPEN_COLLAPSED_PASSES: usize = 10;

/// Most passes of the unfolding after the [`Init::Bnf`] filter ([`crate::flow::untangle`]).
pub const INIT_UNTANGLE_PASSES: usize = 10;

/// The range parameter of the [`Init::Bnf`] filter for an input whose median distance between
/// the unit normals of edge-adjacent faces is `spread`
/// ([`crate::flow::normal_spread::median_adjacent_normal_distance`]):
///
/// ```text
/// σ_s = max(INIT_MIN_SIGMA_S, spread − INIT_SPREAD_OFFSET) = max(0.35, s − 0.1)
/// ```
///
/// Why: the range kernel keeps apart normals further than about `σ_s` from each other. With
/// Gaussian noise up to 0.3 of the mean edge length the spread is 0.16–0.48, and 0.35 was the best
/// single value over the 31 shared benchmark pairs (1.94° / 2.70° / 3.68° mean at σ = 0.1 / 0.2 /
/// 0.3, against 2.08° / 3.53° / 7.20° with 0.2 and 2.79° / 3.69° / 4.61° with 0.5). Stronger noise
/// (spread 0.6 at σ = 0.5, 0.72 at σ = 0.7) makes neighbouring normals differ by more than 0.35,
/// so the filter keeps the noise as if it were detail: on fandisk, a block and the sharp sphere at
/// σ = 0.7 the result's mean angle was 21.5° / 17.9° / 30.7° with 0.35 and 14.6° / 13.5° / 18.7°
/// with this rule. Weaker noise never goes below 0.35: on spatially correlated or sparse
/// (impulsive) noise the spread is small (0.08–0.2) and a small `σ_s` keeps the noise's bumps.
pub fn init_sigma_s(spread: f64) -> f64 {
    (spread - INIT_SPREAD_OFFSET).max(INIT_MIN_SIGMA_S)
}

/// Window (steps) of [`Strength::Settle`].
pub const SETTLE_WINDOW: usize = 5;

impl FlowOptions {
    /// The paper's flow: from the input, stopped by the discrepancy rule, with the hybrid
    /// explicit-and-sweeps steps (the default before the initialisation existed).
    pub fn paper() -> Self {
        FlowOptions {
            init: Init::None,
            strength: Strength::Discrepancy(DEFAULT_DISCREPANCY),
            descent: Descent::Hybrid,
            ..Default::default()
        }
    }
}

impl Default for FlowOptions {
    fn default() -> Self {
        FlowOptions {
            energy: Energy::Tagc,
            init: Init::Bnf,
            strength: Strength::Settle(DEFAULT_SETTLE),
            curved_settle: Some(CURVED_SETTLE),
            max_displacement: 0.02,
            descent: Descent::Hybrid,
            step_quantile: 0.7,
            max_steps: 1000,
            tolerance: 1e-6,
            window: 50,
            wall_clock: None,
            area: AreaKind::Barycentric,
            projection: Projection::Normal,
            relaxation: 0.0,
            fix_boundary: true,
            pins: Vec::new(),
            record_steps: true,
        }
    }
}

/// Why the flow stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The stopping time was reached.
    TimeReached,
    /// `max_steps` accepted steps were taken.
    MaxSteps,
    /// The relative energy change over the window fell below the tolerance (or, with
    /// [`Strength::Settle`], below its fraction over its window).
    Converged,
    /// The wall-clock limit was reached.
    WallClock,
    /// The discrepancy rule was met (RMS displacement reached the target).
    Discrepancy,
    /// No admissible step decreases the energy (neither a sweep, in the schemes that sweep, nor
    /// an explicit step with up to 30 halvings): stationary to round-off.
    Stationary,
    /// Nothing can move (every vertex fixed, or no interior vertex).
    NothingToMove,
    /// Stopped by the caller's progress callback.
    Cancelled,
}

/// One accepted step.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
pub struct StepRecord {
    /// Step number (1-based).
    pub step: usize,
    /// Flow time after the step, relative (`t / h⁴`).
    pub time: f64,
    /// Energy after the step (curvature energy plus fidelity), radians.
    pub energy: f64,
    /// Curvature energy alone after the step.
    pub curvature_energy: f64,
    /// Step size, relative (`dt / h⁴`).
    pub dt: f64,
    /// Largest vertex displacement of the step, relative to the mean edge length.
    pub max_displacement: f64,
    /// RMS displacement from the input, relative to the mean edge length, leaving out the
    /// tangential relaxation (the discrepancy rule's measure).
    pub rms_displacement: f64,
    /// Rejected trial steps before this one was accepted.
    pub rejected: u32,
    /// Vertices moved by an independent-set sweep (0 for an explicit step).
    pub swept: usize,
}

/// What a flow run did.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct FlowReport {
    /// The options used.
    pub options: FlowOptions,
    /// Mean edge length `h` of the input (the unit of all relative quantities).
    pub mean_edge_length: f64,
    /// Estimated noise level of the input, relative to `h`.
    pub noise_estimate: f64,
    /// Target RMS displacement of the discrepancy rule, relative to `h` (if that rule is used).
    pub discrepancy_target: Option<f64>,
    /// Curvature energy of the input.
    pub energy_initial: f64,
    /// The initialisation used (`None` also when [`Init::Bnf`] was asked for but did not lower
    /// the energy).
    pub init_used: Init,
    /// Curvature energy where the descent started (after the initialisation).
    pub energy_start: f64,
    /// Wall time of the initialisation, seconds.
    pub init_seconds: f64,
    /// The initialisation's report (range parameter and normal iterations chosen, displacement at
    /// each check).
    pub init_report: Option<BnfReport>,
    /// The unfolding of the initialisation's result (folded faces before and after).
    pub init_untangle: Option<UntangleReport>,
    /// The opening of the input's collapsed faces before the flow
    /// ([`super::untangle::open_collapsed`]; `None`
    /// when it had none). Fidelity and displacement are measured from the opened input.
    #[serde(default)]
    pub collapsed: Option<OpenReport>,
    /// The settle rule's fraction ([`Strength::Settle`], or [`FlowOptions::curved_settle`] on a
    /// curved surface), `None` without a settle rule.
    #[serde(default)]
    pub settle: Option<f64>,
    /// Curvature energy of the output.
    pub energy_final: f64,
    /// Accepted steps.
    pub steps_taken: usize,
    /// Flow time reached, relative.
    pub time: f64,
    /// Why it stopped.
    pub stop_reason: StopReason,
    /// Number of vertices held fixed.
    pub fixed_vertices: usize,
    /// Wall time in seconds.
    pub seconds: f64,
    /// Per-step records (if `record_steps`).
    pub steps: Vec<StepRecord>,
}

/// Progress information passed to the callback after every accepted step.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Accepted steps so far.
    pub step: usize,
    /// The current iterate (positions after this step, in the input's units and vertex order).
    pub positions: &'a [DVec3],
    /// RMS displacement of the free vertices from the input, relative to the mean edge length.
    pub rms_displacement: f64,
    /// Flow time reached, relative (`t / h⁴`).
    pub time: f64,
    /// Maximum number of steps.
    pub max_steps: usize,
    /// Current total energy.
    pub energy: f64,
    /// Fraction of the way to the stopping criterion, when one can be estimated (time or
    /// discrepancy), in `[0, 1]`.
    pub fraction: Option<f64>,
    /// The run's noise estimate σ̂ ([`FlowReport::noise_estimate`]), relative to the mean edge
    /// length: the discrepancy rule stops at a multiple of it.
    pub noise_estimate: f64,
}

/// Errors of the flow.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// An option is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The mesh has no edges, so there is no length scale.
    #[error("the mesh has no edge of positive length (no length scale)")]
    NoEdges,
    /// A non-finite value appeared (nothing is returned).
    #[error("the flow produced a non-finite value at step {0}")]
    NonFinite(usize),
    /// A pinned vertex index is out of range.
    #[error("pinned vertex {0} does not exist (the mesh has {1} vertices)")]
    PinOutOfRange(u32, usize),
}

fn validate(o: &FlowOptions) -> Result<(), FlowError> {
    let bad = |s: &str| Err(FlowError::InvalidOption(s.to_string()));
    if !(o.max_displacement > 0.0 && o.max_displacement <= 0.5) {
        return bad("max_displacement must be in (0, 0.5]");
    }
    match o.strength {
        Strength::Time(t) if !(t.is_finite() && t >= 0.0) => return bad("time must be >= 0"),
        Strength::Lambda(l) if !(l.is_finite() && l > 0.0) => return bad("lambda must be > 0"),
        Strength::Discrepancy(f) if !(f.is_finite() && f > 0.0) => {
            return bad("discrepancy factor must be > 0")
        }
        Strength::Settle(f) if !(f.is_finite() && f > 0.0 && f < 1.0) => {
            return bad("settle fraction must be in (0, 1)")
        }
        _ => {}
    }
    if let Some(f) = o.curved_settle {
        if !(f.is_finite() && f > 0.0 && f < 1.0) {
            return bad("curved settle fraction must be in (0, 1)");
        }
    }
    if o.tolerance.is_nan() || o.tolerance < 0.0 || o.window == 0 {
        return bad("tolerance must be >= 0 and window >= 1");
    }
    if !(o.step_quantile > 0.0 && o.step_quantile <= 1.0) {
        return bad("step_quantile must be in (0, 1]");
    }
    if !(0.0..=1.0).contains(&o.relaxation) {
        return bad("relaxation must be in [0, 1]");
    }
    Ok(())
}

/// Runs the flow from `mesh` and returns the result and a report. `progress` is called after
/// every accepted step (and, with step 0, after every iteration of the filtering start);
/// returning `false` stops the run ([`StopReason::Cancelled`]) and returns the iterate reached:
/// during the start, the vertices its filter fitted at its last check, unfolded and kept if
/// they lower the energy, as a finished start is (the input before its first check).
///
/// # Errors
/// [`FlowError`] for invalid options, a mesh without edges, an out-of-range pin, or a non-finite
/// value (then nothing is returned).
pub fn curvature_flow(
    mesh: &Mesh,
    opts: &FlowOptions,
    progress: &mut dyn FnMut(&Progress) -> bool,
) -> Result<(Mesh, FlowReport), FlowError> {
    validate(opts)?;
    // Run on the input scaled by 2^-k into a unit box ([`Mesh::pow2_normalised`]): every
    // quantity of the flow is relative to the mean edge length, so the result is the unscaled
    // run's, scaled back exactly, and no velocity (∝ 1/ℓ³) under- or overflows at any scale.
    // And run it renumbered in spatial order ([`SpatialOrder`]): on a large mesh in a scattered
    // file order every pass would wait on memory.
    let (unit, k) = mesh.pow2_normalised();
    let ordered = SpatialOrder::of(&unit);
    drop(unit);
    let inner_opts = FlowOptions {
        pins: ordered.to_new(&opts.pins),
        ..opts.clone()
    };
    let back = |p: &[DVec3]| -> Vec<DVec3> {
        let mut p = ordered.values_to_old(p);
        if k != 0 {
            p.par_iter_mut()
                .for_each(|q| *q = crate::mesh::scale::scale_point_pow2(*q, k));
        }
        p
    };
    let mut cb = |p: &Progress| {
        let positions = back(p.positions);
        progress(&Progress {
            positions: &positions,
            ..*p
        })
    };
    let (out, mut report) = flow_on(&ordered.mesh, &inner_opts, &mut cb)?;
    report.options = opts.clone();
    if let Some(init) = report.init_report.as_mut() {
        let mut pins = ordered.to_old(&init.options.pins);
        pins.sort_unstable();
        init.options.pins = pins;
    }
    report.mean_edge_length = crate::mesh::scale_pow2(report.mean_edge_length, k);
    let mut result = mesh.clone();
    result.set_positions(back(out.positions()));
    Ok((result, report))
}

/// Whether the flow has nothing to move: every vertex held (`fixed`), or no interior vertex
/// (the stars the energy moves). The run then stops at once ([`StopReason::NothingToMove`]).
pub(crate) fn nothing_to_move(topo: &crate::mesh::Topology, fixed: &[bool]) -> bool {
    fixed.iter().all(|&x| x) || topo.kind.iter().all(|k| *k != VertexKind::Interior)
}

/// [`curvature_flow`] on coordinates of moderate size: the fixed vertices, the rules, the
/// initialisation, then steps ([`super::step`]) until a stopping rule ([`super::stop`]) holds.
fn flow_on(
    mesh: &Mesh,
    opts: &FlowOptions,
    progress: &mut dyn FnMut(&Progress) -> bool,
) -> Result<(Mesh, FlowReport), FlowError> {
    let start = Instant::now();
    let topo = mesh.topology();
    let faces = mesh.faces();
    let n = mesh.num_vertices();
    let h = mesh.mean_edge_length();
    if h.is_nan() || h <= 0.0 {
        return Err(FlowError::NoEdges);
    }
    let h4 = h.powi(4);
    let held = mesh
        .topology()
        .held_vertices(opts.fix_boundary, &opts.pins)
        .map_err(|pv| FlowError::PinOutOfRange(pv, n))?;
    // collapsed faces are opened first: the flow is not defined on them
    let h_collapse = collapse_length(mesh);
    let opened = with_collapsed_opened(mesh, &held, h_collapse, OPEN_COLLAPSED_PASSES);
    let collapsed = opened.as_ref().map(|(_, r)| *r);
    let mesh = opened.as_ref().map_or(mesh, |(m, _)| m);
    let f0: Vec<DVec3> = mesh.positions().to_vec();
    // the opening's count says whether any face is left collapsed (none without an opening)
    let fixed = match collapsed {
        Some(r) if r.collapsed_after > 0 => fixed_vertices(mesh, held, h_collapse),
        _ => held,
    };
    let fixed_count = fixed.iter().filter(|&&x| x).count();

    let noise = estimate_noise(mesh) / h;
    let mut rules = StopRules::new(opts, h4, noise);
    let lambda = match opts.strength {
        Strength::Lambda(l) => l / h4,
        _ => 0.0,
    };
    let mut areas0 = Vec::new();
    vertex_areas(&f0, faces, opts.area, &mut areas0);
    let problem = Problem {
        topo,
        faces,
        fixed: &fixed,
        energy: opts.energy,
        area: opts.area,
        projection: opts.projection,
        descent: opts.descent,
        cap: opts.max_displacement,
        step_quantile: opts.step_quantile,
        relaxation: opts.relaxation,
        lambda,
        f0: &f0,
        areas0: &areas0,
    };
    let e_curv0 = energy_of(&f0, topo, faces, opts.energy);
    let mut report = FlowReport {
        options: opts.clone(),
        mean_edge_length: h,
        noise_estimate: noise,
        discrepancy_target: rules.discrepancy,
        energy_initial: e_curv0,
        init_used: Init::None,
        energy_start: e_curv0,
        init_seconds: 0.0,
        init_report: None,
        init_untangle: None,
        collapsed,
        settle: rules.settle(),
        energy_final: e_curv0,
        steps_taken: 0,
        time: 0.0,
        stop_reason: StopReason::MaxSteps,
        fixed_vertices: fixed_count,
        seconds: 0.0,
        steps: Vec::new(),
    };
    if nothing_to_move(topo, &fixed) {
        report.stop_reason = StopReason::NothingToMove;
        report.seconds = start.elapsed().as_secs_f64();
        return Ok((mesh.clone(), report));
    }
    let nothing_to_do = rules.nothing_to_do();

    // the starting point
    let mut x = f0.clone();
    if opts.init == Init::Bnf && nothing_to_do.is_none() {
        let t0 = Instant::now();
        let mut cancelled = false;
        let (start_point, init_report, init_untangle) = initialise(
            mesh,
            &fixed,
            noise * h,
            e_curv0,
            opts.energy,
            &mut |pos: &[DVec3]| {
                let go = progress(&Progress {
                    step: 0,
                    positions: pos,
                    rms_displacement: 0.0,
                    time: 0.0,
                    max_steps: opts.max_steps,
                    energy: e_curv0,
                    fraction: None,
                    noise_estimate: noise,
                });
                cancelled |= !go;
                go
            },
        );
        report.init_report = init_report;
        report.init_untangle = init_untangle;
        if cancelled {
            // the filter's iterate where it was stopped, if it is a start the descent would
            // take (no collapsed face, a lower energy); the input otherwise
            report.stop_reason = StopReason::Cancelled;
            report.init_seconds = t0.elapsed().as_secs_f64();
            let mut out = mesh.clone();
            if let Some(start) = start_point {
                report.init_used = Init::Bnf;
                report.energy_start = energy_of(&start, topo, faces, opts.energy);
                report.energy_final = report.energy_start;
                out.set_positions(start);
            }
            report.seconds = start.elapsed().as_secs_f64();
            return Ok((out, report));
        }
        if let Some(start) = start_point {
            x = start;
            report.init_used = Init::Bnf;
        }
        report.init_seconds = t0.elapsed().as_secs_f64();
        let curved = report
            .init_report
            .as_ref()
            .is_some_and(|r| r.widened_from.is_some());
        if let (true, Some(f)) = (curved, opts.curved_settle) {
            rules.curved_settle(f);
        }
    }
    report.settle = rules.settle();
    let (mut stepper, e_curv_start) = Stepper::new(&problem, &x);
    report.energy_start = e_curv_start;
    report.energy_final = e_curv_start;
    if let Some(reason) = nothing_to_do {
        report.stop_reason = reason;
        report.seconds = start.elapsed().as_secs_f64();
        return Ok((mesh.clone(), report));
    }

    // the steps
    let mut e_curv = e_curv_start;
    let mut e_total = e_curv + problem.fidelity(&x);
    let mut t = 0.0f64;
    let mut history: Vec<f64> = vec![e_total];
    let mut steps = 0usize;
    let moving = n - fixed_count;
    loop {
        if let Some(reason) = rules.before_step(steps, || start.elapsed().as_secs_f64()) {
            report.stop_reason = reason;
            break;
        }
        let step = match stepper.step(&problem, &mut x, e_total, steps, rules.remaining(t))? {
            Outcome::Accepted(step) => step,
            Outcome::Stationary => {
                report.stop_reason = StopReason::Stationary;
                break;
            }
        };
        steps += 1;
        t += step.dt;
        e_curv = step.curvature_energy;
        e_total = step.energy;
        history.push(e_total);
        let rms = rms_displacement(&x, &f0, stepper.relaxed(), moving) / h;
        if opts.record_steps {
            report.steps.push(StepRecord {
                step: steps,
                time: t / h4,
                energy: e_total,
                curvature_energy: e_curv,
                dt: step.dt / h4,
                max_displacement: step.max_displacement / h,
                rms_displacement: rms,
                rejected: step.rejected,
                swept: step.swept,
            });
        }
        if !progress(&Progress {
            step: steps,
            positions: &x,
            rms_displacement: rms,
            time: t / h4,
            max_steps: opts.max_steps,
            energy: e_total,
            fraction: rules.fraction(t, rms),
            noise_estimate: noise,
        }) {
            report.stop_reason = StopReason::Cancelled;
            break;
        }
        if let Some(reason) = rules.after_step(t, rms, &history) {
            report.stop_reason = reason;
            break;
        }
    }
    report.energy_final = e_curv;
    report.steps_taken = steps;
    report.time = t / h4;
    report.seconds = start.elapsed().as_secs_f64();
    let mut out = mesh.clone();
    out.set_positions(x);
    Ok((out, report))
}

/// The vertices held fixed: `held` (isolated ones; boundary and non-manifold ones with
/// `fix_boundary`; the pins) and the vertices of collapsed triangles ([`collapsed_faces`]: those
/// [`with_collapsed_opened`] left collapsed, when all their vertices are held or the passes ran
/// out).
fn fixed_vertices(mesh: &Mesh, mut held: Vec<bool>, h: f64) -> Vec<bool> {
    for (f, c) in mesh
        .faces()
        .iter()
        .zip(collapsed_faces(mesh.positions(), mesh.faces(), h))
    {
        if c {
            for &v in f {
                held[v as usize] = true;
            }
        }
    }
    held
}

/// The discrepancy rule's displacement: `√(Σ_i |x_i − f_i − r_i|² / m)` over the `m` free
/// vertices, `r_i` the accumulated tangential relaxation (which is not denoising; none without
/// relaxation). Absolute.
fn rms_displacement(x: &[DVec3], f0: &[DVec3], relaxed: Option<&[DVec3]>, moving: usize) -> f64 {
    let sum = match relaxed {
        None => x
            .iter()
            .zip(f0)
            .map(|(a, b)| (*a - *b).length_squared())
            .sum::<f64>(),
        Some(r) => x
            .iter()
            .zip(f0)
            .zip(r)
            .map(|((a, b), r)| (*a - *b - *r).length_squared())
            .sum::<f64>(),
    };
    (sum / moving as f64).sqrt()
}

/// The [`Init::Bnf`] starting point: bilateral normal filtering of `mesh` to its noise level
/// with the range parameter of [`init_sigma_s`] and the flow's fixed vertices held, then the
/// unfolding of the faces it left turned over ([`untangle`]). Kept only if every coordinate is
/// finite, no triangle of positive area has collapsed to (near) zero area, and E20 is lower than
/// the input's `e_input` (so the energy never increases from the input to the output). `None`
/// otherwise, or when `go` cancels. A triangle may turn over relative to the input: on noisy
/// scans many input triangles are themselves folded, and the filter and the unfolding undo that.
fn initialise(
    mesh: &Mesh,
    fixed: &[bool],
    noise: f64,
    e_input: f64,
    energy: Energy,
    go: &mut dyn FnMut(&[DVec3]) -> bool,
) -> (
    Option<Vec<DVec3>>,
    Option<BnfReport>,
    Option<UntangleReport>,
) {
    let pins: Vec<u32> = (0..fixed.len())
        .filter(|&i| fixed[i])
        .map(|i| i as u32)
        .collect();
    let bnf_opts = BnfOptions {
        pins,
        normal_iterations: INIT_MAX_NORMAL_ITERATIONS,
        sigma_s: init_sigma_s(median_adjacent_normal_distance(mesh)),
        ..BnfOptions::default()
    };
    let Ok((mut out, report)) = bilateral_normal_filter_to_estimated_noise(
        mesh,
        &bnf_opts,
        noise,
        &mut |p| go(p.positions),
    ) else {
        return (None, None, None);
    };
    // cancelled: the filter's iterate so far (the vertices fitted at its last check; none
    // before its first, the input is then the iterate), unfolded and checked as a finished
    // start is, is the run's current iterate
    let cancelled_unfitted = report.stop == BnfStop::Cancelled && report.checks.is_empty();
    if (report.stop != BnfStop::Completed && report.stop != BnfStop::Cancelled)
        || cancelled_unfitted
    {
        return (None, Some(report), None);
    }
    let mut positions = out.positions().to_vec();
    let unfolded = untangle(
        &mut positions,
        mesh.faces(),
        mesh.topology(),
        fixed,
        INIT_UNTANGLE_PASSES,
    );
    out.set_positions(positions);
    let start = accept_start(mesh, &out, &report, e_input, energy);
    (start, Some(report), Some(unfolded))
}

/// The checks of [`initialise`] on its result.
fn accept_start(
    mesh: &Mesh,
    out: &Mesh,
    report: &BnfReport,
    e_input: f64,
    energy: Energy,
) -> Option<Vec<DVec3>> {
    if report.stop != BnfStop::Completed && report.stop != BnfStop::Cancelled {
        return None;
    }
    let start = out.positions();
    let h = collapse_length(mesh);
    let collapsed = mesh.faces().par_iter().any(|f| {
        let [a, b, c] = [f[0] as usize, f[1] as usize, f[2] as usize];
        let p = mesh.positions();
        let before = (p[b] - p[a]).cross(p[c] - p[a]).length();
        let after = (start[b] - start[a]).cross(start[c] - start[a]).length();
        before > 0.0 && after <= 1e-8 * h * h
    });
    if collapsed || start.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let e = energy_of(start, mesh.topology(), mesh.faces(), energy);
    let round_off = 1e-12 * e_input.abs().max(1.0);
    (e.is_finite() && e < e_input - round_off).then(|| start.to_vec())
}
