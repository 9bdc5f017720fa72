//! One module per subcommand: each defines its `Args` and a `run` that prints the library's report.

pub mod bench;
pub mod compare;
pub mod curvature;
pub mod curve;
pub mod demo;
pub mod denoise;
pub mod noise;
pub mod render;
pub mod reproduce;
