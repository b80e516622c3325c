//! What happened during a run: node state changes and the physical events beside them.
//!
//! Every event is also a structured `tracing` event (target `grove::trace`), and every event is
//! one JSON line in the contract's form:
//! `{"t": 12.5, "agent": "robot1", "path": [1, 0], "node": "(PLACE sugar)", "state": "working"}`.
//! Only node state changes carry a `"state"` key; other events carry `"event"`.

use crate::task::Path;
use serde::{Deserialize, Serialize};
use serde_json::{json, Map, Value};
use std::fmt;

/// The state of one node on one agent, as the contract names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeState {
    /// Not activated by its parent (or deactivated).
    Inactive,
    /// Activated: eligible and wanting to run.
    Active,
    /// This agent is physically doing it (a leaf), or doing a leaf below it (a goal node).
    Working,
    /// Finished, by this agent or a peer.
    Done,
}

impl NodeState {
    /// The contract's word for the state.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeState::Inactive => "inactive",
            NodeState::Active => "active",
            NodeState::Working => "working",
            NodeState::Done => "done",
        }
    }

    fn parse(s: &str) -> Option<NodeState> {
        Some(match s {
            "inactive" => NodeState::Inactive,
            "active" => NodeState::Active,
            "working" => NodeState::Working,
            "done" => NodeState::Done,
            _ => return None,
        })
    }
}

impl fmt::Display for NodeState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One thing that happened, at virtual time `t`, on `agent`, at the node at `path`.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Virtual seconds since the run started.
    pub t: f64,
    /// The agent's name.
    pub agent: String,
    /// Child indices from the root to the node, in the tree as written.
    pub path: Path,
    /// What happened.
    pub kind: EventKind,
}

/// The kinds of event a run records.
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// A node changed state; `node` is its label (a goal's head word, a leaf's notation).
    State {
        /// The node's label.
        node: String,
        /// The new state.
        state: NodeState,
    },
    /// An agent's arm finished one step of a behaviour (`above_pick`, `close`, ...).
    Step {
        /// The step's name.
        step: String,
    },
    /// A grasp failed in the simulator (the object was knocked over or slipped).
    GraspFailed,
    /// A behaviour failed for another reason; the agent gave the leaf up.
    BehaviourFailed {
        /// Why.
        reason: String,
    },
    /// A claim for a leaf, or a commitment of an OR to a branch, was settled.
    Claim {
        /// `won` or `lost`.
        outcome: String,
    },
    /// A node actor failed and was restarted by its agent, with its state.
    Restarted,
    /// The agent's own actor failed and was restarted by the team, with its state (path `[]`).
    AgentRestarted,
    /// The agent died (killed, or failed past its restart limit) and never comes back; an
    /// attempt it had open ends unfinished (path `[]`).
    Dead {
        /// Why: `killed`, or the failure that exceeded its restart limit.
        reason: String,
    },
    /// The agent joined the team late (path `[]`).
    Joined,
    /// A fault monitor raised an issue on the leaf being worked on (`missed`, `dropped`,
    /// `unreachable`, `positioning`): the leaf pauses until a resolution comes.
    Issue {
        /// The issue's name.
        issue: String,
    },
    /// The dialogue about the leaf's issue settled how it gets finished (`robot_retry`,
    /// `human_finish`, `robot_finish`, `collab_finish`).
    Resolution {
        /// The resolution's name.
        resolution: String,
    },
    /// The agent said a line to its person (path `[]`, not written in JSON).
    Say {
        /// What it said.
        text: String,
    },
    /// The agent heard its person answer (path `[]`, not written in JSON).
    Hear {
        /// What it heard (`yes` or `no`).
        text: String,
    },
    /// Any other event, with its own fields: `intent`, `collision`,
    /// `separation`... (its JSON line is `{"t", "agent", "path", "event", ...fields}`).
    Note {
        /// The event's name (the `"event"` value).
        event: String,
        /// Its other fields.
        fields: Map<String, Value>,
    },
}

impl Event {
    /// The event's JSON object, in the contract's field names.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        m.insert("t".into(), json!(round_time(self.t)));
        m.insert("agent".into(), json!(self.agent));
        // A dialogue line belongs to the agent, not to a node: no path (CONTRACTS.md).
        if !matches!(self.kind, EventKind::Say { .. } | EventKind::Hear { .. }) {
            m.insert("path".into(), json!(self.path.0));
        }
        match &self.kind {
            EventKind::State { node, state } => {
                m.insert("node".into(), json!(node));
                m.insert("state".into(), json!(state.as_str()));
            }
            EventKind::Step { step } => {
                m.insert("event".into(), json!("step"));
                m.insert("step".into(), json!(step));
            }
            EventKind::GraspFailed => {
                m.insert("event".into(), json!("grasp_failed"));
            }
            EventKind::BehaviourFailed { reason } => {
                m.insert("event".into(), json!("behaviour_failed"));
                m.insert("reason".into(), json!(reason));
            }
            EventKind::Claim { outcome } => {
                m.insert("event".into(), json!("claim"));
                m.insert("outcome".into(), json!(outcome));
            }
            EventKind::Restarted => {
                m.insert("event".into(), json!("restarted"));
            }
            EventKind::AgentRestarted => {
                m.insert("event".into(), json!("agent_restarted"));
            }
            EventKind::Dead { reason } => {
                m.insert("event".into(), json!("dead"));
                m.insert("reason".into(), json!(reason));
            }
            EventKind::Joined => {
                m.insert("event".into(), json!("joined"));
            }
            EventKind::Issue { issue } => {
                m.insert("event".into(), json!("issue"));
                m.insert("issue".into(), json!(issue));
            }
            EventKind::Resolution { resolution } => {
                m.insert("event".into(), json!("resolution"));
                m.insert("resolution".into(), json!(resolution));
            }
            EventKind::Say { text } => {
                m.insert("event".into(), json!("say"));
                m.insert("text".into(), json!(text));
            }
            EventKind::Hear { text } => {
                m.insert("event".into(), json!("hear"));
                m.insert("text".into(), json!(text));
            }
            EventKind::Note { event, fields } => {
                m.insert("event".into(), json!(event));
                for (k, v) in fields {
                    if !matches!(k.as_str(), "t" | "agent" | "path" | "event" | "state") {
                        m.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        Value::Object(m)
    }

    /// The event as one JSON line (no trailing newline).
    pub fn to_json_line(&self) -> String {
        self.to_json().to_string()
    }

    /// Reads an event back from its JSON object; `None` when it is not one grove writes.
    pub fn from_json(v: &Value) -> Option<Event> {
        let t = v.get("t")?.as_f64()?;
        let agent = v.get("agent")?.as_str()?.to_string();
        let dialogue = matches!(v.get("event").and_then(Value::as_str), Some("say" | "hear"));
        let path = match v.get("path") {
            None if dialogue => Path::root(),
            path => Path(
                path?
                    .as_array()?
                    .iter()
                    .map(|x| x.as_u64().map(|n| n as usize))
                    .collect::<Option<Vec<_>>>()?,
            ),
        };
        let kind = if let Some(state) = v.get("state") {
            EventKind::State {
                node: v.get("node")?.as_str()?.to_string(),
                state: NodeState::parse(state.as_str()?)?,
            }
        } else {
            let s = |k: &str| v.get(k).and_then(Value::as_str).map(str::to_string);
            match v.get("event")?.as_str()? {
                "step" => EventKind::Step { step: s("step")? },
                "grasp_failed" => EventKind::GraspFailed,
                "behaviour_failed" => EventKind::BehaviourFailed {
                    reason: s("reason").unwrap_or_default(),
                },
                "claim" => EventKind::Claim {
                    outcome: s("outcome")?,
                },
                "restarted" => EventKind::Restarted,
                "agent_restarted" => EventKind::AgentRestarted,
                "dead" => EventKind::Dead {
                    reason: s("reason").unwrap_or_default(),
                },
                "joined" => EventKind::Joined,
                "issue" => EventKind::Issue { issue: s("issue")? },
                "resolution" => EventKind::Resolution {
                    resolution: s("resolution")?,
                },
                "say" => EventKind::Say { text: s("text")? },
                "hear" => EventKind::Hear { text: s("text")? },
                other => EventKind::Note {
                    event: other.to_string(),
                    fields: v
                        .as_object()?
                        .iter()
                        .filter(|(k, _)| !matches!(k.as_str(), "t" | "agent" | "path" | "event"))
                        .map(|(k, v)| (k.clone(), v.clone()))
                        .collect(),
                },
            }
        };
        Some(Event {
            t,
            agent,
            path,
            kind,
        })
    }

    /// The new state, when this event is a state change.
    pub fn state(&self) -> Option<NodeState> {
        match &self.kind {
            EventKind::State { state, .. } => Some(*state),
            _ => None,
        }
    }
}

/// Times are printed to the microsecond: enough for virtual seconds, and stable across runs.
fn round_time(t: f64) -> f64 {
    (t * 1e6).round() / 1e6
}

/// A whole run's events, in the order they happened.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// The events.
    pub events: Vec<Event>,
}

impl Trace {
    /// The trace as JSON Lines.
    pub fn to_json_lines(&self) -> String {
        let mut out = String::new();
        for e in &self.events {
            out.push_str(&e.to_json_line());
            out.push('\n');
        }
        out
    }

    /// Reads JSON Lines back; lines that are not grove events are skipped.
    pub fn from_json_lines(text: &str) -> Trace {
        Trace {
            events: text
                .lines()
                .filter_map(|l| serde_json::from_str::<Value>(l).ok())
                .filter_map(|v| Event::from_json(&v))
                .collect(),
        }
    }

    /// The names of the agents that appear, in order of first appearance.
    pub fn agents(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for e in &self.events {
            if !out.contains(&e.agent) {
                out.push(e.agent.clone());
            }
        }
        out
    }

    /// The virtual time of the last event.
    pub fn makespan(&self) -> f64 {
        self.events.iter().map(|e| e.t).fold(0.0, f64::max)
    }
}
