//! SVG polygons. Reading: every `polygon`, `polyline` (closed by its last point joining the first)
//! and `path` element with straight segments only (`M`, `L`, `H`, `V`, `Z`, absolute and relative;
//! each subpath is one polygon), with the `transform` attributes of the element and its ancestors
//! applied. Coordinates stay in SVG user units (x right, y down). Curved path segments are an
//! error. Writing: the input (if given) as a dashed grey outline under the result as a solid one,
//! on a white background, in a view box around both.

use super::{parse_err, read_bytes, shape_from_file};
use crate::curve::error::CurveError;
use crate::curve::shape::Shape;
use glam::DVec2;
use std::fmt::Write;
use std::path::Path;
use std::str::FromStr;

fn transform_of(node: roxmltree::Node) -> Result<svgtypes::Transform, String> {
    // Compose from the element up to the root: the element's own transform applies first.
    let mut chain = Vec::new();
    for n in node.ancestors() {
        if let Some(t) = n.attribute("transform") {
            chain.push(
                svgtypes::Transform::from_str(t)
                    .map_err(|e| format!("bad transform `{t}`: {e}"))?,
            );
        }
    }
    let mut m = svgtypes::Transform::default();
    for t in chain.iter() {
        // m := t ∘ m
        m = svgtypes::Transform::new(
            t.a * m.a + t.c * m.b,
            t.b * m.a + t.d * m.b,
            t.a * m.c + t.c * m.d,
            t.b * m.c + t.d * m.d,
            t.a * m.e + t.c * m.f + t.e,
            t.b * m.e + t.d * m.f + t.f,
        );
    }
    Ok(m)
}

fn apply(t: &svgtypes::Transform, x: f64, y: f64) -> DVec2 {
    DVec2::new(t.a * x + t.c * y + t.e, t.b * x + t.d * y + t.f)
}

/// Parses SVG text (see the module doc); `path` is only used in error messages.
///
/// # Errors
/// [`CurveError::Parse`] (with line:column), [`CurveError::InvalidFile`] for an invalid shape.
pub fn parse(text: &str, path: &Path) -> Result<Shape, CurveError> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| parse_err(path, format!("not valid XML: {e}")))?;
    let mut polygons: Vec<Vec<DVec2>> = Vec::new();
    for node in doc.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        if name != "polygon" && name != "polyline" && name != "path" {
            continue;
        }
        let pos = doc.text_pos_at(node.range().start);
        let at = |m: String| parse_err(path, format!("{}:{}: <{name}>: {m}", pos.row, pos.col));
        let t = transform_of(node).map_err(at)?;
        if name == "path" {
            let Some(d) = node.attribute("d") else {
                continue;
            };
            let mut cur: Vec<DVec2> = Vec::new();
            for seg in svgtypes::SimplifyingPathParser::from(d) {
                let seg = seg.map_err(|e| at(format!("bad path data: {e}")))?;
                match seg {
                    svgtypes::SimplePathSegment::MoveTo { x, y } => {
                        if !cur.is_empty() {
                            polygons.push(std::mem::take(&mut cur));
                        }
                        cur.push(apply(&t, x, y));
                    }
                    svgtypes::SimplePathSegment::LineTo { x, y } => cur.push(apply(&t, x, y)),
                    svgtypes::SimplePathSegment::ClosePath => {
                        if !cur.is_empty() {
                            polygons.push(std::mem::take(&mut cur));
                        }
                    }
                    _ => {
                        return Err(at(
                            "curved path segments are not supported (only M, L, H, V, Z)".into(),
                        ))
                    }
                }
            }
            if !cur.is_empty() {
                polygons.push(cur);
            }
        } else {
            let Some(points) = node.attribute("points") else {
                return Err(at("no `points` attribute".into()));
            };
            let pts: Vec<DVec2> = svgtypes::PointsParser::from(points)
                .map(|(x, y)| apply(&t, x, y))
                .collect();
            polygons.push(pts);
        }
    }
    if polygons.is_empty() {
        return Err(parse_err(
            path,
            "no polygon, polyline or path element found",
        ));
    }
    shape_from_file(path, polygons)
}

/// Reads an SVG file.
///
/// # Errors
/// As [`parse`], and [`CurveError::Io`].
pub fn read(path: &Path) -> Result<Shape, CurveError> {
    let bytes = read_bytes(path)?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| parse_err(path, format!("not UTF-8 text (byte {})", e.valid_up_to())))?;
    parse(text, path)
}

fn path_data(s: &Shape) -> String {
    let mut d = String::new();
    for p in &s.polygons {
        for (k, v) in p.iter().enumerate() {
            let _ = write!(d, "{}{} {} ", if k == 0 { "M" } else { "L" }, v.x, v.y);
        }
        d.push_str("Z ");
    }
    d.trim_end().to_string()
}

/// The SVG document: `input` dashed grey (if given), `result` solid black.
pub fn to_string(input: Option<&Shape>, result: &Shape) -> String {
    let (mut lo, mut hi) = result.bounding_box();
    if let Some(i) = input {
        let (a, b) = i.bounding_box();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    let ext = (hi - lo).max_element().max(1e-12);
    let m = 0.05 * ext;
    let (x0, y0, w, h) = (
        lo.x - m,
        lo.y - m,
        hi.x - lo.x + 2.0 * m,
        hi.y - lo.y + 2.0 * m,
    );
    let sw = 0.004 * ext;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="{x0} {y0} {w} {h}" width="800" height="{}">"#,
        (800.0 * h / w).round().max(1.0)
    );
    let _ = writeln!(
        s,
        r#"  <rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="white"/>"#
    );
    if let Some(i) = input {
        let _ = writeln!(
            s,
            r##"  <path d="{}" fill="none" stroke="#888888" stroke-width="{sw}" stroke-dasharray="{} {}"/>"##,
            path_data(i),
            3.0 * sw,
            2.0 * sw
        );
    }
    let _ = writeln!(
        s,
        r##"  <path d="{}" fill="none" stroke="#000000" stroke-width="{sw}" fill-rule="evenodd"/>"##,
        path_data(result)
    );
    s.push_str("</svg>\n");
    s
}
