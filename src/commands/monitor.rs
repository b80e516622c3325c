//! `grove monitor`: serve the live monitor's page for a recorded trace (JSON Lines, as written
//! by `grove run --json` or `--trace`), with a timeline to move through it.

use crate::monitor::{self, Hub};
use anyhow::Context;
use grove_framework::trace::Trace;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

/// Arguments of `grove monitor`.
#[derive(clap::Args)]
pub struct Args {
    /// The recorded run: JSON Lines, one event a line.
    #[arg(long)]
    pub trace: PathBuf,
    /// Where to serve (`127.0.0.1:8080`; port 0 picks a free one).
    #[arg(long, value_name = "ADDR")]
    pub listen: String,
    /// The task (a tree in notation or a task file): shows nodes that never changed state too.
    #[arg(long, value_name = "TREE")]
    pub task: Option<String>,
    /// Stop serving after this many seconds (default: until interrupted).
    #[arg(long, value_name = "S", value_parser = super::run::parse_seconds)]
    pub linger: Option<f64>,
}

/// Reads the trace's lines: every non-empty line must be a JSON object (other kinds of events
/// than grove's own are kept, and shown as they are).
fn read_lines(path: &PathBuf) -> anyhow::Result<Vec<String>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the trace {}", path.display()))?;
    let mut lines = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        match serde_json::from_str::<serde_json::Value>(line) {
            Ok(v) if v.is_object() => lines.push(line.to_string()),
            Ok(_) => anyhow::bail!(
                "{}:{}: a trace line must be a JSON object",
                path.display(),
                i + 1
            ),
            Err(e) => anyhow::bail!("{}:{}: not JSON: {e}", path.display(), i + 1),
        }
    }
    Ok(lines)
}

/// Runs `grove monitor`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let lines = read_lines(&args.trace)?;
    let tree = args.task.as_deref().map(super::read_tree).transpose()?;
    let agents = Trace::from_json_lines(&lines.join("\n")).agents();
    let title = format!("recorded run {}", args.trace.display());
    let hub = Arc::new(Hub::recorded(
        monitor::meta(&title, tree.as_ref(), &agents),
        lines,
    ));
    let server = monitor::start(&args.listen, hub)?;
    monitor::linger(server, args.linger)?;
    Ok(ExitCode::SUCCESS)
}
