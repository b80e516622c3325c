//! What the checker found: the violations, each naming the leaves, agents and times involved,
//! and a summary of the run. [`Verdict`]'s `Display` is a multi-line report for people.

use crate::task::Path;
use crate::trace::NodeState;
use std::fmt;

/// A point of the trace: the event's virtual time and its position in the trace. Positions
/// order events that share a time (the trace's order is the real order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moment {
    /// Virtual seconds since the run started.
    pub t: f64,
    /// The event's index in [`crate::trace::Trace::events`].
    pub index: usize,
}

impl fmt::Display for Moment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.2} s (#{})", self.t, self.index)
    }
}

/// How an attempt at a leaf ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// `working` then `done` on the same agent: the leaf was carried out (an execution).
    Done,
    /// A `grasp_failed` or `behaviour_failed` event, then a state other than `done`.
    Failed,
    /// `working` then `active` or `inactive` with no failure event: the agent gave it up.
    Stopped,
    /// Still `working` when the trace ends.
    Unfinished,
    /// Ended by its agent's death (a `dead` line) before it said how it ended.
    Died,
}

impl Outcome {
    fn word(self) -> &'static str {
        match self {
            Outcome::Done => "done",
            Outcome::Failed => "failed",
            Outcome::Stopped => "stopped",
            Outcome::Unfinished => "unfinished",
            Outcome::Died => "died",
        }
    }
}

/// One agent physically at work on one leaf: from its `working` to the state that ended it.
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    /// The leaf's path in the tree.
    pub leaf: Path,
    /// The leaf in tree notation, `(PLACE cup)`.
    pub label: String,
    /// The agent at work.
    pub agent: String,
    /// Its `working` event.
    pub start: Moment,
    /// The event that ended it; `None` when it was still going at the end of the trace.
    pub end: Option<Moment>,
    /// How it ended.
    pub outcome: Outcome,
    /// How many failure events (`grasp_failed`, `behaviour_failed`) it had.
    pub failures: usize,
}

impl Attempt {
    /// Whether this attempt carried the leaf out.
    pub fn is_execution(&self) -> bool {
        self.outcome == Outcome::Done
    }
}

impl fmt::Display for Attempt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} on {} {} from {}",
            self.agent, self.label, self.leaf, self.start
        )?;
        match &self.end {
            Some(end) => write!(f, " to {end}")?,
            None => write!(f, " to the end of the trace")?,
        }
        if self.outcome != Outcome::Done {
            write!(f, " ({})", self.outcome.word())?;
        }
        Ok(())
    }
}

/// Which rule of CONTRACTS.md "Semantics" a violation breaks (or that the trace is malformed).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rule {
    /// The trace itself is wrong: unknown paths, labels that do not match, time going back,
    /// failures or `done`s that belong to no attempt; or the tree has a WHILE of the wrong shape.
    Malformed,
    /// (a) A carried-out leaf is carried out once, by one agent, never by two at once.
    Once,
    /// (b) An agent works on one leaf at a time.
    OneAtATime,
    /// (c) THEN: every leaf of child i finishes before any leaf of child i+1 starts.
    ThenOrder,
    /// (d) OR: leaves of at most one child are ever started.
    OrOneBranch,
    /// (e) WHILE: one agent holds from before the action starts until it is done, doing
    /// nothing else.
    WhileHold,
    /// (f) The task completes and every agent learns every carried-out leaf.
    Completion,
    /// (g) A collision (a person going for the leaf a robot works on) gets one dialogue, and a
    /// "no" stops the robot.
    Collision,
    /// (g) Fault recovery: every issue gets the one resolution figure 5.3 gives, and the leaf
    /// ends as that resolution says.
    Recovery,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Rule::Malformed => "malformed",
            Rule::Once => "a: once",
            Rule::OneAtATime => "b: one at a time",
            Rule::ThenOrder => "c: THEN order",
            Rule::OrOneBranch => "d: OR one branch",
            Rule::WhileHold => "e: WHILE hold",
            Rule::Completion => "f: completion",
            Rule::Collision => "g: collision",
            Rule::Recovery => "g: recovery",
        })
    }
}

/// Something the task still lacks at the end of the run (see [`Violation::Incomplete`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Missing {
    /// A leaf that had to be carried out and was not.
    Leaf {
        /// The leaf's path.
        path: Path,
        /// The leaf in tree notation.
        label: String,
    },
    /// An OR none of whose branches was started.
    NoBranch {
        /// The OR's path.
        path: Path,
    },
    /// An OR with more than one complete branch (an OR completes with exactly one).
    TooManyBranches {
        /// The OR's path.
        path: Path,
        /// How many branches completed.
        complete: usize,
    },
}

impl fmt::Display for Missing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Missing::Leaf { path, label } => write!(f, "{label} {path} not carried out"),
            Missing::NoBranch { path } => write!(f, "OR {path}: no branch started"),
            Missing::TooManyBranches { path, complete } => {
                write!(f, "OR {path}: {complete} branches complete, not one")
            }
        }
    }
}

/// One thing wrong with a run, with the leaves, agents and times involved.
#[derive(Clone, Debug, PartialEq)]
pub enum Violation {
    /// An event names a path that is not in the tree (first occurrence, and how many).
    UnknownPath {
        /// The first event with this path.
        at: Moment,
        /// Its agent.
        agent: String,
        /// The path.
        path: Path,
        /// How many events name this path.
        occurrences: usize,
    },
    /// A state event's `node` label is not the label of the node at its path (first
    /// occurrence, and how many).
    LabelMismatch {
        /// The first such event.
        at: Moment,
        /// Its agent.
        agent: String,
        /// The path.
        path: Path,
        /// The node's label in the tree.
        expected: String,
        /// The label in the event.
        found: String,
        /// How many events carry this wrong label for this path.
        occurrences: usize,
    },
    /// An event's time is not a finite number, or is earlier than an event before it.
    BadTime {
        /// The event.
        at: Moment,
        /// The latest time seen before it.
        previous: f64,
    },
    /// A `grasp_failed` / `behaviour_failed` event that belongs to no attempt: on a goal node,
    /// or on a leaf the agent was not working on.
    StrayFailure {
        /// The event.
        at: Moment,
        /// Its agent.
        agent: String,
        /// Its path.
        path: Path,
    },
    /// An agent recorded `done` for a leaf it was not working on (so "a peer did it"), but no
    /// agent had carried that leaf out by then.
    UnfoundedDone {
        /// The `done` event.
        at: Moment,
        /// Its agent.
        agent: String,
        /// The leaf's path.
        leaf: Path,
        /// The leaf in tree notation.
        label: String,
    },
    /// A WHILE node without the shape the rules need (two children, one a HOLD leaf); its
    /// hold rule is not checked.
    BadWhile {
        /// The WHILE's path.
        path: Path,
        /// What is wrong.
        problem: String,
    },
    /// (a) A leaf carried out more than once.
    CarriedOutTwice {
        /// The leaf's path.
        leaf: Path,
        /// The leaf in tree notation.
        label: String,
        /// Every execution, in order.
        executions: Vec<Attempt>,
    },
    /// (a) Two agents at work on the same leaf at overlapping times.
    SharedLeaf {
        /// The attempt that started first.
        first: Attempt,
        /// The attempt that started while `first` was going.
        second: Attempt,
    },
    /// (b) One agent at work on two leaves at once.
    AgentOverlap {
        /// The agent.
        agent: String,
        /// The attempt that started first.
        first: Attempt,
        /// The attempt that started while `first` was going.
        second: Attempt,
    },
    /// (c) A leaf of a later child of a THEN started before a leaf of an earlier child
    /// finished.
    ThenOrder {
        /// The THEN's path.
        goal: Path,
        /// The attempt in the earlier child that finished last.
        earlier: Attempt,
        /// The attempt in the later child that started first.
        later: Attempt,
    },
    /// (d) Leaves of more than one child of an OR were started.
    OrBranches {
        /// The OR's path.
        goal: Path,
        /// The first attempt in each child that had one.
        branches: Vec<Attempt>,
    },
    /// (e) An action leaf of a WHILE started when nobody was holding.
    HoldMissing {
        /// The WHILE's path.
        goal: Path,
        /// The first attempt at the action subtree.
        first_action: Attempt,
        /// The first hold attempt, when there was one (it started too late).
        hold: Option<Attempt>,
    },
    /// (e) The hold ended before the action subtree's last attempt ended.
    HoldReleased {
        /// The WHILE's path.
        goal: Path,
        /// The hold that was going when the action began.
        hold: Attempt,
        /// The action attempt that ended last.
        last_action: Attempt,
    },
    /// (e) The holder worked on a leaf of the action subtree.
    HolderActs {
        /// The WHILE's path.
        goal: Path,
        /// The hold attempt.
        hold: Attempt,
        /// The holder's attempt at an action leaf.
        action: Attempt,
    },
    /// (e) The holder worked on another leaf while holding.
    HolderBusy {
        /// The WHILE's path.
        goal: Path,
        /// The hold attempt.
        hold: Attempt,
        /// The other attempt.
        other: Attempt,
    },
    /// (f) The task is not complete at the end of the trace.
    Incomplete {
        /// What is lacking, computed from the tree.
        missing: Vec<Missing>,
        /// Each agent's last recorded state of the root (for the report only).
        root_states: Vec<(String, Option<NodeState>)>,
    },
    /// (f) Agents whose last state for a carried-out leaf is not `done` (they never learned).
    NotLearned {
        /// The leaf's path.
        leaf: Path,
        /// The leaf in tree notation.
        label: String,
        /// The agents, with their last recorded state of the leaf (`None`: never recorded).
        agents: Vec<(String, Option<NodeState>)>,
    },
    /// (f) An attempt still going when the trace ends.
    StillWorking {
        /// The attempt.
        attempt: Attempt,
    },
    /// A collision line that is wrong: on no leaf the agent works on, without its one
    /// dialogue, or answered "no" and the robot still finished the leaf.
    Collision {
        /// The collision event.
        at: Moment,
        /// The robot.
        agent: String,
        /// The leaf's path.
        path: Path,
        /// What is wrong.
        why: String,
    },
    /// (g) An issue or a resolution that breaks the fault-recovery rule.
    Recovery {
        /// The event concerned.
        at: Moment,
        /// Its agent.
        agent: String,
        /// The leaf's path.
        path: Path,
        /// What is wrong.
        problem: String,
    },
}

impl Violation {
    /// The rule this violation breaks.
    pub fn rule(&self) -> Rule {
        use Violation::*;
        match self {
            UnknownPath { .. }
            | LabelMismatch { .. }
            | BadTime { .. }
            | StrayFailure { .. }
            | UnfoundedDone { .. }
            | BadWhile { .. } => Rule::Malformed,
            CarriedOutTwice { .. } | SharedLeaf { .. } => Rule::Once,
            AgentOverlap { .. } => Rule::OneAtATime,
            ThenOrder { .. } => Rule::ThenOrder,
            OrBranches { .. } => Rule::OrOneBranch,
            HoldMissing { .. } | HoldReleased { .. } | HolderActs { .. } | HolderBusy { .. } => {
                Rule::WhileHold
            }
            Incomplete { .. } | NotLearned { .. } | StillWorking { .. } => Rule::Completion,
            Collision { .. } => Rule::Collision,
            Recovery { .. } => Rule::Recovery,
        }
    }

    /// The trace position the violation is first seen at, for ordering a report.
    fn first_index(&self) -> usize {
        use Violation::*;
        match self {
            UnknownPath { at, .. }
            | LabelMismatch { at, .. }
            | BadTime { at, .. }
            | StrayFailure { at, .. }
            | UnfoundedDone { at, .. }
            | Recovery { at, .. } => at.index,
            CarriedOutTwice { executions, .. } => executions.first().map_or(0, |e| e.start.index),
            SharedLeaf { second, .. } | AgentOverlap { second, .. } => second.start.index,
            ThenOrder { later, .. } => later.start.index,
            OrBranches { branches, .. } => branches.get(1).map_or(0, |a| a.start.index),
            HoldMissing { first_action, .. } => first_action.start.index,
            HoldReleased { hold, .. } => hold.end.map_or(usize::MAX, |m| m.index),
            HolderActs { action, .. } => action.start.index,
            HolderBusy { other, .. } => other.start.index,
            StillWorking { attempt } => attempt.start.index,
            Collision { at, .. } => at.index,
            BadWhile { .. } | Incomplete { .. } | NotLearned { .. } => usize::MAX,
        }
    }

    /// Sorting key: by rule, then by where in the trace.
    pub(crate) fn sort_key(&self) -> (Rule, usize) {
        (self.rule(), self.first_index())
    }
}

fn times(n: usize) -> String {
    if n == 1 {
        String::new()
    } else {
        format!(" ({n} events)")
    }
}

fn state_word(s: &Option<NodeState>) -> &'static str {
    s.map_or("none recorded", NodeState::as_str)
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Violation::*;
        match self {
            Recovery {
                at,
                agent,
                path,
                problem,
            } => write!(f, "{agent} at {at}: {path}: {problem}"),
            UnknownPath {
                at,
                agent,
                path,
                occurrences,
            } => write!(
                f,
                "{agent} at {at}: path {path} is not in the tree{}",
                times(*occurrences)
            ),
            LabelMismatch {
                at,
                agent,
                path,
                expected,
                found,
                occurrences,
            } => write!(
                f,
                "{agent} at {at}: node {path} is {expected} in the tree, the event says {found}{}",
                times(*occurrences)
            ),
            BadTime { at, previous } => {
                if at.t.is_finite() {
                    write!(f, "event at {at}: time goes back (latest before: {previous:.2} s)")
                } else {
                    write!(f, "event #{}: its time is not a number", at.index)
                }
            }
            StrayFailure { at, agent, path } => write!(
                f,
                "{agent} at {at}: a failure on {path}, which {agent} was not working on"
            ),
            UnfoundedDone {
                at,
                agent,
                leaf,
                label,
            } => write!(
                f,
                "{agent} at {at}: {label} {leaf} recorded done, but {agent} did not work on it and no agent had finished it yet"
            ),
            BadWhile { path, problem } => write!(f, "WHILE {path}: {problem}; not checked"),
            CarriedOutTwice {
                leaf,
                label,
                executions,
            } => {
                write!(f, "{label} {leaf} carried out {} times:", executions.len())?;
                for e in executions {
                    write!(f, "\n       - {e}")?;
                }
                Ok(())
            }
            SharedLeaf { first, second } => write!(
                f,
                "two agents at work on {} {} at once:\n       - {first}\n       - {second}",
                first.label, first.leaf
            ),
            AgentOverlap {
                agent,
                first,
                second,
            } => write!(
                f,
                "{agent} at work on two leaves at once:\n       - {first}\n       - {second}"
            ),
            ThenOrder {
                goal,
                earlier,
                later,
            } => write!(
                f,
                "THEN {goal}: a later child started before an earlier one finished:\n       - earlier: {earlier}\n       - later:   {later}"
            ),
            OrBranches { goal, branches } => {
                write!(f, "OR {goal}: {} branches started:", branches.len())?;
                for b in branches {
                    write!(f, "\n       - {b}")?;
                }
                Ok(())
            }
            HoldMissing {
                goal,
                first_action,
                hold,
            } => {
                write!(
                    f,
                    "WHILE {goal}: the action started with nothing held:\n       - action: {first_action}"
                )?;
                match hold {
                    Some(h) => write!(f, "\n       - hold:   {h}"),
                    None => write!(f, "\n       - no hold attempt before it"),
                }
            }
            HoldReleased {
                goal,
                hold,
                last_action,
            } => write!(
                f,
                "WHILE {goal}: the hold ended before the action was done:\n       - hold:   {hold}\n       - action: {last_action}"
            ),
            HolderActs { goal, hold, action } => write!(
                f,
                "WHILE {goal}: the holder {} worked on an action leaf:\n       - hold:   {hold}\n       - action: {action}",
                hold.agent
            ),
            HolderBusy { goal, hold, other } => write!(
                f,
                "WHILE {goal}: the holder {} did something else while holding:\n       - hold:  {hold}\n       - other: {other}",
                hold.agent
            ),
            Incomplete {
                missing,
                root_states,
            } => {
                write!(f, "the task is not complete:")?;
                for m in missing {
                    write!(f, "\n       - {m}")?;
                }
                if !root_states.is_empty() {
                    let states: Vec<String> = root_states
                        .iter()
                        .map(|(a, s)| format!("{a} {}", state_word(s)))
                        .collect();
                    write!(f, "\n       (root's last state: {})", states.join(", "))?;
                }
                Ok(())
            }
            NotLearned {
                leaf,
                label,
                agents,
            } => {
                let who: Vec<String> = agents
                    .iter()
                    .map(|(a, s)| format!("{a} (last: {})", state_word(s)))
                    .collect();
                write!(
                    f,
                    "{label} {leaf} was carried out, but not every agent recorded it done: {}",
                    who.join(", ")
                )
            }
            StillWorking { attempt } => {
                write!(f, "still at work when the trace ends: {attempt}")
            }
            Collision {
                at,
                agent,
                path,
                why,
            } => write!(f, "{agent} at {at}: collision on {path}: {why}"),
        }
    }
}

/// Counts that describe the run, for the report's headline.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Events in the trace.
    pub events: usize,
    /// The agents: the named team (see [`super::Options::team`]), then the others in order of
    /// first appearance in the trace.
    pub agents: Vec<String>,
    /// Leaves in the tree.
    pub leaves: usize,
    /// Leaves carried out at least once.
    pub carried_out: usize,
    /// Executions per agent, in the order of `agents`.
    pub executions: Vec<usize>,
    /// Attempts that did not carry their leaf out (failed, stopped or unfinished).
    pub other_attempts: usize,
    /// Whether the task is complete, computed from the tree.
    pub complete: bool,
    /// Whether completion was required (see [`super::Options`]).
    pub completion_checked: bool,
    /// The time of the last event.
    pub makespan: f64,
}

/// The checker's judgement of one run: every violation found, and a summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// The violations, by rule and then in trace order.
    pub violations: Vec<Violation>,
    /// Counts describing the run.
    pub summary: Summary,
}

impl Verdict {
    /// Whether the run broke no rule.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// The violations of one rule.
    pub fn of(&self, rule: Rule) -> impl Iterator<Item = &Violation> {
        self.violations.iter().filter(move |v| v.rule() == rule)
    }

    /// Whether some violation breaks `rule`.
    pub fn breaks(&self, rule: Rule) -> bool {
        self.of(rule).next().is_some()
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = &self.summary;
        if self.is_ok() {
            write!(f, "verdict: ok")?;
        } else {
            let n = self.violations.len();
            write!(f, "verdict: {n} violation{}", if n == 1 { "" } else { "s" })?;
        }
        let per_agent: Vec<String> = s
            .agents
            .iter()
            .zip(&s.executions)
            .map(|(a, n)| format!("{a} {n}"))
            .collect();
        write!(
            f,
            "\n  run: {} events, {} agent{}, {} of {} leaves carried out ({}), {} other attempt{}, makespan {:.2} s, task {}{}",
            s.events,
            s.agents.len(),
            if s.agents.len() == 1 { "" } else { "s" },
            s.carried_out,
            s.leaves,
            if per_agent.is_empty() { "none".to_string() } else { per_agent.join(", ") },
            s.other_attempts,
            if s.other_attempts == 1 { "" } else { "s" },
            s.makespan,
            if s.complete { "complete" } else { "not complete" },
            if s.completion_checked { "" } else { " (completion not required)" },
        )?;
        for (i, v) in self.violations.iter().enumerate() {
            write!(f, "\n  {:>2}. [{}] {v}", i + 1, v.rule())?;
        }
        Ok(())
    }
}
