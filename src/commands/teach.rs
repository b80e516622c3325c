//! `grove teach [--library DIR] [--script FILE]`: the teaching dialogue of tables 4.1 and 4.2.
//!
//! Interactive on a terminal (the human types, the robot answers `R: …`), or from a script of
//! the human's lines (`--script FILE`, or lines piped on standard input), printed as a
//! transcript (`H: …` / `R: …`). In a script, empty lines and lines starting with `#` are
//! skipped. Stored tasks go to the library folder: `--library DIR`, else `$GROVE_LIBRARY`,
//! else `./grove-tasks`.
//!
//! `--speech` (feature `speech`) speaks the robot's lines and hears the human's: see
//! [`super::speech_teach`].

use super::tasks::open_library;
use anyhow::Context;
use grove_dialogue::{default_dir, Conversation, DialogueHandle, TaskRunner};
use std::io::{BufRead, BufReader, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grove teach`.
#[derive(clap::Args)]
pub struct Args {
    /// The task library folder [default: $GROVE_LIBRARY, else ./grove-tasks].
    #[arg(long, value_name = "DIR")]
    library: Option<PathBuf>,
    /// Read the human's lines from FILE, one per line, instead of the terminal.
    #[arg(long, value_name = "FILE")]
    script: Option<PathBuf>,
    /// Talk instead of typing: the robot speaks (espeak-ng) and listens (PocketSphinx); needs
    /// a build with `--features speech`.
    #[arg(long, conflicts_with = "script")]
    speech: bool,
    /// The flags of `--speech`.
    #[command(flatten)]
    speech_args: super::speech::SpeechArgs,
}

/// The runner that carries out what is taught: each basic step at once, a high-level task after
/// it is stored.
///
/// Taught steps run at once with two simulated robots, in virtual time; what they did is said
/// on the terminal.
pub(crate) fn task_runner() -> impl TaskRunner {
    let robots = grove_agents::robots_from_arg("2").unwrap_or_default();
    grove_agents::SimRunner::new(robots, 1, grove_agents::Metric::Grasp).narrated()
}

/// Prints a line; a closed standard output (`grove teach | head`) is not an error worth a panic.
fn say(line: &str) {
    let _ = writeln!(std::io::stdout(), "{line}");
}

/// Runs `grove teach`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let dir = args.library.unwrap_or_else(default_dir);
    if args.speech {
        super::speech_teach::run(&dir, &args.speech_args)?;
        return Ok(ExitCode::SUCCESS);
    }
    if args.speech_args.any() {
        anyhow::bail!("--audio, --voice and --speak-to are for `grove teach --speech`");
    }
    let (library, _) = open_library(&dir)?;
    let (lines, interactive): (Box<dyn BufRead>, bool) = match &args.script {
        Some(file) => {
            let f = std::fs::File::open(file)
                .with_context(|| format!("cannot read the script {}", file.display()))?;
            (Box::new(BufReader::new(f)), false)
        }
        None => {
            let stdin = std::io::stdin();
            let interactive = stdin.is_terminal();
            (Box::new(stdin.lock()), interactive)
        }
    };
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("cannot start the async runtime")?;
    runtime.block_on(converse(library, lines, interactive))?;
    Ok(ExitCode::SUCCESS)
}

async fn converse(
    library: grove_dialogue::Library,
    lines: Box<dyn BufRead>,
    interactive: bool,
) -> anyhow::Result<()> {
    let conversation = Conversation::new(library, task_runner())
        .with_voice(|line: &str| say(&format!("R: {line}")));
    let dialogue = DialogueHandle::spawn(conversation).await?;
    let prompt = || {
        if interactive {
            print!("H: ");
            let _ = std::io::stdout().flush();
        }
    };
    if interactive {
        println!(
            "R: Hello. Say \"make recipe\" to teach me a task, or tell me what to do. \
             (Ctrl-D ends.)"
        );
    }
    prompt();
    for line in lines.lines() {
        let line = line.context("cannot read the human's lines")?;
        let trimmed = line.trim();
        if !interactive {
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            say(&format!("H: {trimmed}"));
        }
        dialogue.hear(trimmed).await?;
        prompt();
    }
    if interactive {
        say("");
    }
    if let Some(name) = dialogue.recipe().await? {
        eprintln!(
            "grove: warning: the recipe for {} was not stored (say \"store recipe\")",
            name.replace('_', " ")
        );
    }
    dialogue.stop().await?;
    Ok(())
}
