//! The registry of denoising methods: the CLI's `denoise`, the benchmark and the Python package
//! all dispatch through it.
//!
//! A method implements [`Method`]: it names its options ([`OptionSpec`], each with its kind,
//! unit and default), builds its typed options struct from a generic name → value map
//! ([`OptionMap`]), runs with a progress callback that can cancel, and returns its output mesh
//! with its own serialisable report ([`Output`]). Adding a method is one `impl Method` and one
//! line in [`methods`].
//!
//! What the registry guarantees for every method (checked by [`denoise`] before the method
//! runs, or by the adapters below):
//! - an option the method does not have is an error naming the option and the method
//!   ([`DenoiseError::UnknownOption`]); a value of the wrong kind is an error naming both;
//! - pinned vertices ([`Request::pins`]) and, unless the method's `move_boundary` option says
//!   otherwise, boundary and non-manifold vertices keep their input positions exactly; a method
//!   that cannot honour pins refuses them ([`DenoiseError::Unsupported`]), it never ignores them;
//! - the progress callback is called after every iteration with the current iterate, and
//!   returning `false` stops the run, which then returns that iterate (its report says
//!   cancelled);
//! - every strength has an explicit unit: relative times are `t / h⁴` for the curvature flows
//!   (velocities scale like `1/length³`) and `t / h²` for mean curvature motion, `h` the mean
//!   edge length of the input, as each option's [`OptionSpec::unit`] states;
//! - a run whose stopping rule depends on the estimated noise level fails with
//!   [`DenoiseError::NoNoiseEstimate`] when that estimate is 0 or not finite (too few interior
//!   vertices, or a noise-free surface), instead of returning the input as if it had been
//!   denoised.
//!
//! [`Method::run_sweep`] runs a method over a grid of option settings; the curvature flows
//! override it so that a grid over the discrepancy factor alone runs the trajectory once and
//! keeps the iterate at which each factor's target `factor × σ̂` is first reached, which is
//! exactly the iterate a separate run with that factor stops at (the trajectory does not depend
//! on the factor).

use crate::flow::bnf::{bilateral_normal_filter, BnfOptions, BnfReport, BnfStop};
use crate::flow::mcf::{mean_curvature_flow, McfError, McfOptions, McfReport};
use crate::flow::{
    curvature_flow, estimate_noise, AreaKind, Descent, Energy, FlowOptions, FlowReport, Init,
    Projection, StopReason, Strength,
};
use crate::mesh::Mesh;
use glam::DVec3;
use std::any::Any;
use std::collections::BTreeMap;
use std::time::Instant;

/// A value of a method option.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum OptionValue {
    /// A flag.
    Bool(bool),
    /// A number (counts are numbers with an integer value).
    Number(f64),
    /// Text: a choice, or any value written out (coerced to the option's kind).
    Text(String),
}

impl From<f64> for OptionValue {
    fn from(x: f64) -> Self {
        OptionValue::Number(x)
    }
}
impl From<usize> for OptionValue {
    fn from(x: usize) -> Self {
        OptionValue::Number(x as f64)
    }
}
impl From<bool> for OptionValue {
    fn from(x: bool) -> Self {
        OptionValue::Bool(x)
    }
}
impl From<&str> for OptionValue {
    fn from(x: &str) -> Self {
        OptionValue::Text(x.to_string())
    }
}

impl std::fmt::Display for OptionValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptionValue::Bool(b) => write!(f, "{b}"),
            OptionValue::Number(x) => write!(f, "{x}"),
            OptionValue::Text(s) => write!(f, "{s}"),
        }
    }
}

/// Method options by name (sorted, so iteration is deterministic).
pub type OptionMap = BTreeMap<String, OptionValue>;

/// Builds an [`OptionMap`] from `(name, value)` pairs.
pub fn option_map<V: Into<OptionValue>>(
    pairs: impl IntoIterator<Item = (&'static str, V)>,
) -> OptionMap {
    pairs
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.into()))
        .collect()
}

/// The kind of an option's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OptionKind {
    /// A finite real number.
    Number,
    /// A non-negative integer.
    Count,
    /// `true` or `false`.
    Flag,
    /// One of the listed words.
    Choice(&'static [&'static str]),
}

/// One option of a method.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OptionSpec {
    /// Name (snake case), as used in [`OptionMap`] and, with dashes, on the command line.
    pub name: &'static str,
    /// Kind of value.
    pub kind: OptionKind,
    /// Unit of the value (empty when it has none).
    pub unit: &'static str,
    /// The default, as text.
    pub default: String,
    /// What it does.
    pub doc: &'static str,
}

/// Everything a run is given besides the mesh.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Request {
    /// Method options by name; absent options take the method's defaults.
    #[serde(default)]
    pub options: OptionMap,
    /// Vertices held fixed (0-based), for every method.
    #[serde(default)]
    pub pins: Vec<u32>,
}

/// Progress of a run, passed to the callback after every iteration.
#[derive(Debug, Clone, Copy)]
pub struct MethodProgress<'a> {
    /// Iterations done.
    pub step: usize,
    /// The most iterations the run can take.
    pub max_steps: usize,
    /// Fraction of the way to the stopping criterion, when it can be estimated, in `[0, 1]`.
    pub fraction: Option<f64>,
    /// The current iterate (input's vertex order and units).
    pub positions: &'a [DVec3],
    /// The method's energy, when it has one.
    pub energy: Option<f64>,
    /// RMS displacement of the free vertices from the input, relative to the mean edge length,
    /// when the method tracks it.
    pub rms_displacement: Option<f64>,
}

/// The callback type: return `false` to cancel.
pub type ProgressFn<'a> = dyn FnMut(&MethodProgress) -> bool + 'a;

/// A method's own report, serialisable and printable.
pub trait MethodReport: std::fmt::Debug + Send + Sync + 'static {
    /// The report as JSON (the method's report struct, serialised).
    fn to_json(&self) -> serde_json::Value;
    /// One line for the command line (steps, stop reason, seconds, ...).
    fn summary(&self) -> String;
    /// Whether the run was cancelled by the progress callback.
    fn cancelled(&self) -> bool;
    /// For downcasting to the concrete report ([`Output::report_as`]).
    fn as_any(&self) -> &dyn Any;
    /// Sets the pins the report names to `pins`: [`run_method`] gives a run on a welded mesh
    /// its pins on the welded vertices, and puts the caller's back in the report with this.
    /// The default does nothing (a report that names no pins).
    fn set_pins(&mut self, pins: &[u32]) {
        let _ = pins;
    }
}

/// The result of a run: the output mesh (input's vertex order and faces) and the report.
#[derive(Debug)]
pub struct Output {
    /// The method's name.
    pub method: &'static str,
    /// The strength used, with its unit (e.g. `discrepancy 1 × σ̂`).
    pub strength: String,
    /// The denoised mesh.
    pub mesh: Mesh,
    /// Wall time of the run, seconds (for a point of a one-trajectory sweep: until its iterate
    /// was reached).
    pub seconds: f64,
    /// The method's report.
    pub report: Box<dyn MethodReport>,
    /// Vertices of the input merged into a coincident boundary vertex for the run (the seams
    /// of a mesh split along edges, [`crate::mesh::weld_seams`]), every copy given its weld's
    /// position: set by [`run_method`] (and so [`denoise`]); a method's own
    /// [`Method::run`] gives 0.
    pub welded_vertices: usize,
}

impl Output {
    /// The concrete report ([`FlowReport`], [`McfReport`], [`BnfReport`]), if it is a `T`.
    pub fn report_as<T: 'static>(&self) -> Option<&T> {
        self.report.as_any().downcast_ref()
    }

    /// The report as JSON with the method's name and strength added at the top level.
    pub fn report_json(&self) -> serde_json::Value {
        let mut v = self.report.to_json();
        if let serde_json::Value::Object(m) = &mut v {
            m.insert("method".into(), self.method.into());
            m.insert("strength".into(), self.strength.clone().into());
            if self.welded_vertices > 0 {
                m.insert("welded_vertices".into(), self.welded_vertices.into());
            }
        }
        v
    }
}

/// Errors of the registry and of the methods it runs.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DenoiseError {
    /// No method has this name.
    #[error("unknown method `{name}`; known methods: {known}")]
    UnknownMethod {
        /// The name asked for.
        name: String,
        /// The registered names, comma-separated.
        known: String,
    },
    /// The method has no option of this name.
    #[error("option `{option}` does not apply to method `{method}` (its options: {known})")]
    UnknownOption {
        /// The option.
        option: String,
        /// The method.
        method: String,
        /// The method's options, comma-separated.
        known: String,
    },
    /// The value does not fit the option.
    #[error("method `{method}`: option `{option}` {problem}")]
    BadValue {
        /// The method.
        method: String,
        /// The option.
        option: String,
        /// What is wrong with the value.
        problem: String,
    },
    /// Two options that exclude each other were both given.
    #[error("method `{method}`: options `{a}` and `{b}` exclude each other")]
    Conflict {
        /// The method.
        method: String,
        /// One option.
        a: String,
        /// The other.
        b: String,
    },
    /// The method cannot do what was asked (rather than silently not doing it).
    #[error("method `{method}` does not support {what}")]
    Unsupported {
        /// The method.
        method: String,
        /// What it cannot do.
        what: String,
    },
    /// The stopping rule needs a noise estimate and the mesh gives none.
    #[error(
        "method `{method}`: the noise level estimated from the mesh is {estimate} (fewer than 8 \
         interior vertices with interior rings, or a noise-free surface), so the discrepancy \
         rule has no target; give a time or a lambda instead"
    )]
    NoNoiseEstimate {
        /// The method.
        method: String,
        /// The estimate, relative to the mean edge length.
        estimate: f64,
    },
    /// The method itself failed.
    #[error("method `{method}`: {message}")]
    Failed {
        /// The method.
        method: String,
        /// The method's error.
        message: String,
    },
}

/// A denoising method in the registry. See the module docs.
pub trait Method: Sync {
    /// Name, as given on the command line (e.g. `tagc`).
    fn name(&self) -> &'static str;
    /// One line saying what it is.
    fn description(&self) -> &'static str;
    /// Its options.
    fn options(&self) -> Vec<OptionSpec>;
    /// The strength the options ask for, with its unit (e.g. `time 0.5 h²`). The options have
    /// been checked by [`check_options`].
    fn strength(&self, options: &OptionMap) -> Result<String, DenoiseError>;
    /// The grid a benchmark sweep tries: option settings laid over the run's options.
    fn sweep_grid(&self) -> Vec<OptionMap>;
    /// Runs on `mesh`. Call through [`denoise`] (or after [`check_options`]) so that the options
    /// have been checked.
    ///
    /// # Errors
    /// [`DenoiseError`] when the options are inconsistent or the method fails.
    fn run(
        &self,
        mesh: &Mesh,
        request: &Request,
        progress: &mut ProgressFn,
    ) -> Result<Output, DenoiseError>;
    /// Runs at every grid point (each laid over `request.options`), in grid order; `starting`
    /// is called with the indices of the grid points each run serves as it starts. The default
    /// runs each point separately; methods whose grid points lie on one trajectory override it.
    fn run_sweep(
        &self,
        mesh: &Mesh,
        request: &Request,
        grid: &[OptionMap],
        starting: &mut dyn FnMut(&[usize]),
        progress: &mut ProgressFn,
    ) -> Vec<Result<Output, DenoiseError>> {
        sweep_separately(self, mesh, request, grid, starting, progress)
    }
}

/// [`Method::run_sweep`] point by point.
pub fn sweep_separately(
    method: &(impl Method + ?Sized),
    mesh: &Mesh,
    request: &Request,
    grid: &[OptionMap],
    starting: &mut dyn FnMut(&[usize]),
    progress: &mut ProgressFn,
) -> Vec<Result<Output, DenoiseError>> {
    grid.iter()
        .enumerate()
        .map(|(k, g)| {
            starting(&[k]);
            let r = overlay(request, g);
            check_options(method, &r.options)?;
            method.run(mesh, &r, progress)
        })
        .collect()
}

/// `request` with `grid_point`'s options laid over its own.
pub fn overlay(request: &Request, grid_point: &OptionMap) -> Request {
    let mut r = request.clone();
    for (k, v) in grid_point {
        r.options.insert(k.clone(), v.clone());
    }
    r
}

/// Every registered method. Registering a method is one line here.
pub fn methods() -> &'static [&'static dyn Method] {
    &[
        &CurvatureFlowMethod(Energy::Tagc),
        &CurvatureFlowMethod(Energy::Naive),
        &McfMethod,
        &BnfMethod,
    ]
}

/// Names of the registered methods, comma-separated.
pub fn method_names() -> String {
    methods()
        .iter()
        .map(|m| m.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The method of this name.
///
/// # Errors
/// [`DenoiseError::UnknownMethod`] listing the known names.
pub fn find(name: &str) -> Result<&'static dyn Method, DenoiseError> {
    methods()
        .iter()
        .copied()
        .find(|m| m.name() == name)
        .ok_or_else(|| DenoiseError::UnknownMethod {
            name: name.to_string(),
            known: method_names(),
        })
}

/// Checks that every option is one of the method's and that its value fits the option's kind.
///
/// # Errors
/// [`DenoiseError::UnknownOption`] or [`DenoiseError::BadValue`], naming option and method.
pub fn check_options<M: Method + ?Sized>(
    method: &M,
    options: &OptionMap,
) -> Result<(), DenoiseError> {
    let specs = method.options();
    for (name, value) in options {
        let Some(spec) = specs.iter().find(|s| s.name == name) else {
            return Err(DenoiseError::UnknownOption {
                option: name.clone(),
                method: method.name().into(),
                known: specs.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
            });
        };
        coerce(method.name(), spec, value)?;
    }
    Ok(())
}

/// Checks the options and runs the named method (see the module docs).
///
/// # Errors
/// [`DenoiseError`]: unknown method or option, a bad value, or the method's failure.
pub fn denoise(
    name: &str,
    mesh: &Mesh,
    request: &Request,
    progress: &mut ProgressFn,
) -> Result<Output, DenoiseError> {
    let m = find(name)?;
    check_options(m, &request.options)?;
    run_method(m, mesh, request, progress)
}

/// Runs `method` on `mesh` (options checked, as by [`denoise`]), on the mesh [`RunMesh`]
/// makes of it when it has seams or repeated faces: the result has the input's vertices, in
/// its order, and every face kept.
///
/// # Errors
/// The method's [`DenoiseError`].
pub fn run_method(
    method: &dyn Method,
    mesh: &Mesh,
    request: &Request,
    progress: &mut ProgressFn,
) -> Result<Output, DenoiseError> {
    if mesh.num_faces() == 0 && mesh.num_vertices() > 0 {
        return Err(failed(
            method.name(),
            format!(
                "the mesh has {} vertices and no faces (a point cloud?): the denoisers \
                 smooth triangle meshes, so reconstruct a surface first",
                mesh.num_vertices()
            ),
        ));
    }
    let Some(run) = RunMesh::of(mesh) else {
        return method.run(mesh, request, progress);
    };
    if let Some(&p) = request
        .pins
        .iter()
        .find(|&&p| p as usize >= mesh.num_vertices())
    {
        return Err(failed(
            method.name(),
            format!(
                "pinned vertex {p} does not exist (the mesh has {} vertices)",
                mesh.num_vertices()
            ),
        ));
    }
    let pins = &request.pins;
    let request = run.request(request);
    // the callback sees the iterates in the input's vertex order
    let mut positions: Vec<DVec3> = Vec::new();
    let mut spread = |p: &MethodProgress| match &run.welded {
        None => progress(p),
        Some(w) => {
            positions.clear();
            positions.extend(w.map.iter().map(|&v| p.positions[v as usize]));
            progress(&MethodProgress {
                positions: &positions,
                ..*p
            })
        }
    };
    method.run(run.mesh(), &request, &mut spread).map(|out| {
        let mut out = run.restore(out, mesh);
        if run.welded.is_some() && !pins.is_empty() {
            out.report.set_pins(pins);
        }
        out
    })
}

/// The mesh the methods run on for a mesh with seams or repeated faces ([`run_method`]), and
/// the way back to the input's vertices.
///
/// - A mesh split along seams (coincident copies of a vertex, each on a boundary edge) is
///   welded ([`crate::mesh::weld_seams`]): a seam would otherwise be an open boundary, held
///   fixed, and a triangle soup would have nothing to move. Pins are carried to the welded
///   vertices (a weld is pinned when one of its copies is), and every copy is given its weld's
///   position.
/// - A mesh with repeated faces runs on its distinct ones ([`Mesh::without_duplicate_faces`]),
///   since a repeated face makes its edges non-manifold and its vertices held.
pub struct RunMesh {
    mesh: Mesh,
    welded: Option<crate::mesh::Welded>,
}

impl RunMesh {
    /// `None` when `mesh` has neither seams nor repeated faces: the methods run on it as it is.
    pub fn of(mesh: &Mesh) -> Option<RunMesh> {
        let welded = crate::mesh::weld_seams(mesh);
        let base = welded.as_ref().map_or(mesh, |w| &w.mesh);
        let mesh = base
            .without_duplicate_faces()
            .or_else(|| welded.as_ref().map(|w| w.mesh.clone()))?;
        Some(RunMesh { mesh, welded })
    }

    /// The mesh to run on.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Vertices of the input merged into another for the run.
    pub fn welded_vertices(&self) -> usize {
        self.welded.as_ref().map_or(0, |w| w.merged)
    }

    /// `request` with its pins on the run's vertices.
    pub fn request<'r>(&self, request: &'r Request) -> std::borrow::Cow<'r, Request> {
        match &self.welded {
            Some(w) if !request.pins.is_empty() => {
                let mut r = request.clone();
                r.pins = request
                    .pins
                    .iter()
                    .map(|&p| w.map.get(p as usize).copied().unwrap_or(p))
                    .collect();
                r.pins.sort_unstable();
                r.pins.dedup();
                std::borrow::Cow::Owned(r)
            }
            _ => std::borrow::Cow::Borrowed(request),
        }
    }

    /// `out`, computed on [`RunMesh::mesh`], as a result for `source`: its vertices (each copy
    /// of a weld at the weld's position) and every face of `source`.
    pub fn restore(&self, mut out: Output, source: &Mesh) -> Output {
        let positions = match &self.welded {
            Some(w) => w.spread(out.mesh.positions()),
            None => out.mesh.positions().to_vec(),
        };
        let mut full = source.clone();
        full.set_positions(positions);
        out.mesh = full;
        out.welded_vertices = self.welded_vertices();
        out
    }
}

/// A checked, typed value.
enum Typed<'a> {
    Number(f64),
    Count(usize),
    Flag(bool),
    Choice(&'a str),
}

fn coerce<'a>(
    method: &str,
    spec: &OptionSpec,
    value: &'a OptionValue,
) -> Result<Typed<'a>, DenoiseError> {
    let bad = |problem: String| DenoiseError::BadValue {
        method: method.into(),
        option: spec.name.into(),
        problem,
    };
    let number = |v: &OptionValue| -> Option<f64> {
        match v {
            OptionValue::Number(x) => Some(*x),
            OptionValue::Text(s) => s.trim().parse().ok(),
            OptionValue::Bool(_) => None,
        }
    };
    match spec.kind {
        OptionKind::Number => match number(value) {
            Some(x) if x.is_finite() => Ok(Typed::Number(x)),
            _ => Err(bad(format!("needs a finite number, got `{value}`"))),
        },
        OptionKind::Count => match number(value) {
            Some(x) if x >= 0.0 && x.fract() == 0.0 && x < 1e15 => Ok(Typed::Count(x as usize)),
            _ => Err(bad(format!("needs a non-negative integer, got `{value}`"))),
        },
        OptionKind::Flag => match value {
            OptionValue::Bool(b) => Ok(Typed::Flag(*b)),
            OptionValue::Text(s) if s == "true" => Ok(Typed::Flag(true)),
            OptionValue::Text(s) if s == "false" => Ok(Typed::Flag(false)),
            _ => Err(bad(format!("needs true or false, got `{value}`"))),
        },
        OptionKind::Choice(words) => match value {
            OptionValue::Text(s) if words.contains(&s.as_str()) => Ok(Typed::Choice(s)),
            _ => Err(bad(format!(
                "needs one of {}, got `{value}`",
                words.join(", ")
            ))),
        },
    }
}

/// Typed access to checked options.
struct Reader<'a> {
    method: &'static str,
    specs: Vec<OptionSpec>,
    map: &'a OptionMap,
}

impl<'a> Reader<'a> {
    fn new<M: Method + ?Sized>(m: &M, map: &'a OptionMap) -> Result<Self, DenoiseError> {
        check_options(m, map)?;
        Ok(Reader {
            method: m.name(),
            specs: m.options(),
            map,
        })
    }
    fn get(&self, name: &str) -> Option<Typed<'a>> {
        let v = self.map.get(name)?;
        let spec = self.specs.iter().find(|s| s.name == name)?;
        coerce(self.method, spec, v).ok()
    }
    fn number(&self, name: &str) -> Option<f64> {
        match self.get(name) {
            Some(Typed::Number(x)) => Some(x),
            _ => None,
        }
    }
    fn count(&self, name: &str) -> Option<usize> {
        match self.get(name) {
            Some(Typed::Count(x)) => Some(x),
            _ => None,
        }
    }
    fn flag(&self, name: &str) -> Option<bool> {
        match self.get(name) {
            Some(Typed::Flag(x)) => Some(x),
            _ => None,
        }
    }
    fn choice(&self, name: &str) -> Option<&'a str> {
        match self.get(name) {
            Some(Typed::Choice(x)) => Some(x),
            _ => None,
        }
    }
    fn conflict(&self, a: &str, b: &str) -> Result<(), DenoiseError> {
        if self.map.contains_key(a) && self.map.contains_key(b) {
            return Err(DenoiseError::Conflict {
                method: self.method.into(),
                a: a.into(),
                b: b.into(),
            });
        }
        Ok(())
    }
}

fn spec(
    name: &'static str,
    kind: OptionKind,
    unit: &'static str,
    default: impl ToString,
    doc: &'static str,
) -> OptionSpec {
    OptionSpec {
        name,
        kind,
        unit,
        default: default.to_string(),
        doc,
    }
}

fn failed(method: &str, e: impl ToString) -> DenoiseError {
    DenoiseError::Failed {
        method: method.into(),
        message: e.to_string(),
    }
}

// ------------------------------------------------------------------ curvature flows

impl MethodReport for FlowReport {
    fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
    fn summary(&self) -> String {
        let read = match self.init_report.as_ref().and_then(|b| b.noise) {
            Some(n) if n.kind != crate::flow::noise_kind::NoiseKind::White => {
                format!(" (read as {}, start target {:.3} h)", n.label(), n.target)
            }
            _ => String::new(),
        };
        format!(
            "{} steps ({:?}), E {:.4} -> {:.4}, noise estimate {:.3} h{read}, {:.2} s",
            self.steps_taken,
            self.stop_reason,
            self.energy_initial,
            self.energy_final,
            self.noise_estimate,
            self.seconds
        )
    }
    fn cancelled(&self) -> bool {
        self.stop_reason == StopReason::Cancelled
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn set_pins(&mut self, pins: &[u32]) {
        self.options.pins = pins.to_vec();
        if let Some(b) = self.init_report.as_mut() {
            b.options.pins = pins.to_vec();
        }
    }
}

/// The curvature flows ([`crate::flow::curvature_flow()`]): `tagc` (E20, the paper's model) and
/// `naive` (E19). Strength: one of `discrepancy` (× σ̂, the default rule), `time` (`t / h⁴`) or
/// `lambda` (`λ h⁴`).
pub struct CurvatureFlowMethod(pub Energy);

/// An iterate kept by a one-trajectory sweep: (positions, steps, energy, time, seconds).
type Captured = (Vec<DVec3>, usize, f64, f64, f64);

/// The settle fractions a tagc sweep tries.
pub const SETTLE_GRID: [f64; 5] = [0.1, 0.05, 0.02, 0.01, 0.003];

/// The discrepancy factors a sweep tries.
pub const DISCREPANCY_GRID: [f64; 5] = [0.6, 0.8, 1.0, 1.25, 1.6];

impl CurvatureFlowMethod {
    /// The flow options `options` ask for (pins from the request).
    pub fn flow_options(&self, request: &Request) -> Result<FlowOptions, DenoiseError> {
        let r = Reader::new(self, &request.options)?;
        r.conflict("discrepancy", "time")?;
        r.conflict("discrepancy", "lambda")?;
        r.conflict("time", "lambda")?;
        for other in ["discrepancy", "time", "lambda"] {
            r.conflict("settle", other)?;
        }
        // tagc starts from bilateral normal filtering and settles; naive and `init = none` are
        // the paper's flow from the input with the discrepancy rule
        let init = match r.choice("init") {
            Some("none") => Init::None,
            Some(_) => Init::Bnf,
            None if self.0 == Energy::Naive => Init::None,
            None => Init::Bnf,
        };
        let d = match init {
            Init::Bnf => FlowOptions::default(),
            Init::None => FlowOptions::paper(),
        };
        let strength = if let Some(f) = r.number("discrepancy") {
            Strength::Discrepancy(f)
        } else if let Some(t) = r.number("time") {
            Strength::Time(t)
        } else if let Some(l) = r.number("lambda") {
            Strength::Lambda(l)
        } else if let Some(f) = r.number("settle") {
            Strength::Settle(f)
        } else {
            d.strength
        };
        Ok(FlowOptions {
            energy: self.0,
            init,
            strength,
            max_displacement: r.number("step").unwrap_or(d.max_displacement),
            descent: match r.choice("descent") {
                Some("explicit") => Descent::Explicit,
                Some("sweeps") => Descent::Sweeps,
                Some(_) => Descent::Hybrid,
                None => d.descent,
            },
            max_steps: r.count("max_steps").unwrap_or(d.max_steps),
            tolerance: r.number("tolerance").unwrap_or(d.tolerance),
            wall_clock: r.number("wall_clock").or(d.wall_clock),
            area: match r.choice("area") {
                Some("mixed-voronoi") => AreaKind::MixedVoronoi,
                Some(_) => AreaKind::Barycentric,
                None => d.area,
            },
            projection: if r.flag("unprojected").unwrap_or(false) {
                Projection::None
            } else {
                Projection::Normal
            },
            relaxation: r.number("relax").unwrap_or(d.relaxation),
            fix_boundary: !r.flag("move_boundary").unwrap_or(false),
            pins: request.pins.clone(),
            // a fraction asked for holds on every surface
            curved_settle: if r.number("settle").is_some() {
                None
            } else {
                d.curved_settle
            },
            ..d
        })
    }

    /// Fails with [`DenoiseError::NoNoiseEstimate`] when the discrepancy rule is asked for and
    /// the mesh gives no noise estimate.
    fn check_noise(&self, mesh: &Mesh, opts: &FlowOptions) -> Result<(), DenoiseError> {
        if let Strength::Discrepancy(_) = opts.strength {
            let relative = |m: &Mesh| estimate_noise(m) / m.mean_edge_length();
            let mut est = relative(mesh);
            if !(est.is_finite() && est > 0.0) {
                // far from unit size the vertex normals of the estimate leave the floats (the
                // flow itself runs scaled into a unit box)
                est = relative(&mesh.pow2_normalised().0);
            }
            let has_target = est.is_finite() && est > 0.0;
            if !has_target && !nothing_to_move(mesh, opts) {
                return Err(DenoiseError::NoNoiseEstimate {
                    method: self.name().into(),
                    estimate: est,
                });
            }
        }
        Ok(())
    }
}

/// Whether the flow has nothing to move ([`crate::flow::curvature_flow::nothing_to_move`] of
/// the held vertices): it then needs no target and says so. Asked only when the noise estimate
/// fails, so that an ordinary run builds no topology on the caller's mesh (the flow builds its
/// own, in its vertex order).
fn nothing_to_move(mesh: &Mesh, opts: &FlowOptions) -> bool {
    let topo = mesh.topology();
    match topo.held_vertices(opts.fix_boundary, &opts.pins) {
        Ok(held) => crate::flow::curvature_flow::nothing_to_move(topo, &held),
        Err(_) => false, // the flow reports the pin out of range
    }
}

fn strength_label(s: Strength) -> String {
    match s {
        Strength::Discrepancy(f) => format!("discrepancy {f} × σ̂"),
        Strength::Time(t) => format!("time {t} h⁴"),
        Strength::Lambda(l) => format!("lambda {l} h⁻⁴"),
        Strength::Settle(f) => format!("settle {f}"),
    }
}

impl Method for CurvatureFlowMethod {
    fn name(&self) -> &'static str {
        match self.0 {
            Energy::Tagc => "tagc",
            Energy::Naive => "naive",
        }
    }
    fn description(&self) -> &'static str {
        match self.0 {
            Energy::Tagc => {
                "total absolute Gaussian curvature flow (eq. 20): keeps creases and corners"
            }
            Energy::Naive => "the naive energy Σ|2π − Θ| (eq. 19), which the paper shows to stall",
        }
    }
    fn options(&self) -> Vec<OptionSpec> {
        use OptionKind::*;
        let d = FlowOptions::default();
        let (init_default, strength_default) = match self.0 {
            Energy::Tagc => ("bnf", "settle"),
            Energy::Naive => ("none", "discrepancy"),
        };
        vec![
            spec(
                "init",
                Choice(&["bnf", "none"]),
                "",
                init_default,
                "start from bilateral normal filtering (bnf) or from the input (none: the \
                 paper's flow, with the discrepancy rule and hybrid steps by default)",
            ),
            spec(
                "settle",
                Number,
                "relative energy decrease",
                if strength_default == "settle" {
                    crate::flow::curvature_flow::DEFAULT_SETTLE.to_string()
                } else {
                    "-".to_string()
                },
                "stop when the energy fell by less than this fraction over the last 5 steps \
                 (the default rule after init = bnf; by default 0.1 where the start reads a \
                 curved surface, a fraction given holds everywhere)",
            ),
            spec(
                "discrepancy",
                Number,
                "× σ̂ (noise level estimated from the mesh)",
                if strength_default == "discrepancy" {
                    crate::flow::curvature_flow::DEFAULT_DISCREPANCY.to_string()
                } else {
                    "-".to_string()
                },
                "stop when the RMS displacement from the input reaches this multiple of σ̂ \
                 (the default rule after init = none)",
            ),
            spec(
                "time",
                Number,
                "t / h⁴",
                "-",
                "stop at this flow time (no fidelity; the sum of the steps' times)",
            ),
            spec(
                "lambda",
                Number,
                "λ h⁴",
                "-",
                "fidelity weight; descend to a stationary state",
            ),
            spec(
                "max_steps",
                Count,
                "steps",
                d.max_steps,
                "at most this many accepted steps",
            ),
            spec(
                "step",
                Number,
                "× local edge length",
                d.max_displacement,
                "largest vertex displacement per step, in every scheme",
            ),
            spec(
                "tolerance",
                Number,
                "relative energy change",
                d.tolerance,
                "stop when the energy falls by less than this over 50 steps",
            ),
            spec("wall_clock", Number, "seconds", "none", "wall-clock limit"),
            spec(
                "area",
                Choice(&["barycentric", "mixed-voronoi"]),
                "",
                "barycentric",
                "vertex areas",
            ),
            spec(
                "unprojected",
                Flag,
                "",
                false,
                "move along the full gradient, not its normal part",
            ),
            spec(
                "relax",
                Number,
                "fraction of the way to the ring centroid",
                d.relaxation,
                "tangential relaxation per explicit step, shortened with it; not counted by the discrepancy rule",
            ),
            spec(
                "descent",
                Choice(&["hybrid", "explicit", "sweeps"]),
                "",
                "hybrid",
                "step scheme",
            ),
            spec(
                "move_boundary",
                Flag,
                "",
                false,
                "let boundary and non-manifold vertices move",
            ),
        ]
    }
    fn strength(&self, options: &OptionMap) -> Result<String, DenoiseError> {
        let o = self.flow_options(&Request {
            options: options.clone(),
            pins: Vec::new(),
        })?;
        Ok(strength_label(o.strength))
    }
    /// tagc: the settle fraction of its default rule; naive: the discrepancy factor.
    fn sweep_grid(&self) -> Vec<OptionMap> {
        match self.0 {
            Energy::Tagc => SETTLE_GRID
                .iter()
                .map(|&f| option_map([("settle", f)]))
                .collect(),
            Energy::Naive => DISCREPANCY_GRID
                .iter()
                .map(|&f| option_map([("discrepancy", f)]))
                .collect(),
        }
    }
    fn run(
        &self,
        mesh: &Mesh,
        request: &Request,
        progress: &mut ProgressFn,
    ) -> Result<Output, DenoiseError> {
        let opts = self.flow_options(request)?;
        self.check_noise(mesh, &opts)?;
        let (out, report) = curvature_flow(mesh, &opts, &mut |p| {
            progress(&MethodProgress {
                step: p.step,
                max_steps: p.max_steps,
                fraction: p.fraction,
                positions: p.positions,
                energy: Some(p.energy),
                rms_displacement: Some(p.rms_displacement),
            })
        })
        .map_err(|e| failed(self.name(), e))?;
        Ok(Output {
            method: self.name(),
            strength: strength_label(opts.strength),
            seconds: report.seconds,
            mesh: out,
            report: Box::new(report),
            welded_vertices: 0,
        })
    }

    /// A grid whose points differ only in `discrepancy` runs one trajectory, to the largest
    /// factor, and keeps for each factor the first iterate whose RMS displacement reaches
    /// `factor × σ̂` (or the final iterate, with the final stop reason, when the run stops
    /// before). Other grids run point by point.
    fn run_sweep(
        &self,
        mesh: &Mesh,
        request: &Request,
        grid: &[OptionMap],
        starting: &mut dyn FnMut(&[usize]),
        progress: &mut ProgressFn,
    ) -> Vec<Result<Output, DenoiseError>> {
        let mut separate = |progress: &mut ProgressFn| {
            sweep_separately(self, mesh, request, grid, &mut *starting, progress)
        };
        let only_factor = grid
            .iter()
            .all(|g| g.len() == 1 && g.contains_key("discrepancy"));
        if grid.is_empty() || !only_factor {
            return separate(progress);
        }
        let mut points: Vec<(f64, FlowOptions)> = Vec::new();
        for g in grid {
            let r = overlay(request, g);
            match self.flow_options(&r) {
                Ok(o) => match o.strength {
                    Strength::Discrepancy(f) => points.push((f, o)),
                    _ => return separate(progress),
                },
                Err(_) => return separate(progress),
            }
        }
        let (_, base) = points
            .iter()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .cloned()
            .unwrap_or((1.0, FlowOptions::default()));
        if let Err(e) = self.check_noise(mesh, &base) {
            return grid.iter().map(|_| Err(e.clone())).collect();
        }
        let all: Vec<usize> = (0..grid.len()).collect();
        starting(&all);
        let start = Instant::now();
        // (positions, steps, energy, time, seconds) at each point's crossing
        let mut captured: Vec<Option<Captured>> = vec![None; points.len()];
        let result = curvature_flow(mesh, &base, &mut |p| {
            for (k, (f, _)) in points.iter().enumerate() {
                // the run's own σ̂ (it estimates it on its renumbered copy of the mesh)
                if captured[k].is_none() && p.rms_displacement >= f * p.noise_estimate {
                    captured[k] = Some((
                        p.positions.to_vec(),
                        p.step,
                        p.energy,
                        p.time,
                        start.elapsed().as_secs_f64(),
                    ));
                }
            }
            progress(&MethodProgress {
                step: p.step,
                max_steps: p.max_steps,
                fraction: p.fraction,
                positions: p.positions,
                energy: Some(p.energy),
                rms_displacement: Some(p.rms_displacement),
            })
        });
        let (last, report) = match result {
            Ok(x) => x,
            Err(e) => {
                let e = failed(self.name(), e);
                return grid.iter().map(|_| Err(e.clone())).collect();
            }
        };
        points
            .into_iter()
            .zip(captured)
            .map(|((f, opts), cap)| {
                let mut r = report.clone();
                r.discrepancy_target = Some(f * report.noise_estimate);
                let mesh_k = match cap {
                    Some((pos, step, energy, time, secs)) => {
                        r.steps_taken = step;
                        r.energy_final = energy;
                        r.time = time;
                        r.seconds = secs;
                        r.stop_reason = StopReason::Discrepancy;
                        r.steps.truncate(step);
                        let mut m = mesh.clone();
                        m.set_positions(pos);
                        m
                    }
                    None => last.clone(),
                };
                r.options = opts;
                let seconds = r.seconds;
                Ok(Output {
                    method: self.name(),
                    strength: strength_label(Strength::Discrepancy(f)),
                    seconds,
                    mesh: mesh_k,
                    report: Box::new(r),
                    welded_vertices: 0,
                })
            })
            .collect()
    }
}

// ------------------------------------------------------------------ mean curvature motion

impl MethodReport for McfReport {
    fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
    fn summary(&self) -> String {
        format!(
            "mean curvature motion, {} implicit steps to time {:.4e} ({} free vertices), {:.2} s",
            self.steps.len(),
            self.time,
            self.free_vertices,
            self.symbolic_seconds + self.factor_seconds + self.solve_seconds
        )
    }
    fn cancelled(&self) -> bool {
        false
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// Mean curvature motion's report from the registry: [`McfReport`] and whether the run was
/// cancelled between implicit steps.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct McfRun {
    /// The flow's report (steps done so far).
    #[serde(flatten)]
    pub report: McfReport,
    /// The options used.
    pub options: McfOptions,
    /// Stopped by the progress callback before the last step.
    pub cancelled: bool,
}

impl MethodReport for McfRun {
    fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
    fn summary(&self) -> String {
        let mut s = self.report.summary();
        if self.cancelled {
            s += " (cancelled)";
        }
        s
    }
    fn cancelled(&self) -> bool {
        self.cancelled
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// Mean curvature motion ([`crate::flow::mcf`]), the baseline. Strength: `time`, relative to
/// the squared mean edge length (`t / h²`). Boundary and non-manifold vertices are always
/// fixed; pins are refused (the implicit solver holds only those fixed).
pub struct McfMethod;

/// The relative times (`t / h²`) an mcf sweep tries.
pub const MCF_TIME_GRID: [f64; 10] = [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 5.0];

impl McfMethod {
    fn mcf_options(&self, options: &OptionMap) -> Result<McfOptions, DenoiseError> {
        let r = Reader::new(self, options)?;
        let d = McfOptions::default();
        Ok(McfOptions {
            time: r.number("time").unwrap_or(d.time),
            steps: r.count("steps").unwrap_or(d.steps),
            restore_area: r.flag("restore_area").unwrap_or(d.restore_area),
            mass: match r.choice("mass") {
                Some("barycentric") => crate::flow::laplacian::MassKind::Barycentric,
                Some(_) => crate::flow::laplacian::MassKind::Voronoi,
                None => d.mass,
            },
        })
    }
}

impl Method for McfMethod {
    fn name(&self) -> &'static str {
        "mcf"
    }
    fn description(&self) -> &'static str {
        "mean curvature motion (implicit, cotangent Laplacian): the baseline; rounds creases"
    }
    fn options(&self) -> Vec<OptionSpec> {
        use OptionKind::*;
        let d = McfOptions::default();
        vec![
            spec("time", Number, "t / h²", d.time, "total flow time"),
            spec(
                "steps",
                Count,
                "implicit steps",
                d.steps,
                "steps the time is divided into",
            ),
            spec(
                "restore_area",
                Flag,
                "",
                d.restore_area,
                "rescale to the input's area after each step (closed meshes only)",
            ),
            spec(
                "mass",
                Choice(&["voronoi", "barycentric"]),
                "",
                "voronoi",
                "lumped mass matrix",
            ),
        ]
    }
    fn strength(&self, options: &OptionMap) -> Result<String, DenoiseError> {
        Ok(format!("time {} h²", self.mcf_options(options)?.time))
    }
    fn sweep_grid(&self) -> Vec<OptionMap> {
        MCF_TIME_GRID
            .iter()
            .map(|&t| option_map([("time", t)]))
            .collect()
    }
    /// Runs the implicit steps one at a time (each one call of
    /// [`mean_curvature_flow`] with one step of the same absolute `dt`), so that progress and
    /// cancellation come after every step.
    fn run(
        &self,
        mesh: &Mesh,
        request: &Request,
        progress: &mut ProgressFn,
    ) -> Result<Output, DenoiseError> {
        let opts = self.mcf_options(&request.options)?;
        if !request.pins.is_empty() {
            return Err(DenoiseError::Unsupported {
                method: self.name().into(),
                what: "pinned vertices (it holds only boundary and non-manifold vertices fixed)"
                    .into(),
            });
        }
        let strength = format!("time {} h²", opts.time);
        // the time given, not the per-step time derived from it, is what a message names
        if !opts.time.is_finite() || opts.time < 0.0 {
            return Err(failed(
                self.name(),
                McfError::InvalidOption(format!("time must be finite and ≥ 0, got {}", opts.time)),
            ));
        }
        let start = Instant::now();
        if opts.steps <= 1 {
            let (out, report) =
                mean_curvature_flow(mesh, &opts).map_err(|e| failed(self.name(), e))?;
            progress(&MethodProgress {
                step: 1,
                max_steps: 1,
                fraction: Some(1.0),
                positions: out.positions(),
                energy: None,
                rms_displacement: None,
            });
            return Ok(Output {
                method: self.name(),
                strength,
                seconds: start.elapsed().as_secs_f64(),
                mesh: out,
                report: Box::new(McfRun {
                    report,
                    options: opts,
                    cancelled: false,
                }),
                welded_vertices: 0,
            });
        }
        let h = mesh.mean_edge_length();
        let dt = opts.time * h * h / opts.steps as f64;
        let mut cur = mesh.clone();
        let mut total: Option<McfReport> = None;
        let mut cancelled = false;
        for k in 0..opts.steps {
            let hk = cur.mean_edge_length();
            if !(hk > 0.0 && hk.is_finite()) {
                return Err(failed(self.name(), McfError::NoEdges));
            }
            // `dt / hk²`, through the ratio of the lengths where `h²` leaves the floats
            // (meshes beyond about 1e±150 in size)
            let mut time = dt / (hk * hk);
            if !time.is_finite() || (time == 0.0 && opts.time > 0.0) {
                time = opts.time / opts.steps as f64 * (h / hk) * (h / hk);
            }
            let one = McfOptions {
                time,
                steps: 1,
                ..opts.clone()
            };
            let (next, r) = mean_curvature_flow(&cur, &one).map_err(|e| failed(self.name(), e))?;
            cur = next;
            if total.is_none() {
                let mut t = r.clone();
                t.mean_edge_length = h;
                t.time = opts.time * h * h;
                t.dt = dt;
                t.steps.clear();
                t.symbolic_seconds = 0.0;
                t.factor_seconds = 0.0;
                t.solve_seconds = 0.0;
                total = Some(t);
            }
            if let Some(t) = &mut total {
                for s in &r.steps {
                    t.steps.push(crate::flow::mcf::McfStep {
                        time: dt * (k + 1) as f64,
                        ..s.clone()
                    });
                }
                t.symbolic_seconds += r.symbolic_seconds;
                t.factor_seconds += r.factor_seconds;
                t.solve_seconds += r.solve_seconds;
            }
            if !progress(&MethodProgress {
                step: k + 1,
                max_steps: opts.steps,
                fraction: Some((k + 1) as f64 / opts.steps as f64),
                positions: cur.positions(),
                energy: None,
                rms_displacement: None,
            }) && k + 1 < opts.steps
            {
                cancelled = true;
                break;
            }
        }
        let report = total.ok_or_else(|| failed(self.name(), "no step was run"))?;
        Ok(Output {
            method: self.name(),
            strength,
            seconds: start.elapsed().as_secs_f64(),
            mesh: cur,
            report: Box::new(McfRun {
                report,
                options: opts,
                cancelled,
            }),
            welded_vertices: 0,
        })
    }
}

// ------------------------------------------------------------------ bilateral normal filtering

impl MethodReport for BnfReport {
    fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
    fn summary(&self) -> String {
        format!(
            "bilateral normal filtering, {} normal and {} vertex iterations ({:?}), σ_s {}, \
             σ_c {:.3} h, rms displacement {:.3} h, {:.2} s",
            self.normal_iterations,
            self.vertex_iterations,
            self.stop,
            self.options.sigma_s,
            self.sigma_c / self.mean_edge_length,
            self.rms_displacement,
            self.seconds
        )
    }
    fn cancelled(&self) -> bool {
        self.stop == BnfStop::Cancelled
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn set_pins(&mut self, pins: &[u32]) {
        self.options.pins = pins.to_vec();
    }
}

/// Bilateral normal filtering ([`crate::flow::bnf`]). Strength: `sigma_s` (dimensionless) and
/// the number of normal iterations.
pub struct BnfMethod;

/// The σ_s values a bnf sweep tries.
pub const BNF_SIGMA_GRID: [f64; 3] = [0.2, 0.35, 0.5];
/// The normal-iteration counts a bnf sweep tries.
pub const BNF_ITERATION_GRID: [usize; 3] = [10, 20, 40];

impl BnfMethod {
    /// The options `request` asks for.
    pub fn bnf_options(&self, request: &Request) -> Result<BnfOptions, DenoiseError> {
        let r = Reader::new(self, &request.options)?;
        let d = BnfOptions::default();
        Ok(BnfOptions {
            sigma_s: r.number("sigma_s").unwrap_or(d.sigma_s),
            normal_iterations: r.count("normal_iterations").unwrap_or(d.normal_iterations),
            vertex_iterations: r.count("vertex_iterations").unwrap_or(d.vertex_iterations),
            fix_boundary: !r.flag("move_boundary").unwrap_or(false),
            pins: request.pins.clone(),
        })
    }
}

impl Method for BnfMethod {
    fn name(&self) -> &'static str {
        "bnf"
    }
    fn description(&self) -> &'static str {
        "bilateral normal filtering (Zheng et al. 2011) with the vertex update of Sun et al. 2007"
    }
    fn options(&self) -> Vec<OptionSpec> {
        use OptionKind::*;
        let d = BnfOptions::default();
        vec![
            spec(
                "sigma_s",
                Number,
                "distance between unit normals",
                d.sigma_s,
                "range parameter of the normal-difference Gaussian",
            ),
            spec(
                "normal_iterations",
                Count,
                "iterations",
                d.normal_iterations,
                "normal filtering iterations",
            ),
            spec(
                "vertex_iterations",
                Count,
                "iterations",
                d.vertex_iterations,
                "vertex update iterations",
            ),
            spec(
                "move_boundary",
                Flag,
                "",
                false,
                "let boundary and non-manifold vertices move",
            ),
        ]
    }
    fn strength(&self, options: &OptionMap) -> Result<String, DenoiseError> {
        let o = self.bnf_options(&Request {
            options: options.clone(),
            pins: Vec::new(),
        })?;
        Ok(format!(
            "sigma_s {}, {} normal iterations",
            o.sigma_s, o.normal_iterations
        ))
    }
    fn sweep_grid(&self) -> Vec<OptionMap> {
        let mut g = Vec::new();
        for &s in &BNF_SIGMA_GRID {
            for &k in &BNF_ITERATION_GRID {
                let mut m = option_map([("sigma_s", s)]);
                m.insert("normal_iterations".into(), k.into());
                g.push(m);
            }
        }
        g
    }
    fn run(
        &self,
        mesh: &Mesh,
        request: &Request,
        progress: &mut ProgressFn,
    ) -> Result<Output, DenoiseError> {
        let opts = self.bnf_options(request)?;
        let strength = format!(
            "sigma_s {}, {} normal iterations",
            opts.sigma_s, opts.normal_iterations
        );
        let (out, report) = bilateral_normal_filter(mesh, &opts, &mut |p| {
            progress(&MethodProgress {
                step: p.step,
                max_steps: p.total,
                fraction: Some(p.step as f64 / p.total.max(1) as f64),
                positions: p.positions,
                energy: None,
                rms_displacement: None,
            })
        })
        .map_err(|e| failed(self.name(), e))?;
        Ok(Output {
            method: self.name(),
            strength,
            seconds: report.seconds,
            mesh: out,
            report: Box::new(report),
            welded_vertices: 0,
        })
    }
}
