//! (e) WHILE: one agent holds the HOLD object from before the action subtree starts until it
//! is done, and does nothing else meanwhile.
//!
//! - A WHILE has two children, a HOLD leaf and the action subtree, in either order; when both
//!   are HOLD leaves the first is the hold. Any other shape is [`Violation::BadWhile`].
//! - The hold that counts is the last hold attempt to start before the first attempt at any
//!   action leaf. None: [`Violation::HoldMissing`].
//! - It must end after the last action attempt ends (an attempt still going at the end of the
//!   trace ends "at the end"). Else: [`Violation::HoldReleased`]. A holder may die holding
//!   (a `dead` line): then every action attempt must start while some hold attempt is open,
//!   and end before that hold ends unless that hold, too, ended by its agent's death. An
//!   attempt that starts at the very instant of the holder's death counts as under way when it
//!   died: its agent decided before it could hear (news takes no virtual time to arrive, but
//!   comes after).
//! - The holder (that hold's agent) makes no attempt at any action leaf, at any time; nor does
//!   any agent during one of its own hold attempts. Else: [`Violation::HolderActs`].
//! - The holder's other attempts never overlap its hold: checked by the one-at-a-time sweep of
//!   rule (b) and reported as [`Violation::HolderBusy`].
//! - A HOLD leaf that is not a child of a WHILE is an ordinary leaf.

use super::run::Run;
use super::verdict::{Outcome, Violation};
use crate::task::{GoalKind, Leaf};
use std::collections::{HashMap, HashSet};

/// One well-formed WHILE: node ids of the goal, its hold leaf and its action child.
#[derive(Clone, Copy, Debug)]
pub(super) struct While {
    pub goal: usize,
    pub hold: usize,
    pub action: usize,
    /// One past the last id of the action subtree.
    pub action_end: usize,
}

/// The tree's well-formed WHILE nodes, found by their hold leaves.
pub(super) struct Whiles {
    list: Vec<While>,
    by_hold: HashMap<usize, usize>,
}

impl Whiles {
    /// Finds the WHILE nodes; those of the wrong shape are reported and left out.
    pub fn find(run: &Run<'_>, out: &mut Vec<Violation>) -> Whiles {
        let mut list = Vec::new();
        for (id, info) in run.nodes.iter().enumerate() {
            if info.kind() != Some(&GoalKind::While) {
                continue;
            }
            let is_hold = |c: usize| run.nodes[c].node.as_leaf().is_some_and(Leaf::is_hold);
            let problem = match info.children.as_slice() {
                &[a, b] if is_hold(a) => {
                    list.push(While {
                        goal: id,
                        hold: a,
                        action: b,
                        action_end: run.nodes[b].end,
                    });
                    continue;
                }
                &[a, b] if is_hold(b) => {
                    list.push(While {
                        goal: id,
                        hold: b,
                        action: a,
                        action_end: run.nodes[a].end,
                    });
                    continue;
                }
                &[_, _] => "neither child is a (HOLD object) leaf".to_string(),
                other => format!("it has {} children, not two", other.len()),
            };
            out.push(Violation::BadWhile {
                path: info.path.clone(),
                problem,
            });
        }
        let by_hold = list.iter().enumerate().map(|(i, w)| (w.hold, i)).collect();
        Whiles { list, by_hold }
    }

    /// The WHILE whose hold this leaf is.
    pub fn of_hold(&self, leaf: usize) -> Option<&While> {
        self.by_hold.get(&leaf).map(|&i| &self.list[i])
    }

    /// Whether a node lies in this WHILE's action subtree.
    pub fn in_action(&self, w: &While, node: usize) -> bool {
        (w.action..w.action_end).contains(&node)
    }

    /// Checks every WHILE.
    pub fn check(&self, run: &Run<'_>, out: &mut Vec<Violation>) {
        for w in &self.list {
            let goal = || run.nodes[w.goal].path.clone();
            let holds = &run.by_leaf[w.hold];
            let action_attempts: Vec<usize> = (w.action..w.action_end)
                .flat_map(|id| run.by_leaf[id].iter().copied())
                .collect();

            // Nobody acts while holding, whichever hold attempt it is.
            let mut reported: Vec<(usize, usize)> = Vec::new();
            let mut seen: HashSet<(usize, usize)> = HashSet::new();
            for &h in holds {
                let hr = &run.attempts[h];
                for &a in &action_attempts {
                    let ar = &run.attempts[a];
                    if ar.agent == hr.agent && ar.overlaps(hr) && seen.insert((h, a)) {
                        reported.push((h, a));
                    }
                }
            }

            if let Some((first, last)) = run.span(w.action) {
                let first_start = run.attempts[first].start;
                let covering = holds
                    .iter()
                    .copied()
                    .filter(|&h| run.attempts[h].start < first_start)
                    .max_by_key(|&h| run.attempts[h].start);
                match covering {
                    None => out.push(Violation::HoldMissing {
                        goal: goal(),
                        first_action: run.attempt(first),
                        hold: holds.first().map(|&h| run.attempt(h)),
                    }),
                    Some(h) => {
                        if holds
                            .iter()
                            .any(|&x| run.attempts[x].outcome == Outcome::Died)
                        {
                            if let Some((hold, action)) = uncovered(run, holds, &action_attempts) {
                                out.push(Violation::HoldReleased {
                                    goal: goal(),
                                    hold: run.attempt(hold),
                                    last_action: run.attempt(action),
                                });
                            }
                        } else if run.attempts[h].end_key() < run.attempts[last].end_key() {
                            out.push(Violation::HoldReleased {
                                goal: goal(),
                                hold: run.attempt(h),
                                last_action: run.attempt(last),
                            });
                        }
                        // The holder does none of the action leaves, even outside its hold.
                        let holder = run.attempts[h].agent;
                        for &a in &action_attempts {
                            if run.attempts[a].agent == holder && seen.insert((h, a)) {
                                reported.push((h, a));
                            }
                        }
                    }
                }
            }

            reported.sort_by_key(|&(_, a)| run.attempts[a].start);
            for (h, a) in reported {
                out.push(Violation::HolderActs {
                    goal: goal(),
                    hold: run.attempt(h),
                    action: run.attempt(a),
                });
            }
        }
    }
}

/// With holders that died: the first action attempt that no hold attempt covers (open at its
/// start, and lasting to its end unless the hold ended by its agent's death), with the hold
/// that started last before it.
fn uncovered(run: &Run<'_>, holds: &[usize], actions: &[usize]) -> Option<(usize, usize)> {
    for &a in actions {
        let ar = &run.attempts[a];
        let before: Vec<usize> = holds
            .iter()
            .copied()
            .filter(|&h| run.attempts[h].start < ar.start)
            .collect();
        let covered = before.iter().any(|&h| {
            let hr = &run.attempts[h];
            hr.end_key() >= ar.end_key()
                || (hr.outcome == Outcome::Died
                    && (hr.end_key() > ar.start
                        || hr.end.is_some_and(|e| {
                            run.trace.events[e].t >= run.trace.events[ar.start].t
                        })))
        });
        if !covered {
            let last = before
                .iter()
                .copied()
                .max_by_key(|&h| run.attempts[h].start);
            return Some((last.unwrap_or(a), a));
        }
    }
    None
}
