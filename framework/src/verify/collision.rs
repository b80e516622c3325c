//! Rule (g), collisions (section 6.1.3): when a person goes for the leaf a robot works on,
//! the robot's trace shows a `collision` line at that leaf, then exactly one dialogue — its next
//! `say` asks "… Should I grab …?" and its next `hear` is the answer, `yes` or `no`, with no
//! other collision of its in between — and after a `no` the robot does not finish the leaf
//! (its attempt ends given up, its node back to `active`). Read from the trace alone.

use super::verdict::{Moment, Violation};
use crate::task::{Path, Tree};
use crate::trace::{EventKind, NodeState, Trace};

/// What a line of the trace is to this rule.
enum Seen<'a> {
    Collision,
    Say(&'a str),
    Hear(&'a str),
    State(NodeState),
    Other,
}

fn text(f: &serde_json::Map<String, serde_json::Value>) -> &str {
    f.get("text").and_then(|v| v.as_str()).unwrap_or("")
}

fn seen(kind: &EventKind) -> Seen<'_> {
    match kind {
        EventKind::State { state, .. } => Seen::State(*state),
        EventKind::Say { text } => Seen::Say(text),
        EventKind::Hear { text } => Seen::Hear(text),
        EventKind::Note { event, fields } => match event.as_str() {
            "collision" => Seen::Collision,
            "say" => Seen::Say(text(fields)),
            "hear" => Seen::Hear(text(fields)),
            _ => Seen::Other,
        },
        _ => Seen::Other,
    }
}

/// Checks every collision line of `trace`.
pub(super) fn check(tree: &Tree, trace: &Trace, out: &mut Vec<Violation>) {
    let leaves: Vec<Path> = tree
        .nodes()
        .into_iter()
        .filter(|(_, n)| n.as_leaf().is_some())
        .map(|(p, _)| p)
        .collect();
    let events = &trace.events;
    for (i, e) in events.iter().enumerate() {
        if !matches!(seen(&e.kind), Seen::Collision) {
            continue;
        }
        let mut fail = |why: String| {
            out.push(Violation::Collision {
                at: Moment { t: e.t, index: i },
                agent: e.agent.clone(),
                path: e.path.clone(),
                why,
            })
        };
        if !leaves.contains(&e.path) {
            fail("not a leaf".into());
            continue;
        }
        // The agent's last state for the leaf before the collision must be `working`.
        let working = events[..i]
            .iter()
            .rev()
            .filter(|x| x.agent == e.agent && x.path == e.path)
            .find_map(|x| match seen(&x.kind) {
                Seen::State(s) => Some(s),
                _ => None,
            })
            == Some(NodeState::Working);
        if !working {
            fail("the robot was not working on the leaf".into());
            continue;
        }
        // Its dialogue: the agent's next say asks, its next hear answers; no collision between.
        let mine = events
            .iter()
            .enumerate()
            .skip(i + 1)
            .filter(|(_, x)| x.agent == e.agent);
        let mut asked = false;
        let mut answer: Option<(usize, &str)> = None;
        for (j, x) in mine {
            match seen(&x.kind) {
                Seen::Collision => break,
                Seen::Say(text) if !asked => {
                    asked = true;
                    if !text.contains("Should I grab") {
                        fail(format!("the robot said \"{text}\" instead of asking"));
                        break;
                    }
                }
                Seen::Hear(word) if asked => {
                    answer = Some((j, word));
                    break;
                }
                _ => {}
            }
        }
        let Some((j, word)) = answer else {
            if asked {
                fail("the question was never answered".into());
            } else {
                fail("no dialogue followed".into());
            }
            continue;
        };
        if word == "no" {
            // Still at work when it heard "no": its next state for the leaf must not be done.
            let at_work = events[..j]
                .iter()
                .rev()
                .filter(|x| x.agent == e.agent && x.path == e.path)
                .find_map(|x| match seen(&x.kind) {
                    Seen::State(s) => Some(s),
                    _ => None,
                })
                == Some(NodeState::Working);
            let next = events[j + 1..]
                .iter()
                .filter(|x| x.agent == e.agent && x.path == e.path)
                .find_map(|x| match seen(&x.kind) {
                    Seen::State(s) => Some(s),
                    _ => None,
                });
            if at_work && next == Some(NodeState::Done) {
                // Done is also how a peer's finishing is learned: a violation only when no
                // other agent worked on the leaf in between.
                let other = events[j + 1..].iter().any(|x| {
                    x.agent != e.agent
                        && x.path == e.path
                        && matches!(seen(&x.kind), Seen::State(NodeState::Working))
                });
                if !other {
                    fail("answered \"no\", and the robot finished the leaf anyway".into());
                }
            }
        } else if word != "yes" {
            fail(format!("the answer \"{word}\" is neither yes nor no"));
        }
    }
}
