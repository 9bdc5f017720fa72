//! `crease denoise IN -o OUT`: any method of the library's registry
//! ([`crease::eval::denoiser`]): total absolute Gaussian curvature flow (default), the naive
//! energy's flow, mean curvature motion, bilateral normal filtering.

use crate::load::load_mesh_to_rewrite;
use crate::outputs::{self, Output};
use crate::{cancel, opts, progress, report, stop};
use anyhow::{bail, Context};
use crease::eval::denoiser::{self, DenoiseError, OptionMap, OptionValue, Request};
use std::path::{Path, PathBuf};

/// Arguments of `crease denoise`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input mesh (OBJ, OFF, PLY or STL).
    pub input: PathBuf,
    /// Output mesh (format by extension; vertex order and faces are kept).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Method, by its name in the registry: tagc (default), naive, mcf or bnf. Each option below
    /// applies to the methods it names; giving one to another method is an error.
    #[arg(long, default_value = "tagc")]
    pub method: String,
    /// tagc, naive: where the descent starts: `bnf` (the result of bilateral normal filtering,
    /// when it lowers the energy) or `none` (the input: the paper's flow, with the discrepancy
    /// rule and hybrid steps unless given) [default: bnf for tagc, none for naive].
    #[arg(long, value_enum)]
    pub init: Option<InitArg>,
    /// tagc, naive: stop when the energy fell by less than this fraction over the last 5 steps
    /// [default: 0.05 for tagc with --init bnf, when no other strength is given, and 0.1 where
    /// the start reads a curved surface; a fraction given holds everywhere].
    #[arg(long, conflicts_with_all = ["time", "discrepancy", "lambda"], value_parser = opts::positive)]
    pub settle: Option<f64>,
    /// tagc, naive: fidelity weight, in units of h⁻⁴ (h the mean edge length); descent to a
    /// stationary state [default: none].
    #[arg(long, conflicts_with_all = ["time", "discrepancy"], value_parser = opts::positive)]
    pub lambda: Option<f64>,
    /// Stopping time in the method's unit: t / h⁴ for tagc and naive (no fidelity; the flow time,
    /// the sum of the steps' times, under every --descent), t / h² for mcf [default: none for
    /// tagc and naive, 0.5 for mcf].
    #[arg(long, conflicts_with = "discrepancy", value_parser = opts::non_negative)]
    pub time: Option<f64>,
    /// mcf: number of implicit steps the time is divided into [default: 4].
    #[arg(long, value_parser = opts::count)]
    pub mcf_steps: Option<usize>,
    /// mcf: rescale to the input's area after each step.
    #[arg(long)]
    pub restore_area: bool,
    /// tagc, naive: stop when the RMS displacement from the input reaches this multiple of the
    /// noise level estimated from the mesh [default: 1 with --init none or naive, when neither
    /// --lambda nor --time is given].
    #[arg(long, value_parser = opts::positive)]
    pub discrepancy: Option<f64>,
    /// tagc, naive: maximum number of steps [default: 1000].
    #[arg(long, value_parser = opts::count)]
    pub max_steps: Option<usize>,
    /// tagc, naive: largest vertex displacement per step, as a fraction of the local edge
    /// length, under every --descent [default: 0.02].
    #[arg(long, value_parser = opts::step_bound)]
    pub step: Option<f64>,
    /// tagc, naive: stop when the energy falls by less than this fraction over 50 steps
    /// [default: 1e-6].
    #[arg(long, value_parser = opts::non_negative)]
    pub tolerance: Option<f64>,
    /// tagc, naive: wall-clock limit in seconds [default: none].
    #[arg(long, value_parser = opts::positive)]
    pub wall_clock: Option<f64>,
    /// tagc, naive: vertex areas of the flow [default: barycentric].
    #[arg(long, value_enum)]
    pub area: Option<AreaArg>,
    /// tagc, naive: move vertices along the full gradient instead of its normal component.
    #[arg(long)]
    pub unprojected: bool,
    /// tagc, naive: tangential relaxation per explicit step (fraction of the way to the ring
    /// centroid, shortened with the step; not counted by the discrepancy rule) [default: 0].
    #[arg(long, value_parser = opts::unit_interval)]
    pub relax: Option<f64>,
    /// tagc, naive: step scheme [default: hybrid; `--descent explicit --settle 0.01` is the
    /// previous default after the filtering start].
    #[arg(long, value_enum)]
    pub descent: Option<DescentArg>,
    /// bnf: range parameter σ_s of the normal-difference Gaussian [default: 0.35].
    #[arg(long, value_parser = opts::positive)]
    pub sigma_s: Option<f64>,
    /// bnf: normal filtering iterations [default: 20].
    #[arg(long, value_parser = opts::count)]
    pub normal_iterations: Option<usize>,
    /// bnf: vertex update iterations [default: 10].
    #[arg(long, value_parser = opts::count)]
    pub vertex_iterations: Option<usize>,
    /// Any option of the method by its registry name, as NAME=VALUE (repeatable), e.g.
    /// `-O sigma_s=0.5` [default: none].
    #[arg(short = 'O', long = "option", value_name = "NAME=VALUE")]
    pub options: Vec<String>,
    /// File of vertex indices (0-based, one per line; `#` comments) held fixed [default: none].
    #[arg(long)]
    pub pin: Option<PathBuf>,
    /// tagc, naive, bnf: let boundary and non-manifold vertices move (they are held fixed by
    /// default).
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
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum AreaArg {
    /// One third of the incident triangle areas.
    Barycentric,
    /// Mixed Voronoi areas (Meyer et al. 2003).
    MixedVoronoi,
}

/// Starting point choice.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitArg {
    /// The result of bilateral normal filtering.
    Bnf,
    /// The input.
    None,
}

/// Step scheme choice.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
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
    /// The method options given on the command line, each with the flag it came from.
    fn given_options(&self) -> anyhow::Result<Vec<(String, String, OptionValue)>> {
        let mut o: Vec<(String, String, OptionValue)> = Vec::new();
        let mut num = |flag: &str, name: &str, v: Option<f64>| {
            if let Some(x) = v {
                o.push((format!("--{flag}"), name.into(), x.into()));
            }
        };
        num("lambda", "lambda", self.lambda);
        num("time", "time", self.time);
        num("discrepancy", "discrepancy", self.discrepancy);
        num("settle", "settle", self.settle);
        num("step", "step", self.step);
        num("tolerance", "tolerance", self.tolerance);
        num("wall-clock", "wall_clock", self.wall_clock);
        num("relax", "relax", self.relax);
        num("sigma-s", "sigma_s", self.sigma_s);
        let counts = [
            ("mcf-steps", "steps", self.mcf_steps),
            ("max-steps", "max_steps", self.max_steps),
            (
                "normal-iterations",
                "normal_iterations",
                self.normal_iterations,
            ),
            (
                "vertex-iterations",
                "vertex_iterations",
                self.vertex_iterations,
            ),
        ];
        for (flag, name, v) in counts {
            if let Some(x) = v {
                o.push((format!("--{flag}"), name.into(), x.into()));
            }
        }
        let flags = [
            ("restore-area", "restore_area", self.restore_area),
            ("unprojected", "unprojected", self.unprojected),
            ("move-boundary", "move_boundary", self.move_boundary),
        ];
        for (flag, name, v) in flags {
            if v {
                o.push((format!("--{flag}"), name.into(), true.into()));
            }
        }
        if let Some(a) = self.area {
            let v = match a {
                AreaArg::Barycentric => "barycentric",
                AreaArg::MixedVoronoi => "mixed-voronoi",
            };
            o.push(("--area".into(), "area".into(), v.into()));
        }
        if let Some(i) = self.init {
            let v = match i {
                InitArg::Bnf => "bnf",
                InitArg::None => "none",
            };
            o.push(("--init".into(), "init".into(), v.into()));
        }
        if let Some(d) = self.descent {
            let v = match d {
                DescentArg::Hybrid => "hybrid",
                DescentArg::Explicit => "explicit",
                DescentArg::Sweeps => "sweeps",
            };
            o.push(("--descent".into(), "descent".into(), v.into()));
        }
        for kv in &self.options {
            let Some((k, v)) = kv.split_once('=') else {
                bail!("--option `{kv}`: expected NAME=VALUE");
            };
            let k = k.trim().replace('-', "_");
            if let Some((flag, _, _)) = o.iter().find(|(_, n, _)| *n == k) {
                bail!("option `{k}` is given twice (by {flag} and by --option)");
            }
            o.push((
                format!("--option {kv}"),
                k,
                OptionValue::Text(v.trim().into()),
            ));
        }
        Ok(o)
    }

    /// The registry request these arguments ask for, checked against the method: an option the
    /// method does not have is an error naming the flag and the method.
    pub fn request(&self) -> anyhow::Result<(&'static dyn denoiser::Method, Request)> {
        let method = denoiser::find(&self.method)?;
        let given = self.given_options()?;
        let options: OptionMap = given
            .iter()
            .map(|(_, n, v)| (n.clone(), v.clone()))
            .collect();
        if let Err(e) = denoiser::check_options(method, &options) {
            if let DenoiseError::UnknownOption { option, known, .. } = &e {
                let flag = given
                    .iter()
                    .find(|(_, n, _)| n == option)
                    .map(|(f, _, _)| f.as_str())
                    .unwrap_or(option);
                bail!(
                    "{flag} does not apply to --method {} (its options: {known})",
                    method.name()
                );
            }
            return Err(e.into());
        }
        let pins = match &self.pin {
            Some(p) => read_pins(p)?,
            None => Vec::new(),
        };
        Ok((method, Request { options, pins }))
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
    /// Input vertices welded to a coincident one for the run (seams); absent when none.
    #[serde(skip_serializing_if = "Option::is_none")]
    welded_vertices: Option<usize>,
    #[serde(flatten)]
    report: &'a crease::flow::FlowReport,
}

fn flow_file_report(r: &crease::flow::FlowReport, welded: usize) -> FlowFileReport<'_> {
    let h = r.mean_edge_length;
    FlowFileReport {
        welded_vertices: (welded > 0).then_some(welded),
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
    write_options: &crease::mesh::io::WriteOptions,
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
        crease::mesh::io::write_mesh_with(&args.output, out, write_options)?,
    );
    if let (Some(path), Some(json)) = (&args.report, json) {
        report::write(path, &json)?;
    }
    Ok(())
}

/// The one-line summary of a curvature flow run.
fn summary(args: &Args, r: &crease::flow::FlowReport, welded: usize) -> String {
    let opened = match r.collapsed {
        Some(c) if c.collapsed_after == 0 => {
            format!("{} collapsed faces opened, ", c.collapsed_before)
        }
        Some(c) => format!(
            "{} of {} collapsed faces opened (the rest held), ",
            c.collapsed_before - c.collapsed_after,
            c.collapsed_before
        ),
        None => String::new(),
    };
    let welded = welded_summary(welded);
    format!(
        "{} -> {}: {welded}{opened}{}{} steps ({}), E {:.4} -> {:.4}, noise estimate {:.3} h = {} mesh units, {:.2} s",
        args.input.display(),
        args.output.display(),
        start_summary(r),
        r.steps_taken,
        stop::flow_reason(r),
        r.energy_initial,
        r.energy_final,
        r.noise_estimate,
        crease::render::colormap::format_value(r.noise_estimate * r.mean_edge_length),
        r.seconds
    )
}

/// What the unfolding after the filtering start did, for [`start_summary`]: ", 3 folded faces
/// unfolded", or both counts when it left more folds than it found (a face next to a vertex far
/// out can fold as its neighbours move).
fn unfolded_summary(u: Option<crease::flow::untangle::UntangleReport>) -> String {
    match u {
        Some(u) if u.folded_after > u.folded_before => format!(
            ", folded faces {} before the unfolding and {} after",
            u.folded_before, u.folded_after
        ),
        Some(u) if u.folded_before > 0 => format!(
            ", {} folded faces unfolded",
            u.folded_before - u.folded_after
        ),
        _ => String::new(),
    }
}

/// How the descent started, when it started from the filtering initialisation: "bilateral
/// start (σ_s 0.35, 12 normal iterations, noise read as correlated, 3 folded faces unfolded),
/// then " (the noise kind only when it is not white).
fn start_summary(r: &crease::flow::FlowReport) -> String {
    let (crease::flow::Init::Bnf, Some(b)) = (r.init_used, &r.init_report) else {
        return String::new();
    };
    let unfolded = unfolded_summary(r.init_untangle);
    let noise = match (b.noise, b.narrowed_from) {
        (Some(n), _) if n.kind != crease::flow::noise_kind::NoiseKind::White => {
            format!(", noise read as {}", n.label())
        }
        // a white reading's narrow run from a kernel narrower than the strong-noise one: the
        // noise looked partly correlated, or its displacements' tail was heavy (a level varying
        // across the part, noise in random directions)
        // (`NoiseReading::narrowed_range`)
        (Some(n), Some(s)) if s < crease::flow::noise_kind::STRONG_SIGMA_S => {
            if n.white_by_tail() {
                ", noise read as white with a heavy tail".to_string()
            } else {
                ", noise read as white with a correlated part".to_string()
            }
        }
        _ => String::new(),
    };
    let kernel = match (b.widened_from, b.narrowed_from) {
        (_, Some(_)) => " run on over flat pieces, past the target".to_string(),
        (Some(s), None) => format!(" widened from {s:.2} for a curved surface"),
        (None, None) => String::new(),
    };
    format!(
        "bilateral start (σ_s {:.3}{kernel}, {} normal iterations{noise}{unfolded}), then ",
        b.options.sigma_s, b.normal_iterations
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
    let (method, request) = args.request()?;
    prepare(&args);
    let (mesh, write_options) = load_mesh_to_rewrite(&args.input)?;
    let mode = progress::mode(args.quiet, args.verbose);
    // the curvature flows get the bar with an ETA from their stopping rule's progress
    let flow_opts = match args.method.as_str() {
        "tagc" | "naive" => {
            let energy = if args.method == "naive" {
                crease::flow::Energy::Naive
            } else {
                crease::flow::Energy::Tagc
            };
            Some(denoiser::CurvatureFlowMethod(energy).flow_options(&request)?)
        }
        _ => None,
    };
    let mut flow_prog = flow_opts
        .as_ref()
        .map(|o| progress::FlowProgress::new(mode, o));
    let bar = if flow_prog.is_none() {
        progress::bar(mode, 1000, "{spinner} [{elapsed_precise}] {wide_bar} {msg}")
    } else {
        None
    };
    let mut last_line = std::time::Instant::now();
    let mut cb = |p: &denoiser::MethodProgress| {
        if let Some(fp) = flow_prog.as_mut() {
            fp.update(&crease::flow::Progress {
                step: p.step,
                max_steps: p.max_steps,
                energy: p.energy.unwrap_or(f64::NAN),
                fraction: p.fraction,
                positions: p.positions,
                rms_displacement: p.rms_displacement.unwrap_or(0.0),
                time: 0.0,
                noise_estimate: f64::NAN,
            });
            return !cancel::requested();
        }
        let frac = p
            .fraction
            .unwrap_or(0.0)
            .max(p.step as f64 / p.max_steps.max(1) as f64);
        if let Some(b) = &bar {
            b.set_position((frac * 1000.0) as u64);
            b.set_message(format!("step {} of at most {}", p.step, p.max_steps));
        } else if mode == progress::Mode::Lines && last_line.elapsed().as_secs_f64() > 1.0 {
            eprintln!(
                "step {} of at most {} ({:.0}%)",
                p.step,
                p.max_steps,
                frac * 100.0
            );
            last_line = std::time::Instant::now();
        }
        !cancel::requested()
    };
    let output = denoiser::run_method(method, &mesh, &request, &mut cb)
        .with_context(|| format!("{}: denoising failed", args.input.display()))?;
    if let Some(fp) = &flow_prog {
        fp.finish();
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if let Some(r) = output.report_as::<crease::flow::FlowReport>() {
        let welded = output.welded_vertices;
        write_outputs(
            &args,
            &output.mesh,
            &write_options,
            &flow_file_report(r, welded),
        )?;
        warn_about_stop(&args, r);
        if !args.quiet {
            println!("{}", summary(&args, r, welded));
        }
        return Ok(());
    }
    write_outputs(&args, &output.mesh, &write_options, &output.report_json())?;
    if !args.quiet {
        println!(
            "{} -> {}: {} ({}): {}{}",
            args.input.display(),
            args.output.display(),
            output.method,
            output.strength,
            welded_summary(output.welded_vertices),
            output.report.summary()
        );
    }
    Ok(())
}

/// "1204 seam vertices welded, " when the run welded coincident boundary vertices, else "".
fn welded_summary(welded: usize) -> String {
    match welded {
        0 => String::new(),
        1 => "1 seam vertex welded, ".into(),
        n => format!("{n} seam vertices welded, "),
    }
}

#[cfg(test)]
mod tests {
    use super::unfolded_summary;
    use crease::flow::untangle::UntangleReport;

    #[test]
    fn the_unfolding_summary_never_wraps_below_zero() {
        let r = |folded_before, folded_after| {
            unfolded_summary(Some(UntangleReport {
                folded_before,
                folded_after,
                passes: 10,
            }))
        };
        assert_eq!(r(5, 2), ", 3 folded faces unfolded");
        // a regression: 2 before and 11 after printed 18446744073709551607 faces unfolded
        assert_eq!(
            r(2, 11),
            ", folded faces 2 before the unfolding and 11 after"
        );
        assert_eq!(r(0, 0), "");
        assert_eq!(unfolded_summary(None), "");
    }
}
