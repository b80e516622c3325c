//! `grove`: the command line program. It uses only the libraries' public API.
//!
//! Every subcommand lives in its own module under `commands/`, with its arguments and its
//! `run` function.

mod commands;
mod monitor;
mod processes;
mod progress;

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
// `grove run` has many flags; the command is parsed once per process.
#[allow(clippy::large_enum_variant)]
enum Command {
    /// Carry a task out with a team of simulated robots.
    Run(Box<commands::run::Args>),
    /// Run a scenario with the distance-only and the distance-and-grasp metric (section 7.2).
    CompareMetrics(commands::compare_metrics::Args),
    /// Run the tea-time task with two robots and draw its timing diagram.
    Demo(commands::demo::Args),
    /// Measure the runtime on large trees and teams.
    Bench(commands::bench::Args),
    /// Print a tree as indented text, or as Graphviz DOT.
    Show(commands::show::Args),
    /// Turn one English instruction into a task tree.
    Parse(commands::parse::Args),
    /// Hear a spoken yes or no from a WAV file (feature `speech`).
    Answer(commands::answer::Args),
    /// Teach tasks by a dialogue (interactive, or from a script of the human's lines).
    Teach(commands::teach::Args),
    /// List the tasks stored in the task library.
    Tasks(commands::tasks::Args),
    /// Learn a task tree from good and bad demonstrations.
    Learn(commands::learn::Args),
    /// Run a task many times in random worlds and count the order objects were grabbed in.
    Trials(commands::trials::Args),
    /// Random trees, teams and faults on purpose, each run judged by the independent checker.
    Chaos(commands::chaos::Args),
    /// Infer which object a person's hand is going for, from a recorded track.
    Intent(commands::intent::Args),
    /// Serve the live monitor's page for a recorded trace, with a timeline to move through it.
    Monitor(commands::monitor::Args),
    /// Run one agent of a team spread over processes or machines (README, "A team on two
    /// machines").
    Agent(commands::agent::Args),
    /// Run the simulated world of a team spread over processes (and its zenoh router).
    World(processes::world::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Logs go to standard error, so `--json` output stays clean. RUST_LOG=grove=debug shows
    // every node event as a structured tracing event.
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .init();
    let result = match cli.command {
        Command::Run(args) => commands::run::run(*args),
        Command::CompareMetrics(args) => commands::compare_metrics::run(args),
        Command::Demo(args) => commands::demo::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Show(args) => commands::show::run(args),
        Command::Parse(args) => commands::parse::run(args),
        Command::Answer(args) => commands::answer::run(args),
        Command::Teach(args) => commands::teach::run(args),
        Command::Tasks(args) => commands::tasks::run(args),
        Command::Learn(args) => commands::learn::run(args),
        Command::Trials(args) => commands::trials::run(args),
        Command::Chaos(args) => commands::chaos::run(args),
        Command::Intent(args) => commands::intent::run(args),
        Command::Monitor(args) => commands::monitor::run(args),
        Command::Agent(args) => commands::agent::run(args),
        Command::World(args) => processes::world::run(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("grove: {e:#}");
            ExitCode::FAILURE
        }
    }
}
