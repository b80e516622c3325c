//! One module per subcommand.

pub mod agent;
pub mod answer;
pub mod bench;
pub mod chaos;
pub mod compare_metrics;
pub mod demo;
pub mod intent;
pub mod learn;
pub mod monitor;
pub mod parse;
pub mod run;
pub mod run_human;
pub mod show;
pub mod speech;
pub mod speech_teach;
pub mod tasks;
pub mod teach;
pub mod trials;

use anyhow::Context;
use grove_framework::task::{self, TaskFile, Tree};

/// Reads a tree given on the command line: a task file when such a file exists, otherwise the
/// tree in notation (`(THEN ...)`, or a lone learned leaf such as `5`).
pub fn read_tree(arg: &str) -> anyhow::Result<Tree> {
    let path = std::path::Path::new(arg);
    let looks_like_a_file = arg.contains(['.', '/', '\\']);
    if !arg.trim_start().starts_with('(') && (path.is_file() || looks_like_a_file) {
        let (_, tree) = TaskFile::load(path)?;
        return Ok(tree);
    }
    task::parse(arg).with_context(|| {
        if arg.trim_start().starts_with('(') {
            "in the tree given on the command line".to_string()
        } else {
            format!(
                "{} is no task file, and as a tree in notation",
                task::limits::quote(arg)
            )
        }
    })
}
