//! Rules on leaves and agents.
//!
//! - (a) A leaf is carried out (`working` → `done` on one agent) at most once.
//! - (a) Two agents are never at work on the same leaf at overlapping times; every attempt
//!   counts, failed or given up, since `working` means physically doing it.
//! - (b) An agent is at work on at most one leaf at a time. An overlap that involves the hold
//!   of a WHILE is reported under rule (e) instead ([`Violation::HolderBusy`], or
//!   [`Violation::HolderActs`] when the other leaf is in that WHILE's action).
//!
//! Both overlap checks sweep attempts in start order, keeping the one that ends last: linear
//! in the number of attempts.

use super::hold::Whiles;
use super::run::{Rec, Run};
use super::verdict::Violation;

/// (a): carried out once, by one agent at a time.
pub(super) fn once(run: &Run<'_>, out: &mut Vec<Violation>) {
    for (id, info) in run.nodes.iter().enumerate() {
        if !info.is_leaf() {
            continue;
        }
        let executions: Vec<usize> = run.executions(id).collect();
        if executions.len() > 1 {
            out.push(Violation::CarriedOutTwice {
                leaf: info.path.clone(),
                label: info.label.clone(),
                executions: executions.iter().map(|&a| run.attempt(a)).collect(),
            });
        }
        sweep(run, &run.by_leaf[id], |first, second| {
            let (p, q) = (&run.attempts[first], &run.attempts[second]);
            if p.agent != q.agent {
                out.push(Violation::SharedLeaf {
                    first: run.attempt(first),
                    second: run.attempt(second),
                });
            }
        });
    }
}

/// (b): one leaf at a time per agent.
pub(super) fn one_at_a_time(run: &Run<'_>, whiles: &Whiles, out: &mut Vec<Violation>) {
    let mut per_agent: Vec<Vec<usize>> = vec![Vec::new(); run.agents.len()];
    for (i, r) in run.attempts.iter().enumerate() {
        per_agent[r.agent].push(i);
    }
    for (agent, attempts) in per_agent.iter().enumerate() {
        sweep(run, attempts, |first, second| {
            let (p, q) = (&run.attempts[first], &run.attempts[second]);
            let hold = |h: &Rec, other: &Rec| {
                whiles
                    .of_hold(h.leaf)
                    .map(|w| (w, whiles.in_action(w, other.leaf)))
            };
            let v = match (hold(p, q), hold(q, p)) {
                (Some((_, true)), _) | (_, Some((_, true))) => return,
                (Some((w, false)), _) => Violation::HolderBusy {
                    goal: run.nodes[w.goal].path.clone(),
                    hold: run.attempt(first),
                    other: run.attempt(second),
                },
                (None, Some((w, false))) => Violation::HolderBusy {
                    goal: run.nodes[w.goal].path.clone(),
                    hold: run.attempt(second),
                    other: run.attempt(first),
                },
                (None, None) => Violation::AgentOverlap {
                    agent: run.agents[agent].clone(),
                    first: run.attempt(first),
                    second: run.attempt(second),
                },
            };
            out.push(v);
        });
    }
}

/// Calls `found(earlier, later)` for each attempt that starts while an earlier one (the one
/// ending last so far) is still going. `attempts` are indices in start order.
fn sweep(run: &Run<'_>, attempts: &[usize], mut found: impl FnMut(usize, usize)) {
    let mut going: Option<usize> = None;
    for &a in attempts {
        let r = &run.attempts[a];
        if let Some(g) = going {
            let gr = &run.attempts[g];
            if r.start < gr.end_key() {
                found(g, a);
            }
            if r.end_key() > gr.end_key() {
                going = Some(a);
            }
        } else {
            going = Some(a);
        }
    }
}
