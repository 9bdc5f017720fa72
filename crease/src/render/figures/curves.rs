//! Fig. 1, 3 and 4 (paper §3.3): the curve models on a noisy L.
//!
//! The L is [`crate::curve::shapes::l_shape`] (`[0,2]×[0,1] ∪ [0,1]×[0,2]`); the noise moves every
//! vertex along its normal, uniform in `[−a, a]`.
//!
//! - Fig. 1: the level-set model ([`crate::curve::level_set_from_mask`], default options) on the
//!   grid mask of a noisy L; the input contour (the mask's boundary, by marching squares) and the
//!   result's zero contour are drawn.
//! - Fig. 3: the polygon model ([`crate::curve::polygon_flow`], default options: eq. 12 with
//!   ε = 10⁻⁶, time 2 h³) on a noisy polygonal L, drawn over the clean L.
//! - Fig. 4: the same run, zoomed on the reflex corner `(1, 1)`: the vertices within a window of
//!   indices around the corner. The polygon flow keeps vertex count and order, so the same
//!   indices select the same part of every curve. Number: the distance from the corner to the
//!   nearest vertex of each curve.

use super::{failed, number, save, FigureError, FigureReport, ReproduceOptions};
use crate::curve::shapes::{add_normal_noise, l_shape};
use crate::curve::{
    level_set_from_mask, marching_squares, polygon_flow, LevelSetOptions, Mask, PolygonFlowOptions,
    Shape,
};
use crate::render::{LinePlot, SeriesStyle};
use glam::DVec2;
use std::path::Path;

/// Every polygon of `shape` as a closed polyline (first point repeated).
fn closed(shape: &Shape) -> Vec<Vec<(f64, f64)>> {
    shape
        .polygons
        .iter()
        .map(|p| {
            let mut v: Vec<(f64, f64)> = p.iter().map(|q| (q.x, q.y)).collect();
            if let Some(&f) = v.first() {
                v.push(f);
            }
            v
        })
        .collect()
}

/// Absolute area of a closed polyline (shoelace).
fn loop_area(pts: &[(f64, f64)]) -> f64 {
    0.5 * pts
        .windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum::<f64>()
        .abs()
}

/// Adds the polygons of `shape` as line series; loops smaller than 1% of the largest (single
/// grid cells cut off by marching squares) are left out of the picture.
fn add_shape(mut plot: LinePlot, name: &str, shape: &Shape) -> LinePlot {
    let loops = closed(shape);
    let largest = loops.iter().map(|l| loop_area(l)).fold(0.0, f64::max);
    let kept = loops.into_iter().filter(|l| loop_area(l) >= 0.01 * largest);
    for (k, pts) in kept.enumerate() {
        let label = if k == 0 {
            name.to_string()
        } else {
            format!("{name} ({})", k + 1)
        };
        plot = plot.line(label, pts);
    }
    plot
}

fn square(opts: &ReproduceOptions) -> u32 {
    if opts.quick {
        360
    } else {
        720
    }
}

pub(super) fn fig1(dir: &Path, opts: &ReproduceOptions) -> Result<FigureReport, FigureError> {
    let cells = if opts.quick { 40.0 } else { 100.0 };
    let dx = 2.0 / cells;
    let spacing = 5.0 * dx;
    let clean = l_shape(spacing);
    let noisy = add_normal_noise(&clean, 0.45 * clean.mean_edge_length(), opts.seed);
    let mask = Mask::covering(&noisy, dx, 6);
    let (result, report) =
        level_set_from_mask(&mask, &LevelSetOptions::default()).map_err(|e| failed("fig1", e))?;
    let input = marching_squares(&mask.to_grid(), 0.0);
    let s = square(opts);
    let plot = LinePlot::new("Fig. 1: level-set model on a noisy L")
        .x_label("x")
        .y_label("y")
        .size(s, s);
    let plot = add_shape(plot, "input (mask boundary)", &input);
    let plot = add_shape(plot, "result (zero contour)", &result.contour);
    let img = plot.to_image().map_err(|e| failed("fig1", e))?;
    let mut rep = save(
        "fig1",
        dir,
        &img,
        "Fig. 1: level-set model",
        format!(
            "Steepest descent of ∫Ψ_ε(κ)|∇H(φ)| by the level-set method on a {}×{} grid, from the \
             mask of a noisy L. The oscillations are diffused out; the corners are kept.",
            mask.nx, mask.ny
        ),
    )?;
    rep.numbers = vec![
        number("energy, input", report.initial_energy(), "rad"),
        number("energy, result", report.final_energy(), "rad"),
        number("area, input", input.area(), ""),
        number("area, result", result.contour.area(), ""),
        number("steps", report.steps as f64, ""),
        number("flow time", report.seconds_total, "s"),
    ];
    Ok(rep)
}

pub(super) fn fig3_and_4(
    dir: &Path,
    opts: &ReproduceOptions,
    zoom: bool,
) -> Result<FigureReport, FigureError> {
    let id = if zoom { "fig4" } else { "fig3" };
    let spacing = if opts.quick { 0.1 } else { 0.04 };
    let clean = l_shape(spacing);
    let h = clean.mean_edge_length();
    let noisy = add_normal_noise(&clean, 0.3 * h, opts.seed);
    let (result, report) =
        polygon_flow(&noisy, &PolygonFlowOptions::default()).map_err(|e| failed(id, e))?;
    let corner = DVec2::new(1.0, 1.0);
    let nearest = |s: &Shape| {
        s.polygons[0]
            .iter()
            .map(|p| p.distance(corner))
            .fold(f64::INFINITY, f64::min)
    };
    let s = square(opts);
    let (title, caption, plot) = if zoom {
        let pts = &clean.polygons[0];
        let n = pts.len();
        let c = (0..n)
            .min_by(|&a, &b| pts[a].distance(corner).total_cmp(&pts[b].distance(corner)))
            .unwrap_or(0);
        let k = (0.3 / h).round() as usize;
        let window = |s: &Shape| -> Vec<(f64, f64)> {
            (0..=2 * k)
                .map(|j| s.polygons[0][(c + n + j - k) % n])
                .map(|p| (p.x, p.y))
                .collect()
        };
        let plot = LinePlot::new("Fig. 4: zoom on the reflex corner")
            .x_label("x")
            .y_label("y")
            .size(s, s)
            .line("clean L", window(&clean))
            .line("noisy input", window(&noisy))
            .series("result", window(&result), SeriesStyle::LineMarkers);
        (
            "Fig. 4: zoom on a corner",
            "Zoom on the reflex corner (1, 1) of the denoised curve of Fig. 3: the corner stays sharp."
                .to_string(),
            plot,
        )
    } else {
        let plot = LinePlot::new("Fig. 3: polygon model on a noisy L")
            .x_label("x")
            .y_label("y")
            .size(s, s);
        let plot = add_shape(plot, "clean L", &clean);
        let plot = add_shape(plot, "noisy input", &noisy);
        let plot = add_shape(plot, "result", &result);
        (
            "Fig. 3: polygon model",
            format!(
                "Gradient descent of Σ√(θ_i² + ε) (eq. 12) on a noisy polygonal L of {} vertices: \
                 the noise is removed and the sharp corners are kept.",
                noisy.vertex_count()
            ),
            plot,
        )
    };
    let img = plot.to_image().map_err(|e| failed(id, e))?;
    let mut rep = save(id, dir, &img, title, caption)?;
    rep.numbers = if zoom {
        vec![
            number("corner to nearest vertex, noisy", nearest(&noisy), ""),
            number("corner to nearest vertex, result", nearest(&result), ""),
            number("mean edge length h", h, ""),
        ]
    } else {
        vec![
            number(
                "E eq. 12, clean",
                crate::curve::energy_eq12(&clean, 1e-6),
                "rad",
            ),
            number("E eq. 12, noisy", report.initial_energy(), "rad"),
            number("E eq. 12, result", report.final_energy(), "rad"),
            number("steps", report.steps as f64, ""),
            number("flow time", report.seconds_total, "s"),
        ]
    };
    Ok(rep)
}
