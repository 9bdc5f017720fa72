//! `crease noise`.

/// Arguments of `crease noise`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease noise`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease noise` is not available in this build yet")
}
