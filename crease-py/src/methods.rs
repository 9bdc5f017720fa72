//! The denoising methods behind `crease.denoise` and `crease.curve`, with the command line's
//! options and defaults (`crease denoise`, `crease curve`), and the one function, [`run`], that
//! maps a method name to the library's entry points.

use crease::curve::{
    level_set_from_shape, polygon_flow, subdivide, LevelSetOptions, PolygonFlowOptions, Shape,
};
use crease::flow::mcf::{mean_curvature_flow, McfOptions};
use crease::flow::{
    curvature_flow, AreaKind, Descent, Energy, FlowOptions, Progress, Projection, Strength,
};
use crease::mesh::Mesh;
use glam::DVec2;

/// The options of `crease denoise`, named as there (`--max-steps` is `max_steps`); every field
/// defaults to the command line's default.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DenoiseOptions {
    /// Fidelity weight, relative (`λ / h⁴`); descent to a stationary state.
    pub lambda: Option<f64>,
    /// Stopping time, relative (`t / h⁴`; `t / h²` for mcf, default 0.5).
    pub time: Option<f64>,
    /// Factor of the discrepancy rule (the default rule, factor 1).
    pub discrepancy: Option<f64>,
    /// Maximum number of steps.
    pub max_steps: usize,
    /// Largest vertex displacement per step, as a fraction of the local edge length.
    pub step: f64,
    /// Relative energy decrease over 50 steps below which the flow stops.
    pub tolerance: f64,
    /// Wall-clock limit in seconds.
    pub wall_clock: Option<f64>,
    /// `barycentric` or `mixed-voronoi`.
    pub area: String,
    /// Move along the full gradient instead of its normal component.
    pub unprojected: bool,
    /// Tangential relaxation per step.
    pub relax: f64,
    /// `hybrid`, `explicit` or `sweeps`.
    pub descent: String,
    /// Vertices held fixed (0-based).
    pub pins: Vec<u32>,
    /// Let boundary and non-manifold vertices move.
    pub move_boundary: bool,
    /// mcf: number of implicit steps.
    pub mcf_steps: usize,
    /// mcf: rescale to the input's area after each step.
    pub restore_area: bool,
}

impl Default for DenoiseOptions {
    fn default() -> Self {
        let d = FlowOptions::default();
        DenoiseOptions {
            lambda: None,
            time: None,
            discrepancy: None,
            max_steps: d.max_steps,
            step: d.max_displacement,
            tolerance: d.tolerance,
            wall_clock: None,
            area: "barycentric".into(),
            unprojected: false,
            relax: 0.0,
            descent: "hybrid".into(),
            pins: Vec::new(),
            move_boundary: false,
            mcf_steps: McfOptions::default().steps,
            restore_area: false,
        }
    }
}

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

impl DenoiseOptions {
    /// The flow options, as `crease denoise` builds them.
    fn flow_options(&self, energy: Energy) -> Result<FlowOptions, String> {
        let d = FlowOptions::default();
        let strength = match (self.lambda, self.time, self.discrepancy) {
            (Some(_), Some(_), _) => return Err("lambda cannot be used with time".into()),
            (Some(_), _, Some(_)) => return Err("lambda cannot be used with discrepancy".into()),
            (_, Some(_), Some(_)) => return Err("time cannot be used with discrepancy".into()),
            (Some(l), _, _) => Strength::Lambda(l),
            (_, Some(t), _) => Strength::Time(t),
            (_, _, Some(f)) => Strength::Discrepancy(f),
            _ => d.strength,
        };
        let area = match self.area.as_str() {
            "barycentric" => AreaKind::Barycentric,
            "mixed-voronoi" => AreaKind::MixedVoronoi,
            other => {
                return Err(format!(
                    "invalid area '{other}' (expected 'barycentric' or 'mixed-voronoi')"
                ))
            }
        };
        let descent = match self.descent.as_str() {
            "hybrid" => Descent::Hybrid,
            "explicit" => Descent::Explicit,
            "sweeps" => Descent::Sweeps,
            other => {
                return Err(format!(
                    "invalid descent '{other}' (expected 'hybrid', 'explicit' or 'sweeps')"
                ))
            }
        };
        Ok(FlowOptions {
            energy,
            strength,
            max_displacement: self.step,
            max_steps: self.max_steps,
            tolerance: self.tolerance,
            wall_clock: self.wall_clock,
            area,
            projection: if self.unprojected {
                Projection::None
            } else {
                Projection::Normal
            },
            relaxation: self.relax,
            descent,
            fix_boundary: !self.move_boundary,
            pins: self.pins.clone(),
            ..d
        })
    }
}

/// Runs denoising method `method` (`tagc`, `naive` or `mcf`) on `mesh` with the command line's
/// semantics; `progress(step, energy)` is called after every step of the curvature flows and
/// stops the run (keeping the current iterate) by returning `false`. Returns the result and the
/// JSON text of the report `crease denoise --report` writes.
///
/// # Errors
/// The message the command line prints after the input's name.
pub fn run(
    mesh: &Mesh,
    method: &str,
    opts: &DenoiseOptions,
    progress: &mut dyn FnMut(usize, f64) -> bool,
) -> Result<(Mesh, String), String> {
    match method {
        "tagc" | "naive" => {
            let flow = opts.flow_options(energy(method)?)?;
            let mut cb = |p: &Progress| progress(p.step, p.energy);
            let (out, report) = curvature_flow(mesh, &flow, &mut cb)
                .map_err(|e| format!("the flow failed: {e}"))?;
            Ok((out, json(&report)))
        }
        "mcf" => {
            if opts.lambda.is_some() || opts.discrepancy.is_some() {
                return Err(
                    "lambda and discrepancy apply to the curvature flows, not to mcf (use time)"
                        .into(),
                );
            }
            let d = McfOptions::default();
            let mcf = McfOptions {
                time: opts.time.unwrap_or(d.time),
                steps: opts.mcf_steps,
                restore_area: opts.restore_area,
                ..d
            };
            let (out, report) = mean_curvature_flow(mesh, &mcf)
                .map_err(|e| format!("mean curvature motion failed: {e}"))?;
            Ok((out, json(&report)))
        }
        other => Err(format!(
            "invalid method '{other}' (expected 'tagc', 'naive' or 'mcf')"
        )),
    }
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

/// Runs the curve model `model` (`polygon` or `levelset`) as `crease curve` does on polygon
/// input. Returns the result, the report's JSON text and the command line's warning, if any.
///
/// # Errors
/// The command line's message.
pub fn run_curve(
    polygons: Vec<Vec<DVec2>>,
    model: &str,
    opts: &CurveOptions,
) -> Result<(Shape, String, Option<String>), String> {
    let input = Shape::new(polygons).map_err(|e| format!("invalid shape: {e}"))?;
    match model {
        "polygon" => {
            let mut o = PolygonFlowOptions {
                lambda: opts.lambda,
                time: opts.time,
                ..Default::default()
            };
            if let Some(e) = opts.epsilon {
                o.epsilon = e;
            }
            if let Some(m) = opts.max_steps {
                o.max_steps = m;
            }
            let shape = match opts.spacing {
                Some(s) => subdivide(&input, s),
                None => input,
            };
            shape
                .check_simple()
                .map_err(|e| format!("invalid shape: {e}"))?;
            let (result, report) = polygon_flow(&shape, &o).map_err(|e| e.to_string())?;
            let warning = result.check_simple().err().map(|e| {
                format!(
                    "the result is not a simple shape ({e}); a shorter time or a larger lambda avoids this"
                )
            });
            Ok((result, json(&report), warning))
        }
        "levelset" => {
            let mut o = LevelSetOptions {
                lambda: opts.lambda,
                time: opts.time,
                ..Default::default()
            };
            if let Some(e) = opts.epsilon {
                o.epsilon = e;
            }
            if let Some(m) = opts.max_steps {
                o.max_steps = m;
            }
            let dx = opts.cell.unwrap_or(0.5 * input.mean_edge_length());
            let (result, report) =
                level_set_from_shape(&input, dx, 4, &o).map_err(|e| e.to_string())?;
            Ok((result.contour, json(&report), None))
        }
        other => Err(format!(
            "invalid model '{other}' (expected 'polygon' or 'levelset')"
        )),
    }
}
