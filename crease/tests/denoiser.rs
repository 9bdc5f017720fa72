//! The registry of denoising methods and bilateral normal filtering: every registered method
//! runs, option errors name the option and the method, pins and boundaries hold for every
//! method, progress can cancel every method, the one-trajectory sweep gives the separate runs'
//! iterates, and BNF's invariants (clean shapes stay, noise goes, threads do not matter).

use crease::eval::denoiser::{
    self, denoise, find, methods, option_map, DenoiseError, Method, OptionMap, Request,
};
use crease::eval::metrics::compare;
use crease::flow::bnf::{bilateral_normal_filter, BnfOptions, BnfReport};
use crease::flow::FlowReport;
use crease::mesh::{weld_seams, VertexKind};
use crease::{shapes, Mesh};
use glam::DVec3;

/// The cube without the triangles of its top face: an open box with a boundary loop.
fn open_box(n: usize) -> Mesh {
    let cube = shapes::cube(n);
    let faces: Vec<[u32; 3]> = cube
        .faces()
        .iter()
        .copied()
        .filter(|f| !f.iter().all(|&v| cube.positions()[v as usize].z > 0.999))
        .collect();
    Mesh::new(cube.positions().to_vec(), faces).unwrap()
}

/// No options, except at most 150 steps for the methods that take steps (keeps tests fast).
fn quick(m: &dyn Method, pins: Vec<u32>) -> Request {
    let mut options = OptionMap::new();
    if m.options().iter().any(|s| s.name == "max_steps") {
        options.insert("max_steps".into(), 150usize.into());
    }
    Request { options, pins }
}

fn angle(a: &Mesh, b: &Mesh) -> f64 {
    compare(a, b).unwrap().mean_angle_deg.unwrap()
}

fn run(name: &str, mesh: &Mesh, request: &Request) -> Result<denoiser::Output, DenoiseError> {
    denoise(name, mesh, request, &mut |_| true)
}

#[test]
fn every_registered_method_runs_and_reports() {
    let clean = shapes::cube(8);
    let noisy = shapes::add_normal_noise(&clean, 0.2, 7);
    let before = angle(&noisy, &clean);
    let names: Vec<&str> = methods().iter().map(|m| m.name()).collect();
    assert_eq!(names, ["tagc", "naive", "mcf", "bnf"]);
    // the curvature flows with fewer steps, to keep the test fast
    let quick = Request {
        options: option_map([("max_steps", 150usize)]),
        pins: vec![],
    };
    for m in methods() {
        let req = if m.options().iter().any(|s| s.name == "max_steps") {
            quick.clone()
        } else {
            Request::default()
        };
        let out = run(m.name(), &noisy, &req).unwrap();
        assert_eq!(out.method, m.name());
        assert_eq!(out.mesh.faces(), noisy.faces());
        let after = angle(&out.mesh, &clean);
        assert!(after < before, "{}: {after} vs input {before}", m.name());
        let json = out.report_json();
        assert_eq!(json["method"], m.name());
        assert!(json.get("strength").is_some());
        assert!(!out.report.summary().is_empty());
        assert!(!out.report.cancelled());
        // every option has a unit or a kind that needs none, and a documented default
        for s in m.options() {
            assert!(!s.default.is_empty() && !s.doc.is_empty(), "{}", s.name);
        }
        assert!(!m.sweep_grid().is_empty());
    }
    // the concrete reports are reachable
    let tagc = run("tagc", &noisy, &quick).unwrap();
    let r: &FlowReport = tagc.report_as().unwrap();
    assert_eq!(r.options.max_steps, 150);
    assert!(r.noise_estimate > 0.1 && r.steps_taken > 0);
    let bnf = run("bnf", &noisy, &Request::default()).unwrap();
    assert!(bnf.report_as::<BnfReport>().is_some());
    assert!(bnf.report_as::<FlowReport>().is_none());
}

#[test]
fn unknown_methods_options_and_bad_values_are_errors_naming_them() {
    let m = shapes::cube(3);
    let e = run("taubin", &m, &Request::default()).unwrap_err();
    assert!(matches!(e, DenoiseError::UnknownMethod { .. }));
    assert!(
        e.to_string().contains("taubin") && e.to_string().contains("bnf"),
        "{e}"
    );
    let cases = [
        ("tagc", "restore_area", true.into()),
        ("mcf", "max_steps", 20usize.into()),
        ("mcf", "move_boundary", true.into()),
        ("bnf", "time", 1.0.into()),
        ("naive", "sigma_s", 0.3.into()),
    ];
    for (method, option, value) in cases {
        let req = Request {
            options: [(option.to_string(), value)].into_iter().collect(),
            pins: vec![],
        };
        let e = run(method, &m, &req).unwrap_err();
        assert!(
            matches!(&e, DenoiseError::UnknownOption { option: o, method: me, .. } if o == option && me == method),
            "{e}"
        );
        let msg = e.to_string();
        assert!(msg.contains(option) && msg.contains(method), "{msg}");
    }
    let bad = [
        ("bnf", option_map([("normal_iterations", 2.5)])),
        ("bnf", option_map([("sigma_s", "wide")])),
        ("tagc", option_map([("descent", "newton")])),
        ("mcf", option_map([("restore_area", 1.0)])),
    ];
    for (method, options) in bad {
        let e = run(
            method,
            &m,
            &Request {
                options,
                pins: vec![],
            },
        )
        .unwrap_err();
        assert!(matches!(e, DenoiseError::BadValue { .. }), "{e}");
        assert!(e.to_string().contains(method), "{e}");
    }
    // text values are coerced to the option's kind (the command line's `--option NAME=VALUE`)
    let noisy = shapes::add_normal_noise(&shapes::cube(4), 0.2, 1);
    let out = run(
        "bnf",
        &noisy,
        &Request {
            options: option_map([("sigma_s", "0.5"), ("normal_iterations", "3")]),
            pins: vec![],
        },
    )
    .unwrap();
    let r: &BnfReport = out.report_as().unwrap();
    assert_eq!((r.options.sigma_s, r.normal_iterations), (0.5, 3));
    let e = run(
        "tagc",
        &noisy,
        &Request {
            options: option_map([("time", 1.0), ("lambda", 1.0)]),
            pins: vec![],
        },
    )
    .unwrap_err();
    assert!(matches!(e, DenoiseError::Conflict { .. }), "{e}");
}

#[test]
fn pins_and_boundaries_hold_for_every_method() {
    let clean = open_box(6);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 3);
    let topo = noisy.topology();
    let interior: Vec<u32> = (0..noisy.num_vertices() as u32)
        .filter(|&v| topo.kind[v as usize] == VertexKind::Interior)
        .collect();
    let pins: Vec<u32> = interior.iter().copied().step_by(7).collect();
    assert!(pins.len() > 5 && topo.num_boundary_vertices() > 0);
    for m in methods() {
        match run(m.name(), &noisy, &quick(*m, pins.clone())) {
            Ok(out) => {
                let mut moved = 0;
                for v in 0..noisy.num_vertices() {
                    let same = out.mesh.positions()[v] == noisy.positions()[v];
                    if pins.contains(&(v as u32)) || topo.kind[v] != VertexKind::Interior {
                        assert!(same, "{}: fixed vertex {v} moved", m.name());
                    } else {
                        moved += !same as usize;
                    }
                }
                assert!(moved > 0, "{}: nothing moved", m.name());
            }
            // a method that cannot hold pins must refuse them, never ignore them
            Err(e) => {
                assert_eq!(m.name(), "mcf", "{e}");
                assert!(matches!(e, DenoiseError::Unsupported { .. }), "{e}");
            }
        }
        // without pins, boundaries still hold
        let out = run(m.name(), &noisy, &quick(*m, vec![])).unwrap();
        for v in 0..noisy.num_vertices() {
            if topo.kind[v] != VertexKind::Interior {
                assert_eq!(
                    out.mesh.positions()[v],
                    noisy.positions()[v],
                    "{}",
                    m.name()
                );
            }
        }
    }
    // an out-of-range pin is an error for every method
    for m in methods() {
        let req = Request {
            options: OptionMap::new(),
            pins: vec![1_000_000],
        };
        assert!(run(m.name(), &noisy, &req).is_err(), "{}", m.name());
    }
}

#[test]
fn progress_reports_the_iterate_and_cancels_every_method() {
    let clean = shapes::cube(6);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 5);
    for m in methods() {
        let mut calls = 0;
        let mut last = Vec::new();
        let out = m
            .run(&noisy, &quick(*m, vec![]), &mut |p| {
                calls += 1;
                assert_eq!(p.positions.len(), noisy.num_vertices());
                assert!(p.step <= p.max_steps);
                last = p.positions.to_vec();
                calls < 2
            })
            .unwrap();
        assert_eq!(calls, 2, "{}", m.name());
        assert!(out.report.cancelled(), "{}", m.name());
        assert_eq!(out.mesh.positions(), &last[..], "{}", m.name());
    }
}

#[test]
fn an_impossible_noise_estimate_is_an_error_not_an_echo() {
    // four vertices: no noise estimate, so the discrepancy rule has no target
    let tet = shapes::tetrahedron();
    let discrepancy = Request {
        options: option_map([("discrepancy", 1.0)]),
        pins: vec![],
    };
    for (name, req) in [("tagc", &discrepancy), ("naive", &Request::default())] {
        let e = run(name, &tet, req).unwrap_err();
        assert!(matches!(e, DenoiseError::NoNoiseEstimate { .. }), "{e}");
        assert!(e.to_string().contains(name), "{e}");
    }
    // the default needs the estimate only for its initialisation, which it then skips and
    // says so; the descent still runs (a tetrahedron is already stationary)
    let out = run("tagc", &tet, &Request::default()).unwrap();
    let r = out
        .report_as::<crease::flow::FlowReport>()
        .expect("a flow report");
    assert_eq!(r.init_used, crease::flow::Init::None);
    assert!(r.init_report.is_none());
    // an explicit time does not need the estimate
    let req = Request {
        options: option_map([("time", 1e-3)]),
        pins: vec![],
    };
    assert!(run("tagc", &tet, &req).is_ok());
    // where nothing can move (one triangle: every vertex on the boundary; or every vertex
    // pinned) no target is needed: both energies say there is nothing to move, as the default
    // does, instead of asking for a time
    let tri = Mesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]).unwrap();
    let all_pinned = Request {
        options: option_map([("discrepancy", 1.0)]),
        pins: (0..tet.num_vertices() as u32).collect(),
    };
    for (mesh, req) in [
        (&tri, &discrepancy),
        (&tri, &Request::default()),
        (&tet, &all_pinned),
    ] {
        for name in ["tagc", "naive"] {
            let out = run(name, mesh, req).unwrap_or_else(|e| panic!("{name}: {e}"));
            let r = out
                .report_as::<crease::flow::FlowReport>()
                .expect("a flow report");
            assert_eq!(
                r.stop_reason,
                crease::flow::StopReason::NothingToMove,
                "{name}"
            );
            assert_eq!(out.mesh.positions(), mesh.positions());
        }
    }
}

#[test]
fn the_one_trajectory_sweep_gives_the_separate_runs_iterates() {
    let clean = shapes::cube(5);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 11);
    let tagc = find("tagc").unwrap();
    // the paper's flow from the input, over the discrepancy factors (naive's sweep grid)
    let grid = find("naive").unwrap().sweep_grid();
    assert!(grid.iter().all(|g| g.contains_key("discrepancy")));
    let paper = Request {
        options: option_map([("init", "none")]),
        pins: vec![],
    };
    let mut starts = Vec::new();
    let swept = tagc.run_sweep(
        &noisy,
        &paper,
        &grid,
        &mut |idx| starts.push(idx.to_vec()),
        &mut |_| true,
    );
    assert_eq!(starts, vec![(0..grid.len()).collect::<Vec<_>>()], "one run");
    assert_eq!(swept.len(), grid.len());
    let mut steps = Vec::new();
    for (g, s) in grid.iter().zip(&swept) {
        let s = s.as_ref().unwrap();
        let alone = tagc
            .run(&noisy, &denoiser::overlay(&paper, g), &mut |_| true)
            .unwrap();
        assert_eq!(s.mesh.positions(), alone.mesh.positions(), "{g:?}");
        let (a, b): (&FlowReport, &FlowReport) =
            (s.report_as().unwrap(), alone.report_as().unwrap());
        assert_eq!(a.steps_taken, b.steps_taken);
        assert_eq!(a.stop_reason, b.stop_reason);
        assert_eq!(a.discrepancy_target, b.discrepancy_target);
        assert_eq!(a.energy_final, b.energy_final);
        assert_eq!(a.steps.len(), b.steps.len());
        assert_eq!(s.strength, alone.strength);
        steps.push(a.steps_taken);
    }
    assert!(steps.windows(2).all(|w| w[0] <= w[1]) && steps[0] < steps[steps.len() - 1]);
    // the default sweep of another method runs point by point
    let bnf = find("bnf").unwrap();
    let grid = bnf.sweep_grid();
    let mut starts = 0;
    let out = bnf.run_sweep(
        &noisy,
        &Request::default(),
        &grid,
        &mut |_| starts += 1,
        &mut |_| true,
    );
    assert_eq!((starts, out.len()), (9, 9));
}

// ---------------------------------------------------------------- bilateral normal filtering

fn bnf(mesh: &Mesh, opts: &BnfOptions) -> (Mesh, BnfReport) {
    bilateral_normal_filter(mesh, opts, &mut |_| true).unwrap()
}

#[test]
fn bnf_leaves_clean_shapes_in_place() {
    // at the default σ_s the faces across a 90° crease keep a weight e^(−1/σ_s²) ≈ 3e-4, which
    // tilts the normals beside the creases slightly; on the sphere the filtered normals are
    // averages over a curved neighbourhood, so vertices settle within about 0.015 h
    for (name, clean, tol, tol_deg) in [
        ("cube", shapes::cube(8), 5e-3, 0.05),
        ("icosphere", shapes::icosphere(4), 2e-2, 0.25),
    ] {
        let h = clean.mean_edge_length();
        let (out, report) = bnf(&clean, &BnfOptions::default());
        let max = out
            .positions()
            .iter()
            .zip(clean.positions())
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f64::max);
        assert!(max < tol * h, "{name}: moved {} h", max / h);
        assert!(angle(&out, &clean) < tol_deg, "{name}");
        assert!(
            (report.sigma_c / h - 0.6).abs() < 0.3,
            "{name}: σ_c {}",
            report.sigma_c / h
        );
    }
    // a small σ_s keeps the cube's creases exactly: normals across them have no weight
    let cube = shapes::cube(8);
    let (out, _) = bnf(
        &cube,
        &BnfOptions {
            sigma_s: 0.1,
            ..Default::default()
        },
    );
    for (a, b) in out.positions().iter().zip(cube.positions()) {
        assert!((*a - *b).length() < 1e-12);
    }
}

#[test]
fn bnf_removes_noise_and_keeps_the_boundary() {
    let clean = shapes::cube(10);
    let noisy = shapes::add_normal_noise(&clean, 0.3, 21);
    let (out, report) = bnf(&noisy, &BnfOptions::default());
    let (before, after) = (angle(&noisy, &clean), angle(&out, &clean));
    assert!(after < 0.2 * before, "{after} vs {before}");
    assert_eq!(report.normal_iterations, 20);
    assert_eq!(report.vertex_iterations, 10);
    assert!(report.normal_change_deg[0] > report.normal_change_deg[19]);
    // open box: the boundary loop stays, the rest moves
    let open = open_box(8);
    let noisy = shapes::add_normal_noise(&open, 0.3, 2);
    let (out, report) = bnf(&noisy, &BnfOptions::default());
    let topo = noisy.topology();
    let not_interior = (0..noisy.num_vertices())
        .filter(|&v| topo.kind[v] != VertexKind::Interior)
        .count();
    assert!(topo.num_boundary_vertices() > 0);
    assert_eq!(report.fixed_vertices, not_interior);
    for v in 0..noisy.num_vertices() {
        if topo.kind[v] == VertexKind::Boundary {
            assert_eq!(out.positions()[v], noisy.positions()[v]);
        }
    }
    assert!(angle(&out, &open) < 0.3 * angle(&noisy, &open));
    // with fix_boundary off the boundary moves too
    let (free, _) = bnf(
        &noisy,
        &BnfOptions {
            fix_boundary: false,
            ..Default::default()
        },
    );
    assert!((0..noisy.num_vertices()).any(
        |v| topo.kind[v] == VertexKind::Boundary && free.positions()[v] != noisy.positions()[v]
    ));
}

#[test]
fn bnf_is_bit_identical_for_any_thread_count_and_scale_invariant() {
    let noisy = shapes::add_normal_noise(&shapes::icosphere(4), 0.25, 8);
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let a = pool(1).install(|| bnf(&noisy, &BnfOptions::default()).0);
    let b = pool(3).install(|| bnf(&noisy, &BnfOptions::default()).0);
    assert_eq!(a.positions(), b.positions());
    let mut big = noisy.clone();
    big.transform(1000.0, glam::DVec3::new(5.0, -2.0, 1.0));
    let c = bnf(&big, &BnfOptions::default()).0;
    let h = noisy.mean_edge_length();
    for (p, q) in a.positions().iter().zip(c.positions()) {
        let back = (*q - glam::DVec3::new(5.0, -2.0, 1.0)) / 1000.0;
        assert!((*p - back).length() < 1e-9 * h);
    }
}

#[test]
fn repeated_faces_are_left_out_of_the_computation_and_kept_in_the_output() {
    // a double-sided mesh (every face listed again in the other orientation) and one with a
    // few faces repeated: every vertex, or the repeated faces' ones, would be non-manifold and
    // held; each method runs on the distinct faces instead
    let noisy = shapes::add_normal_noise(&shapes::cube(8), 0.2, 7);
    let f = noisy.faces();
    let reversed: Vec<[u32; 3]> = f.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let double = Mesh::new(noisy.positions().to_vec(), [f, &reversed[..]].concat()).unwrap();
    let some = Mesh::new(
        noisy.positions().to_vec(),
        [f, &f[10..20], &reversed[40..45]].concat(),
    )
    .unwrap();
    assert!(noisy.without_duplicate_faces().is_none());
    for m in methods() {
        let req = quick(*m, vec![]);
        let single = run(m.name(), &noisy, &req).unwrap();
        assert!(
            angle(&single.mesh, &noisy) > 0.1,
            "{} did not move",
            m.name()
        );
        for mesh in [&double, &some] {
            let unique = mesh.without_duplicate_faces().expect("repeated faces");
            assert_eq!(unique.faces(), noisy.faces());
            let out = run(m.name(), mesh, &req).unwrap();
            assert_eq!(out.mesh.faces(), mesh.faces(), "{}", m.name());
            assert_eq!(
                out.mesh.positions(),
                single.mesh.positions(),
                "{}",
                m.name()
            );
        }
    }
}

/// `mesh` split along seams: every face of `split` (a face mask) gets its own copies of its
/// corners, appended after the mesh's vertices; the other faces keep theirs.
fn split_along(mesh: &Mesh, split: impl Fn(usize) -> bool) -> Mesh {
    let mut positions = mesh.positions().to_vec();
    let faces = mesh
        .faces()
        .iter()
        .enumerate()
        .map(|(i, f)| {
            if !split(i) {
                return *f;
            }
            f.map(|v| {
                positions.push(mesh.positions()[v as usize]);
                positions.len() as u32 - 1
            })
        })
        .collect();
    Mesh::new(positions, faces).unwrap()
}

#[test]
fn a_mesh_split_along_seams_is_welded_for_the_run_and_its_copies_move_together() {
    // a triangle soup (every face split off) and a mesh split along a band of faces (copies at
    // the band's rim only): for every method, each copy gets the position its weld gets in a
    // run on the welded mesh, and the result is as far from the input as the unsplit mesh's
    // (on tagc, whose result does not depend on the vertex order, it is the same); pins on a
    // copy hold every copy
    let noisy = shapes::add_normal_noise(&shapes::cube(8), 0.2, 7);
    let soup = split_along(&noisy, |_| true);
    let band = split_along(&noisy, |f| f % 7 < 3);
    // (the soup's first vertices, the mesh's own, are used by no face)
    let kinds = &soup.topology().kind;
    assert!(kinds[..noisy.num_vertices()]
        .iter()
        .all(|k| *k == VertexKind::Isolated));
    assert!(kinds[noisy.num_vertices()..]
        .iter()
        .all(|k| *k == VertexKind::Boundary));
    for m in methods() {
        let req = quick(*m, vec![]);
        let single = run(m.name(), &noisy, &req).unwrap();
        assert_eq!(single.welded_vertices, 0);
        for mesh in [&soup, &band] {
            let welded = weld_seams(mesh).unwrap();
            let t = welded.mesh.topology();
            assert!(t.boundary_edges.is_empty() && t.non_manifold_edges.is_empty());
            let on_welded = run(m.name(), &welded.mesh, &req).unwrap();
            let out = run(m.name(), mesh, &req).unwrap();
            // every used vertex but one per position is merged
            let used: Vec<[u64; 3]> = (0..mesh.num_vertices())
                .filter(|&v| mesh.topology().kind[v] != VertexKind::Isolated)
                .map(|v| mesh.positions()[v].to_array().map(f64::to_bits))
                .collect();
            let distinct: std::collections::HashSet<_> = used.iter().collect();
            assert_eq!(
                out.welded_vertices,
                used.len() - distinct.len(),
                "{}",
                m.name()
            );
            assert!(out.welded_vertices > 0);
            assert_eq!(out.mesh.faces(), mesh.faces(), "{}", m.name());
            for v in 0..mesh.num_vertices() {
                let want = if mesh.topology().kind[v] == VertexKind::Isolated {
                    mesh.positions()[v]
                } else {
                    on_welded.mesh.positions()[welded.map[v] as usize]
                };
                assert_eq!(out.mesh.positions()[v], want, "{} vertex {v}", m.name());
            }
            let (moved, moved_single) = (angle(&out.mesh, mesh), angle(&single.mesh, &noisy));
            assert!(
                (moved - moved_single).abs() < 0.05 * moved_single,
                "{}: {moved} against {moved_single}",
                m.name()
            );
            if m.name() == "tagc" {
                let corners = |x: &Mesh| -> Vec<glam::DVec3> {
                    x.faces()
                        .iter()
                        .flat_map(|f| f.map(|v| x.positions()[v as usize]))
                        .collect()
                };
                assert_eq!(corners(&out.mesh), corners(&single.mesh));
            }
        }
        // a pin on a copy holds every copy of that vertex, and the progress callback sees the
        // iterates in the soup's vertex order
        let pinned = soup.num_vertices() - 1;
        let mut lengths = Vec::new();
        let out = denoise(m.name(), &soup, &quick(*m, vec![pinned as u32]), &mut |p| {
            lengths.push(p.positions.len());
            true
        });
        let out = match out {
            Err(DenoiseError::Unsupported { .. }) => continue, // a method without pins (mcf)
            other => other.unwrap(),
        };
        let at = soup.positions()[pinned];
        for v in 0..soup.num_vertices() {
            if soup.positions()[v] == at {
                assert_eq!(out.mesh.positions()[v], at, "{} vertex {v}", m.name());
            }
        }
        // the report names the pins as given, and a pin past the input's vertices is an
        // error that gives the input's count
        let json = out.report_json().to_string();
        assert!(
            json.contains(&format!("\"pins\":[{pinned}]")),
            "{}: {json}",
            m.name()
        );
        let far = soup.num_vertices() as u32 + 5;
        let msg = run(m.name(), &soup, &quick(*m, vec![far]))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains(&format!(
                "pinned vertex {far} does not exist (the mesh has {} vertices)",
                soup.num_vertices()
            )),
            "{msg}"
        );
        assert!(!lengths.is_empty() && lengths.iter().all(|&l| l == soup.num_vertices()));
    }
}

#[test]
fn mcf_names_the_time_given_and_a_mesh_without_length() {
    let m = shapes::add_normal_noise(&shapes::icosphere(2), 0.1, 3);
    let req = |time: f64, steps: f64| Request {
        options: option_map([("time", time), ("steps", steps)]),
        pins: vec![],
    };
    // the per-step time was reported instead (−1 given, "−0.25" said with four steps)
    let msg = run("mcf", &m, &req(-1.0, 4.0)).unwrap_err().to_string();
    assert!(msg.contains("got -1"), "{msg}");
    // every vertex in one place: no length scale, not an invalid time
    let mut flat = m.clone();
    flat.set_positions(vec![glam::DVec3::ZERO; m.num_vertices()]);
    for steps in [1.0, 4.0] {
        let msg = run("mcf", &flat, &req(0.5, steps)).unwrap_err().to_string();
        assert!(msg.contains("positive length"), "{msg}");
    }
    // a mesh whose h² leaves the floats gives the result of the same mesh at unit size, scaled
    let unit = run("mcf", &m, &req(0.5, 4.0)).unwrap().mesh;
    let mut big = m.clone();
    big.scale_by_pow2(900);
    let big = run("mcf", &big, &req(0.5, 4.0)).unwrap().mesh;
    for (a, b) in unit.positions().iter().zip(big.positions()) {
        assert!(
            (*a - *b * 2f64.powi(-900)).length() < 1e-12 * a.length().max(1.0),
            "{a} {b}"
        );
    }
}

#[test]
fn the_discrepancy_rule_reads_the_noise_of_a_mesh_far_from_unit_size() {
    // at 2^300 the check's vertex normals overflowed and `naive` said the estimate was 0
    let m = shapes::add_normal_noise(&shapes::icosphere(2), 0.2, 5);
    let req = Request {
        options: option_map([("max_steps", 5.0)]),
        pins: vec![],
    };
    let unit = run("naive", &m, &req).unwrap().mesh;
    for k in [300, -300] {
        let mut far = m.clone();
        far.scale_by_pow2(k);
        let mut out = run("naive", &far, &req).unwrap().mesh;
        out.scale_by_pow2(-k);
        assert_eq!(out.positions(), unit.positions(), "2^{k}");
    }
}

#[test]
fn a_point_cloud_is_an_error_that_says_it_has_no_faces() {
    let cloud = Mesh::new(shapes::icosphere(1).positions().to_vec(), vec![]).unwrap();
    for m in methods() {
        let msg = run(m.name(), &cloud, &quick(*m, vec![]))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains(m.name()) && msg.contains("42 vertices and no faces"),
            "{msg}"
        );
    }
}
