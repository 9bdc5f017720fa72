//! `crease curve`: denoise planar curves (SVG or CSV polygons, or a PNG mask) with the polygon
//! or the level-set model of total absolute curvature, and write the result by extension.

use anyhow::Context;
use crease::curve::io::{self, CurveInput, Raster};
use crease::curve::{
    level_set_from_mask, level_set_from_shape, marching_squares, polygon_flow, subdivide,
    CurveReport, LevelSetOptions, PolygonFlowOptions, Shape,
};
use std::path::PathBuf;

/// Which curve model to run.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// Explicit polygon, vertices moved by the gradient of Σ√(θ² + ε) (paper eq. 12-13).
    Polygon,
    /// Level set on a uniform grid (paper Fig. 1).
    Levelset,
}

/// Arguments of `crease curve`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input: .svg (polygon, polyline, straight-segment path), .csv (x,y rows, blank line between
    /// polygons) or .png (mask: pixels above half intensity are inside; pixel units, y down).
    pub input: PathBuf,
    /// Output by extension: .svg (input dashed grey, result solid), .csv or .png (filled result).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Curve model.
    #[arg(long, value_enum, default_value_t = Model::Polygon)]
    pub model: Model,
    /// Regularisation ε (polygon: radians², default 1e-6; level set: 1/cell², default 1e-4).
    #[arg(long)]
    pub epsilon: Option<f64>,
    /// Fidelity weight λ, relative to the length unit (default 0: the time sets the strength).
    #[arg(long, default_value_t = 0.0)]
    pub lambda: f64,
    /// Stopping time in units of h³, h the mean edge length (polygon) or the cell size (level
    /// set). Default: 2 (polygon) or 10 (level set) when λ = 0, else until stationary.
    #[arg(long)]
    pub time: Option<f64>,
    /// Step limit.
    #[arg(long)]
    pub max_steps: Option<usize>,
    /// Polygon model: first split input edges longer than this (input units).
    #[arg(long)]
    pub spacing: Option<f64>,
    /// Level set from polygons: grid cell size in input units (default: half the mean edge).
    #[arg(long)]
    pub cell: Option<f64>,
    /// Write the report (per-step energy, steps, stop reason, timings) as JSON to this file.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(serde::Serialize)]
struct FileReport<'a> {
    input: String,
    output: String,
    #[serde(flatten)]
    report: &'a CurveReport,
}

/// Runs `crease curve`.
pub fn run(args: Args) -> anyhow::Result<()> {
    // Check the output names before any work.
    io::format_of(&args.output)?;
    if let Some(r) = &args.report {
        if r.as_os_str().is_empty() {
            anyhow::bail!("--report needs a file name");
        }
    }
    let input = io::read_input(&args.input)?;
    let (input_shape, raster): (Shape, Raster) = match &input {
        CurveInput::Shape(s) => (s.clone(), Raster::covering(s, 512)),
        CurveInput::Mask(m) => (marching_squares(&m.to_grid(), 0.0), Raster::of_mask(m)),
    };
    let (result, report) = match args.model {
        Model::Polygon => {
            let mut opts = PolygonFlowOptions {
                lambda: args.lambda,
                time: args.time,
                ..Default::default()
            };
            if let Some(e) = args.epsilon {
                opts.epsilon = e;
            }
            if let Some(m) = args.max_steps {
                opts.max_steps = m;
            }
            let shape = match args.spacing {
                Some(s) => subdivide(&input_shape, s),
                None => input_shape.clone(),
            };
            shape
                .check_simple()
                .with_context(|| format!("{}: invalid shape", args.input.display()))?;
            polygon_flow(&shape, &opts)?
        }
        Model::Levelset => {
            let mut opts = LevelSetOptions {
                lambda: args.lambda,
                time: args.time,
                ..Default::default()
            };
            if let Some(e) = args.epsilon {
                opts.epsilon = e;
            }
            if let Some(m) = args.max_steps {
                opts.max_steps = m;
            }
            let (res, rep) = match &input {
                CurveInput::Mask(m) => level_set_from_mask(m, &opts)?,
                CurveInput::Shape(s) => {
                    let dx = args.cell.unwrap_or(0.5 * s.mean_edge_length());
                    level_set_from_shape(s, dx, 4, &opts)?
                }
            };
            (res.contour, rep)
        }
    };
    if args.model == Model::Polygon {
        if let Err(e) = result.check_simple() {
            eprintln!(
                "crease: warning: the result is not a simple shape ({e}); a shorter --time or a larger --lambda avoids this"
            );
        }
    }
    io::write_output(&args.output, Some(&input_shape), &result, &raster)?;
    if let Some(path) = &args.report {
        let fr = FileReport {
            input: args.input.display().to_string(),
            output: args.output.display().to_string(),
            report: &report,
        };
        let json = serde_json::to_string_pretty(&fr)?;
        io::write_atomic(path, json.as_bytes())?;
    }
    if !args.quiet {
        println!(
            "{} model: {} steps to time {:.4} ({:?}), energy {:.6} -> {:.6}, {} -> {} vertices, {:.3} s; wrote {}",
            report.model,
            report.steps,
            report.time,
            report.stop_reason,
            report.initial_energy(),
            report.final_energy(),
            report.vertices_in,
            report.vertices_out,
            report.seconds_total,
            args.output.display()
        );
    }
    Ok(())
}
