//! `crease denoise IN -o OUT`: total absolute Gaussian curvature flow (default), the naive
//! energy's flow, or mean curvature motion.

use crate::load::load_mesh;
use crate::progress;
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
    /// stationary state.
    #[arg(long, conflicts_with_all = ["time", "discrepancy"])]
    pub lambda: Option<f64>,
    /// Stopping time, relative to the mean edge length h: t / h⁴ for the curvature flows (no
    /// fidelity), t / h² for mcf (default 0.5).
    #[arg(long, conflicts_with = "discrepancy")]
    pub time: Option<f64>,
    /// mcf: number of implicit steps the time is divided into.
    #[arg(long, default_value_t = 4)]
    pub mcf_steps: usize,
    /// mcf: rescale to the input's area after each step.
    #[arg(long)]
    pub restore_area: bool,
    /// Automatic rule (the default): stop when the RMS displacement reaches this multiple of the
    /// noise level estimated from the mesh.
    #[arg(long)]
    pub discrepancy: Option<f64>,
    /// Maximum number of steps.
    #[arg(long, default_value_t = FlowOptions::default().max_steps)]
    pub max_steps: usize,
    /// Largest vertex displacement per step, as a fraction of the local edge length.
    #[arg(long, default_value_t = FlowOptions::default().max_displacement)]
    pub step: f64,
    /// Stop when the energy falls by less than this fraction over 50 steps.
    #[arg(long, default_value_t = FlowOptions::default().tolerance)]
    pub tolerance: f64,
    /// Wall-clock limit in seconds.
    #[arg(long)]
    pub wall_clock: Option<f64>,
    /// Vertex areas of the flow.
    #[arg(long, value_enum, default_value_t = AreaArg::Barycentric)]
    pub area: AreaArg,
    /// Move vertices along the full gradient instead of its normal component.
    #[arg(long)]
    pub unprojected: bool,
    /// Tangential relaxation per step (fraction of the way to the ring centroid; 0 = off).
    #[arg(long, default_value_t = 0.0)]
    pub relax: f64,
    /// Step scheme.
    #[arg(long, value_enum, default_value_t = DescentArg::Hybrid)]
    pub descent: DescentArg,
    /// File of vertex indices (0-based, one per line; `#` comments) held fixed.
    #[arg(long)]
    pub pin: Option<PathBuf>,
    /// Let boundary and non-manifold vertices move (they are held fixed by default).
    #[arg(long)]
    pub move_boundary: bool,
    /// Write a JSON report (parameters, per-step energy, step size, displacement, time, stop
    /// reason).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(short, long)]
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
    crate::load::print_write_warnings(
        &args.output,
        crease::mesh::io::write_mesh(&args.output, out)?,
    );
    if let Some(path) = &args.report {
        let json = serde_json::to_string_pretty(report)?;
        crease::mesh::io::write_atomically(path, |w| w.write_all(json.as_bytes()))?;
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
    write_outputs(args, &out, &report)?;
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

/// Runs `crease denoise`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let opts = args.flow_options()?;
    let mesh = load_mesh(&args.input)?;
    if args.method == Method::Mcf {
        return run_mcf(&args, &mesh);
    }
    let mode = progress::mode(args.quiet, args.verbose);
    let bar = progress::bar(
        mode,
        1000,
        "{spinner} [{elapsed_precise}] {wide_bar} {msg} ETA {eta}",
    );
    let mut last_line = std::time::Instant::now();
    let mut cb = |p: &crease::flow::Progress| {
        let frac = p
            .fraction
            .unwrap_or(0.0)
            .max(p.step as f64 / p.max_steps.max(1) as f64);
        if let Some(b) = &bar {
            b.set_position((frac * 1000.0) as u64);
            b.set_message(format!("step {} E={:.4}", p.step, p.energy));
        } else if mode == progress::Mode::Lines && last_line.elapsed().as_secs_f64() > 1.0 {
            eprintln!(
                "step {} energy {:.6} ({:.0}%)",
                p.step,
                p.energy,
                frac * 100.0
            );
            last_line = std::time::Instant::now();
        }
        true
    };
    let (out, report) = curvature_flow(&mesh, &opts, &mut cb)
        .with_context(|| format!("{}: the flow failed", args.input.display()))?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    write_outputs(&args, &out, &report)?;
    if !args.quiet {
        println!(
            "{} -> {}: {} steps ({:?}), E {:.4} -> {:.4}, noise estimate {:.3} h, {:.2} s",
            args.input.display(),
            args.output.display(),
            report.steps_taken,
            report.stop_reason,
            report.energy_initial,
            report.energy_final,
            report.noise_estimate,
            report.seconds
        );
    }
    Ok(())
}
