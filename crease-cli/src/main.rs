//! The `crease` command: denoise triangle meshes and planar curves by total absolute curvature.

mod cmd;
mod load;
mod progress;

use clap::{Parser, Subcommand};

/// Feature-preserving denoising of meshes and curves by total absolute curvature
/// (Elsey & Esedoglu 2009).
#[derive(Parser, Debug)]
#[command(name = "crease", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Denoise a triangle mesh (total absolute Gaussian curvature flow by default).
    Denoise(cmd::denoise::Args),
    /// Run the demonstration: make a noisy CAD-like part, denoise it, write the results.
    Demo(cmd::demo::Args),
    /// Print the discrete curvatures of a mesh (angle defect, Banchoff–Kühnel |κ|, totals).
    Curvature(cmd::curvature::Args),
    /// Add seeded noise to a mesh.
    Noise(cmd::noise::Args),
    /// Compare a result mesh with a reference (normal angle, Ev, RMS, Hausdorff, volume).
    Compare(cmd::compare::Args),
    /// Run denoisers over a CSV of noisy/clean pairs and tabulate their quality.
    Bench(cmd::bench::Args),
    /// Denoise planar curves (polygons or a level set).
    Curve(cmd::curve::Args),
    /// Render meshes to a PNG picture.
    Render(cmd::render::Args),
    /// Regenerate the paper's figures into a folder, with a report.html.
    Reproduce(cmd::reproduce::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Denoise(a) => cmd::denoise::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Curvature(a) => cmd::curvature::run(a),
        Command::Noise(a) => cmd::noise::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Curve(a) => cmd::curve::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Reproduce(a) => cmd::reproduce::run(a),
    };
    if let Err(e) = result {
        eprintln!("crease: error: {e:#}");
        std::process::exit(1);
    }
}
