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

pub mod io;
mod topology;

pub use topology::{Topology, VertexKind};

use glam::DVec3;
use std::sync::OnceLock;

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
    faces: Vec<[u32; 3]>,
    topology: OnceLock<Topology>,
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
            faces,
            topology: OnceLock::new(),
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

    /// Triangles, counter-clockwise seen from outside.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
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
            .get_or_init(|| Topology::build(self.positions.len(), &self.faces))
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
    /// step and weight in this crate is relative to it.
    pub fn mean_edge_length(&self) -> f64 {
        let edges = &self.topology().edges;
        if edges.is_empty() {
            return 0.0;
        }
        let sum: f64 = edges
            .iter()
            .map(|&[a, b]| (self.positions[a as usize] - self.positions[b as usize]).length())
            .sum();
        sum / edges.len() as f64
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

    /// Applies `p ↦ s·p + t` to every vertex.
    pub fn transform(&mut self, scale: f64, translation: DVec3) {
        for p in &mut self.positions {
            *p = *p * scale + translation;
        }
    }
}
