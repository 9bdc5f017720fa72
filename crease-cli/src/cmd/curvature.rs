//! `crease curvature`.

/// Arguments of `crease curvature`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease curvature`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease curvature` is not available in this build yet")
}
