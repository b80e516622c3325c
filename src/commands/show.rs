//! `grove show TREE`: a tree as indented text, or `--dot` as Graphviz DOT.

use grove_framework::task;
use std::process::ExitCode;

/// Arguments of `grove show`.
#[derive(clap::Args)]
pub struct Args {
    /// The tree in notation, or a task file (YAML/JSON) holding one.
    tree: String,
    /// Print Graphviz DOT instead of indented text.
    #[arg(long)]
    dot: bool,
    /// Print the tree in notation on one line (normalised), nothing else.
    #[arg(long, conflicts_with = "dot")]
    line: bool,
}

/// Runs `grove show`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let tree = super::read_tree(&args.tree)?;
    if args.dot {
        print!("{}", task::to_dot(&tree));
    } else if args.line {
        println!("{tree}");
    } else {
        print!("{}", task::to_text(&tree));
    }
    Ok(ExitCode::SUCCESS)
}
