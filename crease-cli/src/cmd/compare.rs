//! `crease compare`.

/// Arguments of `crease compare`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease compare`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease compare` is not available in this build yet")
}
