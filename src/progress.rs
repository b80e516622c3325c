//! `--progress`: one-line progress bars on standard error (indicatif), for long runs and trials.

use grove_framework::runtime::Listener;
use grove_framework::task::Tree;
use grove_framework::trace::{Event, NodeState};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::HashSet;
use std::sync::{Arc, Mutex};

/// A bar of `len` steps, counted in `unit` (`leaves`, `trials`).
pub fn bar(len: u64, unit: &str) -> ProgressBar {
    let template = format!("{{bar:40.cyan/blue}} {{pos}}/{{len}} {unit} done {{msg}}");
    let style =
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar());
    ProgressBar::new(len).with_style(style)
}

/// A run's progress: how many of the tree's leaves are done (on any agent).
#[derive(Clone)]
pub struct LeafBar {
    bar: ProgressBar,
    leaves: Arc<HashSet<Vec<usize>>>,
    done: Arc<Mutex<HashSet<Vec<usize>>>>,
}

impl LeafBar {
    /// A bar for `tree`'s leaves, none done yet.
    pub fn new(tree: &Tree) -> LeafBar {
        let leaves: HashSet<Vec<usize>> = tree
            .nodes()
            .into_iter()
            .filter(|(_, n)| n.as_leaf().is_some())
            .map(|(p, _)| p.0)
            .collect();
        LeafBar {
            bar: bar(leaves.len() as u64, "leaves"),
            leaves: Arc::new(leaves),
            done: Arc::new(Mutex::new(HashSet::new())),
        }
    }

    /// Counts one event: a leaf's first `done`, on any agent, moves the bar on.
    pub fn record(&self, e: &Event) {
        if e.state() != Some(NodeState::Done) || !self.leaves.contains(&e.path.0) {
            return;
        }
        let first = self
            .done
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(e.path.0.clone());
        if first {
            self.bar.inc(1);
            self.bar.set_message(format!("(t = {:.1} s)", e.t));
        }
    }

    /// The run's listener that moves this bar.
    pub fn listener(&self) -> Listener {
        let me = self.clone();
        Arc::new(move |e: &Event| me.record(e))
    }

    /// Leaves the bar as it ended.
    pub fn finish(&self) {
        self.bar.abandon();
    }

    /// How many leaves are done.
    #[cfg(test)]
    pub fn position(&self) -> u64 {
        self.bar.position()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grove_framework::task::Path;
    use grove_framework::trace::EventKind;

    fn ev(path: Vec<usize>, state: NodeState) -> Event {
        Event {
            t: 1.0,
            agent: "robot1".into(),
            path: Path(path),
            kind: EventKind::State {
                node: "x".into(),
                state,
            },
        }
    }

    #[test]
    fn counts_each_leaf_once_and_goals_not_at_all() {
        let tree = grove_framework::parse("(AND (PLACE a) (THEN (PLACE b) (PLACE c)))").unwrap();
        let bar = LeafBar::new(&tree);
        bar.record(&ev(vec![0], NodeState::Working));
        assert_eq!(bar.position(), 0);
        bar.record(&ev(vec![0], NodeState::Done));
        bar.record(&ev(vec![0], NodeState::Done)); // the peer's copy
        bar.record(&ev(vec![1], NodeState::Done)); // a goal node
        bar.record(&ev(vec![1, 1], NodeState::Done));
        assert_eq!(bar.position(), 2);
        assert_eq!(bar.bar.length(), Some(3));
    }
}
