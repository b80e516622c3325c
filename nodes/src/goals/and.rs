//! AND: all children, in any order.
//!
//! - Active: every child that is not done (leaves of different children may interleave).
//! - Done: when every child is done.

use grove_framework::runtime::{GoalRule, GoalView};

/// The AND rule.
pub struct And;

impl GoalRule for And {
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]) {
        for (a, c) in active.iter_mut().zip(view.children) {
            *a = !c.done;
        }
    }

    fn done(&self, view: &GoalView<'_>) -> bool {
        view.children.iter().all(|c| c.done)
    }

    fn independent_children(&self) -> bool {
        true
    }
}
