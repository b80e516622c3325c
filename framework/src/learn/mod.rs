//! Learning a task tree from demonstrations (chapter 9 of the dissertation).
//!
//! A *demonstration* is the sequence of objects in the order a person placed them. A *good*
//! demonstration is a complete, valid execution of the task; a *bad* one, complete or partial,
//! says "this relative order never happens". The learner looks for a tree whose leaves are the
//! objects (each once) and whose goal nodes are `THEN`, `AND` and `OR`, such that
//!
//! - every good demonstration is in the tree's *language* (the set of its complete executions:
//!   `THEN` concatenates its children's executions, `AND` interleaves them in every way, `OR`
//!   takes one child's), and
//! - no bad demonstration is the restriction of any complete execution to the bad
//!   demonstration's objects (the tree *rejects* it).
//!
//! Two learners are offered:
//!
//! - [`exact`] (the default): uses the structure of the problem (objects appear once, so every
//!   goal node splits its objects into disjoint sets that every good demonstration keeps
//!   apart, ordered or interleaved in a consistent way) to return a consistent tree whenever
//!   one exists, and says so ([`LearnError::NoConsistentTree`]) when none does. Its definition
//!   of "most specific" is documented there.
//! - [`ga`]: the dissertation's genetic algorithm (compression dictionary, assist functions,
//!   the fitness of equations 9.1–9.3, algorithms 19 and 20), faithfully, seeded, with the
//!   corrected fitness as an option.
//!
//! [`language`] holds the checking tools both use and the tests rely on: membership of a
//! complete sequence, fit of a partial one, the canonical form of a tree and language
//! equivalence. [`demos`] reads the demonstration file of `grove learn`. [`sample`] holds the
//! dissertation's two published experiments and random ground truths with demonstrations
//! drawn from them, for tests, benchmarks and experiments.

pub mod demos;
pub mod exact;
pub mod ga;
pub mod language;
pub mod sample;

pub use demos::{DemoError, DemoKind, Demonstrations};
pub use exact::{learn_exact, ExactLearner, Learned};
pub use ga::{learn_ga, Fitness, GaConfig, GaOutcome, GaProgress};
pub use language::{canonical, equivalent, Language, LanguageError};

use thiserror::Error;

/// Why no tree could be learned.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LearnError {
    /// The demonstrations contain no good demonstration, so there is nothing to learn.
    #[error("there are no good demonstrations to learn from")]
    NoGoodDemonstrations,
    /// A demonstration names the same object twice; every object is placed once.
    #[error("{kind} demonstration #{number} names object {object} more than once")]
    RepeatedObject {
        /// Good or bad.
        kind: DemoKind,
        /// 1-based position of the demonstration in its list.
        number: usize,
        /// The repeated object id.
        object: u32,
    },
    /// A demonstration is empty.
    #[error("{kind} demonstration #{number} is empty")]
    EmptyDemonstration {
        /// Good or bad.
        kind: DemoKind,
        /// 1-based position of the demonstration in its list.
        number: usize,
    },
    /// More objects than the learner handles.
    #[error("the demonstrations name {count} objects; the learner handles at most 64")]
    TooManyObjects {
        /// How many distinct objects the good demonstrations name.
        count: usize,
    },
    /// No tree of THEN, AND and OR (each object once) accepts all the good demonstrations.
    #[error("no task tree accepts every good demonstration: {reason}")]
    NoTreeForGoods {
        /// What makes the good demonstrations impossible to accept together.
        reason: String,
    },
    /// Trees accept all the good demonstrations, but none of them rejects every bad one.
    #[error("no task tree accepts every good demonstration and rejects every bad one: {reason}")]
    NoConsistentTree {
        /// Which demonstrations conflict.
        reason: String,
    },
    /// The exact search ran out of its step budget before deciding.
    #[error(
        "the search gave up after {budget} steps without deciding whether a consistent tree \
         exists (raise the budget with ExactLearner::with_budget)"
    )]
    BudgetExhausted {
        /// The budget that was spent.
        budget: u64,
    },
}
