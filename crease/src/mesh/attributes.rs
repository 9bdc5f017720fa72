//! What a mesh file carried beside positions and triangles, kept so that writing the mesh back
//! loses nothing.
//!
//! Each format keeps its own data in its own terms (see [`ObjAttributes`], [`OffAttributes`],
//! [`PlyAttributes`], [`StlAttributes`] for exactly what); the writer of the same format writes it
//! all back with the mesh's current positions, and recomputes stored vertex normals from the new
//! geometry. Writing into another format keeps what that format can hold (vertex colours, which
//! OBJ, OFF and PLY all hold) and [`Attributes::conversion_warnings`] names the rest, which is
//! dropped.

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
        match self {
            Attributes::Obj(a) => a.describe(num_vertices),
            Attributes::Off(a) => a.describe(num_vertices),
            Attributes::Ply(a) => a.describe(),
            Attributes::Stl(a) => a.describe(),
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
        let colours = format != Format::Stl && self.vertex_colours(num_vertices).is_some();
        let dropped: Vec<String> = self
            .describe(num_vertices)
            .into_iter()
            .filter(|d| !(colours && d == "vertex colours"))
            .collect();
        if !dropped.is_empty() {
            w.push(format!(
                "{} cannot carry what the {} input had: dropped {}{}",
                format.extension().to_ascii_uppercase(),
                self.format().extension().to_ascii_uppercase(),
                dropped.join(", "),
                if colours { "; vertex colours kept" } else { "" }
            ));
        }
        w
    }
}
