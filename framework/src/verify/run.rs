//! The run as the checker sees it: the tree's nodes indexed by pre-order id, and the trace read
//! once, in order, into attempts (one agent's `working` up to the state that ends it).
//!
//! Reading rules (one pass, per agent and leaf):
//! - `working` with no attempt open starts one; a repeated `working` while open changes nothing.
//! - `done` with an attempt open ends it as an execution ([`Outcome::Done`]), even after a
//!   failure event (the behaviour recovered).
//! - `done` with no attempt open is "a peer did it"; it must be backed by some execution of that
//!   leaf ending at the same time or earlier, else [`Violation::UnfoundedDone`].
//! - `active` / `inactive` with an attempt open ends it: [`Outcome::Failed`] when a failure
//!   event came during it, [`Outcome::Stopped`] otherwise. Neither is an execution.
//! - `grasp_failed` / `behaviour_failed` must come during an attempt of that agent on that leaf,
//!   else [`Violation::StrayFailure`].
//! - An attempt still open at the end of the trace is [`Outcome::Unfinished`] and lasts to the
//!   end.
//! - A `dead` line ends every attempt its agent has open as [`Outcome::Died`]; the agent is
//!   dead from then on (rule (f) asks nothing more of it). A peer's `done` for a leaf with no
//!   execution to back it is backed by the last died attempt ending no later: the dead agent
//!   carried the leaf out and died before telling (its teammates saw it done in the world), and
//!   that attempt counts as the leaf's execution.
//!
//! Goal nodes' states are only checked for their path and label, and kept for the report.

use super::verdict::{Attempt, Moment, Outcome, Violation};
use crate::task::{GoalKind, Node, Path, Tree};
use crate::trace::{EventKind, NodeState, Trace};
use std::collections::{HashMap, HashSet};

/// One node of the tree, by pre-order id.
pub(crate) struct NodeInfo<'a> {
    pub path: Path,
    pub node: &'a Node,
    /// The leaf's notation, or the goal's head word.
    pub label: String,
    /// The goal's whole notation (accepted as a label too); empty for leaves.
    pub full: String,
    pub children: Vec<usize>,
    /// One past the last id of this node's subtree: the subtree is `id..end`.
    pub end: usize,
}

impl NodeInfo<'_> {
    pub fn is_leaf(&self) -> bool {
        self.node.as_leaf().is_some()
    }

    pub fn kind(&self) -> Option<&GoalKind> {
        self.node.kind()
    }
}

/// One attempt, by ids, with trace positions; `end == None` means "to the end".
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rec {
    pub leaf: usize,
    pub agent: usize,
    pub start: usize,
    pub end: Option<usize>,
    pub outcome: Outcome,
    pub failures: usize,
}

impl Rec {
    /// The end as a sortable position: the end of the trace is after everything.
    pub fn end_key(&self) -> usize {
        self.end.unwrap_or(usize::MAX)
    }

    /// Whether two attempts overlap in time (trace positions; a finish recorded before a start
    /// is before it).
    pub fn overlaps(&self, other: &Rec) -> bool {
        self.start < other.end_key() && other.start < self.end_key()
    }
}

#[derive(Default)]
struct Slot {
    /// The open attempt: its start position and failures so far.
    open: Option<(usize, usize)>,
    last: Option<NodeState>,
}

pub(crate) struct Run<'a> {
    pub trace: &'a Trace,
    pub nodes: Vec<NodeInfo<'a>>,
    pub agents: Vec<String>,
    /// Every attempt, ordered by start.
    pub attempts: Vec<Rec>,
    /// Attempts per node id (leaves only), ordered by start.
    pub by_leaf: Vec<Vec<usize>>,
    /// Last recorded state per (agent, node).
    last_state: HashMap<(usize, usize), NodeState>,
    /// Malformed-trace findings.
    pub problems: Vec<Violation>,
    /// The agents that died (a `dead` line).
    pub dead: HashSet<usize>,
}

impl<'a> Run<'a> {
    /// Reads the trace; `team` names agents known to take part even if they logged nothing
    /// (they come first, in that order).
    pub fn read(tree: &'a Tree, trace: &'a Trace, team: &'a [String]) -> Run<'a> {
        let nodes = index_tree(tree);
        let by_path: HashMap<&[usize], usize> = nodes
            .iter()
            .enumerate()
            .map(|(id, n)| (n.path.0.as_slice(), id))
            .collect();
        let mut agent_ids: HashMap<&str, usize> = HashMap::new();
        let mut agents: Vec<String> = Vec::new();
        for name in team {
            if !agent_ids.contains_key(name.as_str()) {
                agent_ids.insert(name.as_str(), agents.len());
                agents.push(name.clone());
            }
        }
        let mut slots: HashMap<(usize, usize), Slot> = HashMap::new();
        let mut attempts: Vec<Rec> = Vec::new();
        let mut peer_dones: Vec<(usize, usize, usize)> = Vec::new();
        let mut problems = Vec::new();
        // Unknown paths and wrong labels: reported once per path (and label), with a count.
        let mut unknown: HashMap<&[usize], usize> = HashMap::new();
        let mut mislabelled: HashMap<(usize, &str), usize> = HashMap::new();
        let mut latest = f64::NEG_INFINITY;
        let mut dead: HashSet<usize> = HashSet::new();

        for (index, e) in trace.events.iter().enumerate() {
            let at = Moment { t: e.t, index };
            if !e.t.is_finite() || e.t < latest {
                problems.push(Violation::BadTime {
                    at,
                    previous: latest.max(0.0),
                });
            } else {
                latest = e.t;
            }
            let agent = *agent_ids.entry(e.agent.as_str()).or_insert_with(|| {
                agents.push(e.agent.clone());
                agents.len() - 1
            });
            let Some(&id) = by_path.get(e.path.0.as_slice()) else {
                let n = unknown.entry(e.path.0.as_slice()).or_insert(0);
                if *n == 0 {
                    problems.push(Violation::UnknownPath {
                        at,
                        agent: e.agent.clone(),
                        path: e.path.clone(),
                        occurrences: 0,
                    });
                }
                *n += 1;
                continue;
            };
            let info = &nodes[id];
            match &e.kind {
                EventKind::State { node, state } => {
                    if *node != info.label && (info.is_leaf() || *node != info.full) {
                        let n = mislabelled.entry((id, node.as_str())).or_insert(0);
                        if *n == 0 {
                            problems.push(Violation::LabelMismatch {
                                at,
                                agent: e.agent.clone(),
                                path: e.path.clone(),
                                expected: info.label.clone(),
                                found: node.clone(),
                                occurrences: 0,
                            });
                        }
                        *n += 1;
                    }
                    let slot = slots.entry((agent, id)).or_default();
                    slot.last = Some(*state);
                    if !info.is_leaf() {
                        continue;
                    }
                    match (state, slot.open) {
                        (NodeState::Working, None) => slot.open = Some((index, 0)),
                        (NodeState::Working, Some(_)) => {}
                        (NodeState::Done, None) => peer_dones.push((id, agent, index)),
                        (NodeState::Done, Some((start, failures))) => {
                            slot.open = None;
                            attempts.push(Rec {
                                leaf: id,
                                agent,
                                start,
                                end: Some(index),
                                outcome: Outcome::Done,
                                failures,
                            });
                        }
                        (NodeState::Active | NodeState::Inactive, Some((start, failures))) => {
                            slot.open = None;
                            attempts.push(Rec {
                                leaf: id,
                                agent,
                                start,
                                end: Some(index),
                                outcome: if failures > 0 {
                                    Outcome::Failed
                                } else {
                                    Outcome::Stopped
                                },
                                failures,
                            });
                        }
                        (NodeState::Active | NodeState::Inactive, None) => {}
                    }
                }
                EventKind::GraspFailed | EventKind::BehaviourFailed { .. } => {
                    let open = slots.get_mut(&(agent, id)).and_then(|s| s.open.as_mut());
                    match open {
                        Some((_, failures)) if info.is_leaf() => *failures += 1,
                        _ => problems.push(Violation::StrayFailure {
                            at,
                            agent: e.agent.clone(),
                            path: e.path.clone(),
                        }),
                    }
                }
                EventKind::Dead { .. } => {
                    dead.insert(agent);
                    for ((a, leaf), slot) in slots.iter_mut() {
                        if *a != agent {
                            continue;
                        }
                        if let Some((start, failures)) = slot.open.take() {
                            attempts.push(Rec {
                                leaf: *leaf,
                                agent,
                                start,
                                end: Some(index),
                                outcome: Outcome::Died,
                                failures,
                            });
                        }
                    }
                }
                EventKind::Step { .. }
                | EventKind::Claim { .. }
                | EventKind::Restarted
                | EventKind::AgentRestarted
                | EventKind::Joined
                | EventKind::Note { .. } => {}
                EventKind::Issue { .. }
                | EventKind::Resolution { .. }
                | EventKind::Say { .. }
                | EventKind::Hear { .. } => {}
            }
        }

        // Counts of the once-per-path reports.
        for p in &mut problems {
            match p {
                Violation::UnknownPath {
                    path, occurrences, ..
                } => *occurrences = unknown.get(path.0.as_slice()).copied().unwrap_or(1),
                Violation::LabelMismatch {
                    path,
                    found,
                    occurrences,
                    ..
                } => {
                    if let Some(&id) = by_path.get(path.0.as_slice()) {
                        *occurrences = mislabelled.get(&(id, found.as_str())).copied().unwrap_or(1);
                    }
                }
                _ => {}
            }
        }

        let mut last_state = HashMap::with_capacity(slots.len());
        for ((agent, id), slot) in slots {
            if let Some((start, failures)) = slot.open {
                attempts.push(Rec {
                    leaf: id,
                    agent,
                    start,
                    end: None,
                    outcome: Outcome::Unfinished,
                    failures,
                });
            }
            if let Some(s) = slot.last {
                last_state.insert((agent, id), s);
            }
        }
        attempts.sort_by_key(|r| r.start);
        let mut by_leaf = vec![Vec::new(); nodes.len()];
        for (i, r) in attempts.iter().enumerate() {
            by_leaf[r.leaf].push(i);
        }

        let mut run = Run {
            trace,
            nodes,
            agents,
            attempts,
            by_leaf,
            last_state,
            problems,
            dead,
        };
        run.check_peer_dones(&peer_dones);
        run
    }

    /// A `done` from a peer must be backed by an execution ending no later (in time: agents
    /// that log at the same virtual instant may be written in either order).
    fn check_peer_dones(&mut self, peer_dones: &[(usize, usize, usize)]) {
        let mut found = Vec::new();
        for &(leaf, agent, index) in peer_dones {
            let t = self.trace.events[index].t;
            let ends_by = |r: &Rec| r.end.is_some_and(|e| self.trace.events[e].t <= t);
            let backed = self.by_leaf[leaf].iter().any(|&a| {
                let r = &self.attempts[a];
                r.outcome == Outcome::Done && ends_by(r)
            });
            if backed {
                continue;
            }
            // A dead agent's attempt that its teammates found carried out in the world: the
            // last one to end before this `done` (an earlier one's end was heard of then, and
            // the leaf was taken up again after it).
            let died = self.by_leaf[leaf]
                .iter()
                .copied()
                .filter(|&a| {
                    let r = &self.attempts[a];
                    r.outcome == Outcome::Died && ends_by(r)
                })
                .max_by_key(|&a| self.attempts[a].end_key());
            match died {
                Some(a) => self.attempts[a].outcome = Outcome::Done,
                None => found.push(Violation::UnfoundedDone {
                    at: self.moment(index),
                    agent: self.agents[agent].clone(),
                    leaf: self.nodes[leaf].path.clone(),
                    label: self.nodes[leaf].label.clone(),
                }),
            }
        }
        self.problems.extend(found);
    }

    pub fn moment(&self, index: usize) -> Moment {
        Moment {
            t: self.trace.events[index].t,
            index,
        }
    }

    /// The public form of an attempt, for a report.
    pub fn attempt(&self, i: usize) -> Attempt {
        let r = &self.attempts[i];
        Attempt {
            leaf: self.nodes[r.leaf].path.clone(),
            label: self.nodes[r.leaf].label.clone(),
            agent: self.agents[r.agent].clone(),
            start: self.moment(r.start),
            end: r.end.map(|e| self.moment(e)),
            outcome: r.outcome,
            failures: r.failures,
        }
    }

    /// The executions of a leaf (attempt indices), in order.
    pub fn executions(&self, leaf: usize) -> impl Iterator<Item = usize> + '_ {
        self.by_leaf[leaf]
            .iter()
            .copied()
            .filter(|&a| self.attempts[a].outcome == Outcome::Done)
    }

    /// Whether the leaf was carried out.
    pub fn carried_out(&self, leaf: usize) -> bool {
        self.executions(leaf).next().is_some()
    }

    /// An agent's last recorded state of a node.
    pub fn last_state(&self, agent: usize, node: usize) -> Option<NodeState> {
        self.last_state.get(&(agent, node)).copied()
    }

    /// The attempt (index) that starts first in a subtree, and the one that ends last.
    pub fn span(&self, node: usize) -> Option<(usize, usize)> {
        let mut first: Option<usize> = None;
        let mut last: Option<usize> = None;
        for id in node..self.nodes[node].end {
            for &a in &self.by_leaf[id] {
                let r = &self.attempts[a];
                if first.is_none_or(|f| r.start < self.attempts[f].start) {
                    first = Some(a);
                }
                if last.is_none_or(|l| r.end_key() > self.attempts[l].end_key()) {
                    last = Some(a);
                }
            }
        }
        Some((first?, last?))
    }
}

/// The tree's nodes in pre-order (the ids of [`Tree::nodes`]), with children and subtree ends.
fn index_tree(tree: &Tree) -> Vec<NodeInfo<'_>> {
    let listed = tree.nodes();
    let mut nodes: Vec<NodeInfo<'_>> = listed
        .into_iter()
        .map(|(path, node)| NodeInfo {
            label: node.label(),
            full: if node.as_leaf().is_some() {
                String::new()
            } else {
                node.to_string()
            },
            path,
            node,
            children: Vec::new(),
            end: 0,
        })
        .collect();
    // In pre-order a node's subtree is the run of following nodes whose paths extend its own;
    // a stack of open ancestors gives parents and subtree ends in one pass.
    let mut stack: Vec<usize> = Vec::new();
    for id in 0..nodes.len() {
        while let Some(&top) = stack.last() {
            if nodes[id].path.starts_with(&nodes[top].path) {
                break;
            }
            nodes[top].end = id;
            stack.pop();
        }
        if let Some(&parent) = stack.last() {
            nodes[parent].children.push(id);
        }
        stack.push(id);
    }
    let total = nodes.len();
    for id in stack {
        nodes[id].end = total;
    }
    nodes
}
