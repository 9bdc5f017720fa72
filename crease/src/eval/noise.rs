//! Seeded synthetic noise for denoising benchmarks.
//!
//! # Formula
//! Each displaced vertex `i` moves by `d_i = σ h̄ z_i u_i`, with `h̄` the mean edge length of the
//! input, `z_i ~ N(0, 1)` and `u_i` a unit direction: the area-weighted vertex normal
//! ([`NoiseDirection::Normal`], the convention of the published benchmark sets), or a uniformly
//! random unit vector ([`NoiseDirection::Random`]). Either way `E |d_i|² = (σ h̄)²`: the
//! displacement's standard deviation is `σ h̄`.
//!
//! With [`NoiseOptions::impulsive`] set to a fraction `f`, exactly `round(f · n)` vertices,
//! chosen by the seed (partial Fisher–Yates shuffle), are displaced; the others stay.
//!
//! # Conventions
//! - σ is relative to the mean edge length, so noise does not depend on the mesh's units.
//! - The random stream is [`StableRng`] (ChaCha8 with formulas owned by this crate): the same
//!   seed gives the same noise on every platform and release. The draws are consumed in vertex
//!   order: for normal noise one `N(0, 1)` per vertex (the same stream as
//!   [`crate::shapes::add_normal_noise`]); for random directions a unit vector then an amplitude
//!   per vertex; for impulsive noise first the chosen subset, then the draws of the chosen
//!   vertices in increasing index order.
//! - Any finite coordinates: the noise is drawn on the mesh scaled to a unit box by an exact
//!   power of two ([`Mesh::pow2_normalised`]) and scaled back, so the mean edge length and the
//!   normals never overflow or underflow; every formula here is homogeneous, so for ordinary
//!   inputs the result is bit for bit what an unscaled computation gives, and a mesh scaled by
//!   `2^j` gets the same noise scaled by `2^j`.
//! - Vertex order and faces are kept; vertices with a zero normal (isolated, or all incident
//!   faces degenerate) do not move under normal noise.

use crate::mesh::Mesh;
use crate::rng::StableRng;
use glam::DVec3;

/// The seed used when none is given.
pub const DEFAULT_SEED: u64 = 1;

/// Direction of the displacements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NoiseDirection {
    /// Along the area-weighted vertex normal (default).
    #[default]
    Normal,
    /// Along a uniformly random unit vector, drawn per vertex.
    Random,
}

/// Options of [`add_noise`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoiseOptions {
    /// Standard deviation of the displacement, relative to the mean edge length. Default `0.1`.
    pub sigma: f64,
    /// Seed of the random stream. Default [`DEFAULT_SEED`].
    pub seed: u64,
    /// Displacement direction. Default [`NoiseDirection::Normal`].
    pub direction: NoiseDirection,
    /// Fraction in `(0, 1]` of the vertices to displace (impulsive noise); `None` (default)
    /// displaces every vertex.
    pub impulsive: Option<f64>,
}

impl Default for NoiseOptions {
    fn default() -> Self {
        NoiseOptions {
            sigma: 0.1,
            seed: DEFAULT_SEED,
            direction: NoiseDirection::Normal,
            impulsive: None,
        }
    }
}

/// What [`add_noise`] did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoiseReport {
    /// Mean edge length `h̄` of the input.
    pub mean_edge_length: f64,
    /// Absolute standard deviation `σ h̄`.
    pub sigma_absolute: f64,
    /// Number of vertices chosen for displacement.
    pub displaced: usize,
    /// Root-mean-square displacement over the chosen vertices (≈ `σ h̄`).
    pub rms_displacement: f64,
    /// The seed used.
    pub seed: u64,
}

/// Errors of [`add_noise`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoiseError {
    /// σ is negative or not finite.
    #[error("sigma must be finite and ≥ 0, got {0}")]
    BadSigma(f64),
    /// The impulsive fraction is outside `(0, 1]`.
    #[error("the impulsive fraction must be in (0, 1], got {0}")]
    BadFraction(f64),
}

/// Adds seeded noise to a mesh (see the module docs). Vertex order and faces are kept.
///
/// # Errors
/// [`NoiseError`] for a negative or non-finite σ, or an impulsive fraction outside `(0, 1]`.
///
/// # Example
/// ```
/// use crease::eval::noise::{add_noise, NoiseOptions};
/// let cube = crease::shapes::cube(8);
/// let (noisy, report) = add_noise(&cube, &NoiseOptions { sigma: 0.2, ..Default::default() }).unwrap();
/// assert_eq!(noisy.faces(), cube.faces());
/// assert_eq!(report.displaced, cube.num_vertices());
/// ```
pub fn add_noise(mesh: &Mesh, opts: &NoiseOptions) -> Result<(Mesh, NoiseReport), NoiseError> {
    if !opts.sigma.is_finite() || opts.sigma < 0.0 {
        return Err(NoiseError::BadSigma(opts.sigma));
    }
    if let Some(f) = opts.impulsive {
        if !(f > 0.0 && f <= 1.0) {
            return Err(NoiseError::BadFraction(f));
        }
    }
    let (unit, k) = mesh.pow2_normalised();
    let (mut out, mut report) = noise_unit(&unit, opts);
    out.scale_by_pow2(k);
    report.mean_edge_length = crate::mesh::scale_pow2(report.mean_edge_length, k);
    report.sigma_absolute = crate::mesh::scale_pow2(report.sigma_absolute, k);
    report.rms_displacement = crate::mesh::scale_pow2(report.rms_displacement, k);
    Ok((out, report))
}

/// [`add_noise`] on a mesh already scaled to a unit box (options checked).
fn noise_unit(mesh: &Mesh, opts: &NoiseOptions) -> (Mesh, NoiseReport) {
    let n = mesh.num_vertices();
    let h = mesh.mean_edge_length();
    let scale = opts.sigma * h;
    let mut rng = StableRng::new(opts.seed);

    let chosen: Vec<usize> = match opts.impulsive {
        None => (0..n).collect(),
        Some(f) => {
            let k = ((f * n as f64).round() as usize).min(n);
            let mut idx: Vec<usize> = (0..n).collect();
            for i in 0..k {
                let j = i + rng.below((n - i) as u64) as usize;
                idx.swap(i, j);
            }
            let mut c = idx[..k].to_vec();
            c.sort_unstable();
            c
        }
    };
    let normals = match opts.direction {
        NoiseDirection::Normal => mesh.vertex_normals(),
        NoiseDirection::Random => Vec::new(),
    };
    let mut out = mesh.clone();
    let p = out.positions_mut();
    let mut sum_sq = 0.0;
    for &v in &chosen {
        let dir = match opts.direction {
            NoiseDirection::Normal => normals[v],
            NoiseDirection::Random => rng.unit_vector(),
        };
        let d: DVec3 = dir * (scale * rng.normal());
        p[v] += d;
        sum_sq += d.length_squared();
    }
    let rms = if chosen.is_empty() {
        0.0
    } else {
        (sum_sq / chosen.len() as f64).sqrt()
    };
    (
        out,
        NoiseReport {
            mean_edge_length: h,
            sigma_absolute: scale,
            displaced: chosen.len(),
            rms_displacement: rms,
            seed: opts.seed,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn normal_noise_is_the_shapes_stream() {
        let m = shapes::icosphere(2);
        let (a, _) = add_noise(
            &m,
            &NoiseOptions {
                sigma: 0.3,
                seed: 9,
                ..Default::default()
            },
        )
        .unwrap();
        let b = shapes::add_normal_noise(&m, 0.3, 9);
        assert_eq!(a.positions(), b.positions());
    }

    #[test]
    fn bad_options_are_errors() {
        let m = shapes::cube(2);
        for sigma in [-0.1, f64::NAN, f64::INFINITY] {
            let o = NoiseOptions {
                sigma,
                ..Default::default()
            };
            assert!(matches!(add_noise(&m, &o), Err(NoiseError::BadSigma(_))));
        }
        for f in [0.0, -0.5, 1.5, f64::NAN] {
            let o = NoiseOptions {
                impulsive: Some(f),
                ..Default::default()
            };
            assert!(matches!(add_noise(&m, &o), Err(NoiseError::BadFraction(_))));
        }
    }
}
