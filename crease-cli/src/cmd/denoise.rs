//! `crease denoise IN -o OUT`: total absolute Gaussian curvature flow (default), the naive
//! energy's flow, or mean curvature motion.

use crate::load::load_mesh;
use crate::outputs::{self, Output};
use crate::{cancel, opts, progress, report, stop};
use anyhow::{bail, Context};
use crease::flow::{curvature_flow, AreaKind, Descent, Energy, FlowOptions, Projection, Strength};
use std::path::{Path, PathBuf};

/// Denoising method.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Total absolute Gaussian curvature (Banchoff–Kühnel, eq. 20): keeps creases and corners.
    Tagc,
    /// The naive energy Σ|2π − Θ| (eq. 19), which the paper shows to stall.
    Naive,
    /// Mean curvature motion (implicit, cotangent Laplacian): the baseline; rounds creases.
    Mcf,
}

/// Arguments of `crease denoise`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input mesh (OBJ, OFF, PLY or STL).
    pub input: PathBuf,
    /// Output mesh (format by extension; vertex order and faces are kept).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Method.
    #[arg(long, value_enum, default_value_t = Method::Tagc)]
    pub method: Method,
    /// Fidelity weight λ (relative: λ / h⁴ with h the mean edge length); descent to a
    /// stationary state [default: none; the discrepancy rule applies].
    #[arg(long, conflicts_with_all = ["time", "discrepancy"], value_parser = opts::positive)]
    pub lambda: Option<f64>,
    /// Stopping time, relative to the mean edge length h: t / h⁴ for the curvature flows (no
    /// fidelity), t / h² for mcf [default: none for the curvature flows, 0.5 for mcf].
    #[arg(long, conflicts_with = "discrepancy", value_parser = opts::non_negative)]
    pub time: Option<f64>,
    /// mcf: number of implicit steps the time is divided into.
    #[arg(long, default_value_t = 4, value_parser = opts::count)]
    pub mcf_steps: usize,
    /// mcf: rescale to the input's area after each step.
    #[arg(long)]
    pub restore_area: bool,
    /// Automatic rule (the default): stop when the RMS displacement reaches this multiple of the
    /// noise level estimated from the mesh [default: 1 when neither --lambda nor --time is
    /// given].
    #[arg(long, value_parser = opts::positive)]
    pub discrepancy: Option<f64>,
    /// Maximum number of steps.
    #[arg(long, default_value_t = FlowOptions::default().max_steps, value_parser = opts::count)]
    pub max_steps: usize,
    /// Largest vertex displacement per step, as a fraction of the local edge length.
    #[arg(long, default_value_t = FlowOptions::default().max_displacement, value_parser = opts::step_bound)]
    pub step: f64,
    /// Stop when the energy falls by less than this fraction over 50 steps.
    #[arg(long, default_value_t = FlowOptions::default().tolerance, value_parser = opts::non_negative)]
    pub tolerance: f64,
    /// Wall-clock limit in seconds [default: none].
    #[arg(long, value_parser = opts::positive)]
    pub wall_clock: Option<f64>,
    /// Vertex areas of the flow.
    #[arg(long, value_enum, default_value_t = AreaArg::Barycentric)]
    pub area: AreaArg,
    /// Move vertices along the full gradient instead of its normal component.
    #[arg(long)]
    pub unprojected: bool,
    /// Tangential relaxation per step (fraction of the way to the ring centroid; 0 = off).
    #[arg(long, default_value_t = 0.0, value_parser = opts::unit_interval)]
    pub relax: f64,
    /// Step scheme.
    #[arg(long, value_enum, default_value_t = DescentArg::Hybrid)]
    pub descent: DescentArg,
    /// File of vertex indices (0-based, one per line; `#` comments) held fixed [default: none].
    #[arg(long)]
    pub pin: Option<PathBuf>,
    /// Let boundary and non-manifold vertices move (they are held fixed by default).
    #[arg(long)]
    pub move_boundary: bool,
    /// Write a JSON report (parameters, per-step energy, step size, displacement, time, stop
    /// reason) [default: none].
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Allow the output to be the input file (it is replaced only once the result is complete).
    #[arg(long)]
    pub overwrite: bool,
    /// Print nothing but errors.
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,
    /// Plain progress lines on stderr when it is not a terminal.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Vertex area choice.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum AreaArg {
    /// One third of the incident triangle areas.
    Barycentric,
    /// Mixed Voronoi areas (Meyer et al. 2003).
    MixedVoronoi,
}

/// Step scheme choice.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum DescentArg {
    /// Explicit steps, with independent-set sweeps where they stall.
    Hybrid,
    /// Explicit steps only (the paper's scheme).
    Explicit,
    /// Independent-set sweeps only.
    Sweeps,
}

/// Reads a pin file: one 0-based vertex index per line, blank lines and `#` comments allowed.
pub fn read_pins(path: &Path) -> anyhow::Result<Vec<u32>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the pin file", path.display()))?;
    let mut pins = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: u32 = line.parse().with_context(|| {
            format!(
                "{}:{}: `{line}` is not a vertex index (0-based integer)",
                path.display(),
                k + 1
            )
        })?;
        pins.push(v);
    }
    Ok(pins)
}

impl Args {
    /// The flow options these arguments ask for.
    pub fn flow_options(&self) -> anyhow::Result<FlowOptions> {
        let d = FlowOptions::default();
        let strength = match (self.lambda, self.time, self.discrepancy) {
            (Some(l), _, _) => Strength::Lambda(l),
            (_, Some(t), _) => Strength::Time(t),
            (_, _, Some(f)) => Strength::Discrepancy(f),
            _ => d.strength,
        };
        let pins = match &self.pin {
            Some(p) => read_pins(p)?,
            None => Vec::new(),
        };
        Ok(FlowOptions {
            energy: match self.method {
                Method::Naive => Energy::Naive,
                _ => Energy::Tagc,
            },
            strength,
            max_displacement: self.step,
            max_steps: self.max_steps,
            tolerance: self.tolerance,
            wall_clock: self.wall_clock,
            area: match self.area {
                AreaArg::Barycentric => AreaKind::Barycentric,
                AreaArg::MixedVoronoi => AreaKind::MixedVoronoi,
            },
            projection: if self.unprojected {
                Projection::None
            } else {
                Projection::Normal
            },
            relaxation: self.relax,
            descent: match self.descent {
                DescentArg::Hybrid => Descent::Hybrid,
                DescentArg::Explicit => Descent::Explicit,
                DescentArg::Sweeps => Descent::Sweeps,
            },
            fix_boundary: !self.move_boundary,
            pins,
            ..d
        })
    }
}

/// Checks every output path before any work (see [`crate::outputs`]).
fn check_outputs(args: &Args) -> anyhow::Result<()> {
    let mut outs = vec![Output::new("-o", &args.output, outputs::MESH)];
    if let Some(r) = &args.report {
        outs.push(Output::new("--report", r, outputs::JSON));
    }
    let mut inputs = vec![args.input.as_path()];
    if let Some(p) = &args.pin {
        inputs.push(p.as_path());
    }
    outputs::check_all(&outs, &inputs, args.overwrite)
}

/// The paths of the run's outputs.
fn output_paths(args: &Args) -> Vec<&Path> {
    let mut v = vec![args.output.as_path()];
    if let Some(r) = &args.report {
        v.push(r.as_path());
    }
    v
}

/// Sets up quiet mode, the load warnings' wording and the Ctrl-C handler.
fn prepare(args: &Args) {
    crate::load::set_wording(if args.quiet {
        crate::load::Boundary::Quiet
    } else if args.move_boundary {
        crate::load::Boundary::Moved
    } else {
        crate::load::Boundary::Fixed
    });
    cancel::install(&output_paths(args));
}

/// The lengths of a curvature flow report in both units.
#[derive(serde::Serialize)]
struct FlowLengths {
    /// What `h` is.
    unit: &'static str,
    /// `h` in mesh units.
    h: f64,
    noise_estimate: report::Length,
    discrepancy_target: Option<report::Length>,
    rms_displacement: report::Length,
}

/// The curvature flow report as written by `--report`: the flow's report with the stop reason
/// in words and its lengths in both units.
#[derive(serde::Serialize)]
struct FlowFileReport<'a> {
    stop_reason_text: String,
    lengths: FlowLengths,
    #[serde(flatten)]
    report: &'a crease::flow::FlowReport,
}

fn flow_file_report(r: &crease::flow::FlowReport) -> FlowFileReport<'_> {
    let h = r.mean_edge_length;
    FlowFileReport {
        stop_reason_text: stop::flow_reason(r),
        lengths: FlowLengths {
            unit: "h, the mean edge length of the input, in mesh units",
            h,
            noise_estimate: report::Length::of(r.noise_estimate, h),
            discrepancy_target: r.discrepancy_target.map(|t| report::Length::of(t, h)),
            rms_displacement: report::Length::of(
                r.steps.last().map_or(0.0, |s| s.rms_displacement),
                h,
            ),
        },
        report: r,
    }
}

/// Writes the result mesh and, if asked, the JSON report; a non-finite result is refused and
/// nothing is written.
fn write_outputs(
    args: &Args,
    out: &crease::Mesh,
    report: &impl serde::Serialize,
) -> anyhow::Result<()> {
    if out.positions().iter().any(|p| !p.is_finite()) {
        bail!(
            "{}: the result has a non-finite coordinate; nothing written",
            args.input.display()
        );
    }
    let json = match &args.report {
        Some(_) => Some(report::to_json(
            report::Head::new(&[args.input.as_path()], &output_paths(args)),
            report,
        )?),
        None => None,
    };
    crate::load::print_write_warnings(
        &args.output,
        crease::mesh::io::write_mesh(&args.output, out)?,
    );
    if let (Some(path), Some(json)) = (&args.report, json) {
        report::write(path, &json)?;
    }
    Ok(())
}

/// Runs mean curvature motion for `crease denoise --method mcf`.
fn run_mcf(args: &Args, mesh: &crease::Mesh) -> anyhow::Result<()> {
    if args.lambda.is_some() || args.discrepancy.is_some() {
        bail!("--lambda and --discrepancy apply to the curvature flows, not to mcf (use --time)");
    }
    let d = crease::flow::mcf::McfOptions::default();
    let opts = crease::flow::mcf::McfOptions {
        time: args.time.unwrap_or(d.time),
        steps: args.mcf_steps,
        restore_area: args.restore_area,
        ..d
    };
    let (out, report) = crease::flow::mcf::mean_curvature_flow(mesh, &opts)
        .with_context(|| format!("{}: mean curvature motion failed", args.input.display()))?;
    #[derive(serde::Serialize)]
    struct McfFileReport<'a> {
        options: &'a crease::flow::mcf::McfOptions,
        length_unit: &'static str,
        #[serde(flatten)]
        report: &'a crease::flow::mcf::McfReport,
    }
    let file_report = McfFileReport {
        options: &opts,
        length_unit: "mesh units; time is absolute (time / h² relative, h = mean_edge_length)",
        report: &report,
    };
    write_outputs(args, &out, &file_report)?;
    if !args.quiet {
        println!(
            "{} -> {}: mean curvature motion, time {} h², {} steps",
            args.input.display(),
            args.output.display(),
            opts.time,
            opts.steps
        );
    }
    Ok(())
}

/// The one-line summary of a curvature flow run.
fn summary(args: &Args, r: &crease::flow::FlowReport) -> String {
    format!(
        "{} -> {}: {} steps ({}), E {:.4} -> {:.4}, noise estimate {:.3} h = {} mesh units, {:.2} s",
        args.input.display(),
        args.output.display(),
        r.steps_taken,
        stop::flow_reason(r),
        r.energy_initial,
        r.energy_final,
        r.noise_estimate,
        crease::render::colormap::format_value(r.noise_estimate * r.mean_edge_length),
        r.seconds
    )
}

/// Prints the warnings of a finished run on stderr (not with `--quiet`).
fn warn_about_stop(args: &Args, r: &crease::flow::FlowReport) {
    if args.quiet {
        return;
    }
    if r.stop_reason == crease::flow::StopReason::Cancelled {
        eprintln!(
            "crease: warning: cancelled at step {}; {} holds the iterate reached",
            r.steps_taken,
            args.output.display()
        );
    } else if let Some(w) = stop::flow_warning(r) {
        eprintln!("crease: warning: {w}");
    }
}

/// Runs `crease denoise`.
pub fn run(args: Args) -> anyhow::Result<()> {
    check_outputs(&args)?;
    prepare(&args);
    let opts = args.flow_options()?;
    let mesh = load_mesh(&args.input)?;
    if args.method == Method::Mcf {
        return run_mcf(&args, &mesh);
    }
    let mut prog = progress::FlowProgress::new(progress::mode(args.quiet, args.verbose), &opts);
    let mut cb = |p: &crease::flow::Progress| {
        prog.update(p);
        !cancel::requested()
    };
    let (out, report) = curvature_flow(&mesh, &opts, &mut cb)
        .with_context(|| format!("{}: the flow failed", args.input.display()))?;
    prog.finish();
    write_outputs(&args, &out, &flow_file_report(&report))?;
    warn_about_stop(&args, &report);
    if !args.quiet {
        println!("{}", summary(&args, &report));
    }
    Ok(())
}
