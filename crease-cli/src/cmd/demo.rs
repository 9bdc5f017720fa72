//! `crease demo [DIR]`: the README's main command. Generates a CAD-like part with creases,
//! corners and a curved face, adds seeded noise, denoises it with the total absolute Gaussian
//! curvature flow (default options), and writes the clean, noisy and denoised meshes, a
//! before/after picture (`before_after.png`: clean, noisy and denoised side by side with captions)
//! and a JSON summary into DIR.

use anyhow::Context;
use crease::flow::{curvature_flow, mesh_energy, Energy, FlowOptions};
use crease::mesh::io::{write_atomically, write_mesh};
use crease::shapes;
use std::path::PathBuf;

/// Arguments of `crease demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder.
    #[arg(default_value = "crease-demo")]
    pub dir: PathBuf,
    /// Noise level (standard deviation relative to the mean edge length).
    #[arg(long, default_value_t = 0.3, value_parser = crate::opts::non_negative)]
    pub sigma: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Target edge length of the generated part (smaller: finer mesh, slower).
    #[arg(long, default_value_t = 0.06, value_parser = edge)]
    pub edge: f64,
    /// Print nothing (the files are still written).
    #[arg(short, long)]
    pub quiet: bool,
}

/// The edge length range of the generated part.
fn edge(s: &str) -> Result<f64, String> {
    let v = crate::opts::positive(s)?;
    if v > 0.005 && v <= 0.5 {
        Ok(v)
    } else {
        Err("must be in (0.005, 0.5]".into())
    }
}

/// Summary written to `summary.json`.
#[derive(serde::Serialize)]
struct Summary {
    vertices: usize,
    faces: usize,
    sigma: f64,
    seed: u64,
    e20_clean: f64,
    e20_noisy: f64,
    e20_denoised: f64,
    mean_angle_noisy_deg: f64,
    mean_angle_denoised_deg: f64,
    steps: usize,
    stop_reason: crease::flow::StopReason,
    stop_reason_text: String,
    seconds: f64,
    /// Mean edge length of the noisy part (the unit `h` of `sigma`).
    mean_edge_length: f64,
    /// The flow's options as resolved (the defaults).
    options_resolved: FlowOptions,
    files: Vec<String>,
}

/// Mean face-normal angle to the clean part (same faces by construction).
fn mean_angle_deg(a: &crease::Mesh, b: &crease::Mesh) -> f64 {
    crease::eval::metrics::mean_normal_angle(a, b)
        .ok()
        .and_then(|(angle, _)| angle)
        .unwrap_or(f64::NAN)
}

/// Renders clean, noisy and denoised side by side (flat shading, one camera, CAD part z up) with
/// their mean normal angles to the clean part in the captions, and writes the PNG atomically.
fn write_picture(
    path: &std::path::Path,
    clean: &crease::Mesh,
    noisy: &crease::Mesh,
    denoised: &crease::Mesh,
) -> anyhow::Result<()> {
    use crease::render::{render_panels, ColorMapSpec, Panel, RenderOptions, Shading, UpAxis};
    let caps = [
        "clean".to_string(),
        format!("noisy: {:.2}°", mean_angle_deg(noisy, clean)),
        format!("denoised: {:.2}°", mean_angle_deg(denoised, clean)),
    ];
    let panels = [
        Panel::new(clean).with_caption(&caps[0]),
        Panel::new(noisy).with_caption(&caps[1]),
        Panel::new(denoised).with_caption(&caps[2]),
    ];
    let opts = RenderOptions {
        width: 1500,
        height: 520,
        up: UpAxis::Z,
        shading: Shading::Flat,
        ..Default::default()
    };
    render_panels(&panels, &ColorMapSpec::default(), &opts)
        .and_then(|img| img.save_png(path))
        .with_context(|| format!("{}: cannot write the picture", path.display()))
}

/// Runs `crease demo`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::outputs::check_folder("DIR", &args.dir)?;
    std::fs::create_dir_all(&args.dir)
        .with_context(|| format!("{}: cannot create the folder", args.dir.display()))?;
    let clean = shapes::cad_part(args.edge);
    let noisy = shapes::add_normal_noise(&clean, args.sigma, args.seed);
    let quiet = args.quiet;
    if !quiet {
        eprintln!(
            "demo: CAD-like part, {} vertices, noise {} x mean edge length (seed {}); denoising…",
            clean.num_vertices(),
            args.sigma,
            args.seed
        );
    }
    let flow_options = FlowOptions::default();
    let mut prog =
        crate::progress::FlowProgress::new(crate::progress::mode(quiet, false), &flow_options);
    let mut cb = |p: &crease::flow::Progress| {
        prog.update(p);
        true
    };
    let (denoised, report) = curvature_flow(&noisy, &flow_options, &mut cb)?;
    prog.finish();
    let mut files = Vec::new();
    for (name, mesh) in [
        ("clean.obj", &clean),
        ("noisy.obj", &noisy),
        ("denoised.obj", &denoised),
    ] {
        let path = args.dir.join(name);
        write_mesh(&path, mesh)?;
        files.push(path.display().to_string());
    }
    let path = args.dir.join("before_after.png");
    write_picture(&path, &clean, &noisy, &denoised)?;
    files.push(path.display().to_string());
    let summary = Summary {
        vertices: clean.num_vertices(),
        faces: clean.num_faces(),
        sigma: args.sigma,
        seed: args.seed,
        e20_clean: mesh_energy(&clean, Energy::Tagc),
        e20_noisy: report.energy_initial,
        e20_denoised: report.energy_final,
        mean_angle_noisy_deg: mean_angle_deg(&noisy, &clean),
        mean_angle_denoised_deg: mean_angle_deg(&denoised, &clean),
        steps: report.steps_taken,
        stop_reason: report.stop_reason,
        stop_reason_text: crate::stop::flow_reason(&report),
        seconds: report.seconds,
        mean_edge_length: report.mean_edge_length,
        options_resolved: report.options.clone(),
        files: files.clone(),
    };
    let path = args.dir.join("summary.json");
    let outs: Vec<std::path::PathBuf> = files.iter().map(std::path::PathBuf::from).collect();
    let mut out_refs: Vec<&std::path::Path> = outs.iter().map(|p| p.as_path()).collect();
    out_refs.push(&path);
    let json = crate::report::to_json(crate::report::Head::new(&[], &out_refs), &summary)?;
    write_atomically(&path, |w| w.write_all(json.as_bytes()))?;
    files.push(path.display().to_string());
    if quiet {
        return Ok(());
    }
    println!(
        "E20 (total absolute Gaussian curvature): clean {:.3}, noisy {:.3}, denoised {:.3} (minimum 4π = {:.3})",
        summary.e20_clean,
        summary.e20_noisy,
        summary.e20_denoised,
        4.0 * std::f64::consts::PI
    );
    println!(
        "mean face-normal angle to the clean part: noisy {:.2}°, denoised {:.2}° ({} steps, {}, {:.1} s)",
        summary.mean_angle_noisy_deg,
        summary.mean_angle_denoised_deg,
        summary.steps,
        summary.stop_reason_text,
        summary.seconds
    );
    println!("wrote:");
    for f in &files {
        println!("  {f}");
    }
    Ok(())
}
