//! `grove teach` (being built).

use std::process::ExitCode;

/// Arguments of `grove teach`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `grove teach`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("grove teach is not built yet")
}
