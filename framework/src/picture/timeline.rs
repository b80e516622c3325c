//! A run as plain text for the terminal: one line per thing an agent did.
//!
//! - A line when an agent starts a leaf (`working`), finishes it (`done` after its own
//!   `working`), or gives it up (`active` / `inactive` after its own `working`).
//! - A line for each `grasp_failed`, `behaviour_failed` and `restarted` event.
//! - Not shown: peers' `done` (learning that someone else finished), other state changes,
//!   claims and arm steps.
//! - A node is a leaf when no event's path lies below it; goal nodes' `working` (an agent busy
//!   somewhere below) is not shown.
//! - The last line sums up: makespan, leaves finished per agent, failures.
//!
//! ```text
//!    0.00 s  robot1  starts (PLACE cup)
//!    3.00 s  robot1  finishes (PLACE cup)
//! ```

use crate::task::Path;
use crate::trace::{EventKind, NodeState, Trace};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

/// The run as readable lines, one per start, finish, give-up and failure, then a summary.
pub fn timeline_text(trace: &Trace) -> String {
    // Paths that have something below them are goal nodes.
    let mut goals: HashSet<&[usize]> = HashSet::new();
    for e in &trace.events {
        for k in 0..e.path.0.len() {
            goals.insert(&e.path.0[..k]);
        }
    }
    let agents = trace.agents();
    let width = agents.iter().map(|a| a.chars().count()).max().unwrap_or(0);
    let mut labels: HashMap<&Path, &str> = HashMap::new();
    let mut working: HashSet<(&str, &Path)> = HashSet::new();
    let mut finished: HashMap<&str, usize> = HashMap::new();
    let mut failures = 0usize;
    let mut out = String::new();
    let line = |out: &mut String, t: f64, agent: &str, what: String| {
        let _ = writeln!(out, "{t:>8.2} s  {agent:<width$}  {what}");
    };
    for e in &trace.events {
        let agent = e.agent.as_str();
        let label = |labels: &HashMap<&Path, &str>| {
            labels
                .get(&e.path)
                .map_or_else(|| e.path.to_string(), |l| l.to_string())
        };
        match &e.kind {
            EventKind::State { node, state } => {
                labels.insert(&e.path, node.as_str());
                if goals.contains(e.path.0.as_slice()) {
                    continue;
                }
                let key = (agent, &e.path);
                match state {
                    NodeState::Working => {
                        if working.insert(key) {
                            line(&mut out, e.t, agent, format!("starts {node}"));
                        }
                    }
                    NodeState::Done => {
                        if working.remove(&key) {
                            *finished.entry(agent).or_insert(0) += 1;
                            line(&mut out, e.t, agent, format!("finishes {node}"));
                        }
                    }
                    NodeState::Active | NodeState::Inactive => {
                        if working.remove(&key) {
                            line(&mut out, e.t, agent, format!("gives up {node} ({state})"));
                        }
                    }
                }
            }
            EventKind::GraspFailed => {
                failures += 1;
                line(
                    &mut out,
                    e.t,
                    agent,
                    format!("grasp failed {}", label(&labels)),
                );
            }
            EventKind::BehaviourFailed { reason } => {
                failures += 1;
                let why = if reason.is_empty() {
                    String::new()
                } else {
                    format!(": {reason}")
                };
                line(
                    &mut out,
                    e.t,
                    agent,
                    format!("behaviour failed {}{why}", label(&labels)),
                );
            }
            EventKind::Restarted => {
                line(
                    &mut out,
                    e.t,
                    agent,
                    format!("restarted {}", label(&labels)),
                );
            }
            EventKind::AgentRestarted => line(&mut out, e.t, agent, "restarted".into()),
            EventKind::Dead { reason } => {
                working.retain(|(a, _)| *a != agent);
                line(&mut out, e.t, agent, format!("dies ({reason})"));
            }
            EventKind::Joined => line(&mut out, e.t, agent, "joins the team".into()),
            EventKind::Note { event, fields } => {
                let text = |k: &str| fields.get(k).and_then(|v| v.as_str()).unwrap_or("");
                let said = match event.as_str() {
                    "intent" => Some(format!("is seen going for {}", text("object"))),
                    "collision" => Some(format!(
                        "collides with {} on {}",
                        text("with"),
                        label(&labels)
                    )),
                    _ => None,
                };
                if let Some(said) = said {
                    line(&mut out, e.t, agent, said);
                }
            }
            EventKind::Issue { issue } => {
                line(
                    &mut out,
                    e.t,
                    agent,
                    format!("issue {issue} on {}", label(&labels)),
                );
            }
            EventKind::Resolution { resolution } => line(
                &mut out,
                e.t,
                agent,
                format!("resolution {resolution} for {}", label(&labels)),
            ),
            EventKind::Say { text } => line(&mut out, e.t, agent, format!("says \"{text}\"")),
            EventKind::Hear { text } => line(&mut out, e.t, agent, format!("hears \"{text}\"")),
            EventKind::Step { .. } | EventKind::Claim { .. } => {}
        }
    }
    let per_agent: Vec<String> = agents
        .iter()
        .map(|a| format!("{a} {}", finished.get(a.as_str()).copied().unwrap_or(0)))
        .collect();
    let _ = writeln!(
        out,
        "makespan {:.2} s; leaves finished: {}; failures: {failures}",
        trace.makespan(),
        if per_agent.is_empty() {
            "none".to_string()
        } else {
            per_agent.join(", ")
        }
    );
    out
}
