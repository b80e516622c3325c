//! Observed agents: team members whose leaves are driven by what someone is *seen* to do (a
//! person, through an intent recogniser), not by the decision rule; and the hook through which
//! a robot settles a *collision*, when such a member goes for the leaf the robot is working on.
//!
//! An observed agent is an ordinary agent: its nodes are peers of every other agent's nodes,
//! claim leaves with the same stamps and answer the same messages, so nothing in the claim
//! protocol knows who is human. Only what moves its arm differs: it never bids for a leaf;
//! its [`Observer`] says, through [`Eyes`], what the person is going for, handling and
//! finishing ([`Sighting`]), and hears back how the agent's claim went ([`News`]).
//!
//! ```text
//!  person's hand ──> observer (recogniser) ──Intent──> agent ──claim──> peers
//!                        ^                               │
//!                        └──────── Won / Lost ───────────┘
//!  Intent: node stays `active` (claimed) · Handling: `working` · Finished: `done` everywhere
//! ```
//!
//! A **collision** is a peer's claim arriving at a leaf this agent is working on. Robots never
//! make one (a leaf claimed by a peer is not free to them); an observed agent does whenever its
//! person goes for an object a robot is already on. With a [`CollisionJudge`] the robot asks
//! it — the dialogue of section 6.1.3 — and either goes on (the claim is refused) or stops,
//! its node back to `active` and its arm withdrawn ([`crate::runtime::Body::withdraw`]), the
//! claim granted. Without one, the claim is refused, as before.

mod board;

pub use board::{Board, LeafView};

use super::behaviour::BoxFuture;
use super::context::AgentSlot;
use super::node::plan::{PlanKind, TreePlan};
use super::protocol::AgentMsg;
use super::record::Recorder;
use crate::task::{Leaf, NodeId, Path};
use crate::trace::EventKind;
use serde_json::{Map, Value};
use std::sync::{Arc, Mutex};
use tokio::sync::mpsc;

/// What an observer saw the person do, told to its agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sighting {
    /// The person is going for this leaf's object (the intent recogniser decided): the agent
    /// claims the leaf from its peers; its node stays `active` until the person handles it.
    Intent(NodeId),
    /// The person has the object in hand: the leaf turns `working`.
    Handling(NodeId),
    /// The object is where the leaf puts it: the leaf is `done`, on every agent.
    Finished(NodeId),
    /// The person left the leaf without finishing it (went for something else): the claim is
    /// released, the leaf free again.
    Left(NodeId),
}

/// How the agent's claim for a sighted leaf went, told back to its observer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum News {
    /// The team granted the claim: the person may go on with the leaf.
    Won(NodeId),
    /// The claim was refused (a robot went on after a collision, another agent was earlier, or
    /// the leaf is done): the person should go for something else.
    Lost(NodeId),
}

/// What drives an observed agent: started once when the agent first starts, and given the
/// agent's [`Eyes`]. The future runs until the run ends (it is dropped then).
pub trait Observer: Send + Sync + 'static {
    /// Watches the person, telling the agent what they do through `eyes`.
    fn watch(&self, eyes: Eyes) -> BoxFuture<'static, ()>;
}

/// A robot's way of settling a collision: asked when a peer goes for the leaf `call.leaf` that
/// the robot `call.robot` is working on. Resolves to `true` when the robot goes on, `false`
/// when it stops and leaves the leaf to the peer.
pub trait CollisionJudge: Send + Sync + 'static {
    /// Settles one collision.
    fn settle(&self, call: CollisionCall) -> BoxFuture<'static, bool>;
}

/// One collision to settle, and a way to write its dialogue into the run's trace.
pub struct CollisionCall {
    /// The robot's name.
    pub robot: String,
    /// The peer that went for the same leaf (its name).
    pub with: String,
    /// The leaf.
    pub leaf: Leaf,
    /// The leaf's path in the tree.
    pub path: Path,
    /// Records events (`say`, `hear`) as the robot's, at the leaf.
    pub scribe: Scribe,
}

/// Writes events of one agent into the run's trace (JSON lines with an `"event"` key).
#[derive(Clone)]
pub struct Scribe {
    recorder: Recorder,
    agent: String,
    path: Path,
}

impl Scribe {
    pub(crate) fn new(recorder: Recorder, agent: &str, path: Path) -> Scribe {
        Scribe {
            recorder,
            agent: agent.to_string(),
            path,
        }
    }

    /// Records `event` with these extra fields (none may be `t`, `agent`, `path`, `state`).
    pub fn note(&self, event: &str, fields: Map<String, Value>) {
        let text = || {
            fields
                .get("text")
                .and_then(Value::as_str)
                .unwrap_or_default()
                .to_string()
        };
        // A dialogue line is the same event whoever speaks it (fault recovery's too).
        let kind = match event {
            "say" => EventKind::Say { text: text() },
            "hear" => EventKind::Hear { text: text() },
            _ => EventKind::Note {
                event: event.to_string(),
                fields,
            },
        };
        self.recorder.record(&self.agent, &self.path, kind);
    }

    /// The same scribe writing at another node of the same agent.
    pub fn at(&self, path: Path) -> Scribe {
        Scribe {
            path,
            ..self.clone()
        }
    }

    /// Virtual seconds since the run started.
    pub fn now(&self) -> f64 {
        self.recorder.now()
    }
}

/// The link between an observed agent and its observer, kept in the agent's context.
pub(crate) struct Link {
    pub observer: Arc<dyn Observer>,
    pub board: Arc<Board>,
    news: Mutex<Option<mpsc::UnboundedSender<News>>>,
    inbox: Mutex<Option<mpsc::UnboundedReceiver<News>>>,
}

impl Link {
    pub fn new(observer: Arc<dyn Observer>, leaves: usize) -> Link {
        let (tx, rx) = mpsc::unbounded_channel();
        Link {
            observer,
            board: Arc::new(Board::new(leaves)),
            news: Mutex::new(Some(tx)),
            inbox: Mutex::new(Some(rx)),
        }
    }

    /// Tells the observer how a claim went (dropped once the observer is gone).
    pub fn tell(&self, news: News) {
        if let Some(tx) = self.news.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
            let _ = tx.send(news);
        }
    }

    /// The eyes to give the observer; `None` once given (an observer starts once).
    pub fn eyes(&self, agent: Arc<AgentSlot>, plan: Arc<TreePlan>, scribe: Scribe) -> Option<Eyes> {
        let news = self
            .inbox
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()?;
        Some(Eyes {
            agent,
            plan,
            board: self.board.clone(),
            news,
            scribe,
        })
    }
}

/// An observer's view of its agent: the tree's leaves and their state on this agent, a way to
/// tell the agent what the person does, and the news of its claims.
pub struct Eyes {
    agent: Arc<AgentSlot>,
    plan: Arc<TreePlan>,
    board: Arc<Board>,
    news: mpsc::UnboundedReceiver<News>,
    scribe: Scribe,
}

impl Eyes {
    /// Every behaviour leaf of the tree, with its id and path.
    pub fn leaves(&self) -> Vec<(NodeId, Path, Leaf)> {
        self.plan
            .nodes
            .iter()
            .filter_map(|n| match &n.kind {
                PlanKind::Leaf { leaf, .. } => Some((n.id, n.path.clone(), leaf.clone())),
                PlanKind::Goal { .. } => None,
            })
            .collect()
    }

    /// What this agent's copy of leaf `id` shows now.
    pub fn view(&self, id: NodeId) -> LeafView {
        self.board.get(id)
    }

    /// The board of every leaf's view, to wait on for changes ([`Board::changed`]).
    pub fn board(&self) -> Arc<Board> {
        self.board.clone()
    }

    /// Tells the agent what the person did.
    pub fn tell(&self, sighting: Sighting) {
        self.agent.tell(AgentMsg::Sighting(sighting));
    }

    /// The next news of a claim, if one came (never waits).
    pub fn try_news(&mut self) -> Option<News> {
        self.news.try_recv().ok()
    }

    /// Waits for the next news of a claim; `None` when the agent is gone.
    pub async fn news(&mut self) -> Option<News> {
        self.news.recv().await
    }

    /// Writes events of this agent into the trace (at the root; [`Scribe::at`] moves it).
    pub fn scribe(&self) -> &Scribe {
        &self.scribe
    }
}

/// Starts an observed agent's observer, once (`task` keeps it; a restarted agent keeps the
/// one it has).
pub(crate) fn start_observer(
    task: &mut Option<tokio::task::AbortHandle>,
    ctx: &Arc<super::context::AgentContext>,
) {
    let Some(link) = &ctx.human else { return };
    if task.is_some() {
        return;
    }
    let scribe = Scribe::new(ctx.recorder.clone(), &ctx.name, Path::root());
    if let Some(eyes) = link.eyes(ctx.agent.clone(), ctx.plan.clone(), scribe) {
        *task = Some(tokio::spawn(link.observer.watch(eyes)).abort_handle());
    }
}

/// Tells an observed agent's observer how a claim went (nothing for a robot).
pub(crate) fn tell_news(ctx: &super::context::AgentContext, news: News) {
    if let Some(link) = &ctx.human {
        link.tell(news);
    }
}
