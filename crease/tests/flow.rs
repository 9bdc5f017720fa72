//! Properties of the curvature flows (issue: surface fairing by total absolute Gaussian curvature).

use crease::flow::{
    curvature_flow, mesh_energy, Descent, Energy, FlowError, FlowOptions, Projection, StopReason,
    Strength,
};
use crease::shapes;
use crease::Mesh;
use glam::DVec3;
use std::f64::consts::PI;

mod common;
use common::{mean_angle_deg, run};

fn max_displacement(a: &Mesh, b: &Mesh) -> f64 {
    a.positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0, f64::max)
}

#[test]
fn energy_never_increases_for_either_energy() {
    let noisy = shapes::add_normal_noise(&shapes::cube(6), 0.3, 7);
    for energy in [Energy::Tagc, Energy::Naive] {
        let opts = FlowOptions {
            energy,
            strength: Strength::Time(1e9),
            max_steps: 120,
            ..Default::default()
        };
        let (_, rep) = run(&noisy, &opts);
        assert!(rep.steps_taken > 10, "{energy:?}: {:?}", rep.stop_reason);
        let mut prev = rep.energy_initial;
        for s in &rep.steps {
            assert!(
                s.energy <= prev,
                "{energy:?} step {}: {} > {}",
                s.step,
                s.energy,
                prev
            );
            prev = s.energy;
        }
        assert!(rep.energy_final < rep.energy_initial);
    }
}

#[test]
fn convex_shapes_and_the_tight_torus_are_stationary() {
    for mesh in [
        shapes::icosphere(3),
        shapes::cube(5),
        shapes::tetrahedron(),
        shapes::dodecahedron(),
        shapes::torus(2.0, 0.7, 48, 24),
    ] {
        let opts = FlowOptions {
            strength: Strength::Time(1e9),
            max_steps: 40,
            ..Default::default()
        };
        let (out, _) = run(&mesh, &opts);
        let h = mesh.mean_edge_length();
        let d = max_displacement(&out, &mesh);
        assert!(d <= 1e-6 * h, "moved {:.3e} h", d / h);
    }
}

#[test]
fn the_papers_contrast_naive_stalls_banchoff_kuehnel_gets_to_the_cube() {
    let clean = shapes::cube(8);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 1);
    // the paper's flows, both from the noisy input
    let opts = |energy| FlowOptions {
        energy,
        strength: Strength::Time(1e12),
        max_steps: 400,
        ..FlowOptions::paper()
    };
    let (tagc, _) = run(&noisy, &opts(Energy::Tagc));
    let (naive, naive_rep) = run(&noisy, &opts(Energy::Naive));
    let e20_tagc = mesh_energy(&tagc, Energy::Tagc);
    let e20_naive = mesh_energy(&naive, Energy::Tagc);
    let e20_noisy = mesh_energy(&noisy, Energy::Tagc);
    // E19 descent leaves E20 far above the minimum 4π
    assert!(
        e20_naive > 4.0 * PI + 0.5 * (e20_noisy - 4.0 * PI) * 0.2,
        "naive E20 {e20_naive}"
    );
    assert!(naive_rep.energy_final <= naive_rep.energy_initial);
    // E20 descent gets close to 4π and to the clean cube
    assert!(
        e20_tagc < 4.0 * PI + 0.25 * (e20_naive - 4.0 * PI),
        "E20 {e20_tagc} vs naive {e20_naive}"
    );
    let a_tagc = mean_angle_deg(&tagc, &clean);
    let a_naive = mean_angle_deg(&naive, &clean);
    let a_noisy = mean_angle_deg(&noisy, &clean);
    assert!(
        a_tagc < 0.5 * a_naive,
        "angles: tagc {a_tagc} naive {a_naive}"
    );
    assert!(
        a_tagc < 0.3 * a_noisy,
        "angles: tagc {a_tagc} naive {a_naive} noisy {a_noisy}; E20 tagc {e20_tagc} naive {e20_naive}"
    );
}

#[test]
fn scaling_by_a_power_of_two_scales_the_output_exactly() {
    // Every time, step, weight and threshold is relative to the mean edge length, so the
    // computation commutes with an exact rescaling: the output is the scaled output, bit for bit.
    let noisy = shapes::add_normal_noise(&shapes::cube(5), 0.2, 3);
    for scale in [1024.0, 1.0 / 64.0] {
        let mut big = noisy.clone();
        big.transform(scale, DVec3::ZERO);
        let (a, ra) = run(&noisy, &FlowOptions::default());
        let (b, rb) = run(&big, &FlowOptions::default());
        assert_eq!(ra.steps_taken, rb.steps_taken);
        assert_eq!(ra.stop_reason, rb.stop_reason);
        for (p, q) in a.positions().iter().zip(b.positions()) {
            assert_eq!(*p * scale, *q);
        }
    }
}

#[test]
fn scaling_by_1000_gives_the_same_denoising() {
    // ×1000 is not exact in binary: the inputs differ by rounding in the last bit, and the
    // non-convex flow amplifies such differences, so positions agree only approximately; the
    // result's quality and energy do not depend on the unit.
    let clean = shapes::cube(6);
    let noisy = shapes::add_normal_noise(&clean, 0.2, 3);
    let mut big = noisy.clone();
    big.transform(1000.0, DVec3::ZERO);
    let mut big_clean = clean.clone();
    big_clean.transform(1000.0, DVec3::ZERO);
    let (a, ra) = run(&noisy, &FlowOptions::default());
    let (b, rb) = run(&big, &FlowOptions::default());
    let (qa, qb) = (mean_angle_deg(&a, &clean), mean_angle_deg(&b, &big_clean));
    assert!((qa - qb).abs() < 0.05 * qa, "mean angle {qa} vs {qb}");
    assert!((ra.energy_final - rb.energy_final).abs() < 0.02 * ra.energy_final);
    assert!((ra.noise_estimate - rb.noise_estimate).abs() < 1e-9);
    let h = noisy.mean_edge_length();
    let mean_dev = a
        .positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| (*p * 1000.0 - *q).length() / (1000.0 * h))
        .sum::<f64>()
        / a.num_vertices() as f64;
    assert!(mean_dev < 0.02, "mean deviation {mean_dev} h");
}

#[test]
fn a_noisy_sphere_keeps_its_volume() {
    let clean = shapes::icosphere(4);
    let noisy = shapes::add_normal_noise(&clean, 0.2, 9);
    let (out, rep) = run(&noisy, &FlowOptions::default());
    assert!(rep.steps_taken > 0);
    let v0 = clean.signed_volume();
    let v1 = out.signed_volume();
    assert!((v1 - v0).abs() < 0.01 * v0, "volume {v0} -> {v1}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let noisy = shapes::add_normal_noise(&shapes::cad_part(0.12), 0.3, 5);
    let opts = FlowOptions {
        max_steps: 60,
        ..Default::default()
    };
    let in_pool = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&noisy, &opts).0)
    };
    let one = in_pool(1);
    let two = in_pool(2);
    assert_eq!(one.positions(), two.positions());
    assert_ne!(one.positions(), noisy.positions());
}

#[test]
fn boundary_and_pinned_vertices_stay_put() {
    // a noisy open box: the cube without its top face
    let cube = shapes::cube(6);
    let faces: Vec<[u32; 3]> = cube
        .faces()
        .iter()
        .copied()
        .filter(|f| f.iter().any(|&v| cube.positions()[v as usize].z < 0.999))
        .collect();
    let open = Mesh::new(cube.positions().to_vec(), faces).unwrap();
    let noisy = shapes::add_normal_noise(&open, 0.3, 2);
    let topo = noisy.topology();
    assert!(topo.num_boundary_vertices() > 0);
    let pins: Vec<u32> = (0..noisy.num_vertices() as u32).step_by(7).collect();
    let opts = FlowOptions {
        strength: Strength::Time(1e9),
        max_steps: 80,
        pins: pins.clone(),
        ..Default::default()
    };
    let (out, rep) = run(&noisy, &opts);
    assert!(rep.steps_taken > 0);
    for v in 0..noisy.num_vertices() {
        let fixed = !topo.is_interior(v) || pins.contains(&(v as u32));
        if fixed {
            assert_eq!(out.positions()[v], noisy.positions()[v], "vertex {v} moved");
        }
    }
    assert!(out.positions().iter().all(|p| p.is_finite()));
    assert_ne!(out.positions(), noisy.positions());
}

#[test]
fn degenerate_input_gives_finite_output_or_a_clear_error() {
    // a noisy sphere with one collapsed triangle (two vertices made coincident)
    let mut m = shapes::add_normal_noise(&shapes::icosphere(3), 0.2, 4);
    let f = m.faces()[10];
    let p0 = m.positions()[f[0] as usize];
    m.positions_mut()[f[1] as usize] = p0;
    let (out, _) = run(&m, &FlowOptions::default());
    assert!(out.positions().iter().all(|p| p.is_finite()));
    let bad = FlowOptions {
        max_displacement: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        curvature_flow(&m, &bad, &mut |_| true),
        Err(FlowError::InvalidOption(_))
    ));
    let pins = FlowOptions {
        pins: vec![u32::MAX],
        ..Default::default()
    };
    assert!(matches!(
        curvature_flow(&m, &pins, &mut |_| true),
        Err(FlowError::PinOutOfRange(..))
    ));
}

#[test]
fn fidelity_holds_the_result_near_the_input_and_every_option_runs() {
    let noisy = shapes::add_normal_noise(&shapes::cube(5), 0.3, 8);
    let h = noisy.mean_edge_length();
    let rms = |m: &Mesh| {
        (m.positions()
            .iter()
            .zip(noisy.positions())
            .map(|(a, b)| (*a - *b).length_squared())
            .sum::<f64>()
            / m.num_vertices() as f64)
            .sqrt()
            / h
    };
    let base = FlowOptions {
        max_steps: 300,
        tolerance: 1e-9,
        ..Default::default()
    };
    let (weak, _) = run(
        &noisy,
        &FlowOptions {
            strength: Strength::Lambda(1e-4),
            ..base.clone()
        },
    );
    let (strong, _) = run(
        &noisy,
        &FlowOptions {
            strength: Strength::Lambda(10.0),
            ..base.clone()
        },
    );
    assert!(
        rms(&strong) < rms(&weak),
        "{} vs {}",
        rms(&strong),
        rms(&weak)
    );
    for opts in [
        FlowOptions {
            projection: Projection::None,
            max_steps: 30,
            ..base.clone()
        },
        FlowOptions {
            area: crease::flow::AreaKind::MixedVoronoi,
            max_steps: 30,
            ..base.clone()
        },
        FlowOptions {
            relaxation: 0.1,
            max_steps: 30,
            ..base.clone()
        },
        FlowOptions {
            descent: Descent::Explicit,
            max_steps: 30,
            ..base.clone()
        },
        FlowOptions {
            descent: Descent::Sweeps,
            max_steps: 5,
            ..base.clone()
        },
        FlowOptions {
            step_quantile: 0.7,
            max_steps: 30,
            ..base.clone()
        },
    ] {
        let (out, rep) = run(&noisy, &opts);
        assert!(rep.energy_final < rep.energy_initial, "{opts:?}");
        assert!(out.positions().iter().all(|p| p.is_finite()));
    }
    let (_, rep) = run(
        &noisy,
        &FlowOptions {
            strength: Strength::Time(0.0),
            ..base
        },
    );
    assert_eq!(rep.stop_reason, StopReason::TimeReached);
    assert_eq!(rep.steps_taken, 0);
}

#[test]
fn several_components_are_denoised_together() {
    // two noisy cubes side by side in one mesh
    let a = shapes::cube(5);
    let mut b = a.clone();
    b.transform(1.0, DVec3::new(5.0, 0.0, 0.0));
    let n = a.num_vertices() as u32;
    let mut p = a.positions().to_vec();
    p.extend_from_slice(b.positions());
    let mut f = a.faces().to_vec();
    f.extend(b.faces().iter().map(|t| [t[0] + n, t[1] + n, t[2] + n]));
    let clean = Mesh::new(p, f).unwrap();
    assert_eq!(clean.topology().num_components, 2);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 12);
    let (out, rep) = run(&noisy, &FlowOptions::default());
    assert!(rep.steps_taken > 0);
    // each half improves
    let half = |m: &Mesh, k: usize| {
        let faces = m.faces().len() / 2;
        let nm = m.face_normals();
        let nc = clean.face_normals();
        (k * faces..(k + 1) * faces)
            .map(|i| nm[i].dot(nc[i]).clamp(-1.0, 1.0).acos().to_degrees())
            .sum::<f64>()
            / faces as f64
    };
    for k in 0..2 {
        assert!(half(&out, k) < 0.5 * half(&noisy, k), "component {k}");
    }
}
