//! Random trees with valid schedules made by a tiny reference scheduler written here: the
//! checker must accept every one, and must catch each deliberate fault put into one.

use super::*;
use crate::task::{Node, Path};
use crate::trace::{Event, EventKind, NodeState};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Gen {
    rng: ChaCha8Rng,
    objects: usize,
}

impl Gen {
    fn leaf(&mut self, verb: &str) -> Node {
        self.objects += 1;
        Node::leaf(verb, &format!("o{}", self.objects))
    }

    /// A random subtree; `depth` bounds nesting.
    fn node(&mut self, depth: usize) -> Node {
        if depth == 0 || self.rng.random_bool(0.3) {
            return self.leaf("PLACE");
        }
        let n = self.rng.random_range(2..=3);
        match self.rng.random_range(0..4) {
            0 => Node::then((0..n).map(|_| self.node(depth - 1)).collect()),
            1 => Node::and((0..n).map(|_| self.node(depth - 1)).collect()),
            2 => Node::or((0..n).map(|_| self.node(depth - 1)).collect()),
            _ => {
                let hold = self.leaf("HOLD");
                let action = self.node(depth - 1);
                let children = if self.rng.random_bool(0.5) {
                    vec![hold, action]
                } else {
                    vec![action, hold]
                };
                Node::goal(crate::task::GoalKind::While, children)
            }
        }
    }
}

/// How deeply WHILEs nest: a schedule needs one agent more than that.
fn while_depth(node: &Node) -> usize {
    let below = node.children().iter().map(while_depth).max().unwrap_or(0);
    below + usize::from(node.kind() == Some(&crate::task::GoalKind::While))
}

/// A valid schedule: agents never go back in time, THEN children start when the previous ends,
/// a WHILE's holder is kept out of its action.
struct Schedule {
    rng: ChaCha8Rng,
    agents: Vec<String>,
    free_at: Vec<f64>,
    events: Vec<(f64, usize, Event)>,
}

impl Schedule {
    fn push(&mut self, t: f64, agent: usize, path: &Path, label: &str, state: NodeState) {
        let seq = self.events.len();
        self.events.push((
            t,
            seq,
            Event {
                t,
                agent: self.agents[agent].clone(),
                path: path.clone(),
                kind: EventKind::State {
                    node: label.to_string(),
                    state,
                },
            },
        ));
    }

    /// Runs `node` from `start` with the agents in `allowed`; returns when it is done.
    fn run(&mut self, node: &Node, path: &Path, start: f64, allowed: &[usize]) -> f64 {
        match node {
            Node::Leaf(leaf) => {
                let label = leaf.to_string();
                let pick = self.rng.random_range(0..allowed.len());
                let a = allowed[pick];
                let mut s = start.max(self.free_at[a]);
                // Sometimes a failed attempt first, by the same agent.
                if self.rng.random_bool(0.15) {
                    let f = s + self.rng.random_range(0.0..2.0);
                    self.push(s, a, path, &label, NodeState::Working);
                    let seq = self.events.len();
                    self.events.push((
                        f,
                        seq,
                        Event {
                            t: f,
                            agent: self.agents[a].clone(),
                            path: path.clone(),
                            kind: EventKind::GraspFailed,
                        },
                    ));
                    self.push(f, a, path, &label, NodeState::Active);
                    s = f;
                }
                // Whole-second durations now and then, so that ties happen.
                let d = if self.rng.random_bool(0.3) {
                    self.rng.random_range(0..3) as f64
                } else {
                    self.rng.random_range(0.1..5.0)
                };
                let e = s + d;
                self.push(s, a, path, &label, NodeState::Working);
                self.push(e, a, path, &label, NodeState::Done);
                for b in 0..self.agents.len() {
                    if b != a {
                        self.push(e, b, path, &label, NodeState::Done);
                    }
                }
                self.free_at[a] = e;
                e
            }
            Node::Goal(goal) => match goal.kind {
                crate::task::GoalKind::Then => {
                    let mut t = start;
                    for (i, c) in goal.children.iter().enumerate() {
                        t = self.run(c, &path.child(i), t, allowed);
                    }
                    t
                }
                crate::task::GoalKind::Or => {
                    let i = self.rng.random_range(0..goal.children.len());
                    self.run(&goal.children[i], &path.child(i), start, allowed)
                }
                crate::task::GoalKind::While => {
                    let h = usize::from(!goal.children[0].as_leaf().is_some_and(|l| l.is_hold()));
                    let label = goal.children[h].label();
                    let hold_path = path.child(h);
                    let pick = self.rng.random_range(0..allowed.len());
                    let holder = allowed[pick];
                    let hs = start.max(self.free_at[holder]);
                    self.push(hs, holder, &hold_path, &label, NodeState::Working);
                    let others: Vec<usize> =
                        allowed.iter().copied().filter(|&a| a != holder).collect();
                    let ae = self.run(&goal.children[1 - h], &path.child(1 - h), hs, &others);
                    self.push(ae, holder, &hold_path, &label, NodeState::Done);
                    for b in 0..self.agents.len() {
                        if b != holder {
                            self.push(ae, b, &hold_path, &label, NodeState::Done);
                        }
                    }
                    self.free_at[holder] = ae;
                    ae
                }
                _ => {
                    let mut end = start;
                    for (i, c) in goal.children.iter().enumerate() {
                        end = end.max(self.run(c, &path.child(i), start, allowed));
                    }
                    end
                }
            },
        }
    }

    fn trace(mut self) -> Trace {
        self.events
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Trace {
            events: self.events.into_iter().map(|(_, _, e)| e).collect(),
        }
    }
}

fn random_run(seed: u64) -> (Tree, Trace) {
    let mut g = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        objects: 0,
    };
    let tree = Tree::new(g.node(4));
    let n = while_depth(&tree.root) + 1 + g.rng.random_range(0..4);
    let agents: Vec<String> = (1..=n).map(|i| format!("r{i}")).collect();
    let mut s = Schedule {
        rng: ChaCha8Rng::seed_from_u64(seed ^ 0x5eed),
        free_at: vec![0.0; n],
        agents,
        events: Vec::new(),
    };
    let all: Vec<usize> = (0..n).collect();
    s.run(&tree.root, &Path::root(), 0.0, &all);
    (tree, s.trace())
}

#[test]
fn valid_random_runs_pass() {
    for seed in 0..400 {
        let (tree, trace) = random_run(seed);
        let v = check(&tree, &trace);
        assert!(
            v.is_ok(),
            "seed {seed}, tree {tree}\n{v}\n{}",
            trace.to_json_lines()
        );
        assert!(v.summary.complete);
    }
}

#[test]
fn a_random_run_cut_short_passes_the_partial_check_only() {
    let mut cut_and_incomplete = 0;
    for seed in 0..200 {
        let (tree, mut trace) = random_run(seed);
        let agents = trace.agents().len();
        let keep = trace.events.len() / 2;
        trace.events.truncate(keep);
        let v = check_partial(&tree, &trace);
        assert!(v.is_ok(), "seed {seed}, tree {tree}\n{v}");
        let team = Options {
            team: (1..=agents).map(|i| format!("r{i}")).collect(),
            ..Options::default()
        };
        if !check_with(&tree, &trace, &team).is_ok() {
            cut_and_incomplete += 1;
        }
    }
    assert_eq!(cut_and_incomplete, 200);
}

#[test]
fn a_leaf_done_again_in_a_random_run_is_caught() {
    for seed in 0..200 {
        let (tree, mut trace) = random_run(seed);
        // Someone carries out the first leaf that was carried out once more, at the end.
        let Some(first) = trace
            .events
            .iter()
            .find(|e| e.state() == Some(NodeState::Working))
            .cloned()
        else {
            continue;
        };
        let t = trace.makespan() + 1.0;
        for (state, dt) in [(NodeState::Working, 0.0), (NodeState::Done, 1.0)] {
            let mut e = first.clone();
            e.t = t + dt;
            if let EventKind::State { state: s, .. } = &mut e.kind {
                *s = state;
            }
            trace.events.push(e);
        }
        let v = check(&tree, &trace);
        assert!(v.breaks(Rule::Once), "seed {seed}, tree {tree}\n{v}");
    }
}

#[test]
fn a_leaf_left_out_of_a_random_run_is_caught() {
    for seed in 0..200 {
        let (tree, mut trace) = random_run(seed);
        let Some(victim) = trace
            .events
            .iter()
            .find(|e| e.state() == Some(NodeState::Done))
            .map(|e| e.path.clone())
        else {
            continue;
        };
        trace.events.retain(|e| e.path != victim);
        let v = check(&tree, &trace);
        assert!(v.breaks(Rule::Completion), "seed {seed}, tree {tree}\n{v}");
        // The leaf is named, or the OR whose branch it was alone.
        let named = |m: &Missing| match m {
            Missing::Leaf { path, .. } => *path == victim,
            Missing::NoBranch { path } => victim.starts_with(path),
            Missing::TooManyBranches { .. } => false,
        };
        assert!(
            v.violations
                .iter()
                .any(|x| matches!(x, Violation::Incomplete { missing, .. }
                if missing.iter().any(named))),
            "seed {seed}: {victim} not named\n{v}"
        );
    }
}
