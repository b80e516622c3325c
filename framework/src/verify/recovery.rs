//! The fault-recovery rule (**g**), from CONTRACTS.md "Fault recovery with a person", read from
//! the trace alone (`issue`, `resolution`, `hear` lines beside the state lines):
//!
//! - an `issue` is raised on a leaf its agent is working on, and while no other issue of that
//!   agent is open;
//! - every issue gets exactly one `resolution`, on the same agent and leaf, before the agent's
//!   next issue (and, for a finished run, before the trace ends); a resolution answers an open
//!   issue;
//! - the resolution is the one figure 5.3 gives for the issue and the answers the agent heard
//!   in between (`missed`/`dropped`: yes → `robot_retry`, no then yes → `human_finish`, no then
//!   no → `robot_retry`; `unreachable`: yes → `robot_finish`, otherwise the same; `positioning`:
//!   no question, `collab_finish`);
//! - after `human_finish`, `robot_finish` or `collab_finish` the agent's attempt ends `done`,
//!   and nobody works on the leaf again (after `robot_finish` / `collab_finish` the robot goes
//!   on, and a new issue in the same attempt, such as the object taken from its gripper, then
//!   decides instead);
//! - after `robot_retry` the attempt ends without `done`, and the leaf is done later (for a
//!   finished run): carried out by a later attempt (rule (a) sees that it is carried out once).

use super::run::Run;
use super::verdict::{Moment, Violation};
use crate::task::Path;
use crate::trace::{EventKind, NodeState};
use std::collections::HashMap;

/// An issue waiting for its resolution.
struct Open {
    at: usize,
    path: Path,
    issue: String,
    heard: Vec<String>,
}

/// What a settled issue still requires of the leaf.
enum Pending {
    /// The agent's next state for the leaf must be `done`; nobody works on it after. A robot
    /// that goes on itself (`robot_finish`, `collab_finish`, when `goes_on`) may still meet a
    /// new issue in the same attempt, which then decides instead.
    Finish { goes_on: bool },
    /// The agent's next state must not be `done`; the leaf must be done later.
    Retry,
}

/// The resolution figure 5.3 gives for `issue` after `heard`; `None` for an issue it does not
/// know (only the pairing of issues and resolutions is checked then).
fn figure_5_3(issue: &str, heard: &[String]) -> Option<&'static str> {
    let yes = |i: usize| heard.get(i).is_none_or(|a| a == "yes");
    Some(match issue {
        "positioning" => "collab_finish",
        "missed" | "dropped" | "unreachable" => {
            if yes(0) {
                if issue == "unreachable" {
                    "robot_finish"
                } else {
                    "robot_retry"
                }
            } else if yes(1) {
                "human_finish"
            } else {
                "robot_retry"
            }
        }
        _ => return None,
    })
}

fn problem(run: &Run<'_>, index: usize, path: &Path, problem: String) -> Violation {
    let e = &run.trace.events[index];
    Violation::Recovery {
        at: Moment { t: e.t, index },
        agent: e.agent.clone(),
        path: path.clone(),
        problem,
    }
}

/// Checks rule (g); `finished` says the run ran to its end (open issues and retried leaves
/// never done are violations then).
pub(crate) fn check(run: &Run<'_>, finished: bool, out: &mut Vec<Violation>) {
    let mut open: HashMap<&str, Open> = HashMap::new();
    // Per (agent, leaf path): what the last resolution requires of the agent's next state.
    let mut pending: HashMap<(&str, &Path), (usize, Pending)> = HashMap::new();
    // Leaves settled finished (by path): nobody works on them after.
    let mut finished_leaves: HashMap<&Path, usize> = HashMap::new();
    // Leaves retried and not yet seen done: path → the resolution's index.
    let mut retried: HashMap<&Path, usize> = HashMap::new();
    // Each agent's last state per leaf path.
    let mut last: HashMap<(&str, &Path), NodeState> = HashMap::new();

    for (index, e) in run.trace.events.iter().enumerate() {
        let agent = e.agent.as_str();
        match &e.kind {
            EventKind::State { state, .. } => {
                if let Some((at, p)) = pending.remove(&(agent, &e.path)) {
                    match (p, *state) {
                        (Pending::Finish { .. }, NodeState::Done)
                        | (Pending::Retry, NodeState::Active)
                        | (Pending::Retry, NodeState::Inactive) => {}
                        (Pending::Finish { .. }, s) => out.push(problem(
                            run,
                            at,
                            &e.path,
                            format!("the leaf was settled finished, but the agent's next state for it is {s}, not done"),
                        )),
                        (Pending::Retry, s) => out.push(problem(
                            run,
                            at,
                            &e.path,
                            format!("robot_retry must put the leaf back (not done), but the agent's next state for it is {s}"),
                        )),
                    }
                }
                if *state == NodeState::Working
                    && last.get(&(agent, &e.path)) != Some(&NodeState::Working)
                {
                    if let Some(&at) = finished_leaves.get(&e.path) {
                        out.push(problem(
                            run,
                            index,
                            &e.path,
                            format!("works on a leaf settled finished at #{at}"),
                        ));
                    }
                }
                if *state == NodeState::Done {
                    retried.remove(&e.path);
                }
                last.insert((agent, &e.path), *state);
            }
            EventKind::Issue { issue } => {
                match pending.remove(&(agent, &e.path)) {
                    Some((_, Pending::Finish { goes_on: true })) => {
                        finished_leaves.remove(&e.path);
                    }
                    Some((at, Pending::Finish { goes_on: false })) => out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!("issue `{issue}` on a leaf the person finished at #{at}"),
                    )),
                    Some(p) => {
                        pending.insert((agent, &e.path), p);
                    }
                    None => {}
                }
                if let Some(o) = open.get(agent) {
                    out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!(
                            "a new issue `{issue}` while its issue `{}` on {} (#{}) is not resolved",
                            o.issue, o.path, o.at
                        ),
                    ));
                }
                if last.get(&(agent, &e.path)) != Some(&NodeState::Working) {
                    out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!("issue `{issue}` on a leaf the agent is not working on"),
                    ));
                }
                open.insert(
                    agent,
                    Open {
                        at: index,
                        path: e.path.clone(),
                        issue: issue.clone(),
                        heard: Vec::new(),
                    },
                );
            }
            EventKind::Hear { text } => {
                if let Some(o) = open.get_mut(agent) {
                    o.heard.push(text.clone());
                }
            }
            EventKind::Resolution { resolution } => {
                let Some(o) = open.remove(agent) else {
                    out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!("resolution `{resolution}` with no issue open"),
                    ));
                    continue;
                };
                if o.path != e.path {
                    out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!(
                            "resolution `{resolution}` for the issue `{}` raised on {}",
                            o.issue, o.path
                        ),
                    ));
                    continue;
                }
                if let Some(expected) = figure_5_3(&o.issue, &o.heard) {
                    if expected != resolution {
                        out.push(problem(
                            run,
                            index,
                            &e.path,
                            format!(
                                "`{}` after the answers [{}] resolves as `{expected}` (figure 5.3), not `{resolution}`",
                                o.issue,
                                o.heard.join(", ")
                            ),
                        ));
                    }
                }
                match resolution.as_str() {
                    "robot_retry" => {
                        pending.insert((agent, &e.path), (index, Pending::Retry));
                        retried.insert(&e.path, index);
                    }
                    "human_finish" | "robot_finish" | "collab_finish" => {
                        let goes_on = resolution != "human_finish";
                        pending.insert((agent, &e.path), (index, Pending::Finish { goes_on }));
                        finished_leaves.insert(&e.path, index);
                    }
                    other => out.push(problem(
                        run,
                        index,
                        &e.path,
                        format!("`{other}` is not a resolution"),
                    )),
                }
            }
            _ => {}
        }
    }
    if finished {
        let mut left: Vec<(usize, Path, String)> = open
            .into_values()
            .map(|o| (o.at, o.path, format!("issue `{}` never resolved", o.issue)))
            .collect();
        left.extend(retried.into_iter().map(|(p, at)| {
            (
                at,
                p.clone(),
                "a leaf sent back by robot_retry is never done".to_string(),
            )
        }));
        left.sort_by_key(|(at, _, _)| *at);
        for (at, path, why) in left {
            out.push(problem(run, at, &path, why));
        }
    }
}
