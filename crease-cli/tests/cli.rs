//! End-to-end tests of the `crease` command: real files in, real files out, exit statuses.

use crease::mesh::io::{read_mesh, write_mesh};
use crease::shapes;
use std::path::Path;
use std::process::{Command, Output};

fn crease(args: &[&str], threads: Option<&str>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_crease"));
    cmd.args(args);
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    cmd.output().expect("the crease binary runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn denoise_writes_the_same_file_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("noisy.obj");
    let clean = shapes::cube(6);
    write_mesh(&input, &shapes::add_normal_noise(&clean, 0.3, 2)).unwrap();
    let out1 = dir.path().join("one.ply");
    let out2 = dir.path().join("two.ply");
    let report = dir.path().join("report.json");
    let a = crease(
        &[
            "denoise",
            s(&input),
            "-o",
            s(&out1),
            "--report",
            s(&report),
            "--max-steps",
            "80",
        ],
        Some("1"),
    );
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let b = crease(
        &["denoise", s(&input), "-o", s(&out2), "--max-steps", "80"],
        Some("2"),
    );
    assert!(b.status.success());
    assert_eq!(std::fs::read(&out1).unwrap(), std::fs::read(&out2).unwrap());
    let out = read_mesh(&out1).unwrap().mesh;
    assert_eq!(out.faces(), clean.faces());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    for key in [
        "options",
        "steps",
        "stop_reason",
        "seconds",
        "energy_initial",
        "energy_final",
    ] {
        assert!(json.get(key).is_some(), "report lacks {key}");
    }
    let steps = json["steps"].as_array().unwrap();
    assert!(!steps.is_empty());
    assert!(steps[0].get("max_displacement").is_some() && steps[0].get("dt").is_some());
    // every method runs through the same command, with its own options
    for (method, extra) in [
        ("naive", ["--max-steps", "20"]),
        ("mcf", ["--mcf-steps", "2"]),
        ("bnf", ["--sigma-s", "0.3"]),
    ] {
        let o = dir.path().join(format!("{method}.obj"));
        let r = crease(
            &[
                &["denoise", s(&input), "-o", s(&o), "--method", method, "-q"][..],
                &extra[..],
            ]
            .concat(),
            None,
        );
        assert!(
            r.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        assert_eq!(
            read_mesh(&o).unwrap().mesh.num_vertices(),
            clean.num_vertices()
        );
    }
    // an option another method's: an error naming the flag and the method, nothing written
    for (method, flag) in [
        ("tagc", "--restore-area"),
        ("mcf", "--max-steps=20"),
        ("bnf", "--time=1"),
    ] {
        let o = dir.path().join(format!("refused-{method}.obj"));
        let r = crease(
            &["denoise", s(&input), "-o", s(&o), "--method", method, flag],
            None,
        );
        assert!(!r.status.success());
        let err = String::from_utf8_lossy(&r.stderr);
        let name = flag.split('=').next().unwrap();
        assert!(err.contains(name) && err.contains(method), "{err}");
        assert!(!o.exists());
    }
}

#[test]
fn bad_input_fails_cleanly_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.obj");
    // missing file
    let missing = dir.path().join("missing.obj");
    let r = crease(&["denoise", s(&missing), "-o", s(&out)], None);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing.obj"));
    // truncated binary PLY
    let ply = dir.path().join("cut.ply");
    write_mesh(&ply, &shapes::icosphere(2)).unwrap();
    let bytes = std::fs::read(&ply).unwrap();
    std::fs::write(&ply, &bytes[..bytes.len() - 7]).unwrap();
    let r = crease(&["denoise", s(&ply), "-o", s(&out)], None);
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("cut.ply") && err.contains("byte"), "{err}");
    // a face index out of range
    let obj = dir.path().join("bad.obj");
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let r = crease(&["curvature", s(&obj)], None);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("bad.obj"));
    // an unknown extension, a bad pin file
    let r = crease(
        &["denoise", s(&obj), "-o", s(&dir.path().join("x.xyz"))],
        None,
    );
    assert!(!r.status.success());
    let good = dir.path().join("good.obj");
    write_mesh(&good, &shapes::icosphere(1)).unwrap();
    let pins = dir.path().join("pins.txt");
    std::fs::write(&pins, "1\nseven\n").unwrap();
    let r = crease(
        &["denoise", s(&good), "-o", s(&out), "--pin", s(&pins)],
        None,
    );
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("pins.txt:2"));
    assert!(!out.exists(), "no output may be left behind");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn curvature_noise_and_compare_commands() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("cube.off");
    write_mesh(&mesh, &shapes::cube(4)).unwrap();
    let r = crease(&["curvature", s(&mesh), "--json"], None);
    assert!(r.status.success());
    let json: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    let e20 = json["e20"].as_f64().unwrap();
    assert!((e20 - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    assert_eq!(json["euler_characteristic"].as_i64(), Some(2));
    let csv = dir.path().join("k.csv");
    assert!(crease(&["curvature", s(&mesh), "--csv", s(&csv)], None)
        .status
        .success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("vertex,theta,phi,k_gauss,k_plus,k_minus,k_abs")
    );
    assert_eq!(text.lines().count(), 1 + shapes::cube(4).num_vertices());
    // noise: same seed, same file; different seed, different file
    let (n1, n2, n3) = (
        dir.path().join("n1.obj"),
        dir.path().join("n2.obj"),
        dir.path().join("n3.obj"),
    );
    for (out, seed) in [(&n1, "5"), (&n2, "5"), (&n3, "6")] {
        let r = crease(
            &[
                "noise",
                s(&mesh),
                "-o",
                s(out),
                "--sigma",
                "0.2",
                "--seed",
                seed,
            ],
            None,
        );
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    }
    assert_eq!(std::fs::read(&n1).unwrap(), std::fs::read(&n2).unwrap());
    assert_ne!(std::fs::read(&n1).unwrap(), std::fs::read(&n3).unwrap());
    let r = crease(&["compare", s(&mesh), s(&mesh), "--json"], None);
    assert!(r.status.success());
    let json: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert_eq!(json["mean_angle_deg"].as_f64(), Some(0.0));
    assert_eq!(json["hausdorff"].as_f64(), Some(0.0));
}

#[test]
fn demo_writes_what_it_says() {
    let dir = tempfile::tempdir().unwrap();
    let r = crease(&["demo", s(dir.path()), "--edge", "0.2"], None);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stdout = String::from_utf8_lossy(&r.stdout);
    for f in ["clean.obj", "noisy.obj", "denoised.obj", "summary.json"] {
        assert!(dir.path().join(f).exists(), "{f} missing");
        assert!(stdout.contains(f));
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let before = json["mean_angle_noisy_deg"].as_f64().unwrap();
    let after = json["mean_angle_denoised_deg"].as_f64().unwrap();
    assert!(after < 0.5 * before, "{before} -> {after}");
}
