//! Pluggable denoisers for the benchmark runner, and the mean-curvature-flow baseline.
//!
//! A [`Denoiser`] maps a noisy mesh to a result with the same vertices and faces, at a strength
//! given in the method's own user-facing unit (already relative to the mesh's mean edge length),
//! or at its default. The benchmark sweeps [`Denoiser::strength_grid`] to judge that default.

use crate::flow::mcf::{mean_curvature_flow, McfOptions};
use crate::mesh::Mesh;

/// A denoising method the benchmark can run.
pub trait Denoiser: Sync {
    /// Short name, as given on the command line (e.g. `mcf`).
    fn name(&self) -> String;
    /// Denoises `noisy` at `strength` (`None`: the method's default), keeping vertex order and
    /// faces.
    ///
    /// # Errors
    /// A message saying why the method could not run on this mesh.
    fn run(&self, noisy: &Mesh, strength: Option<f64>) -> Result<Mesh, String>;
    /// The strengths a sweep tries, in increasing order.
    fn strength_grid(&self) -> Vec<f64>;
    /// The default strength with its unit, for tables (e.g. `time 1 edge^2`).
    fn default_strength_label(&self) -> String;
}

/// Mean curvature motion ([`crate::flow::mcf`]); the strength is the flow time relative to the
/// squared mean edge length ([`McfOptions::time`]).
#[derive(Debug, Clone, Default)]
pub struct McfDenoiser {
    /// Options; `time` is replaced by the strength when one is given.
    pub options: McfOptions,
}

impl Denoiser for McfDenoiser {
    fn name(&self) -> String {
        "mcf".into()
    }

    fn run(&self, noisy: &Mesh, strength: Option<f64>) -> Result<Mesh, String> {
        let mut opts = self.options.clone();
        if let Some(s) = strength {
            opts.time = s;
        }
        mean_curvature_flow(noisy, &opts)
            .map(|(m, _)| m)
            .map_err(|e| e.to_string())
    }

    fn strength_grid(&self) -> Vec<f64> {
        vec![0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 5.0]
    }

    fn default_strength_label(&self) -> String {
        format!("time {} edge^2", self.options.time)
    }
}

/// The curvature flows (E20 "tagc", the paper's model, or the naive E19) as a [`Denoiser`]. The
/// strength is the factor of the discrepancy rule: the flow stops when the RMS displacement
/// reaches `strength × σ̂`, σ̂ the noise level estimated from the mesh itself
/// ([`crate::flow::estimate_noise`]); `None` uses the options as given (by default the same rule
/// with factor [`crate::flow::curvature_flow::DEFAULT_DISCREPANCY`]).
#[derive(Debug, Clone, Default)]
pub struct CurvatureFlowDenoiser {
    /// Flow options (the strength is overridden when a strength is given).
    pub options: crate::flow::FlowOptions,
}

impl Denoiser for CurvatureFlowDenoiser {
    fn name(&self) -> String {
        match self.options.energy {
            crate::flow::Energy::Tagc => "tagc".into(),
            crate::flow::Energy::Naive => "naive".into(),
        }
    }

    fn run(&self, noisy: &Mesh, strength: Option<f64>) -> Result<Mesh, String> {
        let mut opts = self.options.clone();
        opts.record_steps = false;
        if let Some(s) = strength {
            opts.strength = crate::flow::Strength::Discrepancy(s);
        }
        crate::flow::curvature_flow(noisy, &opts, &mut |_| true)
            .map(|(m, _)| m)
            .map_err(|e| e.to_string())
    }

    fn strength_grid(&self) -> Vec<f64> {
        vec![0.6, 0.8, 1.0, 1.25, 1.6]
    }

    fn default_strength_label(&self) -> String {
        match self.options.strength {
            crate::flow::Strength::Discrepancy(f) => format!("discrepancy {f} x noise estimate"),
            crate::flow::Strength::Time(t) => format!("time {t} edge^4"),
            crate::flow::Strength::Lambda(l) => format!("lambda {l} / edge^4"),
        }
    }
}
