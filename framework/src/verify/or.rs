//! (d) OR: exactly one child is carried out by the whole team.
//!
//! - Leaves of at most one child are ever started, by any agent, counting every attempt
//!   (a failed attempt in a branch commits the team to it as much as a success).
//! - That the chosen child completes is rule (f).

use super::run::Run;
use super::verdict::Violation;
use crate::task::GoalKind;

/// Checks every OR node.
pub(super) fn check(run: &Run<'_>, out: &mut Vec<Violation>) {
    for info in &run.nodes {
        if info.kind() != Some(&GoalKind::Or) {
            continue;
        }
        let started: Vec<usize> = info
            .children
            .iter()
            .filter_map(|&c| run.span(c).map(|(first, _)| first))
            .collect();
        if started.len() > 1 {
            out.push(Violation::OrBranches {
                goal: info.path.clone(),
                branches: started.iter().map(|&a| run.attempt(a)).collect(),
            });
        }
    }
}
