//! The report returned by the curve flows: energy history, steps, stop reason, timings.

use serde::{Deserialize, Serialize};

/// Why a flow stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The requested stopping time was reached.
    TimeReached,
    /// The total energy stopped changing (relative change below the tolerance).
    Stationary,
    /// The step limit was reached first.
    MaxSteps,
    /// The discrepancy rule: the RMS displacement from the input reached its target
    /// (`discrepancy × σ̂`, level set only).
    Discrepancy,
    /// The progress callback asked to stop ([`super::polygon_flow_with_progress`],
    /// [`super::level_set_flow_with_progress`]); the result is the state it was shown.
    Cancelled,
}

/// One recorded step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Step number (0 = the initial state).
    pub step: usize,
    /// Time reached, in the flow's scaled units (see the flow's doc).
    pub time: f64,
    /// Regularisation energy (eq. 12 for the polygon, `∫Ψ_ε(κ)|∇H(φ)|` for the level set;
    /// the length for the curve-shortening comparison).
    pub energy: f64,
    /// Fidelity term: the polygon's `|Σ Δ Ω|`, the level set's `∫(H(φ) − 1_Ω)²`, in length²;
    /// computed only when λ > 0, and for the polygon only at the steps where the stationarity test
    /// runs (it needs a polygon boolean operation), `None` elsewhere.
    pub fidelity: Option<f64>,
    /// `energy + λ_physical · fidelity` where the fidelity was computed (`energy` when λ = 0).
    pub total: Option<f64>,
}

/// What a curve flow did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveReport {
    /// `"polygon"` or `"levelset"`.
    pub model: String,
    /// Length unit `h` of the scaled times (mean input edge length, or grid spacing).
    pub length_unit: f64,
    /// Steps taken.
    pub steps: usize,
    /// Final time in scaled units.
    pub time: f64,
    /// Why it stopped.
    pub stop_reason: StopReason,
    /// Energy history (the initial state, then every `record_every` steps, and the last step).
    pub history: Vec<StepRecord>,
    /// Vertices of the input.
    pub vertices_in: usize,
    /// Vertices of the result.
    pub vertices_out: usize,
    /// Wall-clock seconds for the whole call.
    pub seconds_total: f64,
    /// Wall-clock seconds spent in the time steps.
    pub seconds_steps: f64,
    /// Wall-clock seconds spent in reinitialisation (level set only).
    pub seconds_reinit: f64,
    /// The discrepancy rule's noise level σ (the estimate σ̂ from the input contour, or the
    /// level given), in units of h; `None` when the strength was set by a time or λ.
    pub noise_estimate: Option<f64>,
    /// The rule's target RMS displacement `discrepancy × σ`, in units of h.
    pub target_displacement: Option<f64>,
    /// RMS normal displacement of the result from the input, `(∫_Γ d₀² ds / |Γ|)^{1/2}` with
    /// `d₀` the input's signed distance (units of h); measured only under the rule.
    pub displacement: Option<f64>,
}

impl CurveReport {
    /// The energy of the first record (the input).
    pub fn initial_energy(&self) -> f64 {
        self.history.first().map_or(f64::NAN, |r| r.energy)
    }
    /// The energy of the last record (the result).
    pub fn final_energy(&self) -> f64 {
        self.history.last().map_or(f64::NAN, |r| r.energy)
    }
}
