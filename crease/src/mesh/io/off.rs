//! Object File Format (OFF, ascii).
//!
//! ```text
//! OFF                 # also COFF, NOFF, CNOFF, STOFF …; the counts may follow on this line
//! nv nf ne            # ne (edges) is ignored
//! x y z [extra …]     # nv lines; colours, normals or texture coordinates after x y z ignored
//! k i0 … i(k−1) [rgb] # nf lines; 0-based indices, polygons fan-triangulated, colours ignored
//! ```
//! `#` starts a comment to the end of the line (kept, see below); blank lines are skipped. The 4D (`4OFF`),
//! n-dimensional (`nOFF`) and binary variants are not supported and say so. Data after the
//! announced faces is an error (the counts disagree with the file).
//!
//! # What is kept ([`OffAttributes`])
//! The header keyword (`COFF`, `NOFF` …), the values after `x y z` on every vertex line (colours,
//! normals, texture coordinates) and after the indices on every face line (colours), verbatim, and
//! the polygons: the writer writes the same keyword, the same polygons (not their triangles) and
//! the same extra values with the new coordinates. Vertex normals of an `N…OFF` file (the three
//! values after `x y z`) are recomputed from the new geometry. The `#` comments are kept too, each
//! with its place: a comment line is written again before the line (header keyword, counts,
//! vertex or face) it came before, and a comment that ends a line of data ends the same line again;
//! the comments after the last face end the file. (The writer puts the counts on a line of their
//! own: comments between a keyword line that carried the counts and the first vertex come after
//! that counts line.) A file with the plain `OFF` keyword, no extra values, only triangles and no
//! comments carries no attributes.

use super::error::{Ctx, IoError, Location};
use super::input::{parse_f64, parse_u64, tokens, Input};
use super::{bounded_capacity, push_coords, push_fan, push_uint, Converted, Encoding, Parsed};
use crate::mesh::{Attributes, Carried};
use crate::Mesh;
use glam::DVec3;
use std::io::{Read, Write};

/// What an OFF file carried beside positions and triangles (see the module docs of
/// `mesh/io/off.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct OffAttributes {
    pub(crate) keyword: Vec<u8>,
    /// Per-vertex end offsets into `vertex_tails` (empty when no vertex line had extra values).
    pub(crate) vertex_tail_ends: Vec<u32>,
    pub(crate) vertex_tails: Vec<u8>,
    /// Per-polygon end offsets into `face_tails` (empty when no face line had extra values).
    pub(crate) face_tail_ends: Vec<u32>,
    pub(crate) face_tails: Vec<u8>,
    /// Vertex count of every polygon (empty when all are triangles).
    pub(crate) polygon_sizes: Vec<u32>,
    /// The `#` comments, in file order.
    pub(crate) comments: Vec<OffComment>,
}

/// A `#` comment of an OFF file and its place among the lines of data.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OffComment {
    /// The line of data it comes before (a line of its own) or ends (`trailing`): 0 is the
    /// header keyword, 1 the counts, `2 + i` vertex `i`, `2 + nv + j` face `j`, `2 + nv + nf`
    /// the end of the file.
    slot: u64,
    /// Whether it ends a line of data rather than standing on a line of its own.
    trailing: bool,
    /// The comment from its `#`, trailing white space removed.
    text: Vec<u8>,
}

fn tail<'a>(ends: &[u32], text: &'a [u8], i: usize) -> &'a [u8] {
    if ends.is_empty() {
        return &[];
    }
    let lo = if i == 0 { 0 } else { ends[i - 1] as usize };
    &text[lo..ends[i] as usize]
}

fn push_tail(ends: &mut Vec<u32>, text: &mut Vec<u8>, i: usize, t: &[u8]) {
    if ends.is_empty() {
        if t.is_empty() {
            return;
        }
        *ends = vec![0; i];
    }
    text.extend_from_slice(t);
    ends.push(text.len() as u32);
}

impl OffAttributes {
    /// The header keyword (`OFF`, `COFF`, `NOFF` …).
    pub fn keyword(&self) -> &[u8] {
        &self.keyword
    }

    /// The values after `x y z` on vertex line `v`, verbatim (empty if none).
    pub fn vertex_tail(&self, v: usize) -> &[u8] {
        tail(&self.vertex_tail_ends, &self.vertex_tails, v)
    }

    /// The values after the indices on face line `f` (a polygon), verbatim (empty if none).
    pub fn face_tail(&self, f: usize) -> &[u8] {
        tail(&self.face_tail_ends, &self.face_tails, f)
    }

    /// The `#` comments of the file, in file order, each from its `#` (trailing white space
    /// removed).
    pub fn comments(&self) -> Vec<String> {
        self.comments
            .iter()
            .map(|c| String::from_utf8_lossy(&c.text).into_owned())
            .collect()
    }

    /// Whether the vertex lines start with a normal (`N` in the keyword).
    fn has_normals(&self) -> bool {
        let k = &self.keyword[..self.keyword.len().saturating_sub(3)];
        k.contains(&b'N')
    }

    /// Vertex colours, if the keyword has `C` and every vertex line has 3 or 4 colour values
    /// (after the normal for `CN…`); integers are read as 0–255.
    pub fn vertex_colours(&self, num_vertices: usize) -> Option<Vec<[f32; 4]>> {
        let k = &self.keyword[..self.keyword.len().saturating_sub(3)];
        if !k.contains(&b'C') || self.vertex_tail_ends.is_empty() {
            return None;
        }
        let skip = if self.has_normals() { 3 } else { 0 };
        let st = if k.starts_with(b"ST") { 2 } else { 0 };
        (0..num_vertices)
            .map(|v| {
                let toks: Vec<&[u8]> = tokens(self.vertex_tail(v)).skip(skip).collect();
                colour(toks[..toks.len().saturating_sub(st)].iter().copied())
            })
            .collect()
    }

    /// Texture coordinates, if the keyword starts with `ST`: the last two values of every
    /// vertex line.
    pub fn vertex_texcoords(&self, num_vertices: usize) -> Option<Vec<[f64; 2]>> {
        if !self.keyword.starts_with(b"ST") || self.vertex_tail_ends.is_empty() {
            return None;
        }
        (0..num_vertices)
            .map(|v| {
                let toks: Vec<&[u8]> = tokens(self.vertex_tail(v)).collect();
                let [.., s, t] = toks[..] else { return None };
                Some([parse_f64(s)?, parse_f64(t)?])
            })
            .collect()
    }

    /// What this data holds, as phrases for messages.
    pub fn describe(&self, num_vertices: usize) -> Vec<String> {
        self.describe_except(num_vertices, Carried::NOTHING)
    }

    /// [`OffAttributes::describe`] without what `carried` says another format takes over.
    pub(crate) fn describe_except(&self, num_vertices: usize, carried: Carried) -> Vec<String> {
        let mut d = Vec::new();
        if !self.vertex_tail_ends.is_empty() {
            let k = &self.keyword[..self.keyword.len().saturating_sub(3)];
            let colours = k.contains(&b'C') && self.vertex_colours(num_vertices).is_some();
            let normals = self.has_normals();
            if normals && !carried.normals {
                d.push("vertex normals".to_string());
            }
            if colours && !carried.colours {
                d.push("vertex colours".to_string());
            }
            if k.starts_with(b"ST") && !carried.texcoords {
                d.push("texture coordinates (ST)".to_string());
            }
            if !colours && !normals && !k.starts_with(b"ST") {
                d.push("extra values on vertex lines".to_string());
            }
        }
        if !self.face_tail_ends.is_empty() {
            d.push("face colours".to_string());
        }
        if !self.polygon_sizes.is_empty() {
            d.push(format!(
                "{} polygons (kept as polygons)",
                self.polygon_sizes.iter().filter(|&&k| k > 3).count()
            ));
        }
        if !self.comments.is_empty() {
            d.push(super::plural(self.comments.len(), "comment", "comments"));
        }
        d
    }
}

/// A colour from 3 or 4 values: all integers → 0–255, else floats 0–1.
pub(crate) fn colour<'a>(vals: impl Iterator<Item = &'a [u8]>) -> Option<[f32; 4]> {
    let toks: Vec<&[u8]> = vals.collect();
    if toks.len() != 3 && toks.len() != 4 {
        return None;
    }
    let ints = toks.iter().all(|t| t.iter().all(u8::is_ascii_digit));
    let mut c = [1.0f32; 4];
    for (slot, t) in c.iter_mut().zip(&toks) {
        let x = parse_f64(t)? as f32;
        *slot = if ints { x / 255.0 } else { x };
    }
    Some(c)
}

/// The next line with content (comment removed), or `None` at the end. The comments met on the
/// way, and the one ending that line, are pushed onto `comments` at `slot` (the line of data
/// asked for, see [`OffComment::slot`]).
fn next_content<'a, R: Read>(
    input: &'a mut Input<R>,
    ctx: &Ctx,
    comments: &mut Vec<OffComment>,
    slot: u64,
) -> Result<Option<(u64, &'a [u8])>, IoError> {
    loop {
        let Some((ln, lo, hi)) = input
            .next_line_range()
            .map_err(|e| ctx.io("cannot read", e))?
        else {
            return Ok(None);
        };
        let line = input.slice(lo, hi);
        let hash = memchr::memchr(b'#', line);
        let end = hash.unwrap_or(line.len());
        let content = tokens(&line[..end]).next().is_some();
        if let Some(h) = hash {
            let text = &line[h..];
            let keep = text
                .iter()
                .rposition(|&b| !matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c))
                .map_or(0, |i| i + 1);
            comments.push(OffComment {
                slot,
                trailing: content,
                text: text[..keep].to_vec(),
            });
        }
        if content {
            return Ok(Some((ln, &input.slice(lo, hi)[..end])));
        }
    }
}

fn count(ctx: &Ctx, at: Location, tok: Option<&[u8]>, what: &'static str) -> Result<u64, IoError> {
    let tok = tok.ok_or_else(|| ctx.syntax(at, format!("the header lacks the {what}")))?;
    parse_u64(tok).ok_or_else(|| ctx.number(at, tok, what))
}

pub(super) fn read<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    size: Option<u64>,
) -> Result<Parsed, IoError> {
    // Header keyword, possibly glued to or followed by the counts.
    let mut comments = Vec::new();
    let (ln, line) = next_content(input, ctx, &mut comments, 0)?
        .ok_or_else(|| ctx.syntax(Location::Line(1), "no OFF header".to_string()))?;
    let at = Location::Line(ln);
    let mut t = tokens(line);
    let first = t.next().unwrap_or_default();
    let Some(pos) = memchr::memmem::find(first, b"OFF") else {
        return Err(ctx.syntax(at, "the file does not start with an OFF header"));
    };
    let keyword = first[..pos + 3].to_vec();
    let prefix = &first[..pos];
    if prefix.contains(&b'4') || prefix.contains(&b'n') {
        return Err(ctx.syntax(at, "4D and n-dimensional OFF files are not supported"));
    }
    let glued = &first[pos + 3..];
    let mut header: Vec<Vec<u8>> = Vec::new();
    if !glued.is_empty() {
        header.push(glued.to_vec());
    }
    header.extend(t.map(<[u8]>::to_vec));
    if header
        .first()
        .is_some_and(|h| h.eq_ignore_ascii_case(b"binary"))
    {
        return Err(ctx.syntax(at, "binary OFF files are not supported"));
    }
    let mut counts_at = at;
    if header.is_empty() {
        let (ln, line) = next_content(input, ctx, &mut comments, 1)?
            .ok_or_else(|| ctx.truncated(Location::Line(ln + 1), "the OFF counts line"))?;
        counts_at = Location::Line(ln);
        header.extend(tokens(line).map(<[u8]>::to_vec));
    }
    let mut h = header.iter().map(Vec::as_slice);
    let nv = count(ctx, counts_at, h.next(), "vertex count")?;
    let nf = count(ctx, counts_at, h.next(), "face count")?;

    let mut attrs = OffAttributes {
        keyword,
        vertex_tail_ends: Vec::new(),
        vertex_tails: Vec::new(),
        face_tail_ends: Vec::new(),
        face_tails: Vec::new(),
        polygon_sizes: Vec::new(),
        comments,
    };
    let mut positions = Vec::with_capacity(bounded_capacity(nv, size, 6));
    let mut faces = Vec::with_capacity(bounded_capacity(nf, size, 8));
    let promise = format!("the header announces {nv} vertices and {nf} faces");
    for i in 0..nv {
        let Some((ln, line)) = next_content(input, ctx, &mut attrs.comments, 2 + i)? else {
            let at = Location::Line(input.line() + 1);
            return Err(ctx.truncated(at, format!("vertex {} ({promise})", i + 1)));
        };
        let at = Location::Line(ln);
        let mut t = tokens(line);
        let mut p = [0.0; 3];
        for c in &mut p {
            let tok = t
                .next()
                .ok_or_else(|| ctx.syntax(at, "a vertex line needs 3 coordinates"))?;
            *c = parse_f64(tok).ok_or_else(|| ctx.number(at, tok, "a coordinate"))?;
            if !c.is_finite() {
                return Err(ctx.non_finite(at, positions.len(), *c));
            }
        }
        push_tail(
            &mut attrs.vertex_tail_ends,
            &mut attrs.vertex_tails,
            positions.len(),
            t.rest(),
        );
        positions.push(DVec3::from_array(p));
    }
    let mut poly: Vec<u32> = Vec::new();
    let mut polygons = 0;
    for i in 0..nf {
        let slot = 2 + nv + i;
        let Some((ln, line)) = next_content(input, ctx, &mut attrs.comments, slot)? else {
            let at = Location::Line(input.line() + 1);
            return Err(ctx.truncated(at, format!("face {} ({promise})", i + 1)));
        };
        let at = Location::Line(ln);
        let mut t = tokens(line);
        let k_tok = t.next().unwrap_or_default();
        let k = parse_u64(k_tok).ok_or_else(|| ctx.number(at, k_tok, "a face's vertex count"))?;
        if k < 3 {
            return Err(ctx.too_small(at, k as usize));
        }
        poly.clear();
        for j in 0..k {
            let tok = t.next().ok_or_else(|| {
                ctx.mismatch(at, format!("the face announces {k} vertices but lists {j}"))
            })?;
            let idx = parse_u64(tok).ok_or_else(|| ctx.number(at, tok, "a vertex index"))?;
            if idx >= nv {
                return Err(ctx.out_of_range(
                    at,
                    i64::try_from(idx).unwrap_or(i64::MAX),
                    format!("the file has {nv} vertices, numbered from 0"),
                ));
            }
            poly.push(idx as u32);
        }
        push_tail(
            &mut attrs.face_tail_ends,
            &mut attrs.face_tails,
            i as usize,
            t.rest(),
        );
        if k > 3 && attrs.polygon_sizes.is_empty() {
            attrs.polygon_sizes = vec![3; i as usize];
            attrs.polygon_sizes.push(k as u32);
        } else if !attrs.polygon_sizes.is_empty() {
            attrs.polygon_sizes.push(k as u32);
        }
        polygons += usize::from(push_fan(&mut faces, &poly));
    }
    let end = 2 + nv + nf;
    if let Some((ln, _)) = next_content(input, ctx, &mut attrs.comments, end)? {
        return Err(ctx.mismatch(
            Location::Line(ln),
            format!("more data after the last face ({promise})"),
        ));
    }
    Ok(Parsed {
        positions,
        faces,
        encoding: Encoding::Ascii,
        polygons_triangulated: polygons,
        welded_vertices: 0,
        attributes: {
            let plain = attrs.keyword == b"OFF"
                && attrs.vertex_tail_ends.is_empty()
                && attrs.face_tail_ends.is_empty()
                && attrs.polygon_sizes.is_empty()
                && attrs.comments.is_empty();
            (!plain).then_some(Attributes::Off(attrs))
        },
    })
}

/// The comments of an OFF file, written back at their places ([`OffComment::slot`]).
struct Comments<'a> {
    all: &'a [OffComment],
    next: usize,
}

impl Comments<'_> {
    /// Writes the comment lines that come before line of data `slot`.
    fn before(&mut self, line: &mut Vec<u8>, slot: u64) {
        while let Some(c) = self.all.get(self.next) {
            if c.slot > slot || (c.slot == slot && c.trailing) {
                break;
            }
            line.extend_from_slice(&c.text);
            line.push(b'\n');
            self.next += 1;
        }
    }

    /// Ends line of data `slot` with its comment, if it had one (before its line end).
    fn trailing(&mut self, line: &mut Vec<u8>, slot: u64) {
        if let Some(c) = self.all.get(self.next) {
            if c.slot == slot && c.trailing {
                line.push(b' ');
                line.extend_from_slice(&c.text);
                self.next += 1;
            }
        }
    }
}

/// Writes `mesh` as OFF: with its OFF attributes, the input's keyword, polygons, extra values
/// (normals recomputed) and comments; otherwise triangles, with what `other` takes over from another format:
/// `x y z [nx ny nz] [r g b a] [s t]` under the keyword `[ST][C][N]OFF`.
pub(super) fn write(w: &mut dyn Write, mesh: &Mesh, other: Converted) -> std::io::Result<()> {
    let colours = other.colours;
    let mut buf = ryu::Buffer::new();
    let mut line: Vec<u8> = Vec::with_capacity(1 << 16);
    let faces = mesh.faces_as_read();
    let a = match mesh.attributes() {
        Some(Attributes::Off(a)) => Some(a),
        _ => None,
    };
    let normals = a
        .filter(|a| a.has_normals())
        .map(|_| super::unit_vertex_normals(mesh));
    // `[ST][C][N]OFF`, the prefixes in the order the format gives them
    let converted_keyword = [
        (other.texcoords.is_some(), &b"ST"[..]),
        (colours.is_some(), b"C"),
        (other.normals.is_some(), b"N"),
        (true, b"OFF"),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .flat_map(|(_, k)| k.iter().copied())
    .collect::<Vec<u8>>();
    let keyword: &[u8] = match a {
        Some(a) => &a.keyword,
        None => &converted_keyword,
    };
    let polygons = a.map_or(0, |a| a.polygon_sizes.len());
    let nfaces = if polygons > 0 { polygons } else { faces.len() };
    let mut comments = Comments {
        all: a.map_or(&[], |a| &a.comments),
        next: 0,
    };
    comments.before(&mut line, 0);
    line.extend_from_slice(keyword);
    comments.trailing(&mut line, 0);
    line.push(b'\n');
    comments.before(&mut line, 1);
    push_uint(&mut line, mesh.num_vertices() as u64);
    line.push(b' ');
    push_uint(&mut line, nfaces as u64);
    line.extend_from_slice(b" 0");
    comments.trailing(&mut line, 1);
    line.push(b'\n');
    let nv = mesh.num_vertices() as u64;
    for (v, p) in mesh.positions().iter().enumerate() {
        comments.before(&mut line, 2 + v as u64);
        push_coords(&mut line, &mut buf, *p);
        if let Some(a) = a {
            let tail = a.vertex_tail(v);
            if let Some(n) = &normals {
                // `x y z nx ny nz [rest]`: the normal replaced, the rest kept.
                line.push(b' ');
                push_coords(&mut line, &mut buf, n[v]);
                let mut t = tokens(tail);
                t.next();
                t.next();
                t.next();
                let rest = t.rest();
                if !rest.is_empty() {
                    line.push(b' ');
                    line.extend_from_slice(rest);
                }
            } else if !tail.is_empty() {
                line.push(b' ');
                line.extend_from_slice(tail);
            }
        } else {
            if let Some(n) = other.normals.and_then(|n| n.get(v)) {
                line.push(b' ');
                push_coords(&mut line, &mut buf, *n);
            }
            if let Some(c) = colours.and_then(|c| c.get(v)) {
                for x in c {
                    line.push(b' ');
                    push_uint(&mut line, (x.clamp(0.0, 1.0) * 255.0).round() as u64);
                }
            }
            if let Some(st) = other.texcoords.and_then(|t| t.get(v)) {
                for x in st {
                    line.push(b' ');
                    line.extend_from_slice(buf.format(*x).as_bytes());
                }
            }
        }
        comments.trailing(&mut line, 2 + v as u64);
        line.push(b'\n');
        flush_if_full(w, &mut line)?;
    }
    let sizes: &[u32] = a.map_or(&[], |a| &a.polygon_sizes);
    let mut f = 0usize;
    for i in 0..nfaces {
        let k = sizes.get(i).copied().unwrap_or(3) as usize;
        let slot = 2 + nv + i as u64;
        comments.before(&mut line, slot);
        let first = faces[f.min(faces.len().saturating_sub(1))];
        push_uint(&mut line, k as u64);
        // Fan triangles (v0, vi, vi+1) give back the polygon v0 v1 … v(k−1).
        for &v in &[first[0], first[1]] {
            line.push(b' ');
            push_uint(&mut line, u64::from(v));
        }
        for t in &faces[f..(f + k - 2).min(faces.len())] {
            line.push(b' ');
            push_uint(&mut line, u64::from(t[2]));
        }
        f += k - 2;
        if let Some(a) = a {
            let tail = a.face_tail(i);
            if !tail.is_empty() {
                line.push(b' ');
                line.extend_from_slice(tail);
            }
        }
        comments.trailing(&mut line, slot);
        line.push(b'\n');
        flush_if_full(w, &mut line)?;
    }
    // the comments after the last face (and, as lines, any others not yet written)
    comments.before(&mut line, u64::MAX);
    w.write_all(&line)
}

fn flush_if_full(w: &mut dyn Write, line: &mut Vec<u8>) -> std::io::Result<()> {
    if line.len() >= 1 << 16 {
        w.write_all(line)?;
        line.clear();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{read_mesh_from_bytes, Format};
    use super::*;

    fn read_str(s: &str) -> Result<super::super::LoadedMesh, IoError> {
        read_mesh_from_bytes(s.as_bytes(), Format::Off, "t.off")
    }

    #[test]
    fn header_variants() {
        let body = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
        for head in [
            "OFF\n4 1 0\n",
            "# comment\nOFF # trailing\n\n# more\n4 1 4\n",
            "OFF 4 1 0\n",
            "COFF\n4 1 0\n",
            "OFF4 1 0\n",
            "NOFF\r\n4 1 0\r\n",
        ] {
            let m = read_str(&format!("{head}{body}")).unwrap();
            assert_eq!(m.mesh.num_vertices(), 4, "{head}");
            assert_eq!(m.mesh.faces(), &[[0, 1, 2], [0, 2, 3]], "{head}");
            assert_eq!(m.report.polygons_triangulated, 1);
        }
    }

    #[test]
    fn count_problems() {
        let e = read_str("OFF\n3 1 0\n0 0 0\n1 0 0\n").unwrap_err();
        assert!(matches!(e, IoError::Truncated { .. }), "{e}");
        assert!(e.to_string().contains("line 5"), "{e}");
        let e = read_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n").unwrap_err();
        assert!(matches!(e, IoError::CountMismatch { .. }), "{e}");
        assert!(e.to_string().contains("line 7"), "{e}");
        let e = read_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n").unwrap_err();
        assert!(matches!(e, IoError::CountMismatch { .. }), "{e}");
        let e = read_str("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").unwrap_err();
        assert!(
            matches!(e, IoError::IndexOutOfRange { index: 3, .. }),
            "{e}"
        );
        let e = read_str("OFF\nx 1 0\n").unwrap_err();
        assert!(matches!(e, IoError::MalformedNumber { .. }), "{e}");
        let e = read_str("4OFF\n1 0 0\n").unwrap_err();
        assert!(matches!(e, IoError::Syntax { .. }), "{e}");
        let e = read_str("PLY\n1 0 0\n").unwrap_err();
        assert!(matches!(e, IoError::Syntax { .. }), "{e}");
    }
}
