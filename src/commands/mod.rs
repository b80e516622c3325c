//! One module per subcommand.

pub mod bench;
pub mod demo;
pub mod learn;
pub mod parse;
pub mod run;
pub mod show;
pub mod tasks;
pub mod teach;
pub mod trials;

use anyhow::Context;
use grove_framework::task::{self, TaskFile, Tree};

/// Reads a tree given on the command line: notation when it starts with `(`, otherwise the path
/// of a task file.
pub fn read_tree(arg: &str) -> anyhow::Result<Tree> {
    if arg.trim_start().starts_with('(') {
        task::parse(arg).with_context(|| "in the tree given on the command line".to_string())
    } else {
        let (_, tree) = TaskFile::load(std::path::Path::new(arg))?;
        Ok(tree)
    }
}
