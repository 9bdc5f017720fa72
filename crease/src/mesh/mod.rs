//! Indexed triangle meshes: positions, triangles and the topology derived from them once.
//!
//! A [`Mesh`] stores `f64` positions and `u32` triangle indices. Faces are oriented: the vertices
//! of a face are listed counter-clockwise when seen from outside (outward normal by the right-hand
//! rule). Connectivity never changes during the flows of this crate, so the [`Topology`] (sorted
//! one-rings, vertex → faces, edges, boundary and non-manifold elements, components, Euler
//! characteristic) is derived once, on first use, and cached; positions may be changed freely
//! through [`Mesh::positions_mut`] without invalidating it.
//!
//! Reading and writing files is in [`io`].
//!
//! # Faces for computation and faces as read
//! [`Mesh::faces`] are the faces every computation uses (topology, curvature, flows, normals).
//! A mesh read from a file has them **coherently oriented** ([`Mesh::orient_coherently`], run by
//! the readers): a face listed in the opposite order to its neighbours is stored reversed, so
//! that it does not make its edges non-manifold. [`Mesh::faces_as_read`] gives the faces exactly
//! as the file listed them (same order, same orientation), and the writers write those, so the
//! fix never shows in an output file. [`Mesh::flipped`] is the mask between the two.
//!
//! # What a file carried
//! A mesh read from a file also carries the file's other data ([`Attributes`]: texture
//! coordinates, normals, colours, groups, materials, extra PLY properties and elements, STL
//! attribute bytes …). It is shared (`Arc`) and survives [`Clone`], [`Mesh::set_positions`],
//! [`Mesh::positions_mut`] and [`Mesh::transform`], so a mesh computed from another one by
//! moving its vertices is written back with everything the input had. A mesh built with
//! [`Mesh::new`] carries nothing and has no flips.
//!
//! # Extreme coordinates
//! [`Mesh::pow2_normalised`] scales a mesh by an exact power of two to a unit-size box, so that
//! squared lengths and areas neither overflow nor underflow; [`scale_pow2`] maps results back.

mod attributes;
pub mod io;
mod orient;
pub(crate) mod scale;
pub(crate) mod spatial_order;
mod topology;
mod weld;

pub use attributes::{
    Attributes, Carried, ObjAttributes, OffAttributes, PlyAttributes, PlyProperty, StlAttributes,
};
pub use scale::{pow2_exponent, scale_pow2};
pub use topology::{Topology, VertexKind};
pub use weld::{seam_vertices, weld_seams, Welded};

use glam::DVec3;
use std::borrow::Cow;
use std::sync::{Arc, OnceLock};

/// Errors found while building a mesh from positions and faces.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the mesh has {vertices} vertices")]
    IndexOutOfRange {
        /// 0-based face index.
        face: usize,
        /// The offending vertex index.
        index: u32,
        /// Number of vertices in the mesh.
        vertices: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate ({value})")]
    NonFinite {
        /// 0-based vertex index.
        vertex: usize,
        /// The offending value.
        value: f64,
    },
    /// More vertices than `u32` indices can address.
    #[error("{0} vertices are more than 32-bit indices can address")]
    TooManyVertices(usize),
}

/// An indexed triangle mesh with `f64` positions and `u32` indices.
#[derive(Debug, Default)]
pub struct Mesh {
    positions: Vec<DVec3>,
    /// Coherently oriented faces (what computations see); shared between clones, which only
    /// move vertices.
    faces: Arc<Vec<[u32; 3]>>,
    /// Shared between clones too: a clone of a large mesh (a scaled copy, a result) costs its
    /// positions only.
    topology: OnceLock<Arc<Topology>>,
    /// `flipped[f]`: face `f` is stored reversed relative to the file; `None` when none is.
    flipped: Option<Arc<Vec<bool>>>,
    /// What the file carried beside positions and faces.
    attributes: Option<Arc<Attributes>>,
}

impl Clone for Mesh {
    fn clone(&self) -> Self {
        let topology = OnceLock::new();
        if let Some(t) = self.topology.get() {
            let _ = topology.set(t.clone());
        }
        Mesh {
            positions: self.positions.clone(),
            faces: self.faces.clone(),
            topology,
            flipped: self.flipped.clone(),
            attributes: self.attributes.clone(),
        }
    }
}

impl Mesh {
    /// Builds a mesh, checking that every index is in range and every coordinate is finite.
    ///
    /// # Errors
    /// [`MeshError`] naming the first offending face or vertex.
    pub fn new(positions: Vec<DVec3>, faces: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let n = positions.len();
        if n > u32::MAX as usize {
            return Err(MeshError::TooManyVertices(n));
        }
        for (vertex, p) in positions.iter().enumerate() {
            for value in p.to_array() {
                if !value.is_finite() {
                    return Err(MeshError::NonFinite { vertex, value });
                }
            }
        }
        for (face, f) in faces.iter().enumerate() {
            for &index in f {
                if index as usize >= n {
                    return Err(MeshError::IndexOutOfRange {
                        face,
                        index,
                        vertices: n,
                    });
                }
            }
        }
        Ok(Mesh {
            positions,
            faces: Arc::new(faces),
            topology: OnceLock::new(),
            flipped: None,
            attributes: None,
        })
    }

    /// Builds a mesh from plain arrays (convenience for tests and examples).
    ///
    /// # Errors
    /// As [`Mesh::new`].
    pub fn from_arrays(positions: &[[f64; 3]], faces: &[[u32; 3]]) -> Result<Self, MeshError> {
        Mesh::new(
            positions.iter().map(|p| DVec3::from_array(*p)).collect(),
            faces.to_vec(),
        )
    }

    /// Vertex positions, in file order.
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// Mutable vertex positions. Connectivity is unchanged, so the cached topology stays valid.
    pub fn positions_mut(&mut self) -> &mut [DVec3] {
        &mut self.positions
    }

    /// Replaces all positions (same count); the topology stays valid.
    ///
    /// # Panics
    /// If `positions.len()` differs from the vertex count (a programming error).
    pub fn set_positions(&mut self, positions: Vec<DVec3>) {
        assert_eq!(
            positions.len(),
            self.positions.len(),
            "vertex count changed"
        );
        self.positions = positions;
    }

    /// Triangles, counter-clockwise seen from outside: the faces every computation uses. For a
    /// mesh read from a file these are coherently oriented (see the module docs); the file's own
    /// faces are [`Mesh::faces_as_read`].
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The faces as the file listed them (same order and orientation), which the writers write:
    /// [`Mesh::faces`] with every face of [`Mesh::flipped`] reversed back. Borrowed when no face
    /// was flipped.
    pub fn faces_as_read(&self) -> Cow<'_, [[u32; 3]]> {
        match &self.flipped {
            None => Cow::Borrowed(&self.faces),
            Some(mask) => Cow::Owned(
                self.faces
                    .iter()
                    .zip(mask.iter())
                    .map(|(&f, &flip)| if flip { reversed(f) } else { f })
                    .collect(),
            ),
        }
    }

    /// Which faces are stored reversed relative to the file (`None` when none is).
    pub fn flipped(&self) -> Option<&[bool]> {
        self.flipped.as_deref().map(Vec::as_slice)
    }

    /// Number of faces stored reversed relative to the file.
    pub fn num_flipped(&self) -> usize {
        self.flipped()
            .map_or(0, |m| m.iter().filter(|&&b| b).count())
    }

    /// The mesh with each face that repeats an earlier one's vertices (in any order, in either
    /// orientation) left out, coherently oriented again; `None` when no face repeats. The
    /// vertices are the same, so positions computed on it apply to `self` unchanged: the
    /// denoisers run on it ([`crate::eval::denoiser::run_method`]), since a repeated face makes
    /// its edges non-manifold and its vertices held (a double-sided mesh, every face listed in
    /// both orientations, would have none left to move).
    pub fn without_duplicate_faces(&self) -> Option<Mesh> {
        // the common case, none, by a parallel sort rather than a hash set of every face
        if io::issues::count_duplicates(&self.faces) == 0 {
            return None;
        }
        let mut seen = std::collections::HashSet::with_capacity(self.faces.len());
        let unique: Vec<[u32; 3]> = self
            .faces
            .iter()
            .filter(|f| {
                let mut k = **f;
                k.sort_unstable();
                seen.insert(k)
            })
            .copied()
            .collect();
        let mut m = Mesh::new(self.positions.clone(), unique).ok()?;
        m.orient_coherently();
        Some(m)
    }

    /// Re-orients the faces coherently: per connected component (over edges with exactly two
    /// faces), a breadth-first walk makes every face traverse each shared edge opposite to its
    /// neighbour. A component that cannot be oriented (Möbius-like) is left as it is; in an
    /// orientable one the orientation that flips fewer faces is kept (ties: that of the
    /// component's first face). Faces that repeat a vertex are never flipped. The flips are
    /// recorded, so [`Mesh::faces_as_read`] still returns the original faces.
    ///
    /// Returns the number of faces whose stored order changed in this call.
    pub fn orient_coherently(&mut self) -> usize {
        let Some(flips) = orient::coherent_flips(self.positions.len(), &self.faces) else {
            return 0;
        };
        let mut mask = self
            .flipped
            .as_deref()
            .cloned()
            .unwrap_or_else(|| vec![false; self.faces.len()]);
        let mut n = 0;
        for (f, flip) in flips.iter().enumerate() {
            if *flip {
                let faces = Arc::make_mut(&mut self.faces);
                faces[f] = reversed(faces[f]);
                mask[f] = !mask[f];
                n += 1;
            }
        }
        self.topology = OnceLock::new();
        self.flipped = if mask.iter().any(|&b| b) {
            Some(Arc::new(mask))
        } else {
            None
        };
        n
    }

    /// What the file this mesh was read from carried beside positions and faces (`None` for a
    /// mesh built in code, or a file with nothing else).
    pub fn attributes(&self) -> Option<&Attributes> {
        self.attributes.as_deref()
    }

    /// Attaches file data (used by the readers).
    pub(crate) fn set_attributes(&mut self, attributes: Option<Attributes>) {
        self.attributes = attributes.map(Arc::new);
    }

    /// This mesh carrying `attributes`, to be written with it (e.g.
    /// [`PlyAttributes::from_columns`] for columns computed elsewhere); `None` carries nothing.
    /// The attributes must describe this mesh's vertices and faces (as the columns' lengths do).
    pub fn with_attributes(mut self, attributes: Option<Attributes>) -> Mesh {
        self.set_attributes(attributes);
        self
    }

    /// This mesh's positions and faces with the attributes and face flips of `source`, which
    /// must have the same vertex count and the same faces (for example the mesh a computation
    /// started from): for results built as a new mesh rather than by moving `source`'s vertices.
    ///
    /// # Panics
    /// If the vertex or face counts differ (a programming error).
    pub fn with_file_data_of(mut self, source: &Mesh) -> Mesh {
        assert_eq!(
            self.positions.len(),
            source.positions.len(),
            "vertex count changed"
        );
        assert_eq!(self.faces.len(), source.faces.len(), "face count changed");
        self.attributes = source.attributes.clone();
        self.flipped = source.flipped.clone();
        self
    }

    /// A copy scaled by the exact power of two `2^−k` that brings the largest side of the
    /// bounding box into `[0.5, 1)` (limited so that no coordinate exceeds `2^64` after scaling),
    /// and `k`. Computations on the copy neither overflow nor underflow for any finite input;
    /// lengths map back by [`scale_pow2`]`(x, k)`, areas by `2k`, angles are unchanged. The scaling
    /// is exact (no rounding) unless a coordinate falls below `2^−1022` after scaling, i.e. is
    /// smaller than about `2^−1022` times the mesh's size. A mesh scaled by `2^j` before gives the
    /// same copy, bit for bit, and `k + j`. Attributes, flips and the cached topology are kept.
    pub fn pow2_normalised(&self) -> (Mesh, i32) {
        let k = pow2_exponent(self);
        let mut out = self.clone();
        if k != 0 {
            for p in &mut out.positions {
                *p = scale::scale_point_pow2(*p, -k);
            }
        }
        (out, k)
    }

    /// The inverse of [`Mesh::pow2_normalised`]: multiplies every position by `2^k` in place.
    pub fn scale_by_pow2(&mut self, k: i32) {
        if k != 0 {
            for p in &mut self.positions {
                *p = scale::scale_point_pow2(*p, k);
            }
        }
    }

    /// Number of vertices.
    pub fn num_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn num_faces(&self) -> usize {
        self.faces.len()
    }

    /// The topology, derived on first call and cached.
    pub fn topology(&self) -> &Topology {
        self.topology
            .get_or_init(|| Arc::new(Topology::build(self.positions.len(), &self.faces)))
    }

    /// The topology if it has been derived already (by [`Mesh::topology`]), without deriving it.
    pub(crate) fn topology_if_built(&self) -> Option<&Topology> {
        self.topology.get().map(|t| &**t)
    }

    /// The three corner positions of face `f`.
    pub fn triangle(&self, f: usize) -> [DVec3; 3] {
        let [a, b, c] = self.faces[f];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Unnormalised face normal `(b − a) × (c − a)` (twice the area, outward for CCW faces).
    pub fn face_area_vector(&self, f: usize) -> DVec3 {
        let [a, b, c] = self.triangle(f);
        (b - a).cross(c - a)
    }

    /// Unit face normals (zero for degenerate faces).
    pub fn face_normals(&self) -> Vec<DVec3> {
        (0..self.faces.len())
            .map(|f| self.face_area_vector(f).normalize_or_zero())
            .collect()
    }

    /// Area-weighted unit vertex normals (zero where all incident faces are degenerate).
    pub fn vertex_normals(&self) -> Vec<DVec3> {
        let mut n = vec![DVec3::ZERO; self.positions.len()];
        for (f, face) in self.faces.iter().enumerate() {
            let an = self.face_area_vector(f);
            for &v in face {
                n[v as usize] += an;
            }
        }
        n.iter().map(|v| v.normalize_or_zero()).collect()
    }

    /// Mean length of the distinct edges (0 for a mesh with no faces). Every user-facing time,
    /// step and weight in this crate is relative to it. For coordinates beyond `2^±250` the
    /// lengths are computed on the mesh scaled by an exact power of two and scaled back, so the
    /// squares neither overflow nor underflow (ordinary meshes take the direct sum, bit for bit).
    pub fn mean_edge_length(&self) -> f64 {
        let edges = &self.topology().edges;
        if edges.is_empty() {
            return 0.0;
        }
        let k = self.edge_scale();
        let sum: f64 = edges
            .iter()
            .map(|&[a, b]| self.scaled_edge_length(k, a, b))
            .sum();
        scale_pow2(sum / edges.len() as f64, k)
    }

    /// Median length of the distinct edges (the lower median; 0 for a mesh with no faces): a
    /// typical edge, which one far outlier vertex does not move. The collapsed-face test is
    /// relative to it ([`crate::flow::untangle::collapsed_faces`]).
    pub fn median_edge_length(&self) -> f64 {
        let edges = &self.topology().edges;
        if edges.is_empty() {
            return 0.0;
        }
        let k = self.edge_scale();
        let mut lengths: Vec<f64> = edges
            .iter()
            .map(|&[a, b]| self.scaled_edge_length(k, a, b))
            .collect();
        let mid = (lengths.len() - 1) / 2;
        let (_, m, _) = lengths.select_nth_unstable_by(mid, f64::total_cmp);
        scale_pow2(*m, k)
    }

    /// The power of two `k` by which [`Mesh::scaled_edge_length`] divides: 0 for coordinates
    /// within `2^±250`, where the direct differences neither overflow nor underflow.
    fn edge_scale(&self) -> i32 {
        let k = pow2_exponent(self);
        if (-250..=250).contains(&k) {
            0
        } else {
            k
        }
    }

    /// `|x_a − x_b| / 2^k`, for `k` from [`Mesh::edge_scale`].
    #[inline]
    fn scaled_edge_length(&self, k: i32, a: u32, b: u32) -> f64 {
        let p = &self.positions;
        if k == 0 {
            return (p[a as usize] - p[b as usize]).length();
        }
        // Halved first: the difference of coordinates of opposite sign may overflow.
        let h = p[a as usize] * 0.5 - p[b as usize] * 0.5;
        DVec3::new(
            scale_pow2(h.x, 1 - k),
            scale_pow2(h.y, 1 - k),
            scale_pow2(h.z, 1 - k),
        )
        .length()
    }

    /// Axis-aligned bounding box `(min, max)`; `None` for a mesh without vertices.
    pub fn bounding_box(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }

    /// Signed enclosed volume `Σ a·(b×c)/6` (meaningful for closed, consistently oriented meshes).
    pub fn signed_volume(&self) -> f64 {
        (0..self.faces.len())
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                a.dot(b.cross(c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.faces.len())
            .map(|f| 0.5 * self.face_area_vector(f).length())
            .sum()
    }

    /// Applies `p ↦ s·p + t` to every vertex (attributes and face flips are kept).
    pub fn transform(&mut self, scale: f64, translation: DVec3) {
        for p in &mut self.positions {
            *p = *p * scale + translation;
        }
    }
}

/// `[a, b, c]` ↦ `[a, c, b]`: the same triangle with the opposite orientation.
fn reversed([a, b, c]: [u32; 3]) -> [u32; 3] {
    [a, c, b]
}
