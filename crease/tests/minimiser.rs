//! The default minimiser: bilateral normal filtering stopped at the noise level as the starting
//! point, then the hybrid E20 descent (explicit steps and exact-descent sweeps) until the energy
//! settles. Checked against the paper's
//! explicit scheme from the input, and for the invariants every scheme must keep.

use crease::flow::bnf::{
    bilateral_normal_filter, bilateral_normal_filter_to_noise_level, BnfOptions,
};
use crease::flow::{
    curvature_flow, estimate_noise, mesh_energy, Descent, Energy, FlowOptions, Init, StopReason,
    Strength,
};
use crease::shapes;
use crease::Mesh;
use std::f64::consts::PI;

mod common;
use common::{mean_angle_deg, run};

/// The paper's explicit scheme from the input, stopped by the discrepancy rule.
fn explicit() -> FlowOptions {
    FlowOptions {
        descent: Descent::Explicit,
        ..FlowOptions::paper()
    }
}

#[test]
fn on_a_noisy_cube_the_default_meets_the_explicit_schemes_tolerance_with_better_normals() {
    // The tolerance the paper's flow is held to (tests/flow.rs): E20 within a quarter of the
    // naive flow's excess over 4π. The explicit scheme runs to its step limit and reaches a lower
    // E20 by rounding the cube (twice the normal error); the default stops where the energy
    // settles, with the noise gone and the creases kept.
    let clean = shapes::cube(8);
    for (sigma, seed) in [(0.2, 1), (0.3, 2)] {
        let noisy = shapes::add_normal_noise(&clean, sigma, seed);
        let (d, rd) = run(&noisy, &FlowOptions::default());
        let (e, re) = run(&noisy, &explicit());
        let naive = FlowOptions {
            energy: Energy::Naive,
            strength: Strength::Time(1e12),
            max_steps: 400,
            ..FlowOptions::paper()
        };
        let (nv, _) = run(&noisy, &naive);
        assert_eq!(rd.init_used, Init::Bnf);
        let tolerance = 4.0 * PI + 0.25 * (mesh_energy(&nv, Energy::Tagc) - 4.0 * PI);
        let (ed, ee) = (mesh_energy(&d, Energy::Tagc), mesh_energy(&e, Energy::Tagc));
        assert!(
            ee < tolerance,
            "σ {sigma}: explicit E20 {ee} vs {tolerance}"
        );
        assert!(ed < tolerance, "σ {sigma}: default E20 {ed} vs {tolerance}");
        let (ad, ae) = (mean_angle_deg(&d, &clean), mean_angle_deg(&e, &clean));
        assert!(
            ad <= ae,
            "σ {sigma}: mean angle default {ad}° vs explicit {ae}°"
        );
        assert!(
            rd.steps_taken * 4 < re.steps_taken,
            "steps {} vs {}",
            rd.steps_taken,
            re.steps_taken
        );
    }
}

#[test]
fn the_hybrid_descent_goes_lower_than_explicit_steps_from_the_same_start() {
    // Explicit steps of the whole mesh stall at the kinks the filtered start leaves and settle
    // early; the sweeps of the default's hybrid descent keep lowering E20 from the same start
    // (on the 31 shared pairs to a lower E20 on every one), without losing the normals the
    // start gained.
    let cases = [
        (shapes::cube(8), 0.3, 2),
        (shapes::cad_part(0.1), 0.25, 5),
        (shapes::cad_part(0.1), 0.4, 6),
    ];
    let mut totals = (0.0, 0.0);
    for (k, (clean, sigma, seed)) in cases.iter().enumerate() {
        let noisy = shapes::add_normal_noise(clean, *sigma, *seed);
        let (d, rd) = run(&noisy, &FlowOptions::default());
        let previous = FlowOptions {
            descent: Descent::Explicit,
            strength: Strength::Settle(0.01),
            ..FlowOptions::default()
        };
        let (x, rx) = run(&noisy, &previous);
        assert_eq!(rd.energy_start, rx.energy_start, "case {k}: the same start");
        assert!(
            rd.steps.iter().any(|s| s.swept > 0),
            "case {k}: the default took no sweep"
        );
        assert!(
            rx.steps.iter().all(|s| s.swept == 0),
            "case {k}: the explicit descent swept"
        );
        let (ed, ex) = (mesh_energy(&d, Energy::Tagc), mesh_energy(&x, Energy::Tagc));
        // per case within 10% (on small shapes explicit steps sometimes settle lower: +0.5%
        // and +5.7% on cases 0 and 2), lower over the cases (−13% on case 1)
        assert!(ed < 1.1 * ex, "case {k}: default E20 {ed} vs explicit {ex}");
        totals.0 += ed;
        totals.1 += ex;
        let (ad, ax) = (mean_angle_deg(&d, clean), mean_angle_deg(&x, clean));
        assert!(
            ad <= 1.05 * ax,
            "case {k}: mean angle default {ad}° vs explicit {ax}°"
        );
    }
    assert!(totals.0 < totals.1, "E20 over the cases {totals:?}");
}

#[test]
fn the_energy_never_increases_from_the_input_through_the_start_to_every_step() {
    let cases = [
        shapes::add_normal_noise(&shapes::cube(6), 0.3, 1),
        shapes::add_normal_noise(&shapes::cube(6), 0.1, 2),
        shapes::add_normal_noise(&shapes::icosphere(3), 0.2, 3),
        shapes::add_normal_noise(&shapes::torus(2.0, 0.7, 40, 20), 0.2, 4),
        shapes::add_normal_noise(&shapes::cad_part(0.1), 0.25, 5),
    ];
    for (k, noisy) in cases.iter().enumerate() {
        let (out, r) = run(noisy, &FlowOptions::default());
        assert_eq!(r.init_used, Init::Bnf, "case {k}");
        assert!(r.energy_start < r.energy_initial, "case {k}");
        let mut prev = r.energy_start;
        for s in &r.steps {
            assert!(
                s.energy <= prev,
                "case {k} step {}: {} > {prev}",
                s.step,
                s.energy
            );
            prev = s.energy;
        }
        assert!(
            matches!(
                r.stop_reason,
                StopReason::Converged | StopReason::Stationary
            ),
            "case {k}: {:?}",
            r.stop_reason
        );
        assert!(r.energy_final <= r.energy_start);
        let h = noisy.mean_edge_length();
        assert!(out.positions().iter().all(|p| p.is_finite()));
        for f in 0..out.faces().len() {
            assert!(
                out.face_area_vector(f).length() > 1e-6 * h * h,
                "case {k} face {f}"
            );
        }
        // consistent with a fresh evaluation
        let e = mesh_energy(&out, Energy::Tagc);
        assert!(
            (e - r.energy_final).abs() < 1e-9 * e,
            "{e} vs {}",
            r.energy_final
        );
    }
}

#[test]
fn clean_convex_shapes_and_the_tight_torus_stay_put_under_the_default() {
    for mesh in [
        shapes::icosphere(3),
        shapes::cube(5),
        shapes::dodecahedron(),
        shapes::torus(2.0, 0.7, 48, 24),
    ] {
        let (out, r) = run(&mesh, &FlowOptions::default());
        assert_eq!(
            r.init_used,
            Init::None,
            "{:?}",
            r.init_report.map(|b| b.checks)
        );
        let h = mesh.mean_edge_length();
        for (p, q) in out.positions().iter().zip(mesh.positions()) {
            assert!((*p - *q).length() <= 1e-6 * h);
        }
    }
}

#[test]
fn the_noise_level_filter_is_plain_filtering_at_the_count_it_chose() {
    let noisy = shapes::add_normal_noise(&shapes::cad_part(0.1), 0.3, 6);
    let h = noisy.mean_edge_length();
    let target = estimate_noise(&noisy);
    let opts = BnfOptions {
        normal_iterations: 40,
        ..Default::default()
    };
    let (auto, r) =
        bilateral_normal_filter_to_noise_level(&noisy, &opts, target, &mut |_| true).unwrap();
    let k = r.normal_iterations;
    assert!((crease::flow::bnf::FIRST_CHECK..=40).contains(&k));
    let plain = BnfOptions {
        normal_iterations: k,
        ..Default::default()
    };
    let (same, _) = bilateral_normal_filter(&noisy, &plain, &mut |_| true).unwrap();
    assert_eq!(auto.positions(), same.positions(), "k = {k}");
    // the displacement grows with the iterations, and the choice is the check nearest the
    // target among the last two
    let checks = &r.checks;
    assert!(
        checks.windows(2).all(|w| w[0].1 <= w[1].1 + 1e-12),
        "{checks:?}"
    );
    if r.reached_target {
        let t = target / h;
        let last = checks[checks.len() - 1];
        let closest = if checks.len() > 1 {
            let prev = checks[checks.len() - 2];
            if t - prev.1 < last.1 - t {
                prev.0
            } else {
                last.0
            }
        } else {
            last.0
        };
        assert_eq!(k, closest, "{checks:?}, target {t}");
    } else {
        assert_eq!(k, 40);
    }
    // an unreachable target runs the most iterations
    let (_, far) =
        bilateral_normal_filter_to_noise_level(&noisy, &opts, 100.0 * h, &mut |_| true).unwrap();
    assert_eq!(far.normal_iterations, 40);
    assert!(!far.reached_target);
    assert!(bilateral_normal_filter_to_noise_level(&noisy, &opts, 0.0, &mut |_| true).is_err());
}

#[test]
fn fine_detail_stops_the_filter_before_flat_faces_do() {
    // the displacement of a flat-faced part levels off below the noise level; a finely
    // detailed surface (a torus of 8 mesh rings around the tube) passes it early
    let flat = shapes::add_normal_noise(&shapes::cube(10), 0.2, 7);
    let fine = shapes::add_normal_noise(&shapes::torus(2.0, 0.5, 90, 8), 0.2, 7);
    let opts = BnfOptions {
        normal_iterations: 40,
        ..Default::default()
    };
    let k = |m: &Mesh| {
        bilateral_normal_filter_to_noise_level(m, &opts, estimate_noise(m), &mut |_| true)
            .unwrap()
            .1
            .normal_iterations
    };
    let (kf, kd) = (k(&flat), k(&fine));
    assert!(kd < kf, "fine {kd} vs flat {kf}");
}

#[test]
fn cancelling_during_the_initialisation_returns_the_filters_iterate_so_far() {
    let noisy = shapes::add_normal_noise(&shapes::cube(6), 0.3, 1);
    let clean = shapes::cube(6);
    let cancel_at = |k: usize| {
        let mut calls = 0;
        curvature_flow(&noisy, &FlowOptions::default(), &mut |p| {
            calls += 1;
            assert_eq!(p.step, 0, "cancelled during the initialisation");
            calls < k
        })
        .unwrap()
    };
    // before the filter's first check (iteration 5) no vertex is fitted: the input
    let (out, r) = cancel_at(3);
    assert_eq!(r.stop_reason, StopReason::Cancelled);
    assert_eq!(out.positions(), noisy.positions());
    assert_eq!(r.init_used, Init::None);
    // after it: the vertices fitted at the last check, a start the descent would take (a
    // lower energy, no face turned over), with most of the noise gone
    let (out, r) = cancel_at(8);
    assert_eq!(r.stop_reason, StopReason::Cancelled);
    assert_eq!(r.init_used, Init::Bnf);
    let init = r.init_report.as_ref().unwrap();
    assert_eq!(init.stop, crease::flow::bnf::BnfStop::Cancelled);
    assert!(!init.checks.is_empty(), "{:?}", init.checks);
    assert!(r.energy_final < r.energy_initial);
    assert_eq!(r.steps_taken, 0);
    for f in noisy.faces() {
        let n = |m: &Mesh| {
            let p = m.positions();
            let [a, b, c] = f.map(|i| p[i as usize]);
            (b - a).cross(c - a)
        };
        assert!(n(&out).dot(n(&noisy)) > 0.0, "a face turned over");
    }
    let (before, after) = (mean_angle_deg(&noisy, &clean), mean_angle_deg(&out, &clean));
    assert!(after < 0.5 * before, "{before} -> {after}");
    // and the run not cancelled goes on from there
    let (done, rd) = curvature_flow(&noisy, &FlowOptions::default(), &mut |_| true).unwrap();
    assert_ne!(rd.stop_reason, StopReason::Cancelled);
    assert!(mean_angle_deg(&done, &clean) <= after);
}

#[test]
fn init_none_is_the_papers_flow() {
    let noisy = shapes::add_normal_noise(&shapes::cube(5), 0.2, 3);
    let opts = FlowOptions {
        init: Init::None,
        strength: Strength::Discrepancy(1.0),
        descent: Descent::Hybrid,
        ..Default::default()
    };
    let (a, ra) = run(&noisy, &opts);
    let (b, _) = run(&noisy, &FlowOptions::paper());
    assert_eq!(ra.init_used, Init::None);
    assert_eq!(ra.energy_start, ra.energy_initial);
    assert_eq!(a.positions(), b.positions());
}

#[test]
fn the_default_unfolds_what_random_direction_noise_turned_over() {
    use crease::eval::noise::{add_noise, NoiseDirection, NoiseOptions};
    use crease::flow::untangle::folded_faces;
    let cube = shapes::cube(16);
    let (noisy, _) = add_noise(
        &cube,
        &NoiseOptions {
            sigma: 0.5,
            seed: 7,
            direction: NoiseDirection::Random,
            ..NoiseOptions::default()
        },
    )
    .unwrap();
    let folded = |m: &Mesh| {
        folded_faces(m.positions(), m.faces(), m.topology())
            .iter()
            .filter(|&&f| f)
            .count()
    };
    // faces turned by more than 90° from the clean cube's
    let turned = |m: &Mesh| {
        m.face_normals()
            .iter()
            .zip(cube.face_normals())
            .filter(|(a, b)| a.dot(*b) < 0.0)
            .count()
    };
    assert!(folded(&noisy) > 20 && turned(&noisy) > 20);
    let (out, report) = run(&noisy, &FlowOptions::default());
    assert_eq!(report.init_used, Init::Bnf);
    let u = report.init_untangle.expect("the initialisation unfolds");
    assert!(u.folded_before > 0 && u.folded_after == 0, "{u:?}");
    // a few corner faces may stay turned; the folds across the flat sides are gone
    let (before, after) = (turned(&noisy), turned(&out));
    assert!(after * 20 <= before, "{before} → {after} faces turned over");
    let (input, result) = (mean_angle_deg(&noisy, &cube), mean_angle_deg(&out, &cube));
    assert!(result < 0.25 * input, "{input}° → {result}°");
    eprintln!("{before} → {after} turned faces, {input:.2}° → {result:.2}°");
}

#[test]
fn the_filter_widens_its_range_for_strong_noise_only() {
    use crease::flow::normal_spread::median_adjacent_normal_distance;
    use crease::flow::{init_sigma_s, INIT_MIN_SIGMA_S};
    let cube = shapes::cube(16);
    for (sigma, wider) in [(0.1, false), (0.3, false), (0.7, true)] {
        let noisy = shapes::add_normal_noise(&cube, sigma, 2);
        let (_, report) = run(&noisy, &FlowOptions::default());
        // the kernel asked for (a narrow run kept instead reports its own)
        let b = report.init_report.expect("initialised");
        let s = b.narrowed_from.unwrap_or(b.options.sigma_s);
        let spread = median_adjacent_normal_distance(&noisy);
        assert_eq!(s, init_sigma_s(spread));
        assert_eq!(
            s > INIT_MIN_SIGMA_S,
            wider,
            "σ {sigma}: spread {spread}, σ_s {s}"
        );
    }
}

/// The start's filter on `mesh` as the default sets it up (σ_s from the normal spread, up to 40
/// normal iterations): its options, σ̂, and its results with the noise reading and with σ̂ as the
/// only target.
struct StartFilters {
    opts: BnfOptions,
    sigma_hat: f64,
    read: (Mesh, crease::flow::bnf::BnfReport),
    at_sigma: (Mesh, crease::flow::bnf::BnfReport),
}

fn start_filters(mesh: &Mesh) -> StartFilters {
    use crease::flow::bnf::bilateral_normal_filter_to_estimated_noise;
    use crease::flow::init_sigma_s;
    use crease::flow::normal_spread::median_adjacent_normal_distance;
    let opts = BnfOptions {
        normal_iterations: 40,
        sigma_s: init_sigma_s(median_adjacent_normal_distance(mesh)),
        ..Default::default()
    };
    let sigma_hat = estimate_noise(mesh);
    let read =
        bilateral_normal_filter_to_estimated_noise(mesh, &opts, sigma_hat, &mut |_| true).unwrap();
    let at_sigma =
        bilateral_normal_filter_to_noise_level(mesh, &opts, sigma_hat, &mut |_| true).unwrap();
    StartFilters {
        opts,
        sigma_hat,
        read,
        at_sigma,
    }
}

/// `clean` with noise of each kind the start reads, and that kind: white (σ 0.2 along the
/// normals), correlated (σ 0.3 over 2 rings), sparse (20% of the vertices at σ 0.6).
fn noisy_of_each_kind(clean: &Mesh, seed: u64) -> [(Mesh, crease::flow::noise_kind::NoiseKind); 3] {
    use crease::eval::{add_noise, NoiseOptions};
    use crease::flow::noise_kind::NoiseKind;
    let noisy = |o: NoiseOptions| add_noise(clean, &o).expect("noise").0;
    [
        (
            noisy(NoiseOptions {
                sigma: 0.2,
                seed,
                ..Default::default()
            }),
            NoiseKind::White,
        ),
        (
            noisy(NoiseOptions {
                sigma: 0.3,
                seed,
                correlation: 2,
                ..Default::default()
            }),
            NoiseKind::Correlated,
        ),
        (
            noisy(NoiseOptions {
                sigma: 0.6,
                seed,
                impulsive: Some(0.2),
                ..Default::default()
            }),
            NoiseKind::Sparse,
        ),
    ]
}

#[test]
fn the_default_reads_correlated_and_sparse_noise_and_filters_them_further() {
    use crease::flow::noise_kind::NoiseKind;
    let clean = shapes::cube(16);
    let cases = noisy_of_each_kind(&clean, 3);
    for (mesh, kind) in cases {
        let StartFilters {
            opts,
            sigma_hat,
            read: (read, r),
            at_sigma: (at_sigma, rs),
        } = start_filters(&mesh);
        let reading = r.noise.expect("read at the first check");
        // the result is the filter stopped at the target the reading settled on, or on
        // correlated noise that run, when it had the narrow kernel for every iteration, with the
        // narrow run's added vertex iterations (the cube is made of flat pieces: kept)
        let h = mesh.mean_edge_length();
        let final_target = reading.absolute_target(sigma_hat, h);
        let (at_target, t) =
            bilateral_normal_filter_to_noise_level(&mesh, &opts, final_target, &mut |_| true)
                .unwrap();
        assert_eq!(reading.kind, kind, "{reading:?}");
        let extra = reading.narrow_run(opts.sigma_s).extra_vertex_iterations;
        if kind == NoiseKind::Correlated && t.normal_iterations == opts.normal_iterations {
            let polished = BnfOptions {
                vertex_iterations: opts.vertex_iterations + extra,
                ..opts.clone()
            };
            let (p, _) = bilateral_normal_filter(&mesh, &polished, &mut |_| true).unwrap();
            assert_eq!(r.narrowed_from, Some(opts.sigma_s));
            assert_eq!(read.positions(), p.positions());
            assert!(mean_angle_deg(&read, &clean) < mean_angle_deg(&at_target, &clean));
        } else {
            assert_eq!(read.positions(), at_target.positions());
        }
        let (a_read, a_sigma) = (
            mean_angle_deg(&read, &clean),
            mean_angle_deg(&at_sigma, &clean),
        );
        eprintln!(
            "{kind:?}: {reading:?}; k {} vs {} at σ̂, {a_read:.2}° vs {a_sigma:.2}°",
            r.normal_iterations, rs.normal_iterations
        );
        if kind == NoiseKind::White {
            // white noise on flat faces: the displacement levels off below either target and
            // the filter runs all its iterations, as it does to σ̂
            assert_eq!(r.normal_iterations, 40, "{reading:?}");
            assert_eq!(read.positions(), at_sigma.positions());
        } else {
            // σ̂ stops the filter too early on these: more iterations, closer normals
            assert!(r.normal_iterations > rs.normal_iterations);
            assert!(a_read < 0.9 * a_sigma, "{a_read} vs {a_sigma}");
        }
        // flat faces: the range kernel is never widened
        assert_eq!(r.widened_from, None);
        // the default flow starts from that filtering
        let (_, fr) = run(&mesh, &FlowOptions::default());
        let b = fr.init_report.expect("initialised");
        assert_eq!(b.noise.map(|n| n.kind), Some(kind));
        assert_eq!(b.normal_iterations, r.normal_iterations);
    }
}

/// `clean` with Gaussian noise along its vertex normals of σ = `level(p)` mean edge lengths at
/// the vertex position `p` (a scanner's noise, whose level varies across the part).
fn with_noise_of_level(clean: &Mesh, seed: u64, level: impl Fn(glam::DVec3) -> f64) -> Mesh {
    let mut rng = crease::rng::StableRng::new(seed);
    let h = clean.mean_edge_length();
    let normals = clean.vertex_normals();
    let moved: Vec<_> = clean
        .positions()
        .iter()
        .zip(&normals)
        .map(|(p, n)| *p + *n * (rng.normal() * level(*p) * h))
        .collect();
    let mut m = clean.clone();
    m.set_positions(moved);
    m
}

/// The range of the x coordinates of `m`'s vertices, and their median.
fn x_range_and_median(m: &Mesh) -> (f64, f64, f64) {
    let mut x: Vec<f64> = m.positions().iter().map(|p| p.x).collect();
    x.sort_by(f64::total_cmp);
    (x[0], x[x.len() - 1], x[x.len() / 2])
}

#[test]
fn noise_whose_level_grows_across_a_part_gets_the_narrow_run_that_isolated_outliers_do_not() {
    use crease::flow::noise_kind::{NoiseKind, NARROW_SIGMA_S, VARYING_TAIL};
    let clean = shapes::cube(16);
    // σ growing linearly from 0 to 0.5 h along x
    let (lo, hi, _) = x_range_and_median(&clean);
    let mesh = with_noise_of_level(&clean, 7, |p| 0.5 * (p.x - lo) / (hi - lo));
    let StartFilters {
        opts,
        sigma_hat,
        read: (read, r),
        ..
    } = start_filters(&mesh);
    let reading = r.noise.expect("read at the first check");
    // the loud end gives the displacements a heavy tail, not that of outliers
    assert_eq!(reading.kind, NoiseKind::Sparse, "{reading:?}");
    assert!(
        reading.varying() && reading.tail < VARYING_TAIL,
        "{reading:?}"
    );
    assert_eq!(r.narrowed_from, Some(opts.sigma_s));
    assert_eq!(r.options.sigma_s, NARROW_SIGMA_S);
    // the sparse target alone stops the filter early and leaves the loud end noisy
    let h = mesh.mean_edge_length();
    let (at_target, t) = bilateral_normal_filter_to_noise_level(
        &mesh,
        &opts,
        reading.absolute_target(sigma_hat, h),
        &mut |_| true,
    )
    .unwrap();
    assert!(t.normal_iterations < r.normal_iterations, "{t:?}");
    let (a_read, a_target) = (
        mean_angle_deg(&read, &clean),
        mean_angle_deg(&at_target, &clean),
    );
    eprintln!("{reading:?}: {a_read:.2}° against {a_target:.2}° at the sparse target");
    assert!(a_read < 0.8 * a_target, "{a_read} vs {a_target}");
    // isolated outliers on the same cube keep the sparse target and make no narrow run
    let [_, _, (impulsive, kind)] = noisy_of_each_kind(&clean, 3);
    assert_eq!(kind, NoiseKind::Sparse);
    let s = start_filters(&impulsive);
    let n = s.read.1.noise.expect("read");
    assert!(!n.varying() && n.tail >= VARYING_TAIL, "{n:?}");
    assert_eq!(s.read.1.narrowed_from, None);
}

#[test]
fn correlated_noise_whose_level_grows_across_a_part_reads_as_correlated_not_sparse() {
    use crease::eval::{add_noise, NoiseOptions};
    use crease::flow::noise_kind::{NoiseKind, SPARSE_FACTOR, SPARSE_TAIL};
    let clean = shapes::cube(16);
    // correlated noise over 2 rings, its level growing from 0 to 0.5 h along x
    let (lo, hi, _) = x_range_and_median(&clean);
    let correlated = NoiseOptions {
        sigma: 0.5,
        seed: 5,
        correlation: 2,
        ..Default::default()
    };
    let full = add_noise(&clean, &correlated).expect("noise").0;
    let moved: Vec<_> = clean
        .positions()
        .iter()
        .zip(full.positions())
        .map(|(c, q)| *c + (*q - *c) * ((c.x - lo) / (hi - lo)))
        .collect();
    let mut mesh = clean.clone();
    mesh.set_positions(moved);
    let StartFilters {
        opts,
        read: (read, r),
        ..
    } = start_filters(&mesh);
    let reading = r.noise.expect("read at the first check");
    // the quiet end makes the tail heavy, as outliers would; the rest is correlated noise's
    assert!(reading.tail >= SPARSE_TAIL, "{reading:?}");
    assert_eq!(reading.kind, NoiseKind::Correlated, "{reading:?}");
    // the sparse target would have stopped the filter early, with the loud end still noisy
    let h = mesh.mean_edge_length();
    let sparse_target = SPARSE_FACTOR * reading.first_displacement * h;
    let (at_sparse, s) =
        bilateral_normal_filter_to_noise_level(&mesh, &opts, sparse_target, &mut |_| true).unwrap();
    assert!(s.normal_iterations < r.normal_iterations, "{s:?}");
    let (a_read, a_sparse) = (
        mean_angle_deg(&read, &clean),
        mean_angle_deg(&at_sparse, &clean),
    );
    eprintln!("{reading:?}: {a_read:.2}° against {a_sparse:.2}° at the sparse target");
    assert!(a_read < 0.8 * a_sparse, "{a_read} vs {a_sparse}");
}

#[test]
fn noise_at_two_levels_over_a_part_runs_the_narrow_kernel_on_past_the_estimate() {
    use crease::flow::noise_kind::{
        NoiseKind, MIXED_DROP, MIXED_MAX_ITERATIONS, MIXED_TAIL, NARROW_SIGMA_S,
    };
    let clean = shapes::cube(16);
    // 0.1 h along the normals where x is below the middle, 0.4 h elsewhere
    let (_, _, mid) = x_range_and_median(&clean);
    let mesh = with_noise_of_level(&clean, 11, |p| if p.x < mid { 0.1 } else { 0.4 });
    let StartFilters {
        opts,
        sigma_hat,
        read: (read, r),
        at_sigma: (at_sigma, rs),
    } = start_filters(&mesh);
    let reading = r.noise.expect("read at the first check");
    // white to σ̂ (a median: between the two levels), which the filter reaches at once; the
    // spread dropped as under white noise alone, but the tail is heavier than Gaussian
    assert_eq!(reading.kind, NoiseKind::White, "{reading:?}");
    assert!(rs.normal_iterations <= MIXED_MAX_ITERATIONS, "{rs:?}");
    assert!(
        reading.spread.0 >= MIXED_DROP * reading.spread.1,
        "{reading:?}"
    );
    assert!(reading.tail > MIXED_TAIL, "{reading:?}");
    assert_eq!(r.narrowed_from, Some(opts.sigma_s));
    assert_eq!(r.options.sigma_s, NARROW_SIGMA_S);
    // it found more noise than σ̂ sees
    let n = mesh.num_vertices() as f64;
    let moved = (read
        .positions()
        .iter()
        .zip(mesh.positions())
        .map(|(a, b)| (*a - *b).length_squared())
        .sum::<f64>()
        / n)
        .sqrt();
    assert!(
        moved > 1.1 * reading.sigma_hat * mesh.mean_edge_length(),
        "{moved} vs σ̂ {sigma_hat}"
    );
    let (a_read, a_sigma) = (
        mean_angle_deg(&read, &clean),
        mean_angle_deg(&at_sigma, &clean),
    );
    eprintln!("{reading:?}: {a_read:.2}° against {a_sigma:.2}° at σ̂");
    assert!(a_read < 0.6 * a_sigma, "{a_read} vs {a_sigma}");
}

#[test]
fn noise_of_every_kind_on_a_curved_surface_restarts_the_filter_with_a_wider_kernel() {
    use crease::flow::bnf::bilateral_normal_filter_to_estimated_noise;
    use crease::flow::bnf::FIRST_CHECK;
    use crease::flow::noise_kind::{NoiseKind, CURVED_SIGMA_S, CURVED_SPREAD};
    use crease::flow::normal_spread::normal_spread;
    // a sphere coarse enough that its faces turn by more than CURVED_SPREAD from one to the next
    let clean = shapes::icosphere(3);
    for (mesh, kind) in noisy_of_each_kind(&clean, 5) {
        let StartFilters {
            opts,
            sigma_hat,
            read: (read, r),
            ..
        } = start_filters(&mesh);
        let reading = r.noise.expect("read");
        eprintln!("{kind:?}: {reading:?}, from σ_s {}", opts.sigma_s);
        assert!(opts.sigma_s < CURVED_SIGMA_S);
        assert_eq!(r.widened_from, Some(opts.sigma_s), "{reading:?}");
        assert_eq!(r.options.sigma_s, CURVED_SIGMA_S);
        // the restart is exactly the filter run with the wider kernel from the start
        let wide = BnfOptions {
            sigma_s: CURVED_SIGMA_S,
            ..opts.clone()
        };
        let (direct, d) =
            bilateral_normal_filter_to_estimated_noise(&mesh, &wide, sigma_hat, &mut |_| true)
                .unwrap();
        assert_eq!(read.positions(), direct.positions());
        assert_eq!((&r.checks, r.noise), (&d.checks, d.noise));
        assert_eq!(d.widened_from, None);
        // what the narrow kernel saw: the same kind, on a surface curved where it was looked at
        let narrow_reading = match kind {
            NoiseKind::Sparse => {
                // at the first check
                let (first, f) = bilateral_normal_filter(
                    &mesh,
                    &BnfOptions {
                        normal_iterations: FIRST_CHECK,
                        ..opts.clone()
                    },
                    &mut |_| true,
                )
                .unwrap();
                let s = normal_spread(first.positions(), mesh.faces(), mesh.topology());
                assert!(s > CURVED_SPREAD, "{s} {f:?}");
                s
            }
            _ => {
                // where the narrow filter, with the target the reading gives, stops
                let k = (FIRST_CHECK..=opts.normal_iterations)
                    .map(|k| {
                        let o = BnfOptions {
                            normal_iterations: k,
                            ..opts.clone()
                        };
                        bilateral_normal_filter(&mesh, &o, &mut |_| true).unwrap().0
                    })
                    .map(|m| normal_spread(m.positions(), mesh.faces(), mesh.topology()))
                    .fold(f64::INFINITY, f64::min);
                // the spread only falls as the filter goes on; even its least is curved
                assert!(k > CURVED_SPREAD, "{k}");
                k
            }
        };
        eprintln!("{kind:?}: narrow kernel's spread {narrow_reading:.4}");
        // progress counts on through the restart, whose iterations are added to the total
        let mut steps = Vec::new();
        bilateral_normal_filter_to_estimated_noise(&mesh, &opts, sigma_hat, &mut |p| {
            steps.push((p.step, p.total));
            true
        })
        .unwrap();
        assert!(
            steps
                .windows(2)
                .all(|w| w[0].0 < w[1].0 && w[0].1 <= w[1].1),
            "{steps:?}"
        );
        assert!(steps.iter().all(|&(s, t)| s <= t), "{steps:?}");
        let plain = opts.normal_iterations + opts.vertex_iterations;
        let last_total = steps.last().unwrap().1;
        match kind {
            NoiseKind::Sparse => assert_eq!(last_total, plain + FIRST_CHECK, "{steps:?}"),
            _ => assert!(last_total > plain + FIRST_CHECK, "{steps:?}"),
        }
        // and the wider kernel leaves the sphere's normals closer to the clean ones than the
        // narrow one run to the same displacement
        let narrow = bilateral_normal_filter_to_noise_level(
            &mesh,
            &opts,
            reading.absolute_target(sigma_hat, mesh.mean_edge_length()),
            &mut |_| true,
        )
        .unwrap()
        .0;
        let (a_wide, a_narrow) = (
            mean_angle_deg(&read, &clean),
            mean_angle_deg(&narrow, &clean),
        );
        eprintln!("{kind:?}: wider kernel {a_wide:.3}°, narrow {a_narrow:.3}°");
        assert!(a_wide < a_narrow, "{a_wide} vs {a_narrow}");
    }
}

#[test]
fn smooth_detail_is_not_read_as_correlated_noise() {
    use crease::flow::noise_kind::{
        NoiseKind, CORRELATED_RATIO, CORRELATED_SPREAD_DROP, MIN_NOISE,
    };
    // clean, smoothly bumpy closed surfaces: the filter's first iterations displace them by
    // more than the (near zero) noise estimate, as correlated noise would, but leave their
    // normals about as spread as they were
    let bumpy = |amp: f64, freq: f64, level: usize| {
        let s = shapes::icosphere(level);
        let p: Vec<glam::DVec3> = s
            .positions()
            .iter()
            .map(|v| {
                *v * (1.0 + amp * (freq * v.x).sin() * (freq * v.y).sin() * (freq * v.z).cos())
            })
            .collect();
        Mesh::new(p, s.faces().to_vec()).unwrap()
    };
    for (name, mesh) in [
        ("bumpy sphere", bumpy(0.03, 5.0, 3)),
        ("coarse torus", shapes::torus(2.0, 0.8, 24, 8)),
    ] {
        let StartFilters { read: (_, r), .. } = start_filters(&mesh);
        let n = r.noise.expect("read");
        eprintln!("{name}: {n:?}");
        assert!(n.sigma_hat >= MIN_NOISE, "{name}: {n:?}");
        assert!(
            n.first_displacement > CORRELATED_RATIO * n.sigma_hat,
            "{name}: {n:?}"
        );
        assert!(
            n.spread.0 < CORRELATED_SPREAD_DROP * n.spread.1,
            "{name}: {n:?}"
        );
        assert_eq!(n.kind, NoiseKind::White, "{name}");
    }
}

#[test]
fn a_filter_converged_on_weak_noise_caps_its_target() {
    use crease::flow::noise_kind::{NoiseKind, CONVERGED_GROWTH, SPARSE_FACTOR};
    // at σ = 0.1 the noise estimate of a part with creases reads above the noise, and the
    // filter's displacement has stopped growing by the second check: the target is capped at
    // 1.1 × the first check's displacement; at σ = 0.3 the filter is still removing noise there
    let clean = shapes::cad_part(0.06);
    for (sigma, capped) in [(0.1, true), (0.3, false)] {
        let noisy = shapes::add_normal_noise(&clean, sigma, 1);
        let h = noisy.mean_edge_length();
        let StartFilters {
            opts,
            read: (read, r),
            at_sigma: (_, rs),
            ..
        } = start_filters(&noisy);
        let n = r.noise.expect("read");
        eprintln!(
            "σ {sigma}: {n:?}; k {} vs {} at σ̂",
            r.normal_iterations, rs.normal_iterations
        );
        assert_eq!(n.kind, NoiseKind::White);
        let growth = n.growth.expect("second check done");
        assert!((growth - (r.checks[1].1 / r.checks[0].1 - 1.0)).abs() < 1e-12);
        assert_eq!(n.capped, capped, "{n:?}");
        assert_eq!(growth < CONVERGED_GROWTH, capped, "{n:?}");
        if capped {
            assert!((n.target - SPARSE_FACTOR * n.first_displacement).abs() < 1e-12);
            assert!(n.target < n.sigma_hat);
            let (at, _) =
                bilateral_normal_filter_to_noise_level(&noisy, &opts, n.target * h, &mut |_| true)
                    .unwrap();
            assert_eq!(read.positions(), at.positions());
        } else {
            assert_eq!(n.target, n.sigma_hat);
        }
        // a lower target never means more iterations
        assert!(r.normal_iterations <= rs.normal_iterations);
    }
}

#[test]
fn correlated_or_strong_white_noise_on_flat_pieces_keeps_the_narrow_kernel_run() {
    use crease::eval::{add_noise, NoiseOptions};
    use crease::flow::bnf::FIRST_CHECK;
    use crease::flow::noise_kind::{
        NoiseKind, CORRELATED_EXTRA_VERTEX_ITERATIONS, CURVED_SPREAD, NARROW_SIGMA_S,
        STRONG_SIGMA_S,
    };
    use crease::flow::normal_spread::normal_spread;
    let noisy = |clean: &Mesh, sigma: f64, correlation: usize| {
        let o = NoiseOptions {
            sigma,
            seed: 7,
            correlation,
            ..Default::default()
        };
        add_noise(clean, &o).expect("noise").0
    };
    let filtered = |m: &Mesh, o: &BnfOptions| bilateral_normal_filter(m, o, &mut |_| true).unwrap();
    // flat pieces (a cube) and a curved surface (a coarse sphere), under strong white noise and
    // under correlated noise
    let (cube, sphere) = (shapes::cube(16), shapes::icosphere(3));
    let cases = [
        (&cube, noisy(&cube, 0.5, 0), NoiseKind::White, true),
        (&cube, noisy(&cube, 0.5, 2), NoiseKind::Correlated, true),
        (&sphere, noisy(&sphere, 0.5, 0), NoiseKind::White, false),
        (
            &sphere,
            noisy(&sphere, 0.5, 2),
            NoiseKind::Correlated,
            false,
        ),
    ];
    for (clean, mesh, kind, flat) in cases {
        let StartFilters {
            opts,
            sigma_hat,
            read: (read, r),
            ..
        } = start_filters(&mesh);
        let reading = r.noise.expect("read");
        assert_eq!(reading.kind, kind, "{reading:?}");
        let plan = reading.narrow_run(opts.sigma_s);
        // the run to the target the reading gave, with the kernel asked for
        let target = reading.absolute_target(sigma_hat, mesh.mean_edge_length());
        let (to_target, t) =
            bilateral_normal_filter_to_noise_level(&mesh, &opts, target, &mut |_| true).unwrap();
        let narrow_opts = BnfOptions {
            sigma_s: NARROW_SIGMA_S,
            ..opts.clone()
        };
        // the narrow run, as the reading's plan makes it: on strong white noise the filter
        // again on the surface of the run to the target, for the iterations it left; on
        // correlated noise from the input for every iteration, decided on its own vertex
        // iterations and then given more (bit-identical to a run with them all)
        let (narrow, decided_on) = if kind == NoiseKind::White {
            assert!(opts.sigma_s >= STRONG_SIGMA_S, "{}", opts.sigma_s);
            assert!(plan.continues && plan.extra_vertex_iterations == 0);
            let o = BnfOptions {
                normal_iterations: (opts.normal_iterations - t.normal_iterations).max(FIRST_CHECK),
                ..narrow_opts.clone()
            };
            let n = filtered(&to_target, &o).0;
            (n.clone(), n)
        } else {
            assert!(!plan.continues);
            assert_eq!(
                plan.extra_vertex_iterations,
                CORRELATED_EXTRA_VERTEX_ITERATIONS
            );
            let o = BnfOptions {
                vertex_iterations: opts.vertex_iterations + CORRELATED_EXTRA_VERTEX_ITERATIONS,
                ..narrow_opts.clone()
            };
            (filtered(&mesh, &o).0, filtered(&mesh, &narrow_opts).0)
        };
        let s = normal_spread(decided_on.positions(), mesh.faces(), mesh.topology());
        eprintln!(
            "{kind:?} flat {flat}: σ_s {:.3}, {} iterations to the target, narrow spread {s:.4}",
            opts.sigma_s, t.normal_iterations
        );
        if flat {
            // the narrow run differs from the run to the target, and is kept
            assert!(t.normal_iterations < opts.normal_iterations);
            assert!(s < CURVED_SPREAD, "{s}");
            assert_eq!(r.narrowed_from, Some(opts.sigma_s));
            assert_eq!(r.options.sigma_s, NARROW_SIGMA_S);
            assert_eq!(r.noise, Some(reading));
            assert_eq!(read.positions(), narrow.positions());
            let (normal_iterations, vertex_iterations) = if kind == NoiseKind::White {
                (
                    t.normal_iterations
                        + (opts.normal_iterations - t.normal_iterations).max(FIRST_CHECK),
                    2 * opts.vertex_iterations,
                )
            } else {
                (
                    opts.normal_iterations,
                    opts.vertex_iterations + CORRELATED_EXTRA_VERTEX_ITERATIONS,
                )
            };
            assert_eq!(
                (r.normal_iterations, r.vertex_iterations),
                (normal_iterations, vertex_iterations)
            );
            // closer to the clean cube than the run to the target, and than the narrow kernel
            // run from the input for every iteration with the filter's own vertex iterations
            let plain = filtered(&mesh, &narrow_opts).0;
            let (a_narrow, a_target, a_plain) = (
                mean_angle_deg(&read, clean),
                mean_angle_deg(&to_target, clean),
                mean_angle_deg(&plain, clean),
            );
            eprintln!(
                "narrow {a_narrow:.2}° against {a_target:.2}° to the target, {a_plain:.2}° plain"
            );
            assert!(a_narrow < 0.9 * a_target, "{a_narrow} vs {a_target}");
            assert!(a_narrow < a_plain, "{a_narrow} vs {a_plain}");
            // the report measures the displacement from the input (closed: every vertex free)
            let sum: f64 = (read.positions().iter().zip(mesh.positions()))
                .map(|(a, b)| (*a - *b).length_squared())
                .sum();
            let rms = (sum / mesh.num_vertices() as f64).sqrt() / mesh.mean_edge_length();
            assert!(
                (r.rms_displacement - rms).abs() < 1e-9 * rms,
                "{} vs {rms}",
                r.rms_displacement
            );
        } else {
            assert!(s >= CURVED_SPREAD, "{s}");
            assert_eq!(r.narrowed_from, None);
            assert_ne!(read.positions(), narrow.positions());
        }
        // the default flow starts from that filtering
        let (_, fr) = run(&mesh, &FlowOptions::default());
        let b = fr.init_report.expect("initialised");
        assert_eq!(
            (b.narrowed_from, b.normal_iterations),
            (r.narrowed_from, r.normal_iterations)
        );
    }
}

#[test]
fn white_noise_with_a_correlated_part_on_flat_pieces_keeps_the_narrow_kernel_run() {
    use crease::eval::{add_noise, NoiseOptions};
    use crease::flow::noise_kind::{
        NoiseKind, CORRELATED_EXTRA_VERTEX_ITERATIONS, MIXED_MAX_ITERATIONS, MIXED_RATIO,
        NARROW_SIGMA_S,
    };
    // correlated noise (0.3 h over 3 rings) with white noise (0.1 h) on top, as a scanner's
    let mixed = |clean: &Mesh, seed: u64| {
        let correlated = NoiseOptions {
            sigma: 0.3,
            seed,
            correlation: 3,
            ..Default::default()
        };
        let c = add_noise(clean, &correlated).expect("noise").0;
        let white = NoiseOptions {
            sigma: 0.1,
            seed: seed + 1,
            ..Default::default()
        };
        add_noise(&c, &white).expect("noise").0
    };
    let cube = shapes::cube(24);
    for seed in [3, 5] {
        let mesh = mixed(&cube, seed);
        let StartFilters {
            opts,
            sigma_hat,
            read: (read, r),
            at_sigma: (at_sigma, rs),
        } = start_filters(&mesh);
        let reading = r.noise.expect("read");
        // σ̂ sees the white part: the reading is white and the filter reaches it at once
        assert_eq!(reading.kind, NoiseKind::White, "{reading:?}");
        assert!(rs.normal_iterations <= MIXED_MAX_ITERATIONS, "{rs:?}");
        assert_eq!(opts.sigma_s, NARROW_SIGMA_S);
        // kept: the narrow kernel from the input for every iteration, with the added vertex
        // iterations (bit-identical to one run with them all)
        assert_eq!(r.narrowed_from, Some(opts.sigma_s), "{r:?}");
        let all = BnfOptions {
            vertex_iterations: opts.vertex_iterations + CORRELATED_EXTRA_VERTEX_ITERATIONS,
            ..opts.clone()
        };
        let (whole, _) = bilateral_normal_filter(&mesh, &all, &mut |_| true).unwrap();
        assert_eq!(read.positions(), whole.positions());
        assert!(r.rms_displacement > MIXED_RATIO * sigma_hat / mesh.mean_edge_length());
        // and much better than the filter stopped at σ̂, which left the correlated part in
        let (kept, stopped) = (
            mean_angle_deg(&read, &cube),
            mean_angle_deg(&at_sigma, &cube),
        );
        assert!(kept < 0.7 * stopped, "{kept} against {stopped}");
    }
}

#[test]
fn the_descent_settles_sooner_where_the_start_read_a_curved_surface() {
    use crease::flow::curvature_flow::{CURVED_SETTLE, DEFAULT_SETTLE};
    let settled_at = |mesh: &Mesh, f: f64| {
        run(
            mesh,
            &FlowOptions {
                strength: Strength::Settle(f),
                curved_settle: None,
                ..FlowOptions::default()
            },
        )
    };
    // coarse tori, where every kind of noise widens the start's range kernel, and a cube,
    // whose flat faces never do
    let mut sooner = 0;
    let torus = |nu, nv| shapes::torus(1.0, 0.4, nu, nv);
    let curved = noisy_of_each_kind(&torus(32, 12), 5)
        .map(|(m, _)| m)
        .into_iter()
        .chain([shapes::add_normal_noise(&torus(48, 16), 0.3, 5)])
        .map(|m| (m, true));
    let cube = [(shapes::add_normal_noise(&shapes::cube(8), 0.2, 3), false)];
    for (mesh, curved) in curved.chain(cube) {
        let (out, r) = run(&mesh, &FlowOptions::default());
        let b = r.init_report.as_ref().expect("initialised");
        assert_eq!(b.widened_from.is_some(), curved, "{:?}", b.noise);
        let f = if curved {
            CURVED_SETTLE
        } else {
            DEFAULT_SETTLE
        };
        assert_eq!(r.settle, Some(f));
        // the default is the run settled at that fraction
        let (same, rs) = settled_at(&mesh, f);
        assert_eq!(out.positions(), same.positions());
        assert_eq!(rs.settle, Some(f));
        if curved {
            // the same trajectory, cut where the energy settles at the larger fraction: never
            // later than at the default one
            let (_, r5) = settled_at(&mesh, DEFAULT_SETTLE);
            assert!(
                r.steps_taken <= r5.steps_taken,
                "{} {}",
                r.steps_taken,
                r5.steps_taken
            );
            sooner += usize::from(r.steps_taken < r5.steps_taken);
            let e = |k: usize| {
                r5.steps
                    .get(k.wrapping_sub(1))
                    .map_or(r5.energy_start, |s| s.energy)
            };
            assert_eq!(e(r.steps_taken).to_bits(), r.energy_final.to_bits());
        }
    }
    assert!(sooner > 0, "the curved fraction changed no run");
    // a fraction asked for holds everywhere: through the registry, `settle` turns the curved
    // fraction off
    use crease::eval::denoiser::{option_map, CurvatureFlowMethod, Request};
    let with = |opts: &[(&'static str, f64)]| {
        let request = Request {
            options: option_map(opts.iter().copied()),
            ..Default::default()
        };
        CurvatureFlowMethod(Energy::Tagc)
            .flow_options(&request)
            .expect("valid")
    };
    assert_eq!(with(&[]).curved_settle, Some(CURVED_SETTLE));
    let asked = with(&[("settle", 0.05)]);
    assert_eq!(
        (asked.strength, asked.curved_settle),
        (Strength::Settle(0.05), None)
    );
}
