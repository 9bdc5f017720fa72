//! Stereolithography (STL), ascii and binary.
//!
//! STL lists every triangle with its own three corners, so the reader welds corners that are
//! exactly coincident (same coordinates bit for bit, `-0.0` equal to `0.0`) into one vertex.
//! Vertices are numbered in order of first appearance; a hash map is used for look-up only, so
//! the result does not depend on its iteration order. `welded_vertices` counts the corners that
//! reused an earlier vertex (`3 × triangles − vertices` for a triangle-only file).
//!
//! Binary or ascii: a file whose size is exactly `84 + 50 × count` (the count at byte 80) is
//! binary; otherwise a file starting with `solid` whose first bytes are text is ascii; anything
//! else is binary and its size must match. Binary coordinates are `f32` (little-endian); facet
//! normals are recomputed on write. Ascii facets with more than three vertices are
//! fan-triangulated.
//!
//! # What is kept ([`StlAttributes`])
//! When some triangle of a binary file has non-zero attribute bytes (often a colour), the 16-bit
//! attribute of every triangle and the 80-byte header (which may say how to read them) are kept
//! and written back into a binary STL, triangle by triangle.
//!
//! The writer does not store unreferenced vertices, and reading a written file gives vertices in
//! first-appearance order, which may differ from the mesh's own order. Binary STL rounds
//! coordinates to `f32`; ascii STL is written with exact `f64` decimals.

use super::error::{Ctx, IoError, Location};
use super::input::{parse_f64, tokens, Input};
use super::{bounded_capacity, push_coords, push_fan, Encoding, Parsed, UTF8_BOM};
use crate::mesh::Attributes;
use crate::Mesh;
use glam::DVec3;
use std::collections::HashMap;

/// What a binary STL file carried beside the triangles: its header and per-triangle attributes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StlAttributes {
    pub(crate) header: Vec<u8>,
    pub(crate) attributes: Vec<u16>,
}

impl StlAttributes {
    /// The 16-bit attribute of every triangle, in file order.
    pub fn triangle_attributes(&self) -> &[u16] {
        &self.attributes
    }

    /// The 80-byte header.
    pub fn header(&self) -> &[u8] {
        &self.header
    }

    /// What this data holds, as phrases for messages.
    pub fn describe(&self) -> Vec<String> {
        vec!["the 16-bit attribute of each STL triangle".to_string()]
    }
}
use std::io::{Read, Write};

/// Welds exactly coincident points, numbering them in order of first appearance.
struct Welder {
    positions: Vec<DVec3>,
    lookup: HashMap<[u64; 3], u32>,
    corners: usize,
}

impl Welder {
    fn with_capacity(n: usize) -> Self {
        Welder {
            positions: Vec::with_capacity(n),
            lookup: HashMap::with_capacity(n),
            corners: 0,
        }
    }

    fn add(&mut self, ctx: &Ctx, at: Location, p: [f64; 3]) -> Result<u32, IoError> {
        for c in p {
            if !c.is_finite() {
                return Err(ctx.non_finite(at, self.positions.len(), c));
            }
        }
        self.corners += 1;
        // `+ 0.0` turns -0.0 into +0.0, so both weld together.
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.positions.len();
        let id = *self.lookup.entry(key).or_insert(next as u32);
        if id as usize == next {
            if next >= u32::MAX as usize {
                return Err(IoError::TooManyVertices {
                    file: ctx.file.clone(),
                    count: next as u64 + 1,
                });
            }
            self.positions.push(DVec3::from_array(p));
        }
        Ok(id)
    }

    fn finish(self, faces: Vec<[u32; 3]>, encoding: Encoding, polygons: usize) -> Parsed {
        let welded = self.corners - self.positions.len();
        Parsed {
            positions: self.positions,
            faces,
            encoding,
            polygons_triangulated: polygons,
            welded_vertices: welded,
            attributes: None,
        }
    }
}

fn looks_like_text(b: &[u8]) -> bool {
    b.iter()
        .all(|&c| c.is_ascii_graphic() || c.is_ascii_whitespace())
}

pub(super) fn read<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    size: Option<u64>,
) -> Result<Parsed, IoError> {
    let io = |e| ctx.io("cannot read", e);
    let head = input.peek(512).map_err(io)?;
    let binary_size_matches = head.len() >= 84 && {
        let n = u32::from_le_bytes([head[80], head[81], head[82], head[83]]);
        size == Some(84 + 50 * u64::from(n))
    };
    // an ascii file may start with a UTF-8 byte order mark; a binary one whose size matches
    // keeps whatever its header holds
    if !binary_size_matches && head.starts_with(UTF8_BOM) {
        input.take(UTF8_BOM.len()).map_err(io)?;
        return read(input, ctx, size.map(|s| s - UTF8_BOM.len() as u64));
    }
    let trimmed = head
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .map_or(&head[..0], |i| &head[i..]);
    let ascii = !binary_size_matches
        && trimmed.len() >= 5
        && trimmed[..5].eq_ignore_ascii_case(b"solid")
        && looks_like_text(head);
    if ascii {
        read_ascii(input, ctx)
    } else {
        read_binary(input, ctx, size)
    }
}

fn read_binary<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    size: Option<u64>,
) -> Result<Parsed, IoError> {
    let io = |e| ctx.io("cannot read", e);
    let Some(head) = input.take(84).map_err(io)? else {
        let (len, _) = input.drain().map_err(io)?;
        return Err(ctx.truncated(
            Location::Byte(len),
            "the 84-byte header of a binary STL file",
        ));
    };
    let n = u32::from_le_bytes([head[80], head[81], head[82], head[83]]);
    let mut welder = Welder::with_capacity(bounded_capacity(u64::from(n) / 2 + 3, size, 25));
    let mut faces = Vec::with_capacity(bounded_capacity(u64::from(n), size, 50));
    let header = head[..80].to_vec();
    let mut attributes: Vec<u16> = Vec::new();
    for i in 0..n {
        let at = input.offset();
        let rec = input.take(50).map_err(io)?.ok_or_else(|| {
            ctx.truncated(
                Location::Byte(at),
                format!("triangle {} of {n} announced at byte 80", i + 1),
            )
        })?;
        let mut corners = [[0.0f64; 3]; 3];
        for (k, corner) in corners.iter_mut().enumerate() {
            for (j, c) in corner.iter_mut().enumerate() {
                let o = 12 + 12 * k + 4 * j;
                *c = f64::from(f32::from_le_bytes([
                    rec[o],
                    rec[o + 1],
                    rec[o + 2],
                    rec[o + 3],
                ]));
            }
        }
        let mut f = [0u32; 3];
        for k in 0..3 {
            let corner_at = Location::Byte(at + 12 + 12 * k as u64);
            f[k] = welder.add(ctx, corner_at, corners[k])?;
        }
        let attr = u16::from_le_bytes([rec[48], rec[49]]);
        if attr != 0 && attributes.is_empty() {
            attributes = vec![0; i as usize];
            attributes.push(attr);
        } else if !attributes.is_empty() {
            attributes.push(attr);
        }
        faces.push(f);
    }
    let at = input.offset();
    let (extra, _) = input.drain().map_err(io)?;
    if extra > 0 {
        return Err(ctx.mismatch(
            Location::Byte(at),
            format!("{extra} bytes after the {n} triangles announced at byte 80"),
        ));
    }
    let mut parsed = welder.finish(faces, Encoding::BinaryLittleEndian, 0);
    if !attributes.is_empty() {
        parsed.attributes = Some(Attributes::Stl(StlAttributes { header, attributes }));
    }
    Ok(parsed)
}

fn read_ascii<R: Read>(input: &mut Input<R>, ctx: &Ctx) -> Result<Parsed, IoError> {
    let mut welder = Welder::with_capacity(1024);
    let mut faces = Vec::new();
    let mut poly: Vec<u32> = Vec::new();
    let mut polygons = 0;
    #[derive(PartialEq, Clone, Copy)]
    enum State {
        Outside,
        InSolid,
        InFacet,
        InLoop,
        AfterLoop,
    }
    let mut state = State::Outside;
    let mut facet_line = 0;
    let mut seen_solid = false;
    while let Some((ln, line)) = input.next_line().map_err(|e| ctx.io("cannot read", e))? {
        let at = Location::Line(ln);
        let mut t = tokens(line);
        let Some(key) = t.next() else { continue };
        let expect = |want: &str| {
            ctx.syntax(
                at,
                format!("expected {want}, found '{}'", super::error::quote(key)),
            )
        };
        match (state, key) {
            (State::Outside, b"solid") => {
                state = State::InSolid;
                seen_solid = true;
            }
            (State::Outside, _) => return Err(expect("'solid'")),
            (State::InSolid, b"facet") => {
                state = State::InFacet;
                facet_line = ln;
            }
            (State::InSolid, b"endsolid") => state = State::Outside,
            (State::InSolid, _) => return Err(expect("'facet' or 'endsolid'")),
            (State::InFacet, b"outer") => {
                state = State::InLoop;
                poly.clear();
            }
            (State::InFacet, _) => return Err(expect("'outer loop'")),
            (State::InLoop, b"vertex") => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    let tok = t
                        .next()
                        .ok_or_else(|| ctx.syntax(at, "a 'vertex' line needs 3 coordinates"))?;
                    *c = parse_f64(tok).ok_or_else(|| ctx.number(at, tok, "a coordinate"))?;
                }
                poly.push(welder.add(ctx, at, p)?);
            }
            (State::InLoop, b"endloop") => {
                if poly.len() < 3 {
                    return Err(ctx.too_small(at, poly.len()));
                }
                polygons += usize::from(push_fan(&mut faces, &poly));
                state = State::AfterLoop;
            }
            (State::InLoop, _) => return Err(expect("'vertex' or 'endloop'")),
            (State::AfterLoop, b"endfacet") => state = State::InSolid,
            (State::AfterLoop, _) => return Err(expect("'endfacet'")),
        }
    }
    let end = Location::Line(input.line() + 1);
    match state {
        State::Outside if seen_solid => {}
        State::Outside => return Err(ctx.syntax(end, "no 'solid' in the file")),
        State::InSolid => return Err(ctx.truncated(end, "the solid (no 'endsolid' line)")),
        _ => return Err(ctx.truncated(end, format!("the facet starting at line {facet_line}"))),
    }
    Ok(welder.finish(faces, Encoding::Ascii, polygons))
}

pub(super) fn write(w: &mut dyn Write, mesh: &Mesh, encoding: Encoding) -> std::io::Result<()> {
    // Face normals of the faces as read, without overflow for any finite coordinates.
    let faces = mesh.faces_as_read();
    let unit = mesh.pow2_normalised().0;
    let normals: Vec<DVec3> = faces
        .iter()
        .map(|&[a, b, c]| {
            let p = unit.positions();
            let (a, b, c) = (p[a as usize], p[b as usize], p[c as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect();
    let stl = match mesh.attributes() {
        Some(Attributes::Stl(a)) if a.attributes.len() == faces.len() => Some(a),
        _ => None,
    };
    match encoding {
        Encoding::Ascii => {
            let mut buf = ryu::Buffer::new();
            let mut line: Vec<u8> = Vec::with_capacity(1 << 16);
            line.extend_from_slice(b"solid crease\n");
            for (f, n) in faces.iter().zip(&normals) {
                line.extend_from_slice(b"  facet normal ");
                push_coords(&mut line, &mut buf, *n);
                line.extend_from_slice(b"\n    outer loop\n");
                for &v in f {
                    line.extend_from_slice(b"      vertex ");
                    push_coords(&mut line, &mut buf, mesh.positions()[v as usize]);
                    line.push(b'\n');
                }
                line.extend_from_slice(b"    endloop\n  endfacet\n");
                if line.len() >= 1 << 16 {
                    w.write_all(&line)?;
                    line.clear();
                }
            }
            line.extend_from_slice(b"endsolid crease\n");
            w.write_all(&line)
        }
        Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian => {
            let mut head = [b' '; 80];
            let text = b"binary STL written by crease";
            head[..text.len()].copy_from_slice(text);
            if let Some(a) = stl {
                head.copy_from_slice(&a.header[..80]);
            }
            w.write_all(&head)?;
            let n = u32::try_from(mesh.num_faces()).map_err(|_| {
                std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "too many triangles for STL",
                )
            })?;
            if mesh
                .positions()
                .iter()
                .any(|p| p.to_array().iter().any(|&c| !(c as f32).is_finite()))
            {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "a coordinate is beyond the range of binary STL's 32-bit floats \
                     (an ascii STL, PLY, OBJ or OFF holds it)",
                ));
            }
            w.write_all(&n.to_le_bytes())?;
            let mut buf: Vec<u8> = Vec::with_capacity((1 << 16) + 64);
            for (i, (f, nrm)) in faces.iter().zip(&normals).enumerate() {
                let pts = [*nrm]
                    .into_iter()
                    .chain(f.iter().map(|&v| mesh.positions()[v as usize]));
                for p in pts {
                    for c in p.to_array() {
                        buf.extend_from_slice(&(c as f32).to_le_bytes());
                    }
                }
                let attr = stl.map_or(0, |a| a.attributes[i]);
                buf.extend_from_slice(&attr.to_le_bytes());
                if buf.len() >= 1 << 16 {
                    w.write_all(&buf)?;
                    buf.clear();
                }
            }
            w.write_all(&buf)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{read_mesh_from_bytes, Format};
    use super::*;

    #[test]
    fn ascii_welds_in_first_appearance_order() {
        let s = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                 vertex 1 1 0\nendloop\nendfacet\n facet normal 0 0 1\n  outer loop\n\
                 vertex 1 1 0\n vertex 0 1 0\n vertex -0 0 0\n endloop\n endfacet\nendsolid t\n";
        let m = read_mesh_from_bytes(s.as_bytes(), Format::Stl, "t.stl").unwrap();
        assert_eq!(m.mesh.num_vertices(), 4);
        assert_eq!(m.mesh.faces(), &[[0, 1, 2], [2, 3, 0]]);
        assert_eq!(m.report.welded_vertices, 2);
        assert_eq!(m.report.encoding, Encoding::Ascii);
    }

    #[test]
    fn ascii_errors() {
        let e = read_mesh_from_bytes(
            b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
            Format::Stl,
            "t.stl",
        )
        .unwrap_err();
        assert!(matches!(e, IoError::Truncated { .. }), "{e}");
        assert!(
            e.to_string().contains("line 5") && e.to_string().contains("line 2"),
            "{e}"
        );
        let e = read_mesh_from_bytes(
            b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nendloop\n",
            Format::Stl,
            "t.stl",
        )
        .unwrap_err();
        assert!(matches!(e, IoError::FaceTooSmall { count: 2, .. }), "{e}");
        assert!(e.to_string().contains("line 6"), "{e}");
    }

    #[test]
    fn binary_header_starting_with_solid_is_binary() {
        let mut b = vec![b' '; 80];
        b[..5].copy_from_slice(b"solid");
        b.extend_from_slice(&1u32.to_le_bytes());
        b.extend_from_slice(&[0u8; 12]);
        for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
        let m = read_mesh_from_bytes(&b, Format::Stl, "t.stl").unwrap();
        assert_eq!(m.mesh.num_vertices(), 3);
        assert_eq!(m.report.encoding, Encoding::BinaryLittleEndian);
    }
}
