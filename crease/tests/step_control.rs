//! The step control of the curvature flow (issue 9): the per-step move stays within the
//! documented cap for every scheme, the reported flow time covers every vertex's move, tangential
//! relaxation does not count as denoising, and a run is only called stationary when an explicit
//! step fails too.

use crease::flow::areas::{local_edge_lengths, vertex_areas, vertex_normals, AreaKind};
use crease::flow::{
    curvature_flow, mesh_energy_gradient, Descent, Energy, FlowOptions, FlowReport, Init,
    StopReason, Strength,
};
use crease::shapes;
use crease::Mesh;
use glam::DVec3;

/// Runs the flow and returns the output, the report and the iterates before every step
/// (`iterates[k]` the positions before step `k + 1`, the last one the output).
fn run_tracked(mesh: &Mesh, opts: &FlowOptions) -> (Mesh, FlowReport, Vec<Vec<DVec3>>) {
    let mut iterates = vec![mesh.positions().to_vec()];
    let (out, rep) = curvature_flow(mesh, opts, &mut |p| {
        if p.step > 0 {
            iterates.push(p.positions.to_vec());
        }
        true
    })
    .expect("flow runs");
    assert_eq!(iterates.len(), rep.steps_taken + 1);
    (out, rep, iterates)
}

fn with(mesh: &Mesh, p: &[DVec3]) -> Mesh {
    let mut m = mesh.clone();
    m.set_positions(p.to_vec());
    m
}

/// The flow's velocity field at `p` (no fidelity, normal projection, barycentric areas), as
/// `curvature_flow` computes it.
fn velocities(mesh: &Mesh, p: &[DVec3]) -> Vec<DVec3> {
    let m = with(mesh, p);
    let (_, g) = mesh_energy_gradient(&m, Energy::Tagc);
    let mut areas = Vec::new();
    let mut normals = Vec::new();
    vertex_areas(p, m.faces(), AreaKind::Barycentric, &mut areas);
    vertex_normals(p, m.faces(), &mut normals);
    let ell = local_edge_lengths(p, m.topology());
    (0..p.len())
        .map(|i| {
            if g[i].length() * ell[i] < 1e-10 || areas[i] <= 0.0 {
                DVec3::ZERO
            } else {
                normals[i] * (-(g[i].dot(normals[i])) / areas[i])
            }
        })
        .collect()
}

fn noisy_cube() -> Mesh {
    shapes::add_normal_noise(&shapes::cube(6), 0.3, 7)
}

/// Largest `|Δx_v| / ℓ_v` over the steps of a run, `ℓ_v` the local mean edge length before
/// the step.
fn largest_relative_move(mesh: &Mesh, iterates: &[Vec<DVec3>]) -> f64 {
    let mut worst = 0.0f64;
    for w in iterates.windows(2) {
        let ell = local_edge_lengths(&w[0], mesh.topology());
        for v in 0..w[0].len() {
            if ell[v] > 0.0 {
                worst = worst.max((w[1][v] - w[0][v]).length() / ell[v]);
            }
        }
    }
    worst
}

#[test]
fn no_vertex_moves_further_than_the_step_cap_in_one_step() {
    let noisy = noisy_cube();
    for (descent, cap, steps) in [
        (Descent::Hybrid, 0.02, 150),
        (Descent::Sweeps, 0.02, 60),
        (Descent::Sweeps, 0.5, 10),
        (Descent::Explicit, 0.02, 60),
    ] {
        let opts = FlowOptions {
            init: Init::None,
            descent,
            max_displacement: cap,
            strength: Strength::Time(1e9),
            max_steps: steps,
            ..Default::default()
        };
        let (_, rep, it) = run_tracked(&noisy, &opts);
        let worst = largest_relative_move(&noisy, &it);
        println!(
            "{descent:?} cap {cap}: {} steps ({} swept), largest move {worst:.4} ℓ",
            rep.steps_taken,
            rep.steps.iter().filter(|s| s.swept > 0).count()
        );
        assert!(rep.steps_taken > 0);
        assert!(
            worst <= cap * (1.0 + 1e-9),
            "{descent:?}: a vertex moved {worst} ℓ in one step, cap {cap}"
        );
    }
}

/// Every vertex moves at most its velocity times the step's time (`|Δx_v| ≤ |V_v| dt`): the
/// reported time is the time actually stepped (for explicit steps, some vertex uses all of it).
#[test]
fn the_reported_time_is_the_time_the_vertices_stepped() {
    let noisy = noisy_cube();
    let h = noisy.mean_edge_length();
    let h4 = h.powi(4);
    for (descent, steps) in [
        (Descent::Hybrid, 150),
        (Descent::Sweeps, 40),
        (Descent::Explicit, 40),
    ] {
        let opts = FlowOptions {
            init: Init::None,
            descent,
            strength: Strength::Time(1e9),
            max_steps: steps,
            ..Default::default()
        };
        let (_, rep, it) = run_tracked(&noisy, &opts);
        let sum: f64 = rep.steps.iter().map(|s| s.dt).sum();
        assert!(
            (rep.time - sum).abs() <= 1e-9 * rep.time,
            "{descent:?}: time {} against the sum of the steps {sum}",
            rep.time
        );
        let mut worst_over = 0.0f64;
        let mut worst_under = f64::INFINITY;
        for (k, s) in rep.steps.iter().enumerate() {
            let (a, b) = (&it[k], &it[k + 1]);
            let vel = velocities(&noisy, a);
            let ell = local_edge_lengths(a, noisy.topology());
            let dt = s.dt * h4;
            let mut used = 0.0f64; // largest fraction of the step's time or of the cap used
            for v in 0..a.len() {
                let moved = (b[v] - a[v]).length();
                let speed = vel[v].length();
                if speed == 0.0 {
                    assert_eq!(moved, 0.0, "{descent:?} step {}: vertex {v}", s.step);
                    continue;
                }
                worst_over = worst_over.max(moved / (speed * dt));
                used = used
                    .max(moved / (speed * dt))
                    .max(moved / (opts.max_displacement * ell[v]));
            }
            worst_under = worst_under.min(used);
        }
        println!(
            "{descent:?}: time {:.4} after {} steps; largest |Δx|/(|V| dt) {worst_over:.4}, \
             smallest share of the step used {worst_under:.4}",
            rep.time, rep.steps_taken
        );
        assert!(
            worst_over <= 1.0 + 1e-6,
            "{descent:?}: a vertex moved {worst_over} times its velocity × the step's time"
        );
        if descent == Descent::Explicit {
            // the vertex at the step quantile moves exactly its velocity × dt
            assert!(
                worst_under >= 1.0 - 1e-6,
                "{descent:?}: a step's time {worst_under} larger than any vertex used"
            );
        }
    }
}

#[test]
fn under_a_stopping_time_every_scheme_stops_at_it() {
    let noisy = noisy_cube();
    for descent in [Descent::Hybrid, Descent::Sweeps, Descent::Explicit] {
        let opts = FlowOptions {
            init: Init::None,
            descent,
            strength: Strength::Time(0.05),
            max_steps: 400,
            ..Default::default()
        };
        let (_, rep, _) = run_tracked(&noisy, &opts);
        println!(
            "{descent:?}: {:?} at τ {} after {} steps",
            rep.stop_reason, rep.time, rep.steps_taken
        );
        assert_eq!(rep.stop_reason, StopReason::TimeReached, "{descent:?}");
        assert!((rep.time - 0.05).abs() <= 1e-9, "{descent:?}: {}", rep.time);
    }
}

/// Tangential relaxation keeps triangles regular; it is not denoising, so it must not bring the
/// discrepancy rule's stop forward.
#[test]
fn relaxation_does_not_count_towards_the_discrepancy_rule() {
    let noisy = shapes::add_normal_noise(&shapes::cube(8), 0.3, 11);
    // the paper's flow (hybrid steps, the discrepancy rule); explicit steps alone stall before
    // the target on this mesh
    let descent = Descent::Hybrid;
    let run = |relaxation: f64| {
        let opts = FlowOptions {
            descent,
            relaxation,
            ..FlowOptions::paper()
        };
        let (_, rep, _) = run_tracked(&noisy, &opts);
        rep
    };
    let plain = run(0.0);
    let relaxed = run(0.5);
    println!(
        "{descent:?}: relax 0: {:?} after {} steps, E {:.3}; relax 0.5: {:?} after {} steps, E {:.3}",
        plain.stop_reason,
        plain.steps_taken,
        plain.energy_final,
        relaxed.stop_reason,
        relaxed.steps_taken,
        relaxed.energy_final
    );
    assert_eq!(plain.stop_reason, StopReason::Discrepancy, "{descent:?}");
    assert_eq!(relaxed.stop_reason, StopReason::Discrepancy, "{descent:?}");
    assert!(
        relaxed.steps_taken * 3 >= plain.steps_taken * 2,
        "{descent:?}: relaxation stopped the run after {} steps instead of {}",
        relaxed.steps_taken,
        plain.steps_taken
    );
    assert!(
        relaxed.energy_final <= 1.25 * plain.energy_final,
        "{descent:?}: E {} with relaxation, {} without",
        relaxed.energy_final,
        plain.energy_final
    );
}

/// A run called stationary is stationary: an explicit step from its output lowers nothing.
#[test]
fn a_stationary_run_admits_no_explicit_step() {
    let sphere = shapes::add_normal_noise(&shapes::icosphere(2), 0.2, 3);
    let mut stationary = 0;
    for (mesh, descent, energy) in [
        (&sphere, Descent::Sweeps, Energy::Tagc),
        (&sphere, Descent::Hybrid, Energy::Tagc),
        (&sphere, Descent::Sweeps, Energy::Naive),
    ] {
        let opts = FlowOptions {
            init: Init::None,
            energy,
            descent,
            strength: Strength::Time(1e9),
            tolerance: 0.0,
            max_steps: 400,
            ..Default::default()
        };
        let (out, rep, _) = run_tracked(mesh, &opts);
        let probe = FlowOptions {
            init: Init::None,
            energy,
            descent: Descent::Explicit,
            strength: Strength::Time(1e9),
            max_steps: 1,
            ..Default::default()
        };
        let (_, after) = curvature_flow(&out, &probe, &mut |_| true).expect("flow runs");
        println!(
            "{descent:?} {energy:?}: {:?} after {} steps at E {:.6}; an explicit step from there: \
             {:?}, E {:.6}",
            rep.stop_reason,
            rep.steps_taken,
            rep.energy_final,
            after.stop_reason,
            after.energy_final
        );
        if rep.stop_reason == StopReason::Stationary {
            stationary += 1;
            assert_eq!(
                after.steps_taken, 0,
                "{descent:?}: called stationary, but an explicit step lowers E from {} to {}",
                rep.energy_final, after.energy_final
            );
        }
    }
    assert!(stationary > 0, "no run became stationary");
}
