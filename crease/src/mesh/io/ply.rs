//! Polygon File Format (PLY): ascii, binary little-endian and binary big-endian.
//!
//! The header declares elements (`element <name> <count>`) and their properties
//! (`property <type> <name>` or `property list <count type> <item type> <name>`), with the types
//! `char uchar short ushort int uint float double` or their sized names `int8 … float64`.
//! The `vertex` element must have scalar `x`, `y`, `z` (any type, converted to `f64`); any other
//! vertex property (normals, colours, alpha, texture coordinates …) is skipped. The `face`
//! element's `vertex_indices` (or `vertex_index`, or else its only list) gives the polygons,
//! with any integer count and index types; polygons are fan-triangulated and other face
//! properties are skipped. Other elements (edges, materials, …) are read past and ignored.
//! Data before or after the declared elements' end (beyond trailing whitespace) is an error.
//!
//! Ascii values are read as a whitespace-separated stream (one element per line is usual but
//! not required); error positions are lines. Binary error positions are byte offsets from the
//! start of the file, header included.
//!
//! # What is kept ([`PlyAttributes`])
//! Every element and property, with its name, type and order, and every value, as read
//! (values are stored as `f64`, which holds every PLY scalar type exactly), plus the `comment` and
//! `obj_info` lines. The writer reproduces that header (in the encoding asked for) and those
//! values, with `x y z` from the mesh (in their original type, so `float` coordinates stay
//! `float`), the face lists from the mesh's faces as read (polygons stay polygons), and vertex
//! normals `nx ny nz`, where present, **recomputed** from the new geometry. This holds for
//! every PLY file, a plain one (only `x y z` and the face lists) too: the element order, the
//! property names (`vertex_index` stays `vertex_index`) and types (`float` stays `float`,
//! `list uchar int` stays `list uchar int`) and the comments are the input's. Coordinates of an
//! integer type that no longer hold integers (or `float` ones beyond its range) are written as
//! `double`, with a warning ([`super::write_warnings`]). A mesh that did not come from a PLY
//! file is written with `double x y z` and `list uchar uint vertex_indices`, binary
//! little-endian by default: positions read back bit-identical.

use super::error::{quote, Ctx, IoError, Location};
use super::input::{parse_f64, parse_i64, tokens, Input};
use super::{bounded_capacity, push_fan, push_uint, Converted, Encoding, Parsed};
use crate::mesh::{Attributes, Carried};
use crate::Mesh;
use glam::DVec3;
use std::io::{Read, Write};

/// One element of a PLY file as read: its declaration and the values of its non-derived
/// properties (see [`PlyAttributes`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct KeptElement {
    name: Vec<u8>,
    count: u64,
    props: Vec<Property>,
    /// Per property: taken from the mesh when written (x, y, z, nx, ny, nz, face indices).
    derived: Vec<Derived>,
    /// Non-derived values, record by record; a list gives its length and then its items.
    values: Vec<f64>,
    /// Vertex count of every polygon of the face element (empty when all are triangles).
    polygon_sizes: Vec<u32>,
}

/// Where a property's value comes from when the element is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Derived {
    Kept,
    Position(usize),
    Normal(usize),
    FaceIndices,
}

/// What a PLY file carried beside positions and triangles (see the module docs of
/// `mesh/io/ply.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlyAttributes {
    comments: Vec<Vec<u8>>,
    elements: Vec<KeptElement>,
}

/// That `rows` (if given) has one finite row per vertex, for [`PlyAttributes::from_columns`].
fn check_rows<T: Copy + Into<f64>, const K: usize>(
    what: &str,
    rows: Option<&[[T; K]]>,
    num_vertices: usize,
) -> Result<(), String> {
    let Some(rows) = rows else { return Ok(()) };
    if rows.len() != num_vertices {
        return Err(format!(
            "{what}: {} rows for {num_vertices} vertices",
            rows.len()
        ));
    }
    match rows
        .iter()
        .position(|r| r.iter().any(|&x| !x.into().is_finite()))
    {
        Some(i) => Err(format!("{what}: not finite at vertex {i}")),
        None => Ok(()),
    }
}

/// A property's declaration, for [`PlyAttributes::properties`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlyProperty {
    /// The element's name.
    pub element: String,
    /// The property's name.
    pub name: String,
    /// Its type as declared, e.g. `uchar` or `list uchar int`.
    pub kind: String,
}

fn type_name(s: Scalar) -> &'static str {
    match s {
        Scalar::I8 => "char",
        Scalar::U8 => "uchar",
        Scalar::I16 => "short",
        Scalar::U16 => "ushort",
        Scalar::I32 => "int",
        Scalar::U32 => "uint",
        Scalar::F32 => "float",
        Scalar::F64 => "double",
    }
}

impl PlyAttributes {
    /// Every property of every element, in header order.
    pub fn properties(&self) -> Vec<PlyProperty> {
        let mut out = Vec::new();
        for el in &self.elements {
            for p in &el.props {
                out.push(PlyProperty {
                    element: String::from_utf8_lossy(&el.name).into_owned(),
                    name: String::from_utf8_lossy(&p.name).into_owned(),
                    kind: match p.kind {
                        Kind::Scalar(s) => type_name(s).to_string(),
                        Kind::List(c, i) => format!("list {} {}", type_name(c), type_name(i)),
                    },
                });
            }
        }
        out
    }

    /// The `comment` and `obj_info` lines of the header.
    pub fn comments(&self) -> Vec<String> {
        self.comments
            .iter()
            .map(|c| String::from_utf8_lossy(c).into_owned())
            .collect()
    }

    /// The values of every non-derived property of `element`, record by record (a list gives
    /// its length, then its items); derived ones (`x y z`, `nx ny nz`, face indices) come from
    /// the mesh. `None` if there is no such element.
    pub fn kept_values(&self, element: &str) -> Option<&[f64]> {
        self.elements
            .iter()
            .find(|e| e.name == element.as_bytes())
            .map(|e| e.values.as_slice())
    }

    /// The values of the scalar property `name` of `element`, one per record (`None` if there
    /// is no such kept scalar property).
    pub fn scalar(&self, element: &str, name: &str) -> Option<Vec<f64>> {
        let el = self
            .elements
            .iter()
            .find(|e| e.name == element.as_bytes())?;
        let want = el.props.iter().position(|p| p.name == name.as_bytes())?;
        if !matches!(el.props[want].kind, Kind::Scalar(_)) || el.derived[want] != Derived::Kept {
            return None;
        }
        let mut out = Vec::with_capacity(el.count as usize);
        let mut at = 0;
        for _ in 0..el.count {
            for (i, p) in el.props.iter().enumerate() {
                if el.derived[i] != Derived::Kept {
                    continue;
                }
                match p.kind {
                    Kind::Scalar(_) => {
                        if i == want {
                            out.push(*el.values.get(at)?);
                        }
                        at += 1;
                    }
                    Kind::List(..) => at += 1 + *el.values.get(at)? as usize,
                }
            }
        }
        Some(out)
    }

    /// Every kept scalar property of `element` with its values, one per record, in header
    /// order (derived ones, `x y z nx ny nz`, and lists are not among them). Empty if there is
    /// no such element.
    pub fn scalars(&self, element: &str) -> Vec<(String, Vec<f64>)> {
        let Some(el) = self.elements.iter().find(|e| e.name == element.as_bytes()) else {
            return Vec::new();
        };
        let kept: Vec<usize> = (0..el.props.len())
            .filter(|&i| el.derived[i] == Derived::Kept)
            .collect();
        let scalar: Vec<usize> = kept
            .iter()
            .copied()
            .filter(|&i| matches!(el.props[i].kind, Kind::Scalar(_)))
            .collect();
        let cap = usize::try_from(el.count).unwrap_or(0);
        let mut columns: Vec<Vec<f64>> = vec![Vec::with_capacity(cap); scalar.len()];
        let mut at = 0;
        'records: for _ in 0..el.count {
            let mut column = 0;
            for &i in &kept {
                let Some(&value) = el.values.get(at) else {
                    break 'records;
                };
                match el.props[i].kind {
                    Kind::Scalar(_) => {
                        columns[column].push(value);
                        column += 1;
                        at += 1;
                    }
                    Kind::List(..) => at += 1 + value as usize,
                }
            }
        }
        scalar
            .into_iter()
            .zip(columns)
            .filter(|(_, c)| c.len() == cap)
            .map(|(i, c)| (String::from_utf8_lossy(&el.props[i].name).into_owned(), c))
            .collect()
    }

    /// The kept scalar properties of the face element (the one whose lists are the polygons),
    /// one value per triangle of the mesh: a polygon's value is repeated on each triangle of
    /// its fan (`k − 2` for a polygon of `k` vertices, in file order).
    pub fn face_scalars(&self) -> Vec<(String, Vec<f64>)> {
        let Some(el) = self
            .elements
            .iter()
            .find(|e| e.derived.contains(&Derived::FaceIndices))
        else {
            return Vec::new();
        };
        let name = String::from_utf8_lossy(&el.name).into_owned();
        let per_record = self.scalars(&name);
        if el.polygon_sizes.is_empty() {
            return per_record;
        }
        per_record
            .into_iter()
            .map(|(n, values)| {
                let tris = values
                    .iter()
                    .zip(&el.polygon_sizes)
                    .flat_map(|(&v, &k)| std::iter::repeat_n(v, (k as usize).saturating_sub(2)))
                    .collect();
                (n, tris)
            })
            .collect()
    }

    /// PLY data for a mesh of `num_vertices` vertices and `num_faces` triangles, made from
    /// columns of values, so that a mesh computed elsewhere can be written with them (through
    /// [`crate::Mesh::with_attributes`]). The vertex element is `double x y z`, then `uchar red
    /// green blue alpha` from `colours` (RGBA in 0–1, clamped, times 255, rounded), `double
    /// texture_u texture_v` from `texcoords`, then each of `vertex` as a `double` property; the
    /// face element `list uchar uint vertex_indices`, then each of `face` as a `double`
    /// property. Written as OBJ or OFF, the colours and texture coordinates carry over and the
    /// other columns are named as dropped.
    ///
    /// A property may hold NaN and infinities (a curvature undefined at the boundary): PLY
    /// writes and reads them.
    ///
    /// # Errors
    /// A sentence naming the column: a length that is not the vertex or face count, a name that
    /// is empty, holds white space, repeats, or is one of the names above, or colours or texture
    /// coordinates that are not finite.
    pub fn from_columns(
        num_vertices: usize,
        num_faces: usize,
        colours: Option<&[[f32; 4]]>,
        texcoords: Option<&[[f64; 2]]>,
        vertex: &[(String, Vec<f64>)],
        face: &[(String, Vec<f64>)],
    ) -> Result<PlyAttributes, String> {
        const TAKEN: [&str; 12] = [
            "x",
            "y",
            "z",
            "nx",
            "ny",
            "nz",
            "red",
            "green",
            "blue",
            "alpha",
            "texture_u",
            "texture_v",
        ];
        let check = |what: &str, cols: &[(String, Vec<f64>)], len: usize, taken: &[&str]| {
            let mut seen: Vec<&str> = Vec::new();
            for (name, values) in cols {
                if name.is_empty() || name.chars().any(|c| c.is_whitespace() || c.is_control()) {
                    return Err(format!(
                        "{what} property name {name:?} is not a PLY name (empty or with white space)"
                    ));
                }
                if taken.contains(&name.as_str()) || seen.contains(&name.as_str()) {
                    return Err(format!(
                        "{what} property `{name}` is given twice, or is a name the writer uses"
                    ));
                }
                seen.push(name);
                if values.len() != len {
                    let many = if what == "vertex" {
                        "vertices"
                    } else {
                        "faces"
                    };
                    return Err(format!(
                        "{what} property `{name}` has {} values for {len} {many}",
                        values.len()
                    ));
                }
            }
            Ok(())
        };
        check("vertex", vertex, num_vertices, &TAKEN)?;
        check("face", face, num_faces, &["vertex_indices"])?;
        check_rows("colours", colours, num_vertices)?;
        check_rows("texture coordinates", texcoords, num_vertices)?;
        let scalar = |name: &str, t: Scalar| Property {
            name: name.as_bytes().to_vec(),
            kind: Kind::Scalar(t),
        };
        let mut props = vec![
            scalar("x", Scalar::F64),
            scalar("y", Scalar::F64),
            scalar("z", Scalar::F64),
        ];
        let mut derived = vec![
            Derived::Position(0),
            Derived::Position(1),
            Derived::Position(2),
        ];
        if colours.is_some() {
            for n in ["red", "green", "blue", "alpha"] {
                props.push(scalar(n, Scalar::U8));
                derived.push(Derived::Kept);
            }
        }
        if texcoords.is_some() {
            for n in ["texture_u", "texture_v"] {
                props.push(scalar(n, Scalar::F64));
                derived.push(Derived::Kept);
            }
        }
        for (n, _) in vertex {
            props.push(scalar(n, Scalar::F64));
            derived.push(Derived::Kept);
        }
        let mut values = Vec::new();
        for v in 0..num_vertices {
            if let Some(c) = colours {
                values.extend(
                    c[v].iter()
                        .map(|x| (f64::from(*x).clamp(0.0, 1.0) * 255.0).round()),
                );
            }
            if let Some(t) = texcoords {
                values.extend_from_slice(&t[v]);
            }
            values.extend(vertex.iter().map(|(_, col)| col[v]));
        }
        let vertex_el = KeptElement {
            name: b"vertex".to_vec(),
            count: num_vertices as u64,
            props,
            derived,
            values,
            polygon_sizes: Vec::new(),
        };
        let mut props = vec![Property {
            name: b"vertex_indices".to_vec(),
            kind: Kind::List(Scalar::U8, Scalar::U32),
        }];
        let mut derived = vec![Derived::FaceIndices];
        for (n, _) in face {
            props.push(scalar(n, Scalar::F64));
            derived.push(Derived::Kept);
        }
        let mut values = Vec::with_capacity(num_faces * face.len());
        for f in 0..num_faces {
            values.extend(face.iter().map(|(_, col)| col[f]));
        }
        let face_el = KeptElement {
            name: b"face".to_vec(),
            count: num_faces as u64,
            props,
            derived,
            values,
            polygon_sizes: Vec::new(),
        };
        Ok(PlyAttributes {
            comments: Vec::new(),
            elements: vec![vertex_el, face_el],
        })
    }

    fn has_normals(&self) -> bool {
        self.elements
            .iter()
            .any(|e| e.derived.iter().any(|d| matches!(d, Derived::Normal(_))))
    }

    /// Vertex colours from `red green blue [alpha]` (or `r g b [a]`) vertex properties:
    /// integer types are scaled by their maximum, floats taken as 0–1.
    pub fn vertex_colours(&self) -> Option<Vec<[f32; 4]>> {
        let el = self.elements.iter().find(|e| e.name == b"vertex")?;
        let find = |names: [&str; 2]| {
            names.iter().find_map(|n| {
                let i = el.props.iter().position(|p| p.name == n.as_bytes())?;
                let Kind::Scalar(s) = el.props[i].kind else {
                    return None;
                };
                let max = match s {
                    Scalar::U8 => 255.0,
                    Scalar::U16 => 65535.0,
                    Scalar::I8 => 127.0,
                    Scalar::I16 => 32767.0,
                    Scalar::I32 => f64::from(i32::MAX),
                    Scalar::U32 => f64::from(u32::MAX),
                    Scalar::F32 | Scalar::F64 => 1.0,
                };
                Some((self.scalar("vertex", n)?, max))
            })
        };
        let r = find(["red", "r"])?;
        let g = find(["green", "g"])?;
        let b = find(["blue", "b"])?;
        let a = find(["alpha", "a"]);
        Some(
            (0..r.0.len())
                .map(|i| {
                    [
                        (r.0[i] / r.1) as f32,
                        (g.0[i] / g.1) as f32,
                        (b.0[i] / b.1) as f32,
                        a.as_ref().map_or(1.0, |a| (a.0[i] / a.1) as f32),
                    ]
                })
                .collect(),
        )
    }

    /// The names of the vertex properties that hold texture coordinates, if a pair of kept
    /// scalars does: `texture_u texture_v`, `u v`, `s t` or `texture_s texture_t`.
    fn texcoord_names(&self) -> Option<[&'static str; 2]> {
        TEXCOORD_NAMES
            .into_iter()
            .find(|[u, v]| self.scalar("vertex", u).is_some() && self.scalar("vertex", v).is_some())
    }

    /// The names of the vertex properties that [`PlyAttributes::vertex_colours`] and
    /// [`PlyAttributes::vertex_texcoords`] read, in header order (empty when they read none).
    pub fn colour_and_texcoord_names(&self) -> Vec<String> {
        let Some(el) = self.elements.iter().find(|e| e.name == b"vertex") else {
            return Vec::new();
        };
        let mut names: Vec<&str> = Vec::new();
        if self.vertex_colours().is_some() {
            for pair in [["red", "r"], ["green", "g"], ["blue", "b"], ["alpha", "a"]] {
                if let Some(n) = pair.iter().find(|n| self.scalar("vertex", n).is_some()) {
                    names.push(n);
                }
            }
        }
        if self.vertex_texcoords().is_some() {
            names.extend(self.texcoord_names().unwrap_or_default());
        }
        el.props
            .iter()
            .map(|p| String::from_utf8_lossy(&p.name).into_owned())
            .filter(|p| names.contains(&p.as_str()))
            .collect()
    }

    /// Per-vertex texture coordinates from the kept scalar properties `texture_u texture_v`, `u v`,
    /// `s t` or `texture_s texture_t` (the first of these pairs the file holds).
    pub fn vertex_texcoords(&self) -> Option<Vec<[f64; 2]>> {
        let [u, v] = self.texcoord_names()?;
        let (u, v) = (self.scalar("vertex", u)?, self.scalar("vertex", v)?);
        Some(u.into_iter().zip(v).map(|(a, b)| [a, b]).collect())
    }

    /// What this data holds, as phrases for messages.
    pub fn describe(&self) -> Vec<String> {
        self.describe_except(Carried::NOTHING)
    }

    /// [`PlyAttributes::describe`] without the vertex properties that `carried` says another
    /// format takes over (the colour properties, `nx ny nz`, the texture coordinates). The
    /// colours, normals and texture coordinates are named in plain words ("vertex colours"),
    /// the other properties by their names.
    pub(crate) fn describe_except(&self, carried: Carried) -> Vec<String> {
        let has_colours = self.vertex_colours().is_some();
        let uv = self.texcoord_names().unwrap_or_default();
        let mut d = Vec::new();
        for el in &self.elements {
            let name = String::from_utf8_lossy(&el.name);
            let is_vertex = el.name == b"vertex";
            let is_colour = |p: &Property| {
                is_vertex
                    && has_colours
                    && [
                        &b"red"[..],
                        b"green",
                        b"blue",
                        b"alpha",
                        b"r",
                        b"g",
                        b"b",
                        b"a",
                    ]
                    .contains(&p.name.as_slice())
            };
            let is_uv = |p: &Property| is_vertex && uv.iter().any(|n| n.as_bytes() == p.name);
            let mut named = |here: bool, carried: bool, phrase: &str| {
                if here && !carried {
                    d.push(phrase.to_string());
                }
            };
            let props = || el.props.iter().zip(&el.derived);
            named(
                props().any(|(p, _)| is_colour(p)),
                carried.colours,
                "vertex colours",
            );
            named(
                is_vertex && props().any(|(_, d)| matches!(d, Derived::Normal(_))),
                carried.normals,
                "vertex normals",
            );
            named(
                props().any(|(p, _)| is_uv(p)),
                carried.texcoords,
                "vertex texture coordinates",
            );
            let others: Vec<String> = props()
                .filter(|(_, d)| !matches!(d, Derived::Position(_) | Derived::FaceIndices))
                .filter(|(_, d)| !(is_vertex && matches!(d, Derived::Normal(_))))
                .filter(|(p, _)| !is_colour(p) && !is_uv(p))
                .map(|(p, _)| String::from_utf8_lossy(&p.name).into_owned())
                .collect();
            match el.name.as_slice() {
                b"vertex" | b"face" if !others.is_empty() => {
                    d.push(format!("{name} properties {}", others.join(" ")));
                }
                b"vertex" | b"face" => {}
                _ => d.push(format!("the '{name}' element ({} records)", el.count)),
            }
            if !el.polygon_sizes.is_empty() {
                d.push(format!(
                    "{} polygons (kept as polygons)",
                    el.polygon_sizes.iter().filter(|&&k| k > 3).count()
                ));
            }
        }
        if !self.comments.is_empty() {
            d.push(super::plural(
                self.comments.len(),
                "header comment",
                "header comments",
            ));
        }
        d
    }
}

/// Vertex property pairs read as texture coordinates, in order of preference.
const TEXCOORD_NAMES: [[&str; 2]; 4] = [
    ["texture_u", "texture_v"],
    ["u", "v"],
    ["s", "t"],
    ["texture_s", "texture_t"],
];

/// A PLY scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Scalar> {
        Some(match name {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }
}

fn arr<const N: usize>(b: &[u8]) -> [u8; N] {
    let mut a = [0u8; N];
    let n = N.min(b.len());
    a[..n].copy_from_slice(&b[..n]);
    a
}

/// Decodes a binary scalar as `f64` (`b` holds at least `t.size()` bytes).
fn decode_f64(t: Scalar, b: &[u8], big: bool) -> f64 {
    macro_rules! get {
        ($ty:ty, $n:literal) => {{
            let a = arr::<$n>(b);
            (if big {
                <$ty>::from_be_bytes(a)
            } else {
                <$ty>::from_le_bytes(a)
            }) as f64
        }};
    }
    match t {
        Scalar::I8 => get!(i8, 1),
        Scalar::U8 => get!(u8, 1),
        Scalar::I16 => get!(i16, 2),
        Scalar::U16 => get!(u16, 2),
        Scalar::I32 => get!(i32, 4),
        Scalar::U32 => get!(u32, 4),
        Scalar::F32 => get!(f32, 4),
        Scalar::F64 => get!(f64, 8),
    }
}

/// Decodes a binary integer scalar as `i64` (`t` is not a float type).
fn decode_int(t: Scalar, b: &[u8], big: bool) -> i64 {
    macro_rules! get {
        ($ty:ty, $n:literal) => {{
            let a = arr::<$n>(b);
            i64::from(if big {
                <$ty>::from_be_bytes(a)
            } else {
                <$ty>::from_le_bytes(a)
            })
        }};
    }
    match t {
        Scalar::I8 => get!(i8, 1),
        Scalar::U8 => get!(u8, 1),
        Scalar::I16 => get!(i16, 2),
        Scalar::U16 => get!(u16, 2),
        Scalar::I32 => get!(i32, 4),
        Scalar::U32 => get!(u32, 4),
        Scalar::F32 | Scalar::F64 => 0,
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

#[derive(Debug, Clone, PartialEq)]
struct Property {
    name: Vec<u8>,
    kind: Kind,
}

#[derive(Debug, Clone)]
struct Element {
    name: Vec<u8>,
    count: u64,
    props: Vec<Property>,
}

/// What an element is used for.
enum Role {
    /// Vertex: indices of the x, y, z properties.
    Vertex([usize; 3]),
    /// Face: index of the vertex list property.
    Face(usize),
    Skip,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    comments: Vec<Vec<u8>>,
}

fn read_header<R: Read>(input: &mut Input<R>, ctx: &Ctx) -> Result<Header, IoError> {
    let eof = |last_line: u64| {
        ctx.truncated(
            Location::Line(last_line + 1),
            "the header (no 'end_header' line)",
        )
    };
    let io = |e| ctx.io("cannot read", e);
    let (ln, first) = input.next_line().map_err(io)?.ok_or_else(|| eof(0))?;
    if tokens(first).next() != Some(b"ply") {
        return Err(ctx.syntax(
            Location::Line(ln),
            "not a PLY file (the first line must be 'ply')",
        ));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut comments: Vec<Vec<u8>> = Vec::new();
    loop {
        let last = input.line();
        let Some((ln, line)) = input.next_line().map_err(io)? else {
            return Err(eof(last));
        };
        let at = Location::Line(ln);
        let t: Vec<&[u8]> = tokens(line).collect();
        match t.first().copied() {
            None => {}
            Some(b"comment") | Some(b"obj_info") => comments.push(line.to_vec()),
            Some(b"end_header") => break,
            Some(b"format") => {
                encoding = Some(match t.get(1).copied() {
                    Some(b"ascii") => Encoding::Ascii,
                    Some(b"binary_little_endian") => Encoding::BinaryLittleEndian,
                    Some(b"binary_big_endian") => Encoding::BinaryBigEndian,
                    other => {
                        return Err(ctx.syntax(
                            at,
                            format!(
                                "unknown PLY format '{}' (expected ascii, binary_little_endian \
                                 or binary_big_endian)",
                                quote(other.unwrap_or_default())
                            ),
                        ))
                    }
                });
            }
            Some(b"element") => {
                let (Some(name), Some(count)) = (t.get(1), t.get(2)) else {
                    return Err(ctx.syntax(at, "an element line needs a name and a count"));
                };
                let count = super::input::parse_u64(count)
                    .ok_or_else(|| ctx.number(at, count, "an element count"))?;
                elements.push(Element {
                    name: name.to_vec(),
                    count,
                    props: Vec::new(),
                });
            }
            Some(b"property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(ctx.syntax(at, "a property before any element"));
                };
                let ty = |i: usize| -> Result<Scalar, IoError> {
                    let name = t.get(i).copied().unwrap_or_default();
                    Scalar::parse(name).ok_or_else(|| {
                        ctx.syntax(at, format!("unknown property type '{}'", quote(name)))
                    })
                };
                let prop = if t.get(1).copied() == Some(b"list") {
                    let (ct, it) = (ty(2)?, ty(3)?);
                    if ct.is_float() {
                        return Err(ctx.syntax(at, "a list's count type must be an integer type"));
                    }
                    let name = t
                        .get(4)
                        .ok_or_else(|| ctx.syntax(at, "a property needs a name"))?;
                    Property {
                        name: name.to_vec(),
                        kind: Kind::List(ct, it),
                    }
                } else {
                    let s = ty(1)?;
                    let name = t
                        .get(2)
                        .ok_or_else(|| ctx.syntax(at, "a property needs a name"))?;
                    Property {
                        name: name.to_vec(),
                        kind: Kind::Scalar(s),
                    }
                };
                el.props.push(prop);
            }
            Some(other) => {
                return Err(ctx.syntax(at, format!("unknown PLY header keyword '{}'", quote(other))))
            }
        }
    }
    let encoding = encoding.ok_or_else(|| {
        ctx.syntax(
            Location::Line(input.line()),
            "the header has no 'format' line",
        )
    })?;
    Ok(Header {
        encoding,
        elements,
        comments,
    })
}

fn role(el: &Element, ctx: &Ctx, at: Location) -> Result<Role, IoError> {
    match el.name.as_slice() {
        b"vertex" => {
            let mut xyz = [0usize; 3];
            for (slot, axis) in xyz.iter_mut().zip([b"x", b"y", b"z"]) {
                *slot = el
                    .props
                    .iter()
                    .position(|p| p.name == axis && matches!(p.kind, Kind::Scalar(_)))
                    .ok_or_else(|| {
                        ctx.syntax(
                            at,
                            format!(
                                "the vertex element has no scalar '{}' property",
                                char::from(axis[0])
                            ),
                        )
                    })?;
            }
            Ok(Role::Vertex(xyz))
        }
        b"face" => {
            let named = el.props.iter().position(|p| {
                matches!(p.kind, Kind::List(..))
                    && (p.name == b"vertex_indices" || p.name == b"vertex_index")
            });
            let lists: Vec<usize> = (0..el.props.len())
                .filter(|&i| matches!(el.props[i].kind, Kind::List(..)))
                .collect();
            let i = named
                .or(if lists.len() == 1 {
                    Some(lists[0])
                } else {
                    None
                })
                .ok_or_else(|| {
                    ctx.syntax(at, "the face element has no 'vertex_indices' list property")
                })?;
            if let Kind::List(_, it) = el.props[i].kind {
                if it.is_float() {
                    return Err(ctx.syntax(at, "face vertex indices must have an integer type"));
                }
            }
            Ok(Role::Face(i))
        }
        _ => Ok(Role::Skip),
    }
}

/// Accumulates vertices and faces while the elements are read.
struct Sink {
    positions: Vec<DVec3>,
    faces: Vec<[u32; 3]>,
    poly: Vec<u32>,
    polygons: usize,
    /// Vertex count declared in the header (face indices are checked against it).
    nv: u64,
    /// Kept values of the element being read.
    values: Vec<f64>,
    /// Polygon sizes of the face element (filled once a polygon is met).
    sizes: Vec<u32>,
}

impl Sink {
    fn vertex(&mut self, ctx: &Ctx, at: Location, p: [f64; 3]) -> Result<(), IoError> {
        for c in p {
            if !c.is_finite() {
                return Err(ctx.non_finite(at, self.positions.len(), c));
            }
        }
        self.positions.push(DVec3::from_array(p));
        Ok(())
    }

    fn index(&mut self, ctx: &Ctx, at: Location, idx: i64) -> Result<(), IoError> {
        if idx < 0 || idx as u64 >= self.nv {
            return Err(ctx.out_of_range(
                at,
                idx,
                format!("the header declares {} vertices, numbered from 0", self.nv),
            ));
        }
        self.poly.push(idx as u32);
        Ok(())
    }

    fn end_face(&mut self, index: u64) {
        let k = self.poly.len();
        if k > 3 && self.sizes.is_empty() {
            self.sizes = vec![3; index as usize];
            self.sizes.push(k as u32);
        } else if !self.sizes.is_empty() {
            self.sizes.push(k as u32);
        }
        self.polygons += usize::from(push_fan(&mut self.faces, &self.poly));
        self.poly.clear();
    }
}

pub(super) fn read<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    size: Option<u64>,
) -> Result<Parsed, IoError> {
    let header = read_header(input, ctx)?;
    let at_header = Location::Line(input.line());
    let mut roles = Vec::new();
    for el in &header.elements {
        roles.push(role(el, ctx, at_header)?);
    }
    let nv = header
        .elements
        .iter()
        .zip(&roles)
        .find(|(_, r)| matches!(r, Role::Vertex(_)))
        .map_or(0, |(e, _)| e.count);
    if nv > u64::from(u32::MAX) {
        return Err(IoError::TooManyVertices {
            file: ctx.file.clone(),
            count: nv,
        });
    }
    let binary = header.encoding != Encoding::Ascii;
    let rest = size.map(|s| s.saturating_sub(input.offset()));
    let mut sink = Sink {
        positions: Vec::new(),
        faces: Vec::new(),
        poly: Vec::new(),
        polygons: 0,
        nv,
        values: Vec::new(),
        sizes: Vec::new(),
    };
    for (el, role) in header.elements.iter().zip(&roles) {
        let min_bytes = if binary {
            el.props
                .iter()
                .map(|p| match p.kind {
                    Kind::Scalar(s) => s.size(),
                    Kind::List(c, _) => c.size(),
                })
                .sum::<usize>() as u64
        } else {
            2 * el.props.len() as u64
        };
        match role {
            Role::Vertex(_) => sink
                .positions
                .reserve_exact(bounded_capacity(el.count, rest, min_bytes)),
            Role::Face(_) => sink
                .faces
                .reserve_exact(bounded_capacity(el.count, rest, min_bytes)),
            Role::Skip => {}
        }
    }
    let derived: Vec<Vec<Derived>> = header
        .elements
        .iter()
        .zip(&roles)
        .map(|(el, role)| derived_of(el, role))
        .collect();
    let kept = if binary {
        read_binary(input, ctx, &header, &roles, &derived, &mut sink)?
    } else {
        read_ascii(input, ctx, &header, &roles, &derived, &mut sink)?
    };
    // Every PLY file carries its header, a plain one (`x y z` and the face lists only) too:
    // written back as PLY it keeps its element order, property names and types and comments.
    let attributes = Some(Attributes::Ply(PlyAttributes {
        comments: header.comments,
        elements: kept,
    }));
    Ok(Parsed {
        positions: sink.positions,
        faces: sink.faces,
        encoding: header.encoding,
        polygons_triangulated: sink.polygons,
        welded_vertices: 0,
        attributes,
    })
}

/// Which properties of `el` are taken from the mesh when it is written.
fn derived_of(el: &Element, role: &Role) -> Vec<Derived> {
    el.props
        .iter()
        .enumerate()
        .map(|(i, p)| match role {
            Role::Vertex(xyz) => {
                if let Some(k) = xyz.iter().position(|&x| x == i) {
                    Derived::Position(k)
                } else if let (Some(k), Kind::Scalar(_)) = (
                    [&b"nx"[..], b"ny", b"nz"].iter().position(|n| p.name == *n),
                    p.kind,
                ) {
                    Derived::Normal(k)
                } else {
                    Derived::Kept
                }
            }
            Role::Face(f) if *f == i => Derived::FaceIndices,
            _ => Derived::Kept,
        })
        .collect()
}

/// Moves the values and polygon sizes gathered for `el` into a kept element.
fn keep(el: &Element, derived: &[Derived], sink: &mut Sink, is_face: bool) -> KeptElement {
    KeptElement {
        name: el.name.clone(),
        count: el.count,
        props: el.props.clone(),
        derived: derived.to_vec(),
        values: std::mem::take(&mut sink.values),
        polygon_sizes: if is_face {
            std::mem::take(&mut sink.sizes)
        } else {
            Vec::new()
        },
    }
}

fn what(el: &Element, i: u64) -> String {
    format!(
        "{} {} of {}",
        String::from_utf8_lossy(&el.name),
        i + 1,
        el.count
    )
}

fn read_binary<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    header: &Header,
    roles: &[Role],
    derived: &[Vec<Derived>],
    sink: &mut Sink,
) -> Result<Vec<KeptElement>, IoError> {
    let big = header.encoding == Encoding::BinaryBigEndian;
    let io = |e| ctx.io("cannot read", e);
    let mut kept = Vec::new();
    for ((el, role), der) in header.elements.iter().zip(roles).zip(derived) {
        let is_face = matches!(role, Role::Face(_));
        if el.props.is_empty() {
            kept.push(keep(el, der, sink, is_face));
            continue;
        }
        // Byte offsets and types of the kept scalars of a fixed-size record.
        let mut kept_scalars: Vec<(usize, Scalar)> = Vec::new();
        let mut off = 0;
        for (p, d) in el.props.iter().zip(der) {
            if let Kind::Scalar(s) = p.kind {
                if *d == Derived::Kept {
                    kept_scalars.push((off, s));
                }
                off += s.size();
            }
        }
        let fixed: Option<usize> = el
            .props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => Some(s.size()),
                Kind::List(..) => None,
            })
            .sum();
        match (role, fixed) {
            (Role::Vertex(xyz), Some(record)) => {
                // Byte offsets and types of x, y, z within the fixed-size record.
                let mut offs = [(0usize, Scalar::F32); 3];
                for (k, &pi) in xyz.iter().enumerate() {
                    let off: usize = el.props[..pi]
                        .iter()
                        .map(|p| match p.kind {
                            Kind::Scalar(s) => s.size(),
                            Kind::List(..) => 0,
                        })
                        .sum();
                    if let Kind::Scalar(s) = el.props[pi].kind {
                        offs[k] = (off, s);
                    }
                }
                for i in 0..el.count {
                    let at = input.offset();
                    let b = input
                        .take(record)
                        .map_err(io)?
                        .ok_or_else(|| ctx.truncated(Location::Byte(at), what(el, i)))?;
                    let p = offs.map(|(o, s)| decode_f64(s, &b[o..], big));
                    for &(o, s) in &kept_scalars {
                        sink.values.push(decode_f64(s, &b[o..], big));
                    }
                    sink.vertex(ctx, Location::Byte(at), p)?;
                }
            }
            (Role::Skip, Some(record)) => {
                sink.values.reserve(el.count as usize * kept_scalars.len());
                for i in 0..el.count {
                    let at = input.offset();
                    let b = input
                        .take(record)
                        .map_err(io)?
                        .ok_or_else(|| ctx.truncated(Location::Byte(at), what(el, i)))?;
                    for &(o, s) in &kept_scalars {
                        sink.values.push(decode_f64(s, &b[o..], big));
                    }
                }
            }
            _ => {
                // General path: property by property (lists, or a vertex element with lists).
                for i in 0..el.count {
                    let start = input.offset();
                    let mut p = [0.0; 3];
                    for (pi, prop) in el.props.iter().enumerate() {
                        let at = input.offset();
                        let trunc = || ctx.truncated(Location::Byte(at), what(el, i));
                        match prop.kind {
                            Kind::Scalar(s) => {
                                let b = input.take(s.size()).map_err(io)?.ok_or_else(trunc)?;
                                if let Role::Vertex(xyz) = role {
                                    for k in 0..3 {
                                        if xyz[k] == pi {
                                            p[k] = decode_f64(s, b, big);
                                        }
                                    }
                                }
                                if der[pi] == Derived::Kept {
                                    sink.values.push(decode_f64(s, b, big));
                                }
                            }
                            Kind::List(ct, it) => {
                                let b = input.take(ct.size()).map_err(io)?.ok_or_else(trunc)?;
                                let n = decode_int(ct, b, big);
                                if n < 0 {
                                    return Err(ctx.syntax(
                                        Location::Byte(at),
                                        format!("negative list length {n}"),
                                    ));
                                }
                                let is_face = der[pi] == Derived::FaceIndices;
                                if is_face && n < 3 {
                                    return Err(ctx.too_small(Location::Byte(start), n as usize));
                                }
                                let at_items = input.offset();
                                let bytes =
                                    (n as usize).checked_mul(it.size()).ok_or_else(|| {
                                        ctx.truncated(Location::Byte(at_items), what(el, i))
                                    })?;
                                let items = input.take(bytes).map_err(io)?.ok_or_else(|| {
                                    ctx.truncated(Location::Byte(at_items), what(el, i))
                                })?;
                                if is_face {
                                    sink.poly.clear();
                                    for c in items.chunks_exact(it.size()) {
                                        let idx = decode_int(it, c, big);
                                        sink.index(ctx, Location::Byte(start), idx)?;
                                    }
                                    sink.end_face(i);
                                } else {
                                    sink.values.push(n as f64);
                                    for c in items.chunks_exact(it.size()) {
                                        sink.values.push(decode_f64(it, c, big));
                                    }
                                }
                            }
                        }
                    }
                    if let Role::Vertex(_) = role {
                        sink.vertex(ctx, Location::Byte(start), p)?;
                    }
                }
            }
        }
        kept.push(keep(el, der, sink, is_face));
    }
    let at = input.offset();
    let (extra, blank) = input.drain().map_err(io)?;
    if extra > 0 && !blank {
        return Err(ctx.mismatch(
            Location::Byte(at),
            format!("{extra} bytes after the last element declared in the header"),
        ));
    }
    Ok(kept)
}

/// Whitespace-separated values of an ascii PLY body, across lines.
struct AsciiValues<'a, R> {
    input: &'a mut Input<R>,
    line: Vec<u8>,
    pos: usize,
    ln: u64,
}

impl<R: Read> AsciiValues<'_, R> {
    /// The next value and its line, `None` at the end of the file.
    fn next(&mut self, ctx: &Ctx) -> Result<Option<(u64, &[u8])>, IoError> {
        let is_ws = |b: u8| matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c);
        loop {
            while self.pos < self.line.len() && is_ws(self.line[self.pos]) {
                self.pos += 1;
            }
            if self.pos < self.line.len() {
                break;
            }
            match self
                .input
                .next_line()
                .map_err(|e| ctx.io("cannot read", e))?
            {
                None => return Ok(None),
                Some((ln, l)) => {
                    self.line.clear();
                    self.line.extend_from_slice(l);
                    self.pos = 0;
                    self.ln = ln;
                }
            }
        }
        let lo = self.pos;
        while self.pos < self.line.len() && !is_ws(self.line[self.pos]) {
            self.pos += 1;
        }
        Ok(Some((self.ln, &self.line[lo..self.pos])))
    }
}

fn read_ascii<R: Read>(
    input: &mut Input<R>,
    ctx: &Ctx,
    header: &Header,
    roles: &[Role],
    derived: &[Vec<Derived>],
    sink: &mut Sink,
) -> Result<Vec<KeptElement>, IoError> {
    let mut kept = Vec::new();
    let mut values = AsciiValues {
        input,
        line: Vec::new(),
        pos: 0,
        ln: 0,
    };
    for ((el, role), der) in header.elements.iter().zip(roles).zip(derived) {
        let el_is_face = matches!(role, Role::Face(_));
        if el.props.is_empty() {
            kept.push(keep(el, der, sink, el_is_face));
            continue;
        }
        for i in 0..el.count {
            let mut p = [0.0; 3];
            let mut start = None;
            for (pi, prop) in el.props.iter().enumerate() {
                let next_line = values.ln + 1;
                let trunc = || ctx.truncated(Location::Line(next_line), what(el, i));
                match prop.kind {
                    Kind::Scalar(_) => {
                        let (ln, tok) = values.next(ctx)?.ok_or_else(trunc)?;
                        start.get_or_insert(ln);
                        if let Role::Vertex(xyz) = role {
                            if let Some(k) = xyz.iter().position(|&x| x == pi) {
                                p[k] = parse_f64(tok).ok_or_else(|| {
                                    ctx.number(Location::Line(ln), tok, "a coordinate")
                                })?;
                            }
                        }
                        if der[pi] == Derived::Kept {
                            let x = parse_f64(tok).ok_or_else(|| {
                                ctx.number(Location::Line(ln), tok, "a property value")
                            })?;
                            sink.values.push(x);
                        }
                    }
                    Kind::List(_, _) => {
                        let (ln, tok) = values.next(ctx)?.ok_or_else(trunc)?;
                        start.get_or_insert(ln);
                        let at = Location::Line(ln);
                        let n = super::input::parse_u64(tok)
                            .ok_or_else(|| ctx.number(at, tok, "a list length"))?;
                        let is_face = der[pi] == Derived::FaceIndices;
                        if is_face && n < 3 {
                            return Err(ctx.too_small(at, n as usize));
                        }
                        if is_face {
                            sink.poly.clear();
                        } else {
                            sink.values.push(n as f64);
                        }
                        for _ in 0..n {
                            let next_line = values.ln + 1;
                            let (ln, tok) = values.next(ctx)?.ok_or_else(|| {
                                ctx.truncated(Location::Line(next_line), what(el, i))
                            })?;
                            if is_face {
                                let at = Location::Line(ln);
                                let idx = parse_i64(tok)
                                    .ok_or_else(|| ctx.number(at, tok, "a vertex index"))?;
                                sink.index(ctx, at, idx)?;
                            } else {
                                let at = Location::Line(ln);
                                let x = parse_f64(tok)
                                    .ok_or_else(|| ctx.number(at, tok, "a list item"))?;
                                sink.values.push(x);
                            }
                        }
                        if is_face {
                            sink.end_face(i);
                        }
                    }
                }
            }
            if let Role::Vertex(_) = role {
                sink.vertex(ctx, Location::Line(start.unwrap_or(values.ln)), p)?;
            }
        }
        kept.push(keep(el, der, sink, el_is_face));
    }
    if let Some((ln, _)) = values.next(ctx)? {
        return Err(ctx.mismatch(
            Location::Line(ln),
            "more values after the last element declared in the header",
        ));
    }
    Ok(kept)
}

/// Buffered little helper: flushes `buf` to `w` when it grows past 64 KiB.
fn flush_if_full(w: &mut dyn Write, buf: &mut Vec<u8>) -> std::io::Result<()> {
    if buf.len() >= 1 << 16 {
        w.write_all(buf)?;
        buf.clear();
    }
    Ok(())
}

/// Appends `v` as PLY type `t`, in `encoding` (ascii values are followed by a space).
fn put(buf: &mut Vec<u8>, fbuf: &mut ryu::Buffer, t: Scalar, v: f64, encoding: Encoding) {
    let big = encoding == Encoding::BinaryBigEndian;
    macro_rules! bin {
        ($x:expr) => {
            if big {
                buf.extend_from_slice(&$x.to_be_bytes())
            } else {
                buf.extend_from_slice(&$x.to_le_bytes())
            }
        };
    }
    if encoding == Encoding::Ascii {
        match t {
            Scalar::F32 => buf.extend_from_slice(fbuf.format(v as f32).as_bytes()),
            Scalar::F64 => buf.extend_from_slice(fbuf.format(v).as_bytes()),
            _ => {
                let i = v as i64;
                if i < 0 {
                    buf.push(b'-');
                }
                push_uint(buf, i.unsigned_abs());
            }
        }
        buf.push(b' ');
        return;
    }
    match t {
        Scalar::I8 => bin!(v as i8),
        Scalar::U8 => bin!(v as u8),
        Scalar::I16 => bin!(v as i16),
        Scalar::U16 => bin!(v as u16),
        Scalar::I32 => bin!(v as i32),
        Scalar::U32 => bin!(v as u32),
        Scalar::F32 => bin!(v as f32),
        Scalar::F64 => bin!(v),
    }
}

fn end_record(buf: &mut Vec<u8>, encoding: Encoding) {
    if encoding == Encoding::Ascii {
        if buf.last() == Some(&b' ') {
            buf.pop();
        }
        buf.push(b'\n');
    }
}

fn format_line(encoding: Encoding) -> &'static str {
    match encoding {
        Encoding::Ascii => "ascii",
        Encoding::BinaryLittleEndian => "binary_little_endian",
        Encoding::BinaryBigEndian => "binary_big_endian",
    }
}

/// Writes `mesh` as PLY in `encoding`: with its PLY attributes, the input's header and values
/// (see the module docs); otherwise `double x y z`, with what `other` takes over from another
/// format (`float nx ny nz`, `uchar red green blue alpha`, `float texture_u texture_v`), and
/// `list uchar uint vertex_indices`.
pub(super) fn write(
    w: &mut dyn Write,
    mesh: &Mesh,
    encoding: Encoding,
    other: Converted,
) -> std::io::Result<()> {
    if let Some(Attributes::Ply(a)) = mesh.attributes() {
        return write_kept(w, mesh, a, encoding);
    }
    let colours = other.colours;
    let normal_props = if other.normals.is_some() {
        "property float nx\nproperty float ny\nproperty float nz\n"
    } else {
        ""
    };
    let colour_props = if colours.is_some() {
        "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
    } else {
        ""
    };
    let uv_props = if other.texcoords.is_some() {
        "property float texture_u\nproperty float texture_v\n"
    } else {
        ""
    };
    write!(
        w,
        "ply\nformat {} 1.0\ncomment written by crease\nelement vertex {}\n\
         property double x\nproperty double y\nproperty double z\n{normal_props}{colour_props}{uv_props}\
         element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        format_line(encoding),
        mesh.num_vertices(),
        mesh.num_faces()
    )?;
    let mut buf: Vec<u8> = Vec::with_capacity((1 << 16) + 128);
    let mut fbuf = ryu::Buffer::new();
    for (v, p) in mesh.positions().iter().enumerate() {
        for c in p.to_array() {
            put(&mut buf, &mut fbuf, Scalar::F64, c, encoding);
        }
        if let Some(n) = other.normals.and_then(|n| n.get(v)) {
            for c in n.to_array() {
                put(&mut buf, &mut fbuf, Scalar::F32, c, encoding);
            }
        }
        if let Some(c) = colours.and_then(|c| c.get(v)) {
            for x in c {
                let q = (f64::from(*x).clamp(0.0, 1.0) * 255.0).round();
                put(&mut buf, &mut fbuf, Scalar::U8, q, encoding);
            }
        }
        if let Some(uv) = other.texcoords.and_then(|t| t.get(v)) {
            for x in uv {
                put(&mut buf, &mut fbuf, Scalar::F32, *x, encoding);
            }
        }
        end_record(&mut buf, encoding);
        flush_if_full(w, &mut buf)?;
    }
    for f in mesh.faces_as_read().iter() {
        put(&mut buf, &mut fbuf, Scalar::U8, 3.0, encoding);
        for &v in f {
            put(&mut buf, &mut fbuf, Scalar::U32, f64::from(v), encoding);
        }
        end_record(&mut buf, encoding);
        flush_if_full(w, &mut buf)?;
    }
    w.write_all(&buf)
}

/// The type the input gave the coordinates, when it cannot hold those of `mesh` and they are
/// written as `double` instead: an integer type and a coordinate that is not an integer in its
/// range, or `float` and a coordinate beyond its range. `None` when the kept types hold them.
pub(super) fn widened_coordinates(mesh: &Mesh, a: &PlyAttributes) -> Option<&'static str> {
    let types: Vec<Scalar> = a
        .elements
        .iter()
        .flat_map(|el| el.props.iter().zip(&el.derived))
        .filter_map(|(p, d)| match (d, p.kind) {
            (Derived::Position(_), Kind::Scalar(t)) => Some(t),
            _ => None,
        })
        .collect();
    let holds = |t: Scalar, x: f64| match t {
        Scalar::F64 => true,
        Scalar::F32 => (x as f32).is_finite(),
        _ => {
            let (lo, hi) = range_of(t);
            x.fract() == 0.0 && x >= lo && x <= hi
        }
    };
    types
        .iter()
        .find(|&&t| {
            mesh.positions()
                .iter()
                .any(|p| p.to_array().iter().any(|&x| !holds(t, x)))
        })
        .map(|&t| type_name(t))
}

/// The range of an integer PLY type.
fn range_of(t: Scalar) -> (f64, f64) {
    match t {
        Scalar::I8 => (-128.0, 127.0),
        Scalar::U8 => (0.0, 255.0),
        Scalar::I16 => (-32768.0, 32767.0),
        Scalar::U16 => (0.0, 65535.0),
        Scalar::I32 => (f64::from(i32::MIN), f64::from(i32::MAX)),
        Scalar::U32 => (0.0, f64::from(u32::MAX)),
        Scalar::F32 | Scalar::F64 => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

fn write_kept(
    w: &mut dyn Write,
    mesh: &Mesh,
    a: &PlyAttributes,
    encoding: Encoding,
) -> std::io::Result<()> {
    // coordinates the input's type cannot hold are written as double (with a warning)
    let widen = widened_coordinates(mesh, a).is_some();
    let position_type = |d: &Derived, t: Scalar| match d {
        Derived::Position(_) if widen => Scalar::F64,
        _ => t,
    };
    let mut head: Vec<u8> = Vec::new();
    head.extend_from_slice(b"ply\nformat ");
    head.extend_from_slice(format_line(encoding).as_bytes());
    head.extend_from_slice(b" 1.0\n");
    for c in &a.comments {
        head.extend_from_slice(c);
        head.push(b'\n');
    }
    for el in &a.elements {
        head.extend_from_slice(b"element ");
        head.extend_from_slice(&el.name);
        head.push(b' ');
        push_uint(&mut head, el.count);
        head.push(b'\n');
        for (p, d) in el.props.iter().zip(&el.derived) {
            head.extend_from_slice(b"property ");
            match p.kind {
                Kind::Scalar(t) => {
                    head.extend_from_slice(type_name(position_type(d, t)).as_bytes())
                }
                Kind::List(c, i) => {
                    head.extend_from_slice(b"list ");
                    head.extend_from_slice(type_name(c).as_bytes());
                    head.push(b' ');
                    head.extend_from_slice(type_name(i).as_bytes());
                }
            }
            head.push(b' ');
            head.extend_from_slice(&p.name);
            head.push(b'\n');
        }
    }
    head.extend_from_slice(b"end_header\n");
    w.write_all(&head)?;
    let normals = if a.has_normals() {
        super::unit_vertex_normals(mesh)
    } else {
        Vec::new()
    };
    let faces = mesh.faces_as_read();
    let mut buf: Vec<u8> = Vec::with_capacity((1 << 16) + 128);
    let mut fbuf = ryu::Buffer::new();
    let positions = mesh.positions();
    for el in &a.elements {
        let mut at = 0usize; // cursor into el.values
        let mut tri = 0usize; // cursor into faces
        for r in 0..el.count as usize {
            for (p, d) in el.props.iter().zip(&el.derived) {
                match (*d, p.kind) {
                    (Derived::Position(k), Kind::Scalar(t)) => {
                        let x = positions.get(r).map_or(0.0, |q| q.to_array()[k]);
                        let t = position_type(d, t);
                        put(&mut buf, &mut fbuf, t, x, encoding);
                    }
                    (Derived::Normal(k), Kind::Scalar(t)) => {
                        let x = normals.get(r).map_or(0.0, |q| q.to_array()[k]);
                        put(&mut buf, &mut fbuf, t, x, encoding);
                    }
                    (Derived::FaceIndices, Kind::List(ct, it)) => {
                        let k = el.polygon_sizes.get(r).copied().unwrap_or(3) as usize;
                        put(&mut buf, &mut fbuf, ct, k as f64, encoding);
                        let Some(first) = faces.get(tri) else {
                            continue;
                        };
                        // Fan triangles (v0, vi, vi+1) give back the polygon v0 v1 … v(k−1).
                        put(&mut buf, &mut fbuf, it, f64::from(first[0]), encoding);
                        put(&mut buf, &mut fbuf, it, f64::from(first[1]), encoding);
                        for t in faces.iter().skip(tri).take(k - 2) {
                            put(&mut buf, &mut fbuf, it, f64::from(t[2]), encoding);
                        }
                        tri += k - 2;
                    }
                    (_, Kind::Scalar(t)) => {
                        let x = el.values.get(at).copied().unwrap_or(0.0);
                        at += 1;
                        put(&mut buf, &mut fbuf, t, x, encoding);
                    }
                    (_, Kind::List(ct, it)) => {
                        let n = el.values.get(at).copied().unwrap_or(0.0);
                        at += 1;
                        put(&mut buf, &mut fbuf, ct, n, encoding);
                        for _ in 0..n as usize {
                            let x = el.values.get(at).copied().unwrap_or(0.0);
                            at += 1;
                            put(&mut buf, &mut fbuf, it, x, encoding);
                        }
                    }
                }
            }
            end_record(&mut buf, encoding);
            flush_if_full(w, &mut buf)?;
        }
    }
    w.write_all(&buf)
}

#[cfg(test)]
mod tests {
    use super::super::{read_mesh_from_bytes, Format};
    use super::*;

    fn header(format: &str, vertex_props: &str, face_props: &str, extra: &str) -> Vec<u8> {
        format!(
            "ply\nformat {format} 1.0\ncomment test\nelement vertex 4\n{vertex_props}\
             element face 2\n{face_props}{extra}end_header\n"
        )
        .into_bytes()
    }

    /// Binary PLY with float coordinates, normals and colour before/after, ushort counts and
    /// short indices, an extra face property and an extra element, big or little endian.
    fn odd_binary(big: bool) -> Vec<u8> {
        let fmt = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut b = header(
            fmt,
            "property uchar red\nproperty float x\nproperty float y\nproperty float z\n\
             property float nx\nproperty float ny\nproperty float nz\nproperty uchar alpha\n",
            "property uchar flags\nproperty list ushort short vertex_indices\nproperty float q\n",
            "element edge 1\nproperty int vertex1\nproperty list uchar int more\n",
        );
        let pts = [
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.5],
        ];
        let f32b = |x: f32| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        let i16b = |x: i16| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        let u16b = |x: u16| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        let i32b = |x: i32| {
            if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            }
        };
        for p in pts {
            b.push(200);
            for c in p {
                b.extend_from_slice(&f32b(c));
            }
            for c in [0.0f32, 0.0, 1.0] {
                b.extend_from_slice(&f32b(c));
            }
            b.push(255);
        }
        for face in [&[0i16, 1, 2][..], &[0, 2, 3][..]] {
            b.push(7);
            b.extend_from_slice(&u16b(face.len() as u16));
            for &i in face {
                b.extend_from_slice(&i16b(i));
            }
            b.extend_from_slice(&f32b(0.25));
        }
        b.extend_from_slice(&i32b(1));
        b.push(2);
        b.extend_from_slice(&i32b(5));
        b.extend_from_slice(&i32b(6));
        b
    }

    #[test]
    fn binary_with_extra_properties_and_elements() {
        for big in [false, true] {
            let m = read_mesh_from_bytes(&odd_binary(big), Format::Ply, "t.ply").unwrap();
            assert_eq!(m.mesh.num_vertices(), 4);
            assert_eq!(m.mesh.positions()[3], DVec3::new(0.0, 1.0, 0.5));
            assert_eq!(m.mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
            let want = if big {
                Encoding::BinaryBigEndian
            } else {
                Encoding::BinaryLittleEndian
            };
            assert_eq!(m.report.encoding, want);
        }
    }

    /// Encodes `v` as PLY type `t` (integers truncated to the type's width by the caller).
    fn encode(t: &str, v: f64, big: bool) -> Vec<u8> {
        macro_rules! e {
            ($x:expr) => {
                if big {
                    $x.to_be_bytes().to_vec()
                } else {
                    $x.to_le_bytes().to_vec()
                }
            };
        }
        match t {
            "char" | "int8" => e!(v as i8),
            "uchar" | "uint8" => e!(v as u8),
            "short" | "int16" => e!(v as i16),
            "ushort" | "uint16" => e!(v as u16),
            "int" | "int32" => e!(v as i32),
            "uint" | "uint32" => e!(v as u32),
            "float" | "float32" => e!(v as f32),
            _ => e!(v),
        }
    }

    #[test]
    fn every_coordinate_count_and_index_type() {
        let tet = crate::shapes::tetrahedron();
        let ints = [
            "char", "uchar", "short", "ushort", "int", "uint", "int8", "uint32",
        ];
        for big in [false, true] {
            for coord in ["float", "double", "short", "float32", "float64"] {
                for count in ints {
                    for index in ints {
                        let fmt = if big {
                            "binary_big_endian"
                        } else {
                            "binary_little_endian"
                        };
                        let mut b = format!(
                            "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty {coord} x\n\
                             property {coord} y\nproperty {coord} z\nelement face 4\n\
                             property list {count} {index} vertex_indices\nend_header\n"
                        )
                        .into_bytes();
                        // Integer-valued coordinates, so that every coordinate type holds them.
                        let pts: Vec<DVec3> =
                            tet.positions().iter().map(|p| (*p * 4.0).round()).collect();
                        for p in &pts {
                            for c in p.to_array() {
                                b.extend(encode(coord, c, big));
                            }
                        }
                        for f in tet.faces() {
                            b.extend(encode(count, 3.0, big));
                            for &v in f {
                                b.extend(encode(index, f64::from(v), big));
                            }
                        }
                        let what = format!("{fmt} {coord} {count} {index}");
                        let m = read_mesh_from_bytes(&b, Format::Ply, "t.ply").expect(&what);
                        assert_eq!(m.mesh.positions(), &pts[..], "{what}");
                        assert_eq!(m.mesh.faces(), tet.faces(), "{what}");
                    }
                }
            }
        }
    }

    #[test]
    fn binary_truncated_and_trailing() {
        let full = odd_binary(false);
        let header_len = memchr::memmem::find(&full, b"end_header\n").unwrap() + 11;
        for cut in [header_len + 5, full.len() - 3] {
            let e = read_mesh_from_bytes(&full[..cut], Format::Ply, "t.ply").unwrap_err();
            assert!(matches!(e, IoError::Truncated { .. }), "{e}");
            assert!(e.to_string().contains("byte"), "{e}");
        }
        let mut more = full.clone();
        more.extend_from_slice(b"\x01\x02");
        let e = read_mesh_from_bytes(&more, Format::Ply, "t.ply").unwrap_err();
        assert!(matches!(e, IoError::CountMismatch { .. }), "{e}");
        assert!(
            e.to_string().contains(&format!("byte {}", full.len())),
            "{e}"
        );
    }

    #[test]
    fn ascii_with_extras_and_polygon() {
        let mut b = header(
            "ascii",
            "property double x\nproperty double y\nproperty double z\nproperty uchar red\n",
            "property list uchar int vertex_index\nproperty uchar flag\n",
            "element material 1\nproperty float shine\n",
        );
        b.extend_from_slice(b"0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n4 0 1 2 3 9\n3 0 2\n 3 1\n0.5\n");
        let m = read_mesh_from_bytes(&b, Format::Ply, "t.ply").unwrap();
        // the file's faces are kept as read; the duplicate is turned round internally, since its
        // two edges with exactly two faces are traversed the same way by both copies
        assert_eq!(
            m.mesh.faces_as_read(),
            vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]
        );
        assert_eq!(m.mesh.faces(), &[[0, 1, 2], [0, 2, 3], [0, 3, 2]]);
        assert_eq!(m.report.polygons_triangulated, 1);
        assert_eq!(m.report.duplicate_faces, 1);
    }

    #[test]
    fn header_errors() {
        let cases: [(&[u8], &str); 6] = [
            (
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n",
                "'y'",
            ),
            (b"ply\nformat ebcdic 1.0\nend_header\n", "ebcdic"),
            (
                b"ply\nformat ascii 1.0\nproperty float x\nend_header\n",
                "before any element",
            ),
            (
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n",
                "quad",
            ),
            (b"ply\nformat ascii 1.0\nelement vertex 1\n", "end_header"),
            (b"plx\n", "not a PLY"),
        ];
        for (bytes, needle) in cases {
            let e = read_mesh_from_bytes(bytes, Format::Ply, "t.ply").unwrap_err();
            let s = e.to_string();
            assert!(s.contains(needle) && s.contains("t.ply: line"), "{s}");
        }
    }
}
