//! WHILE: one agent holds an object while the team does an action.
//!
//! Children: a HOLD behaviour and an action subtree, in either order.
//!
//! - Active: the HOLD child first, alone; the action child only once an agent of the team is
//!   actually holding (its HOLD leaf reports `holding`), and from then on until it is done.
//! - Release: once the action is done (on whichever agent did it), the HOLD child is told the
//!   hold may end; the holder puts the object down and the HOLD leaf finishes.
//! - Done: when both children are done.
//! - Potential (algorithm 6): the HOLD child's until the hold has started, then the action's
//!   (the runtime asks no held HOLD child for an offer).
//! - The holder's arm is busy with the HOLD for the whole action, so it never works on the
//!   action itself.
//! - The WHILE keeps only its first HOLD child ([`GoalRule::keeps_holds`]); a HOLD anywhere else
//!   is released as soon as it holds.
//! - A holder that fails before holding (a slipping grasp, say) releases its claim and the hold
//!   is free again for any agent, itself included; the action is still inactive. A holder's
//!   failed node actor is restarted and keeps holding.
//! - Deadlock: with two agents, `(AND (WHILE (HOLD a) X) (WHILE (HOLD b) Y))` would have both
//!   holding and nobody acting. The runtime's hold admission lets only holds of nested WHILEs
//!   be under way together (independent WHILEs take turns, by the claim protocol's earliest
//!   stamp), never a hold whose action would be left with nobody able to do a leaf, and
//!   `Team::check` wants one agent more than WHILEs nest deep.

use grove_framework::runtime::{GoalRule, GoalView};

/// The WHILE rule.
pub struct While;

impl While {
    fn split(view: &GoalView<'_>) -> Option<(usize, usize)> {
        let hold = view.holds.iter().position(|h| *h)?;
        let action = (0..view.children.len()).find(|&i| i != hold)?;
        Some((hold, action))
    }
}

impl GoalRule for While {
    fn activate(&self, view: &GoalView<'_>, active: &mut [bool]) {
        let Some((hold, action)) = While::split(view) else {
            return;
        };
        let h = view.children[hold];
        let a = view.children[action];
        active[hold] = !h.done;
        active[action] = !a.done && h.holding;
    }

    fn done(&self, view: &GoalView<'_>) -> bool {
        view.children.iter().all(|c| c.done)
    }

    fn keeps_holds(&self) -> bool {
        true
    }

    fn release_holds(&self, view: &GoalView<'_>) -> bool {
        While::split(view).is_some_and(|(_, action)| view.children[action].done)
    }
}
