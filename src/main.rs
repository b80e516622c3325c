//! `grove`: the command line program. It uses only the libraries' public API.
//!
//! Every subcommand lives in its own module under `commands/`, with its arguments and its
//! `run` function.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Teams of robots and people carrying out one joint hierarchical task.
#[derive(Parser)]
#[command(name = "grove", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a tree as indented text, or as Graphviz DOT.
    Show(commands::show::Args),
    /// Turn one English instruction into a task tree.
    Parse(commands::parse::Args),
    /// Teach tasks by a dialogue (interactive, or from a script of the human's lines).
    Teach(commands::teach::Args),
    /// List the tasks stored in the task library.
    Tasks(commands::tasks::Args),
    /// Learn a task tree from good and bad demonstrations.
    Learn(commands::learn::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Show(args) => commands::show::run(args),
        Command::Parse(args) => commands::parse::run(args),
        Command::Teach(args) => commands::teach::run(args),
        Command::Tasks(args) => commands::tasks::run(args),
        Command::Learn(args) => commands::learn::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("grove: {e:#}");
            ExitCode::FAILURE
        }
    }
}
