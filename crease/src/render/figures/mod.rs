//! The paper's figures, regenerated from scratch: Fig. 1 (level-set model on a noisy L), Fig. 3
//! and 4 (polygon model on a noisy L, and a zoom on one corner), Fig. 6 (the folded cube with its
//! E19 and E20), Fig. 7 (|κ| at a cone tip against height), Fig. 8 (k⁺, k⁻, |κ| through a change of
//! star type), Fig. 9 (a CAD part: original, noisy, mean curvature motion, the proposed flow) and
//! Fig. 10 (a second surface with sharp features, noisy and denoised).
//!
//! [`reproduce`] writes each figure as `figN.png` into a folder, then `report.html` (every figure
//! with a short caption and its numbers, images linked by relative file names) and `report.json`
//! (the same [`ReproduceReport`], serialised). Every file is written atomically (temporary file in
//! the same folder, then rename).
//!
//! Conventions of the numbers: energies are integrated curvatures in radians (E19 = Σ|2π − Θ_i|,
//! eq. 19; E20 = Σ|κ|_i, eq. 20; the curve energy eq. 12 for the polygon and the level set's
//! `∫Ψ_ε(κ)|∇H(φ)|`); mean normal angles are the mean over faces of the angle between
//! corresponding face normals, in degrees
//! ([`crate::eval::metrics::mean_normal_angle`]); times are wall-clock
//! seconds. Noise on surfaces is Gaussian along vertex normals,
//! σ = [`ReproduceOptions::sigma`] × the mean edge length, seeded.
//!
//! [`ReproduceOptions::quick`] selects coarse meshes and few steps (a test mode, seconds in total);
//! the full mode follows the paper's sizes closely enough to show the effects.

mod curves;
mod html;
mod plots;
mod surfaces;

pub use html::report_html;

use crate::mesh::Mesh;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of [`reproduce`].
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Coarse meshes and few steps (test mode). Default false.
    pub quick: bool,
    /// Clean mesh of Fig. 9 (for example the fandisk); `None` uses [`crate::shapes::cad_part`].
    /// Default `None`.
    pub fig9_mesh: Option<Mesh>,
    /// Name of the Fig. 9 mesh shown in captions. Default `"generated CAD part"`.
    pub fig9_name: String,
    /// Surface noise level σ, relative to the mean edge length (Fig. 9 and 10). Default 0.3.
    pub sigma: f64,
    /// Seed of every noise stream. Default 1.
    pub seed: u64,
}

impl Default for ReproduceOptions {
    fn default() -> Self {
        ReproduceOptions {
            quick: false,
            fig9_mesh: None,
            fig9_name: "generated CAD part".to_string(),
            sigma: 0.3,
            seed: 1,
        }
    }
}

/// One number shown with a figure.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Number {
    /// What it is, e.g. `"E20 (eq. 20)"`.
    pub name: String,
    /// Its value.
    pub value: f64,
    /// Its unit (`"rad"`, `"°"`, `"s"`, or empty).
    pub unit: String,
}

/// One regenerated figure.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FigureReport {
    /// Short identifier, e.g. `"fig6"`.
    pub id: String,
    /// Title, e.g. `"Fig. 6: the folded cube"`.
    pub title: String,
    /// File name of the PNG, relative to the output folder.
    pub file: String,
    /// Width of the PNG, pixels.
    pub width: u32,
    /// Height of the PNG, pixels.
    pub height: u32,
    /// Short caption: what the picture shows.
    pub caption: String,
    /// The figure's numbers.
    pub numbers: Vec<Number>,
    /// Wall-clock seconds spent on the figure.
    pub seconds: f64,
}

impl FigureReport {
    /// The value of the number called `name`, if there is one.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.numbers
            .iter()
            .find(|n| n.name == name)
            .map(|n| n.value)
    }
}

/// What [`reproduce`] wrote.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReproduceReport {
    /// Test mode or full.
    pub quick: bool,
    /// The figures, in order.
    pub figures: Vec<FigureReport>,
    /// File names written, relative to the output folder (the PNGs, `report.html`,
    /// `report.json`).
    pub files: Vec<String>,
    /// Wall-clock seconds in total.
    pub seconds: f64,
}

/// Errors of [`reproduce`].
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A computation or a picture of one figure failed.
    #[error("{figure}: {message}")]
    Failed {
        /// The figure's identifier.
        figure: String,
        /// What went wrong.
        message: String,
    },
    /// A file could not be written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

pub(crate) fn failed(figure: &str, e: impl std::fmt::Display) -> FigureError {
    FigureError::Failed {
        figure: figure.to_string(),
        message: e.to_string(),
    }
}

pub(crate) fn number(name: &str, value: f64, unit: &str) -> Number {
    Number {
        name: name.to_string(),
        value,
        unit: unit.to_string(),
    }
}

/// Identifiers of the figures [`reproduce`] makes, in order.
pub const FIGURES: [&str; 8] = [
    "fig1", "fig3", "fig4", "fig6", "fig7", "fig8", "fig9", "fig10",
];

/// Makes one figure (`id` one of [`FIGURES`]) into `dir/<id>.png` and returns its report.
///
/// # Errors
/// [`FigureError::Failed`] for an unknown id or a failed computation or picture.
pub fn make_figure(
    id: &str,
    dir: &Path,
    opts: &ReproduceOptions,
) -> Result<FigureReport, FigureError> {
    let start = Instant::now();
    let mut rep = match id {
        "fig1" => curves::fig1(dir, opts),
        "fig3" => curves::fig3_and_4(dir, opts, false),
        "fig4" => curves::fig3_and_4(dir, opts, true),
        "fig6" => surfaces::fig6(dir, opts),
        "fig7" => plots::fig7(dir, opts),
        "fig8" => plots::fig8(dir, opts),
        "fig9" => surfaces::fig9(dir, opts),
        "fig10" => surfaces::fig10(dir, opts),
        _ => Err(failed(id, "no such figure")),
    }?;
    rep.seconds = start.elapsed().as_secs_f64();
    Ok(rep)
}

/// Regenerates every figure of [`FIGURES`] into `dir` (which must exist), then writes
/// `report.html` and `report.json`. `progress(done, total, next)` is called before each figure
/// (`next` its id) and once at the end (`next` empty).
///
/// # Errors
/// [`FigureError`] from the first figure that fails, or when a file cannot be written.
pub fn reproduce(
    dir: &Path,
    opts: &ReproduceOptions,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<ReproduceReport, FigureError> {
    let start = Instant::now();
    let mut figures = Vec::new();
    for (k, id) in FIGURES.iter().enumerate() {
        progress(k, FIGURES.len(), id);
        figures.push(make_figure(id, dir, opts)?);
    }
    progress(FIGURES.len(), FIGURES.len(), "");
    let mut files: Vec<String> = figures.iter().map(|f| f.file.clone()).collect();
    files.push("report.html".to_string());
    files.push("report.json".to_string());
    let report = ReproduceReport {
        quick: opts.quick,
        figures,
        files,
        seconds: start.elapsed().as_secs_f64(),
    };
    write_file(&dir.join("report.html"), report_html(&report).as_bytes())?;
    let json = serde_json::to_string_pretty(&report).map_err(|e| FigureError::Io {
        path: dir.join("report.json"),
        message: e.to_string(),
    })?;
    write_file(&dir.join("report.json"), json.as_bytes())?;
    Ok(report)
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    crate::mesh::io::write_atomically(path, |w| w.write_all(bytes)).map_err(|e| FigureError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Saves a picture as `dir/<id>.png` and returns the figure report without numbers.
pub(crate) fn save(
    id: &str,
    dir: &Path,
    img: &super::Image,
    title: &str,
    caption: String,
) -> Result<FigureReport, FigureError> {
    let file = format!("{id}.png");
    img.save_png(dir.join(&file)).map_err(|e| failed(id, e))?;
    Ok(FigureReport {
        id: id.to_string(),
        title: title.to_string(),
        file,
        width: img.width(),
        height: img.height(),
        caption,
        numbers: Vec::new(),
        seconds: 0.0,
    })
}
