//! (module under construction)
pub mod laplacian;
pub mod mcf;
