//! The denoising methods behind `crease.denoise` and the curve models behind `crease.curve`.
//!
//! `crease.denoise` dispatches through the library's registry of methods
//! ([`crease::eval::denoiser`]), as `crease denoise` does: [`run`] is the one entry point, with
//! no code of its own for any method, so every method the library registers (with its options,
//! defaults and checks) is available from Python as soon as it is registered. [`describe`]
//! lists the registry (names, descriptions, options with kind, unit and default) for the Python
//! layer's docstring and `crease.methods()`.

use crease::curve::{
    level_set_from_shape_with_progress, polygon_flow_with_progress, subdivide_checked,
    LevelSetOptions, PolygonFlowOptions, Shape,
};
use crease::eval::denoiser::{self, MethodProgress, OptionKind, Request};
use crease::flow::Energy;
use crease::mesh::Mesh;
use glam::DVec2;

/// The energy named `name` (`tagc` or `naive`).
pub fn energy(name: &str) -> Result<Energy, String> {
    match name {
        "tagc" => Ok(Energy::Tagc),
        "naive" => Ok(Energy::Naive),
        other => Err(format!(
            "invalid energy '{other}' (expected 'tagc' or 'naive')"
        )),
    }
}

/// What a denoising run returns to the Python layer.
pub struct Denoised {
    /// The result (input's vertex order and faces).
    pub mesh: Mesh,
    /// The JSON text of the method's report, as [`denoiser::Output::report_json`] gives it.
    pub report: String,
}

/// Runs the registry's method `method` on `mesh` with `request` (options by their registry
/// names, pins); `progress(step, energy, fraction)` is called after every iteration (`energy`
/// is `None` for methods without one; `fraction` in `[0, 1]` is the method's own measure of how
/// far it is towards its stopping rule, `None` when it has none, as for a settle rule) and stops
/// the run, which then returns its current iterate, by returning `false`.
///
/// # Errors
/// The registry's message: an unknown method (listing the known ones), an option the method
/// does not have or a value that does not fit it (naming option and method), conflicting
/// options, a request the method cannot honour (pins for mcf), or the method's failure.
pub fn run(
    mesh: &Mesh,
    method: &str,
    request: &Request,
    progress: &mut dyn FnMut(usize, Option<f64>, Option<f64>) -> bool,
) -> Result<Denoised, String> {
    let mut cb = |p: &MethodProgress| progress(p.step, p.energy, p.fraction);
    let out = denoiser::denoise(method, mesh, request, &mut cb).map_err(|e| e.to_string())?;
    Ok(Denoised {
        report: json(&out.report_json()),
        mesh: out.mesh,
    })
}

/// One option of a method, for Python.
#[derive(serde::Serialize)]
struct OptionInfo {
    name: &'static str,
    /// `number`, `count`, `flag` or `choice`.
    kind: &'static str,
    /// The words of a choice (empty otherwise).
    choices: &'static [&'static str],
    unit: &'static str,
    default: String,
    doc: &'static str,
}

/// One method of the registry, for Python.
#[derive(serde::Serialize)]
struct MethodInfo {
    name: &'static str,
    description: &'static str,
    options: Vec<OptionInfo>,
}

/// The registry as JSON: a list of `{name, description, options: [{name, kind, choices, unit,
/// default, doc}]}`, in registry order.
pub fn describe() -> String {
    let methods: Vec<MethodInfo> = denoiser::methods()
        .iter()
        .map(|m| MethodInfo {
            name: m.name(),
            description: m.description(),
            options: m
                .options()
                .into_iter()
                .map(|o| {
                    let (kind, choices): (&'static str, &'static [&'static str]) = match o.kind {
                        OptionKind::Number => ("number", &[]),
                        OptionKind::Count => ("count", &[]),
                        OptionKind::Flag => ("flag", &[]),
                        OptionKind::Choice(words) => ("choice", words),
                    };
                    OptionInfo {
                        name: o.name,
                        kind,
                        choices,
                        unit: o.unit,
                        default: o.default,
                        doc: o.doc,
                    }
                })
                .collect(),
        })
        .collect();
    json(&methods)
}

/// The JSON text of a report (field names as in the command line's `--report` file).
fn json(report: &impl serde::Serialize) -> String {
    serde_json::to_string(report).expect("reports serialise")
}

/// The options of `crease curve`, named as there; every field defaults to the command line's
/// default.
#[derive(Debug, Clone, Default, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurveOptions {
    /// Regularisation ε (polygon: radians², default 1e-6; level set: 1/cell², default 1e-4).
    pub epsilon: Option<f64>,
    /// Fidelity weight λ (default 0).
    pub lambda: f64,
    /// Stopping time in units of h³.
    pub time: Option<f64>,
    /// Step limit.
    pub max_steps: Option<usize>,
    /// Polygon model: first split edges longer than this.
    pub spacing: Option<f64>,
    /// Level set: grid cell size (default half the mean edge length).
    pub cell: Option<f64>,
}

impl CurveOptions {
    /// Lays the options both models share over a model's defaults.
    fn apply(
        &self,
        epsilon: &mut f64,
        lambda: &mut f64,
        time: &mut Option<f64>,
        max_steps: &mut usize,
    ) {
        *lambda = self.lambda;
        *time = self.time;
        if let Some(e) = self.epsilon {
            *epsilon = e;
        }
        if let Some(m) = self.max_steps {
            *max_steps = m;
        }
    }
}

/// Runs the curve model `model` (`polygon` or `levelset`) as `crease curve` does on polygon
/// input. Returns the result, the report's JSON text and the command line's warning, if any.
///
/// # Errors
/// The command line's message.
pub fn run_curve(
    polygons: Vec<Vec<DVec2>>,
    model: &str,
    opts: &CurveOptions,
    progress: &mut dyn FnMut(usize) -> bool,
) -> Result<(Shape, String, Option<String>), String> {
    let input = Shape::new(polygons).map_err(|e| format!("invalid shape: {e}"))?;
    // an option of the other model is an error, as on the command line
    match (model, opts.spacing.is_some(), opts.cell.is_some()) {
        ("polygon", _, true) => {
            return Err("cell applies to the level-set model, not to 'polygon'".to_string())
        }
        ("levelset", true, _) => {
            return Err("spacing applies to the polygon model, not to 'levelset'".to_string())
        }
        _ => {}
    }
    match model {
        "polygon" => {
            let mut o = PolygonFlowOptions::default();
            opts.apply(&mut o.epsilon, &mut o.lambda, &mut o.time, &mut o.max_steps);
            let shape = match opts.spacing {
                Some(s) => subdivide_checked(&input, s).map_err(|e| e.to_string())?,
                None => input,
            };
            shape
                .check_simple()
                .map_err(|e| format!("invalid shape: {e}"))?;
            let (result, report) =
                polygon_flow_with_progress(&shape, &o, progress).map_err(|e| e.to_string())?;
            let warning = result.check_simple().err().map(|e| {
                format!(
                    "the result is not a simple shape ({e}); a shorter time or a larger lambda avoids this"
                )
            });
            Ok((result, json(&report), warning))
        }
        "levelset" => {
            let mut o = LevelSetOptions::default();
            opts.apply(&mut o.epsilon, &mut o.lambda, &mut o.time, &mut o.max_steps);
            let dx = opts.cell.unwrap_or(0.5 * input.mean_edge_length());
            let (result, report) = level_set_from_shape_with_progress(&input, dx, 4, &o, progress)
                .map_err(|e| e.to_string())?;
            Ok((result.contour, json(&report), None))
        }
        other => Err(format!(
            "invalid model '{other}' (expected 'polygon' or 'levelset')"
        )),
    }
}
