//! The level-set model's default strength (the discrepancy rule) on generated noisy masks.

//!
//! The tests build their masks in code ([`noisy_mask`]); the ignored ones print the README's table
//! (`table`), the estimate against the truth at several windows (`calibration`) and a trajectory
//! of the displacement (`trajectory`, `SHAPE=disc SIGMA=4`).

use crease::curve::shapes::{mask_test_shape, noisy_mask, MaskShape};
use crease::curve::{
    estimate_contour_noise, estimate_mask_noise, level_set_from_mask, marching_squares,
    rms_over_contour, symmetric_difference_area, CurveError, LevelSetOptions, Mask, Shape,
    StopReason,
};
use crease::rng::StableRng;
use glam::DVec2;

/// RMS distance of the mask's boundary to the clean shape (the noise the mask shows).
fn true_noise(mask: &Mask, clean: &Shape) -> f64 {
    let c = marching_squares(&mask.to_grid(), 0.0);
    rms_over_contour(&c, |p| clean.boundary_distance(p))
}

fn rel_sym_diff(s: &Shape, clean: &Shape) -> f64 {
    symmetric_difference_area(s, clean) / clean.area()
}

#[test]
#[ignore]
fn calibration() {
    for kind in MaskShape::ALL {
        for sigma in [0.0, 1.0, 2.5, 4.0] {
            for seed in [1, 2, 3] {
                let mask = noisy_mask(kind, 256, sigma, seed);
                let clean = mask_test_shape(kind, 256);
                let t = true_noise(&mask, &clean);
                let c = marching_squares(&mask.to_grid(), 0.0);
                let mut line = format!("{:7} σ={sigma:3} seed {seed}: true {t:.3}", kind.name());
                for w in [12.0, 16.0, 20.0, 24.0] {
                    let e = crease::curve::estimate_contour_noise(&c, 1.0, w).unwrap();
                    line += &format!(" | W{w} {:.3} r {:.2}", e.sigma, t / e.sigma);
                }
                println!("{line}");
            }
        }
    }
}

#[test]
#[ignore]
fn table() {
    let cases: Vec<(MaskShape, f64)> = std::env::var("CASES")
        .ok()
        .map(|v| {
            v.split(',')
                .map(|c| {
                    let (k, s) = c.split_once(':').unwrap();
                    let kind = *MaskShape::ALL.iter().find(|m| m.name() == k).unwrap();
                    (kind, s.parse().unwrap())
                })
                .collect()
        })
        .unwrap_or_else(|| {
            vec![
                (MaskShape::L, 2.5),
                (MaskShape::Square, 1.0),
                (MaskShape::Disc, 4.0),
                (MaskShape::Cross, 2.5),
                (MaskShape::L, 4.0),
                (MaskShape::Disc, 0.0),
            ]
        });
    println!("| case | true σ | σ̂ | input | default | steps, stop | time 10 | time 100 |");
    println!("|---|---|---|---|---|---|---|---|");
    for (kind, sigma) in cases {
        let seed = 1;
        let mask = noisy_mask(kind, 256, sigma, seed);
        let clean = mask_test_shape(kind, 256);
        let input = marching_squares(&mask.to_grid(), 0.0);
        let t = true_noise(&mask, &clean);
        let (def, rep) = level_set_from_mask(&mask, &LevelSetOptions::default()).unwrap();
        let run = |time: f64| {
            let o = LevelSetOptions {
                time: Some(time),
                ..Default::default()
            };
            let (r, rep) = level_set_from_mask(&mask, &o).unwrap();
            (rel_sym_diff(&r.contour, &clean), rep.final_energy())
        };
        let (t10, e10) = run(10.0);
        let (t100, e100) = run(100.0);
        println!(
            "| {} σ = {sigma} | {t:.2} | {:.2} | {:.2}% | **{:.2}%** (E {:.1}) | {}, {:?} (D {:.2}) | {:.2}% (E {e10:.1}) | {:.2}% (E {e100:.1}) |",
            kind.name(),
            rep.noise_estimate.unwrap(),
            100.0 * rel_sym_diff(&input, &clean),
            100.0 * rel_sym_diff(&def.contour, &clean),
            rep.final_energy(),
            rep.steps,
            rep.stop_reason,
            rep.displacement.unwrap(),
            100.0 * t10,
            100.0 * t100,
        );
    }
}

#[test]
#[ignore]
fn trajectory() {
    use crease::curve::{level_set_flow, reinitialise, rms_displacement};
    let kind = match std::env::var("SHAPE").as_deref() {
        Ok("square") => MaskShape::Square,
        Ok("disc") => MaskShape::Disc,
        Ok("cross") => MaskShape::Cross,
        _ => MaskShape::L,
    };
    let sigma: f64 = std::env::var("SIGMA")
        .map(|s| s.parse().unwrap())
        .unwrap_or(2.5);
    let mask = noisy_mask(kind, 256, sigma, 1);
    let clean = mask_test_shape(kind, 256);
    let mut phi0 = mask.to_grid();
    reinitialise(&mut phi0);
    let mut phi = phi0.clone();
    let t = true_noise(&mask, &clean);
    let mut time = 0.0;
    println!("true σ {t:.3}");
    for dt in [
        1.0, 1.0, 1.0, 2.0, 5.0, 5.0, 5.0, 10.0, 10.0, 10.0, 25.0, 25.0, 50.0, 50.0, 100.0,
    ] {
        let o = LevelSetOptions {
            time: Some(dt),
            ..Default::default()
        };
        let (r, rep) = level_set_flow(&phi, &mask, &o).unwrap();
        phi = r.phi;
        time += dt;
        println!(
            "t {time:5}: D {:.3} symdiff {:.3}% E {:.2}",
            rms_displacement(&phi, &phi0),
            100.0 * rel_sym_diff(&r.contour, &clean),
            rep.final_energy()
        );
    }
}

#[test]
fn estimate_matches_white_noise_on_a_polygon() {
    // A 300 × 300 square sampled every unit, each vertex moved along its normal by N(0, σ²):
    // the parabola's leverage over 33 points is ≈ 0.07, so σ̂ ≈ 0.97 σ at the vertices; the
    // resampling at uniform arc length interpolates between vertices (the noise lengthens the
    // loop, so the samples drift off the vertices), which scales white noise by between
    // √(2/3) ≈ 0.82 (half-way) and 1 (on a vertex).
    for (sigma, seed) in [(0.1, 1), (0.2, 2)] {
        let mut rng = StableRng::new(seed);
        let mut pts = Vec::new();
        let side = 300;
        for e in 0..4 {
            for k in 0..side {
                let t = k as f64;
                let d = sigma * rng.normal();
                pts.push(match e {
                    0 => DVec2::new(t, -d),
                    1 => DVec2::new(side as f64 + d, t),
                    2 => DVec2::new(side as f64 - t, side as f64 + d),
                    _ => DVec2::new(-d, side as f64 - t),
                });
            }
        }
        let shape = Shape::from_oriented(vec![pts]);
        let e = estimate_contour_noise(&shape, 1.0, 16.0).unwrap();
        assert!(
            (0.78..=1.0).contains(&(e.sigma / sigma)),
            "σ = {sigma}: σ̂ = {}",
            e.sigma
        );
        assert!(e.samples > 1000);
    }
}

#[test]
fn estimate_tracks_the_noise_of_generated_masks() {
    // The truth: the RMS distance of the mask's boundary to the clean shape. σ̂ sees the part
    // of it finer than the window (the noise here is correlated over 4 px and grows longer in
    // arc length as σ grows), documented as 0.45–0.9 of the truth.
    let mut ratios = Vec::new();
    for kind in MaskShape::ALL {
        for sigma in [1.0, 2.5, 4.0] {
            for seed in [1, 2] {
                let mask = noisy_mask(kind, 256, sigma, seed);
                let t = true_noise(&mask, &mask_test_shape(kind, 256));
                let e = estimate_mask_noise(&mask).unwrap();
                let r = e.sigma / t;
                assert!(
                    (0.4..=0.95).contains(&r),
                    "{} σ = {sigma} seed {seed}: σ̂ {} vs true {t}",
                    kind.name(),
                    e.sigma
                );
                ratios.push(r);
            }
        }
    }
    // Monotone in the noise: a larger σ gives a larger σ̂ on the same shape and seed.
    for kind in MaskShape::ALL {
        let est: Vec<f64> = [1.0, 2.5, 4.0]
            .iter()
            .map(|&s| {
                estimate_mask_noise(&noisy_mask(kind, 256, s, 3))
                    .unwrap()
                    .sigma
            })
            .collect();
        assert!(
            est[0] < est[1] && est[1] < est[2],
            "{} {est:?}",
            kind.name()
        );
    }
    // Clean masks: axis-aligned edges are exact (σ̂ = 0); the disc shows its staircase only.
    for kind in [MaskShape::L, MaskShape::Square, MaskShape::Cross] {
        assert_eq!(
            estimate_mask_noise(&noisy_mask(kind, 256, 0.0, 1))
                .unwrap()
                .sigma,
            0.0
        );
    }
    let disc = estimate_mask_noise(&noisy_mask(MaskShape::Disc, 256, 0.0, 1)).unwrap();
    assert!(disc.sigma > 0.05 && disc.sigma < 0.4, "{}", disc.sigma);
    assert!(!ratios.is_empty());
}

#[test]
fn default_beats_the_input_and_time_10_on_the_noisy_l() {
    let mask = noisy_mask(MaskShape::L, 256, 2.5, 1);
    let clean = mask_test_shape(MaskShape::L, 256);
    let input = rel_sym_diff(&marching_squares(&mask.to_grid(), 0.0), &clean);
    let (def, rep) = level_set_from_mask(&mask, &LevelSetOptions::default()).unwrap();
    let d = rel_sym_diff(&def.contour, &clean);
    let (t10, rep10) = level_set_from_mask(
        &mask,
        &LevelSetOptions {
            time: Some(10.0),
            ..Default::default()
        },
    )
    .unwrap();
    let d10 = rel_sym_diff(&t10.contour, &clean);
    assert!(
        d < input && d < 0.8 * d10,
        "input {input}, time 10 {d10}, default {d}"
    );
    assert!(rep.final_energy() < rep10.final_energy());
    assert_eq!(def.contour.polygons.len(), 1);
    // The report: estimate, target, reason; the target was reached at the stop.
    let (sigma, goal, reached) = (
        rep.noise_estimate.unwrap(),
        rep.target_displacement.unwrap(),
        rep.displacement.unwrap(),
    );
    assert_eq!(goal, sigma);
    assert_eq!(rep.stop_reason, StopReason::Discrepancy);
    assert!(
        reached >= goal && reached < 1.1 * goal,
        "{reached} vs {goal}"
    );
    assert!(rep.time > 10.0 && rep.time < 300.0);
    // A fixed time reports no rule.
    assert!(rep10.noise_estimate.is_none() && rep10.target_displacement.is_none());
    assert_eq!(rep10.stop_reason, StopReason::TimeReached);
}

#[test]
fn default_leaves_clean_masks_nearly_unchanged() {
    // The disc: only its staircase is smoothed.
    let mask = noisy_mask(MaskShape::Disc, 256, 0.0, 1);
    let clean = mask_test_shape(MaskShape::Disc, 256);
    let input = marching_squares(&mask.to_grid(), 0.0);
    let (res, rep) = level_set_from_mask(&mask, &LevelSetOptions::default()).unwrap();
    let moved = symmetric_difference_area(&res.contour, &input) / clean.area();
    assert!(moved < 0.006, "moved {moved}");
    assert!(rel_sym_diff(&res.contour, &clean) <= rel_sym_diff(&input, &clean) + 1e-3);
    assert!((res.contour.area() / input.area() - 1.0).abs() < 0.005);
    assert!(rep.displacement.unwrap() < 0.5);
    // The square's edges are exactly straight: σ̂ = 0 and the input comes back at step 0.
    let mask = noisy_mask(MaskShape::Square, 256, 0.0, 1);
    let (res, rep) = level_set_from_mask(&mask, &LevelSetOptions::default()).unwrap();
    assert_eq!(rep.steps, 0);
    assert_eq!(rep.stop_reason, StopReason::Discrepancy);
    let input = marching_squares(&mask.to_grid(), 0.0);
    assert!(symmetric_difference_area(&res.contour, &input) < 1.0);
}

#[test]
fn bad_inputs_are_errors() {
    let mask = noisy_mask(MaskShape::Disc, 64, 1.0, 1);
    let bad = |o: LevelSetOptions| {
        matches!(
            level_set_from_mask(&mask, &o),
            Err(CurveError::InvalidOption(_))
        )
    };
    assert!(bad(LevelSetOptions {
        discrepancy: 0.0,
        ..Default::default()
    }));
    assert!(bad(LevelSetOptions {
        discrepancy: f64::NAN,
        ..Default::default()
    }));
    assert!(bad(LevelSetOptions {
        noise: Some(-1.0),
        ..Default::default()
    }));
    assert!(bad(LevelSetOptions {
        max_time: 0.0,
        ..Default::default()
    }));
    // A blob too small to tell noise from shape.
    let mut tiny = Mask {
        nx: 12,
        ny: 12,
        origin: DVec2::splat(0.5),
        dx: 1.0,
        inside: vec![false; 144],
    };
    for j in 4..7 {
        for i in 4..7 {
            tiny.inside[j * 12 + i] = true;
        }
    }
    let e = level_set_from_mask(&tiny, &LevelSetOptions::default()).unwrap_err();
    assert!(e.to_string().contains("too short"), "{e}");
    // …but an explicit time or noise level works.
    level_set_from_mask(
        &tiny,
        &LevelSetOptions {
            time: Some(1.0),
            ..Default::default()
        },
    )
    .unwrap();
    level_set_from_mask(
        &tiny,
        &LevelSetOptions {
            noise: Some(0.2),
            max_time: 5.0,
            ..Default::default()
        },
    )
    .unwrap();
    let empty = Mask {
        inside: vec![false; 144],
        ..tiny.clone()
    };
    assert!(matches!(
        estimate_mask_noise(&empty),
        Err(CurveError::EmptyMask)
    ));
    let c = marching_squares(&mask.to_grid(), 0.0);
    assert!(estimate_contour_noise(&c, 0.0, 16.0).is_err());
    assert!(estimate_contour_noise(&c, 1.0, 1.5).is_err());
}
