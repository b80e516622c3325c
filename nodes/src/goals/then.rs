//! THEN: children in order.
//!
//! - Active: only the first child that is not done.
//! - Done: when every child is done.
//! - So every leaf of child i finishes before any leaf of child i+1 starts: child i+1 is not
//!   activated on any agent until that agent knows child i is done.

use grove_framework::runtime::{GoalRule, GoalView};

/// The THEN rule.
pub struct Then;

impl GoalRule for Then {
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]) {
        if let Some(first) = view.children.iter().position(|c| !c.done) {
            active[first] = true;
        }
    }

    fn done(&self, view: &GoalView<'_>) -> bool {
        view.children.iter().all(|c| c.done)
    }
}
