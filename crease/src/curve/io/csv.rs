//! CSV polygons: one `x,y` row per vertex, an optional `x,y` header line, and a blank line
//! between polygons. Numbers are written in Rust's shortest round-trip form, so writing then
//! reading gives the same coordinates bit for bit.

use super::{parse_err, read_bytes, shape_from_file};
use crate::curve::error::CurveError;
use crate::curve::shape::Shape;
use glam::DVec2;
use std::fmt::Write;
use std::path::Path;

/// Parses CSV text (see the module doc); `path` is only used in error messages.
///
/// # Errors
/// [`CurveError::Parse`] with the line number, [`CurveError::InvalidFile`] for an invalid shape.
pub fn parse(text: &str, path: &Path) -> Result<Shape, CurveError> {
    let mut polygons: Vec<Vec<DVec2>> = Vec::new();
    let mut cur: Vec<DVec2> = Vec::new();
    let mut seen_data = false;
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            if !cur.is_empty() {
                polygons.push(std::mem::take(&mut cur));
            }
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if !seen_data
            && fields.len() == 2
            && fields[0].eq_ignore_ascii_case("x")
            && fields[1].eq_ignore_ascii_case("y")
        {
            seen_data = true;
            continue;
        }
        seen_data = true;
        if fields.len() != 2 {
            return Err(parse_err(
                path,
                format!(
                    "line {}: expected two fields `x,y`, found {}",
                    ln + 1,
                    fields.len()
                ),
            ));
        }
        let num = |s: &str| -> Result<f64, CurveError> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    parse_err(
                        path,
                        format!("line {}: `{s}` is not a finite number", ln + 1),
                    )
                })
        };
        cur.push(DVec2::new(num(fields[0])?, num(fields[1])?));
    }
    if !cur.is_empty() {
        polygons.push(cur);
    }
    if polygons.is_empty() {
        return Err(parse_err(path, "no points found"));
    }
    shape_from_file(path, polygons)
}

/// Reads a CSV file.
///
/// # Errors
/// As [`parse`], and [`CurveError::Io`].
pub fn read(path: &Path) -> Result<Shape, CurveError> {
    let bytes = read_bytes(path)?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| parse_err(path, format!("not UTF-8 text (byte {})", e.valid_up_to())))?;
    parse(text, path)
}

/// The shape as CSV text.
pub fn to_string(shape: &Shape) -> String {
    let mut s = String::from("x,y\n");
    for (k, p) in shape.polygons.iter().enumerate() {
        if k > 0 {
            s.push('\n');
        }
        for v in p {
            let _ = writeln!(s, "{},{}", v.x, v.y);
        }
    }
    s
}
