//! `--progress`: one-line progress bars on standard error (indicatif), for long runs and trials.

use grove_framework::runtime::Listener;
use grove_framework::task::{GoalKind, Node, Tree};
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

/// A run's progress: how many of the tree's leaves are done (on any agent), of all the leaves
/// the task needs (an OR counts its committed branch, or its smallest before it commits).
#[derive(Clone)]
pub struct LeafBar {
    bar: ProgressBar,
    tree: Arc<Tree>,
    leaves: Arc<HashSet<Vec<usize>>>,
    done: Arc<Mutex<HashSet<Vec<usize>>>>,
}

/// The leaves under `node` (at `path`) that the task needs done, given the leaves `done` so far.
fn needed(node: &Node, path: &mut Vec<usize>, done: &HashSet<Vec<usize>>) -> (u64, bool) {
    if node.as_leaf().is_some() {
        return (1, done.contains(path.as_slice()));
    }
    let mut parts = Vec::new();
    for (i, child) in node.children().iter().enumerate() {
        path.push(i);
        parts.push(needed(child, path, done));
        path.pop();
    }
    let any_done = parts.iter().any(|p| p.1);
    let n = if node.kind() == Some(&GoalKind::Or) {
        match parts.iter().find(|p| p.1) {
            Some(committed) => committed.0,
            None => parts.iter().map(|p| p.0).min().unwrap_or(0),
        }
    } else {
        parts.iter().map(|p| p.0).sum()
    };
    (n, any_done)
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
        let total = needed(&tree.root, &mut Vec::new(), &HashSet::new()).0;
        LeafBar {
            bar: bar(total, "leaves"),
            tree: Arc::new(tree.clone()),
            leaves: Arc::new(leaves),
            done: Arc::new(Mutex::new(HashSet::new())),
        }
    }

    /// Counts one event: a leaf's first `done`, on any agent, moves the bar on.
    pub fn record(&self, e: &Event) {
        if e.state() != Some(NodeState::Done) || !self.leaves.contains(&e.path.0) {
            return;
        }
        let mut done = self.done.lock().unwrap_or_else(|p| p.into_inner());
        if done.insert(e.path.0.clone()) {
            self.bar
                .set_length(needed(&self.tree.root, &mut Vec::new(), &done).0);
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
        let tree = grove_framework::parse(
            "(AND (PLACE a) (THEN (PLACE b) (PLACE c)) (OR (PLACE d) (THEN (PLACE e) (PLACE f))))",
        )
        .unwrap();
        let bar = LeafBar::new(&tree);
        bar.record(&ev(vec![0], NodeState::Working));
        assert_eq!(bar.position(), 0);
        bar.record(&ev(vec![0], NodeState::Done));
        bar.record(&ev(vec![0], NodeState::Done)); // the peer's copy
        bar.record(&ev(vec![1], NodeState::Done)); // a goal node
        bar.record(&ev(vec![1, 1], NodeState::Done));
        assert_eq!(bar.position(), 2);
        assert_eq!(
            bar.bar.length(),
            Some(4),
            "the OR's smallest branch, before it commits"
        );
        bar.record(&ev(vec![2, 1, 0], NodeState::Done));
        assert_eq!(bar.bar.length(), Some(5), "the OR's committed branch");
        bar.record(&ev(vec![2, 1, 1], NodeState::Done));
        bar.record(&ev(vec![0, 0], NodeState::Done)); // no such leaf
        assert_eq!(bar.position(), 4);
    }
}
