//! OR: exactly one child, chosen by the team.
//!
//! - Exclusive: before any leaf under a child starts, the team commits the OR to that child
//!   (the runtime's commitment protocol: earliest proposal wins, every peer agrees).
//! - Active: every child while undecided (so each agent can offer its best leaf of any
//!   branch); once committed, only the committed child.
//! - Done: when the committed child is done.

use grove_framework::runtime::{GoalRule, GoalView};

/// The OR rule.
pub struct Or;

impl GoalRule for Or {
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]) {
        match view.committed {
            Some(c) => {
                if let (Some(a), Some(s)) = (active.get_mut(c), view.children.get(c)) {
                    *a = !s.done;
                }
            }
            None => active.iter_mut().for_each(|a| *a = true),
        }
    }

    fn done(&self, view: &GoalView<'_>) -> bool {
        view.committed
            .and_then(|c| view.children.get(c))
            .is_some_and(|c| c.done)
    }

    fn exclusive(&self) -> bool {
        true
    }
}
