//! `grove parse "<sentence>"`: one English instruction to its task tree, printed on one line
//! (CONTRACTS.md), or with `--yaml` as a task file.
//!
//! Refusals exit non-zero with one line on standard error naming the word and its place:
//! ``grove: cannot understand the instruction: word 4 `and` (column 15): …``.
//!
//! `grove parse --audio FILE.wav` (feature `speech`) hears the instruction instead, and
//! prints the same tree, or exits non-zero when unsure what was said (CONTRACTS.md).

use super::tasks::open_library;
use grove_dialogue::{parse_instruction, NoTasks};
use grove_framework::task::TaskFile;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grove parse`.
#[derive(clap::Args)]
pub struct Args {
    /// The instruction, e.g. "place the pink bar on the green leg while holding the yellow
    /// bar" (several arguments are joined with spaces).
    #[arg(
        required_unless_present = "audio",
        conflicts_with = "audio",
        num_args = 1..,
        value_name = "SENTENCE"
    )]
    sentence: Vec<String>,
    /// Hear the instruction from a WAV file (any sample rate, mono or stereo) instead; needs
    /// a build with `--features speech`.
    #[arg(long, value_name = "FILE.wav")]
    audio: Option<PathBuf>,
    /// Print the task file (YAML) instead of the tree on one line.
    #[arg(long)]
    yaml: bool,
    /// A task library folder whose task names stand for their trees ("sandwich and tea").
    /// Without it, no stored task is consulted.
    #[arg(long, value_name = "DIR")]
    library: Option<PathBuf>,
}

/// Runs `grove parse`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let library = match &args.library {
        Some(dir) => Some(open_library(dir)?.0),
        None => None,
    };
    let text = match &args.audio {
        Some(file) => super::speech::hear_instruction(file, library.as_ref())?,
        None => args.sentence.join(" "),
    };
    let parsed = match &library {
        Some(library) => parse_instruction(&text, library),
        None => parse_instruction(&text, &NoTasks),
    };
    let instruction =
        parsed.map_err(|e| anyhow::anyhow!("cannot understand the instruction: {e}"))?;
    if args.yaml {
        print!("{}", TaskFile::new(None, &instruction.tree).to_yaml());
    } else {
        println!("{}", instruction.tree);
    }
    Ok(ExitCode::SUCCESS)
}
