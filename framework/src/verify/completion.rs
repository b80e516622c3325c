//! (f) Completion, computed from the tree alone (goal nodes' recorded states are not used):
//!
//! - a leaf is complete when it was carried out (some `working` → `done` on one agent);
//! - THEN and AND are complete when all their children are; so is a custom goal kind (the
//!   checker knows no other rule for it);
//! - OR is complete when exactly one child is;
//! - WHILE is complete when both children are.
//!
//! At the end of the trace, moreover:
//! - every living agent's last state of every carried-out leaf is `done` (everyone learned
//!   it); a dead agent is asked nothing;
//! - no agent is still at work on a leaf.

use super::run::Run;
use super::verdict::{Missing, Outcome, Violation};
use crate::task::GoalKind;
use crate::trace::NodeState;

/// Whether each node is complete, by id (children have larger ids than their parent).
pub(super) fn completeness(run: &Run<'_>) -> Vec<bool> {
    let mut complete = vec![false; run.nodes.len()];
    for id in (0..run.nodes.len()).rev() {
        let info = &run.nodes[id];
        let done = |c: &usize| complete[*c];
        complete[id] = match info.kind() {
            None => run.carried_out(id),
            Some(GoalKind::Or) => info.children.iter().filter(|c| done(c)).count() == 1,
            Some(_) => info.children.iter().all(done),
        };
    }
    complete
}

/// Checks completion and that everyone learned; `complete` is from [`completeness`].
pub(super) fn check(run: &Run<'_>, complete: &[bool], out: &mut Vec<Violation>) {
    if complete.first() == Some(&false) {
        let mut missing = Vec::new();
        lacking(run, complete, 0, &mut missing);
        out.push(Violation::Incomplete {
            missing,
            root_states: (0..run.agents.len())
                .map(|a| (run.agents[a].clone(), run.last_state(a, 0)))
                .collect(),
        });
    }
    for (id, info) in run.nodes.iter().enumerate() {
        if !info.is_leaf() || !run.carried_out(id) {
            continue;
        }
        let agents: Vec<_> = (0..run.agents.len())
            .filter(|a| !run.dead.contains(a))
            .map(|a| (a, run.last_state(a, id)))
            .filter(|(_, s)| *s != Some(NodeState::Done))
            .map(|(a, s)| (run.agents[a].clone(), s))
            .collect();
        if !agents.is_empty() {
            out.push(Violation::NotLearned {
                leaf: info.path.clone(),
                label: info.label.clone(),
                agents,
            });
        }
    }
    for (i, r) in run.attempts.iter().enumerate() {
        if r.outcome == Outcome::Unfinished {
            out.push(Violation::StillWorking {
                attempt: run.attempt(i),
            });
        }
    }
}

/// What an incomplete node lacks, top down: the leaves not carried out, and ORs with no
/// started branch (a started but incomplete branch is followed into).
fn lacking(run: &Run<'_>, complete: &[bool], id: usize, out: &mut Vec<Missing>) {
    if complete[id] {
        return;
    }
    let info = &run.nodes[id];
    match info.kind() {
        None => out.push(Missing::Leaf {
            path: info.path.clone(),
            label: info.label.clone(),
        }),
        Some(GoalKind::Or) => {
            let done = info.children.iter().filter(|&&c| complete[c]).count();
            if done > 1 {
                out.push(Missing::TooManyBranches {
                    path: info.path.clone(),
                    complete: done,
                });
                return;
            }
            let started: Vec<usize> = info
                .children
                .iter()
                .copied()
                .filter(|&c| run.span(c).is_some())
                .collect();
            if started.is_empty() {
                out.push(Missing::NoBranch {
                    path: info.path.clone(),
                });
            }
            for c in started {
                lacking(run, complete, c, out);
            }
        }
        Some(_) => {
            for &c in &info.children {
                lacking(run, complete, c, out);
            }
        }
    }
}
