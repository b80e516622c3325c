//! # grove-nodes
//!
//! grove's node kinds, written against the framework's public API exactly as a user's own
//! kinds would be:
//!
//! - goal rules ([`goals`]): THEN, AND, OR, WHILE — one file each, rules stated at the top;
//! - behaviours ([`behaviours`]): PickAndPlace (the dissertation's eight steps) and HOLD.
//!
//! [`standard_rules`] and [`standard_behaviours`] give the books a team normally uses.
#![warn(missing_docs)]

pub mod behaviours;
pub mod goals;

use grove_framework::runtime::{BehaviourBook, RuleBook};
use grove_framework::task::{GoalKind, HOLD_VERB};
use std::sync::Arc;

pub use behaviours::Weights;

/// THEN, AND, OR and WHILE.
pub fn standard_rules() -> RuleBook {
    RuleBook::new()
        .with(GoalKind::Then, Arc::new(goals::Then))
        .with(GoalKind::And, Arc::new(goals::And))
        .with(GoalKind::Or, Arc::new(goals::Or))
        .with(GoalKind::While, Arc::new(goals::While))
}

/// HOLD for `HOLD` leaves; PickAndPlace for every other verb and for bare leaves.
pub fn standard_behaviours(weights: Weights) -> BehaviourBook {
    BehaviourBook::new(Arc::new(behaviours::PickAndPlace::new(weights)))
        .with(HOLD_VERB, Arc::new(behaviours::Hold::new(weights)))
}
