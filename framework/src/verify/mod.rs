//! The independent checker: judges a run from its tree and its trace alone.
//!
//! It shares no code with the runtime that produced the trace: it reads the JSON-line events of
//! CONTRACTS.md (through [`Trace`]) and the rules of its "Semantics" section, nothing else, so a
//! bug in the executor cannot hide itself by being repeated here.
//!
//! # How a trace is read
//! - The trace's order is the real order. Times must not go back; events that share a time are
//!   ordered by their position, so "before" always means "earlier in the trace".
//! - An **attempt** is one agent physically at work on one leaf: from its `working` to the next
//!   state it records for that leaf. It is an **execution** (the leaf is carried out) when that
//!   state is `done`; a `grasp_failed` / `behaviour_failed` followed by `active` or `inactive`
//!   is a failed attempt, `active` / `inactive` alone a given-up one, and an attempt still open
//!   when the trace ends is unfinished. A failure event followed by `done` is an execution: the
//!   behaviour recovered.
//! - `done` on an agent that was not working on the leaf means "a peer did it"; some execution
//!   of that leaf must end at the same virtual time or earlier (peers that learn at the same
//!   instant may be logged in either order).
//! - A repeated `working` while an attempt is open changes nothing; `active` / `inactive`
//!   with no attempt open is an ordinary state change.
//! - Goal nodes' states are checked only for their path and label and reported, never used to
//!   decide.
//! - The team is the agents that appear in the trace, unless [`Options::team`] names it (an
//!   agent that logged nothing is otherwise invisible).
//! - Custom goal kinds impose no order; for completion they are read as AND. A HOLD leaf that
//!   is not a child of a WHILE is an ordinary leaf.
//!
//! # The rules
//! - **malformed**: every path is in the tree; a state event's `node` is the node's label (a
//!   leaf's notation; a goal's head word or whole notation); times are finite and never go
//!   back; a failure event belongs to an attempt of its agent on that leaf; a peer's `done` is
//!   backed by an execution; each WHILE has two children, one a HOLD leaf.
//! - **(a) once**: a leaf is carried out at most once; two agents never work on one leaf at
//!   overlapping times (any attempts).
//! - **(b) one at a time**: an agent's attempts never overlap.
//! - **(c) THEN**: every attempt in child i ends before any attempt in a child j > i starts.
//! - **(d) OR**: attempts are made in at most one child, across all agents.
//! - **(e) WHILE**: the hold (the last hold attempt started before the action's first attempt)
//!   starts before the action's first attempt and ends after its last; its agent makes no
//!   attempt at an action leaf and does nothing else while holding.
//! - **(f) completion** (skipped by [`check_partial`]): the root is complete, computed from the
//!   tree (leaf: carried out; THEN/AND/custom: all children; OR: exactly one; WHILE: both);
//!   every agent's last state for every carried-out leaf is `done`; nobody is still working.
//!
//! - **(g) collision**: a `collision` line is on a leaf its agent is working on; that agent's
//!   next `say` asks the collision question and its next `hear` answers it, before any other
//!   collision of its; after a `no`, the agent does not finish that leaf.
//! - **(g) recovery**: every `issue` gets the one `resolution` figure 5.3 gives for the answers
//!   heard, and the leaf ends as the resolution says (see the `recovery` rule file).
//!
//! The rule files (`leaves`, `then`, `or`, `hold`, `completion`, `collision`, `recovery`) state
//! each rule's details.
//! The whole check is one pass over the trace, then work linear in the number of attempts
//! (times the tree's depth for the subtree rules).
//!
//! ```
//! use grove_framework::{parse, verify};
//! use grove_framework::trace::Trace;
//!
//! let tree = parse("(THEN (PLACE cup) (PLACE tea))").unwrap();
//! let trace = Trace::from_json_lines(r#"
//! {"t": 0.0, "agent": "r1", "path": [0], "node": "(PLACE cup)", "state": "working"}
//! {"t": 2.0, "agent": "r1", "path": [0], "node": "(PLACE cup)", "state": "done"}
//! {"t": 2.0, "agent": "r2", "path": [0], "node": "(PLACE cup)", "state": "done"}
//! {"t": 2.0, "agent": "r2", "path": [1], "node": "(PLACE tea)", "state": "working"}
//! {"t": 5.0, "agent": "r2", "path": [1], "node": "(PLACE tea)", "state": "done"}
//! {"t": 5.0, "agent": "r1", "path": [1], "node": "(PLACE tea)", "state": "done"}
//! "#);
//! let verdict = verify::check(&tree, &trace);
//! assert!(verdict.is_ok(), "{verdict}");
//! ```

mod collision;
mod completion;
mod hold;
mod leaves;
mod or;
mod recovery;
mod run;
mod then;
mod verdict;

pub use verdict::{Attempt, Missing, Moment, Outcome, Rule, Summary, Verdict, Violation};

use crate::task::Tree;
use crate::trace::Trace;

/// What to check beyond the rules that hold at every moment of a run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Options {
    /// Require rule (f): the task complete, everyone informed, nobody still working. Off for
    /// runs stopped early.
    pub require_completion: bool,
    /// The agents known to take part. An agent that logged nothing at all is invisible in the
    /// trace; naming the team makes rule (f) require that it, too, learned every leaf. Empty:
    /// the team is the agents that appear in the trace.
    pub team: Vec<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            require_completion: true,
            team: Vec::new(),
        }
    }
}

/// Checks a finished run against every rule, completion included.
pub fn check(tree: &Tree, trace: &Trace) -> Verdict {
    check_with(tree, trace, &Options::default())
}

/// Checks a run that may have been stopped early: every rule but completion (f).
pub fn check_partial(tree: &Tree, trace: &Trace) -> Verdict {
    check_with(
        tree,
        trace,
        &Options {
            require_completion: false,
            ..Options::default()
        },
    )
}

/// Checks a run with the given options.
pub fn check_with(tree: &Tree, trace: &Trace, options: &Options) -> Verdict {
    let run = run::Run::read(tree, trace, &options.team);
    let mut out = run.problems.clone();
    let whiles = hold::Whiles::find(&run, &mut out);
    leaves::once(&run, &mut out);
    leaves::one_at_a_time(&run, &whiles, &mut out);
    then::check(&run, &mut out);
    or::check(&run, &mut out);
    whiles.check(&run, &mut out);
    collision::check(tree, trace, &mut out);
    let complete = completion::completeness(&run);
    if options.require_completion {
        completion::check(&run, &complete, &mut out);
    }
    recovery::check(&run, options.require_completion, &mut out);
    out.sort_by_key(Violation::sort_key);

    let mut executions = vec![0; run.agents.len()];
    let mut other_attempts = 0;
    for r in &run.attempts {
        if r.outcome == Outcome::Done {
            executions[r.agent] += 1;
        } else {
            other_attempts += 1;
        }
    }
    let leaf_ids: Vec<usize> = (0..run.nodes.len())
        .filter(|&id| run.nodes[id].is_leaf())
        .collect();
    let summary = Summary {
        events: trace.events.len(),
        agents: run.agents.clone(),
        leaves: leaf_ids.len(),
        carried_out: leaf_ids.iter().filter(|&&id| run.carried_out(id)).count(),
        executions,
        other_attempts,
        complete: complete.first().copied().unwrap_or(false),
        completion_checked: options.require_completion,
        makespan: trace.makespan(),
    };
    Verdict {
        violations: out,
        summary,
    }
}

#[cfg(test)]
mod random_runs;
#[cfg(test)]
mod tests;
