//! `grove tasks [--library DIR]`: the tasks stored in the task library, one per line as
//! `name: tree`.
//!
//! The library folder is `--library DIR`, else `$GROVE_LIBRARY`, else `./grove-tasks`.

use anyhow::Context;
use grove_dialogue::{default_dir, Library};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `grove tasks`.
#[derive(clap::Args)]
pub struct Args {
    /// The task library folder [default: $GROVE_LIBRARY, else ./grove-tasks].
    #[arg(long, value_name = "DIR")]
    library: Option<PathBuf>,
}

/// Runs `grove tasks`. Exits non-zero when a file in the library could not be loaded (after
/// listing the others).
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let dir = args.library.unwrap_or_else(default_dir);
    let (library, problems) = open_library(&dir)?;
    if library.is_empty() {
        eprintln!("grove: no tasks stored in {}", dir.display());
    }
    for (name, tree) in library.iter() {
        println!("{name}: {tree}");
    }
    Ok(if problems == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// Opens the task library in `dir`, telling on standard error about each file that could not
/// be loaded; returns the library and how many files could not.
pub(crate) fn open_library(dir: &Path) -> anyhow::Result<(Library, usize)> {
    let (library, problems) = Library::open(dir)
        .with_context(|| format!("cannot open the task library {}", dir.display()))?;
    for problem in &problems {
        eprintln!("grove: warning: skipped a task file: {problem}");
    }
    Ok((library, problems.len()))
}
