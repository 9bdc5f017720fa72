//! The native part of the `crease` Python package (`crease._crease`): numpy arrays in and out,
//! reports as JSON text that the Python layer (`py_src/crease/__init__.py`) turns into dicts.
//!
//! Conventions, shared by every function here:
//! - Vertices arrive as `float64 (n, 3)` and faces as `int32`, `int64` or `uint32 (m, 3)` arrays,
//!   in any memory order (C, Fortran or strided); they are read in place and copied once, into
//!   the library's [`Mesh`]. The Python layer converts other dtypes first (with a copy).
//! - Bad arrays raise `ValueError`, files `OSError` (`FileNotFoundError` for a missing file), with
//!   the library's messages (the ones the command line prints); invalid options `ValueError`.
//! - `denoise` runs any method of the library's registry ([`crease::eval::denoiser`]) with the
//!   options given as a dict of registry names to values, checked by the registry as for
//!   `crease denoise`; nothing here is specific to a method ([`methods::run`]).
//! - Long calls run with the GIL released. The method's per-iteration callback re-acquires it
//!   to run the Python `progress(step, energy)` callable and to check for signals: a
//!   `KeyboardInterrupt` (or `progress` returning `False`) stops the run, which returns its
//!   current iterate with a report saying cancelled; the Python layer then returns it or
//!   re-raises, as asked.
//! - A panic never crosses into Python: every call into the library is wrapped in
//!   [`std::panic::catch_unwind`] and a panic becomes a `RuntimeError`.

mod methods;

use crease::eval::denoiser;
use crease::mesh::{Mesh, VertexKind};
use glam::{DVec2, DVec3};
use numpy::ndarray::{Array2, ArrayView2};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// A float64 array handed to Python.
type F64Array<'py> = Bound<'py, PyArray2<f64>>;

/// Runs `f`, turning a panic into a `RuntimeError` (a panic is a bug in crease, never a user
/// error).
fn guarded<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        PyRuntimeError::new_err(format!(
            "internal error in crease (please report it): {msg}"
        ))
    })
}

/// Runs `f` with the GIL released, turning a panic into a `RuntimeError`.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| guarded(f))
}

fn value_error(msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(msg.to_string())
}

/// Positions from an `(n, 3)` view in any memory order.
fn positions_from_array(a: ArrayView2<'_, f64>) -> Vec<DVec3> {
    a.outer_iter()
        .map(|r| DVec3::new(r[0], r[1], r[2]))
        .collect()
}

/// Checks that `shape` is `(k, width)` for an array called `name`.
fn check_shape(name: &str, shape: &[usize], width: usize) -> PyResult<()> {
    if shape.len() != 2 || shape[1] != width {
        return Err(value_error(format!(
            "{name} must be an array of shape (n, {width}), got shape {shape:?}"
        )));
    }
    Ok(())
}

/// Faces from an integer `(m, 3)` array (int32, int64 or uint32, any memory order); a negative
/// index is reported here, an index past the last vertex by [`Mesh::new`].
fn faces_from(faces: &Bound<'_, PyAny>) -> PyResult<Vec<[u32; 3]>> {
    fn convert<T: Copy + numpy::Element + TryInto<u32> + std::fmt::Display>(
        a: PyReadonlyArray2<'_, T>,
    ) -> PyResult<Vec<[u32; 3]>> {
        check_shape("faces", a.shape(), 3)?;
        let view = a.as_array();
        let mut out = Vec::with_capacity(view.nrows());
        for (f, row) in view.outer_iter().enumerate() {
            let mut tri = [0u32; 3];
            for (t, &index) in tri.iter_mut().zip(row.iter()) {
                *t = index.try_into().map_err(|_| {
                    value_error(format!(
                        "face {f} refers to vertex {index}, which is not a valid vertex index"
                    ))
                })?;
            }
            out.push(tri);
        }
        Ok(out)
    }
    if let Ok(a) = faces.extract::<PyReadonlyArray2<'_, i64>>() {
        return convert(a);
    }
    if let Ok(a) = faces.extract::<PyReadonlyArray2<'_, i32>>() {
        return convert(a);
    }
    if let Ok(a) = faces.extract::<PyReadonlyArray2<'_, u32>>() {
        return convert(a);
    }
    Err(value_error(
        "faces must be an int32, int64 or uint32 numpy array of shape (m, 3)",
    ))
}

/// A mesh from numpy arrays, with the library's checks (index range, finite coordinates).
fn mesh_from(vertices: &Bound<'_, PyAny>, faces: &Bound<'_, PyAny>) -> PyResult<Mesh> {
    let v = vertices
        .extract::<PyReadonlyArray2<'_, f64>>()
        .map_err(|_| value_error("vertices must be a float64 numpy array of shape (n, 3)"))?;
    check_shape("vertices", v.shape(), 3)?;
    let positions = positions_from_array(v.as_array());
    let faces = faces_from(faces)?;
    Mesh::new(positions, faces).map_err(value_error)
}

/// An `(n, 3)` float64 array of positions (a new, C-ordered array).
fn positions_to_py<'py>(py: Python<'py>, mesh: &Mesh) -> F64Array<'py> {
    let p = mesh.positions();
    let flat: Vec<f64> = p.iter().flat_map(|v| v.to_array()).collect();
    Array2::from_shape_vec((p.len(), 3), flat)
        .expect("n × 3 values")
        .into_pyarray(py)
}

/// A `(len, K)` array of rows.
fn rows_to_py<T: numpy::Element + Copy, const K: usize>(
    py: Python<'_>,
    rows: Vec<[T; K]>,
) -> Bound<'_, PyArray2<T>> {
    let n = rows.len();
    let flat: Vec<T> = rows.into_iter().flatten().collect();
    Array2::from_shape_vec((n, K), flat)
        .expect("n × K values")
        .into_pyarray(py)
}

/// What `crease.write` passes for the data of a mesh without a file: colours, texture
/// coordinates, per-vertex and per-face columns.
type Columns<'py> = (
    Option<PyReadonlyArray2<'py, f64>>,
    Option<PyReadonlyArray2<'py, f64>>,
    Vec<(String, PyReadonlyArray1<'py, f64>)>,
    Vec<(String, PyReadonlyArray1<'py, f64>)>,
);

/// An `(m, 3)` int64 array of faces.
fn faces_to_py<'py>(py: Python<'py>, mesh: &Mesh) -> Bound<'py, PyArray2<i64>> {
    let f = mesh.faces();
    let flat: Vec<i64> = f.iter().flat_map(|t| t.map(i64::from)).collect();
    Array2::from_shape_vec((f.len(), 3), flat)
        .expect("m × 3 values")
        .into_pyarray(py)
}

fn to_json(value: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// What stopped a denoising run besides the flow's own criteria.
#[derive(Default)]
struct Interruption {
    keyboard: bool,
    error: Option<PyErr>,
}

impl Interruption {
    /// Checks for signals, then calls the Python `progress` (if any) with `args`: whether the
    /// run goes on. `None` (no return value) goes on; any false value (`False`, `0`, numpy's
    /// `False_`) stops; a `KeyboardInterrupt` (from the signal check or from `progress`) stops
    /// and is recorded; another exception stops and is kept to be raised.
    fn call<'py, A: pyo3::call::PyCallArgs<'py>>(
        &mut self,
        py: Python<'py>,
        progress: &Option<Py<PyAny>>,
        args: A,
    ) -> bool {
        if let Err(e) = py.check_signals() {
            self.stopped_by(py, e);
            return false;
        }
        let Some(f) = progress else { return true };
        match f.call1(py, args) {
            Ok(r) => {
                let r = r.bind(py);
                if r.is_none() {
                    true
                } else {
                    match r.is_truthy() {
                        Ok(go) => go,
                        Err(e) => {
                            self.error = Some(e);
                            false
                        }
                    }
                }
            }
            Err(e) => {
                self.stopped_by(py, e);
                false
            }
        }
    }

    fn stopped_by(&mut self, py: Python<'_>, e: PyErr) {
        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
            self.keyboard = true;
        } else {
            self.error = Some(e);
        }
    }
}

/// A method option's value from Python: a `bool` (or `numpy.bool_`) is a flag, a `str` a word,
/// anything with `__float__` or `__index__` (`int`, `float`, numpy scalars) a number; the
/// registry then checks it against the option's kind.
fn option_value(
    method: &str,
    name: &str,
    value: &Bound<'_, PyAny>,
) -> PyResult<denoiser::OptionValue> {
    use denoiser::OptionValue;
    if let Ok(b) = value.cast::<pyo3::types::PyBool>() {
        return Ok(OptionValue::Bool(b.is_true()));
    }
    if value.is_instance_of::<pyo3::types::PyString>() {
        return Ok(OptionValue::Text(value.extract()?));
    }
    // numpy.bool_ is not a Python bool, and has no `__index__`; pyo3 reads it as a bool
    if let Ok(b) = value.extract::<bool>() {
        return Ok(OptionValue::Bool(b));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(OptionValue::Number(x));
    }
    Err(value_error(format!(
        "method `{method}`: option `{name}` needs a number, a flag or a word, got a {}",
        value.get_type().name()?
    )))
}

/// Denoises a mesh with a method of the library's registry; see `crease.denoise`. `options`
/// maps registry option names to values; `pins` are the vertices held fixed. Returns
/// `(vertices, report_json, interrupted)`, `interrupted` true when a `KeyboardInterrupt`
/// stopped the run. `progress(step, energy)` is called after every iteration, or
/// `progress(step, energy, fraction)` with `with_fraction` (`fraction` the method's measure of
/// how far it is, `None` when it has none).
#[pyfunction]
#[pyo3(signature = (vertices, faces, method, options, pins, progress=None, with_fraction=false))]
#[allow(clippy::too_many_arguments)]
fn denoise<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    method: &str,
    options: &Bound<'py, PyDict>,
    pins: Vec<u32>,
    progress: Option<Py<PyAny>>,
    with_fraction: bool,
) -> PyResult<(F64Array<'py>, String, bool)> {
    let mesh = mesh_from(vertices, faces)?;
    let mut request = denoiser::Request {
        options: Default::default(),
        pins,
    };
    for (k, v) in options.iter() {
        let name: String = k.extract()?;
        let value = option_value(method, &name, &v)?;
        request.options.insert(name, value);
    }
    let mut stop = Interruption::default();
    let outcome = {
        let stop = &mut stop;
        let progress = &progress;
        let mut callback = move |step: usize, energy: Option<f64>, fraction: Option<f64>| -> bool {
            Python::attach(|py| {
                if with_fraction {
                    stop.call(py, progress, (step, energy, fraction))
                } else {
                    stop.call(py, progress, (step, energy))
                }
            })
        };
        detached(py, || methods::run(&mesh, method, &request, &mut callback))?
    };
    if let Some(e) = stop.error {
        return Err(e);
    }
    let out = outcome.map_err(value_error)?;
    Ok((positions_to_py(py, &out.mesh), out.report, stop.keyboard))
}

/// The registry of denoising methods as JSON; see `crease.methods`.
#[pyfunction]
fn methods_json() -> String {
    methods::describe()
}

/// Per-vertex curvatures and the report of `crease curvature --json`; see `crease.curvature`.
/// Returns `(arrays, kind_codes, report_json)` with `arrays` a `(6, n)` float64 array of theta,
/// phi, k_gauss, k_plus, k_minus, k_abs and kind codes 0 interior, 1 boundary, 2 non-manifold,
/// 3 isolated.
#[pyfunction]
fn curvature<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
) -> PyResult<(F64Array<'py>, Bound<'py, PyArray1<u8>>, String)> {
    let mesh = mesh_from(vertices, faces)?;
    let (c, report, kinds) = detached(py, || {
        let c = crease::curvature::vertex_curvatures(&mesh);
        let report = crease::curvature::curvature_report(&mesh, &c);
        let kinds_of = |m: &Mesh| -> Vec<u8> {
            m.topology()
                .kind
                .iter()
                .map(|k| match k {
                    VertexKind::Interior => 0,
                    VertexKind::Boundary => 1,
                    VertexKind::NonManifold => 2,
                    VertexKind::Isolated => 3,
                })
                .collect()
        };
        // the kinds of the surface measured: the welded one for a mesh split along seams
        let welded = (c.welded_vertices > 0)
            .then(|| crease::mesh::weld_seams(&mesh))
            .flatten();
        let kinds = match welded {
            Some(w) => w.spread(&kinds_of(&w.mesh)),
            None => kinds_of(&mesh),
        };
        (c, report, kinds)
    })?;
    let n = c.theta.len();
    let mut flat = Vec::with_capacity(6 * n);
    for a in [
        &c.theta, &c.phi, &c.k_gauss, &c.k_plus, &c.k_minus, &c.k_abs,
    ] {
        flat.extend_from_slice(a);
    }
    let arrays = Array2::from_shape_vec((6, n), flat)
        .expect("6 × n values")
        .into_pyarray(py);
    Ok((arrays, kinds.into_pyarray(py), to_json(&report)?))
}

/// The curvature energy (E20 `tagc` or E19 `naive`) and its gradient with respect to the
/// vertex positions; see `crease.energy_and_gradient`.
#[pyfunction]
fn energy_and_gradient<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    energy: &str,
) -> PyResult<(f64, F64Array<'py>)> {
    let energy = methods::energy(energy).map_err(value_error)?;
    let mesh = mesh_from(vertices, faces)?;
    let (e, g) = detached(py, || crease::flow::mesh_energy_gradient(&mesh, energy))?;
    let flat: Vec<f64> = g.iter().flat_map(|v| v.to_array()).collect();
    let g = Array2::from_shape_vec((g.len(), 3), flat)
        .expect("n × 3 values")
        .into_pyarray(py);
    Ok((e, g))
}

/// Seeded noise; see `crease.noise`. Returns `(vertices, report_json)`.
#[pyfunction]
#[pyo3(signature = (vertices, faces, sigma, seed, direction, impulsive=None))]
fn noise<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyAny>,
    faces: &Bound<'py, PyAny>,
    sigma: f64,
    seed: u64,
    direction: &str,
    impulsive: Option<f64>,
) -> PyResult<(F64Array<'py>, String)> {
    use crease::eval::noise::{add_noise, NoiseDirection, NoiseOptions};
    let direction = match direction {
        "normal" => NoiseDirection::Normal,
        "random" => NoiseDirection::Random,
        other => {
            return Err(value_error(format!(
                "invalid direction '{other}' (expected 'normal' or 'random')"
            )))
        }
    };
    let mesh = mesh_from(vertices, faces)?;
    let opts = NoiseOptions {
        sigma,
        seed,
        direction,
        impulsive,
        correlation: 0,
    };
    let (noisy, report) = detached(py, || add_noise(&mesh, &opts))?
        .map_err(|e| value_error(format!("invalid noise options: {e}")))?;
    Ok((positions_to_py(py, &noisy), to_json(&report)?))
}

/// Quality metrics of a result against a reference; see `crease.compare`. Returns JSON.
#[pyfunction]
fn compare(
    py: Python<'_>,
    result_vertices: &Bound<'_, PyAny>,
    result_faces: &Bound<'_, PyAny>,
    reference_vertices: &Bound<'_, PyAny>,
    reference_faces: &Bound<'_, PyAny>,
) -> PyResult<String> {
    let result = mesh_from(result_vertices, result_faces)?;
    let reference = mesh_from(reference_vertices, reference_faces)?;
    let c = detached(py, || crease::eval::metrics::compare(&result, &reference))?
        .map_err(value_error)?;
    to_json(&c)
}

fn io_error(e: crease::mesh::io::IoError) -> PyErr {
    match e {
        crease::mesh::io::IoError::NotFound { .. } => PyFileNotFoundError::new_err(e.to_string()),
        _ => PyOSError::new_err(e.to_string()),
    }
}

/// Reads a mesh file (OBJ, OFF, PLY, STL by extension). Returns `(vertices, faces, warnings,
/// attributes)`, the last `None` unless `attributes` is asked for: then a dict of what the
/// file holds beside positions and faces (see `crease.read`).
#[pyfunction]
#[pyo3(signature = (path, attributes=false))]
#[allow(clippy::type_complexity)]
fn read<'py>(
    py: Python<'py>,
    path: PathBuf,
    attributes: bool,
) -> PyResult<(
    F64Array<'py>,
    Bound<'py, PyArray2<i64>>,
    Vec<String>,
    Option<Bound<'py, PyDict>>,
)> {
    let loaded = detached(py, || crease::mesh::io::read_mesh(&path))?.map_err(io_error)?;
    let warnings = loaded
        .report
        .warnings()
        .into_iter()
        .map(|w| format!("{}: {w}", path.display()))
        .collect();
    let attrs = if attributes {
        Some(attributes_to_py(py, &loaded)?)
    } else {
        None
    };
    Ok((
        positions_to_py(py, &loaded.mesh),
        faces_to_py(py, &loaded.mesh),
        warnings,
        attrs,
    ))
}

/// The dict `crease.read(..., attributes=True)` returns: `format`, `colors` (`float32 (n, 4)`
/// RGBA in 0–1, or `None`), `texcoords` (`float64 (n, 2)`, or `None`), `has_normals`,
/// `vertex_properties` and `face_properties` (name → `float64` array, one value per vertex /
/// per triangle) and `held` (what the file holds, as the CLI's messages phrase it).
fn attributes_to_py<'py>(
    py: Python<'py>,
    loaded: &crease::mesh::io::LoadedMesh,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = &loaded.mesh;
    let (n, m) = (mesh.num_vertices(), mesh.num_faces());
    let a = mesh.attributes();
    let d = PyDict::new(py);
    d.set_item("format", loaded.report.format.extension())?;
    let colors = a.and_then(|a| a.vertex_colours(n));
    d.set_item("colors", colors.map(|c| rows_to_py(py, c)))?;
    let uv = a.and_then(|a| a.vertex_texcoords(n));
    d.set_item("texcoords", uv.map(|t| rows_to_py(py, t)))?;
    d.set_item("has_normals", a.is_some_and(|a| a.has_vertex_normals()))?;
    let columns = |cols: Vec<(String, Vec<f64>)>| -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (name, values) in cols {
            out.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(out)
    };
    // the columns given as `colors` and `texcoords` are not given again
    let given = a.map(|a| a.colour_and_texcoord_names()).unwrap_or_default();
    let vertex: Vec<(String, Vec<f64>)> = a
        .map(|a| a.vertex_scalars(n))
        .unwrap_or_default()
        .into_iter()
        .filter(|(name, _)| !given.contains(name))
        .collect();
    d.set_item("vertex_properties", columns(vertex)?)?;
    d.set_item(
        "face_properties",
        columns(a.map(|a| a.face_scalars(m)).unwrap_or_default())?,
    )?;
    d.set_item("held", a.map(|a| a.describe(n)).unwrap_or_default())?;
    Ok(d)
}

/// Writes a mesh file (format by extension), atomically. With `like`, the file read earlier
/// whose faces these are: its other data (colours, normals, texture coordinates, properties …)
/// and its encoding are written with the new vertices. Returns the writer's warnings.
///
/// `columns`, for a mesh without `like`: `(colours (n, 4) RGBA in 0–1 or None, texture
/// coordinates (n, 2) or None, [(name, per-vertex values)], [(name, per-face values)])`, written
/// as PLY properties ([`crease::mesh::PlyAttributes::from_columns`]).
#[pyfunction]
#[pyo3(signature = (path, vertices, faces, like=None, columns=None))]
fn write(
    py: Python<'_>,
    path: PathBuf,
    vertices: &Bound<'_, PyAny>,
    faces: &Bound<'_, PyAny>,
    like: Option<PathBuf>,
    columns: Option<Columns<'_>>,
) -> PyResult<Vec<String>> {
    use crease::mesh::io::{read_mesh, write_mesh, write_mesh_with, WriteOptions};
    let mut mesh = mesh_from(vertices, faces)?;
    if let Some((colours, uv, vertex, face)) = columns {
        let rows = |a: Option<PyReadonlyArray2<'_, f64>>, k: usize, what: &str| {
            a.map(|a| {
                let a = a.as_array();
                if a.ncols() != k {
                    return Err(value_error(format!(
                        "{what}: needs {k} columns, got {}",
                        a.ncols()
                    )));
                }
                Ok(a.rows().into_iter().map(|r| r.to_vec()).collect::<Vec<_>>())
            })
            .transpose()
        };
        // clamped to 0–1 before the cast, so that a large finite value is not made infinite
        let colours: Option<Vec<[f32; 4]>> = rows(colours, 4, "colors")?.map(|r| {
            r.iter()
                .map(|c| [0, 1, 2, 3].map(|k| c[k].clamp(0.0, 1.0) as f32))
                .collect()
        });
        let uv: Option<Vec<[f64; 2]>> =
            rows(uv, 2, "texcoords")?.map(|r| r.iter().map(|t| [t[0], t[1]]).collect());
        let cols = |c: Vec<(String, PyReadonlyArray1<'_, f64>)>| -> Vec<(String, Vec<f64>)> {
            c.into_iter()
                .map(|(n, a)| (n, a.as_array().to_vec()))
                .collect()
        };
        let pa = crease::mesh::PlyAttributes::from_columns(
            mesh.num_vertices(),
            mesh.num_faces(),
            colours.as_deref(),
            uv.as_deref(),
            &cols(vertex),
            &cols(face),
        )
        .map_err(value_error)?;
        mesh = mesh.with_attributes(Some(crease::mesh::Attributes::Ply(pa)));
        let options = WriteOptions::default();
        let warnings =
            detached(py, || write_mesh_with(&path, &mesh, &options))?.map_err(io_error)?;
        return Ok(warnings
            .into_iter()
            .map(|w| format!("{}: {w}", path.display()))
            .collect());
    }
    let Some(like) = like else {
        return detached(py, || write_mesh(&path, &mesh))?.map_err(io_error);
    };
    let loaded = detached(py, || read_mesh(&like))?.map_err(io_error)?;
    if loaded.mesh.faces() != mesh.faces() {
        return Err(value_error(format!(
            "like: the faces are not those of {} ({} faces there, {} given, or in another \
             order): its data belong to its faces",
            like.display(),
            loaded.mesh.num_faces(),
            mesh.num_faces()
        )));
    }
    if loaded.mesh.num_vertices() != mesh.num_vertices() {
        return Err(value_error(format!(
            "like: {} has {} vertices, {} given",
            like.display(),
            loaded.mesh.num_vertices(),
            mesh.num_vertices()
        )));
    }
    let mut out = loaded.mesh;
    out.set_positions(mesh.positions().to_vec());
    let options = WriteOptions::like(&loaded.report);
    let warnings = detached(py, || write_mesh_with(&path, &out, &options))?.map_err(io_error)?;
    Ok(warnings
        .into_iter()
        .map(|w| format!("{}: {w}", path.display()))
        .collect())
}

/// Denoises planar polygons; see `crease.curve`. Returns `(polygons, report_json, warning,
/// interrupted)`; `progress(step)` is called before every step, as for `denoise`.
#[pyfunction]
#[pyo3(signature = (polygons, model, options_json, progress=None))]
fn curve<'py>(
    py: Python<'py>,
    polygons: Vec<PyReadonlyArray2<'py, f64>>,
    model: &str,
    options_json: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<(Vec<F64Array<'py>>, String, Option<String>, bool)> {
    let mut polys = Vec::with_capacity(polygons.len());
    for (i, p) in polygons.iter().enumerate() {
        check_shape(&format!("polygon {i}"), p.shape(), 2)?;
        polys.push(
            p.as_array()
                .outer_iter()
                .map(|r| DVec2::new(r[0], r[1]))
                .collect::<Vec<_>>(),
        );
    }
    let options: methods::CurveOptions =
        serde_json::from_str(options_json).map_err(|e| value_error(format!("options: {e}")))?;
    let mut stop = Interruption::default();
    let outcome = {
        let stop = &mut stop;
        let progress = &progress;
        let mut callback =
            move |step: usize| -> bool { Python::attach(|py| stop.call(py, progress, (step,))) };
        detached(py, || {
            methods::run_curve(polys, model, &options, &mut callback)
        })?
    };
    if let Some(e) = stop.error {
        return Err(e);
    }
    let (shape, report, warning) = outcome.map_err(value_error)?;
    let out = shape
        .polygons
        .iter()
        .map(|p| {
            let flat: Vec<f64> = p.iter().flat_map(|v| v.to_array()).collect();
            Array2::from_shape_vec((p.len(), 2), flat)
                .expect("k × 2 values")
                .into_pyarray(py)
        })
        .collect();
    Ok((out, report, warning, stop.keyboard))
}

/// The native module `crease._crease`.
#[pymodule]
fn _crease(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(denoise, m)?)?;
    m.add_function(wrap_pyfunction!(methods_json, m)?)?;
    m.add_function(wrap_pyfunction!(curvature, m)?)?;
    m.add_function(wrap_pyfunction!(energy_and_gradient, m)?)?;
    m.add_function(wrap_pyfunction!(noise, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(write, m)?)?;
    m.add_function(wrap_pyfunction!(curve, m)?)?;
    m.add("DEFAULT_SEED", crease::eval::noise::DEFAULT_SEED)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
