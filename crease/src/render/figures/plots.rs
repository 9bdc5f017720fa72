//! Fig. 7 and Fig. 8 (paper §4): the curvature plots.
//!
//! - Fig. 7: `|κ|` at the tip of [`crate::shapes::cone_patch`]`(n, h)` against `h ∈ [−2, 2]`, with
//!   the exact value for the circular cone, `2π(1 − 1/√(h² + 1))` (radians, integrated). Numbers:
//!   the largest absolute difference between the two over the sampled heights.
//! - Fig. 8: `k⁺`, `k⁻` and `|κ| = k⁺ + k⁻` at the centre of
//!   [`crate::curvature::figures::star_type_patch`]`(a)` against the amplitude `a ∈ [0, 1]`.
//!   Numbers: the first sampled amplitude where `k⁻ > 0` (the star stops being its own hull) and the
//!   first where `k⁺ = 0` (the centre is inside its hull).

use super::{failed, number, save, FigureError, FigureReport, ReproduceOptions};
use crate::curvature::figures::{cone_tip_series, star_type_series};
use crate::render::{fig7_plot, fig8_plot};
use std::path::Path;

fn samples(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn plot_size(opts: &ReproduceOptions) -> (u32, u32) {
    if opts.quick {
        (480, 300)
    } else {
        (900, 560)
    }
}

pub(super) fn fig7(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    let (n, count) = if opts.quick { (16, 21) } else { (64, 41) };
    let series = cone_tip_series(n, &samples(-2.0, 2.0, count));
    let computed: Vec<(f64, f64)> = series.iter().map(|&(h, k, _)| (h, k)).collect();
    let max_err = series
        .iter()
        .map(|&(_, k, e)| (k - e).abs())
        .fold(0.0, f64::max);
    let (w, h) = plot_size(opts);
    let img = fig7_plot(&computed)
        .size(w, h)
        .to_image()
        .map_err(|e| failed("fig7", e))?;
    let mut rep = save(
        "fig7",
        dir,
        &img,
        "Fig. 7: |κ| at a cone tip",
        format!(
            "|κ| at the tip of a cone of height h over a regular {n}-gon of unit circumradius \
             (Banchoff–Kühnel, eq. 20), and the exact value 2π(1 − 1/√(h²+1)) for the circular \
             cone. The dependence is smooth, also at h = 0."
        ),
    )?;
    rep.numbers = vec![
        number("ring vertices n", n as f64, ""),
        number("largest |computed − exact|", max_err, "rad"),
    ];
    Ok(rep)
}

pub(super) fn fig8(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    let count = if opts.quick { 21 } else { 101 };
    let series = star_type_series(&samples(0.0, 1.0, count));
    let kp: Vec<(f64, f64)> = series.iter().map(|s| (s.0, s.1)).collect();
    let km: Vec<(f64, f64)> = series.iter().map(|s| (s.0, s.2)).collect();
    let ka: Vec<(f64, f64)> = series.iter().map(|s| (s.0, s.3)).collect();
    // First sampled amplitude where k⁻ > 0, and where k⁺ = 0.
    let first_km = series
        .iter()
        .find(|s| s.2 > 1e-12)
        .map_or(f64::NAN, |s| s.0);
    let first_kp0 = series
        .iter()
        .find(|s| s.1 <= 1e-12)
        .map_or(f64::NAN, |s| s.0);
    let (w, h) = plot_size(opts);
    let img = fig8_plot(&kp, &km, &ka)
        .size(w, h)
        .to_image()
        .map_err(|e| failed("fig8", e))?;
    let mut rep = save(
        "fig8",
        dir,
        &img,
        "Fig. 8: curvatures through a change of star type",
        "k⁺, k⁻ and |κ| = k⁺ + k⁻ at the centre vertex of an 8-ring patch whose even ring vertices \
         are raised by the amplitude: the centre starts on the hull of its star and ends inside it; \
         |κ| stays continuous."
            .to_string(),
    )?;
    rep.numbers = vec![
        number("first amplitude with k⁻ > 0", first_km, ""),
        number("first amplitude with k⁺ = 0", first_kp0, ""),
    ];
    Ok(rep)
}
