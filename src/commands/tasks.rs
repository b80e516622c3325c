//! `grove tasks` (being built).

use std::process::ExitCode;

/// Arguments of `grove tasks`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `grove tasks`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("grove tasks is not built yet")
}
