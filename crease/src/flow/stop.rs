//! The stopping rules of the curvature flow ([`super::curvature_flow`]), tested in this order:
//! before a step, the step limit and the wall-clock limit; after it (and after the progress
//! callback, which may cancel), the stopping time, the discrepancy rule, the tolerance over the
//! window and the settle rule. A step that cannot be taken ends the run as stationary
//! ([`super::step`]).

use super::curvature_flow::{FlowOptions, StopReason, Strength, SETTLE_WINDOW};

/// The rules of one run, in absolute units.
#[derive(Debug, Clone)]
pub(super) struct StopRules {
    max_steps: usize,
    wall_clock: Option<f64>,
    /// Stopping time `t_end = τ h⁴`.
    pub t_end: Option<f64>,
    /// Target RMS displacement of the discrepancy rule, relative to `h`.
    pub discrepancy: Option<f64>,
    window: usize,
    tolerance: f64,
    settle: Option<f64>,
}

impl StopRules {
    /// The rules of `opts`, with `h4 = h⁴` and the noise level `noise` (relative to `h`).
    pub fn new(opts: &FlowOptions, h4: f64, noise: f64) -> Self {
        let (t_end, discrepancy, settle) = match opts.strength {
            Strength::Time(t) => (Some(t * h4), None, None),
            Strength::Discrepancy(f) => (None, Some(f * noise), None),
            Strength::Settle(f) => (None, None, Some(f)),
            Strength::Lambda(_) => (None, None, None),
        };
        StopRules {
            max_steps: opts.max_steps,
            wall_clock: opts.wall_clock,
            t_end,
            discrepancy,
            window: opts.window,
            tolerance: opts.tolerance,
            settle,
        }
    }

    /// The settle rule's fraction, if it has one.
    pub fn settle(&self) -> Option<f64> {
        self.settle
    }

    /// Settle at `f` instead, if the rules settle ([`FlowOptions::curved_settle`]).
    pub fn curved_settle(&mut self, f: f64) {
        if self.settle.is_some() {
            self.settle = Some(f);
        }
    }

    /// Whether the run is over before it starts (a stopping time or discrepancy target of 0).
    pub fn nothing_to_do(&self) -> Option<StopReason> {
        if self.t_end == Some(0.0) {
            Some(StopReason::TimeReached)
        } else if self.discrepancy == Some(0.0) {
            Some(StopReason::Discrepancy)
        } else {
            None
        }
    }

    /// Time left before the stopping time at time `t` (infinite without one).
    pub fn remaining(&self, t: f64) -> f64 {
        self.t_end.map_or(f64::INFINITY, |te| te - t)
    }

    /// Before a step: `steps` accepted so far, `elapsed` seconds of wall time.
    pub fn before_step(&self, steps: usize, elapsed: impl FnOnce() -> f64) -> Option<StopReason> {
        if steps >= self.max_steps {
            return Some(StopReason::MaxSteps);
        }
        match self.wall_clock {
            Some(limit) if elapsed() >= limit => Some(StopReason::WallClock),
            _ => None,
        }
    }

    /// After a step: at time `t`, RMS displacement `rms` (relative), with the energy after every
    /// step so far (`history[0]` the start). The tolerance rule: `|E_{k−w} − E_k| ≤ tol |E_{k−w}|`
    /// over the window `w`; the settle rule: `E_{k−5} − E_k ≤ f |E_{k−5}|`.
    pub fn after_step(&self, t: f64, rms: f64, history: &[f64]) -> Option<StopReason> {
        if let Some(te) = self.t_end {
            if t >= te * (1.0 - 1e-12) {
                return Some(StopReason::TimeReached);
            }
        }
        if let Some(d) = self.discrepancy {
            if rms >= d {
                return Some(StopReason::Discrepancy);
            }
        }
        let e = *history.last()?;
        if history.len() > self.window {
            let old = history[history.len() - 1 - self.window];
            if (old - e).abs() <= self.tolerance * old.abs().max(1e-300) {
                return Some(StopReason::Converged);
            }
        }
        if let Some(f) = self.settle {
            if history.len() > SETTLE_WINDOW {
                let old = history[history.len() - 1 - SETTLE_WINDOW];
                if old - e <= f * old.abs().max(1e-300) {
                    return Some(StopReason::Converged);
                }
            }
        }
        None
    }

    /// Fraction of the way to the stopping time or the discrepancy target, in `[0, 1]`.
    pub fn fraction(&self, t: f64, rms: f64) -> Option<f64> {
        match (self.t_end, self.discrepancy) {
            (Some(te), _) => Some((t / te).min(1.0)),
            (_, Some(d)) => Some((rms / d).min(1.0)),
            _ => None,
        }
    }
}
