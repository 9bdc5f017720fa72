//! `crease demo`.

/// Arguments of `crease demo`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `crease demo`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`crease demo` is not available in this build yet")
}
