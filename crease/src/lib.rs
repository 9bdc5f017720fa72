//! # crease
//!
//! Feature-preserving denoising of triangle meshes and planar curves by *total absolute
//! curvature*: the geometry analogue of total-variation (ROF) image denoising, after Elsey &
//! Esedoglu, *Analogue of the Total Variation Denoising Model in the Context of Geometry
//! Processing*, Multiscale Model. Simul. 7(4), 2009.
//!
//! Every convex shape has the least total absolute curvature (2π for curves, 4π for surfaces),
//! whether it is smooth or has corners; so a flow that lowers it removes noise without rounding
//! creases and corners, and without shrinking the shape.
//!
//! Modules:
//! - [`mesh`]: indexed triangle mesh, topology, file formats.
//! - [`curvature`]: the paper's discrete curvatures (angle defect, Banchoff–Kühnel |κ|).
//! - [`flow`]: the surface flows (total absolute Gaussian curvature, the naive energy, mean
//!   curvature motion) and their step control.
//! - [`curve`]: the planar models (polygon and level set); their file formats (`curve::io`)
//!   with the `curve-io` feature.
//! - [`eval`]: noise and quality metrics.
//! - `render`: pictures and plots (the `render` feature).
//! - [`shapes`]: procedural test shapes.

//!
//! Cargo features (both on by default): `render` (the renderer, colour maps, plots and the
//! paper's figures) and `curve-io` (SVG, CSV and PNG curve files). A build that only denoises
//! meshes can turn both off (`default-features = false`).

#![warn(missing_docs)]

pub mod curvature;
pub mod curve;
pub mod eval;
pub mod flow;
pub mod mesh;
#[cfg(feature = "render")]
pub mod render;
pub mod rng;
pub mod shapes;

pub use mesh::Mesh;
