//! `crease reproduce DIR [--mesh FILE] [--quick]`: regenerates the paper's figures (Fig. 1, 3, 4,
//! 6, 7, 8, 9, 10) as PNG files in DIR, with `report.html` showing them with captions and their
//! numbers, and `report.json` holding the same report.

use anyhow::Context;
use crease::render::figures::{reproduce, ReproduceOptions, FIGURES};
use std::path::PathBuf;

/// Arguments of `crease reproduce`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder (created if missing).
    pub dir: PathBuf,
    /// Clean mesh for Fig. 9 (e.g. fandisk.obj) [default: a generated CAD part].
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// Coarse meshes and few steps (seconds instead of minutes).
    #[arg(long)]
    pub quick: bool,
    /// Surface noise level for Fig. 9 and 10 (standard deviation relative to the mean edge
    /// length).
    #[arg(long, default_value_t = 0.3, value_parser = crate::opts::non_negative)]
    pub sigma: f64,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print nothing (the files are still written).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs `crease reproduce`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::outputs::check_folder("DIR", &args.dir)?;
    let mut opts = ReproduceOptions {
        quick: args.quick,
        sigma: args.sigma,
        seed: args.seed,
        ..Default::default()
    };
    if let Some(path) = &args.mesh {
        crate::load::set_wording(if args.quiet {
            crate::load::Boundary::Quiet
        } else {
            crate::load::Boundary::Fixed
        });
        opts.fig9_mesh = Some(crate::load::load_mesh(path)?);
        opts.fig9_name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
    }
    std::fs::create_dir_all(&args.dir)
        .with_context(|| format!("{}: cannot create the folder", args.dir.display()))?;
    let mode = crate::progress::mode(args.quiet, false);
    let bar = crate::progress::bar(
        mode,
        FIGURES.len() as u64,
        "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
    );
    let mut cb = |done: usize, _total: usize, next: &str| {
        if let Some(b) = &bar {
            b.set_position(done as u64);
            b.set_message(next.to_string());
        }
    };
    let report = reproduce(&args.dir, &opts, &mut cb)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    if args.quiet {
        return Ok(());
    }
    for f in &report.figures {
        println!("{} ({:.1} s): {}", f.title, f.seconds, f.file);
        for n in &f.numbers {
            let value = crease::render::colormap::format_value(n.value);
            println!(
                "    {}: {}",
                n.name,
                format!("{value} {}", n.unit).trim_end()
            );
        }
    }
    println!(
        "wrote {} files into {} in {:.1} s:",
        report.files.len(),
        args.dir.display(),
        report.seconds
    );
    for f in &report.files {
        println!("  {}", args.dir.join(f).display());
    }
    Ok(())
}
