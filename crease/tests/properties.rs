//! Property tests over seeded random meshes (a fixed list of seeds, so every run checks the
//! same cases): random convex hulls, noisy generated shapes and open patches, with random
//! vertex-order permutations, random face flips (fixed again by [`Mesh::orient_coherently`]) and
//! random scales from 1e-200 to 1e200.

use crease::curvature::vertex_curvatures;
use crease::flow::{curvature_flow, FlowOptions};
use crease::rng::StableRng;
use crease::{shapes, Mesh};
use glam::DVec3;
use std::f64::consts::TAU;

const SEEDS: u64 = 12;

/// A random closed mesh: the convex hull of random points, or a noisy sphere, cube or torus.
fn random_closed(rng: &mut StableRng) -> Mesh {
    match rng.below(4) {
        0 => {
            let n = 8 + rng.below(40) as usize;
            let axes = DVec3::new(
                rng.range(0.5, 2.0),
                rng.range(0.5, 2.0),
                rng.range(0.5, 2.0),
            );
            let pts: Vec<DVec3> = (0..n).map(|_| rng.unit_vector() * axes).collect();
            shapes::convex_hull(&pts).expect("points in general position")
        }
        1 => shapes::add_normal_noise(&shapes::icosphere(2), rng.range(0.0, 0.3), rng.next_u64()),
        2 => shapes::add_normal_noise(&shapes::cube(3), rng.range(0.0, 0.3), rng.next_u64()),
        _ => shapes::add_normal_noise(
            &shapes::torus(2.0, 0.7, 16, 10),
            rng.range(0.0, 0.2),
            rng.next_u64(),
        ),
    }
}

/// A random open mesh: a noisy cone patch, or a noisy cube with some faces removed.
fn random_open(rng: &mut StableRng) -> Mesh {
    if rng.below(2) == 0 {
        shapes::add_normal_noise(
            &shapes::cone_patch(5 + rng.below(8) as usize, rng.range(0.1, 0.8)),
            0.05,
            rng.next_u64(),
        )
    } else {
        let cube = shapes::add_normal_noise(&shapes::cube(3), 0.1, rng.next_u64());
        let drop = rng.below(cube.num_faces() as u64) as usize;
        let faces: Vec<[u32; 3]> = cube
            .faces()
            .iter()
            .enumerate()
            .filter(|(f, _)| *f != drop && *f != (drop ^ 1))
            .map(|(_, f)| *f)
            .collect();
        Mesh::new(cube.positions().to_vec(), faces).unwrap()
    }
}

/// The mesh with its vertices renumbered by a random permutation (faces follow).
fn permuted(m: &Mesh, rng: &mut StableRng) -> (Mesh, Vec<usize>) {
    let n = m.num_vertices();
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.below(i as u64 + 1) as usize);
    }
    // new index of old vertex v is perm[v]
    let mut p = vec![DVec3::ZERO; n];
    for v in 0..n {
        p[perm[v]] = m.positions()[v];
    }
    let faces = m
        .faces()
        .iter()
        .map(|f| f.map(|v| perm[v as usize] as u32))
        .collect();
    (Mesh::new(p, faces).unwrap(), perm)
}

/// The mesh with each face reversed with probability 1/4.
fn randomly_flipped(m: &Mesh, rng: &mut StableRng) -> Mesh {
    let faces = m
        .faces()
        .iter()
        .map(|&[a, b, c]| {
            if rng.below(4) == 0 {
                [a, c, b]
            } else {
                [a, b, c]
            }
        })
        .collect();
    Mesh::new(m.positions().to_vec(), faces).unwrap()
}

fn random_scale(rng: &mut StableRng) -> f64 {
    10f64.powf(rng.range(-200.0, 200.0))
}

#[test]
fn gauss_bonnet_and_the_lower_bound_on_closed_meshes() {
    for seed in 0..SEEDS {
        let mut rng = StableRng::new(seed);
        let mut m = random_closed(&mut rng);
        m.transform(random_scale(&mut rng), DVec3::ZERO);
        let t = m.topology();
        assert!(t.is_closed_manifold(), "seed {seed}");
        let chi = t.euler_characteristic as f64;
        let c = vertex_curvatures(&m).totals;
        assert!(
            (c.e18 - TAU * chi).abs() < 1e-8,
            "seed {seed}: E18 {} χ {chi}",
            c.e18
        );
        assert!(
            c.e20 >= TAU * (4.0 - chi) - 1e-8,
            "seed {seed}: E20 {}",
            c.e20
        );
        assert!(c.e20.is_finite() && c.e19 >= c.e18.abs() - 1e-9);
    }
}

#[test]
fn curvatures_do_not_depend_on_vertex_order_face_flips_or_scale() {
    for seed in 0..SEEDS {
        let mut rng = StableRng::new(100 + seed);
        let m = if seed % 3 == 2 {
            random_open(&mut rng)
        } else {
            random_closed(&mut rng)
        };
        let base = vertex_curvatures(&m);
        let (p, perm) = permuted(&m, &mut rng);
        let c = vertex_curvatures(&p);
        for (v, &pv) in perm.iter().enumerate().take(m.num_vertices()) {
            let (a, b) = (base.k_abs[v], c.k_abs[pv]);
            assert!(
                a.to_bits() == b.to_bits() || (a - b).abs() < 1e-12,
                "seed {seed} v {v}"
            );
        }
        assert!((c.totals.e20 - base.totals.e20).abs() < 1e-9, "seed {seed}");
        let mut f = randomly_flipped(&m, &mut rng);
        let flips = f.orient_coherently();
        assert!(flips <= m.num_faces() / 2 + 1);
        assert_eq!(f.topology().non_manifold_edges.len(), 0, "seed {seed}");
        let c = vertex_curvatures(&f);
        assert!((c.totals.e20 - base.totals.e20).abs() < 1e-9, "seed {seed}");
        let mut s = m.clone();
        let k = random_scale(&mut rng);
        s.transform(k, DVec3::ZERO);
        let c = vertex_curvatures(&s);
        assert!(
            (c.totals.e20 - base.totals.e20).abs() < 1e-8,
            "seed {seed} scale {k:e}"
        );
        assert!(
            (c.totals.e18 - base.totals.e18).abs() < 1e-8,
            "seed {seed} scale {k:e}"
        );
    }
}

#[test]
fn denoise_output_is_finite_lower_energy_same_faces_fixed_boundary() {
    for seed in 0..6 {
        let mut rng = StableRng::new(200 + seed);
        let mut m = if seed % 2 == 0 {
            random_open(&mut rng)
        } else {
            random_closed(&mut rng)
        };
        m.transform(random_scale(&mut rng), DVec3::ZERO);
        let opts = FlowOptions {
            max_steps: 4,
            ..FlowOptions::default()
        };
        let (out, report) = curvature_flow(&m, &opts, &mut |_| true).unwrap();
        assert!(out.positions().iter().all(|p| p.is_finite()), "seed {seed}");
        assert!(
            report.energy_final <= report.energy_initial,
            "seed {seed}: {} -> {}",
            report.energy_final,
            report.energy_initial
        );
        assert_eq!(out.faces(), m.faces());
        let t = m.topology();
        for v in 0..m.num_vertices() {
            if !t.is_interior(v) {
                assert_eq!(
                    out.positions()[v],
                    m.positions()[v],
                    "seed {seed} vertex {v}"
                );
            }
        }
    }
}

/// Regression for the spatial renumbering the flow runs in: the result must not depend on how
/// the input numbers its vertices and faces (before it, the sweeps' colouring and every sum ran
/// in file order, so a renumbered input gave a different result).
#[test]
fn the_denoiser_does_not_depend_on_vertex_or_face_numbering() {
    for seed in 0..3 {
        let mut rng = StableRng::new(300 + seed);
        let m = if seed == 2 {
            random_open(&mut rng)
        } else {
            shapes::add_normal_noise(&shapes::cube(6 + seed as usize), 0.25, 40 + seed)
        };
        let (p, perm) = permuted(&m, &mut rng);
        // and the faces in a random order, each keeping its corners
        let mut faces = p.faces().to_vec();
        for i in (1..faces.len()).rev() {
            faces.swap(i, rng.below(i as u64 + 1) as usize);
        }
        let p = Mesh::new(p.positions().to_vec(), faces).unwrap();
        let pins = [1u32, 5];
        let opts = |pins: Vec<u32>| FlowOptions {
            max_steps: 8,
            pins,
            ..FlowOptions::default()
        };
        let (a, ra) = curvature_flow(&m, &opts(pins.to_vec()), &mut |_| true).unwrap();
        let pins_p: Vec<u32> = pins.iter().map(|&v| perm[v as usize] as u32).collect();
        let (b, rb) = curvature_flow(&p, &opts(pins_p.clone()), &mut |_| true).unwrap();
        assert!(
            ra.steps_taken >= 2,
            "seed {seed}: the run must reach a sweep"
        );
        assert_eq!(
            ra.energy_final.to_bits(),
            rb.energy_final.to_bits(),
            "seed {seed}"
        );
        for (v, &pv) in perm.iter().enumerate() {
            assert_eq!(
                a.positions()[v],
                b.positions()[pv],
                "seed {seed} vertex {v}"
            );
        }
        for &v in &pins {
            assert_eq!(a.positions()[v as usize], m.positions()[v as usize]);
        }
        // the report speaks of the caller's numbering
        assert_eq!(rb.options.pins, pins_p);
        let mut init_pins = ra.init_report.map(|r| r.options.pins).unwrap_or_default();
        init_pins.retain(|v| pins.contains(v));
        assert!(init_pins.is_empty() || init_pins == pins, "{init_pins:?}");
    }
}
