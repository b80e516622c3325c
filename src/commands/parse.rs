//! `grove parse` (being built).

use std::process::ExitCode;

/// Arguments of `grove parse`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs `grove parse`.
pub fn run(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("grove parse is not built yet")
}
