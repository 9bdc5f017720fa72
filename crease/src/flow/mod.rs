//! Surface flows: total absolute Gaussian curvature flow (the paper's model), the naive-energy
//! flow it is compared with, and their step control.

pub mod gradient;

pub use gradient::{mesh_energy, mesh_energy_gradient, Energy};
