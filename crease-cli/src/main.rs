//! The `crease` command: denoise triangle meshes and planar curves by total absolute curvature.

mod cancel;
mod cmd;
mod load;
mod opts;
mod outputs;
mod progress;
mod report;
mod stop;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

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

/// The command line definition: the derived one, with negative numbers taken as option values in
/// every subcommand (so that `--lambda -1` reaches the range check).
fn command() -> clap::Command {
    Cli::command().mut_subcommands(|s| s.allow_negative_numbers(true))
}

/// Checks bench's output file before any work.
fn check_bench(a: &cmd::bench::Args) -> anyhow::Result<()> {
    if let Some(json) = &a.json {
        outputs::check(
            &outputs::Output::new("--json", json, outputs::JSON),
            &[a.pairs.as_path()],
            false,
        )?;
    }
    Ok(())
}

/// Makes a write past the process's file-size limit (`ulimit -f`) an error of that write, which
/// the atomic writer reports and cleans up after, instead of the signal `SIGXFSZ`, which kills
/// the process and leaves the temporary file behind.
fn file_size_limit_is_a_write_error() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to "ignore" runs no handler code; it is done once,
    // before any other thread exists.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

fn main() {
    file_size_limit_is_a_write_error();
    let cmd = command();
    let matches = match cmd.clone().try_get_matches() {
        Ok(m) => m,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            eprintln!("crease: error: {}", opts::clap_one_line(&e));
            std::process::exit(2);
        }
    };
    report::record_given(&cmd, &matches);
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("crease: error: {}", opts::clap_one_line(&e));
            std::process::exit(2);
        }
    };
    let result = match cli.command {
        Command::Denoise(a) => cmd::denoise::run(a),
        Command::Demo(a) => cmd::demo::run(a),
        Command::Curvature(a) => cmd::curvature::run(a),
        Command::Noise(a) => cmd::noise::run(a),
        Command::Compare(a) => cmd::compare::run(a),
        Command::Bench(a) => check_bench(&a).and_then(|()| cmd::bench::run(a)),
        Command::Curve(a) => cmd::curve::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Reproduce(a) => cmd::reproduce::run(a),
    };
    match result {
        Ok(()) if cancel::requested() => std::process::exit(cancel::EXIT_STATUS),
        Ok(()) => {}
        Err(e) => {
            eprintln!("crease: error: {}", opts::one_line(&e));
            let usage = e.downcast_ref::<opts::Usage>().is_some();
            std::process::exit(if usage { 2 } else { 1 });
        }
    }
}
