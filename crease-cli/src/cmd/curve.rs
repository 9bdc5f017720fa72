//! `crease curve`.

/// Arguments of `crease curve`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease curve`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease curve` is not available in this build yet")
}
