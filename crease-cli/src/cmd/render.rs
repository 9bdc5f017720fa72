//! `crease render`.

/// Arguments of `crease render`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease render`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease render` is not available in this build yet")
}
