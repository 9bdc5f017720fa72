//! `crease denoise`.

/// Arguments of `crease denoise`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease denoise`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease denoise` is not available in this build yet")
}
