//! `grove answer --audio FILE.wav`: the spoken yes or no in a WAV file, printed as `yes` or
//! `no`; exits non-zero when unsure (CONTRACTS.md, "Speech"). Needs the `speech` feature.

use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grove answer`.
#[derive(clap::Args)]
pub struct Args {
    /// The WAV file with the spoken answer (any sample rate, mono or stereo).
    #[arg(long, value_name = "FILE.wav")]
    audio: PathBuf,
}

/// Runs `grove answer`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let answer = super::speech::hear_answer(&args.audio)?;
    println!("{answer}");
    Ok(ExitCode::SUCCESS)
}
