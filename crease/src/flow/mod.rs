//! Surface flows: total absolute Gaussian curvature flow (the paper's model), the naive-energy
//! flow it is compared with, and their step control.

pub mod areas;
pub mod bnf;
pub mod curvature_flow;
pub mod gradient;
pub mod laplacian;
mod local_descent;
pub mod mcf;
pub mod noise_estimate;
pub mod noise_kind;
pub mod normal_spread;
mod step;
mod stop;
pub mod untangle;

pub use areas::AreaKind;
pub use curvature_flow::{
    curvature_flow, init_sigma_s, Descent, FlowError, FlowOptions, FlowReport, Init, Progress,
    Projection, StepRecord, StopReason, Strength, INIT_MIN_SIGMA_S,
};
pub use gradient::{mesh_energy, mesh_energy_gradient, Energy};
pub use noise_estimate::estimate_noise;
