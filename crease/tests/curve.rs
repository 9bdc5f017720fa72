//! Tests of the planar curve models (polygon and level set) and of curve file I/O.

use crease::curve::shapes::{self, L_SHAPE_AREA, L_SHAPE_CORNERS};
use crease::curve::*;
use crease::rng::StableRng;
use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Independent convexity test: every cross product of consecutive edges has the same sign.
fn is_convex(p: &[DVec2]) -> bool {
    let n = p.len();
    let c: Vec<f64> = (0..n)
        .map(|i| {
            let a = p[(i + 1) % n] - p[i];
            let b = p[(i + 2) % n] - p[(i + 1) % n];
            a.perp_dot(b)
        })
        .collect();
    c.iter().all(|&x| x > 0.0) || c.iter().all(|&x| x < 0.0)
}

/// A random star-shaped polygon: sorted random angles, random radii in `[r0, 1]`.
fn random_star(rng: &mut StableRng, n: usize, r0: f64) -> Vec<DVec2> {
    let mut ang: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    ang.sort_by(f64::total_cmp);
    ang.iter()
        .map(|&a| rng.range(r0, 1.0) * DVec2::new(a.cos(), a.sin()))
        .collect()
}

/// A random convex polygon: points on an ellipse at sorted random angles.
fn random_convex(rng: &mut StableRng, n: usize) -> Vec<DVec2> {
    let (ax, by) = (rng.range(0.5, 2.0), rng.range(0.5, 2.0));
    let mut ang: Vec<f64> = (0..n).map(|_| rng.range(0.0, TAU)).collect();
    ang.sort_by(f64::total_cmp);
    ang.dedup();
    ang.iter()
        .map(|&a| DVec2::new(ax * a.cos(), by * a.sin()))
        .collect()
}

/// Σ|θ| over the vertices farther than `2h` from every corner of the L, and the turning summed
/// over the vertices within `2h` of each corner (degrees).
fn l_stats(s: &Shape, h: f64) -> (f64, [f64; 6]) {
    let mut straight = 0.0;
    let mut corners = [0.0; 6];
    for p in &s.polygons {
        let th = turning_angles(p);
        for (i, v) in p.iter().enumerate() {
            let mut near = false;
            for (c, cp) in L_SHAPE_CORNERS.iter().enumerate() {
                if v.distance(*cp) <= 2.0 * h {
                    corners[c] += th[i];
                    near = true;
                }
            }
            if !near {
                straight += th[i].abs();
            }
        }
    }
    (straight, corners.map(f64::to_degrees))
}

fn corner_ok(corners: &[f64; 6]) -> bool {
    corners
        .iter()
        .enumerate()
        .all(|(c, &d)| (d - if c == 3 { -90.0 } else { 90.0 }).abs() <= 10.0)
}

#[test]
fn energy_is_at_least_two_pi_with_equality_exactly_for_convex() {
    let mut rng = StableRng::new(11);
    let (mut convex_seen, mut concave_seen) = (0, 0);
    for k in 0..400 {
        let n = 3 + (k % 20);
        let p = if k % 3 == 0 {
            random_convex(&mut rng, n)
        } else {
            random_star(&mut rng, n, 0.2)
        };
        let Ok(shape) = Shape::new(vec![p.clone()]) else {
            continue;
        };
        for poly in [p.clone(), p.iter().rev().copied().collect()] {
            let s = Shape::from_oriented(vec![poly.clone()]);
            let e = energy_eq11(&s);
            assert!(e >= TAU - 1e-9, "E = {e} < 2π");
            if is_convex(&poly) {
                convex_seen += 1;
                assert!((e - TAU).abs() < 1e-9, "convex polygon with E = {e}");
            } else {
                concave_seen += 1;
                assert!(e > TAU + 1e-9, "non-convex polygon with E = {e}");
                // The total turning is ±2π (winding number one), the excess is reflex turning.
                let total: f64 = turning_angles(&poly).iter().sum();
                assert!((total.abs() - TAU).abs() < 1e-9);
            }
        }
        assert!(energy_eq12(&shape, 1e-3) > energy_eq11(&shape));
    }
    assert!(convex_seen > 100 && concave_seen > 100);
}

#[test]
fn gradient_matches_finite_differences() {
    let mut rng = StableRng::new(5);
    for k in 0..20 {
        let p = random_star(&mut rng, 7 + k, 0.3);
        for eps in [1e-2, 1e-4, 0.0] {
            let mut g = Vec::new();
            let e0 = energy_gradient(&p, eps, &mut g);
            let g13 = energy_gradient_eq13(&p, eps);
            let s = Shape::from_oriented(vec![p.clone()]);
            assert!((e0 - energy_eq12(&s, eps)).abs() < 1e-12);
            let scale = g.iter().map(|v| v.length()).fold(0.0, f64::max);
            for i in 0..p.len() {
                for d in 0..2 {
                    let step = 1e-6;
                    let mut a = p.clone();
                    let mut b = p.clone();
                    a[i][d] += step;
                    b[i][d] -= step;
                    let fd = (energy_eq12(&Shape::from_oriented(vec![a]), eps)
                        - energy_eq12(&Shape::from_oriented(vec![b]), eps))
                        / (2.0 * step);
                    assert!(
                        (fd - g[i][d]).abs() < 1e-5 * scale.max(1.0),
                        "atan2 gradient: fd {fd} vs {}",
                        g[i][d]
                    );
                    assert!(
                        (fd - g13[i][d]).abs() < 1e-5 * scale.max(1.0),
                        "eq. 13 gradient: fd {fd} vs {}",
                        g13[i][d]
                    );
                }
            }
        }
    }
    // Length gradient.
    let p = random_star(&mut rng, 9, 0.3);
    let mut g = Vec::new();
    length_gradient(&p, &mut g);
    let mut a = p.clone();
    a[4].x += 1e-6;
    let mut b = p.clone();
    b[4].x -= 1e-6;
    let fd = (Shape::from_oriented(vec![a]).perimeter()
        - Shape::from_oriented(vec![b]).perimeter())
        / 2e-6;
    assert!((fd - g[4].x).abs() < 1e-6);
}

#[test]
fn convex_polygon_barely_moves_and_noisy_convex_becomes_convex() {
    let mut rng = StableRng::new(3);
    let p = random_convex(&mut rng, 80);
    let shape = Shape::new(vec![p]).unwrap();
    let h = shape.mean_edge_length();
    let opts = PolygonFlowOptions {
        epsilon: 0.0,
        redistribution: 0.0,
        ..Default::default()
    };
    let (out, rep) = polygon_flow(&shape, &opts).unwrap();
    let moved = out.polygons[0]
        .iter()
        .zip(&shape.polygons[0])
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(moved < 1e-9 * h, "convex polygon moved by {moved}");
    assert!(rep.steps > 100);
    // With the default redistribution the vertices slide, but the shape stays put.
    let (out, _) = polygon_flow(
        &shape,
        &PolygonFlowOptions {
            epsilon: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    let off = out.polygons[0]
        .iter()
        .map(|v| shape.boundary_distance(*v))
        .fold(0.0, f64::max);
    assert!(
        off < 0.1 * h,
        "convex polygon left its boundary by {off} (h = {h})"
    );

    let noisy = shapes::noisy_circle(DVec2::new(0.3, -0.2), 1.0, 120, 0.3, 9);
    assert!(!is_convex(&noisy.polygons[0]));
    let (out, rep) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
    assert!(rep.final_energy() < rep.initial_energy());
    let e = energy_eq11(&out);
    assert!(e - TAU < 0.01, "energy {e} after the flow, 2π = {TAU}");
    let min_turn = turning_angles(&out.polygons[0])
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    assert!(min_turn > -2e-3, "reflex turn {min_turn} left");
}

#[test]
fn l_shape_keeps_corners_while_curve_shortening_rounds_them() {
    let h = 0.05;
    let clean = shapes::l_shape(h);
    for seed in [1, 2, 3] {
        let noisy = shapes::noisy_l_shape(h, 0.3, seed);
        let (s0, _) = l_stats(&noisy, h);
        let (out, rep) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
        assert_eq!(rep.stop_reason, StopReason::TimeReached);
        let (s1, c1) = l_stats(&out, h);
        assert!(s1 * 5.0 <= s0, "straight-run turning {s0} -> {s1}");
        assert!(corner_ok(&c1), "corners {c1:?}");
        let band = out.polygons[0]
            .iter()
            .map(|v| clean.boundary_distance(*v))
            .fold(0.0, f64::max);
        assert!(band <= 2.0 * h, "result leaves the band: {band}");

        // Curve shortening, run until it has removed as much noise, rounds the corners.
        let mut t = 0.25;
        let csf = loop {
            let (o, _) = polygon_flow(
                &noisy,
                &PolygonFlowOptions {
                    regulariser: Regulariser::Length,
                    time: Some(t),
                    ..Default::default()
                },
            )
            .unwrap();
            let (s, _) = l_stats(&o, h);
            if s * 5.0 <= s0 || t > 64.0 {
                break o;
            }
            t *= 2.0;
        };
        let (_, cc) = l_stats(&csf, h);
        assert!(!corner_ok(&cc), "curve shortening kept the corners: {cc:?}");
        let err = |c: &[f64; 6]| -> f64 {
            c.iter()
                .enumerate()
                .map(|(k, &d)| (d - if k == 3 { -90.0 } else { 90.0 }).abs())
                .sum()
        };
        assert!(err(&cc) > 2.0 * err(&c1), "{cc:?} vs {c1:?}");
    }
}

#[test]
fn polygon_model_is_scale_invariant_and_does_not_shrink_a_circle() {
    let noisy = shapes::noisy_l_shape(0.1, 0.3, 4);
    let (a, ra) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
    let (s, off) = (7.25, DVec2::new(-3.0, 11.5));
    let scaled = Shape::from_oriented(vec![noisy.polygons[0]
        .iter()
        .map(|v| s * *v + off)
        .collect()]);
    let (b, rb) = polygon_flow(&scaled, &PolygonFlowOptions::default()).unwrap();
    assert_eq!(ra.steps, rb.steps);
    let mut worst: f64 = 0.0;
    for (p, q) in a.polygons[0].iter().zip(&b.polygons[0]) {
        let d = (s * *p + off).distance(*q) / (s * ra.length_unit);
        worst = worst.max(d);
    }
    // Not bit-identical: rounding differs between the two scales and the explicit flow's chatter
    // at flat vertices (see the polygon flow's doc) amplifies it, but far below one edge length.
    assert!(
        worst < 2e-3,
        "scaled result differs by {worst} edge lengths"
    );
    assert!((ra.final_energy() - rb.final_energy()).abs() < 1e-3 * ra.final_energy());

    let r = 2.0;
    let noisy = shapes::noisy_circle(DVec2::ZERO, r, 150, 0.3, 2);
    let (out, _) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
    let area = PI * r * r;
    assert!(
        (out.area() - area).abs() < 0.02 * area,
        "area {} vs {area}",
        out.area()
    );
    // Curve shortening with the same smoothing shrinks it more.
    let (csf, _) = polygon_flow(
        &noisy,
        &PolygonFlowOptions {
            regulariser: Regulariser::Length,
            time: Some(16.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert!((csf.area() - area).abs() > (out.area() - area).abs());
}

#[test]
fn fidelity_flow_reaches_a_stationary_state_near_the_input() {
    let h = 0.05;
    let noisy = shapes::noisy_l_shape(h, 0.3, 7);
    let clean = shapes::l_shape(h);
    let opts = PolygonFlowOptions {
        lambda: 0.3,
        ..Default::default()
    };
    let (out, rep) = polygon_flow(&noisy, &opts).unwrap();
    assert_eq!(rep.stop_reason, StopReason::Stationary);
    let first = rep.history.first().unwrap().total.unwrap();
    let last = rep.history.last().unwrap().total.unwrap();
    assert!(last < first, "total energy {first} -> {last}");
    let d_in = symmetric_difference_area(&noisy, &clean);
    let d_out = symmetric_difference_area(&out, &clean);
    assert!(d_out < d_in, "distance to the clean L {d_in} -> {d_out}");
    let (_, c) = l_stats(&out, h);
    assert!(corner_ok(&c), "{c:?}");
}

#[test]
fn shape_with_a_hole_is_denoised_as_a_whole() {
    let sq = |c: f64, n: usize| -> Vec<DVec2> {
        let mut v = Vec::new();
        let corners = [
            DVec2::new(-c, -c),
            DVec2::new(c, -c),
            DVec2::new(c, c),
            DVec2::new(-c, c),
        ];
        for k in 0..4 {
            for s in 0..n {
                v.push(corners[k].lerp(corners[(k + 1) % 4], s as f64 / n as f64));
            }
        }
        v
    };
    let clean = Shape::new(vec![sq(2.0, 40), sq(1.0, 20)]).unwrap();
    assert!(shapes::add_normal_noise(&clean, 0.0, 1) == clean);
    let noisy = shapes::add_normal_noise(&clean, 0.3 * 0.1, 3);
    let (out, rep) = polygon_flow(&noisy, &PolygonFlowOptions::default()).unwrap();
    assert!(rep.final_energy() < rep.initial_energy());
    // Outer boundary counter-clockwise, hole clockwise, both convex now: E ≈ 2 · 2π.
    let (e_in, e_out) = (energy_eq11(&noisy), energy_eq11(&out));
    assert!(e_out >= 2.0 * TAU - 1e-9);
    assert!(
        e_out - 2.0 * TAU < 0.02 * (e_in - 2.0 * TAU),
        "{e_in} -> {e_out}"
    );
    let area = 16.0 - 4.0;
    assert!((out.area() - area).abs() < 0.01 * area);
    out.check_simple().unwrap();
    let _ = FRAC_PI_2;
    let _ = L_SHAPE_AREA;
}

#[test]
fn level_set_of_a_noisy_l_mask_keeps_area_and_corners() {
    // The noisy L (edge spacing h, noise 0.3 h) rasterised on a grid of spacing h/2, so that the
    // noise shows in the mask; the corner criterion uses a radius of 2h = 4 cells.
    let h = 0.05;
    let dx = h / 2.0;
    let clean = shapes::l_shape(h);
    for seed in [1, 2] {
        let noisy = shapes::noisy_l_shape(h, 0.3, seed);
        let mask = Mask::covering(&noisy, dx, 4);
        let input = marching_squares(&mask.to_grid(), 0.0);
        let (s_in, _) = l_stats(&input, h);
        let opts = LevelSetOptions {
            lambda: 0.3,
            time: Some(30.0),
            ..Default::default()
        };
        let (res, rep) = level_set_from_mask(&mask, &opts).unwrap();
        assert_eq!(rep.stop_reason, StopReason::TimeReached);
        assert!(rep.final_energy() < rep.initial_energy());
        assert_eq!(res.contour.polygons.len(), 1);
        let d = symmetric_difference_area(&res.contour, &clean);
        assert!(d < 0.03 * L_SHAPE_AREA, "symmetric difference {d}");
        let (s_out, c) = l_stats(&res.contour, h);
        assert!(corner_ok(&c), "corners {c:?}");
        assert!(s_out * 5.0 < s_in, "straight-run turning {s_in} -> {s_out}");
        // φ stays a signed distance near the contour.
        let g = &res.phi;
        let mut checked = 0;
        for j in 1..g.ny - 1 {
            for i in 1..g.nx - 1 {
                if g.at(i, j).abs() < 3.0 * dx {
                    let gx = (g.at(i + 1, j) - g.at(i - 1, j)) / (2.0 * dx);
                    let gy = (g.at(i, j + 1) - g.at(i, j - 1)) / (2.0 * dx);
                    let n = (gx * gx + gy * gy).sqrt();
                    assert!(n > 0.3 && n < 1.5, "|∇φ| = {n}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 100);
    }
    let empty = Mask {
        nx: 4,
        ny: 4,
        origin: DVec2::ZERO,
        dx: 1.0,
        inside: vec![false; 16],
    };
    assert!(matches!(
        level_set_from_mask(&empty, &LevelSetOptions::default()),
        Err(CurveError::EmptyMask)
    ));
}

#[test]
fn csv_svg_png_round_trips_and_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    // CSV: a square with a hole, round trip is bit-identical.
    let shape = Shape::new(vec![
        vec![
            DVec2::new(0.1, 0.2),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(0.0, 4.0),
        ],
        vec![
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(3.0, 3.0),
            DVec2::new(3.0, 1.0),
        ],
    ])
    .unwrap();
    let p = dir.path().join("a.csv");
    let raster = io::Raster::covering(&shape, 64);
    io::write_output(&p, None, &shape, &raster).unwrap();
    let io::CurveInput::Shape(back) = io::read_input(&p).unwrap() else {
        panic!("csv read as a mask")
    };
    assert_eq!(back, shape);
    let header_free = io::csv::parse("0,0\n1,0\n1,1\n\n5,5\n6,5\n6,6\n", &p).unwrap();
    assert_eq!(header_free.polygons.len(), 2);

    // SVG: polygon, polyline, and paths with relative and H/V commands, with transforms.
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg">
      <polygon points="0,0 10,0 10,10 0,10"/>
      <g transform="translate(100 0)"><polyline points="0,0 5,0 5,5"/></g>
      <path d="M 20 20 h 10 v 10 H 20 Z m 20 0 l 5 0 l 0 5 z"/>
    </svg>"#;
    let s = io::svg::parse(svg, &p).unwrap();
    assert_eq!(s.polygons.len(), 4);
    assert!((s.area() - (100.0 + 12.5 + 100.0 + 12.5)).abs() < 1e-12);
    assert!(s.contains(DVec2::new(104.0, 1.0)));
    assert!(s.contains(DVec2::new(44.0, 21.0)));
    // SVG output parses back: result then input, both drawn as paths.
    let out = io::svg::to_string(Some(&shape), &shape);
    let again = io::svg::parse(&out, &p);
    assert!(
        again.is_err(),
        "input and result overlap, so the union is not simple"
    );
    let single = io::svg::parse(&io::svg::to_string(None, &shape), &p).unwrap();
    assert!((single.area() - shape.area()).abs() < 1e-12);

    // PNG: pixel (i, j) is centred at (i + ½, j + ½); the mask's boundary lies on pixel edges.
    let (w, h) = (9usize, 11usize);
    let mut inside = vec![false; w * h];
    for j in 3..7 {
        for i in 2..5 {
            inside[j * w + i] = true;
        }
    }
    let mask = Mask {
        nx: w,
        ny: h,
        origin: DVec2::splat(0.5),
        dx: 1.0,
        inside,
    };
    let pp = dir.path().join("m.png");
    io::write_atomic(&pp, &io::png::encode_mask(&mask).unwrap()).unwrap();
    let io::CurveInput::Mask(m) = io::read_input(&pp).unwrap() else {
        panic!("png read as a shape")
    };
    assert_eq!(m, mask);
    let c = marching_squares(&m.to_grid(), 0.0);
    let (lo, hi) = c.bounding_box();
    assert_eq!((lo, hi), (DVec2::new(2.0, 3.0), DVec2::new(5.0, 7.0)));
    // A PNG written from a shape fills the pixels whose centres are inside.
    let rp = dir.path().join("r.png");
    io::write_output(&rp, None, &c, &io::Raster::of_mask(&m)).unwrap();
    let io::CurveInput::Mask(m2) = io::read_input(&rp).unwrap() else {
        panic!()
    };
    assert_eq!(m2, mask);

    // Errors name the file and the problem; nothing is left behind.
    let bad = dir.path().join("bow.csv");
    std::fs::write(&bad, "0,0\n1,1\n1,0\n0,1\n").unwrap();
    let e = io::read_input(&bad).unwrap_err().to_string();
    assert!(e.contains("bow.csv") && e.contains("not simple"), "{e}");
    let two = dir.path().join("two.csv");
    std::fs::write(&two, "x,y\n0,0\n1,1\n").unwrap();
    let e = io::read_input(&two).unwrap_err().to_string();
    assert!(e.contains("two.csv") && e.contains("at least 3"), "{e}");
    let junk = dir.path().join("junk.csv");
    std::fs::write(&junk, "x,y\n0,0\n1,oops\n").unwrap();
    let e = io::read_input(&junk).unwrap_err().to_string();
    assert!(e.contains("junk.csv") && e.contains("line 3"), "{e}");
    let empty = Mask {
        inside: vec![false; w * h],
        ..mask.clone()
    };
    let ep = dir.path().join("empty.png");
    io::write_atomic(&ep, &io::png::encode_mask(&empty).unwrap()).unwrap();
    let e = io::read_input(&ep).unwrap_err().to_string();
    assert!(e.contains("empty.png") && e.contains("no pixel"), "{e}");
    let missing = dir.path().join("missing.svg");
    assert!(io::read_input(&missing)
        .unwrap_err()
        .to_string()
        .contains("missing.svg"));
    let notpng = dir.path().join("fake.png");
    std::fs::write(&notpng, b"not a png").unwrap();
    assert!(io::read_input(&notpng)
        .unwrap_err()
        .to_string()
        .contains("fake.png"));
    let curved = io::svg::parse(r#"<svg><path d="M0 0 Q 1 1 2 0 Z"/></svg>"#, &p);
    assert!(curved.unwrap_err().to_string().contains("curved"));
    let nodir = dir.path().join("no/such/dir/out.csv");
    assert!(io::write_output(&nodir, None, &shape, &raster).is_err());
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty());
}

#[test]
fn spacings_and_cells_far_below_the_shape_are_errors_not_allocations() {
    let l = shapes::l_shape(0.25);
    // a spacing of 1e-9 on a shape of size 2 asked for some 10⁹ points per edge and aborted
    let e = subdivide_checked(&l, 1e-9).unwrap_err().to_string();
    assert!(e.contains("spacing"), "{e}");
    assert!(subdivide_checked(&l, 0.0).is_err() && subdivide_checked(&l, f64::NAN).is_err());
    let fine = subdivide_checked(&l, 0.05).unwrap();
    assert_eq!(fine.vertex_count(), subdivide(&l, 0.05).vertex_count());
    let e = level_set_from_shape(&l, 1e-6, 4, &LevelSetOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("cell"), "{e}");
}

#[test]
fn a_progress_callback_cancels_both_curve_flows_at_the_state_it_was_shown() {
    use crease::curve::{
        level_set_from_shape, level_set_from_shape_with_progress, polygon_flow,
        polygon_flow_with_progress, LevelSetOptions, PolygonFlowOptions, StopReason,
    };
    let noisy = crease::curve::shapes::noisy_l_shape(0.1, 0.3, 1);
    // the polygon flow stopped before step 3 is the flow run for 3 steps, bit for bit
    let opts = PolygonFlowOptions::default();
    let mut seen = Vec::new();
    let (cut, report) = polygon_flow_with_progress(&noisy, &opts, &mut |s| {
        seen.push(s);
        s < 3
    })
    .unwrap();
    assert_eq!(seen, [0, 1, 2, 3]);
    assert_eq!(
        (report.stop_reason, report.steps),
        (StopReason::Cancelled, 3)
    );
    let three = PolygonFlowOptions {
        max_steps: 3,
        ..opts.clone()
    };
    let (full, r3) = polygon_flow(&noisy, &three).unwrap();
    assert_eq!(r3.stop_reason, StopReason::MaxSteps);
    assert_eq!(cut.polygons, full.polygons);
    assert_ne!(cut.polygons, noisy.polygons);
    // the level set likewise
    let dx = 0.5 * noisy.mean_edge_length();
    let lopts = LevelSetOptions::default();
    let (cut, report) =
        level_set_from_shape_with_progress(&noisy, dx, 4, &lopts, &mut |s| s < 4).unwrap();
    assert_eq!(
        (report.stop_reason, report.steps),
        (StopReason::Cancelled, 4)
    );
    let four = LevelSetOptions {
        max_steps: 4,
        ..lopts.clone()
    };
    let (full, r4) = level_set_from_shape(&noisy, dx, 4, &four).unwrap();
    assert_eq!(r4.stop_reason, StopReason::MaxSteps);
    assert_eq!(cut.phi.values, full.phi.values);
}
