//! The mesh renumbered in the Morton (Z-) order of its vertices and faces, so that what is near
//! on the surface is near in memory.
//!
//! Every pass of the denoisers reads, for each vertex or face, its neighbours' data. In file
//! order those can be anywhere in memory: a scan subdivided or merged by a tool that appends new
//! vertices at the end puts neighbours megabytes apart, and a pass over a million vertices then
//! waits on memory rather than computing (measured: the default denoiser on a 932k-vertex part
//! took 154 s in its file order and 110 s on the same mesh stored in Morton order). The flow
//! therefore runs on a renumbered copy: vertices sorted by the Morton code of their position,
//! faces by that of their centroid (21 bits per axis within the bounding box, ties by index),
//! each face keeping its corners' order (so its orientation), and the result is mapped back to
//! the input's numbering.
//!
//! The order depends on the positions only (up to ties of the codes, which only points closer
//! than 2⁻²¹ of the box can have), so a run no longer depends on how the input numbers its
//! vertices and faces: a renumbered input gives the renumbered result, bit for bit. It is
//! unchanged by scaling with a power of two, so the flow's exact equivariance under such
//! scalings holds as before.

use super::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// The centroid of face `f` with positions `p`.
#[inline]
pub(crate) fn centroid(p: &[DVec3], f: &[u32; 3]) -> DVec3 {
    (p[f[0] as usize] + p[f[1] as usize] + p[f[2] as usize]) / 3.0
}

/// A mesh renumbered in spatial order, and the maps between its numbering and the input's.
pub(crate) struct SpatialOrder {
    /// The renumbered mesh (no file data: positions and faces only).
    pub mesh: Mesh,
    /// `order[new] = old` for vertices.
    order: Vec<u32>,
    /// `inverse[old] = new` for vertices.
    inverse: Vec<u32>,
}

impl SpatialOrder {
    /// `mesh` renumbered: vertices in the Morton order of their positions, faces in that of
    /// their centroids, vertex indices of the faces mapped, corners in their order.
    pub fn of(mesh: &Mesh) -> SpatialOrder {
        let p = mesh.positions();
        let (order, inverse) = morton_order(p);
        let faces = mesh.faces();
        let centroids: Vec<DVec3> = faces.par_iter().map(|f| centroid(p, f)).collect();
        let (face_order, _) = morton_order(&centroids);
        drop(centroids);
        let positions: Vec<DVec3> = order.par_iter().map(|&o| p[o as usize]).collect();
        let new_faces: Vec<[u32; 3]> = face_order
            .par_iter()
            .map(|&f| faces[f as usize].map(|v| inverse[v as usize]))
            .collect();
        let mesh = Mesh::new(positions, new_faces)
            .expect("a renumbering keeps the indices in range and the coordinates finite");
        SpatialOrder {
            mesh,
            order,
            inverse,
        }
    }

    /// Vertex indices of the input in the new numbering; an index out of range stays as it is
    /// (so that an error about it names the caller's index).
    pub fn to_new(&self, vertices: &[u32]) -> Vec<u32> {
        vertices
            .iter()
            .map(|&v| self.inverse.get(v as usize).copied().unwrap_or(v))
            .collect()
    }

    /// Vertex indices of the new numbering in the input's.
    pub fn to_old(&self, vertices: &[u32]) -> Vec<u32> {
        vertices.iter().map(|&v| self.order[v as usize]).collect()
    }

    /// Per-vertex values of the new numbering in the input's order.
    pub fn values_to_old<T: Copy + Send + Sync>(&self, values: &[T]) -> Vec<T> {
        self.inverse
            .par_iter()
            .map(|&q| values[q as usize])
            .collect()
    }
}

/// The points sorted by their Morton code (21 bits per axis) within their bounding box, ties by
/// index: `(order, inverse)`, `order[new] = old`, `inverse[old] = new`.
pub(crate) fn morton_order(points: &[DVec3]) -> (Vec<u32>, Vec<u32>) {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(*c), hi.max(*c)),
    );
    let extent = (hi - lo).max_element();
    let scale = if extent > 0.0 && extent.is_finite() {
        ((1u64 << 21) - 1) as f64 / extent
    } else {
        0.0
    };
    let spread = |v: u64| -> u64 {
        let mut x = v & 0x1f_ffff;
        x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
        x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
        x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
        x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
        x = (x | (x << 2)) & 0x1249_2492_4924_9249;
        x
    };
    let mut keyed: Vec<(u64, u32)> = points
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            let q = |v: f64| -> u64 {
                let t = (v * scale).floor();
                if t.is_finite() && t > 0.0 {
                    (t as u64).min((1 << 21) - 1)
                } else {
                    0
                }
            };
            let d = *c - lo;
            let key = spread(q(d.x)) | (spread(q(d.y)) << 1) | (spread(q(d.z)) << 2);
            (key, i as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    let order: Vec<u32> = keyed.iter().map(|&(_, i)| i).collect();
    let mut inv = vec![0u32; order.len()];
    for (new, &old) in order.iter().enumerate() {
        inv[old as usize] = new as u32;
    }
    (order, inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn the_order_is_a_permutation_that_keeps_the_faces() {
        let m = shapes::add_normal_noise(&shapes::icosphere(3), 0.1, 5);
        let s = SpatialOrder::of(&m);
        let n = m.num_vertices();
        let mut seen = vec![false; n];
        for &o in &s.order {
            assert!(!seen[o as usize]);
            seen[o as usize] = true;
        }
        for (old, &new) in s.inverse.iter().enumerate() {
            assert_eq!(s.order[new as usize] as usize, old);
            assert_eq!(s.mesh.positions()[new as usize], m.positions()[old]);
        }
        // the same faces, corners in the same cyclic order, in another order
        let key = |f: [u32; 3]| {
            let r = (0..3).min_by_key(|&i| f[i]).unwrap();
            [f[r], f[(r + 1) % 3], f[(r + 2) % 3]]
        };
        let mut a: Vec<[u32; 3]> = m.faces().iter().map(|&f| key(f)).collect();
        let mut b: Vec<[u32; 3]> = s
            .mesh
            .faces()
            .iter()
            .map(|f| key(f.map(|v| s.order[v as usize])))
            .collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
        assert_eq!(s.values_to_old(s.mesh.positions()), m.positions());
        assert_eq!(s.to_old(&s.to_new(&[3, 7, 0])), vec![3, 7, 0]);
        assert_eq!(s.to_new(&[n as u32 + 4]), vec![n as u32 + 4]);
    }

    #[test]
    fn consecutive_vertices_are_near_each_other() {
        // in Morton order consecutive vertices are on average far closer than in a scrambled
        // numbering
        let m = shapes::add_normal_noise(&shapes::icosphere(4), 0.05, 2);
        let p = m.positions();
        let mean_step = |idx: &[u32]| -> f64 {
            idx.windows(2)
                .map(|w| (p[w[0] as usize] - p[w[1] as usize]).length())
                .sum::<f64>()
                / (idx.len() - 1) as f64
        };
        let scrambled: Vec<u32> = (0..p.len() as u32)
            .map(|i| (i as u64 * 7919 % p.len() as u64) as u32)
            .collect();
        let (order, _) = morton_order(p);
        assert!(mean_step(&order) < 0.2 * mean_step(&scrambled));
    }
}
