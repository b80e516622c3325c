//! Carrying out what was taught: the [`TaskRunner`] seam between the dialogue and the robots.
//!
//! The dialogue decides *when* a task is carried out (each basic step at once, a high-level
//! task after it is stored); a runner decides *how*. The runtime provides the real one (the
//! simulator or the robots); [`RecordingRunner`] is for tests and [`PrintingRunner`] stands in
//! on the command line until then.

use grove_framework::task::Tree;
use std::future::Future;
use std::sync::{Arc, Mutex};

/// Something that carries out a task tree: a team of robots, a simulator, a test double.
///
/// Implement it with a plain `async fn`:
///
/// ```
/// use grove_dialogue::TaskRunner;
/// use grove_framework::Tree;
/// struct Team;
/// impl TaskRunner for Team {
///     async fn run(&self, tree: &Tree) -> Result<String, String> {
///         Ok(format!("the team did {} leaves", tree.leaves().len()))
///     }
/// }
/// ```
pub trait TaskRunner: Send + Sync + 'static {
    /// Carries out `tree` to the end. Returns a one-line summary of what was done, or a
    /// one-line reason why it could not be done.
    fn run(&self, tree: &Tree) -> impl Future<Output = Result<String, String>> + Send;
}

/// A runner that carries nothing out but records every tree it was asked to run, for tests.
/// Clones share one record.
#[derive(Clone, Debug, Default)]
pub struct RecordingRunner {
    runs: Arc<Mutex<Vec<Tree>>>,
    failure: Option<String>,
}

impl RecordingRunner {
    /// A runner that records and reports success.
    pub fn new() -> RecordingRunner {
        RecordingRunner::default()
    }

    /// A runner that records and reports `reason` as a failure every time.
    pub fn failing(reason: impl Into<String>) -> RecordingRunner {
        RecordingRunner {
            runs: Arc::default(),
            failure: Some(reason.into()),
        }
    }

    /// The trees asked for so far, in order.
    pub fn runs(&self) -> Vec<Tree> {
        self.runs
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .clone()
    }
}

impl TaskRunner for RecordingRunner {
    async fn run(&self, tree: &Tree) -> Result<String, String> {
        self.runs
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .push(tree.clone());
        match &self.failure {
            Some(reason) => Err(reason.clone()),
            None => Ok(format!("recorded {tree}")),
        }
    }
}

/// A stand-in runner that prints `(running TREE)` on standard output and reports success:
/// what `grove teach` uses until the simulator's runner plugs in.
#[derive(Clone, Copy, Debug, Default)]
pub struct PrintingRunner;

impl TaskRunner for PrintingRunner {
    async fn run(&self, tree: &Tree) -> Result<String, String> {
        println!("(running {tree})");
        Ok(format!("printed {tree}"))
    }
}
