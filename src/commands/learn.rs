//! `grove learn` (being built).

use std::process::ExitCode;

/// Arguments of `grove learn`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `grove learn`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("grove learn is not built yet")
}
