//! Object File Format (OFF, ascii).
//!
//! ```text
//! OFF                 # also COFF, NOFF, CNOFF, STOFF …; the counts may follow on this line
//! nv nf ne            # ne (edges) is ignored
//! x y z [extra …]     # nv lines; colours, normals or texture coordinates after x y z ignored
//! k i0 … i(k−1) [rgb] # nf lines; 0-based indices, polygons fan-triangulated, colours ignored
//! ```
//! `#` starts a comment to the end of the line; blank lines are skipped. The 4D (`4OFF`),
//! n-dimensional (`nOFF`) and binary variants are not supported and say so. Data after the
//! announced faces is an error (the counts disagree with the file).

use super::error::{Ctx, IoError, Location};
use super::input::{parse_f64, parse_u64, tokens, Input};
use super::{bounded_capacity, push_coords, push_fan, push_uint, Encoding, Parsed};
use crate::Mesh;
use glam::DVec3;
use std::io::{Read, Write};

/// The next line with content (comment removed), or `None` at the end.
fn next_content<'a, R: Read>(
    input: &'a mut Input<R>,
    ctx: &Ctx,
) -> Result<Option<(u64, &'a [u8])>, IoError> {
    loop {
        let Some((ln, lo, hi)) = input
            .next_line_range()
            .map_err(|e| ctx.io("cannot read", e))?
        else {
            return Ok(None);
        };
        let line = input.slice(lo, hi);
        let end = memchr::memchr(b'#', line).unwrap_or(line.len());
        if tokens(&line[..end]).next().is_some() {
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
    let (ln, line) = next_content(input, ctx)?
        .ok_or_else(|| ctx.syntax(Location::Line(1), "no OFF header".to_string()))?;
    let at = Location::Line(ln);
    let mut t = tokens(line);
    let first = t.next().unwrap_or_default();
    let Some(pos) = memchr::memmem::find(first, b"OFF") else {
        return Err(ctx.syntax(at, "the file does not start with an OFF header"));
    };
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
        let (ln, line) = next_content(input, ctx)?
            .ok_or_else(|| ctx.truncated(Location::Line(ln + 1), "the OFF counts line"))?;
        counts_at = Location::Line(ln);
        header.extend(tokens(line).map(<[u8]>::to_vec));
    }
    let mut h = header.iter().map(Vec::as_slice);
    let nv = count(ctx, counts_at, h.next(), "vertex count")?;
    let nf = count(ctx, counts_at, h.next(), "face count")?;

    let mut positions = Vec::with_capacity(bounded_capacity(nv, size, 6));
    let mut faces = Vec::with_capacity(bounded_capacity(nf, size, 8));
    let promise = format!("the header announces {nv} vertices and {nf} faces");
    for i in 0..nv {
        let Some((ln, line)) = next_content(input, ctx)? else {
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
        positions.push(DVec3::from_array(p));
    }
    let mut poly: Vec<u32> = Vec::new();
    let mut polygons = 0;
    for i in 0..nf {
        let Some((ln, line)) = next_content(input, ctx)? else {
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
        polygons += usize::from(push_fan(&mut faces, &poly));
    }
    if let Some((ln, _)) = next_content(input, ctx)? {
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
    })
}

pub(super) fn write(w: &mut dyn Write, mesh: &Mesh) -> std::io::Result<()> {
    let mut buf = ryu::Buffer::new();
    let mut line: Vec<u8> = Vec::with_capacity(96);
    writeln!(w, "OFF\n{} {} 0", mesh.num_vertices(), mesh.num_faces())?;
    for p in mesh.positions() {
        line.clear();
        push_coords(&mut line, &mut buf, *p);
        line.push(b'\n');
        w.write_all(&line)?;
    }
    for f in mesh.faces() {
        line.clear();
        line.push(b'3');
        for &v in f {
            line.push(b' ');
            push_uint(&mut line, u64::from(v));
        }
        line.push(b'\n');
        w.write_all(&line)?;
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
