//! Coherent orientation on load and extreme coordinates.

use crease::curvature::vertex_curvatures;
use crease::eval::metrics::compare;
use crease::eval::noise::{add_noise, NoiseOptions};
use crease::flow::mcf::{mean_curvature_flow, McfOptions};
use crease::flow::{curvature_flow, FlowOptions};
use crease::mesh::io::{read_mesh_from_bytes, write_mesh_to, Format, LoadedMesh, WriteOptions};
use crease::mesh::scale_pow2;
use crease::{shapes, Mesh};
use glam::DVec3;
use std::f64::consts::PI;

fn obj_text(positions: &[DVec3], faces: &[[u32; 3]]) -> String {
    let mut s = String::new();
    for p in positions {
        s += &format!("v {:e} {:e} {:e}\n", p.x, p.y, p.z);
    }
    for f in faces {
        s += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}

fn load(positions: &[DVec3], faces: &[[u32; 3]]) -> LoadedMesh {
    read_mesh_from_bytes(obj_text(positions, faces).as_bytes(), Format::Obj, "t.obj").unwrap()
}

fn flip(faces: &mut [[u32; 3]], f: usize) {
    let [a, b, c] = faces[f];
    faces[f] = [a, c, b];
}

#[test]
fn a_flipped_face_is_fixed_for_computation_and_kept_in_the_file() {
    let cube = shapes::cube(3);
    for odd in [0, 7, cube.num_faces() - 1] {
        let mut faces = cube.faces().to_vec();
        flip(&mut faces, odd);
        let loaded = load(cube.positions(), &faces);
        let r = &loaded.report;
        assert_eq!(r.faces_flipped, 1, "face {odd}");
        assert_eq!((r.non_manifold_edges, r.non_manifold_vertices), (0, 0));
        assert!(loaded.report.warnings()[0].starts_with("1 face listed in the opposite order"));
        let m = &loaded.mesh;
        assert_eq!(m.faces(), cube.faces(), "the majority orientation wins");
        assert_eq!(&*m.faces_as_read(), &faces[..]);
        assert!(m.topology().is_closed_manifold());
        let e20 = vertex_curvatures(m).totals.e20;
        assert!((e20 - 4.0 * PI).abs() < 1e-9, "{e20}");
        // The file written has exactly the input's faces.
        let mut out = Vec::new();
        write_mesh_to(&mut out, m, Format::Obj, &WriteOptions::default()).unwrap();
        let written: Vec<[u32; 3]> = String::from_utf8(out)
            .unwrap()
            .lines()
            .filter(|l| l.starts_with("f "))
            .map(|l| {
                let v: Vec<u32> = l
                    .split_whitespace()
                    .skip(1)
                    .map(|t| t.parse::<u32>().unwrap() - 1)
                    .collect();
                [v[0], v[1], v[2]]
            })
            .collect();
        assert_eq!(written, faces);
    }
}

#[test]
fn flipped_cube_denoises_like_the_unflipped_one_face_for_face() {
    let cube = shapes::cube(3);
    let mut faces = cube.faces().to_vec();
    flip(&mut faces, 5);
    flip(&mut faces, 40);
    let flipped = load(cube.positions(), &faces).mesh;
    let plain = load(cube.positions(), cube.faces()).mesh;
    let noise = NoiseOptions::default();
    let (a, _) = add_noise(&plain, &noise).unwrap();
    let (b, _) = add_noise(&flipped, &noise).unwrap();
    assert_eq!(a.positions(), b.positions());
    let opts = FlowOptions {
        max_steps: 5,
        ..FlowOptions::default()
    };
    let (da, _) = curvature_flow(&a, &opts, &mut |_| true).unwrap();
    let (db, _) = curvature_flow(&b, &opts, &mut |_| true).unwrap();
    assert_eq!(da.positions(), db.positions());
    assert_eq!(da.faces(), db.faces());
    assert_eq!(&*db.faces_as_read(), &faces[..]);
}

#[test]
fn non_orientable_and_many_faced_edges_stay_non_manifold() {
    // Möbius strip: bottom vertices 0..n, top n..2n, the last quad twisted.
    let n = 8u32;
    let mut p = Vec::new();
    for i in 0..n {
        let t = f64::from(i) / f64::from(n) * 2.0 * PI;
        p.push(DVec3::new(t.cos(), t.sin(), -0.2));
    }
    for i in 0..n {
        let t = f64::from(i) / f64::from(n) * 2.0 * PI;
        p.push(DVec3::new(t.cos(), t.sin(), 0.2));
    }
    let mut f = Vec::new();
    for i in 0..n - 1 {
        f.push([i, i + 1, n + i + 1]);
        f.push([i, n + i + 1, n + i]);
    }
    f.push([n - 1, n, 0]);
    f.push([n - 1, 0, 2 * n - 1]);
    let m = load(&p, &f);
    assert_eq!(m.report.faces_flipped, 0);
    assert!(m.report.non_manifold_edges > 0);
    // Three triangles on one edge: the edge stays non-manifold, nothing is flipped across it.
    let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::NEG_Y, DVec3::Z];
    let m = load(&p, &[[0, 1, 2], [0, 1, 3], [1, 0, 4]]);
    assert_eq!(m.report.non_manifold_edges, 1);
    assert_eq!(m.report.faces_flipped, 0);
}

fn scaled(m: &Mesh, k: i32) -> Mesh {
    let mut out = m.clone();
    out.scale_by_pow2(k);
    out
}

#[test]
fn tetrahedra_at_two_to_the_plus_minus_900() {
    let tet = shapes::tetrahedron();
    for k in [-1000, -900, -600, -300, 0, 300, 600, 900, 1020] {
        let m = scaled(&tet, k);
        let e20 = vertex_curvatures(&m).totals.e20;
        assert!((e20 - 4.0 * PI).abs() < 1e-12, "2^{k}: {e20}");
        // Through a file: no face is called degenerate, and the mean edge length is right.
        let loaded = load(m.positions(), m.faces());
        assert_eq!(loaded.report.degenerate_faces, 0, "2^{k}");
        let h = loaded.mesh.mean_edge_length();
        let want = scale_pow2(tet.mean_edge_length(), k);
        assert!(
            h.is_finite() && h > 0.0 && ((h - want) / want).abs() < 1e-15,
            "2^{k}: {h}"
        );
    }
    // 1e300 and 1e-300, as the issue has them.
    for s in [1e300, 1e-300] {
        let mut m = tet.clone();
        m.transform(s, DVec3::ZERO);
        let e20 = vertex_curvatures(&m).totals.e20;
        assert!((e20 - 4.0 * PI).abs() < 1e-12, "{s}: {e20}");
    }
}

#[test]
fn noise_mcf_and_metrics_scale_bit_for_bit() {
    let cube = shapes::cube(3);
    let (noisy, r0) = add_noise(&cube, &NoiseOptions::default()).unwrap();
    let (smooth, m0) = mean_curvature_flow(&noisy, &McfOptions::default()).unwrap();
    let c0 = compare(&smooth, &cube).unwrap();
    for k in [-600, -200, 200, 600] {
        let (n, r) = add_noise(&scaled(&cube, k), &NoiseOptions::default()).unwrap();
        assert_eq!(n.positions(), scaled(&noisy, k).positions(), "noise 2^{k}");
        assert_eq!(r.rms_displacement, scale_pow2(r0.rms_displacement, k));
        let (s, m) = mean_curvature_flow(&scaled(&noisy, k), &McfOptions::default()).unwrap();
        assert_eq!(s.positions(), scaled(&smooth, k).positions(), "mcf 2^{k}");
        assert_eq!(m.steps.len(), m0.steps.len());
        let c = compare(&scaled(&smooth, k), &scaled(&cube, k)).unwrap();
        assert_eq!(
            (c.rms, c.hausdorff, c.ev),
            (c0.rms, c0.hausdorff, c0.ev),
            "2^{k}"
        );
        assert_eq!(c.volume_change, c0.volume_change);
        assert_eq!(c.diagonal, scale_pow2(c0.diagonal, k));
    }
}

#[test]
fn every_curvature_is_finite_at_extreme_scales() {
    let m = shapes::add_normal_noise(&shapes::cube(4), 0.2, 9);
    let base = vertex_curvatures(&m);
    for k in [-1000, -280, -170, 260, 1000] {
        let c = vertex_curvatures(&scaled(&m, k));
        assert!(
            (c.totals.e20 - base.totals.e20).abs() < 1e-9,
            "2^{k}: {}",
            c.totals.e20
        );
        assert!(c.k_abs.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn coordinates_rounded_to_a_grid_leave_collapsed_faces_that_the_flow_opens() {
    // A noisy CAD-like part whose coordinates are rounded to a grid of 0.6 h in a rotated frame,
    // as a scanner's or a file's resolution does: near vertices land on one grid point. Held
    // fixed with their stars undefined, such faces let E20 fall below its bound and left the
    // result as noisy as the input (fandisk: 10.4° against 2.3° once opened).
    let clean = shapes::cad_part(0.1);
    let noisy = shapes::add_normal_noise(&clean, 0.1, 7);
    let h = clean.mean_edge_length();
    let (c, s) = (0.8f64, 0.6f64);
    let rot = |p: DVec3| {
        let p = DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z);
        DVec3::new(p.x, c * p.y - s * p.z, s * p.y + c * p.z)
    };
    let back = |p: DVec3| {
        let p = DVec3::new(p.x, c * p.y + s * p.z, -s * p.y + c * p.z);
        DVec3::new(c * p.x + s * p.y, -s * p.x + c * p.y, p.z)
    };
    let q = 0.6 * h;
    let mut rounded = noisy.clone();
    for p in rounded.positions_mut() {
        *p = back((rot(*p) / q).round() * q);
    }
    let collapsed = |m: &Mesh| {
        crease::flow::untangle::collapsed_faces(m.positions(), m.faces(), m.mean_edge_length())
            .iter()
            .filter(|&&b| b)
            .count()
    };
    assert!(collapsed(&rounded) >= 10, "{}", collapsed(&rounded));
    let (out, r) = curvature_flow(&rounded, &FlowOptions::default(), &mut |_| true).unwrap();
    let opened = r.collapsed.expect("opened");
    assert_eq!(opened.collapsed_before, collapsed(&rounded));
    assert_eq!((opened.collapsed_after, collapsed(&out)), (0, 0));
    // every angle of the result is defined: Gauss–Bonnet holds and E20 is above its bound
    let t = vertex_curvatures(&out).totals;
    assert!((t.e18 - 4.0 * PI).abs() < 1e-8, "E18 {}", t.e18);
    assert!(
        t.e20 >= 4.0 * PI - 1e-9 && r.energy_final >= 4.0 * PI - 1e-9,
        "E20 {}",
        t.e20
    );
    // and the noise is gone (2.7° from 24.1°; 9.1° with the collapsed faces' vertices held)
    let angle = |m: &Mesh| {
        compare(m, &clean)
            .unwrap()
            .mean_angle_deg
            .expect("same faces")
    };
    let (a_out, a_in) = (angle(&out), angle(&rounded));
    assert!(a_out < 0.2 * a_in, "{a_out}° from {a_in}°");
    // mean curvature flow opens them too: its cotangent system was not positive definite there
    let (m, mr) = mean_curvature_flow(&rounded, &McfOptions::default()).expect("factorised");
    assert_eq!(mr.collapsed, Some(opened));
    assert_eq!(collapsed(&m), 0);
    assert!(angle(&m) < 0.5 * a_in, "{}° from {a_in}°", angle(&m));
}
