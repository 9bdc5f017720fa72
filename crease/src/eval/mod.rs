//! Measuring quality: seeded noise, metrics against a ground truth (mean normal angle, Ev, RMS,
//! Hausdorff, volume change), and a benchmark runner over pairs of noisy and clean meshes with
//! pluggable denoisers.
//!
//! - [`noise`]: Gaussian noise along normals or random directions, optionally impulsive.
//! - [`metrics`]: [`metrics::compare`] and its [`metrics::Comparison`].
//! - [`closest_point`], [`bvh`], [`nearest`]: nearest points on triangles, the bounding-volume
//!   hierarchy and the vertex and surface indexes built on it.
//! - [`denoiser`]: the registry of denoising methods ([`denoiser::Method`], [`denoiser::denoise`]).
//! - [`bench`](mod@bench): the pairs CSV and the benchmark runner.

pub mod bench;
pub mod bvh;
pub mod closest_point;
pub mod denoiser;
pub mod metrics;
pub mod nearest;
pub mod noise;

pub use bench::{run_bench, BenchOptions, BenchReport, Pair};
pub use denoiser::{denoise, find, methods, DenoiseError, Method, OptionMap, Output, Request};
pub use metrics::{compare, Comparison};
pub use noise::{add_noise, NoiseDirection, NoiseOptions};
