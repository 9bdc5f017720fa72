//! What a mesh file carried beside positions and triangles, kept so that writing the mesh back
//! loses nothing.
//!
//! Each format keeps its own data in its own terms (see [`ObjAttributes`], [`OffAttributes`],
//! [`PlyAttributes`], [`StlAttributes`] for exactly what); the writer of the same format writes it
//! all back with the mesh's current positions, and recomputes stored vertex normals from the new
//! geometry. Writing into another format keeps the per-vertex data that OBJ, OFF and PLY all
//! hold: vertex colours, and vertex normals (recomputed from the new geometry, one per vertex:
//! OBJ `vn` with `f a//a …`, OFF `NOFF`, PLY `float nx ny nz`) and per-vertex texture
//! coordinates (OBJ `vt` with `f a/a …`, OFF `ST…OFF`, PLY `float texture_u texture_v`).
//! [`Attributes::conversion_warnings`] names the rest, which is dropped.
//!
//! OFF and PLY colours hold an alpha channel; OBJ colours (`v x y z r g b`) do not. Colours with
//! an alpha below 1 (255) at some vertex lose it when written as OBJ, and the warning says so
//! ("vertex colours kept without their alpha"); an alpha that is 1 everywhere is what OBJ
//! colours mean, so dropping it loses nothing and is not mentioned.

pub use super::io::obj::ObjAttributes;
pub use super::io::off::OffAttributes;
pub use super::io::ply::{PlyAttributes, PlyProperty};
pub use super::io::stl::StlAttributes;

use super::io::{Encoding, Format};

/// File data carried by a [`crate::Mesh`] read from a file, by format.
#[derive(Debug, Clone, PartialEq)]
pub enum Attributes {
    /// From an OBJ file.
    Obj(ObjAttributes),
    /// From an OFF file.
    Off(OffAttributes),
    /// From a PLY file.
    Ply(PlyAttributes),
    /// From a binary STL file.
    Stl(StlAttributes),
}

impl Attributes {
    /// The format the data came from.
    pub fn format(&self) -> Format {
        match self {
            Attributes::Obj(_) => Format::Obj,
            Attributes::Off(_) => Format::Off,
            Attributes::Ply(_) => Format::Ply,
            Attributes::Stl(_) => Format::Stl,
        }
    }

    /// What the data holds, as phrases for messages ("3225 texture coordinates (vt) …").
    pub fn describe(&self, num_vertices: usize) -> Vec<String> {
        self.describe_except(num_vertices, Carried::NOTHING)
    }

    /// [`Attributes::describe`] without the vertex colours and normals that `carried` says
    /// another format takes over.
    fn describe_except(&self, num_vertices: usize, carried: Carried) -> Vec<String> {
        match self {
            Attributes::Obj(a) => a.describe_except(num_vertices, carried),
            Attributes::Off(a) => a.describe_except(num_vertices, carried),
            Attributes::Ply(a) => a.describe_except(carried),
            Attributes::Stl(a) => a.describe(),
        }
    }

    /// What writing this data as `format` carries over from the input's format (nothing when
    /// the format is the same: its own writer keeps everything).
    pub fn carried_to(&self, num_vertices: usize, format: Format) -> Carried {
        if self.format() == format || format == Format::Stl {
            return Carried::NOTHING;
        }
        let colours = self.vertex_colours(num_vertices);
        Carried {
            colours: colours.is_some(),
            translucent: colours.as_deref().is_some_and(translucent),
            normals: self.has_vertex_normals(),
            texcoords: self.vertex_texcoords(num_vertices).is_some(),
        }
    }

    /// Vertex colours (RGBA, 0–1), if the file had one per vertex.
    pub fn vertex_colours(&self, num_vertices: usize) -> Option<Vec<[f32; 4]>> {
        match self {
            Attributes::Obj(a) => a.vertex_colours(num_vertices),
            Attributes::Off(a) => a.vertex_colours(num_vertices),
            Attributes::Ply(a) => a.vertex_colours(),
            Attributes::Stl(_) => None,
        }
    }

    /// Per-vertex texture coordinates `(u, v)`, if the file had one pair per vertex: PLY
    /// `texture_u texture_v` (or `u v`, `s t`, `texture_s texture_t`), OFF with the `ST`
    /// keyword, OBJ when its `vt` are per vertex (no seams: [`ObjAttributes::vertex_texcoords`]).
    pub fn vertex_texcoords(&self, num_vertices: usize) -> Option<Vec<[f64; 2]>> {
        match self {
            Attributes::Obj(a) => a.vertex_texcoords().map(<[_]>::to_vec),
            Attributes::Stl(_) => None,
            Attributes::Off(a) => a.vertex_texcoords(num_vertices),
            Attributes::Ply(a) => a.vertex_texcoords(),
        }
    }

    /// The file's named per-vertex scalars beside positions and normals, one value per vertex,
    /// as read (a PLY `uchar red` stays 0–255): every scalar property of a PLY file's vertex
    /// element but `x y z nx ny nz` (colours and texture coordinates among them, also given
    /// by [`Attributes::vertex_colours`] and [`Attributes::vertex_texcoords`]). OBJ, OFF and
    /// STL files name none.
    pub fn vertex_scalars(&self, num_vertices: usize) -> Vec<(String, Vec<f64>)> {
        match self {
            Attributes::Ply(a) => a
                .scalars("vertex")
                .into_iter()
                .filter(|(_, v)| v.len() == num_vertices)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The names among [`Attributes::vertex_scalars`] that hold the colours and texture
    /// coordinates [`Attributes::vertex_colours`] and [`Attributes::vertex_texcoords`] give
    /// (PLY only: other formats name none).
    pub fn colour_and_texcoord_names(&self) -> Vec<String> {
        match self {
            Attributes::Ply(a) => a.colour_and_texcoord_names(),
            _ => Vec::new(),
        }
    }

    /// The file's named per-triangle scalars, one value per face of the mesh: every scalar
    /// property of a PLY file's face element, a polygon's value on each triangle of its fan
    /// ([`PlyAttributes::face_scalars`]); the 16-bit `attribute` of each binary STL triangle.
    pub fn face_scalars(&self, num_faces: usize) -> Vec<(String, Vec<f64>)> {
        let all = match self {
            Attributes::Ply(a) => a.face_scalars(),
            Attributes::Stl(a) => vec![(
                "attribute".to_string(),
                a.triangle_attributes()
                    .iter()
                    .map(|&x| f64::from(x))
                    .collect(),
            )],
            _ => Vec::new(),
        };
        all.into_iter()
            .filter(|(_, v)| v.len() == num_faces)
            .collect()
    }

    /// Whether the file stored vertex normals (recomputed when the same format is written).
    pub fn has_vertex_normals(&self) -> bool {
        match self {
            Attributes::Obj(a) => a.normals() > 0,
            Attributes::Off(a) => {
                let k = a.keyword();
                k[..k.len().saturating_sub(3)].contains(&b'N')
            }
            Attributes::Ply(a) => a
                .properties()
                .iter()
                .any(|p| p.element == "vertex" && p.name == "nx"),
            Attributes::Stl(_) => false,
        }
    }

    /// The sentences that writing this data as `format` (`encoding`) calls for: normals
    /// recomputed, or what the target format cannot hold and is dropped. Empty when everything
    /// is written as it was.
    pub fn conversion_warnings(
        &self,
        num_vertices: usize,
        format: Format,
        encoding: Encoding,
    ) -> Vec<String> {
        let carried = self.carried_to(num_vertices, format);
        self.conversion_warnings_carrying(num_vertices, format, encoding, carried)
    }

    /// [`Attributes::conversion_warnings`] for a write that carries `carried` over (what
    /// [`Attributes::carried_to`] gives), for a caller that has found the data already.
    pub(crate) fn conversion_warnings_carrying(
        &self,
        num_vertices: usize,
        format: Format,
        encoding: Encoding,
        carried: Carried,
    ) -> Vec<String> {
        let mut w = Vec::new();
        let same = self.format() == format;
        if same {
            if format == Format::Stl && encoding == Encoding::Ascii {
                w.push(
                    "ascii STL cannot hold the 16-bit attribute of each triangle: dropped"
                        .to_string(),
                );
            }
            if self.has_vertex_normals() {
                w.push("vertex normals were recomputed from the new geometry".to_string());
            }
            return w;
        }
        if carried.normals {
            w.push("vertex normals were recomputed from the new geometry".to_string());
        }
        let mut dropped = self.describe_except(num_vertices, carried);
        let alpha_dropped = carried.colours && carried.translucent && format == Format::Obj;
        if alpha_dropped {
            dropped.insert(
                0,
                "the alpha channel of the vertex colours (OBJ colours are r g b)".to_string(),
            );
        }
        if !dropped.is_empty() {
            w.push(format!(
                "not converted from {} to {} and dropped: {}{}",
                self.format().extension().to_ascii_uppercase(),
                format.extension().to_ascii_uppercase(),
                dropped.join(", "),
                carried.kept_phrase(alpha_dropped)
            ));
        }
        w
    }
}

/// Whether some of `colours` (RGBA, 0–1) are not fully opaque: an alpha other than 1.
pub(crate) fn translucent(colours: &[[f32; 4]]) -> bool {
    colours.iter().any(|c| c[3] != 1.0)
}

/// The per-vertex data that a write into another format takes over from the input's
/// attributes ([`Attributes::carried_to`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Carried {
    /// Vertex colours.
    pub colours: bool,
    /// The vertex colours have an alpha other than 1 at some vertex: kept by OFF and PLY,
    /// dropped (with a warning) by OBJ, whose colours are `r g b`.
    pub translucent: bool,
    /// Vertex normals (written recomputed from the new geometry).
    pub normals: bool,
    /// Per-vertex texture coordinates ([`Attributes::vertex_texcoords`]).
    pub texcoords: bool,
}

impl Carried {
    /// Nothing carried over.
    pub const NOTHING: Carried = Carried {
        colours: false,
        translucent: false,
        normals: false,
        texcoords: false,
    };

    /// "; vertex colours, normals and texture coordinates kept", or "" when nothing is; with
    /// `alpha_dropped`, the colours are said to be kept without their alpha.
    fn kept_phrase(self, alpha_dropped: bool) -> String {
        let colours = if alpha_dropped {
            "colours (without their alpha)"
        } else {
            "colours"
        };
        if alpha_dropped && !self.normals && !self.texcoords {
            return "; vertex colours kept without their alpha".to_string();
        }
        let kept: Vec<&str> = [
            (self.colours, colours),
            (self.normals, "normals"),
            (self.texcoords, "texture coordinates"),
        ]
        .into_iter()
        .filter_map(|(k, name)| k.then_some(name))
        .collect();
        match kept.len() {
            0 => String::new(),
            1 => format!("; vertex {} kept", kept[0]),
            2 => format!("; vertex {} and {} kept", kept[0], kept[1]),
            _ => format!("; vertex {}, {} and {} kept", kept[0], kept[1], kept[2]),
        }
    }
}
