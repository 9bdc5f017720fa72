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
//! With [`NoiseOptions::correlation`] set to `k` rings, the displacement field is made spatially
//! correlated, like a scanner's: `k` times, every vertex's displacement is replaced by the mean
//! over itself and its one-ring (Jacobi sweeps, so the support is `k` rings), the amplitudes
//! `z_i` for normal noise and the vectors `d_i` for random directions; then the field is
//! rescaled to the RMS of the white field it came from, so its RMS is still `σ h̄`.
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
//! - A mesh split along seams (coincident boundary vertices, [`crate::mesh::weld_seams`]) gets
//!   the noise of its welded mesh, every copy its weld's displacement: drawn per copy, the
//!   noise would open every seam.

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
    /// Spatial correlation: rings the displacement field is smoothed over, keeping its RMS
    /// (see the module docs). Default `0` (white noise). Not combined with `impulsive`.
    #[serde(default)]
    pub correlation: usize,
}

impl Default for NoiseOptions {
    fn default() -> Self {
        NoiseOptions {
            sigma: 0.1,
            seed: DEFAULT_SEED,
            direction: NoiseDirection::Normal,
            impulsive: None,
            correlation: 0,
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
    /// Vertices of the input welded to a coincident boundary vertex for the noise (a mesh split
    /// along seams, [`crate::mesh::weld_seams`]): each copy gets its weld's displacement, so
    /// that the seams stay closed. `displaced` counts welded vertices.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub welded_vertices: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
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
    /// Correlated and impulsive noise were both asked for.
    #[error("correlated noise cannot be impulsive (give one of correlation and impulsive)")]
    CorrelatedImpulsive,
}

/// Adds seeded noise to a mesh (see the module docs). Vertex order and faces are kept.
///
/// # Errors
/// [`NoiseError`] for a negative or non-finite σ, an impulsive fraction outside `(0, 1]`, or
/// correlation together with impulsive noise.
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
        if opts.correlation > 0 {
            return Err(NoiseError::CorrelatedImpulsive);
        }
    }
    let Some(w) = crate::mesh::weld_seams(mesh) else {
        return Ok(noise_scaled(mesh, opts));
    };
    let (noisy, mut report) = noise_scaled(&w.mesh, opts);
    let mut out = mesh.clone();
    out.set_positions(w.spread(noisy.positions()));
    report.welded_vertices = w.merged;
    Ok((out, report))
}

/// [`add_noise`] on a mesh without seams (options checked), through its unit-box copy.
fn noise_scaled(mesh: &Mesh, opts: &NoiseOptions) -> (Mesh, NoiseReport) {
    let (unit, k) = mesh.pow2_normalised();
    let (mut out, mut report) = noise_unit(&unit, opts);
    out.scale_by_pow2(k);
    report.mean_edge_length = crate::mesh::scale_pow2(report.mean_edge_length, k);
    report.sigma_absolute = crate::mesh::scale_pow2(report.sigma_absolute, k);
    report.rms_displacement = crate::mesh::scale_pow2(report.rms_displacement, k);
    (out, report)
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
    let mut disp = vec![DVec3::ZERO; n];
    for &v in &chosen {
        let dir = match opts.direction {
            NoiseDirection::Normal => normals[v],
            NoiseDirection::Random => rng.unit_vector(),
        };
        disp[v] = dir * (scale * rng.normal());
    }
    if opts.correlation > 0 {
        correlate(mesh, &mut disp, &normals, opts.correlation);
    }
    let mut out = mesh.clone();
    let p = out.positions_mut();
    let mut sum_sq = 0.0;
    for &v in &chosen {
        p[v] += disp[v];
        sum_sq += disp[v].length_squared();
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
            welded_vertices: 0,
            rms_displacement: rms,
            seed: opts.seed,
        },
    )
}

/// Smooths a displacement field over `rings` one-ring means and rescales it to its RMS before
/// smoothing. With `normals` (normal noise) the amplitudes along them are smoothed, else the
/// vectors.
fn correlate(mesh: &Mesh, disp: &mut [DVec3], normals: &[DVec3], rings: usize) {
    let topo = mesh.topology();
    let rms = |d: &[DVec3]| d.iter().map(|x| x.length_squared()).sum::<f64>().sqrt();
    let before = rms(disp);
    if normals.is_empty() {
        for _ in 0..rings {
            let src = disp.to_vec();
            for (v, d) in disp.iter_mut().enumerate() {
                let r = topo.ring(v);
                *d = r.iter().fold(src[v], |a, &u| a + src[u as usize]) / (1 + r.len()) as f64;
            }
        }
    } else {
        let mut a: Vec<f64> = disp.iter().zip(normals).map(|(d, n)| d.dot(*n)).collect();
        for _ in 0..rings {
            let src = a.clone();
            for (v, x) in a.iter_mut().enumerate() {
                let r = topo.ring(v);
                *x = r.iter().fold(src[v], |s, &u| s + src[u as usize]) / (1 + r.len()) as f64;
            }
        }
        for ((d, n), x) in disp.iter_mut().zip(normals).zip(&a) {
            *d = *n * *x;
        }
    }
    let after = rms(disp);
    if after > 0.0 {
        let k = before / after;
        for d in disp.iter_mut() {
            *d *= k;
        }
    }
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
        let o = NoiseOptions {
            impulsive: Some(0.5),
            correlation: 2,
            ..Default::default()
        };
        assert!(matches!(
            add_noise(&m, &o),
            Err(NoiseError::CorrelatedImpulsive)
        ));
    }

    /// Lag-one correlation of the normal amplitudes: mean over edges of `a_u a_v`, over the mean
    /// of `a²`.
    fn edge_correlation(clean: &Mesh, noisy: &Mesh) -> f64 {
        let n = clean.vertex_normals();
        let a: Vec<f64> = (0..clean.num_vertices())
            .map(|v| (noisy.positions()[v] - clean.positions()[v]).dot(n[v]))
            .collect();
        let edges = &clean.topology().edges;
        let cov = edges
            .iter()
            .map(|e| a[e[0] as usize] * a[e[1] as usize])
            .sum::<f64>()
            / edges.len() as f64;
        cov / (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64)
    }

    #[test]
    fn correlated_noise_keeps_the_rms_and_is_correlated() {
        let m = shapes::icosphere(4);
        let h = m.mean_edge_length();
        for direction in [NoiseDirection::Normal, NoiseDirection::Random] {
            for rings in [0, 1, 2, 4] {
                let mut ratio = 0.0;
                for seed in 1..=3 {
                    let o = NoiseOptions {
                        sigma: 0.3,
                        seed,
                        direction,
                        correlation: rings,
                        ..Default::default()
                    };
                    let (noisy, rep) = add_noise(&m, &o).unwrap();
                    ratio += rep.rms_displacement / (0.3 * h) / 3.0;
                    if direction == NoiseDirection::Normal {
                        let c = edge_correlation(&m, &noisy);
                        if rings == 0 {
                            assert!(c.abs() < 0.1, "white noise correlated: {c}");
                        } else {
                            assert!(c > 0.4, "{rings} rings: edge correlation {c}");
                        }
                    }
                }
                assert!(
                    (ratio - 1.0).abs() < 0.03,
                    "{direction:?}, {rings} rings: rms / sigma = {ratio}"
                );
            }
        }
    }
}
