//! `crease curve`: denoise planar curves (SVG or CSV polygons, or a PNG mask) with the polygon
//! or the level-set model of total absolute curvature, and write the result by extension.

use crate::opts;
use crate::outputs::{self, Output};
use anyhow::Context;
use crease::curve::io::{self, CurveInput, Raster};
use crease::curve::{
    level_set_from_mask, level_set_from_shape, marching_squares, polygon_flow, subdivide_checked,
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
    /// Curve model [default: levelset for a .png mask, polygon for .svg and .csv].
    #[arg(long, value_enum)]
    pub model: Option<Model>,
    /// Regularisation ε [default: 1e-6 radians² (polygon), 1e-4 per cell² (level set)].
    #[arg(long, value_parser = opts::non_negative)]
    pub epsilon: Option<f64>,
    /// Fidelity weight λ, relative to the length unit (0: the time sets the strength).
    #[arg(long, default_value_t = 0.0, value_parser = opts::non_negative)]
    pub lambda: f64,
    /// Stopping time in units of h³, h the mean edge length (polygon) or the cell size (level
    /// set) [default: with λ = 0, 2 (polygon); level set: the discrepancy rule, stop when the RMS
    /// displacement from the input reaches the noise estimated from the input's contour (capped
    /// at 300 h³); with λ > 0: until stationary].
    #[arg(long, value_parser = opts::non_negative)]
    pub time: Option<f64>,
    /// Step limit [default: 1000000 (polygon), 100000 (level set)].
    #[arg(long, value_parser = opts::count)]
    pub max_steps: Option<usize>,
    /// Polygon model: first split input edges longer than this, in input units [default: no
    /// splitting].
    #[arg(long, value_parser = opts::positive)]
    pub spacing: Option<f64>,
    /// Level set from polygons: grid cell size in input units [default: half the mean edge].
    #[arg(long, value_parser = opts::positive)]
    pub cell: Option<f64>,
    /// Write the report (per-step energy, steps, stop reason, timings) as JSON to this file
    /// [default: none].
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Allow the output to be the input file (it is replaced only once the result is complete).
    #[arg(long)]
    pub overwrite: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The report written by `--report`.
#[derive(serde::Serialize)]
struct FileReport<'a> {
    stop_reason_text: String,
    options_resolved: serde_json::Value,
    lengths: Lengths,
    #[serde(flatten)]
    report: &'a CurveReport,
}

/// The length unit of the report.
#[derive(serde::Serialize)]
struct Lengths {
    /// What `h` is.
    unit: &'static str,
    /// `h` in input units.
    h: f64,
}

/// The model a run uses: `--model`, else by the input's kind (a PNG mask means the level set).
fn model_of(args: &Args) -> Model {
    args.model
        .unwrap_or_else(|| match io::format_of(&args.input) {
            Ok(io::Format::Png) => Model::Levelset,
            _ => Model::Polygon,
        })
}

/// Options given for the other model are errors naming both.
fn check_model_options(args: &Args, model: &Model) -> anyhow::Result<()> {
    match model {
        Model::Polygon if args.cell.is_some() => {
            crate::usage!("--cell applies to the level-set model, not to --model polygon")
        }
        Model::Levelset if args.spacing.is_some() => {
            crate::usage!("--spacing applies to the polygon model, not to --model levelset")
        }
        Model::Levelset
            if args.cell.is_some() && io::format_of(&args.input).ok() == Some(io::Format::Png) =>
        {
            crate::usage!(
                "--cell applies to polygon inputs; the level set of a PNG mask uses its pixels"
            )
        }
        _ => Ok(()),
    }
}

/// Checks the output paths before any work.
fn check_outputs(args: &Args) -> anyhow::Result<()> {
    let mut outs = vec![Output::new("-o", &args.output, outputs::CURVE)];
    if let Some(r) = &args.report {
        outs.push(Output::new("--report", r, outputs::JSON));
    }
    outputs::check_all(&outs, &[args.input.as_path()], args.overwrite)
}

/// Runs `crease curve`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let model = model_of(&args);
    check_model_options(&args, &model)?;
    check_outputs(&args)?;
    let input = io::read_input(&args.input)?;
    let (input_shape, raster): (Shape, Raster) = match &input {
        CurveInput::Shape(s) => (s.clone(), Raster::covering(s, 512)),
        CurveInput::Mask(m) => (marching_squares(&m.to_grid(), 0.0), Raster::of_mask(m)),
    };
    let (result, report, resolved, max_steps) = match model {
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
                Some(s) => subdivide_checked(&input_shape, s)
                    .with_context(|| format!("{}: --spacing", args.input.display()))?,
                None => input_shape.clone(),
            };
            shape
                .check_simple()
                .with_context(|| format!("{}: invalid shape", args.input.display()))?;
            let (res, rep) = polygon_flow(&shape, &opts)?;
            (res, rep, serde_json::to_value(&opts)?, opts.max_steps)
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
            (
                res.contour,
                rep,
                serde_json::to_value(&opts)?,
                opts.max_steps,
            )
        }
    };
    if model == Model::Polygon && !args.quiet {
        if let Err(e) = result.check_simple() {
            eprintln!(
                "crease: warning: the result is not a simple shape ({e}); a shorter --time or a larger --lambda avoids this"
            );
        }
    }
    let reason = crate::stop::curve_reason(report.stop_reason, Some(max_steps));
    let json = match &args.report {
        Some(path) => {
            let fr = FileReport {
                stop_reason_text: reason.clone(),
                options_resolved: resolved,
                lengths: Lengths {
                    unit: "h: the mean input edge length (polygon) or the grid cell (level set), \
                           in input units; times are in h³",
                    h: report.length_unit,
                },
                report: &report,
            };
            let head = crate::report::Head::new(&[args.input.as_path()], &[&args.output, path]);
            Some(crate::report::to_json(head, &fr)?)
        }
        None => None,
    };
    io::write_output(&args.output, Some(&input_shape), &result, &raster)?;
    if let (Some(path), Some(json)) = (&args.report, json) {
        crate::report::write(path, &json)?;
    }
    if report.stop_reason == crease::curve::StopReason::MaxSteps && !args.quiet {
        eprintln!("crease: warning: the flow stopped before its target (the stopping time, or a stationary state with --lambda): {reason}; a larger --max-steps lets it go on");
    }
    if let (false, Some(sigma), Some(goal)) = (
        args.quiet,
        report.noise_estimate,
        report.target_displacement,
    ) {
        println!(
            "levelset strength: discrepancy rule, noise estimate σ̂ = {sigma:.4} h, target RMS displacement {goal:.4} h, reached {:.4} h",
            report.displacement.unwrap_or(f64::NAN)
        );
        if report.stop_reason == crease::curve::StopReason::TimeReached {
            eprintln!(
                "crease: warning: the displacement stayed below its target until the rule's time cap; --time sets the strength explicitly"
            );
        }
    }
    if !args.quiet {
        println!(
            "{} model: {} steps to time {:.4} h³ ({reason}), energy {:.6} -> {:.6}, {} -> {} vertices, {:.3} s; wrote {}",
            report.model,
            report.steps,
            report.time,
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
