//! Wavefront OBJ: `v x y z [w | r g b]` positions and `f` faces, and everything else kept.
//!
//! Positions are the `v` lines in file order. A face corner `i`, `i/t`, `i//n` or `i/t/n` uses
//! only `i`, the position index, for the geometry: texture seams do not split vertices. Indices
//! are 1-based; a negative index `−k` means the `k`-th latest `v` line before the face (relative
//! indexing); 0 is invalid. Polygons are fan-triangulated. `#` comments are skipped. A line
//! that ends with `\` (not a comment) is continued by the next one.
//!
//! # What is kept ([`ObjAttributes`])
//! Every line other than `v`, `vn` and plain triangles is kept verbatim, in file order: `vt`,
//! `mtllib`, `usemtl`, `g`, `o`, `s`, `l`, `p`, comments …, and every `f` line that has
//! texture or normal indices (`i/t/n`) or more than three corners. The values after `x y z` on a
//! `v` line (`w`, or a vertex colour `r g b`) are kept per vertex (a continued line is kept as
//! the one line it stands for). So the writer reproduces the
//! file with new `v` coordinates: the same lines in the same order, texture coordinates and
//! seams, materials, groups, polygons and colours. `vn` normals are **recomputed** from the new
//! geometry: normal `n` becomes the normalised sum of the area vectors of the polygons whose
//! corners use `n` (smooth, flat and split normals all follow the surface); a normal no face uses
//! keeps its value. A file of nothing but `v` lines and plain triangles carries no attributes.
//!
//! Into another format, the texture coordinates carry over when they are per vertex
//! ([`ObjAttributes::vertex_texcoords`]: every corner of a vertex names the same `vt` values).
//!
//! The written file refers to the same material library (`mtllib`) as the input; the library and
//! its textures are not copied.

use super::error::{Ctx, IoError, Location};
use super::input::{parse_f64, parse_i64, tokens, Input};
use super::{push_coords, push_fan, push_uint, Converted, Encoding, Parsed};
use crate::mesh::{Attributes, Carried};
use crate::Mesh;
use glam::DVec3;
use std::io::{Read, Write};

/// One run of lines of an OBJ file, in file order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum ObjItem {
    /// Verbatim lines: `text[previous end..end]`, whose `f` lines made `triangles` triangles.
    Text { end: usize, triangles: u32 },
    /// `count` consecutive `v` lines.
    Vertices(u32),
    /// `count` consecutive `vn` lines.
    Normals(u32),
    /// `count` consecutive plain triangle `f` lines.
    Faces(u32),
}

/// What an OBJ file carried beside positions and triangles (see the module docs of
/// `mesh/io/obj.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct ObjAttributes {
    pub(crate) items: Vec<ObjItem>,
    pub(crate) text: Vec<u8>,
    /// End offsets into `tails` per vertex (empty when no `v` line had extra values).
    pub(crate) tail_ends: Vec<u32>,
    pub(crate) tails: Vec<u8>,
    /// The `vn` values as read.
    pub(crate) normals: Vec<DVec3>,
    /// `(normal, first triangle, triangle count)` for every face corner with a normal index.
    pub(crate) normal_uses: Vec<(u32, u32, u32)>,
    pub(crate) texcoords: usize,
    /// One `(u, v)` per vertex, when every face corner of every vertex names a texture
    /// coordinate and a vertex's corners all name the same values (no seam).
    pub(crate) vertex_uv: Option<Vec<[f64; 2]>>,
    pub(crate) materials: usize,
    pub(crate) groups: usize,
    pub(crate) other_lines: usize,
    pub(crate) polygons: usize,
}

impl ObjAttributes {
    /// Number of texture coordinates (`vt` lines).
    pub fn texture_coordinates(&self) -> usize {
        self.texcoords
    }

    /// Texture coordinates per vertex, if the file's are: every vertex's face corners name
    /// `vt` lines of the same values (a file without seams, as per-vertex UV exporters write
    /// it). `None` with seams, or when a vertex has a corner without a texture index or no face.
    pub fn vertex_texcoords(&self) -> Option<&[[f64; 2]]> {
        self.vertex_uv.as_deref()
    }

    /// Number of normals (`vn` lines).
    pub fn normals(&self) -> usize {
        self.normals.len()
    }

    /// The values after `x y z` on `v` line `v` (`w`, or a colour `r g b`), empty if none.
    pub fn vertex_tail(&self, v: usize) -> &[u8] {
        if self.tail_ends.is_empty() {
            return &[];
        }
        let lo = if v == 0 {
            0
        } else {
            self.tail_ends[v - 1] as usize
        };
        &self.tails[lo..self.tail_ends[v] as usize]
    }

    /// The verbatim lines kept (everything but `v`, `vn` and plain triangle lines).
    pub fn kept_text(&self) -> &[u8] {
        &self.text
    }

    /// Vertex colours `r g b [a]` from the `v` lines, if every vertex has 3 or 4 extra values.
    pub fn vertex_colours(&self, num_vertices: usize) -> Option<Vec<[f32; 4]>> {
        if self.tail_ends.is_empty() {
            return None;
        }
        (0..num_vertices)
            .map(|v| {
                let vals: Option<Vec<f32>> = tokens(self.vertex_tail(v))
                    .map(|t| parse_f64(t).map(|x| x as f32))
                    .collect();
                let vals = vals?;
                match vals.len() {
                    3 => Some([vals[0], vals[1], vals[2], 1.0]),
                    4 => Some([vals[0], vals[1], vals[2], vals[3]]),
                    _ => None,
                }
            })
            .collect()
    }

    /// What this data holds, as phrases for messages ("3225 texture coordinates (vt)" …).
    pub fn describe(&self, num_vertices: usize) -> Vec<String> {
        self.describe_except(num_vertices, Carried::NOTHING)
    }

    /// [`ObjAttributes::describe`] without what `carried` says another format takes over.
    pub(crate) fn describe_except(&self, num_vertices: usize, carried: Carried) -> Vec<String> {
        let mut d = Vec::new();
        if self.texcoords > 0 && !carried.texcoords {
            d.push(format!(
                "{} texture coordinates (vt) and the faces' texture indices",
                self.texcoords
            ));
        }
        if !self.normals.is_empty() && !carried.normals {
            d.push(format!("{} normals (vn)", self.normals.len()));
        }
        if !self.tail_ends.is_empty() {
            if self.vertex_colours(num_vertices).is_some() {
                if !carried.colours {
                    d.push("vertex colours".to_string());
                }
            } else {
                d.push("extra values on 'v' lines".to_string());
            }
        }
        if self.materials > 0 {
            d.push(format!("{} material lines (mtllib/usemtl)", self.materials));
        }
        if self.groups > 0 {
            d.push(format!(
                "{} group/object/smoothing lines (g/o/s)",
                self.groups
            ));
        }
        if self.polygons > 0 {
            d.push(format!("{} polygons (kept as polygons)", self.polygons));
        }
        if self.other_lines > 0 {
            d.push(format!(
                "{} other lines (comments, l, p …)",
                self.other_lines
            ));
        }
        d
    }
}

/// Builds the attributes while the file is read.
struct Keeper {
    a: ObjAttributes,
    has_tails: bool,
}

impl Keeper {
    fn verbatim(&mut self, line: &[u8], triangles: u32) {
        self.a.text.extend_from_slice(line);
        self.a.text.push(b'\n');
        let end = self.a.text.len();
        match self.a.items.last_mut() {
            Some(ObjItem::Text {
                end: e,
                triangles: t,
            }) => {
                *e = end;
                *t += triangles;
            }
            _ => self.a.items.push(ObjItem::Text { end, triangles }),
        }
    }

    fn run(&mut self, make: fn(u32) -> ObjItem) {
        match (self.a.items.last_mut(), make(0)) {
            (Some(ObjItem::Vertices(c)), ObjItem::Vertices(_))
            | (Some(ObjItem::Normals(c)), ObjItem::Normals(_))
            | (Some(ObjItem::Faces(c)), ObjItem::Faces(_)) => *c += 1,
            _ => self.a.items.push(make(1)),
        }
    }

    fn tail(&mut self, v: usize, tail: &[u8]) {
        if !self.has_tails {
            if tail.is_empty() {
                return;
            }
            self.has_tails = true;
            self.a.tail_ends = vec![0; v];
        }
        self.a.tails.extend_from_slice(tail);
        self.a.tail_ends.push(self.a.tails.len() as u32);
    }

    fn finish(self) -> Option<ObjAttributes> {
        let a = self.a;
        let plain = a
            .items
            .iter()
            .all(|i| matches!(i, ObjItem::Vertices(_) | ObjItem::Faces(_)))
            && a.tail_ends.is_empty();
        (!plain).then_some(a)
    }
}

pub(super) fn read<R: Read>(input: &mut Input<R>, ctx: &Ctx) -> Result<Parsed, IoError> {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut poly: Vec<u32> = Vec::new();
    let mut polygons = 0;
    let mut keep = Keeper {
        a: ObjAttributes {
            items: Vec::new(),
            text: Vec::new(),
            tail_ends: Vec::new(),
            tails: Vec::new(),
            normals: Vec::new(),
            normal_uses: Vec::new(),
            texcoords: 0,
            vertex_uv: None,
            materials: 0,
            groups: 0,
            other_lines: 0,
            polygons: 0,
        },
        has_tails: false,
    };
    let mut corner_normals: Vec<i64> = Vec::new();
    // the `vt` values read so far, and per vertex the `vt` its corners name (UV_UNSET, or
    // UV_SEAM once two corners name different values or a corner names none)
    let mut vt_values: Vec<[f64; 2]> = Vec::new();
    let mut vertex_vt: Vec<u32> = Vec::new();
    let mut corner_vt: Vec<u32> = Vec::new();
    // Largest positive index beyond the vertices read so far, with its line: OBJ allows no
    // forward references, but we accept them if the vertex exists by the end of the file.
    let mut forward: Option<(u64, i64)> = None;
    let mut joined: Vec<u8> = Vec::new();
    while let Some((ln, first)) = input.next_line().map_err(|e| ctx.io("cannot read", e))? {
        let line: &[u8] = match continued(first) {
            None => first,
            Some(head) => {
                // `\` at the end of a line: the next line continues it
                joined.clear();
                joined.extend_from_slice(head);
                while let Some((_, next)) =
                    input.next_line().map_err(|e| ctx.io("cannot read", e))?
                {
                    joined.push(b' ');
                    match continued(next) {
                        Some(more) => joined.extend_from_slice(more),
                        None => {
                            joined.extend_from_slice(next);
                            break;
                        }
                    }
                }
                &joined
            }
        };
        let at = Location::Line(ln);
        let mut t = tokens(line);
        let Some(key) = t.next() else {
            if !line.is_empty() {
                keep.verbatim(line, 0);
            }
            continue;
        };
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
                keep.tail(positions.len(), t.rest());
                positions.push(DVec3::from_array(p));
                keep.run(ObjItem::Vertices);
            }
            b"vn" => {
                let mut p = [0.0; 3];
                for c in &mut p {
                    let tok = t.next().ok_or_else(|| {
                        ctx.syntax(at, "a 'vn' line needs 3 coordinates".to_string())
                    })?;
                    *c = parse_f64(tok).ok_or_else(|| ctx.number(at, tok, "a normal"))?;
                }
                keep.a.normals.push(DVec3::from_array(p));
                keep.run(ObjItem::Normals);
            }
            b"f" => {
                poly.clear();
                corner_normals.clear();
                corner_vt.clear();
                let mut slashed = false;
                let n = positions.len() as i64;
                for tok in t {
                    let slash = memchr::memchr(b'/', tok);
                    let idx_tok = &tok[..slash.unwrap_or(tok.len())];
                    let mut vt = UV_SEAM;
                    if let Some(s) = slash {
                        slashed = true;
                        let rest = &tok[s + 1..];
                        let s2 = memchr::memchr(b'/', rest);
                        let ttok = &rest[..s2.unwrap_or(rest.len())];
                        let nt = vt_values.len() as i64;
                        if let Some(ti) = parse_i64(ttok) {
                            let k = if ti > 0 { ti - 1 } else { nt + ti };
                            if (0..nt).contains(&k) {
                                vt = k as u32;
                            }
                        }
                        if let Some(s2) = s2 {
                            let ntok = &rest[s2 + 1..];
                            if !ntok.is_empty() {
                                let ni = parse_i64(ntok)
                                    .ok_or_else(|| ctx.number(at, tok, "a normal index"))?;
                                corner_normals.push(ni);
                            }
                        }
                    }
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
                    corner_vt.push(vt);
                }
                if !vt_values.is_empty() {
                    for (&v, &t) in poly.iter().zip(&corner_vt) {
                        let v = v as usize;
                        if vertex_vt.len() <= v {
                            vertex_vt.resize(v + 1, UV_UNSET);
                        }
                        let cur = vertex_vt[v];
                        vertex_vt[v] = match (cur, t) {
                            (UV_UNSET, t) => t,
                            (UV_SEAM, _) | (_, UV_SEAM) => UV_SEAM,
                            (c, t) if vt_values[c as usize] == vt_values[t as usize] => c,
                            _ => UV_SEAM,
                        };
                    }
                }
                if poly.len() < 3 {
                    return Err(ctx.too_small(at, poly.len()));
                }
                let first = faces.len() as u32;
                let is_polygon = push_fan(&mut faces, &poly);
                polygons += usize::from(is_polygon);
                let tris = faces.len() as u32 - first;
                let nn = keep.a.normals.len() as i64;
                for &ni in &corner_normals {
                    // Out-of-range normal indices are kept verbatim and simply not recomputed.
                    let k = if ni > 0 { ni - 1 } else { nn + ni };
                    if (0..nn).contains(&k) {
                        keep.a.normal_uses.push((k as u32, first, tris));
                    }
                }
                if slashed || is_polygon {
                    keep.a.polygons += usize::from(is_polygon);
                    keep.verbatim(line, tris);
                } else {
                    keep.run(ObjItem::Faces);
                }
            }
            other => {
                match other {
                    b"vt" => {
                        keep.a.texcoords += 1;
                        let mut uv = [f64::NAN; 2];
                        for (slot, tok) in uv.iter_mut().zip(tokens(line).skip(1)) {
                            *slot = parse_f64(tok).unwrap_or(f64::NAN);
                        }
                        vt_values.push(uv);
                    }
                    b"mtllib" | b"usemtl" => keep.a.materials += 1,
                    b"g" | b"o" | b"s" => keep.a.groups += 1,
                    _ => keep.a.other_lines += 1,
                }
                keep.verbatim(line, 0);
            }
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
    keep.a.vertex_uv = per_vertex_uv(&vt_values, &vertex_vt, positions.len());
    Ok(Parsed {
        positions,
        faces,
        encoding: Encoding::Ascii,
        polygons_triangulated: polygons,
        welded_vertices: 0,
        attributes: keep.finish().map(Attributes::Obj),
    })
}

/// A vertex none of whose corners was read yet.
const UV_UNSET: u32 = u32::MAX;
/// A vertex whose corners name different texture coordinates, or a corner that names none.
const UV_SEAM: u32 = u32::MAX - 1;

/// The texture coordinates per vertex from the `vt` each vertex's corners name
/// ([`ObjAttributes::vertex_texcoords`]); `None` unless every vertex has one, finite.
fn per_vertex_uv(vt: &[[f64; 2]], vertex_vt: &[u32], n: usize) -> Option<Vec<[f64; 2]>> {
    if vt.is_empty() || vertex_vt.len() != n {
        return None;
    }
    vertex_vt
        .iter()
        .map(|&t| {
            let uv = *vt.get(t as usize)?;
            uv.iter().all(|x| x.is_finite()).then_some(uv)
        })
        .collect()
}

/// The line without its final `\\` (and the blanks around it) when it ends with one and is not a
/// comment: the OBJ line continuation, the next line continuing this one.
fn continued(line: &[u8]) -> Option<&[u8]> {
    let blank = |b: &u8| *b == b' ' || *b == b'\t';
    let end = line.len() - line.iter().rev().take_while(|b| blank(b)).count();
    if end == 0 || line[end - 1] != b'\\' {
        return None;
    }
    let first = line.iter().position(|b| !blank(b))?;
    (line[first] != b'#').then(|| &line[..end - 1])
}

/// Writes `mesh` as OBJ: with its OBJ attributes, the input's lines with new coordinates and
/// recomputed normals; otherwise `v` lines and triangles, with what `other` takes over from
/// another format: vertex colours as `v x y z r g b`, texture coordinates and normals as one
/// `vt` and one `vn` per vertex, the faces then `f a/a …`, `f a//a …` or `f a/a/a …`.
pub(super) fn write(w: &mut dyn Write, mesh: &Mesh, other: Converted) -> std::io::Result<()> {
    let faces = mesh.faces_as_read();
    let mut out = Writer {
        w,
        line: Vec::with_capacity(1 << 16),
        buf: ryu::Buffer::new(),
    };
    let obj = match mesh.attributes() {
        Some(Attributes::Obj(a)) => Some(a),
        _ => None,
    };
    let Some(a) = obj else {
        out.vertices(mesh, 0, mesh.num_vertices(), None, other.colours)?;
        if let Some(uv) = other.texcoords {
            for t in uv {
                out.line.extend_from_slice(b"vt ");
                out.line.extend_from_slice(out.buf.format(t[0]).as_bytes());
                out.line.push(b' ');
                out.line.extend_from_slice(out.buf.format(t[1]).as_bytes());
                out.line.push(b'\n');
                out.flush_if_full()?;
            }
        }
        if let Some(normals) = other.normals {
            for nv in normals {
                out.line.extend_from_slice(b"vn ");
                push_coords(&mut out.line, &mut out.buf, *nv);
                out.line.push(b'\n');
                out.flush_if_full()?;
            }
        }
        let corners = Corners {
            texcoords: other.texcoords.is_some(),
            normals: other.normals.is_some(),
        };
        out.faces(&faces, 0, faces.len(), corners)?;
        return out.flush_all();
    };
    let normals = recomputed_normals(mesh, a);
    let (mut v, mut f, mut n, mut t) = (0usize, 0usize, 0usize, 0usize);
    for item in &a.items {
        match *item {
            ObjItem::Text { end, triangles } => {
                out.line.extend_from_slice(&a.text[t..end]);
                out.flush_if_full()?;
                t = end;
                f += triangles as usize;
            }
            ObjItem::Vertices(c) => {
                let hi = (v + c as usize).min(mesh.num_vertices());
                out.vertices(mesh, v, hi, Some(a), None)?;
                v = hi;
            }
            ObjItem::Normals(c) => {
                for nv in &normals[n..n + c as usize] {
                    out.line.extend_from_slice(b"vn ");
                    push_coords(&mut out.line, &mut out.buf, *nv);
                    out.line.push(b'\n');
                    out.flush_if_full()?;
                }
                n += c as usize;
            }
            ObjItem::Faces(c) => {
                let hi = (f + c as usize).min(faces.len());
                out.faces(&faces, f, hi, Corners::PLAIN)?;
                f = hi;
            }
        }
    }
    // Nothing is left over for data read from a file; guard against a mismatch all the same.
    out.vertices(mesh, v, mesh.num_vertices(), Some(a), None)?;
    if f < faces.len() {
        out.faces(&faces, f, faces.len(), Corners::PLAIN)?;
    }
    out.flush_all()
}

/// Every `vn` recomputed: the normalised sum of the area vectors of the polygons using it.
fn recomputed_normals(mesh: &Mesh, a: &ObjAttributes) -> Vec<DVec3> {
    let mut sum = vec![DVec3::ZERO; a.normals.len()];
    let nf = mesh.num_faces() as u32;
    for &(k, first, count) in &a.normal_uses {
        for f in first..(first + count).min(nf) {
            sum[k as usize] += mesh.face_area_vector(f as usize);
        }
    }
    // Normalise without overflow: scale the sum to a unit box first.
    sum.iter()
        .zip(&a.normals)
        .map(|(s, old)| {
            let m = s.abs().max_element();
            if m > 0.0 && m.is_finite() {
                (*s / m).normalize()
            } else {
                *old
            }
        })
        .collect()
}

/// Which per-vertex indices the face corners of a converted mesh carry.
#[derive(Clone, Copy)]
struct Corners {
    texcoords: bool,
    normals: bool,
}

impl Corners {
    const PLAIN: Corners = Corners {
        texcoords: false,
        normals: false,
    };
}

struct Writer<'a> {
    w: &'a mut dyn Write,
    line: Vec<u8>,
    buf: ryu::Buffer,
}

impl Writer<'_> {
    fn flush_if_full(&mut self) -> std::io::Result<()> {
        if self.line.len() >= 1 << 16 {
            self.w.write_all(&self.line)?;
            self.line.clear();
        }
        Ok(())
    }

    fn flush_all(&mut self) -> std::io::Result<()> {
        self.w.write_all(&self.line)?;
        self.line.clear();
        Ok(())
    }

    fn vertices(
        &mut self,
        mesh: &Mesh,
        lo: usize,
        hi: usize,
        a: Option<&ObjAttributes>,
        colours: Option<&[[f32; 4]]>,
    ) -> std::io::Result<()> {
        for (v, p) in mesh.positions().iter().enumerate().take(hi).skip(lo) {
            self.line.extend_from_slice(b"v ");
            push_coords(&mut self.line, &mut self.buf, *p);
            if let Some(a) = a {
                let tail = a.vertex_tail(v);
                if !tail.is_empty() {
                    self.line.push(b' ');
                    self.line.extend_from_slice(tail);
                }
            } else if let Some(c) = colours.and_then(|c| c.get(v)) {
                for x in &c[..3] {
                    self.line.push(b' ');
                    self.line.extend_from_slice(self.buf.format(*x).as_bytes());
                }
            }
            self.line.push(b'\n');
            self.flush_if_full()?;
        }
        Ok(())
    }

    /// Triangles `lo..hi` as `f a b c`, with the corner indices of `corners` (`a/a`, `a//a`,
    /// `a/a/a`: one `vt` and one `vn` per vertex).
    fn faces(
        &mut self,
        faces: &[[u32; 3]],
        lo: usize,
        hi: usize,
        corners: Corners,
    ) -> std::io::Result<()> {
        for f in &faces[lo..hi] {
            self.line.push(b'f');
            for &v in f {
                let i = u64::from(v) + 1;
                self.line.push(b' ');
                push_uint(&mut self.line, i);
                if corners.texcoords || corners.normals {
                    self.line.push(b'/');
                    if corners.texcoords {
                        push_uint(&mut self.line, i);
                    }
                }
                if corners.normals {
                    self.line.push(b'/');
                    push_uint(&mut self.line, i);
                }
            }
            self.line.push(b'\n');
            self.flush_if_full()?;
        }
        Ok(())
    }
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
