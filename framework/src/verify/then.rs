//! (c) THEN: every leaf of child i finishes before any leaf of child j > i starts.
//!
//! - Every attempt counts on both sides, whatever its outcome: an agent still at work on a leaf
//!   of child i (even one that then fails) when a leaf of a later child starts means the later
//!   child began before the earlier one was done.
//! - "Before" is by trace position: a finish recorded before a start at the same time is before.
//! - Each later child is compared with all earlier children (not just the one before it), so a
//!   skipped child cannot hide a break of order.

use super::run::Run;
use super::verdict::Violation;
use crate::task::GoalKind;

/// Checks every THEN node.
pub(super) fn check(run: &Run<'_>, out: &mut Vec<Violation>) {
    for info in &run.nodes {
        if info.kind() != Some(&GoalKind::Then) {
            continue;
        }
        // The attempt ending last among the children seen so far.
        let mut latest: Option<usize> = None;
        for &child in &info.children {
            let Some((first, last)) = run.span(child) else {
                continue;
            };
            if let Some(l) = latest {
                if run.attempts[first].start < run.attempts[l].end_key() {
                    out.push(Violation::ThenOrder {
                        goal: info.path.clone(),
                        earlier: run.attempt(l),
                        later: run.attempt(first),
                    });
                }
            }
            if latest.is_none_or(|l| run.attempts[last].end_key() > run.attempts[l].end_key()) {
                latest = Some(last);
            }
        }
    }
}
