//! The noise level of a contour, estimated from the contour itself, and the RMS displacement
//! between two interfaces: the two halves of the level-set model's default stopping rule
//! (the discrepancy principle, as for surfaces: stop when the RMS displacement from the input
//! reaches the estimated noise level σ̂).
//!
//! **Estimate.** Each loop of the contour is resampled at uniform arc length `s` (the grid
//! spacing), giving points `p_i`. Around every `p_i`, in the frame of the chord
//! `t = (p_{i+m} − p_{i−m})/|…|`, `n = t⊥`, the `2m + 1` points of the window (half-width
//! `W = m s`, [`NOISE_WINDOW`] cells) get coordinates `x_j = (p_j − p_i)·t`, `y_j = (p_j − p_i)·n`
//! and the least-squares parabola `y = a + b x + c x²`; the residual of the centre is
//! `r_i = −a`, its distance to a smooth local model (a parabola absorbs the curvature of the
//! shape, so a disc or a gentle bend costs nothing). Loops shorter than a window (specks) are
//! skipped. Then
//!
//! ```text
//! σ̂ = C · 1.4826 · median_i |r_i|,
//! ```
//!
//! 1.4826 · median|r| being the standard deviation of Gaussian residuals, robust to the
//! minority of windows that straddle a corner (a window within W of a corner sees the corner
//! as a large residual; with `W = 16` cells that is ≈ 24% of an L's contour at 256² and 34% of
//! a plus sign's, below the median's 50% breakdown, so a clean polygonal mask gives exactly 0).
//! `C` ([`NOISE_CALIBRATION`]) is 1: for white noise along the contour the centre's residual has
//! variance `σ²(1 − h₀₀)`, `h₀₀ ≈ 0.07` the parabola's leverage over 33 points, so σ̂ ≈ 0.97 σ
//! at the vertices; the resampling interpolates between vertices, which scales noise that is
//! white at the sampling scale by between √(2/3) and 1 (tested: 0.78–1.0 of σ).
//!
//! What σ̂ measures is the roughness of the boundary at scales below `W`. Noise correlated along
//! the contour is partly followed by the parabola: on the generated masks of
//! [`super::shapes::noisy_mask`] (Gaussian normal noise at vertices 4 px apart, σ = 1 … 4 px) σ̂
//! is 0.45–0.9 of the RMS distance of the noisy boundary to the clean shape, lower for larger σ
//! (tested). That is deliberately the right quantity for the stopping rule: the flow removes
//! the fine roughness and keeps the slow undulations (they cost no curvature on a convex arc),
//! so the RMS displacement it reaches levels off near the same fraction (measured: at the best
//! stopping time it is 0.5–0.7 of the full RMS noise). A clean mask gives only its
//! quantisation: 0 on axis-aligned edges, ≈ 0.2 px on a disc.
//!
//! **Displacement.** The RMS normal displacement of an interface Γ from the input interface Γ₀
//! is measured with the input's signed distance `d₀` (a reinitialised φ₀):
//! `D(Γ) = ( ∫_Γ d₀² ds / ∫_Γ ds )^{1/2}`, the integral over the edges of Γ's marching-squares
//! contour by the midpoint rule, `d₀` bilinear between nodes.

use super::error::CurveError;
use super::grid::{Grid, Mask};
use super::marching::marching_squares;
use super::shape::Shape;
use glam::DVec2;

/// Half-width `W` of the fitting window of [`estimate_contour_noise`], in grid cells.
pub const NOISE_WINDOW: f64 = 16.0;

/// Calibration factor `C` of the noise estimate (see the module doc).
pub const NOISE_CALIBRATION: f64 = 1.0;

/// Fewest resampled contour points (over loops at least `2m + 1` long) an estimate needs.
pub const MIN_NOISE_SAMPLES: usize = 32;

/// A noise estimate and what it was computed from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoiseEstimate {
    /// σ̂, in the contour's length units.
    pub sigma: f64,
    /// Contour points whose residual entered the median.
    pub samples: usize,
    /// Window half-width `W` used, in the contour's length units.
    pub window: f64,
}

/// Resamples a closed polygon at uniform arc length, about `spacing` apart (the loop's length
/// divided into `round(length/spacing)` equal parts).
fn resample(poly: &[DVec2], spacing: f64) -> Vec<DVec2> {
    let n = poly.len();
    let len: f64 = (0..n).map(|i| poly[i].distance(poly[(i + 1) % n])).sum();
    let k = (len / spacing).round() as usize;
    if k < 3 || !len.is_finite() {
        return Vec::new();
    }
    let step = len / k as f64;
    let mut out = Vec::with_capacity(k);
    let (mut e, mut along) = (0usize, 0.0f64);
    for q in 0..k {
        let target = q as f64 * step;
        loop {
            let l = poly[e].distance(poly[(e + 1) % n]);
            if along + l >= target || e + 1 == n {
                let t = if l > 0.0 {
                    ((target - along) / l).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                out.push(poly[e].lerp(poly[(e + 1) % n], t));
                break;
            }
            along += l;
            e += 1;
        }
    }
    out
}

/// The residual `−a` of the centre of a window (see the module doc), or `None` when the chord
/// is degenerate or the fit singular.
fn window_residual(pts: &[DVec2], i: usize, m: usize) -> Option<f64> {
    let k = pts.len();
    let at = |d: isize| pts[((i as isize + d).rem_euclid(k as isize)) as usize];
    let p = pts[i];
    let t = (at(m as isize) - at(-(m as isize))).normalize_or_zero();
    if t == DVec2::ZERO {
        return None;
    }
    let nrm = DVec2::new(-t.y, t.x);
    // Normal equations of y = a + b x + c x².
    let mut s = [0.0f64; 5];
    let mut r = [0.0f64; 3];
    for d in -(m as isize)..=(m as isize) {
        let v = at(d) - p;
        let (x, y) = (v.dot(t), v.dot(nrm));
        let mut xp = 1.0;
        for (q, sq) in s.iter_mut().enumerate() {
            *sq += xp;
            if q < 3 {
                r[q] += xp * y;
            }
            xp *= x;
        }
    }
    let a = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(&a);
    if det.is_nan() || det.abs() <= 1e-12 * s[4] * s[2] * s[0] {
        return None;
    }
    let mut a0 = a;
    for (row, rv) in a0.iter_mut().zip(r) {
        row[0] = rv;
    }
    Some(-det3(&a0) / det)
}

/// σ̂ of a contour (see the module doc): every loop resampled at `spacing`, residuals of
/// parabolas fitted over windows of half-width `window` (both in the contour's length units).
/// Loops shorter than a window are skipped.
///
/// # Errors
/// [`CurveError::InvalidOption`] for a non-positive spacing or a window under two spacings,
/// and when fewer than [`MIN_NOISE_SAMPLES`] points are usable (the contour is too short to
/// tell noise from shape).
pub fn estimate_contour_noise(
    contour: &Shape,
    spacing: f64,
    window: f64,
) -> Result<NoiseEstimate, CurveError> {
    if !(spacing > 0.0 && spacing.is_finite()) {
        return Err(CurveError::InvalidOption(
            "the resampling spacing must be > 0".into(),
        ));
    }
    if !(window >= 2.0 * spacing && window.is_finite()) {
        return Err(CurveError::InvalidOption(
            "the noise window must be at least two spacings".into(),
        ));
    }
    let m = (window / spacing).round() as usize;
    let mut res = Vec::new();
    for poly in &contour.polygons {
        let pts = resample(poly, spacing);
        if pts.len() < 2 * m + 1 {
            continue;
        }
        res.extend((0..pts.len()).filter_map(|i| window_residual(&pts, i, m).map(f64::abs)));
    }
    if res.len() < MIN_NOISE_SAMPLES {
        return Err(CurveError::InvalidOption(format!(
            "the contour is too short to estimate its noise ({} usable points, need {}); \
             set the strength with a time or λ",
            res.len(),
            MIN_NOISE_SAMPLES
        )));
    }
    res.sort_by(f64::total_cmp);
    let k = res.len();
    let median = if k % 2 == 1 {
        res[k / 2]
    } else {
        0.5 * (res[k / 2 - 1] + res[k / 2])
    };
    Ok(NoiseEstimate {
        sigma: NOISE_CALIBRATION * 1.4826 * median,
        samples: k,
        window: m as f64 * spacing,
    })
}

/// σ̂ of a mask's boundary (its ½-contour, by marching squares), in the mask's length units,
/// with the default window [`NOISE_WINDOW`] cells.
///
/// # Errors
/// [`CurveError::EmptyMask`] for a mask with no inside node, and those of
/// [`estimate_contour_noise`].
pub fn estimate_mask_noise(mask: &Mask) -> Result<NoiseEstimate, CurveError> {
    if mask.count() == 0 {
        return Err(CurveError::EmptyMask);
    }
    let contour = marching_squares(&mask.to_grid(), 0.0);
    estimate_contour_noise(&contour, mask.dx, NOISE_WINDOW * mask.dx)
}

/// Bilinear interpolation of `grid` at `p` (clamped to the grid).
pub(crate) fn bilinear(grid: &Grid, p: DVec2) -> f64 {
    let q = (p - grid.origin) / grid.dx;
    let fx = q.x.clamp(0.0, (grid.nx - 1) as f64);
    let fy = q.y.clamp(0.0, (grid.ny - 1) as f64);
    let (i, j) = (
        (fx.floor() as usize).min(grid.nx - 2),
        (fy.floor() as usize).min(grid.ny - 2),
    );
    let (u, v) = (fx - i as f64, fy - j as f64);
    let g = |a, b| grid.at(a, b);
    (1.0 - v) * ((1.0 - u) * g(i, j) + u * g(i + 1, j))
        + v * ((1.0 - u) * g(i, j + 1) + u * g(i + 1, j + 1))
}

/// The RMS of `f` over the edges of `contour` (midpoint rule, weighted by edge length);
/// 0 for a contour of zero length.
pub fn rms_over_contour(contour: &Shape, f: impl Fn(DVec2) -> f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (a, b) in contour.edges() {
        let l = a.distance(b);
        let v = f(0.5 * (a + b));
        num += l * v * v;
        den += l;
    }
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        0.0
    }
}

/// RMS normal displacement `D(Γ)` of the zero contour of `phi` from the interface whose signed
/// distance is `d0` (same grid; see the module doc), in length units.
pub fn rms_displacement(phi: &Grid, d0: &Grid) -> f64 {
    let contour = marching_squares(phi, 0.0);
    rms_over_contour(&contour, |p| bilinear(d0, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resample_keeps_length_and_spacing() {
        let sq = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(10.0, 0.0),
            DVec2::new(10.0, 10.0),
            DVec2::new(0.0, 10.0),
        ];
        let r = resample(&sq, 1.0);
        assert_eq!(r.len(), 40);
        for k in 0..40 {
            assert!((r[k].distance(r[(k + 1) % 40]) - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn parabola_residual_is_zero_on_a_circle_and_sees_an_offset() {
        let n = 400;
        let pts: Vec<DVec2> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                60.0 * DVec2::new(a.cos(), a.sin())
            })
            .collect();
        assert!(window_residual(&pts, 7, 8).unwrap().abs() < 2e-3);
        let mut bumped = pts.clone();
        bumped[7] *= 1.0 + 1.0 / 60.0;
        let r = window_residual(&bumped, 7, 8).unwrap();
        // One point out of 17 moved by 1: the centre's residual is 1 minus its leverage.
        assert!(r < -0.7 && r > -1.0, "{r}");
    }
}
