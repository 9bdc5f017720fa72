//! Wavefront OBJ: `v x y z [w | r g b]` positions and `f` faces.
//!
//! Positions are the `v` lines in file order. A face corner `i`, `i/t`, `i//n` or `i/t/n` uses
//! only `i`, the position index: texture and normal indices are ignored, so texture seams do
//! not split vertices. Indices are 1-based; a negative index `−k` means the `k`-th latest `v`
//! line before the face (relative indexing); 0 is invalid. Polygons are fan-triangulated.
//! Other statements (`vt`, `vn`, `g`, `o`, `s`, `usemtl`, `mtllib`, `l`, `p`, …) and `#`
//! comments are skipped.

use super::error::{Ctx, IoError, Location};
use super::input::{parse_f64, parse_i64, tokens, Input};
use super::{push_coords, push_fan, push_uint, Encoding, Parsed};
use crate::Mesh;
use glam::DVec3;
use std::io::{Read, Write};

pub(super) fn read<R: Read>(input: &mut Input<R>, ctx: &Ctx) -> Result<Parsed, IoError> {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut poly: Vec<u32> = Vec::new();
    let mut polygons = 0;
    // Largest positive index beyond the vertices read so far, with its line: OBJ allows no
    // forward references, but we accept them if the vertex exists by the end of the file.
    let mut forward: Option<(u64, i64)> = None;
    while let Some((ln, line)) = input.next_line().map_err(|e| ctx.io("cannot read", e))? {
        let at = Location::Line(ln);
        let mut t = tokens(line);
        let Some(key) = t.next() else { continue };
        match key {
            b"v" => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    let tok = t.next().ok_or_else(|| {
                        ctx.syntax(at, "a 'v' line needs 3 coordinates".to_string())
                    })?;
                    *c = parse_f64(tok).ok_or_else(|| ctx.number(at, tok, "a coordinate"))?;
                    if !c.is_finite() {
                        return Err(ctx.non_finite(at, positions.len(), *c));
                    }
                }
                positions.push(DVec3::from_array(p));
            }
            b"f" => {
                poly.clear();
                let n = positions.len() as i64;
                for tok in t {
                    let idx_tok = &tok[..memchr::memchr(b'/', tok).unwrap_or(tok.len())];
                    let idx =
                        parse_i64(idx_tok).ok_or_else(|| ctx.number(at, tok, "a vertex index"))?;
                    let zero_based = if idx > 0 {
                        if idx > n && forward.is_none_or(|(_, m)| idx > m) {
                            forward = Some((ln, idx));
                        }
                        idx - 1
                    } else if idx < 0 {
                        let k = n + idx;
                        if k < 0 {
                            return Err(ctx.out_of_range(
                                at,
                                idx,
                                format!("only {n} vertices precede this relative index"),
                            ));
                        }
                        k
                    } else {
                        return Err(ctx.out_of_range(at, 0, "OBJ indices start at 1"));
                    };
                    let v = u32::try_from(zero_based).map_err(|_| {
                        ctx.out_of_range(at, idx, "beyond 32-bit vertex indices".to_string())
                    })?;
                    poly.push(v);
                }
                if poly.len() < 3 {
                    return Err(ctx.too_small(at, poly.len()));
                }
                polygons += usize::from(push_fan(&mut faces, &poly));
            }
            _ => {}
        }
    }
    if let Some((ln, idx)) = forward {
        if idx > positions.len() as i64 {
            return Err(ctx.out_of_range(
                Location::Line(ln),
                idx,
                format!("the file has {} vertices", positions.len()),
            ));
        }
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
    for p in mesh.positions() {
        line.clear();
        line.extend_from_slice(b"v ");
        push_coords(&mut line, &mut buf, *p);
        line.push(b'\n');
        w.write_all(&line)?;
    }
    for f in mesh.faces() {
        line.clear();
        line.push(b'f');
        for &v in f {
            line.push(b' ');
            push_uint(&mut line, u64::from(v) + 1);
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
        read_mesh_from_bytes(s.as_bytes(), Format::Obj, "t.obj")
    }

    #[test]
    fn seams_do_not_split_positions() {
        // A square split into two triangles whose texture coordinates differ on the shared edge.
        let s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n\
                 vn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 1/5/1 3/9/1 4/4/1\n";
        let m = read_str(s).unwrap();
        assert_eq!(m.mesh.num_vertices(), 4);
        assert_eq!(m.mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.report.boundary_edges, 4);
    }

    #[test]
    fn forward_reference_out_of_range_names_its_line() {
        let e = read_str("v 0 0 0\nf 1 2 9\nv 1 0 0\nv 0 1 0\n").unwrap_err();
        assert!(
            matches!(e, IoError::IndexOutOfRange { index: 9, .. }),
            "{e}"
        );
        assert!(e.to_string().contains("line 2"), "{e}");
        // A forward reference that exists by the end is accepted.
        let m = read_str("v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(m.mesh.faces(), &[[0, 1, 2]]);
    }
}
