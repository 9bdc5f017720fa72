//! `crease noise`: add seeded noise to a mesh (vertex order and faces are kept).

use anyhow::Context;
use crease::eval::noise::{add_noise, NoiseDirection, NoiseOptions, DEFAULT_SEED};
use std::path::PathBuf;

/// Direction of the displacements.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Along the area-weighted vertex normals.
    Normal,
    /// Along uniformly random unit vectors.
    Random,
}

/// Arguments of `crease noise`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Input mesh (OBJ, OFF, PLY or STL).
    pub input: PathBuf,
    /// Output mesh; the format follows the extension.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Standard deviation of the displacements, relative to the mean edge length.
    #[arg(long, value_parser = crate::opts::non_negative)]
    pub sigma: f64,
    /// Seed of the random stream (the same seed gives the same file on every platform).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    pub seed: u64,
    /// Direction of the displacements.
    #[arg(long, value_enum, default_value_t = Direction::Normal)]
    pub direction: Direction,
    /// Displace only this fraction (in (0, 1]) of the vertices, chosen by the seed.
    /// [default: all vertices]
    #[arg(long, value_name = "FRACTION", value_parser = crate::opts::fraction)]
    pub impulsive: Option<f64>,
    /// Allow the output to be the input file (it is replaced only once the result is complete).
    #[arg(long)]
    pub overwrite: bool,
    /// Print nothing on success.
    #[arg(short, long)]
    pub quiet: bool,
    /// Spatially correlated noise: smooth the displacement field over this many rings (one-ring
    /// means, repeated), keeping its RMS at sigma.
    #[arg(long, value_name = "RINGS", default_value_t = 0)]
    pub correlation: usize,
}

/// Runs `crease noise`.
pub fn run(args: Args) -> anyhow::Result<()> {
    use crate::outputs::{check, Output, MESH};
    check(
        &Output::new("-o", &args.output, MESH),
        &[args.input.as_path()],
        args.overwrite,
    )?;
    crate::load::set_wording(if args.quiet {
        crate::load::Boundary::Quiet
    } else {
        crate::load::Boundary::NotMoved
    });
    let (mesh, write_options) = crate::load::load_mesh_to_rewrite(&args.input)?;
    let opts = NoiseOptions {
        sigma: args.sigma,
        seed: args.seed,
        direction: match args.direction {
            Direction::Normal => NoiseDirection::Normal,
            Direction::Random => NoiseDirection::Random,
        },
        impulsive: args.impulsive,
        correlation: args.correlation,
    };
    let (noisy, report) = add_noise(&mesh, &opts).context("invalid noise options")?;
    let warnings = crease::mesh::io::write_mesh_with(&args.output, &noisy, &write_options)?;
    if args.quiet {
        return Ok(());
    }
    crate::load::print_write_warnings(&args.output, warnings);
    let welded = match report.welded_vertices {
        0 => String::new(),
        n => format!(" ({n} seam copies welded to them)"),
    };
    println!(
        "{}: sigma {} x mean edge {:.6} = {:.6}, {} of {} vertices displaced{welded} (rms {:.6}), seed {}",
        args.output.display(),
        args.sigma,
        report.mean_edge_length,
        report.sigma_absolute,
        report.displaced,
        noisy.num_vertices() - report.welded_vertices,
        report.rms_displacement,
        report.seed
    );
    Ok(())
}
