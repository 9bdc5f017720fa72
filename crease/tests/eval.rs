//! Noise, metrics, mean curvature flow and the benchmark runner: closed-form cases, invariants
//! and cross-checks. Shapes are generated in code; only the last test reads the shared benchmark
//! data, and skips (saying so) when it is absent.

use crease::eval::bench::{bench_pair, parse_pairs, run_bench, BenchOptions};
use crease::eval::denoiser::{
    find, Method, MethodReport, OptionMap, OptionSpec, Output, ProgressFn, Request,
};
use crease::eval::metrics::compare;
use crease::eval::noise::{add_noise, NoiseDirection, NoiseOptions};
use crease::flow::laplacian::CotanLaplacian;
use crease::flow::mcf::{mean_curvature_flow, McfOptions};
use crease::{shapes, Mesh};
use glam::{DQuat, DVec3};
use std::path::{Path, PathBuf};

/// A flat `n × n` grid on `[0, 1]²` in the plane z = 0 (normal +z), with boundary.
fn grid(n: usize) -> Mesh {
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            p.push(DVec3::new(i as f64 / n as f64, j as f64 / n as f64, 0.0));
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut f = Vec::new();
    for j in 0..n {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(p, f).unwrap()
}

/// An open tube (cylinder without caps) around the z axis: every face normal is horizontal.
fn tube(nu: usize, nv: usize) -> Mesh {
    let mut p = Vec::new();
    for j in 0..=nv {
        for i in 0..nu {
            let a = std::f64::consts::TAU * i as f64 / nu as f64;
            p.push(DVec3::new(a.cos(), a.sin(), 2.0 * j as f64 / nv as f64));
        }
    }
    let id = |i: usize, j: usize| (j * nu + i % nu) as u32;
    let mut f = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(p, f).unwrap()
}

fn rotated(m: &Mesh, q: DQuat) -> Mesh {
    let mut r = m.clone();
    for p in r.positions_mut() {
        *p = q * *p;
    }
    r
}

// ---------------------------------------------------------------- metrics

#[test]
fn rotation_by_alpha_gives_mean_angle_alpha() {
    for alpha_deg in [1.0f64, 7.5, 30.0] {
        let a = alpha_deg.to_radians();
        // normals perpendicular to the axis turn by exactly α
        let t = tube(24, 6);
        let c = compare(&rotated(&t, DQuat::from_rotation_z(a)), &t).unwrap();
        let got = c.mean_angle_deg.unwrap();
        assert!((got - alpha_deg).abs() < 1e-9, "tube: {got} vs {alpha_deg}");
        let g = grid(5);
        let c = compare(&rotated(&g, DQuat::from_rotation_x(a)), &g).unwrap();
        assert!((c.mean_angle_deg.unwrap() - alpha_deg).abs() < 1e-9);
        // any mesh: a normal at angle φ to the axis turns by 2 asin(sin φ sin(α/2))
        let s = shapes::icosphere(2);
        let axis = DVec3::new(1.0, 2.0, 2.0).normalize();
        let expected: f64 = s
            .face_normals()
            .iter()
            .map(|n| {
                let sin_phi = n.cross(axis).length();
                2.0 * (sin_phi * (a / 2.0).sin()).asin()
            })
            .sum::<f64>()
            .to_degrees()
            / s.num_faces() as f64;
        let c = compare(&rotated(&s, DQuat::from_axis_angle(axis, a)), &s).unwrap();
        assert!((c.mean_angle_deg.unwrap() - expected).abs() < 1e-9);
    }
}

#[test]
fn identical_meshes_give_zero_everywhere() {
    for m in [
        shapes::cad_part(0.3),
        grid(4),
        shapes::torus(2.0, 0.5, 16, 8),
    ] {
        let c = compare(&m, &m.clone()).unwrap();
        assert_eq!(c.mean_angle_deg, Some(0.0));
        assert_eq!((c.ev, c.rms, c.hausdorff), (0.0, 0.0, 0.0));
        assert!(c.same_faces);
        let closed = m.topology().is_closed_manifold();
        assert_eq!(c.volume_change, closed.then_some(0.0));
    }
}

#[test]
fn translated_copy_gives_the_translation_length() {
    // A flat grid moved along its normal: every vertex is exactly t from the other mesh's
    // vertices and surface, in both directions.
    let g = grid(6);
    let t = 0.037;
    let mut moved = g.clone();
    moved.transform(1.0, DVec3::new(0.0, 0.0, t));
    let c = compare(&moved, &g).unwrap();
    let d = 2f64.sqrt(); // bounding-box diagonal of the unit square
    for (name, v) in [("ev", c.ev), ("rms", c.rms), ("hausdorff", c.hausdorff)] {
        assert!((v * d - t).abs() < 1e-12, "{name}: {} vs {t}", v * d);
    }
    assert_eq!(c.mean_angle_deg, Some(0.0));
    assert_eq!(c.volume_change, None); // open meshes
                                       // Any mesh, any direction: a shift much smaller than the edges keeps each vertex's nearest
                                       // vertex, so Ev is the shift; point-to-surface distances can only be shorter.
    let s = shapes::cad_part(0.3);
    let shift = DVec3::new(0.3, -0.2, 0.5).normalize() * (1e-3 * s.mean_edge_length());
    let mut moved = s.clone();
    moved.transform(1.0, shift);
    let c = compare(&moved, &s).unwrap();
    assert!((c.ev * c.diagonal - shift.length()).abs() < 1e-12 * c.diagonal);
    assert!(c.rms * c.diagonal <= shift.length() * (1.0 + 1e-9));
    assert!(c.hausdorff * c.diagonal <= shift.length() * (1.0 + 1e-9));
    assert!(c.volume_change.unwrap().abs() < 1e-9);
}

#[test]
fn different_faces_give_no_angle_but_distances() {
    let a = shapes::cube(3);
    let b = shapes::cube(4);
    let c = compare(&a, &b).unwrap();
    assert!(!c.same_faces);
    assert_eq!(c.mean_angle_deg, None);
    assert!(c
        .mean_angle_note
        .as_deref()
        .unwrap()
        .contains("faces differ"));
    // same surface: every vertex of either lies on the other
    assert!(c.hausdorff < 1e-12 && c.rms < 1e-12);
    assert!(c.ev > 0.0); // vertices do not coincide
    assert!(c.volume_change.unwrap().abs() < 1e-12);
    let json = serde_json::to_value(&c).unwrap();
    for key in [
        "mean_angle_deg",
        "ev",
        "rms",
        "hausdorff",
        "volume_change",
        "same_faces",
    ] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    assert!(compare(&Mesh::new(vec![], vec![]).unwrap(), &a).is_err());
}

#[test]
fn hausdorff_is_symmetric_and_sees_the_far_side() {
    // The result is the reference minus one cap: the reference's cap vertices are far from
    // the result, although every result vertex lies on the reference.
    let s = shapes::icosphere(2);
    let keep: Vec<[u32; 3]> = s
        .faces()
        .iter()
        .copied()
        .filter(|f| f.iter().any(|&v| s.positions()[v as usize].z < 0.8))
        .collect();
    // drop the vertices no kept face uses (an unused vertex would count as a surface point)
    let mut index = vec![u32::MAX; s.num_vertices()];
    let mut pos = Vec::new();
    let faces: Vec<[u32; 3]> = keep
        .iter()
        .map(|f| {
            f.map(|v| {
                if index[v as usize] == u32::MAX {
                    index[v as usize] = pos.len() as u32;
                    pos.push(s.positions()[v as usize]);
                }
                index[v as usize]
            })
        })
        .collect();
    let part = Mesh::new(pos, faces).unwrap();
    assert!(part.num_vertices() < s.num_vertices());
    let c = compare(&part, &s).unwrap();
    assert!(c.rms < 1e-12, "result vertices lie on the reference");
    assert!(c.hausdorff > 0.01, "the missing cap must show");
    let back = compare(&s, &part).unwrap();
    assert!((back.hausdorff * back.diagonal - c.hausdorff * c.diagonal).abs() < 1e-12);
    assert!(back.hausdorff > 0.01 && back.rms > 0.0);
}

#[test]
fn metrics_do_not_depend_on_the_thread_count() {
    let clean = shapes::cad_part(0.3);
    let (noisy, _) = add_noise(&clean, &NoiseOptions::default()).unwrap();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let c = compare(&noisy, &clean).unwrap();
                let (m, _) = mean_curvature_flow(&noisy, &McfOptions::default()).unwrap();
                (c, m.positions().to_vec())
            })
    };
    let (c1, p1) = run(1);
    let (c3, p3) = run(3);
    assert_eq!(c1, c3);
    assert_eq!(p1, p3);
}

// ---------------------------------------------------------------- noise

#[test]
fn noise_standard_deviation_is_sigma_times_mean_edge() {
    let clean = shapes::cube(130); // 101 402 vertices
    assert!(clean.num_vertices() > 100_000);
    let h = clean.mean_edge_length();
    let normals = clean.vertex_normals();
    for direction in [NoiseDirection::Normal, NoiseDirection::Random] {
        let sigma = 0.2;
        let opts = NoiseOptions {
            sigma,
            direction,
            ..Default::default()
        };
        let (noisy, report) = add_noise(&clean, &opts).unwrap();
        assert_eq!(noisy.faces(), clean.faces());
        let d: Vec<DVec3> = noisy
            .positions()
            .iter()
            .zip(clean.positions())
            .map(|(a, b)| *a - *b)
            .collect();
        let n = d.len() as f64;
        let rms = (d.iter().map(|x| x.length_squared()).sum::<f64>() / n).sqrt();
        assert!(
            (rms / (sigma * h) - 1.0).abs() < 0.05,
            "{direction:?}: {rms} vs {}",
            sigma * h
        );
        assert!((report.rms_displacement - rms).abs() < 1e-12 * rms);
        if direction == NoiseDirection::Normal {
            // signed amplitudes along the normal: mean ≈ 0, sample std ≈ σ h̄, nothing tangential
            let s: Vec<f64> = d.iter().zip(&normals).map(|(x, n)| x.dot(*n)).collect();
            let mean = s.iter().sum::<f64>() / n;
            let std = (s.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!((std / (sigma * h) - 1.0).abs() < 0.05, "std {std}");
            assert!(mean.abs() < 0.05 * sigma * h);
            for (x, nv) in d.iter().zip(&normals) {
                assert!(x.cross(*nv).length() < 1e-12);
            }
        } else {
            // random directions: mean direction ≈ 0 (not along the normals)
            let along: f64 = d
                .iter()
                .zip(&normals)
                .map(|(x, n)| x.dot(*n).abs())
                .sum::<f64>()
                / d.iter().map(|x| x.length()).sum::<f64>();
            assert!(
                (along - 0.5).abs() < 0.02,
                "E|cos| of a uniform direction is 1/2: {along}"
            );
        }
    }
}

#[test]
fn same_seed_same_file_different_seed_different_file() {
    let clean = shapes::icosphere(3);
    let dir = tempfile::tempdir().unwrap();
    let write = |seed: u64, name: &str| -> Vec<u8> {
        let (m, _) = add_noise(
            &clean,
            &NoiseOptions {
                seed,
                ..Default::default()
            },
        )
        .unwrap();
        let path = dir.path().join(name);
        crease::mesh::io::write_mesh(&path, &m).unwrap();
        std::fs::read(&path).unwrap()
    };
    let a = write(5, "a.obj");
    let b = write(5, "b.obj");
    let c = write(6, "c.obj");
    assert_eq!(a, b);
    assert_ne!(a, c);
}

/// `cube` split into its six sides: each side has its own copies of the vertices on its rim,
/// as an exporter with per-side normals writes a box.
fn split_into_sides(cube: &Mesh) -> Mesh {
    let side = |p: DVec3| -> usize {
        let a = p.abs();
        let axis = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        2 * axis + usize::from(p[axis] > 0.0)
    };
    let mut positions: Vec<DVec3> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let faces: Vec<[u32; 3]> = cube
        .faces()
        .iter()
        .map(|f| {
            let c = f
                .iter()
                .map(|&v| cube.positions()[v as usize])
                .sum::<DVec3>()
                / 3.0;
            let s = side(c);
            f.map(|v| {
                *index.entry((s, v)).or_insert_with(|| {
                    positions.push(cube.positions()[v as usize]);
                    positions.len() as u32 - 1
                })
            })
        })
        .collect();
    Mesh::new(positions, faces).unwrap()
}

#[test]
fn noise_keeps_the_seams_of_a_split_mesh_closed() {
    // every copy of a vertex gets the same displacement, that of the welded cube
    let cube = shapes::cube(6);
    let split = split_into_sides(&cube);
    let welded = crease::mesh::weld_seams(&split).unwrap();
    assert_eq!(welded.mesh.num_vertices(), cube.num_vertices());
    for opts in [
        NoiseOptions {
            sigma: 0.3,
            ..Default::default()
        },
        NoiseOptions {
            sigma: 0.3,
            direction: NoiseDirection::Random,
            correlation: 2,
            ..Default::default()
        },
    ] {
        let (noisy, report) = add_noise(&split, &opts).unwrap();
        assert_eq!(report.welded_vertices, welded.merged);
        assert_eq!(report.displaced, cube.num_vertices());
        let (on_welded, _) = add_noise(&welded.mesh, &opts).unwrap();
        assert_eq!(noisy.positions(), welded.spread(on_welded.positions()));
        let t = welded.mesh.topology();
        assert!(t.boundary_edges.is_empty());
        // the copies coincide: the noisy split mesh still welds into a closed cube
        let again = crease::mesh::weld_seams(&noisy).unwrap();
        assert_eq!(again.map, welded.map);
    }
}

#[test]
fn curvatures_of_a_split_mesh_are_those_of_the_welded_one() {
    // measured as it is, every seam of the split cube is a boundary and no vertex is summed
    let noisy = shapes::add_normal_noise(&shapes::cube(6), 0.2, 3);
    let split = split_into_sides(&noisy);
    let welded = crease::mesh::weld_seams(&split).unwrap();
    let c = crease::curvature::vertex_curvatures(&split);
    let cw = crease::curvature::vertex_curvatures(&welded.mesh);
    assert_eq!(c.totals, cw.totals);
    assert_eq!((c.welded_vertices, cw.welded_vertices), (welded.merged, 0));
    assert_eq!(cw.totals.interior_vertices, noisy.num_vertices());
    let cn = crease::curvature::vertex_curvatures(&noisy);
    assert!((c.totals.e20 - cn.totals.e20).abs() < 1e-9 * cn.totals.e20);
    assert!(c.totals.e20 >= 4.0 * std::f64::consts::PI);
    for v in 0..split.num_vertices() {
        let w = welded.map[v] as usize;
        assert_eq!(c.k_abs[v].to_bits(), cw.k_abs[w].to_bits(), "vertex {v}");
        assert!(c.interior[v]);
    }
    let r = crease::curvature::curvature_report(&split, &c);
    assert_eq!(r.vertices, split.num_vertices());
    assert_eq!(r.welded_vertices, Some(welded.merged));
    assert!(r.closed && r.boundary_vertices == 0 && r.euler_characteristic == 2);
    let plain = crease::curvature::curvature_report(&noisy, &cn);
    assert_eq!(plain.welded_vertices, None);
}

#[test]
fn impulsive_noise_moves_the_stated_fraction() {
    let clean = shapes::cube(40);
    let n = clean.num_vertices();
    for fraction in [0.01, 0.1, 0.5, 1.0] {
        let moved_set = |seed| {
            let (m, r) = add_noise(
                &clean,
                &NoiseOptions {
                    seed,
                    impulsive: Some(fraction),
                    ..Default::default()
                },
            )
            .unwrap();
            let moved: Vec<usize> = (0..n)
                .filter(|&v| m.positions()[v] != clean.positions()[v])
                .collect();
            assert_eq!(r.displaced, moved.len());
            moved
        };
        let a = moved_set(1);
        assert_eq!(
            a.len(),
            (fraction * n as f64).round() as usize,
            "fraction {fraction}"
        );
        if fraction < 1.0 {
            assert_ne!(a, moved_set(2), "the seed chooses the vertices");
        }
    }
}

// ---------------------------------------------------------------- mean curvature flow

#[test]
fn laplacian_annihilates_constants() {
    for m in [
        shapes::icosphere(3),
        shapes::cad_part(0.3),
        grid(5),
        shapes::folded_cube(0.5),
    ] {
        let l = CotanLaplacian::new(&m);
        let scale = l.diagonal.iter().fold(0.0f64, |a, d| a.max(d.abs()));
        assert!(l.row_sums().iter().all(|s| s.abs() <= 1e-12 * scale));
        let ones = vec![1.0; m.num_vertices()];
        assert!(l.apply(&ones).iter().all(|&x| x == 0.0));
    }
}

#[test]
fn sphere_radius_follows_the_mcf_law() {
    // ∂X/∂t = −H n with H = 2/R: R(t)² = R₀² − 4t.
    let sphere = shapes::icosphere(4);
    let h = sphere.mean_edge_length();
    for t in [0.01, 0.03, 0.06] {
        let opts = McfOptions {
            time: t / (h * h),
            steps: (t / 0.0005).round() as usize,
            ..Default::default()
        };
        let (out, report) = mean_curvature_flow(&sphere, &opts).unwrap();
        assert!((report.time - t).abs() < 1e-12);
        let radii: Vec<f64> = out.positions().iter().map(|p| p.length()).collect();
        let r = radii.iter().sum::<f64>() / radii.len() as f64;
        let expected = 1.0 - 4.0 * t;
        assert!(
            (r * r - expected).abs() < 2e-3,
            "t {t}: R² {} vs {expected}",
            r * r
        );
        // it stays round
        let spread = radii.iter().fold(0.0f64, |m, x| m.max((x - r).abs()));
        assert!(spread < 1e-3 * r, "spread {spread}");
    }
}

#[test]
fn mcf_shrinks_closed_meshes() {
    // The known defect of mean curvature motion: the enclosed volume decreases at every step.
    let (noisy, _) = add_noise(&shapes::cad_part(0.3), &NoiseOptions::default()).unwrap();
    let opts = McfOptions {
        time: 2.0,
        steps: 5,
        ..Default::default()
    };
    let (out, report) = mean_curvature_flow(&noisy, &opts).unwrap();
    let mut prev = report.initial_volume;
    for s in &report.steps {
        assert!(
            s.volume < prev,
            "volume must shrink: {} then {}",
            prev,
            s.volume
        );
        prev = s.volume;
    }
    assert!(out.signed_volume() < noisy.signed_volume());
    assert!(out.area() < noisy.area());
}

#[test]
fn area_restoration_keeps_the_area() {
    let (noisy, _) = add_noise(&shapes::cad_part(0.3), &NoiseOptions::default()).unwrap();
    let a0 = noisy.area();
    let opts = McfOptions {
        time: 3.0,
        steps: 6,
        restore_area: true,
        ..Default::default()
    };
    let (out, report) = mean_curvature_flow(&noisy, &opts).unwrap();
    for s in &report.steps {
        assert!((s.area - a0).abs() <= 1e-9 * a0, "{} vs {a0}", s.area);
    }
    assert!((out.area() - a0).abs() <= 1e-9 * a0);
    // and it did smooth: the normals changed
    assert!(compare(&out, &noisy).unwrap().mean_angle_deg.unwrap() > 1.0);
}

#[test]
fn mcf_reduces_noise_on_a_smooth_shape() {
    let clean = shapes::icosphere(4);
    let (noisy, _) = add_noise(
        &clean,
        &NoiseOptions {
            sigma: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let before = compare(&noisy, &clean).unwrap().mean_angle_deg.unwrap();
    let (out, _) = mean_curvature_flow(&noisy, &McfOptions::default()).unwrap();
    let after = compare(&out, &clean).unwrap().mean_angle_deg.unwrap();
    assert!(after < 0.5 * before, "{after} vs {before}");
}

// ---------------------------------------------------------------- bench

/// Returns the input unchanged: its scores must be the input's.
struct Identity;

#[derive(Debug)]
struct NoReport;

impl MethodReport for NoReport {
    fn to_json(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    fn summary(&self) -> String {
        "identity".into()
    }
    fn cancelled(&self) -> bool {
        false
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

impl Method for Identity {
    fn name(&self) -> &'static str {
        "identity"
    }
    fn description(&self) -> &'static str {
        "returns its input"
    }
    fn options(&self) -> Vec<OptionSpec> {
        Vec::new()
    }
    fn strength(&self, _: &OptionMap) -> Result<String, crease::eval::DenoiseError> {
        Ok("-".into())
    }
    fn sweep_grid(&self) -> Vec<OptionMap> {
        vec![OptionMap::new()]
    }
    fn run(
        &self,
        noisy: &Mesh,
        _: &Request,
        _: &mut ProgressFn,
    ) -> Result<Output, crease::eval::DenoiseError> {
        Ok(Output {
            method: "identity",
            strength: "-".into(),
            mesh: noisy.clone(),
            seconds: 0.0,
            report: Box::new(NoReport),
            welded_vertices: 0,
        })
    }
}

#[test]
fn bench_runs_pluggable_denoisers_and_sweeps() {
    let clean = shapes::icosphere(3);
    let (noisy, _) = add_noise(
        &clean,
        &NoiseOptions {
            sigma: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let mcf = find("mcf").unwrap();
    let methods: [&dyn Method; 2] = [&Identity, mcf];
    let mut calls = 0;
    let (input, rows) = bench_pair(
        "sphere",
        0.2,
        &noisy,
        &clean,
        &methods,
        &BenchOptions { sweep: true },
        &mut |p| calls += !p.starting as usize,
    )
    .unwrap();
    assert_eq!(calls, 2 + 1 + mcf.sweep_grid().len());
    assert_eq!(rows.len(), 2);
    let id = rows[0].score.as_ref().unwrap();
    assert_eq!(id.mean_angle_deg, input.comparison.mean_angle_deg);
    assert_eq!(id.ev, input.comparison.ev);
    let row = &rows[1];
    let sweep = row.sweep.as_ref().unwrap();
    assert_eq!(sweep.points.len(), mcf.sweep_grid().len());
    let best = sweep.best.as_ref().unwrap().mean_angle_deg.unwrap();
    for p in &sweep.points {
        assert!(best <= p.score.as_ref().unwrap().mean_angle_deg.unwrap());
    }
    assert!(
        row.score.as_ref().unwrap().mean_angle_deg.unwrap()
            < input.comparison.mean_angle_deg.unwrap()
    );
    // a pair whose meshes do not correspond is an error naming the pair
    let e = bench_pair(
        "bad",
        0.1,
        &shapes::cube(2),
        &clean,
        &methods,
        &BenchOptions::default(),
        &mut |_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("pair bad"), "{e}");
}

fn shared_data() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/meshes");
    dir.join("pairs.csv").is_file().then_some(dir)
}

#[test]
fn bench_parses_the_shared_csv_and_runs_a_small_pair() {
    let Some(dir) = shared_data() else {
        println!("skipped: ../shared/data/meshes/pairs.csv is absent (the benchmark data is not part of the repository)");
        return;
    };
    let csv = dir.join("pairs.csv");
    let pairs = crease::eval::bench::read_pairs(&csv).unwrap();
    assert!(!pairs.is_empty());
    for p in &pairs {
        assert!(p.noisy.is_file(), "{}", p.noisy.display());
        assert!(p.clean.is_file(), "{}", p.clean.display());
        assert!(p.sigma > 0.0 && p.sigma < 1.0);
    }
    // the same text parsed by hand names the same files
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(parse_pairs(&text, &dir, &csv).unwrap(), pairs);
    // the smallest pair end to end
    let small = pairs
        .iter()
        .min_by_key(|p| {
            std::fs::metadata(&p.noisy)
                .map(|m| m.len())
                .unwrap_or(u64::MAX)
        })
        .unwrap()
        .clone();
    let mcf = find("mcf").unwrap();
    let mut events = 0;
    let report = run_bench(
        std::slice::from_ref(&small),
        &[mcf],
        &BenchOptions::default(),
        &mut |p| {
            events += !p.starting as usize;
            assert_eq!(p.total, 1);
        },
    )
    .unwrap();
    assert_eq!(events, 1);
    assert_eq!(report.rows.len(), 1);
    let row = &report.rows[0];
    assert_eq!(row.pair, small.name);
    let score = row.score.as_ref().expect("mcf ran");
    let input = report.inputs[0].comparison.mean_angle_deg.unwrap();
    assert!(input > 0.0);
    assert!(score.mean_angle_deg.unwrap().is_finite() && score.ev.is_finite());
    assert_eq!(report.summary.len(), 2); // input and mcf at this noise level
}

#[test]
fn a_double_sided_pair_benches_as_its_single_sided_one() {
    // every face listed again in the other orientation, in the noisy and the clean mesh alike:
    // the default run and every sweep point run on the distinct faces, as `crease denoise` does
    let clean = shapes::cube(6);
    let noisy = shapes::add_normal_noise(&clean, 0.2, 3);
    let double = |m: &Mesh| {
        let back: Vec<[u32; 3]> = m.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
        Mesh::new(m.positions().to_vec(), [m.faces(), &back[..]].concat()).unwrap()
    };
    let methods: [&dyn Method; 1] = [find("bnf").unwrap()];
    let angles = |noisy: &Mesh, clean: &Mesh| {
        let (_, rows) = bench_pair(
            "cube",
            0.2,
            noisy,
            clean,
            &methods,
            &BenchOptions { sweep: true },
            &mut |_| {},
        )
        .unwrap();
        let row = &rows[0];
        let mut a = vec![row.score.as_ref().unwrap().mean_angle_deg.unwrap()];
        for p in &row.sweep.as_ref().unwrap().points {
            a.push(p.score.as_ref().unwrap().mean_angle_deg.unwrap());
        }
        a
    };
    let single = angles(&noisy, &clean);
    assert!(single[0] < 0.5 * compare(&noisy, &clean).unwrap().mean_angle_deg.unwrap());
    // the same results; their scores average every face twice, in another order of summation
    let twice = angles(&double(&noisy), &double(&clean));
    assert_eq!(twice.len(), single.len());
    for (a, b) in twice.iter().zip(&single) {
        assert!((a - b).abs() < 1e-12 * b, "{a} {b}");
    }
}
