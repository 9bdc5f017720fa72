//! Procedural test shapes, generated in code (no asset files): subdivided cube, icosphere, torus
//! of revolution, regular polyhedra, the cone patch of the paper's Fig. 7, the cube folded in along
//! a face diagonal of Fig. 6, a CAD-like part, and seeded noise.
//!
//! All closed shapes are consistently oriented with outward normals (faces counter-clockwise seen
//! from outside).

mod cad;
mod hull;

pub use cad::cad_part;
pub use hull::convex_hull;

use crate::mesh::Mesh;
use crate::rng::StableRng;
use glam::DVec3;
use std::collections::BTreeMap;

fn build(positions: Vec<DVec3>, faces: Vec<[u32; 3]>) -> Mesh {
    Mesh::new(positions, faces).expect("generated shapes are valid")
}

/// Welds grid points by integer key and returns their index.
struct Welder {
    map: BTreeMap<[i64; 3], u32>,
    positions: Vec<DVec3>,
}

impl Welder {
    fn new() -> Self {
        Welder {
            map: BTreeMap::new(),
            positions: Vec::new(),
        }
    }
    fn get(&mut self, key: [i64; 3], p: DVec3) -> u32 {
        let next = self.positions.len() as u32;
        *self.map.entry(key).or_insert_with(|| {
            self.positions.push(p);
            next
        })
    }
}

/// The cube `[-1, 1]³` with each face divided into `n × n` squares, each split into two
/// triangles (`n ≥ 1`). Vertices: `6n² + 2`.
pub fn cube(n: usize) -> Mesh {
    box_mesh(DVec3::ONE, [n, n, n])
}

/// The box `[-h, h]` (half-extents `h`) with `n[k]` divisions along axis `k`.
pub fn box_mesh(h: DVec3, n: [usize; 3]) -> Mesh {
    let n = n.map(|x| x.max(1) as i64);
    let mut w = Welder::new();
    let mut faces = Vec::new();
    // (normal axis, sign): faces' (u, v) axes chosen so that u × v points outward.
    for axis in 0..3 {
        for &sign in &[-1i64, 1] {
            let (mut ua, mut va) = ((axis + 1) % 3, (axis + 2) % 3);
            if sign < 0 {
                std::mem::swap(&mut ua, &mut va);
            }
            let (nu, nv) = (n[ua], n[va]);
            let mut idx = vec![0u32; ((nu + 1) * (nv + 1)) as usize];
            for i in 0..=nu {
                for j in 0..=nv {
                    let mut key = [0i64; 3];
                    key[axis] = if sign > 0 { n[axis] } else { 0 };
                    key[ua] = i;
                    key[va] = j;
                    let p = DVec3::new(
                        h.x * (2.0 * key[0] as f64 / n[0] as f64 - 1.0),
                        h.y * (2.0 * key[1] as f64 / n[1] as f64 - 1.0),
                        h.z * (2.0 * key[2] as f64 / n[2] as f64 - 1.0),
                    );
                    idx[(i * (nv + 1) + j) as usize] = w.get(key, p);
                }
            }
            for i in 0..nu {
                for j in 0..nv {
                    let a = idx[(i * (nv + 1) + j) as usize];
                    let b = idx[((i + 1) * (nv + 1) + j) as usize];
                    let c = idx[((i + 1) * (nv + 1) + j + 1) as usize];
                    let d = idx[(i * (nv + 1) + j + 1) as usize];
                    faces.push([a, b, c]);
                    faces.push([a, c, d]);
                }
            }
        }
    }
    build(w.positions, faces)
}

/// Regular icosahedron inscribed in the unit sphere.
pub fn icosahedron() -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let p: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|a| DVec3::from_array(*a).normalize())
    .collect();
    let f = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    build(p, f)
}

/// Unit sphere: the icosahedron subdivided `level` times (each triangle into four), every vertex
/// projected onto the sphere. Vertices: `10·4^level + 2`.
pub fn icosphere(level: usize) -> Mesh {
    let base = icosahedron();
    let mut positions = base.positions().to_vec();
    let mut faces = base.faces().to_vec();
    for _ in 0..level {
        let mut mid: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        let mut next = Vec::with_capacity(faces.len() * 4);
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<DVec3>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let p = ((positions[a as usize] + positions[b as usize]) * 0.5).normalize();
                positions.push(p);
                positions.len() as u32 - 1
            })
        };
        for &[a, b, c] in &faces {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            next.extend_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    build(positions, faces)
}

/// Torus of revolution about the z axis: major radius `big_r`, minor radius `r`, `nu` samples
/// around the axis and `nv` around the tube.
pub fn torus(big_r: f64, r: f64, nu: usize, nv: usize) -> Mesh {
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = std::f64::consts::TAU * j as f64 / nv as f64;
            let rho = big_r + r * v.cos();
            positions.push(DVec3::new(rho * u.cos(), rho * u.sin(), r * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + (j % nv)) as u32;
    let mut faces = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    build(positions, faces)
}

/// Regular tetrahedron inscribed in the unit sphere.
pub fn tetrahedron() -> Mesh {
    let s = 1.0 / 3f64.sqrt();
    let p = vec![
        DVec3::new(s, s, s),
        DVec3::new(s, -s, -s),
        DVec3::new(-s, s, -s),
        DVec3::new(-s, -s, s),
    ];
    build(p, vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
}

/// Regular octahedron inscribed in the unit sphere.
pub fn octahedron() -> Mesh {
    let p = vec![
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let f = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    build(p, f)
}

/// Regular dodecahedron inscribed in the unit sphere, each pentagon fanned into three triangles
/// (20 vertices, 36 faces): a convex polyhedron with coplanar triangles.
pub fn dodecahedron() -> Mesh {
    // Dual of the icosahedron: vertices at face centroids, pentagons around icosahedron vertices.
    let ico = icosahedron();
    let topo = ico.topology();
    let positions: Vec<DVec3> = (0..ico.num_faces())
        .map(|f| {
            let [a, b, c] = ico.triangle(f);
            ((a + b + c) / 3.0).normalize()
        })
        .collect();
    let mut faces = Vec::new();
    for v in 0..ico.num_vertices() {
        let fs = topo.faces_of(v); // fan order = counter-clockwise around v seen from outside
        for k in 1..fs.len() - 1 {
            faces.push([fs[0], fs[k], fs[k + 1]]);
        }
    }
    build(positions, faces)
}

/// The cone patch of the paper's Fig. 7: a regular `n`-gon of unit circumradius in the plane
/// z = 0 and a centre vertex (index 0) at height `h`, joined by `n` triangles. The centre is the
/// only interior vertex; its exact |κ| in the limit n → ∞ is `2π(1 − 1/√(h² + 1))`.
pub fn cone_patch(n: usize, h: f64) -> Mesh {
    let mut p = vec![DVec3::new(0.0, 0.0, h)];
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        p.push(DVec3::new(a.cos(), a.sin(), 0.0));
    }
    let faces = (0..n)
        .map(|k| [0, 1 + k as u32, 1 + ((k + 1) % n) as u32])
        .collect();
    build(p, faces)
}

/// The surface of the paper's Fig. 6: the unit cube `[0, 1]³` (8 vertices, 12 triangles) whose top
/// face is folded in along its diagonal: the two top corners on the diagonal are lowered by
/// `depth` (0 < depth < 1), so the top becomes a valley. Every vertex keeps `Θ_i < 2π`, so
/// `E19 = 4π` (the minimum) although the surface is not convex and `E20 > 4π`.
pub fn folded_cube(depth: f64) -> Mesh {
    let d = depth;
    let p = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(0.0, 0.0, 1.0 - d), // A (on the diagonal)
        DVec3::new(1.0, 0.0, 1.0),     // B
        DVec3::new(1.0, 1.0, 1.0 - d), // C (on the diagonal)
        DVec3::new(0.0, 1.0, 1.0),     // D
    ];
    let f = vec![
        [0, 2, 1],
        [0, 3, 2], // bottom
        [4, 5, 6],
        [4, 6, 7], // top, split along the diagonal A–C
        [0, 1, 5],
        [0, 5, 4], // y = 0
        [1, 2, 6],
        [1, 6, 5], // x = 1
        [2, 3, 7],
        [2, 7, 6], // y = 1
        [3, 0, 4],
        [3, 4, 7], // x = 0
    ];
    build(p, f)
}

/// Displaces every vertex by `sigma × (mean edge length) × N(0, 1)` along its area-weighted
/// vertex normal, with a seeded stream (see [`crate::rng`]). Vertex order and faces are kept.
pub fn add_normal_noise(mesh: &Mesh, sigma: f64, seed: u64) -> Mesh {
    let scale = sigma * mesh.mean_edge_length();
    let normals = mesh.vertex_normals();
    let mut rng = StableRng::new(seed);
    let mut out = mesh.clone();
    for (p, n) in out.positions_mut().iter_mut().zip(&normals) {
        *p += *n * (scale * rng.normal());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_closed(m: &Mesh, chi: i64) {
        let t = m.topology();
        assert!(t.is_closed_manifold(), "not closed manifold");
        assert_eq!(t.euler_characteristic, chi);
        assert!(m.signed_volume() > 0.0, "inward oriented");
        for f in 0..m.num_faces() {
            assert!(
                m.face_area_vector(f).length() > 1e-12,
                "degenerate face {f}"
            );
        }
    }

    #[test]
    fn closed_shapes_are_oriented_manifolds() {
        check_closed(&cube(1), 2);
        check_closed(&cube(5), 2);
        assert_eq!(cube(5).num_vertices(), 6 * 25 + 2);
        check_closed(&box_mesh(DVec3::new(2.0, 1.0, 0.5), [4, 3, 2]), 2);
        check_closed(&icosphere(3), 2);
        assert_eq!(icosphere(2).num_vertices(), 162);
        check_closed(&torus(2.0, 0.7, 24, 12), 0);
        check_closed(&tetrahedron(), 2);
        check_closed(&octahedron(), 2);
        check_closed(&dodecahedron(), 2);
        check_closed(&folded_cube(0.3), 2);
        check_closed(&cad_part(0.1), 2);
        assert!((cube(3).signed_volume() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn cone_patch_has_one_interior_vertex() {
        let m = cone_patch(16, 0.5);
        let t = m.topology();
        assert!(t.is_interior(0));
        assert_eq!(t.num_boundary_vertices(), 16);
    }

    #[test]
    fn noise_is_seeded() {
        let m = icosphere(2);
        let a = add_normal_noise(&m, 0.2, 1);
        let b = add_normal_noise(&m, 0.2, 1);
        let c = add_normal_noise(&m, 0.2, 2);
        assert_eq!(a.positions(), b.positions());
        assert_ne!(a.positions(), c.positions());
        assert_eq!(a.faces(), m.faces());
    }
}
