//! `crease bench`.

/// Arguments of `crease bench`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease bench`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease bench` is not available in this build yet")
}
