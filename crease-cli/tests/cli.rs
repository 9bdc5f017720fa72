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

/// The run's stderr as text.
fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts a failure with this exit status, this exact one-line message, nothing on stdout.
fn fails_with(o: &Output, status: i32, message: &str) {
    assert_eq!(o.status.code(), Some(status), "stderr: {}", err(o));
    assert_eq!(err(o), format!("crease: error: {message}\n"));
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// Files in a folder, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn outputs_are_checked_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // An input that does not parse: an output error rather than the parse error proves that the
    // outputs are checked before the input is even read.
    let bad = d.join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
    let nodir = d.join("nodir/x.obj");
    fails_with(
        &crease(&["denoise", s(&bad), "-o", s(&nodir)], None),
        1,
        &format!(
            "{}: the folder {} does not exist",
            s(&nodir),
            s(&d.join("nodir"))
        ),
    );
    let xyz = d.join("x.xyz");
    fails_with(
        &crease(&["denoise", s(&bad), "-o", s(&xyz)], None),
        1,
        &format!(
            "{}: has the extension .xyz; -o writes .obj, .off, .ply or .stl",
            s(&xyz)
        ),
    );
    let folder = d.join("d.obj");
    std::fs::create_dir(&folder).unwrap();
    fails_with(
        &crease(&["denoise", s(&bad), "-o", s(&folder)], None),
        1,
        &format!("{}: is a folder; -o needs a file name", s(&folder)),
    );
    let report = d.join("nodir/r.json");
    fails_with(
        &crease(
            &[
                "denoise",
                s(&bad),
                "-o",
                s(&d.join("ok.obj")),
                "--report",
                s(&report),
            ],
            None,
        ),
        1,
        &format!(
            "{}: the folder {} does not exist",
            s(&report),
            s(&d.join("nodir"))
        ),
    );
    // The input is not overwritten unless asked.
    fails_with(
        &crease(&["denoise", s(&bad), "-o", s(&bad)], None),
        1,
        &format!(
            "{}: is the input {}; give --overwrite to replace it",
            s(&bad),
            s(&bad)
        ),
    );
    let good = d.join("a.obj");
    write_mesh(&good, &shapes::add_normal_noise(&shapes::cube(3), 0.2, 1)).unwrap();
    let before = std::fs::read(&good).unwrap();
    fails_with(
        &crease(&["noise", s(&good), "-o", s(&good), "--sigma", "0.1"], None),
        1,
        &format!(
            "{}: is the input {}; give --overwrite to replace it",
            s(&good),
            s(&good)
        ),
    );
    assert_eq!(std::fs::read(&good).unwrap(), before);
    let r = crease(
        &[
            "noise",
            s(&good),
            "-o",
            s(&good),
            "--sigma",
            "0.1",
            "--overwrite",
            "-q",
        ],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    assert!(r.stdout.is_empty() && r.stderr.is_empty());
    assert_ne!(std::fs::read(&good).unwrap(), before);
    let sq = d.join("sq.csv");
    std::fs::write(&sq, "0,0\n1,0\n1,1\n0,1\n").unwrap();
    fails_with(
        &crease(&["curve", s(&sq), "-o", s(&sq)], None),
        1,
        &format!(
            "{}: is the input {}; give --overwrite to replace it",
            s(&sq),
            s(&sq)
        ),
    );
    let csv = d.join("nodir/k.csv");
    fails_with(
        &crease(&["curvature", s(&bad), "--csv", s(&csv)], None),
        1,
        &format!(
            "{}: the folder {} does not exist",
            s(&csv),
            s(&d.join("nodir"))
        ),
    );
    let jpg = d.join("p.jpg");
    fails_with(
        &crease(&["render", s(&bad), "-o", s(&jpg)], None),
        1,
        &format!("{}: has the extension .jpg; -o writes .png", s(&jpg)),
    );
    let png = d.join("p.png");
    fails_with(
        &crease(
            &[
                "render",
                s(&bad),
                "-o",
                s(&png),
                "--label",
                "a",
                "--label",
                "b",
            ],
            None,
        ),
        1,
        "2 --label values for 1 mesh file(s): give one per mesh, or none",
    );
    // bench checks its --json before reading the pairs file (missing here).
    let json = d.join("nodir/b.json");
    fails_with(
        &crease(
            &["bench", s(&d.join("pairs.csv")), "--json", s(&json)],
            None,
        ),
        1,
        &format!(
            "{}: the folder {} does not exist",
            s(&json),
            s(&d.join("nodir"))
        ),
    );
    // Nothing was written by the failed runs.
    assert_eq!(listing(d), vec!["a.obj", "bad.obj", "d.obj", "sq.csv"]);
}

#[test]
fn option_values_are_checked_with_the_flag_and_its_range() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.obj");
    write_mesh(&input, &shapes::cube(2)).unwrap();
    let out = dir.path().join("out.obj");
    let (i, o) = (s(&input), s(&out));
    for (args, message) in [
        (
            vec!["denoise", i, "-o", o, "--step", "5"],
            "invalid value '5' for '--step <STEP>': must be in (0, 0.5]",
        ),
        (
            vec!["denoise", i, "-o", o, "--lambda", "-1"],
            "invalid value '-1' for '--lambda <LAMBDA>': must be > 0",
        ),
        (
            vec!["denoise", i, "-o", o, "--time", "-1"],
            "invalid value '-1' for '--time <TIME>': must be >= 0",
        ),
        (
            vec!["denoise", i, "-o", o, "--wall-clock", "-1"],
            "invalid value '-1' for '--wall-clock <WALL_CLOCK>': must be > 0",
        ),
        (
            vec!["denoise", i, "-o", o, "--mcf-steps", "0"],
            "invalid value '0' for '--mcf-steps <MCF_STEPS>': must be an integer >= 1",
        ),
        (
            vec!["noise", i, "-o", o, "--sigma", "-0.2"],
            "invalid value '-0.2' for '--sigma <SIGMA>': must be >= 0",
        ),
        (
            vec!["demo", s(dir.path()), "--sigma=-1"],
            "invalid value '-1' for '--sigma <SIGMA>': must be >= 0",
        ),
        (
            vec!["curve", i, "-o", "x.svg", "--cell", "0"],
            "invalid value '0' for '--cell <CELL>': must be > 0",
        ),
        (
            vec!["curve", i, "-o", "x.svg", "--spacing", "0"],
            "invalid value '0' for '--spacing <SPACING>': must be > 0",
        ),
        (
            vec!["render", i, "-o", "x.png", "--columns", "0"],
            "invalid value '0' for '--columns <COLUMNS>': must be an integer >= 1",
        ),
        (
            vec!["denoise", i, "-o", o, "-q", "-v"],
            "the argument '--quiet' cannot be used with '--verbose'",
        ),
    ] {
        let r = crease(&args, None);
        fails_with(&r, 2, message);
    }
    assert_eq!(listing(dir.path()), vec!["in.obj"]);
}

#[test]
fn curve_model_follows_the_input_and_refuses_options_of_the_other_model() {
    let dir = tempfile::tempdir().unwrap();
    let sq = dir.path().join("sq.csv");
    std::fs::write(&sq, "0,0\n4,0\n4,4\n0,4\n").unwrap();
    let out = dir.path().join("out.svg");
    fails_with(
        &crease(&["curve", s(&sq), "-o", s(&out), "--cell", "0.5"], None),
        2,
        "--cell applies to the level-set model, not to --model polygon",
    );
    fails_with(
        &crease(
            &[
                "curve",
                s(&sq),
                "-o",
                s(&out),
                "--model",
                "levelset",
                "--spacing",
                "0.5",
            ],
            None,
        ),
        2,
        "--spacing applies to the polygon model, not to --model levelset",
    );
    // A PNG mask means the level-set model.
    let mut img = crease::render::Image::new(40, 40, crease::render::Rgb::BLACK);
    img.fill_rect(10, 10, 20, 20, crease::render::Rgb::WHITE);
    let mask = dir.path().join("mask.png");
    img.save_png(&mask).unwrap();
    let report = dir.path().join("r.json");
    let r = crease(
        &[
            "curve",
            s(&mask),
            "-o",
            s(&dir.path().join("out.png")),
            "--max-steps",
            "5",
            "--report",
            s(&report),
        ],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["model"], "levelset");
    assert_eq!(json["stop_reason_text"], "step limit (5) reached");
    assert_eq!(json["options_given"]["--max-steps"], "5");
    assert_eq!(json["options_resolved"]["max_steps"], 5);
    assert!(json["crease_version"].is_string() && json["lengths"]["h"].is_number());
    assert!(err(&r).contains("crease: warning: "), "{}", err(&r));
}

#[test]
fn denoise_says_why_it_stopped_and_its_report_stands_alone() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("noisy.obj");
    write_mesh(&input, &shapes::add_normal_noise(&shapes::cube(5), 0.3, 4)).unwrap();
    let out = dir.path().join("out.obj");
    let report = dir.path().join("r.json");
    let r = crease(
        &[
            "denoise",
            s(&input),
            "-o",
            s(&out),
            "--max-steps",
            "3",
            "--report",
            s(&report),
        ],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        stdout.contains("3 steps (step limit (3) reached)"),
        "{stdout}"
    );
    let e = err(&r);
    assert!(
        e.starts_with("crease: warning: the flow stopped before a settled energy")
            && e.contains("a larger --max-steps lets it go on"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["crease_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(json["command"], "denoise");
    assert_eq!(json["inputs"][0], s(&input));
    assert_eq!(json["outputs"], serde_json::json!([s(&out), s(&report)]));
    assert_eq!(json["options_given"]["--max-steps"], "3");
    assert!(json["options_given"].get("--step").is_none());
    assert_eq!(json["options"]["max_steps"], 3);
    assert_eq!(json["options"]["max_displacement"], 0.02);
    assert_eq!(json["stop_reason"], "max_steps");
    assert_eq!(json["stop_reason_text"], "step limit (3) reached");
    let h = json["mean_edge_length"].as_f64().unwrap();
    let ne = &json["lengths"]["noise_estimate"];
    assert_eq!(json["lengths"]["h"].as_f64(), Some(h));
    assert!(
        (ne["absolute"].as_f64().unwrap() - ne["h"].as_f64().unwrap() * h).abs() < 1e-15,
        "{ne}"
    );
    // Quiet: nothing at all.
    let q = crease(
        &[
            "denoise",
            s(&input),
            "-o",
            s(&out),
            "--max-steps",
            "3",
            "-q",
        ],
        None,
    );
    assert!(q.status.success());
    assert!(q.stdout.is_empty() && q.stderr.is_empty(), "{}", err(&q));
}

#[test]
fn denoise_says_which_noise_the_start_read() {
    // a cube under correlated noise, then the same with white noise on top (as a scanner's)
    let dir = tempfile::tempdir().unwrap();
    let clean = dir.path().join("clean.obj");
    write_mesh(&clean, &shapes::cube(24)).unwrap();
    let correlated = dir.path().join("correlated.obj");
    let mixed = dir.path().join("mixed.obj");
    let noise = |from: &Path, to: &Path, extra: &[&str]| {
        let mut a = vec!["noise", s(from), "-o", s(to), "-q"];
        a.extend_from_slice(extra);
        let r = crease(&a, None);
        assert!(r.status.success(), "{}", err(&r));
    };
    noise(
        &clean,
        &correlated,
        &["--sigma", "0.3", "--correlation", "3", "--seed", "3"],
    );
    noise(&correlated, &mixed, &["--sigma", "0.1", "--seed", "4"]);
    let out = dir.path().join("out.obj");
    let summary = |input: &Path| {
        let r = crease(&["denoise", s(input), "-o", s(&out)], None);
        assert!(r.status.success(), "{}", err(&r));
        String::from_utf8_lossy(&r.stdout).into_owned()
    };
    let c = summary(&correlated);
    assert!(c.contains("noise read as correlated"), "{c}");
    assert!(c.contains("run on over flat pieces"), "{c}");
    let m = summary(&mixed);
    assert!(
        m.contains("noise read as white with a correlated part"),
        "{m}"
    );
    assert!(m.contains("run on over flat pieces"), "{m}");
    // noise whose level varies across the cube: 0.1 h on one half and 0.4 h on the other, and
    // σ growing from 0 to 0.5 h along x
    let cube = shapes::cube(16);
    let h = cube.mean_edge_length();
    let normals = cube.vertex_normals();
    let with_level = |name: &str, level: &dyn Fn(f64) -> f64| {
        let mut rng = crease::rng::StableRng::new(11);
        let mut m = cube.clone();
        let moved = cube
            .positions()
            .iter()
            .zip(&normals)
            .map(|(p, n)| *p + *n * (rng.normal() * level(p.x) * h))
            .collect();
        m.set_positions(moved);
        let path = dir.path().join(name);
        write_mesh(&path, &m).unwrap();
        path
    };
    let (lo, hi) = cube
        .positions()
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x), b.max(p.x))
        });
    let mid = 0.5 * (lo + hi);
    let two = summary(&with_level("two.obj", &|x| if x < mid { 0.1 } else { 0.4 }));
    assert!(
        two.contains("noise read as white with a heavy tail"),
        "{two}"
    );
    assert!(two.contains("run on over flat pieces"), "{two}");
    let ramp = summary(&with_level("ramp.obj", &|x| 0.5 * (x - lo) / (hi - lo)));
    assert!(
        ramp.contains("noise read as sparse with a moderate tail"),
        "{ramp}"
    );
    assert!(ramp.contains("run on over flat pieces"), "{ramp}");
}

#[test]
fn load_warnings_say_what_the_command_does_with_boundaries() {
    let dir = tempfile::tempdir().unwrap();
    let open = dir.path().join("open.obj");
    write_mesh(&open, &shapes::cone_patch(6, 0.3)).unwrap();
    let r = crease(&["curvature", s(&open), "--json"], None);
    assert!(r.status.success());
    assert!(!err(&r).contains("denoiser"), "{}", err(&r));
    let json: serde_json::Value = serde_json::from_slice(&r.stdout).unwrap();
    assert!(json.get("e20_lower_bound").is_none());
    assert_eq!(json["inputs"][0], s(&open));
    let out = dir.path().join("o.obj");
    let r = crease(
        &[
            "denoise",
            s(&open),
            "-o",
            s(&out),
            "--move-boundary",
            "--time",
            "1",
            "--max-steps",
            "2",
        ],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    assert!(
        !err(&r).contains("holds boundary vertices fixed"),
        "{}",
        err(&r)
    );
    assert!(err(&r).contains("--move-boundary lets the denoiser move"));
}

#[test]
fn quiet_means_silent() {
    let dir = tempfile::tempdir().unwrap();
    let r = crease(&["demo", s(dir.path()), "--edge", "0.25", "-q"], None);
    assert!(r.status.success(), "{}", err(&r));
    assert!(r.stdout.is_empty() && r.stderr.is_empty(), "{}", err(&r));
    assert!(dir.path().join("summary.json").exists());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert!(json["crease_version"].is_string() && json["stop_reason_text"].is_string());
    let mesh = dir.path().join("clean.obj");
    let csv = dir.path().join("k.csv");
    let r = crease(&["curvature", s(&mesh), "--csv", s(&csv), "-q"], None);
    assert!(r.status.success() && r.stdout.is_empty() && r.stderr.is_empty());
    assert!(csv.exists());
    let png = dir.path().join("p.png");
    let r = crease(
        &["render", s(&mesh), "-o", s(&png), "--size", "60x40", "-q"],
        None,
    );
    assert!(r.status.success() && r.stdout.is_empty() && r.stderr.is_empty());
    assert!(png.exists());
}

#[test]
fn replaced_files_keep_their_mode_and_odd_inputs_and_outputs_are_clear_errors() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("in.ply");
    // a PLY with a scalar per vertex, which an STL cannot hold
    let mesh = shapes::add_normal_noise(&shapes::cube(4), 0.2, 3);
    let mut ply = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty double x\nproperty double y\n\
         property double z\nproperty float quality\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        mesh.num_vertices(),
        mesh.num_faces()
    );
    for (i, p) in mesh.positions().iter().enumerate() {
        ply.push_str(&format!("{} {} {} {i}\n", p.x, p.y, p.z));
    }
    for f in mesh.faces() {
        ply.push_str(&format!("3 {} {} {}\n", f[0], f[1], f[2]));
    }
    std::fs::write(&input, ply).unwrap();
    // an existing output keeps its mode (here private to its owner)
    let out = d.join("out.ply");
    std::fs::write(&out, "old").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o600)).unwrap();
    let r = crease(
        &["denoise", s(&input), "-o", s(&out), "--max-steps", "3"],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert!(read_mesh(&out).is_ok());
    // -q: no warning at all, the conversion's drop warning included
    let stl = d.join("out.stl");
    let r = crease(
        &[
            "denoise",
            s(&input),
            "-o",
            s(&stl),
            "--max-steps",
            "3",
            "-q",
        ],
        None,
    );
    assert!(r.status.success() && r.stderr.is_empty(), "{}", err(&r));
    let r = crease(
        &["denoise", s(&input), "-o", s(&stl), "--max-steps", "3"],
        None,
    );
    assert!(err(&r).contains("dropped"), "{}", err(&r));
    // a folder as the input
    let r = crease(&["denoise", s(d), "-o", s(&d.join("x.obj"))], None);
    fails_with(
        &r,
        1,
        &format!("{}: is a folder, not a mesh file", d.display()),
    );
    // nothing to draw
    let points = d.join("points.obj");
    std::fs::write(&points, "v 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
    let png = d.join("p.png");
    let r = crease(&["render", s(&points), "-o", s(&png), "-q"], None);
    fails_with(
        &r,
        1,
        &format!(
            "{}: has no faces (3 vertices), so there is nothing to draw",
            points.display()
        ),
    );
    assert!(!png.exists());
    assert_eq!(
        listing(d),
        vec!["in.ply", "out.ply", "out.stl", "points.obj"]
    );
}

#[test]
fn a_write_past_the_file_size_limit_is_an_error_that_leaves_nothing() {
    // `ulimit -f` in blocks of 512 bytes: 4 blocks hold the input but not the result
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("in.obj");
    write_mesh(&input, &shapes::add_normal_noise(&shapes::cube(6), 0.2, 3)).unwrap();
    let sub = d.join("out");
    std::fs::create_dir(&sub).unwrap();
    let out = sub.join("r.obj");
    let script = format!(
        "ulimit -f 4; exec {} denoise {} -o {} --max-steps 2 -q",
        env!("CARGO_BIN_EXE_crease"),
        s(&input),
        s(&out)
    );
    let r = Command::new("sh").arg("-c").arg(&script).output().unwrap();
    assert_eq!(r.status.code(), Some(1), "{}", err(&r));
    assert!(
        err(&r).contains("r.obj") && err(&r).contains("cannot write"),
        "{}",
        err(&r)
    );
    assert!(listing(&sub).is_empty(), "{:?}", listing(&sub));
}

#[test]
fn every_option_shows_its_default_in_help() {
    // Options without a default: required ones, flags, and bench's (its own file).
    for sub in [
        "denoise",
        "demo",
        "curvature",
        "noise",
        "compare",
        "curve",
        "render",
        "reproduce",
    ] {
        let r = crease(&[sub, "--help"], None);
        assert!(r.status.success());
        let help = String::from_utf8_lossy(&r.stdout).into_owned();
        let options = help.split("Options:").nth(1).expect("an Options section");
        // One block per option: its header line, then its indented description.
        let mut blocks: Vec<String> = Vec::new();
        for line in options.lines() {
            let t = line.trim_start();
            if t.starts_with('-') && line.len() - t.len() <= 6 {
                blocks.push(line.to_string());
            } else if let Some(b) = blocks.last_mut() {
                b.push('\n');
                b.push_str(line);
            }
        }
        for b in blocks {
            let header = b.lines().next().unwrap();
            let takes_value = header.contains('<');
            let required =
                header.contains("--output") || (sub == "noise" && header.contains("--sigma"));
            if takes_value && !required {
                assert!(b.contains("[default:"), "{sub}: no default shown for\n{b}");
            }
        }
    }
}

/// Starts a long `crease denoise -v` run on a fine noisy sphere and waits for its first
/// progress line, so that the flow is running when the test signals it.
#[cfg(unix)]
fn start_long_run(dir: &Path) -> (std::process::Child, std::path::PathBuf, std::path::PathBuf) {
    use std::io::BufRead;
    let input = dir.join("sphere.obj");
    write_mesh(
        &input,
        &shapes::add_normal_noise(&shapes::icosphere(5), 0.3, 9),
    )
    .unwrap();
    let out = dir.join("out.ply");
    let report = dir.join("report.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_crease"))
        .args([
            "denoise",
            s(&input),
            "-o",
            s(&out),
            "--report",
            s(&report),
            "--time",
            "1e9",
            "--max-steps",
            "1000000",
            "--tolerance",
            "0",
            // from the input, so that the signal arrives during the flow's steps (cancelling
            // the initialisation is tested in the library)
            "--init",
            "none",
            "-v",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let mut lines = std::io::BufReader::new(stderr).lines();
    let first = lines.next().expect("a progress line").unwrap();
    assert!(first.contains("% of the stopping time"), "{first}");
    // Keep draining stderr so the child never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    (child, out, report)
}

#[cfg(unix)]
fn sigint(child: &std::process::Child) {
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
}

#[cfg(unix)]
#[test]
fn ctrl_c_writes_the_current_iterate_with_reason_cancelled() {
    let dir = tempfile::tempdir().unwrap();
    let (mut child, out, report) = start_long_run(dir.path());
    sigint(&child);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let mesh = read_mesh(&out).unwrap().mesh;
    assert_eq!(mesh.num_vertices(), shapes::icosphere(5).num_vertices());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["stop_reason"], "cancelled");
    assert_eq!(json["stop_reason_text"], "cancelled");
    assert!(json["steps_taken"].as_u64().unwrap() >= 1);
    assert_eq!(
        listing(dir.path()),
        vec!["out.ply", "report.json", "sphere.obj"]
    );
}

#[cfg(unix)]
#[test]
fn a_second_ctrl_c_aborts_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (mut child, _, _) = start_long_run(dir.path());
    // Two presses 5 ms apart: the second arrives while the flow finishes its current step.
    let pid = child.id().to_string();
    let ok = Command::new("sh")
        .args([
            "-c",
            &format!("kill -INT {pid}; sleep 0.005; kill -INT {pid}"),
        ])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert_eq!(listing(dir.path()), vec!["sphere.obj"]);
}

#[test]
fn denoise_says_how_many_collapsed_faces_it_opened_and_the_report_counts_them() {
    // a noisy cube with two vertices put onto neighbours: four collapsed faces
    let dir = tempfile::tempdir().unwrap();
    let mut mesh = shapes::add_normal_noise(&shapes::cube(8), 0.1, 2);
    for v in [40usize, 200] {
        let u = mesh.topology().ring(v)[0] as usize;
        let p = mesh.positions()[u];
        mesh.positions_mut()[v] = p;
    }
    let input = dir.path().join("in.obj");
    write_mesh(&input, &mesh).unwrap();
    let (out, rep) = (dir.path().join("out.obj"), dir.path().join("r.json"));
    let r = crease(
        &["denoise", s(&input), "-o", s(&out), "--report", s(&rep)],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(stdout.contains("4 collapsed faces opened"), "{stdout}");
    assert!(err(&r).contains("4 degenerate faces"), "{}", err(&r));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&rep).unwrap()).unwrap();
    assert_eq!(json["collapsed"]["collapsed_before"], 4, "{json}");
    assert_eq!(json["collapsed"]["collapsed_after"], 0, "{json}");
    // the output has none left
    let r = crease(&["curvature", s(&out)], None);
    assert!(!err(&r).contains("degenerate"), "{}", err(&r));
}

#[test]
fn a_double_sided_mesh_is_denoised_and_written_with_every_face() {
    let dir = tempfile::tempdir().unwrap();
    let noisy = shapes::add_normal_noise(&shapes::cube(8), 0.2, 5);
    let f = noisy.faces();
    let back: Vec<[u32; 3]> = f.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let double = crease::Mesh::new(noisy.positions().to_vec(), [f, &back[..]].concat()).unwrap();
    let (input, out) = (dir.path().join("in.obj"), dir.path().join("out.obj"));
    write_mesh(&input, &double).unwrap();
    let r = crease(&["denoise", s(&input), "-o", s(&out)], None);
    assert!(r.status.success(), "{}", err(&r));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(!stdout.contains("nothing to move"), "{stdout}");
    assert!(stdout.contains("bilateral start"), "{stdout}");
    assert!(
        err(&r).contains("the denoisers run on the distinct faces"),
        "{}",
        err(&r)
    );
    // the repeated faces alone make edges non-manifold; the distinct faces, which the denoiser
    // moves, have none, so no warning says their vertices are held
    assert!(
        !err(&r).contains("non-manifold edge") && !err(&r).contains("non-manifold vert"),
        "{}",
        err(&r)
    );
    let written = crease::mesh::io::read_mesh(&out).unwrap().mesh;
    assert_eq!(written.faces_as_read().len(), 2 * f.len());
    assert_ne!(written.positions(), double.positions());
}

#[test]
fn a_triangle_soup_is_welded_denoised_and_written_with_every_copy() {
    // every face with its own corners (as some exporters write a mesh): read as it is, every
    // vertex is a boundary vertex, held fixed, and the output was the input
    let dir = tempfile::tempdir().unwrap();
    let noisy = shapes::add_normal_noise(&shapes::cube(8), 0.2, 5);
    let positions: Vec<_> = noisy
        .faces()
        .iter()
        .flat_map(|f| f.map(|v| noisy.positions()[v as usize]))
        .collect();
    let faces = (0..noisy.num_faces() as u32)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    let soup = crease::Mesh::new(positions, faces).unwrap();
    let (input, out, report) = (
        dir.path().join("soup.ply"),
        dir.path().join("out.ply"),
        dir.path().join("r.json"),
    );
    write_mesh(&input, &soup).unwrap();
    let r = crease(
        &["denoise", s(&input), "-o", s(&out), "--report", s(&report)],
        None,
    );
    assert!(r.status.success(), "{}", err(&r));
    let merged = soup.num_vertices() - noisy.num_vertices();
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        stdout.contains(&format!("{merged} seam vertices welded")),
        "{stdout}"
    );
    assert!(!stdout.contains("nothing to move"), "{stdout}");
    assert!(err(&r).contains("split along seams"), "{}", err(&r));
    assert!(
        !err(&r).contains("holds boundary vertices fixed"),
        "{}",
        err(&r)
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert_eq!(json["welded_vertices"], merged);
    let written = read_mesh(&out).unwrap().mesh;
    assert_eq!(written.faces(), soup.faces());
    // the copies of a vertex are written at one position, which the denoiser moved
    let p = written.positions();
    let mut moved = 0;
    for (f, face) in noisy.faces().iter().enumerate() {
        for (k, &v) in face.iter().enumerate() {
            let copy = p[3 * f + k];
            let first = noisy
                .faces()
                .iter()
                .enumerate()
                .find_map(|(g, h)| h.iter().position(|&u| u == v).map(|j| p[3 * g + j]));
            assert_eq!(Some(copy), first, "face {f} corner {k}");
            moved += usize::from(copy != noisy.positions()[v as usize]);
        }
    }
    assert!(moved > soup.num_vertices() / 2, "{moved}");
}

#[test]
fn denoise_and_noise_write_in_the_encoding_of_their_input() {
    use crease::mesh::io::{write_mesh_with, Encoding, WriteOptions};
    let dir = tempfile::tempdir().unwrap();
    let noisy = shapes::add_normal_noise(&shapes::cube(5), 0.2, 4);
    for (name, options, encoding) in [
        (
            "a.stl",
            WriteOptions {
                stl: Encoding::Ascii,
                ..WriteOptions::default()
            },
            Encoding::Ascii,
        ),
        (
            "b.stl",
            WriteOptions::default(),
            Encoding::BinaryLittleEndian,
        ),
        (
            "c.ply",
            WriteOptions {
                ply: Encoding::Ascii,
                ..WriteOptions::default()
            },
            Encoding::Ascii,
        ),
        (
            "d.ply",
            WriteOptions {
                ply: Encoding::BinaryBigEndian,
                ..WriteOptions::default()
            },
            Encoding::BinaryBigEndian,
        ),
    ] {
        let input = dir.path().join(name);
        write_mesh_with(&input, &noisy, &options).unwrap();
        for cmd in [
            vec!["denoise", "--max-steps", "3"],
            vec!["noise", "--sigma", "0.1"],
        ] {
            let out = dir.path().join(format!("out_{}_{name}", cmd[0]));
            let mut args = cmd.clone();
            args.extend([s(&input), "-o", s(&out), "-q"]);
            let o = crease(&args, None);
            assert!(o.status.success(), "{name} {cmd:?}: {}", err(&o));
            let back = read_mesh(&out).unwrap();
            assert_eq!(back.report.encoding, encoding, "{name} {cmd:?}");
        }
    }
}

#[test]
fn denoise_keeps_a_plain_ply_layout_and_off_comments_and_names_a_dropped_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let noisy = shapes::add_normal_noise(&shapes::icosphere(2), 0.2, 3);
    let (nv, nf) = (noisy.num_vertices(), noisy.num_faces());
    // a COFF file with RGBA colours, some translucent, and comments
    let mut off = format!("# scanned\nCOFF\n{nv} {nf} 0\n");
    for (i, p) in noisy.positions().iter().enumerate() {
        let alpha = if i % 2 == 0 { 100 } else { 255 };
        off += &format!("{} {} {} 10 20 30 {alpha}\n", p.x, p.y, p.z);
    }
    for f in noisy.faces() {
        off += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    off += "# end of the scan\n";
    let input = dir.path().join("c.off");
    std::fs::write(&input, &off).unwrap();
    let obj = dir.path().join("c.obj");
    let o = crease(
        &["denoise", s(&input), "-o", s(&obj), "--max-steps", "3"],
        None,
    );
    assert!(o.status.success(), "{}", err(&o));
    assert!(
        err(&o).contains("c.obj: not converted from OFF to OBJ and dropped: the alpha channel")
            && err(&o).contains("vertex colours kept without their alpha"),
        "{}",
        err(&o)
    );
    let back = dir.path().join("back.off");
    let o = crease(
        &["denoise", s(&input), "-o", s(&back), "--max-steps", "3"],
        None,
    );
    assert!(
        o.status.success() && !err(&o).contains("warning"),
        "{}",
        err(&o)
    );
    let text = std::fs::read_to_string(&back).unwrap();
    assert!(
        text.starts_with("# scanned\nCOFF\n") && text.ends_with("\n# end of the scan\n"),
        "{}",
        &text[..40]
    );
    // a plain binary PLY: float coordinates, `list uchar int vertex_indices`, no comment
    let header = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {nv}\nproperty float x\n\
         property float y\nproperty float z\nelement face {nf}\n\
         property list uchar int vertex_indices\nend_header\n"
    );
    let mut b = header.clone().into_bytes();
    for p in noisy.positions() {
        for c in p.to_array() {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
    }
    for f in noisy.faces() {
        b.push(3);
        for &v in f {
            b.extend_from_slice(&(v as i32).to_le_bytes());
        }
    }
    let input = dir.path().join("plain.ply");
    std::fs::write(&input, &b).unwrap();
    let out = dir.path().join("out.ply");
    let o = crease(
        &["denoise", s(&input), "-o", s(&out), "--max-steps", "3"],
        None,
    );
    assert!(
        o.status.success() && !err(&o).contains("warning"),
        "{}",
        err(&o)
    );
    let written = std::fs::read(&out).unwrap();
    assert!(written.starts_with(header.as_bytes()));
    assert_eq!(written.len(), b.len());
    assert_ne!(written, b, "the vertices moved");
}
