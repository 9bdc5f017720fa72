//! `crease reproduce`.

/// Arguments of `crease reproduce`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease reproduce`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease reproduce` is not available in this build yet")
}
