//! The tasks an instruction may name: "sandwich and tea" (table 4.2).

use grove_framework::task::Tree;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// A lookup of the tasks already learned, by name. Names are lower-case words joined by `_`
/// (`tea_time`); the instruction "tea time" (or "tea-time") names `tea_time`.
pub trait KnownTasks {
    /// The tree of the task called `name`, if there is one.
    fn task(&self, name: &str) -> Option<&Tree>;
    /// Every known name, sorted, for messages.
    fn names(&self) -> Vec<String>;
    /// Whether no task is known (lets the parser skip looking names up).
    fn is_empty(&self) -> bool {
        self.names().is_empty()
    }
    /// Whether the user taught `word` (lower case) as a verb, beyond the verb lexicon.
    fn knows_verb(&self, _word: &str) -> bool {
        false
    }
}

/// No tasks at all: for parsing an instruction on its own.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTasks;

impl KnownTasks for NoTasks {
    fn task(&self, _name: &str) -> Option<&Tree> {
        None
    }
    fn names(&self) -> Vec<String> {
        Vec::new()
    }
    fn is_empty(&self) -> bool {
        true
    }
}

impl KnownTasks for BTreeMap<String, Tree> {
    fn task(&self, name: &str) -> Option<&Tree> {
        self.get(name)
    }
    fn names(&self) -> Vec<String> {
        self.keys().cloned().collect()
    }
    fn is_empty(&self) -> bool {
        BTreeMap::is_empty(self)
    }
}

impl KnownTasks for HashMap<String, Tree> {
    fn task(&self, name: &str) -> Option<&Tree> {
        self.get(name)
    }
    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.keys().cloned().collect();
        names.sort();
        names
    }
    fn is_empty(&self) -> bool {
        HashMap::is_empty(self)
    }
}

/// Verbs the user taught and no tasks: for parsing an instruction on its own with them
/// (`TaughtVerbs(["frobnicate".into()].into())`).
#[derive(Clone, Debug, Default)]
pub struct TaughtVerbs(pub BTreeSet<String>);

impl KnownTasks for TaughtVerbs {
    fn task(&self, _name: &str) -> Option<&Tree> {
        None
    }
    fn names(&self) -> Vec<String> {
        Vec::new()
    }
    fn is_empty(&self) -> bool {
        true
    }
    fn knows_verb(&self, word: &str) -> bool {
        self.0.contains(word)
    }
}
