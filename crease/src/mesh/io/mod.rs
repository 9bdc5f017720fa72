//! Reading and writing mesh files (OBJ, OFF, PLY, STL), chosen by file extension.
//!
//! - **OBJ**: positions are the `v` lines in file order, whatever `vt`/`vn` indices say
//!   (`f 1/2/3`, `f 1//3`), so texture seams do not split vertices; negative indices count back
//!   from the latest `v`; polygons are fan-triangulated. Everything else is kept
//!   ([`crate::mesh::ObjAttributes`]).
//! - **OFF**: `OFF` header (also `COFF`, `NOFF`, …, with the counts on the same or the next line),
//!   `#` comments, polygons fan-triangulated; colours and comments kept
//!   ([`crate::mesh::OffAttributes`]).
//! - **PLY**: ascii, binary little and big endian; vertex coordinates of any scalar type; face
//!   lists with any count and index types; every other property and element kept
//!   ([`crate::mesh::PlyAttributes`]).
//! - **STL**: ascii and binary (told apart by the size the binary header implies, then by the
//!   `solid` keyword). STL has no shared vertices: exactly coincident corners are welded (`-0.0`
//!   equals `0.0`), vertices numbered in order of first appearance; attribute bytes kept
//!   ([`crate::mesh::StlAttributes`]).
//!
//! # Attributes and orientation
//! A mesh read from a file carries the file's other data ([`crate::mesh::Attributes`]) through
//! every computation that moves its vertices; the writer of the same format writes it back (vertex
//! normals recomputed from the new geometry), another format keeps the per-vertex data that OBJ,
//! OFF and PLY all hold (vertex colours, and vertex normals recomputed from the new geometry;
//! [`crate::mesh::Carried`]) and the writer returns warnings naming what was dropped. On load the faces are
//! re-oriented coherently for the computations ([`Mesh::orient_coherently`]); the writers write
//! the faces as read ([`Mesh::faces_as_read`]), so an output file has exactly the input's faces.
//!
//! Polygons `v0 v1 … v(k−1)` become the triangles `(v0, vi, vi+1)`. Degenerate and duplicate
//! faces, unreferenced vertices and non-manifold elements are kept as they are (vertex order is
//! never changed, so noisy/clean pairs stay aligned) and only counted in the [`LoadReport`].
//!
//! Writers keep vertex order and the faces as read exactly. Coordinates are written as the shortest decimal
//! that reads back to the same `f64` (text formats) or as `f64` (binary PLY), so a mesh read back
//! is bit-identical; binary STL stores `f32` by definition and rounds, and a PLY written from a
//! PLY file keeps the file's coordinate type (`float` stays `float`; an integer type that cannot
//! hold the new coordinates becomes `double`, with a warning). Every file is written
//! atomically ([`write_atomically`]).
//!
//! Files are read in chunks, not whole: memory is about the mesh's own size plus a corner list
//! used to count the defects.
//!
//! # Example
//! ```no_run
//! use crease::mesh::io::{read_mesh, write_mesh};
//! use std::path::Path;
//!
//! let loaded = read_mesh(Path::new("scan.obj"))?;
//! for warning in loaded.report.warnings() {
//!     eprintln!("scan.obj: {warning}");
//! }
//! write_mesh(Path::new("scan.ply"), &loaded.mesh)?; // binary little-endian PLY
//! # Ok::<(), crease::mesh::io::IoError>(())
//! ```

mod atomic;
mod error;
mod input;
pub(crate) mod issues;
pub(crate) mod obj;
pub(crate) mod off;
pub(crate) mod ply;
pub(crate) mod stl;

pub use atomic::write_atomically;
pub use error::{IoError, Location};
pub use issues::{find_issues, MeshIssues};

use crate::mesh::Carried;
use crate::Mesh;
use error::Ctx;
use glam::DVec3;
use input::Input;
use std::io::{Read, Write};
use std::path::Path;

/// A mesh file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// Wavefront OBJ.
    Obj,
    /// Object File Format.
    Off,
    /// Polygon File Format (Stanford).
    Ply,
    /// Stereolithography.
    Stl,
}

impl Format {
    /// The format for a file extension (without the dot, any case).
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(Format::Obj),
            "off" => Some(Format::Off),
            "ply" => Some(Format::Ply),
            "stl" => Some(Format::Stl),
            _ => None,
        }
    }

    /// The format of a path, by its extension.
    ///
    /// # Errors
    /// [`IoError::UnknownExtension`] when the extension is missing or not supported.
    pub fn from_path(path: &Path) -> Result<Format, IoError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default();
        Format::from_extension(&ext).ok_or_else(|| IoError::UnknownExtension {
            file: path.display().to_string(),
            extension: ext,
        })
    }

    /// The usual lowercase extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Obj => "obj",
            Format::Off => "off",
            Format::Ply => "ply",
            Format::Stl => "stl",
        }
    }
}

/// How a file's data is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Encoding {
    /// Text.
    #[default]
    Ascii,
    /// Binary, little-endian.
    BinaryLittleEndian,
    /// Binary, big-endian (PLY only).
    BinaryBigEndian,
}

/// What reading a file found, beside the mesh. Every count is also turned into a sentence by
/// [`LoadReport::warnings`].
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LoadReport {
    /// The file's format.
    pub format: Format,
    /// The file's encoding.
    pub encoding: Encoding,
    /// Number of vertices of the mesh (after welding for STL).
    pub vertices: usize,
    /// Number of triangles of the mesh (after fan triangulation).
    pub faces: usize,
    /// Faces with more than three vertices in the file, fan-triangulated.
    pub polygons_triangulated: usize,
    /// Triangles with zero area (exactly collinear corners) or a repeated vertex index.
    pub degenerate_faces: usize,
    /// Triangles with the same vertex indices as an earlier triangle.
    pub duplicate_faces: usize,
    /// Vertices that no face uses.
    pub unreferenced_vertices: usize,
    /// Edges with exactly one face (counted over the distinct faces, which the denoisers run
    /// on, when some face is a duplicate; so are the two counts below).
    pub boundary_edges: usize,
    /// Edges with more than two faces, or two faces of opposite orientation.
    pub non_manifold_edges: usize,
    /// Vertices whose faces do not form one consistently oriented fan.
    pub non_manifold_vertices: usize,
    /// STL corners merged into an earlier coincident vertex (0 for other formats).
    pub welded_vertices: usize,
    /// Faces listed in the opposite order to their neighbours, re-oriented for the computations
    /// ([`Mesh::orient_coherently`]); files written keep the input's orientation.
    #[serde(default)]
    pub faces_flipped: usize,
    /// Vertices on a boundary edge at exactly the position of an earlier such vertex: a mesh
    /// split along seams (per-corner normals or texture coordinates, or a triangle soup). The
    /// denoisers weld them for the run and give every copy its weld's position
    /// ([`crate::mesh::weld_seams`]).
    #[serde(default)]
    pub seam_vertices: usize,
}

fn plural(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

impl LoadReport {
    /// One sentence per non-zero count, saying what it is and what is done with it.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.polygons_triangulated > 0 {
            w.push(format!(
                "{} with more than 3 vertices {} split into triangles (fan triangulation)",
                plural(self.polygons_triangulated, "polygon", "polygons"),
                if self.polygons_triangulated == 1 {
                    "was"
                } else {
                    "were"
                },
            ));
        }
        if self.welded_vertices > 0 {
            w.push(format!(
                "{} merged into coincident earlier vertices (STL stores no shared vertices)",
                plural(
                    self.welded_vertices,
                    "triangle corner was",
                    "triangle corners were"
                ),
            ));
        }
        if self.faces_flipped > 0 {
            w.push(format!(
                "{} listed in the opposite order to {} neighbours {} re-oriented for the \
                 computations; the output keeps the input's face order and orientation",
                plural(self.faces_flipped, "face", "faces"),
                if self.faces_flipped == 1 {
                    "its"
                } else {
                    "their"
                },
                if self.faces_flipped == 1 {
                    "was"
                } else {
                    "were"
                },
            ));
        }
        if self.degenerate_faces > 0 {
            w.push(format!(
                "{} (zero area or a repeated vertex) kept in the mesh (the curvature flows \
                 open zero-area ones before they start)",
                plural(self.degenerate_faces, "degenerate face", "degenerate faces"),
            ));
        }
        if self.duplicate_faces > 0 {
            w.push(format!(
                "{} (same vertices as an earlier face) kept in the mesh (the denoisers run on \
                 the distinct faces, which the counts of boundary and non-manifold elements \
                 describe)",
                plural(self.duplicate_faces, "duplicate face", "duplicate faces"),
            ));
        }
        if self.unreferenced_vertices > 0 {
            w.push(format!(
                "{} used by no face, kept as they are (no face moves them)",
                plural(self.unreferenced_vertices, "vertex", "vertices"),
            ));
        }
        if self.boundary_edges > 0 && self.seam_vertices > 0 {
            w.push(format!(
                "{}, and {} of their vertices {} exactly on an earlier one (the mesh is split \
                 along seams: the denoisers, the noise and the curvatures weld such copies and \
                 move them together); the denoiser holds any boundary that remains fixed",
                plural(self.boundary_edges, "boundary edge", "boundary edges"),
                self.seam_vertices,
                if self.seam_vertices == 1 {
                    "lies"
                } else {
                    "lie"
                },
            ));
        } else if self.boundary_edges > 0 {
            w.push(format!(
                "{} (the surface is open); the denoiser holds boundary vertices fixed",
                plural(self.boundary_edges, "boundary edge", "boundary edges"),
            ));
        }
        if self.non_manifold_edges > 0 {
            w.push(format!(
                "{} (more than two faces, or faces of opposite orientation) kept as they are; \
                 the denoiser holds their vertices fixed",
                plural(
                    self.non_manifold_edges,
                    "non-manifold edge",
                    "non-manifold edges"
                ),
            ));
        }
        if self.non_manifold_vertices > 0 {
            w.push(format!(
                "{} (faces not forming one fan) kept as they are; the denoiser holds them fixed",
                plural(
                    self.non_manifold_vertices,
                    "non-manifold vertex",
                    "non-manifold vertices"
                ),
            ));
        }
        w
    }
}

/// A mesh read from a file, with what the reader found.
#[derive(Debug, Clone)]
pub struct LoadedMesh {
    /// The mesh, vertices in file order (first-appearance order for STL).
    pub mesh: Mesh,
    /// Counts of what was triangulated, welded, or found defective.
    pub report: LoadReport,
}

/// Options for [`write_mesh_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriteOptions {
    /// Encoding of PLY files. Default [`Encoding::BinaryLittleEndian`]; ascii and big-endian
    /// binary are also written.
    pub ply: Encoding,
    /// Encoding of STL files. Default [`Encoding::BinaryLittleEndian`] (`f32` coordinates, as
    /// binary STL defines them); [`Encoding::Ascii`] writes exact `f64` decimals.
    /// Big-endian is not an STL encoding and is written as little-endian.
    pub stl: Encoding,
}

impl WriteOptions {
    /// The encoding a file was read in for its own format, the defaults for the others: a
    /// result written in the input's format keeps its encoding (an ascii STL stays ascii, with
    /// its `f64` decimals; an ascii PLY stays ascii).
    pub fn like(report: &LoadReport) -> Self {
        let mut o = WriteOptions::default();
        match report.format {
            Format::Ply => o.ply = report.encoding,
            Format::Stl => o.stl = report.encoding,
            Format::Obj | Format::Off => {}
        }
        o
    }
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            ply: Encoding::BinaryLittleEndian,
            stl: Encoding::BinaryLittleEndian,
        }
    }
}

/// What a format parser hands back.
pub(crate) struct Parsed {
    pub positions: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
    pub encoding: Encoding,
    pub polygons_triangulated: usize,
    pub welded_vertices: usize,
    pub attributes: Option<crate::mesh::Attributes>,
}

/// Reads a mesh file; the format comes from the extension (case-insensitive).
///
/// # Errors
/// [`IoError`] naming the file and, where it applies, the line or byte offset: missing, empty or
/// unreadable file, unknown extension, malformed or truncated data, out-of-range indices,
/// non-finite coordinates, faces with fewer than 3 vertices, counts that disagree with the data.
pub fn read_mesh(path: &Path) -> Result<LoadedMesh, IoError> {
    let name = path.display().to_string();
    let format = Format::from_path(path)?;
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => IoError::NotFound { file: name.clone() },
        _ => IoError::Io {
            file: name.clone(),
            action: "cannot open",
            source: e,
        },
    })?;
    let meta = file.metadata().map_err(|e| IoError::Io {
        file: name.clone(),
        action: "cannot read",
        source: e,
    })?;
    if meta.is_dir() {
        return Err(IoError::Io {
            file: name,
            action: "cannot read",
            source: std::io::Error::other("it is a folder"),
        });
    }
    read_mesh_from_reader(file, Some(meta.len()), format, &name)
}

/// Reads a mesh from bytes in memory; `name` is the file name used in messages.
///
/// # Errors
/// As [`read_mesh`].
pub fn read_mesh_from_bytes(
    bytes: &[u8],
    format: Format,
    name: &str,
) -> Result<LoadedMesh, IoError> {
    read_mesh_from_reader(bytes, Some(bytes.len() as u64), format, name)
}

/// The UTF-8 byte order mark.
pub(crate) const UTF8_BOM: &[u8] = b"\xEF\xBB\xBF";

/// Reads a mesh from any reader; `size`, when known, is the total number of bytes (it bounds
/// what a header may make the reader allocate, and tells binary from ascii STL).
///
/// # Errors
/// As [`read_mesh`].
pub fn read_mesh_from_reader(
    reader: impl Read,
    size: Option<u64>,
    format: Format,
    name: &str,
) -> Result<LoadedMesh, IoError> {
    let ctx = Ctx {
        file: name.to_string(),
    };
    let mut input = Input::new(reader);
    if input
        .peek(1)
        .map_err(|e| ctx.io("cannot read", e))?
        .is_empty()
    {
        return Err(IoError::Empty { file: ctx.file });
    }
    // A UTF-8 byte order mark, as editors on Windows write, is not part of the first line of a
    // text format (for STL, whose binary header may hold any bytes, see `stl::read`).
    if format != Format::Stl && input.peek(3).map_err(|e| ctx.io("cannot read", e))? == UTF8_BOM {
        input.take(3).map_err(|e| ctx.io("cannot read", e))?;
    }
    let parsed = match format {
        Format::Obj => obj::read(&mut input, &ctx)?,
        Format::Off => off::read(&mut input, &ctx, size)?,
        Format::Ply => ply::read(&mut input, &ctx, size)?,
        Format::Stl => stl::read(&mut input, &ctx, size)?,
    };
    drop(input);
    finish(parsed, format, &ctx)
}

fn finish(mut parsed: Parsed, format: Format, ctx: &Ctx) -> Result<LoadedMesh, IoError> {
    if parsed.positions.is_empty() {
        return Err(IoError::NoVertices {
            file: ctx.file.clone(),
        });
    }
    parsed.positions.shrink_to_fit();
    parsed.faces.shrink_to_fit();
    let mut issues = issues::count_issues(&parsed.positions, &parsed.faces);
    let (vertices, faces) = (parsed.positions.len(), parsed.faces.len());
    let attributes = parsed.attributes.take();
    let mut mesh = Mesh::new(parsed.positions, parsed.faces).map_err(|e| match e {
        crate::mesh::MeshError::TooManyVertices(n) => IoError::TooManyVertices {
            file: ctx.file.clone(),
            count: n as u64,
        },
        // The parsers have checked indices and coordinates; report anything else plainly.
        other => ctx.syntax(Location::Byte(0), other.to_string()),
    })?;
    mesh.set_attributes(attributes);
    // Only an edge that two faces traverse in the same direction can call for a flip, and each
    // such edge is counted as non-manifold: a mesh without one needs no orientation pass.
    let mut faces_flipped = 0;
    if issues.non_manifold_edges > 0 {
        faces_flipped = mesh.orient_coherently();
        if faces_flipped > 0 {
            issues = issues::count_issues(mesh.positions(), mesh.faces());
        }
    }
    // the denoisers run on the distinct faces (`Mesh::without_duplicate_faces`): the edges and
    // vertices that only a repeated face makes non-manifold are not held, so they are not
    // reported as held
    if issues.duplicate_faces > 0 {
        if let Some(distinct) = mesh.without_duplicate_faces() {
            let d = issues::count_issues(distinct.positions(), distinct.faces());
            issues.boundary_edges = d.boundary_edges;
            issues.non_manifold_edges = d.non_manifold_edges;
            issues.non_manifold_vertices = d.non_manifold_vertices;
        }
    }
    let report = LoadReport {
        format,
        encoding: parsed.encoding,
        vertices,
        faces,
        polygons_triangulated: parsed.polygons_triangulated,
        degenerate_faces: issues.degenerate_faces,
        duplicate_faces: issues.duplicate_faces,
        unreferenced_vertices: issues.unreferenced_vertices,
        boundary_edges: issues.boundary_edges,
        non_manifold_edges: issues.non_manifold_edges,
        non_manifold_vertices: issues.non_manifold_vertices,
        welded_vertices: parsed.welded_vertices,
        faces_flipped,
        seam_vertices: if issues.boundary_edges > 0 {
            crate::mesh::seam_vertices(&mesh)
        } else {
            0
        },
    };
    Ok(LoadedMesh { mesh, report })
}

/// Writes `mesh` to `path` with the default [`WriteOptions`] (binary PLY and STL); the format
/// comes from the extension. Returns the warnings of [`write_warnings`] (what was recomputed or
/// dropped), for the caller to show.
///
/// # Errors
/// [`IoError::UnknownExtension`], or [`IoError::Io`] when the file cannot be written (the
/// destination is then left as it was).
pub fn write_mesh(path: &Path, mesh: &Mesh) -> Result<Vec<String>, IoError> {
    write_mesh_with(path, mesh, &WriteOptions::default())
}

/// Writes `mesh` to `path` atomically, in the format of its extension, with `options`; returns
/// the warnings of [`write_warnings`].
///
/// # Errors
/// As [`write_mesh`].
pub fn write_mesh_with(
    path: &Path,
    mesh: &Mesh,
    options: &WriteOptions,
) -> Result<Vec<String>, IoError> {
    let format = Format::from_path(path)?;
    let mut warnings = Vec::new();
    write_atomically(path, |w| {
        warnings = write_mesh_to(w, mesh, format, options)?;
        Ok(())
    })?;
    Ok(warnings)
}

/// What writing `mesh` as `format` with `options` does to the attributes it carries: the
/// sentences say which are recomputed (vertex normals) and which are not converted into the
/// format and are dropped. Empty for a mesh without attributes.
pub fn write_warnings(mesh: &Mesh, format: Format, options: &WriteOptions) -> Vec<String> {
    let carried = mesh.attributes().map_or(Carried::NOTHING, |a| {
        a.carried_to(mesh.num_vertices(), format)
    });
    warnings_carrying(mesh, format, options, carried)
}

/// [`write_warnings`] for a write that carries `carried` over from the mesh's attributes.
fn warnings_carrying(
    mesh: &Mesh,
    format: Format,
    options: &WriteOptions,
    carried: Carried,
) -> Vec<String> {
    let encoding = match format {
        Format::Ply => options.ply,
        Format::Stl => options.stl,
        Format::Obj | Format::Off => Encoding::Ascii,
    };
    let mut warnings = mesh.attributes().map_or_else(Vec::new, |a| {
        a.conversion_warnings_carrying(mesh.num_vertices(), format, encoding, carried)
    });
    if let (Format::Ply, Some(crate::mesh::Attributes::Ply(a))) = (format, mesh.attributes()) {
        if let Some(t) = ply::widened_coordinates(mesh, a) {
            warnings.push(format!(
                "x, y and z written as double: the input's type ({t}) cannot hold the coordinates"
            ));
        }
    }
    warnings
}

/// Writes `mesh` in `format` to any writer (no atomicity; see [`write_mesh_with`]): the faces as
/// read, and the attributes the mesh carries (see the module docs). Returns the warnings of
/// [`write_warnings`].
///
/// # Errors
/// The writer's error.
pub fn write_mesh_to(
    w: &mut dyn Write,
    mesh: &Mesh,
    format: Format,
    options: &WriteOptions,
) -> std::io::Result<Vec<String>> {
    // Vertex colours, normals and texture coordinates from another format, for the formats
    // that hold them ([`Attributes::carried_to`], each found once: the OBJ and OFF colours and
    // the OFF texture coordinates are parsed from the kept text).
    let n = mesh.num_vertices();
    let from = mesh
        .attributes()
        .filter(|a| a.format() != format && format != Format::Stl);
    let colours = from.and_then(|a| a.vertex_colours(n));
    let texcoords = from.and_then(|a| a.vertex_texcoords(n));
    let carried = Carried {
        colours: colours.is_some(),
        translucent: colours
            .as_deref()
            .is_some_and(crate::mesh::attributes::translucent),
        normals: from.is_some_and(|a| a.has_vertex_normals()),
        texcoords: texcoords.is_some(),
    };
    debug_assert_eq!(
        carried,
        mesh.attributes()
            .map_or(Carried::NOTHING, |a| a.carried_to(n, format))
    );
    let warnings = warnings_carrying(mesh, format, options, carried);
    let normals = carried.normals.then(|| unit_vertex_normals(mesh));
    let other = Converted {
        colours: colours.as_deref(),
        normals: normals.as_deref(),
        texcoords: texcoords.as_deref(),
    };
    match format {
        Format::Obj => obj::write(w, mesh, other)?,
        Format::Off => off::write(w, mesh, other)?,
        Format::Ply => ply::write(w, mesh, options.ply, other)?,
        Format::Stl => stl::write(w, mesh, options.stl)?,
    }
    Ok(warnings)
}

/// Per-vertex data taken over from a file of another format ([`Carried`]): RGBA colours (0–1),
/// unit normals and texture coordinates, one per vertex.
#[derive(Clone, Copy, Default)]
pub(crate) struct Converted<'a> {
    pub colours: Option<&'a [[f32; 4]]>,
    pub normals: Option<&'a [DVec3]>,
    pub texcoords: Option<&'a [[f64; 2]]>,
}

/// Area-weighted unit vertex normals of the coherent faces, computed on the mesh scaled to a unit
/// box so that they exist for any finite coordinates.
pub(crate) fn unit_vertex_normals(mesh: &Mesh) -> Vec<DVec3> {
    mesh.pow2_normalised().0.vertex_normals()
}

/// Pushes the fan triangulation of `poly` onto `faces`; returns whether it was a polygon (> 3).
/// The caller has checked that `poly` has at least 3 entries.
pub(crate) fn push_fan(faces: &mut Vec<[u32; 3]>, poly: &[u32]) -> bool {
    for i in 1..poly.len() - 1 {
        faces.push([poly[0], poly[i], poly[i + 1]]);
    }
    poly.len() > 3
}

/// A capacity that a header's count may ask for, bounded by what the remaining bytes can hold.
pub(crate) fn bounded_capacity(count: u64, size: Option<u64>, min_record_bytes: u64) -> usize {
    let cap = match size {
        Some(s) => count.min(s / min_record_bytes.max(1)),
        None => count.min(1 << 20),
    };
    usize::try_from(cap).unwrap_or(0)
}

/// Appends the decimal digits of `n`.
pub(crate) fn push_uint(line: &mut Vec<u8>, mut n: u64) {
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    line.extend_from_slice(&digits[i..]);
}

/// Appends `x y z`, each the shortest decimal that reads back to the same `f64`.
pub(crate) fn push_coords(line: &mut Vec<u8>, buf: &mut ryu::Buffer, p: DVec3) {
    for (i, c) in p.to_array().into_iter().enumerate() {
        if i > 0 {
            line.push(b' ');
        }
        line.extend_from_slice(buf.format(c).as_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uint_digits() {
        for n in [0u64, 7, 10, 12345, u64::MAX] {
            let mut v = Vec::new();
            push_uint(&mut v, n);
            assert_eq!(String::from_utf8(v).unwrap(), n.to_string());
        }
    }

    #[test]
    fn coords_read_back_exactly() {
        let mut buf = ryu::Buffer::new();
        for x in [
            0.1,
            -0.0,
            1e-310,
            1.0 / 3.0,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let mut v = Vec::new();
            push_coords(&mut v, &mut buf, DVec3::new(x, -x, 2.0 * x));
            let s = String::from_utf8(v).unwrap();
            let back: Vec<f64> = s
                .split(' ')
                .map(|t| input::parse_f64(t.as_bytes()).unwrap())
                .collect();
            assert_eq!(back.len(), 3);
            assert_eq!(back[0].to_bits(), x.to_bits(), "{s}");
            assert_eq!(back[1].to_bits(), (-x).to_bits(), "{s}");
            assert_eq!(back[2].to_bits(), (2.0 * x).to_bits(), "{s}");
        }
    }

    #[test]
    fn extensions_any_case() {
        assert_eq!(
            Format::from_path(Path::new("a/B.OBJ")).unwrap(),
            Format::Obj
        );
        assert_eq!(Format::from_path(Path::new("x.Ply")).unwrap(), Format::Ply);
        let e = Format::from_path(Path::new("x.3ds")).unwrap_err();
        assert!(matches!(e, IoError::UnknownExtension { .. }));
        assert!(e.to_string().contains("x.3ds"));
        assert!(Format::from_path(Path::new("noext")).is_err());
    }

    #[test]
    fn warnings_one_per_nonzero_count() {
        let mut r = LoadReport {
            format: Format::Obj,
            encoding: Encoding::Ascii,
            vertices: 10,
            faces: 4,
            polygons_triangulated: 0,
            degenerate_faces: 0,
            duplicate_faces: 0,
            unreferenced_vertices: 0,
            boundary_edges: 0,
            non_manifold_edges: 0,
            non_manifold_vertices: 0,
            welded_vertices: 0,
            faces_flipped: 0,
            seam_vertices: 0,
        };
        assert!(r.warnings().is_empty());
        r.polygons_triangulated = 1;
        r.degenerate_faces = 2;
        r.duplicate_faces = 3;
        r.unreferenced_vertices = 4;
        r.boundary_edges = 5;
        r.non_manifold_edges = 6;
        r.non_manifold_vertices = 7;
        r.welded_vertices = 8;
        let w = r.warnings();
        assert_eq!(w.len(), 8);
        for (s, n) in w
            .iter()
            .zip(["1 polygon ", "8 ", "2 ", "3 ", "4 ", "5 ", "6 ", "7 "])
        {
            assert!(s.starts_with(n), "{s}");
        }
        assert!(w[0].contains("was split"));
        assert!(w[5].contains("holds boundary vertices fixed"), "{}", w[5]);
        // boundary edges with seams: one sentence, which says the seams are welded
        r.seam_vertices = 9;
        let w = r.warnings();
        assert_eq!(w.len(), 8);
        assert!(
            w[5].starts_with("5 boundary edges, and 9 of their vertices lie exactly on")
                && w[5].contains("weld"),
            "{}",
            w[5]
        );
    }
}
