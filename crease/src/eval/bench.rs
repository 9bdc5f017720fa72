//! The denoising benchmark: pairs of noisy and clean meshes, every method run on every pair,
//! scored by [`super::metrics::compare`].
//!
//! # The pairs file
//! CSV with the header `name,noisy,clean,sigma` and one pair per line (blank lines and lines
//! starting with `#` are skipped; fields are plain, unquoted). `noisy` and `clean` are paths
//! relative to the CSV's folder (absolute paths are kept); `sigma` is the noise level relative to
//! the clean mesh's mean edge length. The noisy mesh must have the clean one's vertex order and
//! faces.
//!
//! # What is measured
//! For each pair the input itself is scored (noisy against clean), then each method at its default
//! strength; with [`BenchOptions::sweep`] also at every point of its sweep grid
//! ([`Method::sweep_grid`], run by [`Method::run_sweep`], so a grid over a stopping rule runs one
//! trajectory), reporting the best point (least mean normal angle, or least Ev when angles are
//! undefined) beside the default. Every method runs through the registry
//! ([`super::denoiser`]). `seconds` is the wall time of the method's run only (for a point of a
//! one-trajectory sweep, until its iterate was reached). Runs are sequential (methods may use
//! threads inside), so timings are not disturbed by each other. The summary averages each
//! method's metrics over the pairs of each noise level, by increasing noise level (the input
//! first, then the methods in the given order).

use super::denoiser::{run_method, Method, OptionMap, Output, Request, RunMesh};
use super::metrics::{compare, Comparison};
use crate::mesh::io::read_mesh;
use crate::mesh::Mesh;
use std::path::{Path, PathBuf};

/// One noisy/clean pair of the pairs file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pair {
    /// Name of the pair.
    pub name: String,
    /// Path of the noisy mesh (resolved against the CSV's folder).
    pub noisy: PathBuf,
    /// Path of the clean (ground-truth) mesh.
    pub clean: PathBuf,
    /// Noise level relative to the mean edge length.
    pub sigma: f64,
}

/// Errors of reading pairs and running the benchmark; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The pairs file could not be read.
    #[error("{path}: {error}")]
    Read {
        /// The pairs file.
        path: PathBuf,
        /// The OS error.
        error: std::io::Error,
    },
    /// The pairs file is malformed.
    #[error("{path}: line {line}: {message}")]
    Csv {
        /// The pairs file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A mesh of a pair could not be read.
    #[error("pair {pair}: {error}")]
    Mesh {
        /// The pair's name.
        pair: String,
        /// The reader's error (names the file).
        error: crate::mesh::io::IoError,
    },
    /// The noisy and clean meshes of a pair do not correspond.
    #[error("pair {pair}: {message}")]
    Mismatch {
        /// The pair's name.
        pair: String,
        /// What differs.
        message: String,
    },
}

/// Options of [`run_bench`].
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BenchOptions {
    /// Also run every method over its strength grid. Default `false`.
    pub sweep: bool,
}

/// Scores of one run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunScore {
    /// Mean normal angle to the clean mesh, degrees (`None` when undefined).
    pub mean_angle_deg: Option<f64>,
    /// Ev (relative to the clean mesh's bounding-box diagonal).
    pub ev: f64,
    /// Wall time of the method, seconds.
    pub seconds: f64,
    /// The method's own account of the run (steps, stop reason, ...).
    pub note: String,
}

/// One point of a strength sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// The grid point's options (laid over the defaults).
    pub options: OptionMap,
    /// The strength, with its unit.
    pub strength: String,
    /// The scores, or `None` when the run failed.
    pub score: Option<RunScore>,
    /// The failure message, if any.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub error: Option<String>,
}

/// The sweep of one method on one pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sweep {
    /// Every grid point, in grid order.
    pub points: Vec<SweepPoint>,
    /// The best grid point's strength (least mean angle, or least Ev when no angle is defined).
    pub best_strength: Option<String>,
    /// The scores at the best strength.
    pub best: Option<RunScore>,
}

/// One method on one pair.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BenchRow {
    /// Pair name.
    pub pair: String,
    /// Noise level of the pair.
    pub sigma: f64,
    /// Method name.
    pub method: String,
    /// The default strength, with its unit.
    pub strength: String,
    /// Scores at the default strength (`None` when the run failed).
    pub score: Option<RunScore>,
    /// The failure message, if any.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub error: Option<String>,
    /// The sweep, with [`BenchOptions::sweep`].
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sweep: Option<Sweep>,
}

/// The input of one pair, scored as it is.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairInput {
    /// Pair name.
    pub pair: String,
    /// Noise level.
    pub sigma: f64,
    /// Vertices of the clean mesh.
    pub vertices: usize,
    /// Faces of the clean mesh.
    pub faces: usize,
    /// The noisy mesh against the clean one.
    pub comparison: Comparison,
}

/// Averages of one method over the pairs of one noise level.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SummaryRow {
    /// Method name (`input` for the noisy meshes themselves).
    pub method: String,
    /// Noise level.
    pub sigma: f64,
    /// Pairs averaged (runs that failed or had no angle are left out of the angle mean).
    pub pairs: usize,
    /// Mean of the mean normal angles at the default strength, degrees.
    pub mean_angle_deg: Option<f64>,
    /// Mean Ev at the default strength.
    pub ev: Option<f64>,
    /// Mean of the best sweep angles (with a sweep).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub best_mean_angle_deg: Option<f64>,
}

/// Everything the benchmark measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BenchReport {
    /// Whether strength sweeps were run.
    pub sweep: bool,
    /// The inputs, one per pair.
    pub inputs: Vec<PairInput>,
    /// One row per pair and method, pairs in file order, methods in the given order.
    pub rows: Vec<BenchRow>,
    /// Per method and noise level averages.
    pub summary: Vec<SummaryRow>,
}

/// Progress of [`run_bench`], passed to its callback as each run starts and after it ends.
#[derive(Debug, Clone)]
pub struct BenchProgress<'a> {
    /// Runs done so far (a one-trajectory sweep counts one run per grid point it serves).
    pub done: usize,
    /// Total runs.
    pub total: usize,
    /// The pair of the run.
    pub pair: &'a str,
    /// The method of the run.
    pub method: &'a str,
    /// The run: `default`, or the sweep grid points it serves.
    pub point: &'a str,
    /// Whether the run is starting (else it has just ended).
    pub starting: bool,
}

/// Progress within one pair (see [`bench_pair`]).
#[derive(Debug, Clone)]
pub struct PairProgress<'a> {
    /// Runs done in this pair.
    pub done: usize,
    /// The method.
    pub method: &'a str,
    /// The run: `default`, or the sweep grid points it serves.
    pub point: &'a str,
    /// Whether the run is starting (else it has just ended).
    pub starting: bool,
}

/// Parses a pairs CSV (`source` names it in errors; relative paths resolve against `base`).
///
/// # Errors
/// [`BenchError::Csv`] naming the line.
pub fn parse_pairs(text: &str, base: &Path, source: &Path) -> Result<Vec<Pair>, BenchError> {
    let err = |line: usize, message: String| BenchError::Csv {
        path: source.to_path_buf(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hl, header) = lines.next().ok_or_else(|| {
        err(
            1,
            "empty file, expected the header `name,noisy,clean,sigma`".into(),
        )
    })?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols != ["name", "noisy", "clean", "sigma"] {
        return Err(err(
            hl,
            format!("expected the header `name,noisy,clean,sigma`, found `{header}`"),
        ));
    }
    let resolve = |p: &str| -> PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            base.join(p)
        }
    };
    let mut pairs = Vec::new();
    for (line, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        if f.len() != 4 {
            return Err(err(line, format!("expected 4 fields, found {}", f.len())));
        }
        if let Some(q) = f.iter().find(|x| x.starts_with('"')) {
            return Err(err(line, format!("quoted fields are not supported: {q}")));
        }
        if f[0].is_empty() || f[1].is_empty() || f[2].is_empty() {
            return Err(err(line, "empty name or path".into()));
        }
        let sigma: f64 = f[3]
            .parse()
            .map_err(|_| err(line, format!("bad sigma `{}`", f[3])))?;
        if !sigma.is_finite() || sigma < 0.0 {
            return Err(err(
                line,
                format!("sigma must be finite and ≥ 0, got {sigma}"),
            ));
        }
        pairs.push(Pair {
            name: f[0].to_string(),
            noisy: resolve(f[1]),
            clean: resolve(f[2]),
            sigma,
        });
    }
    Ok(pairs)
}

/// Reads a pairs CSV; paths in it are relative to its folder.
///
/// # Errors
/// [`BenchError::Read`] or [`BenchError::Csv`], naming the file.
pub fn read_pairs(csv: &Path) -> Result<Vec<Pair>, BenchError> {
    let text = std::fs::read_to_string(csv).map_err(|error| BenchError::Read {
        path: csv.to_path_buf(),
        error,
    })?;
    let base = csv.parent().unwrap_or(Path::new(""));
    parse_pairs(&text, base, csv)
}

/// Reads both meshes of a pair and checks that they correspond (same vertex count and faces).
///
/// # Errors
/// [`BenchError::Mesh`] or [`BenchError::Mismatch`].
pub fn load_pair(pair: &Pair) -> Result<(Mesh, Mesh), BenchError> {
    let read = |p: &Path| {
        read_mesh(p)
            .map(|l| l.mesh)
            .map_err(|error| BenchError::Mesh {
                pair: pair.name.clone(),
                error,
            })
    };
    let noisy = read(&pair.noisy)?;
    let clean = read(&pair.clean)?;
    check_pair(&pair.name, &noisy, &clean)?;
    Ok((noisy, clean))
}

fn check_pair(name: &str, noisy: &Mesh, clean: &Mesh) -> Result<(), BenchError> {
    let mismatch = |message: String| BenchError::Mismatch {
        pair: name.to_string(),
        message,
    };
    if noisy.num_vertices() != clean.num_vertices() {
        return Err(mismatch(format!(
            "the noisy mesh has {} vertices, the clean one {}",
            noisy.num_vertices(),
            clean.num_vertices()
        )));
    }
    if noisy.faces() != clean.faces() {
        return Err(mismatch(
            "the noisy and clean meshes have different faces".into(),
        ));
    }
    Ok(())
}

fn score(
    out: &Result<Output, super::denoiser::DenoiseError>,
    clean: &Mesh,
) -> Result<RunScore, String> {
    let out = out.as_ref().map_err(|e| e.to_string())?;
    let result = &out.mesh;
    if result.num_vertices() != clean.num_vertices() || result.faces() != clean.faces() {
        return Err("the method changed the vertices or faces".into());
    }
    let note = out.report.summary();
    Ok(match compare(result, clean) {
        Ok(c) => RunScore {
            mean_angle_deg: c.mean_angle_deg,
            ev: c.ev,
            seconds: out.seconds,
            note,
        },
        // compare fails only for meshes without vertices, which check_pair has ruled out
        Err(_) => RunScore {
            mean_angle_deg: None,
            ev: f64::INFINITY,
            seconds: out.seconds,
            note,
        },
    })
}

/// Label of a set of grid points: `name=value ...` joined by `; `.
fn point_label(grid: &[OptionMap], idx: &[usize]) -> String {
    idx.iter()
        .map(|&k| {
            grid[k]
                .iter()
                .map(|(n, v)| format!("{n}={v}"))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Key for choosing the best sweep point: angle when defined, else Ev.
fn better(a: &RunScore, b: &RunScore) -> bool {
    match (a.mean_angle_deg, b.mean_angle_deg) {
        (Some(x), Some(y)) => x < y,
        (Some(_), None) => true,
        (None, Some(_)) => false,
        (None, None) => a.ev < b.ev,
    }
}

/// Number of runs [`bench_pair`] makes for one pair.
pub fn runs_per_pair(methods: &[&dyn Method], opts: &BenchOptions) -> usize {
    methods
        .iter()
        .map(|d| 1 + if opts.sweep { d.sweep_grid().len() } else { 0 })
        .sum()
}

/// Runs every method on one in-memory pair; returns the input's scores and one row per method.
/// `progress` is called as each run starts and after it ends.
///
/// # Errors
/// [`BenchError::Mismatch`] when the meshes do not correspond.
pub fn bench_pair(
    name: &str,
    sigma: f64,
    noisy: &Mesh,
    clean: &Mesh,
    methods: &[&dyn Method],
    opts: &BenchOptions,
    progress: &mut dyn FnMut(&PairProgress),
) -> Result<(PairInput, Vec<BenchRow>), BenchError> {
    check_pair(name, noisy, clean)?;
    let comparison = compare(noisy, clean).map_err(|e| BenchError::Mismatch {
        pair: name.to_string(),
        message: e.to_string(),
    })?;
    let input = PairInput {
        pair: name.to_string(),
        sigma,
        vertices: clean.num_vertices(),
        faces: clean.num_faces(),
        comparison,
    };
    let mut done = 0;
    let mut rows = Vec::new();
    let request = Request::default();
    for d in methods {
        let method = d.name();
        let mut event = |done: usize, point: &str, starting: bool| {
            progress(&PairProgress {
                done,
                method,
                point,
                starting,
            })
        };
        event(done, "default", true);
        let default = score(&run_method(*d, noisy, &request, &mut |_| true), clean);
        done += 1;
        event(done, "default", false);
        let sweep = if opts.sweep {
            let grid = d.sweep_grid();
            let mut started: Vec<usize> = Vec::new();
            // on the mesh `run_method` runs the default on (seams welded, distinct faces)
            let run = RunMesh::of(noisy);
            let run_request = run.as_ref().map(|r| r.request(&request).into_owned());
            let outputs = d.run_sweep(
                run.as_ref().map_or(noisy, |r| r.mesh()),
                run_request.as_ref().unwrap_or(&request),
                &grid,
                &mut |idx| {
                    if !started.is_empty() {
                        done += started.len();
                        event(done, &point_label(&grid, &started), false);
                    }
                    started = idx.to_vec();
                    event(done, &point_label(&grid, idx), true);
                },
                &mut |_| true,
            );
            let outputs: Vec<_> = match &run {
                Some(r) => outputs
                    .into_iter()
                    .map(|o| o.map(|o| r.restore(o, noisy)))
                    .collect(),
                None => outputs,
            };
            if !started.is_empty() {
                done += started.len();
                event(done, &point_label(&grid, &started), false);
            }
            let mut points = Vec::new();
            let mut best: Option<(String, RunScore)> = None;
            for (g, out) in grid.iter().zip(&outputs) {
                let label = match out {
                    Ok(o) => o.strength.clone(),
                    Err(_) => point_label(std::slice::from_ref(g), &[0]),
                };
                let r = score(out, clean);
                if let Ok(sc) = &r {
                    if best.as_ref().is_none_or(|(_, b)| better(sc, b)) {
                        best = Some((label.clone(), sc.clone()));
                    }
                }
                let (score, error) = match r {
                    Ok(sc) => (Some(sc), None),
                    Err(e) => (None, Some(e)),
                };
                points.push(SweepPoint {
                    options: g.clone(),
                    strength: label,
                    score,
                    error,
                });
            }
            Some(Sweep {
                points,
                best_strength: best.as_ref().map(|b| b.0.clone()),
                best: best.map(|b| b.1),
            })
        } else {
            None
        };
        let (score, error) = match default {
            Ok(sc) => (Some(sc), None),
            Err(e) => (None, Some(e)),
        };
        rows.push(BenchRow {
            pair: name.to_string(),
            sigma,
            method: method.to_string(),
            strength: d
                .strength(&OptionMap::new())
                .unwrap_or_else(|e| e.to_string()),
            score,
            error,
            sweep,
        });
    }
    Ok((input, rows))
}

fn mean(xs: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

/// Averages per method and noise level (see the module docs).
pub fn summarize(inputs: &[PairInput], rows: &[BenchRow]) -> Vec<SummaryRow> {
    let mut keys: Vec<(String, f64)> = Vec::new();
    for i in inputs {
        if !keys.iter().any(|k| k.0 == "input" && k.1 == i.sigma) {
            keys.push(("input".into(), i.sigma));
        }
    }
    for r in rows {
        if !keys.iter().any(|k| k.0 == r.method && k.1 == r.sigma) {
            keys.push((r.method.clone(), r.sigma));
        }
    }
    let mut out: Vec<SummaryRow> = keys
        .into_iter()
        .map(|(method, sigma)| {
            if method == "input" {
                let sel: Vec<&PairInput> = inputs.iter().filter(|i| i.sigma == sigma).collect();
                SummaryRow {
                    method,
                    sigma,
                    pairs: sel.len(),
                    mean_angle_deg: mean(sel.iter().filter_map(|i| i.comparison.mean_angle_deg)),
                    ev: mean(sel.iter().map(|i| i.comparison.ev)),
                    best_mean_angle_deg: None,
                }
            } else {
                let sel: Vec<&BenchRow> = rows
                    .iter()
                    .filter(|r| r.method == method && r.sigma == sigma)
                    .collect();
                let best = mean(sel.iter().filter_map(|r| {
                    r.sweep
                        .as_ref()
                        .and_then(|s| s.best.as_ref())
                        .and_then(|b| b.mean_angle_deg)
                }));
                SummaryRow {
                    method,
                    sigma,
                    pairs: sel.len(),
                    mean_angle_deg: mean(
                        sel.iter()
                            .filter_map(|r| r.score.as_ref().and_then(|s| s.mean_angle_deg)),
                    ),
                    ev: mean(sel.iter().filter_map(|r| r.score.as_ref().map(|s| s.ev))),
                    best_mean_angle_deg: best,
                }
            }
        })
        .collect();
    // by noise level; within a level the input first, then the methods in order (stable sort)
    out.sort_by(|a, b| a.sigma.total_cmp(&b.sigma));
    out
}

/// Runs every method on every pair (see the module docs). `progress` is called as every run
/// starts and after it ends.
///
/// # Errors
/// [`BenchError`] when a pair's meshes cannot be read or do not correspond; a method that fails
/// on a pair does not stop the benchmark (its row carries the error).
pub fn run_bench(
    pairs: &[Pair],
    methods: &[&dyn Method],
    opts: &BenchOptions,
    progress: &mut dyn FnMut(&BenchProgress),
) -> Result<BenchReport, BenchError> {
    let per_pair = runs_per_pair(methods, opts);
    let total = per_pair * pairs.len();
    let mut inputs = Vec::new();
    let mut rows = Vec::new();
    for (k, pair) in pairs.iter().enumerate() {
        let (noisy, clean) = load_pair(pair)?;
        let (input, mut r) = bench_pair(
            &pair.name,
            pair.sigma,
            &noisy,
            &clean,
            methods,
            opts,
            &mut |p| {
                progress(&BenchProgress {
                    done: k * per_pair + p.done,
                    total,
                    pair: &pair.name,
                    method: p.method,
                    point: p.point,
                    starting: p.starting,
                })
            },
        )?;
        inputs.push(input);
        rows.append(&mut r);
    }
    let summary = summarize(&inputs, &rows);
    Ok(BenchReport {
        sweep: opts.sweep,
        inputs,
        rows,
        summary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_paths_resolve_against_the_folder_and_errors_name_the_line() {
        let text = "name,noisy,clean,sigma\n# comment\n\na,n/a.obj,c/a.obj,0.1\nb,/abs/b.off,c/b.obj,0.2\n";
        let p = parse_pairs(text, Path::new("/data/meshes"), Path::new("pairs.csv")).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].noisy, Path::new("/data/meshes/n/a.obj"));
        assert_eq!(p[1].noisy, Path::new("/abs/b.off"));
        assert_eq!(p[1].sigma, 0.2);
        let bad = "name,noisy,clean,sigma\na,x.obj,y.obj,0.1\nb,x.obj,y.obj,zero\n";
        let e = parse_pairs(bad, Path::new("."), Path::new("p.csv")).unwrap_err();
        assert!(e.to_string().contains("p.csv: line 3"), "{e}");
        let e = parse_pairs("a,b,c\n", Path::new("."), Path::new("p.csv")).unwrap_err();
        assert!(e.to_string().contains("line 1"), "{e}");
        let e = parse_pairs(
            "name,noisy,clean,sigma\na,b,c\n",
            Path::new("."),
            Path::new("p.csv"),
        )
        .unwrap_err();
        assert!(e.to_string().contains("expected 4 fields"), "{e}");
    }
}
