//! Curve files: SVG and CSV polygons, PNG masks, in and out.
//!
//! Input by extension (case-insensitive): `.svg` ([`svg`]), `.csv` ([`csv`]) give a [`Shape`]
//! (checked by [`Shape::new`]); `.png` ([`png`]) gives a [`Mask`] in pixel units. Output by
//! extension: SVG (input dashed grey under the result, solid), CSV, or PNG (the result filled).
//! Every output is written atomically: to a temporary file in the destination's folder, then
//! renamed over it, so a failure never leaves a half-written file. Errors name the file.

pub mod csv;
pub mod png;
pub mod svg;

use super::error::CurveError;
use super::grid::Mask;
use super::shape::Shape;
use std::path::Path;

/// What a curve input file holds.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveInput {
    /// Polygons (SVG or CSV).
    Shape(Shape),
    /// A binary mask (PNG), in pixel units.
    Mask(Mask),
}

/// The file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SVG.
    Svg,
    /// CSV of `x,y` rows.
    Csv,
    /// PNG image.
    Png,
}

/// The format named by a file's extension.
///
/// # Errors
/// [`CurveError::UnsupportedFormat`].
pub fn format_of(path: &Path) -> Result<Format, CurveError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => Ok(Format::Svg),
        Some("csv") => Ok(Format::Csv),
        Some("png") => Ok(Format::Png),
        _ => Err(CurveError::UnsupportedFormat {
            path: path.to_path_buf(),
        }),
    }
}

pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, CurveError> {
    std::fs::read(path).map_err(|error| CurveError::Io {
        path: path.to_path_buf(),
        error,
    })
}

pub(crate) fn parse_err(path: &Path, message: impl Into<String>) -> CurveError {
    CurveError::Parse {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

pub(crate) fn shape_from_file(
    path: &Path,
    polygons: Vec<Vec<glam::DVec2>>,
) -> Result<Shape, CurveError> {
    Shape::new(polygons).map_err(|e| CurveError::InvalidFile {
        path: path.to_path_buf(),
        error: Box::new(e),
    })
}

/// Reads a curve input file by its extension.
///
/// # Errors
/// [`CurveError::UnsupportedFormat`], [`CurveError::Io`], [`CurveError::Parse`] (with the line
/// or position), [`CurveError::InvalidFile`] (e.g. a self-intersecting polygon, fewer than 3
/// points, an empty mask).
pub fn read_input(path: &Path) -> Result<CurveInput, CurveError> {
    match format_of(path)? {
        Format::Svg => svg::read(path).map(CurveInput::Shape),
        Format::Csv => csv::read(path).map(CurveInput::Shape),
        Format::Png => png::read(path).map(CurveInput::Mask),
    }
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
///
/// # Errors
/// [`CurveError::Io`] naming `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CurveError> {
    crate::mesh::io::write_atomically(path, |w| w.write_all(bytes)).map_err(|e| CurveError::Io {
        path: path.to_path_buf(),
        error: e.into(),
    })
}

/// The raster a PNG output is drawn on: `nx × ny` pixels, pixel `(i, j)` centred at
/// `origin + dx (i, j)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Raster {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Centre of pixel (0, 0).
    pub origin: glam::DVec2,
    /// Pixel size.
    pub dx: f64,
}

impl Raster {
    /// The raster of a mask.
    pub fn of_mask(m: &Mask) -> Raster {
        Raster {
            nx: m.nx,
            ny: m.ny,
            origin: m.origin,
            dx: m.dx,
        }
    }
    /// A raster covering `shape` with its longer side `size` pixels, plus a 4-pixel margin.
    pub fn covering(shape: &Shape, size: usize) -> Raster {
        let (lo, hi) = shape.bounding_box();
        let ext = (hi - lo).max_element().max(1e-300);
        let dx = ext / size.max(1) as f64;
        let m = Mask::covering(shape, dx, 4);
        Raster::of_mask(&Mask {
            inside: Vec::new(),
            ..m
        })
    }
}

/// Writes `result` to `path` by its extension; an SVG also shows `input` (dashed grey) when
/// given; a PNG is drawn on `raster`.
///
/// # Errors
/// [`CurveError::UnsupportedFormat`] or [`CurveError::Io`].
pub fn write_output(
    path: &Path,
    input: Option<&Shape>,
    result: &Shape,
    raster: &Raster,
) -> Result<(), CurveError> {
    let bytes = match format_of(path)? {
        Format::Svg => svg::to_string(input, result).into_bytes(),
        Format::Csv => csv::to_string(result).into_bytes(),
        Format::Png => png::encode(result, raster).map_err(|e| CurveError::Io {
            path: path.to_path_buf(),
            error: std::io::Error::other(e),
        })?,
    };
    write_atomic(path, &bytes)
}
